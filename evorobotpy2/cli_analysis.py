"""Command lines of the analysis scripts: plotstat.py, plotave.py, postevaluate.py,
compare.py and reproduce.py (thin wrappers in bin/ around :mod:`evorobotpy2.analysis` and
:mod:`evorobotpy2.experiments`)."""

from __future__ import annotations

import argparse
import glob
import os
from collections.abc import Sequence

from . import analysis
from .cli import guarded, output_folder
from .envs import has_display
from .errors import InputError
from .results import STAT_COLUMNS, read_stat


def _figure_path(out: str | None, default: str) -> str | None:
    """Where to write a figure: -o, else a window if there is a display, else ``default``."""
    if out:
        output_folder(os.path.dirname(os.path.abspath(out)), "-o")
        return out
    if has_display():
        return None
    print(f"no display: writing {default}")
    return default


def _plot(out: str | None, draw, ylabel: str) -> None:
    """Draw on one axes with ``draw(ax)``; write ``out``, or show a window when it is None."""
    if out is not None:
        plt = analysis.pyplot()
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
        analysis.save_figure(fig, out)
        plt.close(fig)
        print(f"wrote {out}")


def _stat_files(file: str | None, folder: str) -> list[str]:
    files = [file] if file else analysis.stat_files(folder)
    if not files:
        raise InputError(f"{folder}: no statS*.npy files")
    for path in files:
        if not os.path.isfile(path):
            raise InputError(f"{path}: file not found")
    return files


# ---------------------------------------------------------------------- plotstat.py
def plotstat_main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="plotstat.py",
        description="Plot statS*.npy files: one file (bestfit, bestgfit, avgfit), or every "
        "file of the folder (bestgfit of each); with S*.fit files only, print them.",
    )
    p.add_argument("file", nargs="?", help="a statS*.npy (or S*.fit) file")
    p.add_argument("--folder", default=".", help="folder to read (default .)")
    p.add_argument("-o", "--output", help="write the figure to this PNG/SVG file")
    args = p.parse_args(argv)
    return guarded("plotstat.py", lambda: _plotstat(args))


def _plotstat(args) -> int:
    only_fits = (args.file and args.file.endswith(".fit")) or (
        not args.file and not analysis.stat_files(args.folder)
    )
    if only_fits:
        fits = [args.file] if args.file else sorted(glob.glob(os.path.join(args.folder, "S*.fit")))
        if not fits:
            raise InputError(f"{args.folder}: no statS*.npy or S*.fit files")
        for path in fits:
            if not os.path.isfile(path):
                raise InputError(f"{path}: file not found")
            with open(path) as fh:
                print(f"{os.path.basename(path)}: {fh.read().strip()}")
        return 0
    files = _stat_files(args.file, args.folder)
    out = _figure_path(args.output, os.path.join(os.path.dirname(files[0]) or ".", "plotstat.png"))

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
    files = _stat_files(args.file, args.folder)
    curves = [(s[:, 0], s[:, 2]) for s in (read_stat(f) for f in files)]
    grid, values = analysis.align(curves)
    mean, sd = values.mean(axis=0), values.std(axis=0)
    print(f"{len(files)} runs; final bestgfit mean {mean[-1]:.2f} sd {sd[-1]:.2f}")
    out = _figure_path(args.output, os.path.join(os.path.dirname(files[0]) or ".", "plotave.png"))

    def draw(ax):
        ax.plot(grid, mean, label=f"mean of {len(files)} runs")
        ax.fill_between(grid, mean - sd, mean + sd, alpha=0.25, label="± 1 sd")

    _plot(out, draw, "best post-evaluated fitness (bestgfit)")
    return 0


# ---------------------------------------------------------------------- postevaluate.py
def postevaluate_main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="postevaluate.py",
        description="Post-evaluate the best agent (bestgS*.npy or .zip) of every replication "
        "of each run folder (one folder per condition, holding the ini it was trained with). "
        "Agents already in the CSV are not evaluated again.",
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
    output_folder(os.path.dirname(os.path.abspath(args.output)), "-o")
    report = analysis.postevaluate(
        args.folders,
        args.output,
        args.episodes,
        args.labels,
        progress=lambda line: print(line, flush=True),
        workers=args.workers,
    )
    if report.evaluated:
        print(f"evaluated {report.evaluated} agents in {len(report.processes)} process(es)")
    for column in ("fitness", "distance"):
        groups = analysis.per_replication(report.rows, column)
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


def print_report(report: analysis.ComparisonReport) -> None:
    for path in report.figures:
        print(f"wrote {path}")
    if report.column is None:
        return
    print(f"{report.column} per replication (mean over its episodes):")
    for row in report.summary:
        print(f"  {row['condition']}: n={row['n']} median {row['median']:.3f} IQR {row['iqr']:.3f}")
    print("two-sided Mann-Whitney U (Wilcoxon rank-sum):")
    for row in report.tests:
        print(f"  {row['a']} vs {row['b']}: U={row['U']:.1f} p={row['p_value']:.4g}")


def _compare(args) -> int:
    output_folder(os.path.dirname(os.path.abspath(args.output)), "-o")
    report = analysis.compare(
        args.folders,
        args.output,
        labels=args.labels,
        csv_path=args.csv,
        column=args.column,
        curve=args.curve,
        svg=args.svg,
    )
    print_report(report)
    return 0


# ---------------------------------------------------------------------- reproduce.py
def reproduce_main(argv: Sequence[str] | None = None) -> int:
    from .experiments import EXPERIMENTS

    p = argparse.ArgumentParser(
        prog="reproduce.py",
        description="Run one comparison of the study from nothing to its figures and tests: "
        "train every condition, post-evaluate, compare. Re-running skips what is done.",
    )
    p.add_argument("experiment", choices=sorted(EXPERIMENTS))
    p.add_argument("-o", "--outdir", default="reproduce", help="folder of everything (reproduce)")
    p.add_argument("-n", "--nreplications", type=int, default=10, help="replications (10)")
    p.add_argument("-e", "--episodes", type=int, default=5, help="post-evaluation episodes (5)")
    p.add_argument("-w", "--workers", type=int, default=1, help="post-evaluation processes (1)")
    p.add_argument("--smoke", action="store_true", help="a tiny budget, to check the pipeline")
    p.add_argument(
        "--set",
        nargs="*",
        default=[],
        metavar="KEY=VALUE",
        help="override ini keys of every condition (e.g. maxmsteps=0.01, POLICY.episodes=2)",
    )
    args = p.parse_args(argv)
    return guarded("reproduce.py", lambda: _reproduce(args))


def _reproduce(args) -> int:
    from . import experiments

    if args.episodes < 1:
        raise InputError(f"-e {args.episodes}: at least one episode")
    output_folder(args.outdir)
    reports = experiments.run_experiment(
        experiments.EXPERIMENTS[args.experiment],
        args.outdir,
        args.nreplications,
        episodes=args.episodes,
        overrides=experiments.parse_overrides(args.set),
        smoke=args.smoke,
        workers=args.workers,
        echo=lambda line: print(line, flush=True),
    )
    for panel, report in reports.items():
        print(f"== {args.experiment} {panel}")
        print_report(report)
    return 0
