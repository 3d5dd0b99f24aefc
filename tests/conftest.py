import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
DATA = Path(__file__).resolve().parent / "data"
ES = str(ROOT / "bin" / "es.py")


def run_es(*args, cwd=None, timeout=600):
    """Run bin/es.py as a user would; return the CompletedProcess (text)."""
    env = dict(os.environ)
    env.pop("EVOROBOTPY2_TRACEBACK", None)
    return subprocess.run(
        [sys.executable, ES, *map(str, args)],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=timeout,
        env=env,
    )


@pytest.fixture
def write_ini(tmp_path):
    """write_ini(text, name="x.ini") -> path of an ini file in a temporary folder."""

    def write(text, name="test.ini"):
        path = tmp_path / name
        path.write_text(textwrap.dedent(text).lstrip())
        return path

    return write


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
