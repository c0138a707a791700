import copy
from pathlib import Path

import pytest
import yaml

from narrowbackfill.workflow.config import ConfigError, validate_config

ROOT = Path(__file__).resolve().parents[2]
SCHEMA = ROOT / "workflow/schemas/config.schema.yaml"
DEFAULT = yaml.safe_load((ROOT / "config/config.yaml").read_text())


def validated(change):
    config = copy.deepcopy(DEFAULT)
    change(config)
    return validate_config(config, SCHEMA)


def test_default_config_is_valid_and_defaults_are_filled():
    config = copy.deepcopy(DEFAULT)
    del config["analytic"]["profile_points"]
    del config["analytic"]["study"]["q"]
    validate_config(config, SCHEMA)
    assert config["analytic"]["profile_points"] == 201
    assert config["analytic"]["study"]["q"] == 0.0


@pytest.mark.parametrize(
    "change, message",
    [
        (lambda c: c["analytic"]["study"].update(phi=95), "analytic.study.phi = 95: allowed range (0, 90) deg"),
        (lambda c: c["analytic"]["study"].update(b=-1), "analytic.study.b = -1: allowed range (0, 1000] m"),
        (lambda c: c["analytic"]["study"].update(phii=30), "analytic.study.phii: unknown key"),
        (lambda c: c.update(fidelty="smoke"), "fidelty: unknown key"),
        (lambda c: c["analytic"]["study"].update(H="high"), "analytic.study.H = 'high': must be of type number"),
        (lambda c: c["analytic"]["study"].update(delta=35), "analytic.study: delta = 35 is outside the allowed range"),
        (lambda c: c["analytic"]["sweeps"]["delta"].append(40), "analytic.sweeps.delta[4]: delta = 40"),
        (lambda c: c["analytic"]["location"]["phi"].update(to=10), "analytic.location.phi.to = 10: must exceed"),
        (lambda c: c["analytic"]["cases"]["case1"].pop("H"), "analytic.cases.case1: 'H' is a required property"),
        # beyond what discs without rolling resistance reach at any mu_s: refused before any job
        (lambda c: c["dem"]["scenes"]["b3_phi30"].update(phi=60.0), "dem.scenes.b3_phi30.phi = 60.0: above"),
    ],
)
def test_bad_config_gives_one_line_naming_the_key(change, message):
    with pytest.raises(ConfigError) as error:
        validated(change)
    assert message in str(error.value)
    assert "\n" not in str(error.value)
