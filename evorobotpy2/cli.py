"""The command line of es.py. Only this module and :mod:`evorobotpy2.cli_analysis` (through
bin/) turn errors into exit statuses: 2 for bad input, 1 for failures, 0 for success; no
tracebacks unless EVOROBOTPY2_TRACEBACK=1 is set."""

from __future__ import annotations

import argparse
import dataclasses
import os
import signal
import sys
import threading
import traceback
from collections.abc import Callable, Sequence

from .errors import EvorobotError, InputError

EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2
EXIT_TERMINATED = 128 + signal.SIGTERM


class Terminated(BaseException):
    """SIGTERM arrived (``kill``, ``scancel``, a machine shutting down). Raised where the
    program is, like Ctrl-C, so that ``finally`` blocks run: a reproduction stops the
    replications it started and keeps their checkpoints instead of leaving them running
    as orphans (Python's default for SIGTERM is to die at once)."""


def _raise_terminated(signum: int, frame: object) -> None:
    # Once: a second SIGTERM must not cut short the clean-up the first one started.
    signal.signal(signal.SIGTERM, signal.SIG_IGN)
    raise Terminated()


def _speaks() -> bool:
    """Only the first MPI rank prints errors (every rank would print the same one)."""
    for name in ("PMI_RANK", "OMPI_COMM_WORLD_RANK", "PMIX_RANK"):
        if os.environ.get(name, "0") != "0":
            return False
    return True


def guarded(prog: str, main: Callable[[], int]) -> int:
    """Run ``main`` and map exceptions to exit statuses with a one-line message; with
    ``EVOROBOTPY2_TRACEBACK=1``, the traceback first (the causes included), same status.
    SIGTERM unwinds as Ctrl-C does (:class:`Terminated`) and exits 143."""
    in_main_thread = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGTERM, _raise_terminated) if in_main_thread else None
    try:
        return main()
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
    except Terminated:
        print(f"{prog}: terminated", file=sys.stderr)
        return EXIT_TERMINATED
    except BrokenPipeError:  # the reader went away (| head): nothing more to say
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return EXIT_OK
    except Exception as exc:  # one line, no traceback
        if not _speaks():
            return EXIT_BAD_INPUT if isinstance(exc, InputError) else EXIT_FAILURE
        if os.environ.get("EVOROBOTPY2_TRACEBACK") == "1":
            traceback.print_exc()
        if isinstance(exc, InputError):
            print(f"{prog}: error: {exc}", file=sys.stderr)
            return EXIT_BAD_INPUT
        kind = "" if isinstance(exc, EvorobotError) else f"{type(exc).__name__}: "
        print(f"{prog}: failed: {kind}{exc}", file=sys.stderr)
        return EXIT_FAILURE
    finally:
        if previous is not None:
            signal.signal(signal.SIGTERM, previous)


def output_folder(path: str, flag: str = "-o") -> str:
    """Create ``path`` (and its parents) now, or say why it cannot be: bad input, before
    any work starts."""
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as exc:
        raise InputError(f"{flag} {path}: cannot create this folder ({exc.strerror})") from exc
    if not os.access(path, os.W_OK | os.X_OK):
        raise InputError(f"{flag} {path}: this folder is not writable")
    return path


def es_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="es.py",
        description="Train an agent from an evorobotpy2 ini file, or replay a saved one.",
        epilog="examples:\n"
        "  es.py -f hopper.ini -s 1          train, seed 1\n"
        "  es.py -f hopper.ini -s 1 -w 2     on 2 processes\n"
        "  es.py -t bestgS1.npy              replay (the ini beside the file when no -f)\n"
        "  es.py -t bestgS1.npy --video h.mp4",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("-f", "--fileini", metavar="INI", help="the ini file")
    p.add_argument("-s", "--seed", type=int, default=1, help="random seed (default 1)")
    p.add_argument(
        "-n",
        "--nreplications",
        type=int,
        default=1,
        metavar="N",
        help="train N replications, seeds s .. s+N-1 (default 1)",
    )
    p.add_argument(
        "-o", "--outdir", default=".", metavar="DIR", help="folder of the output files (default .)"
    )
    p.add_argument(
        "-w",
        "--workers",
        type=int,
        default=1,
        metavar="N",
        help="evaluate on N processes (default 1)",
    )
    p.add_argument("-t", "--testfile", metavar="FILE", help="replay the agent in FILE")
    p.add_argument(
        "-p",
        "--postevaluate",
        action="store_true",
        help="replay the agent given with -g (without -g: the seed's initial policy, "
        "as evorobotpy2 tests it)",
    )
    p.add_argument(
        "-g", "--genotype", metavar="FILE", help="agent file for -p (as given, else in -o DIR)"
    )
    p.add_argument(
        "-d",
        "--displayneurons",
        action="store_true",
        help="with a replay (-t FILE, -p -g FILE): the network's activations at every step, "
        "headless: written to -o DIR as STEM_neurons.csv and drawn in STEM_neurons.png "
        "(with --video: a panel beside the world)",
    )
    p.add_argument("--render", action="store_true", help="show the replay in a window")
    p.add_argument(
        "--video",
        metavar="FILE",
        help="write the replay, headless, to FILE (.mp4: H.264, .gif); the video extra",
    )
    p.add_argument(
        "--video-size",
        default="640x480",
        metavar="WxH",
        help="frame size of --video (640x480; the locomotors' camera renders at it, "
        "other environments are scaled to fit it)",
    )
    p.add_argument(
        "--resume",
        action="store_true",
        help="continue each replication from its checkpoint in -o DIR",
    )
    p.add_argument(
        "--tensorboard",
        metavar="DIR",
        help="also write TensorBoard events of every replication to DIR/OUTDIR-NAME/S{seed} "
        "(as [EXP] tensorboard = DIR; the tensorboard extra)",
    )
    p.add_argument(
        "--set",
        action="append",
        default=[],
        metavar="KEY=VALUE",
        help="override an ini key without editing the file (SECTION.KEY=VALUE where two "
        "sections have it; repeatable), e.g. --set maxmsteps=0.01 for a short run; the run "
        "folder keeps the resolved ini as NAME.resolved.ini (the ini itself is never "
        "written); a replay (-t) takes them too, e.g. --set pepisodes=1",
    )
    p.add_argument(
        "--pause-at",
        type=float,
        metavar="MSTEPS",
        help="stop each replication at about MSTEPS million steps (OpenAI-ES: after the "
        "generation that reaches them; RL: at the next update), below the ini's budget, "
        "with its checkpoint: --resume continues it to the budget as if it had not stopped",
    )
    p.add_argument(
        "--continue",
        dest="continue_",
        action="store_true",
        help="resume the replications that have a checkpoint, start the others (for job "
        "schedulers that restart pre-empted tasks)",
    )
    return p


def es_main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    args = es_parser().parse_args(argv)
    return guarded("es.py", lambda: _es(args, argv))


def _es(args: argparse.Namespace, argv: list[str]) -> int:
    from .algorithms import Helper
    from .checkpoint import keep_ini_copy
    from .config import load_config
    from .files import FolderLock

    if args.seed < 0:
        raise InputError(f"-s {args.seed}: the seed must be >= 0")
    if args.nreplications < 1:
        raise InputError(f"-n {args.nreplications}: the number of replications must be >= 1")
    if args.workers < 1:
        raise InputError(f"-w {args.workers}: the number of workers must be >= 1")
    if args.pause_at is not None and args.pause_at <= 0:
        raise InputError(f"--pause-at {args.pause_at:g}: millions of steps, > 0")
    testfile = args.testfile or args.genotype
    if testfile:
        return _replay(args, _agent_path(testfile, args.outdir))
    if args.postevaluate:
        return _initial_policy(args)
    if args.displayneurons:
        raise InputError("-d shows the network's neurons in a replay: -t FILE -d or -p -g FILE -d")
    if not args.fileini:
        raise InputError("-f INI is required to train (es.py -f hopper.ini -s 1)")
    if args.render or args.video:
        raise InputError("--render and --video apply to a replay (-t FILE)")
    config = load_config(args.fileini, _overrides(args.set))
    if args.set:
        config = _resolved_ini(config, args.fileini, args.set, args.outdir)
    if args.tensorboard:
        config.exp.tensorboard = output_folder(args.tensorboard, "--tensorboard")
    if config.exp.tensorboard:
        from .runlog import check_extra

        check_extra()  # a missing extra is bad input before any work
    output_folder(args.outdir)
    from .envs import successor_note

    if successor_note(config.exp.environment):
        print(successor_note(config.exp.environment), file=sys.stderr, flush=True)
    implementation = config.algorithm.implementation()
    with implementation.workers(config, args.workers, argv) as role:
        if isinstance(role, Helper):  # the work was done by other processes
            return EXIT_OK
        keep_ini_copy(config, args.outdir)
        for line in role.lines:  # evorobotpy2's lines on the policy and its network
            print(line, flush=True)
        for seed in range(args.seed, args.seed + args.nreplications):
            print(f"{header(config, seed)} {role.description}", flush=True)
            resume = args.resume or (
                args.continue_ and os.path.exists(config.run_paths(args.outdir, seed).checkpoint)
            )
            with FolderLock(args.outdir, f"S{seed}", f"{args.outdir} seed {seed}"):
                result = implementation.train(
                    config,
                    seed,
                    args.outdir,
                    workers=role.workers,
                    progress=lambda line: print(line, flush=True),
                    resume=resume,
                    pause_at=pause_steps(args.pause_at),
                )
            print(result.line(), flush=True)
            if result.paused_at is not None:
                print(
                    f"Seed {seed}: paused at {result.paused_at} (--resume continues it)", flush=True
                )
    return EXIT_OK


def _overrides(items: Sequence[str]) -> dict[str, str]:
    out = {}
    for item in items:
        key, sep, value = item.partition("=")
        if not sep or not key.strip():
            raise InputError(f"--set {item}: expected KEY=VALUE (or SECTION.KEY=VALUE)")
        out[key.strip()] = value.strip()
    return out


RESOLVED_HEADER = "as it runs (every key written out)"


def _resolved_ini(config, source: str, items: Sequence[str], outdir: str):
    """Write ``config`` (an ini with ``--set`` overrides) into the run folder as its resolved
    ini (``NAME.resolved.ini``, every key written out; the user's ini is never written),
    and return it loaded from there: replays, resumes and the analysis then read what ran."""
    from .checkpoint import folder_ini
    from .config import load_config
    from .files import save_text

    output_folder(outdir)
    given = f"{source} with --set {' --set '.join(items)}"
    target = folder_ini(config, outdir, resolved=True, what=given)
    if os.path.exists(target):
        with open(target, encoding="utf-8", errors="replace") as f:
            first = f.readline()
        if RESOLVED_HEADER not in first:
            raise InputError(
                f"{target}: not a resolved ini written by es.py --set (its first line does "
                f"not say so), and es.py writes its --set runs' settings there: rename it"
            )
    save_text(target, f"# {given}, {RESOLVED_HEADER}\n" + config.ini_text())
    return load_config(target)


def pause_steps(msteps: float | None) -> int | None:
    """``--pause-at MSTEPS`` in steps (None: no pause)."""
    return None if msteps is None else round(msteps * 1e6)


def _replay(args: argparse.Namespace, path: str) -> int:
    from .agents import ini_beside
    from .config import load_config
    from .replaying import replay

    if not _speaks():
        return EXIT_OK  # a replay runs on one process
    if not os.path.exists(path) and not os.path.dirname(path):
        if args.displayneurons:
            raise InputError(f"{path}: no such file (-d shows an agent file's neurons)")
        return _named_test(args, path)  # evorobotpy2's -p -g P-100-5 and the like
    if args.video:
        from . import video

        if args.render:
            raise InputError("--render and --video: one or the other")
        size = video.parse_size(args.video_size)
        video.check_target(args.video)
    ini = args.fileini
    if ini is None:
        ini = ini_beside(path)
        print(f"using {ini}", flush=True)
    config = load_config(ini, _overrides(args.set))  # --set pepisodes=1 and the like
    from .envs import successor_note

    if successor_note(config.exp.environment):
        print(successor_note(config.exp.environment), file=sys.stderr, flush=True)
    neurons = args.displayneurons
    if args.video:
        result = video.record(
            config, args.seed, path, args.video, size=size, neurons=neurons, describe=True
        )
    else:
        result = replay(config, args.seed, path, render=args.render, neurons=neurons, describe=True)
    if neurons:
        output_folder(args.outdir)
        stem = os.path.join(args.outdir, os.path.splitext(os.path.basename(path))[0] + "_neurons")
        result.neurons.save_csv(stem + ".csv")
        title = f"{path}: the network's activations, seed {args.seed}"
        result.neurons.save_picture(stem + ".png", title)
        print(f"wrote {stem}.csv and {stem}.png", flush=True)
    return EXIT_OK


def _agent_path(path: str, outdir: str) -> str:
    """evorobotpy2's ``-g FILE``: as given, else in the run folder ``-o DIR`` (where
    evorobotpy2 looks); a name found in neither stays as given (a coevolution test's
    name, or a missing file, said later)."""
    if os.path.exists(path) or os.path.isabs(path):
        return path
    inside = os.path.join(outdir, path)
    return inside if os.path.exists(inside) else path


def _initial_policy(args: argparse.Namespace) -> int:
    """evorobotpy2's ``-p`` without ``-g``: replay the policy seed ``-s`` starts from
    (its initial network), with the ini ``-f``."""
    import tempfile

    from .config import load_config

    if not args.fileini:
        raise InputError("-p without -g tests the seed's initial policy: it needs -f INI")
    config = load_config(args.fileini, _overrides(args.set))
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, f"initS{args.seed}{config.algorithm.agent_suffix}")
        if not config.algorithm.implementation().save_initial_agent(config, args.seed, path):
            raise InputError(
                f"-p without -g: algo = {config.exp.algo} has no initial policy to test; "
                "give the agent with -g FILE"
            )
        print(f"testing the initial policy of seed {args.seed} ({args.fileini})", flush=True)
        return _replay(args, path)


def _named_test(args: argparse.Namespace, name: str) -> int:
    """``-p -g NAME`` where NAME is no file: a test of the run folder ``-o`` that the
    algorithm names (coevolution's ``P-ng-ni`` and the like), with the ini given by ``-f``
    or the one in the folder."""
    from .agents import ini_in_folder
    from .config import load_config

    if args.video:
        raise InputError(f"{name}: no such file (--video records an agent file's replay)")
    try:
        ini = args.fileini or ini_in_folder(args.outdir, name)
    except InputError:
        raise InputError(f"{name}: no such file") from None
    config = load_config(ini, _overrides(args.set))
    config.algorithm.implementation().named_test(
        config, args.seed, name, args.outdir, render=args.render
    )
    return EXIT_OK


def header(config, seed: int) -> str:
    from .schema import ini_name

    a = config.algo
    fields = " ".join(f"{ini_name(f)} {getattr(a, f.name)}" for f in dataclasses.fields(a))
    return f"{config.exp.algo}: seed {seed} environment {config.exp.environment} {fields}"


def ini_main(argv: Sequence[str] | None = None) -> int:
    p = argparse.ArgumentParser(
        prog="python -m evorobotpy2 ini",
        description="The ini files the package ships (the examples, and the study's "
        "conditions under study/): without NAME, list them; with NAME, copy that one into "
        "DIR (default .) to edit and train.",
    )
    p.add_argument("name", nargs="?", metavar="NAME", help="e.g. hopper.ini, study/hopper_v5.ini")
    p.add_argument("folder", nargs="?", default=".", metavar="DIR", help="where to copy it (.)")
    args = p.parse_args(list(sys.argv[1:] if argv is None else argv))
    return guarded("ini", lambda: _ini(args))


def _ini(args: argparse.Namespace) -> int:
    from . import shipped

    if args.name is None:
        for rel in shipped.names():
            what = shipped.describe(rel)
            print(f"{rel:40s} {what}" if what else rel)
        return EXIT_OK
    output_folder(args.folder, "DIR")
    target = shipped.copy_out(args.name, args.folder)
    print(f"wrote {target} (train with: es.py -f {target} -s 1)")
    return EXIT_OK
