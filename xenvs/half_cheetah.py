"""HalfCheetahBulletEnv: a planar quadruped-like runner that should run forward (+x).

- Action space: ``Box(-1, 1, (6,))``, torques of back thigh, shin, foot and front thigh,
  shin, foot (``0.90 * coef * clip(a, -1, 1)``, coefs 120, 90, 60, 140, 60, 30).
- Observation space: ``Box(-5, 5, (26,))`` float32, clipped to ±5: height change, sin
  and cos of the angle to the target, 3 scaled torso velocities, roll, pitch, position and
  speed of the 6 joints, ground contacts of ffoot, fshin, fthigh, bfoot, bshin, bthigh.
- Alive bonus: +1 while the pitch is within ±1 rad and neither shin nor thigh (front or
  back) touched the ground at the previous step, else -1.
- Rewards: ``-v0``: alive bonus + progress − electricity and stall costs − 0.1 per joint at
  its limit. ``-v5``: progress − 0.1 per joint at its limit.
- Episode end: ``-v0`` never terminates (truncated after 1000 steps); ``-v5`` terminates
  when the alive bonus is negative.
- ``info``: ``distance``, ``progress``, ``alive``.
- Versions: v0 as pybullet_envs 3.2.7; v5 as evorobotpy2's ``gym_locomotion_envs2``.
"""

from __future__ import annotations

from .walker_base import JOINTS_AT_LIMIT_COST, RobotSpec, StepTerms, WalkerBulletEnv


class HalfCheetahBulletEnv(WalkerBulletEnv):
    robot = RobotSpec(
        xml="half_cheetah.xml",
        power=0.90,
        feet=("ffoot", "fshin", "fthigh", "bfoot", "bshin", "bthigh"),
        power_coefs=(
            ("bthigh", 120.0),
            ("bshin", 90.0),
            ("bfoot", 60.0),
            ("fthigh", 140.0),
            ("fshin", 60.0),
            ("ffoot", 30.0),
        ),
    )

    def alive_bonus(self, z: float, pitch: float) -> float:
        c = self._feet_contact  # the flags of the previous step, as in the reference
        upright = abs(pitch) < 1.0 and not (c[1] or c[2] or c[4] or c[5])
        return 1.0 if upright else -1.0

    def reward_v5(self, t: StepTerms) -> float:
        return t.progress + JOINTS_AT_LIMIT_COST * t.joints_at_limit

    def is_terminated(self, t: StepTerms) -> bool:
        return self.version == "v5" and t.alive < 0
