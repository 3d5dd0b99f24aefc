"""A camera that follows a PyBullet locomotor, fast enough for videos.

pybullet's software renderer (TinyRenderer) spends nearly all of a frame on the floor, a
textured 200 m plane that covers most pixels (at 640x480: about 120 ms a frame against
10 ms for the robot alone, on the development machine). This camera renders the robot
alone with TinyRenderer (the floor moved out of view for that call and put back, between
two simulation steps) and draws the floor itself: the same checkerboard (pybullet_data's
``checker_blue.png``, squares of 1 m, as TinyRenderer shades it) seen through the same
camera, computed per pixel from the camera's rays, and the robot's pixels (from the
segmentation mask) laid over it. The robot casts no shadow.

The camera looks at the torso from a fixed distance and angle, as pybullet_envs' camera
does (distance 3 m, yaw 0, pitch -30 degrees, field of view 60 degrees).
"""

from __future__ import annotations

import math

import numpy as np
import pybullet as pb

# TinyRenderer's colours of the floor (the texture's two colours times its shading of a
# horizontal surface) and of the background.
FLOOR_BLUE = np.array([162, 186, 224], dtype=np.uint8)
FLOOR_WHITE = np.array([239, 239, 239], dtype=np.uint8)
SKY = np.array([255, 255, 255], dtype=np.uint8)
SQUARE = 1.0  # metres: the texture repeats every 2 m with 2 x 2 squares
FAR = 100.0  # the floor plane ends at +-100 m, the camera's far plane is at 100 m


class FollowCamera:
    """Frames of ``width`` x ``height`` looking at a target point."""

    def __init__(
        self,
        client: int,
        floor: int,
        width: int = 640,
        height: int = 480,
        distance: float = 3.0,
        yaw: float = 0.0,
        pitch: float = -30.0,
        fov: float = 60.0,
    ) -> None:
        if width < 2 or height < 2:
            raise ValueError(f"frame size must be at least 2x2, got {width}x{height}")
        self.client, self.floor = client, floor
        self.width, self.height = int(width), int(height)
        self.distance, self.yaw, self.pitch, self.fov = distance, yaw, pitch, fov
        self.projection = pb.computeProjectionMatrixFOV(
            fov=fov, aspect=width / height, nearVal=0.1, farVal=FAR, physicsClientId=client
        )
        view = self._view([0.0, 0.0, 0.0])
        rotation = np.array(view, dtype=np.float64).reshape(4, 4).T[:3, :3]  # world -> camera
        # The ray of every pixel centre, in world coordinates (the camera looks along -z).
        half = math.tan(math.radians(fov) / 2.0)
        xs = ((np.arange(width) + 0.5) / width * 2.0 - 1.0) * half * width / height
        ys = (1.0 - (np.arange(height) + 0.5) / height * 2.0) * half
        cam = np.stack(np.broadcast_arrays(xs[None, :], ys[:, None], -1.0), axis=-1)
        rays = cam @ rotation  # rows of rotation are the camera axes in the world
        down = rays[..., 2] < -1e-9
        with np.errstate(divide="ignore", invalid="ignore"):
            # A ray from height z meets the floor at (x, y) + z * (kx, ky), at a distance of
            # z * reach from the camera (TinyRenderer stops at FAR).
            scale = np.where(down, -1.0 / rays[..., 2], 0.0)
        self._kx = np.ascontiguousarray(rays[..., 0] * scale, dtype=np.float32)
        self._ky = np.ascontiguousarray(rays[..., 1] * scale, dtype=np.float32)
        reach = np.linalg.norm(rays, axis=-1) * scale
        self._reach = np.ascontiguousarray(np.where(down, reach, np.inf), dtype=np.float32)
        self._offset = -rotation.T @ np.array(view, dtype=np.float64).reshape(4, 4).T[:3, 3]
        self._palette = np.stack([FLOOR_WHITE, FLOOR_BLUE, SKY])

    def _view(self, target) -> list[float]:
        return pb.computeViewMatrixFromYawPitchRoll(
            cameraTargetPosition=list(target),
            distance=self.distance,
            yaw=self.yaw,
            pitch=self.pitch,
            roll=0,
            upAxisIndex=2,
            physicsClientId=self.client,
        )

    def background(self, target) -> np.ndarray:
        """The floor and the sky as the camera looking at ``target`` sees them."""
        ex, ey, ez = (self._offset + np.asarray(target, dtype=np.float64)).tolist()
        f32 = np.float32
        cx = np.floor((f32(ex) + f32(ez) * self._kx) / f32(SQUARE)).astype(np.int32)
        cy = np.floor((f32(ey) + f32(ez) * self._ky) / f32(SQUARE)).astype(np.int32)
        index = (cx + cy) & 1  # 1: blue, 0: white
        index[self._reach * f32(ez) > f32(FAR)] = 2  # beyond the far plane: sky
        return self._palette[index]

    def frame(self, target) -> np.ndarray:
        """The robot over the floor, looking at ``target`` (the torso)."""
        c = self.client
        position, orientation = pb.getBasePositionAndOrientation(self.floor, physicsClientId=c)
        pb.resetBasePositionAndOrientation(
            self.floor, [0.0, 0.0, -10.0 * FAR], orientation, physicsClientId=c
        )
        try:
            _, _, rgb, _, segmentation = pb.getCameraImage(
                self.width,
                self.height,
                viewMatrix=self._view(target),
                projectionMatrix=self.projection,
                renderer=pb.ER_TINY_RENDERER,
                physicsClientId=c,
            )
        finally:
            pb.resetBasePositionAndOrientation(self.floor, position, orientation, physicsClientId=c)
        shape = (self.height, self.width)
        robot = np.asarray(segmentation, dtype=np.int32).reshape(shape) >= 0
        frame = self.background(target)
        frame[robot] = np.asarray(rgb, dtype=np.uint8).reshape(*shape, 4)[robot, :3]
        return frame
