"""The study's claims of figures 1 and 2 (Atari's minimal
strategies; action noise), one row each (joined in the study's order by
:mod:`evorobotpy2.report.inventory`)."""

from __future__ import annotations

from . import answers as a
from . import measures as m
from .claim import (
    F2_H,
    F2_W,
    ROBUST,
    TEN_M,
    TEST,
    TWO_M,
    Claim,
    conditions,
)

ROWS: list[Claim] = [
    # ------------------------------------------------------------------ figure 1
    Claim(
        "1",
        "figure 1",
        "OpenAI-ES players stay in one place; PPO's move",
        "ES players remain in the same location for most of the game",
        None,
        conditions("figure1", "breakout_es", "breakout_ppo", "centipede_es", "centipede_ppo"),
        TEN_M,
        rules=TEST,
    ),
    Claim(
        "1",
        "figure 1",
        "OpenAI-ES scores more than PPO on Centipede",
        "ES outperforms PPO on Centipede",
        None,
        conditions("figure1", "centipede_es", "centipede_ppo"),
        TEN_M,
        rules=TEST,
    ),
    Claim(
        "1",
        "figure 1",
        "PPO scores more than OpenAI-ES on Breakout",
        "PPO outperforms ES on Breakout",
        None,
        conditions("figure1", "breakout_es", "breakout_ppo"),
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
        conditions("figure2", "hopper_v5", "hopper_noise1"),
        TWO_M,
        rules=TEST + ("S2",),
    ),
    Claim(
        "2",
        "figure 2",
        "Small action noise (0.01) beats a deterministic policy, Humanoid",
        "better, p < 0.001",
        None,
        conditions("figure2", "humanoid_noise0", "humanoid_noise1"),
        TEN_M,
        rules=TEST,
    ),
    Claim(
        "2",
        "figure 2, no difference",
        "Small action noise does as well as a deterministic policy, Walker2D",
        "equally good, p > 0.05",
        m.rank_sum(F2_W, "gaussian 0.01", "deterministic", "fitness", kind="same"),
        conditions("figure2", "walker2d_v5", "walker2d_noise1"),
        TWO_M,
        rules=TEST + ("S2",),
    ),
    Claim(
        "2",
        "figure 2",
        "A diagonal gaussian policy is worse than a deterministic one, Hopper",
        "worse, p < 0.001",
        m.rank_sum(F2_H, "deterministic", "diagonal gaussian", "fitness"),
        conditions("figure2", "hopper_v5", "hopper_noise2"),
        TWO_M,
        rules=TEST + ("S2",),
    ),
    Claim(
        "2",
        "figure 2",
        "A diagonal gaussian policy is worse than a deterministic one, Walker2D",
        "worse, p < 0.001",
        m.rank_sum(F2_W, "deterministic", "diagonal gaussian", "fitness"),
        conditions("figure2", "walker2d_v5", "walker2d_noise2"),
        TWO_M,
        rules=TEST + ("S2",),
    ),
    Claim(
        "2",
        "figure 2",
        "A diagonal gaussian policy is worse than a deterministic one, Humanoid",
        "worse, p < 0.001",
        None,
        conditions("figure2", "humanoid_noise0", "humanoid_noise2"),
        TEN_M,
        rules=TEST,
    ),
    Claim(
        "2",
        "figure 2, no difference",
        "Agents trained with 0.01 noise are robust to it, Hopper",
        "solutions robust to this perturbation",
        m.robust("hopper"),
        conditions("figure2", "hopper_noise1"),
        TWO_M + ", archived agents",
        rules=ROBUST,
    ),
    Claim(
        "2",
        "figure 2, no difference",
        "Agents trained with 0.01 noise are robust to it, Walker2D",
        "solutions robust to this perturbation",
        m.robust("walker2d"),
        conditions("figure2", "walker2d_noise1"),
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
]
