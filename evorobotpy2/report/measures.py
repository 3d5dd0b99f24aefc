"""How each kind of claim is measured from docs/data: factories that return a function of
the data folder giving a :class:`~evorobotpy2.report.verdicts.Measurement`.

The replication is the unit everywhere: one value per replication (the mean of its best
agent's post-evaluation episodes), paired with its own initial network or its own other
evaluation by seed where a test is paired; games or episodes are never pooled across
replications.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Sequence

import numpy as np

from .. import stats
from ..analysis import describe, per_replication, read_csv
from . import derived
from .datasets import DATASETS
from .verdicts import (
    STILL_METRES,
    Measurement,
    behaviour,
    interval,
    number,
    p_value,
    verdict,
)

Measure = Callable[[str], Measurement]


def _groups(data: str, csv: str, column: str) -> dict[str, list[float]]:
    rows = read_csv(os.path.join(data, csv))
    return per_replication(rows, column) if rows else {}


def missing(kind: str, *conditions: str) -> Measurement:
    """No measurement: ``conditions`` (page labels) have no replication in the data; the
    text says which, for the rows that show another reading beside."""
    return Measurement(f"no replication yet of {' or '.join(conditions)}", kind, None)


def by_seed(rows: Sequence[dict], condition: str, value: Callable[[dict], float]) -> dict:
    """seed -> the mean of ``value`` over the condition's episodes of that replication."""
    out: dict[int, list[float]] = {}
    for r in rows:
        if r["condition"] == condition:
            out.setdefault(int(r["seed"]), []).append(value(r))
    return {s: float(np.mean(v)) for s, v in sorted(out.items())}


def rank_sum_text(test: stats.RankSum, unit: str = "") -> str:
    return (
        f"shift {number(test.shift)}{unit} {interval(test.interval.low, test.interval.high)}; "
        f"P(superiority) {test.superiority:.2f}"
    )


def signed_rank_text(test: stats.SignedRank, unit: str = "") -> str:
    return (
        f"median paired difference {number(test.median_difference)}{unit} "
        f"{interval(test.interval.low, test.interval.high)}"
    )


def share_text(s: stats.Share) -> str:
    return f"{s.k} of {s.n} = {s.proportion:.0%} [{s.interval.low:.0%}, {s.interval.high:.0%}]"


def share_measurement(text: str, s: stats.Share) -> Measurement:
    """A behaviour in most replications: the binomial test of share ``s`` against ½, the
    study's way when more than half do it."""
    return Measurement(
        text,
        "share",
        s.proportion > 0.5,
        "binomial vs ½",
        str(s.n),
        s.pvalue,
        effect=share_text(s),
        smallest_p=s.smallest_p,
    )


def leaning(test: stats.RankSum) -> float:
    """Which way a rank-sum comparison leans: the Hodges-Lehmann shift, or P(superiority)
    - ½ when the shift is 0 (positive: the first sample above; 0: neither way)."""
    return test.superiority - 0.5 if test.shift == 0 else test.shift


def rank_sum(
    csv: str, higher: str, lower: str, column: str, unit: str = "", kind: str = "difference"
) -> Measure:
    """``higher``'s replications above ``lower``'s, two-sided rank-sum test (``kind``
    "same": the claim is that they do not differ)."""

    def measure(data: str) -> Measurement:
        groups = _groups(data, csv, column)
        if higher not in groups or lower not in groups:
            return missing(kind, *(c for c in (higher, lower) if c not in groups))
        a, b = groups[higher], groups[lower]
        test = stats.rank_sum(a, b)
        da, db = describe(a), describe(b)
        text = (
            f"median {number(da['median'])}{unit} ({higher}) vs {number(db['median'])}{unit} "
            f"({lower})"
        )
        return Measurement(
            text,
            kind,
            leaning(test) > 0,
            "rank-sum",
            f"{len(a)} vs {len(b)}",
            test.pvalue,
            effect=rank_sum_text(test, unit),
            smallest_p=test.smallest_p,
            p_exact=test.exact_pvalue,
        )

    return measure


def replications(data: str, csv: str) -> dict[str, list[tuple[int, float, float]]]:
    """condition -> [(seed, mean distance, mean steps)] of a locomotor dataset."""
    rows = read_csv(os.path.join(data, csv))
    conditions = dict.fromkeys(r["condition"] for r in rows)
    out = {}
    for c in conditions:
        distance = by_seed(rows, c, lambda r: float(r["distance"]))
        steps = by_seed(rows, c, lambda r: float(r["steps"]))
        out[c] = [(s, distance[s], steps[s]) for s in distance]
    return out


def count(
    data: str, csv: str, condition: str, what: str, full: int, moves_at: float = STILL_METRES
) -> tuple[int, int] | None:
    reps = replications(data, csv).get(condition)
    if not reps:
        return None
    return sum(behaviour(d, n, full, moves_at) == what for _, d, n in reps), len(reps)


def share(
    csv: str,
    condition: str,
    what: str,
    full: int = 1000,
    moves_at: float = STILL_METRES,
    name: str = "",
) -> Measure:
    """Most of ``condition``'s replications show behaviour ``what`` (moving from
    ``moves_at`` on): the proportion with its Wilson interval, binomial test against ½;
    ``name`` says the behaviour on the page (default ``what``)."""

    def measure(data: str) -> Measurement:
        got = count(data, csv, condition, what, full, moves_at)
        if got is None:
            return missing("share", condition)
        return share_measurement(
            f"{name or what}: {got[0]} of {got[1]} ({condition})", stats.share(*got)
        )

    return measure


def with_beside(main: Measure, note: Callable[[str, Measurement], str]) -> Measure:
    """``main``'s measurement, which decides the verdict, with ``note(data, it)`` shown
    beside it (nothing when the note is empty or ``main`` has no data)."""

    def measure(data: str) -> Measurement:
        first = main(data)
        text = note(data, first) if first.direction is not None else ""
        if not text:
            return first
        return dataclasses.replace(first, beside="; ".join(filter(None, (first.beside, text))))

    return measure


def with_second_reading(main: Measure, second: Measure) -> Measure:
    """``main`` with ``second``'s measurement (a stricter reading of the same claim,
    stated separately) beside it: what it measured, its test's p, its effect and what it
    would say alone."""

    def note(data: str, _: Measurement) -> str:
        other = second(data)
        if other.direction is None or other.p is None:
            return ""
        return (
            f"{other.text}, {other.test} p = {p_value(other.p)}, {other.effect}; "
            f"by it (uncorrected): {verdict(other)}"
        )

    return with_beside(main, note)


def with_same_agents(main: Measure, pair: str) -> Measure:
    """``main`` with, beside it, the seeds of ``pair`` (a
    :data:`~evorobotpy2.report.derived.SAME_AGENT_PAIRS` name) whose two conditions kept
    one and the same agent: their rows are one agent measured twice."""

    def note(data: str, _: Measurement) -> str:
        rows = [r for r in read_csv(os.path.join(data, derived.SAME_AGENTS)) if r["pair"] == pair]
        same = [r["seed"] for r in rows if int(r["same"])]
        if not same:
            return ""
        return (
            f"one agent in both conditions on {len(same)} of {len(rows)} seeds "
            f"({', '.join(same)}): those pairs of rows are one agent measured twice"
        )

    return with_beside(main, note)


def two_shares(csv: str, more: str, fewer: str, what: str, full: int = 1000) -> Measure:
    """``more``'s replications show ``what`` more often than ``fewer``'s: Fisher's exact
    test; effect: the difference of the proportions (Newcombe's interval)."""

    def measure(data: str) -> Measurement:
        a, b = count(data, csv, more, what, full), count(data, csv, fewer, what, full)
        if a is None or b is None:
            return Measurement("", "difference", None)
        t = stats.two_shares(a[0], a[1], b[0], b[1])
        return Measurement(
            f"{what}: {a[0]} of {a[1]} ({more}) vs {b[0]} of {b[1]} ({fewer})",
            "difference",
            t.difference > 0,
            "Fisher exact",
            f"{a[1]} vs {b[1]}",
            t.pvalue,
            effect=f"difference {t.difference:+.0%} "
            f"[{t.interval.low:+.0%}, {t.interval.high:+.0%}]",
            smallest_p=t.smallest_p,
        )

    return measure


def robust(robot: str) -> Measure:
    """Agents trained with 0.01 action noise are robust to it: each replication's mean
    fitness with the noise (its archived rows) and without it (``robustness_posteval.csv``)
    do not differ (paired by seed, signed-rank). Beside it, the same for the deterministic
    agents (evaluated with the noise they never met)."""

    def measure(data: str) -> Measurement:
        figure2 = read_csv(os.path.join(data, f"figure2_{robot}_posteval.csv"))
        swapped = read_csv(os.path.join(data, derived.ROBUSTNESS))
        fitness = lambda r: float(r["fitness"])  # noqa: E731
        noisy_with = by_seed(figure2, "gaussian 0.01", fitness)
        noisy_without = by_seed(swapped, f"{robot} gaussian 0.01, without noise", fitness)
        seeds = sorted(set(noisy_with) & set(noisy_without))
        if not seeds:
            return Measurement("", "same", None)
        test = stats.signed_rank([noisy_with[s] for s in seeds], [noisy_without[s] for s in seeds])
        with_noise = float(np.mean([noisy_with[s] for s in seeds]))
        without = float(np.mean([noisy_without[s] for s in seeds]))
        text = (
            f"gaussian-0.01 agents, mean fitness with the noise {number(with_noise)} vs "
            f"without {number(without)}"
        )
        beside = ""
        det_without = by_seed(figure2, "deterministic", fitness)
        det_with = by_seed(swapped, f"{robot} deterministic, with noise 0.01", fitness)
        both = sorted(set(det_with) & set(det_without))
        if both:
            d = stats.signed_rank([det_with[s] for s in both], [det_without[s] for s in both])
            beside = (
                f"deterministic agents with the noise minus without: {signed_rank_text(d)}, "
                f"signed-rank p = {p_value(d.pvalue)} (n = {d.n})"
            )
        return Measurement(
            text,
            "same",
            True,
            "signed-rank (paired by seed)",
            f"{test.n} pairs",
            test.pvalue,
            effect="with minus without: " + signed_rank_text(test),
            smallest_p=test.smallest_p,
            beside=beside,
        )

    return measure


# The PPO readings' names in the page's datasets (docs/reproduce.md, "PPO reading 2", "PPO
# reading 3"), and the zoo's tuned PPO's, which is no reading of the study.
PPO_LABELS = {1: "PPO-1", 2: "PPO-2", 3: "PPO-3"}
TUNED_LABEL = "tuned PPO"


def by_ppo_reading(family: str, make: Callable[[str], Measure]) -> Measure:
    """``make(label)``'s measurement under ``family``'s PPO reading, the one its control
    chooses (:func:`~evorobotpy2.report.controls.chosen`), which decides the verdict; the
    other readings' beside it, with the reason for the choice, and the zoo's tuned PPO's
    when no reading passes (:func:`~evorobotpy2.report.controls.tuned_beside`)."""
    from . import controls

    def beside(name: str, other: Measurement) -> str:
        if other.direction is None:
            return f"{name}: {other.text or 'no replication yet'}"
        p = f", {other.test} p = {p_value(other.p)}" if other.p is not None else ""
        effect = f", {other.effect}" if other.effect else ""
        return f"{name}: {other.text}{p}{effect}"

    def measure(data: str) -> Measurement:
        reading = controls.chosen(data, family)
        main = make(PPO_LABELS[reading])(data)
        notes = [f"PPO: {controls.choice_text(data, family)}"]
        for r in controls.readings(family):
            if r != reading:
                notes.append(beside(f"reading {r}", make(PPO_LABELS[r])(data)))
        tuned = controls.tuned_beside(data, family)
        if tuned:
            notes.append(beside(tuned, make(TUNED_LABEL)(data)))
        return dataclasses.replace(main, beside="; ".join(filter(None, (main.beside, *notes))))

    return measure


# The (algorithm, problem) cells of figures 3-4 and their datasets, for the synthesis.
CELLS = (
    ("OpenAI-ES", "Hopper", "figures34_hopper", "OpenAI-ES v5", "OpenAI-ES v0", 1000),
    ("OpenAI-ES", "Walker2D", "figures34_walker2d", "OpenAI-ES v5", "OpenAI-ES v0", 1000),
    (
        "OpenAI-ES",
        "BipedalWalkerHardcore",
        "figures34_bipedal",
        "OpenAI-ES v5",
        "OpenAI-ES v3",
        2000,
    ),
    ("PPO", "Hopper", "figures34_hopper", "PPO v5", "PPO v0", 1000),
    ("PPO", "Walker2D", "figures34_walker2d", "PPO v5", "PPO v0", 1000),
)


def _ppo_cells(data: str) -> tuple[tuple[str, str, str, str, str, int], ...]:
    """:data:`CELLS` with the PPO cells under the locomotion family's chosen reading."""
    from . import controls

    label = PPO_LABELS[controls.chosen(data, "locomotion")]
    return tuple(
        (
            algo,
            problem,
            name,
            without.replace("PPO", label, 1),
            with_.replace("PPO", label, 1),
            full,
        )
        if algo == "PPO"
        else (algo, problem, name, without, with_, full)
        for algo, problem, name, without, with_, full in CELLS
    )


def incentive_helps_where_it_cannot_walk() -> Measure:
    """Across the cells measured here: the incentive raises the distance exactly in the
    cells where most replications do not move without it (a synthesis of the rows above,
    no test). "Raises" is the rows' own direction: the Hodges-Lehmann shift of with minus
    without, P(superiority) when the shift is 0; a cell where both are neutral agrees
    with neither side of the claim."""

    def measure(data: str) -> Measurement:
        parts, agree, agree_second = [], [], []
        for algo, problem, name, without, with_, full in _ppo_cells(data):
            csv = f"{name}_posteval.csv"
            groups = _groups(data, csv, "distance")
            moves = count(data, csv, without, "moves", full)
            if without not in groups or with_ not in groups or moves is None:
                continue
            walks = moves[0] > moves[1] / 2
            # the direction the rank-sum rows above use (their shift, then P(superiority)),
            # not the medians: equal medians say nothing, and the rows would disagree
            test = stats.rank_sum(groups[with_], groups[without])
            effect = leaning(test)
            helps = effect > 0
            agree.append(effect != 0 and helps != walks)
            second, walks_second = "", walks
            walks_at = DATASETS[name].walks_at
            if walks_at:
                walking = count(data, csv, without, "moves", full, walks_at) or (0, 0)
                second = f"; by the second reading {walking[0]} of {walking[1]} walk"
                walks_second = walking[0] > walking[1] / 2
            agree_second.append(effect != 0 and helps != walks_second)
            change = "does not change" if effect == 0 else "raises" if helps else "lowers"
            parts.append(
                f"{algo} {problem}: {'walks' if walks else 'does not walk'} without "
                f"({moves[0]} of {moves[1]} move{second}), the incentive {change} the "
                f"distance (shift {number(test.shift)}, P(superiority) {test.superiority:.2f})"
            )
        if not parts:
            return Measurement("", "synthesis", None)
        second = (
            f"with BipedalWalkerHardcore's second walking reading: {sum(agree_second)} of "
            f"{len(agree_second)} cells agree"
        )
        return Measurement(
            f"{sum(agree)} of {len(agree)} cells agree, every cell read alike (the note has "
            "each cell)",
            "synthesis",
            all(agree),
            "synthesis of the rows above",
            f"{len(agree)} cells",
            beside="; ".join(parts) + (f"; {second}" if agree_second != agree else ""),
        )

    return measure
