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


def play(env, seed=None, policy=None, steps=None):
    """One episode (or its first ``steps`` steps); returns (total reward, last info, ended)."""
    obs, info = env.reset(seed=seed)
    total = 0.0
    for _ in range(steps or 10**9):
        action = policy(obs) if policy else np.array([1.0, -1.0, 1.0], np.float32)
        obs, reward, terminated, truncated, info = env.step(action)
        total += reward
        if terminated or truncated:
            return total, info, "terminated" if terminated else "truncated"
    return total, info, "cut"


def mirrored(launches):
    return [(-vx, vy) for vx, vy in launches]


STILL = lambda obs: np.zeros(3, np.float32)  # noqa: E731 - stands still: long rallies


def assert_serves_paired(launches):
    assert len(launches) >= 2
    for k in range(1, len(launches), 2):
        assert launches[k] == mirrored([launches[k - 1]])[0]
    evens = launches[0::2]
    assert len(set(evens)) == len(evens)  # the even serves are drawn, not repeated
    for vx, vy in launches:
        assert -20 <= vx <= 20 and 10 <= vy <= 25


@pytest.mark.parametrize("policy", [None, STILL], ids=["loses-fast", "stands-still"])
def test_serve_pairing_mirrors_every_odd_serve_of_a_game(policy):
    env = make("SlimeVolleySymmetric-v0")  # pairing="serves" by default
    try:
        _, info, how = play(env, seed=11, policy=policy)
        assert how == "terminated"
        assert_serves_paired(info["launches"])
        _, again, _ = play(env, policy=policy)  # the next game pairs its own serves
        assert_serves_paired(again["launches"])
        assert again["launches"][0] not in (info["launches"][0], mirrored(info["launches"])[0])
    finally:
        env.close()


def test_serve_pairing_holds_when_the_time_limit_ends_the_game():
    env = make("SlimeVolleySymmetric-v0", max_episode_steps=400)
    try:
        _, info, how = play(env, seed=3, policy=STILL)
        assert how == "truncated"
        assert_serves_paired(info["launches"])
    finally:
        env.close()


def test_serve_pairing_balances_the_sides_of_every_game():
    env = make("SlimeVolleySymmetric-v0")
    try:
        for seed in range(6):
            _, info, _ = play(env, seed=seed)
            played = info["launches"][:-1]  # the launch after the last point is not played
            towards_agent = sum(vx > 0 for vx, _ in played)
            assert abs(2 * towards_agent - len(played)) <= 1
    finally:
        env.close()


def test_episode_pairing_mirrors_the_previous_episode():
    env = make("SlimeVolleySymmetric-v0", pairing="episodes")
    try:
        _, first, _ = play(env, seed=11)
        _, second, _ = play(env)
        _, third, _ = play(env)
        _, fourth, _ = play(env)
    finally:
        env.close()
    assert (first["episode_index"], second["episode_index"], third["episode_index"]) == (0, 1, 2)
    a, b = first["launches"], second["launches"]
    n = min(len(a), len(b))
    assert n >= 5
    assert b[:n] == mirrored(a[:n])
    assert third["launches"][0] not in (a[0], b[0])  # a new pair starts at random
    m = min(len(third["launches"]), len(fourth["launches"]))
    assert fourth["launches"][:m] == mirrored(third["launches"][:m])
    assert a[1] != mirrored(a[:1])[0]  # serves are not paired within a game here


def test_episode_pairing_mirrors_an_episode_cut_by_the_time_limit():
    env = make("SlimeVolleySymmetric-v0", pairing="episodes", max_episode_steps=300)
    try:
        _, first, how = play(env, seed=5, policy=STILL)
        assert how == "truncated"
        _, second, _ = play(env, policy=STILL)
    finally:
        env.close()
    a, b = first["launches"], second["launches"]
    assert len(a) >= 2
    assert b[: len(a)] == mirrored(a)[: len(b)]


def test_the_stale_launch_defect_is_gone():
    # One environment: seed 1 for a whole game, then seed 2 cut after 50 steps by the
    # caller: the next episode mirrors seed 2's launches, not seed 1's.
    env = make("SlimeVolleySymmetric-v0", pairing="episodes")
    try:
        _, one, how = play(env, seed=1)
        assert how == "terminated"
        _, two, how = play(env, seed=2, steps=50)
        assert how == "cut"
        _, after, _ = play(env)
    finally:
        env.close()
    assert after["episode_index"] == 1
    assert after["launches"][0] == mirrored(two["launches"])[0]
    assert after["launches"][0] != mirrored(one["launches"])[0]


def test_a_seeded_reset_in_the_middle_of_a_pair_starts_a_new_pair():
    env = make("SlimeVolleySymmetric-v0", pairing="episodes")
    try:
        _, first, _ = play(env, seed=7)
        _, fresh, _ = play(env, seed=8)  # would have been the odd episode of seed 7's pair
        _, partner, _ = play(env)
        _, alone, _ = play(env, seed=8)
    finally:
        env.close()
    assert fresh["episode_index"] == 0 and partner["episode_index"] == 1
    assert fresh["launches"][0] != mirrored(first["launches"])[0]
    assert fresh["launches"] == alone["launches"]  # as if seed 7 had never been played
    n = min(len(fresh["launches"]), len(partner["launches"]))
    assert partner["launches"][:n] == mirrored(fresh["launches"][:n])


def test_an_unknown_pairing_is_refused():
    with pytest.raises(ValueError, match="pairing must be one of serves, episodes"):
        make("SlimeVolleySymmetric-v0", pairing="games")


def test_standard_version_never_mirrors_and_is_seeded():
    env = make("SlimeVolley-v0")
    try:
        r1, first, _ = play(env, seed=11)
        _, second, _ = play(env)
        r1_again, again, _ = play(env, seed=11)
    finally:
        env.close()
    assert second["launches"][0] != mirrored(first["launches"])[0]
    assert first["launches"][1] != mirrored(first["launches"])[0]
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
