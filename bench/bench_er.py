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

    python bench/bench_er.py --evorobotpy2 /tmp/evo/lib [--steps 20000] [--only ErDpole ...]
"""

import argparse
import importlib
import os
import shutil
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from bench_core import machine_line  # noqa: E402

ENVS = ("ErDpole", "ErDiscrim", "ErPredprey", "ErStaybehind")


def reference(name: str, steps: int, actions: np.ndarray) -> float:
    """Steps per second of evorobotpy2's module ``name`` (imported from the cwd)."""
    module = importlib.import_module(name)
    env = module.PyErProblem()
    ninputs, noutputs = env.ninputs, env.noutputs
    nrobots = 2 if name in ("ErPredprey", "ErStaybehind") else 1
    obs = np.zeros(ninputs * nrobots, dtype=np.float32)
    act = np.zeros(noutputs * nrobots, dtype=np.float32)
    done = np.zeros(1, dtype=np.int32)
    env.copyObs(obs)
    env.copyAct(act)
    env.copyDone(done)
    env.seed(1)
    env.reset()
    t = time.perf_counter()
    for k in range(steps):
        act[:] = actions[k, : act.size]
        env.step()
        if done[0]:
            env.reset()
    return steps / (time.perf_counter() - t)


def ours(name: str, steps: int, actions: np.ndarray) -> float:
    import gymnasium as gym

    import xenvs  # noqa: F401

    env = gym.make(name).unwrapped  # the environment itself, as the reference is
    n = env.action_space.shape[0]
    env.reset(seed=1)
    t = time.perf_counter()
    for k in range(steps):
        _, _, terminated, _, _ = env.step(actions[k, :n])
        if terminated:
            env.reset()
    return steps / (time.perf_counter() - t)


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--evorobotpy2", required=True, help="folder of the built modules and tables")
    p.add_argument("--steps", type=int, default=20000)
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
    print(f"{'environment':14s} {'evorobotpy2 (C++)':>18s} {'here':>10s}  here / C++")
    for name in args.only:
        theirs = reference(name, args.steps, actions)
        mine = ours(name, args.steps, actions)
        print(f"{name:14s} {theirs:18,.0f} {mine:10,.0f}  {mine / theirs:8.2f}x", flush=True)
    shutil.rmtree(os.path.join(folder, "__pycache__"), ignore_errors=True)


if __name__ == "__main__":
    main()
