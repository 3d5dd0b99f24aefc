"""docs/results.md's report (:mod:`evorobotpy2.report`): the statistics against their
definitions, the one verdict rule, claims measured from data files with Holm's correction
within a family, protocol 2's tests, the page rendered and current, the pictures it shows,
the collection from run folders, and bad input to its command line."""

import csv
import math
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from scipy import stats as scipy_stats

from evorobotpy2 import stats
from evorobotpy2.analysis import read_csv
from evorobotpy2.errors import InputError
from evorobotpy2.report import (
    archive_tables,
    claims,
    efficiency,
    measures,
    page,
    protocol2,
    slime,
    slime_tables,
    tables,
)
from evorobotpy2.report.collect import collect
from evorobotpy2.report.draw import markdown_pictures
from evorobotpy2.report.verdicts import Measurement, behaviour, verdict

FIELDS = ["condition", "seed", "episode", "fitness", "steps", "distance"]


# ---------------------------------------------------------------------- statistics
def test_the_u_distribution_is_exact_and_the_p_values_are_scipys():
    counts = stats.u_null_counts(7, 5)
    assert sum(counts) == math.comb(12, 7) and list(counts) == list(counts[::-1])
    rng = np.random.default_rng(3)
    a, b = rng.normal(1, 1, 7), rng.normal(0, 1, 5)
    u = int(scipy_stats.mannwhitneyu(a, b, method="exact").statistic)
    exact = 2 * min(sum(counts[: u + 1]), sum(counts[u:])) / math.comb(12, 7)
    assert stats.rank_sum(a, b).pvalue == pytest.approx(exact)


def test_hodges_lehmann_shift_and_lehmanns_interval():
    rng = np.random.default_rng(1)
    a, b = rng.normal(3, 1, 10), rng.normal(0, 1, 10)
    t = stats.rank_sum(a, b)
    differences = np.sort([x - y for x in a for y in b])
    assert t.shift == pytest.approx(np.median(differences))
    # 10 vs 10: U <= 23 is the two-sided 5% region, so the interval is d(24) .. d(77)
    assert (t.interval.low, t.interval.high) == (differences[23], differences[76])
    assert 0.95 <= t.interval.level < 0.96
    assert t.superiority == pytest.approx(np.mean(differences > 0))
    assert stats.rank_sum([1, 2, 3], [4, 5, 6]).smallest_p == pytest.approx(0.1)
    assert not stats.rank_sum([1, 2, 3], [4, 5, 6]).interval.bounded  # none at 3 vs 3


def test_median_paired_difference_and_its_interval():
    t = stats.signed_rank(np.arange(1, 11), np.zeros(10))
    assert t.median_difference == 5.5
    assert (t.interval.low, t.interval.high) == (2, 9)  # order statistics 2 and 9 of 10
    assert t.interval.level == pytest.approx(1 - 2 * 11 / 1024)
    assert t.pvalue == pytest.approx(scipy_stats.wilcoxon(np.arange(1, 11)).pvalue)
    assert stats.signed_rank([1, 2, 3], [0, 0, 0]).smallest_p == pytest.approx(0.25)
    assert stats.signed_rank([1, 2], [1, 2]).pvalue == 1.0  # no difference at all


def test_a_signed_rank_rows_direction_is_the_tests_own_when_the_median_is_zero():
    """Game-lives L2's shape: 4 positive, 4 zero and 2 negative differences, median exactly
    0, W+ 11 against W- 10: the row leans up (the median alone said "the other way")."""
    first = [0.01, 0.02, 0.03, 0.05, 0, 0, 0, 0, 0, 0]
    second = [0, 0, 0, 0, 0, 0, 0, 0, 0.04, 0.06]
    t = stats.signed_rank(first, second)
    assert t.median_difference == 0.0
    assert (t.w_plus, t.w_minus) == (11.0, 10.0)
    assert t.statistic == min(t.w_plus, t.w_minus)  # scipy's statistic: the smaller sum
    assert t.leaning > 0 and protocol2._direction(t)
    assert not protocol2._direction(stats.signed_rank(second, first))
    tied = stats.signed_rank([1, 0, 0], [0, 1, 0])  # W+ = W-: the median (0) decides
    assert tied.leaning == 0 and not protocol2._direction(tied)


def test_steps_to_the_level_print_censoring_and_compare_training_steps_with_training_steps(
    tmp_path,
):
    """The sample-efficiency row: a median that falls on a run that never reached the
    level is "> budget" (not the budget plus the one the ranks use), and
    OpenAI-ES's steps less its post-evaluations (which PPO's counter does not hold) are
    compared beside."""
    from evorobotpy2.analysis import write_csv
    from evorobotpy2.report import derived

    rows = [
        {
            "condition": "OpenAI-ES v0",
            "seed": s,
            "level": 1000.0,
            "steps": st,
            "reached": r,
            "budget": 2000000,
            "post_steps_max": post,
        }
        for s, st, r, post in (
            (1, 2000000, 0, 261000),
            (2, 2000000, 0, 246000),
            (3, 199884.0, 1, 90000),
        )
    ] + [
        {
            "condition": "PPO-1 v0",
            "seed": s,
            "level": 1000.0,
            "steps": st,
            "reached": 1,
            "budget": 2000000,
            "post_steps_max": 0,
        }
        for s, st in ((1, 180000.0), (2, 560000.0))
    ]
    write_csv(str(tmp_path / derived.STEPS_TO_LEVEL), rows, derived.STEPS_FIELDS)
    m = efficiency.more_steps()(str(tmp_path))
    assert "2,000,001" not in m.text + m.effect + m.beside
    assert "reached by OpenAI-ES 1 of 3 (median > 2,000,000)" in m.text
    assert "PPO-1 2 of 2 (median 370,000)" in m.text
    assert "post-evaluations taken out at their most: median > 2,000,000" in m.beside
    assert m.effect.startswith("P(superiority) 0.83; shift at least")


def test_wilson_newcombe_and_holm():
    w = stats.wilson(9, 10)
    ci = scipy_stats.binomtest(9, 10).proportion_ci(method="wilson")
    assert (w.low, w.high) == (pytest.approx(ci.low), pytest.approx(ci.high))
    s = stats.share(9, 10)
    assert s.pvalue == pytest.approx(scipy_stats.binomtest(9, 10, 0.5).pvalue)
    two = stats.two_shares(8, 10, 0, 10)
    assert two.difference == pytest.approx(0.8) and two.interval.low < 0.8 < two.interval.high
    assert two.pvalue == pytest.approx(scipy_stats.fisher_exact([[8, 2], [0, 10]]).pvalue)
    assert stats.holm([0.01, 0.04, 0.03, 0.5]) == pytest.approx([0.04, 0.09, 0.09, 0.5])


# ---------------------------------------------------------------------- the rule
def test_one_rule_turns_a_measurement_into_a_verdict():
    def m(kind="difference", direction=True, p=0.01, smallest=1e-5, adjusted=None):
        return Measurement("x", kind, direction, "t", "10 vs 10", p, adjusted, "", smallest)

    assert verdict(m()) == "yes"
    assert verdict(m(), adjusted=0.06) == "no (direction only)"
    assert verdict(m(adjusted=0.2)) == "no (direction only)"
    assert verdict(m(direction=False)) == "no (the other way)"
    assert verdict(m(direction=False, p=0.3)) == "no (not significant, the other way)"
    assert verdict(m(smallest=0.1, p=0.1)) == "underpowered"
    assert verdict(m(kind="same", p=0.4), adjusted=1.0) == "yes (no difference found)"
    assert verdict(m(kind="same", p=0.01)) == "no (they differ)"
    assert verdict(m(kind="cost", p=None)) == "yes"
    assert verdict(m(kind="synthesis", direction=False, p=None)) == "disagrees (no test)"
    assert verdict(Measurement("", "difference", None)) == "not run"
    assert behaviour(0.3, 1000) == "stands" and behaviour(0.3, 45) == "falls"
    assert behaviour(12.0, 700) == "moves" and behaviour(0.3, 1999, 2000) == "falls"


# ---------------------------------------------------------------------- claims
def write_rows(path, groups, fitness=lambda d: d * 10):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        w.writeheader()
        for condition, reps in groups.items():
            for seed, (distance, steps) in enumerate(reps, start=1):
                for k in range(2):
                    w.writerow(
                        {
                            "condition": condition,
                            "seed": seed,
                            "episode": k,
                            "fitness": fitness(distance),
                            "steps": steps,
                            "distance": distance,
                        }
                    )


HOPPER = {
    "OpenAI-ES v5": [(15, 1000), (14, 1000), (22, 1000), (16, 900), (1.9, 400), (13, 1000)],
    "OpenAI-ES v0": [(0.2, 1000), (0.0, 1000), (4.1, 1000), (0.1, 1000), (0.0, 1000), (0.3, 1000)],
}


def test_claims_are_measured_from_the_data_and_corrected_within_their_family(tmp_path):
    write_rows(tmp_path / "figures34_hopper_posteval.csv", HOPPER)
    csv_name = "figures34_hopper_posteval.csv"
    stands = measures.two_shares(csv_name, "OpenAI-ES v0", "OpenAI-ES v5", "stands")(tmp_path)
    assert stands.text == "stands: 5 of 6 (OpenAI-ES v0) vs 0 of 6 (OpenAI-ES v5)"
    assert stands.direction and stands.p == pytest.approx(0.0152, abs=1e-4)
    farther = measures.rank_sum(csv_name, "OpenAI-ES v5", "OpenAI-ES v0", "distance")(tmp_path)
    assert farther.direction and farther.p < 0.01 and farther.effect.startswith("shift 13")
    backwards = measures.rank_sum(csv_name, "OpenAI-ES v0", "OpenAI-ES v5", "distance")(tmp_path)
    assert not backwards.direction and backwards.p == farther.p
    walks = measures.share(csv_name, "OpenAI-ES v5", "moves")(tmp_path)
    assert walks.text == "moves: 6 of 6 (OpenAI-ES v5)" and walks.effect.startswith("6 of 6")
    rows = claims.evaluate(str(tmp_path))
    assert len(rows) == len(claims.CLAIMS)
    mine = {r.claim.claim: r for r in rows if r.measurement.direction is not None}
    family = [r for r in mine.values() if r.claim.family == "figures 3-4" and r.measurement.p]
    raw = [r.measurement.p for r in family]
    assert [r.adjusted for r in family] == pytest.approx(stats.holm(raw))
    assert len(family) == 3  # walks, fails with, stands (the synthesis has no test)
    table = claims.table(str(tmp_path), lambda conditions, held, done=None: 1.0)
    grid, notes = table.split("\n\nNotes to the table:\n\n")
    assert len(grid.splitlines()) == 2 + len(claims.CLAIMS)
    assert "| not run" in grid and "CPU-hours" in grid
    # What a cell does not hold is a numbered note under the table, linked from its row.
    for k, note in enumerate(notes.splitlines(), 1):
        assert note.startswith(f'{k}. <a id="claims-note-{k}"></a>')
        assert f"([note {k}](#claims-note-{k}))" in grid
    assert max(len(cell) for line in grid.splitlines() for cell in line.split(" | ")) <= 250


def test_protocol2_tests_a_reading_as_its_protocol_says(tmp_path):
    rng = np.random.default_rng(0)
    labels = [label for label, _ in protocol2.PROTOCOL2_LABELS]
    for kind, shift in (("posteval", 1.0), ("initial", 0.0)):
        with open(tmp_path / f"protocol2_survival_lives_{kind}.csv", "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=FIELDS)
            w.writeheader()
            for i, label in enumerate(labels):
                for seed in range(1, 11):
                    for k in range(3):
                        steps = 500 + 100 * shift * i + rng.integers(0, 50)
                        w.writerow(
                            {
                                "condition": label,
                                "seed": seed,
                                "episode": k,
                                "fitness": -5,
                                "steps": steps,
                                "distance": "nan",
                            }
                        )
    found = protocol2.tests(str(tmp_path), "survival_lives")
    assert [t.name for t in found] == ["F6", "F5", "L1", "L2", "L3"]
    assert [t.adjusted for t in found] == pytest.approx(
        stats.holm([t.result.pvalue for t in found])
    )
    by = {t.name: t for t in found}
    assert by["F6"].direction and by["F5"].direction and by["L2"].direction  # longer rallies
    # (iii), the score, does not move: every game is lost 5-0
    assert all(
        t.result.pvalue == 1.0 for t in protocol2.tests(str(tmp_path), "survival_lives", "iii")
    )
    row = protocol2.claim("F6")(str(tmp_path))
    assert row.adjusted == by["F6"].adjusted and "standard-game score (iii)" in row.beside


def _games(path, games):
    """A post-evaluation CSV: games is {(label, seed): [score of each game]}."""
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        w.writeheader()
        for (label, seed), scores in games.items():
            for k, score in enumerate(scores):
                w.writerow(
                    {
                        "condition": label,
                        "seed": seed,
                        "episode": k,
                        "fitness": score,
                        "steps": 600,
                        "distance": "nan",
                    }
                )


def test_the_scoring_description_counts_replications_and_games_not_lost_5_0(tmp_path):
    from evorobotpy2.report import scoring

    label = protocol2.PROTOCOL2_LABELS[0][0]
    best = {(label, 1): [-5, -4, -5, -5], (label, 2): [-5, -5, -5, -5], (label, 3): [-3, -5]}
    initial = {(label, 1): [-5] * 4, (label, 2): [-5, -4, -5, -5], (label, 3): [-5, -5]}
    _games(tmp_path / "protocol2_survival_lives_posteval.csv", best)
    _games(tmp_path / "protocol2_survival_lives_initial.csv", initial)
    (row,) = scoring.rows(str(tmp_path))
    assert row["n"] == 3 and row["beats"] == "2 of 3"  # seed 2 does worse than its own
    assert row["not_lost"] == (0.25, 0.0)  # medians of 1/4, 0, 1/2 and of 0, 1/4, 0
    assert row["top"] == (-4.0, 3)
    assert "None of these 3 best agents" in scoring.table(str(tmp_path))
    best[(label, 3)] = [5, -5, 2]  # wins more than it loses
    _games(tmp_path / "protocol2_survival_lives_posteval.csv", best)
    assert "win as many points as they lose" in scoring.table(str(tmp_path))
    assert scoring.table(str(tmp_path / "nothing")) == "(not run)"
    # PPO's control while it trains: its best agent so far, from the kept checkpoint
    (tmp_path / "slime_ppo_standard_unfinished.csv").write_text(
        "condition,seed,steps,budget,episodes,mean,training\n"
        '"PPO-1, standard game",1,3000000,10000000,50,-4.84,-4.6\n'
    )
    ppo = scoring.rows(str(tmp_path))[-1]
    assert ppo["top"] == (-4.84, 1) and "3,000,000 of 10,000,000 steps" in ppo["reading"]


def test_figure_5_draws_the_ppo_reading_the_slime_rows_read():
    """From the archive: PPO-2 (the Slime rows' reading) first, each replication of each
    game, then PPO-1 beside; under reading 1, PPO-1 alone."""
    from evorobotpy2.report import draw

    root = Path(__file__).parent.parent / "docs" / "runs"

    def find(name):
        return str(root / name) if (root / name).is_dir() else None

    (first, standard_and_symmetric), (second, _) = draw.ppo_curves(find, 2)
    assert (first, second) == (2, 1)
    counts = [len(curves) for curves, _ in standard_and_symmetric]
    assert counts[0] >= 4 and counts[1] >= 3  # the archive's PPO-2 replications
    assert [k for k, _ in draw.ppo_curves(find, 1)] == [1]


def test_a_half_trained_archive_still_makes_a_page(tmp_path):
    """Mid-reproduction states: a condition folder holding only a kept checkpoint draws no
    figure-5 panel, and a readings cell with one variant trained shows the other as not
    run yet (both stopped the page with an error while protocol 2 trained)."""
    from evorobotpy2.report import draw

    started = tmp_path / "slimevolley_standard_es"
    (started / "unfinished" / "S1").mkdir(parents=True)
    found = {"slimevolley_standard_es": str(started)}
    assert draw.protocol2_figure5(found.get, str(tmp_path / "figures")) == []
    fields = "condition,seed,generations,first,last,p_generations,best_score,initial_score"
    fields += ",p_games,best_steps,initial_steps,p_steps"
    row = "standard,1,82,-22.7,-19.6,3e-08,-4.8,-4.8,0.5,716.6,584.8,4e-05"
    (tmp_path / "readings_game_time_learning.csv").write_text(f"{fields}\n{row}\n")
    table = slime_tables.readings(str(tmp_path))
    assert "game, time | standard | 1 of 1 |" in table
    assert "game, time | super-symmetric | not run yet" in table


def test_synthesis_takes_the_rows_direction_not_the_medians(tmp_path):
    """Equal medians are no direction: the synthesis reads the rank-sum rows' own (the
    Hodges-Lehmann shift, then P(superiority)); it once printed "the incentive lowers the
    median distance" beside medians of 1.53 and 1.53. A cell neutral by both agrees with
    neither side of the claim."""
    path = tmp_path / "figures34_bipedal_posteval.csv"

    def synthesis(without, with_):
        write_rows(path, {"OpenAI-ES v5": without, "OpenAI-ES v3": with_})
        (row,) = [r for r in claims.evaluate(str(tmp_path)) if "exactly" in r.claim.claim]
        return row.measurement

    walking = [(1.0, 2000), (2.0, 2000), (3.0, 2000)]  # all move: the cell walks without
    lower = synthesis(walking, [(0.4, 2000), (2.0, 2000), (2.2, 2000)])  # medians 2 and 2
    assert "the incentive lowers the distance (shift -0.60, P(superiority) 0.39)" in lower.beside
    assert lower.text.startswith("1 of 1 cells agree") and lower.direction
    neutral = synthesis(walking, [(0.5, 2000), (2.0, 2000), (3.5, 2000)])  # shift 0, P ½
    assert "the incentive does not change the distance (shift 0" in neutral.beside
    assert neutral.text.startswith("0 of 1 cells agree") and not neutral.direction


def test_bipedal_second_walking_reading_is_shown_beside_the_first_not_instead(tmp_path):
    # three agents that shuffle (moves by the 1-unit rule), two that cover a tenth of the
    # course or more: the first rule's count decides, the second's is beside it
    shuffles_and_walks = [(2.3, 2000), (1.5, 2000), (1.1, 2000), (8.4, 2000), (40.0, 1700)]
    write_rows(
        tmp_path / "figures34_bipedal_posteval.csv",
        {"OpenAI-ES v5": shuffles_and_walks, "OpenAI-ES v3": [(1.2, 2000), (0.4, 2000)]},
    )
    (row,) = [
        r
        for r in claims.evaluate(str(tmp_path))
        if r.claim.claim == "Every algorithm walks without the incentive, BipedalWalkerHardcore"
    ]
    assert row.measurement.text == "moves: 5 of 5 (OpenAI-ES v5)"
    from evorobotpy2.report import answers

    # The primary answer is the first rules' (B1's moving, A1's test): at n = 5 no test
    # decides. The amended rules' answer looks at the walking (B4: a tenth of the course;
    # B5: and lasting: the 40-unit agent's episode ends early, it fell) at every n.
    assert row.answer == answers.Answer("inconclusive", "n = 5: no test can reach p < 0.05")
    assert row.rules == ("U1", "B1", "S1", "H1", "A1")
    assert row.amended is not None and row.amended.word == "no"
    assert row.amended.reason.startswith("1 of 5 travel 8.4 units")
    assert row.measurement.effect.startswith("5 of 5 = 100%")
    assert row.measurement.beside.startswith(
        "walks by the second reading (≥ 8.4 units, a tenth of the course): 2 of 5 (OpenAI-ES v5)"
        ", binomial vs ½ p = 1, 2 of 5 = 40%"
    )
    assert row.measurement.beside.endswith("by it (uncorrected): underpowered")
    # the synthesis: walks by the first rule, not by the second, and the incentive lowers
    # the distance: agrees by the first, disagrees by the second
    (synthesis,) = [r for r in claims.evaluate(str(tmp_path)) if "exactly" in r.claim.claim]
    assert "(5 of 5 move; by the second reading 2 of 5 walk)" in synthesis.measurement.beside
    assert synthesis.measurement.direction
    assert synthesis.measurement.beside.endswith("second walking reading: 0 of 1 cells agree")
    table = tables.behaviours(str(tmp_path), "figures34_bipedal")
    assert "walks, ≥ 8.4 (second reading) [95% Wilson]" in table.splitlines()[0]
    assert (
        "\nOpenAI-ES v3 | 2 | moves 1, stands 1 | 1 of 2 = 50% [9%, 91%] | 0 of 2 = 0% [0%, 66%] |"
        in table
    )
    # datasets without a second reading keep their columns
    write_rows(tmp_path / "figures34_hopper_posteval.csv", HOPPER)
    assert "second reading" not in tables.behaviours(str(tmp_path), "figures34_hopper")


def test_one_agent_kept_by_both_conditions_of_a_seed_is_found_and_said(tmp_path):
    """Seeds whose two conditions kept the same best agent file: found byte for byte,
    tabled, and said beside the rank-sum row of that pair (only where there is one)."""
    from evorobotpy2.report import derived

    folders = {c: tmp_path / "archive" / c for c in ("bipedal_hardcore_v5", "bipedal_hardcore_v3")}
    for seed, (a, b) in {1: (b"x1", b"y1"), 2: (b"z2", b"z2"), 3: (b"w3", b"w3")}.items():
        for folder, content in zip(folders.values(), (a, b), strict=True):
            folder.mkdir(parents=True, exist_ok=True)
            (folder / f"bestgS{seed}.npy").write_bytes(content)
    (folders["bipedal_hardcore_v5"] / "bestgS4.npy").write_bytes(b"only here")
    data = tmp_path / "data"
    data.mkdir()
    find = lambda c: str(folders[c]) if c in folders else None  # noqa: E731
    derived.same_agents(find, str(data / derived.SAME_AGENTS))
    table = archive_tables.same_agents(str(data))
    assert "\nOpenAI-ES BipedalWalkerHardcore | 3 | 2 | 2, 3\n" in table + "\n"
    assert "Hopper" not in table
    write_rows(
        data / "figures34_bipedal_posteval.csv",
        {
            "OpenAI-ES v5": [(2.3, 2000), (1.5, 2000), (1.7, 2000)],
            "OpenAI-ES v3": [(1.1, 2000), (1.5, 2000), (1.7, 2000)],
        },
    )
    (row,) = [r for r in claims.evaluate(str(data)) if "lowers the distance" in r.claim.claim]
    assert row.measurement.beside == (
        "one agent in both conditions on 2 of 3 seeds (2, 3): those pairs of rows are one "
        "agent measured twice"
    )
    (folders["bipedal_hardcore_v3"] / "bestgS2.npy").write_bytes(b"z2 retrained")
    (folders["bipedal_hardcore_v3"] / "bestgS3.npy").write_bytes(b"w3 retrained")
    derived.same_agents(find, str(data / derived.SAME_AGENTS))
    (row,) = [r for r in claims.evaluate(str(data)) if "lowers the distance" in r.claim.claim]
    assert row.measurement.beside == ""


def test_training_course_names_the_generation_each_kept_agent_dates_from(tmp_path):
    """From statS as the recorder writes it: the kept agent's generation is the first
    record at the final bestgfit (not the last, nor the best sample's), its steps, and
    the population means of the first and last generations per condition; the "all"
    row pools counts but not the two rewards' means."""
    from evorobotpy2.files import save_npy
    from evorobotpy2.report import derived

    def stat(best_post_evaluated, means):
        records = []
        for g, (best, mean) in enumerate(zip(best_post_evaluated, means, strict=True)):
            # steps, bestfit, bestgfit, bestsam, avgfit, weightsize
            records.append([100_000.0 * (g + 1), 50.0 - g, best, 0.0, mean, 1.0])
        return np.asarray(records).ravel()

    folders = {c: tmp_path / c for c in ("bipedal_hardcore_v5", "bipedal_hardcore_v3")}
    for folder in folders.values():
        folder.mkdir()
    twelve = [-80.0] * 5 + [-60.0] * 2 + [-20.0] * 5
    save_npy(
        str(folders["bipedal_hardcore_v5"] / "statS1.npy"), stat([-9, -9, -3] + [-3] * 9, twelve)
    )
    save_npy(str(folders["bipedal_hardcore_v5"] / "statS2.npy"), stat([-4] * 12, twelve))
    save_npy(str(folders["bipedal_hardcore_v3"] / "statS1.npy"), stat([-7] * 12, [-1.0] * 12))
    find = lambda c: str(folders[c]) if c in folders else None  # noqa: E731
    data = tmp_path / "data"
    data.mkdir()
    derived.training_course(find, str(data / derived.TRAINING_COURSE))
    rows = read_csv(str(data / derived.TRAINING_COURSE))
    assert [(r["seed"], r["kept_generation"], r["kept_steps"]) for r in rows] == [
        ("1", "3", "300000.0"),
        ("2", "1", "100000.0"),
        ("1", "1", "100000.0"),
    ]
    table = archive_tables.training_course(str(data)).splitlines()
    assert table[2] == "OpenAI-ES v5 | 2 | 12 | 3, 1 | 1 of 2 | 0.10 to 0.30 | -80.00 | -20.00"
    assert table[3] == "OpenAI-ES v3 | 1 | 12 | 1 | 1 of 1 | 0.10 | -1.00 | -1.00"
    assert table[4] == "all | 3 | 12 |  | 2 of 3 | 0.10 to 0.30 |  | "


# ---------------------------------------------------------------------- the page
def test_render_rewrites_only_the_generated_blocks(tmp_path):
    write_rows(
        tmp_path / "figures34_walker2d_posteval.csv",
        {"OpenAI-ES v5": [(2, 600)], "OpenAI-ES v0": [(0.2, 1000)]},
    )
    block = "figures34_walker2d_behaviour"
    text = f"# Results\nprose stays\n<!-- generated: {block} -->\nold\n<!-- end: {block} -->\nend\n"
    new = page.render(text, str(tmp_path))
    assert new.startswith("# Results\nprose stays\n") and new.endswith("end\n")
    assert (
        "\nOpenAI-ES v5 | 1 | moves 1 | 1 of 1 = 100% [21%, 100%] | 0 of 1 = 0% [0%, 79%] | "
        "1: 2.00 (600)\n"
    ) in new  # it travels 2 m but falls after 600 steps: it does not last
    assert "old" not in new
    with pytest.raises(InputError, match="unknown generated block 'nope'"):
        page.render("<!-- generated: nope -->\nx\n<!-- end: nope -->", str(tmp_path))


def test_the_results_page_and_the_readmes_counts_are_current_with_the_data(root):
    from evorobotpy2.report.cli import main

    pages = [root / "docs" / "results.md", root / "README.md", root / "docs" / "performance.md"]
    assert main([*map(str, pages), "--check"]) == 0


def test_every_picture_the_page_shows_exists_and_every_picture_is_shown(root):
    import re

    docs = root / "docs"
    shown = set(re.findall(r"!\[[^\]]*\]\((figures/[^)]+)\)", (docs / "results.md").read_text()))
    on_disk = {str(p.relative_to(docs)) for p in (docs / "figures").rglob("*") if p.is_file()}
    assert shown <= on_disk, f"shown but missing: {sorted(shown - on_disk)}"
    assert on_disk <= shown, f"under docs/figures but not shown: {sorted(on_disk - shown)}"


def test_collect_draws_each_datasets_pictures_from_run_folders(two_conditions, tmp_path):
    from evorobotpy2 import analysis

    # Two CartPole conditions standing in for figure 2's Hopper ones, post-evaluated.
    for name in ("sym", "std"):
        folder = two_conditions / name
        analysis.postevaluate([folder], str(folder / "posteval_e5.csv"), 5, [name])
    root = tmp_path / "runs"
    root.mkdir()
    for name, condition in (("sym", "hopper_v5"), ("std", "hopper_noise1")):
        (root / condition).symlink_to(two_conditions / name)
    written = collect([str(root)], str(tmp_path / "data"), figures=str(tmp_path / "figures"))
    pictures = sorted(p.name for p in (tmp_path / "figures").iterdir())
    # hopper_v5 is in figures 3-4's dataset too: its pictures show the one condition found.
    assert pictures == [
        f"{name}_{kind}.png"
        for name, column in (("figure2_hopper", "fitness"), ("figures34_hopper", "distance"))
        for kind in (f"box_{column}", "curves")
    ]
    assert str(tmp_path / "data" / "figure2_hopper_posteval.csv") in written
    replications = tables.most_replications(str(tmp_path / "data"), "figure2_hopper")
    assert replications == 3
    shown = markdown_pictures(str(tmp_path / "figures"), "figure2_hopper", replications)
    assert shown.splitlines()[0].startswith("![figure2_hopper: best post-evaluated fitness")
    assert "(mean over replications, shaded: 90% bootstrap interval)" in shown.splitlines()[0]
    assert shown.splitlines()[1].endswith("(figures/figure2_hopper_box_fitness.png)")
    # One replication per condition: its curve is that run, and the caption says so.
    single = markdown_pictures(str(tmp_path / "figures"), "figure2_hopper", 1)
    assert "(one replication)" in single.splitlines()[0]
    # The archive-only measure re-evaluated both conditions' agents with the noise swapped.
    rows = analysis.read_csv(str(tmp_path / "data" / "robustness_posteval.csv"))
    assert {r["condition"] for r in rows} == {
        "hopper deterministic, with noise 0.01",
        "hopper gaussian 0.01, without noise",
    }


def test_bad_input_is_a_clear_error_and_writes_nothing(root, tmp_path):
    docs = tmp_path / "docs"
    (docs / "data").mkdir(parents=True)
    text = (root / "docs" / "results.md").read_text()
    (docs / "results.md").write_text(text)
    kept = docs / "data" / "kept.csv"
    kept.write_text("a\n1\n")
    module = ["-m", "evorobotpy2.report"]
    missing = subprocess.run(
        [sys.executable, *module, str(tmp_path / "nope.md")], capture_output=True, text=True
    )
    assert missing.returncode == 2 and "nope.md: no such file" in missing.stderr
    assert "Traceback" not in missing.stderr
    typo = subprocess.run(
        [sys.executable, *module, str(docs / "results.md"), "--collect", str(tmp_path / "doc")],
        capture_output=True,
        text=True,
    )
    assert typo.returncode == 2 and "no such folder" in typo.stderr
    assert (docs / "results.md").read_text() == text
    assert sorted(p.name for p in (docs / "data").iterdir()) == ["kept.csv"]
    old = subprocess.run(
        [sys.executable, "-m", "evorobotpy2.resultspage", str(tmp_path / "nope.md")],
        capture_output=True,
        text=True,
    )
    assert old.returncode == 2 and "nope.md: no such file" in old.stderr


@pytest.mark.slow
def test_docs_data_is_what_the_archive_gives(root, tmp_path):
    """docs/data regenerates from the archive: every CSV the collection writes equals the
    committed one (the pictures are drawn, not compared)."""
    data = tmp_path / "data"
    written = collect([str(root / "docs" / "runs")], str(data))
    assert written
    for path in sorted(data.iterdir()):
        committed = root / "docs" / "data" / path.name
        assert committed.exists(), f"{path.name}: not in docs/data"
        assert path.read_text() == committed.read_text(), f"{path.name} differs from docs/data"


def test_steps_to_level_reads_the_first_record_at_the_level_and_censors_at_the_budget(
    root, tmp_path
):
    import shutil

    from evorobotpy2.files import save_npy
    from evorobotpy2.report import derived

    def statS(folder, seed, steps, best):
        rows = [[s, b, b, b, b, 0.1] for s, b in zip(steps, best, strict=True)]
        save_npy(str(folder / f"statS{seed}.npy"), np.array(rows, dtype=float).ravel())

    es, ppo = tmp_path / "hopper_v0", tmp_path / "hopper_v0_ppo"
    for folder in (es, ppo):
        folder.mkdir()
        shutil.copy(root / "ini" / "study" / f"{folder.name}.ini", folder)
    statS(es, 1, [1000, 5000, 9000], [900, 1000.0, 1200])  # reaches 1000 at 5000 steps
    statS(es, 2, [1000, 2_000_000], [500, 999])  # never: censored at the budget
    statS(ppo, 1, [10000, 20000], [1500, 1600])
    out = tmp_path / "steps.csv"
    derived.steps_to_level(
        lambda name: str(tmp_path / name) if name in ("hopper_v0", "hopper_v0_ppo") else None,
        str(out),
    )
    rows = list(csv.DictReader(out.open()))
    got = [(r["condition"], r["seed"], float(r["steps"]), r["reached"]) for r in rows]
    assert got == [
        ("OpenAI-ES v0", "1", 5000.0, "1"),
        ("OpenAI-ES v0", "2", 2_000_000.0, "0"),
        ("PPO-1 v0", "1", 10000.0, "1"),
    ]


def test_figure5_draws_the_ppo_controls_training_games_finished_or_still_training(
    ppo_run, tmp_path
):
    """The PPO control's curve in figure 5 is its statS ``avgfit`` (the mean of its last
    training games): from its finished run, or, while it trains, from the checkpoint the
    archive keeps (steps so far over its budget)."""
    from evorobotpy2.report import draw
    from evorobotpy2.results import STAT_COLUMNS, read_stat

    run, ini, _ = ppo_run
    stat = read_stat(str(run / "statS1.npy"))
    curves, state = draw.control_curves(str(run))
    assert state == "" and len(curves) == 1
    np.testing.assert_array_equal(curves[0][0], stat[:, 0])
    np.testing.assert_array_equal(curves[0][1], stat[:, STAT_COLUMNS.index("avgfit")])
    # Still training: the archive keeps only its checkpoint (the end of this run here).
    kept = tmp_path / "archive" / "ppo" / "unfinished" / "S1"
    kept.mkdir(parents=True)
    shutil.copy(run / "checkpointS1.zip", kept)
    shutil.copy(ini, kept.parent.parent / "ppo.ini")
    curves, state = draw.control_curves(str(kept.parent.parent))
    assert state == "training: 100%" and len(curves) == 1
    np.testing.assert_array_equal(curves[0][1], stat[:, STAT_COLUMNS.index("avgfit")])
    assert draw.control_curves(None) == ([], "")


def _controls_csv(folder, rows):
    from evorobotpy2.analysis import write_csv
    from evorobotpy2.report import controls

    full = [
        {
            "control": c,
            "reading": r,
            "condition": "x",
            "seed": s,
            "judged_at": 3_000_000,
            "episodes": 50 if mean != "" else 0,
            "mean": mean,
            "passes": ""
            if mean == ""
            else int(float(mean) >= (5.0 if c.startswith("locomotion") else -4.0)),
            "first_at_level": "",
            "steps": 3_000_000 if mean != "" else 1_200_000,
        }
        for c, r, s, mean in rows
    ]
    write_csv(str(folder / controls.CONTROLS_CSV), full, controls.FIELDS)
    # the claims row judges the Slime control's replications (and any later ones) alike
    judged = [r for r in full if r["control"] == "slime" and r["mean"] != ""]
    write_csv(str(folder / controls.QUICKLY_CSV), judged, controls.FIELDS)


def test_the_ppo_controls_choose_the_reading_by_the_protocols_rule(tmp_path):
    """A reading passes with enough passing replications, fails once too few can, is
    incomplete otherwise; a family reads reading 2 only when its control passes."""
    from evorobotpy2.report import controls

    _controls_csv(
        tmp_path,
        [
            ("locomotion", 1, 1, "0.3"),
            ("locomotion", 1, 2, "0.5"),
            ("locomotion", 1, 3, "0.1"),
            ("locomotion", 2, 1, "12.0"),
            ("locomotion", 2, 2, "4.9"),  # below 5 m: fails its replication
            ("locomotion", 2, 3, ""),  # still training
            ("slime", 1, 1, "-4.84"),
            ("slime", 2, 1, "-3.2"),
            ("slime", 2, 2, "-1.0"),
            ("pipeline", 0, 1, "-4.5"),
            ("pipeline", 0, 2, "-4.6"),
            ("locomotion pipeline", 0, 1, "6.0"),  # 1 of 2 is enough: seed 2 need not run
        ],
    )
    status = {(o.control.name, o.reading): o.status for o in controls.outcomes(str(tmp_path))}
    assert status == {
        ("locomotion", 1): "fails",
        ("locomotion", 2): "incomplete",  # 1 of 2 judged pass: seed 3 decides
        ("locomotion", 3): "incomplete",  # none judged yet
        ("slime", 1): "incomplete",
        ("slime", 2): "passes",
        ("pipeline", 0): "fails",
        ("locomotion pipeline", 0): "passes",
    }
    assert controls.chosen(str(tmp_path), "locomotion") == 1
    assert controls.chosen(str(tmp_path), "slime") == 2
    # reading 3 comes first in the locomotors' order (its rule), and is not judged yet
    assert "until reading 3's locomotion control is complete" in controls.choice_text(
        str(tmp_path), "locomotion"
    )
    table = tables.ppo_controls(str(tmp_path))
    assert "2: 4.90 m ✗" in table and "3: training" in table and "1: -3.20 ✓" in table
    assert (
        "locomotion pipeline | rl-baselines3-zoo's tuned settings | walker2d_v0_ppo_rlzoo | "
        "1: 6.00 m ✓" in table
    )
    assert "pipeline | slimevolleygym's settings |" in table
    # a judged replication that never reached -4 did not by the judging step; one still
    # training has not yet
    assert "1: not by 3,000,000" in table
    # The claims rows follow the choice: the slime row measures reading 2's replications.
    got = measures.by_ppo_reading("slime", slime.slime_learns)(str(tmp_path))
    assert got.text.startswith("at 3·10⁶ steps, 2 of 2 score -4 per game or more")
    assert "PPO: reading 2 (its slime control passes: 2 of 2)" in got.beside
    assert "reading 1: at 3·10⁶ steps, 0 of 1" in got.beside
    _controls_csv(tmp_path, [("slime", 2, 1, "")])
    assert "1: not yet (1,200,000 steps done)" in tables.ppo_controls(str(tmp_path))


def test_a_ppo_row_names_what_the_other_reading_still_lacks(tmp_path):
    """A row read under reading 1 says beside it which of reading 2's conditions have no
    replication yet (reading 2's Walker2D v0 control is there, its v5 condition is not),
    and, neither reading passing, what the family's pipeline control says."""
    from evorobotpy2.analysis import write_csv
    from evorobotpy2.report import claim, controls

    failing = [("locomotion", r, s, "0.1") for r in (1, 2, 3) for s in (1, 2, 3)]
    _controls_csv(tmp_path, [*failing, ("locomotion pipeline", 0, 1, "")])
    rows = [
        {"condition": c, "seed": s, "episode": 0, "distance": d}
        for c, d in (
            ("PPO-1 v0", 0.3),
            ("PPO-1 v5", 0.0),
            ("PPO-2 v0", 16.0),
            ("PPO-3 v0", 0.2),
            ("PPO-3 v5", 0.1),
            ("tuned PPO v0", 24.0),
        )
        for s in (1, 2, 3)
    ]
    write_csv(str(tmp_path / claim.P34_W), rows, ["condition", "seed", "episode", "distance"])
    got = measures.by_ppo_reading(
        "locomotion",
        lambda ppo: measures.rank_sum(claim.P34_W, f"{ppo} v0", f"{ppo} v5", "distance"),
    )(str(tmp_path))
    assert got.text == "median 0.30 (PPO-1 v0) vs 0.00 (PPO-1 v5)"
    assert got.beside.startswith(
        "PPO: reading 1, though none of the 3 readings passes the locomotion control; "
        "reading 2: no replication yet of PPO-2 v5; reading 3: median 0.20 (PPO-3 v0) vs "
        "0.10 (PPO-3 v5)"
    )
    # no reading passing, the zoo's tuned PPO is shown beside, never as the answer
    assert got.beside.endswith(
        "the zoo's tuned PPO, not the study's settings: no replication yet of tuned PPO v5"
    )
    for mean, says in (
        ("6.0", "passes: the settings fail, not the pipeline"),
        ("1.0", "fails too"),
    ):
        _controls_csv(tmp_path, [*failing, *(("locomotion pipeline", 0, s, mean) for s in (1, 2))])
        text = controls.choice_text(str(tmp_path), "locomotion")
        assert text.endswith(f"(its pipeline's control {says})")


def test_reading_3_is_the_locomotors_ppo_when_its_control_passes(tmp_path):
    """Reading 3's choice rule (docs/reproduce.md, "PPO reading 3"): it reads the locomotor
    rows when its control passes, whatever readings 1 and 2 did, and then the tuned PPO is
    not shown beside; the Slime Volley family's order is reading 2's rule, unchanged."""
    from evorobotpy2.report import controls

    failing = [("locomotion", r, s, "0.1") for r in (1, 2) for s in (1, 2, 3)]
    walking = [
        ("locomotion", 3, 1, "12.0"),
        ("locomotion", 3, 2, "0.4"),
        ("locomotion", 3, 3, "8.0"),
    ]
    _controls_csv(tmp_path, [*failing, *walking, ("slime", 2, 1, "-5"), ("slime", 2, 2, "-5")])
    data = str(tmp_path)
    assert controls.outcome(data, "locomotion", 3).status == "passes"
    assert controls.chosen(data, "locomotion") == 3
    said = controls.choice_text(data, "locomotion")
    assert said.startswith("reading 3 (its locomotion control passes: 2 of 3): PPO-3 is ")
    assert "because its control walks on Walker2D v0" in said
    assert controls.tuned_beside(data, "locomotion") == ""
    assert controls.chosen(data, "slime") == 1
    assert controls.readings("slime") == (1, 2)


def test_a_collapse_is_judged_by_reading_3s_threshold():
    """A curve that peaked at 250 or more and later fell below a quarter of its peak
    collapsed (recovered when it ends at half its peak again); a curve that never got to
    250, or never fell that far, did not."""
    import numpy as np

    from evorobotpy2.report import controls
    from evorobotpy2.results import STAT_COLUMNS

    def stat(curve):
        rows = np.zeros((len(curve), len(STAT_COLUMNS)))
        rows[:, 0] = 20000 * np.arange(1, len(curve) + 1)
        rows[:, STAT_COLUMNS.index("avgfit")] = curve
        return rows

    assert controls.collapse(stat([20, 300, 600, 140, 30, 40])) == (
        "peak 600 at 60,000, below a quarter at 80,000, not recovered"
    )
    assert controls.collapse(stat([20, 800, 100, 500])).endswith("recovered")
    assert controls.collapse(stat([20, 240, 10])) == ""  # never learned by the threshold
    assert controls.collapse(stat([20, 600, 160, 600])) == ""  # never below a quarter


def test_the_symmetrical_slime_row_reads_the_chosen_readings_agents_after_training(tmp_path):
    """PPO on the symmetrical game (docs/reproduce.md, "The symmetrical game's row"):
    training while its condition trains; then the share of finished best agents at −4 or
    more over their 50 games, under the reading the Slime control chose, inconclusive at
    an n no test can decide, yes or no by the majority from n = 6."""
    from evorobotpy2.report import answers, scoring

    def row():
        (got,) = [
            r
            for r in claims.evaluate(str(tmp_path))
            if r.claim.claim == "PPO learns the symmetrical Slime Volley"
        ]
        return got

    _controls_csv(tmp_path, [("slime", 2, 1, "-3.2"), ("slime", 2, 2, "-1.0")])
    (tmp_path / "training.csv").write_text(
        "condition,seed,steps,budget\nslimevolley_symmetric_ppo_zoo,1,3500000,10000000\n"
    )
    training = row()
    assert training.verdict == "training" and training.answer.word == "not run"
    # its cost: the rest of n = 10, less the steps seed 1 has done
    conditions = training.claim.conditions
    whole = page.hours(conditions)
    left = page.hours(conditions, 0, {("slimevolley_symmetric_ppo_zoo", 1): 3_500_000})
    assert whole - left == pytest.approx(whole / 10 * 0.35)
    assert f"about {left:,.0f} CPU-hours more to n = 10" in claims.table(str(tmp_path), page.hours)
    posteval = tmp_path / f"{slime.SLIME_SYMMETRIC}_posteval.csv"
    _games(
        posteval,
        {("PPO-2, symmetrical game", 1): [-3, -4, -2], ("PPO-1, symmetrical game", 1): [-5] * 3},
    )
    one = row()
    assert one.measurement.text.startswith("at the end of training, 1 of 1 score -4 per game")
    assert "1: -3.00" in one.measurement.beside
    assert "PPO: reading 2 (its slime control passes: 2 of 2)" in one.measurement.beside
    assert "reading 1: at the end of training, 0 of 1" in one.measurement.beside
    assert one.verdict == "underpowered"
    assert one.answer == answers.Answer(
        "inconclusive",
        "reading 2: 1 of 1 at −4 or more after training; n = 1: no test can reach p < 0.05",
    )
    # six replications, two of them at the random level: the majority decides the answer,
    # the binomial test (p = 0.69) the test verdict
    scores = [-3.0, -2.0, -4.0, -4.9, -1.0, -4.8]
    _games(posteval, {("PPO-2, symmetrical game", k + 1): [x] * 3 for k, x in enumerate(scores)})
    six = row()
    assert six.answer == answers.Answer("yes", "reading 2: 4 of 6 at −4 or more after training")
    assert six.measurement.p == pytest.approx(scipy_stats.binomtest(4, 6).pvalue)
    assert six.verdict == "no (direction only)"
    # the scoring description shows every PPO replication, the symmetrical game's too
    described = {(r["condition"], r["top"]) for r in scoring.rows(str(tmp_path))}
    assert ("PPO-2, symmetrical game", (-1.0, 5)) in described


def test_the_standard_slime_row_counts_every_judged_replication_not_only_the_controls(tmp_path):
    """The control decides the reading; the claim is answered by the agents at 3·10⁶
    steps of every replication judged so far: inconclusive at n = 3 (no test can reach
    p < 0.05) though the control passes, yes or no by the majority from n = 6, and the
    section-6 thesis under its first rule (Y1, the plan's way back from Y2) follows that
    answer."""
    from evorobotpy2.analysis import write_csv
    from evorobotpy2.report import controls, plan
    from evorobotpy2.report.inventory import CLAIMS

    first = [plan.reverted(c, "Y2") if "Y2" in c.rules else c for c in CLAIMS]

    def rows():
        got = {r.claim.claim: r for r in claims.evaluate(str(tmp_path), first)}
        return got["PPO quickly learns the standard Slime Volley"], got[
            "PPO tolerates environmental variation better than OpenAI-ES (PPO learns the "
            "standard game, OpenAI-ES does not)"
        ]

    _controls_csv(
        tmp_path, [("slime", 2, 1, "-2.0"), ("slime", 2, 2, "-4.2"), ("slime", 2, 3, "-2.1")]
    )
    es = {("standard game, standard", seed): [-5, -4.5] for seed in range(1, 11)}
    _games(tmp_path / "protocol2_survival_lives_posteval.csv", es)  # below -4: ES fails
    _games(tmp_path / "protocol2_survival_lives_initial.csv", es)
    quickly, thesis = rows()
    assert quickly.answer.word == "inconclusive"
    assert quickly.answer.reason == (
        "reading 2: 2 of 3 at −4 or more by 3·10⁶ steps; n = 3: no test can reach p < 0.05"
    )
    assert thesis.answer.word == "inconclusive" and "n = 3" in thesis.answer.reason
    # seeds 4-10 of the campaign, judged from their agents kept at 3·10⁶ steps
    later = read_csv(str(tmp_path / controls.QUICKLY_CSV))
    for seed, mean in zip(range(4, 11), [-1.0, -3.0, -4.5, -2.5, -3.9, -4.9, -0.5], strict=True):
        later.append({**later[0], "seed": seed, "mean": mean, "passes": int(mean >= -4)})
    write_csv(str(tmp_path / controls.QUICKLY_CSV), later, controls.FIELDS)
    quickly, thesis = rows()
    assert quickly.measurement.text.startswith("at 3·10⁶ steps, 7 of 10 score -4 per game")
    assert quickly.answer.word == "yes" and thesis.answer.word == "yes"


def test_the_scoring_description_keeps_a_finished_reading_2_ppo_replication(tmp_path):
    """A PPO-2 replication of the standard game that finishes leaves the unfinished
    table: the description must then show it from the finished rows (it showed only
    reading 1's label)."""
    from evorobotpy2.report import scoring

    _games(
        tmp_path / "slime_ppo_standard_posteval.csv",
        {("PPO-1, standard game", 1): [-5, -4], ("PPO-2, standard game", 1): [-1, -2]},
    )
    got = {r["condition"]: r["top"] for r in scoring.rows(str(tmp_path))}
    assert got == {"PPO-1, standard game": (-4.5, 1), "PPO-2, standard game": (-1.5, 1)}


def test_the_first_step_at_the_level_reads_the_training_mean_up_to_the_judging_step():
    from evorobotpy2.report.controls import _first_at_level

    stat = np.array(
        [[1e6, 0, 0, 0, -4.5, 0], [2e6, 0, 0, 0, -3.9, 0], [4e6, 0, 0, 0, -2.0, 0]], dtype=float
    )
    assert _first_at_level(stat, -4.0, 3_000_000) == 2e6
    assert _first_at_level(stat[[0, 2]], -4.0, 3_000_000) is None  # reached after 3·10⁶ only


def test_importing_the_reports_main_module_runs_nothing():
    """A documentation tool or a pkgutil walk imports every module: importing
    evorobotpy2.report.__main__ must not run the command line (it exited 2)."""
    proc = subprocess.run(
        [sys.executable, "-c", "import evorobotpy2.report.__main__; print('imported')"],
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.strip() == "imported"


def _episodes(folder, name, agents):
    """A locomotor dataset's CSV: per (condition, seed), its episodes' (distance, steps)."""
    from evorobotpy2.analysis import CSV_FIELDS, write_csv

    rows = [
        {"condition": c, "seed": s, "episode": k, "fitness": 0, "steps": steps, "distance": d}
        for c, s, episodes in agents
        for k, (d, steps) in enumerate(episodes)
    ]
    write_csv(str(folder / name), rows, CSV_FIELDS)


def test_a_walking_claim_is_answered_by_agents_that_travel_and_last(tmp_path):
    """Travelling 1 m is not walking when the agent falls: a lunge of 1.5 m that ends
    each episode after 120 steps counts against "walks"; the answer follows the counts,
    and at n = 3 it is inconclusive whatever they are."""
    from evorobotpy2.report import answers

    walker = [(1.6, 120)] * 5  # lunges and falls
    hopper = [(15.0, 1000)] * 4 + [(2.0, 300)]  # travels, lasts in 4 of 5
    _episodes(
        tmp_path,
        "d.csv",
        [("ES", s, walker) for s in (1, 2, 3, 4)]
        + [("ES", s, hopper) for s in (5, 6, 7)]
        + [("PPO", s, [(0.03, 5)] * 5) for s in (1, 2, 3)],
    )
    enough = Measurement("x", "share", True, "binomial", "7", 0.5, smallest_p=0.016)
    for standard in (answers.B2, answers.B5):
        got = answers.behaviour("d.csv", "ES", "walks", verb="walk and last", standard=standard)(
            str(tmp_path), enough, "no (direction only)", 0.5
        )
        assert got == answers.Answer("no", "3 of 7 walk and last (median 1.60 m); 4 lunge and fall")
    few = Measurement("x", "share", True, "binomial", "3", 0.25, smallest_p=0.25)
    b2 = answers.behaviour("d.csv", "PPO", "falls", verb="fall", standard=answers.B2)
    falls = b2(str(tmp_path), few, "", None)
    assert falls.word == "inconclusive" and falls.reason.startswith("3 of 3 fall")
    # B5: the same majority rule at every n, for OpenAI-ES and PPO alike; and a lunge that
    # ends early is a fall
    b5 = answers.behaviour("d.csv", "PPO", "falls", verb="fall")(str(tmp_path), few, "", None)
    assert b5 == answers.Answer("yes", "3 of 3 fall (median 0.03 m)")
    lunges = answers.behaviour("d.csv", "ES", "falls", verb="fall")(str(tmp_path), enough, "", None)
    assert lunges.reason.startswith("4 of 7 fall") and lunges.word == "yes"
    nothing = answers.neither_walks("d.csv", ("ES", "PPO"), 1000, 20.0, " m")
    assert nothing(str(tmp_path), enough, "", None).word == "not testable here"
    assert answers.neither_walks("d.csv", ("ES", "PPO"), 1000, 1.0, " m")(
        str(tmp_path), enough, "yes", 0.01
    ) == answers.Answer("yes", "p = 0.01 after Holm")


def test_a_standing_claim_counts_as_the_behaviour_table_does(tmp_path):
    """An agent that stays in place but falls in one of its episodes "falls", in the
    claim's answer as in the per-replication table (verdicts.behaviour on the mean
    length); the answer says how many fallers stood in most episodes."""
    from evorobotpy2.report import answers, measures

    still = [(0.1, 1000)] * 5
    once = [(0.1, 1000)] * 4 + [(0.8, 90)]  # stands in 4 of 5, falls once
    often = [(0.4, 1000)] * 2 + [(0.8, 90)] * 3
    _episodes(
        tmp_path,
        "d.csv",
        [("ES", 1, still), ("ES", 2, once), ("ES", 3, once), ("ES", 4, often)]
        + [("ES", 5, [(6.0, 1000)] * 5), ("ES", 6, [(2.0, 200)] * 5)],
    )
    table = measures.count(str(tmp_path), "d.csv", "ES", "stands", 1000)
    enough = Measurement("x", "difference", True, "Fisher", "6 vs 6", 0.5, smallest_p=0.002)
    b2 = answers.behaviour("d.csv", "ES", "stands", verb="stand still", standard=answers.B2)
    got = b2(str(tmp_path), enough, "no (direction only)", 0.5)
    assert table == (1, 6)
    assert got == answers.Answer(
        "no",
        "1 of 6 stand still (median 0.44 m); 1 walk, 1 lunge and fall, "
        "3 fall (2 of them in fewer than half of their episodes)",
    )
    # B5, one share of episodes for standing and walking: the agents that stand in 4 of 5
    # episodes stand; the one that falls in 3 of 5 does not
    b5 = answers.behaviour("d.csv", "ES", "stands", verb="stand still")
    assert b5(str(tmp_path), enough, "", 0.5) == answers.Answer(
        "no", "3 of 6 stand still (median 0.44 m); 1 walk, 1 lunge and fall, 1 fall"
    )
    # With a longer walk (BipedalWalkerHardcore's 8.4 units), the 6 m walker is counted
    # as travelling less, not hidden and not called a walker.
    found = answers.agents(str(tmp_path), "d.csv", "ES", 1000)
    assert answers.count_text(found, " m", 8.4) == (
        "1 travel 1 to 8.4 m and last, 1 lunge and fall, 3 fall, 1 stand"
    )


def test_the_generic_answer_follows_the_test_verdict():
    from evorobotpy2.report.answers import generic

    same = Measurement("x", "same", True, "rank-sum", "10 vs 10", 0.7, effect="shift 3 [-45, 47]")
    assert (
        generic("", same, "", None).text
        == "**inconclusive**: no difference found; open: shift 3 [-45, 47]"
    )
    weak = Measurement("x", "difference", False, "rank-sum", "10 vs 10", 0.3, smallest_p=1e-5)
    assert generic("", weak, "", 0.6).reason == "leans the other way, p = 0.6 after Holm"
    small = Measurement("x", "difference", True, "rank-sum", "3 vs 3", 0.1, smallest_p=0.1)
    assert generic("", small, "", None).reason == "n = 3 and 3: no test can reach p < 0.05"
    assert generic("", NOT_RUN_MEASUREMENT, "training", None).reason == "training here"


NOT_RUN_MEASUREMENT = Measurement("", "difference", None)
