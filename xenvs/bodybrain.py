"""``envBodybrainCustom``: evorobotpy2's body-and-brain walker (its ``bin/envBodybrainCustom.py``,
a chain of boxes in Box2D derived from gym's BipedalWalker; read for the facts, written here
from them). Its body is evolved with its network: the genotype carries the body parameters.

- **Body**: a torso and ten segments, boxes of 24 × 6 units (0.8 × 0.2 m) of density 5, a
  chain joined end to end by ten motorised revolute joints, dropped from 0.6 m above the
  ground at x = 9.33 m. The boxes collide with the ground only.
- **Body parameters** (:attr:`BODY_PARAMETERS` = 64, set with :meth:`set_body`, applied at
  the next reset; zeros until then): 22 sizes (the torso's width and height, then each
  segment's), each scaling its side by ``1 + 0.9 tanh(p)``; 20 joint limits (two per joint,
  ``clip(p, −1, 1) · π/2``, swapped when the lower exceeds the upper); 11 angles (the
  torso's, then each segment's: ``clip(p, −1, 1) · 3π/4``, wrapped into [−π, π]); 11
  densities (``5 + 0.8 tanh(p)``; the torso and the first segment read the same one and
  the last is never read: evorobotpy2's indexing, kept so that its genotypes build the same
  bodies). With zeros, evorobotpy2's starting body, every angle and
  joint range is 0: a horizontal chain whose joints are locked until evolution opens them.
- **Observation** (``Box(35,)``, float32): the torso's angle, angular velocity · 2/50,
  horizontal and vertical velocities · 0.3 · (50, 20)/50, its ground contact (once touched,
  it stays 1: evorobotpy2's contact listener never cleared it); each joint's angle and
  speed / 5; each segment's ground contact.
- **Action** (``Box(−1, 1, (10,))``, float32): per joint, a motor speed of 5 · sign(a) rad/s
  with a torque of up to 90 · min(|a|, 1).
- **Reward**: the change of ``130 · x / 30 − 5 · |torso angle|`` (x the torso's position),
  −100 on the step that ends the episode by going back past x = 0 (9.3 m behind the start).
- **Episode end**: ``terminated`` at x < 0 or past the end of the terrain (x > 88.7 m);
  truncated after 1,600 steps (gymnasium's ``TimeLimit``; evorobotpy2's ini caps episodes
  with ``maxsteps``, 400 in its ``bodybrain.ini``). A physics step is 1/50 s (180 velocity
  and 60 position iterations); the reset itself takes one, with the motors off, and
  returns its observation (as evorobotpy2 did).
- **Terrain**: 200 points 0.47 m apart, flat for the first 40, then gently uneven grass
  (a smoothed random walk of steepness 2, flat steps every 5-9 points), from the
  environment's ``np_random`` (``reset(seed=)``); every reset builds a new Box2D world, so
  that an episode does not depend on the ones before it (evorobotpy2 reused one). Its draws
  are evorobotpy2's, on gymnasium's generator instead of the old gym's RandomState (so a
  seed gives another terrain than there); its decorative clouds are not drawn.
- ``info["distance"]``: the torso's x minus its start.

Versions: evorobotpy2's one id.
"""

from __future__ import annotations

import math

import gymnasium as gym
import numpy as np

FPS, SCALE = 50, 30.0
MOTORS_TORQUE = 90.0
VIEWPORT_W, VIEWPORT_H = 1500, 600
TERRAIN_STEP = 14 / SCALE
TERRAIN_LENGTH = 200
TERRAIN_HEIGHT = VIEWPORT_H / SCALE / 4
TERRAIN_GRASS = 10
TERRAIN_STARTPAD = 40
TERRAIN_STEEPNESS = 2.0
FRICTION = 2.5
STEPS_LIMIT = 1600
MOD_RATE = 0.9  # the sizes vary by up to ±90 %

SEGMENTS = 10
SEG_SPEED, SEG_WIDTH, SEG_HEIGHT, SEG_DENSITY = 5.0, 24.0, 6.0, 5.0
JOINT_RANGE = math.pi / 2
INIT_HEIGHT_FACTOR = 3.0
BASE_ANGLE = 3.0 * math.pi / 4.0

N_SIZES = 2 + 2 * SEGMENTS
N_RANGES = 2 * SEGMENTS
N_ANGLES = 1 + SEGMENTS
N_DENSITIES = 1 + SEGMENTS
BODY_PARAMETERS = N_SIZES + N_RANGES + N_ANGLES + N_DENSITIES
OBSERVATIONS = 5 + 2 * SEGMENTS + SEGMENTS


def wrap_angle(a: float) -> float:
    """Into [−π, π] (one turn at most, as evorobotpy2)."""
    if a > math.pi:
        a -= 2.0 * math.pi
    if a < -math.pi:
        a += 2.0 * math.pi
    return a


class BodyParameters:
    """The 64 evolved body parameters read as sizes, joint limits, angles and densities."""

    def __init__(self, params: np.ndarray) -> None:
        self.p = np.asarray(params, dtype=np.float64)

    def size(self, k: int, base: float) -> float:
        return base * (1.0 + math.tanh(self.p[k]) * MOD_RATE)

    def bounded(self, k: int, base: float) -> float:
        return float(np.clip(self.p[k], -1.0, 1.0)) * base

    def joint_limits(self, joint: int) -> tuple[float, float]:
        k = N_SIZES + 2 * joint
        lo, hi = self.bounded(k, JOINT_RANGE), self.bounded(k + 1, JOINT_RANGE)
        return (lo, hi) if lo <= hi else (hi, lo)

    def angle(self, part: int) -> float:  # part 0: the torso
        return wrap_angle(self.bounded(N_SIZES + N_RANGES + part, BASE_ANGLE))

    def density(self, part: int) -> float:
        # evorobotpy2's indexing: the torso and the first segment read the same parameter,
        # the last is never read (kept, so that its genotypes build the same bodies)
        k = N_SIZES + N_RANGES + N_ANGLES + max(part - 1, 0)
        return SEG_DENSITY + 0.8 * math.tanh(self.p[k])


class BodybrainEnv(gym.Env):
    """evorobotpy2's body-and-brain walker (the module docstring is its specification)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": FPS}
    BODY_PARAMETERS = BODY_PARAMETERS

    def __init__(self, render_mode: str | None = None, width: int = 750, height: int = 300):
        import Box2D  # noqa: F401  (gymnasium[box2d]: a clear ImportError here, not mid-run)

        high = np.full(OBSERVATIONS, np.inf, dtype=np.float32)
        self.observation_space = gym.spaces.Box(-high, high, dtype=np.float32)
        self.action_space = gym.spaces.Box(-1.0, 1.0, (SEGMENTS,), np.float32)
        self.render_mode, self.width, self.height = render_mode, width, height
        self.body_params = np.zeros(BODY_PARAMETERS)
        self.world = None

    # ------------------------------------------------------------------ the body
    def set_body(self, params: np.ndarray) -> None:
        """The body parameters of the next episodes (see the module docstring)."""
        params = np.asarray(params, dtype=np.float64).ravel()
        if params.size != BODY_PARAMETERS:
            raise ValueError(f"{params.size} body parameters; the walker has {BODY_PARAMETERS}")
        self.body_params = params.copy()

    def _terrain(self) -> tuple[list[float], list[float]]:
        xs, ys = [], []
        velocity, y, counter, oneshot = 0.0, TERRAIN_HEIGHT, TERRAIN_STARTPAD, False
        for i in range(TERRAIN_LENGTH):
            xs.append(i * TERRAIN_STEP)
            if not oneshot:
                velocity = 0.8 * velocity + 0.01 * np.sign(TERRAIN_HEIGHT - y)
                if i > TERRAIN_STARTPAD:
                    velocity += self.np_random.uniform(-1, 1) / SCALE * TERRAIN_STEEPNESS
                y += velocity
            oneshot = False
            ys.append(y)
            counter -= 1
            if counter == 0:
                counter = int(self.np_random.integers(TERRAIN_GRASS // 2, TERRAIN_GRASS))
                oneshot = True
        return xs, ys

    def _build(self) -> None:
        from Box2D import b2
        from Box2D.b2 import contactListener, edgeShape, fixtureDef, polygonShape, revoluteJointDef

        env = self

        class Contacts(contactListener):
            def BeginContact(self, contact):  # noqa: N802 (Box2D's name)
                bodies = (contact.fixtureA.body, contact.fixtureB.body)
                for body in [env.torso, *env.segs]:
                    if body in bodies:
                        body.userData["contact"] = True

            def EndContact(self, contact):  # noqa: N802
                bodies = (contact.fixtureA.body, contact.fixtureB.body)
                for body in env.segs:  # not the torso's (evorobotpy2's listener)
                    if body in bodies:
                        body.userData["contact"] = False

        self.world = b2.world()
        self.terrain_x, self.terrain_y = self._terrain()
        for i in range(TERRAIN_LENGTH - 1):
            edge = (
                (self.terrain_x[i], self.terrain_y[i]),
                (self.terrain_x[i + 1], self.terrain_y[i + 1]),
            )
            self.world.CreateStaticBody(
                fixtures=fixtureDef(
                    shape=edgeShape(vertices=edge), friction=FRICTION, categoryBits=0x0001
                )
            )
        body = BodyParameters(self.body_params)
        seg_w, seg_h = SEG_WIDTH / SCALE, SEG_HEIGHT / SCALE
        init_x = TERRAIN_STEP * TERRAIN_STARTPAD / 2
        init_y = TERRAIN_HEIGHT + INIT_HEIGHT_FACTOR * seg_h

        def box(x, y, angle, w, h, density):
            return self.world.CreateDynamicBody(
                position=(x, y),
                angle=angle,
                fixtures=fixtureDef(
                    shape=polygonShape(box=(w / 2, h / 2)),
                    density=density,
                    restitution=0.0,
                    categoryBits=0x0020,
                    maskBits=0x001,
                ),
                userData={"contact": False, "size": (w, h)},
            )

        width, height, angle = body.size(0, seg_w), body.size(1, seg_h), body.angle(0)
        self.torso = box(init_x, init_y, angle, width, height, body.density(0))
        self.start_x = float(self.torso.position[0])
        self.segs, self.joints = [], []
        # the free end of the previous part: each segment hangs from it along its own angle
        x = init_x - width / 2 * math.cos(angle)
        y = init_y - width / 2 * math.sin(angle)
        previous, previous_width = self.torso, width
        for i in range(SEGMENTS):
            w, h = body.size(2 + 2 * i, seg_w), body.size(3 + 2 * i, seg_h)
            a = body.angle(1 + i)
            lower, upper = body.joint_limits(i)
            seg = box(
                x - w / 2 * math.cos(a), y - w / 2 * math.sin(a), a, w, h, body.density(1 + i)
            )
            self.joints.append(
                self.world.CreateJoint(
                    revoluteJointDef(
                        bodyA=previous,
                        bodyB=seg,
                        localAnchorA=(-previous_width / 2, 0),
                        localAnchorB=(w / 2, 0),
                        enableMotor=True,
                        enableLimit=True,
                        maxMotorTorque=MOTORS_TORQUE,
                        motorSpeed=float(i),
                        lowerAngle=lower,
                        upperAngle=upper,
                    )
                )
            )
            self.segs.append(seg)
            previous, previous_width = seg, w
            x -= w * math.cos(a)
            y -= w * math.sin(a)
        self.contacts = Contacts()  # kept: Box2D holds only a weak reference
        self.world.contactListener = self.contacts

    # ------------------------------------------------------------------ gymnasium
    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        self.world = None  # a fresh world: no state carried over from earlier episodes
        self._build()
        self.prev_shaping = None
        obs, _, _, _, info = self._advance(np.zeros(SEGMENTS))
        return obs, info

    def step(self, action):
        return self._advance(np.asarray(action, dtype=np.float64).reshape(SEGMENTS))

    def _advance(self, action: np.ndarray):
        for joint, a in zip(self.joints, action, strict=True):
            joint.motorSpeed = float(SEG_SPEED * np.sign(a))
            joint.maxMotorTorque = float(MOTORS_TORQUE * np.clip(abs(a), 0, 1))
        self.world.Step(1.0 / FPS, 6 * 30, 2 * 30)
        torso = self.torso
        pos, vel = torso.position, torso.linearVelocity
        state = [
            torso.angle,
            2.0 * torso.angularVelocity / FPS,
            0.3 * vel.x * (VIEWPORT_W / SCALE) / FPS,
            0.3 * vel.y * (VIEWPORT_H / SCALE) / FPS,
            1.0 if torso.userData["contact"] else 0.0,
        ]
        for joint in self.joints:
            state += [joint.angle, joint.speed / SEG_SPEED]
        state += [1.0 if seg.userData["contact"] else 0.0 for seg in self.segs]
        shaping = 130 * pos[0] / SCALE - 5.0 * abs(state[0])
        reward = 0.0 if self.prev_shaping is None else shaping - self.prev_shaping
        self.prev_shaping = shaping
        terminated = False
        if pos[0] < 0:
            reward, terminated = -100.0, True
        if pos[0] > (TERRAIN_LENGTH - TERRAIN_GRASS) * TERRAIN_STEP:
            terminated = True
        info = {"distance": float(pos[0]) - self.start_x}
        return np.array(state, dtype=np.float32), float(reward), terminated, False, info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        from PIL import Image, ImageDraw

        scale = self.width / (VIEWPORT_W / SCALE / 2)  # half evorobotpy2's 50 m view
        left = float(self.torso.position[0]) - 0.3 * self.width / scale
        bottom = TERRAIN_HEIGHT - 3.0

        def px(x, y):
            return (x - left) * scale, self.height - (y - bottom) * scale

        image = Image.new("RGB", (self.width, self.height), (230, 230, 255))
        draw = ImageDraw.Draw(image)
        ground = [px(x, y) for x, y in zip(self.terrain_x, self.terrain_y, strict=True)]
        draw.polygon(
            [*ground, (ground[-1][0], self.height), (ground[0][0], self.height)],
            fill=(102, 153, 77),
        )
        for k, body in enumerate([self.torso, *self.segs]):
            for fixture in body.fixtures:
                points = [px(*(body.transform * v)) for v in fixture.shape.vertices]
                red = k > 0 and (k - 1) % 2 == 0  # evorobotpy2's colours: every other segment
                color = (255, 26, 51) if red else (128, 102, 230)
                draw.polygon(points, fill=color, outline=(60, 60, 90))
        return np.asarray(image)

    def close(self) -> None:
        self.world = None
