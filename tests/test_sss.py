"""SSS, evorobotpy2's steady-state selection (:mod:`evorobotpy2.algorithms.sss`): its
selection rule, its state, and whole runs that write OpenAI-ES's files, the same at any -w
and across a resume."""

import numpy as np
import pytest

from evorobotpy2.algorithms.sections import SSSConfig
from evorobotpy2.algorithms.sss import SSS
from evorobotpy2.config import load_config
from evorobotpy2.errors import ConfigError


def test_the_worse_half_becomes_mutated_copies_of_the_better_half():
    es = SSS(SSSConfig(popsize=4, mutation=0.1), np.zeros(3), run_seed=1)
    pop = es.ask()
    assert all(np.array_equal(pop.genotype(i), np.zeros(3)) for i in range(4))  # all copies
    es.population = np.array([[0.0] * 3, [1.0] * 3, [2.0] * 3, [3.0] * 3])
    es.tell(np.array([5.0, 9.0, 1.0, 9.0]))  # ranking: 1, 3 (ties: the earlier first), 0, 2
    assert es.best == 1 and np.array_equal(es.center, [1.0] * 3)
    kept = es.population[[1, 3]]
    np.testing.assert_array_equal(kept, [[1.0] * 3, [3.0] * 3])
    # the best's copy went to the third's place, the second's to the worst's
    for child, parent in ((0, 1.0), (2, 3.0)):
        step = es.population[child] - parent
        assert np.all(np.abs(step) < 0.6) and np.any(step != 0)


def test_the_state_continues_identically():
    def climb(es, n):
        for _ in range(n):
            pop = es.ask()
            es.tell(np.array([-np.sum((pop.genotype(i) - 1.0) ** 2) for i in range(es.popsize)]))

    a = SSS(SSSConfig(popsize=6), np.zeros(5), run_seed=3)
    climb(a, 5)
    b = SSS(SSSConfig(popsize=6), np.zeros(5), run_seed=3)
    b.load_state_dict(a.state_dict())
    climb(a, 5)
    climb(b, 5)
    np.testing.assert_array_equal(a.population, b.population)
    c = SSS(SSSConfig(popsize=20, mutation=0.1), np.zeros(5), run_seed=3)
    climb(c, 200)
    assert np.sum((c.center - 1.0) ** 2) < 0.2  # it climbs


def test_an_odd_population_is_refused(write_ini):
    ini = write_ini("[EXP]\nenvironment = CartPole-v1\nalgo = SSS\n\n[ALGO]\npopsize = 7\n")
    with pytest.raises(ConfigError, match="popsize = 7: must be even"):
        load_config(ini)


SSS_INI = """
[EXP]
environment = CartPole-v1
algo = SSS

[ALGO]
maxmsteps = 0.03
popsize = 10
saveeach = 10

[POLICY]
nhiddens = 5
maxsteps = 300
"""


@pytest.mark.slow
def test_sss_writes_openai_ess_files_the_same_at_any_w_and_across_a_resume(write_ini, es, tmp_path):
    ini = write_ini(SSS_INI)
    runs = {"w1": [], "w2": ["-w", 2]}
    for name, extra in runs.items():
        proc = es("-f", ini, "-s", 2, "-o", tmp_path / name, *extra)
        assert proc.returncode == 0, proc.stderr
        # after evorobotpy2's start-up lines (the policy, the network), the algorithm's
        lines = proc.stdout.splitlines()
        assert lines[0].startswith("Policy: ") and lines[1].startswith("Network ")
        assert lines[2].startswith("SSS: seed 2")
    paused = tmp_path / "paused"
    assert es("-f", ini, "-s", 2, "-o", paused, "--pause-at", "0.01").returncode == 0
    assert es("-f", ini, "-s", 2, "-o", paused, "--resume").returncode == 0
    for name in ("statS2.npy", "bestgS2.npy", "bestS2.npy", "S2.fit"):
        first = (tmp_path / "w1" / name).read_bytes()
        assert (tmp_path / "w2" / name).read_bytes() == first, name
        assert (paused / name).read_bytes() == first, name
    replay = es("-t", tmp_path / "w1" / "bestgS2.npy")
    assert replay.returncode == 0 and "Average Fitness" in replay.stdout
