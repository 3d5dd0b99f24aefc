"""Shared helpers of the suite, as fixtures: the command lines run as a user runs them,
ini files written on the fly, and trained runs that several tests read (session-scoped, so
that each is trained once).

Tiers: the README's ``python -m pytest -q`` is the quick one (a few minutes on 2 cores);
``--slow`` adds the tests marked ``slow`` (long trainings, every shipped ini, real SLURM,
the installed wheel, long resumes); ``.ci/run`` runs both. Markers: ``slow``, ``mpi`` (real
MPI processes), and the extras a test needs: ``rl`` (stable-baselines3 and torch), ``atari``
(ale-py and torch), ``video`` (imageio and imageio-ffmpeg), ``tensorboard`` (tensorboardX
and tensorboard). A test marked with an extra
that is not installed is skipped, saying which extra to install, so that the README's
``pip install -e '.[test]'`` followed by ``python -m pytest -q`` passes on a fresh machine.
"""

import importlib.util
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
BIN = ROOT / "bin"

CARTPOLE_INI = """
[EXP]
environment = CartPole-v1

[ALGO]
maxmsteps = {budget}
sampleSize = 10
stepsize = 0.05
noiseStdDev = 0.1
symseed = {symseed}

[POLICY]
episodes = 1
pepisodes = 3
nhiddens = 10
bias = 1
out_type = 3
winit = 2
normalize = 1
clip = 1
"""

PPO_INI = """
[EXP]
environment = CartPole-v1
algo = PPO

[ALGO]
maxmsteps = {budget}
evaleach = 5000
n_steps = 256
batch_size = 64
n_epochs = 4
learning_rate = 0.001

[POLICY]
pepisodes = 3
maxsteps = 500
"""


def _run(script, *args, cwd=None, timeout=900, env_extra=None, python=sys.executable):
    env = dict(os.environ)
    env.pop("EVOROBOTPY2_TRACEBACK", None)
    env.pop("DISPLAY", None)
    env.pop("WAYLAND_DISPLAY", None)
    env.update(env_extra or {})
    return subprocess.run(
        [python, str(BIN / script), *map(str, args)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
    )


EXTRAS = {
    "rl": ("stable_baselines3", "torch"),
    "atari": ("ale_py", "torch"),
    "video": ("imageio", "imageio_ffmpeg"),
    "tensorboard": ("tensorboardX", "tensorboard"),
}


def missing(extra):
    return [m for m in EXTRAS[extra] if importlib.util.find_spec(m) is None]


def pytest_addoption(parser):
    parser.addoption(
        "--slow",
        action="store_true",
        help="also run the slow tier (tests marked slow: long trainings, SLURM, the wheel)",
    )


def pytest_collection_modifyitems(config, items):
    gone = {extra: missing(extra) for extra in EXTRAS}
    slow = config.getoption("--slow")
    for item in items:
        if not slow and item.get_closest_marker("slow"):
            item.add_marker(pytest.mark.skip(reason="the slow tier: run with --slow"))
            continue
        for extra, modules in gone.items():
            if modules and item.get_closest_marker(extra):
                reason = (
                    f"needs the {extra} extra ({', '.join(modules)} not installed): "
                    f"pip install -e '.[{extra}]'"
                )
                item.add_marker(pytest.mark.skip(reason=reason))
                break


@pytest.fixture(scope="session")
def root():
    return ROOT


@pytest.fixture(scope="session")
def data():
    return ROOT / "tests" / "data"


@pytest.fixture(scope="session")
def es():
    """es(*args, cwd=None) runs bin/es.py as a user would (no display); returns the
    CompletedProcess (text)."""
    return lambda *args, **kw: _run("es.py", *args, **kw)


@pytest.fixture(scope="session")
def run_bin():
    """run_bin(name, *args, cwd=None, env_extra=None) runs bin/NAME (no display)."""
    return _run


@pytest.fixture
def write_ini(tmp_path):
    """write_ini(text, name="test.ini") -> path of an ini file in a temporary folder."""

    def write(text, name="test.ini"):
        path = tmp_path / name
        path.write_text(textwrap.dedent(text).lstrip())
        return path

    return write


@pytest.fixture(scope="session")
def cartpole_ini():
    """cartpole_ini(budget, symseed=1) -> the text of an OpenAI-ES CartPole ini."""
    return lambda budget, symseed=1: CARTPOLE_INI.format(budget=budget, symseed=symseed)


@pytest.fixture(scope="session")
def ppo_ini():
    """ppo_ini(budget) -> the text of a PPO CartPole ini."""
    return lambda budget: PPO_INI.format(budget=budget)


def _train(tmp_path_factory, name, text, *args):
    folder = tmp_path_factory.mktemp(name)
    ini = folder / f"{name}.ini"
    ini.write_text(text)
    proc = _run("es.py", "-f", ini, *args, "-o", folder / "run")
    assert proc.returncode == 0, proc.stderr
    return folder / "run", ini, proc


@pytest.fixture(scope="session")
def cartpole_run(tmp_path_factory):
    """OpenAI-ES on CartPole, seed 1, 60,000 steps: (run folder, ini, CompletedProcess)."""
    return _train(tmp_path_factory, "cartpole", CARTPOLE_INI.format(budget=0.06, symseed=1))


@pytest.fixture(scope="session")
def two_conditions(tmp_path_factory):
    """Two small CartPole conditions (symseed 1 and 0), three replications each."""
    root = tmp_path_factory.mktemp("conditions")
    for name, symseed in (("sym", 1), ("std", 0)):
        ini = root / f"{name}.ini"
        ini.write_text(CARTPOLE_INI.format(budget=0.004, symseed=symseed))
        proc = _run("es.py", "-f", ini, "-s", 1, "-n", 3, "-o", root / name)
        assert proc.returncode == 0, proc.stderr
    return root


@pytest.fixture(scope="session")
def ppo_run(tmp_path_factory):
    """PPO on CartPole, seed 1, 20,000 steps: (run folder, ini, CompletedProcess)."""
    if missing("rl"):
        pytest.skip("needs the rl extra: pip install -e '.[rl]'")
    return _train(tmp_path_factory, "ppo", PPO_INI.format(budget=0.02))
