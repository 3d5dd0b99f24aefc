"""PPO, TD3 and SAC through stable-baselines3, from ini files, measured like OpenAI-ES."""

import csv
import importlib.util

import numpy as np
import pytest

from conftest import CARTPOLE_INI, run_es
from evorobotpy2.config import load_config
from evorobotpy2.errors import ConfigError
from evorobotpy2.results import read_stat

HAVE_SB3 = importlib.util.find_spec("stable_baselines3") is not None
needs_sb3 = pytest.mark.skipif(not HAVE_SB3, reason="the rl extra is not installed")

PPO_INI = """
[EXP]
environment = CartPole-v1
algo = PPO

[ALGO]
maxmsteps = {budget}
evaleach = 5000
n_steps = 256
batch_size = 64
n_epochs = 4
learning_rate = 0.001

[POLICY]
pepisodes = 3
maxsteps = 500
"""

OFF_POLICY_INI = """
[EXP]
environment = Pendulum-v1
algo = {algo}

[ALGO]
maxmsteps = 0.0015
evaleach = 1000
learning_starts = 500
net_arch = 64,64
activation_fn = relu

[POLICY]
pepisodes = 2
maxsteps = 200
"""


def test_unknown_or_bad_hyperparameters_are_clear_errors(write_ini):
    bad_key = write_ini(PPO_INI.format(budget=0.01).replace("n_epochs = 4", "n_epoch = 4"))
    with pytest.raises(
        ConfigError, match=r"\[ALGO\] n_epoch = 4: unknown key \(did you mean n_epochs\?\)"
    ):
        load_config(bad_key)
    proc = run_es("-f", bad_key)
    assert proc.returncode == 2 and "n_epoch" in proc.stderr and "Traceback" not in proc.stderr
    bad_lr = write_ini(PPO_INI.format(budget=0.01).replace("0.001", "fast"), name="lr.ini")
    proc = run_es("-f", bad_lr)
    assert proc.returncode == 2 and "lin_NUMBER" in proc.stderr
    td3_key = write_ini(
        OFF_POLICY_INI.format(algo="TD3").replace(
            "evaleach = 1000", "evaleach = 1000\nn_steps = 5"
        ),
        name="td3.ini",
    )
    proc = run_es("-f", td3_key)
    assert proc.returncode == 2 and "[ALGO] n_steps = 5: unknown key" in proc.stderr


def test_linear_schedule_is_expressible(write_ini):
    cfg = load_config(write_ini(PPO_INI.format(budget=0.01).replace("0.001", "lin_0.004")))
    assert cfg.algo.learning_rate == "lin_0.004"


@needs_sb3
def test_ppo_learns_cartpole_and_replays(write_ini, tmp_path):
    ini = write_ini(PPO_INI.format(budget=0.02))
    proc = run_es("-f", ini, "-s", 1, "-o", tmp_path)
    assert proc.returncode == 0, proc.stderr
    stat = read_stat(str(tmp_path / "statS1.npy"))
    assert stat.shape[1] == 6 and stat[-1, 0] >= 20000
    assert stat[-1, 2] >= 400  # best post-evaluation: a balancing policy (random: ~20)
    assert (tmp_path / "bestgS1.zip").exists() and (tmp_path / "bestgS1_vecnormalize.pkl").exists()
    fit = (tmp_path / "S1.fit").read_text()
    assert fit.startswith("Seed 1 (") and "bestgfit" in fit
    replay = run_es("-f", ini, "-s", 1, "-t", tmp_path / "bestgS1.zip")
    assert replay.returncode == 0, replay.stderr
    assert replay.stdout.count("Trial ") == 3
    assert float(replay.stdout.split("Average Fitness ")[1].split()[0]) >= 200


@needs_sb3
def test_same_seed_same_files(write_ini, tmp_path):
    ini = write_ini(PPO_INI.format(budget=0.006).replace("evaleach = 5000", "evaleach = 2000"))
    for out in ("a", "b"):
        assert run_es("-f", ini, "-s", 3, "-o", tmp_path / out).returncode == 0
    a, b = (
        (tmp_path / "a" / "statS3.npy").read_bytes(),
        (tmp_path / "b" / "statS3.npy").read_bytes(),
    )
    assert a == b


@needs_sb3
@pytest.mark.parametrize("algo", ["TD3", "SAC"])
def test_off_policy_algorithms_train_and_replay(write_ini, tmp_path, algo):
    ini = write_ini(OFF_POLICY_INI.format(algo=algo))
    proc = run_es("-f", ini, "-s", 1, "-o", tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert np.isfinite(read_stat(str(tmp_path / "statS1.npy"))[:, 2]).all()
    replay = run_es("-f", ini, "-s", 1, "-t", tmp_path / "bestgS1.zip")
    assert replay.returncode == 0 and "Average Fitness" in replay.stdout


@needs_sb3
def test_analysis_handles_es_and_ppo_folders_side_by_side(write_ini, tmp_path):
    es_ini = write_ini(CARTPOLE_INI.format(budget=0.01, symseed=1), name="es.ini")
    ppo_ini = write_ini(PPO_INI.format(budget=0.006), name="ppo.ini")
    assert run_es("-f", es_ini, "-s", 1, "-n", 2, "-o", tmp_path / "es").returncode == 0
    assert run_es("-f", ppo_ini, "-s", 1, "-n", 2, "-o", tmp_path / "ppo").returncode == 0
    from test_analysis import run_bin

    post = tmp_path / "post.csv"
    proc = run_bin("postevaluate.py", tmp_path / "es", tmp_path / "ppo", "-e", 2, "-o", post)
    assert proc.returncode == 0, proc.stderr
    rows = list(csv.DictReader(post.open()))
    assert {r["condition"] for r in rows} == {"es", "ppo"} and len(rows) == 8
    cmp = run_bin(
        "compare.py",
        tmp_path / "es",
        tmp_path / "ppo",
        "--csv",
        post,
        "--column",
        "fitness",
        "-o",
        tmp_path / "cmp",
    )
    assert cmp.returncode == 0, cmp.stderr
    assert "es vs ppo" in cmp.stdout and (tmp_path / "cmp_box_fitness.png").exists()


@pytest.mark.skipif(HAVE_SB3, reason="only meaningful without the rl extra")
def test_without_the_rl_extra_the_error_says_what_to_install(write_ini):
    proc = run_es("-f", write_ini(PPO_INI.format(budget=0.01)))
    assert proc.returncode == 2 and "pip install" in proc.stderr


@needs_sb3
def test_ppo_with_parallel_environments(write_ini, tmp_path):
    ini = write_ini(PPO_INI.format(budget=0.003).replace("evaleach = 5000", "evaleach = 1000"))
    proc = run_es("-f", ini, "-s", 1, "-w", 2, "-o", tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert "environments 2" in proc.stdout
    assert read_stat(str(tmp_path / "statS1.npy"))[-1, 0] >= 3000
