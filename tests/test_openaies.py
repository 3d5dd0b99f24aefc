"""The OpenAI-ES optimiser alone, with ask/tell, on functions whose optimum is known."""

import numpy as np
import pytest

from evorobotpy2.algorithms.openaies import OpenAIES, centered_ranks, noise_vector
from evorobotpy2.algorithms.sections import OpenAIESConfig


def test_centered_ranks():
    u = centered_ranks(np.array([3.0, -1.0, 10.0, 0.0]))
    np.testing.assert_allclose(u, [1 / 6, -0.5, 0.5, -1 / 6])
    assert centered_ranks(np.arange(40.0)).min() == -0.5


def test_tied_fitnesses_share_their_rank_and_give_no_gradient():
    f = np.array([-5.0, -5.0, -4.0, -5.0, -5.0, -5.0])
    u = centered_ranks(f)
    np.testing.assert_allclose(u, [-0.1, -0.1, 0.5, -0.1, -0.1, -0.1])  # mean of ranks 0-4
    # evorobotpy2's order: the later of two equal fitnesses ranks higher.
    np.testing.assert_allclose(centered_ranks(f, "index"), [-0.5, -0.3, 0.5, -0.1, 0.1, 0.3])
    es = OpenAIES(OpenAIESConfig(samplesize=3), np.zeros(4), run_seed=3)
    pop = es.ask()
    g = es.gradient(pop, f)  # pairs (0,1) and (2,3) tie or not, (4,5) tie
    np.testing.assert_allclose(g, (u[2] - u[3]) * pop.noise(1) / 6)
    es.config.ties = "index"
    assert not np.allclose(es.gradient(pop, f), g)  # tied pairs push along their noise


def test_mirrored_population_and_regenerated_noise():
    es = OpenAIES(OpenAIESConfig(samplesize=3, noisestddev=0.1), np.ones(5), run_seed=7)
    pop = es.ask()
    assert len(pop) == 6
    eps = noise_vector(7, 0, 1, 5)
    np.testing.assert_allclose(pop.genotype(2), 1 + 0.1 * eps)
    np.testing.assert_allclose(pop.genotype(3), 1 - 0.1 * eps)
    assert not np.allclose(pop.noise(0), pop.noise(1))
    with pytest.raises(IndexError, match="individual 6 outside a population of 6"):
        pop.genotype(6)


def test_first_step_is_stepsize_along_the_gradient_sign():
    cfg = OpenAIESConfig(samplesize=100, stepsize=0.01)
    es = OpenAIES(cfg, np.zeros(4), run_seed=1)
    pop = es.ask()
    target = np.array([1.0, -1.0, 2.0, -2.0])
    es.tell(np.array([-np.sum((pop.genotype(i) - target) ** 2) for i in range(len(pop))]))
    # Adam's first step moves each coordinate by the stepsize, in the direction of its gradient.
    np.testing.assert_allclose(np.abs(es.center), 0.01, rtol=1e-3)
    assert np.sign(es.center).tolist() == np.sign(target).tolist()


@pytest.mark.parametrize("wdecay", [0, 1])
def test_climbs_a_quadratic(wdecay):
    cfg = OpenAIESConfig(samplesize=20, stepsize=0.05, noisestddev=0.05, wdecay=wdecay)
    target = np.linspace(-1, 1, 10)
    es = OpenAIES(cfg, np.zeros(10), run_seed=3)
    for _ in range(300):
        pop = es.ask()
        es.tell(np.array([-np.sum((pop.genotype(i) - target) ** 2) for i in range(len(pop))]))
    error = np.abs(es.center - target).max()
    assert error < (0.05 if wdecay == 0 else 0.2)


def test_state_dict_round_trip_continues_identically():
    cfg = OpenAIESConfig(samplesize=4)
    f = lambda pop: np.array([-np.sum(pop.genotype(i) ** 2) for i in range(len(pop))])  # noqa: E731
    a = OpenAIES(cfg, np.ones(6), run_seed=5)
    for _ in range(3):
        a.tell(f(a.ask()))
    b = OpenAIES(cfg, np.zeros(6), run_seed=5)
    b.load_state_dict(a.state_dict())
    for _ in range(3):
        a.tell(f(a.ask()))
        b.tell(f(b.ask()))
    np.testing.assert_array_equal(a.center, b.center)


def test_tell_checks_its_input():
    es = OpenAIES(OpenAIESConfig(samplesize=2), np.zeros(3), run_seed=0)
    with pytest.raises(RuntimeError, match=r"tell\(\) without a preceding ask\(\)"):
        es.tell(np.zeros(4))
    es.ask()
    with pytest.raises(ValueError, match="expected 4 fitness values"):
        es.tell(np.zeros(3))
