"""The machinery of ini sections: one dataclass per section, one field per key.

A key is a dataclass field declared with :func:`key`, whose metadata carries its ini
spelling, its help text and its valid values. :func:`read_section` converts and validates a
section's raw text from those (and from the field's type annotation); :func:`markdown_table`
documents it. So the code, the errors and docs/ini.md cannot drift apart. This
module knows no section in particular: the sections live beside what they configure (the
algorithms, the policies, the experiment), and :mod:`evorobotpy2.config` assembles them.
"""

from __future__ import annotations

import dataclasses
import difflib
import typing
from collections.abc import Callable, Iterable, Sequence
from dataclasses import field
from typing import Any

from .errors import ConfigError


def key(
    default: Any,
    doc: str,
    *,
    ini: str | None = None,
    choices: Iterable[Any] | None = None,
    low: float | None = None,
    high: float | None = None,
    low_open: bool = False,
    unsupported: str | None = None,
    check: Callable[[Any], str | None] | None = None,
    required: bool = False,
) -> Any:
    """Declare one ini key: its default, help text, ini spelling and valid values.

    ``choices`` lists the accepted values; ``low``/``high`` bound numbers (``low_open`` makes
    the lower bound strict); ``unsupported`` explains why evorobotpy2 values outside
    ``choices`` are refused here; ``check(value)`` returns a problem or None; a
    ``required`` key has no usable default.
    """
    meta = {
        "required": required,
        "doc": doc,
        "ini": ini,
        "choices": tuple(choices) if choices is not None else None,
        "low": low,
        "high": high,
        "low_open": low_open,
        "unsupported": unsupported,
        "check": check,
    }
    return field(default=default, metadata=meta)


def ini_name(f: dataclasses.Field) -> str:
    """How the key is spelled in ini files (and in the docs)."""
    return f.metadata.get("ini") or f.name


def fields_by_name(cls: type) -> dict[str, dataclasses.Field]:
    """The keys of a section, by their lower-case names (keys are case-insensitive)."""
    return {f.name.lower(): f for f in dataclasses.fields(cls)}


def _describe_valid(f: dataclasses.Field, typ: type) -> str:
    meta = f.metadata
    if meta.get("choices") is not None:
        return "valid values: " + ", ".join(str(c) for c in meta["choices"])
    parts = [{"int": "an integer", "float": "a number", "str": "text"}[typ.__name__]]
    if meta.get("low") is not None:
        parts.append(f"{'>' if meta.get('low_open') else '>='} {meta['low']:g}")
    if meta.get("high") is not None:
        parts.append(f"<= {meta['high']:g}")
    return "expected " + " ".join(parts)


def convert(raw: str, f: dataclasses.Field, typ: type, where: dict[str, str | None]) -> Any:
    """One raw ini value as the field's type, validated against its metadata."""
    meta = f.metadata
    text = raw.strip()
    try:
        if typ is int:
            value: Any = int(text)
        elif typ is float:
            value = float(text)
            if value != value or value in (float("inf"), float("-inf")):
                raise ValueError(text)
        else:
            value = text
    except ValueError as exc:
        raise ConfigError(f"not {_describe_valid(f, typ)[len('expected ') :]}", **where) from exc
    choices = meta.get("choices")
    if choices is not None:
        match = [c for c in choices if (c.lower() == value.lower() if typ is str else c == value)]
        if not match:
            why = f" ({meta['unsupported']})" if meta.get("unsupported") else ""
            raise ConfigError(f"unsupported value{why}; {_describe_valid(f, typ)}", **where)
        value = match[0]
    low, high = meta.get("low"), meta.get("high")
    if low is not None and (value < low or (meta.get("low_open") and value == low)):
        raise ConfigError(f"out of range; {_describe_valid(f, typ)}", **where)
    if high is not None and value > high:
        raise ConfigError(f"out of range; {_describe_valid(f, typ)}", **where)
    if meta.get("check") is not None:
        problem = meta["check"](value)
        if problem:
            raise ConfigError(problem, **where)
    return value


def read_section(
    cls: type, items: dict[str, str], file: str | None, section: str, why_unknown: str = ""
) -> Any:
    """Build the dataclass ``cls`` from the raw ``items`` of one ini section.

    ``why_unknown`` is added to the message for an unknown key (what decides the keys).
    """
    hints = typing.get_type_hints(cls)
    fields = fields_by_name(cls)
    values = {}
    for raw_key, raw_value in items.items():
        f = fields.get(raw_key.lower())
        if f is None:
            valid = ", ".join(ini_name(f) for f in dataclasses.fields(cls))
            close = difflib.get_close_matches(raw_key.lower(), list(fields), n=1)
            hint = f" (did you mean {ini_name(fields[close[0]])}?)" if close else ""
            raise ConfigError(
                f"unknown key{hint}; valid keys: {valid}{why_unknown}",
                file=file,
                section=section,
                key=raw_key,
                value=raw_value,
            )
        where = {"file": file, "section": section, "key": ini_name(f), "value": raw_value}
        values[f.name] = convert(raw_value, f, hints[f.name], where)
    return cls(**values)


def ini_value(value: Any) -> str:
    """A converted value written back as ini text (read back to the same value)."""
    if isinstance(value, float):
        return repr(value)
    return str(value)


def own_fields(cls: type) -> list[dataclasses.Field]:
    """The fields ``cls`` adds to the dataclasses it derives from."""
    inherited = {
        f.name
        for base in cls.__mro__[1:]
        if dataclasses.is_dataclass(base)
        for f in dataclasses.fields(base)
    }
    return [f for f in dataclasses.fields(cls) if f.name not in inherited]


def markdown_table(
    cls: type, section: str, fields: Sequence[dataclasses.Field] | None = None
) -> str:
    """The keys of one section (or only ``fields`` of it) as a Markdown table."""
    hints = typing.get_type_hints(cls)
    rows = [f"`[{section}]` | default | meaning", "--- | --- | ---"]
    for f in dataclasses.fields(cls) if fields is None else fields:
        default = "(required)" if f.metadata.get("required") else f.default
        default = "(none)" if default == "" else default
        rows.append(f"`{ini_name(f)}` ({hints[f.name].__name__}) | {default} | {f.metadata['doc']}")
    return "\n".join(rows)


def reference(section: str, entries: Sequence[tuple[str, type]]) -> str:
    """Every key of ``section`` for each (label, dataclass) of ``entries``, each key once:
    the keys a base dataclass gives several entries in one table that names them, then each
    entry's own keys."""
    emitted: set[type] = set()
    parts = []
    for label, cls in entries:
        bases = [b for b in reversed(cls.__mro__) if dataclasses.is_dataclass(b)]
        for base in bases[:-1]:
            if base in emitted or not own_fields(base):
                continue
            emitted.add(base)
            users = [name for name, c in entries if issubclass(c, base)]
            parts.append(
                f"`[{section}]` keys of {', '.join(users)}:\n\n"
                + markdown_table(base, section, own_fields(base))
            )
        own = own_fields(cls)
        if own and cls not in emitted:  # a class another entry derives from is listed above
            only = " only" if len(bases) > 1 else ""
            parts.append(
                f"`[{section}]` keys of {label}{only}:\n\n" + markdown_table(cls, section, own)
            )
    return "\n\n".join(parts)
