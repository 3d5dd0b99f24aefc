"""evorobotpy2's C++ environments as written here (:mod:`xenvs.er`), against recordings of
evorobotpy2's own compiled modules (``tests/data/er``, copied from the project's conformance
set): GSL's taus2 generator draw for draw, each environment's episodes to 1e-5, and an
ErDpole genotype that evorobotpy2 trained, replayed to its 500 per-trial results."""

import re
import shutil
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import xenvs  # noqa: F401  (registers the ids)
from xenvs.er.taus2 import Taus2

DATA = Path(__file__).resolve().parent / "data" / "er"
DRAWS = {
    "get": lambda r: r.get(),
    "uniform": lambda r: r.uniform(),
    "uniform_int_0_9": lambda r: r.uniform_int(10),
    "flat_m1_1": lambda r: r.flat(-1.0, 1.0),
    "gaussian_sd1": lambda r: r.gaussian(1.0),
}


@pytest.mark.parametrize("seed", [0, 1, 2, 12345, 4294967295])
@pytest.mark.parametrize("kind", sorted(DRAWS))
def test_taus2_gives_gsls_draws(seed, kind):
    recorded = np.load(DATA / "gsl_taus2.npz")[f"seed{seed}_{kind}"]
    r = Taus2(seed)
    got = np.array([DRAWS[kind](r) for _ in range(len(recorded))])
    if kind in ("get", "uniform_int_0_9"):
        np.testing.assert_array_equal(got, recorded)
    else:
        np.testing.assert_allclose(got, recorded, rtol=0, atol=1e-15)


def test_taus2_pickles_its_stream():
    import pickle

    r = Taus2(7)
    r.get()
    copy = pickle.loads(pickle.dumps(r))
    assert [copy.get() for _ in range(5)] == [r.get() for _ in range(5)]


def replay_recording(name: str) -> None:
    """Episode 0 after reset(seed=S), episode 1 after a plain reset(), the recorded
    actions: observations and rewards within 1e-5, the same ends."""
    d = np.load(DATA / f"{name}_seed1.npz")
    env = gym.make(str(d["env"]))
    try:
        for ep in (0, 1):
            obs, _ = env.reset(seed=int(d["seed"]) if ep == 0 else None)
            np.testing.assert_allclose(obs, d[f"ep{ep}_reset_obs"], atol=1e-5, rtol=0)
            actions = d[f"ep{ep}_actions"]
            for t, action in enumerate(actions):
                obs, reward, terminated, truncated, _ = env.step(action)
                np.testing.assert_allclose(obs, d[f"ep{ep}_obs"][t], atol=1e-5, rtol=0)
                assert reward == pytest.approx(d[f"ep{ep}_rewards"][t], abs=1e-5)
                assert bool(terminated) == bool(d[f"ep{ep}_done"][t])
                assert not truncated
    finally:
        env.close()


def test_erdpole_reproduces_evorobotpy2s_episodes():
    replay_recording("ErDpole")


def test_an_erdpole_genotype_replays_to_evorobotpy2s_500_trials(es, tmp_path):
    """evorobotpy2 trained this LSTM genotype on ErDpole and post-evaluated it (500 trials,
    the environment and the network seeded once with seed + 100000): the same fitness and
    steps in every trial, and the same averages."""
    folder = tmp_path / "replay"
    shutil.copytree(DATA / "replay_ErDpole", folder)
    proc = es("-f", folder / "ErDpole.ini", "-t", folder / "bestgS1.npy")
    assert proc.returncode == 0, proc.stderr
    trial = re.compile(r"Trial (\d+) Fit ([-\d.]+) Steps (\d+)")
    theirs = trial.findall((folder / "replay_output.txt").read_text())
    ours = trial.findall(proc.stdout)
    assert len(ours) == len(theirs) == 500
    assert [(int(k), float(f), int(s)) for k, f, s in ours] == [
        (int(k), float(f), int(s)) for k, f, s in theirs
    ]
    average = re.search(r"Average Fitness ([-\d.]+) Total Steps (\d+)", proc.stdout)
    assert f"{float(average.group(1)):.2f}" == "39.95" and average.group(2) == "20477"


def test_erdpole_spaces_and_seeding():
    env = gym.make("ErDpole")
    assert env.observation_space.shape == (3,) and env.action_space.shape == (1,)
    a, _ = env.reset(seed=3)
    b, _ = env.reset(seed=3)
    c, _ = env.reset()
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(b, c)  # reset() continues the stream
    env.close()


def test_erdiscrim_reproduces_evorobotpy2s_episodes():
    replay_recording("ErDiscrim")


def test_a_missing_sample_table_names_where_it_was_looked_for(monkeypatch, tmp_path):
    from xenvs.er import world

    monkeypatch.setenv(world.SAMPLES_ENV, str(tmp_path))
    with pytest.raises(FileNotFoundError, match="khepera-wall.sample is missing") as info:
        gym.make("ErDiscrim")
    assert str(tmp_path) in str(info.value) and world.SAMPLES_ENV in str(info.value)


def test_erpredprey_reproduces_evorobotpy2s_episodes():
    """Recorded with evorobotpy2's time sensor counting to 2000 steps (its ErPredprey.ini's
    maxsteps, which it read from the current folder)."""
    d = np.load(DATA / "ErPredprey_seed1.npz")
    env = gym.make("ErPredprey", steps=2000)
    try:
        for ep in (0, 1):
            obs, _ = env.reset(seed=1 if ep == 0 else None)
            np.testing.assert_allclose(obs, d[f"ep{ep}_reset_obs"], atol=1e-5, rtol=0)
            for t, action in enumerate(d[f"ep{ep}_actions"]):
                obs, reward, terminated, _, _ = env.step(action)
                np.testing.assert_allclose(obs, d[f"ep{ep}_obs"][t], atol=1e-5, rtol=0)
                assert reward == pytest.approx(d[f"ep{ep}_rewards"][t], abs=1e-5)
                assert bool(terminated) == bool(d[f"ep{ep}_done"][t])
    finally:
        env.close()


def test_erstaybehind_reproduces_evorobotpy2s_episodes_where_its_robots_stood():
    """evorobotpy2's staybehind asks for a wheel mode its robot code lacks, so its robots
    never moved; here they do. With every speed at 0 (each robot's first value -1) they
    stand too, and the recording is reproduced: sensors, cameras (the other robot's view
    included), ground, time, rewards and the blocking draws' stream."""
    d = np.load(DATA / "ErStaybehind_seed1.npz")
    env = gym.make("ErStaybehind", steps=1000)
    try:
        for ep in (0, 1):
            obs, _ = env.reset(seed=1 if ep == 0 else None)
            np.testing.assert_allclose(obs, d[f"ep{ep}_reset_obs"], atol=1e-5, rtol=0)
            for t, action in enumerate(d[f"ep{ep}_actions"]):
                still = action.copy()
                still[[0, 2]] = -1.0
                obs, reward, terminated, _, _ = env.step(still)
                np.testing.assert_allclose(obs, d[f"ep{ep}_obs"][t], atol=1e-5, rtol=0)
                assert reward == d[f"ep{ep}_rewards"][t] and not terminated
        # The recorded actions themselves move the robots here (evorobotpy2's did not).
        env.reset(seed=1)
        moved, *_ = env.step(d["ep0_actions"][0])
        assert not np.allclose(moved, d["ep0_obs"][0], atol=1e-5)
    finally:
        env.close()


def test_staying_behind_is_rewarded():
    """Robot 0 400 mm behind robot 1, both facing +x: 0.01 a step; facing each other,
    swapped, or too far apart, nothing."""
    env = gym.make("ErStaybehind").unwrapped
    env.reset(seed=0)
    core = env.core
    for (x0, d0), (x1, d1), expected in (
        ((1000.0, 0.0), (1400.0, 0.0), 0.01),
        ((1000.0, 0.0), (1400.0, np.pi), 0.0),
        ((1400.0, 0.0), (1000.0, 0.0), 0.0),
        ((1000.0, 0.0), (1800.0, 0.0), 0.0),  # too far
    ):
        first, second = core.get_robots()
        first.x, first.dir, second.x, second.dir = x0, d0, x1, d1
        first.y = second.y = 1500.0
        core.set_robots([first, second])
        core.blocked0 = core.blocked1 = True  # nobody moves this step...
        core.rng.set(12345)  # ...with draws that keep both blocked
        core.observe()  # what the cameras see before the step, as evorobotpy2's reward uses
        _, reward, _, _, _ = env.step(np.array([-1, 0, -1, 0], dtype=np.float32))
        assert reward == expected, (x0, d0, x1, d1)
        assert [(r.x, r.dir) for r in core.get_robots()] == [(x0, d0), (x1, d1)]


def test_every_core_pickles_its_episode_whole():
    """metadata["picklable"]: a checkpoint keeps the episodes in play (PPO's resume)."""
    import pickle

    for name in ("ErDpole", "ErDiscrim", "ErPredprey", "ErStaybehind"):
        env = gym.make(name).unwrapped
        env.reset(seed=4)
        for _ in range(5):
            env.step(np.full(env.action_space.shape, 0.3, dtype=np.float32))
        copy = pickle.loads(pickle.dumps(env))
        action = np.full(env.action_space.shape, -0.2, dtype=np.float32)
        for _ in range(5):
            a, b = env.step(action), copy.step(action)
            np.testing.assert_array_equal(a[0], b[0])
            assert a[1:3] == b[1:3]


def test_the_two_robot_worlds_get_the_inis_maxsteps_for_their_time_sensor(write_ini):
    from evorobotpy2.config import load_config
    from evorobotpy2.envs import make_config_env

    ini = write_ini("[EXP]\nenvironment = ErPredprey\n\n[POLICY]\nnrobots = 2\nmaxsteps = 500\n")
    env = make_config_env(load_config(ini))
    assert env.unwrapped.steps_max == 500
    env.close()


@pytest.mark.parametrize("name", ["ErDpole", "ErDiscrim", "ErPredprey", "ErStaybehind"])
def test_every_world_renders_a_frame_of_the_size_asked(name):
    env = gym.make(name, render_mode="rgb_array", width=200, height=100)
    env.reset(seed=1)
    env.step(env.action_space.sample())
    frame = env.render()
    assert frame.shape == (100, 200, 3) and frame.dtype == np.uint8
    assert len(np.unique(frame.reshape(-1, 3), axis=0)) > 3  # something is drawn
    env.close()


def test_a_camera_wedge_is_drawn_where_its_sector_looks():
    """A marXbot that sees the other 22.5° anticlockwise of its heading (the centre of
    sector 0, bearings 0-45°): its yellow wedge is drawn around that bearing, not
    opposite it."""
    import math

    from xenvs.er import world
    from xenvs.er.draw import arena
    from xenvs.er.pair import WORLD

    env = gym.make("ErPredprey", render_mode="rgb_array", width=400, height=400)
    env.reset(seed=1)
    core = env.unwrapped.core
    heading = math.radians(70.0)
    bearing = heading + math.radians(22.5)
    me = world.Robot(0, world.MARXBOT, 1200.0, 1000.0, heading)
    other = world.Robot(
        1, world.MARXBOT, 1200.0 + 700 * math.cos(bearing), 1000.0 + 700 * math.sin(bearing)
    )
    core.set_robots([me, other])
    sectors, _, angle, _ = core.camera(0)
    assert sectors[0] > 0.99 and sectors[1:].max() < 1e-6 and abs(math.degrees(angle) - 22.5) < 1e-6
    frame = env.render().astype(int)
    robots, objects = core.get_robots(), core.get_objects()
    infrared = [core.infrared(r) for r in range(2)]
    wall = world.table("marxbot-wall")
    reach = wall.start + wall.ndistances * wall.step
    plain = arena(WORLD, WORLD, robots, objects, infrared, reach, 400, 400, gradient=True)
    scale = (400 - 20) / WORLD
    cx, cy = 10 + me.x * scale, 400 - 10 - me.y * scale
    ys, xs = np.nonzero(np.abs(frame - plain.astype(int)).sum(axis=2) > 30)
    dx, dy = xs - cx, cy - ys  # world orientation: y up
    near = np.hypot(dx, dy) < 3 * me.radius * scale + 2
    assert near.sum() > 50  # the wedge is there
    drawn = math.degrees(math.atan2(dy[near].mean(), dx[near].mean()) - heading) % 360
    assert abs(drawn - 22.5) < 5.0, drawn  # sector 0's middle (it was drawn at 202.5°)
    env.close()


def test_the_video_label_leaves_the_infrared_rows_in_view():
    """The step/reward label of a video does not cover any robot's row of infrared
    squares in a 640x480 frame (it covered robot 0's)."""
    from evorobotpy2 import video
    from xenvs.er import world
    from xenvs.er.draw import arena

    robots = [
        world.Robot(0, world.MARXBOT, 1500.0, 1500.0),
        world.Robot(1, world.MARXBOT, 2000.0, 900.0),
    ]

    def frame(value):
        return arena(3000.0, 3000.0, robots, [], [np.full(8, value)] * 2, 50.0, 640, 480)

    squares = np.abs(frame(1.0).astype(int) - frame(0.0).astype(int)).sum(axis=2) > 0
    assert squares.sum() > 2 * 8 * 100  # sixteen squares of 12x12 pixels, red against white
    shown = frame(1.0)
    label = np.abs(video.overlay(shown, "episode 2  step 1000  reward -123.4").astype(int) - shown)
    assert label.sum() > 0 and not (squares & (label.sum(axis=2) > 0)).any()
