"""The claims table, from the study's claims (:mod:`evorobotpy2.report.inventory`): each
row measured (with its test, raw and Holm-adjusted p, effect and interval, and the verdict
of :func:`~evorobotpy2.report.verdicts.verdict`), underpowered (measured, but its test
cannot reach p < 0.05 at these n: what n = 10 costs), training (its runs under way), or not
run here (its CPU-hours and the command that runs it).

Families: p is corrected by Holm's method within each figure's claims (``family``); the
rows of figures 5-6 come from protocol 2, whose families (each reading's five tests) are
corrected where they are computed (:mod:`evorobotpy2.report.protocol2`).
"""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass

from ..analysis import read_csv
from ..stats import holm
from .inventory import CLAIMS, Claim
from .verdicts import Measurement, p_value, verdict

HEADER = [
    "claim",
    "figure",
    "the study reports",
    "measured here",
    "test (n)",
    "p: raw / Holm",
    "effect [95% interval]",
    "holds here?",
]


@dataclass(frozen=True)
class Row:
    claim: Claim
    measurement: Measurement
    adjusted: float | None
    verdict: str


def evaluate(data: str, claims: Sequence[Claim] = CLAIMS) -> list[Row]:
    """Every claim measured from ``data``, with Holm's adjustment within each family."""
    got = [c.measure(data) if c.measure else Measurement("", "difference", None) for c in claims]
    adjusted: list[float | None] = [g.adjusted for g in got]
    for family in dict.fromkeys(c.family for c in claims):
        index = [
            i
            for i, (c, g) in enumerate(zip(claims, got, strict=True))
            if c.family == family and g.adjusted is None and g.p is not None and math.isfinite(g.p)
        ]
        for i, p in zip(index, holm([got[i].p for i in index]), strict=True):
            adjusted[i] = p
    rows = []
    for c, g, a in zip(claims, got, adjusted, strict=True):
        says = verdict(g, a)
        if says == "not run" and _training(data, c.conditions):
            says = "training"
        rows.append(Row(c, g, a, says))
    return rows


def _training(data: str, conditions: Sequence[tuple[str, str]]) -> str:
    """What of ``conditions`` is still training here (docs/data/training.csv)."""
    names = {n for _, n in conditions}
    rows = [r for r in read_csv(os.path.join(data, "training.csv")) if r["condition"] in names]
    return "; ".join(
        f"{r['condition']} seed {r['seed']} at {int(r['steps']) / int(r['budget']):.0%}"
        for r in rows
    )


def _costed(row: Row, hours: Callable[[Sequence[tuple[str, str]], int], float], data: str) -> str:
    if row.verdict == "training":
        training = _training(data, row.claim.conditions)
        return f"training here ({training}; each run resumes from the archive)"
    if row.verdict == "not run":
        if not row.claim.conditions:
            return f"not run here: {row.claim.note}"
        figures = dict.fromkeys(f for f, _ in row.claim.conditions)
        names = " ".join(n for _, n in row.claim.conditions)
        command = f"`reproduce.py {' '.join(figures)} --only {names} -o runs/study`"
        text = f"not run here: about {hours(row.claim.conditions, 0):,.0f} CPU-hours, {command}"
        return text + (f"; {row.claim.note}" if row.claim.note else "")
    return row.measurement.text + (f" ({row.measurement.beside})" if row.measurement.beside else "")


def table(data: str, hours: Callable[[Sequence[tuple[str, str]], int], float]) -> str:
    """The claims table; ``hours(conditions, held)`` estimates the CPU-hours of bringing
    those conditions to 10 replications from ``held``."""
    from .tables import markdown

    out = []
    for row in evaluate(data):
        g = row.measurement
        holds = row.verdict
        if holds == "underpowered":
            n = _held(g.n)
            more = hours(row.claim.conditions, n) if row.claim.conditions else 0.0
            holds = (
                f"underpowered (smallest possible p {p_value(g.smallest_p)}; n = 10 each: "
                f"about {more:,.0f} CPU-hours more)"
            )
        p = "" if g.p is None else p_value(g.p)
        if g.p is not None and row.adjusted is not None:
            p += f" / {p_value(row.adjusted)}"
        out.append(
            [
                row.claim.claim,
                row.claim.figure,
                row.claim.reported,
                _costed(row, hours, data),
                f"{g.test} ({g.n})" if g.test and g.n else g.test,
                p,
                g.effect,
                holds,
            ]
        )
    return markdown(HEADER, out)


def _held(n: str) -> int:
    """The smaller n of a measurement's "10 vs 3", "3 pairs", "3"."""
    numbers = [int(x) for x in n.replace("vs", " ").split() if x.isdigit()]
    return min(numbers) if numbers else 0


def counts(data: str) -> str:
    """How many claims are measured (and with which verdicts), underpowered, not run."""
    rows = evaluate(data)
    by: dict[str, int] = {}
    for r in rows:
        by[r.verdict] = by.get(r.verdict, 0) + 1
    not_run = by.pop("not run", 0)
    training = by.pop("training", 0)
    weak = by.pop("underpowered", 0)
    measured = sum(by.values())
    detail = ", ".join(f"{k}: {v}" for k, v in sorted(by.items(), key=lambda kv: -kv[1]))
    return (
        f"{len(rows)} claims: **{measured} measured** ({detail}); **{weak} underpowered** "
        f"(measured, but at these n no test can reach p < 0.05); **{training} training** "
        f"(their runs are under way); **{not_run} not run here**."
    )
