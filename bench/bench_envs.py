#!/usr/bin/env python3
"""Speed of the xenvs locomotors, as ratios measured side by side in one run.

For each environment it drives the same seeded random actions (resetting when an episode
ends) through:
- ``xenvs`` made with ``gymnasium.make`` (what es.py uses) and bare (the class alone);
- the raw physics of the same robot: only the ``stepSimulation`` call (4 substeps),
  timed inside a loop that applies the same torques;
- pybullet_envs' original (``HopperBulletEnv-v0`` etc.), when ``gym`` 0.26 is importable:
  it lies inside the pybullet wheel but needs the old gym, so run this script from a scratch
  environment that has it (``python -m venv --system-site-packages /tmp/ref &&
  /tmp/ref/bin/pip install gym==0.26.2 && /tmp/ref/bin/python bench/bench_envs.py``).

Targets (issue 3): a step of HopperBulletEnv-v5 at most 1.5x its raw physics and at least
2.5x faster than pybullet_envs' HopperBulletEnv-v0; a reset at most 3 steps.

Usage: python bench/bench_envs.py [STEPS] [ENV_NAME ...]   (default 4000 HopperBulletEnv)
"""

from __future__ import annotations

import os
import sys
import time
import warnings

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.dirname(os.path.abspath(__file__))))

import gymnasium as gym  # noqa: E402
import pybullet as pb  # noqa: E402
from bench_core import machine_line  # noqa: E402

import xenvs  # noqa: E402, F401


def actions(n: int, dim: int) -> np.ndarray:
    return np.random.default_rng(0).uniform(-1, 1, size=(n, dim)).astype(np.float32)


def drive_gymnasium(env, acts) -> tuple[float, float, list[int]]:
    """Seconds per step, seconds per reset, and the steps after which it reset."""
    env.reset(seed=0)
    t_step = t_reset = 0.0
    reset_after = []
    for i, a in enumerate(acts):
        t0 = time.perf_counter()
        _, _, term, trunc, _ = env.step(a)
        t_step += time.perf_counter() - t0
        if term or trunc:
            t0 = time.perf_counter()
            env.reset()
            t_reset += time.perf_counter() - t0
            reset_after.append(i)
    return t_step / len(acts), t_reset / max(len(reset_after), 1), reset_after


def drive_physics(env, acts, reset_after: list[int]) -> float:
    """Seconds per stepSimulation along the very same trajectory (same torques, same resets)."""
    env.reset(seed=0)
    client, body = env._client, env._body
    resets = set(reset_after)
    t_phys = 0.0
    for i, a in enumerate(acts):
        torques = [
            g * min(max(float(x), -1.0), 1.0) for g, x in zip(env._gain_list, a, strict=True)
        ]
        pb.setJointMotorControlArray(
            body, env._action_joints, pb.TORQUE_CONTROL, forces=torques, physicsClientId=client
        )
        t0 = time.perf_counter()
        pb.stepSimulation(physicsClientId=client)
        t_phys += time.perf_counter() - t0
        if i in resets:
            env.reset()
    return t_phys / len(acts)


def reference_env(name: str):
    """pybullet_envs' original environment, or None when gym 0.26 is not importable."""
    try:
        import gym as old_gym
    except ImportError:
        return None

    class Registry(dict):
        @property
        def env_specs(self):
            return self

    old_gym.envs.registration.registry = Registry(old_gym.envs.registration.registry)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        from pybullet_envs import gym_locomotion_envs
    return getattr(gym_locomotion_envs, name)()


def drive_reference(env, acts) -> tuple[float, float]:
    env.seed(0)
    env.reset()
    t_step = t_reset = 0.0
    resets = 0
    steps = 0
    for a in acts:
        t0 = time.perf_counter()
        _, _, done, _ = env.step(a)
        t_step += time.perf_counter() - t0
        steps += 1
        if done or steps >= 1000:
            t0 = time.perf_counter()
            env.reset()
            t_reset += time.perf_counter() - t0
            resets += 1
            steps = 0
    return t_step / len(acts), t_reset / max(resets, 1)


def best_keeper(best: dict[str, float]):
    def keep(key: str, value: float) -> None:
        best[key] = min(best.get(key, float("inf")), value)

    return keep


def main() -> None:
    nsteps = int(sys.argv[1]) if len(sys.argv) > 1 else 4000
    names = sys.argv[2:] or ["HopperBulletEnv"]
    rounds = 3  # interleaved; the best of each is kept (the machine is noisy)
    print(machine_line())
    for name in names:
        made = gym.make(f"{name}-v5")
        bare = made.unwrapped.__class__(version="v5")
        ref = reference_env(name)
        acts = actions(nsteps, made.action_space.shape[0])
        drive_gymnasium(bare, acts[:200])  # warm-up
        best: dict[str, float] = {}
        keep = best_keeper(best)
        for _ in range(rounds):
            step, reset, reset_after = drive_gymnasium(bare, acts)
            keep("step", step)
            keep("reset", reset)
            keep("physics", drive_physics(bare, acts, reset_after))
            keep("made", drive_gymnasium(made, acts)[0])
            if ref is not None:
                ref_step, ref_reset = drive_reference(ref, acts)
                keep("ref_step", ref_step)
                keep("ref_reset", ref_reset)
        physics = best["physics"]
        print(f"{name}-v5, {nsteps} seeded random actions ({len(reset_after)} resets):")
        print(f"  raw physics (stepSimulation)  {physics * 1e6:7.1f} us")
        print(
            f"  step, bare class              {best['step'] * 1e6:7.1f} us  "
            f"= {best['step'] / physics:.2f}x physics  (target <= 1.5x)"
        )
        print(
            f"  step, gymnasium.make          {best['made'] * 1e6:7.1f} us  "
            f"= {best['made'] / physics:.2f}x physics"
        )
        print(
            f"  reset                         {best['reset'] * 1e6:7.1f} us  "
            f"= {best['reset'] / best['step']:.2f} steps  (target <= 3)"
        )
        if ref is None:
            print("  pybullet_envs: not measured (gym 0.26 is not importable here)")
        else:
            print(
                f"  pybullet_envs {name}-v0 step {best['ref_step'] * 1e6:7.1f} us  "
                f"= {best['ref_step'] / best['step']:.2f}x ours (bare), "
                f"{best['ref_step'] / best['made']:.2f}x ours (gymnasium.make)  (target >= 2.5x)"
            )
            print(f"  pybullet_envs reset           {best['ref_reset'] * 1e6:7.1f} us")
            ref.close()
        bare.close()
        made.close()


if __name__ == "__main__":
    main()
