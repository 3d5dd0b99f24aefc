"""The page's per-figure tables, each a function of the data folder: per condition its
replications (summary, behaviour), the pairwise tests, protocol 1's sweep and learning
tables, protocol 2's tests and replications, the archive-only measurements, the costs and
the CPU-hour estimates, and the archive's own table.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence

import numpy as np

from .. import stats
from ..analysis import describe, per_replication, rank_sum_tests, read_csv
from . import answers, controls, derived, measures, protocol2
from .datasets import DATASETS, READING_NAMES
from .verdicts import STILL_METRES, behaviour, number, p_value, verdict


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
    label = {row: page for page, row in measures.COST_ROWS.items()}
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
