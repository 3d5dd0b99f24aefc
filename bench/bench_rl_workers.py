#!/usr/bin/env python3
"""PPO with its environments in this process (-w 1) or one subprocess each (-w n_envs), side
by side, with torch's threads pinned (``[ALGO] threads``) or not: HopperBulletEnv-v0 and
HumanoidBulletEnv-v0 with 2 environments, Breakout with the zoo's 8.

    python bench/bench_rl_workers.py [STEPS]   (default 20000)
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
environment = {env}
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
    sys.path.insert(0, HERE)
    from evorobotpy2.config import load_config

    cases = []
    with tempfile.TemporaryDirectory() as tmp:
        for env in ("HopperBulletEnv-v0", "HumanoidBulletEnv-v0"):
            for threads in (1, 2):
                ini = os.path.join(tmp, f"{env}{threads}.ini")
                with open(ini, "w") as fh:
                    fh.write(INI.format(env=env, budget=steps / 1e6, threads=threads))
                cases.append((f"{env}, n_envs 2, torch threads {threads}", ini, 2))
        breakout = load_config(
            os.path.join(HERE, "ini", "study", "breakout_ppo.ini"),
            {
                "maxmsteps": str(steps / 1e6),
                "evaleach": "1000000",
                "pepisodes": "1",
                "maxsteps": "500",
            },
        )
        ini = os.path.join(tmp, "breakout.ini")
        with open(ini, "w") as fh:
            fh.write(breakout.ini_text())
        cases.append(("ALE/Breakout-v5, n_envs 8, torch threads 1", ini, 8))
        for name, ini, n in cases:
            one = rate(ini, 1, os.path.join(tmp, name + "1"))
            many = rate(ini, n, os.path.join(tmp, name + "n"))
            print(
                f"PPO {name}: -w 1 {one:.0f} steps/s, -w {n} {many:.0f} steps/s: {many / one:.2f}x"
            )


if __name__ == "__main__":
    main()
