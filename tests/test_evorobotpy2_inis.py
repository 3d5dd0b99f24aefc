"""evorobotpy2's 14 ini files, as it ships them (tests/data/evorobotpy2_inis, its commit
212c1cc): each loads unchanged and runs an episode of its network in its environment; each
trains for a short budget (``es.py --set``: the file untouched) and its result replays."""

from pathlib import Path

import pytest

from evorobotpy2.config import load_config
from evorobotpy2.policies import make_policy

INIS = Path(__file__).parent / "data" / "evorobotpy2_inis"
SHIPPED = sorted(p.stem for p in INIS.glob("*.ini"))

COEVOLUTION = {
    "popsize": "4",
    "selsize": "2",
    "samplesize": "2",
    "ngenerations": "2",
    "saveeach": "1",
    "maxsteps": "30",
}
SHORT = {  # the short budget of each (whatever its ini says, a generation or two)
    "ErStaybehind": COEVOLUTION,
    "ErPredprey": COEVOLUTION,
    "ErDpole": {"maxmsteps": "0.02", "pepisodes": "3"},
    "ErDiscrim": {"maxmsteps": "0.02", "pepisodes": "3"},
    "bodybrain": {"maxmsteps": "0.005", "maxsteps": "100"},
    "humanoid": {"maxmsteps": "0.005", "sampleSize": "20"},
}


def test_the_suite_holds_evorobotpy2s_14_ini_files():
    assert len(SHIPPED) == 14, SHIPPED


@pytest.mark.parametrize("name", SHIPPED)
def test_each_loads_unchanged_and_runs_an_episode(name):
    config = load_config(str(INIS / f"{name}.ini"))
    policy = make_policy(config)
    try:
        episode = policy.episode(1)
        assert 0 < episode.steps <= config.policy.maxsteps
    finally:
        policy.close()


@pytest.mark.slow
@pytest.mark.parametrize("name", SHIPPED)
def test_each_trains_for_a_short_budget_and_its_result_replays(name, es, tmp_path):
    config = load_config(str(INIS / f"{name}.ini"))
    overrides = SHORT.get(name, {"maxmsteps": "0.005"})
    args = [x for k, v in overrides.items() for x in ("--set", f"{k}={v}")]
    run = tmp_path / "run"
    proc = es("-f", INIS / f"{name}.ini", "-s", 1, "-o", run, *args)
    assert proc.returncode == 0, proc.stderr
    if config.exp.algo in ("coevo", "coevo2"):
        agent = run / "S1G2.npy"
    else:
        agent = run / "bestgS1.npy"
        assert (run / "statS1.npy").exists() and (run / "S1.fit").exists()
    replay = es("-t", agent)
    assert replay.returncode == 0 and "Average Fitness" in replay.stdout, replay.stderr
