"""HumanoidBulletEnv: a 3-D humanoid that should walk forward (along +x).

- Action space: ``Box(-1, 1, (17,))``, torques of abdomen (z, y, x), right hip (x, z, y),
  right knee, left hip (x, z, y), left knee, right shoulder (1, 2), right elbow, left
  shoulder (1, 2), left elbow (``0.41 * power * clip(a, -1, 1)``, powers 100, 100, 100,
  100, 100, 300, 200, 100, 100, 300, 200, 75 × 6).
- Observation space: ``Box(-5, 5, (44,))`` float32, clipped to ±5: height change from
  0.8 m, sin and cos of the angle to the target, 3 scaled torso velocities, roll, pitch,
  position and speed of the 17 joints, ground contacts of the two feet.
- Alive bonus: +2 while the torso is above 0.78 m, else -1.
- Rewards: ``-v0``: alive bonus + progress − 4.25 × (electricity and stall costs) − 0.1 per
  joint at its limit. ``-v5``: progress + 1.0 − 10·Σ max(|joint position| − 1, 0) over the 17
  scaled joint positions − 0.1 per joint at its limit − 0.1·(angle to target)².
- Reset: joint positions uniform in [-0.1, 0.1] (``-v0``), [-0.03, 0.03] (``-v5``).
- Episode end: terminated when the alive bonus is negative; truncated after 1000 steps.
- ``info``: ``distance``, ``progress``, ``alive``.
- Versions: v0 as pybullet_envs 3.2.7; v5 as evorobotpy2's ``gym_locomotion_envs2``.
"""

from __future__ import annotations

import dataclasses

from .walker_base import JOINTS_AT_LIMIT_COST, RobotSpec, StepTerms, WalkerBulletEnv

MOTORS = (
    ("abdomen_z", 100),
    ("abdomen_y", 100),
    ("abdomen_x", 100),
    ("right_hip_x", 100),
    ("right_hip_z", 100),
    ("right_hip_y", 300),
    ("right_knee", 200),
    ("left_hip_x", 100),
    ("left_hip_z", 100),
    ("left_hip_y", 300),
    ("left_knee", 200),
    ("right_shoulder1", 75),
    ("right_shoulder2", 75),
    ("right_elbow", 75),
    ("left_shoulder1", 75),
    ("left_shoulder2", 75),
    ("left_elbow", 75),
)

ROBOT_V0 = RobotSpec(
    xml="humanoid_symmetric.xml",
    power=0.41,
    feet=("right_foot", "left_foot"),
    motors=tuple((name, float(power)) for name, power in MOTORS),
    fixed_initial_z=0.8,
    electricity_scale=4.25,
    float32_torques=True,
)


class HumanoidBulletEnv(WalkerBulletEnv):
    robot = ROBOT_V0

    def __init__(
        self,
        render_mode: str | None = None,
        version: str = "v0",
        width: int = 320,
        height: int = 240,
    ) -> None:
        if version == "v5":
            self.robot = dataclasses.replace(ROBOT_V0, init_range=0.03)
        super().__init__(render_mode=render_mode, version=version, width=width, height=height)

    def alive_bonus(self, z: float, pitch: float) -> float:
        return 2.0 if z > 0.78 else -1.0

    def reward_v5(self, t: StepTerms) -> float:
        beyond = sum(max(abs(x) - 1.0, 0.0) for x in t.joint_positions)
        return (
            t.progress
            + 1.0
            - 10.0 * beyond
            + JOINTS_AT_LIMIT_COST * t.joints_at_limit
            - 0.1 * t.angle_to_target**2
        )
