"""2-D biaxial test of the wall scenes' disc material in a periodic cell (calibration stage).

    /usr/bin/python3 workflow/yade/biaxial.py --spec SAMPLE_SPEC.json --out DIR --compress-only
    /usr/bin/python3 workflow/yade/biaxial.py --spec SPEC.json --sample DIR --out DIR2
    /usr/bin/python3 workflow/yade/biaxial.py --spec SPEC.json --out DIR2

Phases: compression (loose periodic cloud, grain friction mu_deposit, isotropic
compression to confining_kPa by a dynamic cell), friction (friction raised to mu_s on the
material and on every existing contact, relaxed at the confining stress by a stiffness
servo), loading (axial true strain rate constant, lateral stress servo-controlled at
confining_kPa, to axial_strain_max). --compress-only runs the compression alone and writes
the compressed sample, DIR/state.yade.gz and, last, DIR/sample.json; --sample starts a test
from such a sample (the compression runs at mu_deposit, so the tests of every mu_s share
it); without either the test runs all three phases. A test writes DIR2/curve.csv and, last,
DIR2/meta.json (the completion marker). See workflow/yade/BIAXIAL.md for the method, the conventions and every
output key. Exit codes: 0 done, 2 refused spec, 3 run failed.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import _scene
from _scene import RunError, log

from narrowbackfill.dem import analysis, biaxial, runtime
from narrowbackfill.dem import spec as specmod

PARTICLES = "particles"
PHASES = ("compression", "friction", "loading")
#: A phase record's timing (meta.json keeps it under "timing", the rest of the record is deterministic).
PHASE_TIMING_KEYS = ("wall_clock_s", "particle_steps_per_s")
CURVE_COLUMNS = [
    "axial_strain",
    "volumetric_strain",
    "sigma_1_kPa",
    "sigma_3_kPa",
    "q_kPa",
    "p_kPa",
    "q_over_p",
    "step",
    "time_s",
    "lateral_strain",
    "porosity",
    "coordination_number",
    "unbalanced_force",
]
LATERAL_RATE_FACTOR = 20.0  # lateral servo strain-rate cap = factor x axial rate
LATERAL_RATE_MIN = 0.01  # 1/s, lower bound of that cap


def parse(argv):
    args = _scene.parse_args(
        argv,
        __doc__,
        "biaxial spec JSON",
        (
            "--compress-only",
            {"action": "store_true", "help": "run the compression only and save the sample (spec: a sample spec)"},
        ),
        ("--sample", {"help": "directory of a compressed sample to start the test from"}),
    )
    if args.compress_only and args.sample:
        log("biaxial.py: --compress-only and --sample exclude each other")
        raise SystemExit(2)
    return args


def load_sample(directory, spec):
    """sample.json of a compressed sample, checked against the test's spec."""
    sample = _scene.load_complete_sample(directory, "compressed sample")
    mismatch = biaxial.sample_mismatch(spec, sample["spec"])
    if mismatch:
        raise specmod.SpecError(f"sample {directory} was compressed for another test: {mismatch}")
    return sample


# --- scene ----------------------------------------------------------------------------


def disc_material(spec, radius_m, density_kg_m3):
    """A FrictMat of one disc whose Ip2_FrictMat_FrictMat_FrictPhys contacts have the wall
    scenes' series stiffnesses: E = kn / (2 R) makes 2 E1 R1 E2 R2 / (E1 R1 + E2 R2) = kn / 2
    for any radii, and poisson = ks / kn gives ks / 2 (Table 1 in series, as the wall scenes'
    ViscEl contacts).

    Not ViscElMat: in a periodic cell YADE 2023.02a's Law2_ScGeom_ViscElPhys_Basic adds the
    shift velocity of a contact across the cell boundary with the wrong sign, so every such
    contact slips spuriously as the cell deforms (measured: 640 N of shear without relative
    motion where Cundall-Strack builds 16 N; BIAXIAL.md). The wall scenes are not periodic,
    and there the two laws agree to 0.1 %."""
    W = _scene.W
    return _scene.O.materials.append(
        W.FrictMat(
            young=spec["kn_particle_N_m"] / (2.0 * radius_m),
            poisson=spec["ks_particle_N_m"] / spec["kn_particle_N_m"],
            frictionAngle=math.atan(spec["mu_deposit"]),
            density=density_kg_m3,
            label=PARTICLES,
        )
    )


def contact_functors():
    """(Ig2, Ip2, Law2) of the disc contacts: linear springs with Coulomb friction."""
    W = _scene.W
    return (W.Ig2_Sphere_Sphere_ScGeom(), W.Ip2_FrictMat_FrictMat_FrictPhys(), W.Law2_ScGeom_FrictPhys_CundallStrack())


def build(spec):
    """Periodic cell with a loose cloud (fixed seed) and the engines. Returns n discs."""
    O, W = _scene.O, _scene.W
    from yade._packSpheres import SpherePack
    from yade.minieigenHP import Matrix3

    r_min, r_max = spec["radius_min_m"], spec["radius_max_m"]
    n = biaxial.particle_count(spec)
    solid = n * math.pi * analysis.mean_square_radius_uniform(r_min, r_max)
    area = solid / spec["cloud_solid_fraction"]
    aspect = spec["height_m"] / spec["width_m"]
    for _attempt in range(20):
        w0 = math.sqrt(area / aspect)
        h0 = aspect * w0
        pack = SpherePack()
        placed = pack.makeCloud(
            (0.0, 0.0, 0.0),
            (w0, h0, 0.0),
            rMean=0.5 * (r_min + r_max),
            rRelFuzz=(r_max - r_min) / (r_max + r_min),
            num=n,
            periodic=True,
            seed=spec["seed"],
        )
        if placed == n:
            break
        area *= 1.25
    else:
        raise RunError(f"makeCloud placed {placed} of {n} discs")
    O.reset()
    O.periodic = True
    O.cell.hSize = Matrix3(w0, 0, 0, 0, h0, 0, 0, 0, 1.0)  # z: 1 m thickness
    rho = spec["density_kg_m3"]
    for centre, radius in pack:
        _scene.add_disc(centre[0], centre[1], radius, disc_material(spec, radius, rho), rho)
    geometry, physics, law = contact_functors()
    p_pa = spec["confining_kPa"] * 1000.0
    cap = _scene.contact_dt_cap_s(spec, spec["density_kg_m3"], spec["radius_min_m"], walls=False)
    O.engines = [
        W.ForceResetter(),
        W.InsertionSortCollider([W.Bo1_Sphere_Aabb()]),
        W.InteractionLoop([geometry], [physics], [law]),
        W.PeriTriaxController(
            dynCell=True,
            stressMask=0b011,
            goal=(-p_pa, -p_pa, 0.0),
            maxStrainRate=(spec["compression_strain_rate_1_s"], spec["compression_strain_rate_1_s"], 0.0),
            maxUnbalanced=spec["tolerance"],
            relStressTol=spec["stress_tolerance"],
            globUpdate=5,
            label="triax",
        ),
        W.GlobalStiffnessTimeStepper(
            timestepSafetyCoefficient=spec["dt_safety"], timeStepUpdateInterval=50, defaultDt=0.5 * cap, maxDt=cap
        ),
        W.NewtonIntegrator(damping=spec["damping"], gravity=(0.0, 0.0, 0.0)),
    ]
    O.dt = 0.5 * cap
    return n


def triax():
    return _scene.engine(_scene.W.PeriTriaxController)


def stepper():
    return _scene.engine(_scene.W.GlobalStiffnessTimeStepper)


def stresses_kPa():
    """(sigma_3, sigma_1) = (lateral xx, axial yy), compression positive, kPa; volume =
    cell area x 1 m."""
    O, U = _scene.O, _scene.U
    s = U.getStress(O.cell.volume)
    return -s[0, 0] / 1000.0, -s[1, 1] / 1000.0


def disc_area():
    return sum(math.pi * b.shape.radius**2 for b in _scene.discs())


def coordination():
    O = _scene.O
    return 2.0 * O.interactions.countReal() / max(len(_scene.discs()), 1)


def contact_stiffness_range():
    """Smallest and largest normal and shear stiffness (N/m) over the real contacts."""
    kn, ks = [], []
    for inter in _scene.O.interactions:
        if inter.isReal:
            kn.append(inter.phys.kn)
            ks.append(inter.phys.ks)
    return {"kn": [min(kn), max(kn)], "ks": [min(ks), max(ks)]}


def set_friction(mu):
    """Friction of every disc's material (new contacts) and of every existing contact."""
    for material in _scene.O.materials:
        material.frictionAngle = math.atan(mu)
    return _scene.set_contact_friction(lambda inter: mu)


# --- guard ----------------------------------------------------------------------------


class Guard:
    """Blow-up detector of the periodic cell: non-finite state or stresses, kinetic energy
    above the work the confining stress can do on the whole cell (p V at the phase start),
    stress above 1000 x the confining stress, or a cell side outside [0.05, 20] x its size
    at the phase start."""

    def __init__(self, p_kPa):
        self.p = p_kPa
        self.reset()

    def reset(self):
        O = _scene.O
        self.size0 = (O.cell.size[0], O.cell.size[1])
        self.energy_cap = max(self.p * 1000.0 * O.cell.volume, 1e-9)

    def check(self, where):
        O, U = _scene.O, _scene.U
        ke = U.kineticEnergy()
        s3, s1 = stresses_kPa()
        size = (O.cell.size[0], O.cell.size[1])
        step = O.iter
        if not all(math.isfinite(v) for v in (ke, s3, s1, *size)):
            raise RunError(
                f"blow-up at step {step} ({where}): non-finite state (kinetic "
                f"energy {ke!r} J/m, stresses {s1!r}, {s3!r} kPa, cell {size})"
            )
        if ke > self.energy_cap:
            raise RunError(
                f"blow-up at step {step} ({where}): kinetic energy {ke:.6g} J/m exceeds p V = {self.energy_cap:.6g} J/m"
            )
        if max(abs(s1), abs(s3)) > 1000.0 * self.p:
            raise RunError(
                f"blow-up at step {step} ({where}): stress {max(abs(s1), abs(s3)):.6g}"
                f" kPa exceeds 1000 x confining {self.p:g} kPa"
            )
        for axis, (now, start) in enumerate(zip(size, self.size0)):
            if not 0.05 * start <= now <= 20.0 * start:
                raise RunError(
                    f"blow-up at step {step} ({where}): cell side {axis} = {now:.6g} m left [0.05, 20] x {start:.6g} m"
                )


def lateral_rate_at_cap():
    """Whether the lateral servo's strain rate sits at its cap (it cannot follow the stress)."""
    tri = triax()
    return abs(tri.strainRate[0]) >= 0.999 * tri.maxStrainRate[0]


class Sigma3Record:
    """What the lateral servo held during loading: running statistics of the true sigma_3
    (Love-formula stress of the cell) sampled every sigma_3_sample_steps, kept in the
    checkpointed phase info (a plain dict) so that a resumed test goes on counting. A sample
    that deviates from the confining stress by more than the tolerance stops the test."""

    def __init__(self, record, target_kPa, tolerance):
        self.record, self.target, self.tolerance = record, target_kPa, tolerance

    @staticmethod
    def empty():
        return {
            "n": 0,
            "sum_rel": 0.0,
            "sum_abs_rel": 0.0,
            "sum_sq_rel": 0.0,
            "max_abs_rel": 0.0,
            "min_kPa": math.inf,
            "max_kPa": -math.inf,
            "at_cap": 0,
        }

    def sample(self, sigma_3_kPa, at_cap, step):
        rel = sigma_3_kPa / self.target - 1.0
        r = self.record
        r["n"] += 1
        r["sum_rel"] += rel
        r["sum_abs_rel"] += abs(rel)
        r["sum_sq_rel"] += rel * rel
        r["max_abs_rel"] = max(r["max_abs_rel"], abs(rel))
        r["min_kPa"] = min(r["min_kPa"], sigma_3_kPa)
        r["max_kPa"] = max(r["max_kPa"], sigma_3_kPa)
        r["at_cap"] += int(at_cap)
        if not abs(rel) <= self.tolerance:
            raise RunError(
                f"loading: sigma_3 = {sigma_3_kPa:.5g} kPa at step {step} deviates from the "
                f"confining stress {self.target:g} kPa by {rel:+.2%}, beyond sigma_3_tolerance "
                f"= {self.tolerance:g}: the lateral servo does not hold it (raise "
                f"lateral_servo_damping or lower the strain rate)"
            )

    def summary(self):
        r, n = self.record, max(self.record["n"], 1)
        return {
            "samples": r["n"],
            "mean_kPa": self.target * (1.0 + r["sum_rel"] / n),
            "mean_rel_deviation": r["sum_rel"] / n,
            "mean_abs_rel_deviation": r["sum_abs_rel"] / n,
            "rms_rel_deviation": math.sqrt(r["sum_sq_rel"] / n),
            "max_abs_rel_deviation": r["max_abs_rel"],
            "min_kPa": r["min_kPa"],
            "max_kPa": r["max_kPa"],
            "fraction_at_rate_cap": r["at_cap"] / n,
            "tolerance": self.tolerance,
            "definition": "true sigma_3 (Love formula, cell area x 1 m) every sigma_3_sample_steps "
            "steps of the loading, relative to confining_kPa",
        }


def step_n(n, where):
    try:
        _scene.run_steps(n)
    except RuntimeError as error:  # e.g. the periodic collider's minimum cell size
        raise RunError(f"YADE stopped at step {_scene.O.iter} ({where}): {error}") from None


# --- phases ---------------------------------------------------------------------------


def write_sample(out, spec, spec_hash, state, wall_clock_s, wall_clock_this_run_s):
    """The compressed sample: state.yade.gz, then sample.json (the completion marker)."""
    O = _scene.O
    record = state["phases"]["compression"]
    _scene.save_state_atomic(out / "state.yade.gz")
    sample = {
        "complete": True,
        "stage": "biaxial_sample",
        "spec": spec,
        "spec_hash": spec_hash,
        "seed": spec["seed"],
        "confining_kPa": spec["confining_kPa"],
        "yade_version": _scene.yade_version(),
        "n_particles": state["n_particles"],
        "disc_area_m2": state["disc_area_m2"],
        "steps": O.iter,
        "compression": record,
        "porosity": record["porosity"],
        "cell_m": record["cell_m"],
        "state_digest": _scene.state_digest(),
        "timing": {
            "wall_clock_s": wall_clock_s,
            "particle_steps_per_s": state["n_particles"] * O.iter / max(wall_clock_s, 1e-9),
            "resumed": state["resumed"],
            "total_wall_clock_s_this_run": wall_clock_this_run_s,
        },
    }
    runtime.atomic_write_json(out / "sample.json", sample)
    log(
        f"[biaxial] sample done: {state['n_particles']} discs at {spec['confining_kPa']:g} kPa, "
        f"porosity {record['porosity']:.4f}, {O.iter} steps, {runtime.format_duration(wall_clock_s)}"
    )


def equilibrate(spec, state, guard, checkpointer, progress, label, elapsed):
    """Run until both axis stresses are within stress_tolerance of the confining stress
    and unbalancedForce() <= tolerance (at least two checks)."""
    O, U = _scene.O, _scene.U
    every, p = spec["check_every_steps"], spec["confining_kPa"]
    info = state["phase_info"]
    info.setdefault("start_iter", O.iter)
    while True:
        step_n(every, label)
        guard.check(label)
        if O.iter >= spec["max_steps"]:
            raise RunError(
                f"{label}: reached max_steps = {spec['max_steps']} before "
                f"equilibrium (stresses {stresses_kPa()} kPa, unbalanced "
                f"{U.unbalancedForce():.3g})"
            )
        s3, s1 = stresses_kPa()
        info["max_mean_stress_kPa"] = max(info.get("max_mean_stress_kPa", 0.0), 0.5 * (s1 + s3))
        unbalanced = U.unbalancedForce()
        error = max(abs(s3 / p - 1.0), abs(s1 / p - 1.0))
        # progress: half for the mean stress reaching p, half for the force balance
        fraction = 0.5 * min(max(0.5 * (s1 + s3) / p, 0.0), 1.0)
        if math.isfinite(unbalanced):
            fraction += 0.5 * min(1.0, spec["tolerance"] / max(unbalanced, 1e-300))
        progress.update(
            min(fraction, 0.99),
            f"{label} step {O.iter} dt {O.dt:.3g}s sigma {s1:.4g}/{s3:.4g} kPa unbalanced {unbalanced:.3g}",
        )
        if (
            O.iter - info["start_iter"] >= 2 * every
            and error <= spec["stress_tolerance"]
            and unbalanced <= spec["tolerance"]
        ):
            return O.iter - info["start_iter"], unbalanced, error
        if checkpointer.due(state):
            state["wall_clock_s"] = elapsed()
            checkpointer.sync(state)


def curve_row(state, step0, time0):
    O, U = _scene.O, _scene.U
    ref = state["ref"]
    s3, s1 = stresses_kPa()
    q, p = 0.5 * (s1 - s3), 0.5 * (s1 + s3)
    return [
        1.0 - O.cell.size[1] / ref["height_m"],
        1.0 - O.cell.volume / ref["volume_m3"],
        s1,
        s3,
        q,
        p,
        q / p if p > 0 else float("nan"),
        O.iter - step0,
        O.time - time0,
        1.0 - O.cell.size[0] / ref["width_m"],
        1.0 - state["disc_area_m2"] / (O.cell.size[0] * O.cell.size[1]),
        coordination(),
        U.unbalancedForce(),
    ]


def row_targets(spec, rate, dt):
    """Loading steps (from its start) of rows 1..output_points: the true strain rate is
    constant, so engineering strain e is reached at -ln(1 - e) / (rate dt) steps."""
    n_out = spec["output_points"]
    e_max = spec["axial_strain_max"]
    return [max(1, int(round(-math.log(1.0 - e_max * k / n_out) / (rate * dt)))) for k in range(1, n_out + 1)]


COLUMN = {name: index for index, name in enumerate(CURVE_COLUMNS)}


def curve_columns(rows):
    """The curve rows so far as the columns biaxial.peak_passed reads."""
    return {name: [row[COLUMN[name]] for row in rows] for name in ("axial_strain", "q_kPa", "p_kPa")}


def residual_text(residual):
    if not residual.get("measured", True):
        return "residual not measured (ended after the peak)"
    return f"residual q/p {residual['q_over_p']:.4f} (phi {residual['phi_deg']:.2f} deg)"


def sigma_3_of_rows(sigma_3_kPa, p_kPa):
    """What the curve rows after the start row say of the lateral stress (kPa)."""
    import numpy as np

    return {
        "mean": float(np.mean(sigma_3_kPa)),
        "min": float(np.min(sigma_3_kPa)),
        "max": float(np.max(sigma_3_kPa)),
        "max_rel_deviation": float(np.max(np.abs(sigma_3_kPa / p_kPa - 1))),
        "of": "the curve rows after the start row",
    }


class Test:
    """One biaxial job: a compression to a sample (--compress-only), or a test from a sample or a
    cloud. self.state is the checkpointed state; each phase of PHASES runs once, in order."""

    def __init__(self, args):
        self.args = args
        raw = specmod.load_json(args.spec)
        self.spec = biaxial.validate_biaxial_sample(raw) if args.compress_only else biaxial.validate_biaxial(raw)
        self.sample = load_sample(args.sample, self.spec) if args.sample else None
        self.phases_run = PHASES[:1] if args.compress_only else PHASES
        self.out = Path(args.out)
        self.out.mkdir(parents=True, exist_ok=True)
        markers = ("sample.json", "state.yade.gz") if args.compress_only else ("meta.json", "curve.csv")
        for name in markers:
            if (self.out / name).exists():
                (self.out / name).unlink()  # an old completion marker must not survive a rerun
        _scene.import_yade()
        self.wall_start = time.time()
        self.spec_hash = specmod.spec_hash(self.spec)
        run_hash = (
            specmod.spec_hash({"spec": self.spec, "sample_spec_hash": self.sample["spec_hash"]})
            if self.sample
            else self.spec_hash
        )
        self.checkpointer = _scene.Checkpointer(self.out, self.spec["sync_every_particle_steps"], run_hash)
        self.p = self.spec["confining_kPa"]
        self.rate = None if args.compress_only else biaxial.strain_rate_of(self.spec)
        self.state = self.checkpointer.load()
        if self.state is None and self.sample is not None:
            self.state = self.start_from_sample()
        elif self.state is None:
            self.state = self.start_from_cloud()
        else:
            self.state["resumed"] += 1
            self.state.setdefault("first_iter", 0)
        self.run_start, self.clock_base = time.time(), self.state["wall_clock_s"]
        self.guard = Guard(self.p)

    def start_from_sample(self):
        O = _scene.O
        O.load(str(Path(self.args.sample) / "state.yade.gz"))
        state = {
            "phase": 1,
            "phase_info": {},
            "phases": {"compression": self.sample["compression"]},
            "rows": [],
            "resumed": 0,
            "wall_clock_s": 0.0,
            "first_iter": O.iter,
            "n_particles": self.sample["n_particles"],
            "disc_area_m2": self.sample["disc_area_m2"],
        }
        log(
            f"[biaxial] started from the compressed sample {self.args.sample} "
            f"({state['n_particles']} discs, step {O.iter})"
        )
        return state

    def start_from_cloud(self):
        O = _scene.O
        n = build(self.spec)
        _scene.fix_tags(self.spec_hash[:16])
        log(
            f"[biaxial] {n} discs in a periodic cell {O.cell.size[0]:.4g} x "
            f"{O.cell.size[1]:.4g} x 1 m (loose cloud, solid fraction "
            f"{self.spec['cloud_solid_fraction']:g})"
        )
        return {
            "phase": 0,
            "phase_info": {},
            "phases": {},
            "rows": [],
            "resumed": 0,
            "wall_clock_s": 0.0,
            "first_iter": 0,
            "n_particles": n,
            "disc_area_m2": disc_area(),
        }

    def elapsed(self):
        return self.clock_base + (time.time() - self.run_start)

    def run_phases(self):
        state = self.state
        while state["phase"] < len(self.phases_run):
            phase = PHASES[state["phase"]]
            info = state["phase_info"]
            progress = runtime.Progress(phase, log, step_fraction=0.05, max_silence_s=30.0)
            if not info:
                self.begin(phase, info)
            else:  # resumed inside this phase
                self.guard.size0, self.guard.energy_cap = tuple(info["guard_size0"]), info["guard_cap"]
            if phase in ("compression", "friction"):
                record = self.equilibrium(phase, info, progress)
            else:
                record = self.loading(info, progress)
            clock = self.elapsed() - info["start_clock"]
            record["wall_clock_s"] = clock
            record["particle_steps_per_s"] = state["n_particles"] * record["steps"] / max(clock, 1e-9)
            state["phases"][phase] = record
            log(f"[biaxial] {phase} done: {record['steps']} steps, {runtime.format_duration(clock)}")
            state["phase"] += 1
            state["phase_info"] = {}

    def begin(self, phase, info):
        """What a phase does once, before its steps: the friction change, or the loading servo."""
        info.update({"start_iter": _scene.O.iter, "start_clock": self.elapsed()})
        self.guard.reset()
        info["guard_size0"], info["guard_cap"] = list(self.guard.size0), self.guard.energy_cap
        if phase == "friction":
            self.begin_friction(info)
        elif phase == "loading":
            self.begin_loading(info)

    def begin_friction(self, info):
        spec = self.spec
        changed = set_friction(spec["mu_s"])
        if changed == 0:
            raise RunError("friction: no contact after compression")
        # the dynamic cell (as in compression) relaxes the new contact forces
        info["contacts_updated"] = changed
        info["contact_stiffness_N_m"] = contact_stiffness_range()
        log(f"[biaxial] friction {spec['mu_deposit']:g} -> {spec['mu_s']:g} on the material and {changed} contacts")

    def begin_loading(self, info):
        O, spec, state, rate = _scene.O, self.spec, self.state, self.rate
        tri = triax()
        tri.dynCell = False  # static-cell servo: the dynamic cell oscillates at mu_s
        step = stepper()
        step.dead = True  # dt frozen: rows fall on exact step counts
        dt = O.dt
        state["ref"] = {"width_m": O.cell.size[0], "height_m": O.cell.size[1], "volume_m3": O.cell.volume}
        strain_y0 = math.log(O.cell.trsf[1, 1])
        tri.stressMask = 0b001
        tri.goal = (
            -self.p * 1000.0,
            strain_y0 + math.log(1.0 - spec["axial_strain_max"]) - 0.05,
            0.0,
        )  # beyond the end: constant rate; stop by steps
        tri.maxStrainRate = (max(LATERAL_RATE_FACTOR * rate, LATERAL_RATE_MIN), rate, 0.0)
        tri.growDamping = spec["lateral_servo_damping"]
        tri.globUpdate = spec["lateral_servo_update_steps"]
        info.update(
            {
                "dt_s": dt,
                "targets": row_targets(spec, rate, dt),
                "next": 0,
                "start_time": O.time,
                "sigma_3": Sigma3Record.empty(),
            }
        )
        state["rows"] = [curve_row(state, O.iter, O.time)]
        log(
            f"[biaxial] loading: axial true strain rate {rate:.4g} 1/s, dt {dt:.4g} s "
            f"(frozen), {info['targets'][-1]} steps to axial strain "
            f"{spec['axial_strain_max']:g}"
        )

    def equilibrium(self, phase, info, progress):
        """Compression or friction change: steps to equilibrium, and the state reached."""
        O, state = _scene.O, self.state
        steps, unbalanced, error = equilibrate(
            self.spec, state, self.guard, self.checkpointer, progress, phase, self.elapsed
        )
        record = {
            "steps": steps,
            "dt_s": O.dt,
            "unbalanced_force": unbalanced,
            "stress_error": error,
            "porosity": 1.0 - state["disc_area_m2"] / (O.cell.size[0] * O.cell.size[1]),
            "coordination_number": coordination(),
            "cell_m": [O.cell.size[0], O.cell.size[1]],
            "max_mean_stress_kPa": info["max_mean_stress_kPa"],
        }
        if phase == "friction":
            record["contacts_updated"] = info["contacts_updated"]
            record["contact_stiffness_N_m"] = info["contact_stiffness_N_m"]
        return record

    def loading(self, info, progress):
        """Axial compression at the frozen rate to axial_strain_max: a curve row at each target
        step, sigma_3 sampled every sigma_3_sample_steps, checks every check_every_steps."""
        O, spec, state = _scene.O, self.spec, self.state
        targets, every = info["targets"], spec["check_every_steps"]
        start = info["start_iter"]
        # the last check's step is in the state, so that a resumed test checks (and syncs) at the
        # steps the uninterrupted one does
        info.setdefault("last_check_iter", O.iter)
        sample_every = spec["sigma_3_sample_steps"]
        sigma_3 = Sigma3Record(info["sigma_3"], self.p, spec["sigma_3_tolerance"])
        info.setdefault("ended_after_peak", False)
        while info["next"] < len(targets) and not info["ended_after_peak"]:
            done = O.iter - start
            chunk = min(
                every - (O.iter - info["last_check_iter"]),
                targets[info["next"]] - done,
                sample_every - done % sample_every,
            )
            step_n(max(chunk, 0), "loading")
            if (O.iter - start) % sample_every == 0:
                sigma_3.sample(stresses_kPa()[0], lateral_rate_at_cap(), O.iter)
            new_row = False
            while info["next"] < len(targets) and O.iter - start >= targets[info["next"]]:
                state["rows"].append(curve_row(state, start, info["start_time"]))
                info["next"] += 1
                new_row = True
            if new_row and biaxial.peak_passed(
                curve_columns(state["rows"]), spec["peak_hold_strain"], spec["peak_drop"]
            ):
                info["ended_after_peak"] = True
                log(
                    f"[biaxial] loading ends after the peak: axial strain "
                    f"{state['rows'][-1][COLUMN['axial_strain']]:.4f} lies {spec['peak_hold_strain']:g} "
                    f"beyond it (peak_hold_strain), q/p {spec['peak_drop']:g} below it (peak_drop)"
                )
            if O.iter - info["last_check_iter"] >= every or info["next"] == len(targets) or info["ended_after_peak"]:
                info["last_check_iter"] = O.iter
                self.guard.check("loading")
                if O.iter >= spec["max_steps"]:
                    raise RunError(
                        f"loading: reached max_steps = {spec['max_steps']} at "
                        f"axial strain {1 - O.cell.size[1] / state['ref']['height_m']:.4g}"
                    )
                row = state["rows"][-1]
                progress.update(
                    (O.iter - start) / targets[-1],
                    f"step {O.iter} axial strain {row[COLUMN['axial_strain']]:.4f} "
                    f"q/p {row[COLUMN['q_over_p']]:.3f} sigma_3 {row[COLUMN['sigma_3_kPa']]:.4g} kPa",
                )
                if self.checkpointer.due(state):
                    state["wall_clock_s"] = self.elapsed()
                    self.checkpointer.sync(state)
        return {
            "steps": O.iter - start,
            "dt_s": info["dt_s"],
            "unbalanced_force": _scene.U.unbalancedForce(),
            "sigma_3": sigma_3.summary(),
            "ended_after_peak": info["ended_after_peak"],
            "axial_strain_end": state["rows"][-1][COLUMN["axial_strain"]],
        }

    def write_sample(self):
        write_sample(self.out, self.spec, self.spec_hash, self.state, self.elapsed(), time.time() - self.wall_start)
        self.checkpointer.remove()

    def write_test(self):
        """curve.csv and, last, meta.json (the completion marker)."""
        import numpy as np

        rows = self.state["rows"]
        columns = {name: np.array([r[i] for r in rows], dtype=float) for i, name in enumerate(CURVE_COLUMNS)}
        summary = biaxial.curve_summary(
            columns,
            self.spec["axial_strain_max"],
            self.spec["residual_from_fraction"],
            ended_after_peak=self.state["phases"]["loading"]["ended_after_peak"],
        )
        meta = self.meta(columns, summary)
        runtime.atomic_write_text(self.out / "curve.csv", runtime.csv_text(CURVE_COLUMNS, rows))
        runtime.atomic_write_json(self.out / "meta.json", meta)  # completion marker, last
        self.checkpointer.remove()
        pk, rs = summary["peak"], summary["residual"]
        log(
            f"[biaxial] done: {self.state['n_particles']} discs, mu_s {self.spec['mu_s']:g}, p {self.p:g} kPa: "
            f"peak q/p {pk['q_over_p']:.4f} (phi {pk['phi_deg']:.2f} deg at axial strain "
            f"{pk['axial_strain']:.4f}), {residual_text(rs)}, {meta['steps']['total']} steps, "
            f"{runtime.format_duration(meta['timing']['wall_clock_s'])}"
        )

    def timing(self, steps_total):
        """meta.json's timing (the only fields that vary between runs of a spec)."""
        state, wall_clock = self.state, self.elapsed()
        return {
            "wall_clock_s": wall_clock,
            "particle_steps_per_s": state["n_particles"] * (steps_total - state["first_iter"]) / max(wall_clock, 1e-9),
            "resumed": state["resumed"],
            **self.checkpointer.timing(),
            "phases": {k: {key: state["phases"][k][key] for key in PHASE_TIMING_KEYS} for k in PHASES},
            "total_wall_clock_s_this_run": time.time() - self.wall_start,
        }

    def meta(self, columns, summary):
        spec, state, sample, p, rate = self.spec, self.state, self.sample, self.p, self.rate
        steps_total = _scene.O.iter
        phases = state["phases"]
        d = spec["radius_min_m"] + spec["radius_max_m"]
        meta = {
            "complete": True,
            "stage": "biaxial",
            "spec": spec,
            "spec_hash": self.spec_hash,
            "seed": spec["seed"],
            "mu_s": spec["mu_s"],
            "confining_kPa": p,
            "yade_version": _scene.yade_version(),
            "method": "periodic cell (PeriTriaxController, z size 1 m): dynamic cell for the "
            "isotropic compression and the relaxation after the friction change, "
            "static-cell servo on the lateral stress during loading (stress from the "
            "contacts every lateral_servo_update_steps, growDamping lateral_servo_damping; "
            "what it held: sigma_3_held)",
            "n_particles": state["n_particles"],
            "disc_area_m2": state["disc_area_m2"],
            "cell_after_compression_m": phases["compression"]["cell_m"],
            "cell_at_loading_start_m": [state["ref"]["width_m"], state["ref"]["height_m"]],
            "porosity_after_compression": phases["compression"]["porosity"],
            "porosity_at_loading_start": phases["friction"]["porosity"],
            "porosity_final": float(columns["porosity"][-1]),
            "coordination_number_at_loading_start": phases["friction"]["coordination_number"],
            "contacts_updated_at_friction_change": phases["friction"]["contacts_updated"],
            "contact_law": "Law2_ScGeom_FrictPhys_CundallStrack, one FrictMat per disc (E = kn / 2R, "
            "poisson = ks / kn: Table 1 in series)",
            "contact_stiffness_N_m": phases["friction"]["contact_stiffness_N_m"],
            "density_kg_m3": spec["density_kg_m3"],
            "dt_s": phases["loading"]["dt_s"],
            "strain_rate_1_s": rate,
            "inertial_number": biaxial.inertial_number(rate, d, spec["density_kg_m3"], p),
            "inertial_number_definition": biaxial.INERTIAL_NUMBER_DEFINITION,
            "steps": {
                **{k: phases[k]["steps"] for k in PHASES},
                "total": steps_total,
                "this_job": steps_total - state["first_iter"],
            },
            # a copy without the timing, so the state's phases keep theirs
            "phases": {k: {key: v for key, v in phases[k].items() if key not in PHASE_TIMING_KEYS} for k in PHASES},
            "sample": (
                {
                    "dir": str(Path(self.args.sample).resolve()),
                    "spec_hash": sample["spec_hash"],
                    "steps": sample["steps"],
                }
                if sample
                else None
            ),
            "sigma_3_during_loading_kPa": sigma_3_of_rows(columns["sigma_3_kPa"][1:], p),
            "sigma_3_held": phases["loading"]["sigma_3"],
            "peak": summary["peak"],
            "residual": summary["residual"],
            "final": {
                "axial_strain": float(columns["axial_strain"][-1]),
                "volumetric_strain": float(columns["volumetric_strain"][-1]),
                "q_over_p": float(columns["q_over_p"][-1]),
            },
            "conventions": "compression positive; sigma_1 axial (y, strain-controlled), sigma_3 "
            "lateral (x, servo); stresses = Love-formula stress of the periodic "
            "cell with volume = cell area x 1 m, kPa; q = (s1 - s3)/2, p = "
            "(s1 + s3)/2; axial_strain = 1 - Ly/Ly0, volumetric_strain = 1 - V/V0 "
            "(dilation negative), from the start of loading",
            "curve_columns": CURVE_COLUMNS,
            "timing": self.timing(steps_total),
        }
        return meta


def main(argv):
    test = Test(parse(argv))
    test.run_phases()
    if test.args.compress_only:
        test.write_sample()
    else:
        test.write_test()


if __name__ == "__main__":
    _scene.main_wrapper(main)
