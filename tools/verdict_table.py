"""Research tool (prints, not a test): a build's DEM checks under the old rule and the new one.

    .venv/bin/python tools/verdict_table.py [results/checks.csv]

The old rule (before issue 24) passed a DEM check when its 95 % interval reached within the old
tolerance of the claim (q/p' 0.03, theta 3 deg, E_h ratio 0.15, h0/H 0.03), and called it
consistent when the interval contained the claim; a check with one seed passed on its mean.
The new rule (runs.decision) says agrees / differs / undecided at the margin of
config/paper.yaml. One Markdown row per claim and stop: the number of checks, the old rule's
passes and containments, the new rule's verdicts. Claims the old rule did not check are marked so.
"""

from __future__ import annotations

import argparse
import csv
import math
from collections import Counter, defaultdict

# The old rule's tolerance by claim (the report of 2026-12-19 and before).
OLD_TOLERANCE = {"calibration": 0.03, "slip_angle": 3.0, "method_E_h": 0.15, "method_h0": 0.03}


def _number(text: str) -> float:
    return float(text) if text not in ("", None) else math.nan


def old_rule(row: dict) -> tuple[bool, bool] | None:
    """(passed, contains the claim) under the old rule, or None where it did not check the claim."""
    tolerance = OLD_TOLERANCE.get(row["claim"])
    if tolerance is None:
        return None
    claim, low, high = _number(row["published"]), _number(row["interval_low"]), _number(row["interval_high"])
    if math.isnan(low) or math.isnan(high):
        mean = _number(row["reproduced"])
        return abs(mean - claim) <= tolerance, False
    return low - tolerance <= claim <= high + tolerance, low <= claim <= high


def table(rows: list[dict]) -> list[str]:
    groups = defaultdict(list)
    for row in rows:
        if row.get("verdict"):
            groups[(row["claim"], row["stop"])].append(row)
    lines = [
        "| claim | stop | checks | old rule: passed, contains the claim | new rule |",
        "|---|---|---|---|---|",
    ]
    for (claim, stop), members in groups.items():
        old = [old_rule(row) for row in members]
        checked = [result for result in old if result is not None]
        passed, contain = sum(result[0] for result in checked), sum(result[1] for result in checked)
        old_text = f"{passed} passed, {contain} contain" if checked else "not checked"
        verdicts = Counter(row["verdict"] for row in members)
        new_text = ", ".join(f"{count} {verdict}" for verdict, count in sorted(verdicts.items()))
        lines.append(f"| {claim} | {stop or '-'} | {len(members)} | {old_text} | {new_text} |")
    total = Counter(row["verdict"] for members in groups.values() for row in members)
    lines.append(f"\n{sum(total.values())} DEM checks: " + ", ".join(f"{n} {v}" for v, n in sorted(total.items())))
    return lines


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("checks", nargs="?", default="results/checks.csv")
    arguments = parser.parse_args()
    with open(arguments.checks, newline="") as handle:
        print("\n".join(table(list(csv.DictReader(handle)))))


if __name__ == "__main__":
    main()
