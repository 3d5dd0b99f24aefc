"""xenvs: the project's gymnasium environments. ``import xenvs`` registers them.

- PyBullet locomotors, each in two versions, episodes truncated after 1000 steps:
  ``HopperBulletEnv``, ``Walker2DBulletEnv``, ``HalfCheetahBulletEnv``, ``AntBulletEnv``,
  ``HumanoidBulletEnv``; ``-v0`` with pybullet_envs' standard rewards (an alive bonus for
  staying upright), ``-v5`` with evorobotpy2's rewards for evolutionary strategies (no
  upright incentive).
- ``BipedalWalker-v5``, ``BipedalWalkerHardcore-v5``: gymnasium's walkers without the
  hull-angle incentive; gymnasium's ``-v3`` ids are re-registered with the same class so
  that they report ``info["distance"]`` too (their MDP unchanged).
- ``SlimeVolley-v0`` and ``SlimeVolleySymmetric-v0`` (mirrored ball launches in odd
  episodes), from the ``slimevolleygym`` package, imported when first made.
- evorobotpy2's C++ environments, written here in Python (:mod:`xenvs.er`), under its own
  ids: ``ErDpole`` (the double pole), ``ErDiscrim`` (a Khepera telling a cylinder from
  walls), ``ErPredprey`` and ``ErStaybehind`` (two marXbots); and its own gym environments,
  ``envSwingupCustom`` (= ``envSwingup``, a cart-pole swing-up) and ``envBodybrainCustom``
  (a Box2D walker whose body parameters are evolved with its network)
"""

from __future__ import annotations

import warnings

from gymnasium.envs.registration import register, registry

LOCOMOTORS = {
    "HopperBulletEnv": "xenvs.hopper:HopperBulletEnv",
    "Walker2DBulletEnv": "xenvs.walker2d:Walker2DBulletEnv",
    "HalfCheetahBulletEnv": "xenvs.half_cheetah:HalfCheetahBulletEnv",
    "AntBulletEnv": "xenvs.ant:AntBulletEnv",
    "HumanoidBulletEnv": "xenvs.humanoid:HumanoidBulletEnv",
}


def register_all() -> list[str]:
    """Register every id with gymnasium (idempotent); return the ids."""
    ids = []
    for name, entry in LOCOMOTORS.items():
        for version in ("v0", "v5"):
            env_id = f"{name}-{version}"
            ids.append(env_id)
            if env_id not in registry:
                register(
                    id=env_id,
                    entry_point=entry,
                    max_episode_steps=1000,
                    kwargs={"version": version},
                )
    return ids


BIPEDAL = {
    "BipedalWalker": (1600, False),
    "BipedalWalkerHardcore": (2000, True),
}


def register_others() -> list[str]:
    ids = []
    for name, (steps, hardcore) in BIPEDAL.items():
        for version, incentive in (("v3", True), ("v5", False)):
            env_id = f"{name}-{version}"
            ids.append(env_id)
            if version == "v3" and registry[env_id].entry_point.startswith("xenvs"):
                continue
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # re-registering gymnasium's v3 on purpose
                register(
                    id=env_id,
                    entry_point="xenvs.bipedal_walker:XBipedalWalker",
                    max_episode_steps=steps,
                    reward_threshold=300,
                    kwargs={"hardcore": hardcore, "upright_incentive": incentive},
                )
    for env_id, symmetric in (("SlimeVolley-v0", False), ("SlimeVolleySymmetric-v0", True)):
        ids.append(env_id)
        if env_id not in registry:
            register(
                id=env_id,
                entry_point="xenvs.slimevolley:SlimeVolleyEnv",
                max_episode_steps=3000,
                kwargs={"symmetric": symmetric},
            )
    return ids


# evorobotpy2's C++ environments, rewritten here (xenvs/er/), under the ids its ini files use.
ER = {
    "ErDpole": "xenvs.er.dpole:ErDpole",
    "ErDiscrim": "xenvs.er.discrim:ErDiscrim",
    "ErPredprey": "xenvs.er.predprey:ErPredprey",
    "ErStaybehind": "xenvs.er.staybehind:ErStaybehind",
}


# evorobotpy2's own gym environments (its bin/env*Custom.py), under the ids its inis use.
CUSTOM = {
    "envSwingupCustom": ("xenvs.swingup:SwingupEnv", 1000),
    "envSwingup": ("xenvs.swingup:SwingupEnv", 1000),
    "envBodybrainCustom": ("xenvs.bodybrain:BodybrainEnv", 1600),
}


def register_er() -> list[str]:
    for env_id, entry in ER.items():
        if env_id not in registry:
            register(id=env_id, entry_point=entry)
    for env_id, (entry, steps) in CUSTOM.items():
        if env_id not in registry:
            register(id=env_id, entry_point=entry, max_episode_steps=steps)
    return list(ER) + list(CUSTOM)


LOCOMOTOR_IDS = register_all()
IDS = LOCOMOTOR_IDS + register_others() + register_er()  # every id this package registers
