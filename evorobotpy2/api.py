"""The Python API, for notebooks and scripts: what es.py, postevaluate.py and compare.py do,
as functions (re-exported by the package: ``import evorobotpy2 as er; er.train(...)``).

Every function takes paths as strings or ``os.PathLike``; errors are the library's
(:mod:`evorobotpy2.errors`), never an exit. Importing this module loads no training code: each
function imports what it needs when called.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Mapping, Sequence
from typing import TYPE_CHECKING

from .errors import InputError

if TYPE_CHECKING:
    from .agents import Agent
    from .analysis import ComparisonReport, PostEvaluation
    from .config import Config
    from .replaying import ReplayResult
    from .results import RunResult

PathLike = str | os.PathLike


def load_config(path: PathLike, overrides: Mapping[str, str] | None = None) -> Config:
    """An ini file, converted and validated (``overrides``: ini keys as strings, e.g.
    ``{"maxmsteps": "0.05", "POLICY.episodes": "2"}``)."""
    from .config import load_config as load

    return load(os.fspath(path), overrides)


def _config(config: Config | PathLike) -> Config:
    return load_config(config) if isinstance(config, (str, os.PathLike)) else config


def train(
    config: Config | PathLike,
    seed: int = 1,
    outdir: PathLike = ".",
    *,
    workers: int = 1,
    resume: bool = False,
    progress: Callable[[str], None] | None = None,
    pause_at: int | None = None,
) -> RunResult:
    """Train one replication as ``es.py -f INI -s SEED -o OUTDIR -w WORKERS`` does: the same
    files (bestS, bestgS, statS, S.fit, the checkpoint, a copy of the ini). ``progress``
    gets the progress line of every generation (or post-evaluation of an RL run);
    ``resume`` continues from the folder's checkpoint; ``pause_at`` stops at about that
    many steps, with a checkpoint to resume from (es.py --pause-at). With ``workers > 1``,
    OpenAI-ES runs under MPI as es.py does (a child ``mpiexec``), RL runs its environments
    in processes."""
    from .algorithms import Helper
    from .checkpoint import keep_ini_copy, recorded
    from .results import RunResult

    config = _config(config)
    outdir = os.fspath(outdir)
    if seed < 0:
        raise InputError(f"seed {seed}: must be >= 0")
    os.makedirs(outdir, exist_ok=True)
    keep_ini_copy(config, outdir)
    argv = ["-f", config.path, "-s", str(seed), "-o", outdir, "-w", str(workers)]
    argv += ["--resume"] if resume else []
    argv += ["--pause-at", f"{pause_at / 1e6:g}"] if pause_at is not None else []
    implementation = config.algorithm.implementation()
    with implementation.workers(config, workers, argv) as role:
        if isinstance(role, Helper):  # other processes trained: report from the files
            steps, _ = recorded(config.run_paths(outdir, seed).checkpoint)
            return RunResult(seed=seed, steps=steps, steps_here=steps, seconds=0.0)
        return implementation.train(
            config,
            seed,
            outdir,
            workers=role.workers,
            progress=progress,
            resume=resume,
            pause_at=pause_at,
        )


def load_agent(path: PathLike, config: Config | PathLike | None = None) -> Agent:
    """A saved agent (``bestgS1.npy``, ``bestgS1.zip``), with the ini it was trained with
    (default: the one beside the file). ``agent.episode(seed)`` plays one evaluation
    episode; ``agent.close()`` frees its environment."""
    from .agents import ini_beside
    from .agents import load_agent as load

    path = os.fspath(path)
    return load(_config(config if config is not None else ini_beside(path)), path)


def replay(
    path: PathLike,
    config: Config | PathLike | None = None,
    *,
    seed: int = 1,
    episodes: int | None = None,
    echo: Callable[[str], None] | None = None,
) -> ReplayResult:
    """Replay a saved agent as ``es.py -t FILE -s SEED`` does (the first episode seeded with
    ``seed + 100000``, the next ones continuing; ``episodes`` default: the ini's
    ``pepisodes``); ``echo`` gets es.py's ``Trial ...`` lines."""
    from .agents import ini_beside
    from .replaying import replay as run

    path = os.fspath(path)
    chosen = _config(config if config is not None else ini_beside(path))
    return run(chosen, seed, path, episodes=episodes, echo=echo)


def postevaluate(
    folders: Sequence[PathLike],
    out_csv: PathLike = "posteval.csv",
    episodes: int = 5,
    *,
    labels: Sequence[str] | None = None,
    workers: int = 1,
    progress: Callable[[str], None] | None = None,
) -> PostEvaluation:
    """Evaluate the best agent of every replication of each run folder (one folder per
    condition) for ``episodes`` episodes, as postevaluate.py does; rows already in
    ``out_csv`` are kept. ``.rows`` holds every row (condition, seed, episode, fitness,
    steps, distance)."""
    from . import analysis

    if episodes < 1:
        raise InputError(f"episodes {episodes}: at least one")
    return analysis.postevaluate(
        [os.fspath(f) for f in folders], os.fspath(out_csv), episodes, labels, progress, workers
    )


def compare(
    folders: Sequence[PathLike],
    prefix: PathLike = "compare",
    *,
    labels: Sequence[str] | None = None,
    csv_path: PathLike | None = None,
    column: str = "distance",
    curve: str = "bestgfit",
) -> ComparisonReport:
    """Training curves (mean and 90% bootstrap interval over replications) of each folder,
    and with a post-evaluation CSV the boxplots of ``column`` and the pairwise rank-sum
    tests, as compare.py does; ``.summary`` and ``.tests`` hold the tables."""
    from . import analysis

    return analysis.compare(
        [os.fspath(f) for f in folders],
        os.fspath(prefix),
        labels=labels,
        csv_path=os.fspath(csv_path) if csv_path is not None else None,
        column=column,
        curve=curve,
    )


__all__ = ["load_config", "train", "load_agent", "replay", "postevaluate", "compare"]
