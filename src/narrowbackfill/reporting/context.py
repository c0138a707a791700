"""The report as a function of its input files: what the template is given (build_context) and
the rendered page (render). The report rule's script only reads snakemake's inputs and writes the
page; everything it knows is here, where a test can call it."""

from __future__ import annotations

import json
from collections.abc import Mapping
from pathlib import Path

import pandas as pd
import yaml

#: Where a figure kind's user-supplied measured points are looked for (relative to the project).
MEASURED_DIR = Path("config/measured")


def measured_note(measured: str | None, directory: Path = MEASURED_DIR) -> str:
    """The caption's sentence on a figure's measured points: the user's file, or that none exist."""
    if not measured:
        return ""
    path = directory / f"{measured}.csv"
    if path.is_file():
        return f"Measured points: {path} (user supplied)."
    return (
        f"No measured points were supplied (no {path}); the paper's measurements are not available to "
        "this project and none are invented."
    )


def figure_entries(pngs, csvs, config: dict, registry: Mapping, seeds, seed_count: str | None = None) -> list[dict]:
    """One entry per figure (name, title, caption rendered with its case, the image and its data as
    data URIs, the layout warning the figure carries), in the order of pngs. seed_count: the seeds
    per scene as the captions say it ("3", or "2-4" where seeds on demand ran more on some scenes;
    default the number of seeds)."""
    import jinja2

    from narrowbackfill.reporting import report_parts
    from narrowbackfill.reporting.plotting import layout_warning

    entries = []
    for png, csv in zip(pngs, csvs, strict=True):
        name = Path(png).stem
        entry = registry[name]
        variables = {
            "config": config,
            "case": config["analytic"]["cases"].get(entry.parameters.get("case"), {}),
            "study": config["analytic"]["study"],
            "measured_note": measured_note(entry.measured),
            "seeds": seeds,
            "seed_count": seed_count or str(len(seeds)),
        }
        entries.append(
            {
                "name": name,
                "title": entry.title,
                "caption": jinja2.Template(entry.caption_template).render(**variables),
                "image": report_parts.data_uri(png, "image/png"),
                "csv": report_parts.data_uri(csv, "text/csv"),
                "csv_name": Path(csv).name,
                "layout_warning": layout_warning(png),
            }
        )
    return entries


def read_json_files(paths) -> list[dict]:
    out = []
    for path in paths:
        with open(path) as stream:
            out.append(json.load(stream))
    return out


def study_section(inputs: Mapping, config: dict) -> dict | None:
    """The fidelity study's section where the report includes it (its inputs are there), or None."""
    if "study_points" not in inputs:
        return None
    from narrowbackfill.reporting import report_parts
    from narrowbackfill.study import prose

    points = pd.read_csv(inputs["study_points"], keep_default_na=False, na_values=[""])
    points["named_level"] = points["named_level"].fillna("")
    with open(inputs["study_recommendation"]) as stream:
        recommendation = json.load(stream)
    headings, rows = prose.report_rows(points)
    return {
        "config": config["fidelity_study"],
        "headings": headings,
        "rows": rows,
        "recommendations": prose.recommendation_text(points, recommendation),
        "noise_k": recommendation["noise_k"],
        "rankine_phi_deg": recommendation.get("rankine_phi_deg"),
        "image": report_parts.data_uri(inputs["study_figure"], "image/png"),
        "csv": report_parts.data_uri(inputs["study_figure_data"], "text/csv"),
    }


def build_context(inputs: Mapping, config: dict) -> dict:
    """Everything report/template.html.j2 is given, from the report rule's inputs (a mapping of
    input name to path or list of paths, as snakemake.input) and the report's config."""
    import narrowbackfill
    from narrowbackfill.plan.contracts import YADE_RULES
    from narrowbackfill.plan.figures import registry as figure_registry
    from narrowbackfill.plan.scenes import wall_seeds
    from narrowbackfill.reporting import report_parts
    from narrowbackfill.reporting.build_clock import build_clock, host_rate_summary
    from narrowbackfill.runs.dem_cost import COST_TARGET_RATIO, cost_floor, cost_rows, yade_throughput

    with open(inputs["paper"]) as stream:
        paper = yaml.safe_load(stream)
    seeds = wall_seeds(config["dem"], config["dem"]["fidelities"][config["fidelity"]])
    registry = figure_registry(config["analytic"]["cases"])
    ensemble = pd.read_csv(inputs["ensemble"])
    figures = figure_entries(
        inputs["figures"], inputs["figure_data"], config, registry, seeds, report_parts.seed_count(ensemble)
    )
    checks = pd.read_csv(inputs["checks"])
    dem_runs = pd.read_csv(inputs["dem_summary"])
    width_scenes = {scene: config["dem"]["scenes"][scene]["b"] for scene in config["dem"]["figures"]["width_scenes"]}
    table2 = report_parts.table2_frame(
        pd.read_csv(inputs["table2"]), paper["table2"], ensemble, width_scenes, config["fidelity"]
    )
    resultants = pd.concat(
        [pd.read_csv(path).assign(case=Path(path).stem.replace("_resultants", "")) for path in inputs["resultants"]],
        ignore_index=True,
    )
    runtimes = report_parts.runtime_rows(inputs["benchmarks"])
    samples = {
        Path(path).parent.name: record for path, record in zip(inputs["samples"], read_json_files(inputs["samples"]))
    }
    wall_metas = read_json_files(inputs["wall_metas"])
    biaxial_metas = read_json_files(inputs["biaxial_metas"])
    dem_cost = cost_rows(list(samples.values()), wall_metas, biaxial_metas, read_json_files(inputs["biaxial_samples"]))
    angles = pd.read_csv(inputs["scene_angles"])
    calibration_table = pd.read_csv(inputs["calibration_table"])
    throughput = yade_throughput(wall_metas, biaxial_metas)
    build = build_clock(runtimes, YADE_RULES)
    host_rates = {
        Path(path).stem: record for path, record in zip(inputs["host_rates"], read_json_files(inputs["host_rates"]))
    }
    return {
        "config": config,
        "config_yaml": yaml.safe_dump(config, sort_keys=False),
        "figures": figures,
        "checks": checks.to_dict("records"),
        "checks_csv": report_parts.data_uri(inputs["checks"], "text/csv"),
        "table2_csv": report_parts.table_uri(table2),
        "version": narrowbackfill.__version__,
        "strict_failed": int(((~checks["passed"]) & checks["strict"]).sum()),
        "table2": table2,
        "resultants": resultants,
        "runtimes": runtimes,
        "dem_runs": dem_runs,
        "fidelity": {"name": config["fidelity"], **config["dem"]["fidelities"][config["fidelity"]]},
        "ensemble": ensemble,
        "claims": report_parts.claim_sentences(checks),
        "verdicts": report_parts.verdict_counts(checks),
        "total_seconds": float(runtimes["seconds"].sum()),
        "packages": report_parts.locked_packages("environment.lock"),
        "debian": report_parts.debian_pins("environment.lock"),
        "commit": report_parts.git_commit(),
        "environment": report_parts.environment_summary(),
        "study": study_section(inputs, config),
        "seed_rounds": report_parts.seed_round_tables(read_json_files(inputs.get("seed_rounds", []))),
        "dem_cost": dem_cost,
        "cost_target_ratio": COST_TARGET_RATIO,
        "cost_floor": cost_floor(list(samples.values()), dem_cost),
        "throughput": throughput,
        "build": build,
        "host_rate": host_rate_summary(host_rates["before"], host_rates.get("after"), build, throughput),
        "calibration": calibration_table,
        "samples": report_parts.sample_rows(samples),
        "scene_table": report_parts.scene_rows(
            config, angles, {scene: sorted(set(group["seed"])) for scene, group in dem_runs.groupby("scene")}
        ),
        "differences": report_parts.differences_from_paper(
            config, paper["dem_model"], angles, dem_runs, calibration_table
        ),
    }


def render(template_path, context: dict) -> str:
    """The report page: the template (HTML autoescaped) rendered with a build_context."""
    import jinja2

    template_path = Path(template_path)
    environment = jinja2.Environment(
        loader=jinja2.FileSystemLoader(template_path.parent),
        autoescape=jinja2.select_autoescape(["html", "j2"]),
    )
    return environment.get_template(template_path.name).render(**context)
