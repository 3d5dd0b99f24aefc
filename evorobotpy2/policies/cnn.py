"""A convolutional policy for image observations (the Atari games), evolved like evonet.

Networks (``[POLICY] network``), on ``(4, 84, 84)`` frames (:mod:`xenvs.atari`), ReLU
everywhere but the output, one output per action (the action is the argmax):

- ``nature`` (Mnih et al. 2015, the study's): 32 8x8 stride 4, 64 4x4 stride 2, 64 3x3
  stride 1, 512 fully connected: 1,686,180 parameters with 4 actions, 1,693,362 with 18;
- ``a3c`` (the smaller network of Mnih et al. 2016, Salimans et al.'s): 16 8x8 stride 4,
  32 4x4 stride 2, 256 fully connected: 677,172 / 680,770.

Genotype layout (float64, flat): layer by layer in that order, the output layer last, each
layer's weights in torch's layout (output channel, input channel, row, column; for a fully
connected layer output unit, input unit; the convolutions' output is flattened channel by
channel, row by row) followed by its biases.

Observation normalisation: virtual batch normalisation as ES implementations did it. A
reference batch of ``vbn`` observations is collected once, at the start of a run, by
random play (seeded with the run's seed); before each rollout the mean and standard
deviation of every hidden layer's pre-activations (per channel, over the batch and the
image) are computed from the reference batch with the current genotype, and the layer is
normalised with them; the current observation never enters them. The reference batch
belongs to the run: it is the policy's ``normalization`` (checkpointed, sent to the other
processes), saved beside each genotype file (``..._reference.npy``, uint8), so a replay is
exact. Frames are divided by 255 first (``vbn = 0``: that alone).

The forward pass runs in torch with ``threads`` threads (1: one process per core).
"""

from __future__ import annotations

import os
import typing
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np

from ..errors import ConfigError, GenotypeError, InputError
from ..rollout import Episode, NonFiniteObservation, StepHook, run_episode
from ..schema import key
from .base import PolicyConfig

NETWORKS = {
    # (out channels, kernel, stride) of each convolution, then the fully connected units
    "nature": ([(32, 8, 4), (64, 4, 2), (64, 3, 1)], 512),
    "a3c": ([(16, 8, 4), (32, 4, 2)], 256),
}
EPS = 1e-5


@dataclass
class CNNConfig(PolicyConfig):
    """[POLICY] for kind = cnn: a convolutional network on stacked frames."""

    SECTION: typing.ClassVar[str] = "POLICY"

    network: str = key(
        "nature",
        "nature (Mnih et al. 2015, 1.7 M parameters) or a3c (the smaller network of Mnih et "
        "al. 2016, 0.7 M)",
        choices=tuple(NETWORKS),
    )
    vbn: int = key(
        128,
        "observations in the reference batch of virtual batch normalisation (0: frames / 255 only)",
        low=0,
    )
    threads: int = key(1, "torch threads of the forward pass", low=1)


def layer_shapes(network: str, in_shape: tuple[int, ...], nactions: int) -> list[tuple]:
    """[(kind, weight shape, stride)] of every layer, the output layer last."""
    convs, hidden = NETWORKS[network]
    channels, height, width = in_shape
    layers = []
    for out, kernel, stride in convs:
        layers.append(("conv", (out, channels, kernel, kernel), stride))
        channels = out
        height, width = (height - kernel) // stride + 1, (width - kernel) // stride + 1
    layers.append(("fc", (hidden, channels * height * width), 1))
    layers.append(("fc", (nactions, hidden), 1))
    return layers


def count_parameters(network: str, in_shape: tuple[int, ...], nactions: int) -> int:
    return sum(int(np.prod(s)) + s[0] for _, s, _ in layer_shapes(network, in_shape, nactions))


def _layer(F, x, w, b, kind: str, stride: int):
    return F.conv2d(x, w, b, stride=stride) if kind == "conv" else F.linear(x.flatten(1), w, b)


def reference_path(agent_path: str) -> str:
    return os.path.splitext(agent_path)[0] + "_reference.npy"


class CNNPolicy:
    """The network of ``config`` wired to ``env`` (image observations, discrete actions)."""

    def __init__(self, config: Any, env: Any) -> None:
        try:
            import torch
        except ImportError as exc:
            raise InputError(
                f"{config.path} [POLICY] kind = cnn needs torch, in the atari extra: "
                f"pip install torch==2.13.0 && pip install -e '.[atari]' ({exc})"
            ) from exc
        obs, act = env.observation_space, env.action_space
        where = {"file": config.path, "section": "EXP", "key": "environment"}
        if not (isinstance(obs, gym.spaces.Box) and len(obs.shape) == 3):
            raise ConfigError(
                f"a cnn policy needs image observations (channels, height, width), this "
                f"environment has {obs} (for Atari games: preprocessing = atari)",
                value=config.exp.environment,
                **where,
            )
        if not isinstance(act, gym.spaces.Discrete):
            raise ConfigError(
                f"a cnn policy needs discrete actions, this environment has {act}",
                value=config.exp.environment,
                **where,
            )
        p: CNNConfig = config.policy
        self.torch = torch
        torch.set_num_threads(p.threads)
        self.config, self.env = config, env
        self.maxsteps = p.maxsteps
        self.layers = layer_shapes(p.network, obs.shape, int(act.n))
        self.nparams = sum(int(np.prod(s)) + s[0] for _, s, _ in self.layers)
        self.adapts_normalization = False
        self.reference: np.ndarray | None = None  # uint8 (vbn, *obs.shape)
        self._genotype = np.zeros(self.nparams)
        self._fused = None  # torch weights with the normalisation folded in

    # ------------------------------------------------------------ genotype
    def init_genotype(self, seed: int) -> np.ndarray:
        """Biases 0; each unit's incoming weights gaussian, scaled to norm 1 (0.01 for the
        outputs); and the run's reference batch, collected by random play."""
        rng = np.random.default_rng(seed)
        parts = []
        for k, (_, shape, _) in enumerate(self.layers):
            w = rng.standard_normal(shape).reshape(shape[0], -1)
            w *= (0.01 if k == len(self.layers) - 1 else 1.0) / np.linalg.norm(
                w, axis=1, keepdims=True
            )
            parts += [w.ravel(), np.zeros(shape[0])]
        genotype = np.concatenate(parts)
        self.reference = self._collect_reference(seed)
        self.set_genotype(genotype)
        return genotype

    def _collect_reference(self, seed: int) -> np.ndarray | None:
        n = self.config.policy.vbn
        if n == 0:
            return None
        rng = np.random.default_rng([seed, 7])
        env = self.env
        obs, _ = env.reset(seed=int(rng.integers(2**31)))
        frames = []
        while len(frames) < n:
            obs, _, terminated, truncated, _ = env.step(int(rng.integers(env.action_space.n)))
            frames.append(np.asarray(obs, dtype=np.uint8))
            if terminated or truncated:
                obs, _ = env.reset()
        return np.stack(frames)

    def set_genotype(self, genotype: np.ndarray) -> None:
        genotype = np.asarray(genotype, dtype=np.float64)
        if genotype.shape != (self.nparams,):
            raise GenotypeError(
                f"a genotype of {genotype.size} values for a network of {self.nparams}"
            )
        self._genotype = genotype
        self._fused = None

    def _tensors(self) -> list[tuple[Any, Any, str, int]]:
        torch, out, k = self.torch, [], 0
        for kind, shape, stride in self.layers:
            n = int(np.prod(shape))
            w = torch.from_numpy(self._genotype[k : k + n].reshape(shape).astype(np.float32))
            b = torch.from_numpy(self._genotype[k + n : k + n + shape[0]].astype(np.float32))
            out.append((w, b, kind, stride))
            k += n + shape[0]
        return out

    def _fuse(self) -> None:
        """The layers with 1/255 and the reference batch's statistics folded into their
        weights and biases (so a step is a plain forward pass)."""
        torch = self.torch
        F = torch.nn.functional
        layers = self._tensors()
        w0, b0, kind0, s0 = layers[0]
        layers[0] = (w0 / 255.0, b0, kind0, s0)
        if self.reference is not None:
            x = torch.from_numpy(self.reference).float()
            fused = []
            with torch.no_grad():
                for w, b, kind, stride in layers[:-1]:
                    z = _layer(F, x, w, b, kind, stride)
                    over = (0, 2, 3) if kind == "conv" else (0,)
                    mean, std = z.mean(dim=over), z.std(dim=over) + EPS
                    shape = (-1,) + (1,) * (w.dim() - 1)
                    w, b = w / std.reshape(shape), (b - mean) / std
                    fused.append((w, b, kind, stride))
                    x = torch.relu(_layer(F, x, w, b, kind, stride))
            layers = fused + [layers[-1]]
        self._fused = layers

    def forward(self, obs: np.ndarray) -> np.ndarray:
        """The outputs (one per action) for one observation, or a batch of them."""
        torch = self.torch
        F = torch.nn.functional
        if self._fused is None:
            self._fuse()
        x = torch.from_numpy(np.asarray(obs, dtype=np.uint8)).float()
        single = x.dim() == 3
        if single:
            x = x.unsqueeze(0)
        with torch.no_grad():
            for w, b, kind, stride in self._fused[:-1]:
                x = torch.relu(_layer(F, x, w, b, kind, stride))
            w, b, _, _ = self._fused[-1]
            out = F.linear(x.flatten(1), w, b).numpy()
        return out[0] if single else out

    def episode(
        self,
        env_seed: int | None,
        on_step: StepHook | None = None,
        fresh: bool = False,
        evaluation: bool = False,
    ) -> Episode:
        if self._fused is None:
            self._fuse()

        def act(obs):
            out = self.forward(obs)
            if not np.all(np.isfinite(out)):
                raise NonFiniteObservation
            return int(out.argmax())

        return run_episode(self.env, act, self.maxsteps, env_seed, on_step, fresh, evaluation)

    # ------------------------------------------------------------ normalisation
    @property
    def normalization(self) -> np.ndarray | None:
        return self.reference

    def set_normalization(self, vector: np.ndarray) -> None:
        reference = np.asarray(vector, dtype=np.uint8)
        if self.reference is None or not np.array_equal(reference, self.reference):
            self.reference = reference.copy()
            self._fused = None

    def start_collecting(self) -> None:
        pass

    def stop_collecting(self) -> np.ndarray:
        return np.zeros(0)

    def initial_normalization_sums(self) -> np.ndarray:
        return np.zeros(0)

    def apply_normalization_sums(self, sums: np.ndarray) -> None:
        pass

    # ------------------------------------------------------------ agent files
    def agent_vector(self, genotype: np.ndarray) -> np.ndarray:
        return np.asarray(genotype, dtype=np.float64).copy()

    def save_agent(self, path: str, vector: np.ndarray) -> None:
        from ..files import save_npy

        save_npy(path, vector)
        if self.reference is not None:
            save_npy(reference_path(path), self.reference)

    def load_agent(self, path: str) -> None:
        from ..files import load_npy

        vector = np.asarray(load_npy(path), dtype=np.float64).ravel()
        if vector.size != self.nparams:
            raise GenotypeError(
                f"{path}: holds {vector.size} values, but the {self.config.policy.network} "
                f"network of {self.config.path} needs {self.nparams}"
            )
        if not np.all(np.isfinite(vector)):
            raise GenotypeError(f"{path}: holds non-finite values")
        if self.config.policy.vbn:
            ref = reference_path(path)
            if not os.path.isfile(ref):
                raise GenotypeError(f"{path}: its reference batch {ref} is missing")
            self.set_normalization(load_npy(ref))
        self.set_genotype(vector)

    def close(self) -> None:
        self.env.close()
