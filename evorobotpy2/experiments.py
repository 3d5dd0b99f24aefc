"""The study's figures as data, and the pipeline that reproduces them: train every
replication of every condition (several at a time, or as a SLURM job array), post-evaluate,
compare.

A condition is an ini of ``ini/`` (with validated overrides: the schema puts each key in its
section) and a folder name; an experiment (a figure) groups conditions in panels, one
comparison each (curves, boxplots, rank-sum table), and says which post-evaluation column
it compares. A condition shared by two figures (figure 5's and figure 6's standard OpenAI-ES
on the symmetrical game, say) is one folder, trained once.

Files under the output folder ``OUTDIR``:

- ``OUTDIR/CONDITION/``: the condition's full ini (every key written out), its
  replications' files and checkpoints, ``logS{seed}.txt`` (what es.py printed), and
  ``posteval_e{K}.csv`` (its post-evaluation, K episodes per agent);
- ``OUTDIR/FIGURE/PANEL_*``: the panel's post-evaluation CSV (the conditions' rows under
  their labels), curves, boxplots, summary and test tables.

Invariants: every replication runs as a command of its own (``python -m evorobotpy2 es
...``), the same command a lone run, ``--print-commands`` or a SLURM task gets, so it writes
the files a lone run would; re-running skips finished replications, resumes interrupted
ones from their checkpoints (``--continue``) and post-evaluates only the agents missing
from the CSVs.
"""

from __future__ import annotations

import os
import re
import shlex
import subprocess
import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

from . import analysis, launch
from .checkpoint import settings
from .config import Config, load_config
from .errors import EvorobotError, InputError
from .formatting import format_duration
from .results import read_stat, save_text

INI_ROOT = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "ini")


@dataclass(frozen=True)
class Condition:
    name: str  # its folder under OUTDIR (unique across the figures)
    ini: str  # relative to the project's ini/ folder
    label: str = ""  # in figures and tables (default: the name)
    settings: tuple[tuple[str, str], ...] = ()  # ini keys that make it differ from its ini

    @property
    def shown(self) -> str:
        return self.label or self.name


@dataclass(frozen=True)
class Experiment:
    name: str
    title: str
    panels: Mapping[str, tuple[Condition, ...]]  # one comparison per panel
    column: str  # the post-evaluation column compared (distance, fitness)
    replications: int = 10  # the study's
    positions: bool = False  # also the player-position maps (figure 1)
    episodes: int = 5  # post-evaluation episodes per agent (reproduce.py -e)
    curves: tuple[str, ...] = ("bestgfit",)  # statS columns drawn as training curves
    learning: bool = False  # also the learning table (first/last generations, initial net)
    judged: str = ""  # a label: the first panel in which it learns is the experiment's choice

    @property
    def conditions(self) -> list[Condition]:
        return [c for panel in self.panels.values() for c in panel]


def _study(stem: str, label: str = "", reading: str = "game-lives") -> Condition:
    """The study's ini ``stem``, trained under a Slime Volley ``reading`` (the default one
    is the ini as it is)."""
    suffix, kwargs = SLIME_READINGS[reading]
    settings = (("env_kwargs", kwargs),) if kwargs else ()
    return Condition(stem + suffix, f"study/{stem}.ini", label, settings)


# The readings of the Slime Volley game the study trained on (it does not say): name ->
# (folder suffix, [EXP] env_kwargs), in the order of how little they change the package's
# game (docs/reproduce.md, "Slime Volley: the training game"). Post-evaluations always play
# the standard game.
SLIME_READINGS: dict[str, tuple[str, str]] = {
    "game-lives": ("", ""),  # the package's game: ±1 per point, 5 lives
    "survival-lives": ("_survival", "reward=survival"),  # + 0.01 per step survived
    "game-time": ("_time", "ending=time"),  # the whole 3000 steps, lives restored
}
SLIME_EPISODES = 50  # post-evaluation games per agent (scores in steps of 0.02)
SLIME_CURVES = ("bestgfit", "avgfit")


def _slime_figures(reading: str) -> list[Experiment]:
    """Figures 5 and 6 with every condition trained under ``reading``."""
    suffix = SLIME_READINGS[reading][0].replace("_", "-")
    under = "" if reading == "game-lives" else f" (trained under the {reading} reading)"
    return [
        Experiment(
            "figure5" + suffix,
            "PPO and OpenAI-ES on the standard and the symmetrical Slime Volley" + under,
            {
                "standard": (
                    _study("slimevolley_ppo", "PPO", reading),
                    _study("slimevolley_standard_es", "OpenAI-ES", reading),
                ),
                "symmetrical": (
                    _study("slimevolley_symmetric_ppo", "PPO", reading),
                    _study("slimevolley_symmetric_standard_es", "OpenAI-ES", reading),
                ),
            },
            column="fitness",
            episodes=SLIME_EPISODES,
            curves=SLIME_CURVES,
            learning=True,
        ),
        Experiment(
            "figure6" + suffix,
            "super-symmetric vs standard OpenAI-ES on the symmetrical Slime Volley" + under,
            {
                "symmetrical": (
                    _study("slimevolley_symmetric_standard_es", "standard", reading),
                    _study("slimevolley_symmetric_supersymmetric_es", "super-symmetric", reading),
                )
            },
            column="fitness",
            episodes=SLIME_EPISODES,
            curves=SLIME_CURVES,
            learning=True,
        ),
    ]


def _algorithms(problem: str, version: str) -> tuple[Condition, ...]:
    es = problem + "_" + version
    return (
        _study(es, "OpenAI-ES"),
        _study(es + "_ppo", "PPO"),
        _study(es + "_td3", "TD3"),
        _study(es + "_sac", "SAC"),
    )


def _noise(problem: str, deterministic: str) -> tuple[Condition, ...]:
    return (
        _study(deterministic, "deterministic"),
        _study(f"{problem}_noise1", "gaussian 0.01"),
        _study(f"{problem}_noise2", "diagonal gaussian"),
    )


EXPERIMENTS: dict[str, Experiment] = {
    e.name: e
    for e in (
        Experiment(
            "figure1",
            "OpenAI-ES and PPO on Breakout and Centipede: scores and where the player stands",
            {
                "breakout": (_study("breakout_es", "OpenAI-ES"), _study("breakout_ppo", "PPO")),
                "centipede": (
                    _study("centipede_es", "OpenAI-ES"),
                    _study("centipede_ppo", "PPO"),
                ),
            },
            column="fitness",
            replications=5,
            positions=True,
        ),
        Experiment(
            "figure2",
            "OpenAI-ES with deterministic, slightly noisy and diagonal-gaussian policies",
            {
                "hopper": _noise("hopper", "hopper_v5"),
                "walker2d": _noise("walker2d", "walker2d_v5"),
                "humanoid": _noise("humanoid", "humanoid_noise0"),
            },
            column="fitness",
        ),
        Experiment(
            "figure3",
            "distance travelled without the upright incentive, four algorithms",
            {
                "hopper": _algorithms("hopper", "v5"),
                "walker2d": _algorithms("walker2d", "v5"),
                "bipedal_hardcore": _algorithms("bipedal_hardcore", "v5"),
            },
            column="distance",
        ),
        Experiment(
            "figure4",
            "distance travelled with the upright incentive, four algorithms",
            {
                "hopper": _algorithms("hopper", "v0"),
                "walker2d": _algorithms("walker2d", "v0"),
                "bipedal_hardcore": _algorithms("bipedal_hardcore", "v3"),
            },
            column="distance",
        ),
        *_slime_figures("game-lives"),
        Experiment(
            "figure6-gamepairs",
            "figure 6 under the other reading: the second game mirrors the first",
            {
                "symmetrical": (
                    _study("slimevolley_symmetric_standard_es_gamepairs", "standard"),
                    _study("slimevolley_symmetric_supersymmetric_es_gamepairs", "super-symmetric"),
                )
            },
            column="fitness",
            episodes=SLIME_EPISODES,
            curves=SLIME_CURVES,
            learning=True,
        ),
        Experiment(
            "slime-readings",
            "which training game lets standard OpenAI-ES learn the symmetrical Slime Volley: "
            "standard and super-symmetric OpenAI-ES under each reading (the protocol of "
            "docs/reproduce.md)",
            {
                reading.replace("-", "_"): (
                    _study("slimevolley_symmetric_standard_es", "standard", reading),
                    _study("slimevolley_symmetric_supersymmetric_es", "super-symmetric", reading),
                )
                for reading in SLIME_READINGS
            },
            column="fitness",
            replications=3,
            episodes=SLIME_EPISODES,
            curves=SLIME_CURVES,
            learning=True,
            judged="standard",
        ),
        *(e for r in list(SLIME_READINGS)[1:] for e in _slime_figures(r)),
    )
}

# A budget that runs the whole pipeline in seconds (keys that a condition's sections do
# not have are left out for it).
SMOKE = {
    "maxmsteps": "0.004",
    "sampleSize": "4",
    "maxsteps": "200",
    "pepisodes": "2",
    "episodes": "1",
    "evaleach": "1000",
    "n_steps": "256",
    "batch_size": "64",
    "learning_starts": "200",
    "buffer_size": "10000",
    "train_freq": "1",
    "gradient_steps": "1",
    "n_envs": "2",
    "noise_table": "2",
    "vbn": "16",
}

# Single-core throughput (environment steps per second, post-evaluation included) measured
# on the development machine (docs/results.md: bench/bench_costs.py), for the estimates of
# `reproduce.py list`; an environment not listed is estimated from the algorithm's default.
STEPS_PER_SECOND = {
    ("OpenAI-ES", "HopperBulletEnv"): 9170,
    ("OpenAI-ES", "Walker2DBulletEnv"): 5470,
    ("OpenAI-ES", "HumanoidBulletEnv"): 2540,
    ("OpenAI-ES", "BipedalWalkerHardcore"): 6720,
    # Slime Volley: a whole 10 M-step run of the study's setting (the baseline opponent's
    # network runs every step): 42,134 steps/s.
    ("OpenAI-ES", "SlimeVolley"): 42000,
    ("OpenAI-ES", "SlimeVolleySymmetric"): 42000,
    ("OpenAI-ES", "Breakout"): 800,
    ("OpenAI-ES", "Centipede"): 800,
    ("PPO", "Breakout"): 300,
    ("PPO", "Centipede"): 300,
    ("PPO", None): 715,
    ("TD3", None): 93,
    ("SAC", None): 61,
    ("OpenAI-ES", None): 5000,
}


def steps_per_second(config: Config) -> float:
    env = config.exp.environment.split("-v")[0].split("/")[-1]
    algo = config.exp.algo
    return STEPS_PER_SECOND.get((algo, env)) or STEPS_PER_SECOND[(algo, None)]


# ---------------------------------------------------------------------- conditions
def condition_config(
    condition: Condition,
    overrides: Mapping[str, str] | None = None,
    optional: Mapping[str, str] | None = None,
) -> Config:
    """The condition's configuration: its ini, ``optional`` overrides (applied where the
    condition has the key), then ``overrides`` (each must apply)."""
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
    refused when the folder holds runs of other settings."""
    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, os.path.basename(config.path))
    present = [os.path.join(folder, f) for f in sorted(os.listdir(folder)) if f.endswith(".ini")]
    for other in present:
        if settings(load_config(other)) != settings(config):
            raise InputError(
                f"{other} holds runs of other settings than {source} with these overrides: "
                "use another -o DIR (or the same --set and --smoke as before)"
            )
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
    workers: int = 1
    done: bool = False

    @property
    def name(self) -> str:
        return f"{self.condition.name} seed {self.seed}"

    @property
    def log(self) -> str:
        return os.path.join(self.folder, f"logS{self.seed}.txt")

    def command(self) -> list[str]:
        args = ["-f", self.ini, "-s", self.seed, "-o", self.folder, "-w", self.workers]
        return launch.command("es", [*args, "--continue"])

    def progress(self) -> float:
        """Share of the budget done, from the last progress line of the job's log."""
        if self.done:
            return 1.0
        try:
            with open(self.log, "rb") as fh:
                fh.seek(max(0, os.path.getsize(self.log) - 4096))
                tail = fh.read().decode("utf-8", "replace")
        except OSError:
            return 0.0
        found = re.findall(r"^Seed \d+ \((\d+(?:\.\d+)?)%\)", tail, re.M)
        return min(float(found[-1]) / 100.0, 1.0) if found else 0.0


@dataclass
class Plan:
    """What a reproduction of some figures needs: the jobs and the panels to compare."""

    outdir: str
    experiments: list[Experiment]
    jobs: list[Job]
    folders: dict[str, str] = field(default_factory=dict)  # condition -> folder
    only: frozenset[str] | None = None

    def panels(self) -> list[tuple[Experiment, str, tuple[Condition, ...]]]:
        out = []
        for e in self.experiments:
            for panel, conditions in e.panels.items():
                kept = tuple(c for c in conditions if self.only is None or c.name in self.only)
                if kept:
                    out.append((e, panel, kept))
        return out

    def cpu_hours(self) -> float:
        return sum(
            j.config.maxsteps_budget / steps_per_second(j.config) / 3600.0 for j in self.jobs
        )


def plan(
    experiments: Sequence[Experiment],
    outdir: str,
    seeds: Sequence[int] | None = None,
    overrides: Mapping[str, str] | None = None,
    smoke: bool = False,
    only: Sequence[str] | None = None,
    workers: int = 1,
    write: bool = True,
) -> Plan:
    """The jobs of ``experiments`` (their conditions, or those named in ``only``), one per
    seed; ``write`` prepares the condition folders (the full ini in each)."""
    known = {c.name for e in experiments for c in e.conditions}
    if only:
        unknown = sorted(set(only) - known)
        if unknown:
            raise InputError(
                f"--only {' '.join(unknown)}: not a condition of "
                f"{', '.join(e.name for e in experiments)}; conditions: {', '.join(sorted(known))}"
            )
    jobs, folders, seen = [], {}, set()
    for e in experiments:
        for c in e.conditions:
            if c.name in seen or (only and c.name not in only):
                continue
            seen.add(c.name)
            config = condition_config(c, overrides, SMOKE if smoke else None)
            folder = os.path.join(outdir, c.name)
            ini = (
                prepare_folder(config, folder, c.ini)
                if write
                else os.path.join(folder, os.path.basename(config.path))
            )
            folders[c.name] = folder
            for seed in seeds or range(1, e.replications + 1):
                job = Job(c, seed, ini, folder, config, workers)
                job.done = write and finished(config, folder, seed)
                jobs.append(job)
    return Plan(outdir, list(experiments), jobs, folders, frozenset(only) if only else None)


# ---------------------------------------------------------------------- running
def run_jobs(
    jobs: Sequence[Job],
    parallel: int = 1,
    echo: Callable[[str], None] = print,
    poll: float = 1.0,
    report_every: float = 60.0,
) -> None:
    """Run the jobs that are not done, ``parallel`` at a time, each as its own process
    (its output in its log); one combined progress line whenever a job starts or ends, and
    every ``report_every`` seconds. A job that fails does not stop the others; the failures
    are reported at the end."""
    if parallel < 1:
        raise InputError(f"-j {parallel}: at least one replication at a time")
    total = len(jobs)
    for job in jobs:
        if job.done:
            echo(f"{job.name}: already trained")
    pending = [j for j in jobs if not j.done]
    running: dict[subprocess.Popen, tuple[Job, object]] = {}
    failed: list[str] = []
    start = time.monotonic()
    # Steps left at the start (resumed replications count what they still have to do).
    left_at_start = {id(j): j.config.maxsteps_budget * (1 - j.progress()) for j in pending}
    last_report = -float("inf")

    def status(event: str) -> None:
        shares = {id(j): j.progress() for j, _ in running.values()}
        done_here = sum(
            left_at_start[id(j)]
            if j.done
            else max(
                shares.get(id(j), 0.0) * j.config.maxsteps_budget
                - (j.config.maxsteps_budget - left_at_start[id(j)]),
                0.0,
            )
            for j in pending_at_start
        )
        work = sum(left_at_start.values())
        elapsed = time.monotonic() - start
        rate = done_here / elapsed if elapsed > 0 else 0.0
        # A rate from the first few steps after a resume is noise: say "?" until there is one.
        measured = elapsed >= 30 and done_here >= 0.002 * work
        left = (work - done_here) / rate if measured and rate > 0 else float("inf")
        now = ", ".join(f"{j.name} {shares[id(j)]:.0%}" for j, _ in running.values())
        echo(
            f"[{sum(j.done for j in jobs)}/{total} done, {len(running)} running, "
            f"{len(pending)} waiting, time left {format_duration(left)}] {event}"
            + (f" | {now}" if now else "")
        )

    pending_at_start = list(pending)
    try:
        while pending or running:
            while pending and len(running) < parallel:
                job = pending.pop(0)
                os.makedirs(job.folder, exist_ok=True)
                log = open(job.log, "ab")  # noqa: SIM115 - closed when the job ends
                proc = subprocess.Popen(
                    job.command(), stdout=log, stderr=subprocess.STDOUT, env=launch.environment()
                )
                running[proc] = (job, log)
                status(f"started {job.name}")
            time.sleep(poll)
            for proc in [p for p in running if p.poll() is not None]:
                job, log = running.pop(proc)
                log.close()
                if proc.returncode == 0:
                    job.done = True
                    status(f"finished {job.name}")
                else:
                    failed.append(f"{job.name} (exit {proc.returncode}, see {job.log})")
                    status(f"FAILED {job.name}")
            if time.monotonic() - last_report > report_every:
                last_report = time.monotonic()
                if running:
                    status("running")
    finally:
        for proc, (_, log) in running.items():
            proc.terminate()
            proc.wait()
            log.close()
    if failed:
        raise EvorobotError(
            f"{len(failed)} replication(s) failed: {'; '.join(failed)}; re-run to resume them"
        )


@dataclass
class PanelReport:
    """What the analysis of one panel found."""

    comparison: analysis.ComparisonReport
    learning: list[dict] = field(default_factory=list)  # analysis.learning_rows, per condition
    verdicts: list[analysis.LearningVerdict] = field(default_factory=list)


def analyse(
    the_plan: Plan,
    episodes: int | None = None,
    parallel: int = 1,
    echo: Callable[[str], None] = print,
) -> dict[tuple[str, str], PanelReport]:
    """Post-evaluate every condition (once per number of episodes, whatever the figures
    sharing it) and compare every panel; ``episodes`` per agent, default each figure's own.
    For a figure with ``learning``, also the initial networks' post-evaluation and the
    learning table (``PANEL_learning.csv``); with ``judged``, the choice among its panels
    (``choice.csv``). Returns the reports by (experiment, panel)."""
    missing = [j.name for j in the_plan.jobs if not finished(j.config, j.folder, j.seed)]
    if missing:
        raise InputError(
            f"{len(missing)} replication(s) are not trained yet ({', '.join(missing[:4])}"
            f"{', ...' if len(missing) > 4 else ''}): run without --analysis-only first"
        )
    reports = {}
    seeds = {j.seed for j in the_plan.jobs}
    for e, panel, conditions in the_plan.panels():
        rows = []
        k = episodes or e.episodes
        for c in conditions:
            folder = the_plan.folders[c.name]
            csv_path = os.path.join(folder, f"posteval_e{k}.csv")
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
        report = PanelReport(comparison)
        if e.learning:
            _learning(the_plan, e, panel, conditions, sorted(seeds), k, rows, report, echo)
        reports[(e.name, panel)] = report
    for e in the_plan.experiments:
        if e.judged:
            _choose(e, the_plan.outdir, reports)
    return reports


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
        if analysis.save_initial_agents(folder, seeds):
            got = analysis.postevaluate(
                [folder],
                os.path.join(folder, f"posteval_init_e{episodes}.csv"),
                episodes,
                [c.name],
                echo,
                prefix="initS",
            ).rows
            initial_rows.extend({**r, "condition": c.shown} for r in got if int(r["seed"]) in seeds)
        rows = analysis.learning_rows(folder, c.shown, seeds, best_rows, initial_rows, e.column)
        report.learning.extend(rows)
        report.verdicts.append(analysis.learning_verdict(rows, best_rows, initial_rows, e.column))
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


# ---------------------------------------------------------------------- schedulers
def shell_command(argv: Sequence[str]) -> str:
    return " ".join(shlex.quote(a) for a in argv)


def analysis_command(
    experiments: Sequence[Experiment],
    outdir: str,
    episodes: int | None,
    parallel: int,
    extra: Sequence[str] = (),
) -> list[str]:
    names = [e.name for e in experiments]
    given = ["-e", episodes] if episodes else []
    args = [*names, "-o", outdir, *given, "-j", parallel, "--analysis-only", *extra]
    return launch.command("reproduce", args)


@dataclass(frozen=True)
class SlurmOptions:
    partition: str | None = None
    time: str = "24:00:00"
    cpus_per_task: int = 1
    account: str | None = None
    memory: str | None = None


def slurm_scripts(
    the_plan: Plan,
    options: SlurmOptions,
    episodes: int | None,
    extra: Sequence[str] = (),
) -> dict[str, str]:
    """The text of the job-array script (one task per replication, each with
    ``--continue`` so that a pre-empted task resumes), of the analysis script, and of the
    submission script that makes the analysis depend on the whole array (``afterok``)."""
    jobs = [j for j in the_plan.jobs if not j.done]
    if not jobs:
        raise InputError("every replication is trained already: nothing to submit")
    name = "-".join(e.name for e in the_plan.experiments)
    logs = os.path.join(the_plan.outdir, "slurm", "logs")

    def header(job_name: str, cpus: int) -> list[str]:
        lines = ["#!/bin/bash", f"#SBATCH --job-name={job_name}", f"#SBATCH --time={options.time}"]
        lines.append(f"#SBATCH --cpus-per-task={cpus}")
        if options.partition:
            lines.append(f"#SBATCH --partition={options.partition}")
        if options.account:
            lines.append(f"#SBATCH --account={options.account}")
        if options.memory:
            lines.append(f"#SBATCH --mem={options.memory}")
        return lines

    train = header(f"{name}-train", options.cpus_per_task)
    train += [
        f"#SBATCH --array=0-{len(jobs) - 1}",
        f"#SBATCH --output={logs}/train_%A_%a.out",
        "# One task per replication; --continue resumes a pre-empted task from its checkpoint.",
        "set -euo pipefail",
        f"cd {shlex.quote(os.getcwd())}",
        f"export PYTHONPATH={shlex.quote(launch.PACKAGE_PARENT)}${{PYTHONPATH:+:$PYTHONPATH}}",
        'case "$SLURM_ARRAY_TASK_ID" in',
    ]
    for k, job in enumerate(jobs):
        job.workers = options.cpus_per_task
        train.append(f"  {k}) exec {shell_command(job.command())} ;;")
    train += ['  *) echo "no task $SLURM_ARRAY_TASK_ID" >&2; exit 2 ;;', "esac", ""]
    after = header(f"{name}-analysis", options.cpus_per_task)
    after += [
        f"#SBATCH --output={logs}/analysis_%j.out",
        "set -euo pipefail",
        f"cd {shlex.quote(os.getcwd())}",
        f"export PYTHONPATH={shlex.quote(launch.PACKAGE_PARENT)}${{PYTHONPATH:+:$PYTHONPATH}}",
        "exec "
        + shell_command(
            analysis_command(
                the_plan.experiments, the_plan.outdir, episodes, options.cpus_per_task, extra
            )
        ),
        "",
    ]
    folder = os.path.join(the_plan.outdir, "slurm")
    train_path = os.path.join(folder, f"{name}_train.sbatch")
    after_path = os.path.join(folder, f"{name}_analysis.sbatch")
    submit = [
        "#!/bin/bash",
        "# Submit the replications as a job array, then the analysis once they all succeeded.",
        "set -euo pipefail",
        f"mkdir -p {shlex.quote(logs)}",
        f"array=$(sbatch --parsable {shlex.quote(train_path)})",
        "array=${array%%;*}",
        f"analysis=$(sbatch --parsable --dependency=afterok:$array {shlex.quote(after_path)})",
        'echo "submitted the replications as job $array and the analysis as job ${analysis%%;*}"',
        "",
    ]
    return {
        train_path: "\n".join(train),
        after_path: "\n".join(after),
        os.path.join(folder, f"{name}_submit.sh"): "\n".join(submit),
    }


def write_scripts(scripts: Mapping[str, str]) -> list[str]:
    for path, text in scripts.items():
        os.makedirs(os.path.dirname(path), exist_ok=True)
        save_text(path, text)
        os.chmod(path, 0o755)
    return list(scripts)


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
    except ValueError:
        raise InputError(f"--seeds {text}: expected seeds like 1-5 or 1,3,8") from None
    if not seeds or min(seeds) < 0 or len(set(seeds)) != len(seeds):
        raise InputError(f"--seeds {text}: expected distinct seeds >= 0, like 1-5 or 1,3,8")
    return seeds
