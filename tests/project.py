"""A copy of the project to run Snakemake in, and Snakemake's command line (the workflow tests,
the scheduler-resource test and the SLURM test use them)."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
PROJECT_FILES = (
    "Snakefile",
    "config",
    "workflow",
    "profiles",
    "notebooks",
    "report",
    "src",
    "environment.lock",
    # benchmarks/bench_dem.py: the host-rate jobs run it
    "benchmarks",
)


def copy_project(destination: Path) -> Path:
    destination.mkdir(parents=True, exist_ok=True)
    for name in PROJECT_FILES:
        source = ROOT / name
        if source.is_dir():
            shutil.copytree(
                source, destination / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc", ".ipynb_checkpoints")
            )
        else:
            shutil.copy2(source, destination / name)
    return destination


def snakemake(directory: Path, *arguments, check=True):
    completed = subprocess.run(
        [*SNAKEMAKE, "--workflow-profile", "workflow/profiles/default", "--cores", "2", *arguments],
        cwd=directory,
        capture_output=True,
        text=True,
    )
    if check and completed.returncode != 0:
        raise AssertionError(f"snakemake {' '.join(arguments)} failed:\n{completed.stdout}\n{completed.stderr}")
    return completed


def planned_jobs(directory: Path, *arguments) -> dict:
    """Rule -> job count of a dry run."""
    output = snakemake(directory, *arguments, "-n", "--quiet", "rules").stdout
    counts = {}
    for line in output.splitlines():
        match = re.match(r"^([A-Za-z_][A-Za-z0-9_]*)\s+(\d+)$", line.strip())
        if match and match.group(1) != "total":
            counts[match.group(1)] = int(match.group(2))
    return counts
