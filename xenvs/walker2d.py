"""Walker2DBulletEnv: a planar biped that should walk forward (along +x).

- Action space: ``Box(-1, 1, (6,))``, torques of thigh, leg, foot (right, then left)
  (``0.40 * coef * clip(a, -1, 1)``, coef 100, 30 for the feet).
- Observation space: ``Box(-5, 5, (22,))`` float32, clipped to ±5: height change, sin
  and cos of the angle to the target, 3 scaled torso velocities, roll, pitch, position and
  speed of the 6 joints, the two feet's ground contacts.
- Alive bonus: +1 while the torso is above 0.8 m and its pitch within ±1 rad, else -1.
- Rewards: ``-v0``: alive bonus + progress − electricity and stall costs − 0.1 per joint at
  its limit. ``-v5``: progress only.
- Episode end: terminated when the alive bonus is negative; truncated after 1000 steps.
- ``info``: ``distance``, ``progress``, ``alive``.
- Versions: v0 as pybullet_envs 3.2.7; v5 as evorobotpy2's ``gym_locomotion_envs2``.
"""

from __future__ import annotations

from .walker_base import RobotSpec, StepTerms, WalkerBulletEnv


class Walker2DBulletEnv(WalkerBulletEnv):
    robot = RobotSpec(
        xml="walker2d.xml",
        power=0.40,
        feet=("foot", "foot_left"),
        power_coefs=(("foot_joint", 30.0), ("foot_left_joint", 30.0)),
    )

    def alive_bonus(self, z: float, pitch: float) -> float:
        return 1.0 if z > 0.8 and abs(pitch) < 1.0 else -1.0

    def reward_v5(self, t: StepTerms) -> float:
        return t.progress
