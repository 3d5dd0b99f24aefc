"""docs/data from the archive: each dataset's CSVs (:mod:`evorobotpy2.report.datasets`),
its pictures, the replications still training, and the measurements made from archived
agents without training (:mod:`evorobotpy2.report.derived`).

:func:`check_roots` runs before anything is written: a root that is not a folder of
condition folders is bad input, and nothing of docs/data changes.
"""

from __future__ import annotations

import contextlib
import os
from collections.abc import Callable, Sequence

import numpy as np

from ..analysis import CSV_FIELDS, LEARNING_FIELDS, learning_rows, read_csv, write_csv
from ..config import load_config
from ..errors import InputError
from ..results import STAT_COLUMNS
from . import controls, derived, draw
from .datasets import DATASETS, Dataset


def check_roots(roots: Sequence[str]) -> None:
    """Each root must be a folder holding condition folders (each with its ini)."""
    for root in roots:
        if not os.path.isdir(root):
            raise InputError(
                f"--collect {root}: no such folder (the archive is docs/runs of a checkout)"
            )
        held = [
            name
            for name in os.listdir(root)
            if os.path.isdir(os.path.join(root, name))
            and any(f.endswith(".ini") for f in os.listdir(os.path.join(root, name)))
        ]
        if not held:
            raise InputError(
                f"--collect {root}: holds no condition folder (a folder with its ini); "
                "the archive is docs/runs of a checkout"
            )


def _finder(roots: Sequence[str]) -> Callable[[str], str | None]:
    def find(name: str) -> str | None:
        hits = [os.path.join(r, name) for r in roots if os.path.isdir(os.path.join(r, name))]
        return hits[0] if hits else None

    return find


def collect(
    roots: Sequence[str],
    data: str,
    figures: str | None = None,
    echo: Callable[[str], None] | None = None,
) -> list[str]:
    """Write docs/data's CSVs from the condition folders under ``roots`` (a dataset none of
    whose conditions is post-evaluated is skipped), and with ``figures`` each dataset's
    pictures there. Returns the files written."""
    check_roots(roots)
    find = _finder(roots)
    os.makedirs(data, exist_ok=True)
    written: list[str] = []
    for name, ds in DATASETS.items():
        found = [(label, f) for label, f in ((lb, find(c)) for lb, c in ds.conditions) if f]
        written += _collect_unfinished(name, ds, found, data, figures)
        folders = [
            (label, f)
            for label, f in found
            if os.path.exists(os.path.join(f, f"posteval_e{ds.episodes}.csv"))
        ]
        if not folders:
            continue
        written += _collect_dataset(name, ds, folders, data, figures)
    written.append(_training(roots, data))
    written += derived.collect(find, data, echo)
    if figures is not None:
        # PPO drawn under the reading the Slime rows read (the control's data is written)
        written += draw.protocol2_figure5(find, figures, controls.chosen(data, "slime"))
    return written


def _rows(folder: str, file: str, label: str, keep: set[int] | None) -> list[dict]:
    return [
        {**r, "condition": label}
        for r in read_csv(os.path.join(folder, file))
        if keep is None or int(r["seed"]) in keep
    ]


def _collect_dataset(
    name: str,
    ds: Dataset,
    folders: Sequence[tuple[str, str]],
    data: str,
    figures: str | None,
) -> list[str]:
    keep = set(ds.seeds) or None
    best: list[dict] = []
    initial: list[dict] = []
    learning: list[dict] = []
    for label, folder in folders:
        rows = _rows(folder, f"posteval_e{ds.episodes}.csv", label, keep)
        best += rows
        if ds.initial:
            init = _rows(folder, f"posteval_init_e{ds.episodes}.csv", label, keep)
            initial += init
            if ds.learning:
                run_seeds = sorted({int(r["seed"]) for r in rows})
                learning += learning_rows(folder, label, run_seeds, rows, init)
    files = {f"{name}_posteval.csv": (best, CSV_FIELDS)}
    if ds.initial:
        files[f"{name}_initial.csv"] = (initial, CSV_FIELDS)
    if ds.learning:
        files[f"{name}_learning.csv"] = (learning, LEARNING_FIELDS)
    written = []
    for file, (rows, fields) in files.items():
        path = os.path.join(data, file)
        write_csv(path, rows, fields)
        written.append(path)
    if figures is not None:
        written += draw.draw(name, ds, folders, best, figures, keep)
        if name.startswith("protocol2_"):
            written += draw.protocol2_figure6(name, ds, best, figures)
    return written


TRAINING = "training.csv"
TRAINING_FIELDS = ("condition", "seed", "steps", "budget")


def _training(roots: Sequence[str], data: str) -> str:
    """``training.csv``: every replication still training in the archives (its kept
    checkpoint's steps), whatever dataset shows its condition."""
    from ..archive import Archive, conditions

    rows = []
    for root in roots:
        archive = Archive(root)
        for condition in conditions(root):
            for seed in archive.unfinished_seeds(condition):
                steps, _ = archive.progress(condition, seed)
                budget = load_config(archive.ini(condition)).maxsteps_budget
                rows.append(
                    {"condition": condition, "seed": seed, "steps": steps, "budget": budget}
                )
    path = os.path.join(data, TRAINING)
    write_csv(path, rows, TRAINING_FIELDS)
    return path


UNFINISHED_FIELDS = ("condition", "seed", "steps", "budget", "episodes", "mean", "training")


def _collect_unfinished(
    name: str,
    ds: Dataset,
    folders: Sequence[tuple[str, str]],
    data: str,
    figures: str | None,
) -> list[str]:
    """``NAME_unfinished.csv`` (and, with ``figures``, its curves so far): per replication
    still training in an archive, the steps its kept checkpoint reached and its best agent
    so far post-evaluated as the finished ones are (:meth:`Archive.evaluate_unfinished`:
    computed once, kept in the archive). A dataset with none has neither file."""
    from ..archive import Archive

    rows, curves = [], {}
    bestgfit = STAT_COLUMNS.index("bestgfit")
    keep = set(ds.seeds)  # a dataset of some seeds shows only their unfinished ones
    for label, folder in folders:
        archive = Archive(os.path.dirname(os.path.abspath(folder)))
        condition = os.path.basename(os.path.abspath(folder))
        for seed in archive.unfinished_seeds(condition):
            if keep and seed not in keep:
                continue
            steps, stat = archive.progress(condition, seed)
            got = archive.evaluate_unfinished(condition, seed, ds.episodes)
            values = [float(r[ds.column]) for r in got]
            config = load_config(archive.ini(condition))
            rows.append(
                {
                    "condition": label,
                    "seed": seed,
                    "steps": steps,
                    "budget": config.maxsteps_budget,
                    "episodes": len(values),
                    "mean": repr(float(np.mean(values))) if values else "",
                    "training": repr(float(stat[-1, bestgfit])) if len(stat) else "",
                }
            )
            if len(stat):
                for column in ds.curves:
                    index = STAT_COLUMNS.index(column)
                    curves.setdefault(column, {}).setdefault(
                        f"{label} (still training)", []
                    ).append((stat[:, 0], stat[:, index]))
    paths = [os.path.join(data, f"{name}_unfinished.csv")]
    pictures = [draw.unfinished_picture(name, column) for column in ds.curves]
    stale = paths + [os.path.join(figures, p) for p in pictures] if figures else paths
    if not rows:
        for path in stale:
            with contextlib.suppress(FileNotFoundError):
                os.remove(path)
        return []
    write_csv(paths[0], rows, UNFINISHED_FIELDS)
    if figures is not None:
        paths += draw.unfinished_curves(name, curves, figures)
    return paths
