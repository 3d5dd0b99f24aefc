"""The compiled episodes of evonet's networks in evorobotpy2's C++ worlds
(:mod:`evorobotpy2._fastrollout`): number for number the episodes of the Python rollout
loop (a step hook that does nothing keeps an episode on that loop), for single episodes,
continued ones, whole evaluation tasks, with action noise and while the normalisation
collects; and taken only where they are that episode."""

from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

from evorobotpy2.config import load_config
from evorobotpy2.evaluation import FixedGenotypes, Task, run_task
from evorobotpy2.policies import make_policy
from evorobotpy2.policies.evonet import compiled_world

INIS = Path(__file__).parent / "data" / "evorobotpy2_inis"


def watched(*_):  # a step hook: the episode then runs on the Python loop
    pass


@pytest.mark.parametrize(
    "name, extra",
    [
        ("ErDpole", {}),
        ("ErDiscrim", {}),  # its action noise (action_noise = 1) and sensor noise
        ("ErDpole", {"architecture": "0", "afunction": "2"}),  # evonet's feedforward net
        ("ErDiscrim", {"normalize": "1", "architecture": "1"}),
    ],
)
def test_a_compiled_episode_is_the_python_loops_episode(name, extra):
    """Two policies of one ini, one episode after the other with the same genotypes and
    seeds (a seeded episode, then two that continue the world's generator): one compiled,
    one on the Python loop; every episode the same, to the last bit."""
    config = load_config(str(INIS / f"{name}.ini"), {"maxsteps": "300", **extra})
    fast, slow = make_policy(config), make_policy(config)
    assert fast.compiled is not None
    rng = np.random.default_rng(5)
    for k in range(6):
        genotype = rng.normal(0.0, 0.5 if k % 2 else 2.0, fast.nparams)
        fast.set_genotype(genotype)
        slow.set_genotype(genotype)
        for seed in (11 + k, None, None):
            a, b = fast.episode(seed), slow.episode(seed, on_step=watched)
            assert (a.reward, a.steps, a.finite) == (b.reward, b.steps, b.finite)
            assert np.isnan(a.distance) and np.isnan(b.distance)
    assert np.array_equal(fast.net.neurons, slow.net.neurons)  # the same state at the end
    fast.close()
    slow.close()


@pytest.mark.parametrize("name", ["ErDpole", "ErDiscrim"])
def test_an_evaluation_task_compiled_is_the_python_tasks(name):
    """run_task's compiled episodes (no step hook) against the same task on the Python
    loop (a hook): the same fitness, steps and normalisation sums, task after task."""
    config = load_config(str(INIS / f"{name}.ini"), {"maxsteps": "200", "normalize": "1"})
    fast, slow = make_policy(config), make_policy(config)
    rng = np.random.default_rng(3)
    rows = [rng.normal(0.0, 1.0, fast.nparams) for _ in range(4)]
    for k in range(len(rows)):
        task = Task(k, 1000 + k, 3, collect_normalization=k % 2 == 1)
        a = run_task(fast, FixedGenotypes(tuple(rows)), task)
        b = run_task(slow, FixedGenotypes(tuple(rows)), task, on_step=watched)
        assert (a.fitness, a.steps, a.finite) == (b.fitness, b.steps, b.finite)
        assert np.isnan(a.distance) and np.isnan(b.distance)
        if task.collect_normalization:
            assert np.array_equal(a.normalization_sums, b.normalization_sums)
    fast.close()
    slow.close()


def test_the_compiled_episode_is_taken_only_where_it_is_the_same_episode():
    """Not for worlds without compiled steps (the two-robot ones play on the Python loop),
    not for other environments, nor under a wrapper that could change an episode."""
    dpole = make_policy(load_config(str(INIS / "ErDpole.ini")))
    assert compiled_world(dpole.env, dpole.net, False) is not None
    assert compiled_world(gym.wrappers.TimeLimit(dpole.env, 10), dpole.net, False) is None
    dpole.close()
    cartpole = load_config(str(INIS / "ErDpole.ini"), {"environment": "CartPole-v1"})
    other = make_policy(cartpole)
    assert other.compiled is None
    other.close()
    pair = make_policy(load_config(str(INIS / "ErStaybehind.ini")))
    assert pair.compiled is None
    pair.close()
