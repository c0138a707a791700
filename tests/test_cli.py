import csv
import io
import json
import subprocess
import sys
from pathlib import Path

import pytest

from narrowbackfill import __version__
from narrowbackfill.cli import main
from narrowbackfill.theory.methods import METHODS

ROOT = Path(__file__).resolve().parents[1]
# make setup writes the console script beside the environment's python (the tests run in it).
CONSOLE_SCRIPT = Path(sys.executable).parent / "narrowbackfill"

ARGS = ["solve", "--H", "8.5", "--b", "3", "--gamma", "18", "--phi", "30", "--delta", "20"]
INPUT_KEYS = ["H_m", "b_m", "gamma_kN_m3", "phi_deg", "delta_deg", "q_kPa"]
RESULT_KEYS = ["K", "theta_deg", "b0", "h_m", "E_h_kN_per_m", "M_kN_m_per_m", "h0_m", "h0_over_H"]
HEADER = "case,H_m,b_m,gamma_kN_m3,phi_deg,delta_deg,q_kPa"
GOOD_ROWS = ["wall A,8.5,3,18,30,20,0", "wall B,6,2,19,35,20,10"]


def write_batch(tmp_path, *lines, name="cases.csv") -> Path:
    path = tmp_path / name
    path.write_text("\n".join(lines) + "\n")
    return path


def read_csv(text: str) -> list[dict]:
    return list(csv.DictReader(io.StringIO(text)))


# --- One case from the flags (issue 25 renamed the JSON keys: the unit joins each name) ---


def test_json_output_has_the_documented_unit_suffixed_keys(capsys):
    assert main(ARGS + ["--json"]) == 0
    output = json.loads(capsys.readouterr().out)
    assert list(output) == ["method", *INPUT_KEYS, *RESULT_KEYS]
    assert output["method"] == "paper" and output["H_m"] == 8.5 and output["q_kPa"] == 0.0
    assert output["theta_deg"] == pytest.approx(60.0)
    assert output["h0_over_H"] == pytest.approx(0.3803, abs=1e-4)
    assert output["h0_m"] == pytest.approx(output["h0_over_H"] * 8.5)


def test_profile_is_given_as_lists(capsys):
    assert main(ARGS + ["--json", "--profile", "5"]) == 0
    profile = json.loads(capsys.readouterr().out)["profile"]
    assert profile["z_m"] == pytest.approx([0.0, 2.125, 4.25, 6.375, 8.5])
    assert len(profile["sigma_x_kPa"]) == 5 and profile["sigma_x_kPa"][0] == 0.0


def test_table_output_names_units(capsys):
    assert main(ARGS + ["--method", "coulomb"]) == 0
    out = capsys.readouterr().out
    assert "method: coulomb" in out and "kN/m" in out and "h0_over_H" in out


def test_method_all_sets_every_method_side_by_side(capsys):
    assert main(ARGS + ["--method", "all"]) == 0
    header = capsys.readouterr().out.splitlines()[1].split()
    assert header == list(METHODS)


def test_undefined_fields_are_null_in_json(capsys):
    assert main(ARGS + ["--method", "arching", "--json"]) == 0
    output = json.loads(capsys.readouterr().out)
    assert output["theta_deg"] is None and output["b0"] is None


def test_an_infinite_width_is_strict_json(capsys):
    assert main(["solve", "--H", "8.5", "--b", "inf", "--gamma", "18", "--phi", "30", "--delta", "20", "--json"]) == 0
    output = json.loads(capsys.readouterr().out, parse_constant=pytest.fail)
    assert output["b_m"] == "inf" and output["h_m"] == 0.0


def test_undefined_fields_are_empty_in_csv(capsys):
    assert main(ARGS + ["--method", "arching", "--csv"]) == 0
    (row,) = read_csv(capsys.readouterr().out)
    assert row["theta_deg"] == "" and row["b0"] == "" and float(row["E_h_kN_per_m"]) > 0


def test_bad_argument_exits_non_zero_with_the_message():
    completed = subprocess.run(
        [sys.executable, "-m", "narrowbackfill", *ARGS[:-2], "--delta", "35"], capture_output=True, text=True
    )
    assert completed.returncode == 2
    assert "delta = 35 is outside the allowed range [0, phi] deg with phi = 30" in completed.stderr


def test_unknown_method_is_refused_by_the_parser():
    completed = subprocess.run(
        [sys.executable, "-m", "narrowbackfill", *ARGS, "--method", "terzaghi"], capture_output=True, text=True
    )
    assert completed.returncode != 0 and "terzaghi" in completed.stderr


def test_version_is_the_package_version(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(["--version"])
    assert exit_.value.code == 0
    assert capsys.readouterr().out.strip() == f"narrowbackfill {__version__}" == "narrowbackfill 0.2.0"


# --- Batches ---


def test_installed_command_solves_a_batch_with_every_method_as_csv(tmp_path):
    assert CONSOLE_SCRIPT.is_file(), f"{CONSOLE_SCRIPT} missing: run make setup"
    batch = write_batch(tmp_path, HEADER, *GOOD_ROWS)
    completed = subprocess.run(
        [str(CONSOLE_SCRIPT), "solve", "--batch", str(batch), "--method", "all", "--csv"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert completed.returncode == 0, completed.stderr
    rows = read_csv(completed.stdout)
    assert list(rows[0]) == ["row", "case", "method", *INPUT_KEYS, *RESULT_KEYS]
    assert [(row["row"], row["method"]) for row in rows] == [(r, m) for r in ("1", "2") for m in METHODS]
    assert {row["case"] for row in rows if row["row"] == "2"} == {"wall B"}
    assert {row["gamma_kN_m3"] for row in rows if row["row"] == "2"} == {"19"}
    paper = next(row for row in rows if row["row"] == "1" and row["method"] == "paper")
    assert float(paper["h0_over_H"]) == pytest.approx(0.3803, abs=1e-4)


def test_installed_command_prints_the_version():
    completed = subprocess.run([str(CONSOLE_SCRIPT), "--version"], capture_output=True, text=True)
    assert completed.returncode == 0 and completed.stdout.strip() == f"narrowbackfill {__version__}"


def test_batch_json_keys_carry_units_and_a_method_column_chooses_per_row(tmp_path, capsys):
    batch = write_batch(
        tmp_path, "H_m,b_m,gamma_kN_m3,phi_deg,delta_deg,method", "8.5,3,18,30,20,", "8.5,3,18,30,20,rankine"
    )
    assert main(["solve", "--batch", str(batch), "--json", "--method", "coulomb"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert [row["method"] for row in rows] == ["coulomb", "rankine"]
    assert list(rows[0]) == ["row", "case", "method", *INPUT_KEYS, *RESULT_KEYS]
    # q_kPa left out is no surcharge; b0 is undefined in the classic theories.
    assert rows[0]["q_kPa"] == 0.0 and rows[0]["b0"] is None and rows[0]["case"] is None


def test_bad_rows_are_refused_with_row_key_value_and_range_and_nothing_is_written(tmp_path, capsys):
    batch = write_batch(tmp_path, HEADER, GOOD_ROWS[0], "wall C,8.5,3,18,95,20,0", "", "wall D,8.5,three,18,30,35,0")
    output = tmp_path / "results.csv"
    assert main(["solve", "--batch", str(batch), "--method", "all", "--csv", "--output", str(output)]) == 2
    err = capsys.readouterr().err
    assert "2 of 3 rows refused, nothing written" in err
    # Rows count from 1 below the header, blank lines skipped; the file's line beside.
    assert "row 2 (line 3): phi_deg = 95 is outside the allowed range (0, 90) deg" in err
    assert "row 3 (line 5): b_m = 'three' is not a number (allowed range (0, inf] m)" in err
    assert "row 3 (line 5): delta_deg = 35 is outside the allowed range [0, phi] deg with phi = 30" in err
    assert not output.exists() and list(tmp_path.iterdir()) == [batch]


def test_skip_bad_writes_the_good_rows_and_lists_the_bad(tmp_path, capsys):
    batch = write_batch(tmp_path, HEADER, GOOD_ROWS[0], "wall C,-1,3,18,30,20,0", GOOD_ROWS[1])
    output = tmp_path / "results.csv"
    assert main(["solve", "--batch", str(batch), "--csv", "--skip-bad", "--output", str(output)]) == 3
    err = capsys.readouterr().err
    assert "1 of 3 rows skipped (--skip-bad), the other 2 written" in err
    assert "row 2 (line 3): H_m = -1 is outside the allowed range (0, inf) m" in err
    assert [(row["row"], row["case"]) for row in read_csv(output.read_text())] == [("1", "wall A"), ("3", "wall B")]


def test_skip_bad_with_no_good_row_writes_nothing(tmp_path, capsys):
    batch = write_batch(tmp_path, HEADER, "wall C,-1,3,18,30,20,0")
    output = tmp_path / "results.csv"
    assert main(["solve", "--batch", str(batch), "--csv", "--skip-bad", "--output", str(output)]) == 2
    assert "no good row, nothing written" in capsys.readouterr().err and not output.exists()


def test_a_misspelt_column_is_named_with_the_right_one(tmp_path, capsys):
    batch = write_batch(tmp_path, "H_m,b_m,gamma_kN_m3,phi,delta_deg", "8.5,3,18,30,20")
    assert main(["solve", "--batch", str(batch), "--csv"]) == 2
    err = capsys.readouterr().err
    assert "column 'phi' is not known (did you mean 'phi_deg'?)" in err
    assert "column 'phi_deg' is missing" in err


def test_a_row_with_a_cell_too_many_or_an_unknown_method_is_refused(tmp_path, capsys):
    batch = write_batch(
        tmp_path, "H_m,b_m,gamma_kN_m3,phi_deg,delta_deg,method", "8.5,3,18,30,20,paper,1", "8.5,3,18,30,20,terzaghi"
    )
    assert main(["solve", "--batch", str(batch), "--csv"]) == 2
    err = capsys.readouterr().err
    assert "row 1 (line 2): 7 cells for the 6 columns of the header" in err
    assert "row 2 (line 3): method = 'terzaghi' is not one of" in err


def test_batch_and_case_flags_do_not_mix(capsys):
    with pytest.raises(SystemExit) as exit_:
        main(ARGS + ["--batch", "cases.csv"])
    assert exit_.value.code == 2 and "leave out --H --b --gamma --phi --delta" in capsys.readouterr().err


def test_a_spreadsheet_export_with_a_byte_order_mark_is_read(tmp_path, capsys):
    batch = tmp_path / "cases.csv"
    batch.write_text("\ufeff" + HEADER + "\r\n" + GOOD_ROWS[0] + "\r\n", encoding="utf-8")
    assert main(["solve", "--batch", str(batch), "--csv"]) == 0
    assert read_csv(capsys.readouterr().out)[0]["case"] == "wall A"
