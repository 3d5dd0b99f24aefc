#!/usr/bin/env python3
"""Whole OpenAI-ES training runs on evorobotpy2's C++ worlds, evorobotpy2's own es.py
against this project's, side by side in one run: each of evorobotpy2's ``ErDpole.ini`` and
``ErDiscrim.ini`` (its ``xdpole/`` and ``xdiscrim/`` files, with only the budget changed)
trained from seed 1 by both, on one core (``-w 1``: no MPI), in alternated rounds; the
steps per CPU second of each run (its own step count over the CPU time of its process,
start-up included) and their ratio, medians of the rounds.

The reference is evorobotpy2 built beside the project (not part of it): its ``lib/``
modules (``net``, ``ErDpole``, ``ErDiscrim``; Cython and GSL from Debian's ``libgsl-dev``,
``python setupevonet.py build_ext --inplace`` and so on) copied into its ``bin/``, which
holds its es.py, run as its users run it: ``python es.py -f INI -s 1`` in a run folder
holding the ini and its folder's sampled tables.

    python bench/bench_er_training.py --evorobotpy2 /tmp/evo [--msteps 5] [--rounds 3]
                                      [--only ErDpole ErDiscrim]
"""

import argparse
import glob
import os
import re
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from bench_core import machine_line  # noqa: E402

INIS = {"ErDpole": "xdpole/ErDpole.ini", "ErDiscrim": "xdiscrim/ErDiscrim.ini"}


def budget_ini(source: str, target: str, msteps: float) -> None:
    """``source`` with ``maxmsteps`` set to ``msteps`` (the only change)."""
    with open(source) as fh:
        text = fh.read()
    text, n = re.subn(r"(?mi)^maxmsteps\s*=.*$", f"maxmsteps = {msteps:g}", text)
    if n != 1:
        raise SystemExit(f"{source}: expected one maxmsteps line")
    with open(target, "w") as fh:
        fh.write(text)


def timed(command: list[str], cwd: str) -> tuple[float, float]:
    """(CPU seconds of the child, wall seconds) of ``command`` run in ``cwd``."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    proc = subprocess.run(command, cwd=cwd, capture_output=True, text=True)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(command)} failed:\n{proc.stdout[-2000:]}{proc.stderr[-2000:]}")
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return cpu, wall


def final_steps(folder: str) -> float:
    """The last generation's step count in ``statS1.npy`` (both tools: 6 values a row)."""
    return float(np.load(os.path.join(folder, "statS1.npy")).reshape(-1, 6)[-1, 0])


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--evorobotpy2", required=True, help="evorobotpy2's tree (bin/ built)")
    p.add_argument("--msteps", type=float, default=5.0, help="million steps a run (5)")
    p.add_argument("--rounds", type=int, default=3, help="alternated rounds (3)")
    p.add_argument("--only", nargs="+", choices=list(INIS), default=list(INIS))
    args = p.parse_args()
    evo = os.path.abspath(args.evorobotpy2)
    theirs_es = os.path.join(evo, "bin", "es.py")
    ours_es = os.path.join(HERE, "bin", "es.py")
    print(machine_line())
    print(
        f"whole es.py runs, seed 1, {args.msteps:g} million steps, one core; steps per CPU second"
    )
    header = f"{'ini':10s} {'evorobotpy2':>12s} {'here':>10s}  here / evorobotpy2"
    print(header + "   (wall s: theirs/here)")
    for name in args.only:
        theirs, ours, walls = [], [], []
        for _ in range(args.rounds):  # alternated, so that a drift of the machine falls on both
            row = []
            for who, script in (("theirs", theirs_es), ("ours", ours_es)):
                with tempfile.TemporaryDirectory() as run:
                    ini = os.path.join(run, f"{name}.ini")
                    source = os.path.join(evo, INIS[name])
                    budget_ini(source, ini, args.msteps)
                    # evorobotpy2 reads its sampled tables from the run folder, as its
                    # users run it in the ini's folder, which holds them
                    for table in glob.glob(os.path.join(os.path.dirname(source), "*.sample")):
                        shutil.copy(table, run)
                    command = [sys.executable, script, "-f", ini, "-s", "1"]
                    if who == "ours":
                        command += ["-o", run]
                    cpu, wall = timed(command, run)
                    rate = final_steps(run) / cpu
                    (theirs if who == "theirs" else ours).append(rate)
                    row.append(wall)
            walls.append(row)
        a, b = statistics.median(theirs), statistics.median(ours)
        wall = ", ".join(f"{t:.1f}/{o:.1f}" for t, o in walls)
        print(f"{name:10s} {a:12,.0f} {b:10,.0f}  {b / a:8.2f}x            ({wall})", flush=True)


if __name__ == "__main__":
    main()
