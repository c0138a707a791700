"""Helpers of the DEM tests: paths and running workflow/yade scripts with Debian's python."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
if str(REPO / "src") not in sys.path:  # outside the venv (its .pth adds src/)
    sys.path.insert(0, str(REPO / "src"))

YADE_PYTHON = "/usr/bin/python3"
YADE_DIR = REPO / "workflow" / "yade"
SMOKE_DEPOSIT = YADE_DIR / "smoke_deposit.json"
SMOKE_TRANSLATE = YADE_DIR / "smoke_translate.json"
SMOKE_BIAXIAL = YADE_DIR / "smoke_biaxial.json"


def yade_available() -> bool:
    return Path("/usr/lib/x86_64-linux-gnu/yade-double/py/yade").exists() and Path(YADE_PYTHON).exists()


def run_script(name, *args, timeout=300, check=True):
    """Run workflow/yade/<name> with Debian's python; returns CompletedProcess."""
    return run_yade_python(YADE_DIR / name, *args, timeout=timeout, check=check)


def run_yade_python(path, *args, timeout=300, check=True):
    """Run the script at path (a YADE one: workflow/yade/, benchmarks/) with Debian's python;
    returns CompletedProcess."""
    name = Path(path).name
    proc = subprocess.run(
        [YADE_PYTHON, str(path), *map(str, args)],
        capture_output=True,
        text=True,
        timeout=timeout,
        env={**os.environ, "PYTHONHASHSEED": "0"},
    )
    if check and proc.returncode != 0:
        raise AssertionError(f"{name} {args} failed ({proc.returncode}):\n{proc.stderr[-4000:]}")
    return proc


def write_spec(path, base, **changes):
    spec = json.loads(Path(base).read_text())
    spec.update(changes)
    Path(path).write_text(json.dumps(spec))
    return path
