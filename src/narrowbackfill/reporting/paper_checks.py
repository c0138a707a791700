"""Regression checks of reproduced values against the published ones (config/paper.yaml)."""

from __future__ import annotations

import numpy as np

from narrowbackfill.runs import decision
from narrowbackfill.theory import analytic, classic
from narrowbackfill.theory.methods import get_method

COLUMNS = (
    "check",
    "reproduced",
    "published",
    "deviation",
    "tolerance",
    "strict",
    "passed",
    "source",
    "n",
    "interval_low",
    "interval_high",
    "verdict",
    "claim",
    "scene",
    "stop",
    "margin",
    "direction",
    "se",
    "dof",
    "interval90_low",
    "interval90_high",
    "p_agrees",
    "p_agrees_holm",
    "agrees_in_family",
    "excludes_claim",
    "seeds_needed",
)

#: Decision columns of a check that is not a DEM ensemble (the analytic checks reproduce exact
#: numbers and pass within their tolerance).
NO_INTERVAL = {key: float("nan") for key in COLUMNS[COLUMNS.index("n") :]} | {
    "verdict": "",
    "claim": "",
    "scene": "",
    "stop": "",
    "direction": "",
}

#: The paper's claims that the DEM checks test (the claim column of a check), in the report's order.
CLAIMS = {
    "calibration": "the biaxial q/p' is 0.588 at mu_s = 1.5 (Section 2.3, equation 2)",
    "slip_angle": "the slip surface rises at theta = 45 + phi/2 (Section 3, equation 3), scene by scene",
    "slip_angle_surfaces": "theta = 45 + phi/2, over every run whose field shows a surface (Section 3)",
    "slip_angle_width": "theta does not depend on the width b (Section 3)",
    "width_trend": "the active force E_h falls as the fill narrows (Sections 5-7)",
    "h0_above_third": "the resultant acts above H/3, h0/H > 1/3 (Sections 5-7, Table 2)",
    "method_E_h": "the presented approach gives the DEM's active force E_h (Sections 5-6)",
    "method_h0": "the presented approach gives the DEM's resultant height h0/H (Sections 5-6)",
    "method_two_walls_E_h": "the approach with each wall's mobilised friction gives the DEM's E_h (this project)",
    "method_two_walls_h0": "the approach with each wall's mobilised friction gives the DEM's h0/H (this project)",
}

#: Where the paper places the resultant against the classic H/3.
H0_ABOVE_THIRD_SOURCE = "Sections 5-7: h0/H = 0.37-0.43 against the classic 1/3"


def scene_angles(path) -> tuple[dict, dict]:
    """The scene-angle table (scene_angles.csv) as (scene -> phi in deg, or None where the scene
    declares no phi; scene -> the standard error of that phi in deg), the form the DEM checks
    take."""
    import pandas as pd

    angles = pd.read_csv(path)
    phi = {row.scene: (None if pd.isna(row.phi_deg) else float(row.phi_deg)) for row in angles.itertuples()}
    return phi, dict(zip(angles["scene"], angles["phi_se_deg"], strict=True))


def _broadcast(parameters: dict) -> dict:
    return {key: np.asarray(value, dtype=float) for key, value in parameters.items()}


def reproduce(check: dict) -> float:
    """The reproduced value of one check, recomputed from its own parameters."""
    quantity = check["quantity"]
    p = _broadcast(check["parameters"])
    if quantity == "min_width_rankine":
        values = classic.full_wedge_width(p["H"], analytic.slip_angle_deg(p["phi"]))
    elif quantity == "min_width_coulomb":
        values = classic.full_wedge_width(p["H"], classic.coulomb_slip_angle_deg(p["phi"], p["delta"]))
    else:
        args = (p["H"], p["b"], p["gamma"], p["phi"], p["delta"], p.get("q", 0.0))
        result = get_method(check["method"]).solve(*args)
        if quantity == "E_h_over_rankine":
            values = result.E_h / classic.rankine(*args).E_h
        elif quantity in result._fields:
            values = getattr(result, quantity)
        else:
            raise ValueError(f"quantity = {quantity!r} is not a known check quantity")
    values = np.atleast_1d(np.asarray(values, dtype=float))
    reduce = check.get("reduce")
    if reduce == "mean":
        return float(values.mean())
    if reduce == "max_deviation":
        return float(values.flat[np.argmax(np.abs(values - check["published"]))])
    if values.size != 1:
        raise ValueError(f"check {check['name']!r} gives {values.size} values: set reduce")
    return float(values[0])


def run_checks(checks: list[dict]) -> list[dict]:
    rows = []
    for check in checks:
        reproduced = reproduce(check)
        deviation = reproduced - check["published"]
        rows.append(
            {
                "check": check["name"],
                "reproduced": reproduced,
                "published": check["published"],
                "deviation": deviation,
                "tolerance": check["tolerance"],
                "strict": bool(check["strict"]),
                "passed": bool(abs(deviation) <= check["tolerance"]),
                "source": check.get("source", ""),
                **NO_INTERVAL,
            }
        )
    return rows


def failed_strict(rows) -> list[str]:
    """One readable line per strict check that failed."""
    return [
        f"{row['check']}: reproduced {row['reproduced']:.6g}, published {row['published']:.6g}, "
        f"deviation {row['deviation']:+.3g} exceeds +-{row['tolerance']:g}"
        for row in rows
        if row["strict"] and not row["passed"]
    ]


def dem_row(
    name: str,
    estimate: float,
    claim: float,
    decided: dict,
    n: int,
    source: str,
    tag: str,
    scene: str = "",
    stop: str = "",
    direction: str = "equal",
) -> dict:
    """A reported (not strict) check of a DEM result against a claimed value, decided by
    runs.decision.decide: it passes only when the verdict is 'agrees'."""
    return {
        "check": name,
        "reproduced": estimate,
        "published": claim,
        "deviation": estimate - claim,
        "tolerance": decided["margin"],
        "strict": False,
        "passed": decided["verdict"] == "agrees",
        "source": source,
        "n": n,
        "claim": tag,
        "scene": scene,
        "stop": stop,
        "direction": direction,
        **decided,
        "p_agrees_holm": float("nan"),
        "agrees_in_family": False,
    }


def seed_check(name, values, claim, margin, source, tag, scene="", stop="", direction="equal") -> dict:
    """dem_row of the mean over seeds of one scene and stop (the seed is the unit)."""
    mean, se, dof, n = decision.mean_and_se(values)
    decided = decision.decide(mean, se, dof, claim, margin, direction, seeds=n)
    return dem_row(name, mean, claim, decided, n, source, tag, scene, stop, direction)


def _kinds(group) -> str:
    kinds = list(group["theta_kind"])
    surfaces, bands = kinds.count("surface"), kinds.count("band")
    neither = len(kinds) - surfaces - bands
    return f"{surfaces} surface(s), {bands} diffuse band(s), {neither} neither, of {len(kinds)} seeds"


def _with_claimed_theta(runs, scene_phi: dict):
    runs = runs[runs["scene"].map(lambda scene: np.isfinite(scene_phi.get(scene) or np.nan))].copy()
    runs["theta_claim_deg"] = 45.0 + runs["scene"].map(scene_phi).astype(float) / 2.0
    return runs


def slip_checks(runs, scene_phi: dict, width_scenes, margin_deg: float, width_change_margin_deg: float) -> list[dict]:
    """The DEM slip angle against theta = 45 + phi/2 (equation 3): per scene and stop on the
    seeds with a surface or a band; at the plateau stop over every run with a sharp surface
    (bands and fields with neither counted apart), with and without the narrowest width; and per
    stop the change of theta over the widths of Figure 5 (slope over the runs x the width range).
    runs: runs.csv's table; scene_phi: scene -> the calibrated phi (deg) or None."""
    rows = []
    source = "Section 3, equation 3: theta = 45 + phi/2"
    runs = _with_claimed_theta(runs, scene_phi)
    for (scene, stop), group in runs.groupby(["scene", "stop"], sort=False):
        name = f"DEM slip angle, {scene} at the {stop} stop (deg; {_kinds(group)})"
        rows.append(
            seed_check(
                name,
                group["theta_deg"],
                float(group["theta_claim_deg"].iloc[0]),
                margin_deg,
                source,
                "slip_angle",
                scene,
                stop,
            )
        )
    plateau = runs[runs["stop"] == "plateau"]
    widths = plateau.loc[plateau["scene"].isin(list(width_scenes)), "b_m"]
    if len(plateau) and len(widths):
        # the narrowest width of Figure 5, where the wedge is shortest and least resolved
        narrowest = float(widths.min())
        for label, subset in (
            ("every width", plateau),
            (f"without b = {narrowest:g} m", plateau[plateau["b_m"] > narrowest]),
        ):
            surfaces = subset[subset["theta_kind"] == "surface"]
            deviation = surfaces["theta_deg"] - surfaces["theta_claim_deg"]
            mean, se, dof, n = decision.mean_and_se(deviation)
            kinds = list(subset["theta_kind"])
            name = (
                f"DEM slip angle minus 45 + phi/2 over the runs with a surface, plateau stop, {label} (deg; {n} "
                f"surfaces; {kinds.count('band')} bands and {kinds.count('none')} with neither left out, "
                f"of {len(kinds)})"
            )
            decided = decision.decide(mean, se, dof, 0.0, margin_deg, seeds=n)
            rows.append(dem_row(name, mean, 0.0, decided, n, source, "slip_angle_surfaces", "", "plateau"))
    widths = runs[runs["scene"].isin(list(width_scenes))]
    for stop, group in widths.groupby("stop", sort=True):
        found = group[np.isfinite(group["theta_deg"])]
        if found["b_m"].nunique() < 3:
            continue
        value, se, dof, n = decision.slope(found["b_m"], found["theta_deg"])
        span = float(found["b_m"].max() - found["b_m"].min())
        per_width = int(found.groupby("scene").size().min())
        decided = decision.decide(
            value * span, se * span, dof, 0.0, width_change_margin_deg, seeds=per_width, groups=found["scene"].nunique()
        )
        name = (
            f"DEM slip angle against the width, {stop} stop: change of theta over b = {found['b_m'].min():g}-"
            f"{found['b_m'].max():g} m (deg; slope over {n} runs with a surface or band x the width range, "
            f"{found['b_m'].nunique()} widths; the resolution in diameters across changes with b)"
        )
        rows.append(
            dem_row(
                name,
                value * span,
                0.0,
                decided,
                n,
                "Section 3: theta is independent of the width",
                "slip_angle_width",
                "",
                stop,
            )
        )
    return rows


def _method_values(runs, phi, two_walls: bool):
    """E_h (kN/m) and h0/H of the method for each run, at the run's measured unit weight and
    mobilised wall friction (clipped to [0, phi]: the method's range) and the calibrated phi."""
    phi = np.broadcast_to(np.asarray(phi, dtype=float), (len(runs),))
    delta = np.clip(runs["delta_mobilised_deg"].to_numpy(float), 0.0, phi)
    arguments = (runs["H_m"].to_numpy(float), runs["b_m"].to_numpy(float), runs["gamma_kN_m3"].to_numpy(float), phi)
    if two_walls:
        stable = np.clip(runs["delta_stable_deg"].to_numpy(float), 0.0, phi)
        result = analytic.solve_two_walls(*arguments, delta, stable)
    else:
        result = analytic.solve(*arguments, delta)
    return np.asarray(result.E_h, dtype=float), np.asarray(result.h0_over_H, dtype=float)


#: Step (deg) of the central difference that carries the calibration's standard error of phi into
#: the method's prediction.
PHI_STEP_DEG = 0.1


def _method_columns(group, phi: float, phi_se: float, two_walls: bool):
    """Per run: DEM E_h over the method's and DEM h0/H minus the method's; and the standard errors
    the calibration's phi adds to their means (first-order, from a central difference in phi)."""
    E, h0 = _method_values(group, phi, two_walls)
    ratio = group["E_relaxed_kN_per_m"].to_numpy(float) / E
    difference = group["h0_over_H_relaxed"].to_numpy(float) - h0
    if not np.isfinite(phi_se):
        return ratio, difference, 0.0, 0.0
    up, down = (_method_values(group, phi + sign * PHI_STEP_DEG, two_walls) for sign in (1.0, -1.0))
    dlog_E = float(np.nanmean((np.log(up[0]) - np.log(down[0])) / (2 * PHI_STEP_DEG)))
    dh0 = float(np.nanmean((up[1] - down[1]) / (2 * PHI_STEP_DEG)))
    return ratio, difference, abs(float(np.nanmean(ratio)) * dlog_E) * phi_se, abs(dh0) * phi_se


def _with_phi(se: float, phi_term: float) -> float:
    return float(np.hypot(se, phi_term)) if np.isfinite(se) else se


def method_checks(runs, scene_phi: dict, scene_phi_se: dict, scenes, stop: str, margins: dict) -> list[dict]:
    """The presented approach against the DEM, per scene of Figure 5 at one stop and over every
    width at once, in two forms: as published (the retaining wall's mobilised friction on both
    walls) and with each wall's own (theory.analytic.solve_two_walls). Per run, DEM E_h over the
    method's (claim 1) and DEM h0/H minus the method's (claim 0), the method at the run's measured
    unit weight and friction; the calibration's standard error of phi is added to each mean's.
    Over the widths, a scene model (scene fixed, seed the unit, pooled variance) decides at every
    width at once: agrees only if every width agrees, differs if one differs."""
    rows = []
    source = "Sections 5-6: the presented approach close to the DEM (margins: config/paper.yaml)"
    chosen = runs[(runs["stop"] == stop) & runs["scene"].isin(list(scenes))]
    chosen = chosen[chosen["scene"].map(lambda scene: np.isfinite(scene_phi.get(scene) or np.nan))]
    for two_walls, label, tag in (
        (False, "presented approach", "method"),
        (True, "two-wall approach", "method_two_walls"),
    ):
        pooled = {"E_h": ([], [], {}), "h0": ([], [], {})}
        for scene, group in chosen.groupby("scene", sort=False):
            phi, phi_se = float(scene_phi[scene]), float(scene_phi_se.get(scene, np.nan))
            ratio, difference, ratio_phi_se, h0_phi_se = _method_columns(group, phi, phi_se, two_walls)
            error = f" +- {phi_se:.2f}" if np.isfinite(phi_se) else " (one calibration seed: no error)"
            where = f"{scene} at the {stop} stop (phi {phi:.1f}{error} deg"
            frictions = f"delta {group['delta_mobilised_deg'].mean():.1f} deg"
            if two_walls:
                frictions += f", stable wall {group['delta_stable_deg'].mean():.1f} deg"
            for quantity, values, claim, phi_term, margin in (
                ("E_h", ratio, 1.0, ratio_phi_se, margins["E_h_ratio"]),
                ("h0", difference, 0.0, h0_phi_se, margins["h0_over_H"]),
            ):
                mean, se, dof, n = decision.mean_and_se(values)
                decided = decision.decide(mean, _with_phi(se, phi_term), dof, claim, margin, seeds=n)
                what = "DEM E_h / " if quantity == "E_h" else "DEM h0/H minus "
                name = f"{what}{label}{' E_h' if quantity == 'E_h' else ' h0/H'}, {where}, {frictions})"
                rows.append(dem_row(name, mean, claim, decided, n, source, f"{tag}_{quantity}", scene, stop))
                pooled[quantity][0].extend(values)
                pooled[quantity][1].extend([scene] * len(values))
                pooled[quantity][2][scene] = phi_term
        for quantity, (values, names, phi_terms) in pooled.items():
            if len(set(names)) >= 2:
                claim, margin = (1.0, margins["E_h_ratio"]) if quantity == "E_h" else (0.0, margins["h0_over_H"])
                rows.append(
                    every_width_row(
                        values, names, phi_terms, claim, margin, label, quantity, stop, source, f"{tag}_{quantity}"
                    )
                )
    return rows


#: The claim tags of the rows about one scene: what seeds on demand may be told to decide on.
SCENE_CLAIMS = (
    "slip_angle",
    "method_E_h",
    "method_h0",
    "method_two_walls_E_h",
    "method_two_walls_h0",
    "h0_above_third",
)


def scene_h0_rows(runs, stops) -> list[dict]:
    """h0/H > 1/3 scene by scene at each stop (one-sided, margin 0, the scene's seeds as the unit):
    the conclusion the report judges over every scene at once, asked of one scene, so that a user
    of seeds on demand can name it (a scene decides it in a few seeds where its scatter is small)."""
    rows = []
    for (scene, stop), group in runs[runs["stop"].isin(list(stops))].groupby(["scene", "stop"], sort=False):
        values = group["h0_over_H_relaxed"].to_numpy(float)
        name = f"DEM h0/H above 1/3, {scene}, {stop} stop (seed mean of {int(np.isfinite(values).sum())})"
        rows.append(
            seed_check(name, values, 1.0 / 3.0, 0.0, H0_ABOVE_THIRD_SOURCE, "h0_above_third", scene, stop, "greater")
        )
    return rows


def scene_check_rows(
    runs, scene_phi: dict, scene_phi_se: dict, width_scenes, stops, margins: dict, claims=None
) -> dict:
    """scene -> the check rows about that scene alone (its slip angle at each stop, the two methods
    against it at each method stop, its h0/H above 1/3 at each method stop), only those of
    ``claims`` (tags of SCENE_CLAIMS; None: all): what a round of seeds on demand decides on
    (runs.sequential). The rows over several scenes (every width at once, trends, conclusions)
    stay the report's."""
    rows = slip_checks(runs, scene_phi, width_scenes, margins["theta_deg"], margins["theta_width_change_deg"])
    for stop in stops:
        rows += method_checks(runs, scene_phi, scene_phi_se, width_scenes, stop, margins)
    rows += scene_h0_rows(runs, stops)
    scenes = set(runs["scene"])
    grouped: dict = {}
    for row in rows:
        # not "every width", nor "" (over several scenes)
        if row["scene"] in scenes and (claims is None or row["claim"] in claims):
            grouped.setdefault(row["scene"], []).append(row)
    return grouped


def every_width_row(values, names, phi_terms: dict, claim, margin, label, quantity, stop, source, tag) -> dict:
    """One claim at every width at once (an intersection-union test over the scene model's per-scene
    decisions): agrees if every width agrees, differs if some width differs, else undecided. The
    row's estimate and intervals are the average over the widths, its seeds needed the most any
    width needs."""
    model = decision.scene_model(values, names)
    verdicts, needed, p_values = [], [], []
    for scene, (mean, se, n) in model["scenes"].items():
        decided = decision.decide(
            mean, _with_phi(se, phi_terms[scene]), model["dof"], claim, margin, seeds=n, groups=model["groups"]
        )
        verdicts.append(decided["verdict"])
        needed.append(decided["seeds_needed"])
        p_values.append(decided["p_agrees"])
    # the widths share one calibrated phi at most through the table: its error is not averaged away
    phi_term = max(phi_terms.values()) if phi_terms else 0.0
    overall = decision.decide(model["mean"], _with_phi(model["se"], phi_term), model["dof"], claim, margin)
    overall["verdict"] = (
        "agrees" if all(v == "agrees" for v in verdicts) else "differs" if "differs" in verdicts else "undecided"
    )
    overall["seeds_needed"] = float(np.nanmax(needed)) if np.isfinite(needed).any() else float("nan")
    # the p-value of an intersection-union test is the largest of its parts'
    overall["p_agrees"] = float(np.max(p_values)) if p_values else float("nan")
    what = "DEM E_h / " if quantity == "E_h" else "DEM h0/H minus "
    name = (
        f"{what}{label}{' E_h' if quantity == 'E_h' else ' h0/H'} at every width at once, {stop} stop (scene model "
        f"over {model['groups']} widths, {model['runs']} runs, {model['dof']:g} degrees of freedom; per width: "
        f"{', '.join(verdicts)})"
    )
    return dem_row(name, model["mean"], claim, overall, model["runs"], source, tag, "every width", stop)


def conclusion_checks(runs, scene_phi: dict, width_scenes, stops) -> list[dict]:
    """The paper's conclusions tested on the DEM (directional claims, margin 0): per stop, E_h
    rises with b at fixed phi over the widths of Figure 5 narrower than the full Rankine wedge
    (slope over the runs > 0), and the resultant sits above H/3 (scene model over every scene:
    the average of the scene means of h0/H > 1/3)."""
    rows = []
    for stop in stops:
        at_stop = runs[runs["stop"] == stop]
        widths = at_stop[at_stop["scene"].isin(list(width_scenes))]
        phi = widths["scene"].map(scene_phi).astype(float)
        full_wedge = classic.full_wedge_width(widths["H_m"].to_numpy(float), analytic.slip_angle_deg(phi.to_numpy()))
        narrow = widths[widths["b_m"].to_numpy(float) <= full_wedge]
        if narrow["b_m"].nunique() >= 2:
            value, se, dof, n = decision.slope(narrow["b_m"], narrow["E_relaxed_kN_per_m"])
            per_width = int(narrow.groupby("scene").size().min())
            decided = decision.decide(
                value, se, dof, 0.0, 0.0, "greater", seeds=per_width, groups=narrow["scene"].nunique()
            )
            name = (
                f"DEM E_h against the width at fixed phi, {stop} stop: slope over b = {narrow['b_m'].min():g}-"
                f"{narrow['b_m'].max():g} m, the widths narrower than the full wedge (kN/m per m; {n} runs)"
            )
            rows.append(
                dem_row(
                    name,
                    value,
                    0.0,
                    decided,
                    n,
                    "Section 7: E_h decreases as the width decreases",
                    "width_trend",
                    "",
                    stop,
                    "greater",
                )
            )
        model = decision.scene_model(at_stop["h0_over_H_relaxed"], at_stop["scene"])
        if model["groups"]:
            decided = decision.decide(
                model["mean"],
                model["se"],
                model["dof"],
                1.0 / 3.0,
                0.0,
                "greater",
                seeds=model["seeds_per_scene"],
                groups=model["groups"],
            )
            name = (
                f"DEM h0/H above 1/3, {stop} stop (average of the scene means over {model['groups']} scenes, "
                f"{model['runs']} runs, pooled variance)"
            )
            rows.append(
                dem_row(
                    name,
                    model["mean"],
                    1.0 / 3.0,
                    decided,
                    model["runs"],
                    H0_ABOVE_THIRD_SOURCE,
                    "h0_above_third",
                    "",
                    stop,
                    "greater",
                )
            )
    return rows


def calibration_check(table, spec: dict, margin: float) -> dict:
    """The biaxial q/p' (sin of the peak phi, seed mean) at the paper's mu_s against equation 2."""
    row = table[np.isclose(table["mu_s"], spec["mu_s"])]
    mean = float(row["sin_phi_peak"].iloc[0]) if len(row) else float("nan")
    seeds = int(row["n_seeds"].iloc[0]) if len(row) else 0
    se = float(row["sin_phi_peak_se"].iloc[0]) if len(row) and "sin_phi_peak_se" in row else float("nan")
    decided = decision.decide(mean, se, seeds - 1, spec["published"], margin, seeds=seeds)
    scatter = f"standard error {se:.3f}" if np.isfinite(se) else "no seed scatter"
    name = f"Biaxial q/p' at the peak, mu_s = {spec['mu_s']:g} (mean of {seeds} seeds, {scatter})"
    return dem_row(name, mean, spec["published"], decided, seeds, spec["source"], "calibration")


def decide_family(rows: list[dict], level: float = 0.05) -> list[dict]:
    """Holm's correction over the family of DEM checks: p_agrees_holm, and agrees_in_family where
    the check still agrees at a family-wise error of ``level``."""
    dem = [row for row in rows if row["claim"]]
    for row, adjusted in zip(dem, decision.holm([row["p_agrees"] for row in dem])):
        row["p_agrees_holm"] = float(adjusted)
        row["agrees_in_family"] = bool(np.isfinite(adjusted) and adjusted <= level)
    return rows
