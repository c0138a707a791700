"""Probe (run with Debian's python): shear built by the biaxial test's contact law across the
periodic boundary when the two discs have no relative motion, and when they have.

Two fixed discs touch across the cell boundary (disc 1 and the image of disc 2) while the
cell shears (dv_y/dx = 1 1/s). The image moves at v2 + shiftVel. Case "still": v1 = v2 +
shiftVel, no relative motion, so the shear force must stay near 0; case "sliding": v1 = v2,
so it must grow by ks |shiftVel| dt per step. Prints one JSON line.
"""

import json
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[2] / "workflow" / "yade"))

import _scene  # noqa: E402
import biaxial as biaxial_script  # noqa: E402

_scene.import_yade()
from yade.minieigenHP import Matrix3, Vector3  # noqa: E402

O, W = _scene.O, _scene.W
SPEC = {"kn_particle_N_m": 75e6, "ks_particle_N_m": 62.5e6, "mu_deposit": 1.5}
RADIUS, STEPS, DT = 0.05, 10, 1e-6


def shear_after(case):
    O.reset()
    O.periodic = True
    O.cell.hSize = Matrix3(1, 0, 0, 0, 1, 0, 0, 0, 1)
    ids = []
    for x in (0.049, 0.9509):
        body = _scene.U.sphere(
            (x, 0.5, 0.5), RADIUS, material=biaxial_script.disc_material(SPEC, RADIUS, 1900.0), fixed=True
        )
        ids.append(O.bodies.append(body))
    O.engines = [
        W.ForceResetter(),
        W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]),
        W.InteractionLoop(*[[functor] for functor in biaxial_script.contact_functors()]),
        W.NewtonIntegrator(damping=0.0, gravity=(0, 0, 0)),
    ]
    O.dt = DT
    O.cell.velGrad = Matrix3(0, 0, 0, 1.0, 0, 0, 0, 0, 0)
    O.step()
    contact = O.interactions[ids[0], ids[1]]
    shift = O.cell.velGrad * O.cell.hSize * Vector3(*contact.cellDist)
    O.bodies[ids[1]].state.vel = Vector3(0, 0, 0)
    O.bodies[ids[0]].state.vel = shift if case == "still" else Vector3(0, 0, 0)
    for _ in range(STEPS):
        O.step()
    return {
        "shear_N": contact.phys.shearForce.norm(),
        "kn": contact.phys.kn,
        "ks": contact.phys.ks,
        "expected_sliding_N": contact.phys.ks * abs(shift[1]) * DT * STEPS,
    }


print(json.dumps({case: shear_after(case) for case in ("still", "sliding")}))
