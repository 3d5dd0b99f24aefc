"""evorobotpy2 ini files: one dataclass per section, one loader.

Every key is a dataclass field whose metadata carries its ini spelling, its help text and
what values are valid; the loader converts and validates from those, and the README's table
of keys is generated from them (``python -m evorobotpy2.config``), so code, errors and docs
cannot drift apart. Keys are case-insensitive, as in evorobotpy2; unlike evorobotpy2, an
unknown section or key, a value of the wrong type, or a value we do not support is an error
(:class:`~evorobotpy2.errors.ConfigError`) naming the file, section, key and value.
"""

from __future__ import annotations

import configparser
import dataclasses
import difflib
import os
import typing
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field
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
) -> Any:
    """Declare one ini key: its default, help text, ini spelling and valid values.

    ``choices`` lists the accepted values; ``low``/``high`` bound numbers (``low_open`` makes
    the lower bound strict); ``unsupported`` explains why evorobotpy2 values outside
    ``choices`` are refused here.
    """
    meta = {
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
    return f.metadata.get("ini") or f.name


@dataclass
class ExpConfig:
    """[EXP]: what to train on and with which algorithm."""

    SECTION: typing.ClassVar[str] = "EXP"

    environment: str = key(
        "",
        "gymnasium id of the environment (the project's xenvs ids included), "
        "e.g. HopperBulletEnv-v5, CartPole-v1. Required.",
    )
    algo: str = key(
        "OpenAI-ES",
        "training algorithm (see the algorithm registry); the [ALGO] keys depend on it",
    )


@dataclass
class PolicyConfig:
    """[POLICY]: the evonet network and how it is evaluated."""

    SECTION: typing.ClassVar[str] = "POLICY"

    episodes: int = key(1, "episodes per evaluation of an individual; fitness is their mean", low=1)
    pepisodes: int = key(
        0,
        "episodes of the post-evaluation of each generation's best sample and of a replay "
        "(0: as many as `episodes`)",
        low=0,
    )
    maxsteps: int = key(1000, "maximum steps per episode", low=1)
    nhiddens: int = key(50, "units per hidden layer (0: inputs connect to the outputs)", low=0)
    nlayers: int = key(1, "number of hidden layers", low=0)
    bias: int = key(0, "1: every hidden and output unit has an evolved bias", choices=(0, 1))
    out_type: int = key(
        2, "output activation: 1 logistic, 2 tanh, 3 linear, 4 binary", choices=(1, 2, 3, 4)
    )
    architecture: int = key(
        0,
        "network architecture: 0 feedforward",
        choices=(0,),
        unsupported="recurrent architectures (1, 2, 3 in evorobotpy2) are not implemented",
    )
    afunction: int = key(
        2, "hidden activation: 1 logistic, 2 tanh, 3 linear, 4 binary", choices=(1, 2, 3, 4)
    )
    winit: int = key(
        0,
        "weight initialisation: 0 xavier, 1 norm-incoming (normc), 2 uniform in [-wrange, wrange]",
        choices=(0, 1, 2),
    )
    action_noise: int = key(
        0,
        "action noise: 0 deterministic, 1 gaussian with std `action_noise_range`, "
        "2 parametric diagonal gaussian (evolved log-stds, starting at 0)",
        choices=(0, 1, 2),
    )
    action_noise_range: float = key(0.01, "std of the action noise when action_noise = 1", low=0)
    normalize: int = key(0, "1: normalise observations with running means and stds", choices=(0, 1))
    clip: int = key(0, "1: clip the (normalised) observations to [-5, 5]", choices=(0, 1))
    wrange: float = key(
        1.0, "range of the uniform initialisation (winit = 2)", low=0, low_open=True
    )
    nrobots: int = key(
        1,
        "robots per environment",
        choices=(1,),
        unsupported="multi-robot setups are not implemented",
    )
    heterogeneous: int = key(
        0,
        "1: one network per robot",
        choices=(0,),
        unsupported="heterogeneous teams are not implemented",
    )
    nbins: int = key(
        1,
        "output bins per action",
        choices=(1,),
        unsupported="binned (discretised) outputs are not implemented",
    )


@dataclass
class OpenAIESConfig:
    """[ALGO] for algo = OpenAI-ES (Salimans et al. 2017, as in evorobotpy2's openaies.py)."""

    SECTION: typing.ClassVar[str] = "ALGO"

    maxmsteps: float = key(
        1.0,
        "budget in millions of environment steps, post-evaluation included "
        "(a decimal is fine: 0.05 is 50,000 steps)",
        low=0,
        low_open=True,
    )
    stepsize: float = key(0.01, "Adam learning rate", low=0, low_open=True)
    noisestddev: float = key(
        0.02, "std of the parameter perturbations", ini="noiseStdDev", low=0, low_open=True
    )
    samplesize: int = key(
        20, "number of mirrored pairs per generation (popsize / 2)", ini="sampleSize", low=1
    )
    wdecay: int = key(0, "1: weight decay (adds 0.005 * center to the gradient)", choices=(0, 1))
    symseed: int = key(
        1,
        "1: super-symmetric, both members of a mirrored pair meet the same environment seeds; "
        "0: standard, every individual gets its own seeds",
        choices=(0, 1),
    )
    saveeach: float = key(
        60.0,
        "save the output files every this many minutes (a decimal is fine)",
        low=0,
        low_open=True,
    )


@dataclass
class Config:
    """A whole ini file, converted and validated."""

    path: str
    exp: ExpConfig
    policy: PolicyConfig
    algo: Any

    def sections(self) -> dict[str, Any]:
        return {"EXP": self.exp, "POLICY": self.policy, "ALGO": self.algo}

    def as_dict(self) -> dict[str, dict[str, Any]]:
        return {name: dataclasses.asdict(sec) for name, sec in self.sections().items()}

    @property
    def post_episodes(self) -> int:
        """Episodes of a post-evaluation or replay: pepisodes, or episodes when it is 0."""
        return self.policy.pepisodes or self.policy.episodes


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


def _convert(raw: str, f: dataclasses.Field, typ: type, where: dict[str, str]) -> Any:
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
    except ValueError:
        raise ConfigError(f"not {_describe_valid(f, typ)[len('expected ') :]}", **where) from None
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


def read_section(cls: type, items: dict[str, str], file: str, section: str) -> Any:
    """Build the dataclass ``cls`` from the raw ``items`` of one ini section."""
    hints = typing.get_type_hints(cls)
    fields = {f.name.lower(): f for f in dataclasses.fields(cls)}
    values = {}
    for raw_key, raw_value in items.items():
        f = fields.get(raw_key.lower())
        if f is None:
            valid = ", ".join(ini_name(f) for f in dataclasses.fields(cls))
            close = difflib.get_close_matches(raw_key.lower(), list(fields), n=1)
            hint = f" (did you mean {ini_name(fields[close[0]])}?)" if close else ""
            raise ConfigError(
                f"unknown key{hint}; valid keys: {valid}",
                file=file,
                section=section,
                key=raw_key,
                value=raw_value,
            )
        where = {"file": file, "section": section, "key": ini_name(f), "value": raw_value}
        values[f.name] = _convert(raw_value, f, hints[f.name], where)
    return cls(**values)


def find_algorithm_spec(algo: str, file: str) -> Any:
    """The registry entry of an algorithm name (the registry lives in ``algorithms``)."""
    from .algorithms import ALGORITHMS, find_algorithm

    spec = find_algorithm(algo)
    if spec is None:
        raise ConfigError(
            "unknown algorithm; valid values: " + ", ".join(ALGORITHMS),
            file=file,
            section="EXP",
            key="algo",
            value=algo,
        )
    return spec


def load_config(path: str | os.PathLike) -> Config:
    """Read and validate an evorobotpy2 ini file."""
    path = os.fspath(path)
    if not os.path.exists(path):
        raise ConfigError("configuration file not found", file=path)
    if not os.path.isfile(path):
        raise ConfigError("not a file", file=path)
    parser = configparser.ConfigParser(
        interpolation=None, inline_comment_prefixes=("#", ";"), strict=True
    )
    try:
        with open(path, encoding="utf-8") as fh:
            parser.read_file(fh, source=path)
    except (configparser.Error, UnicodeDecodeError, OSError) as exc:
        raise ConfigError(f"cannot be read as an ini file: {exc}", file=path) from None

    known = ("EXP", "POLICY", "ALGO")
    raw: dict[str, dict[str, str]] = {}
    for name in parser.sections():
        upper = name.upper()
        if upper not in known:
            raise ConfigError(
                f"unknown section [{name}]; valid sections: [EXP], [POLICY], [ALGO]", file=path
            )
        if upper in raw:
            raise ConfigError(f"section [{upper}] appears twice", file=path)
        raw[upper] = dict(parser.items(name, raw=True))
    if "EXP" not in raw:
        raise ConfigError("section [EXP] is missing (it names the environment)", file=path)

    exp = read_section(ExpConfig, raw["EXP"], path, "EXP")
    if not exp.environment:
        raise ConfigError(
            "key environment is missing or empty; it names a gymnasium id, "
            "e.g. environment = HopperBulletEnv-v5",
            file=path,
            section="EXP",
        )
    policy = read_section(PolicyConfig, raw.get("POLICY", {}), path, "POLICY")
    spec = find_algorithm_spec(exp.algo, path)
    exp.algo = spec.name
    algo = read_section(spec.config_class, raw.get("ALGO", {}), path, "ALGO")
    return Config(path=path, exp=exp, policy=policy, algo=algo)


def markdown_table(cls: type) -> str:
    """The keys of one section as a Markdown table (for the README)."""
    hints = typing.get_type_hints(cls)
    rows = [f"`[{cls.SECTION}]` | default | meaning", "--- | --- | ---"]
    for f in dataclasses.fields(cls):
        default = f.default if f.default != "" else "(required)"
        rows.append(f"`{ini_name(f)}` ({hints[f.name].__name__}) | {default} | {f.metadata['doc']}")
    return "\n".join(rows)


def all_markdown_tables() -> str:
    """Every section's table, in ini order."""
    from .algorithms import ALGORITHMS

    tables = [markdown_table(ExpConfig), markdown_table(PolicyConfig)]
    for spec in ALGORITHMS.values():
        title = f"`[ALGO]` keys for `algo = {spec.name}`:"
        tables.append(title + "\n\n" + markdown_table(spec.config_class))
    return "\n\n".join(tables)


KEYS_BEGIN = "<!-- ini keys: generated by python -m evorobotpy2.config --update README.md -->"
KEYS_END = "<!-- end of ini keys -->"


def update_readme(path: str) -> None:
    """Replace the block between the markers in ``path`` with the current tables."""
    with open(path, encoding="utf-8") as fh:
        text = fh.read()
    start, end = text.index(KEYS_BEGIN) + len(KEYS_BEGIN), text.index(KEYS_END)
    text = text[:start] + "\n" + all_markdown_tables() + "\n" + text[end:]
    with open(path, "w", encoding="utf-8") as fh:
        fh.write(text)


if __name__ == "__main__":
    import sys

    if len(sys.argv) == 3 and sys.argv[1] == "--update":
        update_readme(sys.argv[2])
    else:
        print(all_markdown_tables())
