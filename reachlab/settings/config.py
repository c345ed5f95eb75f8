"""The one reader of ``reachlab.toml``: :func:`load_config` → :class:`Config`, and the commented file
of ``reachlab init`` (:func:`default_toml`), both generated from the declarations.

A configuration file has one TOML table per section (``[ingest]``, ``[simulate]``, …)::

    [ingest]
    window = 61          # Savitzky-Golay window length, samples (odd)
    leg = "mean"

The file is read once and every section checked once, with the values given on the command
line on top (``given``), so each stage is handed its settings object ready to use.  To add a
section, declare its class (``class XSettings(Settings, section="x")``) and add it as a field of
:class:`Config`.

Units
-----
As declared per setting.
"""
from __future__ import annotations

import dataclasses
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from reachlab.errors import ParameterError, ReachlabError
from reachlab.settings.compare import CompareSettings
from reachlab.settings.declare import Setting, SettingError, Settings
from reachlab.settings.fit import FitSettings
from reachlab.settings.ingest import IngestSettings
from reachlab.settings.simulate import SimulationSettings, SubjectSettings
from reachlab.settings.sweep import SweepSettings
from reachlab.settings.synth import SynthSettings


@dataclass(frozen=True)
class Config:
    """The whole configuration: one settings object per stage (the field name is the stage)."""

    ingest: IngestSettings = field(default_factory=IngestSettings)
    simulate: SimulationSettings = field(default_factory=SimulationSettings)
    subject: SubjectSettings = field(default_factory=SubjectSettings)
    compare: CompareSettings = field(default_factory=CompareSettings)
    fit: FitSettings = field(default_factory=FitSettings)
    sweep: SweepSettings = field(default_factory=SweepSettings)
    synth: SynthSettings = field(default_factory=SynthSettings)

    def to_dict(self) -> dict[str, dict]:
        """Plain ``{stage: {key: value}}`` (JSON-serialisable)."""
        return {name: getattr(self, name).to_dict() for name in STAGES}


#: stage (a :class:`Config` field) → its settings class
STAGES: dict[str, type[Settings]] = {f.name: f.default_factory for f in dataclasses.fields(Config)}


def sections() -> dict[str, dict[str, Setting]]:
    """``{TOML section: {key: Setting}}`` in file order (a section may gather several stages' settings)."""
    out: dict[str, dict[str, Setting]] = {}
    for cls in STAGES.values():
        out.setdefault(cls.section, {}).update(cls.declarations())
    return out


def _read(path: Path) -> dict:
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ParameterError(f"config: file {path} does not exist") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ReachlabError(f"{path}: expected valid TOML, got: {exc}") from None
    known = sections()
    for name, table in data.items():
        if name not in known:
            raise ParameterError(f"{path}: unknown section [{name}]: expected one of {sorted(known)}")
        if not isinstance(table, dict):
            raise ParameterError(f"{path}: key {name!r}: expected a [{name}] table, got {table!r}")
        for key in table:
            if key not in known[name]:
                raise ParameterError(f"{path}: unknown key {key!r} in [{name}]: expected one of "
                                     f"{sorted(known[name])}")
    return data


def _build(cls: type[Settings], values: dict, given: dict, path: Path | None) -> Settings:
    """``cls(**values)``; an error is named at the flag (a command-line value) or at ``<file>: section.key``."""
    try:
        obj = cls(**values)
    except SettingError as exc:
        decl = cls.declarations()[exc.key]
        where = f"{decl.flag} ({decl.key})" if exc.key in given else f"{path}: {decl.key}" if path is not None \
            else decl.key
        raise exc.at(where) from None
    except ReachlabError as exc:
        raise ParameterError(f"{path}: {exc}" if path is not None else str(exc)) from None
    object.__setattr__(obj, "_origin", {"file": path, "flags": set(given)})
    return obj


def load_config(path=None, /, *, given: dict | None = None) -> Config:
    """Read a ``reachlab.toml`` file (``None``: all defaults), with ``given`` on top.

    Parameters
    ----------
    path : the file, or ``None``.
    given : ``{stage: {key: value}}`` set on the command line (they override the file).

    Raises
    ------
    ReachlabError
        Unreadable TOML, an unknown section or key (naming the key and the file), or a value
        out of range (naming ``section.key`` and the file, or the command-line flag).
    """
    path = None if path is None else Path(path)
    data = _read(path) if path is not None else {}
    given = given or {}
    out = {}
    for stage, cls in STAGES.items():
        table = data.get(cls.section, {})
        mine = given.get(stage, {})
        values = {k: v for k, v in table.items() if k in cls.declarations()} | mine
        out[stage] = _build(cls, values, mine, path)
    return Config(**out)


def toml_value(v) -> str:
    """A value as TOML writes it (strings quoted, lists bracketed, tables inline)."""
    if isinstance(v, dict):
        return "{ " + ", ".join(f"{k} = {toml_value(x)}" for k, x in v.items()) + " }"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return repr(v)


def described(decl: Setting) -> str:
    """The one-line doc with its unit: ``duration of … [s]``."""
    return f"{decl.doc} [{decl.unit}]" if decl.unit else decl.doc


def default_toml(overrides: dict | None = None) -> str:
    """A commented ``reachlab.toml`` with every setting of every section at its default.

    ``overrides``: ``{section: {name: (value, why)}}``, settings written with another value than their
    default (a workspace's choices), each after a comment saying why.
    """
    overrides = overrides or {}
    lines = ["# reachlab configuration (TOML). Every setting is shown with its default value.", ""]
    for name, decls in sections().items():
        lines.append(f"[{name}]")
        for decl in decls.values():
            lines.append(f"# {described(decl)}")
            if decl.name in overrides.get(name, {}):
                value, why = overrides[name][decl.name]
                lines += [f"# default {toml_value(decl.default)}; {why}", f"{decl.name} = {toml_value(value)}"]
            elif decl.default is None:
                lines.append(f"# {decl.name} = {toml_value(decl.example if decl.example is not None else '')}")
            else:
                lines.append(f"{decl.name} = {toml_value(decl.default)}")
        lines.append("")
    return "\n".join(lines)
