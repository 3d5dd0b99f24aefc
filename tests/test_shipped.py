"""The shipped ini files, reachable from anywhere: listed, found by name, copied out, and
named in the error when an ini of that name is missing (:mod:`evorobotpy2.shipped`)."""

import subprocess
import sys

import pytest

import evorobotpy2 as er
from evorobotpy2 import shipped
from evorobotpy2.errors import ConfigError, InputError


def test_the_shipped_inis_are_found_by_path_or_name():
    names = shipped.names()
    assert names[:2] == ["ant.ini", "bipedal_hardcore_v3.ini"] and "study/hopper_v5.ini" in names
    assert shipped.find("study/hopper_v5.ini").endswith("ini/study/hopper_v5.ini")
    assert shipped.find("ini/study/hopper_v5.ini") == shipped.find("hopper_v5.ini")
    # A name both folders have is the top folder's when given bare.
    assert shipped.find("bipedal_hardcore_v3.ini").endswith("ini/bipedal_hardcore_v3.ini")
    assert shipped.find("nothere.ini") is None


def test_a_missing_ini_says_which_command_copies_it(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError, match=r"python -m evorobotpy2 ini hopper\.ini \. copies it"):
        er.load_config("hopper.ini")
    with pytest.raises(ConfigError, match=r"study/hopper_v0\.ini runs copies it there"):
        er.load_config("runs/hopper_v0.ini")
    with pytest.raises(ConfigError, match=r"ini lists the ini files the package ships"):
        er.load_config("nothere.ini")


def test_copying_one_out_and_listing_them(tmp_path):
    run = lambda *a: subprocess.run(  # noqa: E731
        [sys.executable, "-m", "evorobotpy2", "ini", *map(str, a)],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    listed = run()
    assert listed.returncode == 0
    assert any(
        line.startswith("cartpole.ini ") and "CartPole-v1" in line
        for line in listed.stdout.splitlines()
    )
    copied = run("study/hopper_v5.ini", "mine")
    assert copied.returncode == 0, copied.stderr
    assert (tmp_path / "mine" / "hopper_v5.ini").read_text() == open(
        shipped.find("study/hopper_v5.ini")
    ).read()
    again = run("study/hopper_v5.ini", "mine")
    assert again.returncode == 2 and "exists already (not overwritten)" in again.stderr
    with pytest.raises(InputError, match="ships no ini of that name"):
        shipped.copy_out("nothere.ini", str(tmp_path))
