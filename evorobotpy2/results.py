"""A run's output files, in evorobotpy2's formats, and the recorder that writes them.

Files of replication ``seed`` in its output folder:

- ``bestS{seed}`` / ``bestgS{seed}`` + the agent's suffix: the best sample so far and the
  best post-evaluated one (``.npy`` evolved genotypes: the genotype, then the
  normalisation vector in use when normalize = 1; ``.zip`` stable-baselines3 models, with
  ``_vecnormalize.pkl`` beside them);
- ``statS{seed}.npy``: flat float64, six values (:data:`STAT_COLUMNS`) per record (a
  generation of OpenAI-ES, a post-evaluation of an RL run);
- ``S{seed}.fit``: a one-line summary, worded as evorobotpy2 words it;
- ``checkpointS{seed}`` (``.npz`` or ``.zip``): everything ``--resume`` needs;
- ``.statusS{seed}`` (hidden): the steps done and the budget, rewritten at every record
  (what a reproduction's progress line reads);
- ``progressS{seed}.csv``: one row per record, flushed as it is made, for watching a run
  live (with TensorBoard events when asked: :mod:`evorobotpy2.runlog`).

Every file is written to a temporary name in the same folder, flushed to disk and renamed
over the old one, so a run killed while saving leaves the previous version whole.

:class:`Recorder` owns the statistics of a run, the two summary files, the progress line,
the step budget and the closing summary; the training loops (OpenAI-ES's generations, the
RL callback) only feed it.
"""

from __future__ import annotations

import math
import os
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from .files import RunPaths, load_npy, save_npy, save_text
from .formatting import format_duration
from .runlog import RunLog

STAT_COLUMNS = ("steps", "bestfit", "bestgfit", "bestsam", "avgfit", "weightsize")


def read_stat(path: str) -> np.ndarray:
    """A ``statS*.npy`` file as a (records, 6) array."""
    flat = np.asarray(load_npy(path), dtype=np.float64).ravel()
    if flat.size % len(STAT_COLUMNS):
        raise ValueError(f"{path}: {flat.size} values is not a multiple of {len(STAT_COLUMNS)}")
    return flat.reshape(-1, len(STAT_COLUMNS))


def write_status(path: str, steps: int, budget: int) -> None:
    """The status file: written to a temporary name and renamed (whole or not at all), not
    flushed to disk (it only reports progress)."""
    tmp = f"{path}.{os.getpid()}.tmp"
    with open(tmp, "w") as fh:
        fh.write(f"{steps} {budget}\n")
    os.replace(tmp, path)


def read_status(path: str) -> tuple[int, int] | None:
    """(steps done, budget) from a status file, None when there is none (yet)."""
    try:
        with open(path) as fh:
            steps, budget = fh.read().split()
        return int(steps), int(budget)
    except (OSError, ValueError):
        return None


def fit_line(
    seed: int,
    progress: float,
    gen: int,
    steps: int,
    bestfit: float,
    bestgfit: float,
    bestsam: float,
    avgfit: float,
    weightsize: float,
) -> str:
    """The summary line of ``S{seed}.fit``, worded as evorobotpy2 words it."""
    return (
        f"Seed {seed} ({progress:.1f}%) gen {gen} msteps {steps // 1000000} "
        f"bestfit {bestfit:.2f} bestgfit {bestgfit:.2f} bestsam {bestsam:.2f} "
        f"avgfit {avgfit:.2f} paramsize {weightsize:.2f} \n"
    )


@dataclass(frozen=True)
class Improved:
    """What a record improved: the trainer saves bestS / bestgS when they did."""

    best: bool
    bestg: bool


@dataclass(frozen=True)
class RunResult:
    """How one replication went, for the closing line and for callers."""

    seed: int
    steps: int  # environment steps of the whole run (a resumed run included)
    steps_here: int  # steps done by this process (a resumed run counts anew)
    seconds: float
    outside_share: float | None = None  # share of generation time outside evaluation
    paused_at: str | None = None  # where a run stopped short of its budget ("N steps of M")

    def line(self) -> str:
        minutes, seconds = divmod(int(self.seconds), 60)
        rate = self.steps_here / self.seconds if self.seconds > 0 else 0.0
        text = f"Simulation time: {minutes}m{seconds}s, {rate:.0f} steps/s"
        if self.outside_share is not None:
            text += f", {self.outside_share * 100:.2f}% of generation time outside evaluation"
        return text


class Recorder:
    """The statistics, summary files, progress line and step budget of one replication.

    ``record`` appends one row to ``statS`` (see :data:`STAT_COLUMNS`): ``sample_fitness``
    updates ``bestfit`` (the best sample of a generation, or an RL run's mean training
    return), ``postevaluation`` updates ``bestgfit``; the row's ``bestsam`` is given.
    """

    def __init__(
        self,
        paths: RunPaths,
        maxsteps: int,
        progress: Callable[[str], None] | None = None,
        tensorboard: str = "",
    ) -> None:
        self.paths = paths
        self.log = RunLog(paths, tensorboard)  # progressS{seed}.csv, TensorBoard events
        self.maxsteps = maxsteps
        self.progress = progress
        self.steps = 0
        self.records = 0
        self.bestfit = -math.inf
        self.bestgfit = -math.inf
        self.last = (math.nan, math.nan, math.nan)  # bestsam, avgfit, weightsize
        self.stat: list[float] = []
        self.nonfinite = 0
        self._start = time.monotonic()
        self._steps_at_start = 0

    @property
    def finished(self) -> bool:
        return self.steps >= self.maxsteps

    def add_steps(self, steps: int) -> None:
        self.steps += int(steps)

    def record(
        self,
        *,
        sample_fitness: float,
        postevaluation: float,
        bestsam: float,
        avgfit: float,
        weightsize: float,
        steps: int | None = None,
    ) -> Improved:
        if steps is not None:
            self.steps = int(steps)
        improved = Improved(sample_fitness > self.bestfit, postevaluation > self.bestgfit)
        if improved.best:
            self.bestfit = float(sample_fitness)
        if improved.bestg:
            self.bestgfit = float(postevaluation)
        self.records += 1
        self.last = (float(bestsam), float(avgfit), float(weightsize))
        self.stat.extend([self.steps, self.bestfit, self.bestgfit, *self.last])
        os.makedirs(self.paths.outdir, exist_ok=True)
        write_status(self.paths.status, self.steps, self.maxsteps)
        self.log.write(
            generation=self.records,
            steps=self.steps,
            stat=(self.bestfit, self.bestgfit, *self.last),
            postevaluation=float(postevaluation),
            steps_per_s=self.rate(),
        )
        if self.progress is not None:
            self.progress(self.line())
        return improved

    def measure_rate_from(self, steps: int) -> None:
        """Count the steps/s from ``steps`` and now (an RL checkpoint is taken between
        records: its model has trained past the last record's steps)."""
        self._start = time.monotonic()
        self._steps_at_start = steps

    def rate(self) -> float:
        """Environment steps per second of this process's part of the run."""
        elapsed = time.monotonic() - self._start
        here = self.steps - self._steps_at_start
        return here / elapsed if elapsed > 0 else 0.0

    def close(self) -> None:
        """Close the run's live logs (at the end of a run)."""
        self.log.close()

    def line(self) -> str:
        """The progress line, the same for every algorithm."""
        rate = self.rate()
        left = (self.maxsteps - self.steps) / rate if rate > 0 else math.inf
        bestsam, avgfit, weightsize = self.last
        text = (
            # The last generation may overshoot the budget: the line says 100% then.
            f"Seed {self.paths.seed} ({min(self.steps / self.maxsteps, 1.0) * 100:.1f}%) "
            f"gen {self.records} msteps {self.steps // 1000000} "
            f"bestfit {self.bestfit:.2f} bestgfit {self.bestgfit:.2f} bestsam {bestsam:.2f} "
            f"avg {avgfit:.2f} weightsize {weightsize:.2f} "
            f"steps/s {rate:.0f} left {format_duration(max(left, 0.0))}"
        )
        if self.nonfinite:
            text += f" nonfinite {self.nonfinite}"
        return text

    def save(self) -> None:
        """Write ``statS`` and ``S.fit`` (each atomically)."""
        os.makedirs(self.paths.outdir, exist_ok=True)
        save_npy(self.paths.stat, np.array(self.stat, dtype=np.float64))
        save_text(
            self.paths.fit,
            fit_line(
                self.paths.seed,
                self.steps / float(self.maxsteps) * 100,
                self.records,
                self.steps,
                self.bestfit,
                self.bestgfit,
                *self.last,
            ),
        )

    def result(self, outside_share: float | None = None) -> RunResult:
        return RunResult(
            seed=self.paths.seed,
            steps=self.steps,
            steps_here=self.steps - self._steps_at_start,
            seconds=time.monotonic() - self._start,
            outside_share=outside_share,
            paused_at=(
                f"{self.steps} steps of {self.maxsteps}" if self.steps < self.maxsteps else None
            ),
        )

    # Checkpoints: the recorder's part of a run's state.
    def state(self) -> dict[str, Any]:
        return {
            "steps": self.steps,
            "records": self.records,
            "bestfit": self.bestfit,
            "bestgfit": self.bestgfit,
            "last": np.array(self.last, dtype=np.float64),
            "stat": np.array(self.stat, dtype=np.float64),
            "nonfinite": self.nonfinite,
        }

    def load_state(self, state: dict[str, Any]) -> None:
        self.steps = int(state["steps"])
        self.records = int(state["records"])
        self.bestfit = float(state["bestfit"])
        self.bestgfit = float(state["bestgfit"])
        self.last = tuple(float(x) for x in np.asarray(state["last"]))  # type: ignore[assignment]
        self.stat = np.asarray(state["stat"], dtype=np.float64).tolist()
        self.nonfinite = int(state["nonfinite"])
        self._start = time.monotonic()
        self._steps_at_start = self.steps
        self.log.resume(self.records, self.steps)
