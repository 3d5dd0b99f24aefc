#!/usr/bin/env python3
"""Where PPO's and SAC's time goes on Hopper: cProfile of a short training run from the
study's ini (one process, one torch thread), split into the environment (the physics and
our env code), stable-baselines3's vector-env wrappers (VecNormalize, VecMonitor,
DummyVecEnv), the torch forward passes that choose actions, the gradient steps (losses,
backward, optimiser) and the rest (stable-baselines3's rollout bookkeeping, start-up).

    python bench/profile_rl.py [ppo|sac|td3 ...] [--steps N] [--speedups 0|1]
                               [--ini hopper_v5_ppo_zoo]   (another study ini, e.g. 16
                                                            environments: PPO reading 2)
"""

import argparse
import cProfile
import os
import pstats
import sys
import tempfile

HERE = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))

from bench_core import machine_line  # noqa: E402

from evorobotpy2 import rl  # noqa: E402
from evorobotpy2.config import load_config  # noqa: E402

# The outermost wrapper's step holds the inner ones and the environment's.
OUTER_WRAPPERS = [
    ("vec_env/vec_normalize.py", "step_wait"),
    ("vec_env/vec_monitor.py", "step_wait"),
]
TRAIN = [("ppo/ppo.py", "train"), ("sac/sac.py", "train"), ("td3/td3.py", "train")]


def cumulative(stats: pstats.Stats, fragment: str, name: str) -> float:
    return sum(
        v[3]
        for (path, _, func), v in stats.stats.items()
        if func == name and path.replace(os.sep, "/").endswith(fragment)
    )


def profile(algo: str, steps: int, speedups: int, ini: str = "") -> dict[str, float]:
    extra = {"evaleach": "100000000", "speedups": str(speedups)}
    if algo != "ppo":
        extra["learning_starts"] = "1000"
    config = load_config(
        os.path.join(HERE, "ini", "study", f"{ini or f'hopper_v5_{algo}'}.ini"),
        {"maxmsteps": str(steps / 1e6), **extra},
    )
    prof = cProfile.Profile()
    with tempfile.TemporaryDirectory() as tmp:
        prof.enable()
        rl.StableBaselinesAlgorithm().train(config, 1, tmp)
        prof.disable()
    stats = pstats.Stats(prof)
    total = max(v[3] for v in stats.stats.values())
    learn = cumulative(stats, "common/on_policy_algorithm.py", "learn") + cumulative(
        stats, "common/off_policy_algorithm.py", "learn"
    )
    env = cumulative(stats, "xenvs/walker_base.py", "step") + cumulative(
        stats, "xenvs/walker_base.py", "reset"
    )
    outer = cumulative(stats, *OUTER_WRAPPERS[0]) or cumulative(stats, *OUTER_WRAPPERS[1])
    wrappers = outer - env
    grad = sum(cumulative(stats, *f) for f in TRAIN)
    # The off-policy action choice holds no env step; PPO's forward holds none either.
    forward = cumulative(stats, "common/policies.py", "forward") if algo == "ppo" else 0.0
    forward += cumulative(stats, "common/off_policy_algorithm.py", "_sample_action")
    rest = learn - env - wrappers - grad - forward
    return {
        "environment": env,
        "vector-env wrappers": wrappers,
        "action forward passes": forward,
        "gradient steps": grad,
        "stable-baselines3 bookkeeping": rest,
        "start-up and post-evaluation": total - learn,
        "total": total,
    }


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("algos", nargs="*", default=["ppo", "sac"])
    p.add_argument("--steps", type=int, default=20000)
    p.add_argument("--speedups", type=int, default=1, choices=(0, 1))
    p.add_argument("--ini", default="", help="a study ini's name (default hopper_v5_ALGO)")
    args = p.parse_args()
    print(machine_line())
    for algo in args.algos:
        steps = args.steps if algo == "ppo" else max(args.steps // 5, 2000)
        parts = profile(algo, steps, args.speedups, args.ini)
        total = parts.pop("total")
        name = f" ({args.ini})" if args.ini else ""
        print(
            f"{algo.upper()}{name}: {steps} steps, speedups = {args.speedups}, "
            f"{total:.1f} s profiled"
        )
        for name, seconds in parts.items():
            print(f"  {name:32s} {seconds:7.1f} s  {seconds / total:6.1%}")


if __name__ == "__main__":
    main()
