"""The analysis plan: every rule that turns the archive into the claims table's answers,
stated once, with the commit that fixed it and whether that was before or after the data
it judges (:data:`RULES`), and the corrections that changed an answer a reader had seen
(:data:`CORRECTIONS`).

Invariants (the suite checks them):

- every claim of :data:`~evorobotpy2.report.inventory.CLAIMS` names the rules it uses
  (``Claim.rules``), and every name is a key of :data:`RULES`;
- a rule that amends another (``Rule.amends``) has a way back (``Rule.revert``): the claim
  as the amended rule's predecessor answered it, so that the page can show both answers;
- which answer is primary follows one principle (:data:`PRINCIPLE`): the first-fixed rule,
  unless it contradicts the study's own words or the page's statistical standard, which
  the amending rule then says (``Rule.overrides``).

A rule's date is its commit's (``git show -s --format=%ad --date=short``); "before the
data" means that no replication it judges was in the repository (docs/runs, docs/data or
the page) when it was committed.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .inventory import Claim

PRINCIPLE = (
    "Where a rule was amended, the rule fixed first gives the primary answer, unless it "
    "contradicts the study's own words or this page's statistical standard (the "
    "replication as the unit, two-sided tests, a stated correction family, a "
    "non-significant test read as inconclusive, never as no): then the amended rule gives "
    "it and the plan says why. The other answer stays beside it in the row."
)


@dataclass(frozen=True)
class Rule:
    key: str
    topic: str  # behaviour, family, answer, measure, test, protocol
    says: str  # the rule, in a sentence or two
    commit: str  # the commit that fixed it (abbreviated hash)
    date: str  # its date, YYYY-MM-DD
    data: str  # the data it judges, and when that was in the repository
    before: bool  # fixed before any of that data existed here
    amends: str = ""  # the key of the rule it changes
    why: str = ""  # an amendment's reason, in a line
    overrides: str = ""  # why the amendment, not the first rule, is primary (else empty)
    # the claim as the predecessor rule answered it (an amendment's way back)
    revert: Callable[[Claim], Claim] | None = None

    def __post_init__(self) -> None:
        if self.amends and self.revert is None:
            raise ValueError(f"rule {self.key} amends {self.amends} but has no way back")


def _family_of_figure_2(c: Claim) -> Claim:
    return dataclasses.replace(c, family="figure 2") if c.family.startswith("figure 2") else c


def _head_to_heads_back(c: Claim) -> Claim:
    return dataclasses.replace(c, family="figures 3-4") if c.family == "head-to-head" else c


def _same(c: Claim) -> Claim:
    """A rule read from the row's rules alone (S2: the p's variant); nothing else changes."""
    return c


def _family(name: str) -> Callable[[Claim], Claim]:
    def revert(c: Claim) -> Claim:
        return dataclasses.replace(c, family=name)

    return revert


def _answer(make: Callable[[Claim], object]) -> Callable[[Claim], Claim]:
    def revert(c: Claim) -> Claim:
        return dataclasses.replace(c, answer=make(c))

    return revert


def _test_answer(c: Claim) -> object:
    """The test's answer, naming the PPO reading where the row reads one."""
    from . import answers

    family = getattr(c.answer, "family", "")
    return answers.by_ppo_reading(family, lambda _: answers.generic) if family else answers.generic


def _first_words(c: Claim) -> object:
    from . import answers

    return answers.test_words


def _b2_standard(c: Claim) -> object:
    from . import answers

    return answers.restandard(c.answer, answers.B2)


def _one_unit(c: Claim) -> object:
    from . import answers

    return answers.walks_at(c.answer, answers.STILL_METRES)


def _steps_v0(c: Claim) -> Claim:
    from . import efficiency, measures

    return dataclasses.replace(
        c,
        measure=measures.by_ppo_reading("locomotion", lambda ppo: efficiency.more_steps(ppo)),
        conditions=(("figure4", "hopper_v0"), ("figure4", "hopper_v0_ppo")),
    )


def _old_thesis(c: Claim) -> Claim:
    from . import answers, protocol2

    return dataclasses.replace(
        c, measure=protocol2.variation_thesis(), answer=answers.variation_thesis
    )


FIGS_2_4 = "figures 2-4's OpenAI-ES runs at n = 10 (in the repository from 16 December)"
PPO_LOCO = (
    "PPO's locomotor runs: PPO-1 from 16 December, PPO-2 from 20 December, PPO-3 from 22 December"
)

RULES: dict[str, Rule] = {
    r.key: r
    for r in (
        Rule(
            "U1",
            "test",
            "The replication is the unit: one value per replication (the mean of its best "
            "agent's post-evaluation episodes or games); every test two-sided.",
            "2dd35a7",
            "2026-12-15",
            "figures 2-4's runs at n = 5 seen; fixed before the n = 10 replications",
            True,
        ),
        Rule(
            "V1",
            "answer",
            "A claim holds when its measurement goes the study's way with p < 0.05 "
            "(uncorrected); the same direction without significance is 'direction only'.",
            "2dd35a7",
            "2026-12-15",
            "figures 2-4's runs at n = 5 seen; fixed before the n = 10 replications",
            True,
        ),
        Rule(
            "S1",
            "test",
            "Two conditions: rank-sum test (scipy's default: the normal approximation at "
            "these n), Hodges-Lehmann shift with Lehmann's exact interval, P(superiority). "
            "Pairs: signed-rank, median paired difference, order statistics 2 and 9 of 10 "
            "(coverage 97.9%). Shares: binomial vs ½, Wilson; two shares: Fisher, Newcombe.",
            "fbfb97b",
            "2026-12-17",
            FIGS_2_4 + "; before protocol 2's, Bipedal's, PPO-2's and PPO-3's",
            False,
        ),
        Rule(
            "S2",
            "test",
            "A rank-sum row's p is the exact one (the exact U distribution) where no value "
            "is tied; the normal approximation's where some are.",
            "003a8d4",
            "2026-12-22",
            "every rank-sum row's data (all of it older)",
            False,
            amends="S1",
            why="at 10 against 10 the exact p is the right one; the approximation's is larger",
            revert=_same,
        ),
        Rule(
            "S3",
            "test",
            "Withdrawn the day it was fixed: the added rows took the exact rank-sum p from "
            "the start; they take S1's, with S2's beside, as every rank-sum row.",
            "003a8d4",
            "2026-12-22",
            "the runs the added rows read (all of them older)",
            False,
        ),
        Rule(
            "H1",
            "family",
            "p is corrected by Holm's method within each figure's claims (figure 2; figures "
            "3-4; the costs); raw and adjusted p both shown, the answer from the adjusted.",
            "fbfb97b",
            "2026-12-17",
            FIGS_2_4 + "; before protocol 2's, Bipedal's, PPO-2's and PPO-3's",
            False,
            amends="V1",
            why="many claims per figure: an uncorrected p < 0.05 is expected by chance",
            overrides="an uncorrected p over a figure's claims breaks the page's standard",
            revert=_family("uncorrected"),
        ),
        Rule(
            "P2",
            "protocol",
            "Protocol 2 (figures 5-6): measure (ii), performance in the training reward's "
            "units over 50 games; tests F5, F6, L1-L3; Holm within each reading's five; "
            "(iii), the standard game's score, shown beside as a family of its own.",
            "9ae0e7b",
            "2026-12-17",
            "protocol 2's 60 replications (the first in the repository 17 December 21:52)",
            True,
        ),
        Rule(
            "B1",
            "behaviour",
            "A locomotor replication moves when its agent travels 1 m (1 unit) or more; "
            "below that it stands when its mean episode reaches the time limit, else falls.",
            "2dd35a7",
            "2026-12-15",
            "figures 3-4's runs at n = 5 seen; fixed before the n = 10 replications",
            True,
        ),
        Rule(
            "B4",
            "behaviour",
            "BipedalWalkerHardcore: walking is travelling 8.4 units, a tenth of the course.",
            "b2dfdf1",
            "2026-12-18",
            "Bipedal seeds 1-3 seen (in the repository 18 December 11:40); seeds 4-10 after",
            False,
            amends="B1",
            why="1 unit is 1.2% of the course: the first rule counts a step or two as a walk",
            revert=_answer(_one_unit),
        ),
        Rule(
            "A1",
            "answer",
            "The plain answer: yes/no when significant after Holm, the study's way or the "
            "other; inconclusive when not, when no test can reach p < 0.05 at the n, or when "
            "a claim of no difference finds none (no equivalence margin was fixed).",
            "4dd6557",
            "2026-12-20",
            "every OpenAI-ES run of figures 2-6; PPO-1 and the PPO-2 controls",
            False,
            amends="V1",
            why="'direction only' read as no, and p ≥ 0.05 read as 'the same', claim too much",
            overrides="a non-significant test is inconclusive, never a no or a 'same'",
            revert=_answer(_first_words),
        ),
        Rule(
            "A2",
            "answer",
            "A claim about behaviour is answered by it: yes when most replications do it; "
            "walks = moves and lasts (half of its episodes reach the time limit).",
            "4dd6557",
            "2026-12-20",
            "every locomotor run of figures 3-4 (OpenAI-ES; PPO-1)",
            False,
            amends="A1",
            why="a claim about what agents do is answered by what they do, not a test",
            revert=_answer(_test_answer),
        ),
        Rule(
            "B5",
            "behaviour",
            "One standard for every locomotor row: an agent lasts when at least half of its "
            "episodes reach the time limit; it walks when it moves and lasts, stands when it "
            "does not move and lasts, falls when it does not last; majority at every n.",
            "7b4c799",
            "2026-12-22",
            "every locomotor run of figures 3-4",
            False,
            amends="A2",
            why="one share of episodes for standing and walking, one rule for ES and PPO",
            revert=_answer(_b2_standard),
        ),
        Rule(
            "H2",
            "family",
            "The two head-to-head rows (OpenAI-ES against PPO without the incentive) are a "
            "Holm family of their own.",
            "4dd6557",
            "2026-12-20",
            PPO_LOCO + " (the rows added with this rule)",
            False,
            amends="H1",
            why="rows added after figures 3-4's family was fixed, kept out of it",
            revert=_head_to_heads_back,
        ),
        Rule(
            "A3",
            "answer",
            "OpenAI-ES solves a Slime Volley game when most best agents win as many points "
            "as they lose (a mean standard-game score of 0 or more over 50 games).",
            "4dd6557",
            "2026-12-20",
            "protocol 2's replications (17-18 December)",
            False,
            amends="P2",
            why="protocol 2 tests 'learns' (L2); the study's claim is 'solves'",
            overrides="the study says 'solve'; an agent that loses 4.8 of 5 points "
            "has learnt (L2) but not solved the game",
            revert=_answer(_test_answer),
        ),
        Rule(
            "A4",
            "answer",
            "OpenAI-ES fails a Slime Volley game when most best agents do not win as many "
            "points as they lose (A3's measure, for the other claim about the same agents).",
            "fefd26b",
            "2026-12-22",
            "protocol 2's replications (17-18 December)",
            False,
            amends="P2",
            why="'solves' and 'fails' are claims about the same agents: one kind of measure",
            overrides="A3 is primary for 'solves'; judging 'fails' by F5's comparison of two "
            "games would answer the pair by two standards",
            revert=_answer(_test_answer),
        ),
        Rule(
            "C1",
            "protocol",
            "The PPO the rows read: the reading whose control passes (locomotion: 2 of 3 "
            "walk 5 m on Walker2D v0; Slime: 2 of 3 at −4 or more by 3·10⁶ steps); reading 1 "
            "if none; reading 3 added to the rule before its runs.",
            "00a5523",
            "2026-12-20",
            "PPO-2's and PPO-3's runs (each rule before its reading's first run)",
            True,
        ),
        Rule(
            "C2",
            "measure",
            "PPO learns Slime Volley when most agents score −4 per game or more over 50 "
            "games (the random policy: −4.87).",
            "00a5523",
            "2026-12-20",
            "PPO-2's Slime runs (from 20 December 18:10)",
            True,
        ),
        Rule(
            "H4",
            "family",
            "Figure 2's claims of no difference (small noise on Walker2D; robustness, twice) "
            "are a family of their own, apart from its tests of a difference.",
            "1dc7238",
            "2026-12-22",
            FIGS_2_4,
            False,
            amends="H1",
            why="a test of no difference answers from its raw p; it only widened the others' "
            "correction",
            revert=_family_of_figure_2,
        ),
        Rule(
            "H3",
            "family",
            "Figure 5's two PPO rows (standard and symmetrical game) are a Holm family.",
            "d8077b6",
            "2026-12-21",
            "PPO-2's Slime runs (from 20 December)",
            False,
        ),
        Rule(
            "M1",
            "measure",
            "Robustness to 0.01 action noise: each archived agent's fitness with and without "
            "the noise, paired by seed.",
            "fbfb97b",
            "2026-12-17",
            FIGS_2_4 + " (the measure defined before it was computed)",
            False,
        ),
        Rule(
            "M3",
            "measure",
            "Sample efficiency: steps to a best return of 1,000 on Hopper v0, from the "
            "archived curves (runs that never reach it counted at the budget).",
            "fbfb97b",
            "2026-12-17",
            FIGS_2_4 + " (the measure defined before it was computed)",
            False,
        ),
        Rule(
            "M4",
            "measure",
            "Sample efficiency on Hopper v5, where both algorithms have walking replications: "
            "steps to the same best return of 1,000.",
            "59cdbb0",
            "2026-12-22",
            "every Hopper v5 run (OpenAI-ES from 16 December, PPO-3 from 22 December)",
            False,
            amends="M3",
            why="on Hopper v0 OpenAI-ES stands and PPO walks: the steps to 1,000 tracked that",
            revert=_steps_v0,
        ),
        Rule(
            "Y1",
            "answer",
            "A synthesis row reads each row it summarises in that row's test direction "
            "(a rank-sum's Hodges-Lehmann shift, then P(superiority)); a cell counts only "
            "where its test can reach p < 0.05 and some agent walks (moves and lasts, as A2).",
            "4dd6557",
            "2026-12-20",
            "the rows it summarises",
            False,
        ),
        Rule(
            "Y2",
            "answer",
            "Section 6's thesis is answered by the standard-game head-to-head (N1's family): "
            "yes when PPO's agents outscore OpenAI-ES's after Holm.",
            "214d0bf",
            "2026-12-22",
            "PPO-2's and protocol 2's Slime runs (17-21 December)",
            False,
            amends="Y1",
            why="a test of PPO alone against ½ compares nothing with OpenAI-ES",
            overrides="the study's claim compares the two algorithms, and the first rule "
            "answered it from PPO's agents alone",
            revert=_old_thesis,
        ),
        Rule(
            "K1",
            "measure",
            "A cost claim is answered by its ratio of seconds per million steps on one core "
            "(bench_costs); no test.",
            "2dd35a7",
            "2026-12-15",
            "bench_costs' measurements (taken after)",
            True,
        ),
        Rule(
            "N1",
            "family",
            "Figure 5's two head-to-heads (PPO's agents against OpenAI-ES's on the score per "
            "game) are a Holm family of their own: no earlier family holds them (protocol 2's "
            "are its five tests, H3's the PPO rows). Figure 4's mirror rows join figures 3-4's "
            "(H1).",
            "7b4c799",
            "2026-12-22",
            "the runs the new rows read (all of them older)",
            False,
        ),
        Rule(
            "X1",
            "answer",
            "Not testable here: nothing to compare (no agent of either condition does what "
            "the claim measures), or a claim about the literature.",
            "4dd6557",
            "2026-12-20",
            "Bipedal's runs (18 December)",
            False,
        ),
    )
}


# The first commit that holds the data each rule judges (an archive folder's first
# replication, or, for the costs, docs/data/costs.csv): a rule is "before the data" when
# its own commit is older (the suite checks every flag against these dates).
FIGS_2_4_DATA, PROTOCOL2_DATA, BIPEDAL_DATA = "569b565", "3f5e0ca", "6a7fba9"
PPO1_DATA, PPO2_LOCO_DATA, PPO2_SLIME_DATA = "420b2d8", "3753b7a", "57c4a2d"
FIRST_DATA: dict[str, str] = {
    **dict.fromkeys(("U1", "V1", "B1", "S1", "H1", "H4", "M1", "M3", "A1", "A2"), FIGS_2_4_DATA),
    **dict.fromkeys(("B5", "S2", "M4", "N1", "S3"), FIGS_2_4_DATA),
    **dict.fromkeys(("P2", "A3", "A4"), PROTOCOL2_DATA),
    **dict.fromkeys(("B4", "X1"), BIPEDAL_DATA),
    "H2": PPO1_DATA,
    "Y1": FIGS_2_4_DATA,
    "C1": PPO2_LOCO_DATA,
    "C2": PPO2_SLIME_DATA,
    "H3": PPO2_SLIME_DATA,
    "Y2": PPO2_SLIME_DATA,
    "K1": "793611e",
}


@dataclass(frozen=True)
class Correction:
    date: str
    commit: str
    row: str
    was: str
    now: str
    why: str


CORRECTIONS: tuple[Correction, ...] = (
    Correction(
        "2026-12-22",
        "ebb6414",
        "With the incentive, PPO travels farther than OpenAI-ES, Walker2D",
        "yes",
        "inconclusive",
        "figure 4's mirror rows are figure 4's claims, so H1's family holds them; for an hour "
        "of 22 December N1 had given them a family of their own (at n = 3: Holm 0.022 there, "
        "0.084 in H1's)",
    ),
    Correction(
        "2026-12-22",
        "7b4c799",
        "OpenAI-ES walks without the incentive, Hopper",
        "yes",
        "inconclusive",
        "the first rules (B1, A1's test) answer; A2/B5's yes is beside",
    ),
    Correction(
        "2026-12-22",
        "7b4c799",
        "OpenAI-ES walks without the incentive, Walker2D",
        "no",
        "inconclusive",
        "the first rules answer; A2/B5's no is beside",
    ),
    Correction(
        "2026-12-22",
        "7b4c799",
        "With the incentive, OpenAI-ES agents stand still, Walker2D",
        "no",
        "inconclusive",
        "the first rules answer; B5's yes is beside",
    ),
    Correction(
        "2026-12-22",
        "7b4c799",
        "Every algorithm walks without the incentive, BipedalWalkerHardcore",
        "no",
        "yes",
        "B1, the first rule, answers, as docs/reproduce.md said the row would; B4's no is beside",
    ),
    Correction(
        "2026-12-22",
        "7b4c799",
        "The incentive lowers the distance of every algorithm, BipedalWalkerHardcore",
        "not testable here",
        "inconclusive",
        "B1 answers; B4's not testable is beside",
    ),
    Correction(
        "2026-12-22",
        "7b4c799",
        "The incentive helps exactly where an algorithm cannot walk without it",
        "partly",
        "no",
        "B1's walking on BipedalWalkerHardcore makes its cell disagree; B4's partly is beside",
    ),
    Correction(
        "2026-12-22",
        "fefd26b",
        "Standard OpenAI-ES fails the standard game",
        "inconclusive",
        "yes",
        "A4 judges it by A3's measure (F5's comparison stays the measurement)",
    ),
    Correction(
        "2026-12-22",
        "214d0bf",
        "PPO tolerates environmental variation better than OpenAI-ES",
        "inconclusive",
        "yes",
        "Y2 answers from the standard-game head-to-head",
    ),
    Correction(
        "2026-12-21",
        "6e58b44",
        "With the incentive, OpenAI-ES agents stand still, Walker2D",
        "yes",
        "no",
        "the answer applied A2's 'lasts' (half of the episodes) to standing; it was set to "
        "B1's standing (the whole of every episode), as the row's test and tables count",
    ),
    Correction(
        "2026-12-20",
        "4dd6557",
        "Without the incentive, OpenAI-ES walks where PPO cannot, Hopper and Walker2D",
        "figures 3-4's Holm family",
        "a family of their own (H2)",
        "the rows were added after the PPO data; the plan keeps H1's answer primary",
    ),
)


def anchor(key: str) -> str:
    return f"plan-{key.lower()}"


def to_primary(claim: Claim) -> Claim:
    """``claim`` as the primary rules answer it: every amendment that does not override its
    predecessor taken back, the latest first, until none is left."""
    while True:
        back = [RULES[k] for k in claim.rules if RULES[k].amends and not RULES[k].overrides]
        if not back:
            return claim
        claim = reverted(claim, max(back, key=lambda r: r.date).key)


def _later(key: str) -> set[str]:
    """The rules that amend ``key``, and those that amend them."""
    out: set[str] = set()
    for r in RULES.values():
        if r.amends == key:
            out |= {r.key} | _later(r.key)
    return out


def upto(claim: Claim, key: str) -> Claim:
    """``claim`` with every amendment made after ``key`` on top of it taken back (so that
    ``key``'s own change can be seen alone)."""
    later = _later(key)
    while True:
        back = [RULES[k] for k in claim.rules if k in later]
        if not back:
            return claim
        claim = reverted(claim, max(back, key=lambda r: r.date).key)


def reverted(claim: Claim, key: str) -> Claim:
    """``claim`` with the one amendment ``key`` taken back."""
    r = RULES[key]
    back = r.revert(claim)  # type: ignore[misc]
    keys = (r.amends if k == key else k for k in claim.rules)
    return dataclasses.replace(back, rules=tuple(dict.fromkeys(keys)))
