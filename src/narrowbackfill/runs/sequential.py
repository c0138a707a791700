"""Seeds on demand: a sequential decision that keeps the error rates of the fixed rule.

The design runs a scene's seeds in rounds, in a fixed order (1, 2, 3, ...): ``min_seeds`` first,
then ``round_seeds`` more at a time up to ``max_seeds``. After each round (a *look*) the claim is
judged by the rule of ``runs.decision`` (agrees / differs / undecided at a margin fixed before the
runs), and a scene that is decided runs no more seeds.

Looking after every round gives K chances to be wrong where the fixed design has one: judged at
the fixed rule's 90 % and 95 % intervals after each round from 3 to 10 seeds, a claim whose true
difference sits exactly at the margin is called "agrees" in about 15 % of the sequences, three
times the nominal 5 % (4,000 synthetic sequences; ``tests/runs/test_sequential.py`` checks it).
The rule here spends the error rate over the K looks the design can make (Bonferroni): each look
tests agreement at alpha / K on each side (a 1 - 2 alpha / K interval must lie inside claim +-
margin) and difference at alpha / K (a two-sided 1 - alpha / K interval must lie beyond the
margin). By the union bound the chance of a false "agrees" at any look is at most alpha,
whatever the correlation between looks, and so is that of a false "differs". It is conservative
(a decision needs more seeds than an alpha-spending bound fitted to the looks' correlation
would), and it needs no simulation to be valid. With one look (min_seeds = max_seeds) it is the
fixed rule exactly.

A scene stops when it is decided or at max_seeds. The decision depends only on the values in
seed order, so the same runs give the same seeds.

A round of the workflow (``plan_round``) looks at every scene at once: a scene's seed is its
deposit, which both stops' wall runs start from and which costs about two thirds of a seed, so a
scene runs another seed while any of its claims, at either stop, is undecided (``rejudge`` looks
at one row of the report's checks at the design's level: each claim keeps its own union bound,
since every look it is judged at is a look of the design). More seeds are granted in the config's
scene order while the projected particle-steps stay inside the build's ceiling; a deposit that
several scenes share (one width, one seed) is counted, and run, once. A scene also stops when
every claim still undecided is out of reach: at the observed estimate and scatter it would need
more than max_seeds to be decided at the design's level (``seeds_needed``). Stopping for that
(futility) can only withhold a verdict, never give one, so the error rates above still hold; it
keeps a scene whose claim sits at its margin's edge from running to the maximum for nothing.
``futility`` sets how far out of reach: more than futility x max_seeds (1,000 synthetic sequences,
seeds 3-10, sigma = margin: at a true difference at the margin the mean seeds fall from 9.8 without
it to 3.9 at futility 2 and 3.3 at 1, false agrees 2.6, 2.4 and 2.1 %; a claim that holds exactly,
sigma = margin / 2, agrees in 99, 97 and 82 % of the sequences: 2 is the default). The
workflow runs each round as a Snakemake checkpoint (workflow/rules/dem.smk, ``seed_round``).

Pure functions, numpy and scipy only (through runs.decision). Units are the quantity's own.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

from narrowbackfill.runs import decision


@dataclass(frozen=True)
class Design:
    """The seeds a scene may run: min_seeds first, round_seeds more per round, at most max_seeds;
    alpha is the error rate of the whole sequence (each of a false agrees and a false differs).
    spend_alpha=False judges every look at the fixed rule's level instead (alpha at each look):
    the naive sequence whose error rate the spending corrects, kept to measure it."""

    min_seeds: int
    max_seeds: int
    round_seeds: int = 1
    alpha: float = 0.05
    spend_alpha: bool = True
    futility: float | None = 2.0

    def __post_init__(self):
        if not 2 <= self.min_seeds <= self.max_seeds:
            raise ValueError(
                f"seeds: min = {self.min_seeds!r}, max = {self.max_seeds!r}; allowed 2 <= min <= max "
                "(one seed has no scatter to decide with)"
            )
        if self.round_seeds < 1:
            raise ValueError(f"seeds: round = {self.round_seeds!r}; allowed >= 1")
        if not 0.0 < self.alpha < 0.5:
            raise ValueError(f"alpha = {self.alpha!r}; allowed (0, 0.5)")

    @property
    def looks(self) -> list[int]:
        """The number of seeds at each look: min_seeds, min_seeds + round_seeds, ..., max_seeds."""
        counts = list(range(self.min_seeds, self.max_seeds, self.round_seeds))
        return [*counts, self.max_seeds]

    def out_of_reach(self, seeds_needed: float) -> bool:
        """Whether a claim needing this many seeds (at the observed estimate and scatter) is not
        worth running on for: more than ``futility`` x max_seeds (None: never; nan: unknown, so
        no)."""
        if self.futility is None or math.isnan(seeds_needed):
            return False
        return seeds_needed > self.futility * self.max_seeds

    @property
    def confidences(self) -> tuple[float, float]:
        """(agreement, difference) interval confidence at every look: 1 - 2 alpha / K, 1 - alpha / K
        (K = 1 without spending: the fixed rule's 90 % and 95 % at alpha = 5 %)."""
        return look_confidences(self.alpha, len(self.looks) if self.spend_alpha else 1)


def look_confidences(alpha: float, looks: int) -> tuple[float, float]:
    """(agreement, difference) interval confidence at each of ``looks`` looks that share the error
    rate alpha (Bonferroni): 1 - 2 alpha / looks and 1 - alpha / looks; one look is the fixed
    rule's 90 % and 95 % at alpha = 5 %."""
    if looks < 1:
        raise ValueError(f"looks = {looks!r}; allowed >= 1")
    per_look = alpha / looks
    return 1.0 - 2.0 * per_look, 1.0 - per_look


def judge(values: Sequence[float], claim: float, margin: float, design: Design, direction: str = "equal") -> dict:
    """The look at the seeds run so far (``values`` in seed order, one per seed; a non-finite value
    counts as a seed that measured nothing). Returns the verdict at the design's per-look level,
    the seeds judged, the seed mean and the two intervals, the seeds a decision would need at the
    design's level, and what to do next: ``stop`` with ``reason`` 'decided', 'maximum' or 'out of
    reach' (more than max_seeds would be needed), or not stopped with ``next_seeds`` (the seeds the
    next round brings the scene to)."""
    seeds = len(values)
    if seeds not in design.looks:
        raise ValueError(f"{seeds} seeds is not a look of the design (looks at {design.looks} seeds)")
    estimate, se, dof, finite = decision.mean_and_se(values)
    verdict, agree, differ = decision.judged(estimate, se, dof, claim, margin, direction, *design.confidences)
    decided = verdict != "undecided"
    last = seeds == design.max_seeds
    needed = math.nan if decided else _needed(estimate, se, dof, claim, margin, direction, finite, design)
    futile = design.out_of_reach(needed) and not (decided or last)
    stop = decided or last or futile
    following = None if stop else design.looks[design.looks.index(seeds) + 1]
    reason = "decided" if decided else "maximum" if last else "out of reach" if futile else None
    return {
        "verdict": verdict,
        "seeds": seeds,
        "estimate": estimate,
        "agree_interval": agree,
        "differ_interval": differ,
        "stop": stop,
        "reason": reason,
        "seeds_needed": needed,
        "next_seeds": following,
    }


def run_sequence(values: Sequence[float], claim: float, margin: float, design: Design, direction: str = "equal"):
    """Walk a scene's seed values (at least max_seeds of them, in seed order) look by look as the
    workflow would, and return the look at which it stopped (judge's dict)."""
    for seeds in design.looks:
        look = judge(values[:seeds], claim, margin, design, direction)
        if look["stop"]:
            return look
    raise AssertionError("the last look always stops")  # pragma: no cover


def verdict_rates(
    true_difference: float,
    sigma: float,
    margin: float,
    design: Design,
    simulations: int,
    seed: int = 0,
    direction: str = "equal",
) -> dict:
    """Synthetic check of the stopping rule: the share of sequences of normal seed values (mean
    claim + true_difference, standard deviation sigma, claim 0) that end agreeing, differing or
    undecided, and the mean seeds run. At true_difference = margin the share of 'agrees' is the
    false agreement rate the design promises to keep at or below alpha."""
    import numpy as np

    generator = np.random.default_rng(seed)
    draws = generator.normal(true_difference, sigma, size=(simulations, design.max_seeds))
    counts = dict.fromkeys(decision.VERDICTS, 0)
    seeds_run = 0
    for row in draws:
        look = run_sequence(row, 0.0, margin, design, direction)
        counts[look["verdict"]] += 1
        seeds_run += look["seeds"]
    rates = {verdict: count / simulations for verdict, count in counts.items()}
    return {**rates, "mean_seeds": seeds_run / simulations, "simulations": simulations}


def _terms(row: dict) -> tuple:
    """(estimate, se, dof, claim, margin, direction) of one DEM check row (the report's checks:
    ``reproduced``, ``se``, ``dof``, ``published``, ``margin``, ``direction``)."""
    return (
        float(row["reproduced"]),
        float(row["se"]),
        float(row["dof"]),
        float(row["published"]),
        float(row["margin"]),
        row.get("direction") or "equal",
    )


def _needed(estimate, se, dof, claim, margin, direction, seeds: int, design: Design) -> float:
    return decision.seeds_needed(estimate, se, dof, claim, margin, direction, seeds, 1, *design.confidences)


def rejudge(row: dict, design: Design) -> str:
    """The verdict of one DEM check row at the design's per-look level."""
    return decision.judged(*_terms(row), *design.confidences)[0]


def seeds_needed(row: dict, design: Design) -> float:
    """The seeds per scene at which a check row's estimate and scatter would be decided at the
    design's per-look level (runs.decision.seeds_needed at its confidences; inf: none would, nan:
    no scatter yet)."""
    seeds = row.get("n")
    terms = _terms(row)
    return _needed(*terms, int(seeds) if seeds == seeds and seeds is not None else int(terms[2]) + 1, design)


def plan_round(
    scene_rows: dict,
    seeds_run: dict,
    design: Design,
    deposit_of: dict,
    deposit_cost: dict,
    run_cost: dict,
    spent: float = 0.0,
    ceiling: float | None = None,
) -> dict:
    """The next round of every scene, in the order of ``seeds_run`` (the config's scene order).

    scene_rows: scene -> its check rows (both stops) at the seeds run; seeds_run: scene -> seeds run
    (seeds 1..n); deposit_of: scene -> its deposit's width key; deposit_cost: width key -> particle-
    steps of one deposit; run_cost: scene -> particle-steps of one seed's wall runs (both stops);
    spent: particle-steps the build has run; ceiling: the most it may run (None: no ceiling).

    Returns scene -> {seeds, verdicts (row tag and stop -> verdict), undecided, seeds_needed (the
    most any undecided row would need at the design's level, ``seeds_needed``), claims_needed (each
    undecided row's), stop, reason ('decided', 'no claim', 'out of reach', 'maximum', 'cost ceiling'
    or None), next_seeds (None when stopped), cost (particle-
    steps granted)} and "_total" -> {spent, granted, ceiling}. A scene without a row (no claim on it)
    runs min_seeds only: nothing would decide it."""
    deposits_run = {(deposit_of[scene], seed) for scene, seeds in seeds_run.items() for seed in range(1, seeds + 1)}
    granted, plans = 0.0, {}
    for scene, seeds in seeds_run.items():
        if seeds not in design.looks:
            raise ValueError(f"{scene}: {seeds} seeds is not a look of the design (looks at {design.looks} seeds)")
        rows = scene_rows.get(scene, [])
        verdicts = {f"{row['claim']}/{row['stop']}": rejudge(row, design) for row in rows}
        undecided = sum(verdict == "undecided" for verdict in verdicts.values())
        claims_needed = {
            f"{row['claim']}/{row['stop']}": seeds_needed(row, design)
            for row in rows
            if verdicts[f"{row['claim']}/{row['stop']}"] == "undecided"
        }
        needed = list(claims_needed.values())
        # nan: no scatter yet (one seed with a value), so more seeds are the only way to know
        in_reach = [value for value in needed if not design.out_of_reach(value)]
        known = [value for value in needed if not math.isnan(value)]
        plan = {
            "seeds": seeds,
            "verdicts": verdicts,
            "undecided": undecided,
            "seeds_needed": max(known, default=math.nan),
            "claims_needed": claims_needed,
            "next_seeds": None,
            "cost": 0.0,
        }
        if not rows:
            plan.update(stop=True, reason="no claim")
        elif not undecided:
            plan.update(stop=True, reason="decided")
        elif seeds == design.max_seeds:
            plan.update(stop=True, reason="maximum")
        elif not in_reach:
            plan.update(stop=True, reason="out of reach")
        else:
            following = design.looks[design.looks.index(seeds) + 1]
            new_deposits = {(deposit_of[scene], seed) for seed in range(seeds + 1, following + 1)} - deposits_run
            cost = (following - seeds) * float(run_cost[scene]) + sum(
                float(deposit_cost[width]) for width, _ in new_deposits
            )
            if ceiling is not None and spent + granted + cost > ceiling:
                plan.update(stop=True, reason="cost ceiling")
            else:
                plan.update(stop=False, reason=None, next_seeds=following, cost=cost)
                granted += cost
                deposits_run |= new_deposits
        plans[scene] = plan
    plans["_total"] = {"spent": float(spent), "granted": granted, "ceiling": ceiling}
    return plans
