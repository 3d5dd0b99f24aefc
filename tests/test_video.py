"""Videos of replays, headless: frames that are the replay's, the camera that follows the
robot, the study's videos from run folders, and the errors that come before any work."""

import csv
import os
import re
from pathlib import Path

import gymnasium as gym
import numpy as np
import pybullet as pb
import pytest

import xenvs  # noqa: F401  (registers the environments)
from evorobotpy2 import video
from evorobotpy2.config import load_config
from evorobotpy2.errors import InputError
from evorobotpy2.files import file_mode

REPLAY = Path(__file__).resolve().parent / "data" / "replay"


def replay_lines(stdout):
    return [x for x in stdout.splitlines() if x.startswith(("Trial ", "Average Fitness"))]


def assert_moving_frames(frames, size):
    assert frames and all(f.shape == (size[1], size[0], 3) for f in frames)
    first, middle, last = frames[0], frames[len(frames) // 2], frames[-1]
    assert np.abs(first.astype(int) - middle.astype(int)).mean() > 0.5
    assert np.abs(middle.astype(int) - last.astype(int)).mean() > 0.5
    assert first.std() > 5  # not a blank frame


@pytest.mark.video
@pytest.mark.slow
def test_video_of_an_evorobotpy2_genotype_is_its_replay(es, tmp_path):
    ini, genotype = REPLAY / "hopper_det.ini", REPLAY / "hopper_v5_bestgS1.npy"
    plain = es("-f", ini, "-t", genotype)
    out = tmp_path / "h.mp4"
    proc = es("-f", ini, "-t", genotype, "--video", out)  # no DISPLAY in the child
    assert proc.returncode == 0, proc.stderr
    assert replay_lines(proc.stdout) == replay_lines(plain.stdout)  # the same replay
    steps = int(re.search(r"Total Steps (\d+)", plain.stdout).group(1))
    frames = video.read_frames(str(out))
    assert len(frames) == steps  # one frame per step
    assert_moving_frames(frames, (640, 480))
    assert not list(tmp_path.glob(".h.mp4*"))  # no temporary file left


def test_the_camera_draws_the_floor_as_pybullet_does():
    env = gym.make("HopperBulletEnv-v5", render_mode="rgb_array", width=320, height=240)
    try:
        env.reset(seed=4)
        for _ in range(20):
            env.step(np.full(3, 0.3, np.float32))
        u = env.unwrapped
        frame = env.render()
        assert frame.shape == (240, 320, 3)
        cam = u._camera
        target = list(u._torso_xyz)
        ref = pb.getCameraImage(
            320,
            240,
            viewMatrix=cam._view(target),
            projectionMatrix=cam.projection,
            renderer=pb.ER_TINY_RENDERER,
            physicsClientId=u._client,
        )
        ref = np.reshape(np.asarray(ref[2], np.uint8), (240, 320, 4))[:, :, :3]
        close = np.abs(frame.astype(int) - ref.astype(int)).max(axis=-1) <= 3
        # The near half of the image (the far half aliases in both renderers).
        assert close[120:].mean() > 0.97
        assert close.mean() > 0.85
    finally:
        env.close()


@pytest.mark.video
@pytest.mark.parametrize(
    "env_id,size",
    [("BipedalWalkerHardcore-v5", (640, 426)), ("SlimeVolley-v0", (640, 266))],
)
def test_videos_of_other_environments_keep_their_aspect(write_ini, es, tmp_path, env_id, size):
    text = (
        f"[EXP]\nenvironment = {env_id}\n[ALGO]\nmaxmsteps = 0.0005\nsampleSize = 2\n"
        "[POLICY]\nnhiddens = 4\npepisodes = 1\nmaxsteps = 120\n"
    )
    ini = write_ini(text)
    assert es("-f", ini, "-s", 1, "-o", tmp_path / "run").returncode == 0
    out = tmp_path / "v.mp4"
    proc = es("-t", tmp_path / "run" / "bestgS1.npy", "--video", out)
    assert proc.returncode == 0, proc.stderr
    steps = int(re.search(r"Total Steps (\d+)", proc.stdout).group(1))
    frames = video.read_frames(str(out))
    assert len(frames) == steps
    assert frames[0].shape == (size[1], size[0], 3)
    assert_moving_frames(frames, size)


@pytest.mark.slow
@pytest.mark.video
@pytest.mark.rl
def test_video_of_an_rl_model_and_a_gif(ppo_run, es, tmp_path):
    run, ini, _ = ppo_run
    gif = tmp_path / "cartpole.gif"
    proc = es("-t", run / "bestgS1.zip", "--video", gif, "--video-size", "300x200")
    assert proc.returncode == 0, proc.stderr
    steps = int(re.search(r"Total Steps (\d+)", proc.stdout).group(1))
    frames = video.read_frames(str(gif))
    assert len(frames) == steps and gif.read_bytes()[:6] in (b"GIF87a", b"GIF89a")
    assert frames[0].shape[1] <= 300 and frames[0].shape[0] <= 200
    assert_moving_frames(frames, (frames[0].shape[1], frames[0].shape[0]))


@pytest.mark.video
def test_bad_video_requests_fail_before_the_replay(es, tmp_path):
    ini, genotype = REPLAY / "hopper_det.ini", REPLAY / "hopper_v5_bestgS1.npy"
    (tmp_path / "plain").write_text("a file")
    for target, fragment in (
        (tmp_path / "out.avi", "unknown extension .avi; valid: .mp4, .gif"),
        (tmp_path / "plain" / "x.mp4", "cannot create"),
    ):
        proc = es("-f", ini, "-t", genotype, "--video", target)
        assert proc.returncode == 2, proc.stderr
        assert fragment in proc.stderr and "Trial" not in proc.stdout
    proc = es("-f", ini, "-t", genotype, "--video", tmp_path / "a.mp4", "--video-size", "big")
    assert proc.returncode == 2 and "expected WIDTHxHEIGHT" in proc.stderr
    training = es("-f", ini, "--video", tmp_path / "a.mp4")
    assert training.returncode == 2 and "apply to a replay" in training.stderr


def test_an_environment_without_frames_is_bad_input(write_ini, tmp_path):
    class Blind(gym.Env):
        metadata = {"render_modes": []}
        observation_space = gym.spaces.Box(-1, 1, (2,), np.float32)
        action_space = gym.spaces.Box(-1, 1, (1,), np.float32)

    gym.register("BlindForVideoTest-v0", entry_point=lambda **_: Blind())
    try:
        config = load_config(write_ini("[EXP]\nenvironment = BlindForVideoTest-v0\n"))
        with pytest.raises(InputError, match="cannot render frames for a video"):
            video.check_renders(config)
    finally:
        del gym.registry["BlindForVideoTest-v0"]


@pytest.mark.video
@pytest.mark.slow
def test_study_videos_pick_the_median_replication_and_make_a_montage(
    two_conditions, run_bin, tmp_path
):
    folders = [two_conditions / "sym", two_conditions / "std"]
    out = tmp_path / "videos"
    proc = run_bin(
        "video.py",
        *folders,
        "-o",
        out,
        "--metric",
        "fitness",
        "--montage",
        "--video-size",
        "320x240",
    )
    assert proc.returncode == 0, proc.stderr
    seed, _, value = video.typical_agent(str(folders[0]), "fitness")
    rows = list(csv.DictReader((folders[0] / "posteval_e5.csv").open()))
    means = sorted(
        np.mean([float(r["fitness"]) for r in rows if int(r["seed"]) == s]) for s in (1, 2, 3)
    )
    assert value == pytest.approx(means[1])  # the median of three
    single = out / f"sym_median-fitness-S{seed}.mp4"
    both = out / "sym_vs_std.mp4"
    assert single.exists() and both.exists()
    a, b = video.read_frames(str(single)), video.read_frames(str(both))
    assert b[0].shape[1] > a[0].shape[1]  # side by side
    assert len(b) >= len(a)


@pytest.mark.video
def test_a_montages_captions_never_cover_its_panels_overlays(tmp_path):
    """Two panels, each with the replay overlay at its top left, side by side: each title
    sits in a band above its panel, and each panel is its own frame, untouched."""
    size = (160, 120)
    panels = []
    for k, (title, colour) in enumerate((("standard", 90), ("super-symmetric", 160))):
        path = str(tmp_path / f"panel{k}.mp4")
        frame = np.full((size[1], size[0], 3), colour, dtype=np.uint8)
        frame = video.overlay(frame, "episode 1  step 10  reward 0.0")
        with video.VideoFile(path, 10) as out:
            for _ in range(3):
                out.add(frame)
        panels.append((path, title, frame))
    both = str(tmp_path / "both.mp4")
    video.montage([p for p, _, _ in panels], [t for _, t, _ in panels], both, 10)
    assert os.stat(both).st_mode & 0o777 == file_mode()  # not mkstemp's private 0600
    (first, *_) = video.read_frames(both)
    band = first.shape[0] - size[1]
    assert band > 0 and band % 2 == 0 and first.shape[1] == 2 * size[0]
    for k, (_, title, frame) in enumerate(panels):
        cell = first[:, k * size[0] : (k + 1) * size[0]].astype(int)
        # The panel below the band is the panel's frame (up to the codec's rounding) ...
        assert np.abs(cell[band:] - frame.astype(int)).mean() < 4
        # ... and the band holds the title: light pixels of text on black, nowhere else.
        caption = cell[:band]
        assert (caption > 200).any() and np.median(caption) < 30
        expected = video.caption(frame, title)[:band].astype(int)
        assert np.abs(caption - expected).mean() < 8


@pytest.mark.video
def test_the_typical_agent_by_the_survival_readings_units(two_conditions):
    """``--metric survival``: the median of score + 0.01 per step (Slime Volley's
    survival reading), from the same post-evaluation rows."""
    from evorobotpy2 import analysis

    folder = two_conditions / "sym"
    analysis.postevaluate([folder], str(folder / "posteval_e5.csv"), 5, ["sym"])
    seed, _, value = video.typical_agent(str(folder), "survival")
    rows = list(csv.DictReader((folder / "posteval_e5.csv").open()))
    units = {
        s: np.mean(
            [float(r["fitness"]) + 0.01 * float(r["steps"]) for r in rows if r["seed"] == str(s)]
        )
        for s in (1, 2, 3)
    }
    assert value == pytest.approx(sorted(units.values())[1]) and units[seed] == value


@pytest.mark.video
def test_a_video_with_d_has_the_networks_panel_beside_the_world(cartpole_run, es, tmp_path):
    """es.py -t FILE -d --video: each frame is the world with a panel of that step's
    activations at its right (wider than the world alone, the world's part the same
    frame as without -d), and the CSV is written beside."""
    run, _, _ = cartpole_run
    args = ("-t", run / "bestgS1.npy", "--set", "pepisodes=1", "--video-size", "320x240")
    plain = es(*args, "--video", tmp_path / "plain.mp4")
    shown = es(*args, "-d", "--video", tmp_path / "d.mp4", "-o", tmp_path)
    assert plain.returncode == 0 and shown.returncode == 0, shown.stderr
    world, both = (
        video.read_frames(str(tmp_path / "plain.mp4")),
        video.read_frames(str(tmp_path / "d.mp4")),
    )
    assert len(world) == len(both)
    height, width = world[0].shape[:2]
    assert both[0].shape == (height, width + 2 * (height // 3), 3)
    middle = len(both) // 2
    assert np.abs(both[middle][:, :width].astype(int) - world[middle].astype(int)).mean() < 3
    panels = [f[:, width:] for f in both]
    assert np.abs(panels[0].astype(int) - panels[middle].astype(int)).mean() > 0.1  # it moves
    assert (tmp_path / "bestgS1_neurons.csv").exists()
