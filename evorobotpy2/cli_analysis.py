"""Command lines of the analysis scripts: plotstat.py, plotave.py, postevaluate.py,
compare.py and reproduce.py (thin wrappers in bin/)."""

from __future__ import annotations

import argparse
import glob
import os
import re
import time
from collections.abc import Sequence

from . import analysis
from .cli import guarded
from .errors import InputError
from .replay import has_display
from .results import STAT_COLUMNS, read_stat
from .training import format_duration


def _output(out: str | None, default: str) -> str | None:
    """Where to write a figure: -o, else a window if there is a display, else ``default``."""
    if out:
        return out
    if has_display():
        return None
    print(f"no display: writing {default}")
    return default


def _plot(out: str | None, draw, ylabel: str) -> None:
    """Draw on one axes with ``draw(ax)``; write ``out``, or show a window when it is None."""
    if out is not None:
        plt = analysis._pyplot()  # the Agg backend: no display needed
    else:
        import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 4.5))
    draw(ax)
    ax.set_xlabel("environment steps")
    ax.set_ylabel(ylabel)
    ax.legend(fontsize="small")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    if out is None:
        plt.show()
    else:
        fig.savefig(out, dpi=120)
        plt.close(fig)
        print(f"wrote {out}")


# ---------------------------------------------------------------------- plotstat.py
def plotstat_main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="plotstat.py",
        description="Plot statS*.npy files: one file (bestfit, bestgfit, avgfit), or every "
        "file of the folder (bestgfit of each).",
    )
    p.add_argument("file", nargs="?", help="a statS*.npy (or S*.fit) file")
    p.add_argument("--folder", default=".", help="folder to read (default .)")
    p.add_argument("-o", "--output", help="write the figure to this PNG/SVG file")
    args = p.parse_args(argv)
    return guarded("plotstat.py", lambda: _plotstat(args))


def _plotstat(args) -> int:
    if (
        args.file
        and args.file.endswith(".fit")
        or (not args.file and not analysis.stat_files(args.folder))
    ):
        fits = [args.file] if args.file else sorted(glob.glob(os.path.join(args.folder, "S*.fit")))
        if not fits:
            raise InputError(f"{args.folder}: no statS*.npy or S*.fit files")
        for path in fits:
            with open(path) as fh:
                print(f"{os.path.basename(path)}: {fh.read().strip()}")
        return 0
    files = [args.file] if args.file else analysis.stat_files(args.folder)
    for path in files:
        if not os.path.isfile(path):
            raise InputError(f"{path}: file not found")
    folder = os.path.dirname(files[0]) or "."
    out = _output(args.output, os.path.join(folder, "plotstat.png"))

    def draw(ax):
        if len(files) == 1:
            stat = read_stat(files[0])
            for col in ("bestfit", "bestgfit", "avgfit"):
                ax.plot(stat[:, 0], stat[:, STAT_COLUMNS.index(col)], label=col)
            ax.set_title(os.path.basename(files[0]))
        else:
            for f in files:
                stat = read_stat(f)
                ax.plot(stat[:, 0], stat[:, 2], label=os.path.basename(f))
            ax.set_title("best post-evaluated fitness so far (bestgfit)")

    _plot(out, draw, "fitness")
    return 0


# ---------------------------------------------------------------------- plotave.py
def plotave_main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="plotave.py",
        description="Mean ± standard deviation of bestgfit over the statS*.npy files of a folder.",
    )
    p.add_argument("file", nargs="?", help="one statS*.npy file (default: every file)")
    p.add_argument("--folder", default=".", help="folder to read (default .)")
    p.add_argument("-o", "--output", help="write the figure to this PNG/SVG file")
    args = p.parse_args(argv)
    return guarded("plotave.py", lambda: _plotave(args))


def _plotave(args) -> int:
    files = [args.file] if args.file else analysis.stat_files(args.folder)
    if not files:
        raise InputError(f"{args.folder}: no statS*.npy files")
    curves = [(s[:, 0], s[:, 2]) for s in (read_stat(f) for f in files)]
    grid, values = analysis.align(curves)
    mean, sd = values.mean(axis=0), values.std(axis=0)
    print(f"{len(files)} runs; final bestgfit mean {mean[-1]:.2f} sd {sd[-1]:.2f}")
    folder = os.path.dirname(files[0]) or "."
    out = _output(args.output, os.path.join(folder, "plotave.png"))

    def draw(ax):
        ax.plot(grid, mean, label=f"mean of {len(files)} runs")
        ax.fill_between(grid, mean - sd, mean + sd, alpha=0.25, label="± 1 sd")

    _plot(out, draw, "best post-evaluated fitness (bestgfit)")
    return 0


# ---------------------------------------------------------------------- postevaluate.py
def postevaluate_main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="postevaluate.py",
        description="Post-evaluate the best agent (bestgS*.npy) of every replication of each "
        "run folder (one folder per condition, holding the ini it was trained with).",
    )
    p.add_argument("folders", nargs="+", metavar="RUNDIR")
    p.add_argument("-e", "--episodes", type=int, default=5, help="episodes per agent (5)")
    p.add_argument("-o", "--output", default="posteval.csv", help="CSV (posteval.csv)")
    p.add_argument("--labels", nargs="+", help="condition names (default: folder names)")
    p.add_argument("-w", "--workers", type=int, default=1, help="processes (default 1)")
    args = p.parse_args(argv)
    return guarded("postevaluate.py", lambda: _postevaluate(args))


def _postevaluate(args) -> int:
    if args.episodes < 1:
        raise InputError(f"-e {args.episodes}: at least one episode")
    rows = analysis.postevaluate(
        args.folders,
        args.output,
        args.episodes,
        args.labels,
        progress=lambda line: print(line, flush=True),
    )
    for column in ("fitness", "distance"):
        groups = analysis.per_replication(rows, column)
        for condition, values in groups.items():
            d = analysis.describe(values)
            print(
                f"{condition}: {column} median {d['median']:.2f} IQR {d['iqr']:.2f} "
                f"mean {d['mean']:.2f} (n={d['n']})"
            )
    print(f"wrote {args.output}")
    return 0


# ---------------------------------------------------------------------- compare.py
def compare_main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="compare.py",
        description="Training curves (mean and 90%% bootstrap CI over replications), boxplots "
        "of a post-evaluation column, and pairwise rank-sum tests between conditions.",
    )
    p.add_argument("folders", nargs="+", metavar="RUNDIR", help="one folder per condition")
    p.add_argument("--csv", help="post-evaluation CSV (from postevaluate.py) for the boxplots")
    p.add_argument("--column", default="distance", help="CSV column to compare (distance)")
    p.add_argument("--curve", default="bestgfit", help=f"statS column to draw: {STAT_COLUMNS}")
    p.add_argument("--labels", nargs="+", help="condition names (default: folder names)")
    p.add_argument("-o", "--output", default="compare", help="prefix of the output files")
    p.add_argument("--svg", action="store_true", help="also write SVG figures")
    args = p.parse_args(argv)
    return guarded("compare.py", lambda: _compare(args))


def _compare(args) -> int:
    labels = args.labels or [os.path.basename(os.path.normpath(f)) for f in args.folders]
    if len(labels) != len(args.folders):
        raise InputError("give one label per run folder")
    analysis.column_index(args.curve)
    curves = {
        lab: analysis.load_curves(f, args.curve)
        for lab, f in zip(labels, args.folders, strict=True)
    }
    prefix = args.output
    os.makedirs(os.path.dirname(os.path.abspath(prefix)), exist_ok=True)
    exts = ["png", "svg"] if args.svg else ["png"]
    for ext in exts:
        analysis.plot_curves(curves, f"{prefix}_curves.{ext}", ylabel=args.curve)
        print(f"wrote {prefix}_curves.{ext}")
    if args.csv:
        rows = analysis.read_csv(args.csv)
        if not rows:
            raise InputError(f"{args.csv}: no post-evaluation rows")
        groups = analysis.per_replication(rows, args.column)
        missing = [lab for lab in labels if lab not in groups]
        if missing:
            raise InputError(f"{args.csv}: no rows for condition(s) {', '.join(missing)}")
        groups = {lab: groups[lab] for lab in labels}
        for ext in exts:
            analysis.plot_boxes(
                groups,
                f"{prefix}_box_{args.column}.{ext}",
                ylabel=f"post-evaluated {args.column} (mean over episodes)",
            )
            print(f"wrote {prefix}_box_{args.column}.{ext}")
        summary, tests = analysis.comparison_table(groups)
        analysis.write_csv(
            f"{prefix}_summary_{args.column}.csv",
            summary,
            ["condition", "n", "median", "q1", "q3", "iqr", "mean"],
        )
        analysis.write_csv(f"{prefix}_tests_{args.column}.csv", tests, ["a", "b", "U", "p_value"])
        print(f"{args.column} per replication (mean over its episodes):")
        for row in summary:
            print(
                f"  {row['condition']}: n={row['n']} median {row['median']:.3f} "
                f"IQR {row['iqr']:.3f}"
            )
        print("two-sided Mann-Whitney U (Wilcoxon rank-sum):")
        for row in tests:
            print(f"  {row['a']} vs {row['b']}: U={row['U']:.1f} p={row['p_value']:.4g}")
        print(f"wrote {prefix}_summary_{args.column}.csv, {prefix}_tests_{args.column}.csv")
    return 0


# ---------------------------------------------------------------------- reproduce.py
EXPERIMENTS = {
    "figure6": {
        "standard": "ini/study/slimevolley_symmetric_standard_es.ini",
        "super-symmetric": "ini/study/slimevolley_symmetric_supersymmetric_es.ini",
    },
    "figure2-hopper": {
        "deterministic": "ini/study/hopper_noise0.ini",
        "gaussian-0.01": "ini/study/hopper_noise1.ini",
        "diagonal-gaussian": "ini/study/hopper_noise2.ini",
    },
    "figure3-hopper": {
        "with-incentive": "ini/study/hopper_v0.ini",
        "without-incentive": "ini/study/hopper_v5.ini",
    },
}
SMOKE = {"maxmsteps": "0.004", "sampleSize": "4", "maxsteps": "200", "pepisodes": "2"}


def reproduce_main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="reproduce.py",
        description="Run one comparison of the study from nothing to its figures and tests: "
        "train every condition, post-evaluate, compare.",
    )
    p.add_argument("experiment", choices=sorted(EXPERIMENTS))
    p.add_argument("-o", "--outdir", default="reproduce", help="folder of everything (reproduce)")
    p.add_argument("-n", "--nreplications", type=int, default=10, help="replications (10)")
    p.add_argument("-e", "--episodes", type=int, default=5, help="post-evaluation episodes (5)")
    p.add_argument("--smoke", action="store_true", help="a tiny budget, to check the pipeline")
    p.add_argument(
        "--set",
        nargs="*",
        default=[],
        metavar="KEY=VALUE",
        help="override ini keys (e.g. maxmsteps=0.01)",
    )
    args = p.parse_args(argv)
    return guarded("reproduce.py", lambda: _reproduce(args))


def override_ini(text: str, values: dict[str, str]) -> str:
    for key, value in values.items():
        pattern = rf"(?im)^{re.escape(key)}\s*=.*$"
        if re.search(pattern, text):
            text = re.sub(pattern, f"{key} = {value}", text)
        else:
            section = (
                "[ALGO]" if key.lower() in {"maxmsteps", "samplesize", "saveeach"} else "[POLICY]"
            )
            text = text.replace(section, f"{section}\n{key} = {value}", 1)
    return text


def _reproduce(args) -> int:
    from .config import load_config
    from .training import train_es

    root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    values = dict(SMOKE) if args.smoke else {}
    for item in args.set:
        if "=" not in item:
            raise InputError(f"--set {item}: expected KEY=VALUE")
        k, v = item.split("=", 1)
        values[k.strip()] = v.strip()
    conditions = EXPERIMENTS[args.experiment]
    folders = []
    total = len(conditions) * args.nreplications
    done = trained = 0
    start = time.monotonic()
    for label, rel in conditions.items():
        folder = os.path.join(args.outdir, label)
        os.makedirs(folder, exist_ok=True)
        with open(os.path.join(root, rel)) as fh:
            text = override_ini(fh.read(), values)
        ini = os.path.join(folder, os.path.basename(rel))
        with open(ini, "w") as fh:
            fh.write(text)
        config = load_config(ini)
        for seed in range(1, args.nreplications + 1):
            done += 1
            if _finished(folder, seed, config):
                print(f"[{done}/{total}] {label} seed {seed}: already trained", flush=True)
                continue
            resume = os.path.exists(os.path.join(folder, f"checkpointS{seed}.npz"))
            run = train_es(config, seed, folder, resume=resume)
            trained += 1
            left = (time.monotonic() - start) / trained * (total - done)
            print(
                f"[{done}/{total}] {label} seed {seed}: {run.summary.line()}; "
                f"time left {format_duration(left)}",
                flush=True,
            )
        folders.append(folder)
    csv_path = os.path.join(args.outdir, "posteval.csv")
    analysis.postevaluate(
        folders,
        csv_path,
        args.episodes,
        list(conditions),
        progress=lambda line: print(line, flush=True),
    )
    column = (
        "fitness" if args.experiment == "figure6" or "figure2" in args.experiment else "distance"
    )
    compare_args = argparse.Namespace(
        folders=folders,
        csv=csv_path,
        column=column,
        curve="bestgfit",
        labels=list(conditions),
        output=os.path.join(args.outdir, args.experiment),
        svg=False,
    )
    return _compare(compare_args)


def _finished(folder: str, seed: int, config) -> bool:
    stat = os.path.join(folder, f"statS{seed}.npy")
    if not os.path.exists(stat):
        return False
    steps = read_stat(stat)[:, 0]
    return bool(len(steps)) and steps[-1] >= int(round(config.algo.maxmsteps * 1e6))
