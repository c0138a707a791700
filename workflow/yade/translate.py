"""Translate the retaining wall of a deposit away from the fill and measure the pressures.

    /usr/bin/python3 workflow/yade/translate.py --spec SPEC.json --deposit DIR --out DIR2

Phases: at_rest (new friction, relax, K0), moving (wall at -wall_speed_m_s to
displacement_m), relaxing (wall stopped, relax to the tolerance). Writes DIR2/profile.csv,
history.csv, field.npz and, last, meta.json (the completion marker). See
workflow/yade/README.md for every column and key.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import _scene
from _scene import RETAINING, STABLE, RunError, log

from narrowbackfill.dem import analysis, runtime
from narrowbackfill.dem import spec as specmod

WALLS = (("retaining", RETAINING), ("stable", STABLE))


def parse(argv):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--spec", required=True, help="translate spec JSON")
    parser.add_argument("--deposit", required=True, help="deposit directory (sample.json)")
    parser.add_argument("--out", required=True, help="output directory")
    return parser.parse_args(argv)


def load_sample(directory):
    path = Path(directory) / "sample.json"
    if not path.exists():
        raise specmod.SpecError(f"deposit {directory}: no sample.json (deposit not finished)")
    sample = json.loads(path.read_text())
    if not sample.get("complete"):
        raise specmod.SpecError(f"deposit {directory}: sample.json is not marked complete")
    for name in ("state.yade.gz", "layers.npz"):
        if not (Path(directory) / name).exists():
            raise specmod.SpecError(f"deposit {directory}: {name} missing")
    return sample


class Recorder:
    """Wall measurements: zone stresses, totals and history rows."""

    def __init__(self, sample, n_zones):
        self.base = sample["cushion_m"]
        self.H = sample["H_m"]
        self.n = n_zones
        self.zone_columns = [f"sigma_x_kPa_zone{z:02d}" for z in range(n_zones)]
        self.header = [
            "step",
            "time_s",
            "wall_displacement_m",
            "wall_force_kN_per_m",
            "resultant_height_m",
            "phase",
            "stable_wall_force_kN_per_m",
            "retaining_shear_kN_per_m",
            "stable_shear_kN_per_m",
            "unbalanced_force",
            "kinetic_energy_J_per_m",
        ] + self.zone_columns

    def walls(self):
        out = {}
        for name, wall_id in WALLS:
            ys, fn, fs = _scene.wall_contacts(wall_id)
            zones = analysis.bin_wall_forces(ys, fn, fs, self.base, self.H, self.n)
            zones["resultant_height_m"] = analysis.resultant_height_m(ys, fn, self.base)
            zones["engine_push_N"], zones["engine_drag_N"] = _scene.wall_force_from_engine(wall_id)
            out[name] = zones
        return out

    def row(self, phase, start_iter, start_time, x0):
        O = _scene.O
        walls = self.walls()
        ret, sta = walls["retaining"], walls["stable"]
        return [
            O.iter - start_iter,
            O.time - start_time,
            x0 - O.bodies[RETAINING].state.pos[0],
            ret["normal_N"] / 1000.0,
            ret["resultant_height_m"],
            phase,
            sta["normal_N"] / 1000.0,
            ret["shear_N"] / 1000.0,
            sta["shear_N"] / 1000.0,
            _scene.U.unbalancedForce(),
            _scene.U.kineticEnergy(),
        ] + [float(v) for v in ret["sigma_kPa"]]


def wall_summary(walls, gamma, H):
    """Totals of each wall (kN/m), mobilised friction and earth-pressure coefficient."""
    out = {}
    for name, zones in walls.items():
        normal = zones["normal_N"] / 1000.0
        shear = zones["shear_N"] / 1000.0
        out[name] = {
            "normal_force_kN_per_m": normal,
            "shear_force_kN_per_m": shear,
            "mobilised_friction": shear / normal if normal else None,
            "K": analysis.earth_pressure_coefficient(normal, gamma, H),
            "resultant_height_m": zones["resultant_height_m"],
            "contacts": int(sum(zones["contacts"])),
            "below_fill_normal_force_kN_per_m": zones["below_fill_normal_N"] / 1000.0,
            "below_fill_contacts": zones["below_fill_contacts"],
            "engine_normal_force_kN_per_m": zones["engine_push_N"] / 1000.0,
            "engine_shear_force_kN_per_m": zones["engine_drag_N"] / 1000.0,
            "sigma_x_kPa": [float(v) for v in zones["sigma_kPa"]],
            "tau_kPa": [float(v) for v in zones["tau_kPa"]],
        }
    return out


def relax(spec, guard, checkpointer, state, label, on_chunk, elapsed):
    """Run until unbalancedForce() <= tolerance (at least two checks)."""
    O = _scene.O
    every = spec["check_every_steps"]
    start = state.get("relax_start_iter")
    if start is None:
        start = state["relax_start_iter"] = O.iter
    while True:
        _scene.run_steps(every)
        guard.check(label)
        if O.iter - state["stage_start_iter"] >= spec["max_steps"]:
            raise RunError(
                f"{label}: reached max_steps = {spec['max_steps']} before "
                f"equilibrium (unbalanced force {_scene.U.unbalancedForce():.3g})"
            )
        unbalanced = _scene.U.unbalancedForce()
        on_chunk(unbalanced)
        if O.iter - start >= 2 * every and unbalanced <= spec["tolerance"]:
            state["relax_start_iter"] = None
            return O.iter - start, unbalanced
        if checkpointer.due():
            state["wall_clock_s"] = elapsed()
            checkpointer.save(state)


def main(argv):
    args = parse(argv)
    sample = load_sample(args.deposit)
    raw = specmod.load_json(args.spec)
    spec = specmod.validate_translate(raw, b_m=sample["b_m"])
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name in ("meta.json", "profile.csv", "history.csv", "field.npz"):
        if (out / name).exists():
            (out / name).unlink()
    yade, O, W = _scene.import_yade()
    import numpy as np

    run_start = time.time()
    inputs_hash = specmod.spec_hash({"spec": spec, "deposit_spec_hash": sample["spec_hash"]})
    checkpointer = _scene.Checkpointer(out, spec["checkpoint_every_s"], inputs_hash)
    b, H, cushion = sample["b_m"], sample["H_m"], sample["cushion_m"]
    r_min, r_max = sample["radius_min_m"], sample["radius_max_m"]
    gamma, density = sample["gamma_kN_m3"], sample["density_kg_m3"]
    recorder = Recorder(sample, spec["n_zones"])
    layers = np.load(Path(args.deposit) / "layers.npz")

    state = checkpointer.load()
    if state is None:
        O.load(str(Path(args.deposit) / "state.yade.gz"))
        pmat, wmat = _scene.material_ids()
        changed = _scene.set_friction(pmat, wmat, spec["mu_s"], spec["mu_w"])
        if changed == 0:
            raise RunError(f"deposit {args.deposit}: the saved state has no contacts")
        log(
            f"[translate] friction mu_s {spec['mu_s']:g}, mu_w {spec['mu_w']:g} set on "
            f"{changed} existing contacts and for new ones"
        )
        engine_newton = _scene.engine(W.NewtonIntegrator)
        engine_newton.damping = spec["damping"]
        stepper = _scene.engine(W.GlobalStiffnessTimeStepper)
        cap = _scene.contact_dt_cap_s({**sample["spec"], "dt_safety": spec["dt_safety"]}, density, r_min)
        stepper.timestepSafetyCoefficient = spec["dt_safety"]
        stepper.maxDt = cap
        stepper.defaultDt = 0.5 * cap
        stepper.dead = False
        state = {
            "phase": "at_rest",
            "stage_start_iter": O.iter,
            "stage_start_time": O.time,
            "x0": O.bodies[RETAINING].state.pos[0],
            "rows": [],
            "steps": {},
            "wall_clock": {},
            "relax_start_iter": None,
            "wall_clock_s": 0.0,
            "resumed": 0,
            "unbalanced": {},
            "contacts_at_load": changed,
        }
    else:
        state["resumed"] += 1
        log(f"[translate] resumed in phase {state['phase']} (resumed runs are not bit-identical to uninterrupted ones)")
    clock_base = state["wall_clock_s"]
    phase_clock = {"start": time.time()}

    def elapsed():
        return clock_base + (time.time() - run_start)

    top = cushion + H
    guard = _scene.Guard(b, r_max, top + 0.5 * H + 4 * r_max, x_min_m=-spec["displacement_m"])
    guard.reset_energy()
    x0 = state["x0"]
    n_particles = len(_scene.discs())

    def add_row(phase):
        state["rows"].append(recorder.row(phase, state["stage_start_iter"], state["stage_start_time"], x0))

    def phase_done(name, steps):
        state["steps"][name] = state["steps"].get(name, 0) + steps
        wall = time.time() - phase_clock["start"]
        state["wall_clock"][name] = state["wall_clock"].get(name, 0.0) + wall
        phase_clock["start"] = time.time()

    # --- at rest ---------------------------------------------------------------------
    if state["phase"] == "at_rest":
        progress = runtime.Progress("translate at_rest", log, max_silence_s=30.0)

        def at_rest_chunk(unbalanced):
            progress.update(
                min(1.0, spec["tolerance"] / max(unbalanced, 1e-300)), f"step {O.iter} unbalanced {unbalanced:.3g}"
            )

        steps, unbalanced = relax(spec, guard, checkpointer, state, "at_rest", at_rest_chunk, elapsed)
        state["unbalanced"]["at_rest"] = unbalanced
        add_row("at_rest")
        state["at_rest"] = wall_summary(recorder.walls(), gamma, H)
        # fixed time step for the loading: whole number of steps to displacement_m
        dt_stepper = O.dt
        n_move, dt = analysis.motion_steps(spec["displacement_m"], spec["wall_speed_m_s"], O.dt)
        _scene.engine(W.GlobalStiffnessTimeStepper).dead = True
        O.dt = dt
        state.update(
            {
                "dt_stepper_s": dt_stepper,
                "dt_s": dt,
                "n_move": n_move,
                "move_start_iter": O.iter,
                "steps_per_row": max(1, int(round(spec["history_every_m"] / (spec["wall_speed_m_s"] * dt)))),
            }
        )
        for body in _scene.discs():
            body.state.refPos = body.state.pos
        O.bodies[RETAINING].state.vel = (-spec["wall_speed_m_s"], 0.0, 0.0)
        phase_done("at_rest", steps)
        state["phase"] = "moving"
        log(
            f"[translate] at rest: E0 {state['at_rest']['retaining']['normal_force_kN_per_m']:.4g}"
            f" kN/m, K0 {state['at_rest']['retaining']['K']:.4f}; moving {n_move} steps of "
            f"dt {dt:.4g} s (stepper {dt_stepper:.4g} s)"
        )

    # --- moving ----------------------------------------------------------------------
    if state["phase"] == "moving":
        progress = runtime.Progress("translate moving", log, max_silence_s=30.0)
        n_move, per_row = state["n_move"], state["steps_per_row"]
        while O.iter - state["move_start_iter"] < n_move:
            done = O.iter - state["move_start_iter"]
            _scene.run_steps(min(per_row, n_move - done))
            guard.check("moving")
            add_row("moving")
            done = O.iter - state["move_start_iter"]
            progress.update(
                done / n_move, f"step {O.iter} wall displacement {x0 - O.bodies[RETAINING].state.pos[0]:.4g} m"
            )
            if O.iter - state["stage_start_iter"] >= spec["max_steps"]:
                raise RunError(f"moving: reached max_steps = {spec['max_steps']}")
            if checkpointer.due() and done < n_move:
                state["wall_clock_s"] = elapsed()
                checkpointer.save(state)
        O.bodies[RETAINING].state.vel = (0.0, 0.0, 0.0)
        state["end_of_motion"] = wall_summary(recorder.walls(), gamma, H)
        state["unbalanced"]["end_of_motion"] = _scene.U.unbalancedForce()
        phase_done("moving", n_move)
        state["phase"] = "relaxing"

    # --- relaxing --------------------------------------------------------------------
    if state["phase"] == "relaxing":
        progress = runtime.Progress("translate relaxing", log, max_silence_s=30.0)
        every = spec["check_every_steps"]
        rows_every = max(1, int(round(state["steps_per_row"] / every)))
        counter = {"n": 0}

        def relax_chunk(unbalanced):
            counter["n"] += 1
            if counter["n"] % rows_every == 0:
                add_row("relaxing")
            progress.update(
                min(1.0, spec["tolerance"] / max(unbalanced, 1e-300)), f"step {O.iter} unbalanced {unbalanced:.3g}"
            )

        steps, unbalanced = relax(spec, guard, checkpointer, state, "relaxing", relax_chunk, elapsed)
        state["unbalanced"]["relaxed"] = unbalanced
        add_row("relaxing")
        phase_done("relaxing", steps)
        state["phase"] = "done"

    # --- outputs ---------------------------------------------------------------------
    walls = recorder.walls()
    relaxed = wall_summary(walls, gamma, H)
    edges = analysis.zone_edges_depth_m(H, spec["n_zones"])
    profile_rows = []
    for name, _ in WALLS:
        zones = walls[name]
        for z in range(spec["n_zones"]):
            profile_rows.append(
                [
                    name,
                    z,
                    float(edges[z]),
                    float(edges[z + 1]),
                    0.5 * float(edges[z] + edges[z + 1]),
                    float(zones["sigma_kPa"][z]),
                    float(zones["tau_kPa"][z]),
                    int(zones["contacts"][z]),
                ]
            )
    bodies = _scene.discs()
    ids = np.array([body.id for body in bodies], dtype=np.int64)
    position0 = np.array([[body.state.refPos[0], body.state.refPos[1]] for body in bodies])
    displacement = np.array(
        [[body.state.pos[0] - body.state.refPos[0], body.state.pos[1] - body.state.refPos[1]] for body in bodies]
    )
    layer_by_id = dict(zip(layers["id"].tolist(), layers["layer"].tolist()))
    wall_disp = x0 - O.bodies[RETAINING].state.pos[0]

    rows = state["rows"]
    moving = [row for row in rows if row[5] == "moving"]
    plateau = analysis.detect_plateau(
        [row[2] for row in moving],
        [row[3] for row in moving],
        spec["displacement_m"],
        spec["plateau_window_fraction"],
        spec["plateau_rel_change"],
    )
    d_mean = r_min + r_max
    p_mid = gamma * H / 2.0
    inertial = float(analysis.inertial_number(spec["wall_speed_m_s"], b, d_mean, density, p_mid))
    wall_clock = elapsed()
    timing = {"wall_clock_s": wall_clock, "resumed": state["resumed"], "phases": {}}
    for name in ("at_rest", "moving", "relaxing"):
        seconds = state["wall_clock"].get(name, 0.0)
        steps = state["steps"].get(name, 0)
        timing["phases"][name] = {
            "wall_clock_s": seconds,
            "particle_steps_per_s": n_particles * steps / seconds if seconds > 0 else None,
        }

    runtime.atomic_write_text(
        out / "profile.csv",
        runtime.csv_text(
            ["wall", "zone", "z_top_m", "z_bottom_m", "z_centre_m", "sigma_x_kPa", "tau_kPa", "contacts"], profile_rows
        ),
    )
    runtime.atomic_write_text(out / "history.csv", runtime.csv_text(recorder.header, rows))
    runtime.atomic_save_npz(
        out / "field.npz",
        id=ids,
        position0=position0,
        displacement=displacement,
        radius=np.array([body.shape.radius for body in bodies]),
        fixed=np.array([not body.dynamic for body in bodies]),
        layer=np.array([layer_by_id.get(int(i), -1) for i in ids], dtype=np.int64),
        wall_displacement=np.float64(wall_disp),
    )
    meta = {
        "complete": True,
        "stage": "translate",
        "spec": spec,
        "inputs_hash": inputs_hash,
        "deposit": {"dir": str(Path(args.deposit).resolve()), "spec": sample["spec"], "spec_hash": sample["spec_hash"]},
        "seed": sample["seed"],
        "yade_version": _scene.yade_version(),
        "n_particles": n_particles,
        "n_fixed": int(sum(1 for body in bodies if not body.dynamic)),
        "gamma_kN_m3": gamma,
        "porosity": sample["porosity"],
        "density_kg_m3": density,
        "b_m": b,
        "H_m": H,
        "cushion_m": cushion,
        "contacts_at_load": state["contacts_at_load"],
        "dt_s": state["dt_s"],
        "dt_stepper_s": state["dt_stepper_s"],
        "steps": {**state["steps"], "total": O.iter - state["stage_start_iter"]},
        "steps_per_history_row": state["steps_per_row"],
        "unbalanced_force": state["unbalanced"],
        "wall_displacement_m": wall_disp,
        "inertial_number": inertial,
        "inertial_number_definition": analysis.INERTIAL_NUMBER_DEFINITION,
        "inertial_number_inputs": {
            "gamma_dot_1_s": spec["wall_speed_m_s"] / b,
            "d_m": d_mean,
            "rho_kg_m3": density,
            "p_kPa": p_mid,
        },
        "speed_for_inertial_number_1e-3_m_s": float(
            analysis.speed_for_inertial_number(1e-3, b, d_mean, density, p_mid)
        ),
        "plateau": plateau,
        "at_rest": state["at_rest"],
        "end_of_motion": state["end_of_motion"],
        "relaxed": relaxed,
        "K0": state["at_rest"]["retaining"]["K"],
        "K0_definition": "E0 / (0.5 gamma H^2), E0 = at-rest normal force on the retaining "
        "wall over the fill height (kN/m), gamma = measured unit weight",
        "wall_force_end_of_motion_kN_per_m": state["end_of_motion"]["retaining"]["normal_force_kN_per_m"],
        "wall_force_relaxed_kN_per_m": relaxed["retaining"]["normal_force_kN_per_m"],
        "mobilised_wall_friction": {name: relaxed[name]["mobilised_friction"] for name, _ in WALLS},
        "timing": timing,
    }
    runtime.atomic_write_json(out / "meta.json", meta)  # completion marker, last
    checkpointer.remove()
    log(
        f"[translate] done: wall moved {wall_disp:.4g} m; force at rest "
        f"{state['at_rest']['retaining']['normal_force_kN_per_m']:.4g}, end of motion "
        f"{meta['wall_force_end_of_motion_kN_per_m']:.4g}, relaxed "
        f"{meta['wall_force_relaxed_kN_per_m']:.4g} kN/m; plateau "
        f"{'reached' if plateau['reached'] else 'not reached'}; "
        f"{runtime.format_duration(wall_clock)}"
    )


if __name__ == "__main__":
    _scene.main_wrapper(main)
