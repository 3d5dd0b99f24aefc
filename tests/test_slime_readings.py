"""Slime Volley's training readings (``reward``, ``ending``), the evaluation episodes that
always play the standard game, and the learning analysis that chooses among the readings."""

import csv
import math

import gymnasium as gym
import numpy as np
import pytest
from test_mpi import same_files

import xenvs  # noqa: F401
from evorobotpy2 import analysis
from evorobotpy2.config import load_config
from evorobotpy2.evolution import EvolutionRun, OpenAIESAlgorithm
from evorobotpy2.files import save_npy
from evorobotpy2.results import read_stat


def make(env_id="SlimeVolleySymmetric-v0", **kwargs):
    return gym.make(env_id, disable_env_checker=True, **kwargs)


def play(env, seed, options=None, actions=None):
    """One episode with seeded random presses; returns (rewards, infos, terminated)."""
    rng = np.random.default_rng(actions if actions is not None else seed)
    env.reset(seed=seed, options=options)
    rewards, infos = [], []
    while True:
        _, r, terminated, truncated, info = env.step(rng.uniform(-1, 1, 3).astype(np.float32))
        rewards.append(r)
        infos.append(info)
        if terminated or truncated:
            return np.array(rewards), infos, terminated


def test_the_survival_reward_adds_a_hundredth_at_every_step():
    game, survival = make(), make(reward="survival")
    try:
        plain, infos, _ = play(game, seed=4)
        bonus, infos_s, _ = play(survival, seed=4)
    finally:
        game.close()
        survival.close()
    assert len(plain) == len(bonus) and infos[-1]["launches"] == infos_s[-1]["launches"]
    np.testing.assert_allclose(bonus - plain, 0.01, rtol=0, atol=1e-12)
    last = infos[-1]
    assert last["lives"] == 0 and last["games"] == 1  # random presses lose the game
    assert plain.sum() == last["points_won"] - last["points_lost"]


def test_the_time_ending_plays_3000_steps_and_scores_every_point():
    env = make(ending="time")
    try:
        rewards, infos, terminated = play(env, seed=5)
    finally:
        env.close()
    last = infos[-1]
    assert len(rewards) == 3000 and not terminated  # truncated by the time limit only
    assert last["games"] >= 2  # several games were lost and the episode played on
    assert rewards.sum() == last["points_won"] - last["points_lost"]
    assert last["points_lost"] > 5
    assert min(i["lives"] for i in infos) >= 1  # lives come back after a lost game


def test_the_serve_pairing_continues_across_a_lost_game():
    env = make(ending="time")
    try:
        _, infos, _ = play(env, seed=6)
    finally:
        env.close()
    launches = infos[-1]["launches"]
    ended = [k for k in range(1, len(infos)) if infos[k]["games"] > infos[k - 1]["games"]]
    assert ended and len(launches) > 12  # serves after a game's last point were played
    for k in range(1, len(launches), 2):
        assert launches[k] == (-launches[k - 1][0], launches[k - 1][1])


@pytest.mark.parametrize("kwargs", [{"reward": "survival"}, {"ending": "time"}])
def test_an_evaluation_episode_is_the_standard_game(kwargs):
    standard, reading = make(), make(**kwargs)
    try:
        want, w_infos, w_end = play(standard, seed=7)
        got, g_infos, g_end = play(reading, seed=7, options={"evaluation": True})
        # and the next training episode is the reading again
        again, _, _ = play(reading, seed=7)
    finally:
        standard.close()
        reading.close()
    np.testing.assert_array_equal(got, want)
    assert g_end == w_end and g_infos[-1]["launches"] == w_infos[-1]["launches"]
    assert not np.array_equal(again, want)


@pytest.mark.parametrize("kwargs", [{"reward": "bogus"}, {"ending": "never"}])
def test_a_bad_reading_is_refused_with_the_valid_values(kwargs):
    with pytest.raises(ValueError, match=f"{next(iter(kwargs))} must be one of"):
        make(**kwargs)


READING_INI = """
[EXP]
environment = SlimeVolleySymmetric-v0
env_kwargs = {kwargs}

[ALGO]
maxmsteps = {budget}
sampleSize = 4
symseed = 0

[POLICY]
episodes = 1
pepisodes = 2
maxsteps = 3000
nhiddens = 8
bias = 1
out_type = 3
winit = 1
normalize = 1
"""


def test_a_bad_reading_in_an_ini_exits_2_naming_the_key(write_ini, es, tmp_path):
    ini = write_ini(READING_INI.format(kwargs="reward=points", budget=0.01))
    proc = es("-f", ini, "-o", tmp_path / "out")
    assert proc.returncode == 2
    assert "env_kwargs" in proc.stderr and "reward=points" in proc.stderr
    assert "game, survival" in proc.stderr and "Traceback" not in proc.stderr


def test_training_sees_the_reading_and_post_evaluation_the_standard_game(write_ini, es, tmp_path):
    ini = write_ini(READING_INI.format(kwargs="reward=survival, ending=time", budget=0.04))
    proc = es("-f", ini, "-s", 2, "-o", tmp_path / "run")
    assert proc.returncode == 0, proc.stderr
    stat = read_stat(tmp_path / "run" / "statS2.npy")
    steps, bestgfit, avgfit = stat[:, 0], stat[:, 2], stat[:, 4]
    # Training: every evaluation lasts 3000 steps and scores the bonus (30) plus points.
    assert len(stat) >= 2 and np.all(np.diff(steps) >= 4 * 3000)
    assert np.all(avgfit > 0)
    # Post-evaluation: the standard game (two games: scores in halves from -5 to 5).
    assert np.all(bestgfit <= 5) and np.all(bestgfit >= -5)
    np.testing.assert_array_equal(2 * bestgfit, np.round(2 * bestgfit))


@pytest.mark.mpi
def test_readings_give_the_same_files_on_one_and_two_workers(write_ini, es, tmp_path):
    ini = write_ini(READING_INI.format(kwargs="reward=survival, ending=time", budget=0.03))
    for w in (1, 2):
        proc = es("-f", ini, "-s", 3, "-w", w, "-o", tmp_path / f"w{w}")
        assert proc.returncode == 0, proc.stderr
    same_files(tmp_path / "w1", tmp_path / "w2", 3)


# ---------------------------------------------------------------------- learning analysis
def test_the_initial_agent_is_the_center_of_generation_zero(write_ini, tmp_path):
    config = load_config(str(write_ini(READING_INI.format(kwargs="ending=time", budget=0.01))))
    run = EvolutionRun(config, 5, str(tmp_path))
    try:
        path = tmp_path / "initS5.npy"
        assert OpenAIESAlgorithm().save_initial_agent(config, 5, str(path))
        vector = np.load(path)
        n = run.es.center.size
        np.testing.assert_array_equal(vector[:n], run.es.center)
        np.testing.assert_array_equal(vector[n:], run.policy.normalization)
    finally:
        run.policy.close()


def fake_run(folder, seed, avgfit):
    stat = np.zeros((len(avgfit), 6))
    stat[:, 0] = np.arange(1, len(avgfit) + 1) * 1000
    stat[:, 4] = avgfit
    save_npy(str(folder / f"statS{seed}.npy"), stat.ravel())


def rows_of(label, scores, steps=600):
    return [
        {"condition": label, "seed": s, "episode": k, "fitness": v, "steps": steps + 10 * k}
        for s, values in scores.items()
        for k, v in enumerate(values)
    ]


def test_learning_rows_and_the_protocols_verdict(tmp_path):
    rng = np.random.default_rng(0)
    flat = np.linspace(-4.9, -4.95, 60)  # no better at the end
    rising = np.linspace(-4.9, -3.0, 60) + 0.05 * rng.standard_normal(60)
    fake_run(tmp_path, 1, rising)
    fake_run(tmp_path, 2, rising)
    fake_run(tmp_path, 3, flat)
    better = {s: list(rng.choice([-5, -4, -3], 50)) for s in (1, 2, 3)}
    worse = {s: list(rng.choice([-5, -5, -4], 50)) for s in (1, 2, 3)}
    best, initial = rows_of("std", better, steps=700), rows_of("std", worse)
    rows = analysis.learning_rows(str(tmp_path), "std", [1, 2, 3], best, initial)
    assert [r["generations"] for r in rows] == [60, 60, 60]
    assert rows[0]["first"] == pytest.approx(np.mean(rising[:20]))
    assert rows[0]["last"] == pytest.approx(np.mean(rising[-20:]))
    assert rows[0]["p_generations"] < 0.001 and rows[2]["p_generations"] > 0.05
    assert rows[1]["best_score"] == pytest.approx(np.mean(better[2]))
    # The game length is reported beside the score (it does not decide).
    assert rows[1]["best_steps"] == pytest.approx(700 + 245) and rows[1]["initial_steps"] == 845
    assert rows[1]["p_steps"] < 0.001
    verdict = analysis.learning_verdict(rows, best, initial)
    assert (verdict.improved, verdict.learns) == (2, True)
    assert verdict.p_games < 0.05
    # Two flat seeds of three, or best agents no better than the initial networks: no.
    fake_run(tmp_path, 2, flat)
    rows = analysis.learning_rows(str(tmp_path), "std", [1, 2, 3], best, initial)
    assert not analysis.learning_verdict(rows, best, initial).learns
    rows = analysis.learning_rows(str(tmp_path), "std", [1, 2, 3], initial, initial)
    same = analysis.learning_verdict(rows, initial, initial)
    assert same.p_games > 0.05 and not same.learns


def test_a_run_shorter_than_two_windows_has_no_generation_test(tmp_path):
    fake_run(tmp_path, 1, np.linspace(-5, 0, 30))
    (row,) = analysis.learning_rows(str(tmp_path), "std", [1], [], [])
    assert row["generations"] == 30 and math.isnan(row["p_generations"])
    assert math.isnan(row["best_score"]) and math.isnan(row["p_games"])


def test_slime_readings_pipeline_writes_the_learning_tables_and_the_choice(run_bin, tmp_path):
    out = tmp_path / "repro"
    args = ["slime-readings", "--smoke", "-n", "1", "-e", "2", "-o", out, "-j", "2"]
    proc = run_bin("reproduce.py", *args, "--set", "maxmsteps=0.003")
    assert proc.returncode == 0, proc.stderr
    folder = out / "slimevolley_symmetric_standard_es_time"
    assert "ending=time" in next(folder.glob("*.ini")).read_text()
    assert (folder / "initS1.npy").exists() and (folder / "posteval_init_e2.csv").exists()
    choice = list(csv.DictReader((out / "slime-readings" / "choice.csv").open()))
    assert [r["panel"] for r in choice] == ["game_lives", "survival_lives", "game_time"]
    assert {r["condition"] for r in choice} == {"standard"}
    learning = list(csv.DictReader((out / "slime-readings" / "game_time_learning.csv").open()))
    assert {r["condition"] for r in learning} == {"standard", "super-symmetric"}
    assert "learning, standard:" in proc.stdout
