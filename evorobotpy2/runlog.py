"""Logs for watching a run live: ``progressS{seed}.csv`` beside ``statS{seed}.npy`` (one row
per record: a generation of OpenAI-ES, a post-evaluation of an RL run), and, with a
TensorBoard folder (``--tensorboard DIR`` or ``[EXP] tensorboard = DIR``), the same scalars
as TensorBoard events, one run per condition and seed (``DIR/CONDITION/S{seed}``, the
condition being the run folder's name), so that ``tensorboard --logdir DIR`` shows every
replication of a reproduction side by side while it trains.

Invariants:

- A row is flushed to disk when its record is made; the CSV is the run's own log, not one of
  evorobotpy2's output files, and is not archived.
- A resumed run keeps the rows of the records up to its checkpoint (by generation number:
  the log may begin later than record 1) and appends from there (the file is rewritten
  whole, atomically, once at the resume): no record appears twice. Its
  TensorBoard events after the checkpoint's step are purged in the same way
  (tensorboardX's ``purge_step``).
- The events are written by tensorboardX (the ``tensorboard`` extra), the smallest
  well-kept writer that needs neither torch nor TensorFlow, one event per record holding
  its seven scalars; stable-baselines3's own logger
  (PPO, TD3, SAC) writes its scalars into the same run folder, so that a run's tags are
  side by side. The tags, for every algorithm: ``eval/mean_reward`` (the record's
  post-evaluation, stable-baselines3's EvalCallback's name), ``stat/bestfit``,
  ``stat/bestgfit``, ``stat/bestsam``, ``stat/avgfit``, ``stat/weightsize`` (statS's
  columns), ``time/fps``; the step of every scalar is the run's environment steps.
"""

from __future__ import annotations

import csv
import io
import os
import time
from typing import IO, Any

from .errors import InputError
from .files import RunPaths, write_atomic

FIELDS = (
    "generation",
    "steps",
    "bestfit",
    "bestgfit",
    "bestsam",
    "avg",
    "weightsize",
    "steps_per_s",
    "time",
)


def progress_path(paths: RunPaths) -> str:
    return os.path.join(paths.outdir, f"progressS{paths.seed}.csv")


def tensorboard_run(folder: str, paths: RunPaths) -> str:
    """The TensorBoard run of a replication: ``DIR/CONDITION/S{seed}``."""
    condition = os.path.basename(os.path.abspath(paths.outdir))
    return os.path.join(folder, condition, f"S{paths.seed}")


def check_extra() -> None:
    """Raise :class:`InputError` naming the extra when its writers are not installed."""
    import importlib.util

    gone = [m for m in ("tensorboardX", "tensorboard") if importlib.util.find_spec(m) is None]
    if gone:
        raise InputError(
            f"TensorBoard events need the tensorboard extra ({', '.join(gone)} not installed): "
            "pip install -e '.[tensorboard]'"
        )


def summary_writer(logdir: str, purge_step: int | None = None) -> Any:
    """tensorboardX's event file writer (flushed every few seconds, for watching live);
    with ``purge_step``, the events of a run resumed there hide its older ones from that
    step on (as tensorboardX's SummaryWriter does it)."""
    check_extra()
    from tensorboardX import FileWriter
    from tensorboardX.proto.event_pb2 import Event, SessionLog

    writer = FileWriter(logdir, flush_secs=5)
    if purge_step is not None:
        writer.add_event(Event(step=purge_step, file_version="brain.Event:2"))
        writer.add_event(Event(step=purge_step, session_log=SessionLog(status=SessionLog.START)))
    return writer


def _summary(scalars: dict[str, float]) -> Any:
    """One summary holding every scalar of a record: one event per record, not per tag
    (a SummaryWriter.add_scalar each costs 30 times more)."""
    from tensorboardX.proto.summary_pb2 import Summary

    return Summary(value=[Summary.Value(tag=t, simple_value=v) for t, v in scalars.items()])


class RunLog:
    """The live logs of one replication (opened at its first record)."""

    def __init__(self, paths: RunPaths, tensorboard: str = "") -> None:
        self.paths = paths
        self.tensorboard = tensorboard
        self._csv: IO[str] | None = None
        self._writer: Any = None
        self._resumed_at: tuple[int, int] | None = None  # (records, steps) of a checkpoint
        self._seconds_before = 0.0  # of the run before a resume
        self._start = time.monotonic()

    def resume(self, records: int, steps: int) -> None:
        """The run continues from a checkpoint taken after ``records`` records."""
        self._resumed_at = (records, steps)
        self._start = time.monotonic()

    def _open(self) -> None:
        path = progress_path(self.paths)
        os.makedirs(self.paths.outdir, exist_ok=True)
        purge = None
        if self._resumed_at is not None:
            records, steps = self._resumed_at
            # By generation, not position: a log may begin after record 1 (a checkpoint
            # restored from the archive, which keeps no live log), and the rows after the
            # checkpoint belong to the abandoned continuation.
            kept = [r for r in _read(path) if int(r["generation"]) <= records]
            self._seconds_before = float(kept[-1]["time"]) if kept else 0.0
            _write(path, kept)
            purge = steps + 1
        elif os.path.exists(path):
            _write(path, [])  # a run started anew
        self._csv = open(path, "a", newline="")  # noqa: SIM115 - held for the run
        if os.path.getsize(path) == 0:
            csv.writer(self._csv, lineterminator="\n").writerow(FIELDS)
        if self.tensorboard:
            self._writer = summary_writer(tensorboard_run(self.tensorboard, self.paths), purge)

    def write(
        self,
        *,
        generation: int,
        steps: int,
        stat: tuple[float, float, float, float, float],
        postevaluation: float,
        steps_per_s: float,
    ) -> None:
        """One record: its row (flushed) and its scalars."""
        if self._csv is None:
            self._open()
        seconds = self._seconds_before + time.monotonic() - self._start
        bestfit, bestgfit, bestsam, avg, weightsize = stat
        row = (generation, steps, bestfit, bestgfit, bestsam, avg, weightsize, steps_per_s)
        csv.writer(self._csv, lineterminator="\n").writerow((*row, f"{seconds:.3f}"))
        self._csv.flush()
        if self._writer is not None:
            scalars = {
                "eval/mean_reward": postevaluation,
                "stat/bestfit": bestfit,
                "stat/bestgfit": bestgfit,
                "stat/bestsam": bestsam,
                "stat/avgfit": avg,
                "stat/weightsize": weightsize,
                "time/fps": steps_per_s,
            }
            self._writer.add_summary(_summary(scalars), global_step=steps)

    def close(self) -> None:
        if self._csv is not None:
            self._csv.close()
            self._csv = None
        if self._writer is not None:
            self._writer.close()
            self._writer = None


def _read(path: str) -> list[dict[str, str]]:
    if not os.path.exists(path):
        return []
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


def _write(path: str, rows: list[dict[str, str]]) -> None:
    text = io.StringIO()
    w = csv.DictWriter(text, fieldnames=list(FIELDS), lineterminator="\n")
    w.writeheader()
    w.writerows(rows)
    data = text.getvalue().encode()
    write_atomic(path, lambda fh: fh.write(data))
