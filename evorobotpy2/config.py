"""evorobotpy2 ini files: ``[EXP]``, ``[POLICY]`` and ``[ALGO]``, converted and validated.

The sections' dataclasses: ``[EXP]`` here, ``[ALGO]`` in a schema-only module
(:mod:`evorobotpy2.algorithms.sections`, which the registry names), ``[POLICY]`` with each
policy kind (:mod:`evorobotpy2.policies`); :mod:`evorobotpy2.schema` converts them all.
``[EXP] algo`` chooses the ``[ALGO]`` keys and ``[POLICY] kind`` (whose default the
algorithm gives) the ``[POLICY]`` keys. Keys are case-insensitive, as in evorobotpy2;
unlike evorobotpy2, an unknown section or key, a value of the wrong type, or a value we do
not support is an error (:class:`~evorobotpy2.errors.ConfigError`) naming the file,
section, key and value. docs/ini.md, the table of every key, is generated from the dataclasses
(``python -m evorobotpy2.config --update docs/ini.md``), so code, errors and docs cannot
drift apart.
"""

from __future__ import annotations

import configparser
import dataclasses
import os
import typing
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from .algorithms import ALGORITHMS, AlgorithmSpec, find_algorithm
from .errors import ConfigError
from .files import RunPaths
from .policies import POLICIES
from .policies.base import PolicyConfig
from .schema import fields_by_name, ini_name, ini_value, key, markdown_table, read_section

SECTIONS = ("EXP", "POLICY", "ALGO")


def parse_env_kwargs(text: str) -> dict[str, Any]:
    """'pairing=episodes, frameskip=1' -> {'pairing': 'episodes', 'frameskip': 1}."""
    out: dict[str, Any] = {}
    for item in (part.strip() for part in text.split(",")):
        if not item:
            continue
        name, sep, raw = item.partition("=")
        name, raw = name.strip(), raw.strip()
        if not sep or not name.isidentifier() or not raw:
            raise ValueError(f"{item!r} is not NAME=VALUE")
        if name in out:
            raise ValueError(f"{name} is given twice")
        value: Any = raw
        if raw.lower() in ("true", "false"):
            value = raw.lower() == "true"
        else:
            for convert in (int, float):
                try:
                    value = convert(raw)
                    break
                except ValueError:
                    pass
        out[name] = value
    return out


def _check_env_kwargs(text: str) -> str | None:
    try:
        parse_env_kwargs(text)
    except ValueError as exc:
        return f"{exc}; expected NAME=VALUE pairs separated by commas"
    return None


@dataclass
class ExpConfig:
    """[EXP]: what to train on and with which algorithm."""

    SECTION: typing.ClassVar[str] = "EXP"

    environment: str = key(
        "",
        "gymnasium id of the environment (the project's xenvs ids included), "
        "e.g. HopperBulletEnv-v5, CartPole-v1",
        required=True,
    )
    algo: str = key(
        "OpenAI-ES",
        "training algorithm (see the algorithm registry); the [ALGO] keys depend on it",
    )
    env_kwargs: str = key(
        "",
        "keyword arguments of the environment, NAME=VALUE separated by commas "
        "(e.g. pairing=episodes); numbers and true/false are converted",
        check=_check_env_kwargs,
    )
    tensorboard: str = key(
        "",
        "a folder for TensorBoard events of every run (one per condition and seed: "
        "DIR/RUNFOLDER/S{seed}; the tensorboard extra); the same as es.py --tensorboard DIR. "
        "Logging only: a run with or without it computes the same",
    )
    preprocessing: str = key(
        "none",
        "none, or atari: Mnih et al.'s preprocessing of ALE games (no-op starts, 4 frames "
        "per action max-pooled, 84x84 grayscale, 4 frames stacked; the game with "
        "frameskip=1 and no sticky actions unless env_kwargs says otherwise)",
        choices=("none", "atari"),
    )


@dataclass
class Config:
    """A whole ini file, converted and validated."""

    path: str
    exp: ExpConfig
    policy: Any  # the dataclass of the policy kind
    algo: Any  # the dataclass of the algorithm
    algorithm: AlgorithmSpec

    def sections(self) -> dict[str, Any]:
        return {"EXP": self.exp, "POLICY": self.policy, "ALGO": self.algo}

    def as_dict(self) -> dict[str, dict[str, Any]]:
        return {name: dataclasses.asdict(sec) for name, sec in self.sections().items()}

    @property
    def env_kwargs(self) -> dict[str, Any]:
        """The environment's keyword arguments (``[EXP] env_kwargs``)."""
        return parse_env_kwargs(self.exp.env_kwargs)

    @property
    def post_episodes(self) -> int:
        """Episodes of a post-evaluation or replay: pepisodes, or episodes when it is 0."""
        return self.policy.pepisodes or self.policy.episodes

    @property
    def maxsteps_budget(self) -> int:
        """The run's budget in environment steps (``[ALGO] maxmsteps`` millions)."""
        return int(round(self.algo.maxmsteps * 1_000_000))

    def run_paths(self, outdir: str, seed: int) -> RunPaths:
        """Where replication ``seed`` of this configuration writes its files."""
        spec = self.algorithm
        return RunPaths(outdir, seed, spec.agent_suffix, spec.checkpoint_suffix)

    def ini_text(self) -> str:
        """The whole configuration as ini text, every key written out (reads back equal)."""
        lines = []
        for name, section in self.sections().items():
            lines.append(f"[{name}]")
            for f in dataclasses.fields(section):
                lines.append(f"{ini_name(f)} = {ini_value(getattr(section, f.name))}")
            lines.append("")
        return "\n".join(lines)


def _read_ini(path: str) -> dict[str, dict[str, str]]:
    if not os.path.exists(path):
        from .shipped import hint

        raise ConfigError("configuration file not found" + hint(path), file=path)
    if not os.path.isfile(path):
        raise ConfigError("not a file", file=path)
    parser = configparser.ConfigParser(
        interpolation=None, inline_comment_prefixes=("#", ";"), strict=True
    )
    try:
        with open(path, encoding="utf-8") as fh:
            parser.read_file(fh, source=path)
    except (configparser.Error, UnicodeDecodeError, OSError) as exc:
        raise ConfigError(f"cannot be read as an ini file: {exc}", file=path) from exc
    raw: dict[str, dict[str, str]] = {}
    for name in parser.sections():
        upper = name.upper()
        if upper not in SECTIONS:
            raise ConfigError(
                f"unknown section [{name}]; valid sections: [EXP], [POLICY], [ALGO]", file=path
            )
        if upper in raw:
            raise ConfigError(f"section [{upper}] appears twice", file=path)
        raw[upper] = dict(parser.items(name, raw=True))
    return raw


def _algorithm(raw: dict[str, dict[str, str]], path: str | None) -> AlgorithmSpec:
    name = next((v for k, v in raw.get("EXP", {}).items() if k.lower() == "algo"), "OpenAI-ES")
    spec = find_algorithm(name)
    if spec is None:
        raise ConfigError(
            "unknown algorithm; valid values: " + ", ".join(ALGORITHMS),
            file=path,
            section="EXP",
            key="algo",
            value=name,
        )
    return spec


def _policy_kind(raw: dict[str, dict[str, str]], spec: AlgorithmSpec, path: str | None) -> str:
    given = next((v for k, v in raw.get("POLICY", {}).items() if k.lower() == "kind"), None)
    kind = (given or spec.policy_kinds[0]).strip().lower()
    if kind not in spec.policy_kinds:
        raise ConfigError(
            f"algo = {spec.name} trains policies of kind {' or '.join(spec.policy_kinds)}",
            file=path,
            section="POLICY",
            key="kind",
            value=given,
        )
    return kind


def apply_overrides(
    raw: dict[str, dict[str, str]],
    overrides: Mapping[str, str],
    source: str = "override",
    optional: bool = False,
) -> dict[str, dict[str, str]]:
    """``raw`` with ``overrides`` (``key`` or ``SECTION.key`` -> text) put in the section
    whose dataclass has the key (the algorithm and policy kind decide which keys exist).
    A key no section has is an error, or skipped when ``optional``."""
    out = {name: dict(items) for name, items in raw.items()}
    for name, value in overrides.items():
        section, _, k = name.rpartition(".")
        candidates = [section.upper()] if section else list(SECTIONS)
        spec = _algorithm(out, None)
        classes = {
            "EXP": ExpConfig,
            "POLICY": POLICIES[_policy_kind(out, spec, None)].config_class,
            "ALGO": spec.config_class,
        }
        found = [s for s in candidates if s in classes and k.lower() in fields_by_name(classes[s])]
        if not found and optional:
            continue
        if not found:
            raise ConfigError(
                f"no section of algo = {spec.name} has this key", file=source, key=name, value=value
            )
        if len(found) > 1:
            raise ConfigError(
                f"sections {', '.join(found)} have this key: write SECTION.{k}",
                file=source,
                key=name,
                value=value,
            )
        items = out.setdefault(found[0], {})
        for existing in [e for e in items if e.lower() == k.lower()]:
            del items[existing]
        items[k] = str(value)
    return out


def load_config(
    path: str | os.PathLike,
    overrides: Mapping[str, str] | None = None,
    *,
    optional: Mapping[str, str] | None = None,
) -> Config:
    """Read and validate an evorobotpy2 ini file, with ``optional`` overrides of some keys
    (applied where the configuration has the key), then ``overrides`` (each must exist)."""
    path = os.fspath(path)
    raw = _read_ini(path)
    if optional:
        raw = apply_overrides(raw, optional, optional=True)
    if overrides:
        raw = apply_overrides(raw, overrides)
    return config_from_sections(raw, path)


def config_from_sections(raw: dict[str, dict[str, str]], path: str) -> Config:
    if "EXP" not in raw:
        raise ConfigError("section [EXP] is missing (it names the environment)", file=path)
    spec = _algorithm(raw, path)
    exp = read_section(ExpConfig, raw["EXP"], path, "EXP")
    if not exp.environment:
        raise ConfigError(
            "key environment is missing or empty; it names a gymnasium id, "
            "e.g. environment = HopperBulletEnv-v5",
            file=path,
            section="EXP",
        )
    exp.algo = spec.name
    kind = _policy_kind(raw, spec, path)
    policy_class = POLICIES[kind].config_class
    why = (
        f" (algo = {spec.name} trains stable-baselines3's networks: their sizes are "
        "[ALGO] net_arch)"
        if policy_class is PolicyConfig
        else ""
    )
    policy = read_section(policy_class, raw.get("POLICY", {}), path, "POLICY", why)
    policy.kind = kind
    algo = read_section(spec.config_class, raw.get("ALGO", {}), path, "ALGO")
    return Config(path=path, exp=exp, policy=policy, algo=algo, algorithm=spec)


INI_INTRO = """# ini keys

Every key of every section, generated from the schema (`python -m evorobotpy2.config
--update docs/ini.md`; the suite checks this page is current). Keys are case-insensitive.
A key a section does not have, or a value outside the listed ones, is refused with an
error naming the file, section, key and value (for instance `nbins` other than 1: that
evorobotpy2 feature is not implemented here). `[POLICY]` and `[ALGO]` depend on the policy
kind and the algorithm;
a key shared by several is listed once, with the kinds or algorithms it belongs to.
"""


def all_markdown_tables() -> str:
    """Every section's keys, in ini order, each shared key once (docs/ini.md)."""
    from .schema import reference

    parts = ["## `[EXP]`\n\n" + markdown_table(ExpConfig, "EXP")]
    policies = [(f"`kind = {k.name}`", k.config_class) for k in POLICIES.values()]
    parts.append("## `[POLICY]`\n\n" + reference("POLICY", policies))
    algorithms = [(f"`algo = {a.name}`", a.config_class) for a in ALGORITHMS.values()]
    parts.append("## `[ALGO]`\n\n" + reference("ALGO", algorithms))
    return "\n\n".join(parts)


def ini_page() -> str:
    return INI_INTRO + "\n" + all_markdown_tables() + "\n"


def update_ini_page(path: str) -> None:
    """Write docs/ini.md (atomically)."""
    from .files import save_text

    save_text(path, ini_page())


if __name__ == "__main__":
    import sys

    if len(sys.argv) == 3 and sys.argv[1] == "--update":
        update_ini_page(sys.argv[2])
    else:
        print(ini_page())
