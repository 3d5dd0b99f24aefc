"""xenvs: the project's gymnasium environments. ``import xenvs`` registers them.

PyBullet locomotors, each in two versions, episodes truncated after 1000 steps:
``HopperBulletEnv``, ``Walker2DBulletEnv``, ``HalfCheetahBulletEnv``, ``AntBulletEnv``,
``HumanoidBulletEnv``; ``-v0`` with pybullet_envs' standard rewards (an alive bonus for
staying upright), ``-v5`` with evorobotpy2's rewards for evolutionary strategies (no
upright incentive).
"""

from __future__ import annotations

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


ENV_IDS = register_all()
