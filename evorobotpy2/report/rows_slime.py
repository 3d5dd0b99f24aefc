"""The study's claims of figures 5 and 6 (Slime Volley:
environmental variation), one row each (joined in the study's order by
:mod:`evorobotpy2.report.inventory`)."""

from __future__ import annotations

from . import answers as a
from . import headtohead as h
from . import measures as m
from . import protocol2
from . import slime as sl
from .claim import (
    PROTOCOL2,
    SLIME_H2H,
    SLIME_PPO,
    TEN_M,
    Claim,
    conditions,
)

ROWS: list[Claim] = [
    # ------------------------------------------------------------------ figures 5-6
    Claim(
        "5",
        "protocol 2",
        "PPO quickly learns the standard Slime Volley",
        "PPO quickly develops effective agents (figure 5, top)",
        m.by_ppo_reading("slime", sl.slime_learns),
        conditions("ppo-zoo-slime", "slimevolley_ppo_zoo"),  # the chosen reading's, as below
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
        conditions("ppo-zoo-slime", "slimevolley_symmetric_ppo_zoo"),
        TEN_M,
        answer=a.ppo_slime_effective,
        rules=SLIME_PPO,
    ),
    Claim(
        "5",
        "head-to-head, Slime Volley",
        "PPO outscores OpenAI-ES on the standard Slime Volley",
        "PPO develops effective agents while ES fails (figure 5, top)",
        h.row("slime standard"),
        conditions("ppo-zoo-slime", "slimevolley_ppo_zoo")
        + conditions("protocol2-survival-lives", "slimevolley_standard_es_survival"),
        TEN_M,
        answer=a.by_ppo_reading("slime", lambda _: a.generic),
        rules=SLIME_H2H,
    ),
    Claim(
        "5",
        "head-to-head, Slime Volley",
        "PPO outscores OpenAI-ES on the symmetrical Slime Volley",
        "figure 5, bottom: both learn; PPO's curve above ES's",
        h.row("slime symmetrical"),
        conditions("ppo-zoo-slime", "slimevolley_symmetric_ppo_zoo")
        + conditions("protocol2-survival-lives", "slimevolley_symmetric_standard_es_survival"),
        TEN_M,
        answer=a.by_ppo_reading("slime", lambda _: a.generic),
        rules=SLIME_H2H,
    ),
    Claim(
        "5",
        "protocol 2",
        "Standard OpenAI-ES solves the symmetrical Slime Volley",
        "ES solves the symmetrical version (figure 5, bottom)",
        protocol2.claim("L2"),
        conditions("protocol2-survival-lives", "slimevolley_symmetric_standard_es_survival"),
        TEN_M,
        tests="of L2: above their initial networks",
        answer=a.slime_plays("survival_lives", "symmetrical, standard"),
        rules=PROTOCOL2 + ("A3",),
    ),
    Claim(
        "5",
        "protocol 2",
        "Standard OpenAI-ES fails the standard game",
        "ES fails on the standard game (figure 5, top)",
        protocol2.claim("F5", also=("L1",)),
        conditions("protocol2-survival-lives", "slimevolley_standard_es_survival"),
        TEN_M,
        answer=a.slime_plays("survival_lives", "standard game, standard", fails=True),
        tests="of F5: worse than on the symmetrical game",
        rules=PROTOCOL2 + ("A4",),
    ),
    Claim(
        "6",
        "protocol 2",
        "Super-symmetric OpenAI-ES beats standard on the symmetrical game",
        "significantly better, p < 0.01",
        protocol2.claim("F6", also=("L3",)),
        conditions("protocol2-survival-lives", "slimevolley_symmetric_supersymmetric_es_survival"),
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
]
