"""``python -m evorobotpy2.report``: the report's command line (:mod:`evorobotpy2.report.cli`);
importing this module runs nothing."""

from .cli import main

if __name__ == "__main__":
    raise SystemExit(main())
