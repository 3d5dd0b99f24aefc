"""The one rule that turns a measurement into a verdict, and what a measurement is.

A :class:`Measurement` says what was measured (with n), which test, its raw p (and, where
the test belongs to a family corrected elsewhere, its adjusted p), the effect with its
interval, whether the data went the study's way, and the smallest p the test can give at
these n. :func:`verdict` is the page's only rule:

- no data: "not run";
- a cost (a ratio, no test): "yes" when it goes the study's way, "no (the other way)";
- a synthesis of other rows (no test of its own): "agrees (no test)" or "disagrees";
- a test that cannot reach α at these n (its smallest p ≥ α): "underpowered";
- a claim of no difference ("same"): "yes (no difference found)" when p ≥ α (the raw p:
  correcting would only favour the claim), "no (they differ)";
- a claim of a difference or of a behaviour: with the adjusted p < α, "yes" in the study's
  direction and "no (the other way)" against it; otherwise "no (direction only)" or "no
  (not significant, the other way)".
"""

from __future__ import annotations

import math
from dataclasses import dataclass

ALPHA = 0.05

# Behaviour of a locomotor replication's best agent, from its post-evaluation means: the
# episodes run to the time limit unless the robot falls (docs/results.md says when this
# rule was fixed relative to the runs).
STILL_METRES = 1.0
# BipedalWalkerHardcore's course: from the start (x = 4.67) to where gymnasium ends the
# episode as a success (x = 88.67), TERRAIN_STEP x (TERRAIN_LENGTH - TERRAIN_GRASS -
# TERRAIN_STARTPAD / 2). Its second, stricter walking reading is a tenth of it (stated
# before seeds 4-10 of its runs: docs/reproduce.md, figures 3 and 4).
BIPEDAL_COURSE = 84.0
BIPEDAL_WALKS = BIPEDAL_COURSE / 10

KINDS = ("difference", "share", "same", "cost", "synthesis")


def behaviour(
    distance: float, steps: float, full_episode: float = 1000, moves_at: float = STILL_METRES
) -> str:
    """stands: less than ``moves_at`` (1 m) and the whole episode; falls: less than it and
    the episode ended early (a fall); moves: ``moves_at`` or more."""
    if distance >= moves_at:
        return "moves"
    return "stands" if steps >= full_episode else "falls"


@dataclass(frozen=True)
class Measurement:
    text: str  # what was measured, with n
    kind: str  # one of KINDS
    direction: bool | None  # the study's way? None: no data
    test: str = ""  # the test's name
    n: str = ""  # "10 vs 10", "10 pairs", "3"
    p: float | None = None  # raw, two-sided
    adjusted: float | None = None  # given when the family is corrected by the measure itself
    effect: str = ""  # the effect size and its 95% interval, formatted
    smallest_p: float | None = None  # the smallest p the test can give at these n
    beside: str = ""  # other readings or secondary measures shown in the same row
    p_exact: float | None = None  # a rank-sum's exact p, where no value is tied

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"kind {self.kind!r}: one of {', '.join(KINDS)}")


NOT_RUN = Measurement("", "difference", None)


def underpowered(m: Measurement) -> bool:
    return m.smallest_p is not None and m.smallest_p >= ALPHA


def verdict(m: Measurement, adjusted: float | None = None) -> str:
    """The rule above; ``adjusted`` is the p corrected within the claim's family (the
    measurement's own ``adjusted`` when it has one, else its raw p)."""
    if m.direction is None:
        return "not run"
    if m.kind == "cost":
        return "yes" if m.direction else "no (the other way)"
    if m.kind == "synthesis":
        return "agrees (no test)" if m.direction else "disagrees (no test)"
    if underpowered(m):
        return "underpowered"
    p = m.adjusted if m.adjusted is not None else adjusted if adjusted is not None else m.p
    if p is None or not math.isfinite(p):
        return "no test possible"
    if m.kind == "same":
        raw = m.p if m.p is not None else p
        return "yes (no difference found)" if raw >= ALPHA else "no (they differ)"
    if p < ALPHA:
        return "yes" if m.direction else "no (the other way)"
    return "no (direction only)" if m.direction else "no (not significant, the other way)"


# ---------------------------------------------------------------------- formatting
def number(x: float) -> str:
    if not math.isfinite(x):
        return "∞" if x > 0 else "−∞" if x < 0 else "nan"
    if x != 0 and abs(x) < 0.01:
        return f"{x:.1e}"
    return f"{x:.2f}" if abs(x) < 100 else f"{x:,.0f}"


def p_value(p: float) -> str:
    return f"{p:.2g}" if p >= 0.001 else f"{p:.1e}"


def interval(low: float, high: float, unit: str = "") -> str:
    if not (math.isfinite(low) and math.isfinite(high)):
        return "[none at this n]"
    return f"[{number(low)}, {number(high)}]{unit}"
