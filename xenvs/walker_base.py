"""Shared machinery of the PyBullet locomotors (Hopper, Walker2D, HalfCheetah, Ant, Humanoid).

The MDP is the one of ``pybullet_envs`` (pybullet 3.2.7's ``gym_locomotion_envs``), written
anew for gymnasium and for speed. Facts kept from the reference, because results and saved
genotypes depend on them:

- world: gravity 9.8, contact ERP 0.9, ``fixedTimeStep`` 0.0165 split into 4 substeps,
  5 solver iterations, deterministic overlapping pairs; the stadium plane
  (``plane_stadium.sdf``, lateral friction 0.8, restitution 0.5) loaded before the robot;
  the robot's MJCF loaded with self-collision (excluding parents);
- motors: every joint's position motor disabled (force 0); actions are torques
  ``power * power_coef * clip(a, -1, 1)``;
- observation (clipped to ±5, float32): ``z - initial_z``, sin and cos of the angle to the
  target (1 km ahead on x), ``0.3 *`` the torso's velocity in its yaw frame, roll, pitch,
  then per joint its position scaled to [-1, 1] between its limits and ``0.1 *`` its speed,
  then one ground-contact flag per foot *as it was before this step* (the reference updates
  the flags after building the observation);
- the body position used for progress is the mean position of every part of the robot
  *and of the floor* (the reference adds the floor to the robot's parts during its first
  reset, so the potential computed by the very first reset of an environment averages over
  the robot's parts only);
- progress is the change of ``-distance_to_target / 0.0165``;
- reset: joint positions drawn with ``np_random.uniform(-r, r)`` once per joint in joint
  order, speeds 0; from the second reset on, the simulation state saved at the end of the
  first reset is restored first (as the reference does, and much cheaper than a reload).

Reset option ``fresh`` (``reset(seed=s, options={"fresh": True})``): an episode that does
not depend on the episodes this environment ran before. pybullet's ``restoreState`` keeps
part of the solver's state from the last steps before it, so that, as in pybullet_envs,
an episode depends slightly on the one before it on the same environment (rewards differ
around the third decimal); a fresh reset replaces that state by one step of the restored
world (then restored again). Training evaluations reset this way, so that a task gives
the same result on any process; the default reset is pybullet_envs' (the conformance
recordings, evorobotpy2's replays).

Rendering: ``human`` opens pybullet's window; ``rgb_array`` returns ``height`` x ``width``
frames (constructor arguments, default 320 x 240 as pybullet_envs) from a camera that
follows the torso at pybullet_envs' distance and angle, drawn by :mod:`xenvs.camera`.
"""

from __future__ import annotations

import math
import os
from array import array
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium as gym
import numpy as np
import pybullet as pb
import pybullet_data

from ._walker_math import WalkerMath
from .camera import FollowCamera

TIMESTEP = 0.0165 / 4
FRAME_SKIP = 4
DT = TIMESTEP * FRAME_SKIP
SOLVER_ITERATIONS = 5
GRAVITY = 9.8
WALK_TARGET_X = 1e3
WALK_TARGET_Y = 0.0
ELECTRICITY_COST = -2.0
STALL_TORQUE_COST = -0.1
JOINTS_AT_LIMIT_COST = -0.1
DEFAULT_POWER_COEF = 100.0
OBS_CLIP = 5.0

MJCF_FLAGS = (
    pb.URDF_USE_SELF_COLLISION
    | pb.URDF_USE_SELF_COLLISION_EXCLUDE_ALL_PARENTS
    | pb.URDF_GOOGLEY_UNDEFINED_COLORS
)


@dataclass(frozen=True)
class RobotSpec:
    """The facts that make one locomotor."""

    xml: str
    power: float
    feet: tuple[str, ...]
    power_coefs: tuple[tuple[str, float], ...] = ()  # joints whose coefficient is not 100
    # (joint, power) pairs in action order, where actions do not follow the joint order
    motors: tuple[tuple[str, float], ...] = ()
    init_range: float = 0.1
    fixed_initial_z: float | None = None  # the Humanoid's 0.8; others take z at reset
    electricity_scale: float = 1.0
    # The reference's Humanoid multiplies a Python float by the float32 action (numpy 2 keeps
    # float32), so its torques are rounded to single precision; the others use float64.
    float32_torques: bool = False


@dataclass(slots=True)
class StepTerms:
    """What a step measured, from which each version builds its reward."""

    alive: float
    progress: float
    electricity: float  # electricity and stall-torque costs, already negative
    joints_at_limit: int
    joint_positions: Sequence[float]  # scaled to [-1, 1] between the limits (float32 values)
    angle_to_target: float
    action: Sequence[float]  # as given (float32 values, not clipped)


VERSIONS = ("v0", "v5")  # v0: pybullet_envs' rewards; v5: evorobotpy2's, no upright bonus


class WalkerBulletEnv(gym.Env):
    """Base class; subclasses give ``robot`` (a :class:`RobotSpec`), the ``alive_bonus``, the
    reward of each version, and the termination rule."""

    metadata = {"render_modes": ["human", "rgb_array"], "render_fps": 60}
    robot: RobotSpec

    def __init__(
        self,
        render_mode: str | None = None,
        version: str = "v0",
        width: int = 320,
        height: int = 240,
    ) -> None:
        if render_mode not in (None, "human", "rgb_array"):
            raise ValueError(
                f"render_mode must be None, 'human' or 'rgb_array', got {render_mode!r}"
            )
        if version not in VERSIONS:
            raise ValueError(f"version must be one of {', '.join(VERSIONS)}, got {version!r}")
        if int(width) < 2 or int(height) < 2:
            raise ValueError(f"width and height must be >= 2, got {width}x{height}")
        self.render_mode = render_mode
        self.version = version
        self.width, self.height = int(width), int(height)
        self._camera = None
        self._client = -1
        self._connect()
        self._build_world()
        nact = len(self._action_joints)
        nobs = 8 + 2 * len(self._joints) + len(self._feet)
        high = np.ones(nact, dtype=np.float32)
        self.action_space = gym.spaces.Box(-high, high, dtype=np.float32)
        # pybullet_envs declares (-inf, inf); the values are clipped to ±5, so say so.
        bound = np.full(nobs, OBS_CLIP, dtype=np.float32)
        self.observation_space = gym.spaces.Box(-bound, bound, dtype=np.float32)
        self._saved_state = -1
        self._include_floor = False  # see the module docstring: false until the first reset
        self._reset_done = False

    # ------------------------------------------------------------------ world
    def _connect(self) -> None:
        mode = pb.GUI if self.render_mode == "human" else pb.DIRECT
        self._client = pb.connect(mode)
        if self._client < 0:
            raise RuntimeError("cannot connect to a PyBullet physics server")
        if mode == pb.GUI:
            pb.configureDebugVisualizer(pb.COV_ENABLE_GUI, 0, physicsClientId=self._client)

    def _configure_world(self) -> None:
        c = self._client
        pb.setGravity(0, 0, -GRAVITY, physicsClientId=c)
        pb.setDefaultContactERP(0.9, physicsClientId=c)
        pb.setPhysicsEngineParameter(
            fixedTimeStep=TIMESTEP * FRAME_SKIP,
            numSolverIterations=SOLVER_ITERATIONS,
            numSubSteps=FRAME_SKIP,
            physicsClientId=c,
        )

    def _build_world(self) -> None:
        c = self._client
        pb.resetSimulation(physicsClientId=c)
        pb.setPhysicsEngineParameter(deterministicOverlappingPairs=1, physicsClientId=c)
        self._configure_world()
        data = pybullet_data.getDataPath()
        (self._floor,) = pb.loadSDF(os.path.join(data, "plane_stadium.sdf"), physicsClientId=c)
        pb.changeDynamics(self._floor, -1, lateralFriction=0.8, restitution=0.5, physicsClientId=c)
        pb.changeVisualShape(self._floor, -1, rgbaColor=[1, 1, 1, 0.8], physicsClientId=c)
        bodies = pb.loadMJCF(
            os.path.join(data, "mjcf", self.robot.xml), flags=MJCF_FLAGS, physicsClientId=c
        )
        if len(bodies) != 1:
            raise RuntimeError(f"{self.robot.xml}: expected one multibody, got {len(bodies)}")
        self._body = body = bodies[0]
        njoints = pb.getNumJoints(body, physicsClientId=c)
        infos = [pb.getJointInfo(body, j, physicsClientId=c) for j in range(njoints)]
        pb.setJointMotorControlArray(
            body,
            list(range(njoints)),
            pb.POSITION_CONTROL,
            positionGains=[0.1] * njoints,
            velocityGains=[0.1] * njoints,
            forces=[0.0] * njoints,
            physicsClientId=c,
        )
        # Parts in the reference's order: the base (named after the torso) is inserted
        # beside the first link; a link named "torso" later takes the base's place.
        part_links: dict[str, int] = {}
        for j, info in enumerate(infos):
            name = info[12].decode("utf8")
            part_links[name] = j
            if j == 0 and "torso" not in part_links:
                part_links["torso"] = -1
        self._torso_link = part_links["torso"]
        self._part_links = [link for link in part_links.values() if link >= 0]
        self._nparts = len(part_links)  # base included when it is a part
        self._base_is_part = -1 in part_links.values()
        self._torso_in_links = int(self._torso_link >= 0)  # its velocity comes with the links
        if self._torso_link >= 0:
            self._torso_position = self._part_links.index(self._torso_link)

        joints = [
            (j, info)
            for j, info in enumerate(infos)
            if not info[1].decode("utf8").startswith(("ignore", "jointfix"))
        ]
        self._joint_names = [info[1].decode("utf8") for _, info in joints]
        self._joints = [j for j, _ in joints]
        lower = np.array([info[8] for _, info in joints])
        upper = np.array([info[9] for _, info in joints])
        self._mid = (0.5 * (lower + upper)).tolist()
        self._half = (0.5 * (upper - lower)).tolist()
        index = dict(zip(self._joint_names, self._joints, strict=True))
        coefs = dict(self.robot.power_coefs)
        if self.robot.motors:
            self._action_joints = [index[name] for name, _ in self.robot.motors]
            gains = [self.robot.power * power for _, power in self.robot.motors]
        else:
            self._action_joints = list(self._joints)
            gains = [
                self.robot.power * coefs.get(name, DEFAULT_POWER_COEF) for name in self._joint_names
            ]
        self._gain_list = [float(g) for g in gains]
        self._nact = len(gains)
        self._feet = [part_links[name] for name in self.robot.feet]
        self._foot_index = {link: i for i, link in enumerate(self._feet)}
        self._math = WalkerMath(
            self._mid,
            self._half,
            len(self._feet),
            self._nparts,
            WALK_TARGET_X,
            WALK_TARGET_Y,
            OBS_CLIP,
        )
        self._feet_contact = [0.0] * len(self._feet)

    # ------------------------------------------------------------------ state
    # Plain Python floats below: for vectors this short, list arithmetic costs a fraction of
    # numpy's per-call overhead, and a step is dominated by these few dozen operations.
    def _read_state(self) -> np.ndarray:
        """The observation; also sets the body position, orientation and joint data."""
        c, body = self._client, self._body
        states = pb.getJointStates(body, self._joints, physicsClientId=c)
        links = pb.getLinkStates(
            body, self._part_links, computeLinkVelocity=self._torso_in_links, physicsClientId=c
        )
        base_pos = None
        if self._base_is_part or self._torso_link == -1:
            base_pos, base_orn = pb.getBasePositionAndOrientation(body, physicsClientId=c)
        if self._torso_link == -1:
            torso_pos, torso_orn = base_pos, base_orn
            speed = pb.getBaseVelocity(body, physicsClientId=c)[0]
        else:
            state = links[self._torso_position]
            torso_pos, torso_orn, speed = state[0], state[1], state[6]
        if self._initial_z is None:
            self._initial_z = torso_pos[2]
        self._torso_xyz = torso_pos
        return self._math.observe(
            states,
            links,
            base_pos if self._base_is_part else None,
            torso_pos,
            torso_orn,
            speed,
            self._feet_contact,
            self._include_floor,
            self._initial_z,
        )

    def _potential(self) -> float:
        return -self._math.target_dist / DT

    def _update_feet_contact(self) -> None:
        contact = [0.0] * len(self._feet)
        points = pb.getContactPoints(self._body, self._floor, physicsClientId=self._client)
        index = self._foot_index
        for point in points:
            if point[4] == -1:
                i = index.get(point[3])
                if i is not None:
                    contact[i] = 1.0
        self._feet_contact = contact

    # ------------------------------------------------------------------ gymnasium API
    def reset(
        self, *, seed: int | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        super().reset(seed=seed)
        c, body = self._client, self._body
        if self._saved_state >= 0:
            pb.restoreState(self._saved_state, physicsClientId=c)
            if options and options.get("fresh"):
                # restoreState keeps some of the solver's state from the last steps; one
                # step of the restored world replaces it, then the world is restored again.
                pb.stepSimulation(physicsClientId=c)
                pb.restoreState(self._saved_state, physicsClientId=c)
            self._configure_world()
        r = self.robot.init_range
        rng = self.np_random
        positions = [[float(rng.uniform(low=-r, high=r))] for _ in self._joints]
        pb.resetJointStatesMultiDof(
            body,
            self._joints,
            targetValues=positions,
            targetVelocities=[[0.0]] * len(self._joints),
            physicsClientId=c,
        )
        n = len(self._joints)
        pb.setJointMotorControlArray(
            body,
            self._joints,
            pb.POSITION_CONTROL,
            targetPositions=[0.0] * n,
            targetVelocities=[0.0] * n,
            positionGains=[0.1] * n,
            velocityGains=[0.1] * n,
            forces=[0.0] * n,
            physicsClientId=c,
        )
        self._feet_contact = [0.0] * len(self._feet)
        self._initial_z = self.robot.fixed_initial_z
        obs = self._read_state()
        self._potential_value = self._potential()
        if self._saved_state < 0:
            self._include_floor = True
            self._saved_state = pb.saveState(physicsClientId=c)
        self._start_x = self._torso_xyz[0]
        self._reset_done = True
        if self.render_mode == "human":
            self._follow_camera()
        return obs, {"distance": 0.0, "progress": 0.0, "alive": 1.0}

    def step(self, action: np.ndarray) -> tuple[np.ndarray, float, bool, bool, dict[str, Any]]:
        if not self._reset_done:
            raise RuntimeError("step() before reset()")
        # The reference computes its costs from the float32 action, unclipped.
        arr = np.asarray(action, dtype=np.float32)
        if arr.shape != self.action_space.shape:
            raise ValueError(f"action must have shape {self.action_space.shape}, got {arr.shape}")
        a = arr.tolist()
        if not math.isfinite(sum(a)) and not all(map(math.isfinite, a)):  # one C loop first
            raise ValueError(f"action holds non-finite values: {a}")
        c = self._client
        torques = [
            g * (1.0 if x > 1.0 else -1.0 if x < -1.0 else x)
            for g, x in zip(self._gain_list, a, strict=True)
        ]
        if self.robot.float32_torques:
            torques = array("f", torques).tolist()
        pb.setJointMotorControlArray(
            self._body, self._action_joints, pb.TORQUE_CONTROL, forces=torques, physicsClientId=c
        )
        pb.stepSimulation(physicsClientId=c)
        obs = self._read_state()
        m = self._math
        alive = float(self.alive_bonus(float(obs[0]) + self._initial_z, m.pitch))
        old = self._potential_value
        self._potential_value = self._potential()
        progress = float(self._potential_value - old)
        self._update_feet_contact()
        electricity = self.robot.electricity_scale * m.electricity(
            a, ELECTRICITY_COST, STALL_TORQUE_COST
        )
        terms = StepTerms(
            alive=alive,
            progress=progress,
            electricity=electricity,
            joints_at_limit=m.joints_at_limit,
            joint_positions=m.joint_positions,
            angle_to_target=m.angle_to_target,
            action=a,
        )
        reward = self.reward_v5(terms) if self.version == "v5" else self.reward_v0(terms)
        terminated = self.is_terminated(terms) or not m.finite
        info = {
            "distance": float(self._torso_xyz[0] - self._start_x),
            "progress": progress,
            "alive": alive,
        }
        if self.render_mode == "human":
            self._follow_camera()
        return obs, float(reward), bool(terminated), False, info

    # ------------------------------------------------------------------ per robot
    def alive_bonus(self, z: float, pitch: float) -> float:
        raise NotImplementedError

    def reward_v0(self, t: StepTerms) -> float:
        """The standard reward: alive bonus + progress + electricity + joints at limit."""
        return t.alive + t.progress + t.electricity + JOINTS_AT_LIMIT_COST * t.joints_at_limit

    def reward_v5(self, t: StepTerms) -> float:
        raise NotImplementedError

    def is_terminated(self, t: StepTerms) -> bool:
        return t.alive < 0

    # ------------------------------------------------------------------ rendering
    def _follow_camera(self) -> None:
        x, y, _ = self._torso_xyz
        cam = pb.getDebugVisualizerCamera(physicsClientId=self._client)
        pb.resetDebugVisualizerCamera(
            cam[10], cam[8], cam[9], [x, y, 1.0], physicsClientId=self._client
        )

    def render(self) -> np.ndarray | None:
        """``rgb_array``: a ``height`` x ``width`` frame from a camera that follows the torso
        (see :mod:`xenvs.camera`)."""
        if self.render_mode != "rgb_array":
            return None
        if self._camera is None:
            self._camera = FollowCamera(self._client, self._floor, self.width, self.height)
        target = list(self._torso_xyz) if self._reset_done else [0.0, 0.0, 0.0]
        return self._camera.frame(target)

    def close(self) -> None:
        if self._client >= 0:
            pb.disconnect(physicsClientId=self._client)
            self._client = -1
