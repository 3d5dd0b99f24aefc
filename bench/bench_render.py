"""Rendering speed for videos: frames/s of each environment's rgb_array frames, the
locomotors' camera (xenvs/camera.py) against pybullet's TinyRenderer drawing the whole
scene, and a whole `es.py --video` of evorobotpy2's Hopper genotype against the same replay
without video.

    python bench/bench_render.py [FRAMES]      (default 200)

Run it on an idle machine; it prints ratios measured side by side.
"""

import os
import re
import subprocess
import sys
import tempfile
import time

import gymnasium as gym
import pybullet as pb

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, ROOT)

import xenvs  # noqa: E402,F401
from evorobotpy2.envs import render_size_kwargs  # noqa: E402

SIZE = (640, 480)
ENVS = [
    "HopperBulletEnv-v5",
    "Walker2DBulletEnv-v5",
    "HalfCheetahBulletEnv-v5",
    "AntBulletEnv-v5",
    "HumanoidBulletEnv-v5",
    "BipedalWalkerHardcore-v5",
    "SlimeVolley-v0",
    "CartPole-v1",
]


def frames_per_second(env_id, frames):
    env = gym.make(env_id, render_mode="rgb_array", **render_size_kwargs(env_id, *SIZE))
    env.reset(seed=1)
    env.action_space.seed(0)
    spent = 0.0
    for _ in range(frames):
        _, _, term, trunc, _ = env.step(env.action_space.sample())
        if term or trunc:
            env.reset()
        t = time.perf_counter()
        frame = env.render()
        spent += time.perf_counter() - t
    env.close()
    return frames / spent, frame.shape


def tinyrenderer_whole_scene(frames):
    env = gym.make("HopperBulletEnv-v5", render_mode="rgb_array", width=SIZE[0], height=SIZE[1])
    env.reset(seed=1)
    env.render()
    u = env.unwrapped
    cam = u._camera
    t = time.perf_counter()
    for _ in range(frames):
        pb.getCameraImage(
            SIZE[0],
            SIZE[1],
            viewMatrix=cam._view(list(u._torso_xyz)),
            projectionMatrix=cam.projection,
            renderer=pb.ER_TINY_RENDERER,
            physicsClientId=u._client,
        )
    env.close()
    return frames / (time.perf_counter() - t)


def whole_video():
    data = os.path.join(ROOT, "tests", "data", "replay")
    args = [
        sys.executable,
        os.path.join(ROOT, "bin", "es.py"),
        "-f",
        os.path.join(data, "hopper_det.ini"),
        "-t",
        os.path.join(data, "hopper_v5_bestgS1.npy"),
    ]
    t = time.perf_counter()
    plain = subprocess.run(args, capture_output=True, text=True, check=True)
    plain_seconds = time.perf_counter() - t
    with tempfile.TemporaryDirectory() as tmp:
        t = time.perf_counter()
        subprocess.run(
            args + ["--video", os.path.join(tmp, "h.mp4")],
            capture_output=True,
            text=True,
            check=True,
        )
        video_seconds = time.perf_counter() - t
    steps = int(re.search(r"Total Steps (\d+)", plain.stdout).group(1))
    return steps, plain_seconds, video_seconds


def main():
    frames = int(sys.argv[1]) if len(sys.argv) > 1 else 200
    print(f"rgb_array frames/s at up to {SIZE[0]}x{SIZE[1]} ({frames} frames each):")
    for env_id in ENVS:
        fps, shape = frames_per_second(env_id, frames)
        print(f"  {env_id:28s} {fps:7.1f} frames/s  ({shape[1]}x{shape[0]})")
    ours, _ = frames_per_second("HopperBulletEnv-v5", frames)
    whole = tinyrenderer_whole_scene(max(10, frames // 5))
    print(
        f"Hopper camera {ours:.1f} frames/s vs TinyRenderer drawing the floor {whole:.1f}: "
        f"{ours / whole:.1f}x faster"
    )
    steps, plain, video = whole_video()
    print(
        f"es.py --video of evorobotpy2's Hopper genotype: {steps} steps (= frames) in "
        f"{video:.1f} s (replay alone {plain:.1f} s); a 1000-step video: "
        f"{video / steps * 1000:.1f} s (target < 60 s)"
    )


if __name__ == "__main__":
    main()
