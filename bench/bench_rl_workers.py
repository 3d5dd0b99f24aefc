#!/usr/bin/env python3
"""PPO with its environments in this process (-w 1) or in subprocesses (-w 2), side by side:
with torch's threads pinned (``[ALGO] threads = 1``), two processes on two cores are not
slower than one.

    python bench/bench_rl_workers.py [STEPS]   (default 20000; HopperBulletEnv-v0, n_envs 2)
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_core import machine_line  # noqa: E402

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
INI = """[EXP]
environment = HopperBulletEnv-v0
algo = PPO
[ALGO]
maxmsteps = {budget}
evaleach = 1000000
n_envs = 2
n_steps = 512
batch_size = 128
net_arch = 256,256
threads = {threads}
[POLICY]
pepisodes = 1
"""


def rate(ini: str, workers: int, out: str) -> float:
    proc = subprocess.run(
        [
            sys.executable,
            os.path.join(HERE, "bin", "es.py"),
            "-f",
            ini,
            "-w",
            str(workers),
            "-o",
            out,
        ],
        capture_output=True,
        text=True,
        check=True,
    )
    return float(re.search(r"Simulation time: \S+, (\d+) steps/s", proc.stdout).group(1))


def main() -> None:
    steps = int(sys.argv[1]) if len(sys.argv) > 1 else 20000
    print(machine_line())
    with tempfile.TemporaryDirectory() as tmp:
        results = {}
        for threads in (1, 2):
            ini = os.path.join(tmp, f"ppo{threads}.ini")
            with open(ini, "w") as fh:
                fh.write(INI.format(budget=steps / 1e6, threads=threads))
            for workers in (1, 2):
                results[(threads, workers)] = rate(
                    ini, workers, os.path.join(tmp, f"{threads}{workers}")
                )
    for (threads, workers), r in results.items():
        print(
            f"PPO HopperBulletEnv-v0, n_envs 2, torch threads {threads}, -w {workers}: "
            f"{r:.0f} steps/s"
        )
    print(
        f"-w 2 / -w 1 with one torch thread: {results[(1, 2)] / results[(1, 1)]:.2f}x "
        f"(target >= 1.0); with two: {results[(2, 2)] / results[(2, 1)]:.2f}x"
    )


if __name__ == "__main__":
    main()
