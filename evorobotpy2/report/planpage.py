"""The page's analysis-plan section, from :mod:`evorobotpy2.report.plan`: the principle,
every rule with its commit, its date and whether it came before the data it judges, the
rows that use it, and for every amendment the answers it changed (earlier → amended)."""

from __future__ import annotations

from collections.abc import Sequence

from . import claims, plan
from .inventory import CLAIMS, Claim

TOPICS = ("test", "family", "behaviour", "answer", "measure", "protocol")


def _date(iso: str) -> str:
    months = ("Jan", "Feb", "Mar", "Apr", "May", "Jun", "Jul", "Aug", "Sep", "Oct", "Nov", "Dec")
    year, month, day = iso.split("-")
    return f"{int(day)} {months[int(month) - 1]} {year}"


def _users(key: str, claims_: Sequence[Claim]) -> str:
    """How many rows use the rule, in their primary answer or in their amended one."""
    n = sum(key in c.rules or key in plan.to_primary(c).rules for c in claims_)
    return f"{n} row{'s' if n != 1 else ''}"


def section(data: str, claims_: Sequence[Claim] = CLAIMS) -> str:
    out = [f"**The principle.** {plan.PRINCIPLE}", ""]
    for topic in TOPICS:
        rules = [r for r in plan.RULES.values() if r.topic == topic]
        if not rules:
            continue
        out.append(f"*{topic}*")
        out.append("")
        for r in rules:
            when = "before" if r.before else "after"
            head = (
                f'- <a id="{plan.anchor(r.key)}"></a>**{r.key}** ({_date(r.date)}, {r.commit}; '
                f"{when} the data it judges: {r.data}, first in {plan.FIRST_DATA[r.key]}; "
                f"{_users(r.key, claims_)}). {r.says}"
            )
            if r.amends:
                head += f" *Amends {r.amends}*: {r.why}."
                head += (
                    f" **Primary**, because {r.overrides}."
                    if r.overrides
                    else f" {r.amends} stays primary; {r.key}'s answer is shown beside."
                )
                changed = claims.earlier(data, r.key, claims_)
                if changed:
                    head += " Answers it changed: " + "; ".join(
                        f"{b.claim.claim}: {b.answer.word} → {n.answer.word}" for b, n in changed
                    )
                    head += "."
                else:
                    head += " It changes no answer."
            out.append(head)
        out.append("")
    out.append("*Corrections that changed an answer a reader had seen*")
    out.append("")
    for c in plan.CORRECTIONS:
        why = c.why[0].upper() + c.why[1:]
        out.append(f"- {_date(c.date)} ({c.commit}), {c.row}: {c.was} → {c.now}. {why}.")
    return "\n".join(out)
