"""Does anything learn to *score* in this project's Slime Volley at the study's budget?

A description, not a test (no verdict comes from it): per protocol 2 reading and condition,
and for PPO's conditions, from the 50 games each best agent (and each initial network)
was post-evaluated on: the standard games of protocol 2's measures, except for PPO on the
symmetrical game, whose own post-evaluation plays 50 symmetrical games. A replication is
the unit:

- "beats its initial network": its best agent's mean score over the 50 games is above its
  own initial network's (paired by seed; protocol 2's L-tests on (iii) give the p);
- "not lost 5-0": the share of its games whose score is above −5, i.e. games in which the
  agent won a point or the time limit came first (the median over replications);
- "wins as many points as it loses": a mean score of 0 or more; the sentence below the
  table says whether any replication's best agent does.
"""

from __future__ import annotations

import os

import numpy as np

from ..analysis import read_csv
from .datasets import DATASETS
from .verdicts import number

# PPO on the standard game (both readings and the pipeline's control) and on the
# symmetrical one: every replication, finished or its best agent so far.
PPO_DATASETS = ("slime_ppo_standard", "slime_ppo_symmetric")
READING_NAMES = {"survival_lives": "survival-lives", "game_lives": "game-lives"}


def _games(rows: list[dict], label: str) -> dict[int, list[float]]:
    out: dict[int, list[float]] = {}
    for r in rows:
        if r["condition"] == label:
            out.setdefault(int(r["seed"]), []).append(float(r["fitness"]))
    return out


def _read(data: str, name: str) -> list[dict]:
    return read_csv(os.path.join(data, f"{name}.csv"))  # [] when the file is not there


def rows(data: str) -> list[dict]:
    """One dict per reading and condition that has finished replications (and each PPO
    replication, finished or its best agent so far): reading, condition, n, beats (k of n or
    ""), not_lost (best, initial; None when only the mean is at hand), top (the highest
    mean score, its seed)."""
    out = []
    for reading, shown in READING_NAMES.items():
        name = f"protocol2_{reading}"
        best_rows = _read(data, f"{name}_posteval")
        initial_rows = _read(data, f"{name}_initial")
        for label, _ in DATASETS[name].conditions:
            best, initial = _games(best_rows, label), _games(initial_rows, label)
            seeds = sorted(set(best) & set(initial))
            if seeds:
                out.append(_row(shown, label, {s: best[s] for s in seeds}, initial))
    for name in PPO_DATASETS:
        finished = _read(data, f"{name}_posteval")
        for label, _ in DATASETS[name].conditions:
            games = _games(finished, label)
            if games:
                out.append(_row("the package's game", label, games, {}))
        for r in _read(data, f"{name}_unfinished"):
            if r["mean"]:  # its best agent so far, post-evaluated on the same 50 games
                steps = f"{int(r['steps']):,} of {int(r['budget']):,} steps"
                out.append(
                    {
                        "reading": f"the package's game (still training: {steps})",
                        "condition": r["condition"],
                        "n": 1,
                        "beats": "",
                        "not_lost": None,
                        "top": (float(r["mean"]), int(r["seed"])),
                    }
                )
    return out


def _row(reading: str, label: str, best: dict, initial: dict) -> dict:
    mean = {s: float(np.mean(g)) for s, g in best.items()}
    top = max(mean, key=lambda s: mean[s])
    share = lambda games: float(np.mean(np.asarray(games) > -5))  # noqa: E731
    beats = sum(mean[s] > np.mean(initial[s]) for s in best) if initial else None
    return {
        "reading": reading,
        "condition": label,
        "n": len(best),
        "beats": "" if beats is None else f"{beats} of {len(best)}",
        "not_lost": (
            float(np.median([share(g) for g in best.values()])),
            float(np.median([share(initial[s]) for s in best])) if initial else None,
        ),
        "top": (mean[top], top),
    }


def table(data: str) -> str:
    found = rows(data)
    if not found:
        return "(not run)"
    lines = [
        "reading | condition | n | best agent's mean score above its initial network's | "
        "games not lost 5-0, median over replications: best agents (initial networks) | "
        "highest mean score of a best agent (seed)",
        "--- | --- | --- | --- | --- | ---",
    ]
    for r in found:
        shares = "(its games are in the archive)"
        if r["not_lost"] is not None:
            best_share, initial_share = r["not_lost"]
            shares = f"{best_share:.0%}" + (
                "" if initial_share is None else f" ({initial_share:.0%})"
            )
        lines.append(
            f"{r['reading']} | {r['condition']} | {r['n']} | {r['beats'] or '(no initial network)'}"
            f" | {shares} | {number(r['top'][0])} ({r['top'][1]})"
        )
    return "\n".join(lines) + "\n\n" + sentence(found)


def sentence(found: list[dict]) -> str:
    """Whether any best agent wins as many points as it loses, and the best there is."""
    even = [r for r in found if r["top"][0] >= 0]
    best = max(found, key=lambda r: r["top"][0])
    where = f"{best['condition']}, {best['reading']}, seed {best['top'][1]}"
    n = sum(r["n"] for r in found)
    if even:
        names = "; ".join(f"{r['condition']}, {r['reading']}" for r in even)
        return (
            f"Best agents that win as many points as they lose (a mean score of 0 or more): "
            f"in {names}; the highest mean score is {number(best['top'][0])} ({where})."
        )
    return (
        f"None of these {n} best agents wins as many points as it loses: the highest mean "
        f"score over 50 games is {number(best['top'][0])} ({where}); a mean of -5 is "
        f"losing every game 5-0."
    )
