"""Real MPI processes: the same files at any worker count, checkpoints that survive SIGKILL,
a dead worker that stops the run cleanly, non-finite environments."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from evorobotpy2.config import load_config
from evorobotpy2.errors import CheckpointError
from evorobotpy2.evolution import EvolutionRun
from evorobotpy2.mpi import find_mpiexec
from evorobotpy2.policies import make_policy

pytestmark = pytest.mark.mpi
ES = str(Path(__file__).resolve().parent.parent / "bin" / "es.py")

FILES = ("bestS{s}.npy", "bestgS{s}.npy", "statS{s}.npy", "S{s}.fit")


def same_files(a, b, seed):
    for name in FILES:
        name = name.format(s=seed)
        assert (a / name).read_bytes() == (b / name).read_bytes(), name


def test_one_two_and_three_workers_write_identical_files(write_ini, cartpole_ini, es, tmp_path):
    ini = write_ini(cartpole_ini(0.02))
    for w in (1, 2, 3):
        proc = es("-f", ini, "-s", 2, "-w", w, "-o", tmp_path / f"w{w}")
        assert proc.returncode == 0, proc.stderr
        assert f"workers {w}" in proc.stdout
    same_files(tmp_path / "w1", tmp_path / "w2", 2)
    same_files(tmp_path / "w1", tmp_path / "w3", 2)


SLIME_INI = """
[EXP]
environment = SlimeVolleySymmetric-v0
env_kwargs = pairing={pairing}

[ALGO]
maxmsteps = 0.012
sampleSize = 4
symseed = 1

[POLICY]
episodes = {episodes}
pepisodes = 2
maxsteps = 400
nhiddens = 8
bias = 1
out_type = 3
winit = 1
normalize = 1
clip = 1
"""


@pytest.mark.parametrize("pairing,episodes", [("serves", 1), ("episodes", 2)])
def test_slime_volley_pairs_do_not_depend_on_the_worker_count(
    write_ini, es, tmp_path, pairing, episodes
):
    ini = write_ini(SLIME_INI.format(pairing=pairing, episodes=episodes))
    for w in (1, 2, 3):
        proc = es("-f", ini, "-s", 3, "-w", w, "-o", tmp_path / f"w{w}")
        assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "w1" / "statS3.npy").stat().st_size > 6 * 8 * 2  # a few generations
    same_files(tmp_path / "w1", tmp_path / "w2", 3)
    same_files(tmp_path / "w1", tmp_path / "w3", 3)


@pytest.mark.slow
def test_locomotor_runs_do_not_depend_on_the_processes_nor_on_a_resume(es, tmp_path, root):
    """pybullet keeps some solver state across resets: tasks start with fresh resets, so
    that which process ran what before does not matter (docs/parallel.md)."""
    config = load_config(root / "ini" / "hopper.ini", {"maxmsteps": "0.03", "saveeach": "60"})
    ini = tmp_path / "hopper.ini"
    ini.write_text(config.ini_text())
    for w in (1, 2):
        proc = es("-f", ini, "-s", 3, "-w", w, "-o", tmp_path / f"w{w}")
        assert proc.returncode == 0, proc.stderr
    same_files(tmp_path / "w1", tmp_path / "w2", 3)
    # The same run stopped after 8 generations and resumed in a new process (a new
    # environment) writes the same files.
    part = EvolutionRun(load_config(ini), 3, str(tmp_path / "resumed"))
    for _ in range(8):
        part.generation()
    part.flush()
    part.save()
    part.save_checkpoint()
    part.policy.close()
    proc = es("-f", ini, "-s", 3, "-o", tmp_path / "resumed", "--resume")
    assert proc.returncode == 0, proc.stderr
    same_files(tmp_path / "w1", tmp_path / "resumed", 3)


def test_mpiexec_started_by_hand_uses_all_ranks(write_ini, cartpole_ini, tmp_path):
    ini = write_ini(cartpole_ini(0.005, symseed=0))
    mpiexec = find_mpiexec()  # beside the interpreter, as es.py -w finds it
    proc = subprocess.run(
        [mpiexec, "-n", "2", sys.executable, ES, "-f", str(ini), "-s", "1", "-o", str(tmp_path)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert proc.returncode == 0, proc.stderr
    assert "workers 2" in proc.stdout
    assert proc.stdout.count("OpenAI-ES: seed 1") == 1  # one root prints


def wait_for_checkpoint(path, proc, generation, timeout=120):
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if os.path.exists(path):
            try:
                with np.load(path) as data:
                    if int(data["generation"]) >= generation:
                        return
            except (OSError, ValueError, KeyError):
                pass  # being replaced right now
        assert proc.poll() is None, "the run ended before it could be killed"
        time.sleep(0.05)
    raise AssertionError("no checkpoint appeared")


@pytest.mark.slow
def test_sigkill_then_resume_gives_the_uninterrupted_files(write_ini, cartpole_ini, es, tmp_path):
    ini = write_ini(cartpole_ini(0.25).replace("[ALGO]", "[ALGO]\nsaveeach = 0.002"))
    assert es("-f", ini, "-s", 4, "-o", tmp_path / "whole").returncode == 0
    out = tmp_path / "killed"
    proc = subprocess.Popen(
        [sys.executable, ES, "-f", str(ini), "-s", "4", "-o", str(out)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        wait_for_checkpoint(out / "checkpointS4.npz", proc, generation=5)
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    finally:
        if proc.poll() is None:
            proc.kill()
    with np.load(out / "checkpointS4.npz") as data:
        killed_at = int(data["generation"])
    final = np.load(tmp_path / "whole" / "statS4.npy").size // 6
    assert 5 <= killed_at < final
    resumed = es("-f", ini, "-s", 4, "-o", out, "--resume")
    assert resumed.returncode == 0, resumed.stderr
    first_gen = int(resumed.stdout.split(" gen ")[1].split()[0])
    assert first_gen == killed_at + 1
    same_files(tmp_path / "whole", out, 4)


def test_a_dead_worker_stops_the_run_with_a_resumable_checkpoint(write_ini, cartpole_ini, tmp_path):
    ini = write_ini(cartpole_ini(2.0).replace("[ALGO]", "[ALGO]\nsaveeach = 0.002"))
    proc = subprocess.Popen(
        [sys.executable, ES, "-f", str(ini), "-s", "1", "-w", "2", "-o", str(tmp_path)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        wait_for_checkpoint(tmp_path / "checkpointS1.npz", proc, generation=3)
        worker = find_rank(1)
        os.kill(worker, signal.SIGKILL)
        _, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 1
    assert "--resume" in stderr and "Traceback" not in stderr.split("es.py: failed")[-1]
    with np.load(tmp_path / "checkpointS1.npz") as data:
        assert int(data["generation"]) >= 3


def find_rank(rank):
    """The pid of this test's MPI process of the given rank."""
    for _ in range(100):
        for pid in os.listdir("/proc"):
            if not pid.isdigit():
                continue
            try:
                with open(f"/proc/{pid}/environ", "rb") as fh:
                    env = fh.read().split(b"\0")
            except OSError:
                continue
            if b"EVOROBOTPY2_MPI_RELAUNCHED=1" in env and f"PMI_RANK={rank}".encode() in env:
                return int(pid)
        time.sleep(0.05)
    raise AssertionError(f"no MPI rank {rank} found")


def test_resume_refuses_a_changed_ini(write_ini, cartpole_ini, es, tmp_path):
    ini = write_ini(cartpole_ini(0.005))
    runs = tmp_path / "runs"
    assert es("-f", ini, "-s", 1, "-o", runs).returncode == 0
    changed = write_ini(cartpole_ini(0.01).replace("nhiddens = 10", "nhiddens = 12"), "new.ini")
    proc = es("-f", changed, "-s", 1, "-o", runs, "--resume")
    assert proc.returncode == 2
    # the error names what differs, in the new ini and in the one the runs were trained with
    assert "holds the runs of another configuration: test.ini there" in proc.stderr
    assert "nhiddens: 12 in" in proc.stderr
    assert "new.ini, 10 in test.ini)" in proc.stderr
    # The checkpoint itself says what differs.
    run = EvolutionRun(load_config(changed), seed=1, outdir=str(runs))
    with pytest.raises(CheckpointError, match=r"\[POLICY\] nhiddens: 10 in the checkpoint, 12"):
        run.resume()
    # A longer budget alone is allowed: the run continues (and the ini copy follows).
    longer = write_ini(cartpole_ini(0.01), name="longer.ini")
    proc = es("-f", longer, "-s", 1, "-o", runs, "--resume")
    assert proc.returncode == 0, proc.stderr
    assert [p.name for p in runs.glob("*.ini")] == ["test.ini"]
    assert "maxmsteps = 0.01" in (runs / "test.ini").read_text()
    missing = es("-f", longer, "-s", 9, "-o", runs, "--resume")
    assert missing.returncode == 2 and "no checkpoint" in missing.stderr


class SometimesNaN(gym.Env):
    """CartPole-like toy whose observations turn NaN after a few steps for odd seeds."""

    observation_space = gym.spaces.Box(-1, 1, (2,), np.float32)
    action_space = gym.spaces.Box(-1, 1, (1,), np.float32)

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        self.bad = seed is not None and seed % 2 == 1
        self.t = 0
        return np.zeros(2, np.float32), {}

    def step(self, action):
        self.t += 1
        obs = np.full(2, np.nan if (self.bad and self.t > 3) else 0.1, np.float32)
        return obs, 1.0 + float(action[0]), self.t >= 20, False, {}


def test_non_finite_observations_get_the_lowest_fitness(write_ini):
    ini = write_ini(
        "[EXP]\nenvironment = CartPole-v1\n[ALGO]\nmaxmsteps = 0.002\nsampleSize = 4\n"
        "[POLICY]\nnhiddens = 3\npepisodes = 1\n"
    )
    config = load_config(ini)
    lines = []
    policy = make_policy(config, env=SometimesNaN())
    run = EvolutionRun(config, seed=1, outdir=str(ini.parent), policy=policy, progress=lines.append)
    run.generation()
    run.flush()  # the generation's post-evaluation, left for the next phase otherwise
    nonfinite = run.recorder.nonfinite
    assert nonfinite > 0
    assert lines[-1].endswith(f"nonfinite {nonfinite}")
    assert np.isfinite(run.es.center).all()
    assert np.isfinite(run.recorder.stat[4])  # the generation's average fitness
