"""The study's comparisons as data, and the pipeline that reproduces one: train every
replication of every condition, post-evaluate, compare.

A condition is an ini of ``ini/study/`` with validated overrides (the schema puts each key
in its section); an experiment groups conditions in panels (one comparison each: its
curves, boxplots and rank-sum table) and says which post-evaluation column it compares.
Run folders: ``OUTDIR/CONDITION/`` with the condition's full ini (every key written out),
its replications' files and checkpoints. Re-running skips finished replications and
resumes interrupted ones from their checkpoints.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field

from . import analysis
from .config import Config, load_config
from .errors import InputError
from .results import read_stat

STUDY_INI = os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "ini")


@dataclass(frozen=True)
class Condition:
    name: str  # its folder and its label in figures and tables
    ini: str  # relative to the project's ini/ folder
    overrides: Mapping[str, str] = field(default_factory=dict)


@dataclass(frozen=True)
class Experiment:
    name: str
    title: str
    panels: Mapping[str, tuple[Condition, ...]]  # one comparison per panel
    column: str  # the post-evaluation column compared (distance, fitness)

    @property
    def conditions(self) -> list[Condition]:
        return [c for panel in self.panels.values() for c in panel]


def _es(name: str, ini: str) -> Condition:
    return Condition(name, f"study/{ini}")


EXPERIMENTS: dict[str, Experiment] = {
    e.name: e
    for e in (
        Experiment(
            "figure6",
            "super-symmetric vs standard OpenAI-ES on the symmetrical Slime Volley",
            {
                "slimevolley": (
                    _es("standard", "slimevolley_symmetric_standard_es.ini"),
                    _es("super-symmetric", "slimevolley_symmetric_supersymmetric_es.ini"),
                )
            },
            column="fitness",
        ),
        Experiment(
            "figure2-hopper",
            "action noise of OpenAI-ES policies on Hopper",
            {
                "hopper": (
                    _es("deterministic", "hopper_noise0.ini"),
                    _es("gaussian-0.01", "hopper_noise1.ini"),
                    _es("diagonal-gaussian", "hopper_noise2.ini"),
                )
            },
            column="fitness",
        ),
        Experiment(
            "figure3-hopper",
            "OpenAI-ES on Hopper with and without the upright incentive",
            {
                "hopper": (
                    _es("with-incentive", "hopper_v0.ini"),
                    _es("without-incentive", "hopper_v5.ini"),
                )
            },
            column="distance",
        ),
    )
}

# A budget that runs the whole pipeline in seconds (keys that a condition's sections do
# not have are left out for it).
SMOKE = {
    "maxmsteps": "0.004",
    "sampleSize": "4",
    "maxsteps": "200",
    "pepisodes": "2",
    "evaleach": "1000",
    "n_steps": "256",
    "learning_starts": "200",
}


def condition_config(
    condition: Condition,
    overrides: Mapping[str, str] | None = None,
    optional: Mapping[str, str] | None = None,
) -> Config:
    """The condition's configuration: its ini, its own overrides, then ``overrides`` (each
    must apply) and ``optional`` (applied where the condition has the key)."""
    path = os.path.join(STUDY_INI, condition.ini)
    return load_config(path, {**condition.overrides, **(overrides or {})}, optional=optional)


def write_condition_ini(config: Config, folder: str) -> str:
    """The condition's full ini in its run folder (what es.py and the analysis read)."""
    from .results import save_text

    os.makedirs(folder, exist_ok=True)
    path = os.path.join(folder, os.path.basename(config.path))
    header = f"# {os.path.relpath(config.path, STUDY_INI)} with the experiment's overrides\n"
    save_text(path, header + config.ini_text())
    return path


def finished(config: Config, folder: str, seed: int) -> bool:
    """Whether replication ``seed`` in ``folder`` spent its budget."""
    stat = config.run_paths(folder, seed).stat
    if not os.path.exists(stat):
        return False
    steps = read_stat(stat)[:, 0]
    return bool(len(steps)) and steps[-1] >= config.maxsteps_budget


def train_replication(ini: str, seed: int, folder: str) -> str:
    """Train (or resume, or skip) one replication through the algorithm registry."""
    config = load_config(ini)
    if finished(config, folder, seed):
        return "already trained"
    resume = os.path.exists(config.run_paths(folder, seed).checkpoint)
    result = config.algorithm.implementation().train(config, seed, folder, resume=resume)
    return ("resumed; " if resume else "") + result.line()


def run_experiment(
    experiment: Experiment,
    outdir: str,
    replications: int,
    episodes: int = 5,
    overrides: Mapping[str, str] | None = None,
    smoke: bool = False,
    workers: int = 1,
    echo: Callable[[str], None] = print,
) -> dict[str, analysis.ComparisonReport]:
    """Train, post-evaluate and compare every panel of ``experiment`` in ``outdir``."""
    if replications < 1:
        raise InputError(f"-n {replications}: at least one replication")
    folders = {}
    for condition in experiment.conditions:
        config = condition_config(condition, overrides, SMOKE if smoke else {})
        folder = os.path.join(outdir, condition.name)
        folders[condition.name] = (write_condition_ini(config, folder), folder)
    total = len(folders) * replications
    n = 0
    for name, (ini, folder) in folders.items():
        for seed in range(1, replications + 1):
            n += 1
            echo(f"[{n}/{total}] {name} seed {seed}: {train_replication(ini, seed, folder)}")
    reports = {}
    for panel, conditions in experiment.panels.items():
        names = [c.name for c in conditions]
        csv_path = os.path.join(outdir, f"{experiment.name}_{panel}_posteval.csv")
        analysis.postevaluate(
            [folders[c][1] for c in names], csv_path, episodes, names, echo, workers
        )
        reports[panel] = analysis.compare(
            [folders[c][1] for c in names],
            os.path.join(outdir, f"{experiment.name}_{panel}"),
            labels=names,
            csv_path=csv_path,
            column=experiment.column,
        )
    return reports


def parse_overrides(items: Sequence[str]) -> dict[str, str]:
    out = {}
    for item in items:
        if "=" not in item:
            raise InputError(f"--set {item}: expected KEY=VALUE (or SECTION.KEY=VALUE)")
        k, v = item.split("=", 1)
        out[k.strip()] = v.strip()
    return out
