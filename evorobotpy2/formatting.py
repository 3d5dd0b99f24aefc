"""Formatting helpers shared by the command lines and the progress lines."""

from __future__ import annotations

import math


def format_duration(seconds: float) -> str:
    """``1h05m`` above an hour, ``4m07s`` below, ``?`` when unknown (infinite or NaN)."""
    if not math.isfinite(seconds):
        return "?"
    seconds = int(round(seconds))
    hours, rest = divmod(seconds, 3600)
    minutes, secs = divmod(rest, 60)
    return f"{hours}h{minutes:02d}m" if hours else f"{minutes}m{secs:02d}s"
