"""PPO's positive controls and the choice of PPO reading they make (docs/reproduce.md, "PPO
reading 2" and "PPO reading 3", each fixed before its runs): the rules are here as code, so
that the page's choice is the protocol's.

- **Locomotion**: PPO on Walker2D with the upright bonus, seeds 1-3 of each reading (1, 2
  and 3); a replication passes when its best agent travels :data:`WALKS_METRES` or more on
  average over its 5 post-evaluation episodes; a reading passes with 2 of 3. Each
  replication's training curve is also judged for a collapse (:func:`collapse`, reading
  3's threshold), which decides nothing.
- **Slime Volley**: PPO on the standard game, seeds 1-3 of each reading, judged at 3·10⁶
  steps: the best agent kept at that step (``[ALGO] milestones = 3``: ``bestgS{seed}_at3M``)
  over 50 standard games; a replication passes at :data:`SLIME_LEVEL` (−4) per game or
  more; a reading passes with 2 of 3. Reading 1's seed 1 kept no agent at 3·10⁶ steps: its
  final agent (10⁷ steps) stands for it.
- **The pipeline**: slimevolleygym's own PPO settings, seeds 1-2, 3·10⁶ steps; passes with
  1 of 2 at −4 or more.
- **The locomotion pipeline** (docs/reproduce.md, "PPO: the locomotion pipeline's
  control"): rl-baselines3-zoo's tuned Walker2D PPO, seeds 1-2, 2·10⁶ steps; passes with 1
  of 2 best agents at :data:`WALKS_METRES` or more. It decides no claims row.

Each replication's row in ``ppo_controls.csv``: the control, the reading, the condition,
the seed, the steps its agent is judged at, the mean over its episodes (empty while it
trains), whether it passes, for Slime Volley the first step at which the mean of its last
100 training games reached −4 (empty: not by the judging step, or not yet), and the steps
its training has done.

The claims row "PPO quickly learns the standard Slime Volley" judges by the Slime
control's rule every replication of the two readings' standard-game conditions that has
an agent to judge, not only the control's seeds 1-3: ``slime_quickly.csv``
(:func:`collect_quickly`), rows of the same fields.

A control is *passed* when enough replications pass, *failed* when too few can still pass,
*incomplete* otherwise. :func:`chosen` applies the choice rule per problem family: the
first reading of the family's :data:`PREFERRED` order that passes (locomotion: 3, then 2;
Slime Volley: 2), else reading 1 (and the page says that no reading reproduces the study's
PPO, and what the family's pipeline control, the one whose ``checks`` names it, says of the
pipeline; for the locomotors it then shows the zoo's tuned PPO beside, :data:`BESIDE`).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..analysis import read_csv, write_csv
from ..config import load_config
from ..results import STAT_COLUMNS, read_stat

CONTROLS_CSV = "ppo_controls.csv"
FIELDS = (
    "control",
    "reading",
    "condition",
    "seed",
    "judged_at",
    "episodes",
    "mean",
    "passes",
    "first_at_level",
    "steps",
    "collapse",
)

WALKS_METRES = 5.0
SLIME_LEVEL = -4.0
JUDGED_AT = 3_000_000
MILESTONE = "at3M"
# The labels of the readings on the page.
READING_LABELS = {
    1: "reading 1 (one environment)",
    2: "reading 2 (the zoo's environments)",
    3: "reading 3 (the zoo's learning rate)",
}
# The choice rule's order per family: the first of these readings whose control passes is
# the family's PPO, else reading 1 (reading 3's rule, fixed before its runs, puts it first).
PREFERRED = {"locomotion": (3, 2), "slime": (2,)}
# Each reading in a reader's words, and what each control asks.
READING_WORDS = {
    1: "the appendix's settings in one environment",
    2: "the appendix's settings per environment, in the zoo's environments",
    3: "reading 2 with the zoo's learning rate (lin_2.5e-4, not the appendix's 0.004)",
}
CONTROL_WORDS = {
    "locomotion": "walks on Walker2D v0 with the bonus",
    "slime": "reaches −4 per game on the standard game by 3·10⁶ steps",
}
# What a family's rows show beside when no reading passes its control (never as the
# answer): the locomotors, the zoo's tuned PPO (docs/reproduce.md, "PPO reading 3").
BESIDE = {"locomotion": "the zoo's tuned PPO, not the study's settings"}
# Reading 3's collapse threshold: a curve that peaked at COLLAPSE_PEAK or more and later
# fell below the peak times COLLAPSE_BELOW collapsed; back at RECOVERED times it, recovered.
COLLAPSE_PEAK = 250.0
COLLAPSE_BELOW = 0.25
RECOVERED = 0.5


@dataclass(frozen=True)
class Control:
    name: str  # locomotion, slime, pipeline
    family: str  # the claims rows it decides: locomotion, slime (the pipeline: none)
    conditions: dict[int, str]  # reading -> condition
    seeds: tuple[int, ...]
    needed: int  # replications that must pass
    column: str  # distance, fitness
    episodes: int
    level: float  # a replication passes at this mean or more
    milestone: str = ""  # judged at a milestone agent (empty: the final one)
    settings: str = ""  # a pipeline's control: whose settings it runs (reading 0)
    checks: str = ""  # a pipeline's control: the family whose pipeline it tests


CONTROLS = (
    Control(
        "locomotion",
        "locomotion",
        {1: "walker2d_v0_ppo", 2: "walker2d_v0_ppo_zoo", 3: "walker2d_v0_ppo_zoolr"},
        (1, 2, 3),
        2,
        "distance",
        5,
        WALKS_METRES,
    ),
    Control(
        "slime",
        "slime",
        {1: "slimevolley_ppo", 2: "slimevolley_ppo_zoo"},
        (1, 2, 3),
        2,
        "fitness",
        50,
        SLIME_LEVEL,
        MILESTONE,
    ),
    Control(
        "pipeline",
        "",
        {0: "slimevolley_ppo_slimevolleygym"},
        (1, 2),
        1,
        "fitness",
        50,
        SLIME_LEVEL,
        settings="slimevolleygym's settings",
        checks="slime",
    ),
    Control(
        "locomotion pipeline",
        "",
        {0: "walker2d_v0_ppo_rlzoo"},
        (1, 2),
        1,
        "distance",
        5,
        WALKS_METRES,
        settings="rl-baselines3-zoo's tuned settings",
        checks="locomotion",
    ),
)


def collapse(stat: np.ndarray) -> str:
    """Reading 3's collapse judgement of a training curve (``statS`` rows; the mean return
    of the last 100 training episodes, ``avgfit``): "" when it did not collapse, else the
    peak, its step, the first step below a quarter of it, and whether it recovered."""
    if not len(stat):
        return ""
    steps, curve = stat[:, 0], stat[:, STAT_COLUMNS.index("avgfit")]
    top = int(np.argmax(curve))
    peak = float(curve[top])
    below = np.nonzero(curve[top + 1 :] < COLLAPSE_BELOW * peak)[0]
    if peak < COLLAPSE_PEAK or not len(below):
        return ""
    fell = float(steps[top + 1 + below[0]])
    end = "recovered" if curve[-1] >= RECOVERED * peak else "not recovered"
    return f"peak {peak:.0f} at {steps[top]:,.0f}, below a quarter at {fell:,.0f}, {end}"


def _first_at_level(stat: np.ndarray, level: float, until: int) -> float | None:
    """The first record's steps at which the mean of the last 100 training episodes
    (``avgfit``) reached ``level``, up to ``until`` steps."""
    steps, mean = stat[:, 0], stat[:, STAT_COLUMNS.index("avgfit")]
    hits = steps[(mean >= level) & (steps <= until)]
    return float(hits[0]) if len(hits) else None


def _replication(control: Control, reading: int, folder: str, seed: int) -> dict:
    """One replication's row (``mean`` empty when it has no agent to judge yet)."""
    from ..archive import POSTEVAL, Archive

    condition = os.path.basename(folder)
    archive = Archive(os.path.dirname(folder))
    config = load_config(archive.ini(condition))
    row = {"control": control.name, "reading": reading, "condition": condition, "seed": seed}
    held = archive.holds(config, condition, seed)
    stat = None
    if held:
        stat = read_stat(config.run_paths(folder, seed).stat)
    elif seed in archive.unfinished_seeds(condition):
        stat = archive.progress(condition, seed)[1]
    rows: list[dict] = []
    judged_at = config.maxsteps_budget
    if control.milestone and (held or stat is not None):
        rows = archive.milestone_rows(condition, seed, control.milestone, control.episodes)
        judged_at = JUDGED_AT
        if not rows and held:  # a run that kept no agent at the milestone: its final one
            rows = [r for r in read_csv(os.path.join(folder, POSTEVAL.format(control.episodes)))]
            rows = [r for r in rows if int(r["seed"]) == seed]
            judged_at = config.maxsteps_budget
    elif held:
        rows = read_csv(os.path.join(folder, POSTEVAL.format(control.episodes)))
        rows = [r for r in rows if int(r["seed"]) == seed]
    mean = float(np.mean([float(r[control.column]) for r in rows])) if rows else None
    first = None
    if control.column == "fitness" and stat is not None and len(stat):
        first = _first_at_level(stat, control.level, JUDGED_AT)
    row.update(
        judged_at=judged_at,
        episodes=len(rows),
        mean=repr(mean) if mean is not None else "",
        passes=int(mean >= control.level) if mean is not None else "",
        first_at_level=repr(first) if first is not None else "",
        steps=int(stat[-1, 0]) if stat is not None and len(stat) else 0,
        collapse=collapse(stat) if stat is not None and control.column == "distance" else "",
    )
    return row


def collect(find: Callable[[str], str | None], out: str) -> str:
    """``ppo_controls.csv``: every control replication the archive holds or trains."""
    rows = []
    for control in CONTROLS:
        for reading, condition in control.conditions.items():
            folder = find(condition)
            if folder is None:
                continue
            folder = os.path.abspath(folder)
            for seed in control.seeds:
                row = _replication(control, reading, folder, seed)
                if row["episodes"] or row["first_at_level"] or _exists(folder, seed):
                    rows.append(row)
    write_csv(out, rows, FIELDS)
    return out


QUICKLY_CSV = "slime_quickly.csv"


def collect_quickly(find: Callable[[str], str | None], out: str) -> str:
    """``slime_quickly.csv``: every replication of the Slime control's conditions (held or
    training) judged by its rule, one row each that has an agent to judge."""
    from ..archive import Archive

    control = next(c for c in CONTROLS if c.name == "slime")
    rows = []
    for reading, condition in control.conditions.items():
        folder = find(condition)
        if folder is None:
            continue
        folder = os.path.abspath(folder)
        archive = Archive(os.path.dirname(folder))
        for seed in sorted({*archive.seeds(condition), *archive.unfinished_seeds(condition)}):
            row = _replication(control, reading, folder, seed)
            if row["mean"] != "":
                rows.append(row)
    write_csv(out, rows, FIELDS)
    return out


def _exists(folder: str, seed: int) -> bool:
    """The replication is held or training in the archive."""
    from ..archive import Archive

    archive = Archive(os.path.dirname(folder))
    condition = os.path.basename(folder)
    return seed in archive.seeds(condition) or seed in archive.unfinished_seeds(condition)


@dataclass(frozen=True)
class Outcome:
    control: Control
    reading: int
    passing: int  # replications that pass
    judged: int  # replications judged
    status: str  # passes, fails, incomplete

    @property
    def text(self) -> str:
        need = f"{self.control.needed} of {len(self.control.seeds)} needed"
        return f"{self.passing} of {self.judged} judged pass ({need}): {self.status}"


def outcomes(data: str) -> list[Outcome]:
    rows = read_csv(os.path.join(data, CONTROLS_CSV))
    out = []
    for control in CONTROLS:
        for reading in control.conditions:
            mine = [
                r
                for r in rows
                if r["control"] == control.name
                and int(r["reading"]) == reading
                and r["passes"] != ""
            ]
            passing = sum(int(r["passes"]) for r in mine)
            left = len(control.seeds) - len(mine)
            if passing >= control.needed:
                status = "passes"
            elif passing + left < control.needed:
                status = "fails"
            else:
                status = "incomplete"
            out.append(Outcome(control, reading, passing, len(mine), status))
    return out


def outcome(data: str, control: str, reading: int) -> Outcome:
    return next(o for o in outcomes(data) if o.control.name == control and o.reading == reading)


def chosen(data: str, family: str) -> int:
    """The PPO reading of ``family``'s claims rows (the choice rule)."""
    control = next(c.name for c in CONTROLS if c.family == family)
    for reading in PREFERRED[family]:
        if outcome(data, control, reading).status == "passes":
            return reading
    return 1


def readings(family: str) -> tuple[int, ...]:
    """The PPO readings that ``family``'s control compares."""
    return tuple(next(c for c in CONTROLS if c.family == family).conditions)


def tuned_beside(data: str, family: str) -> str:
    """What ``family``'s rows show beside the study's PPO when no reading passes its control
    (:data:`BESIDE`), "" otherwise."""
    control = next(c.name for c in CONTROLS if c.family == family)
    passes = any(outcome(data, control, r).status == "passes" for r in readings(family))
    incomplete = any(outcome(data, control, r).status == "incomplete" for r in PREFERRED[family])
    return "" if passes or incomplete else BESIDE.get(family, "")


def choice_text(data: str, family: str) -> str:
    """Why ``family`` reads the reading it reads, in a clause."""
    control = next(c.name for c in CONTROLS if c.family == family)
    reading = chosen(data, family)
    o = outcome(data, control, reading)
    if o.status == "passes":
        failed = [
            f"PPO-{r}, {READING_WORDS[r]} ({x.passing} of {x.judged})"
            for r in readings(family)
            if r != reading and (x := outcome(data, control, r)).status == "fails"
        ]
        why = f"; {' and '.join(failed)} fail{'s' if len(failed) == 1 else ''} it" if failed else ""
        return (
            f"reading {reading} (its {control} control passes: {o.passing} of {o.judged}): "
            f"PPO-{reading} is {READING_WORDS[reading]}, the reading the choice rule picks "
            f"because its control {CONTROL_WORDS[control]}{why}"
        )
    pending = [r for r in PREFERRED[family] if outcome(data, control, r).status == "incomplete"]
    if pending:
        return f"reading 1 until reading {pending[0]}'s {control} control is complete"
    shown = readings(family)
    which = "neither reading" if len(shown) == 2 else f"none of the {len(shown)} readings"
    text = f"reading 1, though {which} passes the {control} control"
    pipeline = next((c.name for c in CONTROLS if c.checks == family), None)
    status = outcome(data, pipeline, 0).status if pipeline else "incomplete"
    if status == "passes":
        return f"{text} (its pipeline's control passes: the settings fail, not the pipeline)"
    if status == "fails":
        return f"{text} (its pipeline's control fails too)"
    return text
