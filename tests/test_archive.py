"""The study's archive (:mod:`evorobotpy2.archive`): a reproduction stores each replication
as it finishes, a later one trains nothing and draws from it, a stored replication is whole
or not held, other settings are refused, the audit finds a changed digit, and the agents in
it replay, post-evaluate and load like a run folder's.

The figure here is a tiny CartPole one, added to the registry for the test: the pipeline
is the real one (real es.py processes, real files)."""

import contextlib
import csv
import json
import os
import shutil
import signal
import subprocess
import sys

import numpy as np
import pytest

from evorobotpy2 import archive as ar
from evorobotpy2 import experiments as ex
from evorobotpy2 import figures
from evorobotpy2.checkpoint import recorded
from evorobotpy2.errors import InputError

TINY = figures.Experiment(
    "tiny",
    "a CartPole figure for the tests",
    {
        "pole": (
            figures.Condition("cartpole", "cartpole.ini", "CartPole", (("maxmsteps", "0.003"),)),
        )
    },
    column="fitness",
    replications=2,
    episodes=3,
)


@pytest.fixture
def tiny(monkeypatch):
    monkeypatch.setitem(figures.EXPERIMENTS, "tiny", TINY)
    # The episodes stored with a replication: those of every figure that shows it.
    assert ex.stored_episodes("cartpole") == ((3,), ())
    return TINY


@pytest.fixture(scope="module")
def archived(tmp_path_factory):
    """A reproduction of the tiny figure into an archive: (archive root, work folder, the
    lines it printed)."""
    mp = pytest.MonkeyPatch()
    mp.setitem(figures.EXPERIMENTS, "tiny", TINY)
    base = tmp_path_factory.mktemp("archived")
    lines = []
    request = ex.Request(("tiny",), str(base / "work"), archive=str(base / "archive"))
    ex.reproduce(ex.plan(request), parallel=1, echo=lines.append)
    mp.undo()
    return base / "archive", base / "work", lines


def test_each_replication_is_stored_as_it_finishes(archived):
    root, work, lines = archived
    folder = root / "cartpole"
    # Stored before the next replication started: a reproduction stopped halfway keeps it.
    assert lines.index("archived cartpole seed 1 in " + str(folder)) < next(
        i for i, line in enumerate(lines) if "started cartpole seed 2" in line
    )
    names = {p.name for p in folder.iterdir()} - {".archive.lock"}
    per_seed = {f"{p}{s}.npy" for p in ("bestgS", "bestS", "initS", "statS") for s in (1, 2)}
    per_seed |= {"S1.fit", "S2.fit", "provenanceS1.json", "provenanceS2.json"}
    assert names == per_seed | {"cartpole.ini", "posteval_e3.csv"}
    # Where and how fast: the run's own log gives the throughput, git the code's commit.
    made = json.loads((folder / "provenanceS2.json").read_text())
    progress = list(csv.DictReader((work / "cartpole" / "progressS2.csv").open()))
    span = float(progress[-1]["time"]) - float(progress[0]["time"])
    trained = int(progress[-1]["steps"]) - int(progress[0]["steps"])
    assert made["training"]["steps_per_second"] == pytest.approx(trained / span, rel=1e-3)
    assert made["training"]["to_steps"] == int(progress[-1]["steps"])
    head = subprocess.run(["git", "rev-parse", "HEAD"], capture_output=True, text=True)
    assert made["code"].startswith(head.stdout.strip() or "unknown")
    assert made["machine"]["cores"] == os.cpu_count() and "numpy" in made["packages"]
    # The ini as it ran, the files as the run wrote them, no checkpoints or logs.
    assert (folder / "cartpole.ini").read_bytes() == (
        work / "cartpole" / "cartpole.ini"
    ).read_bytes()
    for name in ("bestgS1.npy", "statS2.npy", "S1.fit"):
        assert (folder / name).read_bytes() == (work / "cartpole" / name).read_bytes()
    rows = list(csv.DictReader((folder / "posteval_e3.csv").open()))
    assert [(r["seed"], r["episode"]) for r in rows] == [
        (str(s), str(k)) for s in (1, 2) for k in range(3)
    ]


def test_the_plan_counts_what_the_archive_holds_and_the_cpu_hours_left(archived, tiny):
    """What reproduce.py list says of a figure: the replications the archive holds, and the
    CPU-hours of the others (here seed 3, not trained)."""
    root, _, _ = archived
    the_plan = ex.plan(ex.Request(("tiny",), seeds=(1, 2, 3)), write=False)
    held, left = the_plan.archived(ar.Archive(str(root)))
    (third,) = [j for j in the_plan.jobs if j.seed == 3]
    assert held == 2
    assert left == pytest.approx(third.budget / figures.steps_per_second(third.config) / 3600)


def test_a_later_reproduction_trains_nothing_and_draws_from_the_archive(archived, tiny, tmp_path):
    root, _, _ = archived
    lines = []
    request = ex.Request(("tiny",), str(tmp_path / "work"), archive=str(root))
    the_plan = ex.plan(request)
    assert all(j.done for j in the_plan.jobs) and not the_plan.left()
    assert the_plan.folders["cartpole"] == str(root / "cartpole")
    reports = ex.reproduce(the_plan, parallel=1, echo=lines.append)
    assert sum("already trained" in line for line in lines) == 2
    assert not any("post-evaluated" in line or "started" in line for line in lines)
    assert not list((tmp_path / "work" / "cartpole").glob("statS*"))
    assert (tmp_path / "work" / "tiny" / "pole_box_fitness.png").stat().st_size > 1000
    assert reports[("tiny", "pole")].comparison.summary[0]["n"] == 2


def test_a_replication_whose_store_was_interrupted_is_stored_again(archived, tiny, tmp_path):
    root, work, _ = archived
    copy = tmp_path / "archive"
    copy.mkdir()
    (copy / "cartpole").mkdir()
    for p in (root / "cartpole").iterdir():
        if p.name != "statS2.npy":  # statS comes last: stopped just before it
            (copy / "cartpole" / p.name).write_bytes(p.read_bytes())
    request = ex.Request(("tiny",), str(work), archive=str(copy))
    the_plan = ex.plan(request)
    assert [j.archived for j in the_plan.jobs] == [True, False]
    assert the_plan.jobs[1].done  # its run folder still holds it: not trained again
    assert ex.store_finished(the_plan, echo=lambda _: None) == 1
    for p in (root / "cartpole").glob("*S2*"):
        assert (copy / "cartpole" / p.name).read_bytes() == p.read_bytes()


def test_other_settings_are_refused_and_smoke_runs_leave_the_archive_alone(
    archived, tiny, tmp_path
):
    root, _, _ = archived
    copy = tmp_path / "archive"
    (copy / "cartpole").mkdir(parents=True)
    text = (root / "cartpole" / "cartpole.ini").read_text()
    (copy / "cartpole" / "cartpole.ini").write_text(
        text.replace("stepsize = 0.05", "stepsize = 0.02")
    )
    request = ex.Request(("tiny",), str(tmp_path / "work"), archive=str(copy))
    with pytest.raises(InputError, match=r"holds replications of other settings.*stepsize"):
        ex.plan(request)
    smoke = ex.Request(("tiny",), str(tmp_path / "smoke"), smoke=True, archive=str(copy))
    the_plan = ex.plan(smoke)
    assert all(j.archive is None for j in the_plan.jobs)
    assert the_plan.folders["cartpole"] == str(tmp_path / "smoke" / "cartpole")
    assert "not used for cartpole" in the_plan.notes[-1]
    assert ex.Request(("tiny",), archive="").analysis_argv()[-2:] == ["--archive", "none"]


def test_the_audit_replays_every_agent_and_finds_a_changed_digit(archived, run_bin, tmp_path):
    root, _, _ = archived
    ok = _report(run_bin, "--verify", root)
    assert ok.returncode == 0, ok.stderr
    assert "verified 2/2: cartpole seed 2: reproduces" in ok.stdout
    assert "0 mismatch(es)" in ok.stdout
    copy = tmp_path / "archive"
    (copy / "cartpole").mkdir(parents=True)
    for p in (root / "cartpole").iterdir():
        (copy / "cartpole" / p.name).write_bytes(p.read_bytes())
    posteval = copy / "cartpole" / "posteval_e3.csv"
    rows = list(csv.DictReader(posteval.open()))
    was = rows[4]["fitness"]
    rows[4]["fitness"] = str(float(was) + 1)
    with posteval.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    (copy / "cartpole" / "S1.fit").unlink()
    bad = _report(run_bin, "--verify", copy)
    assert bad.returncode == 1
    assert f"posteval_e3.csv episode 1 fitness: archived {rows[4]['fitness']}, replayed {was}" in (
        bad.stdout
    )
    assert "seed 1: S1.fit missing" in bad.stdout
    assert "2 mismatch(es)" in bad.stdout
    # two workers: the same lines, in the same order
    two = _report(run_bin, "--verify", copy, "-w", 2)

    def said(proc):
        return [line for line in proc.stdout.splitlines() if not line.startswith("pybullet")]

    assert two.returncode == 1 and said(two) == said(bad)
    one = _report(run_bin, "--verify", copy, "--sample", 1)
    assert one.stdout.count("verified ") == 1
    empty = _report(run_bin, "--verify", tmp_path / "nothere")
    assert empty.returncode == 2 and "no such folder" in empty.stderr
    # --conditions: those folders alone (the changed one left out here, so no mismatch)
    (copy / "other").mkdir()
    for p in (root / "cartpole").iterdir():
        (copy / "other" / p.name).write_bytes(p.read_bytes())
    only = _report(run_bin, "--verify", copy, "--conditions", "other")
    assert only.returncode == 0, only.stdout + only.stderr
    assert "verified 2/2: other seed 2: reproduces" in only.stdout
    assert "cartpole" not in only.stdout
    unknown = _report(run_bin, "--verify", copy, "--conditions", "other", "nothere")
    assert unknown.returncode == 2 and "--conditions nothere: no such condition" in unknown.stderr


def _report(run_bin, *args):
    return subprocess.run(
        [sys.executable, "-m", "evorobotpy2.report", *map(str, args)],
        capture_output=True,
        text=True,
        timeout=300,
    )


def test_archived_agents_replay_post_evaluate_and_load_like_a_run_folders(
    archived, es, run_bin, tmp_path
):
    import evorobotpy2 as er

    root, _, _ = archived
    folder = root / "cartpole"
    replay = es("-t", folder / "bestgS2.npy")
    assert replay.returncode == 0, replay.stderr
    assert f"using {folder / 'cartpole.ini'}" in replay.stdout
    assert "Average Fitness" in replay.stdout
    out = tmp_path / "posteval.csv"
    post = run_bin("postevaluate.py", folder, "-e", 3, "-o", out)
    assert post.returncode == 0, post.stderr
    # The same rows as the archive's, computed again from its agents.
    assert out.read_text() == (folder / "posteval_e3.csv").read_text()
    agent = er.load_agent(folder / "bestgS1.npy")
    try:
        first = list(csv.DictReader((folder / "posteval_e3.csv").open()))[0]
        from evorobotpy2.rollout import analysis_seed

        assert str(agent.episode(analysis_seed(1, 0)).reward) == first["fitness"]
    finally:
        agent.close()


def test_the_archive_table_weighs_each_condition(archived):
    from evorobotpy2.report.page import archive_table

    root, _, _ = archived
    sizes = ar.weight(str(root))
    n, size = sizes["cartpole"]
    assert n == 2 and size == sum(
        p.stat().st_size for p in (root / "cartpole").iterdir() if p.is_file()
    )
    table = archive_table(str(root))
    assert table.splitlines()[2].startswith("cartpole | 2 | ")
    assert table.splitlines()[-1].startswith("all | 2 | ")


def test_the_repository_archive_is_whole(root):
    """docs/runs holds finished replications only: each one's files, no working files."""
    archive = root / "docs" / "runs"
    for name in ar.conditions(str(archive)):
        folder = archive / name
        junk = [
            p.name
            for p in folder.iterdir()
            if p.name.startswith(("checkpoint", "log", ".status"))
            or (p.suffix == ".txt" and p.name != ar.LEFT_OUT)
        ]
        assert not junk, f"{folder}: working files {junk}"
        config = ar.load_config(ar.Archive(str(archive)).ini(name))
        seeds = ar.Archive(str(archive)).seeds(name)
        for seed in seeds:
            assert ar._whole(ar.Archive(str(archive)), config, name, seed) == [], (name, seed)
        # A folder may hold only unfinished replications' checkpoints (unfinished/) so far.
        assert not seeds or list(folder.glob("posteval_e*.csv")), f"{folder}: no rows"


@pytest.mark.video
def test_video_py_films_an_archive_folders_typical_agent(archived, run_bin, tmp_path):
    root, _, _ = archived
    before = sorted(p.name for p in (root / "cartpole").iterdir())
    proc = run_bin(
        "video.py",
        root / "cartpole",
        "--metric",
        "fitness",
        "--post-episodes",
        3,
        "--video-size",
        "160x120",
        "-o",
        tmp_path / "videos",
    )
    assert proc.returncode == 0, proc.stderr
    # The archived rows choose the median replication: nothing is post-evaluated again.
    assert "post-evaluated" not in proc.stdout
    (video,) = (tmp_path / "videos").glob("cartpole_median-fitness-S*.mp4")
    assert video.stat().st_size > 1000
    assert sorted(p.name for p in (root / "cartpole").iterdir()) == before


def test_the_archives_agents_example_runs_as_written(root, tmp_path):
    """docs/runs/README.md's "Using the agents" Python block, on the repository's archive."""
    import re

    section = (root / "docs" / "runs" / "README.md").read_text().split("## Using the agents", 1)[1]
    (code,) = re.findall(r"```python\n(.*?)```", section.split("\n## ", 1)[0], re.S)
    if not (root / "docs" / "runs" / "hopper_v5" / "bestgS3.npy").exists():
        pytest.skip("the archive holds no hopper_v5 seed 3 yet")
    rows = list(csv.DictReader((root / "docs/runs/hopper_v5/posteval_e5.csv").open()))
    first = next(r for r in rows if r["seed"] == "3" and r["episode"] == "0")
    proc = subprocess.run(
        [sys.executable, "-c", code], cwd=root, capture_output=True, text=True, timeout=300
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.split()[-1] == first["distance"]


def test_an_unfinished_replication_resumes_on_another_machine_from_the_archive(
    monkeypatch, es, tmp_path
):
    """The checkpoint kept in the archive while a replication trains lets a run elsewhere
    (another work folder) resume it, to the files an uninterrupted run writes."""
    from evorobotpy2 import runner

    settings = (("maxmsteps", "0.02"), ("saveeach", "0.0001"))
    long = figures.Experiment(
        "tinylong",
        "a longer CartPole figure",
        {"pole": (figures.Condition("cartpole", "cartpole.ini", "CartPole", settings),)},
        column="fitness",
        replications=1,
        episodes=3,
    )
    monkeypatch.setitem(figures.EXPERIMENTS, "tinylong", long)
    root = tmp_path / "archive"
    request = ex.Request(("tinylong",), str(tmp_path / "machine1"), archive=str(root))
    (job,) = ex.plan(request).jobs
    proc = subprocess.Popen(job.command(), stdout=subprocess.DEVNULL)
    try:
        while runner.steps_done(job) < 2000:
            assert proc.poll() is None
        assert job.keep_unfinished()
    finally:
        proc.kill()
        proc.wait()
    kept = root / "cartpole" / "unfinished" / "S1"
    assert sorted(p.name for p in kept.iterdir()) == ["bestgS1.npy", "checkpointS1.npz"]
    assert not job.archived
    # reproduce.py list: none held, and what is left is the steps the checkpoint has not done.
    held, left = ex.plan(request, write=False).archived(ar.Archive(str(root)))
    steps, _ = ar.Archive(str(root)).progress("cartpole", 1)
    assert held == 0 and 0 < steps < job.budget
    full = job.budget / figures.steps_per_second(job.config) / 3600
    assert left == pytest.approx(full * (job.budget - steps) / job.budget)
    _report_the_unfinished_replication(monkeypatch, root, tmp_path)
    # Another machine: a fresh work folder; the plan puts the checkpoint there, it resumes.
    elsewhere = ex.Request(("tinylong",), str(tmp_path / "machine2"), archive=str(root))
    the_plan = ex.plan(elsewhere)
    assert (tmp_path / "machine2" / "cartpole" / "checkpointS1.npz").exists()
    lines = []
    ex.reproduce(the_plan, echo=lines.append)
    log = (tmp_path / "machine2" / "cartpole" / "logS1.txt").read_text()
    assert " gen 1 " not in log and " gen " in log  # it went on from the kept generation
    assert the_plan.jobs[0].archived and not (root / "cartpole" / "unfinished").exists()
    lone = es("-f", the_plan.jobs[0].ini, "-s", 1, "-o", tmp_path / "lone")
    assert lone.returncode == 0, lone.stderr
    for name in ("bestgS1.npy", "statS1.npy"):
        assert (root / "cartpole" / name).read_bytes() == (tmp_path / "lone" / name).read_bytes()


def _report_the_unfinished_replication(monkeypatch, root, tmp_path):
    """What a page says of a replication still training: the steps its kept checkpoint
    reached, its curve so far, its best agent so far post-evaluated (once, kept beside it,
    audited like a finished one's rows, and never restored into a work folder)."""
    from evorobotpy2.report import collect, datasets, tables
    from evorobotpy2.report.verdicts import number

    archive = ar.Archive(str(root))
    assert archive.unfinished_seeds("cartpole") == [1]
    steps, stat = archive.progress("cartpole", 1)
    assert 0 < steps < 20000 and stat[-1, 0] == steps
    rows = archive.evaluate_unfinished("cartpole", 1, 3)
    assert [int(r["episode"]) for r in rows] == [0, 1, 2]
    kept = root / "cartpole" / "unfinished" / "S1" / "posteval_e3.csv"
    assert archive.evaluate_unfinished("cartpole", 1, 3) == rows  # read back, not redone
    pole = {"pole": datasets.Dataset(3, (("CartPole", "cartpole"),))}
    monkeypatch.setattr(collect, "DATASETS", pole)
    monkeypatch.setattr(tables, "DATASETS", pole)
    page = tmp_path / "page"
    written = collect.collect([str(root)], str(page / "data"), figures=str(page / "figures"))
    assert {p.rsplit("/", 1)[-1] for p in written} >= {
        "pole_unfinished.csv",
        "pole_unfinished_curves.png",
        "training.csv",
    }
    table = tables.unfinished(str(page / "data"), "pole")
    mean = sum(float(r["fitness"]) for r in rows) / 3
    assert f"{steps:,} of 20,000 steps" in table and number(mean) in table
    assert "figures/pole_unfinished_curves.png" in table
    assert ar.verify(str(root), echo=lambda _: None) == []
    # A dataset of other seeds (protocol 1's sweep takes seeds 1-3 of a condition that
    # protocol 2 trains to 10) does not show this replication as its own.
    others = {"pole": datasets.Dataset(3, (("CartPole", "cartpole"),), seeds=(2, 3))}
    monkeypatch.setattr(collect, "DATASETS", others)
    written = collect.collect([str(root)], str(tmp_path / "other" / "data"))
    assert not any(p.endswith("pole_unfinished.csv") for p in written)
    text = kept.read_text()
    kept.write_text(text.replace(rows[0]["fitness"], rows[0]["fitness"] + "1", 1))
    (problem,) = ar.verify(str(root), echo=lambda _: None)
    assert "posteval_e3.csv episode 0 fitness" in problem.what
    kept.write_text(text)


def test_a_new_best_agent_so_far_drops_the_rows_of_the_one_before(
    write_ini, cartpole_ini, tmp_path
):
    """The rows beside an unfinished replication's agent are that agent's: keeping a
    checkpoint with the same best agent keeps them, with a new one drops them."""
    from evorobotpy2.config import load_config

    config = load_config(str(write_ini(cartpole_ini(0.01), "cartpole.ini")))
    run = tmp_path / "run"
    run.mkdir()
    paths = config.run_paths(str(run), 1)
    archive = ar.Archive(str(tmp_path / "archive"))
    here = tmp_path / "archive" / "cartpole" / "unfinished" / "S1"
    for checkpoint, agent, rows_left in ((b"c1", b"a1", True), (b"c2", b"a1", True)):
        open(paths.checkpoint, "wb").write(checkpoint)
        open(paths.bestg, "wb").write(agent)
        assert archive.keep_unfinished(config, "cartpole", str(run), 1)
        if checkpoint == b"c1":
            (here / "posteval_e3.csv").write_text("rows of a1\n")
        assert (here / "posteval_e3.csv").exists() == rows_left
    open(paths.checkpoint, "wb").write(b"c3")
    open(paths.bestg, "wb").write(b"a2")
    assert archive.keep_unfinished(config, "cartpole", str(run), 1)
    assert not (here / "posteval_e3.csv").exists()
    assert (here / "bestgS1.npy").read_bytes() == b"a2"
    # Restored elsewhere: the agent and the checkpoint, never rows of an agent so far.
    (here / "posteval_e3.csv").write_text("rows of a2\n")
    other = tmp_path / "other"
    assert archive.restore_unfinished(config, "cartpole", str(other), 1)
    assert sorted(p.name for p in other.iterdir()) == ["bestgS1.npy", "checkpointS1.npz"]


def test_a_checkpoint_before_any_step_is_not_kept(write_ini, cartpole_ini, tmp_path):
    """A run that has just started (its checkpoint at 0 steps, no agent yet) has nothing
    to carry: the archive keeps nothing for it (the page showed "0 of 10,000,000 steps,
    none yet" rows); once it has steps or an agent, its checkpoint is kept."""
    from evorobotpy2.checkpoint import save_arrays
    from evorobotpy2.config import load_config

    config = load_config(str(write_ini(cartpole_ini(0.01), "cartpole.ini")))
    run = tmp_path / "run"
    run.mkdir()
    paths = config.run_paths(str(run), 1)
    archive = ar.Archive(str(tmp_path / "archive"))
    fresh = {"steps": np.array(0), "stat": np.zeros((0, 6))}
    save_arrays(paths.checkpoint, config, 1, fresh)
    assert not archive.keep_unfinished(config, "cartpole", str(run), 1)
    assert archive.unfinished_seeds("cartpole") == []
    save_arrays(paths.checkpoint, config, 1, {**fresh, "steps": np.array(4000)})
    assert archive.keep_unfinished(config, "cartpole", str(run), 1)
    assert archive.unfinished_seeds("cartpole") == [1]


@pytest.mark.slow
@pytest.mark.rl
def test_an_rl_replication_is_archived_with_its_model_and_audited(monkeypatch, tmp_path):
    """PPO's files in the archive: the models (with their normalisation) beside the rows,
    no initial network; the audit replays the archived model to the archived rows."""
    settings = (
        ("maxmsteps", "0.003"),
        ("n_steps", "256"),
        ("batch_size", "64"),
        ("evaleach", "1000"),
        ("maxsteps", "200"),
        ("net_arch", "16,16"),
    )
    ppo = figures.Experiment(
        "tinyppo",
        "a PPO figure for the tests",
        {"hopper": (figures.Condition("ppo", "study/hopper_v5_ppo.ini", "PPO", settings),)},
        column="distance",
        replications=1,
        episodes=2,
    )
    monkeypatch.setitem(figures.EXPERIMENTS, "tinyppo", ppo)
    root = tmp_path / "archive"
    request = ex.Request(("tinyppo",), str(tmp_path / "work"), archive=str(root))
    ex.reproduce(ex.plan(request), echo=lambda _: None)
    names = sorted(p.name for p in (root / "ppo").iterdir() if p.name != ".archive.lock")
    assert names == [
        "S1.fit",
        "bestS1.zip",
        "bestS1_vecnormalize.pkl",
        "bestgS1.zip",
        "bestgS1_vecnormalize.pkl",
        "posteval_e2.csv",
        "ppo.ini",
        "provenanceS1.json",
        "statS1.npy",
    ]
    assert ar.verify(str(root), echo=lambda _: None) == []


SLIME_PPO_SETTINGS = (
    ("maxmsteps", "0.006"),
    ("n_steps", "256"),
    ("batch_size", "64"),
    ("n_epochs", "2"),
    ("evaleach", "1024"),
    ("net_arch", "16,16"),
    ("milestones", "0.003"),
)


@pytest.mark.slow
def test_a_paused_reproduction_keeps_its_milestone_agent_and_continues_to_the_budget(
    monkeypatch, tmp_path
):
    """reproduce --pause-at: each replication stops there, its checkpoint and agents kept
    in the archive (the milestone agent too, post-evaluated once and audited); run again
    without it, the replications go on to their budget, are stored with the milestone's
    rows, and write what an uninterrupted reproduction writes."""
    slime = figures.Experiment(
        "tinyslime",
        "a Slime Volley PPO figure for the tests",
        {
            "slime": (
                figures.Condition("ppo", "study/slimevolley_ppo.ini", "PPO", SLIME_PPO_SETTINGS),
            )
        },
        column="fitness",
        replications=1,
        episodes=2,
    )
    monkeypatch.setitem(figures.EXPERIMENTS, "tinyslime", slime)
    root = tmp_path / "archive"
    lines = []
    paused = ex.Request(("tinyslime",), str(tmp_path / "work"), archive=str(root), pause_at=0.003)
    ex.reproduce(ex.plan(paused), echo=lines.append)
    assert any("paused ppo seed 1 at 0.003 M steps" in line for line in lines)
    assert any("no analysis" in line for line in lines)
    archive = ar.Archive(str(root))
    assert archive.unfinished_seeds("ppo") == [1] and archive.seeds("ppo") == []
    assert archive.progress("ppo", 1)[0] == 3072
    kept = root / "ppo" / "unfinished" / "S1"
    assert (kept / "bestgS1_at0.003M.zip").exists()
    rows = archive.milestone_rows("ppo", 1, "at0.003M", 2)
    assert [int(r["episode"]) for r in rows] == [0, 1] and (
        kept / "posteval_at0.003M_e2.csv"
    ).exists()
    assert ar.verify(str(root), echo=lambda _: None) == []
    assert ex.plan(paused).left() == []  # paused: nothing more to do at this pause
    # A run that paused after its reproduce process had ended (killed, the machine lost):
    # reproduce run again keeps its checkpoint and agents from the run folder.
    shutil.rmtree(kept)
    ex.reproduce(ex.plan(paused), echo=lines.append)
    assert any("kept ppo seed 1's checkpoint at its pause" in line for line in lines)
    assert archive.unfinished_seeds("ppo") == [1] and (kept / "bestgS1_at0.003M.zip").exists()
    ex.reproduce(
        ex.plan(ex.Request(("tinyslime",), str(tmp_path / "work"), archive=str(root))),
        echo=lines.append,
    )
    assert archive.seeds("ppo") == [1] and not (root / "ppo" / "unfinished").exists()
    assert (root / "ppo" / "bestgS1_at0.003M.zip").exists()
    assert archive.milestone_rows("ppo", 1, "at0.003M", 2) == rows  # the same agent, the same rows
    assert ar.verify(str(root), echo=lambda _: None) == []
    csv_path = root / "ppo" / "posteval_at0.003M_e2.csv"
    text = csv_path.read_text()
    csv_path.write_text(text.replace(rows[0]["fitness"], rows[0]["fitness"] + "1", 1))
    (problem,) = ar.verify(str(root), echo=lambda _: None)
    assert "posteval_at0.003M_e2.csv episode 0 fitness" in problem.what
    csv_path.write_text(text)
    whole = tmp_path / "whole_archive"
    ex.reproduce(
        ex.plan(ex.Request(("tinyslime",), str(tmp_path / "whole"), archive=str(whole))),
        echo=lambda _: None,
    )
    for name in ("statS1.npy", "S1.fit", "posteval_e2.csv", "posteval_at0.003M_e2.csv"):
        assert (root / "ppo" / name).read_bytes() == (whole / "ppo" / name).read_bytes(), name


def _reproduce_one_seed(seed, work, root, log):
    """A user's reproduce.py of the tiny figure, seed ``seed`` only, into archive ``root``
    (run in a process of its own); its lines go to ``log`` as they are printed."""
    figures.EXPERIMENTS["tiny"] = TINY
    with open(log, "w") as fh:

        def echo(line):
            fh.write(line + "\n")
            fh.flush()

        request = ex.Request(("tiny",), str(work), seeds=(seed,), archive=str(root))
        ex.reproduce(ex.plan(request), parallel=1, echo=echo)


HOLD_THE_LOCK = """
import os, sys, time
from evorobotpy2.files import FolderLock
with FolderLock(sys.argv[1], "archive", "the test's hold"):
    print("held", flush=True)
    while not os.path.exists(sys.argv[2]):
        time.sleep(0.05)
"""


def test_four_reproductions_storing_into_one_condition_at_once_all_land(tmp_path):
    """Four reproductions of one condition (seeds 1-4) store into one archive while
    another process holds the condition's lock: each waits, says so, and lands once the
    lock is free."""
    import multiprocessing
    import time

    root = tmp_path / "archive"
    release = tmp_path / "release"
    # The lock is held by a process of its own: forked children would inherit a lock the
    # test itself held, and keep it.
    holder = subprocess.Popen(
        [sys.executable, "-c", HOLD_THE_LOCK, str(root / "cartpole"), str(release)],
        stdout=subprocess.PIPE,
        text=True,
    )
    assert holder.stdout.readline().strip() == "held"
    logs = [tmp_path / f"reproduce{seed}.log" for seed in range(1, 5)]
    context = multiprocessing.get_context("fork")
    runs = [
        context.Process(
            target=_reproduce_one_seed, args=(seed, tmp_path / f"work{seed}", root, log)
        )
        for seed, log in zip(range(1, 5), logs, strict=True)
    ]
    for run in runs:
        run.start()
    deadline = time.monotonic() + 300
    waiting = "waiting for the archive's cartpole: another process is writing it"
    while not all(log.exists() and waiting in log.read_text() for log in logs):
        assert time.monotonic() < deadline, [log.read_text() for log in logs if log.exists()]
        assert all(run.is_alive() for run in runs), "a reproduction ended without waiting"
        time.sleep(0.2)
    release.write_text("")
    assert holder.wait(60) == 0
    for run in runs:
        run.join(300)
    assert [run.exitcode for run in runs] == [0, 0, 0, 0], [log.read_text() for log in logs]
    assert ar.Archive(str(root)).seeds("cartpole") == [1, 2, 3, 4]
    for seed, log in zip(range(1, 5), logs, strict=True):
        assert f"archived cartpole seed {seed} in {root / 'cartpole'}" in log.read_text()
        stat = f"statS{seed}.npy"
        assert (root / "cartpole" / stat).read_bytes() == (
            tmp_path / f"work{seed}" / "cartpole" / stat
        ).read_bytes()


# A reproduction of a longer CartPole figure, run as bin/reproduce.py runs one.
REPRODUCE_TINYLONG = """
import sys
from evorobotpy2 import figures
from evorobotpy2.cli_analysis import reproduce_main
settings = (("maxmsteps", "1"), ("saveeach", "0.0001"))
pole = figures.Condition("cartpole", "cartpole.ini", "CartPole", settings)
figures.EXPERIMENTS["tinylong"] = figures.Experiment(
    "tinylong", "a long CartPole figure", {"pole": (pole,)}, column="fitness",
    replications=2, episodes=3,
)
sys.exit(reproduce_main(sys.argv[1:]))
"""


def _children(pid):
    with open(f"/proc/{pid}/task/{pid}/children") as fh:
        return [int(child) for child in fh.read().split()]


@pytest.mark.skipif(not os.path.exists("/proc/self/task"), reason="reads children from /proc")
def test_sigterm_stops_a_reproductions_replications_and_keeps_their_checkpoints(tmp_path):
    """kill, scancel or a machine's shutdown send SIGTERM: the reproduction stops the
    replications it started (no orphans left training) and keeps their latest
    checkpoints in the archive, from which another machine resumes them."""
    import time

    root, work = tmp_path / "archive", tmp_path / "work"
    argv = ["tinylong", "-j", "2", "-o", work, "--archive", root]
    proc = subprocess.Popen(
        [sys.executable, "-c", REPRODUCE_TINYLONG, *map(str, argv)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    checkpoints = [work / "cartpole" / f"checkpointS{seed}.npz" for seed in (1, 2)]

    def trained_some(checkpoint):
        # A run's first checkpoint is taken before any step, and the archive keeps none
        # of those (nothing to carry): wait for one with steps (a busy machine got its
        # SIGTERM in before seed 1 had any).
        return checkpoint.exists() and recorded(str(checkpoint))[0] > 0

    children = []
    try:
        deadline = time.monotonic() + 120
        while not all(trained_some(c) for c in checkpoints):
            assert proc.poll() is None and time.monotonic() < deadline, proc.stderr.read()
            time.sleep(0.05)
        children = _children(proc.pid)
        assert len(children) == 2  # both replications training
        proc.terminate()
        _, err = proc.communicate(timeout=120)
        alive = [child for child in children if os.path.exists(f"/proc/{child}")]
    finally:
        proc.kill()
        for child in children:  # left running if the test fails
            with contextlib.suppress(ProcessLookupError):
                os.kill(child, signal.SIGKILL)
    assert proc.returncode == 143 and "reproduce.py: terminated" in err, err
    assert alive == []  # stopped and reaped, not left training as orphans
    archive = ar.Archive(str(root))
    assert archive.unfinished_seeds("cartpole") == [1, 2]
    assert archive.seeds("cartpole") == []


def test_provenance_records_the_version_the_process_loaded(monkeypatch):
    """A package reinstalled while a run trains changes the files on disk, not the code the
    process runs: the record takes the loaded module's version (two replications of PPO
    reading 3 were once recorded with the version installed at their end)."""
    import types

    from evorobotpy2 import provenance

    installed = provenance.packages()["numpy"]
    loaded = types.ModuleType("numpy")
    loaded.__version__ = installed + ".loaded"
    monkeypatch.setitem(sys.modules, "numpy", loaded)
    assert provenance.packages()["numpy"] == installed + ".loaded"
    monkeypatch.delitem(sys.modules, "numpy")
    assert provenance.packages()["numpy"] == installed
