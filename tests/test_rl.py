"""PPO, TD3 and SAC through stable-baselines3, from ini files, measured, saved and resumed
like OpenAI-ES."""

import csv
import re
import shutil
import signal
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest

from evorobotpy2 import checkpoint
from evorobotpy2.algorithms.sections import schedule
from evorobotpy2.config import load_config
from evorobotpy2.errors import ConfigError, InputError
from evorobotpy2.results import read_stat

pytestmark = pytest.mark.rl
ES = str(Path(__file__).resolve().parent.parent / "bin" / "es.py")

OFF_POLICY_INI = """
[EXP]
environment = Pendulum-v1
algo = {algo}

[ALGO]
maxmsteps = {budget}
evaleach = 1000
learning_starts = 500
net_arch = 64,64
activation_fn = relu
saveeach = {saveeach}

[POLICY]
pepisodes = 2
maxsteps = 200
"""


def rl_run(config, tmp_path):
    from evorobotpy2 import rl

    return rl.RLRun(config, 1, str(tmp_path), rl.EnvProcesses(False, config.algo.n_envs), None)


def test_unknown_or_bad_hyperparameters_are_clear_errors(write_ini, ppo_ini, es):
    bad_key = write_ini(ppo_ini(0.01).replace("n_epochs = 4", "n_epoch = 4"))
    with pytest.raises(
        ConfigError, match=r"\[ALGO\] n_epoch = 4: unknown key \(did you mean n_epochs\?\)"
    ):
        load_config(bad_key)
    proc = es("-f", bad_key)
    assert proc.returncode == 2 and "n_epoch" in proc.stderr and "Traceback" not in proc.stderr
    bad_lr = write_ini(ppo_ini(0.01).replace("0.001", "fast"), name="lr.ini")
    proc = es("-f", bad_lr)
    assert proc.returncode == 2 and "lin_NUMBER" in proc.stderr
    td3_key = write_ini(
        OFF_POLICY_INI.format(algo="TD3", budget=0.01, saveeach=60).replace(
            "evaleach = 1000", "evaleach = 1000\nn_steps = 5"
        ),
        name="td3.ini",
    )
    proc = es("-f", td3_key)
    assert proc.returncode == 2 and "[ALGO] n_steps = 5: unknown key" in proc.stderr


def test_linear_schedules_go_from_their_value_down_to_zero(write_ini, ppo_ini, tmp_path):
    lin = schedule("lin_0.004")
    assert (lin(1.0), lin(0.5), lin(0.0)) == (0.004, 0.002, 0.0)
    assert schedule("0.0003") == 0.0003
    text = ppo_ini(0.002).replace(
        "learning_rate = 0.001", "learning_rate = lin_0.004\nclip_range = lin_0.1"
    )
    config = load_config(write_ini(text))
    assert config.algo.learning_rate == "lin_0.004"
    run = rl_run(config, tmp_path)
    from stable_baselines3.common.callbacks import BaseCallback

    seen = []

    class Watch(BaseCallback):
        def _on_rollout_start(self):
            seen.append(self.model.policy.optimizer.param_groups[0]["lr"])

        def _on_step(self):
            return True

    try:
        model = run.model
        # stable-baselines3 calls the schedules with the progress remaining (1 at the start).
        assert model.clip_range(0.5) == pytest.approx(0.05)
        model.learn(total_timesteps=1024, callback=Watch())  # four rollouts of 256 steps
        end = model.policy.optimizer.param_groups[0]["lr"]
    finally:
        run.close()
    # The rate of each update: at the start, a quarter, half, three quarters, the end.
    np.testing.assert_allclose(seen + [end], [0.004, 0.003, 0.002, 0.001, 0.0], atol=1e-12)


def test_a_schedule_horizon_past_the_budget_is_the_first_part_of_a_longer_runs_schedule(
    write_ini, ppo_ini, tmp_path
):
    """slimevolleygym's PPO decays over 2e7 steps and is judged at 3e6: schedule_msteps
    = 20 with maxmsteps = 3 ends the run at 85% of the starting values."""
    stretched = schedule("lin_0.004", 3 / 20)
    assert (stretched(1.0), stretched(0.0)) == (0.004, pytest.approx(0.004 * 0.85))
    text = ppo_ini(0.003).replace(
        "learning_rate = 0.001",
        "learning_rate = lin_0.0003\nclip_range = lin_0.2\nschedule_msteps = 0.02\n"
        "max_grad_norm = 0",
    )
    config = load_config(write_ini(text))
    assert config.algo.schedule_stretch == pytest.approx(0.15)
    run = rl_run(config, tmp_path)
    try:
        model = run.model
        assert model.lr_schedule(0.0) == pytest.approx(0.0003 * 0.85)
        assert model.clip_range(0.0) == pytest.approx(0.2 * 0.85)
        assert model.max_grad_norm == float("inf")  # 0: no clipping (PPO1 has none)
    finally:
        run.close()
    default = load_config(write_ini(ppo_ini(0.003), "default.ini"))
    assert default.algo.schedule_stretch == 1.0
    with pytest.raises(ConfigError, match=r"max_grad_norm = -1"):
        load_config(write_ini(ppo_ini(0.003), "x.ini"), {"max_grad_norm": "-1"})


@pytest.mark.slow
def test_w_runs_the_environments_elsewhere_and_changes_nothing_else(
    write_ini, ppo_ini, es, tmp_path
):
    ini = write_ini(ppo_ini(0.003).replace("evaleach = 5000", "evaleach = 1000\nn_envs = 2"))
    for w, where in ((1, "in this process"), (2, "in subprocesses")):
        proc = es("-f", ini, "-s", 1, "-w", w, "-o", tmp_path / f"w{w}")
        assert proc.returncode == 0, proc.stderr
        assert f"environments 2 {where}" in proc.stdout
    # The same rollouts (2 x 256 steps) and updates in both: the same statistics, model.
    a, b = tmp_path / "w1", tmp_path / "w2"
    assert (a / "statS1.npy").read_bytes() == (b / "statS1.npy").read_bytes()
    # Post-evaluations every 1000 steps, then at the end of the last rollout (6 x 512).
    assert read_stat(str(a / "statS1.npy"))[:, 0].tolist() == [1000, 2000, 3000, 3072]
    assert policy_parameters(a / "bestS1.zip") == policy_parameters(b / "bestS1.zip")
    refused = es("-f", write_ini(ppo_ini(0.003), "one.ini"), "-w", 2, "-o", tmp_path / "x")
    assert (
        refused.returncode == 2 and "n_envs = 1" in refused.stderr and "use -w 1" in refused.stderr
    )


def test_slime_volley_buttons_are_binary_for_rl(write_ini, tmp_path):
    config = load_config(
        write_ini(
            "[EXP]\nenvironment = SlimeVolley-v0\nalgo = PPO\n[ALGO]\nn_steps = 64\n"
            "batch_size = 32\n[POLICY]\nmaxsteps = 300\n"
        )
    )
    run = rl_run(config, tmp_path)
    try:
        import gymnasium as gym

        assert isinstance(run.model.action_space, gym.spaces.MultiBinary)
        assert type(run.model.policy.action_dist).__name__ == "BernoulliDistribution"
        ep = run.eval_agent.episode(3)
        assert ep.finite and ep.steps > 0 and -5 <= ep.reward <= 5
    finally:
        run.close()


ZOO_EXPLORATION_INI = """
[EXP]
environment = Pendulum-v1
algo = PPO

[ALGO]
maxmsteps = {budget}
evaleach = 1000
n_envs = 2
n_steps = 256
batch_size = 64
use_sde = 1
sde_sample_freq = 4
log_std_init = -2
time_feature = 1

[POLICY]
pepisodes = 1
maxsteps = 200
"""


def test_the_time_feature_counts_down_from_1_to_0_over_maxsteps(write_ini, tmp_path):
    from evorobotpy2 import rl

    config = load_config(write_ini(ZOO_EXPLORATION_INI.format(budget=0.001)))
    env = rl.rl_env(config)
    try:
        assert env.observation_space.shape == (4,)  # Pendulum's 3, and the time left
        obs, _ = env.reset(seed=1)
        lefts = [obs[-1]]
        done = False
        while not done:
            obs, _, terminated, truncated, _ = env.step(env.action_space.sample())
            lefts.append(obs[-1])
            done = terminated or truncated
        assert len(lefts) == 201 and truncated  # reset, then 200 steps to the limit
        assert lefts[0] == 1.0 and lefts[-1] == 0.0
        assert np.allclose(np.diff(lefts), -1 / 200)
        obs, _ = env.reset()
        assert obs[-1] == 1.0  # a new episode starts with all its time
    finally:
        env.close()


def test_ppo_explores_with_gsde_when_asked(write_ini, tmp_path):
    config = load_config(write_ini(ZOO_EXPLORATION_INI.format(budget=0.001)))
    run = rl_run(config, tmp_path)
    try:
        assert run.model.use_sde and run.model.sde_sample_freq == 4
        assert type(run.model.policy.action_dist).__name__ == "StateDependentNoiseDistribution"
        assert run.model.policy.observation_space.shape == (4,)
        ep = run.eval_agent.episode(3)  # the deterministic post-evaluation sees the feature too
        assert ep.finite and ep.steps == 200
    finally:
        run.close()
    plain = load_config(
        write_ini(
            ZOO_EXPLORATION_INI.format(budget=0.001).replace("use_sde = 1", "use_sde = 0"),
            name="plain.ini",
        )
    )
    run = rl_run(plain, tmp_path / "plain")
    try:
        assert type(run.model.policy.action_dist).__name__ == "DiagGaussianDistribution"
    finally:
        run.close()


def test_gsde_and_the_time_feature_refuse_what_they_cannot_serve(write_ini, es, tmp_path):
    buttons = write_ini(
        "[EXP]\nenvironment = SlimeVolley-v0\nalgo = PPO\n[ALGO]\nuse_sde = 1\n",
        name="slime.ini",
    )
    proc = es("-f", buttons, "-o", tmp_path / "s")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "slime.ini [ALGO]" in proc.stderr and "continuous actions" in proc.stderr
    grid = write_ini(
        "[EXP]\nenvironment = FrozenLake-v1\nalgo = PPO\n[ALGO]\ntime_feature = 1\n",
        name="lake.ini",
    )
    proc = es("-f", grid, "-o", tmp_path / "f")
    assert proc.returncode == 2 and "Traceback" not in proc.stderr
    assert "[ALGO] time_feature = 1: vector observations only" in proc.stderr
    bad = write_ini(
        ZOO_EXPLORATION_INI.format(budget=0.001).replace(
            "sde_sample_freq = 4", "sde_sample_freq = -3"
        ),
        name="freq.ini",
    )
    proc = es("-f", bad, "-o", tmp_path / "b")
    assert proc.returncode == 2 and "sde_sample_freq = -3" in proc.stderr


@pytest.mark.slow
def test_a_gsde_run_with_the_time_feature_gives_the_same_files_twice_and_in_subprocesses(
    write_ini, es, tmp_path
):
    ini = write_ini(ZOO_EXPLORATION_INI.format(budget=0.002048))
    for name, w in (("a", 1), ("b", 1), ("w2", 2)):
        proc = es("-f", ini, "-s", 2, "-w", w, "-o", tmp_path / name)
        assert proc.returncode == 0, proc.stderr
    for name in ("b", "w2"):
        for f in ("statS2.npy", "S2.fit"):
            assert (tmp_path / name / f).read_bytes() == (tmp_path / "a" / f).read_bytes()
        assert policy_parameters(tmp_path / name / "bestS2.zip") == policy_parameters(
            tmp_path / "a" / "bestS2.zip"
        )
    replay = es("-t", tmp_path / "a" / "bestgS2.zip", "-s", 2)
    assert replay.returncode == 0 and replay.stdout.count("Trial ") == 1, replay.stderr
    # Paused after its second rollout and resumed (Pendulum's episodes start afresh: the
    # same budget and schedule, not the same numbers), it ends where the whole run ends.
    out = tmp_path / "paused"
    paused = es("-f", ini, "-s", 2, "-o", out, "--pause-at", "0.001")
    assert paused.returncode == 0 and "paused at 1024 steps of 2048" in paused.stdout
    resumed = es("-f", ini, "-s", 2, "-o", out, "--resume")
    assert resumed.returncode == 0, resumed.stderr
    whole = read_stat(str(tmp_path / "a" / "statS2.npy"))[:, 0].tolist()
    assert read_stat(str(out / "statS2.npy"))[:, 0].tolist() == whole


@pytest.mark.slow
def test_ppo_learns_cartpole_and_replays(ppo_run, es):
    run, ini, _ = ppo_run
    stat = read_stat(str(run / "statS1.npy"))
    assert stat.shape[1] == 6 and stat[-1, 0] >= 20000
    assert stat[-1, 2] >= 400  # best post-evaluation: a balancing policy (random: ~20)
    assert (run / "bestgS1.zip").exists() and (run / "bestgS1_vecnormalize.pkl").exists()
    fit = (run / "S1.fit").read_text()
    assert fit.startswith("Seed 1 (") and "bestgfit" in fit
    replay = es("-f", ini, "-s", 1, "-t", run / "bestgS1.zip")
    assert replay.returncode == 0, replay.stderr
    assert replay.stdout.count("Trial ") == 3
    assert float(replay.stdout.split("Average Fitness ")[1].split()[0]) >= 200
    alone = es("-t", run / "bestgS1.zip", "-s", 1)  # the ini beside the model
    assert alone.stdout.splitlines()[1:] == replay.stdout.splitlines()


@pytest.mark.slow
def test_es_and_rl_print_the_same_progress_line_and_write_the_same_files(
    write_ini, ppo_ini, cartpole_ini, es, tmp_path
):
    import re

    from evorobotpy2.results import fit_line

    pattern = re.compile(
        r"Seed 1 \(([\d.]+)%\) gen (\d+) msteps \d+ bestfit (\S+) bestgfit (\S+) bestsam (\S+) "
        r"avg (\S+) weightsize (\S+) steps/s \d+ left \S+$"
    )
    for algo, text in (("es", cartpole_ini(0.004)), ("ppo", ppo_ini(0.004))):
        text = text.replace("evaleach = 5000", "evaleach = 2000")
        out = tmp_path / algo
        proc = es("-f", write_ini(text, f"{algo}.ini"), "-s", 1, "-o", out)
        assert proc.returncode == 0, proc.stderr
        lines = [x for x in proc.stdout.splitlines() if x.startswith("Seed 1 (")]
        stat = read_stat(str(out / "statS1.npy"))
        # One progress line per statS row, saying what the row holds.
        assert len(lines) == len(stat) >= 2, algo
        for line, row in zip(lines, stat, strict=True):
            m = pattern.match(line)
            assert m, line
            assert [float(v) for v in m.groups()[2:]] == pytest.approx(
                [row[1], row[2], row[3], row[4], row[5]], abs=0.006
            )
        assert np.all(np.diff(stat[:, 0]) > 0) and np.all(np.diff(stat[:, 2]) >= 0)
        assert float(m.group(1)) == 100.0  # the budget spent, never more than 100%
        # S1.fit is evorobotpy2's summary of the last row; the best agents replay.
        want = fit_line(1, stat[-1, 0] / 4000 * 100, len(stat), int(stat[-1, 0]), *stat[-1, 1:])
        assert (out / "S1.fit").read_text() == want
        replay = es("-t", out / ("bestgS1.zip" if algo == "ppo" else "bestgS1.npy"), "-s", 1)
        assert replay.returncode == 0, replay.stderr


@pytest.mark.slow
@pytest.mark.parametrize("adam", ["", "fused_adam = 1"])
def test_same_seed_same_files(write_ini, ppo_ini, es, tmp_path, adam):
    text = ppo_ini(0.006).replace("evaleach = 5000", f"evaleach = 2000\n{adam}")
    ini = write_ini(text)
    for out in ("a", "b"):
        assert es("-f", ini, "-s", 3, "-o", tmp_path / out).returncode == 0
    for name in ("statS3.npy", "S3.fit"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()


@pytest.mark.parametrize("extra", ["", "weight_decay = 0.0001", "speedups = 0", "fused_adam = 1"])
def test_ppo_keeps_stable_baselines3s_adam_eps_whatever_optimizer_kwargs_we_pass(
    write_ini, ppo_ini, tmp_path, extra
):
    ini = write_ini(ppo_ini(0.01).replace("[ALGO]", f"[ALGO]\n{extra}"))
    run = rl_run(load_config(str(ini)), tmp_path)
    try:
        defaults = run.model.policy.optimizer.defaults
        assert defaults["eps"] == 1e-5
        assert defaults["foreach"] is (
            None if extra in ("speedups = 0", "fused_adam = 1") else True
        )
        assert defaults["fused"] is (True if extra == "fused_adam = 1" else None)
        assert defaults["weight_decay"] == (0.0001 if "weight" in extra else 0)
    finally:
        run.close()


def policy_parameters(model_zip):
    with zipfile.ZipFile(model_zip) as z:
        return z.read("policy.pth")


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["PPO", "SAC"])
def test_speedups_keep_the_numbers(write_ini, ppo_ini, es, tmp_path, algo):
    text = (
        ppo_ini(0.004).replace("evaleach = 5000", "evaleach = 1000")
        if algo == "PPO"
        else OFF_POLICY_INI.format(algo=algo, budget=0.0012, saveeach=60)
    )
    for speedups in (0, 1):
        ini = write_ini(
            text.replace("[ALGO]", f"[ALGO]\nspeedups = {speedups}"), f"s{speedups}.ini"
        )
        proc = es("-f", ini, "-s", 2, "-o", tmp_path / f"s{speedups}")
        assert proc.returncode == 0, proc.stderr
    a, b = tmp_path / "s0", tmp_path / "s1"
    assert (a / "statS2.npy").read_bytes() == (b / "statS2.npy").read_bytes()
    assert len(read_stat(str(a / "statS2.npy"))) >= 2
    assert policy_parameters(a / "bestS2.zip") == policy_parameters(b / "bestS2.zip")


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["TD3", "SAC"])
def test_off_policy_algorithms_train_and_replay(write_ini, es, tmp_path, algo):
    text = OFF_POLICY_INI.format(algo=algo, budget=0.0015, saveeach=60)
    ini = write_ini(text.replace("pepisodes = 2", "pepisodes = 1"))
    proc = es("-f", ini, "-s", 1, "-o", tmp_path)
    assert proc.returncode == 0, proc.stderr
    stat = read_stat(str(tmp_path / "statS1.npy"))
    assert np.isfinite(stat[:, 2]).all()
    # The replay is the post-evaluation episode (seed + 100000) that made the model the
    # best one: the same return.
    replay = es("-f", ini, "-s", 1, "-t", tmp_path / "bestgS1.zip")
    assert replay.returncode == 0, replay.stderr
    fits = [float(x) for x in re.findall(r"^Trial \d+ Fit (\S+)", replay.stdout, re.M)]
    assert fits == [pytest.approx(stat[-1, 2], abs=1e-3)]


def kill_when(cmd, ready, timeout=300):
    """Start ``cmd``; SIGKILL it as soon as ``ready()`` holds."""
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    deadline = time.monotonic() + timeout
    try:
        while not ready():
            assert proc.poll() is None, proc.stderr.read().decode()
            assert time.monotonic() < deadline, "the run never got there"
            time.sleep(0.02)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()


def records(path):
    try:
        return len(read_stat(str(path)))
    except (OSError, ValueError):
        return 0


def whole_and_killed(ini, es, tmp_path, records_at_the_kill):
    """Seed 2 of ``ini`` trained whole in ``tmp_path/whole``, and in ``tmp_path/killed``
    SIGKILLed once its statS has that many records; returns the killed run's folder."""
    assert es("-f", ini, "-s", 2, "-o", tmp_path / "whole").returncode == 0
    out = tmp_path / "killed"
    kill_when(
        [sys.executable, ES, "-f", str(ini), "-s", "2", "-o", str(out)],
        lambda: records(out / "statS2.npy") >= records_at_the_kill,
    )
    return out


def assert_continues(saved, resumed, whole, budget):
    """The resumed statS starts with the rows of the checkpoint, which the uninterrupted
    run wrote too, and reaches the budget with steps that only grow."""
    assert len(saved) >= 1
    np.testing.assert_array_equal(resumed[: len(saved)], saved)
    np.testing.assert_array_equal(whole[: len(saved)], saved)
    assert len(resumed) > len(saved)
    assert np.all(np.diff(resumed[:, 0]) > 0) and resumed[-1, 0] >= budget
    assert np.all(np.diff(resumed[:, 2]) >= 0)  # best-so-far kept across the kill


@pytest.mark.slow
def test_ppo_killed_and_resumed_continues_to_the_budget(write_ini, ppo_ini, es, tmp_path):
    text = ppo_ini(0.012).replace("evaleach = 5000", "evaleach = 1024\nsaveeach = 0.0005")
    ini = write_ini(text)
    out = whole_and_killed(ini, es, tmp_path, records_at_the_kill=3)
    # The statS rows the checkpoint holds: what a resumed run continues from.
    steps, saved = checkpoint.recorded(str(out / "checkpointS2.zip"))
    assert steps == saved[-1, 0]
    resumed = es("-f", ini, "-s", 2, "-o", out, "--resume")
    assert resumed.returncode == 0, resumed.stderr
    whole = read_stat(str(tmp_path / "whole" / "statS2.npy"))
    final = read_stat(str(out / "statS2.npy"))
    assert_continues(saved, final, whole, 12000)
    # Not bit-identical: CartPole (gymnasium's) does not say that it pickles whole, so the
    # environments restart their episodes, as documented.
    assert len(final) == len(whole)
    replay = es("-t", out / "bestgS2.zip")
    assert replay.returncode == 0 and "Average Fitness" in replay.stdout


SLIME_PPO_INI = """
[EXP]
environment = SlimeVolley-v0
algo = PPO

[ALGO]
maxmsteps = 0.006
evaleach = 1024
saveeach = 0.0005
n_steps = 256
batch_size = 64
n_epochs = 2
normalize = 1
normalize_reward = 1

[POLICY]
pepisodes = 1
maxsteps = 3000
"""


@pytest.mark.slow
def test_a_resumed_slime_volley_ppo_run_writes_the_files_of_an_uninterrupted_one(
    write_ini, es, tmp_path
):
    """Slime Volley pickles whole (``metadata["picklable"]``), so a checkpoint keeps its
    episodes in play (about 600 steps each, across rollouts of 256) and a killed run
    resumes them where they were: the same statistics and the same policy to the bit."""
    ini = write_ini(SLIME_PPO_INI)
    out = whole_and_killed(ini, es, tmp_path, records_at_the_kill=2)
    with zipfile.ZipFile(out / "checkpointS2.zip") as z:
        assert "episodes.pkl" in z.namelist()
    steps, _ = checkpoint.recorded(str(out / "checkpointS2.zip"))
    assert 0 < steps < 6000
    resumed = es("-f", ini, "-s", 2, "-o", out, "--resume")
    assert resumed.returncode == 0, resumed.stderr
    for name in ("statS2.npy", "S2.fit"):
        assert (out / name).read_bytes() == (tmp_path / "whole" / name).read_bytes(), name
    for name in ("bestgS2.zip", "bestS2.zip"):
        assert policy_parameters(out / name) == policy_parameters(tmp_path / "whole" / name)


@pytest.mark.slow
def test_a_paused_run_resumes_to_an_uninterrupted_ones_files_and_keeps_its_milestone(
    write_ini, es, tmp_path
):
    """``--pause-at`` stops at the first update past it with a checkpoint only; resumed,
    the run writes what an uninterrupted one writes (Slime Volley keeps its episodes), the
    milestone agent included: the best agent so far at the first post-evaluation past
    3,000 steps (the one at 3,072)."""
    ini = write_ini(SLIME_PPO_INI.replace("saveeach = 0.0005", "saveeach = 10\nmilestones = 0.003"))
    whole = es("-f", ini, "-o", tmp_path / "whole")
    assert whole.returncode == 0, whole.stderr
    out = tmp_path / "paused"
    paused = es("-f", ini, "-o", out, "--pause-at", "0.003")
    assert paused.returncode == 0, paused.stderr
    assert "Seed 1: paused at 3072 steps of 6000 (--resume continues it)" in paused.stdout
    assert checkpoint.recorded(str(out / "checkpointS1.zip"))[0] == 3072
    assert read_stat(str(out / "statS1.npy"))[:, 0].tolist() == [1024, 2048, 3072]
    assert not (out / "bestS1.zip").exists()  # the model at the end: not yet
    kept = policy_parameters(out / "bestgS1_at0.003M.zip")
    assert (out / "bestgS1_at0.003M_vecnormalize.pkl").exists()
    again = es("-f", ini, "-o", out, "--pause-at", "0.003", "--continue")
    assert again.returncode == 0 and "paused at 3072" in again.stdout  # nothing more to do
    resumed = es("-f", ini, "-o", out, "--resume")
    assert resumed.returncode == 0, resumed.stderr and "paused" not in resumed.stdout
    for name in ("statS1.npy", "S1.fit"):
        assert (out / name).read_bytes() == (tmp_path / "whole" / name).read_bytes(), name
    for name in ("bestgS1.zip", "bestS1.zip", "bestgS1_at0.003M.zip"):
        assert policy_parameters(out / name) == policy_parameters(tmp_path / "whole" / name)
    assert policy_parameters(out / "bestgS1_at0.003M.zip") == kept  # kept once, never replaced
    bad = es("-f", ini, "-o", tmp_path / "bad", "--pause-at", "0")
    assert bad.returncode == 2 and "--pause-at 0: millions of steps, > 0" in bad.stderr


@pytest.mark.slow
def test_a_reading_2_run_gives_the_same_files_twice_and_with_a_process_per_environment(
    es, tmp_path
):
    """Walker2D with the zoo's 16 environments (a short budget: two rollouts of 16 x 512
    steps): -w 1 twice and -w 16 (one subprocess per environment) write the same files."""
    config = load_config(
        str(Path(ES).parent.parent / "ini" / "study" / "walker2d_v0_ppo_zoo.ini"),
        {"maxmsteps": "0.016384", "evaleach": "8000", "pepisodes": "1", "maxsteps": "200"},
    )
    assert config.algo.n_envs == 16
    ini = tmp_path / "walker2d_v0_ppo_zoo.ini"
    ini.write_text(config.ini_text())
    runs = {"w1": 1, "w1_again": 1, "w16": 16}
    for name, w in runs.items():
        proc = es("-f", ini, "-w", w, "-o", tmp_path / name)
        assert proc.returncode == 0, proc.stderr
        where = "subprocesses" if w > 1 else "this process"
        assert f"environments 16 in {where}" in proc.stdout
    first = tmp_path / "w1"
    assert read_stat(str(first / "statS1.npy"))[:, 0].tolist() == [8000, 16000, 16384]
    for name in ("w1_again", "w16"):
        for f in ("statS1.npy", "S1.fit"):
            assert (tmp_path / name / f).read_bytes() == (first / f).read_bytes(), (name, f)
        for f in ("bestgS1.zip", "bestS1.zip"):
            assert policy_parameters(tmp_path / name / f) == policy_parameters(first / f)


@pytest.mark.slow
def test_a_reading_3_run_gives_the_same_files_twice_at_the_zoos_learning_rate(es, tmp_path):
    """Walker2D with PPO reading 3 (reading 2 at rl-baselines-zoo's learning rate,
    lin_2.5e-4): a short run (two rollouts of 16 x 512 steps) on the schedule of the full
    2-million-step run writes the same files twice, and its optimiser steps at that
    schedule's rate (2.5e-4 less the part of the schedule already run), not at reading 2's
    lin_0.004."""
    import torch

    config = load_config(
        str(Path(ES).parent.parent / "ini" / "study" / "walker2d_v0_ppo_zoolr.ini"),
        {
            "maxmsteps": "0.016384",
            "schedule_msteps": "2",
            "evaleach": "8000",
            "pepisodes": "1",
            "maxsteps": "200",
        },
    )
    assert (config.algo.n_envs, config.algo.learning_rate) == (16, "lin_2.5e-4")
    ini = tmp_path / "walker2d_v0_ppo_zoolr.ini"
    ini.write_text(config.ini_text())
    for name in ("first", "again"):
        proc = es("-f", ini, "-o", tmp_path / name)
        assert proc.returncode == 0, proc.stderr
    first, again = tmp_path / "first", tmp_path / "again"
    for f in ("statS1.npy", "S1.fit"):
        assert (again / f).read_bytes() == (first / f).read_bytes(), f
    for f in ("bestgS1.zip", "bestS1.zip"):
        assert policy_parameters(again / f) == policy_parameters(first / f)
    with zipfile.ZipFile(first / "bestS1.zip") as z:
        optimizer = torch.load(z.open("policy.optimizer.pth"), weights_only=False)
    (rate,) = {group["lr"] for group in optimizer["param_groups"]}
    # the last update's rate: at most 8,192 of the schedule's 2,000,000 steps were behind it
    assert 2.5e-4 * (1 - 16384 / 2e6) <= rate <= 2.5e-4


def test_kept_episodes_are_not_restored_into_environments_in_subprocesses(write_ini, tmp_path):
    """A Slime Volley checkpoint taken with its environments in the process (``-w 1``)
    keeps them; resumed with ``-w n_envs`` (subprocesses) they cannot go back, and the run
    starts fresh episodes as other environments do."""
    from evorobotpy2 import rl

    config = load_config(write_ini(SLIME_PPO_INI.replace("[ALGO]", "[ALGO]\nn_envs = 2")))
    first = rl_run(config, tmp_path)
    try:
        first.model.learn(total_timesteps=512)
        first.save_checkpoint()
    finally:
        first.close()
    with zipfile.ZipFile(tmp_path / "checkpointS1.zip") as z:
        assert "episodes.pkl" in z.namelist()
    processes = rl.EnvProcesses(subprocesses=True, count=2)
    second = rl.RLRun(config, 1, str(tmp_path), processes, None)
    try:
        second.resume()
        assert second.model._last_obs is None  # reset at the first rollout
        assert second.model.num_timesteps == 512
    finally:
        second.close()


@pytest.mark.slow
def test_td3_resumes_with_its_replay_buffer(write_ini, tmp_path):
    from evorobotpy2 import rl

    ini = write_ini(OFF_POLICY_INI.format(algo="TD3", budget=0.002, saveeach=60))
    config = load_config(ini)
    first = rl_run(config, tmp_path)
    try:
        first.model.learn(total_timesteps=1200)
        first.recorder.record(
            sample_fitness=0.0, postevaluation=0.0, bestsam=0.0, avgfit=0.0, weightsize=0.0
        )
        first.save_checkpoint()
        following = first.model.action_space.sample()
        stored = first.model.replay_buffer.size()
        observations = first.model.replay_buffer.observations[:stored].copy()
    finally:
        first.close()
    assert stored == 1200
    second = rl_run(config, tmp_path)
    try:
        second.resume()
        # The action space's generator (random actions before learning_starts) goes on
        # where it was, not where loading the model reseeded it.
        assert second.model.action_space.sample() == pytest.approx(following)
        buffer = second.model.replay_buffer
        assert buffer.size() == stored
        np.testing.assert_array_equal(buffer.observations[:stored], observations)
        assert second.model.num_timesteps == 1200
        result = second.run()
        assert result.steps >= 2000
    finally:
        second.close()
    # Another seed's checkpoint is not this run's.
    shutil.copyfile(tmp_path / "checkpointS1.zip", tmp_path / "checkpointS5.zip")
    other = rl.RLRun(config, 5, str(tmp_path), rl.EnvProcesses(False, 1), None)
    try:
        with pytest.raises(InputError, match="written for seed 1, not 5"):
            other.resume()
    finally:
        other.close()


@pytest.mark.slow
def test_analysis_handles_es_and_ppo_folders_side_by_side(
    write_ini, ppo_ini, cartpole_ini, es, run_bin, tmp_path
):
    es_ini = write_ini(cartpole_ini(0.01), name="es.ini")
    ppo_ini_path = write_ini(ppo_ini(0.006), name="ppo.ini")
    assert es("-f", es_ini, "-s", 1, "-n", 2, "-o", tmp_path / "es").returncode == 0
    assert es("-f", ppo_ini_path, "-s", 1, "-n", 2, "-o", tmp_path / "ppo").returncode == 0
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


BROKEN_ENV = '''
import gymnasium as gym
import numpy as np
from gymnasium.envs.registration import register


class Broken(gym.Env):
    """A one-dimensional walk whose physics fails after 300 steps."""

    observation_space = gym.spaces.Box(-1.0, 1.0, (2,), np.float32)
    action_space = gym.spaces.Box(-1.0, 1.0, (1,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.t = getattr(self, "t", 0)
        return np.zeros(2, np.float32), {}

    def step(self, action):
        self.t += 1
        if self.t > 300:
            raise ValueError("the simulator diverged at step 301")
        return np.zeros(2, np.float32), 0.0, False, self.t % 50 == 0, {}


register(id="Broken-v0", entry_point=Broken)
'''


@pytest.mark.slow
def test_an_error_inside_learn_keeps_its_cause_for_the_traceback(write_ini, ppo_ini, es, tmp_path):
    (tmp_path / "broken_env.py").write_text(BROKEN_ENV)
    ini = write_ini(ppo_ini(0.01).replace("CartPole-v1", "broken_env:Broken-v0"))
    env = {"PYTHONPATH": str(tmp_path)}
    plain = es("-f", ini, "-o", tmp_path / "a", env_extra=env)
    assert plain.returncode == 1 and "Traceback" not in plain.stderr
    assert "PPO training failed: the simulator diverged at step 301" in plain.stderr
    shown = es("-f", ini, "-o", tmp_path / "b", env_extra={**env, "EVOROBOTPY2_TRACEBACK": "1"})
    assert shown.returncode == 1
    assert "Traceback" in shown.stderr and "broken_env.py" in shown.stderr
    assert "direct cause of the following exception" in shown.stderr


@pytest.mark.parametrize("algo", ["PPO", pytest.param("SAC", marks=pytest.mark.slow)])
def test_a_training_leaves_nothing_outside_its_run_folder(write_ini, ppo_ini, es, tmp_path, algo):
    """stable-baselines3 makes an ``SB3-<date>`` folder in the temporary folder when no
    logger is set; a run sets one, so nothing of the run's is left there (torch's own
    compile cache, ``torchinductor_<user>``, one per user and reused, is not the run's)."""
    text = (
        ppo_ini(0.002)
        if algo == "PPO"
        else OFF_POLICY_INI.format(algo=algo, budget=0.0012, saveeach=60)
    )
    ini = write_ini(text)
    temporary = tmp_path / "tmp"
    temporary.mkdir()
    proc = es("-f", ini, "-s", 1, "-o", tmp_path / "run", env_extra={"TMPDIR": str(temporary)})
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "run" / "statS1.npy").exists()
    left = [p.name for p in temporary.iterdir() if not p.name.startswith("torchinductor_")]
    assert left == []
