"""How the section-2 claims on computation and samples are measured from docs/data: the
cost per step of each algorithm (bench_costs' seconds per million steps, one core) and
the steps to a return level from the archived curves (the plan's M3 and M4)."""

from __future__ import annotations

import math
import os
from collections.abc import Callable, Sequence

import numpy as np

from .. import stats
from ..analysis import read_csv
from . import derived
from .measures import PPO_LABELS, Measure
from .verdicts import Measurement, number, p_value


def _censored_median(rows: Sequence[dict], steps: Callable[[dict], float]) -> str:
    """The median steps of replications some of which never reached the level (their
    steps at least the budget): a number, or more than the budget when the median one is
    censored ("> budget")."""
    values = sorted((steps(r) if int(r["reached"]) else math.inf) for r in rows)
    n = len(values)
    middle = values[(n - 1) // 2 : n // 2 + 1]
    if any(math.isinf(v) for v in middle):
        return f"> {float(rows[0]['budget']):,.0f}"
    return f"{float(np.mean(middle)):,.0f}"


def more_steps(ppo: str = "PPO-1", version: str = "v0") -> Measure:
    """OpenAI-ES needs more environment steps than PPO (the datasets' label ``ppo``) to
    reach :data:`derived.LEVEL` on Hopper ``version`` (v0: the plan's M3; v5: M4): rank-sum
    on the steps, a replication that never reaches it ranked above every one that does
    (censored at the budget); effect: P(superiority), and the Hodges-Lehmann shift as a
    lower bound (a censored value is at least the budget). Training steps against training
    steps: OpenAI-ES's counter holds its post-evaluations, so its steps less the most they
    can be (``post_steps_max``), beside."""

    def measure(data: str) -> Measurement:
        rows = read_csv(os.path.join(data, derived.STEPS_TO_LEVEL))
        es = [r for r in rows if r["condition"] == f"OpenAI-ES {version}"]
        ppo_rows = [r for r in rows if r["condition"] == f"{ppo} {version}"]
        if not es or not ppo_rows:
            return Measurement("", "difference", None)

        def training(r: dict) -> float:
            return float(r["steps"]) - float(r.get("post_steps_max") or 0)

        def ranked(rs: Sequence[dict], steps: Callable[[dict], float]) -> list[float]:
            # censored: at the budget plus one, above every value a run can reach
            return [steps(r) if int(r["reached"]) else float(r["budget"]) + 1 for r in rs]

        counted = lambda r: float(r["steps"])  # noqa: E731
        test = stats.rank_sum(ranked(es, counted), ranked(ppo_rows, counted))
        bounded = stats.rank_sum(
            [float(r["steps"]) for r in es], [float(r["steps"]) for r in ppo_rows]
        )
        fair = stats.rank_sum(ranked(es, training), ranked(ppo_rows, training))
        reached = lambda rs: sum(int(r["reached"]) for r in rs)  # noqa: E731
        text = (
            f"steps to a best return of {derived.LEVEL:.0f} (Hopper {version}): reached by "
            f"OpenAI-ES {reached(es)} of {len(es)} (median {_censored_median(es, counted)}), "
            f"{ppo} {reached(ppo_rows)} of {len(ppo_rows)} (median "
            f"{_censored_median(ppo_rows, counted)})"
        )
        beside = (
            "each tool's own counter (OpenAI-ES's includes its post-evaluations, "
            "PPO's does not); OpenAI-ES's training steps alone, its post-evaluations taken "
            f"out at their most: median {_censored_median(es, training)}, rank-sum p = "
            f"{p_value(fair.pvalue)}, P(superiority) {fair.superiority:.2f}"
        )
        return Measurement(
            text,
            "difference",
            test.superiority > 0.5,
            "rank-sum",
            f"{len(es)} vs {len(ppo_rows)}",
            test.pvalue,
            effect=f"P(superiority) {test.superiority:.2f}; shift at least "
            f"{number(bounded.shift)} steps (95% lower bound {number(bounded.interval.low)}; "
            "runs that never reach it counted at the budget)",
            smallest_p=test.smallest_p,
            beside=beside,
            p_exact=test.exact_pvalue,
        )

    return measure


# bench_costs.py's rows are named by algorithm; its PPO is reading 1's setting.
# bench/bench_costs.py's row of each PPO reading (its names there predate the labels)
COST_ROWS = {PPO_LABELS[1]: "PPO", PPO_LABELS[2]: "PPO-zoo", PPO_LABELS[3]: "PPO-zoolr"}


def cost(csv: str, cheaper: str, dearer: Sequence[str]) -> Measure:
    """Seconds per million steps from bench_costs (a CSV: algorithm, seconds; a page name
    of :data:`COST_ROWS` reads its row)."""

    def measure(data: str) -> Measurement:
        named = {v: k for k, v in COST_ROWS.items()}
        rows = {
            named.get(r["algorithm"], r["algorithm"]): float(r["seconds_per_million_steps"])
            for r in read_csv(os.path.join(data, csv))
        }
        if cheaper not in rows or not all(d in rows for d in dearer):
            return Measurement("", "cost", None)
        ratios = ", ".join(f"{d} {rows[d] / rows[cheaper]:.0f}x" for d in dearer)
        return Measurement(
            f"seconds per million Hopper steps, one core: {ratios} those of {cheaper}",
            "cost",
            all(rows[d] > rows[cheaper] for d in dearer),
            "cost measurement",
        )

    return measure
