"""Headless pictures of evorobotpy2's worlds (:mod:`xenvs.er`), with Pillow: the frames of
the environments' ``render()`` (``render_mode = "rgb_array"``) and so of ``video.py``.

Robot worlds: the arena from above (the floor's gradient where the world has one), walls,
cylinders, each robot as a disc in its colour with its heading, the reach of its infrared
sensors (a faint ring), its eight sensors' activations (a row of squares in the bottom-left
corner, robot 0's on top, from white, 0, to red, 1), and for the marXbots the camera
sectors that see the other robot (yellow wedges, each where its sector looks). The double pole:
the track, the cart, the two poles.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
from PIL import Image, ImageDraw

ROBOT_COLORS = ((40, 90, 220), (40, 160, 60), (200, 40, 40))


def _canvas(width: int, height: int, fill=(245, 245, 240)):
    image = Image.new("RGB", (width, height), fill)
    return image, ImageDraw.Draw(image, "RGBA")


def arena(
    worldx: float,
    worldy: float,
    robots: Sequence,
    objects: Sequence,
    sensors: Sequence[np.ndarray],
    reach: float,
    width: int = 400,
    height: int = 400,
    gradient: bool = False,
    colors: Sequence[tuple[int, int, int]] = ROBOT_COLORS,
    camera_sectors: Sequence[np.ndarray] | None = None,
) -> np.ndarray:
    """One frame of a robot world (``sensors``: each robot's eight infrared values)."""
    from .world import CYLINDER, SCYLINDER, WALL

    margin = 10
    scale = min((width - 2 * margin) / worldx, (height - 2 * margin) / worldy)

    def px(x: float, y: float) -> tuple[float, float]:
        # y grows upwards in the world, downwards in the image
        return margin + x * scale, height - margin - y * scale

    image, draw = _canvas(width, height)
    if gradient:
        ys, xs = np.mgrid[0:height, 0:width]
        wx = ((xs - margin) / scale) - worldx / 2
        wy = ((height - margin - ys) / scale) - worldy / 2
        shade = np.sqrt(wx * wx + wy * wy) / math.hypot(worldx / 2, worldy / 2)
        grey = (235 - 110 * np.clip(shade, 0, 1)).astype(np.uint8)
        image = Image.fromarray(np.dstack([grey, grey, grey]))
        draw = ImageDraw.Draw(image, "RGBA")
    for ob in objects:
        if ob.kind == WALL:
            draw.line([px(ob.x, ob.y), px(ob.x2, ob.y2)], fill=(60, 60, 60), width=3)
        elif ob.kind in (CYLINDER, SCYLINDER):
            cx, cy = px(ob.x, ob.y)
            r = ob.r * scale
            draw.ellipse([cx - r, cy - r, cx + r, cy + r], fill=(120, 120, 120))
    for i, ro in enumerate(robots):
        cx, cy = px(ro.x, ro.y)
        r = ro.radius * scale
        ring = (ro.radius + reach) * scale
        draw.ellipse([cx - ring, cy - ring, cx + ring, cy + ring], outline=(0, 0, 0, 50))
        if camera_sectors is not None:
            for s, value in enumerate(camera_sectors[i]):
                if value > 0:
                    # sector s holds bearings [45s, 45(s+1)) degrees anticlockwise from the
                    # heading (world y up); Pillow's angles run clockwise (image y down)
                    start = -math.degrees(ro.dir) - 45.0 * (s + 1)
                    big = 3 * r
                    draw.pieslice(
                        [cx - big, cy - big, cx + big, cy + big],
                        start,
                        start + 45.0,
                        fill=(250, 200, 0, int(40 + 120 * value)),
                    )
        color = colors[i % len(colors)]
        draw.ellipse([cx - r, cy - r, cx + r, cy + r], fill=color, outline=(0, 0, 0))
        hx, hy = px(ro.x + math.cos(ro.dir) * ro.radius, ro.y + math.sin(ro.dir) * ro.radius)
        draw.line([(cx, cy), (hx, hy)], fill=(255, 255, 255), width=2)
    # each robot's eight infrared activations, a row of squares in the bottom-left corner
    # (the top left is where videos put their step and reward label)
    side = 12
    for i, values in enumerate(sensors):
        color = colors[i % len(colors)]
        y0 = height - 4 - side - (len(sensors) - 1 - i) * (side + 4)
        draw.rectangle([4, y0, 4 + side, y0 + side], fill=color)
        for s, value in enumerate(np.clip(np.asarray(values, dtype=float), 0, 1)):
            x0 = 4 + (s + 1) * (side + 2)
            shade = int(255 * (1 - value))
            draw.rectangle(
                [x0, y0, x0 + side, y0 + side], fill=(255, shade, shade), outline=(0, 0, 0)
            )
    return np.asarray(image)


def double_pole(
    state: Sequence[float], lengths: tuple[float, float], width: int = 480, height: int = 240
) -> np.ndarray:
    """One frame of the double pole: the 4.8 m track, the cart, both poles."""
    image, draw = _canvas(width, height)
    scale = (width - 40) / 4.8
    base = height * 0.7

    def px(x: float) -> float:
        return width / 2 + x * scale

    draw.line([(px(-2.4), base), (px(2.4), base)], fill=(60, 60, 60), width=2)
    for edge in (-2.4, 2.4):
        draw.line([(px(edge), base), (px(edge), base - 20)], fill=(60, 60, 60), width=2)
    x = state[0]
    draw.rectangle([px(x) - 30, base - 25, px(x) + 30, base - 5], fill=(200, 40, 40))
    for dx in (-18, 18):
        draw.ellipse([px(x) + dx - 5, base - 10, px(x) + dx + 5, base], fill=(30, 30, 30))
    for theta, length, color in zip(
        (state[2], state[4]), lengths, ((40, 90, 220), (40, 160, 60)), strict=True
    ):
        top = (
            px(x) + math.sin(theta) * 2 * length * scale,
            base - 25 - math.cos(theta) * 2 * length * scale,
        )
        draw.line([(px(x), base - 25), top], fill=color, width=5)
    return np.asarray(image)
