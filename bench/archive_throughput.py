#!/usr/bin/env python3
"""The throughputs the archive's replications were trained at, per condition and machine,
from their ``provenanceS{seed}.json`` (the steps per second of the run that finished each,
by the wall clock of its one process): what ``figures.STEPS_PER_SECOND`` quotes.

    python bench/archive_throughput.py [ARCHIVE] [CONDITION ...]

Replications stored before provenance was kept are counted as "without provenance".
"""

import glob
import json
import os
import statistics
import sys
from collections import defaultdict

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def main() -> None:
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.join(HERE, "docs", "runs")
    wanted = set(sys.argv[2:])
    for folder in sorted(glob.glob(os.path.join(root, "*", ""))):
        condition = os.path.basename(os.path.dirname(folder))
        if wanted and condition not in wanted:
            continue
        stats = glob.glob(os.path.join(folder, "statS*.npy"))
        if not stats:
            continue
        by_machine = defaultdict(list)
        for path in glob.glob(os.path.join(folder, "provenanceS*.json")):
            with open(path) as fh:
                made = json.load(fh)
            if made.get("training"):
                by_machine[made["machine"]["cpu"]].append(made["training"]["steps_per_second"])
        measured = sum(len(v) for v in by_machine.values())
        print(f"{condition}: {len(stats)} replications, {len(stats) - measured} without provenance")
        for cpu, rates in sorted(by_machine.items()):
            print(
                f"  {cpu}: {len(rates)} runs, median {statistics.median(rates):,.0f} steps/s "
                f"(from {min(rates):,.0f} to {max(rates):,.0f})"
            )


if __name__ == "__main__":
    main()
