"""The page's tables of the measurements made from the archive alone (no training), each
a function of the data folder: robustness to action noise, steps to a return level, the
agents two conditions share, BipedalWalkerHardcore's training course, and the costs."""

from __future__ import annotations

import os
from collections.abc import Callable

import numpy as np

from .. import stats
from ..analysis import read_csv
from . import derived, efficiency, measures
from .tables import _grouped, markdown
from .verdicts import number, p_value


def robustness(data: str) -> str:
    """Figure 2's agents with and without the 0.01 action noise, per replication."""
    swapped = read_csv(os.path.join(data, derived.ROBUSTNESS))
    if not swapped:
        return "(not run)"
    out = []
    fitness = lambda r: float(r["fitness"])  # noqa: E731
    for robot in ("hopper", "walker2d"):
        own = read_csv(os.path.join(data, f"figure2_{robot}_posteval.csv"))
        for label, trained, swapped_label in (
            ("deterministic", "deterministic", f"{robot} deterministic, with noise 0.01"),
            ("gaussian 0.01", "gaussian 0.01", f"{robot} gaussian 0.01, without noise"),
        ):
            a = measures.by_seed(own, trained, fitness)
            b = measures.by_seed(swapped, swapped_label, fitness)
            seeds = sorted(set(a) & set(b))
            if not seeds:
                continue
            with_noise = [b[s] if label == "deterministic" else a[s] for s in seeds]
            without = [a[s] if label == "deterministic" else b[s] for s in seeds]
            t = stats.signed_rank(with_noise, without)
            out.append(
                [
                    robot,
                    label,
                    len(seeds),
                    number(float(np.median(without))),
                    number(float(np.median(with_noise))),
                    measures.signed_rank_text(t),
                    p_value(t.pvalue),
                ]
            )
    header = [
        "robot",
        "trained",
        "n",
        "median fitness without noise",
        "with 0.01 noise",
        "with minus without, by seed [95%]",
        "p (signed-rank, uncorrected)",
    ]
    return markdown(header, out)


def steps_to_level(data: str) -> str:
    rows = read_csv(os.path.join(data, derived.STEPS_TO_LEVEL))
    if not rows:
        return "(not run)"
    out = []
    for condition, mine in _grouped(rows, "condition").items():
        each = ", ".join(
            f"{r['seed']}: " + (f"{float(r['steps']):,.0f}" if int(r["reached"]) else "—")
            for r in mine
        )
        out.append([condition, len(mine), sum(int(r["reached"]) for r in mine), each])
    header = ["condition", "n", "reached the level", "steps (seed: steps; —: not reached)"]
    return markdown(header, out)


def same_agents(data: str) -> str:
    """Per pair of conditions (without, with the incentive): the seeds whose best agent
    is the same file in both."""
    rows = read_csv(os.path.join(data, derived.SAME_AGENTS))
    if not rows:
        return "(not run)"
    out = []
    for pair, mine in _grouped(rows, "pair").items():
        same = [int(r["seed"]) for r in mine if int(r["same"])]
        out.append([pair, len(mine), len(same), ", ".join(map(str, same)) or "none"])
    header = ["pair (without, with the incentive)", "seeds in both", "one agent in both", "seeds"]
    return markdown(header, out)


def training_course(data: str) -> str:
    """Per condition of :data:`derived.COURSE_CONDITIONS` (and all of them): the
    generations the budget bought, the generation of each replication's best agent, and
    the population mean of the first and last generations, each in its own reward (so
    not pooled in the "all" row)."""
    rows = read_csv(os.path.join(data, derived.TRAINING_COURSE))
    if not rows:
        return "(not run)"

    def spread(mine: list[dict], column: str, show: Callable[[float], str] = number) -> str:
        values = [float(r[column]) for r in mine]
        low, high = show(min(values)), show(max(values))
        return low if low == high else f"{low} to {high}"

    groups = _grouped(rows, "condition")
    pooled = len(groups) > 1
    if pooled:
        groups["all"] = list(rows)
    out = []
    for condition, mine in groups.items():
        kept = [int(r["kept_generation"]) for r in mine]
        own = condition != "all"
        out.append(
            [
                condition,
                len(mine),
                spread(mine, "generations", lambda g: f"{g:.0f}"),
                ", ".join(map(str, kept)) if own else "",
                f"{kept.count(1)} of {len(kept)}",
                spread(mine, "kept_steps", lambda steps: f"{steps / 1e6:.2f}"),
                spread(mine, "first_mean") if own else "",
                spread(mine, "last_mean") if own else "",
            ]
        )
    window = derived.COURSE_WINDOW
    header = [
        "condition",
        "n",
        "generations",
        "best agent's generation (by seed)",
        "from generation 1",
        "its steps (10⁶)",
        f"population mean, first {window} generations",
        f"last {window}",
    ]
    return markdown(header, out)


def costs(data: str) -> str:
    """bench_costs's seconds per million Hopper steps, before and after the speedups."""
    rows = read_csv(os.path.join(data, "costs.csv"))
    if not rows:
        return "(not measured)"
    seconds = {r["algorithm"]: float(r["seconds_per_million_steps"]) for r in rows}
    base = seconds["OpenAI-ES"]
    label = {row: page for page, row in efficiency.COST_ROWS.items()}
    out = [
        [
            f"{r['algorithm']} ({label[r['algorithm']]})"
            if r["algorithm"] in label
            else r["algorithm"],
            f"{float(r['seconds_per_million_steps']):.0f}",
            f"{float(r['cpu_seconds_per_million_steps']):.0f}",
            f"{float(r['seconds_per_million_steps']) / base:.1f}x",
        ]
        for r in rows
    ]
    return markdown(["algorithm", "seconds per million steps (wall)", "(CPU)", "x OpenAI-ES"], out)
