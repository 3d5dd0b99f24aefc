"""The ``[ALGO]`` sections of every algorithm: evorobotpy2's (OpenAI-ES, SSS, coevo, coevo2:
its keys and defaults) and the reinforcement-learning algorithms' (stable-baselines3's PPO,
TD3, SAC: its hyperparameter names and defaults), with their translation into
stable-baselines3's keyword arguments.

Schema only: nothing here imports an optimiser, a training loop, stable-baselines3 or torch
(reading an ini, or analysing runs, must not need them).
"""

from __future__ import annotations

import math
import typing
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from ..schema import key


@dataclass
class EvolutionCommon:
    """The [ALGO] keys of evorobotpy2's evolutionary algorithms (OpenAI-ES, SSS)."""

    SECTION: typing.ClassVar[str] = "ALGO"

    maxmsteps: float = key(
        1.0,
        "budget in millions of environment steps, post-evaluation included "
        "(a decimal is fine: 0.05 is 50,000 steps)",
        low=0,
        low_open=True,
    )
    saveeach: float = key(
        60.0,
        "save the output files every this many minutes (a decimal is fine)",
        low=0,
        low_open=True,
    )


@dataclass
class GradientKeys:
    """The [ALGO] keys of OpenAI-ES's gradient estimate, shared by OpenAI-ES and
    competitive coevolution (which runs OpenAI-ES iterations on chosen individuals)."""

    SECTION: typing.ClassVar[str] = "ALGO"

    stepsize: float = key(0.01, "Adam learning rate", low=0, low_open=True)
    noisestddev: float = key(
        0.02, "std of the parameter perturbations", ini="noiseStdDev", low=0, low_open=True
    )
    samplesize: int = key(
        20,
        "mirrored pairs of perturbations per generation (OpenAI-ES: popsize / 2) or per "
        "iteration of a chosen individual (coevo, coevo2)",
        ini="sampleSize",
        low=1,
    )
    wdecay: int = key(
        0, "1: weight decay (adds 0.005 * the parameters to the gradient)", choices=(0, 1)
    )
    ties: str = key(
        "average",
        "ranks of equal fitnesses: average (tied individuals share their mean rank, so a "
        "tied mirrored pair adds nothing to the gradient) or index (evorobotpy2's: the later "
        "individual ranks higher, which gives every tied pair a spurious weight)",
        choices=("average", "index"),
    )


@dataclass
class OpenAIESConfig(EvolutionCommon, GradientKeys):
    """[ALGO] for algo = OpenAI-ES (Salimans et al. 2017, as in evorobotpy2's openaies.py)."""

    symseed: int = key(
        1,
        "1: super-symmetric, both members of a mirrored pair meet the same environment seeds; "
        "0: standard, every individual gets its own seeds",
        choices=(0, 1),
    )
    noise_table: float = key(
        0.0,
        "0: each pair's perturbation drawn from its own generator; N: slices of one table "
        "of N million gaussian float32 values that every process builds alike (Salimans et "
        "al.'s scheme, for large networks: 4N MB per process)",
        low=0,
    )


def _check_even(value: int) -> str | None:
    return None if value % 2 == 0 else "must be even (the better half is copied onto the worse)"


@dataclass
class SSSConfig(EvolutionCommon):
    """[ALGO] for algo = SSS (evorobotpy2's steady-state selection, its sss.py)."""

    popsize: int = key(20, "individuals per generation (even)", low=2, check=_check_even)
    mutation: float = key(0.02, "std of the gaussian mutation of the copies", low=0, low_open=True)


@dataclass
class CoevoCommon:
    """The [ALGO] keys of competitive coevolution (evorobotpy2's coevo.py and coevo2.py)
    beside OpenAI-ES's gradient keys; its budget is in generations (no maxmsteps)."""

    SECTION: typing.ClassVar[str] = "ALGO"

    selsize: int = key(
        10,
        "individuals chosen to evolve each generation, and competitors they meet",
        low=1,
    )
    saveeach: int = key(
        100, "save the population and its fitness matrix every this many generations", low=1
    )


@dataclass
class CoevoConfig(CoevoCommon, GradientKeys):
    """[ALGO] for algo = coevo (one population whose individuals meet each other)."""

    popsize: int = key(40, "individuals of the population", low=2)
    ngenerations: int = key(200, "generations (the budget)", low=1)


@dataclass
class Coevo2Config(CoevoCommon, GradientKeys):
    """[ALGO] for algo = coevo2 (two populations, robot 0's and robot 1's)."""

    popsize: int = key(80, "individuals of each of the two populations", low=2)
    ngenerations: int = key(1000, "generations (the budget; the populations take turns)", low=1)


# ---------------------------------------------------------------------- reinforcement learning


def parse_schedule(text: str) -> tuple[str, float]:
    """'0.0003' -> ('constant', 3e-4); 'lin_0.004' -> ('linear', 0.004): rl-baselines-zoo's
    linear schedule, from the value at the start down to 0 at the end of training."""
    text = text.strip()
    kind, number = ("linear", text[4:]) if text.startswith("lin_") else ("constant", text)
    return kind, float(number)


def schedule(text: str, stretch: float = 1.0) -> float | Callable[[float], float]:
    """A constant, or stable-baselines3's schedule of the remaining progress (1 -> 0 over
    the budget). ``stretch`` = budget / horizon: a linear schedule reaches 0 at the
    horizon (1: at the end of the budget; below 1: later, as for a longer run stopped
    early)."""
    kind, value = parse_schedule(text)
    if kind == "constant":
        return value
    if stretch == 1.0:
        return lambda progress_remaining: progress_remaining * value
    return lambda progress_remaining: value * max(0.0, 1.0 - (1.0 - progress_remaining) * stretch)


def _check_schedule(value: str) -> str | None:
    try:
        _, v = parse_schedule(value)
    except ValueError:
        return "expected a number or lin_NUMBER (a linear schedule from NUMBER down to 0)"
    return None if v > 0 else "must be > 0"


def parse_milestones(text: str) -> list[float]:
    """'3' -> [3.0]; '1, 3' -> [1.0, 3.0]; '' -> [] (millions of steps, increasing)."""
    return sorted({float(x) for x in text.replace(" ", "").split(",") if x})


def milestone_name(msteps: float) -> str:
    """The tag of a milestone's files: 3 -> 'at3M', 0.5 -> 'at0.5M'."""
    return f"at{msteps:g}M"


def _check_milestones(value: str) -> str | None:
    try:
        found = parse_milestones(value)
    except ValueError:
        found = [0.0]
    if any(m <= 0 for m in found):
        return "expected millions of steps > 0 separated by commas, e.g. 3 or 1,3 (or empty)"
    return None


def parse_net_arch(text: str) -> list[int]:
    """'256,256' -> [256, 256]; 'none' -> [] (no layer after a convolutional extractor)."""
    if text.strip().lower() == "none":
        return []
    return [int(x) for x in text.replace(" ", "").split(",") if x]


def _check_net_arch(value: str) -> str | None:
    try:
        sizes = parse_net_arch(value)
    except ValueError:
        sizes = [0]
    if (not sizes and value.strip().lower() != "none") or (sizes and min(sizes) < 1):
        return "expected layer sizes separated by commas, e.g. 256,256, or none"
    return None


def _check_ent_coef(value: str) -> str | None:
    if value == "auto" or value.startswith("auto_"):
        return None
    try:
        return None if float(value) >= 0 else "must be >= 0"
    except ValueError:
        return "expected auto, auto_NUMBER or a number >= 0"


@dataclass
class RLCommonConfig:
    SECTION: typing.ClassVar[str] = "ALGO"

    maxmsteps: float = key(1.0, "budget in millions of environment steps", low=0, low_open=True)
    evaleach: int = key(
        10000,
        "environment steps between two post-evaluations (pepisodes deterministic episodes)",
        low=1,
    )
    saveeach: float = key(
        60.0,
        "write a checkpoint (for --resume) every this many minutes (a decimal is fine)",
        low=0,
        low_open=True,
    )
    n_envs: int = key(
        1,
        "environments collecting experience side by side (a rollout is n_steps from each); "
        "-w N runs them in N processes",
        low=1,
    )
    normalize: int = key(
        1,
        "1: running observation normalisation (VecNormalize), saved with the model",
        choices=(0, 1),
    )
    normalize_reward: int = key(
        0, "1: VecNormalize also scales the rewards (training only)", choices=(0, 1)
    )
    learning_rate: str = key(
        "0.0003", "a number, or lin_NUMBER for a linear schedule down to 0", check=_check_schedule
    )
    milestones: str = key(
        "",
        "keep the best agent so far at these budgets, in millions of steps separated by "
        "commas (e.g. 3): at the first post-evaluation at or past each, bestgS{seed}.zip is "
        "copied to bestgS{seed}_at{X}M.zip (with its normalisation); nothing else changes",
        check=_check_milestones,
    )
    schedule_msteps: float = key(
        0.0,
        "where the linear schedules (lin_NUMBER) reach 0, in millions of steps; 0: at the "
        "budget (maxmsteps). Larger than maxmsteps: the first part of a longer run's schedule",
        low=0,
    )
    gamma: float = key(0.99, "discount factor", low=0, high=1)
    batch_size: int = key(64, "minibatch size", low=1)
    net_arch: str = key(
        "64,64",
        "hidden layer sizes of the policy (and value) networks (after the convolutional "
        "features extractor on images, which is Mnih et al.'s; none: no more layers)",
        check=_check_net_arch,
    )
    activation_fn: str = key("tanh", "hidden activation", choices=("tanh", "relu"))
    weight_decay: float = key(0.0, "weight decay of the Adam optimiser", low=0)
    time_feature: int = key(
        0,
        "1: the observation ends with the time left, 1 - t / maxsteps (1 at the start, 0 at "
        "the limit), in training and replays alike: rl-baselines3-zoo's TimeFeatureWrapper "
        "of its PyBullet entries (vector observations only)",
        choices=(0, 1),
    )
    threads: int = key(
        1,
        "torch threads of the training process (1: runs and environment processes that "
        "share the cores do not oversubscribe them)",
        low=1,
    )
    speedups: int = key(
        1,
        "1: torch's foreach Adam and no argument validation in torch's distributions (the "
        "same numbers as without them, faster; a NaN in the policy then shows as NaN actions "
        "instead of an error); 0: torch's and stable-baselines3's defaults",
        choices=(0, 1),
    )
    fused_adam: int = key(
        0,
        "1: torch's fused CPU Adam instead of the multi-tensor one: about 0.7 times the time "
        "of a minibatch step of the study's Slime Volley network (bench/bench_adam.py), with "
        "numbers that differ in their last bits (runs reproduce with the same setting only)",
        choices=(0, 1),
    )

    @property
    def schedule_stretch(self) -> float:
        """The budget over the schedules' horizon (1 when the horizon is the budget)."""
        return self.maxmsteps / self.schedule_msteps if self.schedule_msteps else 1.0

    def sb3_kwargs(self, activations: dict[str, Any]) -> dict[str, Any]:
        """stable-baselines3's keyword arguments (``activations`` maps activation names to
        torch classes, so that this module needs no torch)."""
        policy_kwargs: dict[str, Any] = {
            "net_arch": parse_net_arch(self.net_arch),
            "activation_fn": activations[self.activation_fn],
        }
        optimizer: dict[str, Any] = {}
        if self.weight_decay > 0:
            optimizer["weight_decay"] = self.weight_decay
        if self.fused_adam:
            optimizer["fused"] = True
        elif self.speedups:
            # The multi-tensor Adam: the for-loop one's numbers, bit for bit, in fewer calls.
            optimizer["foreach"] = True
        if optimizer:
            policy_kwargs["optimizer_kwargs"] = optimizer
        return {
            "learning_rate": schedule(self.learning_rate, self.schedule_stretch),
            "gamma": self.gamma,
            "batch_size": self.batch_size,
            "policy_kwargs": policy_kwargs,
        }


@dataclass
class PPOConfig(RLCommonConfig):
    """[ALGO] for algo = PPO."""

    n_steps: int = key(2048, "steps per environment per rollout", low=1)
    n_epochs: int = key(10, "optimisation epochs per rollout", low=1)
    gae_lambda: float = key(0.95, "GAE lambda", low=0, high=1)
    clip_range: str = key(
        "0.2",
        "clipping of the policy ratio (actor): a number, or lin_NUMBER",
        check=_check_schedule,
    )
    clip_range_vf: float = key(0.0, "clipping of the value function (critic); 0: none", low=0)
    ent_coef: float = key(0.0, "entropy coefficient", low=0)
    vf_coef: float = key(0.5, "value loss coefficient", low=0)
    max_grad_norm: float = key(
        0.5, "clipping of the gradient's norm (0: none, as in stable-baselines' PPO1)", low=0
    )
    log_std_init: float = key(0.0, "initial log std of the gaussian policy")
    ortho_init: int = key(1, "1: orthogonal initialisation", choices=(0, 1))
    use_sde: int = key(
        0,
        "1: generalised state-dependent exploration (gSDE; continuous actions only): the "
        "action noise is a function of the state, its matrix drawn anew every "
        "sde_sample_freq steps",
        choices=(0, 1),
    )
    sde_sample_freq: int = key(
        -1,
        "with use_sde = 1, steps between two draws of gSDE's noise matrix; -1: once per rollout",
        low=-1,
    )

    def sb3_kwargs(self, activations: dict[str, Any]) -> dict[str, Any]:
        kw = super().sb3_kwargs(activations)
        kw.update(use_sde=bool(self.use_sde), sde_sample_freq=self.sde_sample_freq)
        policy_kwargs = kw["policy_kwargs"]
        policy_kwargs.update(log_std_init=self.log_std_init, ortho_init=bool(self.ortho_init))
        if "optimizer_kwargs" in policy_kwargs:
            # stable-baselines3 gives on-policy Adam eps = 1e-5 only when it is given no
            # optimizer_kwargs at all; keep it when we pass some (weight decay, foreach).
            policy_kwargs["optimizer_kwargs"].setdefault("eps", 1e-5)
        kw.update(
            n_steps=self.n_steps,
            n_epochs=self.n_epochs,
            gae_lambda=self.gae_lambda,
            clip_range=schedule(self.clip_range, self.schedule_stretch),
            clip_range_vf=self.clip_range_vf or None,
            ent_coef=self.ent_coef,
            vf_coef=self.vf_coef,
            # An infinite norm: clip_grad_norm_ then scales by exactly 1.
            max_grad_norm=self.max_grad_norm or math.inf,
        )
        return kw


@dataclass
class OffPolicyConfig(RLCommonConfig):
    batch_size: int = key(256, "minibatch size", low=1)
    activation_fn: str = key("relu", "hidden activation", choices=("tanh", "relu"))
    normalize: int = key(
        0,
        "1: running observation normalisation (VecNormalize), saved with the model",
        choices=(0, 1),
    )
    buffer_size: int = key(1_000_000, "replay buffer size", low=1)
    learning_starts: int = key(100, "steps before learning starts", low=0)
    tau: float = key(0.005, "soft update coefficient", low=0, high=1)
    train_freq: int = key(1, "update the model every this many steps", low=1)
    gradient_steps: int = key(1, "gradient steps per update", low=1)

    def sb3_kwargs(self, activations: dict[str, Any]) -> dict[str, Any]:
        kw = super().sb3_kwargs(activations)
        kw.update(
            buffer_size=self.buffer_size,
            learning_starts=self.learning_starts,
            tau=self.tau,
            train_freq=self.train_freq,
            gradient_steps=self.gradient_steps,
        )
        return kw


@dataclass
class TD3Config(OffPolicyConfig):
    """[ALGO] for algo = TD3."""

    learning_rate: str = key(
        "0.001", "a number, or lin_NUMBER for a linear schedule down to 0", check=_check_schedule
    )
    net_arch: str = key(
        "400,300", "hidden layer sizes of the actor and critic networks", check=_check_net_arch
    )

    policy_delay: int = key(2, "policy update every this many critic updates", low=1)
    target_policy_noise: float = key(0.2, "std of the target policy smoothing noise", low=0)
    target_noise_clip: float = key(0.5, "clipping of the target noise", low=0)
    action_noise_std: float = key(0.1, "std of the gaussian exploration noise (0: none)", low=0)

    def sb3_kwargs(self, activations: dict[str, Any]) -> dict[str, Any]:
        kw = super().sb3_kwargs(activations)
        kw.update(
            policy_delay=self.policy_delay,
            target_policy_noise=self.target_policy_noise,
            target_noise_clip=self.target_noise_clip,
        )
        return kw


@dataclass
class SACConfig(OffPolicyConfig):
    """[ALGO] for algo = SAC."""

    net_arch: str = key(
        "256,256", "hidden layer sizes of the actor and critic networks", check=_check_net_arch
    )

    ent_coef: str = key(
        "auto", "entropy coefficient: auto, auto_INIT or a number", check=_check_ent_coef
    )
    use_sde: int = key(0, "1: generalised state-dependent exploration", choices=(0, 1))

    def sb3_kwargs(self, activations: dict[str, Any]) -> dict[str, Any]:
        kw = super().sb3_kwargs(activations)
        ent = self.ent_coef
        kw.update(
            ent_coef=ent if ent.startswith("auto") else float(ent), use_sde=bool(self.use_sde)
        )
        return kw
