#!/usr/bin/env python3
"""What a million environment steps cost each algorithm on Hopper, on one core, measured
in one run: wall-clock seconds and CPU seconds (the study's section 2 argues about compute,
not only samples).

Each algorithm trains HopperBulletEnv-v5 from its study ini (OpenAI-ES, PPO under its
three readings (docs/reproduce.md), TD3, SAC),
for a short budget (TD3 and SAC learning from step 1,000 so that the measured steps
include their updates), and the cost is scaled to a million steps. PPO and SAC run twice,
before and after the speedups that keep their numbers (``[ALGO] speedups = 0`` and ``1``:
torch's foreach Adam, no argument validation in torch's distributions), one after the
other in the same run, and the script checks that both give the same statS.

    python bench/bench_costs.py [SCALE] [--csv docs/data/costs.csv]
                                            (default 1: 100k steps for ES, 30k for RL)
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

OFF_POLICY = {"evaleach": "1000000", "learning_starts": "1000"}
RUNS = {
    "OpenAI-ES": ("hopper_v5.ini", 0.1, {}),
    "PPO before": ("hopper_v5_ppo.ini", 0.03, {"evaleach": "1000000", "speedups": "0"}),
    "PPO": ("hopper_v5_ppo.ini", 0.03, {"evaleach": "1000000", "speedups": "1"}),
    # PPO reading 2 (docs/reproduce.md): the same settings in the zoo's 16 environments.
    "PPO-zoo": ("hopper_v5_ppo_zoo.ini", 0.03, {"evaleach": "1000000", "speedups": "1"}),
    # PPO reading 3: reading 2 at the zoo's learning rate (the same computation per step).
    "PPO-zoolr": ("hopper_v5_ppo_zoolr.ini", 0.03, {"evaleach": "1000000", "speedups": "1"}),
    "TD3": ("hopper_v5_td3.ini", 0.03, OFF_POLICY),
    "SAC before": ("hopper_v5_sac.ini", 0.02, {**OFF_POLICY, "speedups": "0"}),
    "SAC": ("hopper_v5_sac.ini", 0.02, {**OFF_POLICY, "speedups": "1"}),
}


def main():
    args = sys.argv[1:]
    csv_path = None
    if "--csv" in args:
        at = args.index("--csv")
        csv_path = args[at + 1]
        del args[at : at + 2]
    scale = float(args[0]) if args else 1.0
    print(machine_line())
    rows, stats = [], {}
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
            stat = read_stat(os.path.join(tmp, name, "statS1.npy"))
            stats[name] = stat
            rows.append((name, int(stat[-1, 0]), wall, cpu))
    base = rows[0][2] / rows[0][1]
    print("algorithm    seconds per million steps (wall, CPU)   x OpenAI-ES (wall)")
    for name, steps, wall, cpu in rows:
        per = 1e6 / steps
        print(f"{name:11s} {wall * per:10.0f} {cpu * per:10.0f}   {wall / steps / base:8.1f}x")
    timing = {name: wall / steps for name, steps, wall, _ in rows}
    if csv_path:
        with open(csv_path, "w") as fh:
            fh.write("algorithm,seconds_per_million_steps,cpu_seconds_per_million_steps\n")
            for name, steps, wall, cpu in rows:
                fh.write(f"{name},{wall * 1e6 / steps:.1f},{cpu * 1e6 / steps:.1f}\n")
    for algo in ("PPO", "SAC"):
        same = (stats[algo] == stats[f"{algo} before"]).all()
        print(
            f"{algo}: after/before {timing[algo] / timing[f'{algo} before']:.2f}x the time, "
            f"statS {'identical' if same else 'DIFFERENT'}"
        )


if __name__ == "__main__":
    main()
