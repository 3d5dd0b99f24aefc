"""Command lines of the analysis scripts: plotstat.py, plotave.py, plotmatrix.py,
postevaluate.py, compare.py and reproduce.py (thin wrappers in bin/ around
:mod:`evorobotpy2.analysis` and :mod:`evorobotpy2.experiments`)."""

from __future__ import annotations

import argparse
import glob
import os
from collections.abc import Sequence

import numpy as np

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
        description="evorobotpy2's plotave.py: the average and standard deviation of the "
        "generalization performance (the value after bestgfit in each S*.fit file of the "
        "folder), printed, and the values written to FOLDERNAME.st in the folder. With "
        "--curve (or a FILE, or -o): the mean ± sd curve of bestgfit over the statS*.npy "
        "files instead.",
    )
    p.add_argument("file", nargs="?", help="with the curve: one statS*.npy file (default: all)")
    p.add_argument("--folder", default=".", help="folder to read (default .)")
    p.add_argument("--curve", action="store_true", help="draw the bestgfit curve")
    p.add_argument("-o", "--output", help="the curve's figure, a PNG/SVG file")
    args = p.parse_args(argv)
    if args.curve or args.file or args.output:
        return guarded("plotave.py", lambda: _plotave_curve(args))
    return guarded("plotave.py", lambda: _generalization(args.folder))


def _generalization(folder: str) -> int:
    """evorobotpy2's plotave.py: the bestgfit value of every S*.fit file of ``folder``."""
    from .agents import require_folder
    from .files import save_text

    require_folder(folder)
    data = []
    for path in sorted(glob.glob(os.path.join(folder, "S*.fit"))):
        with open(path, encoding="utf-8", errors="replace") as fh:
            tokens = fh.read().split()
        for key, value in zip(tokens, tokens[1:], strict=False):
            if key == "bestgfit":
                try:
                    data.append(float(value))
                except ValueError:
                    raise InputError(f"{path}: bestgfit {value!r} is not a number") from None
    if not data:
        raise InputError(
            f"{folder}: no data found (no S*.fit file with a value after its bestgfit key); "
            "plotave.py averages the generalization performance of the runs there"
        )
    print("")
    print(
        f"Average Generalization: {np.average(data):.2f} +-{np.std(data):.2f} "
        f"({len(data)} S*.fit files)"
    )
    name = os.path.basename(os.path.abspath(folder)) + ".st"
    save_text(os.path.join(folder, name), "".join(f"{d:f}\n" for d in data))
    return 0


def _plotave_curve(args) -> int:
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


# ---------------------------------------------------------------------- plotmatrix.py
def plotmatrix_main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="plotmatrix.py",
        description="evorobotpy2's plotmatrix.py: a .npy matrix as a colour map (several "
        "files: their average), e.g. coevolution's S*FitG*.npy fitness matrices; in a window "
        "when there is a display, else (or with -o) a PNG/SVG file.",
    )
    p.add_argument("files", nargs="+", metavar="FILE", help=".npy matrices of one shape")
    p.add_argument("-o", "--output", help="the figure (default: beside the first file)")
    args = p.parse_args(argv)
    return guarded("plotmatrix.py", lambda: _plotmatrix(args))


def _plotmatrix(args) -> int:
    from .files import load_npy

    print("plotmatrix.py")
    print("plot the data contained in a *.npy matrix file as a colormap")
    matrices = []
    for path in args.files:
        if not os.path.isfile(path):
            raise InputError(f"{path}: file not found")
        try:
            m = np.asarray(load_npy(path), dtype=np.float64)
        except (ValueError, OSError, EOFError) as exc:
            raise InputError(f"{path}: not a .npy matrix ({exc})") from exc
        if m.ndim not in (1, 2):
            raise InputError(f"{path}: a {m.ndim}-dimensional array, not a matrix")
        if matrices and m.shape != matrices[0].shape:
            raise InputError(
                f"{path}: shape {m.shape}, but {args.files[0]} has {matrices[0].shape}: "
                "the average needs matrices of one shape"
            )
        matrices.append(m)
    matrix = np.mean(matrices, axis=0)
    if matrix.ndim == 1:
        matrix = matrix[None, :]
    if len(matrices) > 1:
        print(f"the average of {len(matrices)} files")
    stem = os.path.splitext(args.files[0])[0]
    default = stem + (f"_average{len(matrices)}" if len(matrices) > 1 else "") + ".png"
    out = _figure_path(args.output, default)
    if out is not None:
        plt = analysis.pyplot()
    else:
        import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7.0, 3.5), layout="constrained")
    image = ax.imshow(matrix, cmap="bwr")
    fig.colorbar(image, ax=ax)
    if out is None:
        plt.show()
    else:
        analysis.save_figure(fig, out)
        plt.close(fig)
        print(f"wrote {out}")
    return 0


def _check_episodes(episodes: int) -> None:
    if episodes < 1:
        raise InputError(f"-e {episodes}: at least one episode")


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
    _check_episodes(args.episodes)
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
            if all(v != v for v in values):  # NaN: the environment reports no distance
                continue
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
        description="Training curves (mean and 90% bootstrap CI over replications), boxplots "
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
    from .report.verdicts import interval, number

    if not report.tests:
        # one condition (a figure drawn from --only one of its conditions): nothing to compare
        print(f"no test: {len(report.summary)} condition(s), a rank-sum test needs two")
        return
    print(
        "two-sided Mann-Whitney U (Wilcoxon rank-sum), one value per replication; p adjusted "
        f"by Holm over these {len(report.tests)} pairwise tests; the effect: the "
        "Hodges-Lehmann shift (first minus second) with its 95% interval, and P(superiority):"
    )
    for row in report.tests:
        print(
            f"  {row['a']} vs {row['b']} ({row['n_a']} vs {row['n_b']}): U={row['U']:.1f} "
            f"p={row['p_value']:.4g} (Holm {row['p_holm']:.4g}); shift {number(row['shift'])} "
            f"{interval(row['shift_low'], row['shift_high'])}; "
            f"P(superiority) {row['superiority']:.2f}"
        )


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


# ---------------------------------------------------------------------- video.py
def video_main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="video.py",
        description="One video per run folder (a condition) of its typical agent: the "
        "replication with the median post-evaluated metric (said in the file name); with "
        "--montage, also all of them side by side in one file.",
    )
    p.add_argument("folders", nargs="+", metavar="RUNDIR", help="one folder per condition")
    p.add_argument("-o", "--outdir", default="videos", help="folder of the videos (videos)")
    p.add_argument(
        "--metric",
        default="distance",
        help="post-evaluation column (distance), or survival (Slime Volley: score + 0.01 per step)",
    )
    p.add_argument("--labels", nargs="+", help="condition names (default: folder names)")
    p.add_argument("--montage", action="store_true", help="also the conditions side by side")
    p.add_argument("--video-size", default="640x480", metavar="WxH", help="(640x480)")
    p.add_argument("-e", "--episodes", type=int, default=1, help="episodes in a video (1)")
    p.add_argument(
        "--post-episodes",
        type=int,
        default=5,
        help="post-evaluation episodes the median is taken over (5; reuses the folder's "
        "posteval_eK.csv, e.g. 50 for Slime Volley)",
    )
    p.add_argument("-s", "--seed", type=int, default=1, help="replay seed, as es.py -s (1)")
    args = p.parse_args(argv)
    return guarded("video.py", lambda: _video(args))


def _video(args) -> int:
    from . import video

    _check_episodes(args.episodes)
    _check_episodes(args.post_episodes)
    metrics = (*analysis.CSV_FIELDS[3:], *video.DERIVED_METRICS)
    if args.metric not in metrics:
        raise InputError(f"--metric {args.metric}: one of {', '.join(metrics)}")
    size = video.parse_size(args.video_size)
    output_folder(args.outdir)
    video.condition_videos(
        args.folders,
        args.outdir,
        metric=args.metric,
        labels=args.labels,
        together=args.montage,
        size=size,
        episodes=args.episodes,
        post_episodes=args.post_episodes,
        seed=args.seed,
        echo=lambda line: print(line, flush=True),
    )
    return 0


# ---------------------------------------------------------------------- heatmap.py
def heatmap_main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="heatmap.py",
        description="Where the player stands during the game (the study's figure 1): the "
        "position maps of each run folder's replications (one folder per condition, Atari "
        "games), a screenshot per game, the histograms as CSV and how concentrated each "
        "condition's positions are.",
    )
    p.add_argument("folders", nargs="+", metavar="RUNDIR", help="one folder per condition")
    p.add_argument("--labels", nargs="+", help="condition names (default: folder names)")
    p.add_argument("-e", "--episodes", type=int, default=1, help="games per agent (1)")
    p.add_argument("-o", "--output", default="figure1", help="prefix of the output files")
    args = p.parse_args(argv)
    return guarded("heatmap.py", lambda: _heatmap(args))


def _heatmap(args) -> int:
    from . import heatmap

    _check_episodes(args.episodes)
    output_folder(os.path.dirname(os.path.abspath(args.output)), "-o")
    labels = args.labels or [os.path.basename(os.path.normpath(f)) for f in args.folders]
    heatmap.figure(args.folders, labels, args.output, args.episodes)
    return 0


# ---------------------------------------------------------------------- reproduce.py
def reproduce_main(argv: Sequence[str] | None = None) -> int:
    from .experiments import EXPERIMENTS

    p = argparse.ArgumentParser(
        prog="reproduce.py",
        description="Reproduce figures of the study from nothing to their figures and tests: "
        "train every replication of every condition (N at a time, or as a SLURM job array), "
        "post-evaluate, compare. Re-running skips what is done and resumes what was "
        "interrupted. `reproduce.py list` shows the figures.",
    )
    p.add_argument(
        "experiments",
        nargs="+",
        metavar="FIGURE",
        help=f"list, or one or more of: {', '.join(EXPERIMENTS)}",
    )
    p.add_argument("-o", "--outdir", default="reproduce", help="folder of everything (reproduce)")
    p.add_argument(
        "-n", "--nreplications", type=int, help="replications, seeds 1..N (the study's: 10)"
    )
    p.add_argument("--seeds", help="these seeds instead, e.g. 1-5 or 1,3,8")
    p.add_argument("--only", nargs="+", metavar="CONDITION", help="only these conditions")
    p.add_argument("-j", "--jobs", type=int, default=1, help="replications at a time (1)")
    p.add_argument(
        "-w",
        "--workers",
        type=int,
        default=1,
        help="cores per replication (1): its -w, as its algorithm takes it (OpenAI-ES: that "
        "many MPI processes; RL: 1, or n_envs when n_envs > 1 and fits)",
    )
    p.add_argument(
        "-e",
        "--episodes",
        type=int,
        help="post-evaluation episodes per agent (default: the figure's, 5; 50 games for "
        "Slime Volley)",
    )
    p.add_argument("--smoke", action="store_true", help="a tiny budget, to check the pipeline")
    p.add_argument(
        "--set",
        nargs="*",
        default=[],
        metavar="KEY=VALUE",
        help="override ini keys of every condition (e.g. maxmsteps=0.01, POLICY.episodes=2)",
    )
    p.add_argument("--analysis-only", action="store_true", help="post-evaluate and compare only")
    p.add_argument(
        "--videos",
        action="store_true",
        help="also a video of each condition's typical agent and of each panel side by side "
        "(in OUTDIR/FIGURE/videos; the video extra)",
    )
    p.add_argument("--video-size", default="640x480", metavar="WxH", help="(640x480)")
    p.add_argument(
        "--print-commands",
        action="store_true",
        help="print the command of every replication left, then the analysis command (the "
        "archive's kept checkpoints are put in -o DIR first, so that the printed --continue "
        "commands resume them)",
    )
    p.add_argument("--slurm", action="store_true", help="write SLURM scripts instead of running")
    p.add_argument("--partition", help="SLURM partition")
    p.add_argument("--time", default="24:00:00", help="SLURM time limit per task (24:00:00)")
    p.add_argument(
        "--cpus-per-task",
        type=int,
        default=1,
        help="SLURM cores per replication (1), given as -w as for -w above; replications "
        "whose algorithm takes fewer go to an array of their own with fewer cores",
    )
    p.add_argument("--account", help="SLURM account")
    p.add_argument("--mem", help="SLURM memory per task, e.g. 4G")
    p.add_argument(
        "--tensorboard",
        metavar="DIR",
        help="TensorBoard events of every replication in DIR (one run per condition and "
        "seed: tensorboard --logdir DIR shows the figure live; the tensorboard extra)",
    )
    p.add_argument(
        "--pause-at",
        type=float,
        metavar="MSTEPS",
        help="train every replication to about MSTEPS million steps only (es.py --pause-at), "
        "keeping its checkpoint (in the archive too); no analysis. Run again without it to "
        "continue them to their budgets",
    )
    p.add_argument(
        "--archive",
        metavar="DIR",
        default=None,
        help="the archive of finished replications: read from, and each replication that "
        "finishes stored there (default: docs/runs of the checkout the package runs from, "
        "when there is one); none: no archive",
    )
    args = p.parse_args(argv)
    return guarded("reproduce.py", lambda: _reproduce(args))


def _reproduce_list(names: Sequence[str]) -> int:
    from . import experiments as ex
    from .archive import Archive, checkout_root

    root = checkout_root()
    archive = Archive(root) if root else None
    for name in names or list(ex.EXPERIMENTS):
        e = ex.EXPERIMENTS[name]
        the_plan = ex.plan(ex.Request((name,)), write=False)
        print(f"{e.name}: {e.title}")
        held = ""
        if archive is not None:
            count, left = the_plan.archived(archive)
            held = (
                f"; the archive ({root}) holds {count} of {len(the_plan.jobs)}, about "
                f"{left:.1f} CPU-hours left"
            )
        print(
            f"  {len(the_plan.folders)} conditions x {e.replications} replications, "
            f"compares {e.column}; about {the_plan.cpu_hours():.1f} CPU-hours on one core" + held
        )
        for panel, conditions in e.panels.items():
            items = []
            for c in conditions:
                config = ex.condition_config(c)
                own = "".join(f", {k} = {v}" for k, v in c.settings)
                shown = "" if c.shown in (c.name, config.exp.algo) else f"{c.shown}, "
                items.append(
                    f"{c.name} ({shown}{config.exp.algo}, {config.exp.environment}{own}, "
                    f"{config.algo.maxmsteps:g} M steps)"
                )
            print(f"  {panel}: " + "; ".join(items))
    return 0


def _reproduce(args) -> int:
    from . import experiments as ex

    names = args.experiments
    if names[0] == "list":
        unknown = [n for n in names[1:] if n not in ex.EXPERIMENTS]
        if unknown:
            raise InputError(f"unknown figure {unknown[0]}; known: {', '.join(ex.EXPERIMENTS)}")
        return _reproduce_list(names[1:])
    if args.jobs < 1:
        raise InputError(f"-j {args.jobs}: must be >= 1")
    if args.pause_at is not None and args.slurm:
        raise InputError(
            "--pause-at with --slurm: a SLURM array runs to the budget (its tasks resume "
            "with --continue); pause here or with --print-commands"
        )
    if args.nreplications is not None and args.seeds:
        raise InputError("give -n or --seeds, not both")
    if args.nreplications is not None and args.nreplications < 1:
        raise InputError(f"-n {args.nreplications}: at least one replication")
    seeds = (
        ex.parse_seeds(args.seeds)
        if args.seeds
        else list(range(1, args.nreplications + 1))
        if args.nreplications
        else None
    )
    elsewhere = args.print_commands or args.slurm
    from .archive import checkout_root

    archive = "" if args.archive == "none" else (args.archive or checkout_root() or "")
    if archive and args.archive and not os.path.isdir(archive):
        output_folder(archive, "--archive")
    request = ex.Request(
        figures=tuple(names),
        # A scheduler's jobs may start anywhere: their paths are absolute.
        outdir=os.path.abspath(args.outdir) if elsewhere else args.outdir,
        seeds=tuple(seeds) if seeds else None,
        only=tuple(args.only or ()),
        settings=tuple(args.set),
        smoke=args.smoke,
        cpus=args.cpus_per_task if args.slurm else args.workers,
        episodes=args.episodes,
        videos=args.videos,
        video_size=args.video_size,
        archive=os.path.abspath(archive) if archive and elsewhere else archive,
        tensorboard=os.path.abspath(args.tensorboard) if args.tensorboard else "",
        pause_at=args.pause_at,
    )
    if args.tensorboard:
        from .runlog import check_extra

        check_extra()
        output_folder(args.tensorboard, "--tensorboard")
    output_folder(args.outdir)
    if args.videos:
        from . import video

        video.parse_size(args.video_size)
        video.import_imageio()  # a missing extra is an error before any training
    if elsewhere:
        return _reproduce_elsewhere(args, ex.plan(request))
    from .files import FolderLock

    echo = lambda line: print(line, flush=True)  # noqa: E731
    with FolderLock(args.outdir, "reproduce", f"the reproduction in {args.outdir}"):
        reports = ex.reproduce(
            ex.plan(request), parallel=args.jobs, analysis_only=args.analysis_only, echo=echo
        )
    for (experiment, panel), report in reports.items():
        print(f"== {experiment} {panel}")
        print_report(report.comparison)
        PROTOCOL_TESTS[ex.EXPERIMENTS[experiment].protocol](panel, report)
    return 0


def _print_protocol1(panel: str, report) -> None:
    """As the results page computes it: per condition, its best agents against their own
    initial networks, one value per replication (the mean standard-game score of its 50
    games), two-sided signed-rank by seed, with the median paired difference and its
    interval; then protocol 1's criterion as committed (pooled games, one-sided), named
    as such, for the sweep's history."""
    from . import stats
    from .report.measures import by_seed, signed_rank_text
    from .report.verdicts import p_value

    score = lambda r: float(r["fitness"])  # noqa: E731
    for condition in dict.fromkeys(r["condition"] for r in report.rows):
        best = by_seed(report.rows, condition, score)
        initial = by_seed(report.initial_rows, condition, score)
        seeds = sorted(set(best) & set(initial))
        if not seeds:
            continue
        t = stats.signed_rank([best[s] for s in seeds], [initial[s] for s in seeds])
        print(
            f"learning, {condition}: best agents vs their initial networks, standard-game "
            f"score per replication: {signed_rank_text(t)}, two-sided signed-rank p = "
            f"{p_value(t.pvalue)} ({t.n} pairs; smallest possible p {p_value(t.smallest_p)})"
        )
    for v in report.verdicts:
        print(
            f"  protocol 1's criterion as committed (pooled games, one-sided), {v.condition}: "
            f"last generations above the first in {v.improved} of {v.seeds} seeds; best minus "
            f"initial {v.best_minus_initial:+.3f}, p = {v.p_games:.3g}: "
            + ("qualifies" if v.learns else "does not qualify")
        )


def _print_protocol2(panel: str, report) -> None:
    """Figures 5-6's five tests (protocol 2) on these replications, as the results page
    gives them: two-sided, effect size and interval, Holm within each measure."""
    from .report import protocol2
    from .report.verdicts import p_value, verdict

    reps = protocol2.replications_from(report.rows, report.initial_rows, panel)
    for measure, name in protocol2.MEASURES.items():
        print(f"protocol 2, ({measure}) {name}, two-sided, Holm over the tests below:")
        for t in protocol2.tests_of(reps, measure):
            judged = verdict(t.measurement("")) if measure == "ii" else "(secondary)"
            print(
                f"  {t.name} {t.what} ({t.n}): {t.effect}; p = {p_value(t.result.pvalue)} "
                f"(Holm {p_value(t.adjusted)}): {judged}"
            )


PROTOCOL_TESTS = {1: _print_protocol1, 2: _print_protocol2}


def _reproduce_elsewhere(args, the_plan) -> int:
    """--print-commands and --slurm: the plan's commands for another scheduler to run."""
    from . import experiments as ex

    if args.print_commands:
        for argv in ex.commands(the_plan, args.jobs):
            print(ex.shell_command(argv))
        return 0
    from .schedulers import SlurmOptions, slurm_scripts, write_scripts

    options = SlurmOptions(
        partition=args.partition,
        time=args.time,
        cpus_per_task=args.cpus_per_task,
        account=args.account,
        memory=args.mem,
    )
    written = write_scripts(slurm_scripts(the_plan, options))
    for path in written:
        print(f"wrote {path}")
    print(f"submit with: bash {written[-1]}")
    return 0
