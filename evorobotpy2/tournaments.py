"""Post-evaluations of competitive coevolution (``algo = coevo``, ``coevo2``): evorobotpy2's
``es.py -f INI -s SEED -p -g FORM`` tests, reading the populations a run saved in its
folder (``-o``, default the current folder).

Forms (evorobotpy2's):

- ``P-ng-ni`` / ``p-ng-ni``: the best ``ni`` individuals of generation ``ng`` (by their mean
  in the saved matrix) against each other (coevo2: the best predators against the best
  prey); ``P`` shows the matches in a window, ``p`` only prints the matrix;
- ``m-ng-step``: generation ``ng`` against the competitors of generations ``ng``,
  ``ng − step``, ... 0 (coevo2: its predators against their prey, then its prey against
  their predators): does a later generation still beat the earlier ones?
- ``M-ng-step``: every saved generation ``0, step, ...`` below ``ng`` against every other
  (the master tournament), saved as ``masterS{seed}.npy`` in the folder;
- ``c-file1-file2``: two saved populations (two replications, say) against themselves and
  each other.

A match is one episode; a score is robot 0's reward (the predator's, coevo2), a prey's score
``1 − reward``. Match ``k`` of a test meets the environment seed ``seed + 100000 + k``, the
replay seeds, so a test prints the same numbers every time (evorobotpy2's environments were
reseeded from a global generator).

Fixed where evorobotpy2 was wrong: its ``M`` test took the sides of the wrong generation
after the first column and divided each cell by the number of tests squared instead of the
matches; its files were read from the current folder only.
"""

from __future__ import annotations

import os
import re
from collections.abc import Callable
from typing import TYPE_CHECKING

import numpy as np

from .errors import InputError
from .policies import Policy, make_policy
from .rollout import POSTEVAL_SEED_OFFSET

if TYPE_CHECKING:
    from .config import Config

FORMS = (
    "P-ng-ni or p-ng-ni (the best ni of generation ng against each other; P shows them), "
    "m-ng-step (generation ng against earlier ones every step), M-ng-step (every step-th "
    "generation below ng against every other) or c-file1-file2 (two populations crossed)"
)
_FORM = re.compile(r"([PpmMcC])-(.+)-(.+)")


def is_test_form(text: str) -> bool:
    """Whether ``text`` (a ``-g`` or ``-t`` argument) is a coevolution test form rather
    than a file: it matches a form and names no existing file."""
    return _FORM.fullmatch(text) is not None and not os.path.exists(text)


class Sides:
    """A saved population split into robot 0's players and robot 1's (the same population
    for coevo, the two halves for coevo2)."""

    def __init__(self, pop: np.ndarray, two: bool, source: str) -> None:
        if pop.ndim != 2 or (two and pop.shape[0] % 2):
            raise InputError(f"{source}: not a population saved by coevo{'2' if two else ''}")
        half = pop.shape[0] // 2 if two else pop.shape[0]
        self.first = pop[:half]
        self.second = pop[half:] if two else pop


class Tournament:
    """Matches between saved players on one policy, printed as they finish."""

    def __init__(
        self,
        config: Config,
        seed: int,
        folder: str = ".",
        render: bool = False,
        echo: Callable[[str], None] = print,
    ) -> None:
        self.config, self.seed, self.folder, self.echo = config, seed, folder, echo
        self.two = config.exp.algo == "coevo2"
        self.policy: Policy = make_policy(config, render_mode="human" if render else None)
        self.matches = 0
        self.nparams = self.policy.nparams // 2  # one robot's

    def close(self) -> None:
        self.policy.close()

    def play(self, a: np.ndarray, b: np.ndarray) -> float:
        """Robot 0's reward in one match of ``a`` (robot 0) against ``b`` (robot 1)."""
        self.policy.set_genotype(np.concatenate([a, b]))
        env_seed = self.seed + POSTEVAL_SEED_OFFSET + self.matches
        self.matches += 1
        return float(self.policy.episode(env_seed, evaluation=True).reward)

    def matrix(self, rows: np.ndarray, columns: np.ndarray) -> np.ndarray:
        return np.array([[self.play(r, c) for c in columns] for r in rows])

    def load(self, name: str) -> Sides:
        path = name if os.path.isabs(name) or os.path.exists(name) else self._path(name)
        try:
            pop = np.load(path)
        except (OSError, ValueError) as exc:
            raise InputError(f"{path}: cannot read a saved population ({exc})") from exc
        if pop.ndim != 2 or pop.shape[1] != self.nparams:
            raise InputError(
                f"{path}: players of {pop.shape[1:] or 'no'} parameters; this ini's robots "
                f"have {self.nparams}"
            )
        return Sides(pop, self.two, path)

    def _path(self, name: str) -> str:
        return os.path.join(self.folder, name)

    def generation(self, g: int) -> Sides:
        return self.load(self._path(f"S{self.seed}G{g}.npy"))

    # ------------------------------------------------------------------ the forms
    def best(self, g: int, ni: int) -> np.ndarray:
        """``p-g-ni``: the best ``ni`` of each side of generation ``g``, each against each."""
        sides = self.generation(g)
        matrix_path = self._path(f"S{self.seed}FitG{g}.npy")
        try:
            fmatrix = np.load(matrix_path)
        except (OSError, ValueError) as exc:
            raise InputError(f"{matrix_path}: the fitness matrix of generation {g}: {exc}") from exc
        P = sides.first.shape[0]
        scores = fmatrix[:P, :P]
        rows = np.argsort(-scores.mean(axis=1), kind="stable")[:ni]
        # coevo: the best of the one population on both sides; coevo2: the best prey are
        # the ones the predators scored least against
        columns = rows if not self.two else np.argsort(scores.mean(axis=0), kind="stable")[:ni]
        played = self.matrix(sides.first[rows], sides.second[columns])
        self.echo(f"generation {g}: the best {len(rows)} against the best {len(columns)}")
        self.echo("      " + " ".join(f"{c:5d}" for c in columns) + "   mean")
        for r, line in zip(rows, played, strict=True):
            self.echo(f"{r:5d} " + " ".join(f"{x:5.2f}" for x in line) + f"  {line.mean():5.2f}")
        self.echo("mean  " + " ".join(f"{x:5.2f}" for x in played.mean(axis=0)))
        return played

    def ancestors(self, g: int, step: int) -> dict[str, list[tuple[int, float, float]]]:
        """``m-g-step``: generation ``g`` against generations g, g − step, ... 0: per
        generation, the mean score and the best individual's mean."""
        now = self.generation(g)
        roles = [("robot 0" if not self.two else "predators", 0)]
        if self.two:
            roles.append(("prey", 1))
        out: dict[str, list[tuple[int, float, float]]] = {}
        for label, role in roles:
            rows = []
            for then_g in range(g, -1, -step):
                then = self.generation(then_g)
                if role == 0:
                    scores = self.matrix(now.first, then.second)
                else:
                    scores = 1.0 - self.matrix(then.first, now.second).T
                rows.append((then_g, float(scores.mean()), float(scores.mean(axis=1).max())))
            out[label] = rows
            self.echo(
                f"{label} of generation {g} against generations "
                + ", ".join(str(r[0]) for r in rows)
            )
            self.echo("  mean " + " ".join(f"{r[1]:.2f}" for r in rows))
            self.echo("  best " + " ".join(f"{r[2]:.2f}" for r in rows))
        return out

    def master(self, g: int, step: int) -> np.ndarray:
        """``M-g-step``: cell (p, q) the mean score of robot 0's side of generation p·step
        against robot 1's side of generation q·step (p, q below g / step)."""
        n = g // step
        if n < 1:
            raise InputError(f"M-{g}-{step}: no generation below {g} every {step}")
        gens = [k * step for k in range(n)]
        sides = {k: self.generation(k) for k in gens}
        out = np.array(
            [[self.matrix(sides[p].first, sides[q].second).mean() for q in gens] for p in gens]
        )
        from .files import save_npy

        target = self._path(f"masterS{self.seed}.npy")
        save_npy(target, out)
        self.echo(f"master tournament of generations {gens[0]}..{gens[-1]} every {step}: {target}")
        for p, line in zip(gens, out, strict=True):
            self.echo(f"{p:6d} " + " ".join(f"{x:.2f}" for x in line))
        return out

    def cross(self, file1: str, file2: str) -> dict[str, float]:
        """``c-file1-file2``: robot 0's side of each population against robot 1's of each."""
        pops = {"1": self.load(file1), "2": self.load(file2)}
        name = ("pred", "prey") if self.two else ("exp", "exp")
        out = {}
        for a in "12":
            for b in "12":
                if not self.two and a == "2":
                    continue  # coevo's crossing: population 1 against itself and against 2
                label = f"{name[0]}{a}-{name[1]}{b}"
                out[label] = float(self.matrix(pops[a].first, pops[b].second).mean())
                self.echo(f"{label}: {out[label]:.2f}")
        return out

    def run(self, form: str):
        """The test ``form`` names (see :data:`FORMS`)."""
        found = _FORM.fullmatch(form)
        if found is None:
            raise InputError(f"-g {form}: a coevolution test is {FORMS}")
        kind, x, y = found.groups()
        if kind in "cC":
            return self.cross(x, y)
        try:
            g, n = int(x), int(y)
        except ValueError:
            second = "ni" if kind in "pP" else "step"
            raise InputError(f"-g {form}: {kind}-ng-{second} takes two integers") from None
        if g < 0 or n < 1:
            raise InputError(f"-g {form}: the generation must be >= 0 and {y} >= 1")
        if kind in "pP":
            return self.best(g, n)
        return self.ancestors(g, n) if kind == "m" else self.master(g, n)
