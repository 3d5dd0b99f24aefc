"""The README's commands run as written, in the order shown, from a fresh folder (the
install line aside: the suite runs in the installed project)."""

import os
import re
import shlex
import subprocess
import sys
from pathlib import Path

import pytest

BIN = Path(__file__).resolve().parent.parent / "bin"


def fenced(root, heading):
    """The shell lines of the first fenced block under README heading ``heading``, with
    their comments."""
    text = (root / "README.md").read_text()
    section = text.split(f"## {heading}\n", 1)[1].split("\n## ", 1)[0]
    block = re.search(r"```\n(.*?)```", section, re.S).group(1)
    return [line.split("  #")[0].strip() for line in block.splitlines() if line.strip()]


def run_line(line, cwd):
    """One README line, its command taken from bin/ (as the installed scripts are)."""
    argv = shlex.split(line)
    if argv[0].endswith(".py"):
        argv = [sys.executable, str(BIN / argv[0]), *argv[1:]]
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    return subprocess.run(argv, cwd=cwd, capture_output=True, text=True, timeout=600, env=env)


def test_the_quick_start_runs_as_written(root, tmp_path):
    (tmp_path / "ini").symlink_to(root / "ini")
    lines = fenced(root, "Quick start")
    assert lines[0].startswith("python -m pip install")
    for line in lines[1:]:
        proc = run_line(line, tmp_path)
        assert proc.returncode == 0, (line, proc.stderr)
    assert (tmp_path / "runs" / "cartpole" / "bestgS1.npy").exists()
    # The figures came from the archive: nothing was trained for them.
    out = tmp_path / "runs" / "study" / "figures34"
    assert (out / "hopper_box_distance.png").exists()
    tests = (out / "hopper_tests_distance.csv").read_text()
    assert "without (v5),with (v0),10,10" in tests  # the incentive's own test, 10 vs 10
    assert not list((tmp_path / "runs" / "study").glob("hopper_v*/statS*"))


def test_the_reproduction_lines_that_take_seconds_run_as_written(root, tmp_path):
    lines = fenced(root, "Reproduce the study")
    assert lines[0] == "reproduce.py list"
    proc = run_line(lines[0], tmp_path)
    assert proc.returncode == 0 and "figure6" in proc.stdout, proc.stderr


@pytest.mark.slow
def test_the_smoke_reproduction_runs_as_written(root, tmp_path):
    (line,) = [x for x in fenced(root, "Reproduce the study") if "--smoke" in x]
    proc = run_line(line, tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert (tmp_path / "runs" / "smoke" / "figure2" / "hopper_curves.png").exists()
