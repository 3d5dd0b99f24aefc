"""Every ini the project ships trains: each one of ``ini/`` and ``ini/study/`` for a tiny
budget (the pipeline's smoke settings, where the ini has the key), one replication, with the
algorithm and the environment it names, so that no figure fails the way figure 5's PPO once
did (an environment's ``info["episode"]``, which stable-baselines3 reads as a finished
episode's statistics). Inis that need an extra skip, naming it, when it is missing."""

import glob
import importlib.util
import os

import pytest

from evorobotpy2.experiments import INI_ROOT
from evorobotpy2.figures import SMOKE
from evorobotpy2.results import read_stat

INIS = sorted(glob.glob(os.path.join(INI_ROOT, "*.ini"))) + sorted(
    glob.glob(os.path.join(INI_ROOT, "study", "*.ini"))
)
# A budget of a few hundred steps past one PPO rollout (2 x 256 steps) and its log dump.
BUDGET = {**SMOKE, "maxmsteps": "0.0012"}


def needs(config) -> str | None:
    """The extra an ini needs that is not installed (None: it can train here)."""
    wanted = []
    if config.exp.algo in ("PPO", "TD3", "SAC"):
        wanted.append(("rl", "stable_baselines3"))
    if config.exp.environment.startswith("ALE/"):
        wanted.append(("atari", "ale_py"))
    if config.exp.algo in ("PPO", "TD3", "SAC") or config.exp.environment.startswith("ALE/"):
        wanted.append(("rl" if config.exp.algo != "OpenAI-ES" else "atari", "torch"))
    for extra, module in wanted:
        if importlib.util.find_spec(module) is None:
            return f"needs the {extra} extra ({module} not installed): pip install -e '.[{extra}]'"
    return None


def test_every_shipped_ini_is_found():
    names = {os.path.relpath(p, INI_ROOT) for p in INIS}
    assert {"hopper.ini", "cartpole.ini", "study/slimevolley_ppo.ini"} <= names
    assert len(names) >= 50


@pytest.mark.slow
@pytest.mark.parametrize("path", INIS, ids=lambda p: os.path.relpath(p, INI_ROOT))
def test_every_shipped_ini_trains_for_a_few_hundred_steps(path, tmp_path):
    import evorobotpy2 as er
    from evorobotpy2.config import load_config

    config = load_config(path, optional=BUDGET)
    reason = needs(config)
    if reason:
        pytest.skip(reason)
    result = er.train(config, seed=1, outdir=tmp_path)
    assert result.steps >= config.maxsteps_budget
    paths = config.run_paths(str(tmp_path), 1)
    stat = read_stat(paths.stat)
    assert len(stat) >= 1 and stat[-1, 0] >= config.maxsteps_budget
    assert os.path.exists(paths.bestg)
