"""The page's pictures, drawn from the archive into docs/figures: each dataset's training
curves (mean over replications, shaded 90% bootstrap interval of the mean, as the study
draws them) and its box plot (one value per replication), the curves of replications still
training, and figure 5 of protocol 2 (one panel per game and reading).

Every picture's file name is given by a function here, so that the page's Markdown
(:func:`markdown_pictures`) and the drawing agree.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence

import numpy as np

from ..analysis import (
    align,
    bootstrap_mean_ci,
    load_curves,
    per_replication,
    plot_boxes,
    plot_curves,
    pyplot,
    save_figure,
    stat_files,
)
from .datasets import DATASETS, PROTOCOL2_LABELS, READINGS, Dataset

CURVE_CAPTIONS = {
    "bestgfit": "best post-evaluated fitness so far during training",
    "avgfit": "mean fitness during training (OpenAI-ES: its population's; PPO: its last 100 "
    "training episodes'; in the training reward's units)",
}
CONFIDENCE = 0.9


def figure_names(name: str, ds: Dataset) -> list[str]:
    """The pictures of dataset ``name`` (:func:`draw`), in the order the page shows them."""
    curves = [f"{name}_curves.png"] + [f"{name}_curves_{c}.png" for c in ds.curves[1:]]
    return [*curves, f"{name}_box_{ds.column}.png"]


def draw(
    name: str,
    ds: Dataset,
    folders: Sequence[tuple[str, str]],
    rows: Sequence[dict],
    out: str,
    seeds: set[int] | None = None,
) -> list[str]:
    """Dataset ``name``'s curves (each of its statS columns) and box plot, in ``out``."""
    os.makedirs(out, exist_ok=True)
    paths = [os.path.join(out, n) for n in figure_names(name, ds)]
    for path, column in zip(paths, ds.curves, strict=False):
        curves = {label: load_curves(folder, column, seeds) for label, folder in folders}
        plot_curves(curves, path, ylabel=column)
    groups = per_replication(rows, ds.column)
    plot_boxes(groups, paths[-1], ylabel=f"post-evaluated {ds.column} (mean over episodes)")
    return paths


def markdown_pictures(figures: str, name: str, replications: int) -> str:
    """The Markdown images of dataset ``name`` that ``figures`` holds; ``replications``:
    the most any of its conditions has (one: its curves are single runs)."""
    ds = DATASETS[name]
    spread = (
        "one replication"
        if replications <= 1
        else "mean over replications, shaded: 90% bootstrap interval"
    )
    captions = [f"{name}: {CURVE_CAPTIONS.get(c, c)} ({spread})" for c in ds.curves]
    captions.append(f"{name}: post-evaluated {ds.column}, one value per replication")
    shown = [
        f"![{caption}](figures/{file})"
        for file, caption in zip(figure_names(name, ds), captions, strict=True)
        if os.path.exists(os.path.join(figures, file))
    ]
    return "\n".join(shown) or "(no pictures yet)"


def unfinished_picture(name: str, column: str) -> str:
    suffix = "" if column == "bestgfit" else f"_{column}"
    return f"{name}_unfinished_curves{suffix}.png"


def unfinished_curves(
    name: str, curves: dict[str, dict[str, list[tuple[np.ndarray, np.ndarray]]]], out: str
) -> list[str]:
    """The curves so far of a dataset's replications still training, one picture per
    statS column."""
    os.makedirs(out, exist_ok=True)
    paths = []
    for column, by_label in curves.items():
        path = os.path.join(out, unfinished_picture(name, column))
        plot_curves(by_label, path, ylabel=f"{column} so far")
        paths.append(path)
    return paths


def protocol2_figure6_name(name: str) -> str:
    return f"{name}_figure6.png"


def protocol2_figure6(name: str, ds: Dataset, rows: Sequence[dict], out: str) -> list[str]:
    """Figure 6 as the study draws it, beside the score: box plots of each condition's
    replications on (ii), the reading's units, and on (iii), the standard-game score."""
    groups: dict[str, dict[str, list[float]]] = {"ii": {}, "iii": {}}
    for label, _ in ds.conditions:
        mine = [r for r in rows if r["condition"] == label]
        if not mine:
            continue
        for key, value in (("ii", ds.units), ("iii", lambda r: float(r["fitness"]))):
            by: dict[int, list[float]] = {}
            for r in mine:
                by.setdefault(int(r["seed"]), []).append(value(r))
            groups[key][label] = [float(np.mean(v)) for _, v in sorted(by.items())]
    if not groups["ii"]:
        return []
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(11, 4.5))
    for ax, (key, ylabel) in zip(
        axes,
        (("ii", "(ii) performance in the reading's units"), ("iii", "(iii) standard-game score")),
        strict=True,
    ):
        g = groups[key]
        ax.boxplot(list(g.values()), whis=1.5)
        ax.set_xticks(
            range(1, len(g) + 1),
            [f"{k.replace(', ', chr(10))}\n(n={len(v)})" for k, v in g.items()],
        )
        ax.set_ylabel(f"{ylabel}, mean of 50 games")
        ax.grid(alpha=0.3, axis="y")
    fig.suptitle(
        f"{name}: one value per replication; box: IQR, line: median, whiskers: 1.5 IQR",
        fontsize="small",
    )
    fig.tight_layout()
    os.makedirs(out, exist_ok=True)
    path = os.path.join(out, protocol2_figure6_name(name))
    save_figure(fig, path)
    plt.close(fig)
    return [path]


PROTOCOL2_FIGURE5 = "protocol2_figure5.png"


def _finished(folder: str | None) -> str | None:
    return folder if folder is not None and stat_files(folder) else None


# Figure 5's PPO control: the package's game, which is protocol 2's game-lives reading.
CONTROL_READING = "game_lives"  # the package's game: PPO's training reward, in its units
# Each PPO reading's Slime Volley folders: (standard game, symmetrical game).
PPO_FOLDERS = {
    1: ("slimevolley_ppo", "slimevolley_symmetric_ppo"),
    2: ("slimevolley_ppo_zoo", "slimevolley_symmetric_ppo_zoo"),
}
GAME_NAMES = {
    "standard game, standard": "standard game",
    "symmetrical, standard": "symmetrical game",
}


def control_curves(folder: str | None) -> tuple[list[tuple[np.ndarray, np.ndarray]], str]:
    """The PPO control's training-episode mean (statS ``avgfit``: its last 100 training
    games' mean score) per replication, from its finished runs or else from the archive's
    kept checkpoints, and how far they are ("" when finished)."""
    if folder is None:
        return [], ""
    if stat_files(folder):
        return load_curves(folder, "avgfit"), ""
    from ..archive import Archive
    from ..config import load_config
    from ..results import STAT_COLUMNS

    archive = Archive(os.path.dirname(os.path.abspath(folder)))
    condition = os.path.basename(os.path.abspath(folder))
    index = STAT_COLUMNS.index("avgfit")
    curves, reached = [], []
    for seed in archive.unfinished_seeds(condition):
        steps, stat = archive.progress(condition, seed)
        if len(stat):
            curves.append((stat[:, 0], stat[:, index]))
            reached.append(steps)
    if not curves:
        return [], ""
    budget = load_config(archive.ini(condition)).maxsteps_budget
    return curves, f"training: {min(1.0, min(reached) / budget):.0%}"


def ppo_curves(find: Callable[[str], str | None], reading: int) -> list[tuple[int, list]]:
    """Figure 5's PPO: [(reading, [control_curves of the standard game, of the
    symmetrical game])], the rows' reading first, then PPO-1 when that is another."""
    shown = [reading] + ([1] if reading != 1 else [])
    return [(k, [control_curves(find(folder)) for folder in PPO_FOLDERS[k]]) for k in shown]


def protocol2_figure5(find: Callable[[str], str | None], out: str, reading: int = 1) -> list[str]:
    """Figure 5 as the study draws it, for OpenAI-ES under protocol 2: standard OpenAI-ES's
    population mean during training (the training reward's units), one panel per game
    (columns) and reading (rows), mean over replications with its 90% bootstrap interval;
    in the game-lives panels (the package's game, PPO's training reward: the same units)
    the training-episode means of PPO reading ``reading`` (the one the rows read), each
    replication, and PPO-1's beside in grey when that is another reading. Nothing is drawn
    until one reading has both games."""
    readings = [(r, s) for r, s, _ in READINGS if r != "game_time"]
    games = list(PROTOCOL2_LABELS[:2])  # standard OpenAI-ES on each game
    # A condition folder of the archive exists from its first kept checkpoint: a panel
    # needs a finished replication.
    panels = {
        (r, label): _finished(find(folder + suffix))
        for r, suffix in readings
        for label, folder in games
    }
    if not any(all(panels[(r, g)] for g, _ in games) for r, _ in readings):
        return []
    ppo = ppo_curves(find, reading)
    plt = pyplot()
    fig, axes = plt.subplots(len(readings), len(games), figsize=(10, 3.6 * len(readings)))
    for i, (reading_name, _) in enumerate(readings):
        for j, (label, _) in enumerate(games):
            ax = axes[i][j]
            folder = panels[(reading_name, label)]
            title = f"{GAME_NAMES[label]}, trained under {reading_name.replace('_', '-')}"
            ax.set_title(title, fontsize="small")
            ax.grid(alpha=0.3)
            if folder is None:
                ax.text(0.5, 0.5, "not run", ha="center", transform=ax.transAxes)
                continue
            curves = load_curves(folder, "avgfit")
            grid, values = align(curves)
            mean, low, high = bootstrap_mean_ci(values, CONFIDENCE)
            line = ax.plot(grid, mean, label=f"standard OpenAI-ES (n={len(curves)})")[0]
            ax.fill_between(grid, low, high, color=line.get_color(), alpha=0.25, linewidth=0)
            for k, panels_of in ppo if reading_name == CONTROL_READING else ():
                control, control_state = panels_of[j]
                if not control:
                    continue
                state = f", {control_state}" if control_state else ""
                name = f"PPO-{k}, its training games (n={len(control)}{state})"
                style = {"color": "tab:orange"} if k == reading else {"color": "0.6", "ls": "--"}
                for m, (steps, values) in enumerate(control):
                    ax.plot(steps, values, label=None if m else name, **style)
            ax.set_xlabel("environment steps")
            ax.set_ylabel("mean fitness (training units)")
            ax.legend(fontsize="x-small", loc="lower right" if i else "upper right")
    fig.suptitle(
        "Protocol 2, figure 5: OpenAI-ES, mean over replications, shaded: 90% bootstrap CI "
        "of the mean; PPO: each replication",
        fontsize="small",
    )
    fig.tight_layout()
    path = os.path.join(out, PROTOCOL2_FIGURE5)
    os.makedirs(out, exist_ok=True)
    save_figure(fig, path)
    plt.close(fig)
    return [path]
