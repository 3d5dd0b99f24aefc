#!/usr/bin/env python3
"""PPO's cost per environment step under the two readings of the study's rollout, measured
side by side in one run, on one core: reading 1 (the whole rollout in one environment,
``n_envs = 1``) against reading 2 (the rollout per environment, in the zoo's 16 or
slimevolleygym's 8 environments), and slimevolleygym's own PPO settings (the pipeline's
control), each trained from its study ini for the same short budget, post-evaluations
included as the inis set them.

The pairs run alternately (1, N, 1, N, ...: ``--rounds``), so that a drift of the machine's
speed falls on both; each run is its own ``es.py`` process with one torch thread. Printed:
steps per second (wall and CPU) of each, and reading 2's over reading 1's.

    python bench/bench_ppo_envs.py [--steps 60000] [--rounds 2] [--only walker2d slime]
                                   [--csv docs/data/ppo_costs.csv]
"""

import argparse
import os
import resource
import statistics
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

# problem -> the inis compared (reading 1 first).
PAIRS = {
    "hopper": ("hopper_v0_ppo.ini", "hopper_v0_ppo_zoo.ini"),
    "walker2d": ("walker2d_v0_ppo.ini", "walker2d_v0_ppo_zoo.ini"),
    "slime": (
        "slimevolley_ppo.ini",
        "slimevolley_ppo_zoo.ini",
        "slimevolley_ppo_slimevolleygym.ini",
    ),
}


def train(
    ini: str, steps: int, tmp: str, tag: str, settings: dict[str, str] | None = None
) -> tuple[int, float, float]:
    """(steps, wall seconds, CPU seconds) of one short run of ``ini`` (with ``settings``
    over its keys)."""
    config = load_config(
        os.path.join(HERE, "ini", "study", ini), {"maxmsteps": str(steps / 1e6), **(settings or {})}
    )
    path = os.path.join(tmp, f"{tag}_{ini}")
    with open(path, "w") as fh:
        fh.write(config.ini_text())
    out = os.path.join(tmp, f"{tag}_{ini[:-4]}")
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t = time.perf_counter()
    subprocess.run(
        [sys.executable, os.path.join(HERE, "bin", "es.py"), "-f", path, "-o", out],
        capture_output=True,
        text=True,
        check=True,
    )
    wall = time.perf_counter() - t
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return int(read_stat(os.path.join(out, "statS1.npy"))[-1, 0]), wall, cpu


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--steps", type=int, default=60000, help="steps per run (60000)")
    p.add_argument("--rounds", type=int, default=2, help="runs of each ini, alternated (2)")
    p.add_argument("--only", nargs="+", choices=sorted(PAIRS), default=sorted(PAIRS))
    p.add_argument("--csv", help="also write the medians to this CSV")
    args = p.parse_args()
    print(machine_line())
    results: dict[str, list[tuple[float, float]]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        for problem in args.only:
            for r in range(args.rounds):
                for ini in PAIRS[problem]:
                    steps, wall, cpu = train(ini, args.steps, tmp, f"r{r}")
                    results.setdefault(ini, []).append((steps / wall, steps / cpu))
                    print(
                        f"  {ini:40s} round {r + 1}: {steps / wall:7.0f} steps/s wall, "
                        f"{steps / cpu:7.0f} per CPU second",
                        flush=True,
                    )
    print("\nini                                      steps/s (median wall, CPU)  x reading 1")
    rows = []
    for problem in args.only:
        base = statistics.median(w for w, _ in results[PAIRS[problem][0]])
        for ini in PAIRS[problem]:
            wall = statistics.median(w for w, _ in results[ini])
            cpu = statistics.median(c for _, c in results[ini])
            n_envs = load_config(os.path.join(HERE, "ini", "study", ini)).algo.n_envs
            rows.append((ini, n_envs, wall, cpu, wall / base))
            print(f"{ini:40s} {wall:8.0f} {cpu:8.0f}   {wall / base:6.2f}x")
    if args.csv:
        with open(args.csv, "w") as fh:
            fh.write("ini,n_envs,steps_per_second,steps_per_cpu_second,ratio_to_reading1\n")
            for ini, n, wall, cpu, ratio in rows:
                fh.write(f"{ini},{n},{wall:.0f},{cpu:.0f},{ratio:.2f}\n")


if __name__ == "__main__":
    main()
