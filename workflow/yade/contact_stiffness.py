"""Measure the contact stiffness YADE's ViscElMat gives for the spec's material values.

    /usr/bin/python3 workflow/yade/contact_stiffness.py --spec DEPOSIT_SPEC.json

Two kinematic bodies are placed with a known normal overlap, then one is slid tangentially
at a known speed for a known number of steps; contact force / displacement gives the
normal and shear contact stiffness (N/m) of a grain-grain and a grain-wall contact. Prints
one JSON object to stdout: measured values, and the series rule k1 k2 / (k1 + k2) and the
material values for comparison.
"""

from __future__ import annotations

import argparse
import json
import sys

import _scene

from narrowbackfill.dem import spec as specmod


def measure(O, W, U, pmat, wmat, wall: bool, overlap_m=1e-4, speed_m_s=1e-3, steps=10):
    O.bodies.clear()
    O.interactions.clear()
    r = 0.04
    if wall:
        first = O.bodies.append(U.wall(0.0, axis=1, material=wmat))
        second_y = r - overlap_m
    else:
        first = O.bodies.append(U.sphere((0.0, 0.0, 0.0), r, material=pmat, fixed=True))
        second_y = 2 * r - overlap_m
    second = O.bodies.append(U.sphere((0.0, second_y, 0.0), r, material=pmat, fixed=True))
    O.dt = 1e-5
    O.step()
    inter = O.interactions[first, second]
    fn = inter.phys.normalForce.norm()
    O.bodies[second].state.vel = (speed_m_s, 0.0, 0.0)
    for _ in range(steps):
        O.step()
    fs = inter.phys.shearForce.norm()
    slide = speed_m_s * O.dt * steps
    return fn / overlap_m, fs / slide, inter.phys.kn, inter.phys.ks


def main(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spec", required=True)
    args = parser.parse_args(argv)
    spec = specmod.validate_deposit(specmod.load_json(args.spec))
    yade, O, W = _scene.import_yade()
    U = _scene.U
    O.reset()
    pmat, wmat = _scene.add_materials(spec, 2000.0, 0.5, 0.5)
    O.engines = [
        W.ForceResetter(),
        W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
        W.InteractionLoop(
            [W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom()],
            [W.Ip2_ViscElMat_ViscElMat_ViscElPhys()],
            [W.Law2_ScGeom_ViscElPhys_Basic()],
        ),
        W.NewtonIntegrator(damping=0.0, gravity=(0, 0, 0)),
    ]
    kp, sp = spec["kn_particle_N_m"], spec["ks_particle_N_m"]
    kw, sw = spec["kn_wall_N_m"], spec["ks_wall_N_m"]
    result = {}
    for name, wall in (("particle_particle", False), ("particle_wall", True)):
        kn, ks, kn_phys, ks_phys = measure(O, W, U, pmat, wmat, wall)
        other_n, other_s = (kw, sw) if wall else (kp, sp)
        result[name] = {
            "kn_measured_N_m": kn,
            "ks_measured_N_m": ks,
            "kn_phys_N_m": kn_phys,
            "ks_phys_N_m": ks_phys,
            "kn_series_rule_N_m": kp * other_n / (kp + other_n),
            "ks_series_rule_N_m": sp * other_s / (sp + other_s),
        }
    result["materials"] = {"kn_particle_N_m": kp, "ks_particle_N_m": sp, "kn_wall_N_m": kw, "ks_wall_N_m": sw}
    json.dump(result, sys.stdout, indent=2, sort_keys=True)
    sys.stdout.write("\n")


if __name__ == "__main__":
    _scene.main_wrapper(main)
