"""What a claims row is (:class:`Claim`), the names its rows share (datasets, budgets, the
analysis plan's rule sets of each kind of row), and :func:`_c`; the rows themselves are in
``rows_*.py``, one file per part of the study, and :data:`~evorobotpy2.report.inventory.CLAIMS`
joins them in the study's order."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from . import answers as a
from .verdicts import Measurement

P34_H, P34_W, P34_B = (
    "figures34_hopper_posteval.csv",
    "figures34_walker2d_posteval.csv",
    "figures34_bipedal_posteval.csv",
)
F2_H, F2_W = "figure2_hopper_posteval.csv", "figure2_walker2d_posteval.csv"
TWO_M, TEN_M = "2·10⁶ steps", "10⁷ steps"


@dataclass(frozen=True)
class Claim:
    figure: str
    family: str  # the Holm family
    claim: str  # in our words
    reported: str  # what the study reports
    measure: Callable[[str], Measurement] | None  # None: not run here
    conditions: tuple[tuple[str, str], ...]  # (reproduce.py figure, condition) behind it
    budget: str
    note: str = ""  # said when it is not run, after its cost
    tests: str = ""  # what the test verdict is of, where the answer is not the test's
    answer: a.Answering = a.generic  # the plain answer (report/answers.py)
    rules: tuple[str, ...] = ()  # the analysis plan's rules it uses (report/plan.py)


# The plan's rules (report/plan.py) each kind of row uses.
TEST = ("U1", "S1", "H1", "A1")
ROBUST = TEST + ("M1",)
BEHAVIOUR = ("U1", "B1", "S1", "H1", "A1", "A2", "B5")
PPO_BEHAVIOUR = BEHAVIOUR + ("C1",)
PPO_TEST = TEST + ("C1",)
BIPEDAL = ("U1", "B1", "B4", "S1", "H1", "A1", "A2", "B5")
HEAD_TO_HEAD = ("U1", "S1", "S2", "H2", "A1", "A2", "C1")
SLIME_PPO = ("U1", "S1", "H3", "A1", "C1", "C2")
PROTOCOL2 = ("U1", "P2", "A1")
MIRROR = ("U1", "S1", "S2", "H1", "A1", "C1")  # figure 4's mirror rows, added 22 December
SLIME_H2H = ("U1", "S1", "S2", "N1", "A1", "C1", "P2")  # the Slime head-to-heads (N1)


def conditions(figure: str, *names: str) -> tuple[tuple[str, str], ...]:
    return tuple((figure, n) for n in names)
