"""Pieces of the self-contained HTML report: embedded files, tables, provenance."""

from __future__ import annotations

import base64
import datetime
import importlib.metadata
import platform
import re
import subprocess
from pathlib import Path

import numpy as np
import pandas as pd


def data_uri(path, mime: str) -> str:
    """The file as a data: URI, so the report needs no file beside it."""
    return _bytes_uri(Path(path).read_bytes(), mime)


def table_uri(frame: pd.DataFrame) -> str:
    """A table as a CSV data: URI, for a download link inside the report."""
    return _bytes_uri(frame.to_csv(index=False).encode("utf-8"), "text/csv")


def _bytes_uri(data: bytes, mime: str) -> str:
    return f"data:{mime};base64,{base64.b64encode(data).decode('ascii')}"


def locked_packages(lock_path) -> list[dict]:
    """Name, pinned version and installed version of every package in environment.lock."""
    rows = []
    for line in Path(lock_path).read_text().splitlines():
        match = re.match(r"^([A-Za-z0-9_.\-]+)==([^\s\\;]+)", line)
        if match:
            name, pinned = match.groups()
            try:
                installed = importlib.metadata.version(name)
            except importlib.metadata.PackageNotFoundError:
                installed = "not installed"
            rows.append({"package": name, "pinned": pinned, "installed": installed})
    return rows


def debian_pins(lock_path) -> list[dict]:
    """Debian packages pinned in the lock's header, with the version dpkg reports."""
    rows = []
    for line in Path(lock_path).read_text().splitlines():
        match = re.match(r"^# debian: ([^=\s]+)=(\S+)", line)
        if match:
            name, pinned = match.groups()
            result = subprocess.run(
                ["dpkg-query", "-W", "-f=${Version}", name], capture_output=True, text=True, check=False
            )
            rows.append({"package": name, "pinned": pinned, "installed": result.stdout.strip() or "not installed"})
    return rows


def git_commit(directory=".") -> str:
    """The commit the report was built from, marked when the work tree had changes."""

    def git(*args):
        return subprocess.run(["git", *args], cwd=directory, capture_output=True, text=True, check=False).stdout.strip()

    commit = git("rev-parse", "HEAD")
    if not commit:
        return "not a git checkout"
    dirty = git("status", "--porcelain", "--untracked-files=no")
    return commit + (" (with uncommitted changes)" if dirty else "")


def runtime_rows(benchmark_paths) -> pd.DataFrame:
    """Run time and peak memory per job from Snakemake's benchmark TSV files, and when each job
    ended (ended_s, epoch s: the file's modification time; Snakemake writes it as the job ends)."""
    rows = []
    for path in benchmark_paths:
        path = Path(path)
        table = pd.read_csv(path, sep="\t")
        rule = path.parent.name if path.parent.name != "benchmarks" else path.stem
        job = path.stem if path.parent.name != "benchmarks" else ""
        rows.append(
            {
                "rule": rule,
                "job": job,
                "seconds": float(table["s"].iloc[0]),
                "max_rss_MB": float(table["max_rss"].iloc[0]) if "max_rss" in table else float("nan"),
                "ended_s": path.stat().st_mtime,
            }
        )
    return pd.DataFrame(rows, columns=["rule", "job", "seconds", "max_rss_MB", "ended_s"])


def environment_summary() -> dict:
    return {
        "python": platform.python_version(),
        "platform": platform.platform(),
        "built": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
    }


def table2_frame(
    reproduced: pd.DataFrame,
    published: dict,
    ensemble: pd.DataFrame | None = None,
    dem_widths: dict | None = None,
    fidelity: str = "",
) -> pd.DataFrame:
    """Table 2 with the published rows and the reproduced ones, widths as columns, plus averages.
    ensemble (the DEM seed ensemble) adds per stop a row of the seed-mean h0/H of the scenes of
    dem_widths (scene -> configured width b, m, before any geometry scaling of the fidelity) and a
    row of its standard error (n seeds)."""
    widths = [float(width) for width in published["widths"]]
    labels = {
        "coulomb": "Coulomb theory (published)",
        "experiment": "Experimental study [1] (published)",
        "presented_approach": "Presented approach (published)",
    }
    rows = []
    for key, label in labels.items():
        rows.append(
            {
                "method": label,
                **{f"{w:g} m": v for w, v in zip(widths, published["rows"][key])},
                "average": published["averages"][key],
            }
        )
    reproduced_labels = {
        "coulomb": "Coulomb theory (reproduced)",
        "rankine": "Rankine theory (reproduced)",
        "paper": "Presented approach (reproduced)",
    }
    for method, label in reproduced_labels.items():
        subset = reproduced[reproduced["method"] == method]
        values = {f"{w:g} m": v for w, v in zip(subset["b_m"], subset["h0_over_H"])}
        rows.append({"method": label, **values, "average": subset["h0_over_H"].mean()})
    if ensemble is not None:
        shown = ensemble[ensemble["scene"].isin(list(dem_widths or {}))]
        for stop in sorted(shown["stop"].unique()):
            subset = shown[shown["stop"] == stop]
            n = int(subset["n_seeds"].min())
            means = {
                f"{dem_widths[scene]:g} m": v for scene, v in zip(subset["scene"], subset["h0_over_H_relaxed_mean"])
            }
            errors = {
                f"{dem_widths[scene]:g} m": v for scene, v in zip(subset["scene"], subset["h0_over_H_relaxed_se"])
            }
            rows.append(
                {
                    "method": f"DEM, {stop} stop (fidelity {fidelity}, mean of {n} seeds)",
                    **means,
                    "average": subset["h0_over_H_relaxed_mean"].mean(),
                }
            )
            rows.append(
                {
                    "method": f"DEM, {stop} stop: standard error of the mean",
                    **errors,
                    "average": float((subset["h0_over_H_relaxed_se"] ** 2).sum() ** 0.5 / len(subset)),
                }
            )
    frame = pd.DataFrame(rows)
    widths_shown = sorted(
        (column for column in frame.columns if column.endswith(" m")), key=lambda column: float(column[:-2])
    )
    return frame[["method", *widths_shown, "average"]]


def sample_rows(samples: dict[str, dict]) -> pd.DataFrame:
    """Measured properties of each deposit (name -> sample.json) as built, before any wall motion."""
    rows = [
        {
            "deposit": name,
            "b_m": sample["b_m"],
            "H_m": sample["H_m"],
            "discs_fill": sample["n_fill"],
            "discs_cushion": sample["n_cushion"],
            "radius_min_m": sample["radius_min_m"],
            "radius_max_m": sample["radius_max_m"],
            "gamma_kN_m3": sample["gamma_kN_m3"],
            "gamma_target_kN_m3": sample["gamma_target_kN_m3"],
            "porosity": sample["porosity"],
            "porosity_interior": sample["porosity_interior"],
            "coordination": 2.0 * sample["n_contacts"] / sample["n_particles"],
        }
        for name, sample in sorted(samples.items())
    ]
    return pd.DataFrame(rows)


def differences_from_paper(
    config: dict,
    published: dict,
    angles: pd.DataFrame,
    dem_runs: pd.DataFrame,
    calibration_table: pd.DataFrame | None = None,
) -> list[dict]:
    """What this reproduction does differently from the paper's DEM (paper.yaml dem_model), each
    with the paper's choice, the configured one and the reason; generated from the config, the
    scene angles and the DEM summary, so that a changed config changes the list."""
    fidelity = config["dem"]["fidelities"][config["fidelity"]]
    return [
        *_model_differences(config, published),
        *_loading_differences(config, published, dem_runs),
        *_preparation_differences(config, published),
        *_figure_differences(config, published),
        fill_friction_row(fidelity, published, angles, calibration_table),
    ]


def _model_differences(config: dict, published: dict) -> list[dict]:
    """The software, the disc radii, the deposition and the geometry."""
    dem, fidelity_name = config["dem"], config["fidelity"]
    fidelity = dem["fidelities"][fidelity_name]
    material = dem["material"]
    rows = [
        {
            "item": "software",
            "paper": published["software"],
            "here": "YADE 2023.02a (Debian), 2-D discs, linear contacts in series, Coulomb friction",
            "why": "open source and scriptable; the contact law is the PFC linear model (workflow/yade/README.md)",
        }
    ]
    scale = fidelity["radius_scale"]
    radii = f"{material['radius_min'] * scale:.3g}-{material['radius_max'] * scale:.3g} m"
    if scale != 1 or fidelity["min_particles_across"] > 0:
        rows.append(
            {
                "item": "disc radii",
                "paper": f"{published['radius_min']}-{published['radius_max']} m",
                "here": f"{radii} (radius scale {scale:g}, capped so that {fidelity['min_particles_across']:g} "
                f"mean diameters fit across b)",
                "why": f'cost: fidelity "{fidelity_name}"; the paper fidelity uses the paper\'s radii',
            }
        )
    if fidelity["n_layers"] != published["n_layers"] or fidelity["tolerance"] != published["tolerance"]:
        rows.append(
            {
                "item": "deposition",
                "paper": f"{published['n_layers']} layers, tolerance {published['tolerance']:g}",
                "here": f"{fidelity['n_layers']} layers, tolerance {fidelity['tolerance']:g}",
                "why": f'cost: fidelity "{fidelity_name}"',
            }
        )
    if fidelity["geometry_scale"] != 1:
        rows.append(
            {
                "item": "geometry",
                "paper": f"H = {published['H']} m, cushion {published['cushion']} m",
                "here": f"scaled by {fidelity['geometry_scale']:g}",
                "why": "a smoke test of the machinery, not the physics",
            }
        )
    return rows


def _loading_differences(config: dict, published: dict, dem_runs: pd.DataFrame) -> list[dict]:
    """The wall speed and where the wall stops."""
    dem = config["dem"]
    fidelity = dem["fidelities"][config["fidelity"]]
    rows = []
    speed = (
        f"{fidelity['wall_speed']:g} m/s"
        if "wall_speed" in fidelity and fidelity["wall_speed"] is not None
        else f"inertial number I = {fidelity['inertial_number']:g} (speed per scene in the DEM table)"
    )
    rows.append(
        {
            "item": "wall speed",
            "paper": published["wall_speed"],
            "here": speed,
            "why": "quasi-static by the inertial number over the length the wall shears, min(b, H cot theta), "
            "so that wider fills are not driven harder, nor their wedge faster than a narrower fill's",
        }
    )
    stops = dem["loading"]["stops"]
    at_paper_stop = dem_runs[dem_runs["stop"] == "paper"]
    rows.append(
        {
            "item": "wall stop",
            "paper": f"{published['wall_stop'] * 100:g} % of H",
            "here": f"{stops['paper'] * 100:g} % and {stops['plateau'] * 100:g} % of H",
            "why": f"the wall force had levelled off by {stops['paper'] * 100:g} % of H in "
            f"{int(at_paper_stop['plateau_reached'].sum())} of {len(at_paper_stop)} runs "
            "(the DEM table's plateau column); the second stop shows the active state",
        }
    )
    return rows


def _preparation_differences(config: dict, published: dict) -> list[dict]:
    """The calibration's sample and the grain friction while the layers settle."""
    fidelity = config["dem"]["fidelities"][config["fidelity"]]
    material = config["dem"]["material"]
    rows = []
    biaxial = fidelity["biaxial"]
    rows.append(
        {
            "item": "calibration sample",
            "paper": published["biaxial_sample"],
            "here": f"periodic cell {biaxial['width']:g} m x {biaxial['height']:g} m, no walls",
            "why": "no wall effects; servo on the cell (workflow/yade/BIAXIAL.md)",
        }
    )
    rows.append(
        {
            "item": "preparation",
            "paper": "walls frictionless while the layers settle, grain friction raised to "
            "its final value after the last layer; the grain friction while the "
            "layers settle is not stated",
            "here": f"grain friction {material['mu_deposit']:g} while the layers settle and in the biaxial "
            "compression, then mu_s",
            "why": "this project's reading of the paper; a frictionless preparation is dense (as the calibration's "
            "samples) and reaches the paper's friction angles; its at-rest K (the DEM table's K0) is near 1, "
            "the preparation's, not a soil's at-rest coefficient",
        }
    )
    return rows


def _figure_differences(config: dict, published: dict) -> list[dict]:
    """The widths of Figure 5 and the friction angles of Figure 6, where they differ."""
    dem = config["dem"]
    rows = []
    figures, scenes = dem["figures"], dem["scenes"]
    widths = sorted({float(scenes[name]["b"]) for name in figures["width_scenes"]})
    missing = [b for b in published["figure5_widths"] if b not in widths]
    if missing:
        rows.append(
            {
                "item": "Figure 5 widths",
                "paper": ", ".join(f"{b:g}" for b in published["figure5_widths"]) + " m",
                "here": ", ".join(f"{b:g}" for b in widths) + " m",
                "why": f"b = {', '.join(f'{b:g}' for b in missing)} m left out of dem.figures.width_scenes; "
                "add scenes to dem.scenes and dem.figures.width_scenes to run them",
            }
        )
    phis = sorted({float(scenes[name]["phi"]) for name in figures["phi_scenes"] if "phi" in scenes[name]})
    if phis != sorted(published["figure6_phis"]):
        rows.append(
            {
                "item": "Figure 6 friction angles",
                "paper": ", ".join(f"{p:g}" for p in published["figure6_phis"]) + " deg",
                "here": (", ".join(f"{p:g}" for p in phis) + " deg declared") if phis else "scenes state mu_s",
                "why": "as configured in dem.figures.phi_scenes",
            }
        )
    return rows


def fill_friction_row(
    fidelity: dict, published: dict, angles: pd.DataFrame, calibration_table: pd.DataFrame | None
) -> dict:
    """The friction angle of the fill: what the scenes declare, the mu_s the calibration gives them
    and the angle that mu_s has, and how far the calibration can be trusted (its rate against the
    rate measured to be converged, what the lateral servo held)."""
    from narrowbackfill.dem.biaxial import CONVERGED_INERTIAL_NUMBER

    here = []
    declared = angles[angles["phi_declared_deg"].notna()] if "phi_declared_deg" in angles else angles.iloc[0:0]
    stated = angles.drop(declared.index)
    if len(declared):
        here.append(
            f"scenes declare phi = {declared['phi_declared_deg'].min():.1f}-{declared['phi_declared_deg'].max():.1f}"
            f" deg; the calibration gives their mu_s = {declared['mu_s'].min():.3g}-{declared['mu_s'].max():.3g},"
            f" whose calibrated phi is {declared['phi_deg'].min():.1f}-{declared['phi_deg'].max():.1f} deg"
            + (
                f" (standard error up to {declared['phi_se_deg'].max():.2f} deg)"
                if declared["phi_se_deg"].notna().any()
                else " (one seed: no standard error)"
            )
        )
    if len(stated):
        here.append(
            f"scenes stating mu_s get phi = {stated['phi_deg'].min():.1f}-{stated['phi_deg'].max():.1f} deg "
            "from the calibration"
        )
    why = (
        "mu_s is calibrated by periodic biaxial tests with the Cundall-Strack law (YADE's ViscEl law errs across a "
        "periodic boundary; workflow/yade/BIAXIAL.md)"
    )
    rate = fidelity["biaxial"].get("inertial_number")
    if rate is not None and rate <= CONVERGED_INERTIAL_NUMBER * (1 + 1e-9):
        why += (
            f"; its inertial number {rate:g} is at or below {CONVERGED_INERTIAL_NUMBER:g}, the rate whose seed-mean "
            "peak lies within 0.5 deg of an eight times slower test's (benchmarks/bench_biaxial_rate.py)"
        )
    elif rate is not None:
        why += (
            f"; its inertial number {rate:g} is above {CONVERGED_INERTIAL_NUMBER:g}, the rate measured to be "
            "converged: the peak phi comes out high by up to a degree (fidelity level's choice, for speed)"
        )
    if calibration_table is not None and "sigma_3_max_abs_rel_deviation" in calibration_table:
        worst = float(calibration_table["sigma_3_max_abs_rel_deviation"].max())
        why += f"; the lateral servo held sigma_3 within {worst:.2%} of the confining stress in every test"
    return {
        "item": "friction angle of the fill",
        "paper": f"{published['friction_angle_at_mu_s_1_5']:g} deg at mu_s = 1.5; "
        f"{published['figure5_scenes']}; {published['figure6_scenes']}",
        "here": "; ".join(here),
        "why": why,
    }


def scene_rows(config: dict, angles: pd.DataFrame, seeds_run: dict | None = None) -> pd.DataFrame:
    """The wall scenes: width, what they declare, the mu_s they run at, the friction angle
    that mu_s has by the calibration (with its standard error), the seeds they ran (seeds_run:
    scene -> seeds, from the runs; default the configured list) and the figures (from the figure
    registry) and tables that show them."""
    from narrowbackfill.plan import figures, scenes

    groups = config["dem"]["figures"]
    fidelity = config["dem"]["fidelities"][config["fidelity"]]
    shown_in = {
        entry.label: figures.scenes_shown(entry, groups)
        for entry in figures.registry(config["analytic"]["cases"]).values()
        if entry.in_report
    }
    shown_in["Table 2"] = set(groups["width_scenes"])  # its DEM columns
    rows = []
    for row in angles.itertuples():
        scene = config["dem"]["scenes"][row.scene]
        rows.append(
            {
                "scene": row.scene,
                "b_m": scene["b"],
                "declared": row.declared,
                "mu_s": row.mu_s,
                "phi_deg": row.phi_deg,
                "phi_se_deg": row.phi_se_deg,
                "phi_source": row.phi_source,
                "seeds": ", ".join(
                    str(seed)
                    for seed in (
                        (seeds_run or {}).get(row.scene)
                        or ([scene["seed"]] if "seed" in scene else scenes.wall_seeds(config["dem"], fidelity))
                    )
                ),
                "shown_in": ", ".join(name for name, members in shown_in.items() if row.scene in members),
            }
        )
    return pd.DataFrame(rows)


def verdict_counts(rows: pd.DataFrame) -> dict:
    """How many DEM checks agree, differ or are undecided, and how many agree after Holm's correction."""
    dem = rows[rows["claim"].fillna("") != ""]
    counts = dem["verdict"].value_counts()
    return {
        "total": int(len(dem)),
        **{verdict: int(counts.get(verdict, 0)) for verdict in ("agrees", "differs", "undecided")},
        "agrees_in_family": int(dem["agrees_in_family"].astype(bool).sum()),
    }


def _count_phrase(rows: pd.DataFrame) -> str:
    counts = verdict_counts(rows)
    return f"{counts['agrees']} agree, {counts['differs']} differ, {counts['undecided']} undecided of {counts['total']}"


def _needed(rows: pd.DataFrame) -> str:
    """What the undecided rows would need: a range of seeds per scene, and how many would never
    decide at their estimates (inf) or have no scatter to project from (one seed)."""
    needed = rows.loc[rows["verdict"] == "undecided", "seeds_needed"].astype(float)
    if not len(needed):
        return ""
    finite = needed[np.isfinite(needed)]
    parts = []
    if len(finite):
        low, high = int(finite.min()), int(finite.max())
        parts.append(f"the undecided would need {low if low == high else f'{low}-{high}'} seeds per scene")
    if (needed == np.inf).any():
        parts.append(f"{int((needed == np.inf).sum())} would stay undecided with any number, at their estimates")
    if needed.isna().any():
        few = int(needed.isna().sum())
        parts.append(f"{few} {'has' if few == 1 else 'have'} fewer than two values: no scatter to project from")
    return "; " + "; ".join(parts)


#: What a claim's rows do not show by themselves, said with its sentence.
CLAIM_CAVEATS = {
    "slip_angle_width": " The widths are resolved with different numbers of discs across, and a coarser resolution "
    "steepens theta (the fidelity study): a trend here may be the resolution. The resolution control at b = 2 m "
    "(docs/levers.md, run outside the build) did not decide it: at the paper's radii most of its fields showed no "
    "surface or band to measure. So the report does not say that the width changes the angle.",
    "method_E_h": " The published method puts the retaining wall's mobilised friction on both walls.",
    "method_two_walls_E_h": " Each wall carries the friction it mobilised in the DEM (the stable wall much less).",
}


def claim_sentences(checks: pd.DataFrame) -> list[dict]:
    """Per claim of the paper the DEM checks test (checks.CLAIMS, in its order), one sentence per
    claim: per stop, how many of its checks agree, differ or are undecided, the verdict of the
    claim over every width at once where there is one, and the seeds the undecided would need."""
    from narrowbackfill.reporting.paper_checks import CLAIMS

    out = []
    checks = checks.fillna({"claim": "", "scene": "", "stop": ""})
    for tag, claim in CLAIMS.items():
        rows = checks[checks["claim"] == tag]
        if not len(rows):
            continue
        parts = []
        for stop, at_stop in rows.groupby("stop", sort=True):
            where = f"at the {stop} stop" if stop else "in the calibration"
            single = at_stop[at_stop["scene"] != "every width"]
            text = f"{where}, {_count_phrase(single)}"
            if len(single) == 1:
                row = single.iloc[0]
                interval = (
                    f"90 % interval {row['interval90_low']:.4g} to {row['interval90_high']:.4g}"
                    if np.isfinite(row["interval90_low"])
                    else "no interval"
                )
                text = f"{where}, {row['verdict']}: {row['reproduced']:.4g} ({interval}, n = {int(row['n'])}) "
                text += f"against {row['published']:.4g}"
                text += f" +- {row['margin']:g}" if row["direction"] == "equal" else " (one-sided)"
            for row in at_stop[at_stop["scene"] == "every width"].itertuples():
                text += f"; at every width at once {row.verdict} (mean over the widths {row.reproduced:.4g})"
            parts.append(text + _needed(at_stop))
        sentence = "; ".join(parts)
        out.append({"claim": claim, "sentence": sentence[0].upper() + sentence[1:] + "." + CLAIM_CAVEATS.get(tag, "")})
    return out


def seed_count(ensemble: pd.DataFrame) -> str:
    """The seeds per scene as a caption says it: "3", or "2-4" where scenes ran different numbers
    (seeds on demand)."""
    counts = ensemble["n_seeds"].astype(int)
    low, high = int(counts.min()), int(counts.max())
    return f"{low}" if low == high else f"{low}-{high}"


def seed_round_tables(rounds: list[dict]) -> dict | None:
    """What the rounds of seeds on demand did (their round*.json, in order): per round the
    particle-steps spent before it, granted by it and the scenes it sent on; per scene (the last
    round) the seeds run, the verdicts of its claims, why it stopped and the seeds a decision would
    need. None without rounds (a fixed list of seeds)."""
    if not rounds:
        return None
    per_round = [
        {
            "round": entry["round"],
            "spent_particle_steps": entry["spent_particle_steps"],
            "granted_particle_steps": entry["granted_particle_steps"],
            "continued": [scene for scene, plan in entry["scenes"].items() if not plan["stop"]],
        }
        for entry in rounds
    ]
    last = rounds[-1]
    scenes = []
    for scene, plan in last["scenes"].items():
        verdicts = list(plan["verdicts"].values())
        scenes.append(
            {
                "scene": scene,
                "seeds": plan["seeds"],
                "agrees": verdicts.count("agrees"),
                "differs": verdicts.count("differs"),
                "undecided": verdicts.count("undecided"),
                "undecided_claims": [claim for claim, verdict in plan["verdicts"].items() if verdict == "undecided"],
                "reason": plan["reason"] or "",
                "seeds_needed": plan["seeds_needed"],
            }
        )
    return {
        "design": last["design"],
        "ceiling_particle_steps": last["ceiling_particle_steps"],
        "rounds": per_round,
        "scenes": scenes,
    }
