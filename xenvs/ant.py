"""AntBulletEnv: a four-legged walker that should walk forward (along +x).

- Action space: ``Box(-1, 1, (8,))``, torques of hip and ankle of each leg
  (``2.5 * 100 * clip(a, -1, 1)``).
- Observation space: ``Box(-5, 5, (28,))`` float32, clipped to ±5: height change, sin
  and cos of the angle to the target, 3 scaled torso velocities, roll, pitch, position and
  speed of the 8 joints, ground contacts of the 4 feet.
- Alive bonus: +1 while the torso is above 0.26 m, else -1.
- Rewards: ``-v0``: alive bonus + progress − electricity and stall costs − 0.1 per joint at
  its limit. ``-v5``: progress + 0.01 − 0.01·mean(a²) − 0.1 per joint at its limit.
- Episode end: terminated when the alive bonus is negative; truncated after 1000 steps.
- ``info``: ``distance``, ``progress``, ``alive``.
- Versions: v0 as pybullet_envs 3.2.7; v5 as evorobotpy2's ``gym_locomotion_envs2``.
"""

from __future__ import annotations

from .walker_base import JOINTS_AT_LIMIT_COST, RobotSpec, StepTerms, WalkerBulletEnv


class AntBulletEnv(WalkerBulletEnv):
    robot = RobotSpec(
        xml="ant.xml",
        power=2.5,
        feet=("front_left_foot", "front_right_foot", "left_back_foot", "right_back_foot"),
    )

    def alive_bonus(self, z: float, pitch: float) -> float:
        return 1.0 if z > 0.26 else -1.0

    def reward_v5(self, t: StepTerms) -> float:
        return (
            t.progress
            + 0.01
            - 0.01 * sum(x * x for x in t.action) / len(t.action)
            + JOINTS_AT_LIMIT_COST * t.joints_at_limit
        )
