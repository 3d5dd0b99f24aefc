"""xenvs locomotors: conformance with pybullet_envs' recordings, seeding, info, rendering,
independence of several environments, gymnasium's checker."""

import warnings
from pathlib import Path

import gymnasium as gym
import numpy as np
import pybullet as pb
import pytest
from gymnasium.utils.env_checker import check_env

import xenvs

DATA = Path(__file__).resolve().parent / "data"

RECORDINGS = sorted((DATA / "env").glob("*.npz"))


def make(env_id, **kwargs):
    return gym.make(env_id, disable_env_checker=True, **kwargs)


@pytest.mark.parametrize("path", RECORDINGS, ids=lambda p: p.stem)
def test_reproduces_the_recordings(path):
    d = np.load(path)
    env = make(str(d["env_id"]))
    try:
        for ep in (0, 1):
            obs, _ = env.reset(seed=int(d["seed"])) if ep == 0 else env.reset()
            np.testing.assert_allclose(obs, d[f"ep{ep}_reset_obs"], atol=1e-4, rtol=0)
            for t, action in enumerate(d[f"ep{ep}_actions"]):
                obs, reward, terminated, truncated, _ = env.step(action)
                np.testing.assert_allclose(obs, d[f"ep{ep}_obs"][t], atol=1e-4, rtol=0)
                assert reward == pytest.approx(d[f"ep{ep}_rewards"][t], abs=1e-4)
                assert terminated == bool(d[f"ep{ep}_terminated"][t])
                assert obs.dtype == np.float32 and not truncated
    finally:
        env.close()


def test_every_id_is_registered_with_1000_steps():
    assert len(xenvs.LOCOMOTOR_IDS) == 10
    for env_id in xenvs.LOCOMOTOR_IDS:
        assert gym.spec(env_id).max_episode_steps == 1000


@pytest.mark.parametrize("env_id", xenvs.LOCOMOTOR_IDS)
def test_gymnasium_check_env(env_id):
    """gymnasium's checker raises on a spec violation (spaces, reset/step signatures,
    seeding) and warns on a softer one (dtypes, bounds, observations outside the space):
    neither may happen."""
    env = gym.make(env_id)
    try:
        with warnings.catch_warnings(record=True) as warned:
            warnings.simplefilter("always")
            check_env(env.unwrapped, skip_render_check=True)
    finally:
        env.close()
    assert [str(w.message) for w in warned] == []


def rollout(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, term, trunc, info = env.step(a)
        out.append(obs)
        if term:
            break
    return np.array(out)


def test_same_seed_same_episode_other_seed_other_start():
    actions = np.random.default_rng(0).uniform(-1, 1, (50, 3)).astype(np.float32)
    env = make("HopperBulletEnv-v5")
    try:
        a = rollout(env, 5, actions)
        b = rollout(env, 5, actions)
        c = rollout(env, 6, actions)
    finally:
        env.close()
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a[0], c[0])


def test_initial_joints_drawn_once_per_joint_from_np_random():
    env = make("Walker2DBulletEnv-v0")
    try:
        obs, _ = env.reset(seed=42)
    finally:
        env.close()
    rng = np.random.default_rng(42)  # gymnasium's seeding
    draws = [rng.uniform(low=-0.1, high=0.1) for _ in range(6)]
    inner = env.unwrapped
    expected = [(d - m) / h for d, m, h in zip(draws, inner._mid, inner._half, strict=True)]
    np.testing.assert_allclose(obs[8:20:2], expected, atol=1e-6)


def test_v5_observations_equal_v0_and_rewards_drop_the_incentive():
    actions = np.random.default_rng(1).uniform(-1, 1, (40, 3)).astype(np.float32)
    v0, v5 = make("HopperBulletEnv-v0"), make("HopperBulletEnv-v5")
    try:
        v0.reset(seed=3)
        v5.reset(seed=3)
        for a in actions:
            o0, r0, t0, _, i0 = v0.step(a)
            o5, r5, t5, _, i5 = v5.step(a)
            np.testing.assert_array_equal(o0, o5)
            assert t0 == t5
            assert r5 == pytest.approx(i5["progress"])
            assert i0["alive"] in (1.0, -1.0)
            # v0 adds the alive bonus (and costs that are never positive)
            assert r0 <= i0["alive"] + i0["progress"] + 1e-9
            if t0:
                break
    finally:
        v0.close()
        v5.close()


def test_humanoid_v5_starts_closer_to_the_rest_pose():
    spreads = {}
    for version in ("v0", "v5"):
        env = make(f"HumanoidBulletEnv-{version}")
        inner = env.unwrapped
        rest = -np.array(inner._mid) / np.array(inner._half)  # scaled position of angle 0
        try:
            spreads[version] = max(
                (np.abs(env.reset(seed=s)[0][8:42:2] - rest) * inner._half).max() for s in range(5)
            )
        finally:
            env.close()
    assert spreads["v5"] <= 0.03 + 1e-6 < 0.05 < spreads["v0"] <= 0.1 + 1e-6


def test_info_distance_is_torso_travel_along_x():
    env = make("HalfCheetahBulletEnv-v0")
    inner = env.unwrapped
    try:
        _, info = env.reset(seed=0)
        assert info["distance"] == 0.0
        start = pb.getLinkState(inner._body, inner._torso_link, physicsClientId=inner._client)[0]
        rng = np.random.default_rng(0)
        for _ in range(100):
            _, _, _, _, info = env.step(rng.uniform(-1, 1, 6).astype(np.float32))
        now = pb.getLinkState(inner._body, inner._torso_link, physicsClientId=inner._client)[0]
        assert info["distance"] == pytest.approx(now[0] - start[0])
        assert abs(info["distance"]) > 1e-3
        assert {"progress", "alive"} <= set(info)
    finally:
        env.close()


def test_several_environments_in_one_process_are_independent():
    actions = np.random.default_rng(2).uniform(-1, 1, (60, 6)).astype(np.float32)
    alone = make("Walker2DBulletEnv-v5")
    try:
        expected = rollout(alone, 9, actions)
    finally:
        alone.close()
    a, b = make("Walker2DBulletEnv-v5"), make("Walker2DBulletEnv-v5")
    try:
        a.reset(seed=9)
        b.reset(seed=100)
        got = [a.unwrapped._read_state()]
        for act in actions:
            b.step(-act)  # interleaved traffic on another physics client
            obs, _, term, _, _ = a.step(act)
            got.append(obs)
            if term:
                break
    finally:
        a.close()
        b.close()
    np.testing.assert_array_equal(np.array(got), expected)


def test_rgb_array_rendering_without_display():
    env = make("AntBulletEnv-v5", render_mode="rgb_array")
    try:
        env.reset(seed=0)
        frame = env.render()
    finally:
        env.close()
    assert frame.shape == (240, 320, 3) and frame.dtype == np.uint8
    assert frame.std() > 5  # an image, not a blank


def test_close_disconnects():
    env = make("HopperBulletEnv-v5")
    env.reset(seed=0)
    client = env.unwrapped._client
    env.close()
    assert pb.getConnectionInfo(physicsClientId=client)["isConnected"] == 0


def test_bad_actions_are_refused():
    env = make("HopperBulletEnv-v5")
    try:
        env.reset(seed=0)
        with pytest.raises(ValueError, match="shape"):
            env.step(np.zeros(4, np.float32))
        with pytest.raises(ValueError, match="non-finite"):
            env.step(np.array([0.0, np.nan, 0.0], np.float32))
    finally:
        env.close()


# Keys of ``info`` that gymnasium's wrappers and vector environments and stable-baselines3
# give a meaning of their own (a finished episode's statistics, the observation before an
# automatic reset, the time limit's flag): an environment that reports one breaks them.
RESERVED_INFO_KEYS = {
    "episode",
    "_episode",
    "terminal_observation",
    "TimeLimit.truncated",
    "final_observation",
    "_final_observation",
    "final_obs",
    "_final_obs",
    "final_info",
    "_final_info",
}


@pytest.mark.parametrize("env_id", xenvs.IDS)
def test_no_environment_reports_a_key_that_wrappers_reserve(env_id):
    env = make(env_id)
    try:
        _, info = env.reset(seed=3)
        keys = set(info)
        env.action_space.seed(3)
        for _ in range(30):
            _, _, terminated, truncated, info = env.step(env.action_space.sample())
            keys |= set(info)
            if terminated or truncated:
                break
    finally:
        env.close()
    assert not keys & RESERVED_INFO_KEYS, f"{env_id} reports {sorted(keys & RESERVED_INFO_KEYS)}"
