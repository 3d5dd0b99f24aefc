"""The policy registry: ``[POLICY] kind`` names an entry here.

An entry gives the dataclass of its ``[POLICY]`` section and, for evolved policies, the
class that wires it to an environment (imported when a policy is built, so that reading an
ini loads no network code). ``sb3`` stands for stable-baselines3's own networks: the RL
algorithms build them, and their ``[POLICY]`` section holds the common keys only.
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass
from typing import Any

from .base import Policy, PolicyConfig
from .cnn import CNNConfig
from .evonet import EvonetConfig


@dataclass(frozen=True)
class PolicyKind:
    name: str
    config_class: type
    implementation: str | None  # "module:Class" of an evolved policy

    def build(self, config: Any, env: Any) -> Policy:
        module, cls = self.implementation.split(":")
        return getattr(importlib.import_module(module), cls)(config, env)


POLICIES: dict[str, PolicyKind] = {
    "evonet": PolicyKind("evonet", EvonetConfig, "evorobotpy2.policies.evonet:EvonetPolicy"),
    "cnn": PolicyKind("cnn", CNNConfig, "evorobotpy2.policies.cnn:CNNPolicy"),
    "sb3": PolicyKind("sb3", PolicyConfig, None),
}


def make_policy(
    config: Any,
    env: Any | None = None,
    render_mode: str | None = None,
    render_kwargs: dict[str, Any] | None = None,
) -> Policy:
    """The evolved policy of ``config`` on ``env`` (made from the ini when not given)."""
    from ..envs import make_config_env

    if env is None:
        env = make_config_env(config, render_mode=render_mode, render_kwargs=render_kwargs)
    try:
        return POLICIES[config.policy.kind].build(config, env)
    except Exception:
        env.close()
        raise


__all__ = ["POLICIES", "Policy", "PolicyConfig", "PolicyKind", "make_policy"]
