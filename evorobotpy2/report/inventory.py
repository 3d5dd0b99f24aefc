"""The study's claims as data, in the study's order, one row each (:data:`CLAIMS`): what
the study reports, in our words; how this project measures it (a function of docs/data,
:mod:`evorobotpy2.report.measures`), or None where it is not run here; the conditions
behind it (for its cost and its command); its family (Holm's correction runs within each
figure's claims; protocol 2 and the added head-to-heads correct their own); and the
analysis plan's rules it uses (:mod:`evorobotpy2.report.plan`).

Where the study's text makes one sentence of several claims, they are split (a claim per
robot, "walks without" apart from "fails with"); where it speaks of every algorithm on
BipedalWalkerHardcore, the row measures the one run here and says so. The rows are in
``rows_noise.py`` (figures 1-2), ``rows_incentive.py`` (figures 3-4), ``rows_slime.py``
(figures 5-6) and ``rows_sections.py`` (sections 2-3).
"""

from __future__ import annotations

import dataclasses

from . import rows_incentive, rows_noise, rows_sections, rows_slime
from .claim import Claim

__all__ = ["CLAIMS", "Claim"]

# Amendments that moved rows out of a Holm family change every member's adjusted p: each
# member names them, so that its answer under the family first fixed is shown too.
FAMILY_RULES = {
    "figure 2": ("H4",),
    "figure 2, no difference": ("H4",),
    "figures 3-4": ("H2",),
}
CLAIMS = [
    dataclasses.replace(
        c, rules=c.rules + tuple(k for k in FAMILY_RULES.get(c.family, ()) if k not in c.rules)
    )
    for c in (*rows_noise.ROWS, *rows_incentive.ROWS, *rows_slime.ROWS, *rows_sections.ROWS)
]
