"""The cluster path on a real SLURM (the single-node one `.ci/slurm.sh start` runs): a
figure's arrays and the analysis that waits for them, an RL array, tasks cancelled halfway
and resubmitted as a user would after a node failure, and a failing task that keeps the
analysis from running and that reproduce.py then names with its log.

Skipped, saying why, where no SLURM answers (no sbatch, or no controller)."""

import re
import shutil
import subprocess
import time

import numpy as np
import pytest

from evorobotpy2.config import load_config
from evorobotpy2.results import read_stat, read_status


def slurm_answers() -> str:
    """Why SLURM cannot be used here ("" when it can)."""
    if shutil.which("sbatch") is None:
        return "no sbatch (a real SLURM: bash .ci/slurm.sh start, as root on Debian)"
    proc = subprocess.run(["sinfo", "-h", "-o", "%T"], capture_output=True, text=True)
    if proc.returncode != 0 or not re.search(r"idle|mixed|allocated", proc.stdout):
        return f"SLURM does not answer (sinfo: {proc.stderr.strip() or proc.stdout.strip()})"
    return ""


pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(bool(slurm_answers()), reason=slurm_answers() or "SLURM is up"),
]


def job_states(job_id: str) -> list[str]:
    """The state of each task of a job (one for a plain job), while SLURM remembers it."""
    proc = subprocess.run(["scontrol", "-o", "show", "job", job_id], capture_output=True, text=True)
    return re.findall(r"JobState=(\S+)", proc.stdout)


def job_reason(job_id: str) -> str:
    proc = subprocess.run(["scontrol", "-o", "show", "job", job_id], capture_output=True, text=True)
    found = re.search(r"Reason=(\S+)", proc.stdout)
    return found.group(1) if found else ""


DONE = {"COMPLETED", "FAILED", "CANCELLED", "TIMEOUT", "NODE_FAIL", "OUT_OF_MEMORY", "PREEMPTED"}


def wait(job_ids, timeout=420, until=DONE):
    """Wait until every task of the jobs is in one of the ``until`` states; their states."""
    start = time.monotonic()
    while True:
        states = {j: job_states(j) for j in job_ids}
        if all(s and all(x in until for x in s) for s in states.values()):
            return states
        assert time.monotonic() - start < timeout, f"SLURM jobs still {states}"
        time.sleep(1)


def submitted_ids(stdout):
    found = re.search(r"job\(s\) (\S+) and the analysis as job (\d+)", stdout)
    return found.group(1).split(":"), found.group(2)


def sbatch(*args):
    proc = subprocess.run(["sbatch", "--parsable", *map(str, args)], capture_output=True, text=True)
    assert proc.returncode == 0, proc.stderr
    return proc.stdout.strip().split(";")[0]


def scripts(run_bin, out, *args):
    proc = run_bin("reproduce.py", *args, "-o", out, "--slurm", "--partition", "cpu")
    assert proc.returncode == 0, proc.stderr
    return out / "slurm"


def test_a_figure_runs_as_arrays_then_its_analysis(run_bin, tmp_path):
    out = tmp_path / "runs"
    args = ["figure2", "--smoke", "--seeds", "1-2", "-e", "1"]
    args += ["--only", "hopper_v5", "hopper_noise2"]
    folder = scripts(run_bin, out, *args)
    submit = subprocess.run(["bash", folder / "figure2_submit.sh"], capture_output=True, text=True)
    assert submit.returncode == 0, submit.stderr
    arrays, analysis = submitted_ids(submit.stdout)
    states = wait([*arrays, analysis])
    assert all(s == ["COMPLETED"] * len(s) for s in states.values()), states
    assert len(states[arrays[0]]) == 4  # one task per replication
    for name in ("hopper_curves.png", "hopper_box_fitness.png", "hopper_tests_fitness.csv"):
        assert (out / "figure2" / name).stat().st_size > 0, name
    log = next((folder / "logs").glob("analysis_*.out")).read_text()
    assert "post-evaluated 2/2: hopper_noise2 seed 2" in log


@pytest.mark.rl
def test_an_rl_condition_runs_as_its_own_array(run_bin, tmp_path):
    out = tmp_path / "runs"
    args = ["figure3", "--smoke", "--seeds", "1-2", "-e", "1", "--only", "hopper_v5_ppo"]
    folder = scripts(run_bin, out, *args)
    submit = subprocess.run(["bash", folder / "figure3_submit.sh"], capture_output=True, text=True)
    assert submit.returncode == 0, submit.stderr
    arrays, analysis = submitted_ids(submit.stdout)
    states = wait([*arrays, analysis])
    assert all(s == ["COMPLETED"] * len(s) for s in states.values()), states
    assert (out / "figure3" / "hopper_box_distance.png").exists()
    for seed in (1, 2):
        assert (out / "hopper_v5_ppo" / f"bestgS{seed}.zip").exists()


def cancel_halfway_and_resubmit(run_bin, es, tmp_path, figure, condition, budget):
    """A one-replication array of ``condition`` saving every generation or rollout,
    cancelled once it has done a third of its ``budget`` (as a node failure would stop it),
    then resubmitted as a user would after the failure; also the same replication run
    alone and uninterrupted. Returns (its run folder, the uninterrupted run's folder, the
    scripts' folder)."""
    out = tmp_path / "runs"
    settings = ["--set", f"maxmsteps={budget / 1e6}", "saveeach=0.0001"]
    folder = scripts(
        run_bin, out, figure, "--smoke", "--seeds", "1", "--only", condition, *settings
    )
    script = folder / f"{figure}_train_1cpu.sbatch"
    run = out / condition
    job = sbatch(script)
    start = time.monotonic()
    while True:
        status = read_status(str(run / ".statusS1"))
        if status and status[0] >= budget / 3:
            break
        assert time.monotonic() - start < 300, "the task never got a third of the way"
        assert job_states(job) in (["PENDING"], ["RUNNING"]), job_states(job)
        time.sleep(0.2)
    subprocess.run(["scancel", job], check=True)
    wait([job])
    status = read_status(str(run / ".statusS1"))
    assert status is not None and status[0] < budget  # stopped before the end
    assert list(run.glob("checkpointS1.*"))
    again = sbatch("--array=0", script)  # the task that died, resubmitted
    assert wait([again]) == {again: ["COMPLETED"]}
    lone = es("-f", next(run.glob("*.ini")), "-s", 1, "-o", tmp_path / "lone")
    assert lone.returncode == 0, lone.stderr
    logs = sorted((folder / "logs").glob("train_1cpu_*_0.out"))
    assert len(logs) == 2  # the cancelled task's log and the resumed one's
    return run, tmp_path / "lone", folder


def test_tasks_cancelled_halfway_resume_from_their_checkpoints(run_bin, es, tmp_path):
    run, lone, _ = cancel_halfway_and_resubmit(run_bin, es, tmp_path, "figure2", "hopper_v5", 30000)
    # The same files as an uninterrupted run, bit for bit.
    for name in ("bestgS1.npy", "bestS1.npy", "statS1.npy"):
        assert (run / name).read_bytes() == (lone / name).read_bytes(), name


@pytest.mark.rl
def test_a_ppo_task_cancelled_halfway_resumes_from_its_checkpoint(run_bin, es, tmp_path):
    run, lone, _ = cancel_halfway_and_resubmit(
        run_bin, es, tmp_path, "figure3", "hopper_v5_ppo", 20000
    )
    # A resumed RL run is a faithful continuation (its environments restart their
    # episodes), not a bit-identical one: the same records at the same steps, the budget
    # spent, the same files.
    resumed = read_stat(str(run / "statS1.npy"))
    uninterrupted = read_stat(str(lone / "statS1.npy"))
    np.testing.assert_array_equal(resumed[:, 0], uninterrupted[:, 0])
    config = load_config(str(next(run.glob("*.ini"))))
    assert resumed[-1, 0] >= config.maxsteps_budget
    names = {p.name for p in lone.iterdir()} - {"hopper_v5_ppo.ini"}
    assert names <= {p.name for p in run.iterdir()}


def test_a_failing_task_keeps_the_analysis_from_running_and_is_named(run_bin, tmp_path):
    out = tmp_path / "runs"
    args = ["figure2", "--smoke", "--seeds", "1", "-e", "1", "--only", "hopper_v5", "hopper_noise1"]
    folder = scripts(run_bin, out, *args)
    # A condition's ini broken after the scripts were written (a typo made on the cluster).
    ini = next((out / "hopper_noise1").glob("*.ini"))
    good = ini.read_text()
    ini.write_text(good.replace("HopperBulletEnv-v5", "HopperBulletEnv-v99"))
    submit = subprocess.run(["bash", folder / "figure2_submit.sh"], capture_output=True, text=True)
    assert submit.returncode == 0, submit.stderr
    arrays, analysis = submitted_ids(submit.stdout)
    states = wait(arrays)
    assert sorted(states[arrays[0]]) == ["COMPLETED", "FAILED"]
    # The analysis never runs: its dependency can no longer be satisfied.
    start = time.monotonic()
    while job_reason(analysis) != "DependencyNeverSatisfied":
        assert job_states(analysis) == ["PENDING"], job_states(analysis)
        assert time.monotonic() - start < 60
        time.sleep(1)
    subprocess.run(["scancel", analysis], check=True)
    assert not (out / "figure2").exists()
    # The typo fixed, reproduce.py says which task failed, why, and where its log is.
    ini.write_text(good)
    report = run_bin("reproduce.py", *args, "-o", out, "--analysis-only")
    assert report.returncode == 2
    message = report.stderr
    assert "1 replication(s) are not trained yet (hopper_noise1 seed 1); 1 failed" in message
    assert "SLURM task 1 of " + str(folder / "figure2_train_1cpu.sbatch") in message
    log = next((folder / "logs").glob("train_1cpu_*_1.out"))
    assert f"log {log}" in message and "HopperBulletEnv-v99" in message
