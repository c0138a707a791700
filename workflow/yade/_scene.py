"""YADE-side helpers shared by deposit.py and translate.py (run by Debian's /usr/bin/python3).

Importing this module pins OpenMP to one thread (determinism) and puts the repository's
src/ on sys.path; YADE itself is imported by import_yade(), after the spec was validated.
Bodies 0, 1, 2 are the bottom wall (y = 0), the retaining wall (x = 0, moves to -x) and
the stable wall (x = b); discs follow. The plane of the model is x (horizontal) - y
(vertical, up); discs are 1 m thick in z.
"""

from __future__ import annotations

import argparse
import glob
import json
import math
import os
import sys
import time
from pathlib import Path

os.environ["OMP_NUM_THREADS"] = "1"  # before YADE/OpenMP load: single thread, bit-repeatable

REPO = Path(__file__).resolve().parents[2]
if str(REPO / "src") not in sys.path:
    sys.path.insert(0, str(REPO / "src"))

from narrowbackfill.dem import analysis, runtime  # noqa: E402

YADE_PY = "/usr/lib/x86_64-linux-gnu/yade-double/py"
BOTTOM, RETAINING, STABLE = 0, 1, 2
PARTICLE_MATERIAL, WALL_MATERIAL = "particles", "walls"

yade = None
O = None
W = None  # yade.wrapper
U = None  # yade.utils


def parse_args(argv, doc: str, spec_help: str, *options):
    """The command line every YADE script shares: --spec (what spec_help says), --out, and each
    (flag, argparse keyword arguments) of options."""
    parser = argparse.ArgumentParser(description=doc.splitlines()[0])
    parser.add_argument("--spec", required=True, help=spec_help)
    parser.add_argument("--out", required=True, help="output directory")
    for flag, keywords in options:
        parser.add_argument(flag, **keywords)
    return parser.parse_args(argv)


def load_complete_sample(directory, what: str, files=("state.yade.gz",)) -> dict:
    """sample.json of a finished deposit or compressed sample: refused (SpecError naming what,
    the folder and what is missing) while it is absent, not marked complete, or without files."""
    from narrowbackfill.dem.spec import SpecError

    path = Path(directory) / "sample.json"
    if not path.exists():
        raise SpecError(f"{what} {directory}: no sample.json (not finished)")
    sample = json.loads(path.read_text())
    if not sample.get("complete"):
        raise SpecError(f"{what} {directory}: sample.json is not marked complete")
    for name in files:
        if not (Path(directory) / name).exists():
            raise SpecError(f"{what} {directory}: {name} missing")
    return sample


class RunError(RuntimeError):
    """A run that cannot go on (blow-up, step cap, bad input files); exits non-zero."""


def log(message: str) -> None:
    print(message, file=sys.stderr, flush=True)


def import_yade():
    """Import YADE as a module (no launcher: no TCP servers). Returns (yade, O, wrapper)."""
    global yade, O, W, U
    if yade is None:
        sys.path.insert(0, YADE_PY)
        stdout = sys.stdout
        sys.stdout = sys.stderr  # YADE prints its banner on import
        try:
            import yade as _yade
            from yade import utils as _utils
            from yade import wrapper as _wrapper
        finally:
            sys.stdout = stdout
        yade, O, W, U = _yade, _yade.O, _wrapper, _utils
        if O.numThreads != 1:
            raise RunError(f"YADE runs {O.numThreads} threads; expected 1 (OMP_NUM_THREADS=1)")
    return yade, O, W


def yade_version() -> str:
    import yade.config as config

    return str(config.version)


# --- scene construction ---------------------------------------------------------------


def add_materials(spec, density_kg_m3, mu_particles, mu_walls):
    """The discs' and the walls' ViscElMat materials (stiffness in N/m, no viscosity). Returns
    their ids."""
    pmat = _add_elastic_material(
        spec["kn_particle_N_m"], spec["ks_particle_N_m"], mu_particles, density_kg_m3, PARTICLE_MATERIAL
    )
    wmat = _add_elastic_material(spec["kn_wall_N_m"], spec["ks_wall_N_m"], mu_walls, density_kg_m3, WALL_MATERIAL)
    return pmat, wmat


def deposition_stiffness(spec):
    """The spec with the deposition's shear stiffness on both materials: ks_while_frictionless_N_m
    where the spec sets it (a frictionless deposition: the shear springs carry no force, the time
    step no longer sees them), else the spec as it is."""
    ks = spec.get("ks_while_frictionless_N_m")
    return spec if ks is None else {**spec, "ks_particle_N_m": ks, "ks_wall_N_m": ks}


def restore_shear_stiffness(pmat, wmat, deposit_spec):
    """After a deposition with ks_while_frictionless_N_m: the configured ks on both materials (new
    contacts) and on every existing contact, as Ip2_ViscElMat_ViscElMat_ViscElPhys would have
    given it (springs in series: 1 / (1 / ks1 + 1 / ks2), the same operations). The time stepper
    recomputes dt at the first step (a loaded stepper has not computed yet) and takes the smaller
    value at once. Returns the number of contacts set; 0 when the deposit kept ks as configured."""
    if deposit_spec.get("ks_while_frictionless_N_m") is None:
        return 0
    ks = {pmat: deposit_spec["ks_particle_N_m"], wmat: deposit_spec["ks_wall_N_m"]}
    for material, value in ks.items():
        O.materials[material].ks = value
    material_of = {body.id: body.material.id for body in O.bodies}
    changed = 0
    for inter in O.interactions:
        if inter.isReal:
            first, second = ks[material_of[inter.id1]], ks[material_of[inter.id2]]
            inter.phys.ks = 1.0 / (1.0 / first + 1.0 / second)
            changed += 1
    return changed


def _add_elastic_material(kn_N_m, ks_N_m, mu, density_kg_m3, label):
    return O.materials.append(
        W.ViscElMat(
            kn=kn_N_m, ks=ks_N_m, cn=0.0, cs=0.0, frictionAngle=math.atan(mu), density=density_kg_m3, label=label
        )
    )


def material_ids():
    ids = {m.label: m.id for m in O.materials}
    return ids[PARTICLE_MATERIAL], ids[WALL_MATERIAL]


def friction_matchmaker(pmat, wmat, mu_particles, mu_walls):
    """Friction angle (rad) of new contacts by material pair: grain-grain mu_particles,
    grain-wall mu_walls (not the default min rule)."""
    return W.MatchMaker(
        matches=[(pmat, pmat, math.atan(mu_particles)), (pmat, wmat, math.atan(mu_walls)), (wmat, wmat, 0.0)],
        algo="val",
        val=0.0,
    )


def build_engines(pmat, wmat, mu_particles, mu_walls, damping, dt_safety, dt_cap_s):
    O.engines = [
        W.ForceResetter(),
        W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()]),
        W.InteractionLoop(
            [W.Ig2_Sphere_Sphere_ScGeom(), W.Ig2_Wall_Sphere_ScGeom()],
            [W.Ip2_ViscElMat_ViscElMat_ViscElPhys(frictAngle=friction_matchmaker(pmat, wmat, mu_particles, mu_walls))],
            [W.Law2_ScGeom_ViscElPhys_Basic()],
        ),
        W.GlobalStiffnessTimeStepper(
            timestepSafetyCoefficient=dt_safety, timeStepUpdateInterval=50, defaultDt=0.5 * dt_cap_s, maxDt=dt_cap_s
        ),
        W.NewtonIntegrator(damping=damping, gravity=(0.0, -analysis.G_M_S2, 0.0)),
    ]


def engine(kind):
    for item in O.engines:
        if isinstance(item, kind):
            return item
    raise RunError(f"engine {kind.__name__} not found in the saved scene")


def interaction_law_ip2():
    return engine(W.InteractionLoop).physDispatcher.functors[0]


def set_friction(pmat, wmat, mu_particles, mu_walls):
    """Set the friction of materials, of the Ip2 functor for new contacts and of every
    existing contact (grain-grain: mu_particles, grain-wall: mu_walls)."""
    O.materials[pmat].frictionAngle = math.atan(mu_particles)
    O.materials[wmat].frictionAngle = math.atan(mu_walls)
    interaction_law_ip2().frictAngle = friction_matchmaker(pmat, wmat, mu_particles, mu_walls)
    walls = {BOTTOM, RETAINING, STABLE}
    return set_contact_friction(lambda inter: mu_walls if inter.id1 in walls or inter.id2 in walls else mu_particles)


def set_contact_friction(mu_of_contact):
    """Set tan(friction angle) of every real contact to mu_of_contact(contact); the number set."""
    changed = 0
    for inter in O.interactions:
        if inter.isReal:
            inter.phys.tangensOfFrictionAngle = mu_of_contact(inter)
            changed += 1
    return changed


def contact_dt_cap_s(spec, density_kg_m3, r_min_m, walls=True):
    """Safety cap on dt (s): dt_safety x sqrt(m_min / k) of the lightest disc on the stiffest
    single contact, springs in series: kn / 2 between two discs, kn kw / (kn + kw) on a wall
    (walls=False: a periodic cell, discs only, as the biaxial test)."""
    kp = spec["kn_particle_N_m"]
    k = kp / 2.0
    if walls:
        kw = spec["kn_wall_N_m"]
        k = max(k, kp * kw / (kp + kw))
    m = float(analysis.disc_mass_kg(density_kg_m3, r_min_m))
    return spec["dt_safety"] * math.sqrt(m / k)


def add_walls(b_m, wmat):
    ids = [
        O.bodies.append(U.wall(0.0, axis=1, material=wmat, color=(0.5, 0.5, 0.5))),
        O.bodies.append(U.wall(0.0, axis=0, material=wmat, color=(0.8, 0.2, 0.2))),
        O.bodies.append(U.wall(b_m, axis=0, material=wmat, color=(0.2, 0.2, 0.8))),
    ]
    if ids != [BOTTOM, RETAINING, STABLE]:
        raise RunError(f"walls got ids {ids}; expected {[BOTTOM, RETAINING, STABLE]}")


def set_disc_mass(body, density_kg_m3):
    r = body.shape.radius
    m = float(analysis.disc_mass_kg(density_kg_m3, r))
    i = float(analysis.disc_inertia_kg_m2(m, r))
    body.state.mass = m
    body.state.inertia = (i, i, i)


def add_disc(x, y, r, pmat, density_kg_m3):
    body = U.sphere((x, y, 0.0), r, material=pmat, color=(0.9, 0.7, 0.3))
    set_disc_mass(body, density_kg_m3)
    body.state.blockedDOFs = "zXY"
    return O.bodies.append(body)


def rebuild_discs_in_strips(strip_m: float) -> dict[int, int]:
    """Re-create every disc, walls first, in strips of strip_m across x and by height inside a
    strip, with an empty contact list: the contact loop then walks the packing in memory order
    (docs/performance.md, "The order of contacts"). Only for a state without contact memory
    (frictionless, no viscosity: the forces are the overlaps'). Returns {old id: new id}."""
    old_discs = sorted(
        discs(), key=lambda body: (int(body.state.pos[0] // strip_m), body.state.pos[1], body.state.pos[0])
    )
    old_walls = [O.bodies[wall_id] for wall_id in (BOTTOM, RETAINING, STABLE)]
    O.interactions.clear()
    O.bodies.clear()  # the old bodies live on in the lists above until the copies are made
    add_walls(old_walls[STABLE].state.pos[0], old_walls[STABLE].material.id)
    for old, new in zip(old_walls, (O.bodies[wall_id] for wall_id in (BOTTOM, RETAINING, STABLE))):
        new.state.pos, new.state.vel = old.state.pos, old.state.vel
    mapping = {}
    for old in old_discs:
        body = U.sphere(tuple(old.state.pos), old.shape.radius, material=old.material.id, color=tuple(old.shape.color))
        body.dynamic = old.dynamic  # before blockedDOFs: setting it resets them
        state, was = body.state, old.state
        state.mass, state.inertia, state.blockedDOFs = was.mass, was.inertia, was.blockedDOFs
        state.vel, state.angVel, state.ori, state.refPos = was.vel, was.angVel, was.ori, was.refPos
        mapping[old.id] = O.bodies.append(body)
    return mapping


def replace_collider():
    """A new InsertionSortCollider with build_engines' bound functors and the old one's
    verletDist: a collider that has run keeps bounds of ids that a rebuild after erased discs
    (the trim) leaves beyond the body count, and would pair ids that no longer exist. A loaded
    scene's collider has not run and needs no replacing."""
    old = engine(W.InsertionSortCollider)
    collider = W.InsertionSortCollider([W.Bo1_Sphere_Aabb(), W.Bo1_Wall_Aabb()])
    collider.verletDist = old.verletDist
    O.engines = [collider if isinstance(item, W.InsertionSortCollider) else item for item in O.engines]


def run_steps(n: int) -> None:
    """Run n time steps synchronously. O.step() in a loop, not O.run(n, True): the latter
    polls for completion with a ~40 ms latency per call here."""
    step = O.step
    for _ in range(int(n)):
        step()


def discs():
    """All disc bodies in id order."""
    return [b for b in O.bodies if b is not None and isinstance(b.shape, W.Sphere)]


# --- wall forces ----------------------------------------------------------------------


def wall_contacts(wall_id):
    """Contact heights (m), normal push on the wall (N/m, positive away from the fill) and
    downward drag (N/m) of every real contact of a side wall."""
    ys, fn, fs = [], [], []
    push_sign = -1.0 if wall_id == RETAINING else 1.0  # fill lies at +x of the retaining wall
    for inter in O.bodies[wall_id].intrs():
        if not inter.isReal:
            continue
        force = inter.phys.normalForce + inter.phys.shearForce  # acts on id2, -force on id1
        if inter.id1 == wall_id:
            force = -force
        ys.append(inter.geom.contactPoint[1])
        fn.append(push_sign * force[0])
        fs.append(-force[1])
    return ys, fn, fs


def wall_force_from_engine(wall_id):
    """(push, drag) on a side wall (N/m) from O.forces, same sign convention."""
    force = O.forces.f(wall_id)
    push_sign = -1.0 if wall_id == RETAINING else 1.0
    return push_sign * force[0], -force[1]


# --- reliability ----------------------------------------------------------------------


class Guard:
    """Blow-up detector: non-finite state, kinetic energy above the potential energy
    available at the start of the phase (energy created from nothing), discs outside the
    box."""

    def __init__(self, b_m, r_max_m, y_max_m, x_min_m=0.0):
        self.b = b_m
        self.margin = 2.0 * r_max_m
        self.y_max = y_max_m
        self.x_min = x_min_m
        self.energy_cap = float("inf")

    def reset_energy(self):
        g = analysis.G_M_S2
        pe = sum(b.state.mass * g * (b.state.pos[1] + b.shape.radius) for b in discs())
        self.energy_cap = max(pe, 1e-9)

    def check(self, where: str):
        ke = U.kineticEnergy()
        lo, hi = U.aabbExtrema(centers=True)
        values = [ke, lo[0], lo[1], hi[0], hi[1]]
        step = O.iter
        if not all(math.isfinite(v) for v in values):
            raise RunError(
                f"blow-up at step {step} ({where}): non-finite positions or "
                f"velocities (kinetic energy {ke!r}, box {tuple(lo)}..{tuple(hi)})"
            )
        if ke > self.energy_cap:
            raise RunError(
                f"blow-up at step {step} ({where}): kinetic energy {ke:.6g} J/m "
                f"exceeds the potential energy available {self.energy_cap:.6g} J/m"
            )
        x_left = min(self.x_min, O.bodies[RETAINING].state.pos[0])
        if lo[0] < x_left - self.margin or hi[0] > self.b + self.margin or lo[1] < -self.margin or hi[1] > self.y_max:
            raise RunError(
                f"blow-up at step {step} ({where}): particles left the box "
                f"(centres span x {lo[0]:.4g}..{hi[0]:.4g} m, y {lo[1]:.4g}.."
                f"{hi[1]:.4g} m; box x {x_left:.4g}..{self.b:.4g} m, y 0.."
                f"{self.y_max:.4g} m)"
            )


# --- checkpoints ----------------------------------------------------------------------


class Checkpointer:
    """Sync points: steps fixed by the spec (every sync_every_particle_steps particle-steps, counted
    in discs x time steps from the last one) at which every run, interrupted or not, saves its
    state and continues from what it has just saved. A resumed run starts at the last sync point
    from the same file the uninterrupted run reloaded there, with the same Python-side state (the
    caller's state dict, saved beside it): the two give the same bytes. A save alone would not do:
    YADE saves the real interactions only, so a reload rebuilds the collider's potential contacts in
    another order and the force sums change in their last bit.

    The state goes to DIR/checkpoint-<iter>.yade.gz, the caller's state and the file's sha256 and
    state digest to DIR/checkpoint.json (written last, atomically); older state files are removed
    afterwards, so the JSON always names a complete file. The state file is flushed to disk before
    it is renamed into place, and one that does not match its recorded sha256, does not load or
    loads to another state digest (a power cut mid-write, a full disk) is discarded with a log
    line: the run starts again from the beginning instead of failing on every retry."""

    def __init__(self, directory, every_particle_steps, spec_hash):
        self.dir = Path(directory)
        self.every = every_particle_steps
        self.hash = spec_hash
        self.json_path = self.dir / "checkpoint.json"
        self.syncs = 0
        self.sync_wall_clock_s = 0.0

    def steps_between(self) -> int:
        """Time steps from one sync point to the next at the scene's present number of bodies."""
        return max(1, math.ceil(self.every / max(1, len(O.bodies))))

    def due(self, state: dict) -> bool:
        """Whether the run stands at a sync point; state["sync_iter"] is the last one (or the
        step at which the caller first asked)."""
        last = state.setdefault("sync_iter", O.iter)
        return O.iter - last >= self.steps_between()

    def sync(self, state: dict) -> None:
        """Save the scene and state, then continue from the saved file (O.load): the caller must
        fetch engines and bodies again afterwards, never keep them across this call."""
        started = time.monotonic()
        state["sync_iter"] = O.iter
        path, digest = self._save(state)
        O.load(str(path))
        if state_digest() != digest:
            raise RunError(f"{path.name}: the reloaded state differs from the one saved (YADE lost bits)")
        self.syncs += 1
        self.sync_wall_clock_s += time.monotonic() - started
        log(f"[checkpoint] sync point at step {O.iter}: saved {path.name} and continued from it")

    def timing(self) -> dict:
        """What the sync points of this process cost (timing fields: they vary between runs)."""
        return {"sync_points_this_run": self.syncs, "sync_wall_clock_s_this_run": self.sync_wall_clock_s}

    def _save(self, progress: dict):
        state_name = f"checkpoint-{O.iter:012d}.yade.gz"
        tmp = self.dir / f".tmp-{state_name}"
        digest = state_digest()
        O.save(str(tmp))
        with open(tmp, "rb") as handle:
            os.fsync(handle.fileno())
        sha256 = file_sha256(tmp)
        os.replace(tmp, self.dir / state_name)
        _fsync_directory(self.dir)
        runtime.atomic_write_json(
            self.json_path,
            {
                "spec_hash": self.hash,
                "state": state_name,
                "state_sha256": sha256,
                "state_digest": digest,
                "iter": O.iter,
                "progress": progress,
            },
        )
        for old in glob.glob(str(self.dir / "checkpoint-*.yade.gz")):
            if Path(old).name != state_name:
                os.unlink(old)
        return self.dir / state_name, digest

    def load(self):
        """Progress dict of a matching checkpoint after O.load, or None (start from the beginning)."""
        if not self.json_path.exists():
            return None
        try:
            import json

            info = json.loads(self.json_path.read_text())
        except (OSError, ValueError) as error:
            log(f"[checkpoint] ignoring unreadable {self.json_path}: {error}")
            return None
        if info.get("spec_hash") != self.hash:
            log("[checkpoint] ignoring a checkpoint of different inputs")
            return None
        state = self.dir / info["state"]
        if not state.exists():
            log(f"[checkpoint] ignoring {self.json_path}: {state.name} missing")
            return None
        recorded = info.get("state_sha256")
        if recorded is not None and file_sha256(state) != recorded:
            return self._discard(f"{state.name} does not match the digest recorded when it was saved")
        try:
            O.load(str(state))
        except Exception as error:  # YADE raises RuntimeError or boost's archive errors
            return self._discard(f"{state.name} does not load ({type(error).__name__}: {error})")
        if O.iter != info["iter"]:
            return self._discard(f"{state.name} is at step {O.iter}, its record says {info['iter']}")
        if info.get("state_digest") not in (None, state_digest()):
            return self._discard(f"{state.name} loads to another state than the one saved")
        log(f"[checkpoint] resumed from {state.name} at step {O.iter}")
        return info["progress"]

    def _discard(self, reason: str):
        log(f"[checkpoint] discarding a damaged checkpoint: {reason}; starting from the beginning")
        O.reset()
        self.remove()
        return None

    def remove(self):
        for old in glob.glob(str(self.dir / "checkpoint-*.yade.gz")) + glob.glob(str(self.dir / ".tmp-checkpoint-*")):
            os.unlink(old)
        if self.json_path.exists():
            self.json_path.unlink()


def file_sha256(path) -> str:
    import hashlib

    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def _fsync_directory(directory) -> None:
    """Make a rename inside directory durable (POSIX: the directory entry is data of its own)."""
    descriptor = os.open(directory, os.O_RDONLY)
    try:
        os.fsync(descriptor)
    finally:
        os.close(descriptor)


def state_digest() -> str:
    """sha256 of the mechanical state: every body's id, dynamic flag, mass, radius,
    position, orientation, velocities, and every real interaction's ids and forces."""
    import hashlib

    digest = hashlib.sha256()
    for body in O.bodies:
        if body is None:
            continue
        st = body.state
        radius = getattr(body.shape, "radius", 0.0)
        values = [body.id, int(body.dynamic), st.mass, radius, *st.pos, *st.ori, *st.vel, *st.angVel, *st.refPos]
        digest.update(repr(values).encode())
    for inter in O.interactions:
        if inter.isReal:
            digest.update(repr([inter.id1, inter.id2, *inter.phys.normalForce, *inter.phys.shearForce]).encode())
    return digest.hexdigest()


def fix_tags(run_id: str) -> None:
    """Replace the scene tags YADE fills with the time, user and host (saved with the
    scene) by fixed values, so that saved states are bit-identical between runs."""
    for key in list(O.tags.keys()):
        O.tags[key] = run_id
    O.tags["author"] = "narrowbackfill"


def save_state_atomic(path):
    """O.save to a temporary name, then os.replace. The saved scene holds YADE's 'speed'
    (iterations per wall-clock second), so its bytes differ between runs; compare
    state_digest() instead. (Scene.updateAttrs could zero it but also drops every
    interaction: do not.)"""
    path = Path(path)
    tmp = path.with_name(".tmp-" + path.name)
    O.save(str(tmp))
    os.replace(tmp, path)


def main_wrapper(main):
    """Run main(argv); a SpecError or RunError becomes a one-line message and exit 2 / 3."""
    from narrowbackfill.dem.spec import SpecError

    try:
        main(sys.argv[1:])
    except SpecError as error:
        log(f"error: {error}")
        sys.exit(2)
    except RunError as error:
        log(f"error: {error}")
        sys.exit(3)
