"""[ALGO] sections of the reinforcement-learning algorithms (stable-baselines3's PPO, TD3,
SAC). Keys are stable-baselines3's hyperparameter names; their defaults are
stable-baselines3's. Nothing here imports stable-baselines3."""

from __future__ import annotations

import typing
from dataclasses import dataclass

from ..config import key


def parse_schedule(text: str) -> tuple[str, float]:
    """'0.0003' -> ('constant', 3e-4); 'lin_0.004' -> ('linear', 0.004): rl-baselines3-zoo's
    linear schedule, from the value at the start down to 0 at the end of training."""
    text = text.strip()
    kind, number = ("linear", text[4:]) if text.startswith("lin_") else ("constant", text)
    return kind, float(number)


def _check_schedule(value: str) -> str | None:
    try:
        _, v = parse_schedule(value)
    except ValueError:
        return "expected a number or lin_NUMBER (a linear schedule from NUMBER down to 0)"
    return None if v > 0 else "the learning rate must be > 0"


def parse_net_arch(text: str) -> list[int]:
    return [int(x) for x in text.replace(" ", "").split(",") if x]


def _check_net_arch(value: str) -> str | None:
    try:
        sizes = parse_net_arch(value)
    except ValueError:
        sizes = []
    if not sizes or min(sizes) < 1:
        return "expected layer sizes separated by commas, e.g. 256,256"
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
        60.0, "kept for compatibility: RL runs save at every post-evaluation", low=0, low_open=True
    )
    normalize: int = key(
        1,
        "1: running observation normalisation (VecNormalize), saved with the model",
        choices=(0, 1),
    )
    normalize_reward: int = key(0, "1: VecNormalize also scales the rewards", choices=(0, 1))
    learning_rate: str = key(
        "0.0003", "a number, or lin_NUMBER for a linear schedule down to 0", check=_check_schedule
    )
    gamma: float = key(0.99, "discount factor", low=0, high=1)
    batch_size: int = key(64, "minibatch size", low=1)
    net_arch: str = key(
        "64,64", "hidden layer sizes of the policy (and value) networks", check=_check_net_arch
    )
    activation_fn: str = key("tanh", "hidden activation", choices=("tanh", "relu"))
    weight_decay: float = key(0.0, "weight decay of the Adam optimiser", low=0)


@dataclass
class PPOConfig(RLCommonConfig):
    """[ALGO] for algo = PPO."""

    n_steps: int = key(2048, "steps per environment per rollout", low=1)
    n_epochs: int = key(10, "optimisation epochs per rollout", low=1)
    gae_lambda: float = key(0.95, "GAE lambda", low=0, high=1)
    clip_range: float = key(0.2, "clipping of the policy ratio (actor)", low=0, low_open=True)
    clip_range_vf: float = key(0.0, "clipping of the value function (critic); 0: none", low=0)
    ent_coef: float = key(0.0, "entropy coefficient", low=0)
    vf_coef: float = key(0.5, "value loss coefficient", low=0)
    max_grad_norm: float = key(0.5, "gradient clipping", low=0, low_open=True)
    log_std_init: float = key(0.0, "initial log std of the gaussian policy")
    ortho_init: int = key(1, "1: orthogonal initialisation", choices=(0, 1))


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
