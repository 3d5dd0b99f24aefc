"""Logs for watching a run live (:mod:`evorobotpy2.runlog`): progressS{seed}.csv with one row
per generation, also across a resume; TensorBoard events one scalar per generation, read
back by tensorboard's own reader; PPO's beside SB3's own scalars."""

import csv
import subprocess

import numpy as np
import pytest

from evorobotpy2 import runner
from evorobotpy2.results import read_stat


def rows(path):
    return list(csv.DictReader(open(path)))


def scalars(run_dir, tag):
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    events = EventAccumulator(str(run_dir))
    events.Reload()
    return [(e.step, e.value) for e in events.Scalars(tag)]


def test_one_progress_row_per_generation_also_after_a_resume(write_ini, cartpole_ini, es, tmp_path):
    ini = write_ini(cartpole_ini(0.02).replace("[ALGO]", "[ALGO]\nsaveeach = 0.0001"))
    out = tmp_path / "run"
    from evorobotpy2 import launch

    command = launch.command("es", ["-f", ini, "-s", 1, "-o", out])

    class Job:
        done, budget, status = False, 20000, str(out / ".statusS1")

    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, env=launch.environment())
    try:
        while runner.steps_done(Job) < 5000:
            assert proc.poll() is None
    finally:
        proc.kill()
        proc.wait()
    before = rows(out / "progressS1.csv")
    resumed = es("-f", ini, "-s", 1, "-o", out, "--resume")
    assert resumed.returncode == 0, resumed.stderr
    stat = read_stat(str(out / "statS1.npy"))
    after = rows(out / "progressS1.csv")
    assert [int(r["generation"]) for r in after] == list(range(1, len(stat) + 1))
    assert [int(r["steps"]) for r in after] == stat[:, 0].astype(int).tolist()
    np.testing.assert_array_equal([float(r["bestgfit"]) for r in after], stat[:, 2])
    # The rows up to the checkpoint are kept as they were written before the kill.
    pairs = enumerate(zip(after, before, strict=False))
    kept = next((i for i, (a, b) in pairs if a != b), min(len(after), len(before)))
    assert kept >= 1 and after[:kept] == before[:kept]
    seconds = [float(r["time"]) for r in after]
    assert seconds == sorted(seconds)


@pytest.mark.tensorboard
def test_tensorboard_events_one_scalar_per_generation(es, root, tmp_path):
    proc = es(
        "-f",
        root / "ini" / "cartpole.ini",
        "-o",
        tmp_path / "run",
        "--tensorboard",
        tmp_path / "tb",
    )
    assert proc.returncode == 0, proc.stderr
    stat = read_stat(str(tmp_path / "run" / "statS1.npy"))
    run_dir = tmp_path / "tb" / "run" / "S1"  # DIR/RUNFOLDER/S{seed}
    got = scalars(run_dir, "stat/bestgfit")
    assert [s for s, _ in got] == stat[:, 0].astype(int).tolist()
    np.testing.assert_allclose([v for _, v in got], stat[:, 2], rtol=1e-6)
    assert len(scalars(run_dir, "eval/mean_reward")) == len(stat)


def test_a_missing_tensorboard_extra_is_bad_input(es, root, tmp_path, monkeypatch):
    import importlib.util

    if importlib.util.find_spec("tensorboardX") is not None:
        from evorobotpy2 import runlog

        monkeypatch.setattr(importlib.util, "find_spec", lambda name: None)
        with pytest.raises(runlog.InputError, match=r"tensorboard extra .*pip install"):
            runlog.check_extra()
        return
    proc = es("-f", root / "ini" / "cartpole.ini", "-o", tmp_path, "--tensorboard", tmp_path / "tb")
    assert proc.returncode == 2 and "tensorboard extra" in proc.stderr


@pytest.mark.slow
@pytest.mark.rl
@pytest.mark.tensorboard
def test_ppo_writes_its_scalars_and_sb3s_into_one_run(write_ini, ppo_ini, es, tmp_path):
    ini = write_ini(ppo_ini(0.006))
    proc = es("-f", ini, "-o", tmp_path / "ppo", "--tensorboard", tmp_path / "tb")
    assert proc.returncode == 0, proc.stderr
    from tensorboard.backend.event_processing.event_accumulator import EventAccumulator

    events = EventAccumulator(str(tmp_path / "tb" / "ppo" / "S1"))
    events.Reload()
    tags = set(events.Tags()["scalars"])
    assert {"eval/mean_reward", "stat/bestgfit", "time/fps"} <= tags  # the recorder's
    assert {"rollout/ep_rew_mean", "train/loss"} <= tags  # stable-baselines3's own
    stat = read_stat(str(tmp_path / "ppo" / "statS1.npy"))
    assert [e.step for e in events.Scalars("eval/mean_reward")] == stat[:, 0].astype(int).tolist()


def test_a_resume_drops_the_rows_after_its_checkpoint_when_the_log_starts_late(tmp_path):
    """A checkpoint restored from the archive resumes in a folder whose live log starts at
    a later record (the archive keeps no live log): the rows after the checkpoint go."""
    from evorobotpy2.files import RunPaths
    from evorobotpy2.runlog import RunLog

    paths = RunPaths(str(tmp_path), 1)
    first = RunLog(paths)
    stat = (1.0, 1.0, 1.0, 1.0, 0.1)
    for generation in range(61, 66):  # this folder's part of the run began at record 61
        first.write(
            generation=generation,
            steps=generation * 100,
            stat=stat,
            postevaluation=1.0,
            steps_per_s=10.0,
        )
    first.close()
    resumed = RunLog(paths)
    resumed.resume(63, 6300)  # its checkpoint was taken after record 63
    resumed.write(generation=64, steps=6400, stat=stat, postevaluation=2.0, steps_per_s=10.0)
    resumed.close()
    got = rows(tmp_path / "progressS1.csv")
    assert [int(r["generation"]) for r in got] == [61, 62, 63, 64]
    seconds = [float(r["time"]) for r in got]
    assert seconds == sorted(seconds)  # the resumed part continues the kept part's clock
