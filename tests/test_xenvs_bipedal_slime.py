"""BipedalWalker without the upright incentive; Slime Volley standard and symmetric."""

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

import xenvs  # noqa: F401

NEW_IDS = [
    "BipedalWalker-v5",
    "BipedalWalkerHardcore-v5",
    "BipedalWalkerHardcore-v3",
    "SlimeVolley-v0",
    "SlimeVolleySymmetric-v0",
]


def make(env_id, **kwargs):
    return gym.make(env_id, disable_env_checker=True, **kwargs)


@pytest.mark.parametrize("hardcore", [False, True])
def test_v5_reward_is_v3_without_the_hull_angle_term(hardcore):
    name = "BipedalWalkerHardcore" if hardcore else "BipedalWalker"
    v3, v5 = make(f"{name}-v3"), make(f"{name}-v5")
    rng = np.random.default_rng(0)
    try:
        o3, _ = v3.reset(seed=7)
        o5, _ = v5.reset(seed=7)
        previous = abs(float(v3.unwrapped.hull.angle))
        for _ in range(400):
            a = rng.uniform(-1, 1, 4).astype(np.float32)
            o3, r3, t3, _, i3 = v3.step(a)
            o5, r5, t5, _, i5 = v5.step(a)
            np.testing.assert_array_equal(o3, o5)  # the same trajectory
            assert t3 == t5 and i3["distance"] == i5["distance"]
            angle = abs(float(v3.unwrapped.hull.angle))
            if r3 == -100:
                assert r5 == -100  # the fall penalty stays
                break
            assert r5 - r3 == pytest.approx(5.0 * (angle - previous), abs=1e-9)
            previous = angle
    finally:
        v3.close()
        v5.close()


def test_bipedal_distance_is_hull_travel():
    env = make("BipedalWalker-v5")
    try:
        env.reset(seed=3)
        start = float(env.unwrapped.hull.position[0])
        for _ in range(50):
            _, _, term, _, info = env.step(np.array([0.5, 0.5, -0.5, -0.5], np.float32))
            if term:
                break
        assert info["distance"] == pytest.approx(float(env.unwrapped.hull.position[0]) - start)
    finally:
        env.close()


@pytest.mark.parametrize("env_id", NEW_IDS)
def test_check_env_and_headless_rendering(env_id):
    env = gym.make(env_id, render_mode="rgb_array")
    try:
        check_env(env.unwrapped, skip_render_check=True)
        env.reset(seed=0)
        frame = env.render()
        assert frame.ndim == 3 and frame.shape[2] == 3 and frame.dtype == np.uint8
        assert frame.std() > 1
    finally:
        env.close()


def play(env, seed=None, policy=None):
    obs, info = env.reset(seed=seed)
    total = 0.0
    while True:
        action = policy(obs) if policy else np.array([1.0, -1.0, 1.0], np.float32)
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        if terminated or truncated:
            return total, info


def mirrored(launches):
    return [(-vx, vy) for vx, vy in launches]


def test_symmetric_version_mirrors_the_launches_of_odd_episodes():
    env = make("SlimeVolleySymmetric-v0")
    try:
        _, first = play(env, seed=11)
        _, second = play(env)
        _, third = play(env)
        _, fourth = play(env)
    finally:
        env.close()
    assert (first["episode"], second["episode"], third["episode"]) == (0, 1, 2)
    a, b = first["launches"], second["launches"]
    n = min(len(a), len(b))
    assert n >= 5
    assert b[:n] == mirrored(a[:n])
    assert third["launches"][0] != mirrored(b[:1])[0]  # a new pair starts at random
    m = min(len(third["launches"]), len(fourth["launches"]))
    assert fourth["launches"][:m] == mirrored(third["launches"][:m])
    for vx, vy in a:
        assert -20 <= vx <= 20 and 10 <= vy <= 25


def test_extra_launches_of_an_odd_episode_are_random():
    env = make("SlimeVolleySymmetric-v0")
    try:
        # Episode 0 ends fast (always jumping towards the net loses quickly); episode 1
        # stands still, which plays other points.
        _, first = play(env, seed=5)
        _, second = play(env, policy=lambda obs: np.zeros(3, np.float32))
    finally:
        env.close()
    a, b = first["launches"], second["launches"]
    n = min(len(a), len(b))
    assert b[:n] == mirrored(a[:n])
    if len(b) > len(a):
        assert b[len(a)] != mirrored(a)[-1]


def test_standard_version_never_mirrors_and_is_seeded():
    env = make("SlimeVolley-v0")
    try:
        r1, first = play(env, seed=11)
        _, second = play(env)
        r1_again, again = play(env, seed=11)
    finally:
        env.close()
    assert second["launches"][0] != mirrored(first["launches"])[0]
    assert again["launches"] == first["launches"] and r1_again == r1
    assert first["lives"] == 0 or first["opponent_lives"] == 0
    assert -5 <= r1 <= 5


def test_float_actions_press_buttons_above_zero():
    env = make("SlimeVolley-v0")
    try:
        obs0, _ = env.reset(seed=1)
        obs1, *_ = env.step(np.array([0.0, 0.7, 0.0], np.float32))  # backward: moves right
    finally:
        env.close()
    assert obs1[0] != obs0[0]
