"""The figure registry (narrowbackfill.plan.figures) against the notebooks and the config."""

import json
from pathlib import Path

import pytest
import yaml

from narrowbackfill.plan import figures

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
    assert expected <= set(figures.report_figures(CONFIG["analytic"]["cases"]))
    assert not REGISTRY["figStudy"].in_report


@pytest.mark.parametrize("name", sorted(REGISTRY))
def test_every_notebook_declares_what_its_entry_passes(name):
    entry = REGISTRY[name]
    path = ROOT / entry.notebook_path
    assert path.is_file(), f"{name}: no notebook {entry.notebook_path}"
    declared = notebook_parameters(path)
    passed = set(entry.inputs) | set(entry.parameters) | OUTPUT_PARAMETERS
    assert passed <= declared, f"{name}: {entry.notebook_path} does not declare {sorted(passed - declared)}"


@pytest.mark.parametrize("name", sorted(REGISTRY))
def test_every_caption_renders_with_the_default_config_and_names_only_what_exists(name):
    """StrictUndefined: a caption naming a key the configuration lacks fails here, not in a build."""
    import jinja2

    entry = REGISTRY[name]
    assert entry.label.startswith("Figure ") and len(entry.title) > len(entry.label) + 2
    template = jinja2.Environment(undefined=jinja2.StrictUndefined).from_string(entry.caption_template)
    variables = {
        "config": {**CONFIG, "fidelity": "default"},
        "case": CONFIG["analytic"]["cases"].get(entry.parameters.get("case"), {}),
        "study": CONFIG["analytic"]["study"],
        "measured_note": "",
        "seeds": CONFIG["dem"]["seeds"],
        "seed_count": "3",
    }
    assert "\n" not in template.render(**variables)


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


#: A figure added where the registry says a figure is added: its entry (appended to the registry
#: module of a project copy) and its notebook.
THROWAWAY_ENTRY = '''

STATIC["figX1"] = Figure(
    "fig_throwaway",
    title="Figure X1. A throwaway figure",
    caption="""
        The study case's width, b = {{ study.b }} m,
        from the schematic.
    """,
    inputs={"schematic": SCHEMATIC},
)
'''
THROWAWAY_NOTEBOOK = {
    "parameters": 'figure = "figX1"\nschematic = ""\npng = ""\npdf = ""\ncsv = ""\n',
    "body": (
        "import json\n\nimport matplotlib\n\nmatplotlib.use('Agg')\nimport matplotlib.pyplot as plt\n\n"
        "with open(schematic) as stream:\n    drawn = json.load(stream)\n"
        "figure_, axes = plt.subplots()\naxes.plot([0, 1], [0, 1])\n"
        "figure_.savefig(png)\nfigure_.savefig(pdf)\nopen(csv, 'w').write('x,y\\n0,0\\n1,1\\n')\n"
    ),
}


def write_throwaway_notebook(path: Path) -> None:
    def cell(source, tags=()):
        return {
            "cell_type": "code",
            "metadata": {"tags": list(tags)},
            "source": source,
            "outputs": [],
            "execution_count": None,
        }

    notebook = {
        "cells": [cell(THROWAWAY_NOTEBOOK["parameters"], ["parameters"]), cell(THROWAWAY_NOTEBOOK["body"])],
        "metadata": {"kernelspec": {"name": "python3", "display_name": "Python 3", "language": "python"}},
        "nbformat": 4,
        "nbformat_minor": 5,
    }
    path.write_text(json.dumps(notebook))


@pytest.mark.workflow
def test_a_figure_added_as_an_entry_and_a_notebook_reaches_the_report(tmp_path):
    """Nothing else edited: the figure rule draws it, the report takes it as an input, and the
    report's figure entry carries its title and caption."""
    import os
    import subprocess
    import sys

    from project import copy_project

    directory = copy_project(tmp_path)
    registry = directory / "src/narrowbackfill/plan/figures.py"
    registry.write_text(registry.read_text() + THROWAWAY_ENTRY)
    write_throwaway_notebook(directory / "notebooks/fig_throwaway.ipynb")
    environment = {**os.environ, "PYTHONPATH": str(directory / "src")}  # the copy's registry
    smoke = ("--config", "fidelity=smoke")
    drawn = subprocess.run(
        [sys.executable, "-m", "snakemake", "--cores", "1", "results/figures/figX1.png", *smoke],
        cwd=directory,
        env=environment,
        capture_output=True,
        text=True,
    )
    assert drawn.returncode == 0, drawn.stderr[-3000:]
    assert (directory / "results/figures/figX1.png").stat().st_size > 0
    planned = subprocess.run(
        [sys.executable, "-m", "snakemake", "-n", "results/report/index.html", *smoke],
        cwd=directory,
        env=environment,
        capture_output=True,
        text=True,
    )
    assert planned.returncode == 0, planned.stderr[-3000:]
    report_job = planned.stdout[planned.stdout.index("rule report:") :]
    assert "results/figures/figX1.png" in report_job.split("output:")[0]
    rendered = subprocess.run(
        [
            sys.executable,
            "-c",
            "import json, yaml\n"
            "from narrowbackfill.reporting import context\n"
            "from narrowbackfill.plan import figures\n"
            "config = yaml.safe_load(open('config/config.yaml'))\n"
            "registry = figures.registry(config['analytic']['cases'])\n"
            "[entry] = context.figure_entries(['results/figures/figX1.png'], ['results/figures/figX1.csv'],"
            " config, registry, seeds=[1])\n"
            "print(json.dumps([entry['title'], entry['caption']]))",
        ],
        cwd=directory,
        env=environment,
        capture_output=True,
        text=True,
    )
    assert rendered.returncode == 0, rendered.stderr[-3000:]
    study_b = yaml.safe_load((ROOT / "config/config.yaml").read_text())["analytic"]["study"]["b"]
    assert json.loads(rendered.stdout) == [
        "Figure X1. A throwaway figure",
        f"The study case's width, b = {study_b} m, from the schematic.",
    ]
