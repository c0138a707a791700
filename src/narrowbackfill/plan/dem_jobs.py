"""Running a YADE stage from a workflow job: Debian's python3, one thread, output to the log."""

from __future__ import annotations

import os
import subprocess
import sys


def yade_environment() -> dict:
    """The job's environment for YADE: one OpenMP thread (runs repeat bit for bit), and no
    PYTHONPATH or virtual environment of the workflow leaking into Debian's interpreter."""
    environment = {
        key: value for key, value in os.environ.items() if key not in ("PYTHONPATH", "PYTHONHOME", "VIRTUAL_ENV")
    }
    environment["OMP_NUM_THREADS"] = "1"
    return environment


def run_yade_stage(python: str, script: str, arguments: list[str], log_path: str) -> None:
    """Run a workflow/yade script; its stdout and stderr are appended to the job's log.
    A failure exits the job with the stage's exit code (its message is in the log)."""
    sys.stderr.flush()
    with open(log_path, "a") as log:
        completed = subprocess.run(
            [python, script, *arguments], stdout=log, stderr=subprocess.STDOUT, env=yade_environment(), check=False
        )
    if completed.returncode != 0:
        print(f"{script} failed with exit code {completed.returncode}; see {log_path}", file=sys.stderr)
        sys.exit(completed.returncode)
