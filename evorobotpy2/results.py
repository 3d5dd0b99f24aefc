"""Output files, written atomically in evorobotpy2's formats.

- ``bestS{seed}.npy``: the best sample so far (genotype, then the normalisation vector in use
  when it was found, when normalize = 1);
- ``bestgS{seed}.npy``: the same for the best post-evaluated sample;
- ``statS{seed}.npy``: flat float64, six values per generation: steps, bestfit, bestgfit,
  bestsam, avgfit, weightsize;
- ``S{seed}.fit``: a one-line summary.

Each file is written to a temporary name in the same folder, flushed to disk and renamed
over the old one, so a run killed while saving leaves the previous version whole.
"""

from __future__ import annotations

import io
import os
import tempfile
from collections.abc import Callable
from typing import IO

import numpy as np

STAT_COLUMNS = ("steps", "bestfit", "bestgfit", "bestsam", "avgfit", "weightsize")


def write_atomic(path: str, write: Callable[[IO[bytes]], None]) -> None:
    """Write ``path`` through ``write(fileobj)`` so that it appears whole or not at all."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", dir=folder)
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


def save_npy(path: str, array: np.ndarray) -> None:
    write_atomic(path, lambda fh: np.save(fh, np.asarray(array)))


def save_text(path: str, text: str) -> None:
    write_atomic(path, lambda fh: fh.write(text.encode("utf-8")))


def load_npy(path: str) -> np.ndarray:
    with open(path, "rb") as fh:
        return np.load(io.BytesIO(fh.read()), allow_pickle=False)


def run_paths(outdir: str, seed: int) -> dict[str, str]:
    return {
        "best": os.path.join(outdir, f"bestS{seed}.npy"),
        "bestg": os.path.join(outdir, f"bestgS{seed}.npy"),
        "stat": os.path.join(outdir, f"statS{seed}.npy"),
        "fit": os.path.join(outdir, f"S{seed}.fit"),
    }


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


def read_stat(path: str) -> np.ndarray:
    """A ``statS*.npy`` file as a (generations, 6) array."""
    flat = np.asarray(load_npy(path), dtype=np.float64).ravel()
    if flat.size % len(STAT_COLUMNS):
        raise ValueError(f"{path}: {flat.size} values is not a multiple of {len(STAT_COLUMNS)}")
    return flat.reshape(-1, len(STAT_COLUMNS))
