"""``python -m evorobotpy2 COMMAND ARGS``: the commands of bin/ (es, plotstat, plotave,
postevaluate, compare, reproduce, video, heatmap) without depending on where the scripts
were installed, and ``ini`` (the shipped ini files: list, copy one out); the reproduction
pipeline starts its replications this way."""

from __future__ import annotations

import sys

COMMANDS = {
    "es": "evorobotpy2.cli:es_main",
    "plotstat": "evorobotpy2.cli_analysis:plotstat_main",
    "plotave": "evorobotpy2.cli_analysis:plotave_main",
    "postevaluate": "evorobotpy2.cli_analysis:postevaluate_main",
    "compare": "evorobotpy2.cli_analysis:compare_main",
    "reproduce": "evorobotpy2.cli_analysis:reproduce_main",
    "video": "evorobotpy2.cli_analysis:video_main",
    "heatmap": "evorobotpy2.cli_analysis:heatmap_main",
    "ini": "evorobotpy2.cli:ini_main",
}


def main(argv: list[str]) -> int:
    if not argv or argv[0] not in COMMANDS:
        print(f"usage: python -m evorobotpy2 {{{','.join(COMMANDS)}}} ARGS", file=sys.stderr)
        return 2
    import importlib

    module, func = COMMANDS[argv[0]].split(":")
    return getattr(importlib.import_module(module), func)(argv[1:])


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
