#!/usr/bin/env python3
"""Cost of Evonet.activate() and of OpenAI-ES's own work per generation.

Prints, from one run:
- the cost of one activate() of a 15->50->3 network (tanh hidden, linear outputs,
  normalised and clipped inputs, gaussian action noise: evorobotpy2's hopper settings),
  beside the same forward pass written with numpy, as a ratio;
- the share of each generation's time spent outside the evaluation of episodes (asking,
  telling, seeding, bookkeeping), over a few generations of the given ini.

Usage: python bench/bench_core.py [INI] [GENERATIONS]   (default: ini/hopper.ini, 5)
"""

from __future__ import annotations

import os
import platform
import sys
import timeit

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from evorobotpy2.config import load_config  # noqa: E402
from evorobotpy2.evolution import EvolutionRun  # noqa: E402
from evorobotpy2.net import Evonet  # noqa: E402


def numpy_forward(params, x, mean, std, rng):
    """The same network in plain numpy (the reference point of the ratio)."""
    b1, b2 = params[:50], params[50:53]
    w1 = params[53 : 53 + 750].reshape(50, 15)
    w2 = params[803:953].reshape(3, 50)
    z = np.clip((x - mean) / std, -5.0, 5.0)
    h = np.tanh(w1 @ z + b1)
    return (w2 @ h + b2 + rng.standard_normal(3) * 0.01).astype(np.float32)


def bench_activate(repeats: int = 7, number: int = 100_000) -> None:
    net = Evonet(15, 50, 3, bias=1, out_type=3, normalize=1, clip=1, action_noise=1)
    params = net.init_weights(1)
    x = np.random.default_rng(0).standard_normal(15).astype(np.float32)
    mean, std = np.zeros(15), np.ones(15)
    rng = np.random.default_rng(0)
    act = net.activate
    ours = min(timeit.repeat(lambda: act(x), number=number, repeat=repeats)) / number
    ref = min(
        timeit.repeat(
            lambda: numpy_forward(params, x, mean, std, rng), number=number // 10, repeat=repeats
        )
    ) / (number // 10)
    print(f"activate() 15->50->3: {ours * 1e6:.3f} us  (target <= 1 us)")
    print(f"numpy forward pass:   {ref * 1e6:.3f} us  ratio numpy/Evonet {ref / ours:.1f}x")


def bench_generation(ini: str, generations: int) -> None:
    config = load_config(ini)
    run = EvolutionRun(config, seed=1, outdir=os.devnull)
    run.generation()  # warm-up: first resets, imports
    run.state.timing = [0.0, 0.0]
    for _ in range(generations):
        run.generation()
    total, outside = run.state.timing
    run.policy.close()
    share = outside / total
    print(
        f"generation on {config.exp.environment} (popsize {run.popsize}, nparams "
        f"{run.policy.nparams}): {total / generations * 1e3:.1f} ms, of which outside "
        f"evaluation {share * 100:.2f}%  (target < 2%)"
    )


def machine_line() -> str:
    model = "?"
    if os.path.exists("/proc/cpuinfo"):
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    model = line.split(":", 1)[1].strip()
                    break
    cores = os.cpu_count()
    return (
        f"machine: {model}, {platform.machine()}, {cores} cores, Python {platform.python_version()}"
    )


def main() -> None:
    here = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
    ini = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "ini", "hopper.ini")
    generations = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    print(machine_line())
    bench_activate()
    bench_generation(ini, generations)


if __name__ == "__main__":
    main()
