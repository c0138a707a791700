"""The SLURM test starts daemons and takes minutes: it runs in `make test-slurm` (a step of
its own in .ci/run), or whenever pytest is asked for tests/slurm by path, and is left out of
`make test`, which collects every test under tests/."""

from pathlib import Path

import pytest

HERE = Path(__file__).resolve().parent


def requested(config) -> bool:
    """True when the command line names this folder or a file in it."""
    for argument in config.args:
        path = (Path(config.invocation_params.dir) / argument.split("::")[0]).resolve()
        if path == HERE or HERE in path.parents:
            return True
    return False


def pytest_ignore_collect(collection_path, config):
    if Path(collection_path).resolve() != Path(__file__).resolve() and not requested(config):
        return True
    return None


TIMINGS = pytest.StashKey[dict]()


@pytest.fixture(scope="session")
def slurm_timings(pytestconfig) -> dict:
    """Seconds of the test's phases, printed at the end of the run (README quotes them)."""
    return pytestconfig.stash.setdefault(TIMINGS, {})


def pytest_terminal_summary(terminalreporter, config):
    timings = config.stash.get(TIMINGS, None)
    if timings:
        terminalreporter.write_line(
            "SLURM test: " + ", ".join(f"{name} {seconds:.1f} s" for name, seconds in timings.items())
        )
