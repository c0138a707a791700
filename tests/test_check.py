"""make check: the analytical regression checks of config/paper.yaml in seconds, without YADE or
Snakemake, failing on a failed strict check."""

import subprocess
from pathlib import Path

import yaml

from narrowbackfill.cli import main

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "config" / "paper.yaml"


def perturbed_copy(tmp_path) -> tuple[Path, str]:
    """paper.yaml with the first strict check's published value moved by 10 times its tolerance."""
    paper = yaml.safe_load(PAPER.read_text())
    check = next(check for check in paper["checks"] if check["strict"])
    check["published"] += 10 * check["tolerance"]
    path = tmp_path / "paper.yaml"
    path.write_text(yaml.safe_dump(paper, sort_keys=False))
    return path, check["name"]


def make_check(paper: Path) -> subprocess.CompletedProcess:
    return subprocess.run(
        ["make", "--no-print-directory", "-C", str(ROOT), "check", f"PAPER={paper}"], capture_output=True, text=True
    )


def test_the_published_values_pass_with_a_table_of_every_check(capsys):
    assert main(["check", "--paper", str(PAPER)]) == 0
    out = capsys.readouterr().out
    for check in yaml.safe_load(PAPER.read_text())["checks"]:
        assert check["name"] in out
    assert "of 3 reported" in out.splitlines()[-1]


def test_a_perturbed_published_value_fails_naming_the_check(tmp_path, capsys):
    paper, name = perturbed_copy(tmp_path)
    assert main(["check", "--paper", str(paper)]) == 1
    captured = capsys.readouterr()
    assert "FAIL    yes" in captured.out and "1 strict regression check(s) failed" in captured.err
    assert f"{name}: reproduced" in captured.err


def test_make_check_passes_on_the_paper_and_fails_on_the_perturbed_copy(tmp_path):
    passed = make_check(PAPER)
    assert passed.returncode == 0, passed.stderr
    paper, name = perturbed_copy(tmp_path)
    failed = make_check(paper)
    assert failed.returncode != 0 and name in failed.stderr


def test_an_unreadable_paper_file_is_refused(tmp_path, capsys):
    assert main(["check", "--paper", str(tmp_path / "missing.yaml")]) == 2
    assert "missing.yaml: cannot run its checks" in capsys.readouterr().err
