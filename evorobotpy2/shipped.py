"""The ini files the package ships (package data, ``evorobotpy2/ini``: the examples and the
study's conditions under ``study/``), reachable from anywhere: ``python -m evorobotpy2 ini``
lists them, ``python -m evorobotpy2 ini NAME [DIR]`` copies one out to edit, and a missing
ini whose name the package ships is answered with that command."""

from __future__ import annotations

import importlib.resources
import os
import shutil

from .errors import InputError

# A checkout's ini/ folder is a link to this one: the same files.
INI_ROOT = str(importlib.resources.files("evorobotpy2") / "ini")


def names() -> list[str]:
    """Every shipped ini, relative to the ini folder (``hopper.ini``, ``study/hopper_v5.ini``)."""
    out = []
    for folder, _, files in os.walk(INI_ROOT):
        for file in files:
            if file.endswith(".ini"):
                out.append(os.path.relpath(os.path.join(folder, file), INI_ROOT))
    return sorted(out, key=lambda n: (n.count(os.sep), n))


def find(name: str) -> str | None:
    """The shipped ini a user's path names: by its path under the ini folder
    (``study/hopper_v5.ini``, also as ``ini/study/hopper_v5.ini``) or, when only one has
    it, by its file name; None when the package ships none of that name."""
    given = os.path.normpath(name)
    parts = given.split(os.sep)
    if parts and parts[0] == "ini":
        given = os.sep.join(parts[1:])
    every = names()
    if given in every:
        return os.path.join(INI_ROOT, given)
    same = [n for n in every if os.path.basename(n) == os.path.basename(given)]
    return os.path.join(INI_ROOT, same[0]) if len(same) == 1 else None


def hint(path: str) -> str:
    """What to say after "configuration file not found" for ``path``: the command that
    copies the shipped ini of that name, or the one that lists them."""
    found = find(path)
    if found is None:
        return " (python -m evorobotpy2 ini lists the ini files the package ships)"
    rel = os.path.relpath(found, INI_ROOT)
    folder = os.path.dirname(path) or "."
    return f"; the package ships {rel}: python -m evorobotpy2 ini {rel} {folder} copies it there"


def copy_out(name: str, folder: str = ".") -> str:
    """Copy the shipped ini ``name`` into ``folder`` (made if needed); refuses to overwrite
    a file there. Returns the new file."""
    found = find(name)
    if found is None:
        raise InputError(
            f"{name}: the package ships no ini of that name; python -m evorobotpy2 ini lists them"
        )
    os.makedirs(folder, exist_ok=True)
    target = os.path.join(folder, os.path.basename(found))
    if os.path.exists(target):
        raise InputError(f"{target}: exists already (not overwritten)")
    shutil.copyfile(found, target)
    return target


def describe(rel: str, width: int = 80) -> str:
    """The first sentence of a shipped ini's leading comment (what it is), clipped to
    ``width`` characters; nothing when it has none."""
    lines = []
    with open(os.path.join(INI_ROOT, rel), encoding="utf-8") as fh:
        for line in fh:
            if not line.startswith(("#", ";")):
                break
            lines.append(line.lstrip("#; ").strip())
    text = " ".join(lines)
    end = text.find(". ")
    text = text if end < 0 else text[: end + 1]
    return text if len(text) <= width else text[: width - 3].rstrip() + "..."
