"""``python -m evorobotpy2.resultspage``: the former name of ``python -m
evorobotpy2.report`` (:mod:`evorobotpy2.report`), kept so that existing commands work."""

from .report.cli import main

if __name__ == "__main__":
    raise SystemExit(main(prog="python -m evorobotpy2.resultspage"))
