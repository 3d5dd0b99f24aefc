"""HopperBulletEnv: a one-legged planar hopper that should hop forward (along +x).

- Action space: ``Box(-1, 1, (3,))``, torques of the thigh, leg and foot joints
  (``0.75 * 100 * clip(a, -1, 1)``).
- Observation space: ``Box(-5, 5, (15,))`` float32, clipped to ±5: height change, sin
  and cos of the angle to the target, 3 scaled torso velocities, roll, pitch, then position
  and speed of the 3 joints, then the foot's ground contact (see ``walker_base``).
- Alive bonus: +1 while the torso is above 0.8 m and its pitch within ±1 rad, else -1.
- Rewards: ``-v0`` (pybullet_envs' standard): alive bonus + progress − electricity and stall
  costs − 0.1 per joint at its limit. ``-v5`` (evorobotpy2's reward for evolutionary
  strategies): progress only, no incentive to stay upright.
- Episode end: terminated when the alive bonus is negative (both versions); truncated after
  1000 steps by the registration.
- ``info``: ``distance`` (metres of torso travel along x since reset), ``progress``,
  ``alive``.
- Versions: v0 as pybullet_envs 3.2.7; v5 as evorobotpy2's ``gym_locomotion_envs2``.
"""

from __future__ import annotations

from .walker_base import RobotSpec, StepTerms, WalkerBulletEnv


class HopperBulletEnv(WalkerBulletEnv):
    robot = RobotSpec(xml="hopper.xml", power=0.75, feet=("foot",))

    def alive_bonus(self, z: float, pitch: float) -> float:
        return 1.0 if z > 0.8 and abs(pitch) < 1.0 else -1.0

    def reward_v5(self, t: StepTerms) -> float:
        return t.progress
