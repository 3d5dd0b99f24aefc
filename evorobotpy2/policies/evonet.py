"""evorobotpy2's networks (the Cython :mod:`evorobotpy2.net`) as a policy: evonet's
feedforward network, and its recurrent architectures, two-layer networks of different
sizes and teams of networks (one per robot) through its block machine.

Box actions take the network outputs as they are; Discrete actions take the argmax.
Genotype files: the genotype (evonet's layout, see the net's docstring), then the
normalisation vector (means, then standard deviations) when ``normalize = 1``.

An environment whose body is evolved with its network (``envBodybrainCustom``) says so with a
``BODY_PARAMETERS`` count and a ``set_body(params)`` method: the genotype then ends with those
parameters, after the network's (evorobotpy2's layout), starting at 0; setting a genotype
sets the body of the next episode.
"""

from __future__ import annotations

import math
import os
import typing
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..envs import space_sizes
from ..errors import ConfigError, GenotypeError, InputError
from ..files import load_npy, save_npy
from ..rollout import Episode, NonFiniteObservation, StepHook, run_episode
from ..schema import key
from .base import PolicyConfig


@dataclass
class EvonetConfig(PolicyConfig):
    """[POLICY] for kind = evonet: the network and its action noise."""

    SECTION: typing.ClassVar[str] = "POLICY"

    nhiddens: int = key(50, "units per hidden layer (0: inputs connect to the outputs)", low=0)
    nlayers: int = key(1, "number of hidden layers", low=0)
    bias: int = key(0, "1: every hidden and output unit has an evolved bias", choices=(0, 1))
    out_type: int = key(
        2, "output activation: 1 logistic, 2 tanh, 3 linear, 4 binary", choices=(1, 2, 3, 4)
    )
    architecture: int = key(
        0,
        "network architecture: 0 feedforward; 1 a recurrent hidden layer (hidden and output "
        "units each also fed by their own layer's last values); 2 fully recurrent (hiddens "
        "and outputs fed by every unit); 3 LSTM (evonet's; hidden units linear). 1-3 have "
        "one hidden layer; their state is reset at the start of every episode",
        choices=(0, 1, 2, 3),
    )
    nhiddens2: int = key(
        0,
        "with nlayers = 2: units of the second hidden layer (evonet's convention: the first "
        "then holds the rest of the nhiddens x nlayers hidden units); 0: both hold nhiddens",
        low=0,
    )
    afunction: int = key(
        2, "hidden activation: 1 logistic, 2 tanh, 3 linear, 4 binary", choices=(1, 2, 3, 4)
    )
    winit: int = key(
        0,
        "weight initialisation: 0 xavier, 1 norm-incoming (normc), 2 uniform in [-wrange, wrange]",
        choices=(0, 1, 2),
    )
    action_noise: int = key(
        0,
        "action noise: 0 deterministic, 1 gaussian with std `action_noise_range`, "
        "2 parametric diagonal gaussian (evolved log-stds, starting at 0)",
        choices=(0, 1, 2),
    )
    action_noise_range: float = key(0.01, "std of the action noise when action_noise = 1", low=0)
    normalize: int = key(0, "1: normalise observations with running means and stds", choices=(0, 1))
    clip: int = key(0, "1: clip the (normalised) observations to [-5, 5]", choices=(0, 1))
    wrange: float = key(
        1.0, "range of the uniform initialisation (winit = 2)", low=0, low_open=True
    )
    nrobots: int = key(
        1,
        "robots per environment, each driven by a network of its own: the environment's "
        "observation and action are the robots' ones, one robot after the other",
        low=1,
    )
    heterogeneous: int = key(
        0,
        "with nrobots > 1: 0 the robots' networks share one genotype; 1 each has its own "
        "(the genotype holds them one after the other)",
        choices=(0, 1),
    )
    nbins: int = key(
        1,
        "output bins per action",
        choices=(1,),
        unsupported="binned (discretised) outputs are not implemented",
    )


class EvonetPolicy:
    """The network of ``config`` wired to ``env``."""

    def __init__(self, config: Any, env: Any) -> None:
        # Imported here, not at the top: reading an ini never loads the compiled network.
        from ..net import Evonet

        p: EvonetConfig = config.policy
        self.config = config
        self.env = env
        ninputs, noutputs, self.discrete = space_sizes(env, config.path)
        self.ninputs, self.noutputs = _per_robot(config, ninputs, noutputs, self.discrete)
        common = {
            "bias": p.bias,
            "afunction": p.afunction,
            "out_type": p.out_type,
            "winit": p.winit,
            "wrange": p.wrange,
            "clip": p.clip,
            "normalize": p.normalize,
            "action_noise": p.action_noise,
            "action_noise_range": p.action_noise_range,
        }
        # The feedforward network of one robot keeps its own code (and numbers); evonet's
        # block machine runs everything else.
        self.stateful = p.architecture > 0 or p.nhiddens2 > 0 or p.nrobots > 1
        if not self.stateful:
            self.net = Evonet(self.ninputs, p.nhiddens, self.noutputs, nlayers=p.nlayers, **common)
        else:
            from ..net import BlockNet

            try:
                self.net = BlockNet(
                    self.ninputs,
                    p.nhiddens,
                    self.noutputs,
                    architecture=p.architecture,
                    nlayers=p.nlayers,
                    nhiddens2=p.nhiddens2,
                    nnetworks=p.nrobots,
                    heterogeneous=p.heterogeneous,
                    **common,
                )
            except ValueError as exc:
                raise ConfigError(str(exc), file=config.path, section="POLICY") from exc
        self.maxsteps = p.maxsteps
        self.compiled = compiled_world(env, self.net, self.discrete)
        self.adapts_normalization = p.normalize == 1
        self.body = env.unwrapped if hasattr(env.unwrapped, "set_body") else None
        self.nbody = int(self.body.BODY_PARAMETERS) if self.body is not None else 0

    @property
    def nparams(self) -> int:
        return self.net.nparams + self.nbody

    def describe(self) -> list[str]:
        """evorobotpy2's start-up lines for this policy: policy.py's "Policy: ..." and
        evonet's "Network 3->10->1 LSTM ..." (its words, in its order)."""
        p = self.config.policy
        lines = [
            f"Policy: episodes {p.episodes} postevaluation episodes {p.pepisodes} maxsteps "
            f"{p.maxsteps} input normalization {p.normalize} nrobots {p.nrobots} "
            f"heterogeneous {p.heterogeneous}"
        ]
        if p.nhiddens == 0:
            layers: list[int] = []
        elif p.nhiddens2 and p.nlayers == 2:
            layers = [p.nhiddens * 2 - p.nhiddens2, p.nhiddens2]
        else:
            layers = [p.nhiddens] * p.nlayers
        words = [
            "Network " + "->".join(str(n) for n in (self.ninputs, *layers, self.noutputs)),
            ("feedforward", "recurrent", "fully recurrent", "LSTM")[p.architecture],
        ]
        if p.bias:
            words.append("with bias")
        names = {1: "logistic", 2: "tanh", 3: "linear", 4: "binary"}
        # evonet's LSTM units are linear inside (its gates are not)
        words.append(names[3 if p.architecture == 3 else p.afunction])
        words.append("output:" + names[p.out_type])
        words.append(("init:xavier", "init: norm-incoming", "init: uniform")[p.winit])
        if p.normalize:
            words.append("input-normalization")
        if p.clip:
            words.append("clip")
        if p.action_noise == 1:
            words.append(f"motor-noise {p.action_noise_range:.2f}")
        elif p.action_noise == 2:
            words.append("diagonal gaussian")
        if self.nbody:
            words.append(f"body parameters {self.nbody}")
        lines.append(" ".join(words))
        return lines

    def neuron_groups(self) -> tuple[int, int, int, int]:
        """(inputs, hidden units, outputs, networks) of :attr:`net`'s ``neurons``."""
        nneurons = self.net.neurons.size // self.config.policy.nrobots
        hidden = nneurons - self.ninputs - self.noutputs
        return self.ninputs, hidden, self.noutputs, self.config.policy.nrobots

    def init_genotype(self, seed: int) -> np.ndarray:
        return np.concatenate([self.net.init_weights(seed), np.zeros(self.nbody)])

    def set_genotype(self, genotype: np.ndarray) -> None:
        n = self.net.nparams
        self.net.set_genotype(genotype[:n] if self.nbody else genotype)
        if self.body is not None:
            self.body.set_body(genotype[n : n + self.nbody])

    def episode(
        self,
        env_seed: int | None,
        on_step: StepHook | None = None,
        fresh: bool = False,
        evaluation: bool = False,
    ) -> Episode:
        """Run one episode with the current genotype.

        ``env_seed`` seeds the environment's reset and the network's action noise; None
        continues both generators (evorobotpy2's replay after its first episode).
        """
        net = self.net
        if env_seed is not None:
            net.seed(env_seed)
        if self.stateful:
            net.reset()  # evonet's resetNet at the start of every episode
        if self.compiled is not None and on_step is None:
            # the same episode without Python between network and world (nothing watches)
            total, steps, finite = self.compiled(
                self.env.unwrapped.core, net, self.maxsteps, env_seed
            )
            return Episode(float(total), int(steps), math.nan, bool(finite))
        activate, discrete = net.activate, self.discrete
        bad_before = net.nonfinite_inputs

        def act(obs):
            out = activate(obs)
            if net.nonfinite_inputs != bad_before:
                raise NonFiniteObservation
            return int(out.argmax()) if discrete else out

        return run_episode(self.env, act, self.maxsteps, env_seed, on_step, fresh, evaluation)

    def compiled_episodes(self, env_seed: int, n: int) -> tuple[float, int, bool] | None:
        """An evaluation's ``n`` episodes (the first reset with ``env_seed``) without Python
        between network and world: (their mean reward, their steps, all finite), the
        numbers ``n`` calls of :meth:`episode` give; None where the world is not compiled
        (:func:`compiled_world`)."""
        if self.compiled is None:
            return None
        from .._fastrollout import episodes

        if env_seed is not None:
            self.net.seed(env_seed)
        return episodes(
            self.env.unwrapped.core, self.net, self.maxsteps, env_seed, n, self.stateful
        )

    # ------------------------------------------------------------ normalisation
    @property
    def normalization(self) -> np.ndarray | None:
        return self.net.normalization if self.adapts_normalization else None

    def set_normalization(self, vector: np.ndarray) -> None:
        self.net.set_normalization(vector)

    def start_collecting(self) -> None:
        self.net.clear_normalization_data()
        self.net.collect_normalization(True)

    def stop_collecting(self) -> np.ndarray:
        self.net.collect_normalization(False)
        return self.net.normalization_data

    def initial_normalization_sums(self) -> np.ndarray:
        self.net.reset_normalization()
        return self.net.normalization_data

    def apply_normalization_sums(self, sums: np.ndarray) -> None:
        self.net.set_normalization_data(sums)
        self.net.update_normalization()

    # ------------------------------------------------------------ agent files
    def agent_vector(self, genotype: np.ndarray) -> np.ndarray:
        genotype = np.asarray(genotype, dtype=np.float64)
        if self.adapts_normalization:
            return np.concatenate([genotype, self.net.normalization])
        return genotype.copy()

    def save_agent(self, path: str, vector: np.ndarray) -> None:
        save_npy(path, vector)

    def load_agent(self, path: str) -> None:
        self.load_vector(load_genotype_file(path), source=path)

    def load_vector(self, vector: np.ndarray, source: str = "genotype") -> None:
        """Install a genotype file's contents (checked against the ini's network).

        evorobotpy2 files may hold the normalisation vector twice (genotype, vector, vector);
        identical extra copies are accepted.
        """
        vector = np.asarray(vector, dtype=np.float64).ravel()
        nnorm = 2 * self.ninputs if self.adapts_normalization else 0
        expected = self.nparams + nnorm
        extra = vector.size - expected
        duplicated = (
            nnorm > 0
            and extra > 0
            and extra % nnorm == 0
            and all(
                np.array_equal(vector[expected - nnorm : expected], vector[k : k + nnorm])
                for k in range(expected, vector.size, nnorm)
            )
        )
        if vector.size != expected and not duplicated:
            p = self.config.policy
            body = f" ({self.nbody} of them the body's)" if self.nbody else ""
            what = (
                f"{self.nparams} parameters{body} + {nnorm} normalisation values"
                if nnorm
                else f"{self.nparams} parameters{body}"
            )
            raise GenotypeError(
                f"{source}: holds {vector.size} values, but the network of {self.config.path} "
                f"needs {expected} ({what}; environment {self.config.exp.environment}, "
                f"nhiddens {p.nhiddens}, nlayers {p.nlayers}, bias {p.bias}, "
                f"action_noise {p.action_noise})"
            )
        vector = vector[:expected]
        if not np.all(np.isfinite(vector)):
            raise GenotypeError(f"{source}: holds non-finite values")
        self.set_genotype(vector[: self.nparams])
        if nnorm:
            try:
                self.net.set_normalization(vector[self.nparams :])
            except ValueError as exc:
                raise GenotypeError(f"{source}: {exc}") from exc

    def close(self) -> None:
        self.env.close()


def compiled_world(env: Any, net: Any, discrete: bool) -> Any:
    """The compiled episode (:func:`evorobotpy2._fastrollout.episode`) for ``net`` in ``env``
    when it runs exactly the episode :func:`~evorobotpy2.rollout.run_episode` would: a
    compiled world (:mod:`xenvs.er`'s double pole and ErDiscrim) whose gymnasium face
    (:class:`xenvs.er.core_env.CoreEnv`, reset and step as they are, options ignored, no
    info) sits under no wrapper but gymnasium's order check, with box actions that fit the
    network; else None."""
    from gymnasium.wrappers import OrderEnforcing, PassiveEnvChecker

    try:
        from xenvs.er.core_env import CoreEnv

        from .. import _fastrollout
    except ImportError:  # a build without the compiled rollout
        return None
    inner = env
    while isinstance(inner, (OrderEnforcing, PassiveEnvChecker)):
        inner = inner.env
    kind = type(inner)
    if discrete or not isinstance(inner, CoreEnv):
        return None
    if kind.reset is not CoreEnv.reset or kind.step is not CoreEnv.step:
        return None
    try:
        fits = _fastrollout.fits(inner.core, net)
    except TypeError:  # a core without compiled steps
        return None
    return _fastrollout.episode if fits else None


def _per_robot(config: Any, ninputs: int, noutputs: int, discrete: bool) -> tuple[int, int]:
    """One robot's inputs and outputs, from the environment's (``nrobots`` robots' values,
    one robot after the other)."""
    n = config.policy.nrobots
    if n == 1:
        return ninputs, noutputs
    if discrete or ninputs % n or noutputs % n:
        raise ConfigError(
            f"the environment {config.exp.environment} gives {ninputs} observation and "
            f"{noutputs} action values{' (discrete actions)' if discrete else ''}: they do "
            f"not split into {n} robots' equal shares",
            file=config.path,
            section="POLICY",
            key="nrobots",
            value=str(n),
        )
    return ninputs // n, noutputs // n


def load_genotype_file(path: str) -> np.ndarray:
    """The float64 vector of a ``.npy`` genotype file (clear errors for anything else)."""
    if not os.path.isfile(path):
        raise InputError(f"{path}: genotype file not found")
    try:
        data = load_npy(path)
        if not isinstance(data, np.ndarray):
            raise ValueError("it holds an archive, not one array")
        return np.asarray(data, dtype=np.float64)
    except (ValueError, TypeError, OSError, EOFError) as exc:
        raise GenotypeError(f"{path}: not a .npy genotype file ({exc})") from exc
