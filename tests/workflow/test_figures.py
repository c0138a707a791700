"""The figure registry (narrowbackfill.workflow.figures) against the notebooks, captions and config."""

import json
from pathlib import Path

import pytest
import yaml

from narrowbackfill.workflow import figures

ROOT = Path(__file__).resolve().parents[2]
CONFIG = yaml.safe_load((ROOT / "config/config.yaml").read_text())
REGISTRY = figures.registry(CONFIG["analytic"]["cases"])
# What every notebook receives from the figure rule besides its entry's inputs and parameters.
OUTPUT_PARAMETERS = {"figure", "png", "pdf", "csv"}


def notebook_parameters(path: Path) -> set[str]:
    """The names the papermill parameters cell of a notebook assigns."""
    cells = json.loads(path.read_text())["cells"]
    (cell,) = [cell for cell in cells if "parameters" in cell.get("metadata", {}).get("tags", [])]
    return {line.split("=")[0].strip() for line in "".join(cell["source"]).splitlines() if "=" in line}


def test_the_report_shows_the_papers_figures_2_to_14_and_the_supplementary_ones():
    expected = {f"fig{n:02d}" for n in range(2, 15)} | {"fig05b", "fig06b", "figS1", "figS2"}
    assert set(figures.report_figures(CONFIG["analytic"]["cases"])) == expected
    assert not REGISTRY["figStudy"].in_report


@pytest.mark.parametrize("name", sorted(REGISTRY))
def test_every_notebook_declares_what_its_entry_passes(name):
    entry = REGISTRY[name]
    path = ROOT / entry.notebook_path
    assert path.is_file(), f"{name}: no notebook {entry.notebook_path}"
    declared = notebook_parameters(path)
    passed = set(entry.inputs) | set(entry.parameters) | OUTPUT_PARAMETERS
    assert passed <= declared, f"{name}: {entry.notebook_path} does not declare {sorted(passed - declared)}"


def test_every_report_figure_has_a_caption_and_every_caption_a_figure():
    captions = yaml.safe_load((ROOT / "report/captions.yaml").read_text())
    shown = set(figures.report_figures(CONFIG["analytic"]["cases"]))
    assert shown <= set(captions)
    assert set(captions) - shown <= {"figStudy"}


def test_figures_drawn_against_measurements_take_them_as_an_input():
    for name, entry in REGISTRY.items():
        takes = any(isinstance(what, figures.Measured) for what in entry.inputs.values())
        assert takes == (entry.measured is not None), name
    assert {entry.measured for entry in REGISTRY.values() if entry.measured} == {"fig04", *CONFIG["analytic"]["cases"]}


def test_config_parameters_name_existing_keys():
    for entry in REGISTRY.values():
        for what in entry.parameters.values():
            if isinstance(what, figures.Config):
                figures.look_up(CONFIG, what.path)


def test_a_case_figure_number_taken_by_another_figure_is_refused():
    with pytest.raises(ValueError, match="fig05"):
        figures.registry({"clash": {"figure": 5, "source": "x"}})
