"""The page: its generated blocks (``<!-- generated: NAME -->`` ... ``<!-- end: NAME -->``),
each a function of the data folder (:data:`BLOCKS`), and :func:`render`, which rewrites
them and nothing else, so that no number on the page is copied by hand. Also the CPU-hour
estimates (from ``reproduce.py``'s plans) and the archive's README table.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable, Mapping, Sequence

from ..errors import InputError
from . import (
    archive_tables,
    claims,
    draw,
    inshort,
    planpage,
    scoring,
    slime_tables,
    tables,
)
from .datasets import DATASETS

STUDY_FIGURES = ("figure1", "figure2", "figure3", "figure4", "figure5", "figure6")


def hours(
    conditions: Sequence[tuple[str, str]],
    held: int = 0,
    done: Mapping[tuple[str, int], int] | None = None,
) -> float:
    """CPU-hours on one core to bring each (figure, condition) from ``held`` replications
    to the figure's (the study's 10; figure 1's 5), from the measured throughputs; ``done``
    gives the steps already trained by replications under way, (condition, seed) -> steps,
    which are not counted again."""
    from ..experiments import EXPERIMENTS, Request, plan
    from ..figures import steps_per_second

    done = done or {}
    total = 0.0
    for figure, condition in dict.fromkeys(conditions):
        wanted = EXPERIMENTS[figure].replications
        if held >= wanted:
            continue
        request = Request((figure,), only=(condition,), seeds=tuple(range(held + 1, wanted + 1)))
        for j in plan(request, write=False).jobs:
            left = j.budget - min(j.budget, done.get((condition, j.seed), 0))
            total += left / 3600.0 / steps_per_second(j.config)
    return total


def cpu_hours(data: str) -> str:
    """``reproduce.py list``'s estimate of each figure of the study at its replications."""
    from ..experiments import EXPERIMENTS, Request, plan
    from ..figures import steps_per_second

    out, total, seen = [], 0.0, set()
    for name in STUDY_FIGURES:
        jobs = [j for j in plan(Request((name,)), write=False).jobs if j.name not in seen]
        seen.update(j.name for j in jobs)
        h = sum(j.budget / 3600.0 / steps_per_second(j.config) for j in jobs)
        total += h
        out.append([name, EXPERIMENTS[name].title, f"{h:,.0f}"])
    out.append(["all", "(a condition shared by two figures counted once)", f"{total:,.0f}"])
    return tables.markdown(["figure", "what", "CPU-hours on one core"], out)


def _figures_folder(data: str) -> str:
    return os.path.join(os.path.dirname(os.path.abspath(data)), "figures")


def _picture(file: str, caption: str) -> Callable[[str], str]:
    def block(data: str) -> str:
        if os.path.exists(os.path.join(_figures_folder(data), file)):
            return f"![{caption}](figures/{file})"
        return "(no picture yet)"

    return block


BLOCKS: dict[str, Callable[[str], str]] = {
    "counts": claims.counts,
    "summary": claims.summary,
    "claims": lambda d: claims.table(d, hours),
    "plan": planpage.section,
    "in_short": inshort.sentences,
    "costs": archive_tables.costs,
    "cpu_hours": cpu_hours,
    "readings": slime_tables.readings,
    "robustness": archive_tables.robustness,
    "steps_to_level": archive_tables.steps_to_level,
    "same_agents": archive_tables.same_agents,
    "training_course": archive_tables.training_course,
    "protocol2_scoring": scoring.table,
    "ppo_controls": tables.ppo_controls,
    "protocol2_figure5": _picture(
        draw.PROTOCOL2_FIGURE5,
        "protocol 2, figure 5: standard OpenAI-ES's population mean during training, per game "
        "and reading (mean over replications, shaded: 90% bootstrap interval), and in the "
        "game-lives panels (the package's game) the training games of the PPO reading the "
        "Slime rows read, each replication, PPO-1's beside in grey",
    ),
}


def _register() -> None:
    for name, ds in DATASETS.items():
        BLOCKS[f"{name}_summary"] = lambda d, n=name, u=ds.unit: tables.summary(d, n, u)
        BLOCKS[f"{name}_tests"] = lambda d, n=name: tables.pairwise(d, n)
        BLOCKS[f"{name}_pictures"] = lambda d, n=name: draw.markdown_pictures(
            _figures_folder(d), n, tables.most_replications(d, n)
        )
        BLOCKS[f"{name}_unfinished"] = lambda d, n=name: tables.unfinished(d, n)
        if ds.column == "distance":
            BLOCKS[f"{name}_behaviour"] = lambda d, n=name: tables.behaviours(d, n)
        if ds.learning:
            BLOCKS[f"{name}_learning"] = lambda d, n=name: slime_tables.learning(d, n)
        if name.startswith("protocol2_"):
            reading = name.removeprefix("protocol2_")
            BLOCKS[f"{name}_tests"] = lambda d, r=reading: slime_tables.protocol2_tests(d, r)
            BLOCKS[f"{name}_replications"] = lambda d, r=reading: (
                slime_tables.protocol2_replications(d, r)
            )
            BLOCKS[f"{name}_figure6"] = _picture(
                draw.protocol2_figure6_name(name),
                f"{name}: figure 6, (ii) and (iii) per replication, box plots",
            )


_register()

MARKER = re.compile(r"<!-- generated: (\S+) -->\n.*?<!-- end: \1 -->", re.S)


def render(page: str, data: str) -> str:
    """``page`` with every generated block rewritten from ``data``."""

    def block(m: re.Match) -> str:
        name = m.group(1)
        if name not in BLOCKS:
            raise InputError(f"unknown generated block {name!r}; known: {', '.join(BLOCKS)}")
        return f"<!-- generated: {name} -->\n{BLOCKS[name](data)}\n<!-- end: {name} -->"

    return MARKER.sub(block, page)


def _unfinished_bytes(root: str, condition: str) -> tuple[int, int]:
    """The replications still training in ``condition`` and the bytes their kept
    checkpoints and agents take."""
    from ..archive import Archive

    archive = Archive(root)
    folder = os.path.join(archive.folder(condition), "unfinished")
    size = sum(
        os.path.getsize(os.path.join(here, name))
        for here, _, names in os.walk(folder)
        for name in names
    )
    return len(archive.unfinished_seeds(condition)), size


def archive_table(root: str) -> str:
    """The archive's conditions: finished replications, their weight on disk and per
    replication; the replications still training and their checkpoints' weight; totals."""
    from ..archive import weight

    sizes = weight(root)
    if not sizes:
        return "(empty)"
    rows, training, kept = [], 0, 0
    for name, (n, size) in sizes.items():
        k, extra = _unfinished_bytes(root, name)
        training, kept = training + k, kept + extra
        rows.append(
            [
                name,
                n,
                f"{size / 1024:.0f} KB",
                f"{size / 1024 / n:.0f} KB" if n else "",
                f"{k}: {extra / 1024:.0f} KB" if k else "",
            ]
        )
    total = sum(size for _, size in sizes.values())
    count = sum(n for n, _ in sizes.values())
    rows.append(["all", count, f"{total / 2**20:.1f} MB", "", f"{training}: {kept / 2**20:.1f} MB"])
    header = [
        "condition",
        "replications",
        "on disk",
        "per replication",
        "still training: replications, checkpoints on disk",
    ]
    return tables.markdown(header, rows)


def archive_readme(root: str) -> None:
    """Rewrite the archive table of ``ROOT/README.md`` (when the root has one)."""
    path = os.path.join(root, "README.md")
    if not os.path.exists(path):
        return
    with open(path) as fh:
        text = fh.read()
    block = f"<!-- generated: archive -->\n{archive_table(root)}\n<!-- end: archive -->"
    new = re.sub(
        r"<!-- generated: archive -->\n.*?<!-- end: archive -->", lambda _: block, text, flags=re.S
    )
    if new != text:
        from ..files import save_text

        save_text(path, new)
