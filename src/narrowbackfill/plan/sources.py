"""The source files each kind of job reads as an input: a change to one reruns exactly those jobs.

Paths are relative to the project root, as Snakemake (run from the root) and the rules see them;
``code_sources(root)`` globs the root it is given, so the tests can ask from anywhere.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

# The one reader of the runs' records (meta.json, sample.json, slip.json): a change to it reruns
# every table built from them.
RUN_RECORD_SOURCES = ("src/narrowbackfill/runs/dem_cost.py", "src/narrowbackfill/runs/records.py")
# The biaxial test's own files: only the calibration runs them.
BIAXIAL_SOURCES = ("workflow/yade/biaxial.py", "workflow/yade/_scene.py", "src/narrowbackfill/dem/biaxial.py")
# What measures the host's YADE rate (host_rate; its bare O.run loop is the rate quoted everywhere).
HOST_RATE_SCRIPT = "benchmarks/bench_dem.py"


@dataclass(frozen=True)
class Sources:
    #: the analytical solver (the theory subpackage): a change reruns the analytical jobs
    solver: list[str]
    #: the YADE scripts and the dem subpackage but the biaxial test: a change reruns the wall scenes
    dem_engine: list[str]
    #: what the biaxial tests run: a change reruns the calibration
    calibration_engine: list[str]
    run_records: list[str]
    study: list[str]


def _python_files(root: Path, folder: str, leave_out: str | None = None) -> list[str]:
    return sorted(str(path.relative_to(root)) for path in (root / folder).glob("*.py") if path.name != leave_out)


def code_sources(root: Path | str = ".") -> Sources:
    root = Path(root)
    dem_package = _python_files(root, "src/narrowbackfill/dem", leave_out="biaxial.py")
    return Sources(
        solver=_python_files(root, "src/narrowbackfill/theory"),
        dem_engine=sorted(_python_files(root, "workflow/yade", leave_out="biaxial.py") + dem_package),
        calibration_engine=sorted([*BIAXIAL_SOURCES, *dem_package]),
        run_records=list(RUN_RECORD_SOURCES),
        study=_python_files(root, "src/narrowbackfill/study") + list(RUN_RECORD_SOURCES),
    )
