"""docs/results.md's tables, computed from the data the project's runs left in ``docs/data``:
the study's claims as data (:data:`CLAIMS`), one rule that turns a measurement into a
verdict (:func:`verdict`), and the per-replication tables of each figure.

The page's generated parts sit between ``<!-- generated: NAME -->`` and ``<!-- end: NAME
-->`` markers; ``python -m evorobotpy2.resultspage --update docs/results.md`` rewrites
them from ``docs/data`` (and ``--check`` fails when the page is not current), so that no
number on the page is copied by hand.

Evidence kinds: a two-sided Wilcoxon rank-sum (Mann-Whitney U) test on one value per
replication; a two-sided Fisher exact test of the proportions of replications that show a
behaviour; the readings protocol's learning test (docs/reproduce.md); a cost measurement
(a ratio, no test).
"""

from __future__ import annotations

import argparse
import contextlib
import math
import os
import re
import sys
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .analysis import describe, per_replication, read_csv
from .config import load_config
from .errors import InputError
from .results import STAT_COLUMNS

ALPHA = 0.05

# Behaviour of a locomotor replication's best agent, from its post-evaluation means: the
# episodes are 1000 steps unless the robot falls.
FULL_EPISODE = 1000
STILL_METRES = 1.0


def behaviour(distance: float, steps: float) -> str:
    """stands: less than 1 m and the whole 1000 steps; falls: less than 1 m and the episode
    ended early (a fall); moves: 1 m or more."""
    if distance >= STILL_METRES:
        return "moves"
    return "stands" if steps >= FULL_EPISODE else "falls"


# ---------------------------------------------------------------------- the rule
def verdict(kind: str, direction: bool | None, p: float | None) -> str:
    """The page's one rule: a claim holds here when the measurement goes the study's way
    and its test gives p < 0.05; the same direction without significance is "direction
    only". A cost measurement (no test) holds when its ratio goes the study's way. A claim
    of no difference holds when the test finds none (p >= 0.05), which at n = 10 is the
    absence of evidence of a difference, not a proof of equality."""
    if direction is None:
        return "not measured"
    if kind == "same":
        return "yes (no difference found)" if p is not None and p >= ALPHA else "no (they differ)"
    if not direction:
        return "no (the other way)"
    if kind == "cost":
        return "yes"
    if p is None or not math.isfinite(p):
        return "direction only (no test possible)"
    return "yes" if p < ALPHA else "no, direction only"


@dataclass(frozen=True)
class Measurement:
    text: str  # what was measured, with n and p
    direction: bool | None
    p: float | None
    evidence: str


@dataclass(frozen=True)
class Claim:
    """One of the study's claims and how this project measures it."""

    figure: str
    claim: str  # in our words
    reported: str  # what the study reports
    measure: Callable[[str], Measurement]  # from the data folder
    budget: str
    missing: str = "not run"  # what the page says when the data is not there, and why

    def row(self, data: str) -> list[str]:
        m = self.measure(data)
        return [
            self.claim,
            self.figure,
            self.reported,
            self.missing if m.direction is None else m.text,
            self.budget,
            m.evidence,
            verdict(_kind(m.evidence), m.direction, m.p),
        ]


NO_DIFFERENCE = "rank-sum test (no difference expected)"


def _kind(evidence: str) -> str:
    if evidence == NO_DIFFERENCE:
        return "same"
    return "cost" if evidence.startswith("cost") else "test"


# ---------------------------------------------------------------------- measurements
def _groups(data: str, csv: str, column: str) -> dict[str, list[float]] | None:
    path = os.path.join(data, csv)
    rows = read_csv(path)
    return per_replication(rows, column) if rows else None


def _fmt(x: float) -> str:
    if not math.isfinite(x):
        return "nan"
    return f"{x:.2f}" if abs(x) < 100 else f"{x:.0f}"


def _p(p: float) -> str:
    return f"p = {p:.2g}" if p >= 0.001 else f"p = {p:.1e}"


def rank_sum(csv: str, higher: str, lower: str, column: str, unit: str = "") -> Callable:
    """``higher``'s replications above ``lower``'s (one value each: the mean of its
    post-evaluation episodes), two-sided rank-sum test."""

    def measure(data: str) -> Measurement:
        from scipy.stats import mannwhitneyu

        groups = _groups(data, csv, column)
        if not groups or higher not in groups or lower not in groups:
            return Measurement("not run", None, None, "rank-sum test")
        a, b = groups[higher], groups[lower]
        test = mannwhitneyu(a, b, alternative="two-sided")
        da, db = describe(a), describe(b)
        text = (
            f"median {_fmt(da['median'])}{unit} ({higher}, n = {len(a)}) vs "
            f"{_fmt(db['median'])}{unit} ({lower}, n = {len(b)}); {_p(float(test.pvalue))}"
        )
        # The direction of the test itself: U above its mean under no difference.
        direction = bool(test.statistic > len(a) * len(b) / 2)
        return Measurement(text, direction, float(test.pvalue), "rank-sum test")

    return measure


def no_difference(csv: str, a: str, b: str, column: str, unit: str = "") -> Callable:
    """``a``'s replications and ``b``'s do not differ: the two-sided rank-sum test finds
    no difference (the measurement has a direction only in the sense that data exists)."""
    by_rank = rank_sum(csv, a, b, column, unit)

    def measure(data: str) -> Measurement:
        m = by_rank(data)
        if m.direction is None:
            return Measurement("not run", None, None, NO_DIFFERENCE)
        return Measurement(m.text, True, m.p, NO_DIFFERENCE)

    return measure


def replications(data: str, csv: str) -> dict[str, list[tuple[int, float, float]]]:
    """condition -> [(seed, mean distance, mean steps)] of a locomotor panel."""
    out: dict[str, dict[int, list[tuple[float, float]]]] = {}
    for r in read_csv(os.path.join(data, csv)):
        out.setdefault(r["condition"], {}).setdefault(int(r["seed"]), []).append(
            (float(r["distance"]), float(r["steps"]))
        )
    return {
        c: [
            (s, float(np.mean([d for d, _ in v])), float(np.mean([n for _, n in v])))
            for s, v in sorted(seeds.items())
        ]
        for c, seeds in out.items()
    }


def proportion(csv: str, more: str, fewer: str, what: str) -> Callable:
    """``more``'s replications show behaviour ``what`` more often than ``fewer``'s,
    two-sided Fisher exact test."""

    def measure(data: str) -> Measurement:
        from scipy.stats import fisher_exact

        reps = replications(data, csv) if os.path.exists(os.path.join(data, csv)) else {}
        if more not in reps or fewer not in reps:
            return Measurement("not run", None, None, "proportion test (Fisher)")
        ka = sum(behaviour(d, n) == what for _, d, n in reps[more])
        kb = sum(behaviour(d, n) == what for _, d, n in reps[fewer])
        na, nb = len(reps[more]), len(reps[fewer])
        p = float(fisher_exact([[ka, na - ka], [kb, nb - kb]]).pvalue)
        text = f"{what}: {ka} of {na} ({more}) vs {kb} of {nb} ({fewer}); {_p(p)}"
        return Measurement(text, ka / na > kb / nb, p, "proportion test (Fisher)")

    return measure


def learns(csv: str, condition: str) -> Callable:
    """The readings protocol's learning test on ``condition``'s learning table."""

    def measure(data: str) -> Measurement:
        from .analysis import learning_verdict

        rows = [r for r in read_csv(os.path.join(data, csv)) if r["condition"] == condition]
        if not rows:
            return Measurement("not run", None, None, "learning test")
        best = read_csv(os.path.join(data, csv.replace("_learning.csv", "_posteval.csv")))
        initial = read_csv(os.path.join(data, csv.replace("_learning.csv", "_initial.csv")))
        v = learning_verdict(rows, best, initial)
        text = (
            f"last 20 generations above the first 20 in {v.improved} of {v.seeds} seeds; "
            f"best agents {v.best_minus_initial:+.2f} points per game over the initial "
            f"networks, one-sided {_p(v.p_games)}"
        )
        # Both parts of the protocol: the generations (2 of 3, or two thirds) and the games.
        ok = 3 * v.improved >= 2 * v.seeds
        return Measurement(text, v.best_minus_initial > 0 and ok, v.p_games, "learning test")

    return measure


def cost(csv: str, cheaper: str, dearer: Sequence[str]) -> Callable:
    """Seconds per million steps from bench_costs (a CSV: algorithm, seconds)."""

    def measure(data: str) -> Measurement:
        rows = {
            r["algorithm"]: float(r["seconds_per_million_steps"])
            for r in read_csv(os.path.join(data, csv))
        }
        if cheaper not in rows or not all(d in rows for d in dearer):
            return Measurement("not measured", None, None, "cost measurement")
        ratios = ", ".join(f"{d} {rows[d] / rows[cheaper]:.0f}x" for d in dearer)
        text = f"seconds per million Hopper steps, one core: {ratios} those of {cheaper}"
        return Measurement(
            text, all(rows[d] > rows[cheaper] for d in dearer), None, "cost measurement"
        )

    return measure


# ---------------------------------------------------------------------- the claims
# Slime Volley's readings of the training game (reward, ending), the protocol's order.
READINGS = (
    ("game_lives", "game, lives"),
    ("survival_lives", "survival, lives"),
    ("game_time", "game, time"),
)

TWO_M = "2·10⁶ steps"
TEN_M = "10⁷ steps"

# What the PPO rows say until their first replication is archived: the runs take more than
# one session here, and resume from the checkpoints the archive keeps (docs/runs/*/unfinished).
PPO_HOPPER_TRAINING = "training (about 0.8 core-hours a replication here; resumed from the archive)"

CLAIMS: list[Claim] = [
    Claim(
        "3-4",
        "With the upright bonus, OpenAI-ES Hopper agents stand still",
        "ES avoids falling by standing still with the incentive",
        proportion("figures34_hopper_posteval.csv", "OpenAI-ES v0", "OpenAI-ES v5", "stands"),
        TWO_M,
    ),
    Claim(
        "3-4",
        "Without the bonus, OpenAI-ES Hopper agents travel farther",
        "ES develops walking without the incentive",
        rank_sum("figures34_hopper_posteval.csv", "OpenAI-ES v5", "OpenAI-ES v0", "distance", " m"),
        TWO_M,
    ),
    Claim(
        "3-4",
        "With the upright bonus, OpenAI-ES Walker2D agents stand still",
        "as for Hopper",
        proportion("figures34_walker2d_posteval.csv", "OpenAI-ES v0", "OpenAI-ES v5", "stands"),
        TWO_M,
    ),
    Claim(
        "3-4",
        "Without the bonus, OpenAI-ES Walker2D agents travel farther",
        "as for Hopper",
        rank_sum(
            "figures34_walker2d_posteval.csv", "OpenAI-ES v5", "OpenAI-ES v0", "distance", " m"
        ),
        TWO_M,
    ),
    Claim(
        "3",
        "Without the bonus, OpenAI-ES Hopper agents travel farther than PPO's",
        "PPO agents fall after a few steps without the incentive",
        rank_sum("figures34_hopper_posteval.csv", "OpenAI-ES v5", "PPO v5", "distance", " m"),
        TWO_M + ", PPO seeds 1-3",
        PPO_HOPPER_TRAINING,
    ),
    Claim(
        "3-4",
        "PPO Hopper agents travel farther with the bonus than without",
        "PPO benefits from the incentive",
        rank_sum("figures34_hopper_posteval.csv", "PPO v0", "PPO v5", "distance", " m"),
        TWO_M + ", seeds 1-3",
        PPO_HOPPER_TRAINING,
    ),
    Claim(
        "2",
        "Small action noise (0.01) beats a deterministic policy, Hopper",
        "p < 0.001",
        rank_sum("figure2_hopper_posteval.csv", "gaussian 0.01", "deterministic", "fitness"),
        TWO_M,
    ),
    Claim(
        "2",
        "A diagonal gaussian policy is worse than a deterministic one, Hopper",
        "p < 0.001",
        rank_sum("figure2_hopper_posteval.csv", "deterministic", "diagonal gaussian", "fitness"),
        TWO_M,
    ),
    Claim(
        "2",
        "Small action noise (0.01) does as well as a deterministic policy, Walker2D",
        "p > 0.05 (no difference)",
        no_difference("figure2_walker2d_posteval.csv", "gaussian 0.01", "deterministic", "fitness"),
        TWO_M,
    ),
    Claim(
        "2",
        "A diagonal gaussian policy is worse than a deterministic one, Walker2D",
        "p < 0.001",
        rank_sum("figure2_walker2d_posteval.csv", "deterministic", "diagonal gaussian", "fitness"),
        TWO_M,
    ),
    *(
        Claim(
            "5",
            f"Standard OpenAI-ES learns the symmetrical Slime Volley, trained under ({shown})",
            "ES solves the symmetrical version (figure 5, bottom)",
            learns(f"readings_{reading}_learning.csv", "standard"),
            TEN_M + ", seeds 1-3",
        )
        for reading, shown in READINGS
    ),
    *(
        Claim(
            "6",
            f"Super-symmetric OpenAI-ES beats standard OpenAI-ES, trained under ({shown})",
            "p < 0.01 (10 replications)",
            rank_sum(f"readings_{reading}_posteval.csv", "super-symmetric", "standard", "fitness"),
            TEN_M + ", seeds 1-3",
        )
        for reading, shown in READINGS
    ),
    Claim(
        "5",
        "Standard OpenAI-ES fails the standard game and solves the symmetrical one",
        "ES fails on the standard game (figure 5, top), solves the symmetrical one",
        rank_sum("figure5_games_posteval.csv", "symmetrical", "standard", "fitness"),
        TEN_M,
        missing="not run: no reading of the training game qualified (the readings protocol "
        "runs figures 5-6 only under one that does)",
    ),
    Claim(
        "2 (section)",
        "OpenAI-ES costs less per step than PPO, TD3 and SAC",
        "ES is cheaper and parallelises better",
        cost("costs.csv", "OpenAI-ES", ("PPO", "TD3", "SAC")),
        "bench_costs",
    ),
]

CLAIMS_HEADER = [
    "claim",
    "figure",
    "the study reports",
    "measured here",
    "budget",
    "evidence",
    "holds here?",
]


def markdown(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    lines = [" | ".join(header), " | ".join("---" for _ in header)]
    lines += [" | ".join(str(c).replace("|", "\\|") for c in row) for row in rows]
    return "\n".join(lines)


def claims_table(data: str, claims: Sequence[Claim] = CLAIMS) -> str:
    return markdown(CLAIMS_HEADER, [c.row(data) for c in claims])


# ---------------------------------------------------------------------- per-figure tables
def summary_table(data: str, csv: str, column: str, unit: str = "") -> str:
    """Per condition: n, median, IQR, mean and every replication's value (seed order)."""
    rows = read_csv(os.path.join(data, csv))
    if not rows:
        return "(not run)"
    groups = per_replication(rows, column)
    seeds = {c: sorted({int(r["seed"]) for r in rows if r["condition"] == c}) for c in groups}
    out = []
    for c, values in groups.items():
        d = describe(values)
        each = ", ".join(f"{v:.1f}" for v in values)
        out.append(
            [
                c,
                d["n"],
                _fmt(d["median"]) + unit,
                _fmt(d["iqr"]),
                _fmt(d["mean"]),
                f"{_seeds(seeds[c])}: {each}",
            ]
        )
    return markdown(["condition", "n", "median", "IQR", "mean", "per replication (seeds)"], out)


def _seeds(seeds: Sequence[int]) -> str:
    if seeds == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    return ",".join(map(str, seeds))


def tests_table(data: str, csv: str, column: str) -> str:
    from .analysis import rank_sum_tests

    rows = read_csv(os.path.join(data, csv))
    if not rows:
        return "(not run)"
    tests = rank_sum_tests(per_replication(rows, column))
    return markdown(
        ["comparison", "U", "p (two-sided rank-sum)"],
        [[f"{t.a} vs {t.b}", f"{t.statistic:.1f}", f"{t.pvalue:.2g}"] for t in tests],
    )


def behaviour_table(data: str, csv: str) -> str:
    """Each replication's distance, episode length and behaviour, by the rule above."""
    reps = replications(data, csv) if os.path.exists(os.path.join(data, csv)) else {}
    if not reps:
        return "(not run)"
    out = []
    for c, values in reps.items():
        kinds = [behaviour(d, n) for _, d, n in values]
        counts = ", ".join(
            f"{k} {kinds.count(k)}" for k in ("moves", "stands", "falls") if kinds.count(k)
        )
        each = "; ".join(f"{s}: {d:.1f} m, {n:.0f} steps" for s, d, n in values)
        out.append([c, len(values), counts, each])
    return markdown(["condition", "n", "behaviour", "per replication (seed: distance, steps)"], out)


def learning_table(data: str, csv: str) -> str:
    """Each replication's learning test (docs/reproduce.md): its population means, its best
    agent's and its initial network's standard-game score and game length."""
    rows = read_csv(os.path.join(data, csv))
    if not rows:
        return "(not run)"
    out = [
        [
            r["condition"],
            r["seed"],
            r["generations"],
            _fmt(float(r["first"])),
            _fmt(float(r["last"])),
            f"{float(r['p_generations']):.2g}",
            _fmt(float(r["best_score"])),
            _fmt(float(r["initial_score"])),
            f"{float(r['p_games']):.2g}",
            f"{float(r['best_steps']):.0f} vs {float(r['initial_steps']):.0f}",
            f"{float(r['p_steps']):.2g}",
        ]
        for r in rows
    ]
    header = [
        "condition",
        "seed",
        "generations",
        "population mean, first 20",
        "last 20",
        "p (last > first)",
        "best agent's score, 50 games",
        "initial network's",
        "p (best > initial)",
        "game length, best vs initial (steps)",
        "p (longer)",
    ]
    return markdown(header, out)


def _length(best: Sequence[dict], initial: Sequence[dict], condition: str) -> str:
    """Mean standard-game length of the best agents against the initial networks."""
    from .analysis import one_sided_greater

    b = [float(r["steps"]) for r in best if r["condition"] == condition]
    i = [float(r["steps"]) for r in initial if r["condition"] == condition]
    if not b or not i:
        return ""
    return f"{np.mean(b):.0f} vs {np.mean(i):.0f}; {_p(one_sided_greater(b, i))}"


def readings_table(data: str) -> str:
    """The sweep's cells: per reading and variant, the learning test's parts, the game
    length and the 50-game scores; the protocol's verdict on standard OpenAI-ES, the
    choice, and the variants compared."""
    from scipy.stats import mannwhitneyu

    from .analysis import learning_verdict

    out, chosen = [], False
    for reading, shown in READINGS:
        base = os.path.join(data, f"readings_{reading}")
        learning = read_csv(base + "_learning.csv")
        if not learning:
            out.append([shown, "", "not run", "", "", "", "", "", ""])
            continue
        best, initial = read_csv(base + "_posteval.csv"), read_csv(base + "_initial.csv")
        groups = per_replication(best, "fitness")
        for variant in ("standard", "super-symmetric"):
            v = learning_verdict([r for r in learning if r["condition"] == variant], best, initial)
            if variant == "standard":
                says = "qualifies" if v.learns else "does not qualify"
                pick = "chosen" if v.learns and not chosen else ""
                chosen = chosen or v.learns
            else:
                says, pick = ("learns" if v.learns else "does not learn"), ""
            out.append(
                [
                    shown,
                    variant,
                    f"{v.improved} of {v.seeds} (untested: {v.improved_bare})",
                    f"{v.best_minus_initial:+.3f}",
                    f"{v.p_games:.2g}",
                    _length(best, initial, variant),
                    ", ".join(f"{x:.2f}" for x in groups.get(variant, [])),
                    says,
                    pick,
                ]
            )
        a, b = groups.get("super-symmetric", []), groups.get("standard", [])
        if a and b:
            p = float(mannwhitneyu(a, b, alternative="two-sided").pvalue)
            versus = f"rank-sum on the 50-game scores: {_p(p)}"
            out.append([shown, "super-symmetric vs standard", "", "", "", "", versus, "", ""])
    header = [
        "reading (reward, ending)",
        "OpenAI-ES",
        "seeds whose last 20 generations are above the first 20 (p < 0.05)",
        "best agents minus initial networks (points per game)",
        "one-sided p (150 vs 150 games)",
        "game length, best agents vs initial networks (steps)",
        "best agents' 50-game scores (seeds 1-3)",
        "the protocol says",
        "choice",
    ]
    return markdown(header, out)


def costs_table(data: str) -> str:
    """bench_costs's seconds per million Hopper steps, before and after the speedups."""
    rows = read_csv(os.path.join(data, "costs.csv"))
    if not rows:
        return "(not measured)"
    seconds = {r["algorithm"]: float(r["seconds_per_million_steps"]) for r in rows}
    base = seconds["OpenAI-ES"]
    out = [
        [
            r["algorithm"],
            f"{float(r['seconds_per_million_steps']):.0f}",
            f"{float(r['cpu_seconds_per_million_steps']):.0f}",
            f"{float(r['seconds_per_million_steps']) / base:.1f}x",
        ]
        for r in rows
    ]
    return markdown(["algorithm", "seconds per million steps (wall)", "(CPU)", "x OpenAI-ES"], out)


def cpu_hours_table(data: str) -> str:
    """``reproduce.py list``'s estimate of each figure of the study, at its replications,
    from the measured single-core throughputs (:data:`evorobotpy2.figures.STEPS_PER_SECOND`)."""
    from .experiments import EXPERIMENTS, Request, plan
    from .figures import steps_per_second

    out, total, seen = [], 0.0, set()
    for name in ("figure1", "figure2", "figure3", "figure4", "figure5", "figure6"):
        jobs = [j for j in plan(Request((name,)), write=False).jobs if j.name not in seen]
        seen.update(j.name for j in jobs)
        hours = sum(j.budget / 3600.0 / steps_per_second(j.config) for j in jobs)
        total += hours
        out.append([name, EXPERIMENTS[name].title, f"{hours:,.0f}"])
    out.append(["all", "(a condition shared by two figures counted once)", f"{total:,.0f}"])
    return markdown(["figure", "what", "CPU-hours on one core"], out)


# What each generated block holds: NAME -> function of the data folder.
BLOCKS: dict[str, Callable[[str], str]] = {
    "claims": claims_table,
    "costs": costs_table,
    "cpu_hours": cpu_hours_table,
}


def register_tables() -> None:
    """The per-figure blocks (their names say the CSV and the column)."""
    for name, csv, column, unit in (
        ("figures34_hopper", "figures34_hopper_posteval.csv", "distance", " m"),
        ("figures34_walker2d", "figures34_walker2d_posteval.csv", "distance", " m"),
        ("figure2_hopper", "figure2_hopper_posteval.csv", "fitness", ""),
        ("figure2_walker2d", "figure2_walker2d_posteval.csv", "fitness", ""),
        ("figure6", "figure6_symmetrical_posteval.csv", "fitness", ""),
        ("figure5_games", "figure5_games_posteval.csv", "fitness", ""),
        ("figure5_ppo", "figure5_ppo_posteval.csv", "fitness", ""),
        ("slime_ppo_standard", "slime_ppo_standard_posteval.csv", "fitness", ""),
    ):
        BLOCKS[f"{name}_summary"] = lambda d, csv=csv, column=column, unit=unit: summary_table(
            d, csv, column, unit
        )
        BLOCKS[f"{name}_tests"] = lambda d, csv=csv, column=column: tests_table(d, csv, column)
    for name in ("figures34_hopper", "figures34_walker2d"):
        BLOCKS[f"{name}_behaviour"] = lambda d, name=name: behaviour_table(
            d, f"{name}_posteval.csv"
        )
    for name in ("figure6_symmetrical", "figure5_symmetrical", "figure5_standard"):
        BLOCKS[f"{name}_learning"] = lambda d, name=name: learning_table(d, f"{name}_learning.csv")
    BLOCKS["readings"] = readings_table
    for reading in ("game_lives", "survival_lives", "game_time"):
        BLOCKS[f"readings_{reading}_learning"] = lambda d, r=reading: learning_table(
            d, f"readings_{r}_learning.csv"
        )


register_tables()

# What each picture of a dataset shows (figure_names' order: curves, then the box plot).
CURVE_CAPTIONS = {
    "bestgfit": "best post-evaluated fitness so far during training",
    "avgfit": "population mean fitness during training",
}


def pictures(data: str, name: str) -> str:
    """The Markdown images of dataset ``name`` that ``figures/`` (beside ``data``) holds."""
    ds = datasets("")[name]
    folder = os.path.join(os.path.dirname(os.path.abspath(data)), "figures")
    captions = [
        f"{name}: {CURVE_CAPTIONS.get(c, c)} (mean over replications, shaded: 90% bootstrap "
        "interval)"
        for c in ds.curves
    ] + [f"{name}: post-evaluated {ds.column}, one value per replication"]
    shown = [
        f"![{caption}](figures/{file})"
        for file, caption in zip(figure_names(name, ds), captions, strict=True)
        if os.path.exists(os.path.join(folder, file))
    ]
    return "\n".join(shown) or "(no pictures yet)"


def register_pictures() -> None:
    for name in datasets(""):
        BLOCKS[f"{name}_pictures"] = lambda d, name=name: pictures(d, name)
        BLOCKS[f"{name}_unfinished"] = lambda d, name=name: unfinished_table(d, name)


# ---------------------------------------------------------------------- the data
@dataclass(frozen=True)
class Dataset:
    """A CSV of docs/data: the post-evaluation rows of some condition folders, relabelled
    (and, with ``learning``, their initial networks' rows and their learning table)."""

    episodes: int
    conditions: tuple[tuple[str, str], ...]  # (label on the page, condition folder name)
    learning: bool = False
    column: str = "fitness"  # the post-evaluation column its box plot shows
    curves: tuple[str, ...] = ("bestgfit",)  # the statS columns its curves show


def _pairs(**labels: str) -> tuple[tuple[str, str], ...]:
    return tuple(labels.items())


def _slime(suffix: str) -> dict[str, Dataset]:
    """Figures 5-6's data under a reading (folder suffix: "", "_survival", "_time")."""
    s = suffix
    return {
        "figure6_symmetrical": Dataset(
            50,
            (
                ("standard", f"slimevolley_symmetric_standard_es{s}"),
                ("super-symmetric", f"slimevolley_symmetric_supersymmetric_es{s}"),
            ),
            learning=True,
        ),
        "figure5_symmetrical": Dataset(
            50, (("OpenAI-ES", f"slimevolley_symmetric_standard_es{s}"),), learning=True
        ),
        "figure5_standard": Dataset(
            50, (("OpenAI-ES", f"slimevolley_standard_es{s}"),), learning=True
        ),
        "figure5_games": Dataset(
            50,
            (
                ("symmetrical", f"slimevolley_symmetric_standard_es{s}"),
                ("standard", f"slimevolley_standard_es{s}"),
            ),
        ),
        "figure5_ppo": Dataset(
            50,
            (
                ("PPO, symmetrical", f"slimevolley_symmetric_ppo{s}"),
                ("PPO, standard", f"slimevolley_ppo{s}"),
            ),
        ),
    }


def datasets(slime_suffix: str | None = None) -> dict[str, Dataset]:
    """Every dataset; figures 5-6's only with ``slime_suffix``, the reading they were run
    under (the readings protocol may choose none: then they are not run)."""
    out = {
        "figures34_hopper": Dataset(
            5,
            (
                ("OpenAI-ES v5", "hopper_v5"),
                ("OpenAI-ES v0", "hopper_v0"),
                ("PPO v5", "hopper_v5_ppo"),
                ("PPO v0", "hopper_v0_ppo"),
            ),
            column="distance",
        ),
        "figures34_walker2d": Dataset(
            5,
            (("OpenAI-ES v5", "walker2d_v5"), ("OpenAI-ES v0", "walker2d_v0")),
            column="distance",
        ),
        "figure2_hopper": Dataset(
            5,
            (
                ("deterministic", "hopper_v5"),
                ("gaussian 0.01", "hopper_noise1"),
                ("diagonal gaussian", "hopper_noise2"),
            ),
        ),
        "figure2_walker2d": Dataset(
            5,
            (
                ("deterministic", "walker2d_v5"),
                ("gaussian 0.01", "walker2d_noise1"),
                ("diagonal gaussian", "walker2d_noise2"),
            ),
        ),
    }
    # Figure 5's control: PPO on the standard game (the package's), 50 standard games.
    out["slime_ppo_standard"] = Dataset(
        50, (("PPO, standard game", "slimevolley_ppo"),), curves=("bestgfit", "avgfit")
    )
    for reading, suffix in (
        ("game_lives", ""),
        ("survival_lives", "_survival"),
        ("game_time", "_time"),
    ):
        out[f"readings_{reading}"] = Dataset(
            50,
            (
                ("standard", f"slimevolley_symmetric_standard_es{suffix}"),
                ("super-symmetric", f"slimevolley_symmetric_supersymmetric_es{suffix}"),
            ),
            learning=True,
            curves=("bestgfit", "avgfit"),
        )
    if slime_suffix is not None:
        out.update(_slime(slime_suffix))
    return out


def collect(
    roots: Sequence[str],
    data: str,
    slime_suffix: str | None = None,
    seeds: dict[str, Sequence[int]] | None = None,
    figures: str | None = None,
) -> list[str]:
    """Write docs/data's CSVs from the run folders under ``roots`` (the archive, or
    reproduce.py's output folders: the conditions of a dataset that are post-evaluated; a
    dataset with none is skipped), and with ``figures`` each dataset's pictures there
    (:func:`draw`); ``seeds`` keeps those replications of a dataset only (the readings
    sweep: seeds 1-3 of folders a figure may extend). Returns the files."""
    from .analysis import CSV_FIELDS, LEARNING_FIELDS, learning_rows, write_csv

    def find(name: str) -> str | None:
        hits = [os.path.join(r, name) for r in roots if os.path.isdir(os.path.join(r, name))]
        return hits[0] if hits else None

    os.makedirs(data, exist_ok=True)
    written = []
    for name, ds in datasets(slime_suffix).items():
        found = [(label, f) for label, f in ((lb, find(c)) for lb, c in ds.conditions) if f]
        written += _collect_unfinished(name, ds, found, data, figures)
        # The conditions post-evaluated so far (a dataset none of whose are is skipped).
        folders = [
            (label, f)
            for label, f in ((label, find(cond)) for label, cond in ds.conditions)
            if f is not None and os.path.exists(os.path.join(f, f"posteval_e{ds.episodes}.csv"))
        ]
        if not folders:
            continue
        keep = set((seeds or {}).get(name, ())) or None
        best, initial, learning = [], [], []
        for label, folder in folders:
            rows = [
                {**r, "condition": label}
                for r in read_csv(os.path.join(folder, f"posteval_e{ds.episodes}.csv"))
                if keep is None or int(r["seed"]) in keep
            ]
            best += rows
            if ds.learning:
                init = [
                    {**r, "condition": label}
                    for r in read_csv(os.path.join(folder, f"posteval_init_e{ds.episodes}.csv"))
                    if keep is None or int(r["seed"]) in keep
                ]
                initial += init
                run_seeds = sorted({int(r["seed"]) for r in rows})
                learning += learning_rows(folder, label, run_seeds, rows, init)
        files = {f"{name}_posteval.csv": (best, CSV_FIELDS)}
        if ds.learning:
            files[f"{name}_initial.csv"] = (initial, CSV_FIELDS)
            files[f"{name}_learning.csv"] = (learning, LEARNING_FIELDS)
        for file, (rows, fields) in files.items():
            path = os.path.join(data, file)
            write_csv(path, rows, fields)
            written.append(path)
        if figures is not None:
            written += draw(name, ds, folders, best, figures, keep)
    return written


UNFINISHED_FIELDS = ("condition", "seed", "steps", "budget", "episodes", "mean", "training")


def _collect_unfinished(
    name: str,
    ds: Dataset,
    folders: Sequence[tuple[str, str]],
    data: str,
    figures: str | None,
) -> list[str]:
    """``NAME_unfinished.csv`` (and, with ``figures``, its curves so far): per replication
    still training in an archive, the steps its kept checkpoint reached and its best agent
    so far post-evaluated as the finished ones are (:meth:`Archive.evaluate_unfinished`:
    computed once, kept in the archive). A dataset with none has neither file."""
    from .analysis import plot_curves, write_csv
    from .archive import Archive

    rows, curves = [], {}
    bestgfit = STAT_COLUMNS.index("bestgfit")
    for label, folder in folders:
        archive = Archive(os.path.dirname(os.path.abspath(folder)))
        condition = os.path.basename(os.path.abspath(folder))
        for seed in archive.unfinished_seeds(condition):
            steps, stat = archive.progress(condition, seed)
            got = archive.evaluate_unfinished(condition, seed, ds.episodes)
            values = [float(r[ds.column]) for r in got]
            config = load_config(archive.ini(condition))
            rows.append(
                {
                    "condition": label,
                    "seed": seed,
                    "steps": steps,
                    "budget": config.maxsteps_budget,
                    "episodes": len(values),
                    "mean": repr(float(np.mean(values))) if values else "",
                    "training": repr(float(stat[-1, bestgfit])) if len(stat) else "",
                }
            )
            if len(stat):
                column = STAT_COLUMNS.index(ds.curves[0])
                curves.setdefault(f"{label} (still training)", []).append(
                    (stat[:, 0], stat[:, column])
                )
    paths = [os.path.join(data, f"{name}_unfinished.csv")]
    if figures is not None:
        paths.append(os.path.join(figures, f"{name}_unfinished_curves.png"))
    if not rows:
        for stale in paths:
            with contextlib.suppress(FileNotFoundError):
                os.remove(stale)
        return []
    write_csv(paths[0], rows, UNFINISHED_FIELDS)
    if figures is not None and curves:
        os.makedirs(figures, exist_ok=True)
        plot_curves(curves, paths[1], ylabel=f"{ds.curves[0]} so far")
        return paths
    return paths[:1]


def unfinished_table(data: str, name: str) -> str:
    """The replications of dataset ``name`` still training (``NAME_unfinished.csv``) and
    their curves so far."""
    rows = read_csv(os.path.join(data, f"{name}_unfinished.csv"))
    if not rows:
        return "(none training)"
    ds = datasets("")[name]
    table = markdown(
        [
            "condition",
            "seed",
            "its checkpoint: steps so far",
            f"best agent so far: mean {ds.column} over its episodes",
            "its training evaluation",
        ],
        [
            [
                r["condition"],
                r["seed"],
                f"{int(r['steps']):,} of {int(r['budget']):,} steps "
                f"({int(r['steps']) / int(r['budget']):.0%})",
                f"{_fmt(float(r['mean']))} ({r['episodes']} episodes)"
                if r["mean"]
                else "(none yet)",
                _fmt(float(r["training"])) if r["training"] else "",
            ]
            for r in rows
        ],
    )
    picture = os.path.join(os.path.dirname(os.path.abspath(data)), "figures")
    file = f"{name}_unfinished_curves.png"
    if os.path.exists(os.path.join(picture, file)):
        caption = f"{name}: {CURVE_CAPTIONS.get(ds.curves[0], ds.curves[0])}, still training"
        table += f"\n\n![{caption}](figures/{file})"
    return table


def figure_names(name: str, ds: Dataset) -> list[str]:
    """The pictures of dataset ``name`` (:func:`draw`), in the order the page shows them."""
    curves = [f"{name}_curves.png"] + [f"{name}_curves_{c}.png" for c in ds.curves[1:]]
    return [*curves, f"{name}_box_{ds.column}.png"]


def draw(
    name: str,
    ds: Dataset,
    folders: Sequence[tuple[str, str]],
    rows: Sequence[dict],
    out: str,
    seeds: set[int] | None = None,
) -> list[str]:
    """Dataset ``name``'s pictures in ``out``, from its (label, folder) pairs and their
    post-evaluation ``rows``: the training curves of each of its statS columns (mean over
    replications, 90% bootstrap interval) and the box plot of its column (one value per
    replication)."""
    from .analysis import load_curves, plot_boxes, plot_curves

    os.makedirs(out, exist_ok=True)
    paths = [os.path.join(out, n) for n in figure_names(name, ds)]
    for path, column in zip(paths, ds.curves, strict=False):
        curves = {label: load_curves(folder, column, seeds) for label, folder in folders}
        plot_curves(curves, path, ylabel=column)
    groups = per_replication(rows, ds.column)
    plot_boxes(groups, paths[-1], ylabel=f"post-evaluated {ds.column} (mean over episodes)")
    return paths


register_pictures()

MARKER = re.compile(r"<!-- generated: (\S+) -->\n.*?<!-- end: \1 -->", re.S)


def render(page: str, data: str) -> str:
    """``page`` with every generated block rewritten from ``data``."""

    def block(m: re.Match) -> str:
        name = m.group(1)
        if name not in BLOCKS:
            raise InputError(f"unknown generated block {name!r}; known: {', '.join(BLOCKS)}")
        return f"<!-- generated: {name} -->\n{BLOCKS[name](data)}\n<!-- end: {name} -->"

    return MARKER.sub(block, page)


def main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m evorobotpy2.resultspage", description=__doc__.splitlines()[0]
    )
    p.add_argument("page", nargs="?", help="the Markdown page (docs/results.md)")
    p.add_argument("--data", default=None, help="the data folder (default: data/ beside the page)")
    p.add_argument("--check", action="store_true", help="fail when the page is not current")
    p.add_argument(
        "--collect",
        nargs="+",
        metavar="ROOT",
        help="first rewrite the data folder and the figures (figures/ beside the page) from "
        "these roots of condition folders (the archive: docs/runs); a replication still "
        "training there is reported from its kept checkpoint, its best agent so far "
        "post-evaluated once (the rows kept beside it)",
    )
    p.add_argument(
        "--slime",
        default=None,
        help="folder suffix of the reading figures 5-6 ran under (none given: not run)",
    )
    p.add_argument(
        "--verify",
        metavar="ARCHIVE",
        help="replay the archived agents with the archived settings and check that each "
        "reproduces its archived post-evaluation rows exactly (exit 1 on a mismatch)",
    )
    p.add_argument(
        "--sample", type=int, metavar="K", help="with --verify: K replications drawn at random"
    )
    args = p.parse_args(argv)
    from .cli import guarded

    return guarded("resultspage", lambda: _main(args))


def _main(args: argparse.Namespace) -> int:
    if args.verify:
        from .archive import verify

        problems = verify(args.verify, args.sample, echo=lambda line: print(line, flush=True))
        for problem in problems:
            print(f"MISMATCH {problem}", flush=True)
        print(f"{len(problems)} mismatch(es)")
        return 1 if problems else 0
    if args.sample is not None:
        raise InputError("--sample applies to --verify")
    if not args.page:
        raise InputError("give the page (docs/results.md), or --verify ARCHIVE")
    where = os.path.dirname(os.path.abspath(args.page))
    data = args.data or os.path.join(where, "data")
    if args.collect:
        for path in collect(
            args.collect,
            data,
            args.slime,
            {f"readings_{r}": (1, 2, 3) for r in ("game_lives", "survival_lives", "game_time")},
            figures=os.path.join(where, "figures"),
        ):
            print(f"wrote {path}")
        archive_readme(args.collect[0])
    with open(args.page) as fh:
        page = fh.read()
    new = render(page, data)
    if args.check:
        if new != page:
            print(
                f"{args.page} is not current: python -m evorobotpy2.resultspage {args.page}",
                file=sys.stderr,
            )
            return 1
        return 0
    with open(args.page, "w") as fh:
        fh.write(new)
    return 0


def archive_table(root: str) -> str:
    """The archive's conditions: replications, weight, weight per replication; the total."""
    from .archive import weight

    sizes = weight(root)
    if not sizes:
        return "(empty)"
    rows = [
        [name, n, f"{size / 1024:.0f} KB", f"{size / 1024 / max(n, 1):.0f} KB"]
        for name, (n, size) in sizes.items()
    ]
    total = sum(size for _, size in sizes.values())
    count = sum(n for n, _ in sizes.values())
    rows.append(["all", count, f"{total / 2**20:.1f} MB", ""])
    return markdown(["condition", "replications", "on disk", "per replication"], rows)


def archive_readme(root: str) -> None:
    """Rewrite the archive table of ``ROOT/README.md`` (when the root has one)."""
    path = os.path.join(root, "README.md")
    if not os.path.exists(path):
        return
    with open(path) as fh:
        text = fh.read()
    block = f"<!-- generated: archive -->\n{archive_table(root)}\n<!-- end: archive -->"
    new = re.sub(
        r"<!-- generated: archive -->\n.*?<!-- end: archive -->", lambda _: block, text, flags=re.S
    )
    if new != text:
        from .results import save_text

        save_text(path, new)


if __name__ == "__main__":
    raise SystemExit(main())
