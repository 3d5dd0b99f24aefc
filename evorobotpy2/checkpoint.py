"""Checkpoints of an OpenAI-ES run: ``checkpointS{seed}.npz`` beside the output files.

A checkpoint holds all the run's state: the optimiser (center, Adam moments, generation),
steps, best-so-far genotypes and fitnesses, the statistics so far, the normalisation state
(vector in use and collected sums), the counters of normalisation episodes and of
non-finite evaluations. The run has no other generator state to keep: every random number
of a generation is drawn from generators seeded by (seed, generation, ...) when needed.
The ini's settings are stored too, and a resume under settings that would change the run
is refused. Written atomically, like every output file.
"""

from __future__ import annotations

import io
import json
import os
import zipfile
from typing import Any

import numpy as np

from .config import Config
from .errors import CheckpointError
from .results import write_atomic

FORMAT = 1
# Settings a resumed run may change: the budget and how often it saves.
MAY_CHANGE = {("ALGO", "maxmsteps"), ("ALGO", "saveeach")}


def checkpoint_path(outdir: str, seed: int) -> str:
    return os.path.join(outdir, f"checkpointS{seed}.npz")


def settings(config: Config) -> dict[str, dict[str, Any]]:
    d = config.as_dict()
    return {
        section: {k: v for k, v in values.items() if (section, k) not in MAY_CHANGE}
        for section, values in d.items()
    }


def save_checkpoint(path: str, config: Config, seed: int, arrays: dict[str, Any]) -> None:
    meta = {"format": FORMAT, "seed": seed, "settings": settings(config)}
    payload = {"meta": np.array(json.dumps(meta))}
    for key, value in arrays.items():
        if value is None:
            continue
        payload[key] = np.asarray(value)

    def write(fh):
        buf = io.BytesIO()
        np.savez(buf, **payload)
        fh.write(buf.getvalue())

    write_atomic(path, write)


def load_checkpoint(path: str, config: Config, seed: int) -> dict[str, np.ndarray]:
    """The arrays of a checkpoint, after checking that it belongs to this run."""
    if not os.path.isfile(path):
        raise CheckpointError(f"{path}: no checkpoint to resume from (start without --resume)")
    try:
        with np.load(path, allow_pickle=False) as data:
            arrays = {key: data[key] for key in data.files}
        meta = json.loads(str(arrays.pop("meta")))
    except (OSError, ValueError, KeyError, zipfile.BadZipFile) as exc:
        raise CheckpointError(f"{path}: not a readable checkpoint ({exc})") from None
    if meta.get("format") != FORMAT:
        raise CheckpointError(f"{path}: checkpoint format {meta.get('format')}, expected {FORMAT}")
    if meta.get("seed") != seed:
        raise CheckpointError(f"{path}: written for seed {meta.get('seed')}, not {seed}")
    differences = []
    now = settings(config)
    then = meta["settings"]
    for section in sorted(set(now) | set(then)):
        old, new = then.get(section, {}), now.get(section, {})
        for key in sorted(set(old) | set(new)):
            if old.get(key) != new.get(key):
                differences.append(
                    f"[{section}] {key}: {old.get(key)!r} in the checkpoint, "
                    f"{new.get(key)!r} in {config.path}"
                )
    if differences:
        raise CheckpointError(
            f"{path}: the ini no longer matches the checkpoint: " + "; ".join(differences)
        )
    return arrays
