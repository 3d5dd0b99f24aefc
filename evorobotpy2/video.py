"""Videos of behaviour, headless: a replay's frames written as an H.264 MP4 or a GIF.

A video is a replay (:func:`evorobotpy2.replaying.replay`, the same episodes, seeds and printed
lines) whose environment renders ``rgb_array`` frames: one frame after every step (so a
video has as many frames as the replay has steps), at the environment's ``render_fps``,
with a small overlay (episode, step, reward so far). Frames are ``--video-size`` (640 x 480
by default) where the environment renders at a given size (the PyBullet locomotors, whose
camera follows the robot); other environments' frames keep their aspect ratio and are
scaled to fit that size. Files are written to a temporary name beside the target and
renamed at the end: an interrupted video leaves nothing half-written. imageio and
imageio-ffmpeg (whose wheel carries the ffmpeg binary) come with the ``video`` extra.
"""

from __future__ import annotations

import os
import re
import tempfile
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .envs import render_modes, render_size_kwargs
from .errors import InputError
from .files import file_mode

FORMATS = {".mp4": "H.264 MP4", ".gif": "GIF"}
DEFAULT_SIZE = (640, 480)
DEFAULT_FPS = 30


def import_imageio():
    try:
        import imageio.v2 as imageio
    except ImportError as exc:
        raise InputError(
            f"videos need imageio and imageio-ffmpeg, the video extra: "
            f"pip install -e '.[video]' ({exc})"
        ) from exc
    return imageio


def parse_size(text: str) -> tuple[int, int]:
    """'640x480' -> (640, 480)."""
    try:
        width, height = (int(x) for x in text.lower().split("x"))
    except ValueError as exc:
        raise InputError(f"--video-size {text}: expected WIDTHxHEIGHT, e.g. 640x480") from exc
    if not (16 <= width <= 4096 and 16 <= height <= 4096):
        raise InputError(f"--video-size {text}: each side between 16 and 4096 pixels")
    return width, height


def check_target(path: str) -> str:
    """Refuse, before any work, a video path with an unknown extension or in a folder that
    cannot be created or written."""
    suffix = os.path.splitext(path)[1].lower()
    if suffix not in FORMATS:
        raise InputError(
            f"--video {path}: unknown extension {suffix or '(none)'}; "
            f"valid: {', '.join(FORMATS)} ({', '.join(FORMATS.values())})"
        )
    folder = os.path.dirname(os.path.abspath(path))
    try:
        os.makedirs(folder, exist_ok=True)
    except OSError as exc:
        raise InputError(f"--video {path}: cannot create {folder} ({exc.strerror})") from exc
    if not os.access(folder, os.W_OK | os.X_OK):
        raise InputError(f"--video {path}: {folder} is not writable")
    if os.path.isdir(path):
        raise InputError(f"--video {path}: is a folder")
    import_imageio()
    return path


def check_renders(config: Any) -> None:
    """An environment that cannot render frames headless is bad input."""
    env_id = config.exp.environment
    modes = render_modes(env_id)
    if "rgb_array" not in modes:
        raise InputError(
            f"{config.path} [EXP] environment = {env_id}: cannot render frames for a video "
            f"(its render modes: {', '.join(modes) or 'none'}; rgb_array is needed)"
        )


def fit(frame: np.ndarray, size: tuple[int, int]) -> np.ndarray:
    """``frame`` scaled to fit ``size`` with its aspect ratio, to even sides (H.264's)."""
    from PIL import Image

    h, w = frame.shape[:2]
    scale = min(size[0] / w, size[1] / h)
    new = (max(2, int(w * scale) // 2 * 2), max(2, int(h * scale) // 2 * 2))
    if new == (w, h):
        return frame
    resample = Image.NEAREST if scale >= 2 else Image.BILINEAR
    return np.asarray(Image.fromarray(frame).resize(new, resample))


def _font(height: int):
    """The overlay's font for frames ``height`` pixels high."""
    from PIL import ImageFont

    try:
        return ImageFont.load_default(size=max(10, height // 28))
    except TypeError:  # Pillow without FreeType
        return ImageFont.load_default()


def overlay(frame: np.ndarray, text: str) -> np.ndarray:
    """``text`` in a dark box at the top left of ``frame``."""
    from PIL import Image, ImageDraw

    image = Image.fromarray(frame)
    draw = ImageDraw.Draw(image)
    font = _font(frame.shape[0])
    box = draw.textbbox((6, 4), text, font=font)
    draw.rectangle((box[0] - 4, box[1] - 3, box[2] + 4, box[3] + 3), fill=(0, 0, 0))
    draw.text((6, 4), text, fill=(255, 255, 255), font=font)
    return np.asarray(image)


def caption(frame: np.ndarray, title: str) -> np.ndarray:
    """``frame`` under a band of its own holding ``title``: a side-by-side video's caption
    never covers what its panels draw (their overlay is at their top left)."""
    from PIL import Image, ImageDraw

    font = _font(frame.shape[0])
    probe = ImageDraw.Draw(Image.new("RGB", (1, 1)))
    # The band's height from the font, not the title: every panel's band is as high.
    top, bottom = probe.textbbox((0, 0), "Ag|jy", font=font)[1::2]
    band_height = bottom + 2 * 4 + (bottom - top) // 4
    band_height += band_height % 2  # H.264 frames have even sides
    band = Image.new("RGB", (frame.shape[1], band_height), (0, 0, 0))
    ImageDraw.Draw(band).text((6, 4), title, fill=(255, 255, 255), font=font)
    return np.concatenate([np.asarray(band), frame[..., :3]], axis=0)


class VideoFile:
    """Frames appended to a temporary file beside ``path``, renamed to ``path`` by
    ``close()``; ``discard()`` (or an exception in a ``with`` block) removes it."""

    def __init__(self, path: str, fps: float) -> None:
        imageio = import_imageio()
        self.path = path
        self.frames = 0
        self.size: tuple[int, int] | None = None
        suffix = os.path.splitext(path)[1].lower()
        folder = os.path.dirname(os.path.abspath(path))
        fd, self._tmp = tempfile.mkstemp(
            prefix="." + os.path.basename(path) + ".", suffix=suffix, dir=folder
        )
        os.close(fd)
        if suffix == ".gif":
            self._writer = imageio.get_writer(self._tmp, format="GIF", duration=1000.0 / fps)
        else:
            self._writer = imageio.get_writer(
                self._tmp,
                format="FFMPEG",
                fps=fps,
                codec="libx264",
                pixelformat="yuv420p",
                macro_block_size=2,
                quality=7,
                ffmpeg_log_level="error",
            )

    def add(self, frame: np.ndarray) -> None:
        frame = np.ascontiguousarray(frame[..., :3], dtype=np.uint8)
        size = (frame.shape[1], frame.shape[0])
        if self.size is None:
            self.size = size
        elif size != self.size:  # an environment whose frame size changed: keep the first
            from PIL import Image

            frame = np.asarray(Image.fromarray(frame).resize(self.size))
        self._writer.append_data(frame)
        self.frames += 1

    def close(self) -> None:
        self._writer.close()
        if self.frames == 0:
            self.discard()
            raise InputError(f"{self.path}: no frames to write")
        os.chmod(self._tmp, file_mode())  # a plain file's mode, not mkstemp's private 0600
        os.replace(self._tmp, self.path)

    def discard(self) -> None:
        try:
            self._writer.close()
        except Exception:  # the writer is being abandoned: its own error does not matter
            pass
        if os.path.exists(self._tmp):
            os.unlink(self._tmp)

    def __enter__(self) -> VideoFile:
        return self

    def __exit__(self, kind, *_: object) -> None:
        if kind is None:
            self.close()
        else:
            self.discard()


class FrameRecorder:
    """A rollout hook (``on_step``) that writes a frame after every step; once given a
    :class:`~evorobotpy2.neurons.NeuronRecorder` (:meth:`watch`), each frame has the
    network's activations of that step in a panel at its right."""

    def __init__(self, video: VideoFile, size: tuple[int, int], labels: bool = True) -> None:
        self.video, self.size, self.labels = video, size, labels
        self.episode = -1
        self.neurons: Any = None

    def watch(self, neurons: Any) -> None:
        self.neurons = neurons

    def __call__(self, env: Any, step: int, total: float, info: dict) -> None:
        if step == 0:
            self.episode += 1
            return
        frame = fit(np.asarray(env.render()), self.size)
        if self.labels:
            text = f"step {step}  reward {total:.1f}"
            frame = overlay(frame, f"episode {self.episode + 1}  {text}" if self.episode else text)
        if self.neurons is not None:
            from .neurons import panel

            height = frame.shape[0]
            width = 2 * (height // 3)  # even: H.264 frames have even sides
            groups = self.neurons.policy.neuron_groups()[:3]
            frame = np.concatenate(
                [frame[..., :3], panel(self.neurons.latest(), groups, (width, height))], axis=1
            )
        self.video.add(frame)


def record(
    config: Any,
    seed: int,
    agent_path: str,
    video_path: str,
    *,
    size: tuple[int, int] = DEFAULT_SIZE,
    episodes: int | None = None,
    echo: Callable[[str], None] | None = print,
    labels: bool = True,
    neurons: bool = False,
    describe: bool = False,
):
    """Replay the agent at ``agent_path`` (evorobotpy2's replay protocol, seed ``seed``)
    and write its frames to ``video_path``; returns the replay's result. ``neurons``: the
    network's activations beside the world, and in the result (``replay``'s)."""
    from .replaying import replay

    check_target(video_path)
    check_renders(config)
    fps = _fps(config)
    with VideoFile(video_path, fps) as video:
        result = replay(
            config,
            seed,
            agent_path,
            render_mode="rgb_array",
            render_kwargs=render_size_kwargs(config.exp.environment, *size),
            episodes=episodes,
            echo=echo,
            on_step=FrameRecorder(video, size, labels),
            neurons=neurons,
            describe=describe,
        )
    if echo is not None:
        echo(f"wrote {video_path}: {video.frames} frames at {fps:g} frames/s")
    return result


def _fps(config: Any) -> float:
    from .envs import entry_point

    metadata = getattr(entry_point(config.exp.environment), "metadata", None) or {}
    return float(metadata.get("render_fps") or DEFAULT_FPS)


def montage(inputs: Sequence[str], titles: Sequence[str], out: str, fps: float) -> int:
    """The videos ``inputs`` side by side in one file, each under a band with its title
    (:func:`caption`; a shorter one holds its last frame); returns the number of frames."""
    imageio = import_imageio()
    check_target(out)
    readers = [imageio.get_reader(path) for path in inputs]
    streams = [iter(r) for r in readers]
    last: list[np.ndarray | None] = [None] * len(readers)
    try:
        with VideoFile(out, fps) as video:
            while True:
                alive = False
                for k, stream in enumerate(streams):
                    try:
                        last[k] = caption(np.asarray(next(stream)), titles[k])
                        alive = True
                    except StopIteration:
                        pass
                if not alive:
                    break
                height = max(f.shape[0] for f in last if f is not None)
                row = [
                    np.pad(f, ((0, height - f.shape[0]), (0, 0), (0, 0)))
                    for f in last
                    if f is not None
                ]
                video.add(np.concatenate(row, axis=1))
            frames = video.frames
    finally:
        for r in readers:
            r.close()
    return frames


def read_frames(path: str) -> list[np.ndarray]:
    """Every frame of a video file (for checks and tests)."""
    imageio = import_imageio()
    reader = imageio.get_reader(path)
    try:
        return [np.asarray(f) for f in reader]
    finally:
        reader.close()


# Metrics computed from a post-evaluation row: Slime Volley's survival reading's units
# (protocol 2's measure (ii): the standard game's score plus 0.01 per step).
DERIVED_METRICS: dict[str, Callable[[dict], float]] = {
    "survival": lambda r: float(r["fitness"]) + 0.01 * float(r["steps"]),
}


def typical_agent(
    folder: str, metric: str, episodes: int = 5, workers: int = 1, echo=None
) -> tuple[int, str, float]:
    """The replication of ``folder`` whose post-evaluated ``metric`` (mean over its episodes)
    is the median of the folder's (the lower of the two middle ones for an even count):
    (seed, agent file, value). The post-evaluation is the one ``postevaluate.py`` writes
    (``posteval_e{episodes}.csv`` in the folder, reused when there)."""
    from . import analysis

    name = os.path.basename(os.path.normpath(folder))
    csv_path = os.path.join(folder, f"posteval_e{episodes}.csv")
    rows = analysis.postevaluate([folder], csv_path, episodes, [name], echo, workers).rows
    value_of = DERIVED_METRICS.get(metric) or (lambda r: float(r[metric]))
    values: dict[int, list[float]] = {}
    for r in rows:
        values.setdefault(int(r["seed"]), []).append(value_of(r))
    ranked = sorted((float(np.mean(v)), seed) for seed, v in values.items())
    value, seed = ranked[(len(ranked) - 1) // 2]
    files = {analysis.seed_of(p): p for p in analysis.agent_files(folder)}
    return seed, files[seed], value


def condition_videos(
    folders: Sequence[str],
    outdir: str,
    *,
    metric: str = "distance",
    labels: Sequence[str] | None = None,
    together: bool = False,
    size: tuple[int, int] = DEFAULT_SIZE,
    episodes: int = 1,
    seed: int = 1,
    post_episodes: int = 5,
    echo: Callable[[str], None] | None = print,
) -> list[str]:
    """One video per run folder (a condition) of its typical agent, named
    ``{label}_median-{metric}-S{seed}.mp4``; with ``together``, also one file with them
    side by side. Returns the files written."""
    from .agents import ini_in_folder
    from .config import load_config

    labels = list(labels) if labels else [os.path.basename(os.path.normpath(f)) for f in folders]
    if len(labels) != len(folders):
        raise InputError("give one label per run folder")
    os.makedirs(outdir, exist_ok=True)
    written, fps = [], []
    for folder, label in zip(folders, labels, strict=True):
        config = load_config(ini_in_folder(folder))
        check_renders(config)
        replication, agent, value = typical_agent(folder, metric, post_episodes, echo=echo)
        # One "_" for each run of other characters: "ES, v0 (bonus)" -> "ES_v0_bonus".
        safe = re.sub(r"[^A-Za-z0-9.-]+", "_", label).strip("_") or "condition"
        out = os.path.join(outdir, f"{safe}_median-{metric}-S{replication}.mp4")
        if echo is not None:
            echo(f"{label}: replication {replication} has the median {metric} ({value:.2f})")
        record(config, seed, agent, out, size=size, episodes=episodes, echo=None)
        written.append(out)
        fps.append(_fps(config))
    if together and len(written) > 1:
        out = os.path.join(
            outdir, "_vs_".join(os.path.basename(w).split("_median")[0] for w in written) + ".mp4"
        )
        montage(written, labels, out, min(fps))
        written.append(out)
    if echo is not None:
        for path in written:
            echo(f"wrote {path}")
    return written
