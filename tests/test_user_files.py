"""The user's ini is never written (issue 62, point 1): es.py --set in the ini's own folder
(evorobotpy2's habit, the default -o .) keeps the resolved settings in a file of its own,
and the one-configuration-per-folder rule compares a run's settings with the runs already
there, naming both files and what differs (point 2)."""

from pathlib import Path

import numpy as np

from evorobotpy2.config import load_config
from evorobotpy2.results import STAT_COLUMNS, read_stat

INIS = Path(__file__).parent / "data" / "evorobotpy2_inis"


def _bestgfit(folder: Path, seed: int) -> float:
    return float(
        np.max(read_stat(str(folder / f"statS{seed}.npy"))[:, STAT_COLUMNS.index("bestgfit")])
    )


def test_set_in_the_inis_own_folder_leaves_the_ini_as_it_was(cartpole_ini, es, tmp_path):
    """A budget key and a non-budget key set in the ini's folder with the default -o: the
    ini's bytes stay, the run trains with the --set values, a later plain run there is
    refused by name, and one elsewhere trains with the file's own values."""
    ini = tmp_path / "cartpole.ini"
    ini.write_text("# my notes on this cart-pole\n" + cartpole_ini(5.0))
    before = ini.read_bytes()
    short = ["--set", "maxmsteps=0.005"]
    proc = es("-f", "cartpole.ini", "-s", 1, *short, "--set", "maxsteps=50", cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert ini.read_bytes() == before
    resolved = tmp_path / "cartpole.resolved.ini"
    assert "cartpole.ini with --set maxmsteps=0.005 --set maxsteps=50" in resolved.read_text()
    ran = load_config(str(resolved))
    assert (ran.algo.maxmsteps, ran.policy.maxsteps) == (0.005, 50)
    assert 5000 <= read_stat(str(tmp_path / "statS1.npy"))[-1, 0] < 10000
    assert _bestgfit(tmp_path, 1) <= 50  # episodes of 50 steps at most: the --set value
    # The replay beside the runs reads what ran.
    replay = es("-t", "bestgS1.npy", cwd=tmp_path)
    assert replay.returncode == 0 and "cartpole.resolved.ini" in replay.stdout, replay.stderr
    # A plain run in that folder would mix two configurations: refused, naming both.
    plain = es("-f", "cartpole.ini", "-s", 2, *short, cwd=tmp_path)
    assert plain.returncode == 2
    assert "cartpole.resolved.ini there describes other settings than cartpole.ini" in plain.stderr
    assert "[POLICY] maxsteps: 1000 in cartpole.ini" in plain.stderr
    assert "50 in cartpole.resolved.ini" in plain.stderr
    assert ini.read_bytes() == before
    # Elsewhere the file's own values train (episodes of up to 1,000 steps).
    elsewhere = es("-f", ini, "-s", 1, *short, "-o", tmp_path / "elsewhere")
    assert elsewhere.returncode == 0, elsewhere.stderr
    assert _bestgfit(tmp_path / "elsewhere", 1) > 50
    assert ini.read_bytes() == before


def test_a_budget_set_then_a_plain_run_share_the_inis_folder(cartpole_ini, es, tmp_path):
    """Only the budget differs: the same configuration, so a plain run may follow a
    --set maxmsteps run in the ini's folder, and trains the file's own budget."""
    ini = tmp_path / "cartpole.ini"
    ini.write_text(cartpole_ini(0.01))
    before = ini.read_bytes()
    assert (
        es("-f", "cartpole.ini", "-s", 1, "--set", "maxmsteps=0.003", cwd=tmp_path).returncode == 0
    )
    proc = es("-f", "cartpole.ini", "-s", 2, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert ini.read_bytes() == before
    assert read_stat(str(tmp_path / "statS1.npy"))[-1, 0] < 6000
    assert read_stat(str(tmp_path / "statS2.npy"))[-1, 0] >= 10000


def test_set_on_a_coevolution_ini_in_its_folder(es, tmp_path):
    """evorobotpy2's ErStaybehind.ini with --set ngenerations (not a budget key) in its own
    folder: once refused as another configuration; now it trains those generations and the
    file is as it was."""
    ini = tmp_path / "ErStaybehind.ini"
    ini.write_bytes((INIS / "ErStaybehind.ini").read_bytes())
    before = ini.read_bytes()
    tiny = {"popsize": 4, "selsize": 2, "samplesize": 2, "ngenerations": 1, "maxsteps": 30}
    args = [x for k, v in tiny.items() for x in ("--set", f"{k}={v}")]
    proc = es("-f", "ErStaybehind.ini", "-s", 1, *args, cwd=tmp_path)
    assert proc.returncode == 0, proc.stderr
    assert ini.read_bytes() == before
    assert (tmp_path / "S1G1.npy").exists() and not (tmp_path / "S1G2.npy").exists()
    assert load_config(str(tmp_path / "ErStaybehind.resolved.ini")).algo.ngenerations == 1
