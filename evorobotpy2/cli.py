"""The command line of es.py. Only this module (through bin/) turns errors into exit
statuses: 2 for bad input, 1 for failures, 0 for success; no tracebacks unless
EVOROBOTPY2_TRACEBACK=1 is set."""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Callable, Sequence

from .errors import EvorobotError, InputError

EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT = 0, 1, 2


def _speaks() -> bool:
    """Only the first MPI rank prints errors (every rank would print the same one)."""
    for name in ("PMI_RANK", "OMPI_COMM_WORLD_RANK", "PMIX_RANK"):
        if os.environ.get(name, "0") != "0":
            return False
    return True


def guarded(prog: str, main: Callable[[], int]) -> int:
    """Run ``main`` and map exceptions to exit statuses with a one-line message."""
    try:
        return main()
    except InputError as exc:
        if _speaks():
            print(f"{prog}: error: {exc}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except KeyboardInterrupt:
        print(f"{prog}: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # every other failure: one line, no traceback
        if os.environ.get("EVOROBOTPY2_TRACEBACK") == "1":
            raise
        kind = "" if isinstance(exc, EvorobotError) else f"{type(exc).__name__}: "
        if _speaks():
            print(f"{prog}: failed: {kind}{exc}", file=sys.stderr)
        return EXIT_FAILURE


def es_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(
        prog="es.py",
        description="Train an agent from an evorobotpy2 ini file, or replay a saved one.",
        epilog="Train: es.py -f hopper.ini -s 1   Replay: es.py -f hopper.ini -t bestgS1.npy",
    )
    p.add_argument("-f", "--fileini", required=True, metavar="INI", help="the ini file")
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
    p.add_argument("-t", "--testfile", metavar="FILE", help="replay the genotype in FILE")
    p.add_argument(
        "-p", "--postevaluate", action="store_true", help="replay the genotype given with -g"
    )
    p.add_argument("-g", "--genotype", metavar="FILE", help="genotype file for -p")
    p.add_argument("--render", action="store_true", help="show the replay in a window")
    p.add_argument(
        "--resume",
        action="store_true",
        help="continue each replication from its checkpoint in -o DIR",
    )
    return p


def es_main(argv: Sequence[str] | None = None) -> int:
    argv = list(sys.argv[1:] if argv is None else argv)
    args = es_parser().parse_args(argv)
    return guarded("es.py", lambda: _es(args, argv))


def _es(args: argparse.Namespace, argv: list[str]) -> int:
    from .config import load_config

    if args.seed < 0:
        raise InputError(f"-s {args.seed}: the seed must be >= 0")
    if args.nreplications < 1:
        raise InputError(f"-n {args.nreplications}: the number of replications must be >= 1")
    if args.workers < 1:
        raise InputError(f"-w {args.workers}: the number of workers must be >= 1")
    if args.postevaluate and not args.genotype:
        raise InputError("-p needs the genotype file: es.py -f INI -p -g FILE")
    if args.genotype and not args.postevaluate and not args.testfile:
        args.postevaluate = True
    config = load_config(args.fileini)
    testfile = args.testfile or (args.genotype if args.postevaluate else None)
    from . import mpi

    if testfile:
        if not _speaks():
            return EXIT_OK  # a replay runs on one process
        from .replay import replay

        replay(config, args.seed, testfile, render=args.render)
        return EXIT_OK
    if args.render:
        raise InputError("--render applies to a replay (-t FILE)")
    from .algorithms import find_algorithm

    spec = find_algorithm(config.exp.algo)
    if spec.family == "rl":
        return _train_rl(spec, config, args)
    if args.workers > 1 and not mpi.launched_by_mpi():
        status = mpi.relaunch(args.workers, [sys.argv[0], *argv])
        if status != 0:
            raise EvorobotError(
                f"the MPI run stopped (mpiexec exit status {status}: a process died or "
                f"failed); its files and checkpoints are in {args.outdir}: continue with "
                f"es.py {' '.join(a for a in argv if a != '--resume')} --resume"
            )
        return EXIT_OK
    from .policy import Policy

    trainer = spec.load_trainer()
    os.makedirs(args.outdir, exist_ok=True)
    keep_ini_copy(config.path, args.outdir)
    comm = mpi.world() if mpi.launched_by_mpi() else None
    policy = Policy(config)
    evaluator = None
    try:
        if comm is not None and comm.Get_size() > 1:
            if comm.Get_rank() != 0:
                mpi.worker_loop(policy, comm)
                return EXIT_OK
            evaluator = mpi.MPIEvaluator(policy, comm)
        for seed in range(args.seed, args.seed + args.nreplications):
            workers = evaluator.nworkers if evaluator is not None else 1
            print(header(config, seed) + f" workers {workers}", flush=True)
            run = trainer(
                config,
                seed,
                args.outdir,
                evaluator=evaluator,
                policy=policy,
                progress=lambda r: print(r.line(), flush=True),
                resume=args.resume,
            )
            print(run.summary.line(), flush=True)
    finally:
        if evaluator is not None:
            evaluator.close()
        policy.close()
    return EXIT_OK


def _train_rl(spec, config, args) -> int:
    """PPO/TD3/SAC: stable-baselines3, with -w N environments in subprocesses."""
    trainer = spec.load_trainer()
    os.makedirs(args.outdir, exist_ok=True)
    keep_ini_copy(config.path, args.outdir)
    for seed in range(args.seed, args.seed + args.nreplications):
        print(header(config, seed) + f" environments {args.workers}", flush=True)
        run = trainer(
            config,
            seed,
            args.outdir,
            workers=args.workers,
            resume=args.resume,
            progress=lambda line: print(line, flush=True),
        )
        print(run.summary.line(), flush=True)
    return EXIT_OK


def keep_ini_copy(ini: str, outdir: str) -> None:
    """Leave a copy of the ini beside the runs (the analysis commands read it there)."""
    import shutil

    target = os.path.join(outdir, os.path.basename(ini))
    if not os.path.exists(target):
        shutil.copyfile(ini, target)


def header(config, seed: int) -> str:
    import dataclasses

    from .config import ini_name

    a = config.algo
    fields = " ".join(f"{ini_name(f)} {getattr(a, f.name)}" for f in dataclasses.fields(a))
    return f"{config.exp.algo}: seed {seed} environment {config.exp.environment} {fields}"
