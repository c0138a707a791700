"""Cut a narrower fill from a wider deposit of the same seed and particles (issue 15).

    /usr/bin/python3 workflow/yade/cut.py --spec SPEC.json --source DIR --out DIR2

SPEC is the deposit spec of the narrower fill (as for deposit.py); DIR a finished deposit
whose spec equals it but for a wider b_m. The discs that reach beyond the new stable wall at
x = b_m (centre + radius > b_m, the cushion's too) are removed, the stable wall moves to b_m,
and the fill settles to the spec's tolerance against it (grains and walls as during the
deposition: the source's materials). It slumps into the gap left at the wall, so a top-up
layer (as a deposition's last, seed * 100 + n_layers + 1) is placed, settled and trimmed at
cushion_m + H_m; then, as the last phase of a deposition, the particle density is rescaled so
that the measured unit weight is gamma_target_kN_m3 and the fill settles again. Writes
DIR2/state.yade.gz, DIR2/layers.npz and, last, DIR2/sample.json (the
keys of deposit.py's, plus cut_from). Exit codes: 0 done, 2 refused spec or source, 3 run
failed. One packing per seed then serves every width: one deposition at the widest b instead
of one per width.
"""

from __future__ import annotations

import time
from pathlib import Path

import _scene
import deposit
from _scene import STABLE, RunError, log

from narrowbackfill.dem import analysis, runtime
from narrowbackfill.dem import spec as specmod


def parse(argv):
    return _scene.parse_args(
        argv,
        __doc__,
        "deposit spec JSON of the narrower fill",
        ("--source", {"required": True, "help": "directory of the wider deposit (sample.json)"}),
    )


def load_source(directory, spec):
    """sample.json of the source deposit, checked against the cut's spec."""
    sample = _scene.load_complete_sample(directory, "source deposit", ("state.yade.gz", "layers.npz"))
    for key, value in spec.items():
        if key not in specmod.CUT_KEYS and sample["spec"].get(key) != value:
            raise specmod.SpecError(
                f"source deposit {directory} differs from the cut in key '{key}' "
                f"({sample['spec'].get(key)!r} against {value!r}); allowed: a deposit of the "
                f"same spec but b_m"
            )
    if not sample["b_m"] > spec["b_m"]:
        raise specmod.SpecError(
            f"spec key 'b_m' = {spec['b_m']!r} is not narrower than the source deposit's "
            f"{sample['b_m']!r} m; allowed (4 radius_max_m, {sample['b_m']!r})"
        )
    return sample


def start_state(args, spec, spec_hash, source):
    """The source deposit loaded, the discs beyond the new stable wall removed, the wall moved."""
    O = _scene.O
    b = spec["b_m"]
    O.load(str(Path(args.source) / "state.yade.gz"))
    _scene.fix_tags(spec_hash[:16])
    doomed = [body.id for body in _scene.discs() if body.state.pos[0] + body.shape.radius > b]
    for body_id in doomed:
        O.bodies.erase(body_id)
    O.bodies[STABLE].state.pos = (b, 0.0, 0.0)
    log(
        f"[cut] {source['b_m']:g} m -> {b:g} m: removed {len(doomed)} of {source['n_particles']} discs, "
        f"stable wall moved to x = {b:g} m"
    )
    return {
        "phase": "settle",
        "first_iter": O.iter,
        "phase_steps": [],
        "layer_counts": source["layer_counts"],
        "density_kg_m3": source["density_kg_m3"],
        "wall_clock_s": 0.0,
        "resumed": 0,
        "removed": len(doomed),
    }


class Cut:
    """What the phases of a cut share: the spec, the checkpointed state, the guard and the clock."""

    def __init__(self, spec, state, checkpointer, layer_of, elapsed):
        self.spec = spec
        self.state = state
        self.checkpointer = checkpointer
        self.layer_of = layer_of
        self.elapsed = elapsed
        r_max, top = spec["radius_max_m"], spec["cushion_m"] + spec["H_m"]
        self.top = top
        self.guard = _scene.Guard(spec["b_m"], r_max, 1.5 * top + 10 * r_max)
        self.guard.reset_energy()
        self.guard.energy_cap = state.get("energy_cap", self.guard.energy_cap)  # the phase's own, where resumed
        self.progress = runtime.Progress("cut", log, step_fraction=0.05, max_silence_s=30.0)

    def settle(self, label, fraction, record_as):
        steps, unbalanced = deposit.settle(
            self.spec,
            self.spec["tolerance"],
            self.guard,
            self.checkpointer,
            self.progress,
            self.state,
            label,
            fraction,
            self.elapsed,
        )
        self.state["phase_steps"].append(
            {"phase": record_as, "steps": steps, "dt_s": _scene.O.dt, "unbalanced_force": unbalanced}
        )

    def settle_against_the_new_wall(self):
        """Settle; the fill slumps into the gap the removed discs left at the new wall (about a
        radius over the whole height): a top-up layer, as the last layer of a deposition."""
        spec, state, r_max = self.spec, self.state, self.spec["radius_max_m"]
        self.settle("settle against the new wall", 0.0, "cut settle")
        surface = max(body.state.pos[1] + body.shape.radius for body in _scene.discs())
        state["slump_m"] = self.top - surface
        porosity_est = deposit.measured_porosity(spec, 0.0, surface - 2 * r_max)
        pmat, _ = _scene.material_ids()
        added, cloud_top = deposit.generate_layer(
            spec, spec["n_layers"], self.top + 2.0 * r_max, state["density_kg_m3"], pmat, porosity_est, self.layer_of
        )
        self.guard.y_max = max(self.guard.y_max, cloud_top + 4 * r_max)
        state.update({"phase": "top-up", "added": added, "layer_counts": [*state["layer_counts"], added]})
        state["layer_of"] = {str(key): value for key, value in self.layer_of.items() if value == spec["n_layers"]}
        self.guard.reset_energy()
        log(
            f"[cut] settled top at {surface:.4g} m ({state['slump_m']:.3g} m below the fill top): "
            f"top-up layer of {added} discs"
        )

    def top_up(self):
        """Settle the top-up layer, trim at the fill top, rescale the density to the target gamma."""
        O, spec, state, top = _scene.O, self.spec, self.state, self.top
        self.settle("top-up", 0.33, "top-up")
        reached = max(body.state.pos[1] + body.shape.radius for body in _scene.discs())
        if reached < top:
            raise RunError(
                f"the cut fill reaches {reached:.4g} m after its top-up, below its top cushion_m + H_m = {top:g} m"
            )
        doomed = [body.id for body in _scene.discs() if body.state.pos[1] > top]
        for body_id in doomed:
            O.bodies.erase(body_id)
            self.layer_of.pop(body_id, None)
        state["trimmed"] = len(doomed)
        state["layer_of"] = {str(key): value for key, value in self.layer_of.items() if value == spec["n_layers"]}
        porosity = deposit.measured_porosity(spec, spec["cushion_m"], top)
        density = analysis.density_for_unit_weight(spec["gamma_target_kN_m3"], porosity)
        for body in _scene.discs():
            _scene.set_disc_mass(body, density)
        for material in O.materials:
            material.density = density
        state.update({"phase": "rescale", "density_kg_m3": density, "porosity_before_rescale": porosity})
        self.guard.reset_energy()
        log(f"[cut] porosity {porosity:.4f} -> density {density:.1f} kg/m3")

    def rescale(self):
        self.settle("rescale", 0.67, "rescale")
        self.state["phase"] = "done"


def cut_record(args, source, state):
    """What sample.json says of the source a fill was cut from."""
    return {
        "dir": str(Path(args.source).resolve()),
        "spec_hash": source["spec_hash"],
        "b_m": source["b_m"],
        "n_particles": source["n_particles"],
        "removed_discs": state["removed"],
        "slump_m": state["slump_m"],
        "top_up_discs": state["added"],
        "trimmed_discs": state["trimmed"],
        "steps": source["steps"],
    }


def main(argv):
    args = parse(argv)
    spec = specmod.validate_deposit(specmod.load_json(args.spec))
    source = load_source(args.source, spec)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    for name in ("sample.json", "state.yade.gz", "layers.npz"):
        if (out / name).exists():
            (out / name).unlink()  # an old complete marker must not survive a rerun
    _scene.import_yade()
    import numpy as np

    wall_start = time.time()
    spec_hash = specmod.spec_hash({"spec": spec, "source_spec_hash": source["spec_hash"]})
    checkpointer = _scene.Checkpointer(out, spec["sync_every_particle_steps"], spec_hash)
    layers = np.load(Path(args.source) / "layers.npz")
    layer_of = dict(zip(layers["id"].tolist(), layers["layer"].tolist()))
    state = checkpointer.load()
    if state is None:
        state = start_state(args, spec, spec_hash, source)
    else:
        state["resumed"] += 1
    layer_of = {key: value for key, value in layer_of.items() if key in {body.id for body in _scene.discs()}}
    layer_of.update({int(key): value for key, value in state.get("layer_of", {}).items()})  # top-up, where resumed
    run_start, clock_base = time.time(), state["wall_clock_s"]

    def elapsed():
        return clock_base + (time.time() - run_start)

    cut = Cut(spec, state, checkpointer, layer_of, elapsed)
    if state["phase"] == "settle":
        cut.settle_against_the_new_wall()
    if state["phase"] == "top-up":
        cut.top_up()
    if state["phase"] == "rescale":
        cut.rescale()
    deposit.save_deposit(
        out,
        spec,
        spec_hash,
        state,
        layer_of,
        wall_start,
        elapsed,
        extra={"cut_from": cut_record(args, source, state)},
        sync_timing=checkpointer.timing(),
    )
    checkpointer.remove()


if __name__ == "__main__":
    _scene.main_wrapper(main)
