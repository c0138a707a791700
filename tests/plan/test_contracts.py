"""The file contracts (narrowbackfill.plan.contracts): names round-trip, templates are the rules' own."""

from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from narrowbackfill.plan import contracts

ROOT = Path(__file__).resolve().parents[2]
# Widths, pressures and friction coefficients as a config writes them: a few significant digits.
values = st.decimals(min_value="0.01", max_value="999", places=2).map(float)
seeds = st.integers(min_value=0, max_value=20_000_000)


@given(values, seeds)
def test_a_deposit_name_parses_back_to_its_width_and_seed(b_m, seed):
    assert contracts.parse_deposit_name(contracts.deposit_name(b_m, seed)) == (b_m, seed)


@given(values, values, seeds)
def test_a_biaxial_test_name_parses_back_to_its_grid_point(mu_s, pressure_kPa, seed):
    name = contracts.biaxial_name(mu_s, pressure_kPa, seed)
    assert contracts.parse_biaxial_name(name) == (mu_s, pressure_kPa, seed)


@given(values, seeds)
def test_a_biaxial_sample_name_parses_back_to_its_pressure_and_seed(pressure_kPa, seed):
    assert contracts.parse_biaxial_sample_name(contracts.biaxial_sample_name(pressure_kPa, seed)) == (
        pressure_kPa,
        seed,
    )


@pytest.mark.parametrize(
    "parse, name",
    [
        (contracts.parse_deposit_name, "b2_phi30"),
        (contracts.parse_biaxial_name, "mu1.5_p20"),
        (contracts.parse_biaxial_sample_name, "p20_seedx"),
    ],
)
def test_a_malformed_name_is_refused_with_its_expected_shape(parse, name):
    with pytest.raises(ValueError, match="is not"):
        parse(name)


def test_a_run_folder_is_the_translate_rules_output_folder():
    assert contracts.run_folder("default", "b2_phi30", 3, "paper") == "results/dem/default/scenes/b2_phi30/seed3/paper"
    assert 'meta=f"{contracts.RUN}/meta.json"' in (ROOT / "workflow/rules/dem.smk").read_text()


def test_result_paths_are_written_in_the_contracts_module_only():
    """A path changes in one place: no rule, script or module of src/ spells one out."""
    sources = [*(ROOT / "workflow").rglob("*.smk"), *(ROOT / "workflow").rglob("*.py"), ROOT / "Snakefile"]
    sources += [path for path in (ROOT / "src").rglob("*.py") if path.name != "contracts.py"]
    spelled = [str(path.relative_to(ROOT)) for path in sources if '"results/' in path.read_text()]
    assert not spelled


def test_every_rule_takes_its_benchmark_file_from_the_contracts():
    rules = "".join(path.read_text() for path in (ROOT / "workflow/rules").glob("*.smk"))
    assert "results/benchmarks" not in rules
    for rule in contracts.BENCHMARKS:
        assert f'contracts.BENCHMARKS["{rule}"]' in rules, rule
