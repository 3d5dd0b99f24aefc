"""Exceptions raised by the library. Only the command line (bin/, evorobotpy2.cli) turns them
into exit statuses: :class:`InputError` and its subclasses are bad input (exit 2), any other
:class:`EvorobotError` is a failure (exit 1)."""

from __future__ import annotations


class EvorobotError(Exception):
    """Base class of every error the library raises on purpose."""


class InputError(EvorobotError, ValueError):
    """The user gave something we cannot use: a file, a key, a value, a flag."""


class ConfigError(InputError):
    """An ini file is missing, unreadable, or holds an unknown or invalid section, key or value.

    The message names the file, the section, the key and the value, and says what is valid.
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        section: str | None = None,
        key: str | None = None,
        value: str | None = None,
    ) -> None:
        where = []
        if file is not None:
            where.append(str(file))
        if section is not None:
            where.append(f"[{section}]")
        if key is not None:
            where.append(f"{key} = {value}" if value is not None else key)
        super().__init__(f"{' '.join(where)}: {message}" if where else message)
        self.file, self.section, self.key, self.value = file, section, key, value


class GenotypeError(InputError):
    """A genotype or normalisation file does not fit the network the ini describes."""


class DisplayError(EvorobotError):
    """Rendering on screen was asked for where no display exists."""


class CheckpointError(InputError):
    """A checkpoint is missing, corrupt, or was written for another configuration."""
