"""docs/results.md, built from the archive: the study's claims as data and the tables,
statistics and pictures behind each.

- :mod:`~evorobotpy2.stats` (beside this package: compare.py uses it too): the tests,
  effect sizes and intervals, Holm's correction;
- :mod:`~evorobotpy2.report.verdicts`: what a measurement is, and the one verdict rule;
- :mod:`~evorobotpy2.report.measures`: how each kind of claim is measured from docs/data;
- :mod:`~evorobotpy2.report.protocol2`: figures 5-6 under protocol 2 (docs/reproduce.md);
- :mod:`~evorobotpy2.report.claims`: every claim of the study, and the claims table;
- :mod:`~evorobotpy2.report.datasets`: which archived conditions make each CSV of docs/data;
- :mod:`~evorobotpy2.report.collect`, :mod:`~evorobotpy2.report.derived`,
  :mod:`~evorobotpy2.report.draw`: docs/data and docs/figures from the archive;
- :mod:`~evorobotpy2.report.tables`, :mod:`~evorobotpy2.report.page`: the generated blocks;
- :mod:`~evorobotpy2.report.cli`: ``python -m evorobotpy2.report``.

Invariant: every number on the page comes from docs/data through a generated block, and
docs/data comes from the archive (``--collect docs/runs``); the suite checks the page is
current.
"""
