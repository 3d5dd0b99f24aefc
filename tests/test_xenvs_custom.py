"""evorobotpy2's own gym environments as written here (:mod:`xenvs.swingup`,
:mod:`xenvs.bodybrain`), against recordings of its files: envSwingupCustom.py (made with gym
0.26: its episodes from their first state, random actions, some outside [-1, 1] to check the
clipping) and envBodybrainCustom.py (tests/data/recorders/bodybrain.py); the body carried
by the genotype."""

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


def test_the_bodybrain_walker_follows_evorobotpy2s_episodes():
    """A recording of evorobotpy2's envBodybrainCustom.py (tests/data/recorders/bodybrain.py):
    three bodies (evorobotpy2's starting one, all zeros, and two drawn at random), random
    actions; every observation, reward and episode end identical."""
    d = np.load(DATA / "evorobotpy2_bodybrain.npz")
    env = gym.make("envBodybrainCustom")
    for ep in range(3):
        env.unwrapped.set_body(d[f"ep{ep}_params"])
        obs, _ = env.reset(seed=int(d[f"ep{ep}_seed"]))
        np.testing.assert_array_equal(obs, d[f"ep{ep}_reset_obs"])
        for t, action in enumerate(d[f"ep{ep}_actions"]):
            obs, reward, terminated, truncated, _ = env.step(action)
            np.testing.assert_array_equal(obs, d[f"ep{ep}_obs"][t])
            assert reward == d[f"ep{ep}_rewards"][t]
            assert terminated == bool(d[f"ep{ep}_done"][t]) and not truncated
    env.close()


def test_the_bodybrain_walkers_episode_depends_on_its_seed_and_body_only():
    env = gym.make("envBodybrainCustom")
    body = np.random.default_rng(3).normal(size=env.unwrapped.BODY_PARAMETERS) * 0.5
    actions = np.random.default_rng(4).uniform(-1, 1, size=(120, 10))

    def episode():
        env.unwrapped.set_body(body)
        first, _ = env.reset(seed=9)
        return [first] + [env.step(a)[0] for a in actions]

    a = episode()
    env.unwrapped.set_body(np.zeros(64))
    env.reset(seed=1)
    for _ in range(50):
        env.step(np.ones(10))
    b = episode()  # after another body's episode
    np.testing.assert_array_equal(np.array(a), np.array(b))
    env.unwrapped.set_body(np.zeros(64))
    env.reset(seed=9)
    zero = env.unwrapped
    assert all(j.lowerLimit == j.upperLimit == 0.0 for j in zero.joints)  # locked joints
    assert zero.torso.angle == 0.0 and all(s.angle == 0.0 for s in zero.segs)
    with pytest.raises(ValueError, match="64"):
        zero.set_body(np.zeros(3))
    env.close()


def test_the_genotype_ends_with_the_body_parameters():
    from evorobotpy2.config import load_config
    from evorobotpy2.policies import make_policy

    config = load_config(str(DATA / "evorobotpy2_inis" / "bodybrain.ini"))
    policy = make_policy(config)
    assert policy.nparams == policy.net.nparams + 64
    genotype = policy.init_genotype(1)
    np.testing.assert_array_equal(genotype[-64:], 0.0)  # the starting body: evorobotpy2's
    genotype[-64:] = 0.8  # wider, taller parts
    policy.set_genotype(genotype)
    policy.episode(5)
    env = policy.env.unwrapped
    w, h = env.torso.userData["size"]
    assert w == pytest.approx(24 / 30 * (1 + 0.9 * np.tanh(0.8)))
    assert h == pytest.approx(6 / 30 * (1 + 0.9 * np.tanh(0.8)))
    policy.close()


def test_the_bodybrain_walker_renders_a_frame_of_the_size_asked():
    env = gym.make("envBodybrainCustom", render_mode="rgb_array", width=300, height=120)
    env.reset(seed=1)
    frame = env.render()
    assert frame.shape == (120, 300, 3) and len(np.unique(frame.reshape(-1, 3), axis=0)) > 2
    env.close()
