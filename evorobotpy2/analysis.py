"""From runs to figures and p-values: post-evaluation, training curves with bootstrap
confidence intervals, boxplots and rank-sum tests (as in Milano & Nolfi's figures).

A library: the command lines (:mod:`evorobotpy2.cli_analysis`) and the reproduction
pipeline (:mod:`evorobotpy2.experiments`) call these functions. Importing it loads no
training code and no network: agents are loaded when a post-evaluation needs them.
"""

from __future__ import annotations

import csv
import glob
import itertools
import math
import os
import re
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from .agents import ini_in_folder, require_folder
from .config import Config, load_config
from .errors import InputError
from .files import write_atomic
from .formatting import format_duration
from .results import STAT_COLUMNS, read_stat
from .rollout import analysis_seed
from .stats import RankSum, holm, rank_sum

CSV_FIELDS = ("condition", "seed", "episode", "fitness", "steps", "distance")


# ---------------------------------------------------------------------- statistics
def bootstrap_mean_ci(
    samples: np.ndarray, confidence: float = 0.9, resamples: int = 5000, seed: int = 0
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mean over replications (axis 0) and its percentile bootstrap interval.

    ``samples`` is (replications, points); replications are resampled with replacement.
    Returns (mean, low, high), each of shape (points,).
    """
    x = np.asarray(samples, dtype=np.float64)
    if x.ndim == 1:
        x = x[:, None]
    if x.shape[0] < 1:
        raise ValueError("bootstrap needs at least one replication")
    rng = np.random.default_rng(seed)
    picks = rng.integers(0, x.shape[0], size=(resamples, x.shape[0]))
    means = x[picks].mean(axis=1)  # (resamples, points)
    tail = (1.0 - confidence) / 2.0 * 100.0
    low, high = np.percentile(means, [tail, 100.0 - tail], axis=0)
    return x.mean(axis=0), low, high


def align(
    curves: Sequence[tuple[np.ndarray, np.ndarray]], points: int = 200
) -> tuple[np.ndarray, np.ndarray]:
    """Put runs of different lengths on one step grid.

    Each curve is (steps, values). The grid runs from the latest first point to the earliest
    last point (no extrapolation); each run contributes its last value at or before each
    grid step. Returns (grid, values of shape (runs, points)).
    """
    if not curves:
        raise ValueError("no curves to align")
    start = max(float(s[0]) for s, _ in curves)
    end = min(float(s[-1]) for s, _ in curves)
    grid = np.linspace(start, end, points) if end > start else np.array([end])
    rows = []
    for steps, values in curves:
        idx = np.searchsorted(steps, grid, side="right") - 1
        rows.append(np.asarray(values)[np.clip(idx, 0, len(values) - 1)])
    return grid, np.array(rows)


@dataclass(frozen=True)
class Comparison:
    """One pairwise two-sided rank-sum test: ``a`` against ``b``, its effect (``a`` minus
    ``b``) with its 95% interval in ``result``, and its p adjusted by Holm's method over
    every pairwise test of the table (the family)."""

    a: str
    b: str
    result: RankSum
    adjusted: float

    @property
    def statistic(self) -> float:
        return self.result.statistic

    @property
    def pvalue(self) -> float:
        return self.result.pvalue


def rank_sum_tests(groups: dict[str, Sequence[float]]) -> list[Comparison]:
    """Pairwise two-sided Mann-Whitney U (Wilcoxon rank-sum) tests between conditions,
    each with the Hodges-Lehmann shift, its interval and the probability of superiority
    (the results page's statistics), and Holm's correction over the pairs."""
    pairs = list(itertools.combinations(groups, 2))
    results = [rank_sum(groups[a], groups[b]) for a, b in pairs]
    adjusted = holm([r.pvalue for r in results])
    return [Comparison(a, b, r, q) for (a, b), r, q in zip(pairs, results, adjusted, strict=True)]


def describe(values: Sequence[float]) -> dict[str, float]:
    v = np.asarray(values, dtype=np.float64)
    q1, median, q3 = np.percentile(v, [25, 50, 75])
    return {
        "n": int(v.size),
        "median": float(median),
        "q1": float(q1),
        "q3": float(q3),
        "iqr": float(q3 - q1),
        "mean": float(v.mean()),
    }


# ---------------------------------------------------------------------- runs on disk
def stat_files(folder: str) -> list[str]:
    return sorted(glob.glob(os.path.join(folder, "statS*.npy")), key=seed_of)


def seed_of(path: str) -> int:
    """The seed in a run file's name (``bestgS3.npy`` -> 3, a milestone agent's
    ``bestgS3_at3M.zip`` -> 3), -1 when there is none."""
    m = re.search(r"S(\d+)(?:_at\d+(?:\.\d+)?M)?\.(npy|fit|zip)$", os.path.basename(path))
    return int(m.group(1)) if m else -1


def column_index(column: str) -> int:
    if column not in STAT_COLUMNS:
        raise InputError(f"unknown statS column {column!r}; valid: {', '.join(STAT_COLUMNS)}")
    return STAT_COLUMNS.index(column)


def load_curves(
    folder: str, column: str = "bestgfit", seeds: Sequence[int] | None = None
) -> list[tuple[np.ndarray, np.ndarray]]:
    """(steps, values of ``column``) of each replication in ``folder`` (of ``seeds`` only,
    when given)."""
    require_folder(folder)
    col = column_index(column)
    curves = []
    for path in stat_files(folder):
        if seeds is not None and seed_of(path) not in seeds:
            continue
        stat = read_stat(path)
        if len(stat):
            curves.append((stat[:, 0], stat[:, col]))
    if not curves:
        raise InputError(f"{folder}: no statS*.npy files")
    return curves


def read_csv(path: str) -> list[dict[str, str]]:
    if not os.path.isfile(path):
        return []
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def write_csv(path: str, rows: Sequence[dict], fields: Sequence[str]) -> None:
    def write(fh):
        import io

        text = io.StringIO()
        w = csv.DictWriter(text, fieldnames=list(fields), lineterminator="\n")
        w.writeheader()
        for row in rows:
            w.writerow(row)
        fh.write(text.getvalue().encode())

    write_atomic(path, write)


@dataclass(frozen=True)
class PostEvaluation:
    rows: list[dict]  # every row of the CSV, in order
    evaluated: int  # agents evaluated by this call (the others were in the CSV already)
    processes: frozenset[int]  # ids of the processes that evaluated them


def agent_files(folder: str, prefix: str = "bestgS") -> list[str]:
    """The best post-evaluated agent of each replication in ``folder`` (``prefix``
    ``initS``: the initial networks, :func:`save_initial_agents`), by seed (not the files
    that sit beside an agent, ``bestgS1_reference.npy`` say)."""
    names = (os.path.basename(p) for p in glob.glob(os.path.join(folder, prefix + "*")))
    agents = [os.path.join(folder, n) for n in names if re.fullmatch(prefix + r"\d+\.(npy|zip)", n)]
    return sorted(agents, key=seed_of)


def save_initial_agents(folder: str, seeds: Sequence[int]) -> list[str]:
    """``initS{seed}.npy`` in ``folder``: replication ``seed``'s network before training
    (generation 0's center, the initial normalisation), rebuilt from the folder's ini, for
    the algorithms that have one (OpenAI-ES); files already there are kept."""
    config = load_config(ini_in_folder(folder))
    implementation = config.algorithm.implementation()
    paths = []
    for seed in seeds:
        path = os.path.join(folder, f"initS{seed}{config.algorithm.agent_suffix}")
        if not os.path.exists(path) and not implementation.save_initial_agent(config, seed, path):
            return []
        paths.append(path)
    return paths


def postevaluate(
    folders: Sequence[str],
    out_csv: str,
    episodes: int = 5,
    labels: Sequence[str] | None = None,
    progress: Callable[[str], None] | None = None,
    workers: int = 1,
    prefix: str = "bestgS",
) -> PostEvaluation:
    """Evaluate each replication's ``bestgS*.npy`` (or ``.zip``; ``prefix`` names other
    agents, ``initS``) for ``episodes`` episodes (evaluation episodes: the environment's
    standard problem).

    Episode k of seed s resets with ``200000 + 1000·s + k`` (seeds no training or
    post-evaluation used). Rows already in ``out_csv`` are kept and not redone, so an
    interrupted command finishes where it stopped; the file is rewritten after each
    replication. ``workers > 1`` evaluates agents in that many processes; the rows come
    back in the same order, so the CSV does not depend on it.
    """
    labels = list(labels) if labels else [os.path.basename(os.path.normpath(f)) for f in folders]
    if len(labels) != len(folders):
        raise InputError("give one label per run folder")
    if workers < 1:
        raise InputError(f"-w {workers}: at least one process")
    rows = read_csv(out_csv)
    done = {(r["condition"], int(r["seed"])) for r in rows}
    jobs = []
    for folder, label in zip(folders, labels, strict=True):
        require_folder(folder)
        files = agent_files(folder, prefix)
        if not files:
            raise InputError(f"{folder}: no {prefix}*.npy (or .zip) files")
        ini = ini_in_folder(folder)
        jobs.extend((label, ini, path) for path in files if (label, seed_of(path)) not in done)
    total = len(jobs) + len(done)
    start = time.monotonic()
    processes: set[int] = set()
    pool = None
    if workers > 1 and len(jobs) > 1:
        import multiprocessing

        pool = multiprocessing.get_context("spawn").Pool(min(workers, len(jobs)))
        results = pool.imap(_evaluate_agent, [(j, episodes) for j in jobs])
    else:
        results = (_evaluate_agent((j, episodes)) for j in jobs)
    try:
        for n, ((label, _, path), (pid, new_rows)) in enumerate(
            zip(jobs, results, strict=True), start=len(done) + 1
        ):
            processes.add(pid)
            rows.extend(new_rows)
            write_csv(out_csv, rows, CSV_FIELDS)
            if progress is not None:
                left = (time.monotonic() - start) / (n - len(done)) * (total - n)
                progress(
                    f"post-evaluated {n}/{total}: {label} seed {seed_of(path)}, "
                    f"time left {format_duration(left)}"
                )
    finally:
        if pool is not None:
            pool.terminate()
    return PostEvaluation(rows, len(jobs), frozenset(processes))


def _evaluate_agent(job) -> tuple[int, list[dict]]:
    (label, ini, path), episodes = job
    return os.getpid(), episode_rows(label, load_config(ini), path, episodes)


def episode_rows(label: str, config: Config, path: str, episodes: int) -> list[dict]:
    """The post-evaluation rows (:data:`CSV_FIELDS`) of the agent at ``path``, trained with
    ``config``: episode k of its replication s reset with :func:`analysis_seed` (s, k)."""
    from .agents import load_agent

    seed = seed_of(path)
    agent = load_agent(config, path)
    try:
        out = []
        for k in range(episodes):
            ep = agent.episode(analysis_seed(seed, k))
            out.append(
                {
                    "condition": label,
                    "seed": seed,
                    "episode": k,
                    "fitness": ep.reward,
                    "steps": ep.steps,
                    "distance": ep.distance,
                }
            )
        return out
    finally:
        agent.close()


def per_replication(rows: Sequence[dict], column: str) -> dict[str, list[float]]:
    """Mean of ``column`` over each replication's episodes, grouped by condition."""
    if rows and column not in rows[0]:
        raise InputError(f"unknown CSV column {column!r}; valid: {', '.join(rows[0])}")
    groups: dict[str, dict[int, list[float]]] = {}
    for r in rows:
        groups.setdefault(r["condition"], {}).setdefault(int(r["seed"]), []).append(
            float(r[column])
        )
    return {c: [float(np.mean(v)) for _, v in sorted(seeds.items())] for c, seeds in groups.items()}


# ---------------------------------------------------------------------- learning
LEARNING_WINDOW = 20  # generations at each end of a run
LEARNING_FIELDS = (
    "condition",
    "seed",
    "generations",
    "first",
    "last",
    "p_generations",
    "best_score",
    "initial_score",
    "p_games",
    "best_steps",
    "initial_steps",
    "p_steps",
)


def one_sided_greater(a: Sequence[float], b: Sequence[float]) -> float:
    """p of the one-sided Mann-Whitney U test that ``a`` tends to be above ``b``."""
    from scipy.stats import mannwhitneyu

    if len(a) == 0 or len(b) == 0:
        return math.nan
    return float(mannwhitneyu(a, b, alternative="greater").pvalue)


def episodes_by_seed(rows: Sequence[dict], condition: str, column: str) -> dict[int, list[float]]:
    out: dict[int, list[float]] = {}
    for r in rows:
        if r["condition"] == condition:
            out.setdefault(int(r["seed"]), []).append(float(r[column]))
    return out


def learning_rows(
    folder: str,
    label: str,
    seeds: Sequence[int],
    best: Sequence[dict],
    initial: Sequence[dict],
    column: str = "fitness",
    window: int = LEARNING_WINDOW,
) -> list[dict]:
    """Did each replication learn? Per seed: the population mean (``avgfit``) of the first
    and of the last ``window`` generations and the one-sided rank-sum p that the last are
    above the first; the mean post-evaluated ``column`` of its best agent (``best`` rows)
    and of its initial network (``initial`` rows, empty for algorithms without one), and
    the one-sided p that the best agent's episodes are above the initial network's; and
    the same for the episodes' length in steps (reported beside the score: in Slime
    Volley, how long the agent holds out in the standard game)."""
    avg = column_index("avgfit")
    best_by, init_by = (
        episodes_by_seed(best, label, column),
        episodes_by_seed(initial, label, column),
    )
    best_steps = episodes_by_seed(best, label, "steps")
    init_steps = episodes_by_seed(initial, label, "steps")
    out = []
    for seed in seeds:
        stat = read_stat(os.path.join(folder, f"statS{seed}.npy"))
        means = stat[:, avg] if len(stat) else np.zeros(0)
        first, last = means[:window], means[-window:]
        enough = len(means) >= 2 * window
        b, i = best_by.get(seed, []), init_by.get(seed, [])
        bs, ins = best_steps.get(seed, []), init_steps.get(seed, [])
        out.append(
            {
                "condition": label,
                "seed": seed,
                "generations": len(means),
                "first": float(np.mean(first)) if enough else math.nan,
                "last": float(np.mean(last)) if enough else math.nan,
                "p_generations": one_sided_greater(last, first) if enough else math.nan,
                "best_score": float(np.mean(b)) if b else math.nan,
                "initial_score": float(np.mean(i)) if i else math.nan,
                "p_games": one_sided_greater(b, i),
                "best_steps": float(np.mean(bs)) if bs else math.nan,
                "initial_steps": float(np.mean(ins)) if ins else math.nan,
                "p_steps": one_sided_greater(bs, ins),
            }
        )
    return out


@dataclass(frozen=True)
class LearningVerdict:
    """The readings protocol's criterion (docs/reproduce.md) on one condition's rows."""

    condition: str
    seeds: int
    improved: int  # seeds whose last generations are above their first (p < alpha)
    improved_bare: int  # seeds whose last mean is above the first mean, untested
    best_minus_initial: float  # mean over seeds of best_score - initial_score
    p_games: float  # pooled: every best agent's episodes against every initial network's
    learns: bool


def learning_verdict(
    rows: Sequence[dict],
    best: Sequence[dict],
    initial: Sequence[dict],
    column: str = "fitness",
    alpha: float = 0.05,
) -> LearningVerdict:
    """A condition learns when (a) in at least 2 of 3 seeds (two thirds of them) its last
    generations are above its first (one-sided p < ``alpha``) and (b) its best agents'
    pooled episodes are above its initial networks' (one-sided p < ``alpha``)."""
    label = rows[0]["condition"]
    seeds = [int(r["seed"]) for r in rows]
    improved = sum(float(r["p_generations"]) < alpha for r in rows)
    bare = sum(float(r["last"]) > float(r["first"]) for r in rows)
    b = [v for s, vs in episodes_by_seed(best, label, column).items() if s in seeds for v in vs]
    i = [v for s, vs in episodes_by_seed(initial, label, column).items() if s in seeds for v in vs]
    p = one_sided_greater(b, i)
    diff = float(np.mean([float(r["best_score"]) - float(r["initial_score"]) for r in rows]))
    learns = 3 * improved >= 2 * len(rows) and p < alpha
    return LearningVerdict(label, len(rows), improved, bare, diff, p, bool(learns))


# ---------------------------------------------------------------------- figures
def pyplot():
    """matplotlib's pyplot on the Agg backend (files only, no display needed)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def save_figure(fig, out: str, dpi: int = 120) -> None:
    """Write a figure atomically, in the format its name says (png, svg, pdf)."""
    fmt = os.path.splitext(out)[1].lstrip(".").lower() or "png"
    write_atomic(out, lambda fh: fig.savefig(fh, format=fmt, dpi=dpi))


def plot_curves(
    conditions: dict[str, list[tuple[np.ndarray, np.ndarray]]],
    out: str,
    ylabel: str,
    confidence: float = 0.9,
) -> None:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for label, curves in conditions.items():
        grid, values = align(curves)
        mean, low, high = bootstrap_mean_ci(values, confidence)
        line = ax.plot(grid, mean, label=f"{label} (n={len(curves)})")[0]
        ax.fill_between(grid, low, high, color=line.get_color(), alpha=0.25, linewidth=0)
    ax.set_xlabel("environment steps")
    ax.set_ylabel(ylabel)
    single = all(len(curves) <= 1 for curves in conditions.values())
    ax.set_title(
        "one replication per condition (no interval)"
        if single
        else f"mean over replications, shaded: {confidence:.0%} bootstrap CI of the mean",
        fontsize="small",
    )
    ax.legend()
    ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, out)
    plt.close(fig)


def plot_boxes(groups: dict[str, list[float]], out: str, ylabel: str) -> None:
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(1.8 + 1.6 * len(groups), 4.5))
    ax.boxplot(list(groups.values()), whis=1.5)
    ax.set_xticks(range(1, len(groups) + 1), [f"{k}\n(n={len(v)})" for k, v in groups.items()])
    ax.set_ylabel(ylabel)
    ax.set_title(
        "one value per replication\nbox: IQR, line: median, whiskers: 1.5 IQR", fontsize="small"
    )
    ax.grid(alpha=0.3, axis="y")
    fig.tight_layout()
    save_figure(fig, out)
    plt.close(fig)


TEST_FIELDS = (
    "a", "b", "n_a", "n_b", "U", "p_value", "p_holm",
    "shift", "shift_low", "shift_high", "shift_coverage", "superiority",
)  # fmt: skip


def comparison_table(groups: dict[str, list[float]]) -> tuple[list[dict], list[dict]]:
    """(per-condition summary rows, pairwise test rows: :data:`TEST_FIELDS`; the shift is
    ``a`` minus ``b``, its interval unbounded (-inf, inf) where these n cannot give 95%)."""
    summary = [{"condition": c, **describe(v)} for c, v in groups.items()]
    tests = [
        {
            "a": t.a,
            "b": t.b,
            "n_a": t.result.n[0],
            "n_b": t.result.n[1],
            "U": t.statistic,
            "p_value": t.pvalue,
            "p_holm": t.adjusted,
            "shift": t.result.shift,
            "shift_low": t.result.interval.low,
            "shift_high": t.result.interval.high,
            "shift_coverage": t.result.interval.level,
            "superiority": t.result.superiority,
        }
        for t in rank_sum_tests(groups)
    ]
    return summary, tests


@dataclass(frozen=True)
class ComparisonReport:
    figures: list[str]  # the files written
    summary: list[dict]  # per condition: n, median, quartiles, IQR, mean of ``column``
    tests: list[dict]  # pairwise two-sided Mann-Whitney U: TEST_FIELDS
    column: str | None


def compare(
    folders: Sequence[str],
    prefix: str,
    labels: Sequence[str] | None = None,
    csv_path: str | None = None,
    column: str = "distance",
    curve: str = "bestgfit",
    svg: bool = False,
    seeds: Sequence[int] | None = None,
    more_curves: Sequence[str] = (),
) -> ComparisonReport:
    """Training curves of ``curve`` for each folder (one condition each), in
    ``{prefix}_curves.png``, and of each of ``more_curves`` in ``{prefix}_curves_{column}
    .png``; with a post-evaluation CSV, boxplots of ``column`` (one value per replication)
    and the pairwise rank-sum tests, saved as ``{prefix}_summary_{column}.csv`` and
    ``{prefix}_tests_{column}.csv``. ``seeds`` keeps those replications only."""
    labels = list(labels) if labels else [os.path.basename(os.path.normpath(f)) for f in folders]
    if len(labels) != len(folders):
        raise InputError("give one label per run folder")
    drawn = [curve, *(c for c in more_curves if c != curve)]
    for name in drawn:
        column_index(name)
    curves = {
        name: {lab: load_curves(f, name, seeds) for lab, f in zip(labels, folders, strict=True)}
        for name in drawn
    }
    groups = None
    if csv_path:
        rows = read_csv(csv_path)
        if not rows:
            raise InputError(f"{csv_path}: no post-evaluation rows")
        groups = per_replication(rows, column)
        missing = [lab for lab in labels if lab not in groups]
        if missing:
            raise InputError(f"{csv_path}: no rows for condition(s) {', '.join(missing)}")
        groups = {lab: groups[lab] for lab in labels}
    written = []
    for ext in ["png", "svg"] if svg else ["png"]:
        for name in drawn:
            out = f"{prefix}_curves.{ext}" if name == curve else f"{prefix}_curves_{name}.{ext}"
            plot_curves(curves[name], out, ylabel=name)
            written.append(out)
        if groups is not None:
            out = f"{prefix}_box_{column}.{ext}"
            plot_boxes(groups, out, ylabel=f"post-evaluated {column} (mean over episodes)")
            written.append(out)
    if groups is None:
        return ComparisonReport(written, [], [], None)
    summary, tests = comparison_table(groups)
    fields = ["condition", "n", "median", "q1", "q3", "iqr", "mean"]
    for name, table, cols in (
        ("summary", summary, fields),
        ("tests", tests, TEST_FIELDS),
    ):
        out = f"{prefix}_{name}_{column}.csv"
        write_csv(out, table, cols)
        written.append(out)
    return ComparisonReport(written, summary, tests, column)
