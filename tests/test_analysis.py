"""Analysis: bootstrap intervals, rank-sum tables, curves alignment, post-evaluation, the
plotting commands, and the study's pipeline end to end at a tiny budget."""

import csv
import os
from pathlib import Path

import numpy as np
import pytest
from scipy.stats import mannwhitneyu

from evorobotpy2 import analysis
from evorobotpy2.errors import InputError


def test_bootstrap_of_a_constant_is_the_constant():
    mean, low, high = analysis.bootstrap_mean_ci(np.full((10, 3), 2.5))
    np.testing.assert_array_equal(mean, 2.5)
    np.testing.assert_array_equal(low, 2.5)
    np.testing.assert_array_equal(high, 2.5)


def test_bootstrap_interval_matches_the_normal_theory():
    # 400 replications of N(0, 1): the 90% interval of the mean is about ±1.645/sqrt(400).
    x = np.random.default_rng(1).normal(size=(400, 1))
    mean, low, high = analysis.bootstrap_mean_ci(x, confidence=0.9, resamples=20000)
    half = 1.645 * x.std(ddof=1) / np.sqrt(400)
    assert low[0] == pytest.approx(mean[0] - half, abs=0.15 * half)
    assert high[0] == pytest.approx(mean[0] + half, abs=0.15 * half)
    # Determinism: a seeded bootstrap.
    again = analysis.bootstrap_mean_ci(x, confidence=0.9, resamples=20000)
    np.testing.assert_array_equal(again[1], low)


def test_rank_sum_table_agrees_with_scipy():
    groups = {"a": [1.0, 2.0, 3.5, 4.0, 9.0], "b": [5.0, 6.0, 7.0, 8.5, 10.0], "c": [0.5, 1.5]}
    tests = analysis.rank_sum_tests(groups)
    assert [(t.a, t.b) for t in tests] == [("a", "b"), ("a", "c"), ("b", "c")]
    for t in tests:
        ref = mannwhitneyu(groups[t.a], groups[t.b], alternative="two-sided")
        assert t.statistic == ref.statistic and t.pvalue == ref.pvalue
        # The effect beside p: the Hodges-Lehmann shift, a minus b.
        differences = np.subtract.outer(groups[t.a], groups[t.b]).ravel()
        assert t.result.shift == np.median(differences)
    # a vs b (5 vs 5) has a 95% interval from the order statistics of the 25 differences;
    # 5 vs 2 cannot give one.
    ab, ac, _ = tests
    low, high = ab.result.interval.low, ab.result.interval.high
    assert -np.inf < low <= ab.result.shift <= high < np.inf
    assert not ac.result.interval.bounded
    # Holm over the three pairs: the smallest p times 3, the next times 2 (never below it),
    # the largest times 1.
    raw = [t.pvalue for t in tests]
    order = np.argsort(raw)
    expected = np.maximum.accumulate([min(1.0, (3 - k) * raw[i]) for k, i in enumerate(order)])
    assert [tests[i].adjusted for i in order] == pytest.approx(list(expected))
    d = analysis.describe(groups["a"])
    assert (d["n"], d["median"], d["q1"], d["q3"]) == (5, 3.5, 2.0, 4.0)


def test_align_uses_the_last_value_on_a_common_grid():
    curves = [
        (np.array([10.0, 20.0, 30.0]), np.array([1.0, 2.0, 3.0])),
        (np.array([15.0, 25.0]), np.array([5.0, 6.0])),
    ]
    grid, values = analysis.align(curves, points=3)
    np.testing.assert_array_equal(grid, [15.0, 20.0, 25.0])
    np.testing.assert_array_equal(values, [[1.0, 2.0, 2.0], [5.0, 5.0, 6.0]])


def test_postevaluate_writes_rows_and_skips_work_done(two_conditions, run_bin, tmp_path):
    out = tmp_path / "post.csv"
    folders = [two_conditions / "sym", two_conditions / "std"]
    proc = run_bin("postevaluate.py", *folders, "-e", 2, "-o", out)
    assert proc.returncode == 0, proc.stderr
    assert "post-evaluated 6/6" in proc.stdout and "6 agents in 1 process(es)" in proc.stdout
    rows = list(csv.DictReader(out.open()))
    assert len(rows) == 2 * 3 * 2
    assert set(rows[0]) == set(analysis.CSV_FIELDS)
    again = run_bin("postevaluate.py", *folders, "-e", 2, "-o", out)
    assert again.returncode == 0 and "post-evaluated" not in again.stdout
    assert list(csv.DictReader(out.open())) == rows


def test_postevaluate_with_w_uses_that_many_processes_and_writes_the_same_rows(
    two_conditions, tmp_path
):
    folders = [two_conditions / "sym", two_conditions / "std"]
    serial = analysis.postevaluate(folders, str(tmp_path / "serial.csv"), episodes=2)
    parallel = analysis.postevaluate(folders, str(tmp_path / "two.csv"), episodes=2, workers=2)
    assert serial.processes == {os.getpid()}
    assert len(parallel.processes) == 2 and os.getpid() not in parallel.processes
    assert (tmp_path / "two.csv").read_bytes() == (tmp_path / "serial.csv").read_bytes()


def test_compare_draws_and_tests(two_conditions, run_bin, tmp_path):
    folders = [two_conditions / "sym", two_conditions / "std"]
    post = tmp_path / "post.csv"
    assert run_bin("postevaluate.py", *folders, "-e", 2, "-o", post).returncode == 0
    prefix = tmp_path / "cmp"
    proc = run_bin(
        "compare.py", *folders, "--csv", post, "--column", "fitness", "-o", prefix, "--svg"
    )
    assert proc.returncode == 0, proc.stderr
    for suffix in ("_curves.png", "_curves.svg", "_box_fitness.png", "_box_fitness.svg"):
        assert (tmp_path / f"cmp{suffix}").stat().st_size > 1000
    assert (tmp_path / "cmp_curves.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    tests = list(csv.DictReader((tmp_path / "cmp_tests_fitness.csv").open()))
    groups = analysis.per_replication(analysis.read_csv(str(post)), "fitness")
    ref = mannwhitneyu(groups["sym"], groups["std"], alternative="two-sided")
    assert float(tests[0]["p_value"]) == pytest.approx(ref.pvalue)
    assert float(tests[0]["p_holm"]) == pytest.approx(ref.pvalue)  # one pair: its own family
    shift = np.median(np.subtract.outer(groups["sym"], groups["std"]))
    assert float(tests[0]["shift"]) == pytest.approx(shift)
    assert float(tests[0]["superiority"]) == pytest.approx(ref.statistic / 9)  # 3 vs 3 seeds
    assert f"sym vs std (3 vs 3): U={ref.statistic:.1f}" in proc.stdout
    assert "shift" in proc.stdout and "Holm over these 1 pairwise tests" in proc.stdout
    lone = run_bin("compare.py", folders[0], "--csv", post, "--column", "fitness", "-o", prefix)
    assert lone.returncode == 0, lone.stderr
    assert "no test: 1 condition(s), a rank-sum test needs two" in lone.stdout
    assert "Holm" not in lone.stdout
    bad = run_bin("compare.py", *folders, "--curve", "nope", "-o", prefix)
    assert bad.returncode == 2 and "unknown statS column" in bad.stderr


def test_compare_labels_curve_and_column_flags_reach_the_outputs(two_conditions, tmp_path):
    folders = [two_conditions / "sym", two_conditions / "std"]
    post = tmp_path / "post.csv"
    analysis.postevaluate(folders, str(post), episodes=2, labels=["A", "B"])
    rows = analysis.read_csv(str(post))
    assert {r["condition"] for r in rows} == {"A", "B"}
    report = analysis.compare(
        folders,
        str(tmp_path / "c"),
        labels=["A", "B"],
        csv_path=str(post),
        column="steps",
        curve="avgfit",
    )
    assert [r["condition"] for r in report.summary] == ["A", "B"]
    steps = analysis.per_replication(rows, "steps")
    assert report.summary[0]["median"] == pytest.approx(np.median(steps["A"]))
    assert (tmp_path / "c_box_steps.png").exists() and (tmp_path / "c_summary_steps.csv").exists()
    # The curve drawn is the column asked for: avgfit differs from bestgfit.
    avg = analysis.load_curves(str(folders[0]), "avgfit")
    best = analysis.load_curves(str(folders[0]), "bestgfit")
    assert any(not np.array_equal(a[1], b[1]) for a, b in zip(avg, best, strict=True))
    with pytest.raises(InputError, match="no rows for condition"):
        analysis.compare(folders, str(tmp_path / "d"), labels=["A", "C"], csv_path=str(post))
    with pytest.raises(InputError, match="unknown CSV column"):
        analysis.compare(
            folders, str(tmp_path / "d"), labels=["A", "B"], csv_path=str(post), column="speed"
        )


def test_plotstat_and_plotave_without_display(two_conditions, run_bin):
    folder = two_conditions / "sym"
    proc = run_bin("plotstat.py", cwd=folder)
    assert proc.returncode == 0, proc.stderr
    assert "no display: writing" in proc.stdout and (folder / "plotstat.png").exists()
    one = run_bin("plotstat.py", "statS2.npy", "-o", "one.png", cwd=folder)
    assert one.returncode == 0 and (folder / "one.png").exists()
    ave = run_bin("plotave.py", "--folder", folder, "-o", folder / "ave.png")
    assert ave.returncode == 0 and "3 runs" in ave.stdout and (folder / "ave.png").exists()
    single = run_bin("plotave.py", folder / "statS3.npy", "-o", folder / "ave3.png")
    final = analysis.read_stat(str(folder / "statS3.npy"))[-1, 2]
    assert single.returncode == 0 and f"1 runs; final bestgfit mean {final:.2f}" in single.stdout
    fits = run_bin("plotstat.py", "S1.fit", cwd=folder)
    assert fits.returncode == 0 and "bestgfit" in fits.stdout
    missing = run_bin("plotstat.py", "--folder", folder / "nothing")
    assert missing.returncode == 2


def test_plotave_prints_and_writes_what_evorobotpy2s_does(run_bin, tmp_path):
    """plotave.py with no arguments in a folder of S*.fit files: evorobotpy2's "Average
    Generalization" line and its FOLDER.st, as its own plotave.py gave them (recorded in
    tests/data/plotave); a folder without them is bad input (evorobotpy2 said "No data
    found" and exited 0)."""
    import shutil

    recorded = Path(__file__).parent / "data" / "plotave"
    folder = tmp_path / "xrun"
    shutil.copytree(recorded / "xrun", folder)
    proc = run_bin("plotave.py", cwd=folder)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout == (recorded / "evorobotpy2_stdout.txt").read_text()
    assert (folder / "xrun.st").read_text() == (recorded / "evorobotpy2_xrun.st").read_text()
    empty = run_bin("plotave.py", cwd=tmp_path)
    assert empty.returncode == 2 and "no data found" in empty.stderr
    assert not (tmp_path / f"{tmp_path.name}.st").exists()


def test_plotmatrix_draws_the_average_of_its_files(run_bin, tmp_path):
    """plotmatrix.py FILE... (evorobotpy2's): one colour map of the files' average, written
    beside the first file without a display; matrices of different shapes are bad input."""
    np.save(tmp_path / "S1FitG1.npy", np.arange(12.0).reshape(3, 4))
    np.save(tmp_path / "S2FitG1.npy", np.ones((3, 4)))
    one = run_bin("plotmatrix.py", tmp_path / "S1FitG1.npy")
    assert one.returncode == 0 and (tmp_path / "S1FitG1.png").exists(), one.stderr
    two = run_bin("plotmatrix.py", tmp_path / "S1FitG1.npy", tmp_path / "S2FitG1.npy")
    assert two.returncode == 0 and "the average of 2 files" in two.stdout
    assert (tmp_path / "S1FitG1_average2.png").exists()
    np.save(tmp_path / "other.npy", np.ones((2, 2)))
    bad = run_bin("plotmatrix.py", tmp_path / "S1FitG1.npy", tmp_path / "other.npy")
    assert bad.returncode == 2 and "shape (2, 2)" in bad.stderr and "Traceback" not in bad.stderr


def test_output_prefixes_that_cannot_be_written_are_bad_input(two_conditions, run_bin, tmp_path):
    (tmp_path / "plain").write_text("x")
    below = tmp_path / "plain" / "sub" / "x"
    folders = [two_conditions / "sym", two_conditions / "std"]
    for cmd in (
        ["compare.py", *folders, "-o", below],
        ["postevaluate.py", *folders, "-o", f"{below}.csv"],
        ["plotave.py", "--folder", folders[0], "-o", f"{below}.png"],
        ["reproduce.py", "figure6", "--smoke", "-o", below],
    ):
        proc = run_bin(*cmd)
        assert proc.returncode == 2, (cmd, proc.stderr)
        assert "cannot create this folder" in proc.stderr and "Traceback" not in proc.stderr
        assert "post-evaluated" not in proc.stdout  # nothing was done first
