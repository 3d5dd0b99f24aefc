"""Replaying a genotype trained by evorobotpy2 gives what evorobotpy2's replay gave."""

import json
import re
from pathlib import Path

import pytest

DATA = Path(__file__).resolve().parent / "data"
REPLAY = DATA / "replay"
EXPECTED = json.loads((REPLAY / "expected.json").read_text())


@pytest.mark.parametrize("case", EXPECTED["results"], ids=lambda c: f"seed{c['seed']}")
def test_replay_of_an_evorobotpy2_genotype(case, es):
    proc = es(
        "-f", REPLAY / EXPECTED["ini"], "-s", case["seed"], "-t", REPLAY / EXPECTED["genotype"]
    )
    assert proc.returncode == 0, proc.stderr
    trials = re.findall(r"^Trial (\d+) Fit (\S+) Steps (\d+)", proc.stdout, re.M)
    assert [int(steps) for _, _, steps in trials] == [steps for _, steps in case["trials"]]
    for (_, fit, _), (expected_fit, _) in zip(trials, case["trials"], strict=True):
        assert float(fit) == pytest.approx(expected_fit, rel=1e-3, abs=1e-3)
    average = float(re.search(r"^Average Fitness (\S+)", proc.stdout, re.M).group(1))
    assert average == pytest.approx(case["average"], rel=1e-3)
