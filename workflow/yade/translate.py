"""Translate the retaining wall of a deposit away from the fill and measure the pressures.

    /usr/bin/python3 workflow/yade/translate.py --spec SPEC.json --deposit DIR --out DIR2

Phases: at_rest (new friction, relax, K0), moving (wall at -wall_speed_m_s to
displacement_m), relaxing (wall stopped, relax to the tolerance). Writes DIR2/profile.csv,
history.csv, field.npz and, last, meta.json (the completion marker). See
workflow/yade/README.md for every column and key.
"""

from __future__ import annotations

import time
from pathlib import Path

import _scene
from _scene import RETAINING, STABLE, RunError, log

from narrowbackfill.dem import analysis, runtime
from narrowbackfill.dem import spec as specmod

WALLS = (("retaining", RETAINING), ("stable", STABLE))


def parse(argv):
    return _scene.parse_args(
        argv,
        __doc__,
        "translate spec JSON",
        ("--deposit", {"required": True, "help": "deposit directory (sample.json)"}),
    )


def load_sample(directory):
    return _scene.load_complete_sample(directory, "deposit", ("state.yade.gz", "layers.npz"))


class Recorder:
    """Wall measurements: zone stresses, totals and history rows."""

    def __init__(self, sample, n_zones):
        self.base = sample["cushion_m"]
        self.H = sample["H_m"]
        self.n = n_zones
        self.header = analysis.history_columns(n_zones)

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
        if checkpointer.due(state):
            state["wall_clock_s"], state["energy_cap"] = elapsed(), guard.energy_cap
            checkpointer.sync(state)


class Run:
    """One wall run: its inputs, its checkpointed state (self.state, saved and resumed whole) and
    what its phases share. The phases run in order, each skipped when a resumed state is past it."""

    def __init__(self, args):
        self.args = args
        self.sample = load_sample(args.deposit)
        self.spec = specmod.validate_translate(specmod.load_json(args.spec), b_m=self.sample["b_m"])
        deposit_mu = self.sample["spec"]["mu_deposit"]
        if "rebuild_strip_r_max" in self.spec and deposit_mu != 0.0:
            raise RunError(
                f"deposit {args.deposit}: spec key 'rebuild_strip_r_max' with a deposit of mu_deposit = "
                f"{deposit_mu!r}: {specmod.FRICTIONLESS_ONLY['rebuild_strip_r_max']}; "
                "allowed only from a frictionless deposit (mu_deposit 0)"
            )
        self.out = Path(args.out)
        self.out.mkdir(parents=True, exist_ok=True)
        for name in ("meta.json", "profile.csv", "history.csv", "field.npz"):
            if (self.out / name).exists():
                (self.out / name).unlink()
        _scene.import_yade()
        self.run_start = time.time()
        self.inputs_hash = specmod.spec_hash({"spec": self.spec, "deposit_spec_hash": self.sample["spec_hash"]})
        self.checkpointer = _scene.Checkpointer(self.out, self.spec["sync_every_particle_steps"], self.inputs_hash)
        self.recorder = Recorder(self.sample, self.spec["n_zones"])
        import numpy as np

        self.layers = np.load(Path(args.deposit) / "layers.npz")
        self.state = self.checkpointer.load()
        if self.state is None:
            self.state = self.start_state()
        else:
            self.state["resumed"] += 1
            log(f"[translate] resumed in phase {self.state['phase']}")
        self.clock_base = self.state["wall_clock_s"]
        self.phase_start = time.time()
        top = self.sample["cushion_m"] + self.sample["H_m"]
        self.guard = _scene.Guard(
            self.sample["b_m"],
            self.sample["radius_max_m"],
            top + 0.5 * self.sample["H_m"] + 4 * self.sample["radius_max_m"],
            x_min_m=-self.spec["displacement_m"],
        )
        self.guard.reset_energy()
        self.guard.energy_cap = self.state.get("energy_cap", self.guard.energy_cap)  # the phase's own, where resumed
        self.x0 = self.state["x0"]
        self.n_particles = len(_scene.discs())

    def start_state(self):
        """Load the deposit, set the friction and the time stepper: the state of a run from rest."""
        O, W = _scene.O, _scene.W
        spec, sample = self.spec, self.sample
        O.load(str(Path(self.args.deposit) / "state.yade.gz"))
        pmat, wmat = _scene.material_ids()
        restored = _scene.restore_shear_stiffness(pmat, wmat, sample["spec"])
        if restored:
            log(f"[translate] shear stiffness as configured restored on {restored} contacts and the materials")
        changed = _scene.set_friction(pmat, wmat, spec["mu_s"], spec["mu_w"])
        if changed == 0:
            raise RunError(f"deposit {self.args.deposit}: the saved state has no contacts")
        log(
            f"[translate] friction mu_s {spec['mu_s']:g}, mu_w {spec['mu_w']:g} set on "
            f"{changed} existing contacts and for new ones"
        )
        rebuilt = {}
        if "rebuild_strip_r_max" in spec:
            strip_m = spec["rebuild_strip_r_max"] * sample["radius_max_m"]
            rebuilt = {"deposit_id_of": self.rebuild_in_strips(strip_m), "discs_rebuilt_in_strips_m": strip_m}
        _scene.engine(W.NewtonIntegrator).damping = spec["damping"]
        stepper = _scene.engine(W.GlobalStiffnessTimeStepper)
        cap = _scene.contact_dt_cap_s(
            {**sample["spec"], "dt_safety": spec["dt_safety"]}, sample["density_kg_m3"], sample["radius_min_m"]
        )
        stepper.timestepSafetyCoefficient = spec["dt_safety"]
        stepper.maxDt = cap
        stepper.defaultDt = 0.5 * cap
        stepper.dead = False
        return {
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
            **({"shear_stiffness_restored_contacts": restored} if restored else {}),
            **rebuilt,
        }

    def rebuild_in_strips(self, strip_m):
        """The discs re-created in strips strip_m (m) wide, their contacts to be found again at the
        first step with the friction and ks just set on the materials and the Ip2 functor.
        Returns {new id (text): the deposit's id}, kept in the state for the outputs."""
        mapping = _scene.rebuild_discs_in_strips(strip_m)
        log(f"[translate] {len(mapping)} discs re-created in strips {strip_m:.4g} m wide; contacts found again")
        return {str(new): old for old, new in mapping.items()}

    def elapsed(self):
        return self.clock_base + (time.time() - self.run_start)

    def add_row(self, phase):
        state = self.state
        state["rows"].append(self.recorder.row(phase, state["stage_start_iter"], state["stage_start_time"], self.x0))

    def phase_done(self, name, steps):
        state = self.state
        state["steps"][name] = state["steps"].get(name, 0) + steps
        wall = time.time() - self.phase_start
        state["wall_clock"][name] = state["wall_clock"].get(name, 0.0) + wall
        self.phase_start = time.time()

    def relax(self, label, on_chunk):
        return relax(self.spec, self.guard, self.checkpointer, self.state, label, on_chunk, self.elapsed)

    def at_rest(self):
        """Equilibrium with friction, the at-rest state (K0), then the wall set moving at a
        frozen time step: a whole number of steps to displacement_m."""
        O, W = _scene.O, _scene.W
        spec, state = self.spec, self.state
        progress = runtime.Progress("translate at_rest", log, max_silence_s=30.0)

        def at_rest_chunk(unbalanced):
            progress.update(
                min(1.0, spec["tolerance"] / max(unbalanced, 1e-300)), f"step {O.iter} unbalanced {unbalanced:.3g}"
            )

        steps, unbalanced = self.relax("at_rest", at_rest_chunk)
        state["unbalanced"]["at_rest"] = unbalanced
        self.add_row("at_rest")
        state["at_rest"] = wall_summary(self.recorder.walls(), self.sample["gamma_kN_m3"], self.sample["H_m"])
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
        self.phase_done("at_rest", steps)
        state["phase"] = "moving"
        log(
            f"[translate] at rest: E0 {state['at_rest']['retaining']['normal_force_kN_per_m']:.4g}"
            f" kN/m, K0 {state['at_rest']['retaining']['K']:.4f}; moving {n_move} steps of "
            f"dt {dt:.4g} s (stepper {dt_stepper:.4g} s)"
        )

    def moving(self):
        """The wall translates to its stop, a history row every steps_per_row steps."""
        O = _scene.O
        spec, state = self.spec, self.state
        progress = runtime.Progress("translate moving", log, max_silence_s=30.0)
        n_move, per_row = state["n_move"], state["steps_per_row"]
        while O.iter - state["move_start_iter"] < n_move:
            done = O.iter - state["move_start_iter"]
            _scene.run_steps(min(per_row, n_move - done))
            self.guard.check("moving")
            self.add_row("moving")
            done = O.iter - state["move_start_iter"]
            progress.update(
                done / n_move, f"step {O.iter} wall displacement {self.x0 - O.bodies[RETAINING].state.pos[0]:.4g} m"
            )
            if O.iter - state["stage_start_iter"] >= spec["max_steps"]:
                raise RunError(f"moving: reached max_steps = {spec['max_steps']}")
            if self.checkpointer.due(state) and done < n_move:
                state["wall_clock_s"], state["energy_cap"] = self.elapsed(), self.guard.energy_cap
                self.checkpointer.sync(state)
        O.bodies[RETAINING].state.vel = (0.0, 0.0, 0.0)
        state["end_of_motion"] = wall_summary(self.recorder.walls(), self.sample["gamma_kN_m3"], self.sample["H_m"])
        state["unbalanced"]["end_of_motion"] = _scene.U.unbalancedForce()
        self.phase_done("moving", n_move)
        state["phase"] = "relaxing"

    def relaxing(self):
        """The wall held at its stop until the fill is in equilibrium again."""
        O = _scene.O
        spec, state = self.spec, self.state
        progress = runtime.Progress("translate relaxing", log, max_silence_s=30.0)
        every = spec["check_every_steps"]
        rows_every = max(1, int(round(state["steps_per_row"] / every)))

        def relax_chunk(unbalanced):
            # counted from the relaxation's first step (in the state), so that a resumed run
            # records its rows where the uninterrupted run does
            if ((O.iter - state["relax_start_iter"]) // every) % rows_every == 0:
                self.add_row("relaxing")
            progress.update(
                min(1.0, spec["tolerance"] / max(unbalanced, 1e-300)), f"step {O.iter} unbalanced {unbalanced:.3g}"
            )

        steps, unbalanced = self.relax("relaxing", relax_chunk)
        state["unbalanced"]["relaxed"] = unbalanced
        self.add_row("relaxing")
        self.phase_done("relaxing", steps)
        state["phase"] = "done"

    def write_outputs(self):
        """profile.csv, history.csv, field.npz and, last, meta.json (the completion marker)."""
        walls = self.recorder.walls()
        relaxed = wall_summary(walls, self.sample["gamma_kN_m3"], self.sample["H_m"])
        wall_displacement = self.x0 - _scene.O.bodies[RETAINING].state.pos[0]
        runtime.atomic_write_text(
            self.out / "profile.csv", runtime.csv_text(analysis.PROFILE_COLUMNS, self.profile_rows(walls))
        )
        runtime.atomic_write_text(self.out / "history.csv", runtime.csv_text(self.recorder.header, self.state["rows"]))
        runtime.atomic_save_npz(self.out / "field.npz", **self.field_arrays(wall_displacement))
        meta = self.meta(relaxed, wall_displacement)
        runtime.atomic_write_json(self.out / "meta.json", meta)  # completion marker, last
        self.checkpointer.remove()
        log(
            f"[translate] done: wall moved {wall_displacement:.4g} m; force at rest "
            f"{self.state['at_rest']['retaining']['normal_force_kN_per_m']:.4g}, end of motion "
            f"{meta['wall_force_end_of_motion_kN_per_m']:.4g}, relaxed "
            f"{meta['wall_force_relaxed_kN_per_m']:.4g} kN/m; plateau "
            f"{'reached' if meta['plateau']['reached'] else 'not reached'}; "
            f"{runtime.format_duration(meta['timing']['wall_clock_s'])}"
        )

    def profile_rows(self, walls):
        edges = analysis.zone_edges_depth_m(self.sample["H_m"], self.spec["n_zones"])
        rows = []
        for name, _ in WALLS:
            zones = walls[name]
            for z in range(self.spec["n_zones"]):
                rows.append(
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
        return rows

    def field_arrays(self, wall_displacement):
        """Positions at the start of loading, displacements, radii, fixed flag and layer of every disc."""
        import numpy as np

        layers = self.layers
        bodies = _scene.discs()
        # the deposit's ids, also where the run re-created the discs: fields compare across runs
        deposit_id_of = self.state.get("deposit_id_of", {})
        ids = np.array([deposit_id_of.get(str(body.id), body.id) for body in bodies], dtype=np.int64)
        layer_by_id = dict(zip(layers["id"].tolist(), layers["layer"].tolist()))
        return {
            "id": ids,
            "position0": np.array([[body.state.refPos[0], body.state.refPos[1]] for body in bodies]),
            "displacement": np.array(
                [
                    [body.state.pos[0] - body.state.refPos[0], body.state.pos[1] - body.state.refPos[1]]
                    for body in bodies
                ]
            ),
            "radius": np.array([body.shape.radius for body in bodies]),
            "fixed": np.array([not body.dynamic for body in bodies]),
            "layer": np.array([layer_by_id.get(int(i), -1) for i in ids], dtype=np.int64),
            "wall_displacement": np.float64(wall_displacement),
        }

    def plateau(self):
        """The plateau test on the moving phase's history (columns by name)."""
        column = {name: index for index, name in enumerate(self.recorder.header)}
        moving = [row for row in self.state["rows"] if row[column["phase"]] == "moving"]
        return analysis.detect_plateau(
            [row[column["wall_displacement_m"]] for row in moving],
            [row[column["wall_force_kN_per_m"]] for row in moving],
            self.spec["displacement_m"],
            self.spec["plateau_window_fraction"],
            self.spec["plateau_rel_change"],
        )

    def timing(self):
        timing = {
            "wall_clock_s": self.elapsed(),
            "resumed": self.state["resumed"],
            **self.checkpointer.timing(),
            "phases": {},
        }
        for name in ("at_rest", "moving", "relaxing"):
            seconds = self.state["wall_clock"].get(name, 0.0)
            steps = self.state["steps"].get(name, 0)
            timing["phases"][name] = {
                "wall_clock_s": seconds,
                "particle_steps_per_s": self.n_particles * steps / seconds if seconds > 0 else None,
            }
        return timing

    def meta(self, relaxed, wall_displacement):
        spec, sample, state = self.spec, self.sample, self.state
        b, H = sample["b_m"], sample["H_m"]
        gamma, density = sample["gamma_kN_m3"], sample["density_kg_m3"]
        d_mean = sample["radius_min_m"] + sample["radius_max_m"]
        p_mid = gamma * H / 2.0
        # What the run held: its speed over the shear length its spec was chosen with.
        length = spec["shear_length_m"] if spec["shear_length_m"] is not None else b
        inertial = float(analysis.inertial_number(spec["wall_speed_m_s"], length, d_mean, density, p_mid))
        plateau = self.plateau()
        bodies = _scene.discs()
        return {
            "complete": True,
            "stage": "translate",
            "spec": spec,
            "inputs_hash": self.inputs_hash,
            "deposit": {
                "dir": str(Path(self.args.deposit).resolve()),
                "spec": sample["spec"],
                "spec_hash": sample["spec_hash"],
            },
            "seed": sample["seed"],
            "yade_version": _scene.yade_version(),
            "n_particles": self.n_particles,
            "n_fixed": int(sum(1 for body in bodies if not body.dynamic)),
            "gamma_kN_m3": gamma,
            "porosity": sample["porosity"],
            "density_kg_m3": density,
            "b_m": b,
            "H_m": H,
            "cushion_m": sample["cushion_m"],
            "contacts_at_load": state["contacts_at_load"],
            **{
                key: state[key]
                for key in ("shear_stiffness_restored_contacts", "discs_rebuilt_in_strips_m")
                if key in state
            },
            "dt_s": state["dt_s"],
            "dt_stepper_s": state["dt_stepper_s"],
            "steps": {**state["steps"], "total": _scene.O.iter - state["stage_start_iter"]},
            "steps_per_history_row": state["steps_per_row"],
            "unbalanced_force": state["unbalanced"],
            "wall_displacement_m": wall_displacement,
            "inertial_number": inertial,
            "inertial_number_definition": analysis.INERTIAL_NUMBER_DEFINITION,
            "inertial_number_inputs": {
                "gamma_dot_1_s": spec["wall_speed_m_s"] / length,
                "shear_length_m": length,
                "d_m": d_mean,
                "rho_kg_m3": density,
                "p_kPa": p_mid,
            },
            "speed_for_inertial_number_1e-3_m_s": float(
                analysis.speed_for_inertial_number(1e-3, length, d_mean, density, p_mid)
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
            "state_digest": _scene.state_digest(),
            "timing": self.timing(),
        }


def main(argv):
    run = Run(parse(argv))
    for phase in ("at_rest", "moving", "relaxing"):
        if run.state["phase"] == phase:
            getattr(run, phase)()
    run.write_outputs()


if __name__ == "__main__":
    _scene.main_wrapper(main)
