"""Atari (the study's figure 1): the preprocessing, the convolutional policy, OpenAI-ES with
a noise table at 1.7 M parameters, PPO on pixels, and where the player stands."""

import csv
import re
from pathlib import Path

import numpy as np
import pytest

pytestmark = pytest.mark.atari
ale_py = pytest.importorskip("ale_py", reason="needs the atari extra: pip install -e '.[atari]'")
import gymnasium as gym  # noqa: E402

from evorobotpy2.config import load_config  # noqa: E402
from evorobotpy2.policies import make_policy  # noqa: E402
from evorobotpy2.policies.cnn import count_parameters  # noqa: E402
from evorobotpy2.results import read_stat  # noqa: E402
from xenvs.atari import player_position, preprocess  # noqa: E402

gym.register_envs(ale_py)
STUDY = Path(__file__).resolve().parent.parent / "ini" / "study"


def game(name, **kw):
    return preprocess(gym.make(f"ALE/{name}-v5", frameskip=1, repeat_action_probability=0.0, **kw))


def replays_its_post_evaluation(es, run, agent):
    """The replay's first game is the post-evaluation game that made ``agent`` the best
    (seed + 100000, pepisodes = 1): the same score as statS says."""
    replay = es("-t", run / agent, "-s", 1)
    assert replay.returncode == 0, replay.stderr
    first = float(re.search(r"^Trial 0 Fit (\S+)", replay.stdout, re.M).group(1))
    assert first == pytest.approx(read_stat(str(run / "statS1.npy"))[-1, 2], abs=1e-4)


def tiny_ini(write_ini, name, algo="es", extra=""):
    config = load_config(
        STUDY / f"{name}_{algo}.ini",
        optional={
            "maxmsteps": "0.0015",
            "sampleSize": "2",
            "maxsteps": "100",
            "pepisodes": "1",
            "noise_table": "2",
            "vbn": "8",
            "n_envs": "2",
            "n_steps": "128",
            "batch_size": "64",
            "evaleach": "500",
        },
    )
    return write_ini(config.ini_text() + extra, name=f"{name}_{algo}.ini")


def test_preprocessing_gives_stacked_84x84_frames_and_is_seeded():
    env = game("Breakout")
    try:
        obs, _ = env.reset(seed=3)
        assert obs.shape == (4, 84, 84) and obs.dtype == np.uint8
        again, _ = env.reset(seed=3)
        np.testing.assert_array_equal(obs, again)
        trajectories = []
        for seed in (0, 0, 1, 2, 3, 4, 5):
            env.reset(seed=seed)
            actions = [k % 4 for k in range(60)]  # NOOP, FIRE, RIGHT, LEFT
            trajectories.append(np.stack([env.step(a)[0] for a in actions]).tobytes())
        assert trajectories[0] == trajectories[1]  # the same seed, the same game
        assert len(set(trajectories[1:])) >= 3  # other seeds, other no-op starts
    finally:
        env.close()


@pytest.mark.parametrize(
    "network,actions,count",
    [
        ("nature", 4, 1_686_180),
        ("nature", 18, 1_693_362),
        ("a3c", 4, 677_172),
        ("a3c", 18, 680_770),
    ],
)
def test_parameter_counts(network, actions, count):
    assert count_parameters(network, (4, 84, 84), actions) == count


def test_cnn_genotype_round_trip_and_reference_batch(write_ini, tmp_path):
    config = load_config(tiny_ini(write_ini, "breakout"))
    policy = make_policy(config)
    try:
        genotype = policy.init_genotype(5)
        assert genotype.shape == (1_686_180,) and policy.reference.shape == (8, 4, 84, 84)
        obs, _ = policy.env.reset(seed=1)
        before = policy.forward(obs)
        path = str(tmp_path / "bestgS5.npy")
        policy.save_agent(path, policy.agent_vector(genotype))
        assert (tmp_path / "bestgS5_reference.npy").exists()
    finally:
        policy.close()
    other = make_policy(config)
    try:
        other.load_agent(path)
        np.testing.assert_allclose(other.forward(obs), before, rtol=1e-5, atol=1e-6)
        # The normalisation uses the reference batch only: a batch of observations gives,
        # for each, what it gives alone.
        batch = np.stack([obs, np.roll(obs, 3, axis=2)])
        np.testing.assert_allclose(other.forward(batch)[0], before, rtol=1e-5, atol=1e-6)
    finally:
        other.close()


@pytest.mark.slow
@pytest.mark.parametrize("name", ["breakout", "centipede"])
def test_one_es_generation_trains_and_replays(write_ini, es, tmp_path, name):
    ini = tiny_ini(write_ini, name)
    proc = es("-f", ini, "-s", 1, "-o", tmp_path / "run")
    assert proc.returncode == 0, proc.stderr
    assert "noise_table 2.0" in proc.stdout and re.search(r"^Seed 1 \(.*gen 1 ", proc.stdout, re.M)
    replays_its_post_evaluation(es, tmp_path / "run", "bestgS1.npy")


@pytest.mark.slow
@pytest.mark.mpi
def test_atari_es_writes_the_same_files_with_one_and_two_processes(write_ini, es, tmp_path):
    ini = tiny_ini(write_ini, "breakout")
    for w in (1, 2):
        proc = es("-f", ini, "-s", 2, "-w", w, "-o", tmp_path / f"w{w}")
        assert proc.returncode == 0, proc.stderr
    for name in ("bestgS2.npy", "bestgS2_reference.npy", "statS2.npy", "S2.fit"):
        assert (tmp_path / "w1" / name).read_bytes() == (tmp_path / "w2" / name).read_bytes()


@pytest.mark.slow
@pytest.mark.rl
def test_ppo_trains_on_pixels_and_replays_whole_games(write_ini, es, tmp_path):
    ini = tiny_ini(write_ini, "breakout", "ppo")
    proc = es("-f", ini, "-s", 1, "-o", tmp_path / "run")
    assert proc.returncode == 0, proc.stderr
    from evorobotpy2.rl import model_class

    model = model_class("PPO").load(str(tmp_path / "run" / "bestgS1.zip"), device="cpu")
    assert type(model.policy.features_extractor).__name__ == "NatureCNN"
    replays_its_post_evaluation(es, tmp_path / "run", "bestgS1.zip")


def test_breakout_paddle_from_ram_is_where_the_frame_shows_it():
    env = game("Breakout", render_mode="rgb_array")
    try:
        env.reset(seed=3)
        rng = np.random.default_rng(0)
        checked = 0
        for _ in range(200):
            env.step(int(rng.integers(4)))
            band = env.render()[189:193, 8:152]
            paddle = np.where((band == [200, 72, 72]).all(axis=2).all(axis=0))[0] + 8
            if len(paddle) == 16 and np.ptp(paddle) == 15:  # the whole paddle, visible
                assert player_position(env)[0] == pytest.approx(paddle.mean() + 0.5)
                checked += 1
        assert checked > 100
    finally:
        env.close()


def test_centipede_wand_from_ram_is_where_the_frame_shows_it():
    env = game("Centipede", render_mode="rgb_array")
    try:
        env.reset(seed=3)
        rng = np.random.default_rng(1)
        near = far = 0
        for _ in range(200):
            env.step(int(rng.integers(18)))
            where = player_position(env)
            if where is None:
                continue
            x, y = int(where[0]), int(where[1])
            frame = env.render()
            lit = (frame[max(y - 2, 0) : y + 8] > 0).any(axis=2)  # rows around the RAM's y
            columns = np.nonzero(lit.any(axis=0))[0]
            # The wand is lit within a few pixels of the RAM's x (mushrooms elsewhere).
            if len(columns) and np.min(np.abs(columns - (x + 1.5))) <= 2:
                near += 1
            else:
                far += 1
        assert near > 50 and near >= 9 * far
    finally:
        env.close()


@pytest.mark.slow
def test_figure1_smoke_from_training_to_the_maps(run_bin, tmp_path):
    out = tmp_path / "fig1"
    proc = run_bin("reproduce.py", "figure1", "--smoke", "-n", "1", "-j", "2", "-e", "1", "-o", out)
    assert proc.returncode == 0, proc.stderr
    assert (out / "figure1" / "figure_positions.png").stat().st_size > 5000
    rows = list(csv.DictReader((out / "figure1" / "figure_positions.csv").open()))
    assert {r["condition"] for r in rows} == {"OpenAI-ES", "PPO"}
    assert {r["game"] for r in rows} == {"ALE/Breakout-v5", "ALE/Centipede-v5"}
    shares = re.findall(r"ALE/(\w+)-v5 (\S+): ([\d.]+) \[", proc.stdout)
    assert len(shares) == 4 and all(0.1 <= float(s) <= 1.0 for *_, s in shares)
