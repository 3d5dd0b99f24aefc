"""What an untrained OpenAI-ES population's Slime Volley fitness measures: over one standard
game per perturbed initial network, how the game score, the game's length and the
survival reading's score (score + 0.01 per step) correlate with the fraction of the game's
serves that were launched toward the agent's own field (the factor the study names).

    python bench/slime_serves.py [GAMES] [NETWORKS]

GAMES games (default 120) of SlimeVolley-v0 against the built-in baseline, from NETWORKS
initial networks (replication seeds 1..NETWORKS, default 10, each with the initial
normalisation) perturbed as generation 0's individuals are (gaussian, the ini's
``noiseStdDev``), each game with serves of its own seed. Everything is seeded: the same
arguments print the same numbers. Evidence for protocol 2 of docs/reproduce.md.
"""

from __future__ import annotations

import os
import sys

import numpy as np
from scipy import stats

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

from evorobotpy2.config import load_config  # noqa: E402
from evorobotpy2.policies import make_policy  # noqa: E402
from xenvs.slimevolley import SURVIVAL_BONUS  # noqa: E402

INI = os.path.join(os.path.dirname(__file__), "..", "ini", "study", "slimevolley_standard_es.ini")
GAME_SEED_BASE = 900000  # seeds no training, post-evaluation or analysis uses
PERTURBATION_SEED_BASE = 700000


def played_serves(info: dict, ended_by_game_over: bool) -> list[tuple[float, float]]:
    """The serves actually played: after a game's last point the game draws one more launch
    that is never played."""
    points = int(info["points_won"]) + int(info["points_lost"])
    return list(info["launches"])[: points + (0 if ended_by_game_over else 1)]


def one_game(policy, genotype: np.ndarray, seed: int, maxsteps: int) -> dict[str, float]:
    policy.set_genotype(genotype)
    last: dict = {}

    def watch(env, step, total, info):
        last.update(info)

    episode = policy.episode(seed, on_step=watch, evaluation=True)
    over = episode.steps < maxsteps and (last["lives"] <= 0 or last["opponent_lives"] <= 0)
    serves = played_serves(last, over)
    toward_agent = float(np.mean([vx > 0 for vx, _ in serves]))  # the agent plays on the right
    return {
        "score": episode.reward,
        "steps": float(episode.steps),
        "survival": episode.reward + SURVIVAL_BONUS * episode.steps,
        "toward_agent": toward_agent,
    }


def main() -> None:
    games = int(sys.argv[1]) if len(sys.argv) > 1 else 120
    networks = int(sys.argv[2]) if len(sys.argv) > 2 else 10
    config = load_config(INI)
    policy = make_policy(config)
    sigma = config.algo.noisestddev
    rows = []
    for k in range(games):
        network_seed = 1 + k % networks
        center = policy.init_genotype(network_seed)
        policy.apply_normalization_sums(policy.initial_normalization_sums())
        rng = np.random.default_rng(PERTURBATION_SEED_BASE + k)
        genotype = center + sigma * rng.standard_normal(center.size)
        rows.append(one_game(policy, genotype, GAME_SEED_BASE + k, policy.maxsteps))
    policy.close()
    data = {key: np.array([r[key] for r in rows]) for key in rows[0]}
    print(
        f"{games} games of {networks} perturbed initial networks "
        f"(noiseStdDev {sigma}), SlimeVolley-v0, serves at random"
    )
    print(
        f"games lost 5-0: {np.mean(data['score'] == -5):.0%}; mean score "
        f"{data['score'].mean():.2f}; mean length {data['steps'].mean():.0f} steps; "
        f"mean fraction of serves toward the agent {data['toward_agent'].mean():.2f}"
    )
    print("Pearson r with the fraction of serves launched toward the agent's own field:")
    for key, what in (
        ("score", "game score (points won - lost)"),
        ("steps", "game length (steps)"),
        ("survival", "score + 0.01 per step (survival reading)"),
    ):
        test = stats.pearsonr(data["toward_agent"], data[key])
        low, high = test.confidence_interval(0.95)
        print(f"  {what:42s} r = {test.statistic:+.2f} (95% CI {low:+.2f} to {high:+.2f})")


if __name__ == "__main__":
    main()
