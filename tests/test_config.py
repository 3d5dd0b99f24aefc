"""The ini loader and es.py's handling of bad input: message, exit status, no traceback."""

import dataclasses

import pytest

from conftest import ROOT, run_es
from evorobotpy2.config import (
    OpenAIESConfig,
    PolicyConfig,
    all_markdown_tables,
    load_config,
)
from evorobotpy2.errors import ConfigError

GOOD = """
[EXP]
environment = CartPole-v1

[ALGO]
maxmsteps = 0.05
sampleSize = 5

[POLICY]
nhiddens = 5
"""


def test_defaults_are_evorobotpy2s(write_ini):
    cfg = load_config(write_ini("[EXP]\nenvironment = CartPole-v1\n"))
    p, a = cfg.policy, cfg.algo
    assert (p.episodes, p.pepisodes, p.maxsteps, p.nhiddens, p.nlayers) == (1, 0, 1000, 50, 1)
    assert (p.bias, p.out_type, p.architecture, p.afunction, p.winit) == (0, 2, 0, 2, 0)
    assert (p.action_noise, p.action_noise_range, p.normalize, p.clip, p.wrange) == (
        0,
        0.01,
        0,
        0,
        1.0,
    )
    assert (p.nrobots, p.heterogeneous, p.nbins) == (1, 0, 1)
    assert (a.maxmsteps, a.stepsize, a.noisestddev, a.samplesize) == (1.0, 0.01, 0.02, 20)
    assert (a.wdecay, a.symseed, a.saveeach) == (0, 1, 60.0)
    assert cfg.exp.algo == "OpenAI-ES"
    assert cfg.post_episodes == 1


def test_keys_are_case_insensitive_and_decimals_allowed(write_ini):
    cfg = load_config(
        write_ini(
            "[EXP]\nEnvironment = CartPole-v1\nalgo = openai-es\n"
            "[ALGO]\nNOISESTDDEV = 0.05\nsamplesize = 7\nmaxmsteps = 0.05\nsaveeach = 0.05\n"
        )
    )
    assert cfg.algo.noisestddev == 0.05 and cfg.algo.samplesize == 7
    assert cfg.algo.maxmsteps == 0.05 and cfg.exp.algo == "OpenAI-ES"


@pytest.mark.parametrize(
    "text,fragments",
    [
        (GOOD + "bogus = 3\n", ["[POLICY]", "bogus = 3", "unknown key", "nhiddens", "episodes"]),
        (GOOD + "nhidens = 3\n", ["did you mean nhiddens"]),
        (
            GOOD.replace("sampleSize = 5", "sampleSize = lots"),
            ["[ALGO]", "sampleSize = lots", "integer"],
        ),
        (GOOD.replace("maxmsteps = 0.05", "maxmsteps = -1"), ["maxmsteps = -1", "> 0"]),
        (GOOD + "architecture = 1\n", ["architecture = 1", "recurrent", "valid values: 0"]),
        (GOOD + "nrobots = 2\n", ["nrobots = 2", "valid values: 1"]),
        (GOOD + "nbins = 3\n", ["nbins = 3", "valid values: 1"]),
        (GOOD + "heterogeneous = 1\n", ["heterogeneous = 1"]),
        (GOOD + "action_noise = 3\n", ["action_noise = 3", "valid values: 0, 1, 2"]),
        (GOOD + "[EXTRA]\nx = 1\n", ["unknown section [EXTRA]", "[EXP], [POLICY], [ALGO]"]),
        (GOOD.replace("CartPole-v1", "CartPole-v1\nalgo = CMA-ES"), ["algo = CMA-ES", "OpenAI-ES"]),
        ("[POLICY]\nnhiddens = 5\n", ["[EXP] is missing"]),
        ("[EXP]\nalgo = OpenAI-ES\n", ["environment is missing"]),
        (GOOD + "nhiddens = 6\n", ["cannot be read", "nhiddens"]),
        ("not an ini file\n", ["cannot be read"]),
    ],
)
def test_bad_ini_is_a_clear_error(write_ini, text, fragments):
    path = write_ini(text)
    with pytest.raises(ConfigError) as info:
        load_config(path)
    message = str(info.value)
    assert str(path) in message
    for fragment in fragments:
        assert fragment in message


def test_es_py_exits_2_on_a_bad_key_without_traceback(write_ini):
    path = write_ini(GOOD + "bogus = 3\n")
    proc = run_es("-f", path, "-s", 1)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert f"{path} [POLICY] bogus = 3: unknown key" in proc.stderr
    assert proc.stdout == ""


def test_es_py_exits_2_on_a_missing_ini(tmp_path):
    proc = run_es("-f", tmp_path / "nope.ini")
    assert proc.returncode == 2
    assert "nope.ini: configuration file not found" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_es_py_exits_2_on_an_unknown_environment(write_ini):
    path = write_ini("[EXP]\nenvironment = CartPol-v1\n")
    proc = run_es("-f", path)
    assert proc.returncode == 2
    assert "[EXP] environment = CartPol-v1: cannot make" in proc.stderr
    assert "CartPole-v1" in proc.stderr  # the close match
    assert "Traceback" not in proc.stderr


def test_es_py_exits_2_on_bad_flags(write_ini):
    path = write_ini(GOOD)
    assert run_es("-f", path, "-s", "x").returncode == 2
    assert run_es("-f", path, "-n", "0").returncode == 2
    assert run_es("-s", "1").returncode == 2  # -f is required
    proc = run_es("-f", path, "-p")
    assert proc.returncode == 2 and "-g" in proc.stderr


def test_every_key_is_documented_in_the_readme():
    readme = (ROOT / "README.md").read_text()
    assert all_markdown_tables() in readme, "regenerate: python -m evorobotpy2.config"
    for cls in (PolicyConfig, OpenAIESConfig):
        for f in dataclasses.fields(cls):
            assert f.metadata["doc"]


def test_every_study_ini_loads():
    inis = sorted((ROOT / "ini" / "study").glob("*.ini"))
    assert len(inis) >= 40
    algos = {load_config(p).exp.algo for p in inis}
    assert algos == {"OpenAI-ES", "PPO", "TD3", "SAC"}
