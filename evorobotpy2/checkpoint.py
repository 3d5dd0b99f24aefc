"""Checkpoints: the settings check every algorithm's checkpoint shares, and OpenAI-ES's
checkpoint file (``checkpointS{seed}.npz``).

A checkpoint stores the ini's settings beside the run's state; a resume under settings
that would change the run is refused, with the list of what differs (``maxmsteps``, to
continue longer, and ``saveeach`` may change). Written atomically, like every output file.

OpenAI-ES's checkpoint holds all of its run's state: the optimiser (center, Adam moments,
generation), the recorder's statistics, best-so-far genotypes and fitnesses, the
normalisation state (vector in use and collected sums), the counters of normalisation
episodes and of non-finite evaluations. The run has no other generator state to keep:
every random number of a generation is drawn from generators seeded by (seed, generation,
...) when needed.
"""

from __future__ import annotations

import io
import json
import os
import zipfile
from typing import Any

import numpy as np

from .errors import CheckpointError
from .files import write_atomic
from .results import STAT_COLUMNS

FORMAT = 2
# Settings a resumed run may change: the budget, how often it saves, where it logs.
MAY_CHANGE = {("ALGO", "maxmsteps"), ("ALGO", "saveeach"), ("EXP", "tensorboard")}


def settings(config: Any) -> dict[str, dict[str, Any]]:
    """The settings a checkpoint must agree with."""
    d = config.as_dict()
    return {
        section: {k: v for k, v in values.items() if (section, k) not in MAY_CHANGE}
        for section, values in d.items()
    }


def folder_ini(config: Any, folder: str) -> str:
    """Where ``config``'s ini goes in run folder ``folder``, which holds the runs of one
    configuration: an ini already there with the same settings (anything but the budget and
    the saving interval equal), else the ini's own name. Refused (:class:`InputError`) when
    an ini there describes other settings. es.py and reproduce.py both ask this."""
    import glob

    from .config import load_config
    from .errors import InputError

    mine = settings(config)
    present = sorted(glob.glob(os.path.join(folder, "*.ini")))
    for other in present:
        if settings(load_config(other)) != mine:
            raise InputError(
                f"{folder} holds the runs of another configuration ({os.path.basename(other)} "
                f"describes other settings than {config.path}): use another -o DIR"
            )
    return present[0] if present else os.path.join(folder, os.path.basename(config.path))


def keep_ini_copy(config: Any, outdir: str) -> str:
    """Leave a copy of the ini beside the runs (replays and the analysis read it there), in
    the one place :func:`folder_ini` allows; return its path."""
    import shutil

    target = folder_ini(config, outdir)
    if not (os.path.exists(target) and os.path.samefile(target, config.path)):
        shutil.copyfile(config.path, target)
    return target


def defaults(config: Any) -> dict[str, dict[str, Any]]:
    """The default of every setting of ``config``'s sections."""
    import dataclasses

    return {
        name: {f.name: f.default for f in dataclasses.fields(section)}
        for name, section in config.sections().items()
    }


def metadata(config: Any, seed: int) -> dict[str, Any]:
    return {"format": FORMAT, "seed": seed, "settings": settings(config)}


def check_metadata(path: str, meta: dict[str, Any], config: Any, seed: int) -> None:
    """Refuse a checkpoint of another format, seed or configuration."""
    if meta.get("format") != FORMAT:
        raise CheckpointError(f"{path}: checkpoint format {meta.get('format')}, expected {FORMAT}")
    if meta.get("seed") != seed:
        raise CheckpointError(f"{path}: written for seed {meta.get('seed')}, not {seed}")
    differences = []
    now, then, default = settings(config), meta["settings"], defaults(config)
    for section in sorted(set(now) | set(then)):
        old, new = then.get(section, {}), now.get(section, {})
        for key in sorted(set(old) | set(new)):
            if key not in old and new.get(key) == default.get(section, {}).get(key):
                continue  # a key added since the checkpoint, at its default: the same run
            if old.get(key) != new.get(key):
                differences.append(
                    f"[{section}] {key}: {old.get(key)!r} in the checkpoint, "
                    f"{new.get(key)!r} in {config.path}"
                )
    if differences:
        raise CheckpointError(
            f"{path}: the ini no longer matches the checkpoint: " + "; ".join(differences)
        )


def recorded(path: str) -> tuple[int, np.ndarray]:
    """The environment steps a checkpoint (OpenAI-ES's ``.npz`` or an RL run's ``.zip``)
    was taken at, and its statS rows so far as a (records, 6) array (the training curve up
    to there), without loading the run."""
    if not os.path.isfile(path):
        raise missing(path)
    try:
        with zipfile.ZipFile(path) as z:
            if "state.json" in z.namelist():  # an RL run's: the recorder's state as JSON
                state = json.loads(z.read("state.json"))["recorder"]
                steps, stat = int(state["steps"]), state["stat"]
            else:
                with np.load(path, allow_pickle=False) as data:
                    steps, stat = int(data["steps"]), data["stat"]
        return steps, np.asarray(stat, dtype=np.float64).reshape(-1, len(STAT_COLUMNS))
    except (OSError, ValueError, KeyError, zipfile.BadZipFile) as exc:
        raise CheckpointError(f"{path}: not a readable checkpoint ({exc})") from exc


def missing(path: str) -> CheckpointError:
    return CheckpointError(f"{path}: no checkpoint to resume from (start without --resume)")


def save_arrays(path: str, config: Any, seed: int, arrays: dict[str, Any]) -> None:
    """An ``.npz`` checkpoint of named arrays (None values are left out)."""
    payload = {"meta": np.array(json.dumps(metadata(config, seed)))}
    for name, value in arrays.items():
        if value is not None:
            payload[name] = np.asarray(value)

    def write(fh):
        buf = io.BytesIO()
        np.savez(buf, **payload)
        fh.write(buf.getvalue())

    write_atomic(path, write)


def load_arrays(path: str, config: Any, seed: int) -> dict[str, np.ndarray]:
    """The arrays of an ``.npz`` checkpoint, after checking that it belongs to this run."""
    if not os.path.isfile(path):
        raise missing(path)
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {name: data[name] for name in data.files}
        meta = json.loads(str(arrays.pop("meta")))
    except (OSError, ValueError, KeyError, zipfile.BadZipFile) as exc:
        raise CheckpointError(f"{path}: not a readable checkpoint ({exc})") from exc
    check_metadata(path, meta, config, seed)
    return arrays
