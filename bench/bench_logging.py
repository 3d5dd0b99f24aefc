#!/usr/bin/env python3
"""The cost of the live logs (``progressS{seed}.csv``, TensorBoard events) against the
generation they are written for, measured side by side in one run:

- one OpenAI-ES generation of ``ini/study/hopper_v5.ini`` (population 40, the study's
  network), timed over GENERATIONS generations of a real run, without a TensorBoard folder;
- one record's log: the CSV row (written and flushed) alone, and the row with the seven
  TensorBoard scalars (tensorboardX, when the tensorboard extra is installed), timed over
  REPEATS records;

and prints each log's share of a generation (the issue's bound: 1%). The writer's first
record also imports tensorboardX and opens the event file (once per run): printed apart.

    python bench/bench_logging.py [GENERATIONS [REPEATS]]      (default 10, 2000)
"""

import os
import sys
import tempfile
import time

for _name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from bench_core import machine_line  # noqa: E402

from evorobotpy2.config import load_config  # noqa: E402
from evorobotpy2.evolution import EvolutionRun  # noqa: E402
from evorobotpy2.files import RunPaths  # noqa: E402
from evorobotpy2.runlog import RunLog  # noqa: E402


def generation_seconds(generations: int, folder: str) -> float:
    config = load_config(os.path.join(HERE, "ini", "study", "hopper_v5.ini"))
    run = EvolutionRun(config, 1, folder)
    run.generation()  # the first one builds what later ones reuse
    start = time.perf_counter()
    for _ in range(generations):
        run.generation()
    return (time.perf_counter() - start) / generations


def record_seconds(repeats: int, folder: str, tensorboard: str) -> tuple[float, float]:
    """(first record, each later record) of a RunLog, in seconds."""
    log = RunLog(RunPaths(folder, 1), tensorboard)
    stat = (1000.0, 900.0, 850.0, 300.0, 0.17)

    def write(k: int) -> None:
        log.write(generation=k, steps=40000 * k, stat=stat, postevaluation=850.0, steps_per_s=9000)

    start = time.perf_counter()
    write(1)
    first = time.perf_counter() - start
    start = time.perf_counter()
    for k in range(2, repeats + 2):
        write(k)
    each = (time.perf_counter() - start) / repeats
    log.close()
    return first, each


def main() -> None:
    generations = int(sys.argv[1]) if len(sys.argv) > 1 else 10
    repeats = int(sys.argv[2]) if len(sys.argv) > 2 else 2000
    print(machine_line())
    with tempfile.TemporaryDirectory() as tmp:
        gen = generation_seconds(generations, os.path.join(tmp, "run"))
        print(f"Hopper generation (study settings): {gen * 1000:.1f} ms ({generations} timed)")
        first, each = record_seconds(repeats, os.path.join(tmp, "csv"), "")
        print(f"progress CSV row: {each * 1e6:.1f} us = {each / gen:.4%} of a generation")
        try:
            import tensorboardX  # noqa: F401
        except ImportError:
            print("TensorBoard: not measured (the tensorboard extra is not installed)")
            return
        first, each = record_seconds(repeats, os.path.join(tmp, "tb"), os.path.join(tmp, "events"))
        print(
            f"progress CSV row + 7 TensorBoard scalars: {each * 1e6:.1f} us = "
            f"{each / gen:.4%} of a generation (first record, with the import and the "
            f"event file: {first * 1000:.0f} ms, once per run)"
        )


if __name__ == "__main__":
    main()
