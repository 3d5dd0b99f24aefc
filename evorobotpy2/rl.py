"""Reinforcement learning with stable-baselines3 (PPO, TD3, SAC) from the same ini files,
on the same environments, measured, saved and resumed like OpenAI-ES.

- Training: stable-baselines3's implementation on ``[EXP] environment``, ``[ALGO] n_envs``
  environments side by side (in-process with ``-w 1``, one subprocess each with ``-w
  n_envs``); observations (and, with ``normalize_reward``, rewards) normalised by a
  running VecNormalize. Environments whose actions are buttons (``metadata
  ["button_actions"]``, Slime Volley) get a ``MultiBinary`` action space, so that the
  policy samples each button (a Bernoulli distribution).
- Post-evaluation every ``evaleach`` steps: ``pepisodes`` deterministic episodes on seeds
  ``seed + 100000 + t`` (as OpenAI-ES's best sample), through the same rollout loop.
- Files (:mod:`evorobotpy2.results`): ``bestgS{seed}.zip`` (the best post-evaluated model)
  and ``bestgS{seed}_vecnormalize.pkl`` (its normalisation), ``bestS{seed}.zip`` (the model
  at the end), ``statS{seed}.npy`` (one row per post-evaluation: steps, best mean training
  return so far, best post-evaluation so far, this post-evaluation, mean training return
  of the last 100 episodes, mean absolute parameter), ``S{seed}.fit``.
- Checkpoints: ``checkpointS{seed}.zip`` between two rollouts (after an update), at the
  start and every ``saveeach`` minutes: the model with its optimiser, the replay buffer
  (TD3, SAC), the VecNormalize statistics, the random generators (python, numpy, torch,
  the action space's), the recorder and the evaluation schedule, and the episodes in play
  where the environments pickle whole (:func:`episodes_state`). ``--resume`` continues to the ini's
  budget. A run that is not interrupted gives the same files for one seed; a resumed one
  too where its episodes were kept (environments that say ``metadata["picklable"]``,
  Slime Volley, in this process: ``-w 1``). Elsewhere (the physics engines' state is not
  theirs to pickle; subprocesses) a resumed run starts fresh episodes, seeded from the
  seed and the step count: a faithful continuation, not a bit-identical one.
- stable-baselines3 and torch come with the ``rl`` extra (``pip install -e '.[rl]'``).

This module is the registry's implementation of PPO, TD3 and SAC
(:class:`StableBaselinesAlgorithm`).
"""

from __future__ import annotations

import contextlib
import io
import json
import math
import os
import pickle
import random
import time
import warnings
import zipfile
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, replace
from typing import TYPE_CHECKING, Any

import gymnasium as gym
import numpy as np

from . import checkpoint
from .algorithms import Algorithm, ProcessRole, Trainer
from .envs import make_config_env
from .errors import CheckpointError, EvorobotError, InputError
from .files import write_atomic
from .results import Recorder, RunResult
from .rollout import Episode, StepHook, postevaluation_seed, run_episode

if TYPE_CHECKING:
    from .config import Config

CLIP_OBS = 10.0  # VecNormalize's default clipping of normalised observations


def import_sb3():
    """stable-baselines3, or a clear error saying what to install."""
    try:
        with contextlib.redirect_stderr(io.StringIO()), warnings.catch_warnings():
            warnings.simplefilter("ignore")  # gym's import-time notices, if gym is present
            import stable_baselines3
            from stable_baselines3.common import vec_env
    except ImportError as exc:
        raise InputError(
            "algo = PPO/TD3/SAC needs stable-baselines3 and torch, the rl extra: "
            "pip install torch==2.13.0 && pip install -e '.[rl]' "
            f"(the CPU build of torch first; {exc})"
        ) from exc
    return stable_baselines3, vec_env


def model_class(name: str):
    sb3, _ = import_sb3()
    return {"PPO": sb3.PPO, "TD3": sb3.TD3, "SAC": sb3.SAC}[name]


class ButtonActions(gym.ActionWrapper):
    """Buttons as ``MultiBinary(n)`` (1: pressed) for an environment that reads a float
    action as pressed when > 0 (``metadata["button_actions"]``)."""

    def __init__(self, env: gym.Env) -> None:
        super().__init__(env)
        self.action_space = gym.spaces.MultiBinary(env.action_space.shape[0])

    def action(self, action: Any) -> np.ndarray:
        return np.where(np.asarray(action) > 0, 1.0, -1.0).astype(np.float32)


class TimeFeature(gym.ObservationWrapper):
    """The observation with the time left appended, ``1 - t / max_steps`` after ``t``
    steps (1 at a reset): what rl-baselines3-zoo's TimeFeatureWrapper gives its PyBullet
    agents, so that a value function can tell a time limit from a fall."""

    def __init__(self, env: gym.Env, max_steps: int) -> None:
        super().__init__(env)
        space = env.observation_space
        low = np.append(space.low, 0.0).astype(space.dtype)
        high = np.append(space.high, 1.0).astype(space.dtype)
        self.observation_space = gym.spaces.Box(low, high, dtype=space.dtype)
        self.max_steps, self.steps = max_steps, 0

    def reset(self, **kwargs):
        self.steps = 0
        return super().reset(**kwargs)

    def step(self, action):
        self.steps += 1
        return super().step(action)

    def observation(self, observation):
        left = 1.0 - self.steps / self.max_steps
        return np.append(observation, left).astype(self.observation_space.dtype)


def rl_env(
    config: Config,
    render_mode: str | None = None,
    render_kwargs: dict | None = None,
    training: bool = False,
) -> gym.Env:
    """The ini's environment as the RL side sees it (limited to ``maxsteps``, buttons as
    MultiBinary); ``training`` adds the signals Atari agents learn from and are not measured
    with: a lost life ends an episode, rewards are clipped to their sign."""
    env = make_config_env(config, render_mode=render_mode, render_kwargs=render_kwargs)
    if env.unwrapped.metadata.get("button_actions"):
        env = ButtonActions(env)
    if training and config.exp.preprocessing == "atari":
        from stable_baselines3.common.atari_wrappers import ClipRewardEnv, EpisodicLifeEnv

        env = ClipRewardEnv(EpisodicLifeEnv(env))
    if config.algo.time_feature:
        space = env.observation_space
        if not (isinstance(space, gym.spaces.Box) and len(space.shape) == 1):
            env.close()
            raise InputError(
                f"{config.path} [ALGO] time_feature = 1: vector observations only; "
                f"{config.exp.environment} observes {space}"
            )
        env = TimeFeature(env, config.policy.maxsteps)
    return gym.wrappers.TimeLimit(env, config.policy.maxsteps)


def as_in_process(venv):
    """Environments in subprocesses, with the arrays the in-process ones give: stable-
    baselines3's DummyVecEnv writes rewards into float32 buffers and observations into
    buffers of the observation space's dtype, SubprocVecEnv stacks what the environments
    return (rewards as float64). Without this cast the monitor's returns and the reward
    normaliser see other roundings, and ``-w n_envs`` trains otherwise than ``-w 1``."""
    from stable_baselines3.common.vec_env import VecEnvWrapper

    class InProcessArrays(VecEnvWrapper):
        def _obs(self, obs):
            return np.asarray(obs, dtype=self.observation_space.dtype)

        def reset(self):
            return self._obs(self.venv.reset())

        def step_wait(self):
            obs, rewards, dones, infos = self.venv.step_wait()
            return self._obs(obs), np.asarray(rewards, dtype=np.float32), dones, infos

    return InProcessArrays(venv)


def _vec_layers(venv) -> tuple[Any, Any, Any]:
    """(VecNormalize or None, VecMonitor, the vec env of the environments) of a training
    venv as :meth:`RLRun._make_venv` builds it."""
    from stable_baselines3.common.vec_env import VecNormalize

    norm = venv if isinstance(venv, VecNormalize) else None
    monitor = venv.venv if norm is not None else venv
    return norm, monitor, monitor.venv


def episodes_state(venv) -> bytes | None:
    """The episodes in play of a training venv, pickled: its environments (wrappers
    included), the monitor's running episode returns and lengths and the running
    discounted returns that normalise rewards. None unless every environment says that it
    pickles whole (``metadata["picklable"]``: pure Python and numpy, no engine state
    outside it) and lives in this process."""
    from stable_baselines3.common.vec_env import DummyVecEnv

    norm, monitor, inner = _vec_layers(venv)
    if not isinstance(inner, DummyVecEnv):
        return None
    if not all(env.unwrapped.metadata.get("picklable") for env in inner.envs):
        return None
    return pickle.dumps(
        {
            "envs": inner.envs,
            "monitor": (monitor.episode_returns, monitor.episode_lengths, monitor.episode_count),
            "returns": None if norm is None else norm.returns,
        }
    )


def restore_episodes(venv, data: bytes) -> bool:
    """Put the episodes of :func:`episodes_state` back in ``venv``; False (nothing done)
    when its environments are not in this process (a run checkpointed with ``-w 1``
    resumed with ``-w n_envs``: fresh episodes then)."""
    from stable_baselines3.common.vec_env import DummyVecEnv

    norm, monitor, inner = _vec_layers(venv)
    if not isinstance(inner, DummyVecEnv):
        return False
    state = pickle.loads(data)
    for env in inner.envs:
        env.close()
    inner.envs = state["envs"]
    monitor.episode_returns, monitor.episode_lengths, monitor.episode_count = state["monitor"]
    if norm is not None:
        norm.returns = state["returns"]
    return True


class RLAgent:
    """A stable-baselines3 model acting deterministically, with its observation
    normalisation."""

    def __init__(
        self, config: Config, model: Any, obs_rms: Any = None, env: gym.Env | None = None
    ) -> None:
        self.config = config
        self.model = model
        self.obs_rms = obs_rms
        self.env = env if env is not None else rl_env(config)

    def act(self, obs: np.ndarray):
        if self.obs_rms is not None:
            obs = np.clip(
                (obs - self.obs_rms.mean) / np.sqrt(self.obs_rms.var + 1e-8), -CLIP_OBS, CLIP_OBS
            ).astype(np.float32)
        action, _ = self.model.predict(obs, deterministic=True)
        return action

    def episode(self, env_seed: int | None, on_step: StepHook | None = None) -> Episode:
        return run_episode(
            self.env, self.act, self.config.policy.maxsteps, env_seed, on_step, evaluation=True
        )

    def close(self) -> None:
        self.env.close()


def normalization_path(model_path: str) -> str:
    return model_path[: -len(".zip")] + "_vecnormalize.pkl"


def milestone_path(bestg_path: str, msteps: float) -> str:
    """Where ``[ALGO] milestones`` keeps the best agent so far at ``msteps`` million steps:
    ``bestgS1.zip`` -> ``bestgS1_at3M.zip``."""
    from .algorithms.sections import milestone_name

    return f"{bestg_path[: -len('.zip')]}_{milestone_name(msteps)}.zip"


class Paused(Exception):
    """Raised between two rollouts once a run has reached its ``pause_at`` steps."""


# ---------------------------------------------------------------------- workers
@dataclass(frozen=True)
class EnvProcesses:
    """What ``train`` gets for ``-w``: whether the environments run in subprocesses."""

    subprocesses: bool
    count: int

    def describe(self) -> str:
        where = "subprocesses" if self.subprocesses else "this process"
        return f"environments {self.count} in {where}"


# ---------------------------------------------------------------------- training
def _activations() -> dict[str, Any]:
    import torch

    return {"tanh": torch.nn.Tanh, "relu": torch.nn.ReLU}


def _action_noise(venv, a):
    if getattr(a, "action_noise_std", 0.0) <= 0:
        return None
    from stable_baselines3.common.noise import NormalActionNoise

    n = venv.action_space.shape[0]
    return NormalActionNoise(np.zeros(n), a.action_noise_std * np.ones(n))


def _rng_state(model) -> dict[str, Any]:
    """Every generator training draws from: python's, numpy's and torch's, and the action
    space's (TD3 and SAC sample it before ``learning_starts``)."""
    import torch

    return {
        "python": random.getstate(),
        "numpy": np.random.get_state(),
        "torch": torch.get_rng_state(),
        "action_space": model.action_space.np_random.bit_generator.state,
    }


def _set_rng_state(model, state: dict[str, Any]) -> None:
    """Put back :func:`_rng_state` (after loading the model, which reseeds them all)."""
    import torch

    random.setstate(state["python"])
    np.random.set_state(state["numpy"])
    torch.set_rng_state(state["torch"])
    if "action_space" in state:  # checkpoints before it was kept: reseeded at load
        model.action_space.np_random.bit_generator.state = state["action_space"]


class RLRun:
    """One replication of PPO, TD3 or SAC."""

    def __init__(
        self,
        config: Config,
        seed: int,
        outdir: str,
        processes: EnvProcesses,
        progress: Callable[[str], None] | None,
    ) -> None:
        _, self.vec_env = import_sb3()  # first: without the rl extra, a clear error
        import torch
        from stable_baselines3.common.utils import set_random_seed

        # torch would start a thread per core in every process: oversubscribed, a PPO update
        # runs ten times slower on a busy machine (docs/parallel.md).
        torch.set_num_threads(config.algo.threads)
        # Argument checks of every Normal/Bernoulli built per step: a fifth of PPO's forward.
        torch.distributions.Distribution.set_default_validate_args(not config.algo.speedups)
        self.config, self.seed, self.outdir = config, seed, outdir
        self.name, self.a = config.exp.algo, config.algo
        self.paths = config.run_paths(outdir, seed)
        self.recorder = Recorder(
            self.paths, config.maxsteps_budget, progress, config.exp.tensorboard
        )
        rl_env(config).close()  # a bad id is an ini error, before any process starts
        set_random_seed(seed)
        self.venv = self._make_venv(processes)
        self.venv.seed(seed)
        self.model = self._make_model()
        self._attach_logger()
        self.next_eval = self.a.evaleach
        self.eval_agent = RLAgent(config, self.model)
        self.last_checkpoint = -math.inf

    def _make_venv(self, processes: EnvProcesses):
        config, vec_env = self.config, self.vec_env
        fns = [lambda: rl_env(config, training=True) for _ in range(self.a.n_envs)]
        if processes.subprocesses:
            venv = as_in_process(vec_env.SubprocVecEnv(fns))
        else:
            venv = vec_env.DummyVecEnv(fns)
        venv = vec_env.VecMonitor(venv)
        if self.a.normalize or self.a.normalize_reward:
            venv = vec_env.VecNormalize(
                venv,
                norm_obs=bool(self.a.normalize),
                norm_reward=bool(self.a.normalize_reward),
                gamma=self.a.gamma,
                clip_obs=CLIP_OBS,
            )
        return venv

    def _make_model(self):
        kwargs = self.a.sb3_kwargs(_activations())
        noise = _action_noise(self.venv, self.a)
        if noise is not None:
            kwargs["action_noise"] = noise
        from stable_baselines3.common.preprocessing import is_image_space

        policy = "CnnPolicy" if is_image_space(self.venv.observation_space) else "MlpPolicy"
        try:
            return model_class(self.name)(
                policy, self.venv, seed=self.seed, device="cpu", verbose=0, **kwargs
            )
        except (ValueError, AssertionError, TypeError) as exc:
            self.venv.close()
            raise InputError(
                f"{self.config.path} [ALGO]: stable-baselines3 refused these settings: {exc}"
            ) from exc

    def _attach_logger(self) -> None:
        """With a TensorBoard folder, stable-baselines3's own scalars (rollout/, train/,
        time/) go to the replication's run there, beside the recorder's. Without one, a
        logger that writes nothing: left unset, stable-baselines3 makes an empty
        ``SB3-<date>`` folder in the system's temporary folder at every ``learn``."""
        from stable_baselines3.common.logger import Logger, configure

        folder = self.config.exp.tensorboard
        if not folder:
            self.model.set_logger(Logger(folder=None, output_formats=[]))
            return

        from .runlog import tensorboard_run

        try:
            logger = configure(tensorboard_run(folder, self.paths), ["tensorboard"])
        except (ImportError, AssertionError) as exc:
            raise InputError(
                "--tensorboard needs the tensorboard extra (tensorboard is not installed): "
                "pip install -e '.[tensorboard]'"
            ) from exc
        self.model.set_logger(logger)

    # ------------------------------------------------------------ post-evaluation
    def post_evaluate(self) -> None:
        model, rec = self.model, self.recorder
        norm = model.get_vec_normalize_env()
        self.eval_agent.obs_rms = norm.obs_rms if norm is not None and norm.norm_obs else None
        fits = []
        for t in range(self.config.post_episodes):
            ep = self.eval_agent.episode(postevaluation_seed(self.seed, t))
            fits.append(ep.reward if ep.finite else -math.inf)
        gfit = float(np.mean(fits))
        returns = [info["r"] for info in model.ep_info_buffer] if model.ep_info_buffer else []
        avg = float(np.mean(returns)) if returns else math.nan
        weights = float(np.mean([p.abs().mean().item() for p in model.policy.parameters()]))
        improved = rec.record(
            sample_fitness=avg if returns else -math.inf,
            postevaluation=gfit,
            bestsam=gfit,
            avgfit=avg,
            weightsize=weights,
            steps=int(model.num_timesteps),
        )
        if improved.bestg:
            self.save_model(self.paths.bestg)
        self.keep_milestones()
        rec.save()

    def keep_milestones(self) -> None:
        """At the first post-evaluation at or past each milestone, the best agent so far
        (its model and normalisation) copied beside it; kept once, never replaced."""
        from .algorithms.sections import parse_milestones

        steps = int(self.model.num_timesteps)
        for msteps in parse_milestones(self.a.milestones):
            target = milestone_path(self.paths.bestg, msteps)
            if steps < msteps * 1e6 or os.path.exists(target):
                continue
            for source, copy in (
                (self.paths.bestg, target),
                (normalization_path(self.paths.bestg), normalization_path(target)),
            ):
                if os.path.exists(source):
                    with open(source, "rb") as fh:
                        data = fh.read()
                    write_atomic(copy, lambda out, data=data: out.write(data))

    def save_model(self, path: str) -> None:
        os.makedirs(self.outdir, exist_ok=True)
        write_atomic(path, self.model.save)
        norm = self.model.get_vec_normalize_env()
        if norm is not None:
            write_atomic(normalization_path(path), lambda fh: pickle.dump(norm, fh))

    # ------------------------------------------------------------ checkpoints
    def save_checkpoint(self) -> None:
        model = self.model
        norm = model.get_vec_normalize_env()
        state = {"recorder": _jsonable(self.recorder.state()), "next_eval": self.next_eval}
        parts: dict[str, bytes] = {
            "meta.json": json.dumps(checkpoint.metadata(self.config, self.seed)).encode(),
            "state.json": json.dumps(state).encode(),
            "rng.pkl": pickle.dumps(_rng_state(model)),
        }
        buf = io.BytesIO()
        model.save(buf)
        parts["model.zip"] = buf.getvalue()
        if norm is not None:
            parts["vecnormalize.pkl"] = pickle.dumps(norm)
        if getattr(model, "replay_buffer", None) is not None:
            buf = io.BytesIO()
            model.save_replay_buffer(buf)
            parts["replay_buffer.pkl"] = buf.getvalue()
        episodes = episodes_state(self.venv)
        if episodes is not None:
            parts["episodes.pkl"] = episodes

        def write(fh):
            with zipfile.ZipFile(fh, "w", zipfile.ZIP_STORED) as z:
                for name, data in parts.items():
                    z.writestr(name, data)

        os.makedirs(self.outdir, exist_ok=True)
        write_atomic(self.paths.checkpoint, write)
        self.last_checkpoint = time.monotonic()

    def resume(self) -> None:
        path = self.paths.checkpoint
        if not os.path.isfile(path):
            raise checkpoint.missing(path)
        try:
            with zipfile.ZipFile(path) as z:
                parts = {name: z.read(name) for name in z.namelist()}
            meta = json.loads(parts["meta.json"])
            state = json.loads(parts["state.json"])
        except (OSError, KeyError, ValueError, zipfile.BadZipFile) as exc:
            raise CheckpointError(f"{path}: not a readable checkpoint ({exc})") from exc
        checkpoint.check_metadata(path, meta, self.config, self.seed)
        venv = self.venv
        if "vecnormalize.pkl" in parts:
            stats = pickle.loads(parts["vecnormalize.pkl"])
            stats.set_venv(venv.venv)
            venv = self.venv = stats
        # With the episodes kept, the model's last observation is theirs: no reset.
        kept = "episodes.pkl" in parts and restore_episodes(venv, parts["episodes.pkl"])
        model = model_class(self.name).load(
            io.BytesIO(parts["model.zip"]),
            env=venv,
            device="cpu",
            print_system_info=False,
            force_reset=not kept,
        )
        if "replay_buffer.pkl" in parts:
            model.load_replay_buffer(io.BytesIO(parts["replay_buffer.pkl"]))
        self.model = self.eval_agent.model = model
        self._attach_logger()
        self.recorder.load_state(state["recorder"])
        self.recorder.measure_rate_from(model.num_timesteps)
        self.next_eval = int(state["next_eval"])
        _set_rng_state(model, pickle.loads(parts["rng.pkl"]))
        if kept:
            return
        # Environments restart their episodes, seeded from the seed and the step count.
        model._last_obs = None
        restart = np.random.SeedSequence([self.seed, model.num_timesteps]).generate_state(1)
        venv.seed(int(restart[0]))

    # ------------------------------------------------------------ the loop
    def run(self, pause_at: int | None = None) -> RunResult:
        """Train to the budget; with ``pause_at``, stop at the first rollout's start at or
        past that many steps (below the budget) with a checkpoint only, from which a
        resumed run continues as if it had not stopped."""
        from stable_baselines3.common.callbacks import BaseCallback

        run = self
        save_every = self.a.saveeach * 60.0
        budget = self.config.maxsteps_budget
        pause = pause_at if pause_at is not None and pause_at < budget else None

        class Hooks(BaseCallback):
            def _on_rollout_start(self) -> None:
                # Between two rollouts (after an update): the state is whole.
                if pause is not None and self.num_timesteps >= pause:
                    raise Paused
                if time.monotonic() - run.last_checkpoint > save_every:
                    run.save_checkpoint()

            def _on_step(self) -> bool:
                if self.num_timesteps >= run.next_eval:
                    run.post_evaluate()
                    run.next_eval += run.a.evaleach
                return True

        model = self.model
        remaining = self.config.maxsteps_budget - int(model.num_timesteps)
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", UserWarning)  # sb3's advice on CPU/GPU use
                if remaining > 0:
                    # The budget, not the pause, is learn's total: the schedules see the
                    # whole run whether or not it pauses.
                    model.learn(
                        total_timesteps=remaining,
                        callback=Hooks(),
                        reset_num_timesteps=model.num_timesteps == 0,
                    )
        except Paused:
            self.save_checkpoint()
            self.recorder.close()
            # Where the checkpoint is: past the last post-evaluation when evaleach is not a
            # multiple of the rollout.
            where = f"{int(model.num_timesteps)} steps of {self.config.maxsteps_budget}"
            return replace(self.recorder.result(), paused_at=where)
        except (RuntimeError, ValueError) as exc:
            self.recorder.close()
            raise EvorobotError(f"{self.name} training failed: {exc}") from exc
        try:
            last = self.recorder.stat[-6] if self.recorder.stat else -1
            if last < model.num_timesteps:
                self.post_evaluate()
            self.save_model(self.paths.best)
            self.save_checkpoint()
        except (RuntimeError, ValueError) as exc:
            raise EvorobotError(f"{self.name} training failed: {exc}") from exc
        finally:
            self.recorder.close()
        return self.recorder.result()

    def close(self) -> None:
        self.venv.close()
        self.eval_agent.close()


def _jsonable(state: dict[str, Any]) -> dict[str, Any]:
    return {k: (v.tolist() if isinstance(v, np.ndarray) else v) for k, v in state.items()}


class StableBaselinesAlgorithm(Algorithm):
    """The registry's implementation of PPO, TD3 and SAC."""

    @contextlib.contextmanager
    def workers(self, config: Config, n: int, argv: Sequence[str]) -> Iterator[ProcessRole]:
        """``-w 1``: the ``n_envs`` environments in this process; ``-w n_envs``: one
        subprocess each. The rollout is ``n_steps`` × ``n_envs`` steps whatever ``-w`` is."""
        config.algorithm.workers_rule.check(config, n)
        processes = EnvProcesses(subprocesses=n > 1, count=config.algo.n_envs)
        yield Trainer(processes, processes.describe())

    def train(
        self,
        config: Config,
        seed: int,
        outdir: str = ".",
        *,
        workers: EnvProcesses | None = None,
        progress: Callable[[str], None] | None = None,
        resume: bool = False,
        pause_at: int | None = None,
    ) -> RunResult:
        """Train one replication with stable-baselines3; without ``workers``, in one
        process; ``pause_at``: stop at about that many steps (:meth:`RLRun.run`)."""
        processes = workers or EnvProcesses(subprocesses=False, count=config.algo.n_envs)
        run = RLRun(config, seed, outdir, processes, progress)
        try:
            if resume:
                run.resume()
            return run.run(pause_at)
        finally:
            run.close()

    def load_agent(
        self,
        config: Config,
        path: str,
        render_mode: str | None = None,
        render_kwargs: dict | None = None,
    ) -> RLAgent:
        """The model saved at ``path`` (and its ``_vecnormalize.pkl`` beside it, if any)."""
        if not os.path.isfile(path):
            raise InputError(f"{path}: model file not found")
        if not path.endswith(".zip"):
            raise InputError(f"{path}: an algo = {config.exp.algo} agent is a .zip model")
        try:
            model = model_class(config.exp.algo).load(path, device="cpu")
        except (ValueError, KeyError, OSError, RuntimeError, zipfile.BadZipFile) as exc:
            raise InputError(f"{path}: not a {config.exp.algo} model ({exc})") from exc
        obs_rms = None
        norm_path = normalization_path(path)
        if os.path.isfile(norm_path):
            with open(norm_path, "rb") as fh:
                stats = pickle.load(fh)
            obs_rms = stats.obs_rms if stats.norm_obs else None
        return RLAgent(config, model, obs_rms, rl_env(config, render_mode, render_kwargs))
