"""Benchmark (prints, not a test): would a shorter hold after the peak change any biaxial peak?

    .venv/bin/python benchmarks/bench_peak_hold.py [--project .] [--fidelity default]
        [--hold 0.01] [--drop 0.1]

Replays the loading curves a build's biaxial tests recorded (results/calibration/biaxial/
{fidelity}/*/curve.csv) row by row with the stopping rule the tests run
(narrowbackfill.dem.biaxial.peak_passed) at another hold_strain, and reports per test where the
shorter test would have ended, its peak (peak_state of the rows up to there) against the peak of
the whole recorded curve, and the loading steps it would have saved. In sample: a test whose
curve rises above its first peak after the recorded end is not seen. Issue 27, "the
calibration's share".
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from narrowbackfill.dem import biaxial
from narrowbackfill.plan import contracts


def shorter_end(curve: pd.DataFrame, hold_strain: float, drop: float) -> int:
    """The index of the row at which the rule would have ended the loading (the last row when it
    never fires)."""
    for end in range(2, len(curve)):
        if biaxial.peak_passed(curve.iloc[: end + 1], hold_strain, drop):
            return end
    return len(curve) - 1


def replay(curve_path: Path, hold_strain: float, drop: float) -> dict:
    curve = pd.read_csv(curve_path)
    end = shorter_end(curve, hold_strain, drop)
    whole, shorter = biaxial.peak_state(curve), biaxial.peak_state(curve.iloc[: end + 1])
    loading = float(curve["step"].iloc[-1] - curve["step"].iloc[0])
    saved = float(curve["step"].iloc[-1] - curve["step"].iloc[end])
    return {
        "test": curve_path.parent.name,
        "peak_strain": whole["axial_strain"],
        "recorded_end_strain": float(curve["axial_strain"].iloc[-1]),
        "shorter_end_strain": float(curve["axial_strain"].iloc[end]),
        "phi_deg": whole["phi_deg"],
        "phi_shorter_deg": shorter["phi_deg"],
        "loading_steps_saved": saved / loading if loading > 0 else 0.0,
        "steps_saved": saved,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--project", default=".", help="the project folder whose results/ a build wrote")
    parser.add_argument("--fidelity", default="default")
    parser.add_argument("--hold", type=float, default=0.01, help="hold_strain to replay (axial strain)")
    parser.add_argument("--drop", type=float, default=0.1, help="peak_drop to replay")
    arguments = parser.parse_args()
    folder = Path(arguments.project) / contracts.BIAXIAL_TEST.format(fidelity=arguments.fidelity, test="")
    curves = sorted(folder.glob("*/curve.csv"))
    if not curves:
        raise SystemExit(f"no biaxial curves under {folder}")
    rows = [replay(path, arguments.hold, arguments.drop) for path in curves]
    print(f"hold {arguments.hold:g} of axial strain past the peak window, drop {arguments.drop:g}; {len(rows)} tests")
    print("| test | peak at | recorded to | would end at | phi (deg) | phi, shorter | loading steps saved |")
    print("| --- | --- | --- | --- | --- | --- | --- |")
    for row in rows:
        print(
            f"| {row['test']} | {row['peak_strain']:.4f} | {row['recorded_end_strain']:.4f} | "
            f"{row['shorter_end_strain']:.4f} | {row['phi_deg']:.2f} | {row['phi_shorter_deg']:.2f} | "
            f"{100 * row['loading_steps_saved']:.0f} % |"
        )
    changed = [row for row in rows if abs(row["phi_shorter_deg"] - row["phi_deg"]) > 1e-9]
    largest = max(abs(row["phi_shorter_deg"] - row["phi_deg"]) for row in rows)
    total = sum(row["steps_saved"] for row in rows)
    print(
        f"\n{len(changed)} of {len(rows)} peaks change (largest |change| {largest:.3f} deg); "
        f"{total:,.0f} loading steps saved in all"
    )


if __name__ == "__main__":
    main()
