"""The study's claims as data, in the study's order, one row each (:data:`CLAIMS`): what
the study reports, in our words; how this project measures it (a function of docs/data,
:mod:`evorobotpy2.report.measures`), or None where it is not run here; the conditions
behind it (for its cost and its command); and its family (Holm's correction runs within
each figure's claims; protocol 2 corrects its own families, each reading's five tests).

Where the study's text makes one sentence of several claims, they are split (a claim per
robot, "walks without" apart from "fails with"); where it speaks of every algorithm on
BipedalWalkerHardcore, the row measures the one run here and says so.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable
from dataclasses import dataclass

from . import answers as a
from . import efficiency as ef
from . import headtohead as h
from . import measures as m
from . import protocol2
from . import slime as sl
from .verdicts import BIPEDAL_WALKS, Measurement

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
ADDED = ("U1", "S3", "N1", "A1", "C1")  # the head-to-heads added with the plan (N1)


def _c(figure: str, *names: str) -> tuple[tuple[str, str], ...]:
    return tuple((figure, n) for n in names)


CLAIMS: list[Claim] = [
    # ------------------------------------------------------------------ figure 1
    Claim(
        "1",
        "figure 1",
        "OpenAI-ES players stay in one place; PPO's move",
        "ES players remain in the same location for most of the game",
        None,
        _c("figure1", "breakout_es", "breakout_ppo", "centipede_es", "centipede_ppo"),
        TEN_M,
        rules=TEST,
    ),
    Claim(
        "1",
        "figure 1",
        "OpenAI-ES scores more than PPO on Centipede",
        "ES outperforms PPO on Centipede",
        None,
        _c("figure1", "centipede_es", "centipede_ppo"),
        TEN_M,
        rules=TEST,
    ),
    Claim(
        "1",
        "figure 1",
        "PPO scores more than OpenAI-ES on Breakout",
        "PPO outperforms ES on Breakout",
        None,
        _c("figure1", "breakout_es", "breakout_ppo"),
        TEN_M,
        rules=TEST,
    ),
    # ------------------------------------------------------------------ figure 2
    Claim(
        "2",
        "figure 2",
        "Small action noise (0.01) beats a deterministic policy, Hopper",
        "better, p < 0.001",
        m.rank_sum(F2_H, "gaussian 0.01", "deterministic", "fitness"),
        _c("figure2", "hopper_v5", "hopper_noise1"),
        TWO_M,
        rules=TEST + ("S2",),
    ),
    Claim(
        "2",
        "figure 2",
        "Small action noise (0.01) beats a deterministic policy, Humanoid",
        "better, p < 0.001",
        None,
        _c("figure2", "humanoid_noise0", "humanoid_noise1"),
        TEN_M,
        rules=TEST,
    ),
    Claim(
        "2",
        "figure 2, no difference",
        "Small action noise does as well as a deterministic policy, Walker2D",
        "equally good, p > 0.05",
        m.rank_sum(F2_W, "gaussian 0.01", "deterministic", "fitness", kind="same"),
        _c("figure2", "walker2d_v5", "walker2d_noise1"),
        TWO_M,
        rules=TEST + ("S2",),
    ),
    Claim(
        "2",
        "figure 2",
        "A diagonal gaussian policy is worse than a deterministic one, Hopper",
        "worse, p < 0.001",
        m.rank_sum(F2_H, "deterministic", "diagonal gaussian", "fitness"),
        _c("figure2", "hopper_v5", "hopper_noise2"),
        TWO_M,
        rules=TEST + ("S2",),
    ),
    Claim(
        "2",
        "figure 2",
        "A diagonal gaussian policy is worse than a deterministic one, Walker2D",
        "worse, p < 0.001",
        m.rank_sum(F2_W, "deterministic", "diagonal gaussian", "fitness"),
        _c("figure2", "walker2d_v5", "walker2d_noise2"),
        TWO_M,
        rules=TEST + ("S2",),
    ),
    Claim(
        "2",
        "figure 2",
        "A diagonal gaussian policy is worse than a deterministic one, Humanoid",
        "worse, p < 0.001",
        None,
        _c("figure2", "humanoid_noise0", "humanoid_noise2"),
        TEN_M,
        rules=TEST,
    ),
    Claim(
        "2",
        "figure 2, no difference",
        "Agents trained with 0.01 noise are robust to it, Hopper",
        "solutions robust to this perturbation",
        m.robust("hopper"),
        _c("figure2", "hopper_noise1"),
        TWO_M + ", archived agents",
        rules=ROBUST,
    ),
    Claim(
        "2",
        "figure 2, no difference",
        "Agents trained with 0.01 noise are robust to it, Walker2D",
        "solutions robust to this perturbation",
        m.robust("walker2d"),
        _c("figure2", "walker2d_noise1"),
        TWO_M + ", archived agents",
        rules=ROBUST,
    ),
    Claim(
        "2",
        "figure 2",
        "Unlike PPO, OpenAI-ES cannot tolerate large action perturbations",
        "unlike the PPO, it is unable to tolerate large perturbations",
        None,
        (),
        "",
        note="PPO always acts with its own diagonal gaussian noise here, as in the study; no "
        "PPO condition varies it, so there is no PPO side to compare (OpenAI-ES's side is the "
        "diagonal-gaussian rows above)",
        answer=a.fixed("not testable here", "no PPO condition varies its action noise"),
        rules=("X1",),
    ),
    # ------------------------------------------------------------------ figures 3-4
    Claim(
        "3",
        "figures 3-4",
        "OpenAI-ES walks without the incentive, Hopper",
        "ES develops a walking behaviour without the incentive",
        m.share(P34_H, "OpenAI-ES v5", "moves"),
        _c("figure3", "hopper_v5"),
        TWO_M,
        answer=a.behaviour(P34_H, "OpenAI-ES v5", "walks", verb="hop and last"),
        rules=BEHAVIOUR,
    ),
    Claim(
        "3-4",
        "figures 3-4",
        "OpenAI-ES fails with the incentive (travels less far), Hopper",
        "ES fails to walk with the incentive",
        m.with_same_agents(
            m.rank_sum(P34_H, "OpenAI-ES v5", "OpenAI-ES v0", "distance", " m"), "OpenAI-ES Hopper"
        ),
        _c("figure4", "hopper_v0"),
        TWO_M,
        rules=TEST + ("S2",),
    ),
    Claim(
        "3",
        "figures 3-4",
        "OpenAI-ES walks without the incentive, Walker2D",
        "as for Hopper",
        m.share(P34_W, "OpenAI-ES v5", "moves"),
        _c("figure3", "walker2d_v5"),
        TWO_M,
        answer=a.behaviour(P34_W, "OpenAI-ES v5", "walks", verb="walk and last"),
        rules=BEHAVIOUR,
    ),
    Claim(
        "3-4",
        "figures 3-4",
        "OpenAI-ES fails with the incentive (travels less far), Walker2D",
        "as for Hopper",
        m.with_same_agents(
            m.rank_sum(P34_W, "OpenAI-ES v5", "OpenAI-ES v0", "distance", " m"),
            "OpenAI-ES Walker2D",
        ),
        _c("figure4", "walker2d_v0"),
        TWO_M,
        rules=TEST + ("S2",),
    ),
    Claim(
        "4",
        "figures 3-4",
        "With the incentive, OpenAI-ES agents stand still, Hopper",
        "they avoid falling by staying still",
        m.two_shares(P34_H, "OpenAI-ES v0", "OpenAI-ES v5", "stands"),
        _c("figure4", "hopper_v0"),
        TWO_M,
        answer=a.behaviour(P34_H, "OpenAI-ES v0", "stands", verb="stand still"),
        rules=BEHAVIOUR,
    ),
    Claim(
        "4",
        "figures 3-4",
        "With the incentive, OpenAI-ES agents stand still, Walker2D",
        "as for Hopper",
        m.two_shares(P34_W, "OpenAI-ES v0", "OpenAI-ES v5", "stands"),
        _c("figure4", "walker2d_v0"),
        TWO_M,
        answer=a.behaviour(P34_W, "OpenAI-ES v0", "stands", verb="stand still"),
        rules=BEHAVIOUR,
    ),
    Claim(
        "3",
        "figures 3-4",
        "PPO agents fall without the incentive, Hopper",
        "they just fall down after a few steps",
        m.by_ppo_reading("locomotion", lambda ppo: m.share(P34_H, f"{ppo} v5", "falls")),
        _c("figure3", "hopper_v5_ppo"),
        TWO_M,
        answer=a.by_ppo_reading(
            "locomotion", lambda ppo: a.behaviour(P34_H, f"{ppo} v5", "falls", verb="fall")
        ),
        rules=PPO_BEHAVIOUR,
    ),
    Claim(
        "3-4",
        "figures 3-4",
        "PPO benefits from the incentive (travels farther), Hopper",
        "PPO benefits from the incentive",
        m.by_ppo_reading(
            "locomotion",
            lambda ppo: m.rank_sum(P34_H, f"{ppo} v0", f"{ppo} v5", "distance", " m"),
        ),
        _c("figure3", "hopper_v5_ppo") + _c("figure4", "hopper_v0_ppo"),
        TWO_M,
        answer=a.by_ppo_reading(
            "locomotion", lambda ppo: a.benefits(P34_H, f"{ppo} v0", f"{ppo} v5")
        ),
        rules=PPO_TEST + ("S2", "A2", "B5"),
    ),
    Claim(
        "3",
        "figures 3-4",
        "PPO agents fall without the incentive, Walker2D",
        "as for Hopper",
        m.by_ppo_reading("locomotion", lambda ppo: m.share(P34_W, f"{ppo} v5", "falls")),
        _c("figure3", "walker2d_v5_ppo"),
        TWO_M,
        answer=a.by_ppo_reading(
            "locomotion", lambda ppo: a.behaviour(P34_W, f"{ppo} v5", "falls", verb="fall")
        ),
        rules=PPO_BEHAVIOUR,
    ),
    Claim(
        "3-4",
        "figures 3-4",
        "PPO benefits from the incentive (travels farther), Walker2D",
        "as for Hopper",
        m.by_ppo_reading(
            "locomotion",
            lambda ppo: m.rank_sum(P34_W, f"{ppo} v0", f"{ppo} v5", "distance", " m"),
        ),
        _c("figure3", "walker2d_v5_ppo") + _c("figure4", "walker2d_v0_ppo"),
        TWO_M,
        answer=a.by_ppo_reading(
            "locomotion", lambda ppo: a.benefits(P34_W, f"{ppo} v0", f"{ppo} v5")
        ),
        rules=PPO_TEST + ("S2", "A2", "B5"),
    ),
    Claim(
        "3-4",
        "figures 3-4",
        "TD3 benefits from the incentive (fails on Walker2D and in some Hopper replications)",
        "TD3 also benefits from the incentive",
        None,
        _c("figure3", "hopper_v5_td3", "walker2d_v5_td3")
        + _c("figure4", "hopper_v0_td3", "walker2d_v0_td3"),
        TWO_M,
        rules=TEST,
    ),
    Claim(
        "3-4",
        "figures 3-4",
        "SAC walks without the incentive in most replications, with a similar average and "
        "a narrower spread with it",
        "SAC is less dependent on the incentive",
        None,
        _c("figure3", "hopper_v5_sac", "walker2d_v5_sac")
        + _c("figure4", "hopper_v0_sac", "walker2d_v0_sac"),
        TWO_M,
        rules=TEST,
    ),
    Claim(
        "3",
        "figures 3-4",
        "Every algorithm walks without the incentive, BipedalWalkerHardcore",
        "all algorithms develop walking without it (here: OpenAI-ES only)",
        m.with_second_reading(
            m.share(P34_B, "OpenAI-ES v5", "moves", 2000),
            m.share(
                P34_B,
                "OpenAI-ES v5",
                "moves",
                2000,
                BIPEDAL_WALKS,
                f"walks by the second reading (≥ {BIPEDAL_WALKS:.1f} units, a tenth of the course)",
            ),
        ),
        _c("figure3", "bipedal_hardcore_v5"),
        TEN_M + ", OpenAI-ES",
        answer=a.behaviour(
            P34_B,
            "OpenAI-ES v5",
            "walks",
            2000,
            BIPEDAL_WALKS,
            " units",
            verb=f"travel {BIPEDAL_WALKS:.1f} units (a tenth of the course) and last",
        ),
        rules=BIPEDAL,
    ),
    Claim(
        "3",
        "figures 3-4",
        "PPO walks without the incentive, BipedalWalkerHardcore",
        "all algorithms develop walking without it",
        None,
        _c("figure3", "bipedal_hardcore_v5_ppo"),
        TEN_M,
        rules=TEST,
    ),
    Claim(
        "3",
        "figures 3-4",
        "TD3 walks without the incentive, BipedalWalkerHardcore",
        "all algorithms develop walking without it",
        None,
        _c("figure3", "bipedal_hardcore_v5_td3"),
        TEN_M,
        rules=TEST,
    ),
    Claim(
        "3",
        "figures 3-4",
        "SAC walks without the incentive, BipedalWalkerHardcore",
        "all algorithms develop walking without it",
        None,
        _c("figure3", "bipedal_hardcore_v5_sac"),
        TEN_M,
        rules=TEST,
    ),
    Claim(
        "3-4",
        "figures 3-4",
        "The incentive lowers the distance of every algorithm, BipedalWalkerHardcore",
        "lower in all cases (here: OpenAI-ES only)",
        m.with_same_agents(
            m.rank_sum(P34_B, "OpenAI-ES v5", "OpenAI-ES v3", "distance"),
            "OpenAI-ES BipedalWalkerHardcore",
        ),
        _c("figure4", "bipedal_hardcore_v3"),
        TEN_M + ", OpenAI-ES",
        answer=a.neither_walks(
            P34_B,
            ("OpenAI-ES v5", "OpenAI-ES v3"),
            2000,
            BIPEDAL_WALKS,
            " units",
            "OpenAI-ES BipedalWalkerHardcore",
        ),
        rules=("U1", "S1", "S2", "H1", "A1", "B4", "X1"),
    ),
    Claim(
        "3-4",
        "figures 3-4",
        "The incentive helps exactly where an algorithm cannot walk without it",
        "positive impact where agents cannot walk without it, negative elsewhere",
        m.incentive_helps_where_it_cannot_walk(),
        (),
        "the cells above",
        answer=a.incentive_synthesis,
        rules=("Y1", "B4"),
    ),
    Claim(
        "3",
        "head-to-head",
        "Without the incentive, OpenAI-ES walks where PPO cannot (travels farther), Hopper",
        "ES walks without the incentive; PPO cannot (it falls)",
        m.by_ppo_reading(
            "locomotion",
            lambda ppo: m.rank_sum(P34_H, "OpenAI-ES v5", f"{ppo} v5", "distance", " m"),
        ),
        _c("figure3", "hopper_v5", "hopper_v5_ppo"),
        TWO_M,
        answer=a.head_to_head(P34_H, "OpenAI-ES v5", lambda ppo: f"{ppo} v5"),
        rules=HEAD_TO_HEAD,
    ),
    Claim(
        "3",
        "head-to-head",
        "Without the incentive, OpenAI-ES walks where PPO cannot (travels farther), Walker2D",
        "ES walks without the incentive; PPO cannot (it falls)",
        m.by_ppo_reading(
            "locomotion",
            lambda ppo: m.rank_sum(P34_W, "OpenAI-ES v5", f"{ppo} v5", "distance", " m"),
        ),
        _c("figure3", "walker2d_v5", "walker2d_v5_ppo"),
        TWO_M,
        answer=a.head_to_head(P34_W, "OpenAI-ES v5", lambda ppo: f"{ppo} v5"),
        rules=HEAD_TO_HEAD,
    ),
    Claim(
        "4",
        "head-to-head, added",
        "With the incentive, PPO travels farther than OpenAI-ES, Hopper",
        "figure 4: with the incentive PPO's agents walk, OpenAI-ES's stay still",
        h.row("mirror Hopper"),
        _c("figure4", "hopper_v0", "hopper_v0_ppo"),
        TWO_M,
        answer=a.by_ppo_reading("locomotion", lambda _: a.generic),
        rules=ADDED,
    ),
    Claim(
        "4",
        "head-to-head, added",
        "With the incentive, PPO travels farther than OpenAI-ES, Walker2D",
        "figure 4: with the incentive PPO's agents walk, OpenAI-ES's stay still",
        h.row("mirror Walker2D"),
        _c("figure4", "walker2d_v0", "walker2d_v0_ppo"),
        TWO_M,
        answer=a.by_ppo_reading("locomotion", lambda _: a.generic),
        rules=ADDED,
    ),
    # ------------------------------------------------------------------ figures 5-6
    Claim(
        "5",
        "protocol 2",
        "PPO quickly learns the standard Slime Volley",
        "PPO quickly develops effective agents (figure 5, top)",
        m.by_ppo_reading("slime", sl.slime_learns),
        _c("ppo-zoo-slime", "slimevolley_ppo_zoo"),  # the chosen reading's, as below
        TEN_M + ", seed 1",
        answer=a.ppo_slime,
        rules=SLIME_PPO,
    ),
    Claim(
        "5",
        "protocol 2",
        "PPO learns the symmetrical Slime Volley",
        "PPO develops effective agents (figure 5, bottom)",
        m.by_ppo_reading("slime", sl.slime_effective),
        # the chosen reading's condition (the Slime control chose reading 2), costed and
        # followed while it trains; reading 1's is measured beside it
        _c("ppo-zoo-slime", "slimevolley_symmetric_ppo_zoo"),
        TEN_M,
        answer=a.ppo_slime_effective,
        rules=SLIME_PPO,
    ),
    Claim(
        "5",
        "head-to-head, added",
        "PPO outscores OpenAI-ES on the standard Slime Volley",
        "PPO develops effective agents while ES fails (figure 5, top)",
        h.row("slime standard"),
        _c("ppo-zoo-slime", "slimevolley_ppo_zoo")
        + _c("protocol2-survival-lives", "slimevolley_standard_es_survival"),
        TEN_M,
        answer=a.by_ppo_reading("slime", lambda _: a.generic),
        rules=ADDED + ("P2",),
    ),
    Claim(
        "5",
        "head-to-head, added",
        "PPO outscores OpenAI-ES on the symmetrical Slime Volley",
        "figure 5, bottom: both learn; PPO's curve above ES's",
        h.row("slime symmetrical"),
        _c("ppo-zoo-slime", "slimevolley_symmetric_ppo_zoo")
        + _c("protocol2-survival-lives", "slimevolley_symmetric_standard_es_survival"),
        TEN_M,
        answer=a.by_ppo_reading("slime", lambda _: a.generic),
        rules=ADDED + ("P2",),
    ),
    Claim(
        "5",
        "protocol 2",
        "Standard OpenAI-ES solves the symmetrical Slime Volley",
        "ES solves the symmetrical version (figure 5, bottom)",
        protocol2.claim("L2"),
        _c("protocol2-survival-lives", "slimevolley_symmetric_standard_es_survival"),
        TEN_M,
        answer=a.slime_plays("survival_lives", "symmetrical, standard"),
        rules=PROTOCOL2 + ("A3",),
    ),
    Claim(
        "5",
        "protocol 2",
        "Standard OpenAI-ES fails the standard game (does worse there than on the symmetrical one)",
        "ES fails on the standard game (figure 5, top)",
        protocol2.claim("F5", also=("L1",)),
        _c("protocol2-survival-lives", "slimevolley_standard_es_survival"),
        TEN_M,
        rules=PROTOCOL2,
    ),
    Claim(
        "6",
        "protocol 2",
        "Super-symmetric OpenAI-ES beats standard on the symmetrical game",
        "significantly better, p < 0.01",
        protocol2.claim("F6", also=("L3",)),
        _c("protocol2-survival-lives", "slimevolley_symmetric_supersymmetric_es_survival"),
        TEN_M,
        rules=PROTOCOL2,
    ),
    Claim(
        "6 (section)",
        "protocol 2",
        "PPO tolerates environmental variation better than OpenAI-ES (PPO learns the "
        "standard game, OpenAI-ES does not)",
        "the PPO tolerates environmental variations better than the OpenAI-ES",
        h.thesis,
        (),
        "the Slime Volley rows",
        answer=h.thesis_answer,
        rules=("Y2", "U1", "S1", "N1", "C1", "P2"),
    ),
    Claim(
        "6 (section)",
        "protocol 2",
        "PPO's advantage filters the environment's variation out of the reward",
        "the utilization of the advantage permits to filter out ... the effect of the "
        "environmental conditions",
        None,
        (),
        "",
        note="the study argues the mechanism and runs no test of it; a test would train PPO "
        "on the standard game with and without its critic's baseline",
        answer=a.fixed("not testable here", "the study argues it and runs no test of it"),
        rules=("X1",),
    ),
    # ------------------------------------------------------------------ costs (section 2)
    Claim(
        "2 (section)",
        "costs",
        "OpenAI-ES costs less computation per step than PPO, TD3, SAC",
        "ES is less computationally expensive",
        m.by_ppo_reading(
            "locomotion", lambda ppo: ef.cost("costs.csv", "OpenAI-ES", (ppo, "TD3", "SAC"))
        ),
        (),
        "bench_costs",
        answer=a.cost,
        rules=("K1", "C1"),
    ),
    Claim(
        "2 (section)",
        "costs",
        "OpenAI-ES benefits more from parallelisation",
        "ES can benefit more from parallelisation",
        None,
        (),
        "",
        note="needs many more cores than this 2-core machine; docs/parallel.md has a model "
        "of the speed-up from real episode lengths, not a measurement",
        rules=("K1",),
    ),
    Claim(
        "2 (section)",
        "costs",
        "OpenAI-ES needs more environment steps",
        "ES is less sample efficient",
        m.by_ppo_reading("locomotion", lambda ppo: ef.more_steps(ppo, "v5")),
        _c("figure3", "hopper_v5", "hopper_v5_ppo"),
        TWO_M + ", archived curves",
        answer=a.by_ppo_reading("locomotion", lambda _: a.generic),
        rules=PPO_TEST + ("S2", "M4"),
    ),
    Claim(
        "2 (section)",
        "head-to-head, added",
        "Neither algorithm is generally superior (each is ahead in some head-to-head)",
        "the comparisons do not indicate a general superiority of one algorithm over the other",
        h.no_general_superiority,
        (),
        "the head-to-head rows",
        answer=h.superiority_answer,
        rules=("Y1", "U1", "S1", "N1", "C1"),
    ),
    Claim(
        "3 (section)",
        "literature",
        "OpenAI-ES copes with sparse rewards better than reinforcement learning",
        "EAs do not suffer from sparse rewards; RLs struggle with temporal credit assignment",
        None,
        (),
        "",
        note="the study argues it from the literature (its section 3) and runs no experiment on it",
        answer=a.fixed(
            "not testable here", "a claim about the literature; the study runs no test of it"
        ),
        rules=("X1",),
    ),
]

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
    for c in CLAIMS
]
