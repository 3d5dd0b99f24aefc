"""The page's per-figure tables, each a function of the data folder: per condition its
replications (summary, behaviour), the pairwise tests, protocol 1's sweep and learning
tables, protocol 2's tests and replications, the archive-only measurements, the costs and
the CPU-hour estimates, and the archive's own table.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

from .. import stats
from ..analysis import describe, per_replication, rank_sum_tests, read_csv
from . import answers, controls, measures
from .datasets import DATASETS
from .verdicts import STILL_METRES, behaviour, number, p_value


def markdown(header: Sequence[str], rows: Sequence[Sequence[object]]) -> str:
    lines = [" | ".join(header), " | ".join("---" for _ in header)]
    lines += [" | ".join(str(c).replace("|", "\\|") for c in row) for row in rows]
    return "\n".join(lines)


def _seeds(seeds: Sequence[int]) -> str:
    if len(seeds) == 1:
        return str(seeds[0])
    if list(seeds) == list(range(seeds[0], seeds[-1] + 1)):
        return f"{seeds[0]}-{seeds[-1]}"
    return ",".join(map(str, seeds))


def _grouped(rows: Sequence[dict], key: str) -> dict[str, list[dict]]:
    """The rows by their ``key`` column, in the order each value first appears."""
    out: dict[str, list[dict]] = {}
    for r in rows:
        out.setdefault(r[key], []).append(r)
    return out


def _listed(x: float) -> str:
    """A replication's value in a comma-separated list: the median column's digits, no
    thousands separator."""
    return number(x).replace(",", "")


def most_replications(data: str, name: str) -> int:
    """The most replications any condition of dataset ``name`` has in ``data``."""
    rows = read_csv(os.path.join(data, f"{name}_posteval.csv"))
    groups = per_replication(rows, DATASETS[name].column)
    return max((len(values) for values in groups.values()), default=0)


def summary(data: str, name: str, unit: str = "") -> str:
    """Per condition: n, median, IQR, mean and every replication's value (seed order)."""
    ds = DATASETS[name]
    rows = read_csv(os.path.join(data, f"{name}_posteval.csv"))
    if not rows:
        return "(not run)"
    groups = per_replication(rows, ds.column)
    out = []
    for c, values in groups.items():
        d = describe(values)
        seeds = sorted({int(r["seed"]) for r in rows if r["condition"] == c})
        each = ", ".join(_listed(v) for v in values)
        out.append(
            [
                c,
                d["n"],
                number(d["median"]) + unit,
                number(d["iqr"]),
                number(d["mean"]),
                f"{_seeds(seeds)}: {each}",
            ]
        )
    return markdown(["condition", "n", "median", "IQR", "mean", "per replication (seeds)"], out)


def pairwise(data: str, name: str) -> str:
    """Every pair of conditions: the rank-sum test with its effect, p uncorrected
    (descriptive: the claims table is where a pair is a claim, corrected within its
    figure's family; one family per comparison, so that the page never shows two adjusted
    p for one pair)."""
    ds = DATASETS[name]
    rows = read_csv(os.path.join(data, f"{name}_posteval.csv"))
    if not rows:
        return "(not run)"
    out = [
        [
            f"{t.a} vs {t.b}",
            f"{t.result.n[0]} vs {t.result.n[1]}",
            f"{t.statistic:.1f}",
            p_value(t.pvalue),
            measures.rank_sum_text(t.result),
        ]
        for t in rank_sum_tests(per_replication(rows, ds.column))
    ]
    header = ["comparison", "n", "U", "p (two-sided, uncorrected)", "effect [95%]"]
    return markdown(header, out)


def behaviours(data: str, name: str) -> str:
    """Each replication's distance, episode length and behaviour (the page's rule), with
    the proportion that moves and its Wilson interval (and, where the dataset has a
    second walking reading, the proportion that walks by it)."""
    ds = DATASETS[name]
    reps = measures.replications(data, f"{name}_posteval.csv")
    if not reps:
        return "(not run)"
    out = []
    for c, values in reps.items():
        kinds = [behaviour(d, n, ds.full_episode) for _, d, n in values]
        found = ", ".join(
            f"{k} {kinds.count(k)}" for k in ("moves", "stands", "falls") if kinds.count(k)
        )
        shares = [measures.share_text(stats.share(kinds.count("moves"), len(kinds)))]
        agents = answers.agents(data, f"{name}_posteval.csv", c, ds.full_episode)
        lasting = sum(a.walks(ds.walks_at or STILL_METRES) for a in agents)
        shares.append(measures.share_text(stats.share(lasting, len(agents))))
        if ds.walks_at:
            walking = sum(d >= ds.walks_at for _, d, _ in values)
            shares.append(measures.share_text(stats.share(walking, len(values))))
        each = "; ".join(
            f"{s}: {_listed(d)}" + ("" if n >= ds.full_episode else f" ({n:.0f})")
            for s, d, n in values
        )
        out.append([c, len(values), found, *shares, each])
    at = f"{ds.walks_at:.1f}" if ds.walks_at else f"{STILL_METRES:g}"
    header = [
        "condition",
        "n",
        "behaviour",
        "moves [95% Wilson]",
        f"travels ≥ {at} and lasts (the plain answers' walking) [95% Wilson]",
    ]
    if ds.walks_at:
        header.append(f"walks, ≥ {ds.walks_at:.1f} (second reading) [95% Wilson]")
    return markdown(
        [
            *header,
            "per replication (seed: distance; its mean episode's steps where it ended early)",
        ],
        out,
    )


def unfinished(data: str, name: str) -> str:
    """The replications of dataset ``name`` still training and their curves so far."""
    from . import draw

    rows = read_csv(os.path.join(data, f"{name}_unfinished.csv"))
    if not rows:
        return "(none training)"
    ds = DATASETS[name]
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
                (f"{number(float(r['mean']))} ({r['episodes']} episodes)")
                if r["mean"]
                else "(none yet)",
                number(float(r["training"])) if r["training"] else "",
            ]
            for r in rows
        ],
    )
    figures = os.path.join(os.path.dirname(os.path.abspath(data)), "figures")
    for column in ds.curves:
        file = draw.unfinished_picture(name, column)
        if os.path.exists(os.path.join(figures, file)):
            caption = f"{name}: {draw.CURVE_CAPTIONS.get(column, column)}, still training"
            table += f"\n\n![{caption}](figures/{file})"
    return table


def _control_value(row: dict, control: controls.Control) -> str:
    if row["mean"] == "":
        return f"{row['seed']}: training"
    unit = " m" if control.column == "distance" else ""
    at = int(row["judged_at"])
    when = "" if at == controls.JUDGED_AT or control.column == "distance" else f" (at {at:,} steps)"
    mark = "✓" if int(row["passes"]) else "✗"
    return f"{row['seed']}: {number(float(row['mean']))}{unit}{when} {mark}"


def _first_at_level(row: dict) -> str:
    """When a replication's training games first reached −4, "not by" the judging step, or
    "not yet" while it has not got there."""
    if row["first_at_level"]:
        return f"{float(row['first_at_level']):,.0f}"
    steps = int(row.get("steps") or 0)
    if row["episodes"] and int(row["episodes"]) or steps >= controls.JUDGED_AT:
        return f"not by {controls.JUDGED_AT:,}"
    return f"not yet ({steps:,} steps done)"


def ppo_controls(data: str) -> str:
    """The controls, per reading: each replication's value (✓ passes), the step at which
    its training games first reached −4 (Slime Volley), and the outcome."""
    rows = read_csv(os.path.join(data, controls.CONTROLS_CSV))
    if not rows:
        return "(no control replication in the archive yet)"
    out = []
    for o in controls.outcomes(data):
        c = o.control
        names = {r: f"reading {r}" for r in c.conditions if r} | {0: c.settings}
        mine = [r for r in rows if r["control"] == c.name and int(r["reading"]) == o.reading]
        if not mine:
            out.append(
                [c.name, names[o.reading], c.conditions[o.reading], "(none yet)", "", o.text]
            )
            continue
        if c.column == "fitness":
            first = "; ".join(f"{r['seed']}: {_first_at_level(r)}" for r in mine)
        else:  # the locomotors: reading 3's collapse judgement of each training curve
            first = "; ".join(f"{r['seed']}: {r.get('collapse') or 'no'}" for r in mine)
        out.append(
            [
                c.name,
                names[o.reading],
                c.conditions[o.reading],
                "; ".join(_control_value(r, c) for r in mine),
                first,
                o.text,
            ]
        )
    header = [
        "control",
        "PPO",
        "condition",
        "per replication (seed: value, ✓ passes)",
        "training games first at −4 (steps); locomotion: collapsed?",
        "outcome",
    ]
    return markdown(header, out)
