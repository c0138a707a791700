import sys

sys.stderr = open(snakemake.log[0], "w")

import json
from pathlib import Path

import jinja2
import pandas as pd
import yaml

import narrowbackfill
from narrowbackfill.io import write_text
from narrowbackfill.reporting import report
from narrowbackfill.reporting.build_clock import build_clock
from narrowbackfill.reporting.plotting import layout_warning
from narrowbackfill.runs.dem_cost import COST_TARGET_RATIO, cost_floor, cost_rows, yade_throughput
from narrowbackfill.workflow.contracts import YADE_RULES
from narrowbackfill.workflow.figures import registry as figure_registry

config = snakemake.params.config
with open(snakemake.input.paper) as stream:
    paper = yaml.safe_load(stream)
with open(snakemake.input.captions) as stream:
    captions = yaml.safe_load(stream)

from narrowbackfill.workflow.scenes import wall_seeds

seeds = wall_seeds(config["dem"], config["dem"]["fidelities"][config["fidelity"]])
registry = figure_registry(config["analytic"]["cases"])
figures = []
for png, csv in zip(snakemake.input.figures, snakemake.input.figure_data):
    name = Path(png).stem
    entry = registry[name]
    case = config["analytic"]["cases"].get(entry.parameters.get("case"), {})
    measured_note = ""
    if entry.measured:
        measured = Path("config/measured") / f"{entry.measured}.csv"
        measured_note = (
            f"Measured points: {measured} (user supplied)."
            if measured.is_file()
            else f"No measured points were supplied (no {measured}); the paper's measurements "
            "are not available to this project and none are invented."
        )
    variables = {
        "config": config,
        "case": case,
        "study": config["analytic"]["study"],
        "measured_note": measured_note,
        "seeds": seeds,
    }
    figures.append(
        {
            "name": name,
            "title": captions[name]["title"],
            "caption": jinja2.Template(captions[name]["caption"]).render(**variables),
            "image": report.data_uri(png, "image/png"),
            "csv": report.data_uri(csv, "text/csv"),
            "csv_name": Path(csv).name,
            "layout_warning": layout_warning(png),
        }
    )

checks = pd.read_csv(snakemake.input.checks)
dem_runs = pd.read_csv(snakemake.input.dem_summary)
ensemble = pd.read_csv(snakemake.input.ensemble)
table2 = report.table2_frame(
    pd.read_csv(snakemake.input.table2),
    paper["table2"],
    ensemble,
    {scene: config["dem"]["scenes"][scene]["b"] for scene in config["dem"]["figures"]["width_scenes"]},
    config["fidelity"],
)
resultants = pd.concat(
    [pd.read_csv(path).assign(case=Path(path).stem.replace("_resultants", "")) for path in snakemake.input.resultants],
    ignore_index=True,
)
runtimes = report.runtime_rows(snakemake.input.benchmarks)
samples = {}
for path in snakemake.input.samples:
    with open(path) as stream:
        samples[Path(path).parent.name] = json.load(stream)
records = {}
for name in ("wall_metas", "biaxial_metas", "biaxial_samples"):
    records[name] = []
    for path in snakemake.input[name]:
        with open(path) as stream:
            records[name].append(json.load(stream))
dem_cost = cost_rows(
    list(samples.values()), records["wall_metas"], records["biaxial_metas"], records["biaxial_samples"]
)
angles = pd.read_csv(snakemake.input.scene_angles)
scene_table = report.scene_rows(config, angles)
claims = report.claim_sentences(checks)
calibration_table = pd.read_csv(snakemake.input.calibration_table)
differences = report.differences_from_paper(config, paper["dem_model"], angles, dem_runs, calibration_table)
fidelity = {"name": config["fidelity"], **config["dem"]["fidelities"][config["fidelity"]]}

study = None
if "study_points" in snakemake.input.keys():  # fidelity_study.include_in_report
    import json

    from narrowbackfill.study import prose

    study_points = pd.read_csv(snakemake.input.study_points, keep_default_na=False, na_values=[""])
    study_points["named_level"] = study_points["named_level"].fillna("")
    with open(snakemake.input.study_recommendation) as stream:
        recommendation = json.load(stream)
    headings, rows = prose.report_rows(study_points)
    study = {
        "config": config["fidelity_study"],
        "headings": headings,
        "rows": rows,
        "recommendations": prose.recommendation_text(study_points, recommendation),
        "noise_k": recommendation["noise_k"],
        "rankine_phi_deg": recommendation.get("rankine_phi_deg"),
        "image": report.data_uri(snakemake.input.study_figure, "image/png"),
        "csv": report.data_uri(snakemake.input.study_figure_data, "text/csv"),
    }

environment = jinja2.Environment(
    loader=jinja2.FileSystemLoader(Path(snakemake.input.template).parent),
    autoescape=jinja2.select_autoescape(["html", "j2"]),
)
html = environment.get_template(Path(snakemake.input.template).name).render(
    config=config,
    config_yaml=yaml.safe_dump(config, sort_keys=False),
    figures=figures,
    checks=checks.to_dict("records"),
    checks_csv=report.data_uri(snakemake.input.checks, "text/csv"),
    table2_csv=report.table_uri(table2),
    version=narrowbackfill.__version__,
    strict_failed=int(((~checks["passed"]) & checks["strict"]).sum()),
    table2=table2,
    resultants=resultants,
    runtimes=runtimes,
    dem_runs=dem_runs,
    fidelity=fidelity,
    ensemble=ensemble,
    claims=claims,
    verdicts=report.verdict_counts(checks),
    total_seconds=float(runtimes["seconds"].sum()),
    packages=report.locked_packages("environment.lock"),
    debian=report.debian_pins("environment.lock"),
    commit=report.git_commit(),
    environment=report.environment_summary(),
    study=study,
    dem_cost=dem_cost,
    cost_target_ratio=COST_TARGET_RATIO,
    cost_floor=cost_floor(list(samples.values()), dem_cost),
    throughput=yade_throughput(records["wall_metas"], records["biaxial_metas"]),
    build=build_clock(runtimes, YADE_RULES),
    calibration=calibration_table,
    samples=report.sample_rows(samples),
    scene_table=scene_table,
    differences=differences,
)
write_text(html, snakemake.output[0])
