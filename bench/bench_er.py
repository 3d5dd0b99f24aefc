#!/usr/bin/env python3
"""evorobotpy2's C++ environments against this project's (:mod:`xenvs.er`), step for step,
side by side in one run: each environment is stepped with the same uniform random actions
(seeded), its episodes reset when they end, and the steps per second of each printed with
their ratio.

The reference is evorobotpy2's own compiled modules, built from its ``lib/`` (GSL from
Debian's ``libgsl-dev``: ``cd lib; python setupErDpole.py build_ext --inplace``, and so on);
they read the ``.sample`` tables from the current folder, so this script runs from a folder
holding both the built modules and the tables (pass it as ``--evorobotpy2``). Nothing of
evorobotpy2 is part of this project: it is built beside it, for the comparison.

    python bench/bench_er.py --evorobotpy2 /tmp/evo/lib [--steps 100000] [--rounds 10]
                             [--only ErDpole ...]
"""

import argparse
import importlib
import os
import shutil
import statistics
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from bench_core import machine_line  # noqa: E402

ENVS = ("ErDpole", "ErDiscrim", "ErPredprey", "ErStaybehind")


class Reference:
    """evorobotpy2's module ``name`` (imported from the cwd), stepped as its Python users
    step it: the action written into the buffer it reads, then ``step()``."""

    def __init__(self, name: str) -> None:
        module = importlib.import_module(name)
        self.env = env = module.PyErProblem()
        nrobots = 2 if name in ("ErPredprey", "ErStaybehind") else 1
        self.obs = np.zeros(env.ninputs * nrobots, dtype=np.float32)
        self.act = np.zeros(env.noutputs * nrobots, dtype=np.float32)
        self.done = np.zeros(1, dtype=np.int32)
        env.copyObs(self.obs)
        env.copyAct(self.act)
        env.copyDone(self.done)
        env.seed(1)
        env.reset()

    def run(self, actions: np.ndarray) -> None:
        env, act, done, n = self.env, self.act, self.done, self.act.size
        for a in actions:
            act[:] = a[:n]
            env.step()
            if done[0]:
                env.reset()


class Ours:
    """This project's environment itself (``gym.make(...).unwrapped``, as the reference is
    the bare module): ``step(action)``."""

    def __init__(self, name: str) -> None:
        import gymnasium as gym

        import xenvs  # noqa: F401

        self.env = gym.make(name).unwrapped
        self.n = self.env.action_space.shape[0]
        self.env.reset(seed=1)

    def run(self, actions: np.ndarray) -> None:
        env, n = self.env, self.n
        for a in actions:
            if env.step(a[:n])[2]:
                env.reset()


def measure(runner, blocks: list[np.ndarray]) -> list[float]:
    """Steps per CPU second of each block (CPU time: the machine's other work does not
    count, which on a shared machine is the comparison that holds)."""
    out = []
    for block in blocks:
        t = time.process_time()
        runner.run(block)
        out.append(len(block) / (time.process_time() - t))
    return out


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--evorobotpy2", required=True, help="folder of the built modules and tables")
    p.add_argument("--steps", type=int, default=100000, help="steps per environment (100000)")
    p.add_argument("--rounds", type=int, default=10, help="alternated blocks (10)")
    p.add_argument("--only", nargs="+", choices=ENVS, default=list(ENVS))
    args = p.parse_args()
    folder = os.path.abspath(args.evorobotpy2)
    print(machine_line())
    actions = np.random.default_rng(0).uniform(-1, 1, (args.steps, 4)).astype(np.float32)
    os.chdir(folder)
    sys.path.insert(0, folder)
    ini = os.path.join(folder, "ErPredprey.ini")  # what evorobotpy2's two-robot worlds read
    if not os.path.exists(ini):
        with open(ini, "w") as fh:
            fh.write("[POLICY]\nmaxsteps = 1000\n")
    print("steps per CPU second, medians of the blocks:")
    print(f"{'environment':14s} {'evorobotpy2 (C++)':>18s} {'here':>10s}  here / C++")
    for name in args.only:
        reference, ours = Reference(name), Ours(name)
        blocks = np.array_split(actions, args.rounds)
        theirs, mine = [], []
        for block in blocks:  # alternated, so that a drift of the machine falls on both
            theirs += measure(reference, [block])
            mine += measure(ours, [block])
        a, b = statistics.median(theirs), statistics.median(mine)
        print(f"{name:14s} {a:18,.0f} {b:10,.0f}  {b / a:8.2f}x", flush=True)
    shutil.rmtree(os.path.join(folder, "__pycache__"), ignore_errors=True)


if __name__ == "__main__":
    main()
