"""The reproduction pipeline (reproduce.py, :mod:`evorobotpy2.experiments`): the whole
figure at a tiny budget, resuming, the time-left rule, the commands and SLURM scripts a
scheduler gets (each algorithm's replications with the -w its rule gives), and an
installed (not editable) package that finds its study inis."""

import csv
import dataclasses
import importlib.util
import math
import os
import re
import subprocess
import sys
import venv

import numpy as np
import pytest
from scipy.stats import mannwhitneyu

from evorobotpy2 import analysis, experiments, runner
from evorobotpy2.config import load_config
from evorobotpy2.formatting import format_duration

HAS_SB3 = importlib.util.find_spec("stable_baselines3") is not None
HAS_VIDEO = importlib.util.find_spec("imageio") is not None


@pytest.mark.slow
@pytest.mark.video
def test_smoke_pipeline_of_figure6_with_two_jobs(run_bin, tmp_path):
    out = tmp_path / "repro"
    args = ["figure6", "--smoke", "-n", "3", "-e", "2", "-o", out, "-j", "2"]
    args += ["--set", "maxmsteps=0.002"]
    proc = run_bin("reproduce.py", *args)
    assert proc.returncode == 0, proc.stderr
    assert "[6/6 done, 0 running, 0 waiting" in proc.stdout
    assert "2 running" in proc.stdout  # two replications at a time
    rows = list(csv.DictReader((out / "figure6" / "symmetrical_posteval.csv").open()))
    assert len(rows) == 2 * 3 * 2
    assert {r["condition"] for r in rows} == {"standard", "super-symmetric"}
    for name in ("symmetrical_curves.png", "symmetrical_box_fitness.png"):
        assert (out / "figure6" / name).stat().st_size > 1000
    tests = list(csv.DictReader((out / "figure6" / "symmetrical_tests_fitness.csv").open()))
    groups = analysis.per_replication(rows, "fitness")
    ref = mannwhitneyu(groups["standard"], groups["super-symmetric"], alternative="two-sided")
    assert float(tests[0]["p_value"]) == pytest.approx(ref.pvalue)
    # Each condition trained 3 replications with its own symseed, at the overridden budget,
    # and each replication's files are those of a lone es.py run with its ini and seed.
    folder = out / "slimevolley_symmetric_standard_es"
    ini = next(folder.glob("*.ini"))
    assert "symseed = 0" in ini.read_text() and "maxmsteps = 0.002" in ini.read_text()
    assert len(list(folder.glob("bestgS*.npy"))) == 3
    lone = run_bin("es.py", "-f", ini, "-s", 2, "-o", tmp_path / "lone")
    assert lone.returncode == 0, lone.stderr
    for name in ("bestgS2.npy", "statS2.npy"):
        assert (tmp_path / "lone" / name).read_bytes() == (folder / name).read_bytes()
    # Re-running skips the work done; --videos adds the typical agents' videos.
    again = run_bin("reproduce.py", *args, "--videos", "--video-size", "320x240")
    assert again.returncode == 0 and again.stdout.count("already trained") == 6
    assert "post-evaluated" not in again.stdout
    videos = out / "figure6" / "videos" / "symmetrical"
    assert len(list(videos.glob("standard_median-fitness-S*.mp4"))) == 1
    assert (videos / "standard_vs_super-symmetric.mp4").exists()


def test_an_interrupted_reproduction_resumes_its_replications(run_bin, tmp_path):
    from evorobotpy2 import experiments as ex
    from evorobotpy2 import runner

    out = tmp_path / "repro"
    request = ex.Request(
        ("figure6",),
        str(out),
        seeds=(1,),
        smoke=True,
        settings=("maxmsteps=0.003", "saveeach=0.0001"),
        only=("slimevolley_symmetric_standard_es",),
    )
    (job,) = ex.plan(request).jobs
    # A replication killed after its first generation: the next run resumes it.
    proc = subprocess.Popen(job.command(), stdout=subprocess.DEVNULL)
    while runner.steps_done(job) == 0:
        assert proc.poll() is None
    proc.kill()
    proc.wait()
    lines = []
    assert 0 < runner.steps_done(job) < job.budget  # its status file says where it stopped
    runner.run_jobs([job], 1, echo=lines.append, poll=0.05)
    log = open(job.log).read()
    assert "OpenAI-ES: seed 1" in log and job.done
    assert ex.finished(job.config, job.folder, 1)
    assert lines[-1].startswith("[1/1 done")


def test_a_protocol2_reproduction_prints_protocol2s_tests_as_the_page_computes_them(
    run_bin, root, tmp_path
):
    """reproduce.py protocol2-... prints figures 5-6's five tests (two-sided, effect size,
    Holm) on the replications it analysed, the page's computation on the same rows; not
    protocol 1's one-sided learning criterion."""
    from evorobotpy2.analysis import read_csv
    from evorobotpy2.report import protocol2
    from evorobotpy2.report.verdicts import p_value

    argv = ["protocol2-survival-lives", "--analysis-only", "--seeds", "1-3", "-o", tmp_path]
    proc = run_bin("reproduce.py", *argv)
    assert proc.returncode == 0, proc.stderr
    assert "one-sided" not in proc.stdout and "learns" not in proc.stdout
    data = root / "docs" / "data"
    rows = [
        [
            r
            for r in read_csv(str(data / f"protocol2_survival_lives_{kind}.csv"))
            if int(r["seed"]) <= 3
        ]
        for kind in ("posteval", "initial")
    ]
    tests = protocol2.tests_of(protocol2.replications_from(*rows, "survival_lives"))
    assert [t.n for t in tests] == ["3 vs 3", "3 vs 3", "3 pairs", "3 pairs", "3 pairs"]
    for t in tests:
        line = f"  {t.name} {t.what} ({t.n}): {t.effect}; p = {p_value(t.result.pvalue)} "
        assert line in proc.stdout, proc.stdout


@dataclasses.dataclass
class _Replication:
    """What the runner reads of a replication (runner.Runnable): its status file and the
    checkpoint it resumes from."""

    folder: str
    name: str = "slimevolley_ppo seed 1"
    budget: int = 10_000_000
    done: bool = False

    @property
    def status(self) -> str:
        return os.path.join(self.folder, ".statusS1")

    @property
    def checkpoint(self) -> str:
        return os.path.join(self.folder, "checkpointS1.npz")

    def checkpoint_at(self, config, steps: int) -> None:
        """A real OpenAI-ES checkpoint file taken at ``steps``."""
        from evorobotpy2.checkpoint import save_arrays

        save_arrays(self.checkpoint, config, 1, {"steps": steps, "stat": np.zeros((0, 6))})


@pytest.fixture
def cartpole(write_ini, cartpole_ini):
    return load_config(str(write_ini(cartpole_ini(0.01), "cartpole.ini")))


def test_time_left_does_not_count_steps_brought_from_elsewhere(tmp_path, cartpole):
    """A replication resumed from the archive's checkpoint (3 M steps in) writes its
    status file only once it runs: those steps are not this run's work, and the time
    left comes from the steps done here (the line said 4 minutes for 4 hours of PPO)."""
    from evorobotpy2.results import write_status

    job = _Replication(str(tmp_path))
    job.checkpoint_at(cartpole, 3_000_000)
    now = [0.0]
    progress = runner._Progress([job], clock=lambda: now[0])
    now[0] = 60.0  # a minute into the run
    write_status(job.status, 3_000_000, job.budget)
    assert "time left ?" in progress.line([job], 0, "running")  # nothing done here yet
    write_status(job.status, 3_100_000, job.budget)
    left = runner.time_left(7_000_000, 100_000, 60)
    assert f"time left {format_duration(left)}]" in progress.line([job], 0, "running")
    assert left > 3600


def test_time_left_counts_steps_trained_again_after_a_stop_between_checkpoints(tmp_path, cartpole):
    """A run stopped at 37% whose last checkpoint was at 30% resumes at 30%: the status
    file it left says 37% when this run starts, and the steps from 30% on are this run's
    work, also those below 37% (the line said 16 hours for 3 hours of OpenAI-ES, counting
    only the steps past 37%; before that, 34 hours from negative progress)."""
    from evorobotpy2.results import write_status

    job = _Replication(str(tmp_path))
    job.checkpoint_at(cartpole, 3_000_000)
    write_status(job.status, 3_700_000, job.budget)
    now = [0.0]
    progress = runner._Progress([job], clock=lambda: now[0])
    now[0] = 60.0
    write_status(job.status, 3_200_000, job.budget)  # its first generation after the resume
    left = runner.time_left(7_000_000, 200_000, 60)
    assert f"time left {format_duration(left)}]" in progress.line([job], 0, "running")
    now[0] = 120.0
    write_status(job.status, 3_800_000, job.budget)  # past where the stopped run was
    left = runner.time_left(7_000_000, 800_000, 120)
    assert f"time left {format_duration(left)}]" in progress.line([job], 0, "running")


def test_time_left_of_a_fresh_replication_counts_from_zero(tmp_path):
    """No checkpoint: the run starts from 0, whatever status file an earlier run left."""
    from evorobotpy2.results import write_status

    job = _Replication(str(tmp_path))
    write_status(job.status, 5_000_000, job.budget)  # left by a run with no checkpoint
    now = [0.0]
    progress = runner._Progress([job], clock=lambda: now[0])
    now[0] = 60.0
    write_status(job.status, 100_000, job.budget)
    left = runner.time_left(10_000_000, 100_000, 60)
    assert f"time left {format_duration(left)}]" in progress.line([job], 0, "running")


def test_a_resumed_replication_stands_at_its_checkpoint_until_its_first_record(tmp_path, cartpole):
    """Brought from the archive at 40% (no status file on this machine) or stopped at 37%
    with its checkpoint at 30% (a stale status file): the line shows where the run
    resumes, not 0% (it said 0% for the minutes of a BipedalWalkerHardcore generation) or
    the stale 37%, and the stale file counts no work done here."""
    from evorobotpy2.results import write_status

    brought = _Replication(str(tmp_path / "brought"))
    os.makedirs(brought.folder)
    brought.checkpoint_at(cartpole, 4_000_000)
    stopped = _Replication(str(tmp_path / "stopped"), name="hopper seed 1")
    os.makedirs(stopped.folder)
    stopped.checkpoint_at(cartpole, 3_000_000)
    write_status(stopped.status, 3_700_000, stopped.budget)
    now = [0.0]
    progress = runner._Progress([brought, stopped], clock=lambda: now[0])
    now[0] = 60.0
    line = progress.line([brought, stopped], 0, "running")
    assert "slimevolley_ppo seed 1 40%, hopper seed 1 30%" in line
    assert "time left ?" in line  # nothing done here yet: the stale 37% is not work
    write_status(stopped.status, 3_200_000, stopped.budget)  # its first record here
    write_status(brought.status, 4_100_000, brought.budget)
    line = progress.line([brought, stopped], 0, "running")
    assert "slimevolley_ppo seed 1 41%, hopper seed 1 32%" in line
    left = runner.time_left(6_000_000 + 7_000_000, 100_000 + 200_000, 60)
    assert f"time left {format_duration(left)}]" in line


def test_reproduce_list_and_bad_selections(run_bin, tmp_path):
    listing = run_bin("reproduce.py", "list")
    assert listing.returncode == 0
    for name in ("figure2", "figure3", "figure4", "figure5", "figure6"):
        assert f"{name}: " in listing.stdout
    assert "CPU-hours" in listing.stdout and "hopper_v5_sac" in listing.stdout
    bad = run_bin("reproduce.py", "figure3", "--only", "nope", "-o", tmp_path / "x")
    assert bad.returncode == 2 and "--only nope: not a condition of figure3" in bad.stderr
    bad = run_bin("reproduce.py", "figure9", "-o", tmp_path / "x")
    assert bad.returncode == 2 and "unknown figure figure9" in bad.stderr
    bad = run_bin("reproduce.py", "figure6", "--seeds", "3-x", "-o", tmp_path / "x")
    assert bad.returncode == 2 and "--seeds 3-x" in bad.stderr
    # Without the archive (which may hold these replications by now), nothing is trained.
    early = run_bin(
        "reproduce.py",
        "figure6",
        "--analysis-only",
        "-n",
        "1",
        "-o",
        tmp_path / "y",
        "--archive",
        "none",
    )
    assert early.returncode == 2 and "not trained yet" in early.stderr


def test_time_left_waits_for_a_measured_rate():
    assert math.isinf(runner.time_left(1000, 0, 100))  # nothing done yet
    assert math.isinf(runner.time_left(1_000_000, 500_000, 10))  # under 30 seconds
    assert math.isinf(runner.time_left(1_000_000, 1_000, 60))  # under 0.2% of the work
    assert runner.time_left(1_000_000, 250_000, 60) == pytest.approx(180)
    assert runner.time_left(1000, 1200, 60) == 0  # a last generation past the budget


def test_the_workers_rule_of_each_algorithm(write_ini, cartpole_ini, ppo_ini):
    es = load_config(str(write_ini(cartpole_ini(0.01), "es.ini")))
    ppo = load_config(str(write_ini(ppo_ini(0.01), "ppo.ini")))
    ppo4 = load_config(str(write_ini(ppo_ini(0.01).replace("[ALGO]", "[ALGO]\nn_envs = 4"))))
    rule = es.algorithm.workers_rule
    assert [rule.for_cpus(es, c) for c in (1, 4, 64)] == [1, 4, 64]
    rule = ppo.algorithm.workers_rule
    assert [rule.for_cpus(ppo, c) for c in (1, 4)] == [1, 1]
    assert [rule.for_cpus(ppo4, c) for c in (1, 2, 4, 8)] == [1, 1, 4, 4]
    rule.check(ppo4, 4)
    with pytest.raises(experiments.InputError, match=r"-w 2: .*n_envs = 1.*use -w 1"):
        rule.check(ppo, 2)
    with pytest.raises(experiments.InputError, match=r"\(-w 1\) or one process each \(-w 4\)"):
        rule.check(ppo4, 2)


def test_analysis_flags_are_forwarded_to_another_schedulers_analysis():
    request = experiments.Request(
        ("figure6",),
        "/tmp/out",
        seeds=(2, 5),
        only=("slimevolley_symmetric_standard_es",),
        settings=("maxmsteps=0.01", "POLICY.episodes=2"),
        smoke=True,
        episodes=7,
        videos=True,
        video_size="320x240",
    )
    argv = request.analysis_argv()
    assert len(experiments.ANALYSIS_FLAGS) == 8
    for flag, _ in experiments.ANALYSIS_FLAGS:
        assert flag in argv, flag
    assert argv[argv.index("--seeds") + 1] == "2,5"
    assert argv[argv.index("--set") + 1 : argv.index("--set") + 3] == [
        "maxmsteps=0.01",
        "POLICY.episodes=2",
    ]
    assert argv[argv.index("-e") + 1] == "7" and argv[argv.index("--video-size") + 1] == "320x240"
    # The archive is always said: the analysis must read and store where the tasks do.
    assert experiments.Request(("figure6",)).analysis_argv() == ["--archive", "none"]
    assert experiments.Request(("figure6",), archive="/a").analysis_argv() == ["--archive", "/a"]


def fake_sbatch(tmp_path):
    """A PATH with an sbatch that records its arguments and answers a job id; and the
    file it records to."""
    fake = tmp_path / "fakebin"
    fake.mkdir()
    calls = tmp_path / "sbatch_calls.txt"
    (fake / "sbatch").write_text(
        f'#!/bin/bash\necho "$@" >> {calls}\necho "$((RANDOM + 100));cluster"\n'
    )
    (fake / "sbatch").chmod(0o755)
    # "python" in the scripts is the environment's: here, this interpreter's.
    path = f"{fake}:{os.path.dirname(sys.executable)}:{os.environ['PATH']}"
    return dict(os.environ, PATH=path), calls


def test_print_commands_give_every_replication_and_the_analysis(run_bin, tmp_path):
    base = ["figure3", "--only", "hopper_v5", "hopper_v5_ppo", "--seeds", "1-3", "--smoke"]
    proc = run_bin("reproduce.py", *base, "-o", tmp_path / "out", "--print-commands", "-w", "4")
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    assert len(lines) == 2 * 3 + 1
    assert all(x.startswith("python -m evorobotpy2 es -f /") for x in lines[:-1])
    assert all(x.endswith("--continue") for x in lines[:-1])
    # Seed by seed across the conditions: stopped part-way, both sides have as many.
    seeds = [int(re.search(r" -s (\d+) ", x).group(1)) for x in lines[:-1]]
    assert seeds == [1, 1, 2, 2, 3, 3]
    es, ppo = lines[0:6:2], lines[1:6:2]
    assert all("/hopper_v5/" in x for x in es) and all("/hopper_v5_ppo/" in x for x in ppo)
    assert all(" -w 4 " in x for x in es)
    assert all(" -w 2 " in x for x in ppo)  # the smoke budget's n_envs = 2, in processes
    assert lines[-1].startswith("python -m evorobotpy2 reproduce figure3 -o /")
    for flag in ("--seeds 1,2,3", "--only hopper_v5 hopper_v5_ppo", "--smoke", "--analysis-only"):
        assert flag in lines[-1], flag


def test_paused_commands_carry_the_pause_and_no_analysis(run_bin, tmp_path):
    base = ["figure3", "--only", "hopper_v5", "--seeds", "1-2", "--smoke", "-o", tmp_path / "o"]
    proc = run_bin("reproduce.py", *base, "--print-commands", "--pause-at", "0.002")
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.strip().splitlines()
    assert len(lines) == 2 and all(" --pause-at 0.002 --continue" in x for x in lines)
    refused = run_bin("reproduce.py", *base, "--slurm", "--pause-at", "0.002")
    assert refused.returncode == 2 and "--pause-at with --slurm" in refused.stderr
    bad = run_bin("reproduce.py", *base, "--pause-at", "-1")
    assert bad.returncode == 2 and "--pause-at -1: millions of steps, > 0" in bad.stderr


@pytest.mark.slow
def test_slurm_arrays_per_workers_rule_and_an_rl_task_that_trains(run_bin, tmp_path):
    out = tmp_path / "repro"
    args = ["figure3", "--only", "hopper_v5", "hopper_v5_ppo", "--seeds", "1-2", "-o", out]
    args += ["--set", "maxmsteps=0.003", "-e", "2"]
    # --videos needs the video extra here already (reproduce.py checks before any work).
    videos = ["--videos", "--video-size", "320x240"] if HAS_VIDEO else []
    args += videos
    args += ["--slurm", "--partition", "short", "--time", "02:00:00", "--cpus-per-task", "4"]
    proc = run_bin("reproduce.py", *args, "--account", "lab")
    assert proc.returncode == 0, proc.stderr
    folder = out / "slurm"
    es = (folder / "figure3_train_4cpu.sbatch").read_text()
    rl = (folder / "figure3_train_1cpu.sbatch").read_text()  # PPO: n_envs = 1, so -w 1
    after = (folder / "figure3_analysis.sbatch").read_text()
    for script in (es, rl):
        assert "#SBATCH --array=0-1" in script and "#SBATCH --partition=short" in script
        assert "#SBATCH --account=lab" in script and script.count(" --continue ;;") == 2
    assert "#SBATCH --cpus-per-task=4" in es and es.count(" -w 4 ") == 2
    assert "#SBATCH --cpus-per-task=1" in rl and rl.count(" -w 1 ") == 2
    # No path of this checkout or interpreter: the environment the job activates runs it.
    for text in (es, rl, after):
        assert sys.executable not in text and "PYTHONPATH" not in text
        assert str(experiments.INI_ROOT) not in text
        assert "exec python -m evorobotpy2 " in text
    forwarded = ["--seeds 1,2", "--only hopper_v5 hopper_v5_ppo", "--set maxmsteps=0.003"]
    if videos:
        forwarded += ["--videos", "--video-size 320x240"]
    for flag in [*forwarded, "-e 2", "--analysis-only"]:
        assert flag in after, flag
    for script in [*folder.glob("*.sbatch"), *folder.glob("*.sh")]:
        assert subprocess.run(["bash", "-n", str(script)]).returncode == 0, script
    assert (folder / "logs").is_dir()  # a script submitted alone finds its log folder
    tasks = (folder / "tasks.tsv").read_text().splitlines()
    assert tasks[0] == "script\ttask\tcondition\tseed\tlog" and len(tasks) == 5
    env, calls = fake_sbatch(tmp_path)
    submitted = subprocess.run(
        ["bash", str(folder / "figure3_submit.sh")], capture_output=True, text=True, env=env
    )
    assert submitted.returncode == 0, submitted.stderr
    first, second, third = calls.read_text().splitlines()
    assert first.endswith("figure3_train_1cpu.sbatch") and second.endswith("4cpu.sbatch")
    ids = submitted.stdout.split("job(s) ")[1].split()[0].split(":")
    assert f"--dependency=afterok:{ids[0]}:{ids[1]}" in third
    assert third.endswith("analysis.sbatch")
    wrong = subprocess.run(
        ["bash", str(folder / "figure3_train_1cpu.sbatch")],
        capture_output=True,
        text=True,
        env=dict(env, SLURM_ARRAY_TASK_ID="99"),
    )
    assert wrong.returncode == 2 and "no task 99" in wrong.stderr
    if not HAS_SB3:
        pytest.skip("running the PPO task needs the rl extra: pip install -e '.[rl]'")
    task = subprocess.run(
        ["bash", str(folder / "figure3_train_1cpu.sbatch")],
        capture_output=True,
        text=True,
        env=dict(env, SLURM_ARRAY_TASK_ID="0"),
    )
    assert task.returncode == 0, task.stderr
    assert "environments 1 in this process" in task.stdout
    assert experiments.finished(
        load_config(str(next((out / "hopper_v5_ppo").glob("*.ini")))), str(out / "hopper_v5_ppo"), 1
    )


@pytest.mark.slow
@pytest.mark.rl
def test_reproduce_with_w_2_on_an_rl_condition(run_bin, tmp_path):
    out = tmp_path / "repro"
    base = ["figure3", "--only", "hopper_v5_ppo", "--seeds", "1", "-o", out, "-e", "1"]
    proc = run_bin("reproduce.py", *base, "--smoke", "-w", "2")
    assert proc.returncode == 0, proc.stderr
    log = (out / "hopper_v5_ppo" / "logS1.txt").read_text()
    assert "environments 2 in subprocesses" in log  # the smoke budget's n_envs = 2
    # The study's own n_envs = 1: -w 2 gives it -w 1, not an error.
    proc = run_bin(
        "reproduce.py",
        *base[:-4],
        "-o",
        tmp_path / "study",
        "-e",
        "1",
        "-w",
        "2",
        "--set",
        "maxmsteps=0.002",
        "evaleach=1000",
    )
    assert proc.returncode == 0, proc.stderr
    log = (tmp_path / "study" / "hopper_v5_ppo" / "logS1.txt").read_text()
    assert "environments 1 in this process" in log


@pytest.mark.slow
def running_site_packages() -> list[str]:
    """The site-packages folders of the interpreter running the suite (a venv's, a conda
    env's or the system's), where the project's dependencies are installed."""
    import sysconfig

    paths = {sysconfig.get_paths()[k] for k in ("purelib", "platlib")}
    paths |= {p for p in sys.path if p.endswith(("site-packages", "dist-packages"))}
    return sorted(p for p in paths if os.path.isdir(p))


@pytest.mark.slow
def test_an_installed_wheel_finds_its_inis_from_an_empty_folder(root, tmp_path):
    """pip install . (not editable) into a fresh environment, then reproduce.py list, a smoke
    figure, and a shipped ini copied out and trained, from an empty folder: the inis come
    with the package. The fresh environment sees the running interpreter's dependencies
    through a path file naming its site-packages (wherever the suite runs: a venv made
    inside a venv is based on the base interpreter, which may have none of them); none of
    their path files run there, so the checkout's editable install stays out of it."""
    env_dir = tmp_path / "venv"
    venv.create(env_dir, with_pip=True)
    # The environment a user's shell gives it: nothing on PYTHONPATH (a checkout there
    # would be imported instead of the wheel).
    clean = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    python = str(env_dir / "bin" / "python")
    site = subprocess.run(
        [python, "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
        capture_output=True,
        text=True,
        env=clean,
    ).stdout.strip()
    with open(os.path.join(site, "suite_dependencies.pth"), "w") as fh:
        fh.write("".join(p + "\n" for p in running_site_packages()))
    install = subprocess.run(
        [python, "-m", "pip", "install", "-q", "--no-deps", str(root)],
        capture_output=True,
        text=True,
        env=clean,
    )
    assert install.returncode == 0, install.stderr
    empty = tmp_path / "empty"
    empty.mkdir()
    where = subprocess.run(
        [python, "-c", "import evorobotpy2; print(evorobotpy2.__file__)"],
        cwd=empty,
        capture_output=True,
        text=True,
        env=clean,
    )
    assert where.stdout.startswith(str(env_dir)), where.stdout + where.stderr  # not the checkout
    reproduce = str(env_dir / "bin" / "reproduce.py")
    listing = subprocess.run(
        [python, reproduce, "list"], cwd=empty, capture_output=True, text=True, env=clean
    )
    assert listing.returncode == 0 and "figure2: " in listing.stdout, listing.stderr
    smoke = subprocess.run(
        [
            python,
            reproduce,
            "figure2",
            "--smoke",
            "-n",
            "1",
            "-j",
            "2",
            "-e",
            "1",
            "--only",
            "hopper_v5",
            "hopper_noise2",
        ],
        cwd=empty,
        capture_output=True,
        text=True,
        env=clean,
    )
    assert smoke.returncode == 0, smoke.stderr
    assert (empty / "reproduce" / "figure2" / "hopper_tests_fitness.csv").exists()
    assert "[2/2 done" in smoke.stdout
    assert "archive" not in smoke.stdout  # an installed package has no docs/runs
    # The shipped inis, from anywhere: listed, copied out, trained; a missing one says how.
    es = str(env_dir / "bin" / "es.py")
    ini = [python, "-m", "evorobotpy2", "ini"]
    listed = subprocess.run(ini, cwd=empty, capture_output=True, text=True, env=clean)
    assert "study/hopper_v5.ini" in listed.stdout, listed.stderr
    missing = subprocess.run(
        [python, es, "-f", "hopper.ini"], cwd=empty, capture_output=True, text=True, env=clean
    )
    assert missing.returncode == 2
    assert "python -m evorobotpy2 ini hopper.ini . copies it there" in missing.stderr
    nothere = subprocess.run(
        [python, es, "-f", "nothere.ini"], cwd=empty, capture_output=True, text=True, env=clean
    )
    assert nothere.returncode == 2 and "python -m evorobotpy2 ini lists" in nothere.stderr
    copied = subprocess.run(
        [*ini, "hopper.ini", "."], cwd=empty, capture_output=True, text=True, env=clean
    )
    assert copied.returncode == 0 and (empty / "hopper.ini").exists(), copied.stderr
    train = subprocess.Popen(
        [python, es, "-f", "hopper.ini", "-s", "1"],
        cwd=empty,
        stdout=subprocess.PIPE,
        text=True,
        env=clean,
    )
    try:
        # evorobotpy2's start-up lines (the policy, the network), the algorithm's, the first
        # generation's
        first = [train.stdout.readline() for _ in range(4)]
    finally:
        train.kill()
        train.wait()
    assert first[0].startswith("Policy: episodes 1 postevaluation episodes 3"), first
    assert first[1].startswith("Network 15->50->3 feedforward"), first
    assert first[2].startswith("OpenAI-ES: seed 1 environment HopperBulletEnv-v5"), first
    assert first[3].startswith("Seed 1 (") and " gen 1 " in first[3], first


def test_a_readings_reproduction_prints_the_pages_two_sided_tests_first(run_bin, root, tmp_path):
    """reproduce.py figure6-survival judges learning as the results page does: per
    replication, best agents against their initial networks, two-sided signed-rank; the
    sweep's own criterion (pooled games, one-sided) only after it, named as protocol 1's."""
    from evorobotpy2 import stats
    from evorobotpy2.analysis import read_csv
    from evorobotpy2.report.verdicts import p_value

    argv = ["figure6-survival", "--analysis-only", "--seeds", "1-3", "-o", tmp_path]
    proc = run_bin("reproduce.py", *argv)
    assert proc.returncode == 0, proc.stderr
    lines = [x for x in proc.stdout.splitlines() if x.startswith("learning, ")]
    assert len(lines) == 2 and all("two-sided signed-rank" in x for x in lines)
    rows = read_csv(str(root / "docs" / "data" / "readings_survival_lives_learning.csv"))
    mine = [r for r in rows if r["condition"] == "standard"]
    t = stats.signed_rank(
        [float(r["best_score"]) for r in mine], [float(r["initial_score"]) for r in mine]
    )
    assert f"signed-rank p = {p_value(t.pvalue)} (3 pairs" in lines[0]
    assert "learns" not in proc.stdout
    first_criterion = proc.stdout.index("protocol 1's criterion as committed")
    assert first_criterion > proc.stdout.index(lines[0])
