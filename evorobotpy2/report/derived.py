"""Measurements made from the archive without training: two claims of the study that the
archived agents and curves answer as they are. Each measure is defined here, and on the
page, before it was first computed.

- **Robustness to small action noise** (figure 2: "the addition of small perturbations to
  the action vector permits to generate solutions which are robust with respect to this
  form of perturbation"). The archived best agents of figure 2's deterministic condition
  (``hopper_v5``, ``walker2d_v5``) are post-evaluated *with* gaussian action noise of
  standard deviation 0.01, and those of its gaussian-0.01 condition (``*_noise1``)
  *without* it, each over the same 5 analysis episodes as their archived rows (seeds
  ``200000 + 1000·seed + k``), into ``robustness_posteval.csv``. A replication's
  robustness is its mean fitness with the noise minus without it (paired by seed).
- **Steps to a level** ("ES needs more steps"): on Hopper ``-v0``, where both OpenAI-ES
  and PPO keep their agents up, the environment steps at which a replication's best
  post-evaluated return (``bestgfit``, the ``-v0`` reward, the same units for both)
  first reaches :data:`LEVEL` = 1000: what an agent earns by staying up for the whole
  1000-step episode (the alive bonus, +1 per step) with no net cost. A replication that
  never reaches it within the budget is censored at the budget (ranked above every one
  that does), into ``steps_to_level.csv``. OpenAI-ES counts its post-evaluation steps
  too (evorobotpy2's counter), PPO does not (stable-baselines3's): docs/reproduce.md; so
  each row also gives the most steps its post-evaluations can have taken by then
  (``post_steps_max``: pepisodes × maxsteps per generation for OpenAI-ES, 0 for PPO),
  for a comparison of training steps with training steps.
- **One agent in both conditions** (figures 3-4, OpenAI-ES): a seed gives both reward
  versions the same initial network and the same first perturbations, so a replication
  whose best agent dates from its first generation can keep the very agent its twin
  keeps. Per pair of conditions (without, with the incentive) and per seed both hold, is
  the best agent file byte for byte the same, into ``same_agents.csv``: such a seed's two
  rows are one agent measured twice.
- **The course of training** (figures 3-4, BipedalWalkerHardcore): per replication, from
  its ``statS``: how many generations the budget bought, the generation (and steps) of
  its best post-evaluated agent (the first record at which ``bestgfit`` reaches its final
  value: the agent the archive keeps), and the population mean (``avgfit``) over the
  first and the last :data:`COURSE_WINDOW` generations, into ``training_course.csv``. A
  description, no test.
"""

from __future__ import annotations

import filecmp
import os
from collections.abc import Callable

import numpy as np

from ..agents import ini_in_folder
from ..analysis import (
    CSV_FIELDS,
    agent_files,
    episode_rows,
    read_csv,
    seed_of,
    stat_files,
    write_csv,
)
from ..config import load_config
from ..results import STAT_COLUMNS, read_stat

NOISE = {"action_noise": "1", "action_noise_range": "0.01"}
NO_NOISE = {"action_noise": "0"}
ROBUSTNESS = "robustness_posteval.csv"
# (label, condition, the setting it is evaluated with)
ROBUSTNESS_AGENTS = tuple(
    (f"{robot} {label}", f"{robot}_{suffix}", setting)
    for robot in ("hopper", "walker2d")
    for label, suffix, setting in (
        ("deterministic, with noise 0.01", "v5", NOISE),
        ("gaussian 0.01, without noise", "noise1", NO_NOISE),
    )
)
EPISODES = 5

LEVEL = 1000.0
STEPS_TO_LEVEL = "steps_to_level.csv"
STEPS_FIELDS = ("condition", "seed", "level", "steps", "reached", "budget", "post_steps_max")
LEVEL_CONDITIONS = (
    ("OpenAI-ES v0", "hopper_v0"),
    ("PPO-1 v0", "hopper_v0_ppo"),
    ("PPO-2 v0", "hopper_v0_ppo_zoo"),
    ("PPO-3 v0", "hopper_v0_ppo_zoolr"),
    ("tuned PPO v0", "hopper_v0_ppo_rlzoo"),
    # Hopper v5, where both algorithms have walking replications (the plan's M4)
    ("OpenAI-ES v5", "hopper_v5"),
    ("PPO-1 v5", "hopper_v5_ppo"),
    ("PPO-2 v5", "hopper_v5_ppo_zoo"),
    ("PPO-3 v5", "hopper_v5_ppo_zoolr"),
)

SAME_AGENTS = "same_agents.csv"
SAME_FIELDS = ("pair", "seed", "same")
# (the pair on the page, the condition without the incentive, the one with it)
SAME_AGENT_PAIRS = (
    ("OpenAI-ES Hopper", "hopper_v5", "hopper_v0"),
    ("OpenAI-ES Walker2D", "walker2d_v5", "walker2d_v0"),
    ("OpenAI-ES BipedalWalkerHardcore", "bipedal_hardcore_v5", "bipedal_hardcore_v3"),
)


def collect(
    find: Callable[[str], str | None], data: str, echo: Callable[[str], None] | None = None
) -> list[str]:
    written = []
    if any(find(c) for _, c, _ in ROBUSTNESS_AGENTS):
        written.append(robustness(find, os.path.join(data, ROBUSTNESS), echo))
    if any(find(c) for _, c in LEVEL_CONDITIONS):
        written.append(steps_to_level(find, os.path.join(data, STEPS_TO_LEVEL)))
    if any(find(a) and find(b) for _, a, b in SAME_AGENT_PAIRS):
        written.append(same_agents(find, os.path.join(data, SAME_AGENTS)))
    if any(find(c) for _, c in COURSE_CONDITIONS):
        written.append(training_course(find, os.path.join(data, TRAINING_COURSE)))
    from . import controls

    if any(find(c) for control in controls.CONTROLS for c in control.conditions.values()):
        written.append(controls.collect(find, os.path.join(data, controls.CONTROLS_CSV)))
        written.append(controls.collect_quickly(find, os.path.join(data, controls.QUICKLY_CSV)))
    return written


def robustness(
    find: Callable[[str], str | None], out: str, echo: Callable[[str], None] | None = None
) -> str:
    """``out``'s rows for every archived agent of :data:`ROBUSTNESS_AGENTS`; rows already
    there are kept (each agent is evaluated once)."""
    rows = read_csv(out)
    done = {(r["condition"], int(r["seed"])) for r in rows}
    for label, condition, setting in ROBUSTNESS_AGENTS:
        folder = find(condition)
        if folder is None:
            continue
        config = load_config(ini_in_folder(folder), setting)
        for path in agent_files(folder):
            seed = seed_of(path)
            if (label, seed) in done:
                continue
            rows.extend(episode_rows(label, config, path, EPISODES))
            write_csv(out, rows, CSV_FIELDS)
            if echo is not None:
                echo(f"robustness: {label} seed {seed} post-evaluated")
    order = [label for label, _, _ in ROBUSTNESS_AGENTS]
    rows.sort(key=lambda r: (order.index(r["condition"]), int(r["seed"]), int(r["episode"])))
    write_csv(out, rows, CSV_FIELDS)
    return out


TRAINING_COURSE = "training_course.csv"
COURSE_FIELDS = (
    "condition",
    "seed",
    "generations",
    "steps",
    "kept_generation",
    "kept_steps",
    "first_mean",
    "last_mean",
)
COURSE_CONDITIONS = (
    ("OpenAI-ES v5", "bipedal_hardcore_v5"),
    ("OpenAI-ES v3", "bipedal_hardcore_v3"),
)
COURSE_WINDOW = 5


def steps_to_level(find: Callable[[str], str | None], out: str) -> str:
    rows = []
    column = STAT_COLUMNS.index("bestgfit")
    for label, condition in LEVEL_CONDITIONS:
        folder = find(condition)
        if folder is None:
            continue
        config = load_config(ini_in_folder(folder))
        budget = config.maxsteps_budget
        # OpenAI-ES's counter holds its post-evaluations (pepisodes episodes of at most
        # maxsteps each generation), stable-baselines3's does not: the most they can be.
        per_record = (
            config.post_episodes * config.policy.maxsteps if config.exp.algo == "OpenAI-ES" else 0
        )
        for path in stat_files(folder):
            stat = read_stat(path)
            at = np.flatnonzero(stat[:, column] >= LEVEL)
            records = int(at[0]) + 1 if len(at) else len(stat)
            rows.append(
                {
                    "condition": label,
                    "seed": seed_of(path),
                    "level": LEVEL,
                    "steps": float(stat[at[0], 0]) if len(at) else budget,
                    "reached": int(len(at) > 0),
                    "budget": budget,
                    "post_steps_max": per_record * records,
                }
            )
    write_csv(out, rows, STEPS_FIELDS)
    return out


def same_agents(find: Callable[[str], str | None], out: str) -> str:
    rows = []
    for pair, without, with_ in SAME_AGENT_PAIRS:
        a, b = find(without), find(with_)
        if a is None or b is None:
            continue
        theirs = {seed_of(p): p for p in agent_files(b)}
        for path in agent_files(a):
            twin = theirs.get(seed_of(path))
            if twin is not None:
                same = filecmp.cmp(path, twin, shallow=False)
                rows.append({"pair": pair, "seed": seed_of(path), "same": int(same)})
    write_csv(out, rows, SAME_FIELDS)
    return out


def training_course(find: Callable[[str], str | None], out: str) -> str:
    rows = []
    steps, best, mean = (STAT_COLUMNS.index(c) for c in ("steps", "bestgfit", "avgfit"))
    for label, condition in COURSE_CONDITIONS:
        folder = find(condition)
        if folder is None:
            continue
        for path in stat_files(folder):
            stat = read_stat(path)
            if not len(stat):
                continue
            kept = int(np.argmax(stat[:, best]))  # the first record at the final value
            rows.append(
                {
                    "condition": label,
                    "seed": seed_of(path),
                    "generations": len(stat),
                    "steps": float(stat[-1, steps]),
                    "kept_generation": kept + 1,
                    "kept_steps": float(stat[kept, steps]),
                    "first_mean": float(np.mean(stat[:COURSE_WINDOW, mean])),
                    "last_mean": float(np.mean(stat[-COURSE_WINDOW:, mean])),
                }
            )
    write_csv(out, rows, COURSE_FIELDS)
    return out
