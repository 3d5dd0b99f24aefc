"""The study's claims of sections 2 and 3 (computation, samples,
generality, the literature), one row each (joined in the study's order by
:mod:`evorobotpy2.report.inventory`)."""

from __future__ import annotations

from . import answers as a
from . import efficiency as ef
from . import headtohead as h
from . import measures as m
from .claim import (
    PPO_TEST,
    TWO_M,
    Claim,
    conditions,
)

ROWS: list[Claim] = [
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
        conditions("figure3", "hopper_v5", "hopper_v5_ppo"),
        TWO_M + ", archived curves",
        answer=a.by_ppo_reading("locomotion", lambda _: a.generic),
        rules=PPO_TEST + ("S2", "M4"),
    ),
    Claim(
        "2 (section)",
        "section 2",
        "Neither algorithm is generally superior (each is ahead in some head-to-head)",
        "the comparisons do not indicate a general superiority of one algorithm over the other",
        h.no_general_superiority,
        (),
        "the head-to-head rows",
        answer=h.superiority_answer,
        rules=("Y1", "U1", "S1", "H1", "N1", "C1"),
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
