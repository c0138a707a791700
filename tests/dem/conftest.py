"""Fixtures of the DEM tests. YADE runs go through subprocess with Debian's /usr/bin/python3;
one smoke deposit and one smoke translation are shared by the whole session."""

from __future__ import annotations

import shutil
import sys
import time
from pathlib import Path

import pytest

sys.path.insert(0, str(Path(__file__).resolve().parent))
from dem_helpers import SMOKE_DEPOSIT, SMOKE_TRANSLATE, run_script, write_spec, yade_available  # noqa: E402


@pytest.fixture(scope="session")
def smoke_deposit(tmp_path_factory):
    if not yade_available():
        pytest.skip("YADE (Debian package) not installed")
    out = tmp_path_factory.mktemp("deposit")
    start = time.monotonic()
    proc = run_script("deposit.py", "--spec", SMOKE_DEPOSIT, "--out", out)
    return {"dir": out, "seconds": time.monotonic() - start, "stderr": proc.stderr}


@pytest.fixture(scope="session")
def smoke_translate(smoke_deposit, tmp_path_factory):
    out = tmp_path_factory.mktemp("translate")
    start = time.monotonic()
    proc = run_script("translate.py", "--spec", SMOKE_TRANSLATE, "--deposit", smoke_deposit["dir"], "--out", out)
    return {"dir": out, "seconds": time.monotonic() - start, "stderr": proc.stderr}


@pytest.fixture(scope="session")
def frictionless_deposit(smoke_deposit, tmp_path_factory):
    """A smoke deposit settled without friction (the default build's preparation), the only kind
    whose discs a wall run may re-create in strips."""
    folder = tmp_path_factory.mktemp("frictionless")
    spec = write_spec(folder / "deposit.json", SMOKE_DEPOSIT, mu_deposit=0.0)
    run_script("deposit.py", "--spec", spec, "--out", folder / "deposit")
    return folder / "deposit"


@pytest.fixture
def deposit_copy(smoke_deposit, tmp_path):
    """A private copy of the shared deposit (for tests that must not touch it)."""
    target = tmp_path / "deposit"
    shutil.copytree(smoke_deposit["dir"], target)
    return target
