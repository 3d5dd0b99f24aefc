"""Reinforcement learning with stable-baselines3 (PPO, TD3, SAC) from the same ini files,
on the same environments, measured and saved the same way as OpenAI-ES.

- Training: stable-baselines3's implementation on ``[EXP] environment`` (``-w N``: N
  environments in subprocesses), observations normalised by a running VecNormalize when
  ``normalize = 1``; every ``evaleach`` steps the current policy is post-evaluated for
  ``pepisodes`` deterministic episodes on seeds ``seed + 100000 + t`` (as OpenAI-ES's best
  sample is), through the same rollout loop.
- Files: ``bestgS{seed}.zip`` (the best post-evaluated model) and
  ``bestgS{seed}_vecnormalize.pkl`` (its normalisation), ``bestS{seed}.zip`` (the model at
  the end), ``statS{seed}.npy`` with six values per post-evaluation (see
  :data:`RL_STAT_COLUMNS`), ``S{seed}.fit``.
- stable-baselines3 and torch come with the ``rl`` extra (``pip install -e '.[rl]'``).
"""

from __future__ import annotations

import contextlib
import io
import math
import os
import time
import warnings
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from .algorithms.rl_config import parse_net_arch, parse_schedule
from .config import Config
from .envs import make_env
from .errors import EvorobotError, InputError
from .policy import Episode, run_episode
from .results import fit_line, save_npy, save_text
from .training import POSTEVAL_SEED_OFFSET, format_duration

# statS columns for RL runs: the names of the OpenAI-ES columns, with these meanings.
RL_STAT_COLUMNS = {
    "steps": "environment steps so far",
    "bestfit": "best mean training return so far (over the last 100 training episodes)",
    "bestgfit": "best post-evaluation so far",
    "bestsam": "this post-evaluation",
    "avgfit": "mean training return (last 100 training episodes)",
    "weightsize": "mean absolute policy parameter",
}


def import_sb3():
    """stable-baselines3, or a clear error saying what to install."""
    try:
        with contextlib.redirect_stderr(io.StringIO()), warnings.catch_warnings():
            warnings.simplefilter("ignore")  # gym's import-time notices, if gym is present
            import stable_baselines3
            from stable_baselines3.common import vec_env
    except ImportError as exc:
        raise InputError(
            "algo = PPO/TD3/SAC needs stable-baselines3 and torch: "
            "pip install torch==2.13.0 && pip install -e '.[rl]' "
            f"(the CPU build of torch first; {exc})"
        ) from None
    return stable_baselines3, vec_env


def model_class(name: str):
    sb3, _ = import_sb3()
    return {"PPO": sb3.PPO, "TD3": sb3.TD3, "SAC": sb3.SAC}[name]


def schedule(text: str) -> float | Callable[[float], float]:
    kind, value = parse_schedule(text)
    if kind == "constant":
        return value
    return lambda progress_remaining: progress_remaining * value


def model_kwargs(config: Config) -> dict:
    """stable-baselines3 keyword arguments from the [ALGO] section."""
    import torch

    a = config.algo
    policy_kwargs = {
        "net_arch": parse_net_arch(a.net_arch),
        "activation_fn": {"tanh": torch.nn.Tanh, "relu": torch.nn.ReLU}[a.activation_fn],
    }
    if a.weight_decay > 0:
        policy_kwargs["optimizer_kwargs"] = {"weight_decay": a.weight_decay}
    kw = {"learning_rate": schedule(a.learning_rate), "gamma": a.gamma, "batch_size": a.batch_size}
    name = config.exp.algo
    if name == "PPO":
        policy_kwargs["log_std_init"] = a.log_std_init
        policy_kwargs["ortho_init"] = bool(a.ortho_init)
        kw.update(
            n_steps=a.n_steps,
            n_epochs=a.n_epochs,
            gae_lambda=a.gae_lambda,
            clip_range=a.clip_range,
            clip_range_vf=a.clip_range_vf or None,
            ent_coef=a.ent_coef,
            vf_coef=a.vf_coef,
            max_grad_norm=a.max_grad_norm,
        )
    else:
        kw.update(
            buffer_size=a.buffer_size,
            learning_starts=a.learning_starts,
            tau=a.tau,
            train_freq=a.train_freq,
            gradient_steps=a.gradient_steps,
        )
        if name == "TD3":
            kw.update(
                policy_delay=a.policy_delay,
                target_policy_noise=a.target_policy_noise,
                target_noise_clip=a.target_noise_clip,
            )
        else:
            ent = a.ent_coef
            kw.update(
                ent_coef=ent if ent.startswith("auto") else float(ent), use_sde=bool(a.use_sde)
            )
    kw["policy_kwargs"] = policy_kwargs
    return kw


def rl_paths(outdir: str, seed: int) -> dict[str, str]:
    return {
        "bestg": os.path.join(outdir, f"bestgS{seed}.zip"),
        "bestg_norm": os.path.join(outdir, f"bestgS{seed}_vecnormalize.pkl"),
        "last": os.path.join(outdir, f"bestS{seed}.zip"),
        "last_norm": os.path.join(outdir, f"bestS{seed}_vecnormalize.pkl"),
        "stat": os.path.join(outdir, f"statS{seed}.npy"),
        "fit": os.path.join(outdir, f"S{seed}.fit"),
    }


class RLAgent:
    """A stable-baselines3 model acting deterministically, with its normalisation."""

    def __init__(
        self, config: Config, model, obs_rms=None, clip_obs: float = 10.0, env=None
    ) -> None:
        self.config = config
        self.model = model
        self.obs_rms = obs_rms
        self.clip_obs = clip_obs
        self.env = env if env is not None else make_env(config.exp.environment, ini=config.path)

    def act(self, obs: np.ndarray):
        if self.obs_rms is not None:
            obs = np.clip(
                (obs - self.obs_rms.mean) / np.sqrt(self.obs_rms.var + 1e-8),
                -self.clip_obs,
                self.clip_obs,
            ).astype(np.float32)
        action, _ = self.model.predict(obs, deterministic=True)
        return action

    def episode(self, env_seed: int | None) -> Episode:
        return run_episode(self.env, self.act, self.config.policy.maxsteps, env_seed)

    def close(self) -> None:
        self.env.close()


def load_agent(config: Config, path: str) -> RLAgent:
    """The model saved at ``path`` (and its ``_vecnormalize.pkl`` beside it, if any)."""
    import pickle

    if not os.path.isfile(path):
        raise InputError(f"{path}: model file not found")
    try:
        model = model_class(config.exp.algo).load(path, device="cpu")
    except (ValueError, KeyError, OSError, RuntimeError) as exc:
        raise InputError(f"{path}: not a {config.exp.algo} model ({exc})") from None
    norm_path = path[: -len(".zip")] + "_vecnormalize.pkl" if path.endswith(".zip") else ""
    obs_rms, clip = None, 10.0
    if norm_path and os.path.isfile(norm_path):
        with open(norm_path, "rb") as fh:
            stats = pickle.load(fh)
        obs_rms, clip = stats.obs_rms, stats.clip_obs
    return RLAgent(config, model, obs_rms, clip)


@dataclass
class RLRun:
    summary: object


def train_rl(
    config: Config,
    seed: int,
    outdir: str = ".",
    workers: int = 1,
    progress: Callable[[str], None] | None = print,
    resume: bool = False,
    **_: object,
) -> RLRun:
    """Train one replication with stable-baselines3; the registry's entry point."""
    if resume:
        raise InputError("--resume is not available for RL algorithms yet (start again)")
    sb3, vec_env = import_sb3()
    from stable_baselines3.common.callbacks import BaseCallback
    from stable_baselines3.common.utils import set_random_seed

    name, a = config.exp.algo, config.algo
    env_id, ini = config.exp.environment, config.path
    make_env(env_id, ini=ini).close()  # a bad id is an ini error, before any process starts
    set_random_seed(seed)

    def factory():
        def make():
            from gymnasium.wrappers import TimeLimit

            env = make_env(env_id)
            return TimeLimit(env, config.policy.maxsteps) if config.policy.maxsteps else env

        return make

    fns = [factory() for _ in range(workers)]
    venv = vec_env.SubprocVecEnv(fns) if workers > 1 else vec_env.DummyVecEnv(fns)
    venv = vec_env.VecMonitor(venv)
    venv.seed(seed)
    if a.normalize or a.normalize_reward:
        venv = vec_env.VecNormalize(
            venv, norm_obs=bool(a.normalize), norm_reward=bool(a.normalize_reward), gamma=a.gamma
        )
    policy = "MlpPolicy"
    try:
        model = model_class(name)(
            policy,
            venv,
            seed=seed,
            device="cpu",
            verbose=0,
            **model_kwargs(config),
            **({"action_noise": _action_noise(venv, a)} if name == "TD3" else {}),
        )
    except (ValueError, AssertionError) as exc:
        venv.close()
        raise InputError(f"{ini} [ALGO]: stable-baselines3 refused these settings: {exc}") from None

    paths = rl_paths(outdir, seed)
    os.makedirs(outdir, exist_ok=True)
    maxsteps = int(round(a.maxmsteps * 1_000_000))
    eval_agent = RLAgent(config, model)
    npost = config.post_episodes
    state = {
        "bestfit": -math.inf,
        "bestgfit": -math.inf,
        "stat": [],
        "evals": 0,
        "last": math.nan,
        "avg": math.nan,
        "start": time.monotonic(),
    }

    def post_evaluate() -> None:
        norm = model.get_vec_normalize_env()
        eval_agent.obs_rms = norm.obs_rms if norm is not None and norm.norm_obs else None
        eval_agent.clip_obs = norm.clip_obs if norm is not None else 10.0
        fits = []
        for t in range(npost):
            ep = eval_agent.episode(seed + POSTEVAL_SEED_OFFSET + t)
            fits.append(ep.reward if ep.finite else -math.inf)
        gfit = float(np.mean(fits))
        returns = [info["r"] for info in model.ep_info_buffer] if model.ep_info_buffer else []
        avg = float(np.mean(returns)) if returns else math.nan
        if returns and avg > state["bestfit"]:
            state["bestfit"] = avg
        if gfit > state["bestgfit"]:
            state["bestgfit"] = gfit
            model.save(paths["bestg"])
            if norm is not None:
                norm.save(paths["bestg_norm"])
        weights = float(np.mean([p.abs().mean().item() for p in model.policy.parameters()]))
        steps = int(model.num_timesteps)
        state["stat"].extend([steps, state["bestfit"], state["bestgfit"], gfit, avg, weights])
        state["evals"] += 1
        state["last"], state["avg"], state["weights"] = gfit, avg, weights
        save_npy(paths["stat"], np.array(state["stat"], dtype=np.float64))
        save_text(
            paths["fit"],
            fit_line(
                seed,
                steps / maxsteps * 100,
                state["evals"],
                steps,
                state["bestfit"],
                state["bestgfit"],
                gfit,
                avg,
                weights,
            ),
        )
        if progress is not None:
            elapsed = time.monotonic() - state["start"]
            rate = steps / elapsed if elapsed > 0 else 0.0
            left = (maxsteps - steps) / rate if rate > 0 else math.inf
            progress(
                f"Seed {seed} ({steps / maxsteps * 100:.1f}%) eval {state['evals']} msteps "
                f"{steps // 1000000} bestfit {state['bestfit']:.2f} bestgfit "
                f"{state['bestgfit']:.2f} last {gfit:.2f} avg {avg:.2f} weightsize "
                f"{weights:.2f} steps/s {rate:.0f} left {format_duration(max(left, 0.0))}"
            )

    class Evaluate(BaseCallback):
        def __init__(self) -> None:
            super().__init__()
            self.next_eval = a.evaleach

        def _on_step(self) -> bool:
            if self.num_timesteps >= self.next_eval:
                post_evaluate()
                self.next_eval += a.evaleach
            return True

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # sb3's advice on CPU/GPU use
            model.learn(total_timesteps=maxsteps, callback=Evaluate())
        if not state["stat"] or state["stat"][-6] < model.num_timesteps:
            post_evaluate()
        model.save(paths["last"])
        norm = model.get_vec_normalize_env()
        if norm is not None:
            norm.save(paths["last_norm"])
    except InputError:
        raise
    except (RuntimeError, ValueError) as exc:
        raise EvorobotError(f"{name} training failed: {exc}") from None
    finally:
        venv.close()
        eval_agent.close()
    elapsed = time.monotonic() - state["start"]
    return RLRun(summary=_Summary(elapsed, int(model.num_timesteps)))


@dataclass
class _Summary:
    seconds: float
    steps: int

    def line(self) -> str:
        minutes, seconds = divmod(int(self.seconds), 60)
        rate = self.steps / self.seconds if self.seconds > 0 else 0.0
        return f"Simulation time: {minutes}m{seconds}s, {rate:.0f} steps/s"


def _action_noise(venv, a):
    if a.action_noise_std <= 0:
        return None
    from stable_baselines3.common.noise import NormalActionNoise

    n = venv.action_space.shape[0]
    return NormalActionNoise(np.zeros(n), a.action_noise_std * np.ones(n))
