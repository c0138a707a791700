"""Benchmark (prints, not a test): where a DEM time step goes, and how long a step could be.

    /usr/bin/python3 benchmarks/bench_profile.py [--small-width M] [--large-width M]
        [--budget PS] [--repeat N] [--no-variants]

Issue 27 ("a seed at a third of the cost"), step "profile first": does a cheaper seed come from
fewer steps or from faster steps? With YADE's own timers (O.timingEnabled; each engine's
execTime and execCount) it profiles, at two scene sizes (the smoke deposit's geometry, 2 m of
fill with the smoke radii, about 280 discs at --small-width 0.8 m and about 2,300 at
--large-width 6.4 m; the large deposition is most of the run, 2-4 minutes of CPU on a 2-core
host, and the whole run takes 5-7 minutes):

- a frictionless layered deposition: workflow/yade/deposit.py's own main(), in this process,
  at the smoke level's tolerance (1e-2) without sync points;
- the frictional state of a wall run: the settled deposit with grain friction 0.5 and wall
  friction 1.0 set as translate.py sets them (_scene.set_friction), the time step frozen at the
  stepper's value and the retaining wall moving, for --budget particle-steps (an O.step() loop,
  as the scripts run it, without the recording); the two sizes run in turn --repeat times and
  the fastest of each is kept.

For each it prints every engine's share of the stage's wall-clock (the rest is Python: the
loop, the checks, layer generation), particle-steps per second (per wall-clock and per CPU
second; their ratio shows how much the shared host took away) and the cost per particle-step of
the large scene against the small one. Then the time-step lever: on each settled frictionless
packing, the dt GlobalStiffnessTimeStepper computes with the shear stiffness as configured and
with ks = 0 on the materials and every existing contact (a fresh stepper, evaluated once; the
same bound recomputed in Python from the formula of YADE's GlobalStiffnessTimeStepper.cpp, split
into its translational and rotational parts), each with and without the workflow's cap on dt
(_scene.contact_dt_cap_s). Then whether NewtonIntegrator damps gravity (dampGravity, and a single
disc's acceleration in free fall). Unless --no-variants, more small depositions measure what the
two levers do to the steps: at three seeds, ks = 1e-3 N/m on both materials (the stepper's ks
terms gone; frictionless contacts carry no shear force either way) against ks as configured; and
once, dampGravity off, stopped at twice the configured deposition's steps if it has not settled.
Nothing here changes the workflow: the variants patch this process only.

The header gives the date, the commit and this host's bare YADE loop (O.run(n, True) on the
small packing with friction set, the loop behind bench_dem.py's "bare O.run" figure), measured
before and after the profile: the host's pace changes within the hour, so carry the shares and
ratios over, not the seconds.
"""

from __future__ import annotations

import argparse
import contextlib
import datetime
import json
import math
import os
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

REPO = Path(__file__).resolve().parents[1]
YADE_DIR = REPO / "workflow" / "yade"
sys.path.insert(0, str(YADE_DIR))

import _scene  # noqa: E402  (pins one OpenMP thread, puts src/ on sys.path)
import deposit  # noqa: E402

from narrowbackfill.dem import analysis  # noqa: E402
from narrowbackfill.dem import spec as specmod  # noqa: E402

#: The engines build_engines() puts in O.engines, in order, with the names the tables print.
ENGINE_NAMES = {
    "ForceResetter": "ForceResetter",
    "InsertionSortCollider": "InsertionSortCollider",
    "InteractionLoop": "InteractionLoop (contacts)",
    "GlobalStiffnessTimeStepper": "GlobalStiffnessTimeStepper",
    "NewtonIntegrator": "NewtonIntegrator (motion)",
}
OUTSIDE = "outside the engines (Python)"
#: A wall run's friction: the grain friction of a fill near 27 deg, the config's wall friction.
MU_GRAINS, MU_WALLS = 0.5, 1.0
WALL_SPEED_M_S = 0.002  # bench_dem.py's default
DAMPING = 0.7  # every fidelity level's
#: GlobalStiffnessTimeStepper.cpp's factor: sqrt(2) (the critical step of a mass-spring is 2/omega)
SQRT_TWO_AS_CODED = 1.41044


@dataclass
class Stage:
    """One profiled stretch of steps: what ran, for how long, and where the time went."""

    stage: str  # "deposition" or "wall moving"
    size: str  # "small" or "large"
    discs: int
    steps: int
    particle_steps: float
    wall_s: float
    cpu_s: float
    engines: dict = field(default_factory=dict)  # name -> (seconds, executions)

    def shares(self) -> dict:
        """Each engine's share of the stage's wall-clock; the remainder is Python's."""
        shares = {name: seconds / self.wall_s for name, (seconds, _count) in self.engines.items()}
        shares[OUTSIDE] = max(0.0, 1.0 - sum(shares.values()))
        return shares

    @property
    def label(self) -> str:
        return f"{self.stage}, {self.size}"

    def cpu_ns_per_particle_step(self) -> float:
        return 1e9 * self.cpu_s / self.particle_steps


@dataclass
class Variant:
    """One deposition of the lever measurements; sample is None when it did not settle."""

    label: str
    seed: int
    sample: dict | None
    cpu_s: float
    failure: str = ""


# --- helpers -----------------------------------------------------------------------------


def git_commit() -> str:
    """The short commit, marked when tracked files have changes (a record must say so)."""
    commit = subprocess.run(
        ["git", "rev-parse", "--short", "HEAD"], cwd=REPO, capture_output=True, text=True, check=True
    ).stdout.strip()
    dirty = subprocess.run(
        ["git", "status", "--porcelain", "--untracked-files=no"], cwd=REPO, capture_output=True, text=True
    ).stdout.strip()
    return f"{commit} (+ uncommitted changes)" if dirty else commit


@contextlib.contextmanager
def quiet(log_path: Path):
    """Send this process's stderr (deposit.py's progress lines, YADE's C++ warnings) to a file;
    on an error, show the file before the traceback, so that a failure is not silent."""
    sys.stderr.flush()
    saved = os.dup(2)
    with open(log_path, "w") as log:
        os.dup2(log.fileno(), 2)
        try:
            yield
        except _scene.RunError:
            raise  # an expected end (a variant that does not settle): its message says why
        except BaseException:
            sys.stderr.flush()
            os.dup2(saved, 2)
            sys.stderr.write(log_path.read_text()[-4000:])
            raise
        finally:
            sys.stderr.flush()
            os.dup2(saved, 2)
            os.close(saved)


def engine_times() -> dict:
    """execTime (s) and execCount of every engine in O.engines, by the tables' names."""
    return {
        ENGINE_NAMES.get(type(e).__name__, type(e).__name__): (e.execTime / 1e9, e.execCount) for e in _scene.O.engines
    }


def reset_engine_timers() -> None:
    import yade.timing

    yade.timing.reset()


def deposit_spec(width_m: float, **overrides) -> dict:
    """The smoke deposit at another width, prepared as the workflow prepares every deposit:
    frictionless grains (mu_deposit 0), at the smoke level's tolerance and cloud fraction, and
    without sync points (a sync point reloads the scene, which would reset the engine timers)."""
    spec = json.loads((YADE_DIR / "smoke_deposit.json").read_text())
    spec.update(
        b_m=width_m,
        mu_deposit=0.0,
        tolerance=1e-2,
        cloud_solid_fraction=0.5,
        sync_every_particle_steps=1e13,
        max_steps=10**7,
    )
    spec.update(overrides)
    return spec


def particle_steps_present(sample: dict) -> float:
    """Particle-steps of a deposition counted with the discs present in each phase: the layers
    placed so far during a layer's settle (the cushion is part of the first layer), every disc
    left after the trim for the trim and the rescale."""
    total = 0.0
    for index, phase in enumerate(sample["phase_steps"]):
        if phase["phase"].startswith("layer"):
            present = sum(sample["layer_counts"][: index + 1])
        else:
            present = sample["n_particles"]
        total += phase["steps"] * present
    return total


@contextlib.contextmanager
def undamped_gravity():
    """Patch _scene.build_engines in this process so that NewtonIntegrator leaves gravity out of
    its damping (dampGravity False): the workflow's files are untouched."""
    original = _scene.build_engines

    def build(*args, **kwargs):
        original(*args, **kwargs)
        _scene.engine(_scene.W.NewtonIntegrator).dampGravity = False

    _scene.build_engines = build
    try:
        yield
    finally:
        _scene.build_engines = original


# --- the stages ----------------------------------------------------------------------------


def run_deposit(spec: dict, out: Path, size: str) -> tuple[Stage, dict]:
    """deposit.py's main() on spec, timed: the deposition exactly as the workflow runs it, with
    its checks and layer generation (which land outside the engines)."""
    out.mkdir(parents=True, exist_ok=True)
    spec_path = out.with_suffix(".json")
    spec_path.write_text(json.dumps(spec))
    _scene.O.timingEnabled = True  # survives the O.reset() in deposit.start_state
    wall, cpu = time.perf_counter(), time.process_time()
    with quiet(out.with_suffix(".log")):
        deposit.main(["--spec", str(spec_path), "--out", str(out)])
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    sample = json.loads((out / "sample.json").read_text())
    stage = Stage(
        "deposition",
        size,
        sample["n_particles"],
        sample["steps"],
        particle_steps_present(sample),
        wall,
        cpu,
        engine_times(),
    )
    return stage, sample


def load_with_friction(deposit_dir: Path, sample: dict) -> int:
    """A settled deposit as a wall run starts it: friction set on the materials and every contact,
    the run's damping, the stepper capped as translate.py caps it and run for a few updates, then
    frozen (the wall runs move at a frozen dt). Returns the number of discs."""
    O, W = _scene.O, _scene.W
    O.load(str(deposit_dir / "state.yade.gz"))
    particles, walls = _scene.material_ids()
    _scene.set_friction(particles, walls, MU_GRAINS, MU_WALLS)
    _scene.engine(W.NewtonIntegrator).damping = DAMPING
    stepper = _scene.engine(W.GlobalStiffnessTimeStepper)
    cap = _scene.contact_dt_cap_s(sample["spec"], sample["density_kg_m3"], sample["radius_min_m"])
    stepper.maxDt, stepper.defaultDt, stepper.dead = cap, 0.5 * cap, False
    _scene.run_steps(200)
    stepper.dead = True
    return len(_scene.discs())


def profile_frictional(deposit_dir: Path, sample: dict, budget: float, size: str) -> Stage:
    """The moving phase of a wall run without its recording: the retaining wall translating at a
    frozen dt, for about budget particle-steps in an O.step() loop (what translate.py runs)."""
    O = _scene.O
    discs = load_with_friction(deposit_dir, sample)
    O.bodies[_scene.RETAINING].state.vel = (-WALL_SPEED_M_S, 0.0, 0.0)
    steps = max(1000, int(budget / discs))
    O.timingEnabled = True
    reset_engine_timers()
    wall, cpu = time.perf_counter(), time.process_time()
    _scene.run_steps(steps)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    return Stage("wall moving", size, discs, steps, float(discs * steps), wall, cpu, engine_times())


def bare_loop_rate(deposit_dir: Path, sample: dict, particle_steps: float) -> float:
    """This host's YADE pace for scaling: particle-steps per second of O.run(n, True) on the small
    packing with friction set and dt frozen, timers off (bench_dem.py's bare loop)."""
    O = _scene.O
    discs = load_with_friction(deposit_dir, sample)
    O.timingEnabled = False
    steps = int(particle_steps / discs)
    start = time.perf_counter()
    O.run(steps, True)
    return discs * steps / (time.perf_counter() - start)


def deposit_variant(width_m: float, work: Path, label: str, seed: int, undamped: bool = False, **overrides) -> Variant:
    """A small deposition with the given spec overrides (and dampGravity off if undamped); a run
    that ends on max_steps is recorded with its message rather than stopping the benchmark."""
    out = work / "variants" / f"{label}_seed{seed}".replace(" ", "_").replace("/", "_").replace("=", "")
    spec = deposit_spec(width_m, seed=seed, **overrides)
    cpu = time.process_time()
    with undamped_gravity() if undamped else contextlib.nullcontext():
        try:
            _stage, sample = run_deposit(spec, out, "small")
        except _scene.RunError as error:
            return Variant(label, seed, None, time.process_time() - cpu, str(error))
    return Variant(label, seed, sample, time.process_time() - cpu)


# --- the time-step lever -------------------------------------------------------------------


def stepper_dt(safety: float) -> float:
    """The dt a fresh GlobalStiffnessTimeStepper computes from the present contacts, uncapped:
    the stepper alone in O.engines for one step (nothing moves; previousDt starts at the largest
    real, so its 5 % growth limit does not bind)."""
    O, W = _scene.O, _scene.W
    O.engines = [W.GlobalStiffnessTimeStepper(timestepSafetyCoefficient=safety, timeStepUpdateInterval=1)]
    O.step()
    return O.dt


def formula_bounds(safety: float) -> tuple[float, float]:
    """GlobalStiffnessTimeStepper's bound recomputed in Python from its source
    (computeStiffnesses, findTimeStepFromBody): per dynamic body, translational stiffness
    sum((kn - ks) n_a^2 + ks) on each axis a and rotational sum(ks r^2 (1 - n_a^2)) (no rolling
    stiffness: ViscElPhys has none), over the real contacts that carry a normal force; dt =
    sqrt(2) safety sqrt(min(m / max_a K_a, min_a I_a / R_a)). Returns the translational and the
    rotational bound apart (the stepper's dt is the smaller): which one governs says what ks costs."""
    O = _scene.O
    translational, rotational = {}, {}
    for inter in O.interactions:
        if not inter.isReal or inter.phys.normalForce.squaredNorm() == 0:
            continue
        normal, kn, ks = inter.geom.normal, inter.phys.kn, inter.phys.ks
        squares = [normal[a] ** 2 for a in range(3)]
        for body_id, radius in ((inter.id1, inter.geom.refR1), (inter.id2, inter.geom.refR2)):
            k = translational.setdefault(body_id, [0.0, 0.0, 0.0])
            r = rotational.setdefault(body_id, [0.0, 0.0, 0.0])
            for a in range(3):
                k[a] += (kn - ks) * squares[a] + ks
                r[a] += ks * (1.0 - squares[a]) * radius**2
    squared_translational, squared_rotational = math.inf, math.inf
    for body_id, k in translational.items():
        body = O.bodies[body_id]
        if not body.dynamic:
            continue
        squared_translational = min(squared_translational, body.state.mass / max(k))
        for a in range(3):
            if rotational[body_id][a] > 0:
                squared_rotational = min(squared_rotational, body.state.inertia[a] / rotational[body_id][a])
    factor = SQRT_TWO_AS_CODED * safety
    return factor * math.sqrt(squared_translational), factor * math.sqrt(squared_rotational)


def time_step_lever(deposit_dir: Path, sample: dict) -> dict:
    """On the settled frictionless deposit: the stepper's dt with ks as configured and with ks = 0
    on both materials and every existing contact (a measurement here only), each against the cap
    the workflow puts on dt. Frictionless contacts carry no shear force whatever ks (the ViscEl law
    scales the shear force to tan(phi) |Fn| = 0 every step), so in a frictionless stage ks only
    shortens the step."""
    O = _scene.O
    safety = sample["spec"]["dt_safety"]
    O.load(str(deposit_dir / "state.yade.gz"))
    cap = _scene.contact_dt_cap_s(sample["spec"], sample["density_kg_m3"], sample["radius_min_m"])
    result = {"cap": cap, "contacts": O.interactions.countReal()}
    result["configured"] = stepper_dt(safety)
    result["configured_parts"] = formula_bounds(safety)
    for material in O.materials:
        material.ks = 0.0
    for inter in O.interactions:
        if inter.isReal:
            inter.phys.ks = 0.0
    result["ks0"] = stepper_dt(safety)
    result["ks0_parts"] = formula_bounds(safety)
    return result


# --- gravity and damping -------------------------------------------------------------------


def free_fall_acceleration(damp_gravity: bool, steps: int = 200) -> float:
    """A single disc falling freely in the workflow's engines at damping 0.7: its mean
    acceleration as a fraction of g. Cundall's damping scales each acceleration component by
    (1 - damping) while it speeds the body up; with dampGravity (YADE's default) gravity is part
    of that acceleration (NewtonIntegrator::action, cundallDamp2nd), so a falling cloud falls at
    0.3 g."""
    O, W = _scene.O, _scene.W
    O.reset()
    spec = specmod.validate_deposit(deposit_spec(1.0))  # with the defaults filled in
    particles, walls = _scene.add_materials(spec, spec["density_nominal_kg_m3"], 0.0, 0.0)
    _scene.build_engines(particles, walls, 0.0, 0.0, DAMPING, spec["dt_safety"], 1e-4)
    _scene.engine(W.NewtonIntegrator).dampGravity = damp_gravity
    _scene.engine(W.GlobalStiffnessTimeStepper).dead = True
    disc = _scene.add_disc(0.0, 100.0, spec["radius_min_m"], particles, spec["density_nominal_kg_m3"])
    O.dt = 1e-4
    _scene.run_steps(steps)
    return -O.bodies[disc].state.vel[1] / (steps * O.dt) / analysis.G_M_S2


# --- printing ------------------------------------------------------------------------------


def print_stages(stages: list[Stage]) -> None:
    print(
        f"\n{'stage':<34}{'discs':>7}{'steps':>9}{'particle-steps':>16}{'wall s':>8}{'CPU/wall':>10}"
        f"{'ps per wall s':>15}{'ps per CPU s':>14}"
    )
    for stage in stages:
        print(
            f"{stage.label:<34}{stage.discs:>7}{stage.steps:>9}{stage.particle_steps:>16.3e}{stage.wall_s:>8.1f}"
            f"{stage.cpu_s / stage.wall_s:>10.2f}{stage.particle_steps / stage.wall_s:>15.3e}"
            f"{stage.particle_steps / stage.cpu_s:>14.3e}"
        )
    names = list(ENGINE_NAMES.values()) + [OUTSIDE]
    print("\nshare of each stage's wall-clock (engine execTime / stage wall-clock; executions per step)")
    print(f"{'engine':<32}" + "".join(f"{stage.label:>20}" for stage in stages))
    for name in names:
        cells = []
        for stage in stages:
            share = stage.shares().get(name, 0.0)
            count = stage.engines.get(name, (0.0, None))[1]
            per_step = f" ({count / stage.steps:.3f})" if count is not None else ""
            cells.append(f"{100 * share:6.1f} %{per_step:>9}")
        print(f"{name:<32}" + "".join(f"{cell:>20}" for cell in cells))


def print_scaling(pairs: list[tuple[Stage, Stage]]) -> None:
    """CPU cost per particle-step, the large scene against the small, per stage and per engine
    (engine ns per particle-step from execTime, which is wall-clock: shares of a busy host)."""
    print("\ncost per particle-step, large scene / small scene")
    for small, large in pairs:
        ratio = large.cpu_ns_per_particle_step() / small.cpu_ns_per_particle_step()
        print(
            f"  {small.stage}: {small.cpu_ns_per_particle_step():.0f} ns of CPU ({small.discs} discs) "
            f"-> {large.cpu_ns_per_particle_step():.0f} ns ({large.discs} discs): ratio {ratio:.2f}"
        )
        for name in ENGINE_NAMES.values():
            small_ns = 1e9 * small.engines[name][0] / small.particle_steps
            large_ns = 1e9 * large.engines[name][0] / large.particle_steps
            if small_ns > 1.0:
                print(f"      {name:<30}{small_ns:8.1f} -> {large_ns:8.1f} ns wall  ({large_ns / small_ns:.2f})")


def print_lever(label: str, lever: dict) -> None:
    cap = lever["cap"]
    configured, ks0 = lever["configured"], lever["ks0"]
    (trans, rot), (trans0, rot0) = lever["configured_parts"], lever["ks0_parts"]
    print(f"\n{label} ({lever['contacts']} contacts), settled, frictionless:")
    print(
        f"  dt with ks as configured  {configured:.4e} s   (formula: translational {trans:.4e}, rotational {rot:.4e})"
    )
    print(f"  dt with ks = 0            {ks0:.4e} s   (formula: translational {trans0:.4e}, rotational {rot0:.3g})")
    print(f"  ratio ks = 0 / configured {ks0 / configured:.3f} uncapped")
    print(
        f"  the workflow's cap {cap:.4e} s (contact_dt_cap_s): dt {min(configured, cap):.4e} -> {min(ks0, cap):.4e}, "
        f"ratio {min(ks0, cap) / min(configured, cap):.3f} capped"
    )


def print_variants(variants: list[Variant]) -> None:
    print(
        f"\n{'small deposition':<26}{'seed':>5}{'steps':>8}{'ps (present)':>14}{'final dt s':>12}"
        f"{'porosity':>10}{'CPU s':>7}"
    )
    for variant in variants:
        sample = variant.sample
        if sample is None:
            print(f"{variant.label:<26}{variant.seed:>5}  did not settle: {variant.failure}")
            continue
        print(
            f"{variant.label:<26}{variant.seed:>5}{sample['steps']:>8}{particle_steps_present(sample):>14.3e}"
            f"{sample['dt_s']:>12.4e}{sample['porosity']:>10.4f}{variant.cpu_s:>7.1f}"
        )
    by_seed = {}
    for variant in variants:
        if variant.sample is not None:
            by_seed.setdefault(variant.label, {})[variant.seed] = variant.sample
    base, other = by_seed.get("as configured", {}), by_seed.get("ks = 1e-3 N/m", {})
    seeds = sorted(set(base) & set(other))
    if seeds:
        steps = [other[seed]["steps"] / base[seed]["steps"] for seed in seeds]
        present = [particle_steps_present(other[seed]) / particle_steps_present(base[seed]) for seed in seeds]
        print(
            f"ks = 1e-3 N/m against as configured, seeds {seeds}: steps x {', '.join(f'{r:.3f}' for r in steps)} "
            f"(mean {sum(steps) / len(steps):.3f}); particle-steps x mean {sum(present) / len(present):.3f}"
        )


# --- main ----------------------------------------------------------------------------------


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--small-width", type=float, default=0.8, help="small scene's fill width b, m")
    parser.add_argument("--large-width", type=float, default=6.4, help="large scene's fill width b, m")
    parser.add_argument("--budget", type=float, default=2e7, help="particle-steps of each frictional stage")
    parser.add_argument("--repeat", type=int, default=2, help="runs of each frictional stage; the fastest is kept")
    parser.add_argument("--no-variants", action="store_true", help="skip the extra small depositions")
    args = parser.parse_args()
    work = Path(tempfile.mkdtemp(prefix="bench_profile_"))
    yade, O, W = _scene.import_yade()
    started = datetime.datetime.now().astimezone()

    def progress(message):
        print(f"[bench_profile] {message}", file=sys.stderr, flush=True)

    progress(f"small deposition (b = {args.small_width} m) in {work}")
    small_deposit, small_sample = run_deposit(deposit_spec(args.small_width), work / "small", "small")
    rate_before = bare_loop_rate(work / "small", small_sample, 5e6)
    progress(f"large deposition (b = {args.large_width} m)")
    large_deposit, large_sample = run_deposit(deposit_spec(args.large_width), work / "large", "large")
    progress("frictional stages")
    # interleaved and the fastest of each kept: the host's pace drifts, and the best of a few runs
    # side by side is the least disturbed comparison of the two sizes
    runs = {"small": [], "large": []}
    for _ in range(args.repeat):
        for size, sample in (("small", small_sample), ("large", large_sample)):
            runs[size].append(profile_frictional(work / size, sample, args.budget, size))
    small_wall, large_wall = (min(runs[size], key=lambda stage: stage.cpu_s) for size in ("small", "large"))
    progress("time-step lever")
    levers = [
        (f"small ({small_sample['n_particles']} discs)", time_step_lever(work / "small", small_sample)),
        (f"large ({large_sample['n_particles']} discs)", time_step_lever(work / "large", large_sample)),
    ]
    fall = {damp: free_fall_acceleration(damp) for damp in (True, False)}
    variants = []
    if not args.no_variants:
        progress("deposition variants")
        variants.append(Variant("as configured", 1, small_sample, small_deposit.cpu_s))
        for seed in (1, 2, 3):
            if seed > 1:
                variants.append(deposit_variant(args.small_width, work, "as configured", seed))
            variants.append(
                deposit_variant(args.small_width, work, "ks = 1e-3 N/m", seed, ks_particle_N_m=1e-3, ks_wall_N_m=1e-3)
            )
        variants.append(
            deposit_variant(
                args.small_width, work, "dampGravity off", 1, undamped=True, max_steps=2 * small_sample["steps"]
            )
        )
    rate_after = bare_loop_rate(work / "small", small_sample, 5e6)

    print(f"bench_profile.py  {started:%Y-%m-%d %H:%M %Z}  commit {git_commit()}  YADE {_scene.yade_version()}")
    print(
        f"host: bare O.run(n, True) {rate_before:.3e} particle-steps/s before the profile, {rate_after:.3e} after "
        f"({small_sample['n_particles']} discs, friction set); load average {os.getloadavg()[0]:.2f} at the end; "
        f"{os.cpu_count()} cores, one YADE thread"
    )
    print(
        f"scenes: smoke deposit geometry (H {small_sample['H_m']} m, cushion {small_sample['cushion_m']} m, "
        f"r {small_sample['radius_min_m']}-{small_sample['radius_max_m']} m, 3 layers, mu_deposit 0, tolerance 1e-2) "
        f"at b = {args.small_width} and {args.large_width} m; wall stage mu_s {MU_GRAINS}, mu_w {MU_WALLS}, "
        f"{WALL_SPEED_M_S} m/s, damping {DAMPING}"
    )
    print("deposition particle-steps count the discs present in each phase")
    print_stages([small_deposit, large_deposit, small_wall, large_wall])
    print_scaling([(small_deposit, large_deposit), (small_wall, large_wall)])
    print("\ntime-step lever: GlobalStiffnessTimeStepper's dt on the settled deposit, safety 0.8")
    for label, lever in levers:
        print_lever(label, lever)
    newton = W.NewtonIntegrator()
    print(
        f"\nNewtonIntegrator.dampGravity: present in YADE {_scene.yade_version()}, default {newton.dampGravity}; "
        f"build_engines leaves it at the default. A free-falling disc at damping {DAMPING}: "
        f"{fall[True]:.3f} g with dampGravity True, {fall[False]:.3f} g with it False"
    )
    if variants:
        print_variants(variants)
    print(f"\nfiles: {work}")


if __name__ == "__main__":
    main()
