"""The analysis plan (evorobotpy2/report/plan.py): every claim names its rules, every
amendment has its way back and shows its earlier answers, the primary answer follows the
stated principle, and each rule's commit is in the history with its date."""

from __future__ import annotations

import dataclasses
import os
import shutil
import subprocess

import numpy as np
import pytest

from evorobotpy2.report import claims, plan, planpage
from evorobotpy2.report.inventory import CLAIMS

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
DATA = os.path.join(ROOT, "docs", "data")


def test_every_claim_names_rules_of_the_plan():
    for c in CLAIMS:
        assert c.rules, f"{c.claim}: no rule named"
        unknown = [k for k in c.rules if k not in plan.RULES]
        assert not unknown, f"{c.claim}: {unknown} not in the plan"
    used = {k for c in CLAIMS for k in c.rules}
    # a rule no row uses is either amended away everywhere (V1) or a new row's (N1)
    idle = {k for k in plan.RULES if k not in used}
    assert idle <= {"V1", "S3"} | {r.amends for r in plan.RULES.values()}


def test_every_amendment_has_a_way_back_to_a_rule_of_the_plan():
    for r in plan.RULES.values():
        if r.amends:
            assert r.amends in plan.RULES and r.revert is not None and r.why
    with pytest.raises(ValueError, match="no way back"):
        plan.Rule("Z9", "answer", "x", "abc", "2026-12-22", "y", False, amends="A1")


def test_the_primary_rules_keep_every_overriding_amendment_and_no_other():
    for c in CLAIMS:
        first = plan.to_primary(c)
        for k in first.rules:
            r = plan.RULES[k]
            assert not r.amends or r.overrides, f"{c.claim}: {k} should be taken back"
        # an overriding amendment the row uses stays
        for k in c.rules:
            if plan.RULES[k].overrides:
                assert k in first.rules


def test_taking_back_h2_puts_the_head_to_heads_into_figures_3_4s_family():
    (h2h,) = [
        c for c in CLAIMS if c.claim.startswith("Without the incentive") and "Hopper" in c.claim
    ]
    assert h2h.family == "head-to-head"
    assert plan.to_primary(h2h).family == "figures 3-4"
    assert plan.reverted(h2h, "H2").rules.count("H1") == 1


@pytest.mark.skipif(not os.path.isdir(DATA), reason="needs docs/data")
def test_rows_with_amended_rules_show_both_answers_and_the_plan_their_changes():
    rows = claims.evaluate(DATA)
    amended = [r for r in rows if r.rules != r.claim.rules]
    assert amended, "some rows use an amendment that is not primary"
    now = {r.claim.claim: r for r in claims._answered(DATA, CLAIMS, claims._measured(DATA, CLAIMS))}
    for r in amended:
        # shown beside unless the amended rules answer the same
        same = now[r.claim.claim].answer == r.answer
        assert (r.amended is None) == same, r.claim.claim
    amended = [r for r in amended if r.amended is not None]
    table = claims.table(DATA, lambda conditions, held=0, done=None: 0.0)
    for r in amended:
        assert r.amended is not None and r.amended.text in table
    section = planpage.section(DATA)
    for r in plan.RULES.values():
        assert f'<a id="{plan.anchor(r.key)}"></a>**{r.key}**' in section
        if r.amends:
            entry = section.split(f"**{r.key}**")[1].split("\n")[0]
            assert "Answers it changed" in entry or "It changes no answer" in entry
    # the Walker2D stand-still row: the first rules' answer, the amended one beside
    (walker,) = [r for r in rows if r.claim.claim.endswith("stand still, Walker2D")]
    assert walker.answer.word == "inconclusive" and walker.amended is not None


@pytest.mark.skipif(
    shutil.which("git") is None or not os.path.isdir(os.path.join(ROOT, ".git")),
    reason="needs git and the project's history",
)
def _git_show(commit: str, form: str) -> str:
    """``git show -s --format=FORM`` of ``commit`` ("" when it is not in the history)."""
    out = subprocess.run(
        ["git", "show", "-s", f"--format={form}", "--date=short", commit],
        cwd=ROOT,
        capture_output=True,
        text=True,
    )
    return out.stdout.strip() if out.returncode == 0 else ""


def test_every_rule_was_fixed_by_a_commit_of_the_history_on_its_date_before_or_after_its_data():
    for r in plan.RULES.values():
        day = _git_show(r.commit, "%ad")
        assert day, f"{r.key}: commit {r.commit} not in the history"
        assert day == r.date, f"{r.key}: {r.commit} is of {day}"
    assert set(plan.FIRST_DATA) == set(plan.RULES)
    for r in plan.RULES.values():
        data = _git_show(plan.FIRST_DATA[r.key], "%ct")
        assert data, f"{r.key}: data commit {plan.FIRST_DATA[r.key]} not in the history"
        before = int(_git_show(r.commit, "%ct")) < int(data)
        assert before == r.before, f"{r.key}: before the data is {before}, the plan says {r.before}"
    for c in plan.CORRECTIONS:
        assert _git_show(c.commit, "%ad") == c.date, f"correction of {c.row}: {c.commit}"


def test_a_rule_named_by_no_claim_cannot_enter_a_claim():
    c = dataclasses.replace(CLAIMS[3], rules=("Q7",))
    with pytest.raises(KeyError):
        plan.to_primary(c)


def _games(path, scores):
    from evorobotpy2.analysis import CSV_FIELDS, write_csv

    rows = [
        {"condition": c, "seed": s, "episode": k, "fitness": x, "steps": 600, "distance": "nan"}
        for (c, s), xs in scores.items()
        for k, x in enumerate(xs)
    ]
    write_csv(str(path), rows, CSV_FIELDS)


def test_the_added_slime_head_to_head_and_the_thesis_read_the_same_test(tmp_path):
    """PPO's finished agents against OpenAI-ES's best agents, one value per replication
    (the mean score of its games), rank-sum, Holm in the added family; section 6's thesis
    (Y2) answers from that row."""
    from scipy.stats import mannwhitneyu

    from evorobotpy2.report import headtohead

    ppo = {("PPO-1, standard game", s): [x, x + 1] for s, x in ((1, -2.0), (2, -1.0), (3, -3.0))}
    _games(tmp_path / "slime_ppo_standard_posteval.csv", ppo)
    es = {("standard game, standard", s): [-5.0, -4.0 - s / 20] for s in range(1, 11)}
    for name in ("posteval", "initial"):
        _games(tmp_path / f"protocol2_survival_lives_{name}.csv", es)
    got = {r.claim.claim: r for r in claims.evaluate(str(tmp_path))}
    row = got["PPO outscores OpenAI-ES on the standard Slime Volley"]
    means = [-1.5, -0.5, -2.5], [float(np.mean(v)) for v in es.values()]
    # protocol 2's (iii) is the score: fitness less 0.01 per step under survival-lives
    scores = [m - 6.0 for m in means[1]]
    assert row.measurement.p == pytest.approx(mannwhitneyu(means[0], scores).pvalue)
    assert row.measurement.n == "3 vs 10" and row.measurement.direction
    # the only member of the family with data: Holm leaves its p
    assert row.adjusted == pytest.approx(row.measurement.p)
    thesis = got[
        "PPO tolerates environmental variation better than OpenAI-ES (PPO learns the standard "
        "game, OpenAI-ES does not)"
    ]
    assert thesis.rules[0] == "Y2"
    assert thesis.answer.word == ("yes" if row.adjusted < 0.05 else "inconclusive")
    assert headtohead.family(str(tmp_path))["slime standard"][1] == pytest.approx(row.adjusted)


def test_sample_efficiency_reads_hopper_v0_first_and_v5_amended(tmp_path):
    """M3 (first: Hopper v0) gives the primary answer, M4 (Hopper v5, where both walk) the
    amended one; each reads only its own version's rows."""
    from evorobotpy2.analysis import write_csv
    from evorobotpy2.report import derived

    rows = []
    for version, es_steps in (("v0", 1_900_000), ("v5", 300_000)):
        for seed in range(1, 11):
            steps = es_steps + 1000 * seed
            rows.append(
                {"condition": f"OpenAI-ES {version}", "seed": seed, "level": 1000.0,
                 "steps": steps, "reached": 1, "budget": 2_000_000, "post_steps_max": 0}
            )  # fmt: skip
        for seed in range(1, 4):
            rows.append(
                {"condition": f"PPO-1 {version}", "seed": seed, "level": 1000.0,
                 "steps": 1_000_000 + seed, "reached": 1, "budget": 2_000_000,
                 "post_steps_max": 0}
            )  # fmt: skip
    write_csv(str(tmp_path / derived.STEPS_TO_LEVEL), rows, derived.STEPS_FIELDS)
    (row,) = [r for r in claims.evaluate(str(tmp_path)) if "environment steps" in r.claim.claim]
    assert "M3" in row.rules and "M4" in row.amended_rules
    assert "(Hopper v0)" in row.measurement.text and row.measurement.direction
    assert row.amended is not None
    # on v5 OpenAI-ES reaches the level first, significantly: the amended answer is no
    assert row.amended.word == "no" and row.answer.word != "no"


def test_s2_reads_the_exact_rank_sum_p_where_no_value_is_tied():
    from scipy.stats import mannwhitneyu

    from evorobotpy2 import stats
    from evorobotpy2.report.verdicts import Measurement

    a, b = [float(x) for x in range(10, 20)], [x + 0.5 for x in range(0, 10)]
    t = stats.rank_sum(a, b)
    assert t.exact_pvalue == pytest.approx(mannwhitneyu(a, b, method="exact").pvalue)
    assert t.exact_pvalue < t.pvalue  # the approximation's p is the larger here
    assert stats.rank_sum([1.0, 2.0, 2.0], [2.0, 3.0, 4.0]).exact_pvalue is None  # ties
    g = Measurement(
        "x", "difference", True, "rank-sum", "10 vs 10", t.pvalue, p_exact=t.exact_pvalue
    )
    first = dataclasses.replace(CLAIMS[3], rules=("S1",))
    amended = dataclasses.replace(CLAIMS[3], rules=("S1", "S2"))
    assert claims._variant(first, g).p == t.pvalue
    assert claims._variant(first, g).test == "rank-sum, normal approx."
    assert claims._variant(amended, g).p == t.exact_pvalue
    assert claims._variant(amended, g).test == "rank-sum, exact"


def _rendered(cell: str) -> str:
    import re

    cell = re.sub(r"\[([^\]]*)\]\([^)]*\)", r"\1", cell)  # a link reads as its text
    cell = re.sub(r'<a id="[^"]*"></a>', "", cell)
    return cell.replace("**", "").strip()


def test_no_cell_of_the_results_page_is_over_150_characters():
    """A page a reader of the study reads in ten minutes: the rest goes to the notes."""
    page = os.path.join(ROOT, "docs", "results.md")
    long = []
    for number, line in enumerate(open(page, encoding="utf-8"), 1):
        if " | " in line and not line.startswith("---"):
            long += [(number, len(c)) for c in map(_rendered, line.split(" | ")) if len(c) > 150]
    assert not long, f"cells over 150 characters (line, length): {long}"


def test_in_short_names_claims_of_the_table_and_says_each_answer():
    from evorobotpy2.report import inshort

    titles = {c.claim for c in CLAIMS}
    for _, findings in inshort.FINDINGS:
        for claim, yes, no in findings:
            assert claim in titles, claim
            assert yes and no and yes != no
    if os.path.isdir(DATA):
        text = inshort.sentences(DATA)
        assert text.count("- **") == len(inshort.FINDINGS)
        assert "openAI" not in text and "pPO" not in text


def test_the_mirror_rows_join_figures_3_4s_family_and_feed_the_superiority_synthesis(tmp_path):
    """Figure 4's mirror: PPO's v0 agents against OpenAI-ES's v0 agents on the distance,
    rank-sum (S1's p, S2's exact one beside), corrected in figures 3-4's family (H1); the
    superiority synthesis says no when one algorithm is ahead in every head-to-head."""
    from scipy.stats import mannwhitneyu

    from evorobotpy2.analysis import CSV_FIELDS, write_csv

    def episodes(groups):
        return [
            {"condition": c, "seed": s, "episode": 0, "fitness": d, "steps": 1000, "distance": d}
            for c, values in groups.items()
            for s, d in enumerate(values, 1)
        ]

    es = [0.1 * k for k in range(1, 11)]
    ppo = [20.0 + k for k in range(1, 5)]
    for robot in ("hopper", "walker2d"):
        rows = episodes({"OpenAI-ES v0": es, "PPO-1 v0": ppo})
        write_csv(str(tmp_path / f"figures34_{robot}_posteval.csv"), rows, CSV_FIELDS)
    got = {r.claim.claim: r for r in claims.evaluate(str(tmp_path))}
    hopper = got["With the incentive, PPO travels farther than OpenAI-ES, Hopper"]
    assert hopper.claim.family == "figures 3-4"
    assert hopper.measurement.test == "rank-sum, normal approx."
    assert hopper.measurement.p == pytest.approx(mannwhitneyu(ppo, es).pvalue)
    assert hopper.measurement.p_exact == pytest.approx(mannwhitneyu(ppo, es, method="exact").pvalue)
    # the only rows of figures 3-4 with data here: Holm over the two mirror rows
    assert hopper.adjusted == pytest.approx(2 * hopper.measurement.p)
    assert hopper.answer.word == "yes"
    superiority = got[
        "Neither algorithm is generally superior (each is ahead in some head-to-head)"
    ]
    assert superiority.answer.word == "no" and "PPO is ahead" in superiority.answer.reason
