"""The study's archive: every finished replication of the study's conditions, kept in the
repository (``docs/runs``) so that none is trained twice, on any machine, and anyone can
replay, film or audit the agent behind a number of docs/results.md.

``ROOT/CONDITION/`` is a run folder without the training's working files:

- ``CONDITION.ini``: the condition's full ini as it ran (every key written out);
- per replication ``seed``: ``bestgS{seed}`` and ``bestS{seed}`` (``.npy`` genotypes, or
  ``.zip`` models with their ``_vecnormalize.pkl``), ``statS{seed}.npy``, ``S{seed}.fit``,
  and, for OpenAI-ES, ``initS{seed}.npy`` (the network before training);
  ``provenanceS{seed}.json`` (:mod:`evorobotpy2.provenance`: the code's commit, the
  machine, the packages' versions and the throughput of the run that finished it; metadata
  that no number is computed from; replications stored before it have none);
- ``posteval_e{K}.csv`` (and ``posteval_init_e{K}.csv``): the post-evaluation rows of its
  agents (of its initial networks), K episodes each, sorted by seed and episode, exactly as
  the pipeline computes them (:func:`evorobotpy2.analysis.postevaluate`);
  ``posteval_at{X}M_e{K}.csv``: those of its milestone agents (``[ALGO] milestones``: the
  best agent so far at X million steps, ``bestgS{seed}_at{X}M``), where it has them.

Invariants:

- A folder holds the replications of one configuration, its ini's: storing or reading a
  condition whose settings differ in anything but ``saveeach`` is refused
  (:class:`InputError`, with the differences).
- A replication is held when its ``statS`` has spent the ini's budget. ``statS`` is stored
  last, after the agents and their post-evaluation rows, so a replication held is whole;
  a store interrupted before it leaves the replication not held, and the next store
  redoes it.
- Only finished replications' small files: no checkpoints, logs, status or lock files but
  the folder's own ``.archive.lock``; an agent file over :data:`MAX_AGENT_BYTES` is left
  out (its post-evaluation rows are kept; :func:`verify` says it cannot replay it).
- The one exception, so that a long replication survives the machine that runs it:
  ``unfinished/S{seed}/`` holds an unfinished replication's latest checkpoint and the best
  agent so far (:meth:`Archive.keep_unfinished`), from which a run on another machine
  resumes (:meth:`Archive.restore_unfinished`); storing the finished replication removes
  it. Beside them, ``posteval_e{K}.csv`` are the rows of that best agent
  (:meth:`Archive.evaluate_unfinished`, for a page that reports a replication still
  training): keeping a different best agent removes them.
- Every file is written atomically; what a held replication's files say never changes
  (a post-evaluation over another number of episodes adds a file).
"""

from __future__ import annotations

import contextlib
import glob
import os
import random
import re
import shutil
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from . import provenance
from .checkpoint import recorded
from .config import Config, load_config
from .errors import EvorobotError, InputError
from .files import FolderLock, save_text, write_atomic
from .launch import PACKAGE_PARENT
from .results import read_stat
from .runlog import progress_path

# A replication's agent files larger than this are not archived (RL models of large
# networks, Atari's convolutional genotypes): the archive stays a few MB per condition.
MAX_AGENT_BYTES = 2 * 1024 * 1024

# Settings that do not change what a run computes (milestones only keeps copies of the
# best agent so far beside it).
IGNORED = {("ALGO", "saveeach"), ("EXP", "tensorboard"), ("ALGO", "milestones")}

# How long a store waits for another process's store into the same condition (a few
# seconds at most: copying a replication's files) before it gives up, finished run intact.
STORE_WAIT_SECONDS = 600.0

POSTEVAL = "posteval_e{}.csv"
LEFT_OUT = "left_out.txt"  # the agent files not archived for their size, one per line
POSTEVAL_INIT = "posteval_init_e{}.csv"
# The rows of a milestone agent (``[ALGO] milestones``: ``bestgS{seed}_at{X}M``), by tag.
POSTEVAL_MILESTONE = "posteval_{}_e{}.csv"
MILESTONE_TAG = re.compile(r"at\d+(?:\.\d+)?M")
PROVENANCE = "provenanceS{}.json"


def checkout_root() -> str | None:
    """The archive of the checkout this package runs from (``docs/runs`` beside the
    package), or None when there is none (an installed wheel)."""
    from .launch import PACKAGE_PARENT

    root = os.path.join(PACKAGE_PARENT, "docs", "runs")
    return root if os.path.isdir(root) else None


def differences(config: Config, other: Config) -> list[str]:
    """The settings in which two configurations differ (``saveeach`` aside), as
    ``[SECTION] key: A vs B``."""
    mine, theirs = config.as_dict(), other.as_dict()
    out = []
    for section in mine:
        for key, value in mine[section].items():
            if (section, key) in IGNORED:
                continue
            if theirs.get(section, {}).get(key) != value:
                out.append(f"[{section}] {key}: {value!r} vs {theirs[section].get(key)!r}")
    return out


def left_out(folder: str) -> set[str]:
    """The names of the agent files left out of an archive folder for their size."""
    path = os.path.join(folder, LEFT_OUT)
    if not os.path.exists(path):
        return set()
    with open(path) as fh:
        return {line.strip() for line in fh if line.strip()}


def _same(a: str, b: str) -> bool:
    with open(a, "rb") as fa, open(b, "rb") as fb:
        return fa.read() == fb.read()


def _same_file(a: str, b: str) -> bool:
    """Both exist with the same bytes."""
    return os.path.exists(a) and os.path.exists(b) and _same(a, b)


def _copy(source: str, target: str) -> None:
    with open(source, "rb") as fh:
        data = fh.read()
    write_atomic(target, lambda out: out.write(data))


def milestone_agents(folder: str, seed: int, agent_suffix: str) -> dict[str, str]:
    """Replication ``seed``'s milestone agents in ``folder``: tag (``at3M``) -> path."""
    out = {}
    stem = os.path.join(folder, glob.escape(f"bestgS{seed}_"))
    for path in sorted(glob.glob(stem + "*" + agent_suffix)):
        tag = os.path.basename(path)[len(f"bestgS{seed}_") : -len(agent_suffix)]
        if MILESTONE_TAG.fullmatch(tag):
            out[tag] = path
    return out


def replication_files(folder: str, seed: int, agent_suffix: str) -> list[str]:
    """The names of replication ``seed``'s files in a run folder that the archive keeps,
    ``statS`` last (the agents with the files beside them, the summary, the initial
    network, the statistics)."""
    names = []
    for prefix in ("bestgS", "bestS", "initS"):
        stem = f"{prefix}{seed}"
        names.append(stem + agent_suffix)
        beside = glob.glob(os.path.join(folder, glob.escape(stem) + "_*"))
        names += sorted(os.path.basename(p) for p in beside)
    names += [f"S{seed}.fit", f"statS{seed}.npy"]
    return names


@dataclass(frozen=True)
class Archive:
    """The archive under ``root``: one folder per condition."""

    root: str

    def folder(self, condition: str) -> str:
        return os.path.join(self.root, condition)

    def ini(self, condition: str) -> str | None:
        """The condition's ini in the archive, None when it holds no folder for it."""
        inis = sorted(glob.glob(os.path.join(self.folder(condition), "*.ini")))
        if len(inis) > 1:
            raise InputError(
                f"{self.folder(condition)}: {len(inis)} .ini files; an archive folder holds "
                "the replications of one configuration"
            )
        return inis[0] if inis else None

    def check(self, config: Config, condition: str) -> None:
        """Refuse ``config`` for ``condition`` when the archive's folder holds runs of
        other settings."""
        path = self.ini(condition)
        if path is None:
            return
        diff = differences(config, load_config(path))
        if diff:
            raise InputError(
                f"the archive's {condition} ({path}) holds replications of other settings "
                f"than {config.path} ({'; '.join(diff)}): give another --archive DIR, or "
                "--archive none"
            )

    def holds(self, config: Config, condition: str, seed: int) -> bool:
        """Whether replication ``seed`` of ``condition`` is in the archive, finished."""
        stat = config.run_paths(self.folder(condition), seed).stat
        if not os.path.exists(stat):
            return False
        steps = read_stat(stat)[:, 0]
        return bool(len(steps)) and steps[-1] >= config.maxsteps_budget

    def seeds(self, condition: str) -> list[int]:
        """The seeds with a statS file in the condition's folder (held or being stored)."""
        stats = glob.glob(os.path.join(self.folder(condition), "statS*.npy"))
        found = (re.fullmatch(r"statS(\d+)\.npy", os.path.basename(p)) for p in stats)
        return sorted(int(m.group(1)) for m in found if m)

    def unfinished(self, condition: str, seed: int) -> str:
        """Where an unfinished replication's checkpoint is kept."""
        return os.path.join(self.folder(condition), "unfinished", f"S{seed}")

    def keep_unfinished(self, config: Config, condition: str, run_folder: str, seed: int) -> bool:
        """Keep the latest checkpoint of unfinished replication ``seed`` of ``run_folder``
        and its best agent so far (False: no checkpoint yet, one taken before any step
        with no agent yet, or the one kept is the latest)."""
        source = config.run_paths(run_folder, seed).checkpoint
        if not os.path.exists(source) or self.holds(config, condition, seed):
            return False
        agent = replication_files(run_folder, seed, config.algorithm.agent_suffix)[0]
        if not os.path.exists(os.path.join(run_folder, agent)) and recorded(source)[0] == 0:
            return False  # nothing to carry: a fresh start gets as far
        self.check(config, condition)
        kept = os.path.join(self.unfinished(condition, seed), os.path.basename(source))
        if _same_file(source, kept):
            return False
        os.makedirs(os.path.dirname(kept), exist_ok=True)
        if self.ini(condition) is None:
            self._write_ini(config, condition, run_folder)
        here = os.path.dirname(kept)
        best = [agent] + [n for n in os.listdir(run_folder) if n.startswith(f"bestgS{seed}_")]
        if not _same_file(os.path.join(run_folder, agent), os.path.join(here, agent)):
            for stale in glob.glob(os.path.join(here, POSTEVAL.format("*"))):
                os.remove(stale)  # rows of the best agent kept before this one
        for name in best:  # the checkpoint last: it says what the agents belong to
            if os.path.exists(os.path.join(run_folder, name)):
                _copy(os.path.join(run_folder, name), os.path.join(here, name))
        _copy(source, kept)
        return True

    def unfinished_seeds(self, condition: str) -> list[int]:
        """The seeds of ``condition`` whose unfinished checkpoint the archive keeps."""
        kept = glob.glob(os.path.join(self.folder(condition), "unfinished", "S*", "checkpointS*"))
        found = (re.fullmatch(r"checkpointS(\d+)\.\w+", os.path.basename(p)) for p in kept)
        return sorted(int(m.group(1)) for m in found if m)

    def _kept_checkpoint(self, condition: str, seed: int) -> str:
        kept = glob.glob(os.path.join(self.unfinished(condition, seed), f"checkpointS{seed}.*"))
        if not kept:
            raise InputError(f"{self.unfinished(condition, seed)}: no checkpoint kept")
        return kept[0]

    def unfinished_agent(self, condition: str, seed: int) -> str:
        """Where unfinished replication ``seed``'s best agent so far is kept."""
        suffix = load_config(self.ini(condition)).algorithm.agent_suffix
        return os.path.join(self.unfinished(condition, seed), f"bestgS{seed}{suffix}")

    def progress(self, condition: str, seed: int) -> tuple[int, np.ndarray]:
        """Unfinished replication ``seed``'s steps so far and its statS rows so far, as its
        kept checkpoint holds them (what a resume continues from)."""
        return recorded(self._kept_checkpoint(condition, seed))

    def evaluate_unfinished(self, condition: str, seed: int, episodes: int) -> list[dict]:
        """The post-evaluation rows (``episodes`` episodes, the pipeline's seeds) of
        unfinished replication ``seed``'s best agent so far: computed once, kept beside it
        as ``unfinished/S{seed}/posteval_e{K}.csv`` until a better agent replaces it; none
        before its first post-evaluation during training made one."""
        from .analysis import CSV_FIELDS, read_csv, write_csv

        here = self.unfinished(condition, seed)
        csv_path = os.path.join(here, POSTEVAL.format(episodes))
        if not os.path.exists(csv_path):
            agent = self.unfinished_agent(condition, seed)
            if not os.path.exists(agent):
                return []
            rows = evaluate(condition, self.ini(condition), agent, episodes)
            write_csv(csv_path, rows, CSV_FIELDS)
        return read_csv(csv_path)

    def milestone_rows(self, condition: str, seed: int, tag: str, episodes: int) -> list[dict]:
        """The post-evaluation rows (``episodes`` episodes) of replication ``seed``'s
        milestone agent ``tag`` (``at3M``): the archived ones of a held replication; for
        an unfinished one, computed once and kept beside its checkpoint (a milestone agent
        never changes). None kept: []."""
        from .analysis import read_csv

        name = POSTEVAL_MILESTONE.format(tag, episodes)
        suffix = load_config(self.ini(condition)).algorithm.agent_suffix
        for here in (self.folder(condition), self.unfinished(condition, seed)):
            agent = milestone_agents(here, seed, suffix).get(tag)
            if agent is None:
                continue
            csv_path = os.path.join(here, name)
            rows = [r for r in read_csv(csv_path) if int(r["seed"]) == seed]
            if rows:
                return rows
            add_rows(csv_path, condition, self.ini(condition), agent, episodes)
            return [r for r in read_csv(csv_path) if int(r["seed"]) == seed]
        return []

    def restore_unfinished(
        self, config: Config, condition: str, run_folder: str, seed: int
    ) -> bool:
        """Put the kept checkpoint of replication ``seed`` (and its best agent so far) in
        ``run_folder`` when that has none, so that ``--continue`` resumes it there."""
        target = config.run_paths(run_folder, seed).checkpoint
        kept = os.path.join(self.unfinished(condition, seed), os.path.basename(target))
        if os.path.exists(target) or not os.path.exists(kept):
            return False
        os.makedirs(run_folder, exist_ok=True)
        for name in sorted(os.listdir(os.path.dirname(kept))):
            # The agents only: the rows beside them are of the best agent so far, not the
            # finished run's (which the pipeline post-evaluates).
            if name.startswith(f"bestgS{seed}"):
                _copy(os.path.join(os.path.dirname(kept), name), os.path.join(run_folder, name))
        _copy(kept, target)
        return True

    def _write_ini(self, config: Config, condition: str, run_folder: str) -> None:
        from .checkpoint import folder_ini

        source = folder_ini(config, run_folder)
        target = os.path.join(self.folder(condition), f"{condition}.ini")
        if os.path.exists(source):
            _copy(source, target)
        else:
            save_text(target, f"# {os.path.basename(config.path)}, as it ran\n{config.ini_text()}")

    def store(
        self,
        config: Config,
        condition: str,
        run_folder: str,
        seed: int,
        *,
        episodes: Sequence[int] = (),
        initial_episodes: Sequence[int] = (),
        wait: float = STORE_WAIT_SECONDS,
        echo: Callable[[str], None] | None = None,
    ) -> bool:
        """Keep finished replication ``seed`` of ``run_folder`` (a run of ``config``) as
        the archive's ``condition``, with its agent's post-evaluation over each of
        ``episodes`` and its initial network's over each of ``initial_episodes``. False
        when the archive holds it already. Another process storing into the condition
        holds its lock: this one waits up to ``wait`` seconds for it (``echo`` says so)."""
        self.check(config, condition)
        if self.holds(config, condition, seed):
            return False
        stat = config.run_paths(run_folder, seed).stat
        if not os.path.exists(stat) or read_stat(stat)[-1, 0] < config.maxsteps_budget:
            raise EvorobotError(
                f"{run_folder} seed {seed}: not finished (its statS has not spent the "
                "budget), so not archived"
            )
        folder = self.folder(condition)
        os.makedirs(folder, exist_ok=True)
        lock = FolderLock(folder, "archive", f"the archive's {condition}", wait=wait, echo=echo)
        with lock:
            if self.holds(config, condition, seed):  # stored while this one waited
                return False
            if self.ini(condition) is None:
                self._write_ini(config, condition, run_folder)
            self._store_files(config, condition, run_folder, seed, episodes, initial_episodes)
        unfinished = self.unfinished(condition, seed)
        if os.path.isdir(unfinished):
            shutil.rmtree(unfinished)
            with contextlib.suppress(OSError):  # the last one: no empty folder left
                os.rmdir(os.path.dirname(unfinished))
        return True

    def _store_files(
        self,
        config: Config,
        condition: str,
        run_folder: str,
        seed: int,
        episodes: Sequence[int],
        initial_episodes: Sequence[int],
    ) -> None:
        folder = self.folder(condition)
        suffix = config.algorithm.agent_suffix
        names = replication_files(run_folder, seed, suffix)
        for name in names[:-1]:  # statS last: what makes the replication held
            source = os.path.join(run_folder, name)
            if name.startswith(("bestgS", "bestS")) and not os.path.exists(source):
                raise EvorobotError(f"{source}: missing, so {run_folder} seed {seed} is not whole")
            if not os.path.exists(source):
                continue
            if os.path.getsize(source) <= MAX_AGENT_BYTES:
                _copy(source, os.path.join(folder, name))
            else:
                left = left_out(folder) | {name}
                save_text(os.path.join(folder, LEFT_OUT), "".join(f"{n}\n" for n in sorted(left)))
        initial = os.path.join(folder, f"initS{seed}{suffix}")
        if not os.path.exists(initial):
            config.algorithm.implementation().save_initial_agent(config, seed, initial)
        best = os.path.join(folder, f"bestgS{seed}{suffix}")
        if not os.path.exists(best):  # too large to keep: evaluated where it is
            best = os.path.join(run_folder, f"bestgS{seed}{suffix}")
        ini = self.ini(condition)
        for k in episodes:
            add_rows(os.path.join(folder, POSTEVAL.format(k)), condition, ini, best, k)
        for tag, agent in milestone_agents(folder, seed, suffix).items():
            for k in episodes:
                add_rows(
                    os.path.join(folder, POSTEVAL_MILESTONE.format(tag, k)),
                    condition,
                    ini,
                    agent,
                    k,
                )
        if os.path.exists(initial):
            for k in initial_episodes:
                add_rows(os.path.join(folder, POSTEVAL_INIT.format(k)), condition, ini, initial, k)
        progress = progress_path(config.run_paths(run_folder, seed))
        record = provenance.record(PACKAGE_PARENT, progress)
        save_text(os.path.join(folder, PROVENANCE.format(seed)), record)
        _copy(os.path.join(run_folder, names[-1]), os.path.join(folder, names[-1]))


def evaluate(condition: str, ini: str, agent: str, episodes: int) -> list[dict]:
    """The post-evaluation rows of one agent file (the pipeline's episodes and seeds)."""
    from .analysis import _evaluate_agent

    return _evaluate_agent(((condition, ini, agent), episodes))[1]


def add_rows(csv_path: str, condition: str, ini: str, agent: str, episodes: int) -> None:
    """Put one agent's post-evaluation rows in ``csv_path`` (replacing that seed's rows, if
    any), sorted by seed and episode."""
    from .analysis import CSV_FIELDS, read_csv, seed_of, write_csv

    seed = seed_of(agent)
    rows = [r for r in read_csv(csv_path) if int(r["seed"]) != seed]
    rows += evaluate(condition, ini, agent, episodes)
    rows.sort(key=lambda r: (int(r["seed"]), int(r["episode"])))
    write_csv(csv_path, rows, CSV_FIELDS)


# ---------------------------------------------------------------------- the audit
@dataclass(frozen=True)
class Problem:
    """Something in the archive that does not hold: a row that does not reproduce, or a
    replication that is not whole."""

    folder: str
    seed: int
    what: str

    def __str__(self) -> str:
        return f"{self.folder} seed {self.seed}: {self.what}"


def conditions(root: str) -> list[str]:
    """The condition folders under ``root`` (those holding an ini)."""
    if not os.path.isdir(root):
        raise InputError(f"{root}: no such folder (an archive: one folder per condition)")
    return sorted(name for name in os.listdir(root) if glob.glob(os.path.join(root, name, "*.ini")))


def verify(
    root: str,
    sample: int | None = None,
    echo: Callable[[str], None] = print,
    seed: int = 0,
    only: Sequence[str] | None = None,
    workers: int = 1,
) -> list[Problem]:
    """Replay the archived agents with the archived settings and compare their
    post-evaluation rows with the archived ones, to the last digit; check that every
    replication is whole (its files, its budget spent, its rows). ``sample``: that many
    replications, drawn with a generator seeded by ``seed``; ``only``: these condition
    folders alone; ``workers``: replications replayed side by side, one process each.
    Returns the problems."""
    if workers < 1:
        raise InputError(f"-w {workers}: at least one worker")
    archive = Archive(root)
    names = conditions(root)
    if only:
        unknown = [name for name in only if name not in names]
        if unknown:
            raise InputError(
                f"--conditions {' '.join(unknown)}: no such condition folder in {root} "
                f"(it has {len(names)}: {', '.join(names[:6])}{', ...' if len(names) > 6 else ''})"
            )
        names = [name for name in names if name in set(only)]
    replications = [(c, s) for c in names for s in archive.seeds(c)]
    if not replications and not any(archive.unfinished_seeds(c) for c in names):
        raise InputError(f"{root}: no archived replications (statS*.npy) in any condition folder")
    chosen = replications
    if sample is not None:
        if sample < 1:
            raise InputError(f"--sample {sample}: at least one replication")
        chosen = sorted(random.Random(seed).sample(replications, min(sample, len(replications))))
    problems: list[Problem] = []
    jobs = [(root, condition, s) for condition, s in chosen]
    with contextlib.ExitStack() as stack:
        if workers > 1 and len(jobs) > 1:
            import concurrent.futures
            import multiprocessing

            pool = stack.enter_context(
                concurrent.futures.ProcessPoolExecutor(
                    min(workers, len(jobs)), mp_context=multiprocessing.get_context("spawn")
                )
            )
            results = pool.map(_verify_one, jobs)
        else:
            results = map(_verify_one, jobs)
        # in the replications' order whatever the workers' (the same lines as one worker's)
        for n, ((condition, s), (found, notes)) in enumerate(
            zip(chosen, results, strict=True), start=1
        ):
            for line in notes:
                echo(line)
            problems += [Problem(archive.folder(condition), s, what) for what in found]
            echo(
                f"verified {n}/{len(chosen)}: {condition} seed {s}: "
                + (f"{len(found)} problem(s)" if found else "reproduces")
            )
    return problems + _verify_unfinished(archive, echo, names)


def _verify_one(job: tuple[str, str, int]) -> tuple[list[str], list[str]]:
    """One archived replication replayed: (its problems, the lines that say what was not
    replayed); a process of its own may run it."""
    from .analysis import read_csv

    root, condition, s = job
    archive = Archive(root)
    folder = archive.folder(condition)
    ini = archive.ini(condition)
    config = load_config(ini)
    found = _whole(archive, config, condition, s)
    notes = []
    for kind, pattern, prefix in (
        ("best", POSTEVAL, "bestgS"),
        ("initial", POSTEVAL_INIT, "initS"),
    ):
        for csv_path in sorted(glob.glob(os.path.join(folder, pattern.format("*")))):
            rows = [r for r in read_csv(csv_path) if int(r["seed"]) == s]
            agent = os.path.join(folder, f"{prefix}{s}{config.algorithm.agent_suffix}")
            name = os.path.basename(csv_path)
            if not rows:
                if kind == "best":
                    found.append(f"no rows in {name}")
                continue
            if not os.path.exists(agent):
                notes.append(
                    f"{folder} seed {s}: {name} not replayed ({os.path.basename(agent)} "
                    f"is not archived: over {MAX_AGENT_BYTES // 2**20} MB)"
                )
                continue
            found += _compare(rows, evaluate(condition, ini, agent, len(rows)), name)
    found += _verify_milestones(folder, condition, ini, s, config.algorithm.agent_suffix)
    return found, notes


def _verify_milestones(folder: str, condition: str, ini: str, seed: int, suffix: str) -> list[str]:
    """The rows of replication ``seed``'s milestone agents in ``folder``, replayed."""
    from .analysis import read_csv

    found = []
    for tag, agent in milestone_agents(folder, seed, suffix).items():
        for csv_path in sorted(
            glob.glob(os.path.join(folder, POSTEVAL_MILESTONE.format(tag, "*")))
        ):
            rows = [r for r in read_csv(csv_path) if int(r["seed"]) == seed]
            if rows:
                replayed = evaluate(condition, ini, agent, len(rows))
                found += _compare(rows, replayed, os.path.basename(csv_path))
    return found


def _verify_unfinished(
    archive: Archive, echo: Callable[[str], None], names: Sequence[str]
) -> list[Problem]:
    """The rows kept beside unfinished replications' best agents, replayed (every one of
    the conditions ``names``: a page reports them)."""
    from .analysis import read_csv

    problems = []
    for condition in names:
        ini = archive.ini(condition)
        for s in archive.unfinished_seeds(condition):
            here, agent = archive.unfinished(condition, s), archive.unfinished_agent(condition, s)
            for csv_path in sorted(glob.glob(os.path.join(here, POSTEVAL.format("*")))):
                rows, name = read_csv(csv_path), os.path.basename(csv_path)
                found = _compare(rows, evaluate(condition, ini, agent, len(rows)), name)
                problems += [Problem(here, s, what) for what in found]
                echo(
                    f"verified unfinished {condition} seed {s} ({name}): "
                    + (f"{len(found)} problem(s)" if found else "reproduces")
                )
            suffix = load_config(ini).algorithm.agent_suffix
            found = _verify_milestones(here, condition, ini, s, suffix)
            problems += [Problem(here, s, what) for what in found]
            if milestone_agents(here, s, suffix):
                echo(
                    f"verified unfinished {condition} seed {s} (milestone agents): "
                    + (f"{len(found)} problem(s)" if found else "reproduces")
                )
    return problems


def _whole(archive: Archive, config: Config, condition: str, seed: int) -> list[str]:
    folder = archive.folder(condition)
    suffix = config.algorithm.agent_suffix
    expected = [f"bestgS{seed}{suffix}", f"bestS{seed}{suffix}", f"S{seed}.fit", f"statS{seed}.npy"]
    missing = [
        name
        for name in expected
        if not os.path.exists(os.path.join(folder, name)) and name not in left_out(folder)
    ]
    out = [f"{name} missing" for name in missing]
    if not missing and not archive.holds(config, condition, seed):
        out.append(f"statS{seed}.npy has not spent the budget of {config.maxsteps_budget} steps")
    return out


def _compare(archived: Sequence[dict], replayed: Sequence[dict], name: str) -> list[str]:
    """Each archived row against the replay's, column by column, as the CSV writes them."""
    out = []
    by_episode = {int(r["episode"]): r for r in replayed}
    for row in archived:
        again = by_episode.get(int(row["episode"]))
        for column in ("fitness", "steps", "distance"):
            now = str(again[column]) if again is not None else "(none)"
            if row[column] != now:
                out.append(
                    f"{name} episode {row['episode']} {column}: archived {row[column]}, "
                    f"replayed {now}"
                )
    return out


def weight(root: str) -> dict[str, tuple[int, int]]:
    """Per condition: (replications held or stored, bytes on disk)."""
    archive = Archive(root)
    out = {}
    for condition in conditions(root):
        folder = archive.folder(condition)
        size = sum(
            os.path.getsize(p) for p in glob.glob(os.path.join(folder, "*")) if os.path.isfile(p)
        )
        out[condition] = (len(archive.seeds(condition)), size)
    return out
