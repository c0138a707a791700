"""Benchmark (prints, not a test): the DEM results of two builds side by side, scene by scene.

    .venv/bin/python tools/compare_builds.py BEFORE_RESULTS AFTER_RESULTS
        [--fidelity default] [--stops paper plateau]

Reads each build's results/dem/{fidelity}/summary.csv, scene_angles.csv and the slip.json of
every run, and prints one Markdown row per scene and stop: mu_s, relaxed E_h, h0/H, the slip
angle theta (a surface, "band" with the band's centre line, or "none") and the mobilised wall
friction delta = atan(shear / normal) on the retaining wall, before -> after. Written for the
change of calibration of issue 14 (the same deposits, the scenes' mu_s from another table).
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import pandas as pd


def slip_text(path: Path) -> str:
    slip = json.loads(path.read_text())
    if slip.get("found"):
        return f"{slip['theta_deg']:.1f}"
    if slip.get("diffuse_band"):
        return f"band {slip['diffuse_band']['theta_deg']:.1f}"
    return "none"


def build(results: Path, fidelity: str) -> pd.DataFrame:
    dem = results / "dem" / fidelity
    summary = pd.read_csv(dem / "summary.csv")
    angles = pd.read_csv(dem / "scene_angles.csv").set_index("scene")
    summary["theta"] = [slip_text(dem / "scenes" / row.scene / row.stop / "slip.json") for row in summary.itertuples()]
    summary["delta_deg"] = [math.degrees(math.atan(value)) for value in summary["mobilised_friction_retaining"]]
    summary["phi_of_mu_s"] = [angles.loc[scene, "phi_deg"] for scene in summary["scene"]]
    return summary.set_index(["scene", "stop"])


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("before", type=Path)
    parser.add_argument("after", type=Path)
    parser.add_argument("--fidelity", default="default")
    parser.add_argument("--stops", nargs="+", default=["paper", "plateau"])
    args = parser.parse_args()
    before, after = build(args.before, args.fidelity), build(args.after, args.fidelity)
    print("| Scene | Stop | mu_s | E_h (kN/m) | h0/H | theta (deg) | delta (deg) |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for scene, stop in after.index:
        if stop not in args.stops or (scene, stop) not in before.index:
            continue
        b, a = before.loc[(scene, stop)], after.loc[(scene, stop)]
        print(
            f"| {scene} | {stop} | {b.mu_s:.3f} -> {a.mu_s:.3f} | {b.E_relaxed_kN_per_m:.1f} -> "
            f"{a.E_relaxed_kN_per_m:.1f} | {b.h0_over_H_relaxed:.3f} -> {a.h0_over_H_relaxed:.3f} | "
            f"{b.theta} -> {a.theta} | {b.delta_deg:.1f} -> {a.delta_deg:.1f} |"
        )


if __name__ == "__main__":
    main()
