"""Layered gravity deposition of a 2-D disc packing between a retaining and a stable wall.

    /usr/bin/python3 workflow/yade/deposit.py --spec SPEC.json --out DIR

Writes DIR/state.yade.gz, DIR/layers.npz and, last, DIR/sample.json (the completion
marker). See workflow/yade/README.md for the procedure and every output key.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import _scene
from _scene import BOTTOM, RETAINING, STABLE, RunError, log

from narrowbackfill.dem import analysis, runtime
from narrowbackfill.dem import spec as specmod


def parse(argv):
    return _scene.parse_args(argv, __doc__, "deposit spec JSON")


def phases(spec):
    """The deposition programme: one phase per layer, then trim, then cushion + rescale."""
    return [("layer", k) for k in range(spec["n_layers"])] + [("trim", None), ("rescale", None)]


def layer_targets(spec):
    """Target top height (m) of each layer; the last one overshoots by 2 r_max (trimmed)."""
    total = spec["cushion_m"] + spec["H_m"]
    n = spec["n_layers"]
    tops = [total * (k + 1) / n for k in range(n)]
    tops[-1] += 2.0 * spec["radius_max_m"]
    return tops


def packing_arrays():
    ids, ys, rs = [], [], []
    for body in _scene.discs():
        ids.append(body.id)
        ys.append(body.state.pos[1])
        rs.append(body.shape.radius)
    return ids, ys, rs


def generate_layer(spec, k, top_target_m, density, pmat, porosity_est, layer_of):
    """Add the cloud of layer k (no overlaps, fixed seed). Returns the number of discs."""
    from yade._packSpheres import SpherePack

    r_min, r_max, b = spec["radius_min_m"], spec["radius_max_m"], spec["b_m"]
    ids, ys, rs = packing_arrays()
    existing_solid = sum(math.pi * r * r for r in rs)
    surface = max((y + r for y, r in zip(ys, rs)), default=0.0)
    need = b * top_target_m * (1.0 - porosity_est) - existing_solid
    num = max(1, int(round(need / (math.pi * analysis.mean_square_radius_uniform(r_min, r_max)))))
    height = num * math.pi * analysis.mean_square_radius_uniform(r_min, r_max) / (spec["cloud_solid_fraction"] * b)
    r_mean = 0.5 * (r_min + r_max)
    fuzz = (r_max - r_min) / (r_max + r_min)
    bottom = surface + 0.5 * r_max
    for _attempt in range(20):
        pack = SpherePack()
        placed = pack.makeCloud(
            (1e-6 * b, bottom, 0.0),
            (b * (1 - 1e-6), bottom + height, 0.0),
            rMean=r_mean,
            rRelFuzz=fuzz,
            num=num,
            seed=spec["seed"] * 100 + k + 1,
        )
        if placed == num:
            break
        height *= 1.25
    else:
        raise RunError(f"layer {k}: makeCloud placed {placed} of {num} discs")
    for centre, radius in pack:
        body_id = _scene.add_disc(centre[0], centre[1], radius, pmat, density)
        layer_of[body_id] = k
    return num, bottom + height


def measured_porosity(spec, low_m, high_m):
    ids, ys, rs = packing_arrays()
    return analysis.porosity_in_strip(ys, rs, spec["b_m"], low_m, high_m)


def phase_tolerance(spec, kind, k):
    """Equilibrium criterion of a phase: layer_tolerance for the layers before the last two
    (the next layer only needs a landed surface), tolerance for the rest: the last layer is
    sized from the porosity of a settled column (sized from one that keeps settling, the fill
    stays short of its top), and its settle brings the whole column to tolerance."""
    if kind == "layer" and k < spec["n_layers"] - 2 and spec["layer_tolerance"] is not None:
        return spec["layer_tolerance"]
    return spec["tolerance"]


def settle(spec, tolerance, guard, checkpointer, progress, state, label, phase_fraction, elapsed):
    """Run to unbalancedForce() <= tolerance; checks, sync points, progress lines. The settle's
    first step is in the state, so that a run resumed inside it counts its checks as the
    uninterrupted run does."""
    O = _scene.O
    start = state.setdefault("settle_start_iter", O.iter)
    every = spec["check_every_steps"]
    while True:
        _scene.run_steps(every)
        guard.check(label)
        if O.iter >= spec["max_steps"]:
            raise RunError(
                f"{label}: reached max_steps = {spec['max_steps']} before "
                f"equilibrium (unbalanced force {_scene.U.unbalancedForce():.3g})"
            )
        unbalanced = _scene.U.unbalancedForce()
        progress.update(phase_fraction, f"{label} step {O.iter} dt {O.dt:.3g}s unbalanced {unbalanced:.3g}")
        if O.iter - start >= 2 * every and unbalanced <= tolerance:
            del state["settle_start_iter"]
            return O.iter - start, unbalanced
        if checkpointer.due(state):
            state["wall_clock_s"] = elapsed()
            state["y_cap"], state["energy_cap"] = guard.y_max, guard.energy_cap
            checkpointer.sync(state)


def start_state(spec, spec_hash):
    """An empty box with its walls, materials and engines: the state of a deposition from scratch."""
    O = _scene.O
    O.reset()
    _scene.fix_tags(spec_hash[:16])
    density = spec["density_nominal_kg_m3"]
    pmat, wmat = _scene.add_materials(_scene.deposition_stiffness(spec), density, spec["mu_deposit"], 0.0)
    _scene.add_walls(spec["b_m"], wmat)
    cap = _scene.contact_dt_cap_s(spec, density, spec["radius_min_m"])
    _scene.build_engines(pmat, wmat, spec["mu_deposit"], 0.0, spec["damping"], spec["dt_safety"], cap)
    O.dt = 0.5 * cap
    return {
        "phase": 0,
        "initialised": False,
        "layer_of": {},
        "porosity_est": spec["porosity_guess"],
        "phase_steps": [],
        "layer_counts": [],
        "density_kg_m3": density,
        "wall_clock_s": 0.0,
        "resumed": 0,
    }


def begin_layer(spec, state, k, tops, pmat, layer_of, guard, label):
    """Layer k's cloud, sized from the porosity measured so far."""
    if k > 0:  # porosity measured so far sizes the next layer
        ids, ys, rs = packing_arrays()
        surface = min(max(y for y in ys), tops[k - 1])
        state["porosity_est"] = measured_porosity(spec, 0.0, surface - 2 * spec["radius_max_m"])
    count, cloud_top = generate_layer(spec, k, tops[k], state["density_kg_m3"], pmat, state["porosity_est"], layer_of)
    state["layer_counts"].append(count)
    guard.y_max = max(guard.y_max, cloud_top + 4 * spec["radius_max_m"])
    log(
        f"[deposit] {label}: {count} discs, cloud up to {cloud_top:.3f} m, "
        f"porosity estimate {state['porosity_est']:.4f}"
    )


def begin_trim(spec, layer_of):
    """The discs whose centres stand above the fill top removed."""
    O = _scene.O
    top = spec["cushion_m"] + spec["H_m"]
    reached = max(body.state.pos[1] + body.shape.radius for body in _scene.discs())
    if reached < top:  # layers sized from a packing that kept settling afterwards
        raise RunError(
            f"the settled fill reaches {reached:.4g} m, below its top "
            f"cushion_m + H_m = {top:g} m: the layers were sized from a "
            f"packing that was not settled; lower layer_tolerance "
            f"(now {spec['layer_tolerance']})"
        )
    doomed = [body.id for body in _scene.discs() if body.state.pos[1] > top]
    for body_id in doomed:
        O.bodies.erase(body_id)
        layer_of.pop(body_id, None)
    log(f"[deposit] trim: removed {len(doomed)} discs with centres above {top:g} m")


def begin_cushion(spec, state, pmat, wmat):
    """The cushion fixed, the particle density rescaled to the target unit weight."""
    O = _scene.O
    cushion, H = spec["cushion_m"], spec["H_m"]
    porosity = measured_porosity(spec, cushion, cushion + H)
    density = analysis.density_for_unit_weight(spec["gamma_target_kN_m3"], porosity)
    fixed = 0
    for body in _scene.discs():
        _scene.set_disc_mass(body, density)
        if body.state.pos[1] < cushion:
            body.state.vel = (0.0, 0.0, 0.0)
            body.state.angVel = (0.0, 0.0, 0.0)
            body.dynamic = False
            fixed += 1
    O.materials[pmat].density = density
    O.materials[wmat].density = density
    state["density_kg_m3"] = density
    state["porosity_before_rescale"] = porosity
    rescale = f"porosity {porosity:.4f} -> density {density:.1f} kg/m3"
    log(f"[deposit] cushion: fixed {fixed} discs below {cushion:g} m; {rescale}")


def rebuild_in_strips(spec, layer_of):
    """Every disc re-created in strips (spec rebuild_strip_r_max) between two phases, where the
    frictionless packing's contacts keep no memory; layer_of follows the new ids."""
    mapping = _scene.rebuild_discs_in_strips(spec["rebuild_strip_r_max"] * spec["radius_max_m"])
    _scene.replace_collider()
    remapped = {mapping[old]: layer for old, layer in layer_of.items() if old in mapping}
    layer_of.clear()
    layer_of.update(remapped)


def main(argv):
    args = parse(argv)
    spec = specmod.validate_deposit(specmod.load_json(args.spec))
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name in ("sample.json", "state.yade.gz", "layers.npz"):
        if (out / name).exists():
            (out / name).unlink()  # an old complete marker must not survive a rerun
    _scene.import_yade()
    O = _scene.O

    wall_start = time.time()
    spec_hash = specmod.spec_hash(spec)
    checkpointer = _scene.Checkpointer(out, spec["sync_every_particle_steps"], spec_hash)
    tops = layer_targets(spec)
    programme = phases(spec)
    y_cap = 3.0 * (spec["H_m"] + spec["cushion_m"]) + 10 * spec["radius_max_m"]  # clouds stand ~2.5 layers high

    state = checkpointer.load()
    if state is None:
        state = start_state(spec, spec_hash)
    else:
        state["resumed"] += 1
    pmat, wmat = _scene.material_ids()
    layer_of = {int(k): v for k, v in state["layer_of"].items()}
    guard = _scene.Guard(spec["b_m"], spec["radius_max_m"], state.get("y_cap", y_cap))
    guard.reset_energy()
    guard.energy_cap = state.get("energy_cap", guard.energy_cap)  # the phase's own, where resumed
    progress = runtime.Progress("deposit", log, step_fraction=0.05, max_silence_s=30.0)
    run_start, clock_base = time.time(), state["wall_clock_s"]

    def elapsed():
        return clock_base + (time.time() - run_start)

    while state["phase"] < len(programme):
        kind, k = programme[state["phase"]]
        fraction = state["phase"] / len(programme)
        label = f"layer {k + 1}/{spec['n_layers']}" if kind == "layer" else kind
        if not state["initialised"]:
            if "rebuild_strip_r_max" in spec and state["phase"] > 0:
                rebuild_in_strips(spec, layer_of)
            if kind == "layer":
                begin_layer(spec, state, k, tops, pmat, layer_of, guard, label)
            elif kind == "trim":
                begin_trim(spec, layer_of)
            else:
                begin_cushion(spec, state, pmat, wmat)
            state["initialised"] = True
            state["layer_of"] = {str(key): value for key, value in layer_of.items()}
            guard.reset_energy()
        steps, unbalanced = settle(
            spec, phase_tolerance(spec, kind, k), guard, checkpointer, progress, state, label, fraction, elapsed
        )
        state["phase_steps"].append({"phase": label, "steps": steps, "dt_s": O.dt, "unbalanced_force": unbalanced})
        state["phase"] += 1
        state["initialised"] = False
        progress.update(
            (state["phase"]) / len(programme), f"{label} settled in {steps} steps, unbalanced {unbalanced:.3g}"
        )

    save_deposit(out, spec, spec_hash, state, layer_of, wall_start, elapsed, sync_timing=checkpointer.timing())
    checkpointer.remove()


def save_deposit(out, spec, spec_hash, state, layer_of, wall_start, elapsed, extra=None, sync_timing=None):
    """Measure the settled sample and write DIR/state.yade.gz, DIR/layers.npz and, last,
    DIR/sample.json (the completion marker); extra keys go into sample.json (a cut deposit's
    source). Shared with cut.py."""
    O = _scene.O
    import numpy as np

    ids, ys, rs = packing_arrays()
    fixed = np.array([not O.bodies[i].dynamic for i in ids])
    unbalanced = _scene.U.unbalancedForce()
    wall_clock = elapsed()
    steps_total = O.iter - state.get("first_iter", 0)

    _scene.save_state_atomic(out / "state.yade.gz")
    runtime.atomic_save_npz(
        out / "layers.npz",
        id=np.array(ids, dtype=np.int64),
        layer=np.array([layer_of.get(i, -1) for i in ids], dtype=np.int64),
        radius=np.array(rs),
        fixed=fixed,
    )
    sample = {
        "complete": True,
        "stage": "deposit",
        "spec": spec,
        "spec_hash": spec_hash,
        "seed": spec["seed"],
        "yade_version": _scene.yade_version(),
        **packing_record(spec, state, ids, ys, rs, fixed),
        "steps": steps_total,
        "phase_steps": state["phase_steps"],
        "dt_s": O.dt,
        "unbalanced_force": unbalanced,
        "n_contacts": O.interactions.countReal(),
        "state_digest": _scene.state_digest(),
        **(extra or {}),
        "timing": {
            "wall_clock_s": wall_clock,
            "particle_steps_per_s": len(ids) * steps_total / max(wall_clock, 1e-9),
            "resumed": state["resumed"],
            **(sync_timing or {}),
            "total_wall_clock_s_this_run": time.time() - wall_start,
        },
    }
    runtime.atomic_write_json(out / "sample.json", sample)  # completion marker, last
    log(
        f"[deposit] done: {len(ids)} discs ({sample['n_cushion']} cushion), porosity "
        f"{sample['porosity']:.4f}, gamma {sample['gamma_kN_m3']:.3f} kN/m3, {steps_total} steps, "
        f"{runtime.format_duration(wall_clock)}"
    )


def packing_record(spec, state, ids, ys, rs, fixed):
    """The counts, unit weight, porosity and geometry of the settled packing (sample.json keys)."""
    import numpy as np

    r_min, r_max, b, H, cushion = (
        spec["radius_min_m"],
        spec["radius_max_m"],
        spec["b_m"],
        spec["H_m"],
        spec["cushion_m"],
    )
    porosity = measured_porosity(spec, cushion, cushion + H)
    interior_low, interior_high = cushion + 2 * r_max, cushion + H - 2 * r_max
    porosity_interior = (
        measured_porosity(spec, interior_low, interior_high) if interior_high > interior_low else porosity
    )
    density = state["density_kg_m3"]
    return {
        "n_particles": len(ids),
        "n_fill": int(np.count_nonzero(~fixed)),
        "n_cushion": int(np.count_nonzero(fixed)),
        "layer_counts": state["layer_counts"],
        "gamma_kN_m3": analysis.unit_weight_kN_m3(density, porosity),
        "gamma_target_kN_m3": spec["gamma_target_kN_m3"],
        "gamma_definition": "particle density x g x (1 - porosity) of the full-width strip "
        "from the cushion top to the fill top (cushion_m .. cushion_m + H_m)",
        "porosity": porosity,
        "porosity_before_rescale": state["porosity_before_rescale"],
        "porosity_interior": porosity_interior,
        "porosity_interior_strip_m": [interior_low, interior_high],
        "density_kg_m3": density,
        "density_nominal_kg_m3": spec["density_nominal_kg_m3"],
        "fill_top_m": cushion + H,
        "highest_disc_top_m": float(np.max(np.array(ys) + np.array(rs))),
        "b_m": b,
        "H_m": H,
        "cushion_m": cushion,
        "radius_min_m": r_min,
        "radius_max_m": r_max,
        "wall_ids": {"bottom": BOTTOM, "retaining": RETAINING, "stable": STABLE},
    }


if __name__ == "__main__":
    _scene.main_wrapper(main)
