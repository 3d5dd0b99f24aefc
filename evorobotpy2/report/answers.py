"""The plain answer of each claims row, "reproduced here?": one of :data:`WORDS` with a
reason of a few words, from the row's statistical verdict and, for a claim about what the
agents do, from what they do.

The rules (the page states them above the table):

- **not run**: no data here (its runs not made, or under way: "training").
- **inconclusive**: the test cannot reach p < 0.05 at these n ("n = 3"); or it is not
  significant after Holm's correction (the reason says which way it leans); or a claim of
  *no* difference found none (the interval says how large a difference stays open: no
  equivalence margin was fixed before the data).
- **yes** / **no**: significant after Holm's correction, the study's way / the other way;
  for a cost, its ratio.
- **A claim about behaviour** ("walks", "falls", "stands still") is answered by the
  behaviour: yes when most replications do it, no when most do not, with the counts; a
  replication *walks* when its agent travels 1 m or more **and lasts** (at least half its
  post-evaluation episodes reach the time limit: a lunge and a fall is not a walk). The
  test's verdict stays beside it; at an n where no test can reach p < 0.05 the answer is
  inconclusive whatever the counts.
- **not testable here**: the comparison has nothing to compare (no agent of either
  condition does what the claim measures), or the claim is about the literature.
- **partly**: a claim of several parts of which some hold and the others are not shown.
"""

from __future__ import annotations

import dataclasses
import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np

from ..analysis import read_csv
from .verdicts import STILL_METRES, Measurement, number, p_value, underpowered

WORDS = ("yes", "no", "partly", "inconclusive", "not testable here", "not run")


@dataclass(frozen=True)
class Answer:
    word: str
    reason: str

    def __post_init__(self) -> None:
        if self.word not in WORDS:
            raise ValueError(f"answer {self.word!r}: one of {', '.join(WORDS)}")

    @property
    def text(self) -> str:
        return f"**{self.word}**: {self.reason}" if self.reason else f"**{self.word}**"


# (data folder, the row's measurement, its statistical verdict, its adjusted p) -> answer
Answering = Callable[[str, Measurement, str, "float | None"], Answer]


def _n(m: Measurement) -> str:
    return m.n.replace(" vs ", " and ")


def generic(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
    """The answer a statistical verdict gives."""
    if verdict in ("not run", "training"):
        return Answer("not run", "training here" if verdict == "training" else "")
    if m.kind == "cost":
        return Answer("yes" if m.direction else "no", "")
    if m.kind == "synthesis":
        return Answer("yes" if m.direction else "no", "")
    if underpowered(m):
        return Answer("inconclusive", f"n = {_n(m)}: no test can reach p < 0.05")
    p = adjusted if adjusted is not None else m.adjusted if m.adjusted is not None else m.p
    if m.kind == "same":
        if m.p is not None and m.p >= 0.05:
            return Answer("inconclusive", f"no difference found; open: {m.effect.split(';')[0]}")
        return Answer("no", f"they differ, p = {p_value(m.p or 0)}")
    if p is not None and p < 0.05:
        return Answer("yes" if m.direction else "no", f"p = {p_value(p)} after Holm")
    lean = "the study's way" if m.direction else "the other way"
    shown = f", p = {p_value(p)} after Holm" if p is not None else ""
    return Answer("inconclusive", f"leans {lean}{shown}")


# ---------------------------------------------------------------------- behaviour
@dataclass(frozen=True)
class Agent:
    seed: int
    distance: float
    lasting: int  # episodes that reach the time limit
    episodes: int
    steps: float  # mean episode length

    def walks(self, at: float = STILL_METRES) -> bool:
        return self.distance >= at and 2 * self.lasting >= self.episodes

    # Below ``at`` an agent stands or falls by the behaviour rule of the per-replication
    # tables (verdicts.behaviour, fixed before the n = 10 runs): it stands only when it
    # lasts the whole of every episode, so a row's answer and its table count alike.
    def falls(self, at: float = STILL_METRES) -> bool:
        return self.distance < at and self.lasting < self.episodes

    def stands(self, at: float = STILL_METRES) -> bool:
        return self.distance < at and self.lasting == self.episodes

    def falls_seldom(self, at: float = STILL_METRES) -> bool:
        """Falls, but in fewer than half of its episodes."""
        return self.falls(at) and 2 * self.lasting >= self.episodes

    def lunges(self, at: float = STILL_METRES) -> bool:
        """Travels ``at`` or more, but most of its episodes end early: it falls."""
        return self.distance >= at and 2 * self.lasting < self.episodes


def agents(data: str, csv: str, condition: str, full: int) -> list[Agent]:
    """The replications of ``condition`` in a locomotor dataset, from their episodes."""
    rows = [r for r in read_csv(os.path.join(data, csv)) if r["condition"] == condition]
    out: dict[int, list[dict]] = {}
    for r in rows:
        out.setdefault(int(r["seed"]), []).append(r)
    return [
        Agent(
            s,
            float(np.mean([float(r["distance"]) for r in rs])),
            sum(int(float(r["steps"])) >= full for r in rs),
            len(rs),
            float(np.mean([float(r["steps"]) for r in rs])),
        )
        for s, rs in sorted(out.items())
    ]


def count_text(agents_: Sequence[Agent], unit: str, walks_at: float = STILL_METRES) -> str:
    """What the agents do, briefly: "1 lunge and fall, 2 stand". The kinds part every
    agent once: walkers (``walks_at`` or more, and lasts), shorter travellers that last
    (when ``walks_at`` is above the 1 m of moving), lungers, fallers, standers."""
    short = f"travel {STILL_METRES:g} to {walks_at:g}{unit} and last"
    parts = []
    for what, test in (
        ("walk", lambda a: a.walks(walks_at)),
        (short, lambda a: a.walks() and not a.walks(walks_at)),
        ("lunge and fall", Agent.lunges),
        ("fall", Agent.falls),
        ("stand", Agent.stands),
    ):
        k = sum(test(a) for a in agents_)
        if k:
            parts.append(f"{k} {what}")
    return ", ".join(parts)


@dataclass(frozen=True)
class Standard:
    """What "lasts" means and how counts answer (the analysis plan's B2 and B5)."""

    name: str
    stand_share: float  # the share of its episodes a standing agent lasts (1: every one)
    falls_moving: bool  # an agent that moves but does not last falls (a lunge is a fall)
    every_n: bool  # the majority answers at every n (else inconclusive where no test can)

    def lasts(self, a: Agent, share: float) -> bool:
        return a.lasting >= share * a.episodes

    def walks(self, a: Agent, at: float) -> bool:
        return a.walks(at)

    def stands(self, a: Agent, at: float) -> bool:
        return a.distance < at and self.lasts(a, self.stand_share)

    def falls(self, a: Agent, at: float) -> bool:
        if self.falls_moving:
            return not self.lasts(a, 0.5)
        return a.distance < at and not self.lasts(a, self.stand_share)


# A2 as first stated (4dd6557) with 6e58b44's standing: walking lasts half of the
# episodes, standing every one; no majority where no test can reach p < 0.05.
B2 = Standard("B2", 1.0, False, False)
# B5 (22 December): one share for both, a lunge that ends early is a fall, every n alike.
B5 = Standard("B5", 0.5, True, True)


@dataclass(frozen=True)
class Behaviour:
    """A claim that most of ``condition``'s replications ``claim`` (walks, falls, stands):
    answered by the counts, under ``standard``."""

    csv: str
    condition: str
    claim: str
    full: int = 1000
    walks_at: float = STILL_METRES
    unit: str = " m"
    verb: str = ""
    standard: Standard = B5

    def __call__(self, data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
        found = agents(data, self.csv, self.condition, self.full)
        if not found:
            return generic(data, m, verdict, adjusted)
        at, std = self.walks_at, self.standard
        test = {"walks": std.walks, "falls": std.falls, "stands": std.stands}[self.claim]
        k = sum(test(a, at) for a in found)
        median = number(float(np.median([a.distance for a in found])))
        others = [a for a in found if not test(a, at)]
        rest = count_text(others, self.unit, at) if self.claim in ("walks", "stands") else ""
        if self.claim == "stands" and std.stand_share == 1.0:
            seldom = sum(a.falls_seldom(at) for a in others)
            if seldom:
                rest += f" ({seldom} of them in fewer than half of their episodes)"
        reason = f"{k} of {len(found)} {self.verb or self.claim} (median {median}{self.unit})" + (
            f"; {rest}" if rest else ""
        )
        if underpowered(m) and not std.every_n:
            return Answer("inconclusive", f"{reason}; n = {len(found)}: no test can reach p < 0.05")
        return Answer("yes" if 2 * k > len(found) else "no", reason)


def behaviour(
    csv: str,
    condition: str,
    claim: str,
    full: int = 1000,
    walks_at: float = STILL_METRES,
    unit: str = " m",
    verb: str = "",
    standard: Standard = B5,
) -> Answering:
    return Behaviour(csv, condition, claim, full, walks_at, unit, verb, standard)


@dataclass(frozen=True)
class Benefits:
    """An algorithm benefits from the incentive, answered by what its agents do: yes when
    most walk with it and most do not without it; no when most do not walk with it (there
    is no benefit to see) or most walk without it (there was nothing to gain)."""

    csv: str
    with_: str
    without: str
    standard: Standard = B5

    def __call__(self, data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
        a, b = agents(data, self.csv, self.with_, 1000), agents(data, self.csv, self.without, 1000)
        if not a or not b:
            return generic(data, m, verdict, adjusted)
        k, j = sum(x.walks() for x in a), sum(x.walks() for x in b)
        reason = f"{k} of {len(a)} walk with it, {j} of {len(b)} without"
        if underpowered(m) and not self.standard.every_n:
            return Answer("inconclusive", f"{reason}; no test can reach p < 0.05 at these n")
        if 2 * k > len(a) and 2 * j <= len(b):
            return Answer("yes", reason)
        return Answer("no", reason)


def benefits(csv: str, with_: str, without: str) -> Answering:
    return Benefits(csv, with_, without)


def restandard(answer: Answering, standard: Standard) -> Answering:
    """``answer`` under another behaviour standard (the plan's way back from B5)."""
    if isinstance(answer, Behaviour | Benefits):
        return dataclasses.replace(answer, standard=standard)
    if isinstance(answer, ByReading):
        return ByReading(answer.family, lambda label: restandard(answer.make(label), standard))
    return answer


def walks_at(answer: Answering, at: float) -> Answering:
    """``answer`` with walking at ``at`` (the plan's way back from B4)."""
    if isinstance(answer, Behaviour):
        verb = "travel 1 unit or more and last" if answer.claim == "walks" else answer.verb
        return dataclasses.replace(answer, walks_at=at, verb=verb)
    if isinstance(answer, NeitherWalks | Synthesis):
        return dataclasses.replace(answer, walks_at=at)
    return answer


def test_words(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
    """V1's words (2dd35a7): yes when the study's way with p < 0.05, a claim of no
    difference yes when p ≥ 0.05, no otherwise (``adjusted`` when given, else raw)."""
    if verdict in ("not run", "training"):
        return generic(data, m, verdict, adjusted)
    if m.kind in ("cost", "synthesis"):
        return generic(data, m, verdict, adjusted)
    p = adjusted if adjusted is not None else m.adjusted if m.adjusted is not None else m.p
    if p is None:
        return Answer("no", "no test possible")
    if m.kind == "same":
        return (
            Answer("yes", f"p = {p_value(m.p or p)} ≥ 0.05")
            if (m.p or p) >= 0.05
            else Answer("no", f"they differ, p = {p_value(m.p or p)}")
        )
    if p < 0.05 and m.direction:
        return Answer("yes", f"p = {p_value(p)}")
    return Answer("no", f"direction only, p = {p_value(p)}" if m.direction else f"p = {p_value(p)}")


@dataclass(frozen=True)
class NeitherWalks:
    """A comparison of how far agents travel, where neither condition's agents walk: not
    testable here (the difference, if any, is between shuffles)."""

    csv: str
    conditions: tuple[str, ...]
    full: int
    walks_at: float
    unit: str
    pair: str = ""

    def __call__(self, data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
        found = {c: agents(data, self.csv, c, self.full) for c in self.conditions}
        if not all(found.values()):
            return generic(data, m, verdict, adjusted)
        if any(a.walks(self.walks_at) for agents_ in found.values() for a in agents_):
            return generic(data, m, verdict, adjusted)
        farthest = max(a.distance for agents_ in found.values() for a in agents_)
        reason = f"no agent walks in either (farthest {number(farthest)}{self.unit})"
        same = same_agents_text(data, self.pair) if self.pair else ""
        return Answer("not testable here", reason + (f"; {same}" if same else ""))


def neither_walks(
    csv: str, conditions: Sequence[str], full: int, walks_at: float, unit: str, pair: str = ""
) -> Answering:
    return NeitherWalks(csv, tuple(conditions), full, walks_at, unit, pair)


def fixed(word: str, reason: str) -> Answering:
    def answer(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
        return Answer(word, reason)

    return answer


def same_agents_text(data: str, pair: str) -> str:
    """ "one agent in both on 6 of 10 seeds" for a pair of ``derived.SAME_AGENT_PAIRS``."""
    from .derived import SAME_AGENTS

    rows = [r for r in read_csv(os.path.join(data, SAME_AGENTS)) if r["pair"] == pair]
    same = sum(int(r["same"]) for r in rows)
    return f"one agent in both on {same} of {len(rows)} seeds" if same else ""


@dataclass(frozen=True)
class ByReading:
    """``make(label)``'s answer under ``family``'s chosen PPO reading, which it names."""

    family: str
    make: Callable[[str], Answering]

    def __call__(self, data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
        from . import controls
        from .measures import PPO_LABELS

        reading = controls.chosen(data, self.family)
        got = self.make(PPO_LABELS[reading])(data, m, verdict, adjusted)
        return Answer(got.word, f"reading {reading}: {got.reason}" if got.reason else "")


def by_ppo_reading(family: str, make: Callable[[str], Answering]) -> Answering:
    return ByReading(family, make)


def _slime_share(data: str, m: Measurement, when: str) -> Answer:
    """A claim that PPO's Slime Volley agents score −4 per game or more: what most of them
    do, inconclusive at an n where the share's test cannot reach p < 0.05, whatever the
    counts (the page's rule for claims about behaviour)."""
    from . import controls

    counts = m.effect.split(" = ")[0]  # "k of n", from measures.share_text
    what = f"reading {controls.chosen(data, 'slime')}: {counts} at −4 or more {when}"
    if underpowered(m):
        return Answer("inconclusive", f"{what}; n = {m.n}: no test can reach p < 0.05")
    return Answer("yes" if m.direction else "no", what)


def ppo_slime(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
    """PPO learns the standard Slime Volley quickly: no when the control of the reading the
    rows read failed, else what its replications' agents at 3·10⁶ steps do."""
    from . import controls

    reading = controls.chosen(data, "slime")
    o = controls.outcome(data, "slime", reading)
    if o.status != "passes" or m.direction is None:
        what = f"reading {reading}: {o.passing} of {o.judged} at −4 or more by 3·10⁶ steps"
        if o.status == "fails":
            return Answer("no", f"its control failed ({what})")
        return Answer("inconclusive", f"its control is incomplete ({what})")
    return _slime_share(data, m, "by 3·10⁶ steps")


def ppo_slime_effective(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
    """PPO develops effective agents on the symmetrical game: what its agents after the
    whole training do."""
    if m.direction is None:
        return generic(data, m, verdict, adjusted)
    return _slime_share(data, m, "after training")


def slime_plays(reading: str, label: str, fails: bool = False) -> Answering:
    """OpenAI-ES "solves" a Slime Volley game: whether its best agents play it (win as
    many points as they lose), with what they learnt beside; ``fails``: the claim that
    they do not (the plan's A4, the same measure for the pair)."""
    from . import protocol2

    def answer(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
        reps = protocol2.replications(data, reading).get(label)
        if not reps:
            return generic(data, m, verdict, adjusted)
        even = sum(r.best_score >= 0 for r in reps)
        score = number(float(np.median([r.best_score for r in reps])))
        longer = sum(r.best_steps > r.initial_steps for r in reps)
        reason = (
            f"{longer} of {len(reps)} rally longer than at the start, {even} win as many "
            f"points as they lose (median score {score}, from −5 to 5)"
        )
        solves = 2 * even > len(reps)
        return Answer("yes" if solves != fails else "no", reason)

    return answer


def cost(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
    if m.direction is None:
        return Answer("not run", "")
    ratios = m.text.split(": ", 1)[-1].split(" those of")[0]
    return Answer("yes" if m.direction else "no", f"{ratios} OpenAI-ES's time per step")


@dataclass(frozen=True)
class Synthesis:
    """ "The incentive helps exactly where an algorithm cannot walk without it", read on the
    cells whose test can decide: a cell is testable when its rank-sum test can reach
    p < 0.05 at its n and some agent of the cell walks (else there is nothing to compare).
    ``walks_at``: walking's distance on every problem (None: each dataset's own)."""

    walks_at: float | None = None

    def __call__(self, data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
        from .. import stats
        from . import measures
        from .datasets import DATASETS

        agree, halves, untestable = [], set(), []
        for algo, problem, name, without, with_, full in measures._ppo_cells(data):
            csv = f"{name}_posteval.csv"
            a, b = agents(data, csv, without, full), agents(data, csv, with_, full)
            if not a or not b:
                continue
            walks_at = self.walks_at or DATASETS[name].walks_at or STILL_METRES
            test = stats.rank_sum([x.distance for x in b], [x.distance for x in a])
            walking = any(x.walks(walks_at) for x in a + b)
            if test.smallest_p >= 0.05 or not walking:
                untestable.append(f"{algo} {problem}")
                continue
            walks_without = 2 * sum(x.walks(walks_at) for x in a) > len(a)
            helps = measures.leaning(test) > 0
            halves.add(walks_without)
            agree.append((f"{algo} {problem}", helps != walks_without))
        if not agree:
            return Answer("not testable here", "no cell's test can decide")
        held = sum(ok for _, ok in agree)
        names = ", ".join(n for n, _ in agree)
        reason = (
            f"{held} of {len(agree)} testable cells agree ({names}); {len(untestable)} not testable"
        )
        if held < len(agree):
            return Answer("no", reason)
        if halves == {True, False}:
            return Answer("yes", reason)
        half = "where agents walk without it" if True in halves else "where they cannot"
        return Answer("partly", f"{reason}; only cells {half}")


incentive_synthesis = Synthesis()


def variation_thesis(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
    """Section 6's thesis: yes when PPO learns the standard game (its row's answer: its
    control passes, and most of its agents reach −4 at an n a test can decide) and most
    OpenAI-ES agents stay below −4 there; no when PPO's control fails; inconclusive when
    PPO's row is."""
    from . import controls, measures, slime

    if m.direction is None:
        return Answer("not run", "")
    reading = controls.chosen(data, "slime")
    o = controls.outcome(data, "slime", reading)
    if o.status == "fails":
        return Answer("no", f"PPO's standard-game control failed (reading {reading})")
    ppo = ppo_slime(data, measures.by_ppo_reading("slime", slime.slime_learns)(data), "", None)
    if m.direction and ppo.word == "no":
        return Answer("no", f"PPO does not learn the standard game either ({ppo.reason})")
    if m.direction and ppo.word == "inconclusive":
        return Answer(
            "inconclusive", f"OpenAI-ES does not learn the standard game; PPO: {ppo.reason}"
        )
    if m.direction:
        return Answer(
            "yes", f"PPO (reading {reading}) learns the standard game, OpenAI-ES does not"
        )
    if o.status == "incomplete":
        return Answer(
            "inconclusive", f"PPO's standard-game control is incomplete (reading {reading})"
        )
    return Answer("no", "OpenAI-ES reaches −4 on the standard game too")


@dataclass(frozen=True)
class HeadToHead:
    """ "OpenAI-ES walks without the incentive where PPO cannot": the distance test, and
    what the agents do: a significant difference is a yes only where most OpenAI-ES
    agents walk (travel and last) and most PPO agents do not."""

    csv: str
    es: str
    ppo_of: Callable[[str], str]
    family: str = "locomotion"  # the PPO reading's choice

    def __call__(self, data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
        from . import controls
        from .measures import PPO_LABELS

        reading = controls.chosen(data, self.family)
        got = generic(data, m, verdict, adjusted)
        a = agents(data, self.csv, self.es, 1000)
        b = agents(data, self.csv, self.ppo_of(PPO_LABELS[reading]), 1000)
        if got.word != "yes" or not a or not b:
            return Answer(got.word, f"reading {reading}: {got.reason}" if got.reason else "")
        k, j = sum(x.walks() for x in a), sum(x.walks() for x in b)
        who = f"OpenAI-ES: {k} of {len(a)} walk and last, PPO (reading {reading}): {j} of {len(b)}"
        if 2 * k > len(a) and 2 * j <= len(b):
            return Answer("yes", f"{got.reason}; {who}")
        return Answer("partly", f"farther ({got.reason}), but {who}")


def head_to_head(csv: str, es: str, ppo_of: Callable[[str], str]) -> Answering:
    return HeadToHead(csv, es, ppo_of)
