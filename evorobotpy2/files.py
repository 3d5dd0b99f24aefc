"""Files written whole or not at all, the lock that keeps two processes from writing one
replication at once, and where one replication's files go (:class:`RunPaths`).

Invariant: every file the project writes goes through :func:`write_atomic` (a temporary
name in the same folder, flushed to disk, renamed over the old one), so a process killed
while saving leaves the previous version whole; the permissions are those a plain ``open``
gives under the process's umask.
"""

from __future__ import annotations

import io
import math
import os
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import IO

import numpy as np

from .formatting import format_duration

# The resolved ini of a run whose settings differ from its ini file (es.py --set): kept in
# the run folder under a name of its own, so that the user's file is never written.
RESOLVED = ".resolved.ini"


def file_mode() -> int:
    """The mode a new file gets from this process's umask (0644 under the usual 022)."""
    mask = os.umask(0)
    os.umask(mask)
    return 0o666 & ~mask


def write_atomic(path: str, write: Callable[[IO[bytes]], None]) -> None:
    """Write ``path`` through ``write(fileobj)`` so that it appears whole or not at all,
    with the permissions a plain ``open`` would give it (not mkstemp's private 0600)."""
    folder = os.path.dirname(os.path.abspath(path))
    fd, tmp = tempfile.mkstemp(prefix="." + os.path.basename(path) + ".", dir=folder)
    try:
        os.fchmod(fd, file_mode())
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise


class FolderLock:
    """An exclusive lock on a name in a folder (``.NAME.lock``), held while a run writes
    there, so that two processes never write the same replication (or pipeline) at once.

    With ``wait`` = 0 (the default) a lock held by another process is an error at once;
    with ``wait`` > 0 seconds the lock is waited for that long, ``echo`` saying so every
    ``every`` seconds, and only then is it an error (the archive's store: another
    reproduction's store holds it for a moment). Where the file system has no locks (some
    network mounts), nothing is locked.
    """

    def __init__(
        self,
        folder: str,
        name: str,
        what: str,
        *,
        wait: float = 0.0,
        echo: Callable[[str], None] | None = None,
        every: float = 10.0,
    ) -> None:
        self.path = os.path.join(folder, f".{name}.lock")
        self.what = what
        self.wait, self.echo, self.every = wait, echo, every
        self._fh: IO[bytes] | None = None

    def __enter__(self) -> FolderLock:
        import fcntl

        from .errors import InputError

        os.makedirs(os.path.dirname(self.path), exist_ok=True)
        fh = open(self.path, "ab")  # noqa: SIM115 - held until __exit__
        start = time.monotonic()
        said = -math.inf
        while True:
            try:
                fcntl.flock(fh.fileno(), fcntl.LOCK_EX | fcntl.LOCK_NB)
                break
            except BlockingIOError as exc:
                waited = time.monotonic() - start
                if waited >= self.wait:
                    fh.close()
                    after = f" after waiting {format_duration(waited)}" if self.wait else ""
                    raise InputError(
                        f"{self.what} is being written by another process right now "
                        f"({self.path} is locked{after}); wait for it, or use another -o DIR"
                    ) from exc
                if self.echo is not None and waited - said >= self.every:
                    said = waited
                    self.echo(
                        f"waiting for {self.what}: another process is writing it "
                        f"({self.path} is locked; waiting up to {format_duration(self.wait)})"
                    )
                time.sleep(min(0.2, self.wait))
            except OSError:
                break  # no locks on this file system
        self._fh = fh
        return self

    def __exit__(self, *exc: object) -> None:
        if self._fh is not None:
            self._fh.close()
            self._fh = None


def save_npy(path: str, array: np.ndarray) -> None:
    write_atomic(path, lambda fh: np.save(fh, np.asarray(array)))


def save_text(path: str, text: str) -> None:
    write_atomic(path, lambda fh: fh.write(text.encode("utf-8")))


def load_npy(path: str) -> np.ndarray:
    with open(path, "rb") as fh:
        return np.load(io.BytesIO(fh.read()), allow_pickle=False)


@dataclass(frozen=True)
class RunPaths:
    """Where the files of one replication go."""

    outdir: str
    seed: int
    agent_suffix: str = ".npy"  # of bestS/bestgS: ".npy" genotypes, ".zip" RL models
    checkpoint_suffix: str = ".npz"

    def _file(self, name: str) -> str:
        return os.path.join(self.outdir, name)

    @property
    def best(self) -> str:
        return self._file(f"bestS{self.seed}{self.agent_suffix}")

    @property
    def bestg(self) -> str:
        return self._file(f"bestgS{self.seed}{self.agent_suffix}")

    @property
    def stat(self) -> str:
        return self._file(f"statS{self.seed}.npy")

    @property
    def fit(self) -> str:
        return self._file(f"S{self.seed}.fit")

    @property
    def checkpoint(self) -> str:
        return self._file(f"checkpointS{self.seed}{self.checkpoint_suffix}")

    @property
    def status(self) -> str:
        return status_path(self.outdir, self.seed)


def status_path(outdir: str, seed: int) -> str:
    return os.path.join(outdir, f".statusS{seed}")
