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

import dataclasses
import functools
import math
import os
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Protocol

from ..analysis import read_csv
from ..stats import holm
from . import plan
from .answers import WORDS, Answer
from .inventory import CLAIMS, Claim
from .verdicts import NOT_RUN, Measurement, p_value, verdict

HEADER = [
    "claim",
    "figure",
    "the study reports",
    "reproduced here?",
    "under the amended rules",
    "measured here",
    "test (n)",
    "p: raw / Holm",
    "effect [95% interval]",
    "test verdict",
    "rules",
]
NOTES_ANCHOR = "claims-note-{}"


@dataclass(frozen=True)
class Row:
    claim: Claim
    measurement: Measurement
    adjusted: float | None
    verdict: str
    answer: Answer  # the primary answer (report/plan.py's principle)
    rules: tuple[str, ...] = ()  # the rules it comes from
    amended: Answer | None = None  # the answer under the amended rules, where they differ
    amended_rules: tuple[str, ...] = ()


def _measured(data: str, claims: Sequence[Claim]) -> list[Measurement]:
    """Each claim's measurement; the study's claims are measured once per state of
    ``data`` (its files' names, sizes and times), however many answers are asked of them."""
    if claims is CLAIMS:
        return list(_measured_claims(os.path.abspath(data), _fingerprint(data)))
    return [c.measure(data) if c.measure else Measurement("", "difference", None) for c in claims]


def _fingerprint(data: str) -> tuple[tuple[str, int, int], ...]:
    found = []
    for name in sorted(os.listdir(data)):
        s = os.stat(os.path.join(data, name))
        found.append((name, s.st_mtime_ns, s.st_size))
    return tuple(found)


@functools.lru_cache(maxsize=4)
def _measured_claims(data: str, fingerprint: tuple) -> tuple[Measurement, ...]:
    return tuple(
        c.measure(data) if c.measure else Measurement("", "difference", None) for c in CLAIMS
    )


def _answered(data: str, claims: Sequence[Claim], got: Sequence[Measurement]) -> list[Row]:
    """Each claim's verdict and answer from its measurement, with Holm's adjustment within
    each family (none in a family named "uncorrected", the first rule's)."""
    got = [_variant(c, g) for c, g in zip(claims, got, strict=True)]
    adjusted: list[float | None] = [g.adjusted for g in got]
    for family in dict.fromkeys(c.family for c in claims):
        if family == "uncorrected":
            continue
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
        answer = c.answer(data, g, says, a)
        if answer.word == "not run" and not answer.reason:
            answer = Answer("not run", "training here" if says == "training" else _not_run(c))
        rows.append(Row(c, g, a, says, answer, c.rules))
    return rows


def _variant(c: Claim, g: Measurement) -> Measurement:
    """``g`` with the rank-sum p of the row's rules: the exact one under S2 where no value
    is tied, else (S1) the normal approximation's."""
    if g.test != "rank-sum":
        return g
    if "S2" in c.rules and g.p_exact is not None:
        return dataclasses.replace(g, p=g.p_exact, test="rank-sum, exact")
    return dataclasses.replace(g, test="rank-sum, normal approx.")


def _remeasured(
    data: str, claims: Sequence[Claim], changed: Sequence[Claim], got: Sequence[Measurement]
) -> list[Measurement]:
    """``got`` for ``changed``, measuring again only the claims whose rule changed how they
    are measured (an amendment's way back may restore an earlier measure)."""
    return [
        g if t.measure is c.measure else t.measure(data) if t.measure else NOT_RUN
        for c, t, g in zip(claims, changed, got, strict=True)
    ]


def evaluate(data: str, claims: Sequence[Claim] = CLAIMS) -> list[Row]:
    """Every claim measured from ``data``, answered by the primary rules (the plan's
    principle), with the amended rules' answer beside where the rules differ and their
    answers do (the same answer is not said twice)."""
    got = _measured(data, claims)
    primary = [plan.to_primary(c) for c in claims]
    first = _answered(data, primary, _remeasured(data, claims, primary, got))
    now = _answered(data, claims, got)
    # the amended rules' answer, where the rules differ and it says something else
    return [
        dataclasses.replace(f, claim=c, amended=n.answer, amended_rules=c.rules)
        if f.rules != c.rules and n.answer != f.answer
        else dataclasses.replace(f, claim=c)
        for c, f, n in zip(claims, first, now, strict=True)
    ]


def earlier(data: str, key: str, claims: Sequence[Claim] = CLAIMS) -> list[tuple[Row, Row]]:
    """For amendment ``key``: each row that uses it, answered with it taken back and with
    it (the amendments made on top of it taken back in both), (earlier, amended), where
    their answers' words differ."""
    got = _measured(data, claims)
    alone = [plan.upto(c, key) for c in claims]
    back = [plan.reverted(c, key) if key in c.rules else c for c in alone]
    now = _answered(data, alone, _remeasured(data, claims, alone, got))
    back_rows = _answered(data, back, _remeasured(data, claims, back, got))
    return [
        (b, n)
        for c, b, n in zip(alone, back_rows, now, strict=True)
        if key in c.rules and b.answer.word != n.answer.word
    ]


def _not_run(claim: Claim) -> str:
    if claim.family == "literature":
        return "a claim about the literature"
    return "not run here" if claim.conditions else claim.note


def _training(data: str, conditions: Sequence[tuple[str, str]]) -> str:
    """What of ``conditions`` is still training here (docs/data/training.csv)."""
    names = {n for _, n in conditions}
    rows = [r for r in read_csv(os.path.join(data, "training.csv")) if r["condition"] in names]
    return "; ".join(
        f"{r['condition']} seed {r['seed']} at {int(r['steps']) / int(r['budget']):.0%}"
        for r in rows
    )


class Hours(Protocol):
    """:func:`evorobotpy2.report.page.hours`: the CPU-hours of bringing ``conditions`` from
    ``held`` replications to the figure's, less the steps ``done`` by those under way."""

    def __call__(
        self,
        conditions: Sequence[tuple[str, str]],
        held: int = 0,
        done: Mapping[tuple[str, int], int] | None = None,
    ) -> float: ...


def _costed(row: Row, hours: Hours, data: str) -> tuple[str, str]:
    """The "measured here" cell and the note under the table (empty: none)."""
    if row.verdict == "training":
        training = _training(data, row.claim.conditions)
        names = {n for _, n in row.claim.conditions}
        done = {
            (r["condition"], int(r["seed"])): int(r["steps"])
            for r in read_csv(os.path.join(data, "training.csv"))
            if r["condition"] in names
        }
        left = hours(row.claim.conditions, 0, done)
        return "training here", (
            f"{training}; each run resumes from the archive; about {left:,.0f} CPU-hours "
            "more to n = 10"
        )
    if row.verdict == "not run":
        if row.claim.family == "literature":
            return "a literature claim, not tested here", row.claim.note
        if not row.claim.conditions:
            return "not run here", row.claim.note
        figures = dict.fromkeys(f for f, _ in row.claim.conditions)
        names = " ".join(n for _, n in row.claim.conditions)
        command = f"`reproduce.py {' '.join(figures)} --only {names} -o runs/study`"
        return "not run here", command + (f"; {row.claim.note}" if row.claim.note else "")
    return row.measurement.text, row.measurement.beside


def table(data: str, hours: Hours) -> str:
    """The claims table, then its notes (what a cell would not hold: other readings,
    secondary measures, commands), each linked from its row; ``hours`` (:class:`Hours`)
    estimates the CPU-hours of bringing a row's conditions to 10 replications."""
    from .tables import markdown

    out, notes = [], []
    for row in evaluate(data):
        g = row.measurement
        holds = row.verdict
        if holds == "underpowered":
            n = _held(g.n)
            more = hours(row.claim.conditions, n) if row.claim.conditions else 0.0
            holds = f"underpowered (n = 10 each: about {more:,.0f} CPU-hours more)"
        if row.claim.tests and row.measurement.direction is not None:
            holds += f" ({row.claim.tests})"
        p = "" if g.p is None else p_value(g.p)
        if g.p is not None and row.adjusted is not None:
            p += f" / {p_value(row.adjusted)}"
        measured, note = _costed(row, hours, data)
        answer = row.answer
        if answer.word == "not run" and row.claim.conditions and row.verdict == "not run":
            answer = Answer("not run", f"about {hours(row.claim.conditions, 0):,.0f} CPU-hours")
        if note:
            notes.append(note)
            k = len(notes)
            measured += f" ([note {k}](#{NOTES_ANCHOR.format(k)}))"
        out.append(
            [
                row.claim.claim,
                row.claim.figure,
                row.claim.reported,
                answer.text,
                _amended(row),
                measured,
                f"{g.test} ({g.n})" if g.test and g.n else g.test,
                p,
                g.effect,
                holds,
                " ".join(rule_link(k) for k in row.rules),
            ]
        )
    listed = "\n".join(
        f'{k}. <a id="{NOTES_ANCHOR.format(k)}"></a>{note}' for k, note in enumerate(notes, 1)
    )
    return markdown(HEADER, out) + "\n\nNotes to the table:\n\n" + listed


def rule_link(key: str) -> str:
    return f"[{key}](#{plan.anchor(key)})"


def _amended(row: Row) -> str:
    """The amended rules' answer, naming the amendments that differ from the primary."""
    if row.amended is None:
        return ""
    changed = [k for k in row.amended_rules if k not in row.rules]
    return f"{row.amended.text} ({', '.join(rule_link(k) for k in changed)})"


def _held(n: str) -> int:
    """The smaller n of a measurement's "10 vs 3", "3 pairs", "3"."""
    numbers = [int(x) for x in n.replace("vs", " ").split() if x.isdigit()]
    return min(numbers) if numbers else 0


def counts(data: str) -> str:
    """How many claims are reproduced here, by plain answer."""
    rows = evaluate(data)
    by = {w: sum(r.answer.word == w for r in rows) for w in WORDS}
    detail = "; ".join(f"**{by[w]} {w}**" for w in WORDS if by[w])
    training = sum(r.answer.reason == "training here" for r in rows)
    return (
        f"{len(rows)} claims, reproduced here? {detail}"
        + (
            f" ({training} of the not run {'is' if training == 1 else 'are'} training)"
            if training
            else ""
        )
        + ". Each row's reason and test are in the claims table of docs/results.md."
    )


GROUPS = (
    ("figure 1", "minimal solutions (figure 1, Atari)"),
    (("figure 2", "figure 2, no difference"), "action noise (figure 2)"),
    ("figures 3-4", "the upright incentive (figures 3-4)"),
    ("head-to-head", "OpenAI-ES against PPO without the incentive (section 5)"),
    (
        ("protocol 2", "head-to-head, Slime Volley"),
        "environmental variation, Slime Volley (figures 5-6)",
    ),
    (("costs", "section 2"), "computation, samples and generality (section 2)"),
    ("literature", "from the literature (section 3)"),
)


def summary(data: str) -> str:
    """The page's opening paragraph: per group of claims, which reproduce, which do not,
    which are open (generated from the rows)."""
    rows = evaluate(data)
    out = []
    for family, title in GROUPS:
        families = (family,) if isinstance(family, str) else family
        mine = [r for r in rows if r.claim.family in families]
        if not mine:
            continue
        parts = []
        for word, label in (("yes", "reproduced"), ("partly", "partly"), ("no", "not reproduced")):
            got = [r.claim.claim for r in mine if r.answer.word == word]
            if got:
                parts.append(f"{label}: " + "; ".join(got))
        rest = {
            w: sum(r.answer.word == w for r in mine)
            for w in ("inconclusive", "not testable here", "not run")
        }
        tail = ", ".join(f"{k} {w}" for w, k in rest.items() if k)
        out.append(f"- **{title}**: " + ". ".join(parts + ([tail] if tail else [])) + ".")
    grouped = {x for f, _ in GROUPS for x in ((f,) if isinstance(f, str) else f)}
    others = [r for r in rows if r.claim.family not in grouped]
    if others:
        words = ", ".join(f"{r.claim.claim}: {r.answer.word}" for r in others)
        out.append(f"- **other claims**: {words}.")
    return "\n".join(out)
