"""evorobotpy2's own gym environments as written here (:mod:`xenvs.swingup`), against a
recording of evorobotpy2's ``envSwingupCustom.py`` (made with gym 0.26: its episodes from
their first state, with random actions, some outside [-1, 1] to check the clipping), and
evorobotpy2's ini for it trained briefly."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import xenvs  # noqa: F401

DATA = Path(__file__).resolve().parent / "data"


@pytest.mark.parametrize("env_id", ["envSwingupCustom", "envSwingup"])
def test_the_swingup_follows_evorobotpy2s_episodes(env_id):
    d = np.load(DATA / "evorobotpy2_swingup.npz")
    env = gym.make(env_id)
    for ep in (0, 1):
        env.reset(seed=ep)
        env.unwrapped.state = tuple(d[f"ep{ep}_state0"])  # evorobotpy2 drew it unseeded
        np.testing.assert_allclose(env.unwrapped._obs(), d[f"ep{ep}_reset_obs"], atol=1e-6)
        for t, action in enumerate(d[f"ep{ep}_actions"]):
            obs, reward, terminated, truncated, _ = env.step(action)
            np.testing.assert_allclose(obs, d[f"ep{ep}_obs"][t], atol=1e-5, rtol=1e-6)
            assert reward == pytest.approx(d[f"ep{ep}_rewards"][t], abs=1e-9)
            assert terminated == bool(d[f"ep{ep}_done"][t]) and not truncated
    env.close()


def test_the_swingup_is_seeded_and_truncated_at_1000_steps():
    env = gym.make("envSwingupCustom")
    a, _ = env.reset(seed=3)
    b, _ = env.reset(seed=3)
    np.testing.assert_array_equal(a, b)
    assert abs(a[2] + 1.0) < 0.3  # cos θ near -1: hanging down
    steps = 0
    truncated = terminated = False
    obs = a
    while not (truncated or terminated):  # a cart kept near the centre lasts the 1000 steps
        push = np.array([-obs[0] - obs[1]], dtype=np.float32)
        obs, _, terminated, truncated, _ = env.step(push)
        steps += 1
    assert truncated and not terminated and steps == 1000
    env.close()
