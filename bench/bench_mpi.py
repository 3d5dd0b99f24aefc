#!/usr/bin/env python3
"""OpenAI-ES throughput on 1 and 2 MPI processes, dynamic against static dealing, and the
start-up time to the first generation, measured side by side in one run.

Trains OpenAI-ES on HopperBulletEnv-v5 (ini/hopper.ini with a short budget) with ``-w 1``,
``-w 2`` (dynamic dealing, the default) and ``-w 2`` with static round-robin dealing
(``EVOROBOTPY2_DEALING=static``), interleaved, and prints each one's environment steps per
second (from its closing line), the seconds from the command to its first progress line,
and the speed-ups. Target: at least 1.85x the steps/s of ``-w 1`` with ``-w 2`` on an idle
2-core machine.

Usage: python bench/bench_mpi.py [MSTEPS] [ROUNDS]   (default 0.15 million steps, 2 rounds)
"""

from __future__ import annotations

import os
import re
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_core import machine_line  # noqa: E402

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ES = os.path.join(HERE, "bin", "es.py")
SETUPS = {"-w 1": (1, "dynamic"), "-w 2 dynamic": (2, "dynamic"), "-w 2 static": (2, "static")}


def run(ini: str, workers: int, dealing: str, outdir: str) -> tuple[float, float, float]:
    """(steps/s, % outside evaluation, seconds to the first generation)."""
    env = dict(os.environ, EVOROBOTPY2_DEALING=dealing)
    cmd = [sys.executable, ES, "-f", ini, "-s", "1", "-w", str(workers), "-o", outdir]
    start = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, text=True, env=env)
    first = None
    out = []
    for line in proc.stdout:
        out.append(line)
        if first is None and line.startswith("Seed "):
            first = time.monotonic() - start
    if proc.wait() != 0:
        raise SystemExit(f"{' '.join(cmd)} failed")
    m = re.search(r"Simulation time: \S+, (\d+) steps/s, ([\d.]+)% of generation", "".join(out))
    return float(m.group(1)), float(m.group(2)), first


def two_at_once(ini: str, outdir: str) -> float:
    """Total steps/s of two independent -w 1 runs side by side: what two processes can do
    on this machine at all (the ceiling of any dealing)."""
    procs = [
        subprocess.Popen(
            [sys.executable, ES, "-f", ini, "-s", str(s), "-o", os.path.join(outdir, str(s))],
            stdout=subprocess.PIPE,
            text=True,
        )
        for s in (1, 2)
    ]
    total = 0.0
    for p in procs:
        out, _ = p.communicate()
        total += float(re.search(r"Simulation time: \S+, (\d+) steps/s", out).group(1))
    return total


def main() -> None:
    msteps = sys.argv[1] if len(sys.argv) > 1 else "0.15"
    rounds = int(sys.argv[2]) if len(sys.argv) > 2 else 2
    with open(os.path.join(HERE, "ini", "hopper.ini")) as fh:
        text = re.sub(r"(?m)^maxmsteps\s*=.*$", f"maxmsteps = {msteps}", fh.read())
    print(machine_line())
    best: dict[str, tuple[float, float, float]] = {}
    with tempfile.TemporaryDirectory() as tmp:
        ini = os.path.join(tmp, "hopper.ini")
        with open(ini, "w") as fh:
            fh.write(text)
        ceiling = 0.0
        for r in range(
            rounds
        ):  # interleaved, the order reversed every other round: the machine is noisy
            order = list(SETUPS.items())
            for name, (workers, dealing) in order if r % 2 == 0 else order[::-1]:
                got = run(ini, workers, dealing, os.path.join(tmp, f"{r}{workers}{dealing}"))
                if name not in best or got[0] > best[name][0]:
                    best[name] = got
            ceiling = max(ceiling, two_at_once(ini, os.path.join(tmp, f"two{r}")))
    for name, (rate, outside, first) in best.items():
        print(
            f"HopperBulletEnv-v5, {msteps} M steps, {name}: {rate:.0f} steps/s, "
            f"{outside:.2f}% of generation time outside evaluation, first generation after "
            f"{first:.2f} s"
        )
    base = best["-w 1"][0]
    print(
        f"two independent -w 1 runs at once: {ceiling:.0f} steps/s in all, "
        f"{ceiling / base:.2f}x one (what two processes can do here)"
    )
    print(
        f"speed-up with 2 processes, dynamic dealing: {best['-w 2 dynamic'][0] / base:.2f}x "
        f"(target >= 1.85x); static dealing: {best['-w 2 static'][0] / base:.2f}x"
    )


if __name__ == "__main__":
    main()
