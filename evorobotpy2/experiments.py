"""The pipeline that reproduces the study's figures (:mod:`evorobotpy2.figures`): train
every replication of every condition (several at a time here, or as a SLURM job array),
post-evaluate, compare.

What the user asked is a :class:`Request`; :func:`plan` turns it, once, into a
:class:`Plan` (the replications as :class:`Job` s, each with the ``-w`` its algorithm's
rule gives for the cores it gets, and the panels to compare). :func:`reproduce` runs a plan
here (the replications through :mod:`evorobotpy2.runner`, then :func:`analyse`);
:func:`commands` and :mod:`evorobotpy2.schedulers` give the same plan to other schedulers,
whose analysis step rebuilds it from the flags :data:`ANALYSIS_FLAGS` declares.

Files under the output folder ``OUTDIR``:

- ``OUTDIR/CONDITION/``: the condition's full ini (every key written out), its
  replications' files and checkpoints, ``logS{seed}.txt`` (what es.py printed), and
  ``posteval_e{K}.csv`` (its post-evaluation, K episodes per agent; ``posteval_init_e{K}
  .csv`` and ``initS*`` for the initial networks of the figures with a learning table);
- ``OUTDIR/FIGURE/PANEL_*``: the panel's post-evaluation CSV (the conditions' rows under
  their labels), curves, boxplots, summary and test tables (and ``PANEL_learning.csv``,
  ``choice.csv``, ``videos/``, ``figure_positions.png`` where the figure has them).

With an archive (:mod:`evorobotpy2.archive`, ``docs/runs`` of a checkout by default), a
condition run at the study's settings reads its finished replications from
``ARCHIVE/CONDITION/`` and stores each replication there as soon as it finishes (with its
post-evaluation rows for every figure that shows the condition); its analysis reads the
archive folder. A condition whose settings differ from the study's (``--smoke``, a
``--set`` that changes what a run computes) neither reads nor writes the archive.

Invariants: every replication runs as a command of its own (``python -m evorobotpy2 es
...``), the same command a lone run, ``--print-commands`` or a SLURM task gets, so it writes
the files a lone run would; re-running skips finished replications, resumes interrupted
ones from their checkpoints (``--continue``) and post-evaluates only the agents missing
from the CSVs. A plan's replications go seed by seed (seed 1 of every condition, in the
figures' order, then seed 2, ...), here, in ``--print-commands`` and in a SLURM array: a
reproduction stopped part-way leaves its conditions with about as many replications each,
so that what it compares is balanced.
"""

from __future__ import annotations

import os
import re
import shlex
import sys
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

from . import analysis, launch, runner
from .archive import POSTEVAL, POSTEVAL_INIT, Archive, differences
from .checkpoint import folder_ini, recorded
from .config import Config, load_config
from .errors import InputError
from .figures import EXPERIMENTS, SMOKE, Condition, Experiment, steps_per_second
from .files import save_text, status_path
from .results import read_stat
from .shipped import INI_ROOT
from .slurmtasks import tasks


# ---------------------------------------------------------------------- requests
def parse_overrides(items: Sequence[str]) -> dict[str, str]:
    out = {}
    for item in items:
        if "=" not in item:
            raise InputError(f"--set {item}: expected KEY=VALUE (or SECTION.KEY=VALUE)")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out


def parse_seeds(text: str) -> list[int]:
    """'1-5' -> [1, 2, 3, 4, 5]; '1,3,8' -> [1, 3, 8]."""
    seeds: list[int] = []
    try:
        for part in text.split(","):
            low, _, high = part.strip().partition("-")
            seeds.extend(range(int(low), int(high or low) + 1))
    except ValueError as exc:
        raise InputError(f"--seeds {text}: expected seeds like 1-5 or 1,3,8") from exc
    if not seeds or min(seeds) < 0 or len(set(seeds)) != len(seeds):
        raise InputError(f"--seeds {text}: expected distinct seeds >= 0, like 1-5 or 1,3,8")
    return seeds


@dataclass(frozen=True)
class Request:
    """What to reproduce, as reproduce.py's flags say it."""

    figures: tuple[str, ...]
    outdir: str = "reproduce"
    seeds: tuple[int, ...] | None = None  # None: 1 .. each figure's replications
    only: tuple[str, ...] = ()  # conditions (empty: all)
    settings: tuple[str, ...] = ()  # --set KEY=VALUE, applied to every condition
    smoke: bool = False
    cpus: int = 1  # per replication: reproduce.py -w, or --cpus-per-task
    episodes: int | None = None  # post-evaluation episodes per agent (None: each figure's)
    videos: bool = False
    video_size: str = "640x480"
    archive: str = ""  # the archive's root ("": none)
    tensorboard: str = ""  # TensorBoard folder of every replication ("": none)
    pause_at: float | None = None  # es.py --pause-at: stop every replication there (M steps)

    def __post_init__(self) -> None:
        unknown = [n for n in self.figures if n not in EXPERIMENTS]
        if unknown:
            raise InputError(f"unknown figure {unknown[0]}; known: list, {', '.join(EXPERIMENTS)}")
        for flag, value in (("-e", self.episodes), ("-w", self.cpus)):
            if value is not None and value < 1:
                raise InputError(f"{flag} {value}: must be >= 1")
        if self.pause_at is not None and self.pause_at <= 0:
            raise InputError(f"--pause-at {self.pause_at:g}: millions of steps, > 0")
        parse_overrides(self.settings)

    @property
    def experiments(self) -> list[Experiment]:
        return [EXPERIMENTS[n] for n in self.figures]

    def analysis_argv(self) -> list[str]:
        """The flags that make another process's reproduce.py build this same plan and
        analyse it the same way (:data:`ANALYSIS_FLAGS`)."""
        argv: list[str] = []
        for flag, name in ANALYSIS_FLAGS:
            value = getattr(self, name)
            if value is None or value is False or value == ():
                continue
            if name == "video_size" and not self.videos:
                continue
            if name == "archive":
                argv += [flag, value or "none"]
                continue
            if value is True:
                argv.append(flag)
            elif isinstance(value, tuple):
                argv += [flag, ",".join(map(str, value))] if name == "seeds" else [flag, *value]
            else:
                argv += [flag, str(value)]
        return argv


# What a scheduler's analysis step must see to rebuild and analyse the same plan: (flag,
# Request field). The scheduler writers forward exactly these.
ANALYSIS_FLAGS: tuple[tuple[str, str], ...] = (
    ("--seeds", "seeds"),
    ("--only", "only"),
    ("--set", "settings"),
    ("--smoke", "smoke"),
    ("-e", "episodes"),
    ("--videos", "videos"),
    ("--video-size", "video_size"),
    ("--archive", "archive"),
)


# ---------------------------------------------------------------------- conditions
def condition_config(
    condition: Condition,
    overrides: Mapping[str, str] | None = None,
    optional: Mapping[str, str] | None = None,
) -> Config:
    """The condition's configuration: its ini, ``optional`` overrides (applied where the
    condition has the key), its own settings, then ``overrides`` (each must apply, and may
    not change a key the condition sets itself)."""
    path = os.path.join(INI_ROOT, condition.ini)
    own = dict(condition.settings)
    mine = {k.lower(): k for k in own}
    for given in overrides or {}:
        k = given.rpartition(".")[2].lower()
        if k in mine:
            raise InputError(
                f"--set {given}: condition {condition.name} sets this key itself "
                f"({mine[k]} = {own[mine[k]]})"
            )
    return load_config(path, {**own, **(overrides or {})}, optional=optional)


def prepare_folder(config: Config, folder: str, source: str) -> str:
    """The condition's full ini in its run folder (what es.py and the analysis read);
    refused when the folder holds runs of other settings (:func:`folder_ini`)."""
    os.makedirs(folder, exist_ok=True)
    path = folder_ini(config, folder)
    header = f"# {source}, as the experiment runs it (every key written out)\n"
    save_text(path, header + config.ini_text())
    return path


def finished(config: Config, folder: str, seed: int) -> bool:
    """Whether replication ``seed`` in ``folder`` spent its budget."""
    stat = config.run_paths(folder, seed).stat
    if not os.path.exists(stat):
        return False
    steps = read_stat(stat)[:, 0]
    return bool(len(steps)) and steps[-1] >= config.maxsteps_budget


@dataclass
class Job:
    """One replication: its command and where it writes."""

    condition: Condition
    seed: int
    ini: str
    folder: str
    config: Config
    workers: int = 1  # its -w (the algorithm's rule for the cores it gets)
    done: bool = False
    archive: Archive | None = None  # where it is kept once finished (None: not archived)
    episodes: tuple[int, ...] = ()  # post-evaluations stored with it: its agent's
    initial_episodes: tuple[int, ...] = ()  # and its initial network's
    tensorboard: str = ""  # its es.py --tensorboard
    pause_at: float | None = None  # its es.py --pause-at (millions of steps)

    @property
    def name(self) -> str:
        return f"{self.condition.name} seed {self.seed}"

    @property
    def log(self) -> str:
        return os.path.join(self.folder, f"logS{self.seed}.txt")

    @property
    def status(self) -> str:
        return status_path(self.folder, self.seed)

    @property
    def checkpoint(self) -> str:
        return self.config.run_paths(self.folder, self.seed).checkpoint

    @property
    def budget(self) -> int:
        return self.config.maxsteps_budget

    def command(self, python: str = sys.executable) -> list[str]:
        args = ["-f", self.ini, "-s", self.seed, "-o", self.folder, "-w", self.workers]
        args += ["--tensorboard", self.tensorboard] if self.tensorboard else []
        args += ["--pause-at", f"{self.pause_at:g}"] if self.pause_at is not None else []
        return launch.command("es", [*args, "--continue"], python)

    @property
    def archived(self) -> bool:
        return self.archive is not None and self.archive.holds(
            self.config, self.condition.name, self.seed
        )

    def finished(self) -> bool:
        """Trained: held by the archive, or its budget spent in its run folder."""
        return self.archived or finished(self.config, self.folder, self.seed)

    def paused(self) -> bool:
        """Unfinished and at or past its ``pause_at``: its checkpoint (in the run folder,
        else the one the archive keeps) says so."""
        if self.pause_at is None or self.finished():
            return False
        steps = -1
        if os.path.exists(self.checkpoint):
            steps = recorded(self.checkpoint)[0]
        elif self.archive is not None and self.seed in self.archive.unfinished_seeds(
            self.condition.name
        ):
            steps = self.archive.progress(self.condition.name, self.seed)[0]
        return steps >= round(self.pause_at * 1e6)

    def keep_unfinished(self) -> bool:
        """Keep the replication's latest checkpoint in the archive while it trains."""
        if self.archive is None:
            return False
        return self.archive.keep_unfinished(
            self.config, self.condition.name, self.folder, self.seed
        )

    def store(self, echo: Callable[[str], None] | None = None) -> bool:
        """Keep the finished replication in the archive (False: not archived, or already
        there); ``echo`` says when it waits for another process's store."""
        if self.archive is None or self.archived:
            return False
        return self.archive.store(
            self.config,
            self.condition.name,
            self.folder,
            self.seed,
            episodes=self.episodes,
            initial_episodes=self.initial_episodes,
            echo=echo,
        )


@dataclass
class Plan:
    """A request's replications and panels, built once (:func:`plan`)."""

    request: Request
    jobs: list[Job]
    # condition -> the folder its replications are read from (the archive's, when used)
    folders: dict[str, str] = field(default_factory=dict)
    notes: list[str] = field(default_factory=list)  # what the archive does, for the user

    @property
    def outdir(self) -> str:
        return self.request.outdir

    @property
    def experiments(self) -> list[Experiment]:
        return self.request.experiments

    @property
    def seeds(self) -> list[int]:
        return sorted({j.seed for j in self.jobs})

    def panels(self) -> list[tuple[Experiment, str, tuple[Condition, ...]]]:
        only = set(self.request.only)
        out = []
        for e in self.experiments:
            for panel, conditions in e.panels.items():
                kept = tuple(c for c in conditions if not only or c.name in only)
                if kept:
                    out.append((e, panel, kept))
        return out

    def cpu_hours(self) -> float:
        return sum(j.budget / steps_per_second(j.config) / 3600.0 for j in self.jobs)

    def archived(self, archive: Archive) -> tuple[int, float]:
        """(how many of the jobs ``archive`` holds finished, the CPU-hours of the rest: a
        replication whose checkpoint it keeps counts only the steps still to do)."""
        held, left = 0, 0.0
        for j in self.jobs:
            if archive.holds(j.config, j.condition.name, j.seed):
                held += 1
                continue
            done = 0
            if j.seed in archive.unfinished_seeds(j.condition.name):
                done = min(j.budget, archive.progress(j.condition.name, j.seed)[0])
            left += (j.budget - done) / steps_per_second(j.config) / 3600.0
        return held, left

    def left(self) -> list[Job]:
        return [j for j in self.jobs if not j.done]


def stored_episodes(condition: str) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """The post-evaluations archived with a replication of ``condition``: (its agent's,
    its initial network's) numbers of episodes, those of every figure that shows it."""
    best, initial = set(), set()
    for e in EXPERIMENTS.values():
        if any(c.name == condition for c in e.conditions):
            best.add(e.episodes)
            if e.learning:
                initial.add(e.episodes)
    return tuple(sorted(best)), tuple(sorted(initial))


def plan(request: Request, write: bool = True) -> Plan:
    """The jobs of the request's figures (their conditions, or those in ``only``), one per
    seed; ``write`` prepares the condition folders (the full ini in each) and looks in the
    archive for the replications it holds."""
    experiments = request.experiments
    known = {c.name for e in experiments for c in e.conditions}
    unknown = sorted(set(request.only) - known)
    if unknown:
        raise InputError(
            f"--only {' '.join(unknown)}: not a condition of "
            f"{', '.join(e.name for e in experiments)}; conditions: {', '.join(sorted(known))}"
        )
    overrides = parse_overrides(request.settings)
    archive = Archive(request.archive) if request.archive and write else None
    jobs, folders, notes, apart = [], {}, [], []
    for e in experiments:
        for c in e.conditions:
            if c.name in folders or (request.only and c.name not in request.only):
                continue
            config = condition_config(c, overrides, SMOKE if request.smoke else None)
            folder = os.path.join(request.outdir, c.name)
            ini = (
                prepare_folder(config, folder, c.ini)
                if write
                else os.path.join(folder, os.path.basename(config.path))
            )
            kept = None
            if archive is not None:
                if differences(config, condition_config(c)):
                    apart.append(c.name)
                else:
                    archive.check(config, c.name)
                    kept = archive
            folders[c.name] = archive.folder(c.name) if kept else folder
            workers = config.algorithm.workers_rule.for_cpus(config, request.cpus)
            episodes, initial = stored_episodes(c.name)
            for seed in request.seeds or range(1, e.replications + 1):
                job = Job(c, seed, ini, folder, config, workers, False, kept, episodes, initial)
                job.tensorboard = request.tensorboard
                job.pause_at = request.pause_at
                job.done = write and (job.finished() or job.paused())
                if kept and not job.done:  # another machine's unfinished run resumes here
                    kept.restore_unfinished(config, c.name, folder, seed)
                jobs.append(job)
    jobs.sort(key=lambda j: j.seed)  # stable: within a seed, the figures' order
    if archive is not None:
        kept_jobs = [j for j in jobs if j.archive is not None]
        if kept_jobs:
            held = sum(j.archived for j in kept_jobs)
            notes.append(
                f"archive {archive.root}: holds {held} of these {len(kept_jobs)} "
                "replications; each one that finishes is stored there"
            )
        if apart:
            notes.append(
                f"archive {archive.root}: not used for {', '.join(apart)} (settings other "
                "than the study's)"
            )
    return Plan(request, jobs, folders, notes)


# ---------------------------------------------------------------------- running here
def reproduce(
    the_plan: Plan,
    *,
    parallel: int = 1,
    analysis_only: bool = False,
    echo: Callable[[str], None] = print,
) -> dict[tuple[str, str], PanelReport]:
    """Run a plan on this machine: its replications ``parallel`` at a time (unless
    ``analysis_only``), then its analysis (post-evaluation, comparisons, learning tables,
    position maps and videos where the figures and the request ask for them)."""
    for note in the_plan.notes:
        echo(note)
    if not analysis_only:
        store_finished(the_plan, echo)
        runner.run_jobs(
            the_plan.jobs,
            parallel,
            echo=echo,
            on_finish=_store_now(echo),
            on_running=lambda job: job.keep_unfinished(),
        )
    if the_plan.request.pause_at is not None:
        # Paused replications are not what a figure compares: analyse them once finished.
        echo(
            f"paused at {the_plan.request.pause_at:g} M steps: no analysis (run again without "
            "--pause-at to continue every replication to its budget, then the analysis)"
        )
        return {}
    reports = analyse(the_plan, parallel, echo)
    _positions(the_plan, echo)
    if the_plan.request.videos:
        _videos(the_plan, echo)
    return reports


def store_finished(the_plan: Plan, echo: Callable[[str], None] = print) -> int:
    """Store in the archive every replication trained in its run folder and not archived
    yet (a SLURM array's, one run before the archive existed); returns how many. A
    replication paused in its run folder whose checkpoint the archive does not keep yet
    (its reproduce process ended before the run paused) has it kept now."""
    stored = 0
    for job in the_plan.jobs:
        if job.archive is not None and job.paused() and job.keep_unfinished():
            echo(f"kept {job.name}'s checkpoint at its pause in {job.archive.root}")
        if (
            job.archive is not None
            and not job.archived
            and finished(job.config, job.folder, job.seed)
        ):
            if job.store(echo):
                stored += 1
                echo(f"archived {job.name} in {job.archive.folder(job.condition.name)}")
    return stored


def _store_now(echo: Callable[[str], None]) -> Callable[[Job], None]:
    def store(job: Job) -> None:
        if job.pause_at is not None and not job.finished():
            job.keep_unfinished()
            where = f" (its checkpoint kept in {job.archive.root})" if job.archive else ""
            echo(f"paused {job.name} at {job.pause_at:g} M steps{where}")
            return
        if job.store(echo):
            echo(f"archived {job.name} in {job.archive.folder(job.condition.name)}")

    return store


def _positions(the_plan: Plan, echo: Callable[[str], None]) -> None:
    """Figure 1's player-position maps, for the figures that have them, over the
    post-evaluation's number of games (``-e``, or the figure's)."""
    for e in the_plan.experiments:
        if not e.positions:
            continue
        from . import heatmap

        conditions = [c for _, _, cs in the_plan.panels() for c in cs if c in e.conditions]
        heatmap.figure(
            [the_plan.folders[c.name] for c in conditions],
            [c.shown for c in conditions],
            os.path.join(the_plan.outdir, e.name, "figure"),
            episodes=the_plan.request.episodes or e.episodes,
            echo=echo,
        )


def _videos(the_plan: Plan, echo: Callable[[str], None]) -> None:
    from . import video

    size = video.parse_size(the_plan.request.video_size)
    for e, panel, conditions in the_plan.panels():
        video.condition_videos(
            [the_plan.folders[c.name] for c in conditions],
            os.path.join(the_plan.outdir, e.name, "videos", panel),
            metric=e.column,
            labels=[c.shown for c in conditions],
            together=True,
            size=size,
            post_episodes=the_plan.request.episodes or e.episodes,
            echo=echo,
        )


# ---------------------------------------------------------------------- elsewhere
def shell_command(argv: Sequence[str]) -> str:
    return " ".join(shlex.quote(str(a)) for a in argv)


def analysis_command(the_plan: Plan, parallel: int, python: str = "python") -> list[str]:
    """The reproduce.py command that analyses the plan once its replications are done."""
    args = [*the_plan.request.figures, "-o", the_plan.outdir, "-j", parallel]
    return launch.command(
        "reproduce", [*args, *the_plan.request.analysis_argv(), "--analysis-only"], python
    )


def commands(the_plan: Plan, parallel: int = 1, python: str = "python") -> list[list[str]]:
    """The command of every replication left, then the analysis command (for GNU parallel,
    HTCondor, ...), with ``python`` from the environment the user activates; paused
    replications (``--pause-at``) have no analysis."""
    analysis = (
        []
        if the_plan.request.pause_at is not None
        else [analysis_command(the_plan, parallel, python)]
    )
    return [j.command(python) for j in the_plan.left()] + analysis


# ---------------------------------------------------------------------- analysis
@dataclass
class PanelReport:
    """What the analysis of one panel found."""

    comparison: analysis.ComparisonReport
    learning: list[dict] = field(default_factory=list)  # analysis.learning_rows, per condition
    verdicts: list[analysis.LearningVerdict] = field(default_factory=list)  # protocol 1's
    rows: list[dict] = field(default_factory=list)  # the best agents' games, per condition
    initial_rows: list[dict] = field(default_factory=list)  # the initial networks' games


def analyse(
    the_plan: Plan,
    parallel: int = 1,
    echo: Callable[[str], None] = print,
) -> dict[tuple[str, str], PanelReport]:
    """Post-evaluate every condition (once per number of episodes, whatever the figures
    sharing it) and compare every panel, ``-e`` episodes per agent (default: each figure's
    own). For a figure with ``learning``, also the initial networks' post-evaluation and the
    learning table (``PANEL_learning.csv``); with ``judged``, the choice among its panels
    (``choice.csv``). Returns the reports by (experiment, panel)."""
    episodes = the_plan.request.episodes
    store_finished(the_plan, echo)
    missing = [j for j in the_plan.jobs if not j.finished()]
    if missing:
        failed = [why for why in map(_failure, missing, [the_plan] * len(missing)) if why]
        names = ", ".join(j.name for j in missing[:4]) + (", ..." if len(missing) > 4 else "")
        raise InputError(
            f"{len(missing)} replication(s) are not trained yet ({names})"
            + (f"; {len(failed)} failed: " + "; ".join(failed) if failed else "")
            + ": run without --analysis-only first (a SLURM task: resubmit it)"
        )
    reports = {}
    seeds = {j.seed for j in the_plan.jobs}
    for e, panel, conditions in the_plan.panels():
        rows = []
        k = episodes or e.episodes
        for c in conditions:
            folder = the_plan.folders[c.name]
            csv_path = _csv(the_plan, c, POSTEVAL, k)
            got = analysis.postevaluate(
                [folder], csv_path, k, [c.name], echo, workers=parallel
            ).rows
            rows.extend({**r, "condition": c.shown} for r in got if int(r["seed"]) in seeds)
        out = os.path.join(the_plan.outdir, e.name)
        os.makedirs(out, exist_ok=True)
        panel_csv = os.path.join(out, f"{panel}_posteval.csv")
        analysis.write_csv(panel_csv, rows, analysis.CSV_FIELDS)
        comparison = analysis.compare(
            [the_plan.folders[c.name] for c in conditions],
            os.path.join(out, panel),
            labels=[c.shown for c in conditions],
            csv_path=panel_csv,
            column=e.column,
            curve=e.curves[0],
            more_curves=e.curves[1:],
            seeds=sorted(seeds),
        )
        report = PanelReport(comparison, rows=rows)
        if e.learning:
            _learning(the_plan, e, panel, conditions, sorted(seeds), k, rows, report, echo)
        reports[(e.name, panel)] = report
    for e in the_plan.experiments:
        if e.judged:
            _choose(e, the_plan.outdir, reports)
    return reports


def _failure(job: Job, the_plan: Plan) -> str:
    """How an unfinished replication failed, from the last log it wrote (its SLURM task's,
    or the one a run here keeps): the error line and the log; "" when no log says it
    failed (not started, or stopped without an error)."""
    task = tasks(the_plan.outdir).get((job.condition.name, job.seed))
    logs = task.logs() if task is not None else []
    logs = logs or ([job.log] if os.path.exists(job.log) else [])
    if not logs:
        return ""
    with open(logs[-1], errors="replace") as fh:
        errors = [line.strip() for line in fh if re.match(r"\S+: (error|failed): ", line)]
    if not errors:
        return ""
    where = f"SLURM task {task.task} of {task.script}, " if task is not None and task.logs() else ""
    return f"{job.name} ({where}log {logs[-1]}): {errors[-1]}"


def _csv(the_plan: Plan, c: Condition, pattern: str, episodes: int) -> str:
    """Where a condition's post-evaluation over ``episodes`` is kept: in its archive folder
    for the numbers the archive stores, in its run folder otherwise."""
    job = next(j for j in the_plan.jobs if j.condition.name == c.name)
    stored = job.initial_episodes if pattern == POSTEVAL_INIT else job.episodes
    keep = job.archive is not None and episodes in stored
    return os.path.join(the_plan.folders[c.name] if keep else job.folder, pattern.format(episodes))


def _learning(
    the_plan: Plan,
    e: Experiment,
    panel: str,
    conditions: Sequence[Condition],
    seeds: list[int],
    episodes: int,
    best_rows: list[dict],
    report: PanelReport,
    echo: Callable[[str], None],
) -> None:
    """The panel's learning table: each condition's first and last generations, its best
    agents against its initial networks (post-evaluated on the same episodes)."""
    initial_rows: list[dict] = []
    for c in conditions:
        folder = the_plan.folders[c.name]
        has_initial = analysis.save_initial_agents(folder, seeds)
        if has_initial:
            got = analysis.postevaluate(
                [folder],
                _csv(the_plan, c, POSTEVAL_INIT, episodes),
                episodes,
                [c.name],
                echo,
                prefix="initS",
            ).rows
            initial_rows.extend({**r, "condition": c.shown} for r in got if int(r["seed"]) in seeds)
        rows = analysis.learning_rows(folder, c.shown, seeds, best_rows, initial_rows, e.column)
        report.learning.extend(rows)
        # protocol 2's tests are the command line's (report.protocol2); a condition without
        # initial networks (an RL run) has no "best against initial" half to judge
        if e.protocol == 1 and has_initial:
            report.verdicts.append(
                analysis.learning_verdict(rows, best_rows, initial_rows, e.column)
            )
    report.initial_rows = initial_rows
    out = os.path.join(the_plan.outdir, e.name, f"{panel}_learning.csv")
    analysis.write_csv(out, report.learning, analysis.LEARNING_FIELDS)


CHOICE_FIELDS = (
    "panel",
    "condition",
    "seeds",
    "improved",
    "improved_bare",
    "best_minus_initial",
    "p_games",
    "learns",
    "chosen",
)


def _choose(e: Experiment, outdir: str, reports: Mapping[tuple[str, str], PanelReport]) -> None:
    """``choice.csv``: per panel, whether its ``judged`` condition learns; the first panel
    where it does is chosen."""
    rows, chosen = [], False
    for panel in e.panels:
        report = reports.get((e.name, panel))
        verdict = (
            next((v for v in report.verdicts if v.condition == e.judged), None) if report else None
        )
        if verdict is None:
            continue
        pick = verdict.learns and not chosen
        chosen = chosen or pick
        rows.append(
            {
                "panel": panel,
                **{k: getattr(verdict, k) for k in CHOICE_FIELDS[1:-2]},
                "learns": verdict.learns,
                "chosen": pick,
            }
        )
    analysis.write_csv(os.path.join(outdir, e.name, "choice.csv"), rows, CHOICE_FIELDS)
