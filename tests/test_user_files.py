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


def test_d_writes_the_networks_own_activations_of_the_replay(cartpole_run, es, tmp_path):
    """es.py -t FILE -d (evorobotpy2's display of the neurons, headless): the CSV holds,
    step by step, the activations the network itself computed in that replay (the same
    agent replayed here with a hook on its net), and the picture is drawn from them."""
    import csv

    import evorobotpy2 as er
    from evorobotpy2.rollout import POSTEVAL_SEED_OFFSET

    run, ini, _ = cartpole_run
    proc = es("-t", run / "bestgS1.npy", "-d", "-o", tmp_path, "--set", "pepisodes=2")
    assert proc.returncode == 0, proc.stderr
    assert f"wrote {tmp_path / 'bestgS1_neurons'}.csv" in proc.stdout
    assert (tmp_path / "bestgS1_neurons.png").stat().st_size > 0
    with open(tmp_path / "bestgS1_neurons.csv") as f:
        rows = list(csv.DictReader(f))
    names = [c for c in rows[0] if c not in ("episode", "step", "robot")]
    assert names[:5] == ["input_0", "input_1", "input_2", "input_3", "hidden_0"]
    assert names[-2:] == ["output_0", "output_1"] and len(names) == 4 + 10 + 2
    agent = er.load_agent(str(run / "bestgS1.npy"))
    seen = []

    def watch(env, step, total, info):
        if step:
            seen.append(agent.policy.net.neurons.copy())

    lengths = [
        agent.episode(1 + POSTEVAL_SEED_OFFSET if k == 0 else None, watch).steps for k in range(2)
    ]
    agent.close()
    assert [int(r["episode"]) for r in rows] == [0] * lengths[0] + [1] * lengths[1]
    assert [int(r["step"]) for r in rows[: lengths[0]]] == list(range(1, lengths[0] + 1))
    written = np.array([[float(r[c]) for c in names] for r in rows])
    assert np.array_equal(written, np.array(seen))  # the same floats, not just close


def test_p_without_g_tests_the_seeds_initial_policy(cartpole_ini, es, tmp_path):
    """evorobotpy2's -p without -g: the policy seed -s starts from, replayed with evorobotpy2's
    protocol; the same numbers as the initial network a run of that seed saves."""
    from evorobotpy2.analysis import save_initial_agents

    ini = tmp_path / "cartpole.ini"
    ini.write_text(cartpole_ini(0.01))
    proc = es("-f", ini, "-p", "-s", 4, "-o", tmp_path / "out")
    assert proc.returncode == 0, proc.stderr
    assert "testing the initial policy of seed 4" in proc.stdout
    (tmp_path / "run").mkdir()
    (tmp_path / "run" / "cartpole.ini").write_bytes(ini.read_bytes())
    (path,) = save_initial_agents(str(tmp_path / "run"), [4])
    again = es("-t", path, "-s", 4)
    trials = [line for line in proc.stdout.splitlines() if line.startswith("Trial ")]
    assert len(trials) == 3  # pepisodes
    assert trials == [line for line in again.stdout.splitlines() if line.startswith("Trial ")]
    assert es("-p", "-s", 1).returncode == 2  # no ini to build the policy from


def test_p_g_finds_the_file_in_the_run_folder_and_training_refuses_d(cartpole_run, es, tmp_path):
    run, ini, _ = cartpole_run
    proc = es("-f", ini, "-p", "-g", "bestgS1.npy", "-o", run, cwd=tmp_path)
    assert proc.returncode == 0 and "Average Fitness" in proc.stdout, proc.stderr
    missing = es("-f", ini, "-p", "-g", "bestgS9.npy", "-o", run, cwd=tmp_path)
    assert missing.returncode == 2 and "bestgS9.npy: no such file" in missing.stderr
    train = es("-f", ini, "-s", 1, "-d", "-o", tmp_path / "x")
    assert train.returncode == 2 and "-d shows the network's neurons in a replay" in train.stderr


def test_training_and_replay_print_evorobotpy2s_lines_on_the_policy_and_network(es, tmp_path):
    """The lines evorobotpy2 users read to check what they configured: policy.py's
    "Policy: ..." and evonet's "Network 3->10->1 LSTM ..." (ErDpole.ini as it ships)."""
    ini = INIS / "ErDpole.ini"
    tiny = ["--set", "maxmsteps=0.002", "--set", "episodes=1", "--set", "pepisodes=1"]
    proc = es("-f", ini, "-s", 1, "-o", tmp_path, *tiny)
    assert proc.returncode == 0, proc.stderr
    lines = proc.stdout.splitlines()
    assert (
        "Policy: episodes 1 postevaluation episodes 1 maxsteps 1000 input normalization 0 "
        "nrobots 1 heterogeneous 0"
    ) in lines
    assert "Network 3->10->1 LSTM with bias linear output:tanh init:xavier" in lines
    replay = es("-t", tmp_path / "bestgS1.npy")
    assert "Network 3->10->1 LSTM with bias linear output:tanh init:xavier" in replay.stdout
