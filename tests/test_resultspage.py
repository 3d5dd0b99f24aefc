"""docs/results.md from docs/data: the verdict rule, the claims as data, and a page that
is current with its data (no number copied by hand)."""

import csv
import math

import pytest

from evorobotpy2 import resultspage as rp


def test_one_rule_turns_direction_and_p_into_a_verdict():
    assert rp.verdict("test", True, 0.01) == "yes"
    assert rp.verdict("test", True, 0.05) == "no, direction only"
    assert rp.verdict("test", True, 0.2) == "no, direction only"
    assert rp.verdict("test", False, 0.001) == "no (the other way)"
    assert rp.verdict("test", None, None) == "not measured"
    assert rp.verdict("cost", True, None) == "yes"
    assert rp.verdict("test", True, math.nan).startswith("direction only")
    # A claim of no difference: holds when the test finds none.
    assert rp.verdict("same", True, 0.4) == "yes (no difference found)"
    assert rp.verdict("same", True, 0.01) == "no (they differ)"
    assert rp.verdict("same", None, None) == "not measured"


def test_behaviour_of_a_replication():
    assert rp.behaviour(0.3, 1000) == "stands"
    assert rp.behaviour(0.3, 45) == "falls"
    assert rp.behaviour(12.0, 700) == "moves"


def write_rows(path, groups):
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(
            fh, fieldnames=["condition", "seed", "episode", "fitness", "steps", "distance"]
        )
        w.writeheader()
        for condition, reps in groups.items():
            for seed, (distance, steps) in enumerate(reps, start=1):
                for k in range(2):
                    w.writerow(
                        {
                            "condition": condition,
                            "seed": seed,
                            "episode": k,
                            "fitness": distance * 10,
                            "steps": steps,
                            "distance": distance,
                        }
                    )


def test_claims_are_measured_from_the_data(tmp_path):
    write_rows(
        tmp_path / "figures34_hopper_posteval.csv",
        {
            "OpenAI-ES v5": [(15, 1000), (14, 1000), (22, 1000), (16, 900), (1.9, 400), (13, 1000)],
            "OpenAI-ES v0": [
                (0.2, 1000),
                (0.0, 1000),
                (4.1, 1000),
                (0.1, 1000),
                (0.0, 1000),
                (0.3, 1000),
            ],
        },
    )
    stands = rp.proportion(
        "figures34_hopper_posteval.csv", "OpenAI-ES v0", "OpenAI-ES v5", "stands"
    )(str(tmp_path))
    assert stands.text.startswith("stands: 5 of 6 (OpenAI-ES v0) vs 0 of 6 (OpenAI-ES v5)")
    assert stands.direction and stands.p == pytest.approx(0.0152, abs=1e-4)  # Fisher, two-sided
    farther = rp.rank_sum(
        "figures34_hopper_posteval.csv", "OpenAI-ES v5", "OpenAI-ES v0", "distance"
    )(str(tmp_path))
    assert farther.direction and farther.p < 0.01
    backwards = rp.rank_sum(
        "figures34_hopper_posteval.csv", "OpenAI-ES v0", "OpenAI-ES v5", "distance"
    )(str(tmp_path))
    assert not backwards.direction
    same = rp.no_difference(
        "figures34_hopper_posteval.csv", "OpenAI-ES v0", "OpenAI-ES v5", "distance"
    )(str(tmp_path))
    assert same.p == backwards.p
    assert rp.verdict(rp._kind(same.evidence), same.direction, same.p) == "no (they differ)"
    table = rp.claims_table(str(tmp_path))
    lines = table.splitlines()
    assert len(lines) == 2 + len(rp.CLAIMS)
    assert "| proportion test (Fisher) | yes" in lines[2]  # 5/6 vs 0/6, p = 0.015
    assert lines[3].endswith("| rank-sum test | yes")
    assert lines[-1].endswith("| not measured")  # no costs.csv here


def test_render_rewrites_only_the_generated_blocks(tmp_path):
    write_rows(
        tmp_path / "figures34_walker2d_posteval.csv",
        {"OpenAI-ES v5": [(2, 600)], "OpenAI-ES v0": [(0.2, 1000)]},
    )
    block = "figures34_walker2d_behaviour"
    page = f"# Results\nprose stays\n<!-- generated: {block} -->\nold\n<!-- end: {block} -->\nend\n"
    new = rp.render(page, str(tmp_path))
    assert new.startswith("# Results\nprose stays\n") and new.endswith("end\n")
    assert "\nOpenAI-ES v5 | 1 | moves 1 | 1: 2.0 m, 600 steps\n" in new and "old" not in new
    with pytest.raises(rp.InputError, match="unknown generated block 'nope'"):
        rp.render("<!-- generated: nope -->\nx\n<!-- end: nope -->", str(tmp_path))


def test_the_results_page_is_current_with_its_data(root):
    assert rp.main([str(root / "docs" / "results.md"), "--check"]) == 0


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
    written = rp.collect([str(root)], str(tmp_path / "data"), figures=str(tmp_path / "figures"))
    pictures = sorted(p.name for p in (tmp_path / "figures").iterdir())
    # hopper_v5 is in figures 3-4's dataset too: its pictures show the one condition found.
    assert pictures == [
        f"{name}_{kind}.png"
        for name, column in (("figure2_hopper", "fitness"), ("figures34_hopper", "distance"))
        for kind in (f"box_{column}", "curves")
    ]
    assert str(tmp_path / "data" / "figure2_hopper_posteval.csv") in written
    shown = rp.pictures(str(tmp_path / "data"), "figure2_hopper")
    assert shown.splitlines()[0].startswith("![figure2_hopper: best post-evaluated fitness")
    assert shown.splitlines()[1].endswith("(figures/figure2_hopper_box_fitness.png)")
