#!/usr/bin/env python3
"""postevaluate.py with one and with two processes on the same two agents, side by side.

The two agents are evorobotpy2's Hopper genotype (tests/data/replay) under two seeds; each
is evaluated for EPISODES episodes.

    python bench/bench_postevaluate.py [EPISODES]     (default 10)
"""

import os
import shutil
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_core import machine_line  # noqa: E402


def main():
    episodes = sys.argv[1] if len(sys.argv) > 1 else "10"
    print(machine_line())
    data = os.path.join(HERE, "tests", "data", "replay")
    times = {}
    with tempfile.TemporaryDirectory() as tmp:
        runs = os.path.join(tmp, "hopper")
        os.makedirs(runs)
        shutil.copy(os.path.join(data, "hopper_det.ini"), runs)
        for seed in (1, 2):
            shutil.copy(
                os.path.join(data, "hopper_v5_bestgS1.npy"), os.path.join(runs, f"bestgS{seed}.npy")
            )
        for workers in ("1", "2"):
            t = time.perf_counter()
            subprocess.run(
                [
                    sys.executable,
                    os.path.join(HERE, "bin", "postevaluate.py"),
                    runs,
                    "-e",
                    episodes,
                    "-w",
                    workers,
                    "-o",
                    os.path.join(tmp, f"w{workers}.csv"),
                ],
                capture_output=True,
                text=True,
                check=True,
            )
            times[workers] = time.perf_counter() - t
        same = open(os.path.join(tmp, "w1.csv")).read() == open(os.path.join(tmp, "w2.csv")).read()
    print(
        f"postevaluate.py, 2 agents x {episodes} episodes: -w 1 {times['1']:.1f} s, "
        f"-w 2 {times['2']:.1f} s: {times['1'] / times['2']:.2f}x; same CSV: {same}"
    )


if __name__ == "__main__":
    main()
