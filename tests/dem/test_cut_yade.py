"""workflow/yade/cut.py: a narrower fill cut from a wider deposit of the same seed (issue 15)."""

from __future__ import annotations

import json

import pytest
from dem_helpers import SMOKE_DEPOSIT, run_script

pytestmark = pytest.mark.dem

CUT_WIDTH_M = 0.5


@pytest.fixture(scope="module")
def cut(smoke_deposit, tmp_path_factory):
    out = tmp_path_factory.mktemp("cut")
    spec = {**json.loads(SMOKE_DEPOSIT.read_text()), "b_m": CUT_WIDTH_M}
    (out.parent / "cut_spec.json").write_text(json.dumps(spec))
    proc = run_script("cut.py", "--spec", out.parent / "cut_spec.json", "--source", smoke_deposit["dir"], "--out", out)
    return {
        "dir": out,
        "stderr": proc.stderr,
        "spec": spec,
        "source": json.loads((smoke_deposit["dir"] / "sample.json").read_text()),
    }


def test_a_cut_fill_is_a_complete_deposit_of_the_narrower_width(cut):
    sample = json.loads((cut["dir"] / "sample.json").read_text())
    assert sorted(path.name for path in cut["dir"].iterdir()) == ["layers.npz", "sample.json", "state.yade.gz"]
    assert sample["complete"] and sample["b_m"] == CUT_WIDTH_M
    assert {key: sample["spec"][key] for key in cut["spec"]} == cut["spec"]  # defaults filled
    assert sample["gamma_kN_m3"] == pytest.approx(cut["spec"]["gamma_target_kN_m3"], rel=0.01)
    assert sample["highest_disc_top_m"] >= sample["fill_top_m"] - 2 * cut["spec"]["radius_max_m"]
    origin = sample["cut_from"]
    assert origin["b_m"] == cut["source"]["b_m"] and origin["spec_hash"] == cut["source"]["spec_hash"]
    # fewer discs, about in proportion to the width; the slump into the gap at the new wall topped up
    assert 0.4 < sample["n_particles"] / cut["source"]["n_particles"] * cut["source"]["b_m"] / CUT_WIDTH_M < 1.2
    assert origin["removed_discs"] > 0 and origin["top_up_discs"] > 0 and origin["slump_m"] > 0
    assert abs(sample["porosity"] - cut["source"]["porosity"]) < 0.05
    assert [phase["phase"] for phase in sample["phase_steps"]] == ["cut settle", "top-up", "rescale"]
    assert "[cut]" in cut["stderr"]


def test_a_cut_is_refused_from_a_deposit_that_is_not_wider_or_of_other_particles(smoke_deposit, tmp_path):
    base = json.loads(SMOKE_DEPOSIT.read_text())
    for change, key in (({"b_m": 1.2}, "'b_m'"), ({"b_m": CUT_WIDTH_M, "radius_max_m": 0.06}, "'radius_max_m'")):
        (tmp_path / "spec.json").write_text(json.dumps({**base, **change}))
        proc = run_script(
            "cut.py",
            "--spec",
            tmp_path / "spec.json",
            "--source",
            smoke_deposit["dir"],
            "--out",
            tmp_path / "out",
            check=False,
        )
        assert proc.returncode == 2 and key in proc.stderr
        assert not (tmp_path / "out" / "sample.json").exists()
