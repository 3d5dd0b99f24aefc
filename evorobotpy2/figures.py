"""The study's figures as data: each figure (an :class:`Experiment`) groups conditions in
panels, one comparison each; a :class:`Condition` is an ini of the package's ``ini/`` folder
(``ini/study/``, package data) with, where it differs from it, ini keys of its own, and a
folder name. A condition shared by two figures (figure 5's and figure 6's standard
OpenAI-ES on the symmetrical game, say) has one name and one folder, trained once.

Also here: the smoke budget (:data:`SMOKE`) and the single-core throughputs that
``reproduce.py list`` turns into CPU-hours (:data:`STEPS_PER_SECOND`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from .config import Config


@dataclass(frozen=True)
class Condition:
    name: str  # its folder under OUTDIR (unique across the figures)
    ini: str  # relative to the project's ini/ folder
    label: str = ""  # in figures and tables (default: the name)
    settings: tuple[tuple[str, str], ...] = ()  # ini keys that make it differ from its ini

    @property
    def shown(self) -> str:
        return self.label or self.name


@dataclass(frozen=True)
class Experiment:
    name: str
    title: str
    panels: Mapping[str, tuple[Condition, ...]]  # one comparison per panel
    column: str  # the post-evaluation column compared (distance, fitness)
    replications: int = 10  # the study's
    positions: bool = False  # also the player-position maps (figure 1)
    episodes: int = 5  # post-evaluation episodes per agent (reproduce.py -e)
    curves: tuple[str, ...] = ("bestgfit",)  # statS columns drawn as training curves
    learning: bool = False  # also the learning table (first/last generations, initial net)
    judged: str = ""  # a label: the first panel in which it learns is the experiment's choice
    # The protocol of docs/reproduce.md whose tests its analysis prints: 1, the readings
    # sweep's learning criterion (with ``learning``); 2, figures 5-6's five tests.
    protocol: int = 1

    @property
    def conditions(self) -> list[Condition]:
        return [c for panel in self.panels.values() for c in panel]


def _study(stem: str, label: str = "", reading: str = "game-lives") -> Condition:
    """The study's ini ``stem``, trained under a Slime Volley ``reading`` (the default one
    is the ini as it is)."""
    suffix, kwargs = SLIME_READINGS[reading]
    settings = (("env_kwargs", kwargs),) if kwargs else ()
    return Condition(stem + suffix, f"study/{stem}.ini", label, settings)


# The readings of the Slime Volley game the study trained on (it does not say): name ->
# (folder suffix, [EXP] env_kwargs), in the order of how little they change the package's
# game (docs/reproduce.md, "Slime Volley: the training game"). Post-evaluations always play
# the standard game.
SLIME_READINGS: dict[str, tuple[str, str]] = {
    "game-lives": ("", ""),  # the package's game: ±1 per point, 5 lives
    "survival-lives": ("_survival", "reward=survival"),  # + 0.01 per step survived
    "game-time": ("_time", "ending=time"),  # the whole 3000 steps, lives restored
}
# What every Slime Volley figure compares: the score of 50 post-evaluation games per agent
# (in steps of 0.02), the best post-evaluated score and the population mean during
# training, and whether each condition learns (the readings protocol's test).
SLIME = {
    "column": "fitness",
    "episodes": 50,
    "curves": ("bestgfit", "avgfit"),
    "learning": True,
}


def _slime_figures(reading: str) -> list[Experiment]:
    """Figures 5 and 6 with every condition trained under ``reading``."""
    suffix = SLIME_READINGS[reading][0].replace("_", "-")
    under = "" if reading == "game-lives" else f" (trained under the {reading} reading)"
    return [
        Experiment(
            "figure5" + suffix,
            "PPO and OpenAI-ES on the standard and the symmetrical Slime Volley" + under,
            {
                game: (
                    _study(f"slimevolley{infix}_ppo", "PPO", reading),
                    _study(f"slimevolley{infix}_standard_es", "OpenAI-ES", reading),
                )
                for game, infix in (("standard", ""), ("symmetrical", "_symmetric"))
            },
            **SLIME,
        ),
        Experiment(
            "figure6" + suffix,
            "super-symmetric vs standard OpenAI-ES on the symmetrical Slime Volley" + under,
            {
                "symmetrical": (
                    _study("slimevolley_symmetric_standard_es", "standard", reading),
                    _study("slimevolley_symmetric_supersymmetric_es", "super-symmetric", reading),
                )
            },
            **SLIME,
        ),
    ]


def _protocol2(reading: str) -> Experiment:
    """Protocol 2 of docs/reproduce.md: figures 5 and 6's OpenAI-ES conditions under one
    reading, in one panel (figure 6: the two variants on the symmetrical game; figure 5:
    standard OpenAI-ES on either game)."""
    return Experiment(
        f"protocol2-{reading}",
        "figures 5 and 6's OpenAI-ES conditions, protocol 2 of docs/reproduce.md (trained "
        f"under the {reading} reading)",
        {
            reading.replace("-", "_"): (
                _study("slimevolley_standard_es", "standard game, standard", reading),
                _study("slimevolley_symmetric_standard_es", "symmetrical, standard", reading),
                _study(
                    "slimevolley_symmetric_supersymmetric_es",
                    "symmetrical, super-symmetric",
                    reading,
                ),
            )
        },
        **SLIME,
        protocol=2,
    )


PROTOCOL2_READINGS = ("survival-lives", "game-lives")

# PPO reading 2 of docs/reproduce.md ("PPO reading 2"): the appendix's rollout per
# environment, in the zoo's number of environments; its conditions are reading 1's inis
# with this suffix.
PPO_ZOO = "_ppo_zoo"
PPO_ZOO_LABEL = "PPO (reading 2)"
# PPO reading 3 ("PPO reading 3"): reading 2 with the zoo's learning rate, lin_2.5e-4.
PPO_ZOOLR = "_ppo_zoolr"
PPO_ZOOLR_LABEL = "PPO (reading 3)"
# rl-baselines3-zoo's own tuned PPO (the locomotion pipeline's control's settings): not the
# study's; shown beside the study's PPO by reading 3's choice rule, never as its answer.
PPO_RLZOO = "_ppo_rlzoo"
PPO_RLZOO_LABEL = "the zoo's tuned PPO"


def _ppo_readings(stem: str) -> tuple[Condition, ...]:
    """PPO on ``stem`` under reading 1 and reading 2, the pair a control compares."""
    return (_study(stem + "_ppo", "PPO (reading 1)"), _study(stem + PPO_ZOO, PPO_ZOO_LABEL))


def _locomotion_campaign(name: str, suffix: str, title: str) -> Experiment:
    """One PPO setting (the ini suffix ``suffix``) on Hopper and Walker2D without and with
    the upright incentive, figures 3-4's PPO cells, to the study's n."""
    return Experiment(
        name,
        title + " on Hopper and Walker2D without and with the upright incentive",
        {
            problem: (
                _study(f"{problem}_v5{suffix}", "without the incentive"),
                _study(f"{problem}_v0{suffix}", "with the incentive"),
            )
            for problem in ("hopper", "walker2d")
        },
        column="distance",
    )


def _ppo_experiments() -> list[Experiment]:
    """Readings 2 and 3's controls and campaigns, and the tuned PPO's (docs/reproduce.md,
    "PPO reading 2", "PPO reading 3")."""
    return [
        Experiment(
            "ppo-control-locomotion",
            "PPO reading 2's locomotion control: Walker2D with the upright bonus, beside reading 1",
            {"walker2d_v0": _ppo_readings("walker2d_v0")},
            column="distance",
            replications=3,
        ),
        Experiment(
            "ppo-control-slime",
            "PPO reading 2's Slime Volley control, beside reading 1 and slimevolleygym's own "
            "PPO settings (the pipeline's control)",
            {
                "standard": (
                    *_ppo_readings("slimevolley"),
                    _study("slimevolley_ppo_slimevolleygym", "slimevolleygym's PPO"),
                )
            },
            replications=3,
            **SLIME,
        ),
        Experiment(
            "ppo-pipeline-locomotion",
            "The locomotion pipeline's control: rl-baselines3-zoo's own tuned PPO on Walker2D "
            "with the upright bonus (not the study's settings)",
            {"walker2d_v0": (_study("walker2d_v0_ppo_rlzoo", "the zoo's tuned PPO"),)},
            column="distance",
            replications=2,
        ),
        _locomotion_campaign("ppo-zoo-locomotion", PPO_ZOO, "PPO reading 2"),
        Experiment(
            "ppo-control-zoolr",
            "PPO reading 3's locomotion control (the zoo's learning rate): Walker2D with the "
            "upright bonus, beside readings 1 and 2",
            {
                "walker2d_v0": (
                    *_ppo_readings("walker2d_v0"),
                    _study("walker2d_v0" + PPO_ZOOLR, PPO_ZOOLR_LABEL),
                )
            },
            column="distance",
            replications=3,
        ),
        _locomotion_campaign("ppo-zoolr-locomotion", PPO_ZOOLR, "PPO reading 3"),
        _locomotion_campaign(
            "ppo-rlzoo-locomotion", PPO_RLZOO, "The zoo's tuned PPO (not the study's settings)"
        ),
        Experiment(
            "ppo-zoo-slime",
            "PPO reading 2 on the standard and the symmetrical Slime Volley",
            {
                "slime": (
                    _study(f"slimevolley{PPO_ZOO}", "standard game"),
                    _study(f"slimevolley_symmetric{PPO_ZOO}", "symmetrical game"),
                )
            },
            **SLIME,
        ),
    ]


def _algorithms(problem: str, version: str) -> tuple[Condition, ...]:
    es = problem + "_" + version
    return (
        _study(es, "OpenAI-ES"),
        _study(es + "_ppo", "PPO"),
        _study(es + "_td3", "TD3"),
        _study(es + "_sac", "SAC"),
    )


def _noise(problem: str, deterministic: str) -> tuple[Condition, ...]:
    return (
        _study(deterministic, "deterministic"),
        _study(f"{problem}_noise1", "gaussian 0.01"),
        _study(f"{problem}_noise2", "diagonal gaussian"),
    )


EXPERIMENTS: dict[str, Experiment] = {
    e.name: e
    for e in (
        Experiment(
            "figure1",
            "OpenAI-ES and PPO on Breakout and Centipede: scores and where the player stands",
            {
                "breakout": (_study("breakout_es", "OpenAI-ES"), _study("breakout_ppo", "PPO")),
                "centipede": (
                    _study("centipede_es", "OpenAI-ES"),
                    _study("centipede_ppo", "PPO"),
                ),
            },
            column="fitness",
            replications=5,
            positions=True,
        ),
        Experiment(
            "figure2",
            "OpenAI-ES with deterministic, slightly noisy and diagonal-gaussian policies",
            {
                "hopper": _noise("hopper", "hopper_v5"),
                "walker2d": _noise("walker2d", "walker2d_v5"),
                "humanoid": _noise("humanoid", "humanoid_noise0"),
            },
            column="fitness",
        ),
        Experiment(
            "figure3",
            "distance travelled without the upright incentive, four algorithms",
            {
                "hopper": _algorithms("hopper", "v5"),
                "walker2d": _algorithms("walker2d", "v5"),
                "bipedal_hardcore": _algorithms("bipedal_hardcore", "v5"),
            },
            column="distance",
        ),
        Experiment(
            "figure4",
            "distance travelled with the upright incentive, four algorithms",
            {
                "hopper": _algorithms("hopper", "v0"),
                "walker2d": _algorithms("walker2d", "v0"),
                "bipedal_hardcore": _algorithms("bipedal_hardcore", "v3"),
            },
            column="distance",
        ),
        Experiment(
            "figures34",
            "the upright incentive's effect, figures 3 and 4 together: each robot's OpenAI-ES "
            "without it against with it (the incentive's rank-sum test)",
            {
                "hopper": (_study("hopper_v5", "without (v5)"), _study("hopper_v0", "with (v0)")),
                "walker2d": (
                    _study("walker2d_v5", "without (v5)"),
                    _study("walker2d_v0", "with (v0)"),
                ),
                "bipedal_hardcore": (
                    _study("bipedal_hardcore_v5", "without (v5)"),
                    _study("bipedal_hardcore_v3", "with (v3)"),
                ),
            },
            column="distance",
        ),
        *_slime_figures("game-lives"),
        Experiment(
            "figure6-gamepairs",
            "figure 6 under the other reading: the second game mirrors the first",
            {
                "symmetrical": (
                    _study("slimevolley_symmetric_standard_es_gamepairs", "standard"),
                    _study("slimevolley_symmetric_supersymmetric_es_gamepairs", "super-symmetric"),
                )
            },
            **SLIME,
        ),
        Experiment(
            "slime-readings",
            "which training game lets standard OpenAI-ES learn the symmetrical Slime Volley: "
            "standard and super-symmetric OpenAI-ES under each reading (the protocol of "
            "docs/reproduce.md)",
            {
                reading.replace("-", "_"): (
                    _study("slimevolley_symmetric_standard_es", "standard", reading),
                    _study("slimevolley_symmetric_supersymmetric_es", "super-symmetric", reading),
                )
                for reading in SLIME_READINGS
            },
            replications=3,
            judged="standard",
            **SLIME,
        ),
        *(e for r in list(SLIME_READINGS)[1:] for e in _slime_figures(r)),
        *(_protocol2(r) for r in PROTOCOL2_READINGS),
        *_ppo_experiments(),
    )
}

# A budget that runs the whole pipeline in seconds (keys that a condition's sections do
# not have are left out for it).
SMOKE = {
    "maxmsteps": "0.004",
    "sampleSize": "4",
    "maxsteps": "200",
    "pepisodes": "2",
    "episodes": "1",
    "evaleach": "1000",
    "n_steps": "256",
    "batch_size": "64",
    "learning_starts": "200",
    "buffer_size": "10000",
    "train_freq": "1",
    "gradient_steps": "1",
    "n_envs": "2",
    "noise_table": "2",
    "vbn": "16",
}

# Single-core throughput (environment steps per second, post-evaluation included) measured
# on the development machine (docs/results.md: bench/bench_costs.py), for the estimates of
# `reproduce.py list`; an environment not listed is estimated from the algorithm's default.
STEPS_PER_SECOND: dict[tuple, float] = {
    ("OpenAI-ES", "HopperBulletEnv"): 9170,
    ("OpenAI-ES", "Walker2DBulletEnv"): 5470,
    ("OpenAI-ES", "HumanoidBulletEnv"): 2540,
    # BipedalWalkerHardcore, the study's setting (10 episodes of up to 2,000 steps per
    # evaluation): all 20 whole 10 M-step runs of figures 3-4 (bipedal_hardcore_v3 and _v5,
    # seeds 1-10), two side by side on the two cores of the AMD EPYC machine (18-19 December
    # 2026; their provenance files, `bench/archive_throughput.py`): median 3,726 steps/s
    # (2,882 to 4,993; the slow ones beside CI runs), about 45 minutes a replication.
    ("OpenAI-ES", "BipedalWalkerHardcore"): 3730,
    # Slime Volley: whole 10 M-step runs of the study's setting (the baseline opponent's
    # network runs every step), protocol 2's first replications, two side by side on the AMD
    # EPYC machine (December 2026): 13,500 steps/s (12 minutes a replication). An earlier
    # figure, 42,000 steps/s, was a lone run on the Intel machine.
    ("OpenAI-ES", "SlimeVolley"): 13500,
    ("OpenAI-ES", "SlimeVolleySymmetric"): 13500,
    ("OpenAI-ES", "Breakout"): 800,
    ("OpenAI-ES", "Centipede"): 800,
    ("PPO", "Breakout"): 300,
    ("PPO", "Centipede"): 300,
    # A whole 2 M-step Hopper run of the study's setting, two runs side by side on the two
    # cores (hopper_v5_ppo and hopper_v0_ppo seed 1, December 2026): 46.5 minutes, 717 steps/s.
    ("PPO", "HopperBulletEnv"): 717,
    # Whole 2 M-step Walker2D runs of the study's setting, all six of figures 3-4
    # (walker2d_v5_ppo and _v0_ppo seeds 1-3), the two conditions of a seed side by side on
    # the two cores of the AMD EPYC machine (19-20 December 2026; their provenance files,
    # `bench/archive_throughput.py`): median 660 steps/s (577 to 789; the slowest pair
    # beside a CI run), about 50 minutes a replication.
    ("PPO", "Walker2DBulletEnv"): 660,
    # Slime Volley, slimevolley_ppo seed 1 from 3.95 M to 5.55 M steps, its one process on
    # one core of the AMD EPYC machine beside light work (18 December 2026, its live log):
    # 614 steps/s (the 256-unit networks' gradient steps are 60% of it). Its first 1.5 M
    # steps, beside a PPO Hopper run, went at 460.
    ("PPO", "SlimeVolley"): 614,
    ("PPO", "SlimeVolleySymmetric"): 614,
    # PPO reading 2 (the zoo's 16 or 8 environments, docs/reproduce.md). Walker2D: its
    # three whole 2 M-step runs (walker2d_v0_ppo_zoo seeds 1-3, 20 December 2026, AMD EPYC,
    # each beside another run; their provenance, `bench/archive_throughput.py`): median
    # 706 steps/s (644 to 710). Slime Volley: its control's three replications to 3 M steps
    # (slimevolley_ppo_zoo seeds 1-3, 20 December 2026, AMD EPYC, their live logs): three
    # runs on the two cores at 392 steps/s each (588 a core), 530-590 with a core each.
    # Hopper, until runs of its own: reading 1's throughput times the ratio that
    # bench/bench_ppo_envs.py measured side by side (1.65; docs/performance.md).
    ("PPO", "Walker2DBulletEnv", 16): 706,
    # PPO reading 3 (lin_2.5e-4): its control's seeds 1 and 2 (walker2d_v0_ppo_zoolr, 22
    # December 2026, AMD EPYC, side by side on the two cores; their provenance files):
    # 1,118 steps/s, faster than reading 2's, whose agents fell (a fallen robot's episode
    # ends and PyBullet's resets are dear). Hopper until runs of its own: reading 2's.
    ("PPO", "Walker2DBulletEnv", 16, "lin_2.5e-4"): 1118,
    # The zoo's tuned PPO (3e-5, 20 epochs, gSDE): the locomotion pipeline's control's two
    # runs (walker2d_v0_ppo_rlzoo, 21 December 2026, side by side): 624 steps/s.
    ("PPO", "Walker2DBulletEnv", 16, "3e-5"): 624,
    ("PPO", "HopperBulletEnv", 16, "3e-5"): 624,
    ("PPO", "HopperBulletEnv", 16): 1180,
    ("PPO", "SlimeVolley", 8): 590,
    ("PPO", "SlimeVolleySymmetric", 8): 590,
    # RL on Hopper, bench_costs.py of 2026-12-15 with speedups = 1, from CPU seconds (the
    # machine was shared: CPU time is what one idle core would take): PPO 1,168 s, TD3
    # 8,610 s, SAC 13,046 s per million steps (docs/performance.md).
    ("PPO", None): 856,
    ("TD3", None): 116,
    ("SAC", None): 77,
    ("OpenAI-ES", None): 5000,
}


def steps_per_second(config: Config) -> float:
    """The measured throughput of ``config``'s algorithm on its environment: an entry for
    its number of environments and learning rate (PPO reading 3 and the zoo's tuned PPO,
    whose runs differ from reading 2's), else for its number of environments (RL's
    ``n_envs`` above 1: PPO reading 2), else for the environment, else the algorithm's
    default."""
    env = config.exp.environment.split("-v")[0].split("/")[-1]
    algo = config.exp.algo
    n_envs = getattr(config.algo, "n_envs", 1)
    rate = str(getattr(config.algo, "learning_rate", ""))
    return (
        STEPS_PER_SECOND.get((algo, env, n_envs, rate))
        or STEPS_PER_SECOND.get((algo, env, n_envs))
        or STEPS_PER_SECOND.get((algo, env))
        or STEPS_PER_SECOND[(algo, None)]
    )
