"""The page's datasets: each a CSV family of docs/data, made from the post-evaluation rows of
some archived conditions, relabelled for the page (:data:`DATASETS`).

A dataset ``NAME`` gives ``NAME_posteval.csv`` (the best agents' rows, one per episode), with
``initial`` also ``NAME_initial.csv`` (the initial networks' rows over the same episodes),
with ``learning`` also ``NAME_learning.csv`` (protocol 1's per-replication learning table),
and its pictures (:mod:`evorobotpy2.report.draw`).
"""

from __future__ import annotations

from dataclasses import dataclass

from xenvs.slimevolley import SURVIVAL_BONUS

from .verdicts import BIPEDAL_WALKS


@dataclass(frozen=True)
class Dataset:
    episodes: int
    conditions: tuple[tuple[str, str], ...]  # (label on the page, condition folder name)
    column: str = "fitness"  # the post-evaluation column its box plot shows
    curves: tuple[str, ...] = ("bestgfit",)  # the statS columns its curves show
    initial: bool = False  # its initial networks' rows too
    learning: bool = False  # protocol 1's learning table too
    seeds: tuple[int, ...] = ()  # only these replications (empty: all)
    full_episode: int = 1000  # steps of an episode that ends at the time limit
    survival: float = 0.0  # the reading's bonus per step (its units: score + bonus·steps)
    unit: str = ""  # of its column on the page (" m" for the locomotors' distance)
    walks_at: float = 0.0  # a second, stricter walking reading's distance (0: none)

    def units(self, row: dict) -> float:
        """One game's performance in the reading's units (protocol 2's measure (ii))."""
        return float(row["fitness"]) + self.survival * float(row["steps"])


def _pairs(*pairs: tuple[str, str]) -> tuple[tuple[str, str], ...]:
    return tuple(pairs)


SLIME_CURVES = ("bestgfit", "avgfit")
PROTOCOL2_LABELS = (
    ("standard game, standard", "slimevolley_standard_es"),
    ("symmetrical, standard", "slimevolley_symmetric_standard_es"),
    ("symmetrical, super-symmetric", "slimevolley_symmetric_supersymmetric_es"),
)
# Slime Volley's readings of the training game: (name on the page, folder suffix, bonus).
READINGS = (
    ("game_lives", "", 0.0),
    ("survival_lives", "_survival", SURVIVAL_BONUS),
    ("game_time", "_time", 0.0),
)
READING_NAMES = {
    "game_lives": "game, lives",
    "survival_lives": "survival, lives",
    "game_time": "game, time",
}


def _datasets() -> dict[str, Dataset]:
    out = {
        "figures34_hopper": Dataset(
            5,
            _pairs(
                ("OpenAI-ES v5", "hopper_v5"),
                ("OpenAI-ES v0", "hopper_v0"),
                ("PPO-1 v5", "hopper_v5_ppo"),
                ("PPO-1 v0", "hopper_v0_ppo"),
                ("PPO-2 v5", "hopper_v5_ppo_zoo"),
                ("PPO-2 v0", "hopper_v0_ppo_zoo"),
                ("PPO-3 v5", "hopper_v5_ppo_zoolr"),
                ("PPO-3 v0", "hopper_v0_ppo_zoolr"),
                ("tuned PPO v5", "hopper_v5_ppo_rlzoo"),
                ("tuned PPO v0", "hopper_v0_ppo_rlzoo"),
            ),
            column="distance",
            unit=" m",
        ),
        "figures34_walker2d": Dataset(
            5,
            _pairs(
                ("OpenAI-ES v5", "walker2d_v5"),
                ("OpenAI-ES v0", "walker2d_v0"),
                ("PPO-1 v5", "walker2d_v5_ppo"),
                ("PPO-1 v0", "walker2d_v0_ppo"),
                ("PPO-2 v5", "walker2d_v5_ppo_zoo"),
                ("PPO-2 v0", "walker2d_v0_ppo_zoo"),
                ("PPO-3 v5", "walker2d_v5_ppo_zoolr"),
                ("PPO-3 v0", "walker2d_v0_ppo_zoolr"),
                ("tuned PPO v5", "walker2d_v5_ppo_rlzoo"),
                ("tuned PPO v0", "walker2d_v0_ppo_rlzoo"),
            ),
            column="distance",
            unit=" m",
        ),
        "figures34_bipedal": Dataset(
            5,
            _pairs(
                ("OpenAI-ES v5", "bipedal_hardcore_v5"), ("OpenAI-ES v3", "bipedal_hardcore_v3")
            ),
            column="distance",
            full_episode=2000,
            walks_at=BIPEDAL_WALKS,
        ),
        "figure2_hopper": Dataset(
            5,
            _pairs(
                ("deterministic", "hopper_v5"),
                ("gaussian 0.01", "hopper_noise1"),
                ("diagonal gaussian", "hopper_noise2"),
            ),
        ),
        "figure2_walker2d": Dataset(
            5,
            _pairs(
                ("deterministic", "walker2d_v5"),
                ("gaussian 0.01", "walker2d_noise1"),
                ("diagonal gaussian", "walker2d_noise2"),
            ),
        ),
        # Figure 5's control: PPO on the standard game (the package's), 50 standard games,
        # under PPO readings 1 and 2 (PPO-1, PPO-2), beside the pipeline's control
        # (slimevolleygym's PPO).
        "slime_ppo_standard": Dataset(
            50,
            _pairs(
                ("PPO-1, standard game", "slimevolley_ppo"),
                ("PPO-2, standard game", "slimevolley_ppo_zoo"),
                ("slimevolleygym's PPO, standard game", "slimevolley_ppo_slimevolleygym"),
            ),
            curves=SLIME_CURVES,
        ),
        # Figure 5, bottom: PPO on the symmetrical game, 50 of its games, both readings.
        "slime_ppo_symmetric": Dataset(
            50,
            _pairs(
                ("PPO-1, symmetrical game", "slimevolley_symmetric_ppo"),
                ("PPO-2, symmetrical game", "slimevolley_symmetric_ppo_zoo"),
            ),
            curves=SLIME_CURVES,
        ),
    }
    for reading, suffix, bonus in READINGS:
        # Protocol 1's sweep: seeds 1-3 of the symmetrical conditions under each reading.
        out[f"readings_{reading}"] = Dataset(
            50,
            _pairs(
                ("standard", f"slimevolley_symmetric_standard_es{suffix}"),
                ("super-symmetric", f"slimevolley_symmetric_supersymmetric_es{suffix}"),
            ),
            curves=SLIME_CURVES,
            initial=True,
            learning=True,
            seeds=(1, 2, 3),
            survival=bonus,
        )
        if reading != "game_time":  # protocol 2's readings
            out[f"protocol2_{reading}"] = Dataset(
                50,
                tuple((label, folder + suffix) for label, folder in PROTOCOL2_LABELS),
                curves=SLIME_CURVES,
                initial=True,
                survival=bonus,
            )
    return out


DATASETS: dict[str, Dataset] = _datasets()
