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
