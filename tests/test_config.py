"""The ini loader and es.py's handling of bad input: message, exit status, no traceback."""

import dataclasses
import re
from pathlib import Path

import pytest

from evorobotpy2.algorithms import ALGORITHMS
from evorobotpy2.config import ini_page, load_config
from evorobotpy2.errors import ConfigError
from evorobotpy2.policies import POLICIES

GOOD = """
[EXP]
environment = CartPole-v1

[ALGO]
maxmsteps = 0.05
sampleSize = 5

[POLICY]
nhiddens = 5
"""


ROOT = Path(__file__).resolve().parent.parent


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
    assert cfg.exp.algo == "OpenAI-ES" and cfg.algorithm is ALGORITHMS["OpenAI-ES"]
    assert cfg.policy.kind == "evonet"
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
        (GOOD + "architecture = 4\n", ["architecture = 4", "valid values: 0, 1, 2, 3"]),
        (GOOD + "nrobots = 0\n", ["nrobots = 0", ">= 1"]),
        (GOOD + "nbins = 3\n", ["nbins = 3", "valid values: 1"]),
        (GOOD + "heterogeneous = 2\n", ["heterogeneous = 2", "valid values: 0, 1"]),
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
    with pytest.raises(ConfigError, match=re.escape(str(path))) as info:
        load_config(path)
    message = str(info.value)
    for fragment in fragments:
        assert fragment in message


def test_es_py_exits_2_on_a_bad_key_without_traceback(write_ini, es):
    path = write_ini(GOOD + "bogus = 3\n")
    proc = es("-f", path, "-s", 1)
    assert proc.returncode == 2
    assert "Traceback" not in proc.stderr
    assert f"{path} [POLICY] bogus = 3: unknown key" in proc.stderr
    assert proc.stdout == ""


def test_es_py_exits_2_on_a_missing_ini(tmp_path, es):
    proc = es("-f", tmp_path / "nope.ini")
    assert proc.returncode == 2
    assert "nope.ini: configuration file not found" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_es_py_exits_2_on_an_unknown_environment(write_ini, es):
    path = write_ini("[EXP]\nenvironment = CartPol-v1\n")
    proc = es("-f", path)
    assert proc.returncode == 2
    assert "[EXP] environment = CartPol-v1: cannot make" in proc.stderr
    assert "CartPole-v1" in proc.stderr  # the close match
    assert "Traceback" not in proc.stderr
    # EVOROBOTPY2_TRACEBACK=1: the same status and line, after the traceback and its cause.
    shown = es("-f", path, env_extra={"EVOROBOTPY2_TRACEBACK": "1"})
    assert shown.returncode == 2 and shown.stderr.startswith("Traceback")
    assert "gymnasium.error" in shown.stderr  # the cause: gymnasium's own error
    assert "direct cause of the following exception" in shown.stderr
    assert shown.stderr.rstrip().splitlines()[-1] == proc.stderr.rstrip()


def test_es_py_exits_2_on_bad_flags(write_ini, es):
    path = write_ini(GOOD)
    assert es("-f", path, "-s", "x").returncode == 2
    assert es("-f", path, "-n", "0").returncode == 2
    proc = es("-s", "1")
    assert proc.returncode == 2 and "-f INI is required to train" in proc.stderr
    # -p without -g replays the initial policy (tests/test_user_files.py); a -g that names
    # no file is bad input
    proc = es("-f", path, "-p", "-g", "nothere.npy")
    assert proc.returncode == 2 and "nothere.npy" in proc.stderr


def test_an_output_folder_that_cannot_be_made_is_bad_input(write_ini, es, tmp_path):
    path = write_ini(GOOD)
    (tmp_path / "plain").write_text("x")
    target = tmp_path / "plain" / "runs"
    proc = es("-f", path, "-o", target)
    assert proc.returncode == 2, proc.stderr
    assert f"-o {target}: cannot create this folder" in proc.stderr
    assert proc.stdout == "" and "Traceback" not in proc.stderr  # before any work


def test_every_key_is_documented_once_in_docs_ini_md(root):
    page = (root / "docs" / "ini.md").read_text()
    assert page == ini_page(), "regenerate: python -m evorobotpy2.config --update docs/ini.md"
    from evorobotpy2.schema import ini_name

    policy, algo = page.split("## `[POLICY]`")[1].split("## `[ALGO]`")
    for section, classes in (
        (policy, [k.config_class for k in POLICIES.values()]),
        (algo, [a.config_class for a in ALGORITHMS.values()]),
    ):
        lines = [ln for ln in section.splitlines() if ln.startswith("`") and "|" in ln]
        lines = [ln for ln in lines if not ln.startswith("`[")]
        names = [ln.split(" (")[0] for ln in lines]
        for cls in classes:
            for f in dataclasses.fields(cls):
                assert f.metadata["doc"]
                assert f"`{ini_name(f)}`" in names
        # A key shared by several kinds or algorithms is one row; a name on two rows is
        # two keys (OpenAI-ES's saveeach saves its files, RL's writes a checkpoint).
        repeated = [ln for ln in lines if lines.count(ln) > 1]
        assert not repeated, repeated


def test_rl_algorithms_refuse_evonet_keys(write_ini):
    path = write_ini("[EXP]\nenvironment = CartPole-v1\nalgo = PPO\n[POLICY]\nnhiddens = 64\n")
    with pytest.raises(ConfigError, match=r"\[POLICY\] nhiddens = 64: unknown key.*net_arch"):
        load_config(path)
    kind = write_ini("[EXP]\nenvironment = CartPole-v1\nalgo = PPO\n[POLICY]\nkind = evonet\n")
    with pytest.raises(ConfigError, match="algo = PPO trains policies of kind sb3"):
        load_config(kind)


def test_env_kwargs_reach_the_environment_and_bad_ones_are_errors(write_ini):
    from evorobotpy2.envs import make_config_env

    ok = write_ini("[EXP]\nenvironment = SlimeVolleySymmetric-v0\nenv_kwargs = pairing=episodes\n")
    env = make_config_env(load_config(ok))
    assert env.unwrapped.pairing == "episodes"
    env.close()
    for text, fragment in (
        ("pairing=games", "pairing must be one of serves, episodes"),
        ("pairng=episodes", "unexpected keyword argument 'pairng'"),
        ("pairing", "'pairing' is not NAME=VALUE"),
    ):
        bad = write_ini(
            f"[EXP]\nenvironment = SlimeVolleySymmetric-v0\nenv_kwargs = {text}\n", "bad.ini"
        )
        with pytest.raises(ConfigError, match=r"\[EXP\] env_kwargs = ") as info:
            make_config_env(load_config(bad))
        assert fragment in str(info.value)


def test_overrides_go_to_the_section_that_has_the_key(write_ini):
    path = write_ini(GOOD)
    cfg = load_config(path, {"maxmsteps": "0.2", "episodes": "3", "POLICY.nhiddens": "7"})
    assert (cfg.algo.maxmsteps, cfg.policy.episodes, cfg.policy.nhiddens) == (0.2, 3, 7)
    with pytest.raises(ConfigError, match="no section of algo = OpenAI-ES has this key"):
        load_config(path, {"n_steps": "5"})
    with pytest.raises(ConfigError, match="not an integer"):
        load_config(path, {"episodes": "many"})
    assert load_config(path, optional={"n_steps": "5"}).algo.maxmsteps == 0.05


def test_ini_text_reads_back_to_the_same_configuration(write_ini, root):
    for ini in (
        "hopper.ini",
        "study/hopper_v0_ppo.ini",
        "study/slimevolley_symmetric_supersymmetric_es.ini",
    ):
        cfg = load_config(root / "ini" / ini)
        again = load_config(write_ini(cfg.ini_text(), name="again.ini"))
        assert again.as_dict() == cfg.as_dict()


def test_every_study_ini_loads(root):
    inis = sorted((root / "ini" / "study").glob("*.ini"))
    assert len(inis) >= 40
    algos = {load_config(p).exp.algo for p in inis}
    assert algos == {"OpenAI-ES", "PPO", "TD3", "SAC"}


# ---------------------------------------------------------------------- missing extras
def test_without_the_rl_extra_the_error_says_what_to_install(write_ini, ppo_ini, es, tmp_path):
    # stable-baselines3 made unimportable in the child process, as on a machine without it.
    hide = tmp_path / "hide"
    hide.mkdir()
    (hide / "sitecustomize.py").write_text("import sys\nsys.modules['stable_baselines3'] = None\n")
    proc = es(
        "-f", write_ini(ppo_ini(0.01)), "-o", tmp_path / "out", env_extra={"PYTHONPATH": str(hide)}
    )
    assert proc.returncode == 2, proc.stderr
    assert "the rl extra" in proc.stderr and "pip install" in proc.stderr
    assert "Traceback" not in proc.stderr


def test_without_the_atari_extra_the_error_names_it(write_ini, es, tmp_path):
    hide = tmp_path / "hide"
    hide.mkdir()
    (hide / "sitecustomize.py").write_text("import sys\nsys.modules['ale_py'] = None\n")
    ini = write_ini((ROOT / "ini" / "study" / "breakout_es.ini").read_text())
    proc = es("-f", ini, "-o", tmp_path / "out", env_extra={"PYTHONPATH": str(hide)})
    assert proc.returncode == 2, proc.stderr
    assert "the atari extra" in proc.stderr and "Traceback" not in proc.stderr
