#!/usr/bin/env python3
"""ES throughput with 1 and 2 MPI workers, measured in one run.

Trains OpenAI-ES on HopperBulletEnv-v5 (ini/hopper.ini with a short budget) with ``-w 1``
and ``-w 2`` back to back, and prints from each run's closing line the environment steps per
second and the share of generation time spent outside evaluation. Targets (issue 5): at
least 1.8x the throughput with 2 workers on a 2-core machine, under 3% outside evaluation.

Usage: python bench/bench_mpi.py [MSTEPS] [ROUNDS]   (default 0.15 million steps, 2 rounds)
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
ES = os.path.join(HERE, "bin", "es.py")


def run(ini: str, workers: int, outdir: str) -> tuple[float, float]:
    proc = subprocess.run(
        [sys.executable, ES, "-f", ini, "-s", "1", "-w", str(workers), "-o", outdir],
        capture_output=True,
        text=True,
        check=True,
    )
    m = re.search(r"Simulation time: \S+, (\d+) steps/s, ([\d.]+)% of generation", proc.stdout)
    return float(m.group(1)), float(m.group(2))


def main() -> None:
    msteps = sys.argv[1] if len(sys.argv) > 1 else "0.15"
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 2
    with open(os.path.join(HERE, "ini", "hopper.ini")) as fh:
        text = re.sub(r"(?m)^maxmsteps\s*=.*$", f"maxmsteps = {msteps}", fh.read())
    print(machine_line())
    best: dict[int, tuple[float, float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        ini = os.path.join(tmp, "hopper.ini")
        with open(ini, "w") as fh:
            fh.write(text)
        for _ in range(rounds):  # interleaved: the machine is noisy
            for workers in (1, 2):
                rate, outside = run(ini, workers, os.path.join(tmp, f"w{workers}"))
                if workers not in best or rate > best[workers][0]:
                    best[workers] = (rate, outside)
    for workers, (rate, outside) in sorted(best.items()):
        print(
            f"HopperBulletEnv-v5, {msteps} M steps, -w {workers}: {rate:.0f} steps/s, "
            f"{outside:.2f}% of generation time outside evaluation (target < 3%)"
        )
    print(f"speed-up with 2 workers: {best[2][0] / best[1][0]:.2f}x  (target >= 1.8x)")


if __name__ == "__main__":
    main()
