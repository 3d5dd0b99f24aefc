"""The head-to-head rows added with the analysis plan (22 December): OpenAI-ES against
PPO on the same measure, one value per replication, rank-sum (its p by the plan's S1, the
exact one beside by S2, as every rank-sum row's), corrected by the claims table:

- figure 4's mirror: with the incentive, PPO's agents travel farther than OpenAI-ES's
  (Hopper, Walker2D; distance; the PPO reading C1 chooses): figure 4's claims, so in
  figures 3-4's Holm family (H1);
- figure 5: PPO's finished agents score more per game than OpenAI-ES's best agents (the
  standard game: PPO on it against standard OpenAI-ES on it; the symmetrical game: PPO
  trained on it against standard OpenAI-ES trained on it), on the mean score over 50
  games: a family of their own (the plan's N1: no earlier family holds them). OpenAI-ES's
  agents are protocol 2's (the survival-lives reading that gives its verdicts; game-lives
  beside) and play the standard game in their post-evaluation; PPO's symmetrical agents
  play their own game, which differs from the standard one only in the pairing of serves
  (said in the row).

The syntheses that read them: section 6's thesis (PPO learns the standard game where
OpenAI-ES does not, from the standard-game row, Holm over :data:`SLIME`) and section 2's
"no general superiority" (some head-to-head favours each algorithm).
"""

from __future__ import annotations

import functools
import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .. import stats
from ..analysis import read_csv
from . import controls, protocol2
from .answers import Answer
from .measures import PPO_LABELS, _groups, leaning, rank_sum_text
from .verdicts import ALPHA, Measurement, number, p_value

FAMILY = "head-to-head, Slime Volley"  # N1
SLIME = ("slime standard", "slime symmetrical")
P34 = {"Hopper": "figures34_hopper_posteval.csv", "Walker2D": "figures34_walker2d_posteval.csv"}
GAMES = {"standard": ("standard game, standard", "standard game"),
         "symmetrical": ("symmetrical, standard", "symmetrical game")}  # fmt: skip
SECOND = protocol2.READINGS[1]  # game-lives, shown beside


@dataclass(frozen=True)
class Compared:
    """One head-to-head: PPO's replications against OpenAI-ES's, PPO first."""

    name: str
    ppo: list[float]
    es: list[float]
    ppo_label: str
    es_label: str
    unit: str
    beside: str = ""

    @functools.cached_property
    def test(self) -> stats.RankSum:
        """The rank-sum test, computed once (its ``pvalue`` is S1's, as every row's)."""
        return stats.rank_sum(self.ppo, self.es)


def _distance(data: str, name: str, robot: str, reading: int, version: str) -> Compared | None:
    """PPO's agents against OpenAI-ES's on the distance, on ``robot``'s ``version``."""
    ppo, es = f"{PPO_LABELS[reading]} {version}", f"OpenAI-ES {version}"
    groups = _groups(data, P34[robot], "distance")
    if ppo not in groups or es not in groups:
        return None
    return Compared(name, groups[ppo], groups[es], ppo, es, " m")


def _ppo_scores(data: str, game: str, reading: int) -> list[float]:
    csv = f"slime_ppo_{game if game == 'standard' else 'symmetric'}_posteval.csv"
    label = f"{PPO_LABELS[reading]}, {GAMES[game][1]}"
    games: dict[int, list[float]] = {}
    for r in read_csv(os.path.join(data, csv)):
        if r["condition"] == label:
            games.setdefault(int(r["seed"]), []).append(float(r["fitness"]))
    return [float(np.mean(g)) for _, g in sorted(games.items())]


def _slime(data: str, game: str, reading: int) -> Compared | None:
    es_label = GAMES[game][0]
    ppo = _ppo_scores(data, game, reading)
    es = [
        r.best_score for r in protocol2.replications(data, protocol2.READINGS[0]).get(es_label, [])
    ]
    if not ppo or not es:
        return None
    other = [r.best_score for r in protocol2.replications(data, SECOND).get(es_label, [])]
    beside = ""
    if other:
        t = stats.rank_sum(ppo, other)
        beside = (
            f"against game-lives' OpenAI-ES ({es_label}): {rank_sum_text(t)}, "
            f"p = {p_value(t.pvalue)} (not in the family)"
        )
    if game == "symmetrical":
        beside += "; PPO's agents scored over 50 symmetrical games, OpenAI-ES's over 50 standard"
    label = f"{PPO_LABELS[reading]}, {GAMES[game][1]}"
    return Compared(f"slime {game}", ppo, es, label, f"OpenAI-ES {es_label}", "", beside)


def compared(data: str) -> dict[str, Compared]:
    """The added head-to-heads that have data, by name."""
    loco, slime = controls.chosen(data, "locomotion"), controls.chosen(data, "slime")
    found = [_distance(data, f"mirror {robot}", robot, loco, "v0") for robot in P34] + [
        _slime(data, game, slime) for game in GAMES
    ]
    return {c.name: c for c in found if c is not None}


def family(data: str) -> dict[str, tuple[Compared, float]]:
    """The Slime Volley head-to-heads (N1's family) with their Holm-adjusted p."""
    held = [c for name, c in compared(data).items() if name in SLIME]
    adjusted = stats.holm([c.test.pvalue for c in held])
    return {c.name: (c, a) for c, a in zip(held, adjusted, strict=True)}


def row(name: str) -> Callable[[str], Measurement]:
    """The measurement of one added head-to-head (``mirror Hopper``, ``slime standard``):
    PPO's replications above OpenAI-ES's; the claims table corrects it in its family."""

    def measure(data: str) -> Measurement:
        c = compared(data).get(name)
        if c is None:
            return Measurement("", "difference", None)
        t = c.test
        text = (
            f"median {number(float(np.median(c.ppo)))}{c.unit} ({c.ppo_label}) vs "
            f"{number(float(np.median(c.es)))}{c.unit} ({c.es_label})"
        )
        return Measurement(
            text,
            "difference",
            leaning(t) > 0,
            "rank-sum",
            f"{len(c.ppo)} vs {len(c.es)}",
            t.pvalue,
            effect=rank_sum_text(t, c.unit),
            smallest_p=t.smallest_p,
            beside=c.beside,
            p_exact=t.exact_pvalue,
        )

    return measure


def _ahead(c: Compared, adjusted: float) -> str:
    """Who the comparison favours at α after Holm ("" when neither)."""
    if adjusted >= ALPHA:
        return ""
    return "PPO" if leaning(c.test) > 0 else "OpenAI-ES"


def thesis(data: str) -> Measurement:
    """Section 6's thesis from the standard-game head-to-head: PPO learns the standard game
    where OpenAI-ES does not (PPO's agents significantly ahead after Holm)."""
    got = family(data).get("slime standard")
    if got is None:
        return Measurement("", "synthesis", None)
    c, adjusted = got
    text = (
        f"the standard-game head-to-head: PPO ahead of OpenAI-ES, {rank_sum_text(c.test)}, "
        f"p = {p_value(c.test.pvalue)} (Holm {p_value(adjusted)})"
    )
    return Measurement(text, "synthesis", _ahead(c, adjusted) == "PPO", "synthesis", "1 row")


def _sides(data: str) -> tuple[int, dict[str, list[str]]]:
    """How many head-to-heads there are, and which each algorithm is ahead in: the added
    family and the two locomotor head-to-heads (OpenAI-ES against PPO without the incentive,
    distance), with Holm over all of them."""
    reading = controls.chosen(data, "locomotion")
    found = dict(compared(data))
    for robot in P34:
        without = _distance(data, f"without {robot}", robot, reading, "v5")
        if without is not None:
            found[without.name] = without
    adjusted = stats.holm([c.test.pvalue for c in found.values()])
    ahead = {n: _ahead(c, a) for (n, c), a in zip(found.items(), adjusted, strict=True)}
    return len(found), {w: [n for n, a in ahead.items() if a == w] for w in ("OpenAI-ES", "PPO")}


def no_general_superiority(data: str) -> Measurement:
    """Section 2: neither algorithm is ahead everywhere: some head-to-head favours OpenAI-ES
    and some PPO (:func:`_sides`)."""
    n, side = _sides(data)
    if not n:
        return Measurement("", "synthesis", None)
    text = (
        f"of {n} head-to-heads (Holm over them), ahead: OpenAI-ES in "
        f"{', '.join(side['OpenAI-ES']) or 'none'}; PPO in {', '.join(side['PPO']) or 'none'}"
    )
    holds = bool(side["OpenAI-ES"]) and bool(side["PPO"])
    return Measurement(text, "synthesis", holds, "synthesis", f"{n} rows")


def thesis_answer(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
    """Yes when PPO's standard-game agents are ahead of OpenAI-ES's after Holm, no when
    OpenAI-ES's are, inconclusive otherwise (A1: a non-significant test decides nothing)."""
    if m.direction is None:
        return Answer("not run", "")
    got = family(data)["slime standard"]
    who = _ahead(*got)
    if who == "PPO":
        return Answer("yes", "PPO's agents outscore OpenAI-ES's on the standard game")
    if who == "OpenAI-ES":
        return Answer("no", "OpenAI-ES's agents outscore PPO's on the standard game")
    return Answer("inconclusive", f"the standard-game head-to-head: Holm p = {p_value(got[1])}")


def superiority_answer(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
    """Yes when some head-to-head favours each algorithm; no when one algorithm is ahead in
    every one; inconclusive otherwise (a comparison without significance favours no one)."""
    if m.direction is None:
        return Answer("not run", "")
    n, side = _sides(data)
    if m.direction:
        return Answer("yes", "each algorithm is ahead in some head-to-head")
    for who, names in side.items():
        if len(names) == n:
            return Answer("no", f"{who} is ahead in every head-to-head")
    return Answer("inconclusive", "one algorithm ahead in some, neither in the others")
