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


def behaviour(
    csv: str,
    condition: str,
    claim: str,
    full: int = 1000,
    walks_at: float = STILL_METRES,
    unit: str = " m",
    verb: str = "",
) -> Answering:
    """A claim that most of ``condition``'s replications ``claim`` (walks, falls, stands):
    answered by the counts."""

    def answer(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
        found = agents(data, csv, condition, full)
        if not found:
            return generic(data, m, verdict, adjusted)
        test = {"walks": Agent.walks, "falls": Agent.falls, "stands": Agent.stands}[claim]
        k = sum(test(a, walks_at) for a in found)
        median = number(float(np.median([a.distance for a in found])))
        what = verb or claim
        others = [a for a in found if not test(a, walks_at)]
        rest = count_text(others, unit, walks_at) if claim in ("walks", "stands") else ""
        seldom = sum(a.falls_seldom(walks_at) for a in others) if claim == "stands" else 0
        if seldom:
            rest += f" ({seldom} of them in fewer than half of their episodes)"
        reason = f"{k} of {len(found)} {what} (median {median}{unit})" + (
            f"; {rest}" if rest else ""
        )
        if underpowered(m):
            return Answer("inconclusive", f"{reason}; n = {len(found)}: no test can reach p < 0.05")
        return Answer("yes" if 2 * k > len(found) else "no", reason)

    return answer


def neither_walks(
    csv: str, conditions: Sequence[str], full: int, walks_at: float, unit: str, pair: str = ""
) -> Answering:
    """A comparison of how far agents travel, where neither condition's agents walk: not
    testable here (the difference, if any, is between shuffles)."""

    def answer(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
        found = {c: agents(data, csv, c, full) for c in conditions}
        if not all(found.values()):
            return generic(data, m, verdict, adjusted)
        walking = {c: sum(a.walks(walks_at) for a in found[c]) for c in conditions}
        if any(walking.values()):
            return generic(data, m, verdict, adjusted)
        farthest = max(a.distance for agents_ in found.values() for a in agents_)
        reason = f"no agent walks in either (farthest {number(farthest)}{unit})"
        same = same_agents_text(data, pair) if pair else ""
        return Answer("not testable here", reason + (f"; {same}" if same else ""))

    return answer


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


def by_ppo_reading(family: str, make: Callable[[str], Answering]) -> Answering:
    """``make(label)``'s answer under ``family``'s chosen PPO reading, which it names."""
    from . import controls
    from .measures import PPO_LABELS

    def answer(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
        reading = controls.chosen(data, family)
        got = make(PPO_LABELS[reading])(data, m, verdict, adjusted)
        return Answer(got.word, f"reading {reading}: {got.reason}" if got.reason else "")

    return answer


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


def slime_plays(reading: str, label: str) -> Answering:
    """OpenAI-ES "solves" a Slime Volley game: whether its best agents play it (win as
    many points as they lose), with what they learnt beside."""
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
        return Answer("yes" if 2 * even > len(reps) else "no", reason)

    return answer


def cost(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
    if m.direction is None:
        return Answer("not run", "")
    ratios = m.text.split(": ", 1)[-1].split(" those of")[0]
    return Answer("yes" if m.direction else "no", f"{ratios} OpenAI-ES's time per step")


def incentive_synthesis(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
    """ "The incentive helps exactly where an algorithm cannot walk without it", read on the
    cells whose test can decide: a cell is testable when its rank-sum test can reach
    p < 0.05 at its n and some agent of the cell walks (else there is nothing to compare)."""
    from .. import stats
    from . import measures
    from .datasets import DATASETS

    agree, halves, untestable = [], set(), []
    for algo, problem, name, without, with_, full in measures._ppo_cells(data):
        csv = f"{name}_posteval.csv"
        a, b = agents(data, csv, without, full), agents(data, csv, with_, full)
        if not a or not b:
            continue
        walks_at = DATASETS[name].walks_at or STILL_METRES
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


def variation_thesis(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
    """Section 6's thesis: yes when PPO learns the standard game (its row's answer: its
    control passes, and most of its agents reach −4 at an n a test can decide) and most
    OpenAI-ES agents stay below −4 there; no when PPO's control fails; inconclusive when
    PPO's row is."""
    from . import controls, measures

    if m.direction is None:
        return Answer("not run", "")
    reading = controls.chosen(data, "slime")
    o = controls.outcome(data, "slime", reading)
    if o.status == "fails":
        return Answer("no", f"PPO's standard-game control failed (reading {reading})")
    ppo = ppo_slime(data, measures.by_ppo_reading("slime", measures.slime_learns)(data), "", None)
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


def head_to_head(csv: str, es: str, ppo_of: Callable[[str], str]) -> Answering:
    """ "OpenAI-ES walks without the incentive where PPO cannot": the distance test, and
    what the agents do: a significant difference is a yes only where most OpenAI-ES
    agents walk (travel and last) and most PPO agents do not."""
    from . import controls
    from .measures import PPO_LABELS

    def answer(data: str, m: Measurement, verdict: str, adjusted: float | None) -> Answer:
        reading = controls.chosen(data, "locomotion")
        got = generic(data, m, verdict, adjusted)
        a, b = agents(data, csv, es, 1000), agents(data, csv, ppo_of(PPO_LABELS[reading]), 1000)
        if got.word != "yes" or not a or not b:
            return Answer(got.word, f"reading {reading}: {got.reason}" if got.reason else "")
        k, j = sum(x.walks() for x in a), sum(x.walks() for x in b)
        who = f"OpenAI-ES: {k} of {len(a)} walk and last, PPO (reading {reading}): {j} of {len(b)}"
        if 2 * k > len(a) and 2 * j <= len(b):
            return Answer("yes", f"{got.reason}; {who}")
        return Answer("partly", f"farther ({got.reason}), but {who}")

    return answer
