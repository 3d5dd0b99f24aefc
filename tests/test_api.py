"""The Python API the package exports, and the README's example of it, run as written."""

import os
import re
import subprocess
import sys

import evorobotpy2 as er
from evorobotpy2.results import read_stat


def readme_example(root):
    text = (root / "README.md").read_text()
    section = text.split("## From Python", 1)[1].split("\n## ", 1)[0]
    (code,) = re.findall(r"```python\n(.*?)```", section, re.S)
    return code


def test_the_package_exports_the_api_with_docstrings():
    for name in ("load_config", "train", "load_agent", "replay", "postevaluate", "compare"):
        function = getattr(er, name)
        assert callable(function) and function.__doc__ and function.__annotations__, name
    assert set(er.__all__) >= {"train", "replay"}


def test_the_readme_example_runs_as_written(root, tmp_path):
    (tmp_path / "ini").symlink_to(root / "ini")
    script = tmp_path / "example.py"
    script.write_text(readme_example(root))
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    proc = subprocess.run(
        [sys.executable, str(script)], cwd=tmp_path, capture_output=True, text=True, env=env
    )
    assert proc.returncode == 0, proc.stderr
    assert re.search(r"^Simulation time: .* steps/s", proc.stdout, re.M)
    printed = re.search(r"^replay: (\S+) over 3 episodes", proc.stdout, re.M).group(1)
    runs = tmp_path / "runs"
    # The replay is es.py's, the files are es.py's (the ini copied beside them).
    for folder in ("cartpole", "cartpole_standard"):
        assert (runs / folder / "cartpole.ini").exists()
        assert read_stat(str(runs / folder / "statS1.npy"))[-1, 0] >= 100000
    es = subprocess.run(
        [sys.executable, str(root / "bin" / "es.py"), "-t", "runs/cartpole/bestgS1.npy"],
        cwd=tmp_path,
        capture_output=True,
        text=True,
    )
    assert f"{float(es.stdout.split('Average Fitness ')[1].split()[0]):.1f}" == printed
    assert (runs / "cartpole_vs_standard_box_fitness.png").stat().st_size > 1000
    rows = (runs / "post.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 * 5  # a header, 5 episodes of each condition's one replication


def test_train_and_load_agent_from_python(write_ini, cartpole_ini, tmp_path):
    lines = []
    result = er.train(write_ini(cartpole_ini(0.01)), seed=4, outdir=tmp_path, progress=lines.append)
    assert result.steps >= 10000 and lines and lines[-1].startswith("Seed 4 (100.0%)")
    agent = er.load_agent(tmp_path / "bestgS4.npy")
    try:
        episode = agent.episode(4 + 100000)
    finally:
        agent.close()
    # The replay's first episode is that one (seed + 100000), through the same loader.
    replayed = er.replay(tmp_path / "bestgS4.npy", seed=4, episodes=1)
    assert replayed.episodes[0] == episode and episode.steps > 0


def test_no_submodule_hides_an_exported_function():
    """A package's submodule binds over the package attribute of its name when imported:
    none may be named like an exported function."""
    import importlib
    import pkgutil

    for _, name, _ in pkgutil.walk_packages(er.__path__, "evorobotpy2."):
        if name.endswith("__main__"):
            continue
        try:
            importlib.import_module(name)
        except ModuleNotFoundError as exc:  # a module of a missing extra
            if exc.name.split(".")[0] not in ("torch", "stable_baselines3", "ale_py", "imageio"):
                raise
    for name in er.__all__:
        assert callable(getattr(er, name)) and not isinstance(getattr(er, name), type(importlib)), (
            f"evorobotpy2.{name} is {getattr(er, name)!r} after importing every submodule"
        )


def test_replay_twice_in_a_row(write_ini, cartpole_ini, tmp_path):
    er.train(write_ini(cartpole_ini(0.004)), seed=1, outdir=tmp_path)
    first = er.replay(tmp_path / "bestgS1.npy", episodes=1, echo=None)
    second = er.replay(tmp_path / "bestgS1.npy", episodes=1, echo=None)
    assert first.episodes == second.episodes


def test_a_missing_path_is_said_first(tmp_path, es, run_bin):
    import pytest

    from evorobotpy2.errors import InputError

    gone = tmp_path / "runs" / "nothere.npy"
    with pytest.raises(InputError, match=r"nothere\.npy: no such file$"):
        er.replay(gone)
    with pytest.raises(InputError, match=r"nothere\.npy: no such file$"):
        er.load_agent(gone)
    with pytest.raises(InputError, match=r"nowhere: no such folder$"):
        er.postevaluate([tmp_path / "nowhere"], tmp_path / "p.csv")
    with pytest.raises(InputError, match=r"nowhere: no such folder$"):
        er.compare([tmp_path / "nowhere"], tmp_path / "c")
    proc = es("-t", gone)
    assert proc.returncode == 2 and proc.stderr.strip().endswith("nothere.npy: no such file")
    proc = run_bin("postevaluate.py", tmp_path / "nowhere")
    assert proc.returncode == 2 and "nowhere: no such folder" in proc.stderr
