#!/usr/bin/env python3
"""What a million environment steps cost each algorithm on Hopper, on one core, measured
in one run: wall-clock seconds and CPU seconds (the study's section 2 argues about compute,
not only samples).

Each algorithm trains HopperBulletEnv-v5 from its study ini (OpenAI-ES, PPO, TD3, SAC),
for a short budget (TD3 and SAC learning from step 1,000 so that the measured steps
include their updates), and the cost is scaled to a million steps.

    python bench/bench_costs.py [SCALE]     (default 1: 100k steps for ES, 30k for RL)
"""

import os
import resource
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from bench_core import machine_line  # noqa: E402

from evorobotpy2.config import load_config  # noqa: E402
from evorobotpy2.results import read_stat  # noqa: E402

RUNS = {
    "OpenAI-ES": ("hopper_v5.ini", 0.1, {}),
    "PPO": ("hopper_v5_ppo.ini", 0.03, {"evaleach": "1000000"}),
    "TD3": ("hopper_v5_td3.ini", 0.03, {"evaleach": "1000000", "learning_starts": "1000"}),
    "SAC": ("hopper_v5_sac.ini", 0.02, {"evaleach": "1000000", "learning_starts": "1000"}),
}


def main():
    scale = float(sys.argv[1]) if len(sys.argv) > 1 else 1.0
    print(machine_line())
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for name, (ini, budget, extra) in RUNS.items():
            config = load_config(
                os.path.join(HERE, "ini", "study", ini), {"maxmsteps": str(budget * scale), **extra}
            )
            path = os.path.join(tmp, ini)
            with open(path, "w") as fh:
                fh.write(config.ini_text())
            before = resource.getrusage(resource.RUSAGE_CHILDREN)
            t = time.perf_counter()
            subprocess.run(
                [
                    sys.executable,
                    os.path.join(HERE, "bin", "es.py"),
                    "-f",
                    path,
                    "-o",
                    os.path.join(tmp, name),
                ],
                capture_output=True,
                text=True,
                check=True,
            )
            wall = time.perf_counter() - t
            after = resource.getrusage(resource.RUSAGE_CHILDREN)
            cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
            steps = int(read_stat(os.path.join(tmp, name, "statS1.npy"))[-1, 0])
            rows.append((name, steps, wall, cpu))
    base = rows[0][2] / rows[0][1]
    print("algorithm   seconds per million steps (wall, CPU)   x OpenAI-ES (wall)")
    for name, steps, wall, cpu in rows:
        per = 1e6 / steps
        print(f"{name:10s} {wall * per:10.0f} {cpu * per:10.0f}   {wall / steps / base:8.1f}x")


if __name__ == "__main__":
    main()
