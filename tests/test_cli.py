import json
import subprocess
import sys

import pytest

from narrowbackfill.cli import main

ARGS = ["solve", "--H", "8.5", "--b", "3", "--gamma", "18", "--phi", "30", "--delta", "20"]


def test_json_output_has_the_documented_keys(capsys):
    assert main(ARGS + ["--json"]) == 0
    output = json.loads(capsys.readouterr().out)
    assert set(output) == {"K", "theta_deg", "b0", "h", "E_h", "M", "h0", "h0_over_H"}
    assert output["theta_deg"] == pytest.approx(60.0)
    assert output["h0_over_H"] == pytest.approx(0.3803, abs=1e-4)


def test_profile_is_given_as_lists(capsys):
    assert main(ARGS + ["--json", "--profile", "5"]) == 0
    profile = json.loads(capsys.readouterr().out)["profile"]
    assert profile["z"] == pytest.approx([0.0, 2.125, 4.25, 6.375, 8.5])
    assert len(profile["sigma_x"]) == 5 and profile["sigma_x"][0] == 0.0


def test_table_output_names_units(capsys):
    assert main(ARGS + ["--method", "coulomb"]) == 0
    out = capsys.readouterr().out
    assert "method: coulomb" in out and "kN/m" in out and "h0_over_H" in out


def test_undefined_fields_are_null_in_json(capsys):
    assert main(ARGS + ["--method", "arching", "--json"]) == 0
    output = json.loads(capsys.readouterr().out)
    assert output["theta_deg"] is None and output["b0"] is None


def test_bad_argument_exits_non_zero_with_the_message():
    completed = subprocess.run(
        [sys.executable, "-m", "narrowbackfill", *ARGS[:-2], "--delta", "35"], capture_output=True, text=True
    )
    assert completed.returncode != 0
    assert "delta = 35 is outside the allowed range [0, phi] deg with phi = 30" in completed.stderr


def test_unknown_method_is_refused_by_the_parser():
    completed = subprocess.run(
        [sys.executable, "-m", "narrowbackfill", *ARGS, "--method", "terzaghi"], capture_output=True, text=True
    )
    assert completed.returncode != 0 and "terzaghi" in completed.stderr
