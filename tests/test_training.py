"""OpenAI-ES runs end to end: learning, symseed, determinism, files, replay."""

import re

import numpy as np
import pytest

from conftest import CARTPOLE_INI, ROOT, run_es
from evorobotpy2.config import load_config
from evorobotpy2.envs import make_env
from evorobotpy2.results import STAT_COLUMNS, read_stat
from evorobotpy2.training import EvolutionRun, training_tasks


def initial_observations(task):
    """The initial observation of each episode of a task, as run_task resets them."""
    env = make_env("Pendulum-v1")
    try:
        return [env.reset(seed=task.seed if k == 0 else None)[0] for k in range(task.episodes)]
    finally:
        env.close()


@pytest.mark.parametrize("symseed", [1, 0])
def test_symseed_decides_who_shares_environment_conditions(symseed):
    tasks = training_tasks(run_seed=1, generation=3, popsize=8, episodes=2, symseed=symseed)
    assert [t.individual for t in tasks] == list(range(8))
    obs = [initial_observations(t) for t in tasks]
    for pair in range(4):
        plus, minus = obs[2 * pair], obs[2 * pair + 1]
        same = all(np.array_equal(a, b) for a, b in zip(plus, minus, strict=True))
        assert same == (symseed == 1)
    # Different pairs (and the episodes of one individual) always differ.
    firsts = [o[0].tobytes() for o in obs[::2]] + [o[1].tobytes() for o in obs[::2]]
    assert len(set(firsts)) == len(firsts)
    # Another generation meets other conditions.
    later = training_tasks(run_seed=1, generation=4, popsize=8, episodes=2, symseed=symseed)
    assert later[0].seed != tasks[0].seed


def test_openai_es_learns_cartpole(write_ini, tmp_path):
    ini = write_ini(CARTPOLE_INI.format(budget=0.06, symseed=1))
    proc = run_es("-f", ini, "-s", 1, "-o", tmp_path / "out")
    assert proc.returncode == 0, proc.stderr
    lines = [x for x in proc.stdout.splitlines() if x.startswith("Seed 1 (")]
    assert len(lines) > 5
    assert "bestgfit" in lines[-1] and "steps/s" in lines[-1] and "left" in lines[-1]
    stat = read_stat(str(tmp_path / "out" / "statS1.npy"))
    assert stat.shape[1] == len(STAT_COLUMNS)
    assert stat[0, 2] < 100  # a random network balances for a few dozen steps at most
    assert stat[-1, 2] >= 450  # the best post-evaluated agent balances (almost) to the limit
    assert stat[-1, 0] >= 60000 and np.all(np.diff(stat[:, 0]) > 0)
    assert np.all(np.diff(stat[:, 2]) >= 0)  # best-so-far never decreases
    fit = (tmp_path / "out" / "S1.fit").read_text()
    assert fit.startswith("Seed 1 (") and "bestgfit" in fit and "paramsize" in fit


def test_same_seed_same_files_other_seed_other_files(write_ini, tmp_path):
    ini = write_ini(CARTPOLE_INI.format(budget=0.01, symseed=0))
    for out, seed in (("a", 3), ("b", 3), ("c", 4)):
        assert run_es("-f", ini, "-s", seed, "-o", tmp_path / out).returncode == 0
    for name in ("bestS3.npy", "bestgS3.npy", "statS3.npy", "S3.fit"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    a = read_stat(str(tmp_path / "a" / "statS3.npy"))
    c = read_stat(str(tmp_path / "c" / "statS4.npy"))
    assert not np.array_equal(a[:, 1:], c[: len(a), 1:])


def test_replications_use_consecutive_seeds(write_ini, tmp_path):
    ini = write_ini(CARTPOLE_INI.format(budget=0.003, symseed=1))
    proc = run_es("-f", ini, "-s", 5, "-n", 2, "-o", tmp_path)
    assert proc.returncode == 0, proc.stderr
    for seed in (5, 6):
        assert (tmp_path / f"bestgS{seed}.npy").exists()
        assert (tmp_path / f"S{seed}.fit").exists()


def test_genotype_files_hold_the_normalisation_vector(write_ini, tmp_path):
    ini = write_ini(CARTPOLE_INI.format(budget=0.01, symseed=1))
    run = EvolutionRun(load_config(ini), seed=2, outdir=str(tmp_path))
    run.run()
    best = np.load(tmp_path / "bestgS2.npy")
    assert best.size == run.policy.nparams + 2 * 4
    stds = best[-4:]
    assert np.all(stds > 0) and not np.all(stds == 1.0)  # normalisation data was collected


def test_replay_round_trip(write_ini, tmp_path):
    ini = write_ini(CARTPOLE_INI.format(budget=0.06, symseed=1))
    assert run_es("-f", ini, "-s", 1, "-o", tmp_path).returncode == 0
    proc = run_es("-f", ini, "-s", 1, "-t", tmp_path / "bestgS1.npy")
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    trials = [x for x in lines if x.startswith("Trial ")]
    assert len(trials) == 3  # pepisodes
    assert lines[-1].startswith("Average Fitness ")
    fits = [float(x.split()[3]) for x in trials]
    average = float(lines[-1].split()[2])
    assert average == pytest.approx(np.mean(fits), abs=1e-3)
    assert average >= 200  # a random network: about 20
    # evorobotpy2's -p -g spelling gives the same replay.
    again = run_es("-f", ini, "-s", 1, "-p", "-g", tmp_path / "bestgS1.npy")
    assert again.stdout == proc.stdout


def test_replay_of_a_genotype_that_does_not_fit(write_ini, tmp_path):
    ini = write_ini(CARTPOLE_INI.format(budget=0.01, symseed=1))
    np.save(tmp_path / "wrong.npy", np.zeros(17))
    proc = run_es("-f", ini, "-t", tmp_path / "wrong.npy")
    assert proc.returncode == 2
    assert "holds 17 values" in proc.stderr and "needs 80" in proc.stderr
    assert "Traceback" not in proc.stderr
    missing = run_es("-f", ini, "-t", tmp_path / "absent.npy")
    assert missing.returncode == 2 and "not found" in missing.stderr


def test_render_without_display_exits_1(write_ini, tmp_path, monkeypatch):
    ini = write_ini(CARTPOLE_INI.format(budget=0.01, symseed=1))
    np.save(tmp_path / "g.npy", np.zeros(80))
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("WAYLAND_DISPLAY", raising=False)
    proc = run_es("-f", ini, "-t", tmp_path / "g.npy", "--render")
    assert proc.returncode == 1
    assert "display" in proc.stderr and "Traceback" not in proc.stderr


SHIPPED = sorted(p for p in (ROOT / "ini").glob("*.ini"))


@pytest.mark.parametrize("ini", SHIPPED, ids=lambda p: p.stem)
def test_shipped_ini_files_train(ini, tmp_path):
    """Every ini in ini/ loads and trains (one or two small generations) and replays."""
    text = ini.read_text()
    for key, value in (
        ("maxmsteps", "0.001"),
        ("sampleSize", "2"),
        ("maxsteps", "300"),
        ("pepisodes", "2"),
    ):
        text = re.sub(rf"(?im)^{key}\s*=.*$", f"{key} = {value}", text)
    text = re.sub(r"(?im)^episodes\s*=\s*(\d+)", lambda m: f"episodes = {min(int(m[1]), 2)}", text)
    short = tmp_path / ini.name
    short.write_text(text)
    proc = run_es("-f", short, "-s", 1, "-o", tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "bestgS1.npy").exists() and (tmp_path / "statS1.npy").exists()
    replay = run_es("-f", short, "-s", 1, "-t", tmp_path / "bestgS1.npy")
    assert replay.returncode == 0, replay.stderr
    assert "Average Fitness" in replay.stdout
