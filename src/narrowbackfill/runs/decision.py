"""The decision rule of the DEM checks: a claim agrees, differs or is undecided at a margin that
was fixed before the runs (config/paper.yaml, ``decision``).

For a claim that the DEM quantity equals ``claim`` to within ``margin``:

- **agrees**: the 90 % two-sided interval of the estimate lies inside claim +- margin (two
  one-sided t tests at 5 % each, TOST): the data show the difference is smaller than the margin;
- **differs**: the 95 % two-sided interval lies entirely above claim + margin or entirely below
  claim - margin: the data show a difference larger than the margin;
- **undecided**: neither. A wide interval that contains the claim is undecided, not agreement.

For a directional claim (the quantity exceeds ``claim``; a trend with a sign): agrees when the
one-sided 95 % lower bound (the 90 % interval's lower end) lies above claim + margin, differs when
the 95 % interval's upper end lies below claim - margin.

Each decision carries the seeds a decision would need at the observed scatter and estimate: the
smallest number of seeds per scene at which the same estimate and scatter would decide (the
standard error shrinks as 1 / sqrt(seeds), the degrees of freedom grow with the runs).

Pure functions, numpy and scipy only. Units are the quantity's own.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence

import numpy as np

#: Confidence of the agreement interval (TOST at 5 % on each side) and of the difference interval.
AGREE_CONFIDENCE = 0.90
DIFFER_CONFIDENCE = 0.95
#: The search for the seeds a decision needs stops here (beyond it: inf, not worth running).
MAX_SEEDS = 1000
VERDICTS = ("agrees", "differs", "undecided")


@functools.lru_cache(maxsize=4096)
def _t(probability: float, dof) -> float:
    from scipy.stats import t

    return float(t.ppf(probability, dof))


def _interval(estimate: float, se: float, dof: float, confidence: float) -> tuple[float, float]:
    if not (math.isfinite(estimate) and math.isfinite(se) and dof > 0):
        return math.nan, math.nan
    half = _t(0.5 + confidence / 2.0, dof) * se
    return estimate - half, estimate + half


def _verdict(low90, high90, low95, high95, claim: float, margin: float, direction: str) -> str:
    if not all(math.isfinite(v) for v in (low90, high90, low95, high95)):
        return "undecided"
    if direction == "equal":
        if claim - margin <= low90 and high90 <= claim + margin:
            return "agrees"
        if low95 > claim + margin or high95 < claim - margin:
            return "differs"
    elif direction == "greater":
        if low90 > claim + margin:
            return "agrees"
        if high95 < claim - margin:
            return "differs"
    else:
        raise ValueError(f"direction = {direction!r}; allowed 'equal' or 'greater'")
    return "undecided"


def judged(
    estimate,
    se,
    dof,
    claim,
    margin,
    direction="equal",
    agree_confidence=AGREE_CONFIDENCE,
    differ_confidence=DIFFER_CONFIDENCE,
):
    """(verdict, agreement interval, difference interval) of one estimate; by default the 90 %
    and 95 % intervals of the rule above (runs.sequential asks for stricter ones)."""
    agree = _interval(estimate, se, float(dof), agree_confidence)
    differ = _interval(estimate, se, float(dof), differ_confidence)
    return _verdict(*agree, *differ, claim, margin, direction), agree, differ


def p_agrees(estimate: float, se: float, dof: float, claim: float, margin: float, direction: str = "equal") -> float:
    """p-value of the agreement test (TOST: the larger of the two one-sided p-values; one-sided
    for a directional claim); nan without an interval."""
    if not (math.isfinite(estimate) and math.isfinite(se) and se > 0 and dof > 0):
        return math.nan
    from scipy.stats import t

    if direction == "greater":
        return float(t.sf((estimate - (claim + margin)) / se, dof))
    lower = float(t.sf((estimate - (claim - margin)) / se, dof))
    upper = float(t.cdf((estimate - (claim + margin)) / se, dof))
    return max(lower, upper)


def decide(
    estimate: float,
    se: float,
    dof: float,
    claim: float,
    margin: float,
    direction: str = "equal",
    seeds: int | None = None,
    groups: int = 1,
    agree_confidence: float = AGREE_CONFIDENCE,
    differ_confidence: float = DIFFER_CONFIDENCE,
) -> dict:
    """The verdict of one estimate (a seed mean, a pooled mean, a slope) with its standard error
    and degrees of freedom against claim +- margin, its intervals, the agreement p-value, whether
    the difference interval excludes the claimed value itself, and the seeds (per scene; ``seeds``
    now, ``groups`` scenes in the estimate) a decision would need at this estimate and scatter.
    The intervals are the fixed rule's 90 % and 95 % unless a sequential design asks for stricter
    ones (runs.sequential.look_confidences); the ``interval90`` keys hold the agreement interval
    and the ``interval`` keys the difference interval at whatever confidences were asked for."""
    verdict, (low90, high90), (low95, high95) = judged(
        estimate, se, dof, claim, margin, direction, agree_confidence, differ_confidence
    )
    excludes = bool(math.isfinite(low95) and not (low95 <= claim <= high95))
    needed = (
        seeds_needed(estimate, se, dof, claim, margin, direction, seeds, groups, agree_confidence, differ_confidence)
        if seeds
        else math.nan
    )
    return {
        "verdict": verdict,
        "margin": margin,
        "se": se,
        "dof": dof,
        "interval90_low": low90,
        "interval90_high": high90,
        "interval_low": low95,
        "interval_high": high95,
        "p_agrees": p_agrees(estimate, se, dof, claim, margin, direction),
        "excludes_claim": excludes,
        "seeds_needed": needed,
    }


def seeds_needed(
    estimate: float,
    se: float,
    dof: float,
    claim: float,
    margin: float,
    direction: str = "equal",
    seeds: int = 1,
    groups: int = 1,
    agree_confidence: float = AGREE_CONFIDENCE,
    differ_confidence: float = DIFFER_CONFIDENCE,
) -> float:
    """Smallest seeds per scene (>= the current ``seeds``) at which this estimate, with its
    standard error scaled by sqrt(seeds / n) and ``groups`` more degrees of freedom per added
    seed, would be decided (by default at the fixed rule's intervals); inf when none up to MAX_SEEDS
    would (the estimate sits at the margin's edge), nan without a scatter (one seed)."""
    if not (math.isfinite(estimate) and math.isfinite(se) and dof > 0 and seeds):
        return math.nan
    for n in range(max(int(seeds), 2), MAX_SEEDS + 1):
        scaled = se * math.sqrt(seeds / n)
        more = dof + groups * (n - seeds)
        verdict = judged(estimate, scaled, more, claim, margin, direction, agree_confidence, differ_confidence)[0]
        if verdict != "undecided":
            return float(n)
    return math.inf


def mean_and_se(values: Sequence[float]) -> tuple[float, float, float, int]:
    """(mean, standard error, degrees of freedom n - 1, n) of the finite values (ensemble's
    seed_statistics: nan where undefined)."""
    from narrowbackfill.runs.ensemble import seed_statistics

    stats = seed_statistics(values)
    return stats["mean"], stats["se"], float(max(stats["n"] - 1, 0)), stats["n"]


def scene_model(values: Sequence[float], scenes: Sequence) -> dict:
    """Scenes as fixed effects, seeds as the unit: each scene's mean with the standard error from
    the variance pooled over the scenes (degrees of freedom runs - scenes, so that a claim made
    at every width has more than n - 1 of them), and the average over the scenes of their means
    with its standard error. Scenes with one finite value add a mean, not a variance.
    Returns {'scenes': {scene: (mean, se, n)}, 'mean', 'se', 'dof', 'runs', 'groups',
    'seeds_per_scene' (the smallest n)}."""
    values = np.asarray(values, dtype=float)
    scenes = np.asarray(scenes, dtype=object)
    finite = np.isfinite(values)
    names = list(dict.fromkeys(scenes[finite]))
    groups = {name: values[finite & (scenes == name)] for name in names}
    residual = sum(float(np.sum((group - group.mean()) ** 2)) for group in groups.values())
    runs = int(sum(group.size for group in groups.values()))
    dof = float(runs - len(groups))
    s = math.sqrt(residual / dof) if dof > 0 else math.nan
    per_scene = {name: (float(g.mean()), s / math.sqrt(g.size), int(g.size)) for name, g in groups.items()}
    k = len(groups)
    mean = float(np.mean([m for m, _, _ in per_scene.values()])) if k else math.nan
    se = s * math.sqrt(sum(1.0 / n for _, _, n in per_scene.values())) / k if k else math.nan
    smallest = min((n for _, _, n in per_scene.values()), default=0)
    return {
        "scenes": per_scene,
        "mean": mean,
        "se": se,
        "dof": dof,
        "runs": runs,
        "groups": k,
        "seeds_per_scene": smallest,
    }


def slope(x: Sequence[float], y: Sequence[float]) -> tuple[float, float, float, int]:
    """Least-squares slope of y on x over the runs (each run a separate packing), its standard
    error and degrees of freedom n - 2, and n; nan where undefined."""
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    keep = np.isfinite(x) & np.isfinite(y)
    x, y = x[keep], y[keep]
    n = int(x.size)
    sxx = float(np.sum((x - x.mean()) ** 2)) if n else 0.0
    if n < 2 or sxx == 0.0:
        return math.nan, math.nan, 0.0, n
    value = float(np.sum((x - x.mean()) * (y - y.mean())) / sxx)
    if n < 3:
        return value, math.nan, 0.0, n
    residual = y - y.mean() - value * (x - x.mean())
    return value, math.sqrt(float(np.sum(residual**2)) / (n - 2) / sxx), float(n - 2), n


def holm(p_values: Sequence[float]) -> np.ndarray:
    """Holm's step-down adjusted p-values of a family (nan entries are not in the family and stay
    nan): a check whose adjusted p is at most 5 % is decided at a 5 % family-wise error."""
    p = np.asarray(p_values, dtype=float)
    adjusted = np.full_like(p, np.nan)
    index = np.flatnonzero(np.isfinite(p))
    m = index.size
    if m == 0:
        return adjusted
    order = index[np.argsort(p[index], kind="stable")]
    running = 0.0
    for rank, i in enumerate(order):
        running = max(running, min(1.0, (m - rank) * p[i]))
        adjusted[i] = running
    return adjusted
