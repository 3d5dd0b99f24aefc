"""How PPO's Slime Volley claims are measured from docs/data (figure 5): the share of a
reading's replications whose agent scores :data:`~evorobotpy2.report.controls.SLIME_LEVEL`
per game or more, at 3·10⁶ steps on the standard game or after training on the
symmetrical one, binomial test against ½; the seeds' scores beside."""

from __future__ import annotations

import dataclasses
import os

import numpy as np

from .. import stats
from ..analysis import read_csv
from .measures import PPO_LABELS, Measure, share_measurement
from .verdicts import Measurement, number

# slimevolleygym's random policy against its baseline, 1000 games (its TRAINING.md)
RANDOM_SLIME_SCORE = -4.866


def _slime_share(
    when: str, ppo: str, scores: dict[int, tuple[float, str]], games: str
) -> Measurement:
    """The share of replications whose agent scores :data:`controls.SLIME_LEVEL` per game
    or more (``scores``: seed -> its mean score and a remark), binomial test against ½."""
    from . import controls

    k = sum(score >= controls.SLIME_LEVEL for score, _ in scores.values())
    listed = ", ".join(
        f"{seed}: {number(score)}{remark}" for seed, (score, remark) in scores.items()
    )
    got = share_measurement(
        f"{when}, {k} of {len(scores)} score {controls.SLIME_LEVEL:g} per game or more over "
        f"50 {games} ({ppo})",
        stats.share(k, len(scores)),
    )
    return dataclasses.replace(
        got, beside=f"{ppo}, seed: score {listed}; random policy {RANDOM_SLIME_SCORE}"
    )


def slime_learns(ppo: str = "PPO-1") -> Measure:
    """PPO (the label ``ppo``) learns the standard game quickly: the share of its
    replications (the control's seeds and any later one with an agent kept at 3·10⁶ steps;
    docs/reproduce.md, "PPO reading 2") whose agent at 3·10⁶ steps scores −4 per game or
    more over 50 games, binomial test against ½, with their scores and the random
    policy's beside."""
    from . import controls

    reading = next(r for r, label in PPO_LABELS.items() if label == ppo)

    def measure(data: str) -> Measurement:
        rows = [
            r
            for r in read_csv(os.path.join(data, controls.QUICKLY_CSV))
            if int(r["reading"]) == reading and r["mean"] != ""
        ]
        if not rows:
            return Measurement("", "share", None)
        scores = {
            int(r["seed"]): (
                float(r["mean"]),
                ""
                if int(r["judged_at"]) == controls.JUDGED_AT
                else f" (at {int(r['judged_at']):,})",
            )
            for r in rows
        }
        return _slime_share("at 3·10⁶ steps", ppo, scores, "games")

    return measure


SLIME_SYMMETRIC = "slime_ppo_symmetric"


def slime_effective(ppo: str = "PPO-1") -> Measure:
    """PPO (the label ``ppo``) develops effective agents on the symmetrical game
    (docs/reproduce.md, "The symmetrical game's row"): the share of its finished
    replications whose best agent, after the whole training, scores −4 per game or more
    over its 50 post-evaluation games of the symmetrical game, binomial test against ½."""
    label = f"{ppo}, symmetrical game"

    def measure(data: str) -> Measurement:
        games: dict[int, list[float]] = {}
        for r in read_csv(os.path.join(data, f"{SLIME_SYMMETRIC}_posteval.csv")):
            if r["condition"] == label:
                games.setdefault(int(r["seed"]), []).append(float(r["fitness"]))
        if not games:
            return Measurement("", "share", None)
        scores = {seed: (float(np.mean(g)), "") for seed, g in sorted(games.items())}
        return _slime_share("at the end of training", ppo, scores, "symmetrical games")

    return measure
