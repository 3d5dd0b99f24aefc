"""The network's activity during a replay, evorobotpy2's ``-d`` (its window of neuron
activations), headless: every step's activations written out as a CSV, drawn as a picture
and, with ``--video``, as a panel beside the world.

Invariants:

- a row is one step of one robot's network: ``episode`` (from 0), ``step`` (from 1: the
  activations that chose the step's action), ``robot`` (from 0), then every neuron in
  evonet's order, named ``input_i``, ``hidden_i``, ``output_i`` (inputs as the network saw
  them, normalised and clipped; outputs before any action noise);
- the values are the network's own (``net.neurons`` after each activation), written with
  ``repr`` so that reading them back gives the same floats;
- only agents on evonet's networks have neurons to show; any other is refused
  (:class:`~evorobotpy2.errors.InputError`) before the replay starts.
"""

from __future__ import annotations

import csv
import io
import os
from collections.abc import Callable
from typing import Any

import numpy as np

from .errors import InputError
from .files import save_text

GROUPS = ("input", "hidden", "output")
LABELS = {"input": "inputs", "hidden": "hidden", "output": "outputs"}


def network_of(agent: Any, what: str) -> Any:
    """The evonet policy behind ``agent`` (its ``net.neurons``), or bad input naming
    ``what`` (the agent file)."""
    policy = getattr(agent, "policy", None)
    if policy is None or not hasattr(policy, "neuron_groups"):
        raise InputError(
            f"{what}: -d shows the neurons of evonet's networks (OpenAI-ES, SSS); this "
            "agent has none to show"
        )
    return policy


def columns(policy: Any) -> list[str]:
    ninputs, nhidden, noutputs, _ = policy.neuron_groups()
    sizes = dict(zip(GROUPS, (ninputs, nhidden, noutputs), strict=True))
    return [f"{g}_{i}" for g in GROUPS for i in range(sizes[g])]


class NeuronRecorder:
    """A rollout hook (``on_step``) that keeps every step's activations of ``policy``'s
    networks; ``then`` (another hook, a video's) is called after it."""

    def __init__(self, policy: Any, then: Callable[..., None] | None = None) -> None:
        self.policy = policy
        self.then = then
        self.robots = policy.neuron_groups()[3]
        self.episode = -1
        self.rows: list[tuple[int, int, int, np.ndarray]] = []

    def __call__(self, env: Any, step: int, total: float, info: dict) -> None:
        if step == 0:
            self.episode += 1
        else:
            values = self.policy.net.neurons.reshape(self.robots, -1)
            for robot in range(self.robots):
                self.rows.append((self.episode, step, robot, values[robot].copy()))
        if self.then is not None:
            self.then(env, step, total, info)

    def latest(self) -> np.ndarray:
        """The last step's activations, one row per robot."""
        return np.stack([r[3] for r in self.rows[-self.robots :]])

    def csv_text(self) -> str:
        out = io.StringIO()
        writer = csv.writer(out, lineterminator="\n")
        writer.writerow(["episode", "step", "robot", *columns(self.policy)])
        for episode, step, robot, values in self.rows:
            writer.writerow([episode, step, robot, *(repr(float(v)) for v in values)])
        return out.getvalue()

    def save_csv(self, path: str) -> str:
        save_text(path, self.csv_text())
        return path

    def save_picture(self, path: str, title: str) -> str:
        """Each group of neurons as a colour map over the steps (robot 0; episodes one
        after the other, a line between them)."""
        from .analysis import pyplot  # matplotlib, headless

        plt = pyplot()
        ninputs, nhidden, noutputs, _ = self.policy.neuron_groups()
        mine = [r for r in self.rows if r[2] == 0]
        values = np.stack([r[3] for r in mine]) if mine else np.zeros((0, ninputs + nhidden))
        bounds = [0, ninputs, ninputs + nhidden, ninputs + nhidden + noutputs]
        shown = [
            (g, bounds[k], bounds[k + 1]) for k, g in enumerate(GROUPS) if bounds[k + 1] > bounds[k]
        ]
        heights = [max(2, b - a) for _, a, b in shown]
        fig, axes = plt.subplots(
            len(shown),
            1,
            figsize=(10, 1.2 + 0.18 * sum(heights)),
            sharex=True,
            gridspec_kw={"height_ratios": heights},
            squeeze=False,
        )
        starts = [i for i in range(1, len(mine)) if mine[i][0] != mine[i - 1][0]]
        for ax, (group, a, b) in zip(axes[:, 0], shown, strict=True):
            block = values[:, a:b].T
            limit = float(np.max(np.abs(block))) if block.size else 1.0
            image = ax.imshow(
                block,
                aspect="auto",
                interpolation="nearest",
                cmap="coolwarm",
                vmin=-(limit or 1.0),
                vmax=limit or 1.0,
            )
            for x in starts:
                ax.axvline(x - 0.5, color="black", linewidth=0.8)
            ax.set_ylabel(f"{LABELS[group]}\n({b - a})")
            fig.colorbar(image, ax=ax, pad=0.01)
        axes[-1, 0].set_xlabel("step (episodes one after the other)")
        axes[0, 0].set_title(title, fontsize=9)
        fig.tight_layout()
        from .files import write_atomic

        kind = os.path.splitext(path)[1].lstrip(".") or "png"
        write_atomic(path, lambda fh: fig.savefig(fh, format=kind, dpi=110))
        plt.close(fig)
        return path


def panel(values: np.ndarray, groups: tuple[int, int, int], size: tuple[int, int]) -> np.ndarray:
    """A ``size`` (width, height) RGB picture of one step's activations (robot 0's row of
    ``values``): a bar per neuron, inputs, hidden units and outputs in three bands, blue
    below 0 and red above, the bar's length the activation's magnitude (clipped at 1)."""
    from PIL import Image, ImageDraw

    width, height = size
    image = Image.new("RGB", (width, height), (250, 250, 250))
    draw = ImageDraw.Draw(image)
    row = np.asarray(values[0], dtype=np.float64)
    bounds = np.cumsum((0, *groups))
    n = int(bounds[-1])
    gap = 6
    slot = (height - 2 * gap - 4) / max(n, 1)
    middle = width // 2
    y = gap
    for k, name in enumerate(GROUPS):
        a, b = int(bounds[k]), int(bounds[k + 1])
        if b > a:
            draw.text((4, y), LABELS[name], fill=(90, 90, 90))
        for i in range(a, b):
            v = float(np.clip(row[i], -1.0, 1.0)) if np.isfinite(row[i]) else 0.0
            top, bottom = int(y + (i - a) * slot), int(y + (i - a + 1) * slot) - 2
            end = int(middle + v * (middle - 8))
            color = (200, 60, 50) if v >= 0 else (50, 90, 200)
            draw.rectangle((min(middle, end), top, max(middle, end), max(top, bottom)), fill=color)
        y += (b - a) * slot + 2
        if k < 2:
            draw.line((0, int(y), width, int(y)), fill=(180, 180, 180))
    draw.line((middle, 0, middle, height), fill=(120, 120, 120))
    return np.asarray(image)
