"""OpenAI-ES runs end to end: learning, symseed, determinism, files, replay."""

import os
import re
from pathlib import Path

import numpy as np
import pytest

from evorobotpy2.config import load_config
from evorobotpy2.envs import make_env
from evorobotpy2.evolution import EvolutionRun, training_tasks
from evorobotpy2.results import STAT_COLUMNS, read_stat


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


@pytest.mark.slow
def test_openai_es_learns_cartpole(cartpole_run):
    run, _, proc = cartpole_run
    lines = [x for x in proc.stdout.splitlines() if x.startswith("Seed 1 (")]
    assert len(lines) > 5
    assert re.match(
        r"Seed 1 \(\d+\.\d%\) gen \d+ msteps \d+ bestfit \S+ bestgfit \S+ bestsam \S+ avg \S+ "
        r"weightsize \S+ steps/s \d+ left \S+$",
        lines[-1],
    )
    stat = read_stat(str(run / "statS1.npy"))
    assert stat.shape[1] == len(STAT_COLUMNS)
    assert stat[0, 2] < 100  # a random network balances for a few dozen steps at most
    assert stat[-1, 2] >= 450  # the best post-evaluated agent balances (almost) to the limit
    assert stat[-1, 0] >= 60000 and np.all(np.diff(stat[:, 0]) > 0)
    assert np.all(np.diff(stat[:, 2]) >= 0)  # best-so-far never decreases
    fit = (run / "S1.fit").read_text()
    assert fit.startswith("Seed 1 (") and "bestgfit" in fit and "paramsize" in fit
    # Files written atomically get the permissions of a plain open (the umask's), so that a
    # collaborator on a shared cluster can read them: not the temporary file's 0600.
    mask = os.umask(0)
    os.umask(mask)
    for name in ("statS1.npy", "bestgS1.npy", "S1.fit", "checkpointS1.npz", "cartpole.ini"):
        assert (run / name).stat().st_mode & 0o777 == 0o666 & ~mask, name


def test_same_seed_same_files_other_seed_other_files(write_ini, cartpole_ini, es, tmp_path):
    ini = write_ini(cartpole_ini(0.01, symseed=0))
    for out, seed in (("a", 3), ("b", 3), ("c", 4)):
        assert es("-f", ini, "-s", seed, "-o", tmp_path / out).returncode == 0
    for name in ("bestS3.npy", "bestgS3.npy", "statS3.npy", "S3.fit"):
        assert (tmp_path / "a" / name).read_bytes() == (tmp_path / "b" / name).read_bytes()
    a = read_stat(str(tmp_path / "a" / "statS3.npy"))
    c = read_stat(str(tmp_path / "c" / "statS4.npy"))
    assert not np.array_equal(a[:, 1:], c[: len(a), 1:])


def test_replications_use_consecutive_seeds(write_ini, cartpole_ini, es, tmp_path):
    ini = write_ini(cartpole_ini(0.003))
    proc = es("-f", ini, "-s", 5, "-n", 2, "-o", tmp_path / "runs")
    assert proc.returncode == 0, proc.stderr
    assert [int(s) for s in re.findall(r"^OpenAI-ES: seed (\d+)", proc.stdout, re.M)] == [5, 6]
    stats = [read_stat(str(tmp_path / "runs" / f"statS{seed}.npy")) for seed in (5, 6)]
    assert not np.array_equal(stats[0][0, 1:], stats[1][0, 1:])  # two different runs
    assert (tmp_path / "runs" / "test.ini").read_text() == ini.read_text()  # the ini copy


def test_two_runs_of_one_replication_never_write_at_once(write_ini, cartpole_ini, es, tmp_path):
    from evorobotpy2.files import FolderLock

    ini = write_ini(cartpole_ini(0.003))
    with FolderLock(str(tmp_path / "runs"), "S1", "seed 1"):
        busy = es("-f", ini, "-s", 1, "-o", tmp_path / "runs")
        other_seed = es("-f", ini, "-s", 2, "-o", tmp_path / "runs")
    assert busy.returncode == 2 and "being written by another process" in busy.stderr
    assert other_seed.returncode == 0, other_seed.stderr
    assert es("-f", ini, "-s", 1, "-o", tmp_path / "runs").returncode == 0  # released


def test_genotype_files_hold_the_normalisation_vector(write_ini, cartpole_ini, tmp_path):
    ini = write_ini(cartpole_ini(0.01))
    run = EvolutionRun(load_config(ini), seed=2, outdir=str(tmp_path))
    run.run()
    best = np.load(tmp_path / "bestgS2.npy")
    assert best.size == run.policy.nparams + 2 * 4
    stds = best[-4:]
    assert np.all(stds > 0) and not np.all(stds == 1.0)  # normalisation data was collected


@pytest.mark.slow
def test_replay_round_trip(cartpole_run, es):
    run, ini, _ = cartpole_run
    proc = es("-f", ini, "-s", 1, "-t", run / "bestgS1.npy")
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
    again = es("-f", ini, "-s", 1, "-p", "-g", run / "bestgS1.npy")
    assert again.stdout == proc.stdout
    # --set applies to a replay as to a run: one episode, the first of the three.
    one = es("-f", ini, "-s", 1, "-t", run / "bestgS1.npy", "--set", "pepisodes=1")
    assert one.returncode == 0, one.stderr
    assert [x for x in one.stdout.splitlines() if x.startswith("Trial ")] == trials[:1]
    wrong = es("-f", ini, "-t", run / "bestgS1.npy", "--set", "pepisodes=x")
    assert wrong.returncode == 2 and "pepisodes" in wrong.stderr


@pytest.mark.slow
def test_replay_without_f_uses_the_ini_beside_the_genotype(cartpole_run, es, tmp_path):
    run, ini, _ = cartpole_run
    with_f = es("-f", ini, "-s", 2, "-t", run / "bestgS1.npy")
    alone = es("-s", 2, "-t", "bestgS1.npy", cwd=run)
    assert alone.returncode == 0, alone.stderr
    first, rest = alone.stdout.split("\n", 1)
    assert first == "using ./cartpole.ini" and rest == with_f.stdout
    pg = es("-s", 2, "-p", "-g", run / "bestgS1.npy")
    assert pg.stdout.splitlines()[1:] == with_f.stdout.splitlines()
    # No ini beside the file, or two of them: a clear error naming them.
    lonely = tmp_path / "lonely"
    lonely.mkdir()
    (lonely / "bestgS1.npy").write_bytes((run / "bestgS1.npy").read_bytes())
    proc = es("-t", lonely / "bestgS1.npy")
    assert proc.returncode == 2 and "no .ini file in" in proc.stderr
    (lonely / "a.ini").write_text(ini.read_text())
    (lonely / "b.ini").write_text(ini.read_text())
    proc = es("-t", lonely / "bestgS1.npy")
    assert proc.returncode == 2 and "2 .ini files" in proc.stderr and "a.ini, b.ini" in proc.stderr


def test_replay_of_a_genotype_that_does_not_fit(write_ini, cartpole_ini, es, tmp_path):
    ini = write_ini(cartpole_ini(0.01))
    np.save(tmp_path / "wrong.npy", np.zeros(17))
    proc = es("-f", ini, "-t", tmp_path / "wrong.npy")
    assert proc.returncode == 2
    assert "holds 17 values" in proc.stderr and "needs 80" in proc.stderr
    assert "Traceback" not in proc.stderr
    missing = es("-f", ini, "-t", tmp_path / "absent.npy")
    assert missing.returncode == 2 and "absent.npy: no such file" in missing.stderr


def test_render_without_display_exits_1(write_ini, cartpole_ini, es, tmp_path):
    ini = write_ini(cartpole_ini(0.01))
    np.save(tmp_path / "g.npy", np.zeros(80))
    proc = es("-f", ini, "-t", tmp_path / "g.npy", "--render")
    assert proc.returncode == 1
    assert "display" in proc.stderr and "Traceback" not in proc.stderr


SHIPPED = sorted((Path(__file__).resolve().parent.parent / "ini").glob("*.ini"))


@pytest.mark.parametrize("ini", SHIPPED, ids=lambda p: p.stem)
def test_shipped_ini_files_train(ini, es, tmp_path):
    """Every ini in ini/ loads and trains (one or two small generations) and replays."""
    short = tmp_path / ini.name
    config = load_config(ini, optional={"maxmsteps": "0.001", "sampleSize": "2"})
    config = load_config(
        ini,
        optional={
            "maxmsteps": "0.001",
            "sampleSize": "2",
            "maxsteps": "300",
            "pepisodes": "2",
            "episodes": str(min(config.policy.episodes, 2)),
        },
    )
    short.write_text(config.ini_text())
    proc = es("-f", short, "-s", 1, "-o", tmp_path / "run")
    assert proc.returncode == 0, proc.stderr
    assert read_stat(str(tmp_path / "run" / "statS1.npy"))[-1, 0] >= 1000
    replay = es("-f", short, "-s", 1, "-t", tmp_path / "run" / "bestgS1.npy")
    assert replay.returncode == 0, replay.stderr
    assert replay.stdout.count("Trial ") == 2 and "Average Fitness" in replay.stdout


def test_set_overrides_a_key_for_one_run_and_the_folder_keeps_the_resolved_ini(
    write_ini, cartpole_ini, es, tmp_path
):
    """es.py --set runs an ini for a short budget without editing it; the run folder's ini
    is the one that ran (so that replays and resumes read it)."""
    ini = write_ini(cartpole_ini(5.0))  # a 5 M-step budget, cut to 5,000 steps below
    proc = es("-f", ini, "-s", 1, "-o", tmp_path / "out", "--set", "maxmsteps=0.005")
    assert proc.returncode == 0, proc.stderr
    (kept,) = (tmp_path / "out").glob("*.ini")
    assert "--set maxmsteps=0.005" in kept.read_text().splitlines()[0]
    from evorobotpy2.config import load_config
    from evorobotpy2.results import read_stat

    assert load_config(str(kept)).algo.maxmsteps == 0.005
    assert 5000 <= read_stat(str(tmp_path / "out" / "statS1.npy"))[-1, 0] < 10000
    assert "maxmsteps = 5.0" in ini.read_text()  # the ini itself is untouched
    bad = es("-f", ini, "--set", "bogus=1", "-o", tmp_path / "x")
    assert bad.returncode == 2 and "bogus = 1: no section" in bad.stderr


def test_an_old_gym_id_runs_as_its_gymnasium_successor_and_says_so(write_ini, es, tmp_path):
    ini = write_ini(
        "[EXP]\nenvironment = Pendulum-v0\n\n[ALGO]\nmaxmsteps = 0.002\nsampleSize = 2\n\n"
        "[POLICY]\nnhiddens = 4\nmaxsteps = 100\nout_type = 3\n"
    )
    proc = es("-f", ini, "-s", 1, "-o", tmp_path / "out")
    assert proc.returncode == 0, proc.stderr
    assert "environment Pendulum-v0: gym's id" in proc.stderr
    assert "running its successor Pendulum-v1" in proc.stderr
