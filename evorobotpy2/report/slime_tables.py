"""The page's Slime Volley tables of OpenAI-ES, each a function of the data folder:
protocol 1's sweep and learning tables, protocol 2's tests and replications."""

from __future__ import annotations

import os

from .. import stats
from ..analysis import read_csv
from . import measures, protocol2
from .datasets import READING_NAMES
from .tables import markdown
from .verdicts import number, p_value, verdict


def learning(data: str, name: str) -> str:
    """Protocol 1's per-replication learning table: population means, the best agent's
    and the initial network's standard-game score and game length (over its 50 games)."""
    rows = read_csv(os.path.join(data, f"{name}_learning.csv"))
    if not rows:
        return "(not run)"
    out = [
        [
            r["condition"],
            r["seed"],
            r["generations"],
            number(float(r["first"])),
            number(float(r["last"])),
            p_value(float(r["p_generations"])),
            number(float(r["best_score"])),
            number(float(r["initial_score"])),
            f"{float(r['best_steps']):.0f} vs {float(r['initial_steps']):.0f}",
        ]
        for r in rows
    ]
    header = [
        "condition",
        "seed",
        "generations",
        "population mean, first 20",
        "last 20",
        "p (last > first, one-sided)",
        "best agent's score, 50 games",
        "initial network's",
        "game length, best vs initial (steps)",
    ]
    return markdown(header, out)


def readings(data: str) -> str:
    """Protocol 1's sweep, per reading and variant: criterion (a), and the best agents
    against their initial networks replication by replication (signed-rank by seed: at
    n = 3 no test can reach 0.05), with game lengths and the 50-game scores."""
    out = []
    for reading, shown in READING_NAMES.items():
        rows = read_csv(os.path.join(data, f"readings_{reading}_learning.csv"))
        if not rows:
            out.append([shown, "", "not run", "", "", "", ""])
            continue
        for variant in ("standard", "super-symmetric"):
            mine = [r for r in rows if r["condition"] == variant]
            if not mine:  # the other variant's replications are still training
                out.append([shown, variant, "not run yet", "", "", "", ""])
                continue
            improved = sum(float(r["p_generations"]) < 0.05 for r in mine)
            best = [float(r["best_score"]) for r in mine]
            init = [float(r["initial_score"]) for r in mine]
            t = stats.signed_rank(best, init)
            out.append(
                [
                    shown,
                    variant,
                    f"{improved} of {len(mine)}",
                    f"{measures.signed_rank_text(t)}; p = {p_value(t.pvalue)} "
                    f"(smallest possible {p_value(t.smallest_p)})",
                    ", ".join(
                        f"{float(r['best_steps']):.0f} vs {float(r['initial_steps']):.0f}"
                        for r in mine
                    ),
                    ", ".join(f"{b:.2f}" for b in best),
                    ", ".join(f"{i:.2f}" for i in init),
                ]
            )
    header = [
        "reading (reward, ending)",
        "OpenAI-ES",
        "seeds whose last 20 generations are above the first 20 (criterion a)",
        "best agents minus initial networks, points per game (by seed)",
        "game length, best vs initial (steps, by seed)",
        "best agents' 50-game scores",
        "initial networks'",
    ]
    return markdown(header, out)


def protocol2_tests(data: str, reading: str) -> str:
    """A reading's five tests on (ii) and on (iii), raw and Holm-adjusted p, effects."""
    out = []
    for measure, what in protocol2.MEASURES.items():
        for t in protocol2.tests(data, reading, measure):
            out.append(
                [
                    f"({measure}) {what}",
                    t.name,
                    t.what,
                    t.n,
                    p_value(t.result.pvalue),
                    p_value(t.adjusted),
                    t.effect,
                    verdict(t.measurement("")) if measure == "ii" else "(secondary)",
                ]
            )
    if not out:
        return "(not run)"
    header = [
        "measure",
        "test",
        "what",
        "n",
        "p",
        "p (Holm, within the measure)",
        "effect [95% interval]",
        "verdict",
    ]
    return markdown(header, out)


def protocol2_replications(data: str, reading: str) -> str:
    """Each replication of a reading: (ii) and (iii) of its best agent and of its initial
    network, and their game lengths (over the same 50 standard games)."""
    reps = protocol2.replications(data, reading)
    if not reps:
        return "(not run)"
    out = []
    for label, values in reps.items():
        for r in values:
            out.append(
                [
                    label,
                    r.seed,
                    number(r.best),
                    number(r.initial),
                    number(r.best_score),
                    number(r.initial_score),
                    f"{r.best_steps:.0f} vs {r.initial_steps:.0f}",
                ]
            )
        out.append([label, "median", protocol2.summary(values), "", "", "", ""])
    header = [
        "condition",
        "seed",
        "(ii) best agent",
        "(ii) initial network",
        "(iii) best agent's score",
        "(iii) initial network's",
        "game length (steps)",
    ]
    return markdown(header, out)
