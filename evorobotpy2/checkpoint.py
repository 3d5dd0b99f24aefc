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
from .files import RESOLVED, write_atomic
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


# Files that say a folder holds runs (an ini alone is not a run).
RUN_FILES = ("statS*.npy", "S*.fit", "checkpointS*", "bestgS*", "S*G*.npy")


def resolved_name(source: str) -> str:
    """The resolved ini's file name for the ini file ``source``."""
    name = os.path.basename(source)
    stem = name[: -len(".ini")] if name.endswith(".ini") else name
    return stem + RESOLVED


def holds_runs(folder: str) -> bool:
    import glob

    return any(glob.glob(os.path.join(folder, pattern)) for pattern in RUN_FILES)


def setting_differences(mine: Any, theirs: Any, here: str, there: str) -> list[str]:
    """The settings of ``mine`` and ``theirs`` (two configs) that differ, each as
    "[SECTION] key: VALUE in HERE, VALUE in THERE"."""
    a, b = settings(mine), settings(theirs)
    out = []
    for section in sorted(set(a) | set(b)):
        x, y = a.get(section, {}), b.get(section, {})
        for key in sorted(set(x) | set(y)):
            if x.get(key) != y.get(key):
                out.append(
                    f"[{section}] {key}: {x.get(key)!r} in {here}, {y.get(key)!r} in {there}"
                )
    return out


def _same_file(a: str, b: str) -> bool:
    return os.path.exists(a) and os.path.exists(b) and os.path.samefile(a, b)


def folder_ini(config: Any, folder: str, *, resolved: bool = False, what: str = "") -> str:
    """Where ``config``'s ini goes in run folder ``folder``, which holds the runs of one
    configuration. With ``resolved`` (``config`` is its ini file with overrides: es.py
    --set) the resolved ini, :func:`resolved_name`, never the user's file; otherwise an ini
    already there with the same settings (the ini file itself when it is in the folder),
    else a copy under the ini's own name.

    The inis that describe the runs there: its resolved ini when it has one (the rule let
    no run of other settings beside it); else, when it holds runs (:data:`RUN_FILES`),
    every ini; else every ini but ``config``'s own file. Refused (:class:`InputError`,
    naming both files and the settings that differ) when one of them has other settings
    (anything but the budget and the saving interval). ``what`` names the run's settings
    in that message (default: the ini's path). es.py and reproduce.py both ask this."""
    import glob

    from .config import load_config
    from .errors import InputError

    present = sorted(glob.glob(os.path.join(folder, "*.ini")))
    kept = [p for p in present if p.endswith(RESOLVED)]
    own = [p for p in present if _same_file(p, config.path)]
    if kept:
        describing = kept
    elif holds_runs(folder):
        describing = present
    else:
        describing = [p for p in present if p not in own]
    here = what or config.path
    for other in describing:
        theirs = load_config(other)
        if settings(theirs) != settings(config):
            differ = setting_differences(config, theirs, here, os.path.basename(other))
            raise InputError(
                f"{folder} holds the runs of another configuration: {os.path.basename(other)} "
                f"there describes other settings than {here} ({'; '.join(differ)}); use "
                "another -o DIR"
            )
    if resolved:
        target = os.path.join(folder, resolved_name(config.path))
        if _same_file(target, config.path):
            raise InputError(
                f"{config.path}: its name ends in {RESOLVED}, the name of the resolved ini "
                "es.py --set writes beside the runs; rename it"
            )
        return target
    equal = own + describing  # every one of them has the run's settings
    return equal[0] if equal else os.path.join(folder, os.path.basename(config.path))


def keep_ini_copy(config: Any, outdir: str) -> str:
    """Leave a copy of the ini beside the runs (replays and the analysis read it there), in
    the one place :func:`folder_ini` allows; return its path. The ini file itself is never
    written, nor a resolved ini (:data:`RESOLVED`) replaced by a plain copy."""
    import shutil

    target = folder_ini(config, outdir)
    if _same_file(target, config.path) or target.endswith(RESOLVED):
        return target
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
