"""Protocol 2 of docs/reproduce.md (figures 5 and 6, fixed before its runs): per reading,
each replication's measures and the five tests, corrected by Holm's method within each
reading's family.

Measures per replication, from the 50 standard games of its best agent and of its initial
network: (ii) the mean performance in the reading's units (the score, plus 0.01 per step
under ``survival_lives``), (iii) the mean standard-game score, and the mean game length.
Tests, all two-sided, on (ii) (the family that gives the verdicts) and on (iii) (shown
beside, its own family): F6 super-symmetric vs standard on the symmetrical game
(rank-sum), F5 standard OpenAI-ES on the symmetrical vs the standard game (rank-sum),
L1-L3 each condition's best agents vs their own initial networks (signed-rank, by seed).
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from .. import stats
from ..analysis import read_csv
from .datasets import DATASETS, PROTOCOL2_LABELS
from .measures import Measure, by_seed, rank_sum_text, signed_rank_text
from .verdicts import Measurement, number, p_value, verdict

READINGS = ("survival_lives", "game_lives")  # the first gives the claims' verdicts
STANDARD_GAME, SYMMETRICAL, SUPER = (label for label, _ in PROTOCOL2_LABELS)
MEASURES = {"ii": "performance in the reading's units", "iii": "standard-game score"}
# Said beside every protocol-2 row: which of its replications were known before it.
SEEN_BEFORE = (
    "12 of protocol 2's 60 replications (seeds 1-3 of both symmetrical conditions under both "
    "readings) are protocol 1's, whose survival-lives outcome was known when protocol 2 "
    "chose its measure"
)


@dataclass(frozen=True)
class Replication:
    seed: int
    best: float  # (ii)
    best_score: float  # (iii)
    best_steps: float
    initial: float
    initial_score: float
    initial_steps: float


@dataclass(frozen=True)
class Test:
    name: str
    what: str
    n: str
    result: stats.RankSum | stats.SignedRank
    adjusted: float
    direction: bool  # the study's way

    @property
    def effect(self) -> str:
        if isinstance(self.result, stats.RankSum):
            return rank_sum_text(self.result)
        return signed_rank_text(self.result)

    def measurement(self, text: str, beside: str = "") -> Measurement:
        return Measurement(
            text,
            "difference",
            self.direction,
            "rank-sum" if isinstance(self.result, stats.RankSum) else "signed-rank (by seed)",
            self.n,
            self.result.pvalue,
            self.adjusted,
            self.effect,
            self.result.smallest_p,
            beside,
        )


def replications(data: str, reading: str) -> dict[str, list[Replication]]:
    """label -> its replications, from the page's data folder."""
    best = read_csv(os.path.join(data, f"protocol2_{reading}_posteval.csv"))
    initial = read_csv(os.path.join(data, f"protocol2_{reading}_initial.csv"))
    return replications_from(best, initial, reading)


def replications_from(
    best: Sequence[dict], initial: Sequence[dict], reading: str
) -> dict[str, list[Replication]]:
    """label -> its replications (seeds with both the best agent's and the initial
    network's games), from post-evaluation rows (``condition`` = the label, one row a
    game)."""
    ds = DATASETS[f"protocol2_{reading}"]
    out = {}
    for label, _ in ds.conditions:
        b = {k: by_seed(best, label, f) for k, f in _values(ds).items()}
        i = {k: by_seed(initial, label, f) for k, f in _values(ds).items()}
        seeds = sorted(set(b["units"]) & set(i["units"]))
        if seeds:
            out[label] = [
                Replication(
                    s,
                    b["units"][s],
                    b["score"][s],
                    b["steps"][s],
                    i["units"][s],
                    i["score"][s],
                    i["steps"][s],
                )
                for s in seeds
            ]
    return out


def _values(ds):
    return {
        "units": ds.units,
        "score": lambda r: float(r["fitness"]),
        "steps": lambda r: float(r["steps"]),
    }


def tests(data: str, reading: str, measure: str = "ii") -> list[Test]:
    """The five tests of a reading on measure ``measure`` (ii or iii) that its data allow,
    with Holm's adjustment over those computed."""
    return tests_of(replications(data, reading), measure)


def tests_of(reps: Mapping[str, list[Replication]], measure: str = "ii") -> list[Test]:
    """The five tests on measure ``measure`` (ii or iii) that these replications allow,
    with Holm's adjustment over those computed."""
    best = (lambda r: r.best) if measure == "ii" else (lambda r: r.best_score)
    init = (lambda r: r.initial) if measure == "ii" else (lambda r: r.initial_score)
    found: list[tuple[str, str, str, stats.RankSum | stats.SignedRank]] = []
    for name, what, a, b in (
        ("F6", "super-symmetric vs standard, symmetrical game", SUPER, SYMMETRICAL),
        ("F5", "standard OpenAI-ES, symmetrical vs standard game", SYMMETRICAL, STANDARD_GAME),
    ):
        if a in reps and b in reps:
            x, y = [best(r) for r in reps[a]], [best(r) for r in reps[b]]
            found.append((name, what, f"{len(x)} vs {len(y)}", stats.rank_sum(x, y)))
    for name, label in (("L1", STANDARD_GAME), ("L2", SYMMETRICAL), ("L3", SUPER)):
        if label in reps:
            x, y = [best(r) for r in reps[label]], [init(r) for r in reps[label]]
            what = f"best agents vs their initial networks: {label}"
            found.append((name, what, f"{len(x)} pairs", stats.signed_rank(x, y)))
    adjusted = stats.holm([t.pvalue for *_, t in found])
    return [
        Test(name, what, n, result, adj, _direction(result))
        for (name, what, n, result), adj in zip(found, adjusted, strict=True)
    ]


def _direction(result: stats.RankSum | stats.SignedRank) -> bool:
    if isinstance(result, stats.RankSum):
        return result.shift > 0 or (result.shift == 0 and result.superiority > 0.5)
    # The test's own lean (W+ against W−), not the median alone: a median of exactly 0
    # with 4 positive and 2 negative differences leans up.
    return result.leaning > 0


def claim(name: str, also: tuple[str, ...] = ()) -> Callable[[str], Measurement]:
    """The claims table's measurement for test ``name`` (F6, F5, L2): survival-lives's
    test on (ii) gives the verdict; (iii), game-lives and the tests ``also`` (of the same
    family, e.g. L1 beside F5: does OpenAI-ES learn the standard game at all?) are shown
    beside it."""

    def measure(data: str) -> Measurement:
        found = {r: {t.name: t for t in tests(data, r)} for r in READINGS}
        scores = {t.name: t for t in tests(data, READINGS[0], "iii")}
        main = found[READINGS[0]].get(name)
        if main is None:
            return Measurement("", "difference", None)
        beside = [
            f"{t.name}, {t.what}: {t.effect}, p = {p_value(t.result.pvalue)} "
            f"(Holm {p_value(t.adjusted)})"
            for t in (found[READINGS[0]].get(a) for a in also)
            if t is not None
        ]
        if name in scores:
            s = scores[name]
            beside.append(
                f"on the standard-game score (iii): {s.effect}, p = {p_value(s.result.pvalue)} "
                f"(Holm {p_value(s.adjusted)})"
            )
        other = found[READINGS[1]].get(name)
        if other is not None:
            beside.append(
                f"under game-lives: {other.effect}, p = {p_value(other.result.pvalue)} "
                f"(Holm {p_value(other.adjusted)}): {verdict(other.measurement(''))}"
            )
        beside.append(SEEN_BEFORE)
        text = f"survival-lives, (ii) {MEASURES['ii']}: {main.what}"
        return main.measurement(text, "; ".join(beside))

    return measure


def summary(reps: list[Replication]) -> str:
    """A condition's medians of (ii) and (iii), best agents vs initial networks."""
    med = lambda f: number(float(np.median([f(r) for r in reps])))  # noqa: E731
    return (
        f"(ii) {med(lambda r: r.best)} vs {med(lambda r: r.initial)}; "
        f"(iii) {med(lambda r: r.best_score)} vs {med(lambda r: r.initial_score)}"
    )


def _es_standard_scores(data: str) -> list[float]:
    """Standard OpenAI-ES's best agents on the standard game (protocol 2's primary
    reading): their 50-game standard scores, one per replication."""
    reps = replications(data, READINGS[0]).get(STANDARD_GAME, [])
    return [r.best_score for r in reps]


def variation_thesis() -> Measure:
    """Section 6's thesis, a synthesis of figure 5's rows (no test): PPO learns the
    standard Slime Volley (its control, under the reading the Slime rows read) where
    standard OpenAI-ES does not (its best agents' standard-game scores)."""
    from . import controls

    def measure(data: str) -> Measurement:
        es = _es_standard_scores(data)
        reading = controls.chosen(data, "slime")
        o = controls.outcome(data, "slime", reading)
        if not es or not o.judged:
            return Measurement("", "synthesis", None)
        es_k = sum(s >= controls.SLIME_LEVEL for s in es)
        seeds = o.control.seeds
        # The control's seeds only (its answer counts every replication judged so far).
        text = (
            f"PPO (reading {reading})'s control, seeds {seeds[0]}-{seeds[-1]} on the standard "
            f"game: {o.passing} of {o.judged} at −4 or more by 3·10⁶ steps ({o.status}); "
            f"standard OpenAI-ES: {es_k} of "
            f"{len(es)} at 10⁷ steps (median {number(float(np.median(es)))})"
        )
        holds = o.status == "passes" and 2 * es_k < len(es)
        return Measurement(text, "synthesis", holds, "synthesis of the rows above", f"{len(es)}")

    return measure
