"""Competitive coevolution (evorobotpy2's coevo and coevo2, :mod:`evorobotpy2.coevolution`)
and its tests (:mod:`evorobotpy2.tournaments`): the choice of competitors, the replacement
rule, the populations' turns, a climb on an objective whose optimum is known, and whole runs
of evorobotpy2's own ini files: identical at -w 1 and -w 2 and across a resume, replayed."""

from pathlib import Path

import numpy as np
import pytest

from evorobotpy2.coevolution import CoevolutionRun, Matches
from evorobotpy2.config import load_config
from evorobotpy2.errors import ConfigError, InputError
from evorobotpy2.evaluation import Result

INIS = Path(__file__).parent / "data" / "evorobotpy2_inis"
TINY = {
    "popsize": "4",
    "selsize": "2",
    "samplesize": "2",
    "ngenerations": "2",
    "saveeach": "1",
    "maxsteps": "30",
}
TINY_ARGS = [x for k, v in TINY.items() for x in ("--set", f"{k}={v}")]


def config(name: str, **extra: str):
    return load_config(str(INIS / f"{name}.ini"), {**TINY, **extra})


class Objective:
    """An evaluator whose match result is known: robot 0 scores 1 / (1 + 10 mean((a -
    target)^2)), ``a`` its first parameters (as many as the target has), whoever it meets.
    The optimiser under test is the real one."""

    nworkers = 1

    def __init__(self, target: np.ndarray) -> None:
        self.target = target

    def evaluate(self, batches, normalization):
        out = []
        for batch in batches:
            results = []
            for task in batch.tasks:
                a = batch.candidates.genotype(task.individual)[: self.target.size]
                f = float(1.0 / (1.0 + 10.0 * np.mean((a - self.target) ** 2)))
                results.append(Result(f, 1, float("nan"), True, None))
            out.append(results)
        return out

    def close(self):
        pass


def test_competitors_are_chosen_to_differ_from_those_chosen_before(tmp_path):
    run = CoevolutionRun(config("ErStaybehind", popsize="5", selsize="3"), 1, str(tmp_path))
    P = 5
    # column c: how the population did against competitor c
    run.fmatrix[:P, :P] = np.array(
        [
            [0.5, 0.5, 0.5, 0.0, 0.5],
            [0.5, 0.5, 0.5, 0.0, 0.5],
            [0.5, 0.5, 0.4, 1.0, 0.5],
            [0.5, 0.5, 0.5, 1.0, 0.5],
            [0.5, 0.5, 0.5, 0.0, 0.5],
        ]
    )
    for seed in range(6):
        chosen = run._choose_competitors(0, np.random.default_rng(seed))
        assert len(set(chosen)) == 3
        first = chosen[0]
        if first != 3:  # the one most unlike the first comes next, then the next most unlike
            assert chosen[1] == 3
        if first in (0, 1, 4):
            assert chosen[2] == 2


def test_evolved_individuals_replace_only_the_worse_ones(tmp_path):
    run = CoevolutionRun(config("ErStaybehind"), 1, str(tmp_path))
    P, S, n = 4, 2, run.n
    run.pop = np.arange(P, dtype=float)[:, None] * np.ones(n)
    evolving = np.array([[10.0] * n, [20.0] * n])
    m = np.full((S, n), 7.0)
    v = np.full((S, n), 8.0)
    # mean scores: population 0.1, 0.9, 0.5, 0.3; evolved 0.8 and 0.2
    run.fmatrix[:P, :P] = np.array([0.1, 0.9, 0.5, 0.3])[:, None]
    run.fmatrix[P : P + S, :P] = np.array([0.8, 0.2])[:, None]
    fm = run.fmatrix[: P + S, :P].mean(axis=1)
    run._replace(fm, evolving, m, v, 0)
    # the first evolved (0.8) takes the worst's place (0); the second (0.2) ranks among the
    # two worst of all six, so it is dropped
    np.testing.assert_array_equal(run.pop[:, 0], [10.0, 1.0, 2.0, 3.0])
    np.testing.assert_array_equal(run.m[0], m[0])
    np.testing.assert_allclose(run.fmatrix[0, :P], 0.8)


def test_coevo2s_populations_take_turns(tmp_path):
    run = CoevolutionRun(config("ErPredprey", maxsteps="20"), 1, str(tmp_path))
    run.evaluator = Objective(np.full(5, 0.3))
    P = 4
    before = run.pop.copy()
    run._matrix()  # before generation 0, as run() does
    run.generation_step()  # the predators' turn
    assert np.array_equal(run.pop[P:], before[P:])
    assert not np.array_equal(run.pop[:P], before[:P])
    middle = run.pop.copy()
    run.generation_step()  # the prey's
    assert np.array_equal(run.pop[:P], middle[:P])


def test_coevo2s_first_matrix_is_saved_as_generation_0s(tmp_path):
    run = CoevolutionRun(config("ErPredprey", ngenerations="1"), 1, str(tmp_path))
    run.evaluator = Objective(np.full(5, 0.3))
    run.run()
    saved = np.load(tmp_path / "S1FitG0.npy")[:4, :4]
    predators = np.load(tmp_path / "S1G0.npy")[:4, :5]
    # each predator's objective value, whoever the prey (played, not zeros)
    expected = 1.0 / (1.0 + 10.0 * np.mean((predators - 0.3) ** 2, axis=1))
    np.testing.assert_allclose(saved, expected[:, None] * np.ones(4))


def test_a_coevolution_ini_is_checked_before_any_process_starts(tmp_path):
    from evorobotpy2.coevolution import CoevolutionAlgorithm

    with pytest.raises(ConfigError, match="normalize = 1"):
        CoevolutionAlgorithm().workers(config("ErPredprey", normalize="1"), 2, [])


def test_coevolution_climbs_towards_a_known_optimum(tmp_path):
    cfg = config("ErStaybehind", popsize="6", selsize="3", samplesize="5", stepsize="0.05")
    run = CoevolutionRun(cfg, 1, str(tmp_path))
    target = np.full(5, 0.3)
    run.evaluator = Objective(target)
    run._matrix()
    start = run.fmatrix[:6, :6].mean()
    for _ in range(8):
        run.generation_step()
    end = run.fmatrix[:6, :6].mean()
    assert end > start + 0.1, (start, end)


def test_matches_pair_players_as_robot_0_then_robot_1():
    players = np.array([[1.0, 2.0], [3.0, 4.0], [5.0, 6.0]])
    m = Matches(players, np.array([[2, 0]]))
    np.testing.assert_array_equal(m.genotype(0), [5.0, 6.0, 1.0, 2.0])


def test_coevolution_needs_two_robots_with_networks_of_their_own(tmp_path):
    with pytest.raises(ConfigError, match="nrobots = 2 and heterogeneous = 1"):
        CoevolutionRun(config("ErStaybehind", heterogeneous="0"), 1, str(tmp_path))
    with pytest.raises(ConfigError, match="selsize = 5: at most popsize"):
        CoevolutionRun(config("ErStaybehind", selsize="5"), 1, str(tmp_path))


def test_a_coevolution_ini_has_no_step_budget_keys():
    with pytest.raises(ConfigError, match="maxmsteps"):
        config("ErStaybehind", maxmsteps="1")


@pytest.mark.slow
@pytest.mark.mpi
@pytest.mark.parametrize("name", ["ErStaybehind", "ErPredprey"])
def test_evorobotpy2s_coevolution_inis_run_the_same_at_w2_and_across_a_resume(name, es, tmp_path):
    """evorobotpy2's ErStaybehind.ini (coevo) and ErPredprey.ini (coevo2) as it ships them,
    for two generations of tiny populations (--set): every file identical at -w 1, -w 2 and
    when paused after the first generation and resumed; then its tests."""
    ini = INIS / f"{name}.ini"
    folders = {"w1": [], "w2": ["-w", 2]}
    for folder, extra in folders.items():
        proc = es("-f", ini, "-s", 3, "-o", tmp_path / folder, *TINY_ARGS, *extra)
        assert proc.returncode == 0, proc.stderr
    paused = tmp_path / "paused"
    proc = es("-f", ini, "-s", 3, "-o", paused, *TINY_ARGS, "--pause-at", "0.001")
    assert proc.returncode == 0 and "paused at generation 1 of 2" in proc.stdout, proc.stdout
    assert es("-f", ini, "-s", 3, "-o", paused, *TINY_ARGS, "--resume").returncode == 0
    names = sorted(p.name for p in (tmp_path / "w1").iterdir())
    assert {"S3G0.npy", "S3G2.npy", "S3FitG2.npy", "S3.fit", "checkpointS3.npz"} <= set(names)
    for file in names:
        first = (tmp_path / "w1" / file).read_bytes()
        assert (tmp_path / "w2" / file).read_bytes() == first, file
        assert (paused / file).read_bytes() == first, file
    replay = es("-t", tmp_path / "w1" / "S3G2.npy", "-s", 3)
    assert replay.returncode == 0 and "Average Fitness" in replay.stdout, replay.stderr
    best = es("-s", 3, "-o", tmp_path / "w1", "-p", "-g", "p-2-2")
    assert best.returncode == 0 and "the best 2 against the best 2" in best.stdout, best.stderr
    ancestors = es("-s", 3, "-o", tmp_path / "w1", "-p", "-g", "m-2-1")
    assert ancestors.returncode == 0 and "against generations 2, 1, 0" in ancestors.stdout
    master = es("-s", 3, "-o", tmp_path / "w1", "-p", "-g", "M-2-1")
    assert master.returncode == 0 and np.load(tmp_path / "w1" / "masterS3.npy").shape == (2, 2)


def test_coevolution_tests_say_what_is_wrong(es, tmp_path):
    ini = INIS / "ErStaybehind.ini"
    proc = es("-f", ini, "-s", 1, "-o", tmp_path, *TINY_ARGS, "--set", "ngenerations=1")
    assert proc.returncode == 0, proc.stderr
    missing = es("-s", 1, "-o", tmp_path, "-p", "-g", "p-7-2")
    assert missing.returncode == 2 and "S1G7.npy" in missing.stderr
    numbers = es("-s", 1, "-o", tmp_path, "-p", "-g", "p-x-2")
    assert numbers.returncode == 2 and "takes two integers" in numbers.stderr
    shown = es("-s", 1, "-o", tmp_path, "-p", "-g", "P-1-2")
    assert shown.returncode == 1 and "p-1-2 prints them" in shown.stderr  # as --render
    matrix = es("-t", tmp_path / "S1FitG1.npy")
    assert matrix.returncode == 2 and "replay the population saved beside it" in matrix.stderr
    with pytest.raises(InputError, match="a coevolution test is"):
        from evorobotpy2.tournaments import Tournament

        Tournament(load_config(str(tmp_path / "ErStaybehind.resolved.ini")), 1, str(tmp_path)).run(
            "x-1"
        )


def test_a_coevolution_run_says_how_long_it_takes(es, tmp_path):
    """Each generation's progress line gives its time and the time left (evorobotpy2's line
    before them, kept as it is in S{seed}.fit); coevo2 says when its first matrix starts
    and how long it took."""
    import re

    ini = INIS / "ErPredprey.ini"
    proc = es("-f", ini, "-s", 1, "-o", tmp_path, *TINY_ARGS, "--set", "ngenerations=3")
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert "seed 1: the first matrix, 4 x 4 matches of up to 30 steps" in lines
    assert any(re.fullmatch(r"seed 1: the first matrix took \d+m\d\ds", x) for x in lines)
    timed = [x for x in lines if x.startswith("seed 1 gen ")]
    assert len(timed) == 3
    pattern = r"seed 1 gen (\d) popfit .* weights [\d.]+ gen time \d+m\d\ds left (\d+m\d\ds)"
    assert all(re.fullmatch(pattern, x) for x in timed), timed
    assert re.fullmatch(pattern, timed[-1]).group(2) == "0m00s"  # nothing left after the last
    fit = (tmp_path / "S1.fit").read_text().strip()
    assert fit == timed[-1].split(" gen time ")[0]  # evorobotpy2's line, as it was
