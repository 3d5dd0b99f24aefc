"""Where the player stands: the study's figure 1, from run folders.

Each replication's best agent (``bestgS*``) plays ``episodes`` games (seeded as the
post-evaluation: ``200000 + 1000·seed + k``); after every step the player's position is
read from the emulator's RAM (:data:`xenvs.atari.PLAYERS`). Positions are counted in
4 x 4 pixel cells of the 160 x 210 screen, pooled over the replications of a condition.

- The figure: one row per game, a screenshot, then one map per condition on one colour
  scale (the share of steps spent in each cell).
- ``PREFIX_positions.csv``: game, condition, x, y (the cell's left and top pixels), steps.
- Concentration: for each replication, the share of its steps spent in its most visited
  tenth of the screen's width (16-pixel columns); per condition, the mean over its
  replications with a 90% bootstrap interval. A player parked in one place scores near 1,
  one that covers the width evenly 0.1.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

import numpy as np

from .errors import InputError

WIDTH, HEIGHT = 160, 210  # the Atari screen
CELL = 4
COLUMNS = 10  # tenths of the width, for the concentration


@dataclass
class Positions:
    """The positions of one replication's games."""

    seed: int
    xy: list[tuple[float, float]] = field(default_factory=list)
    score: list[float] = field(default_factory=list)
    screenshot: np.ndarray | None = None

    def histogram(self) -> np.ndarray:
        h = np.zeros((HEIGHT // CELL + 1, WIDTH // CELL + 1))
        for x, y in self.xy:
            h[min(max(int(y), 0), HEIGHT - 1) // CELL, min(max(int(x), 0), WIDTH - 1) // CELL] += 1
        return h

    def concentration(self) -> float:
        if not self.xy:
            return float("nan")
        columns = np.zeros(COLUMNS)
        for x, _ in self.xy:
            columns[min(max(int(x), 0), WIDTH - 1) * COLUMNS // WIDTH] += 1
        return float(columns.max() / columns.sum())


def record(
    folder: str, episodes: int, echo: Callable[[str], None] | None = None
) -> list[Positions]:
    """Positions of every replication of ``folder``."""
    from xenvs.atari import player_position

    from .agents import ini_in_folder, load_agent
    from .analysis import agent_files, seed_of
    from .config import load_config
    from .rollout import analysis_seed

    config = load_config(ini_in_folder(folder))
    files = agent_files(folder)
    if not files:
        raise InputError(f"{folder}: no bestgS*.npy (or .zip) files")
    out = []
    for path in files:
        seed = seed_of(path)
        agent = load_agent(config, path, render_mode="rgb_array")
        got = Positions(seed)

        def watch(env, step, total, info, got=got):
            where = player_position(env)
            if step > 0 and where is not None:
                got.xy.append(where)
            if got.screenshot is None and step == 60:
                got.screenshot = np.asarray(env.unwrapped.render())

        try:
            if player_position(agent.env) is None and not _has_reader(agent.env):
                raise InputError(
                    f"{folder}: {config.exp.environment} has no player-position reader "
                    "(xenvs.atari.PLAYERS knows Breakout and Centipede)"
                )
            for k in range(episodes):
                got.score.append(agent.episode(analysis_seed(seed, k), watch).reward)
        finally:
            agent.close()
        if echo is not None:
            echo(
                f"{os.path.basename(os.path.normpath(folder))} seed {seed}: {len(got.xy)} "
                f"positions, score {np.mean(got.score):.1f}"
            )
        out.append(got)
    return out


def _has_reader(env) -> bool:
    from xenvs.atari import PLAYERS, game_name

    return game_name(env) in PLAYERS


def game_of(folder: str) -> str:
    from .agents import ini_in_folder
    from .config import load_config

    return load_config(ini_in_folder(folder)).exp.environment


@dataclass(frozen=True)
class Concentration:
    game: str
    condition: str
    mean: float
    low: float
    high: float
    replications: int


Games = dict[str, list[tuple[str, list[Positions]]]]  # game -> [(condition, replications)]


def record_games(
    folders: Sequence[str],
    labels: Sequence[str],
    episodes: int,
    echo: Callable[[str], None] | None = None,
) -> Games:
    """Run every replication of every folder (a condition) and group them by game."""
    if len(labels) != len(folders):
        raise InputError("give one label per run folder")
    games: Games = {}
    for folder, label in zip(folders, labels, strict=True):
        games.setdefault(game_of(folder), []).append((label, record(folder, episodes, echo)))
    return games


def histogram_rows(games: Games) -> list[dict]:
    """The position histograms as rows (game, condition, cell x, cell y, steps)."""
    rows = []
    for game, conditions in games.items():
        for label, reps in conditions:
            total = sum(p.histogram() for p in reps)
            for (cy, cx), n in np.ndenumerate(total):
                if n:
                    rows.append(
                        {
                            "game": game,
                            "condition": label,
                            "x": cx * CELL,
                            "y": cy * CELL,
                            "steps": int(n),
                        }
                    )
    return rows


def concentrations(games: Games) -> list[Concentration]:
    """How concentrated each condition's positions are: the mean over replications of the
    share of steps in the most visited tenth of the width, with a 90% bootstrap interval."""
    from .analysis import bootstrap_mean_ci

    out = []
    for game, conditions in games.items():
        for label, reps in conditions:
            values = np.array([p.concentration() for p in reps])
            values = values[np.isfinite(values)]
            if values.size:
                mean, low, high = bootstrap_mean_ci(values[:, None], confidence=0.9)
                out.append(
                    Concentration(
                        game, label, float(mean[0]), float(low[0]), float(high[0]), int(values.size)
                    )
                )
    return out


def plot_maps(games: Games, out: str) -> None:
    """One row per game: a screenshot, then each condition's map, on one colour scale."""
    from matplotlib.colors import PowerNorm

    from .analysis import pyplot, save_figure

    plt = pyplot()
    ncols = 1 + max(len(c) for c in games.values())
    fig, axes = plt.subplots(
        len(games), ncols, figsize=(2.6 * ncols, 3.4 * len(games)), squeeze=False
    )
    for r, (game, conditions) in enumerate(games.items()):
        maps = {}
        for label, reps in conditions:
            total = sum(p.histogram() for p in reps)
            maps[label] = total / max(total.sum(), 1.0)
        top = max(m.max() for m in maps.values()) or 1.0
        shot = next(
            (p.screenshot for _, reps in conditions for p in reps if p.screenshot is not None), None
        )
        axes[r][0].imshow(shot if shot is not None else np.zeros((HEIGHT, WIDTH, 3), np.uint8))
        axes[r][0].set_title(game.split("/")[-1], fontsize="small")
        for c, (label, m) in enumerate(maps.items(), start=1):
            image = axes[r][c].imshow(
                m,
                cmap="magma",
                norm=PowerNorm(0.5, vmin=0, vmax=top),  # rare cells stay visible
                extent=(0, WIDTH, HEIGHT, 0),
                interpolation="nearest",
            )
            axes[r][c].set_title(f"{label}", fontsize="small")
        fig.colorbar(
            image, ax=list(axes[r][1 : len(maps) + 1]), fraction=0.05, label="share of steps"
        )
        for c in range(len(maps) + 1, ncols):
            axes[r][c].axis("off")
        for c in range(ncols):
            axes[r][c].set_xticks([])
            axes[r][c].set_yticks([])
    save_figure(fig, out)
    plt.close(fig)


def figure(
    folders: Sequence[str],
    labels: Sequence[str],
    prefix: str,
    episodes: int = 1,
    echo: Callable[[str], None] | None = print,
) -> list[Concentration]:
    """Figure 1's maps of ``folders`` (conditions, grouped by game): ``PREFIX_positions.png``,
    the histograms (``PREFIX_positions.csv``) and the concentrations
    (``PREFIX_concentration.csv``), which it also returns."""
    from .analysis import write_csv

    games = record_games(folders, labels, episodes, echo)
    result = concentrations(games)
    plot_maps(games, f"{prefix}_positions.png")
    write_csv(
        f"{prefix}_positions.csv", histogram_rows(games), ["game", "condition", "x", "y", "steps"]
    )
    write_csv(
        f"{prefix}_concentration.csv",
        [c.__dict__ for c in result],
        ["game", "condition", "mean", "low", "high", "replications"],
    )
    if echo is not None:
        echo("share of steps in the most visited tenth of the screen's width (90% bootstrap CI):")
        for c in result:
            echo(
                f"  {c.game} {c.condition}: {c.mean:.2f} [{c.low:.2f}, {c.high:.2f}] "
                f"(n={c.replications})"
            )
        for ext in ("positions.png", "positions.csv", "concentration.csv"):
            echo(f"wrote {prefix}_{ext}")
    return result
