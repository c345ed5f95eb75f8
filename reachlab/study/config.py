"""Configuration: frozen dataclasses per section, read from a ``reachlab.toml`` file.

A configuration file has one TOML table per section (``[ingest]`` today; the lead adds
``[simulate]`` and others by registering them in :data:`SECTIONS`).  Every field carries a
one-line documentation string in its dataclass metadata (``doc``), which
:func:`default_toml` renders as comments, so ``reachlab init`` can write a commented file
with every setting.

Example::

    [ingest]
    window = 61          # Savitzky-Golay window length, samples (odd)
    leg = "mean"

Units
-----
Each field's unit is in its name or its doc (s, samples, fraction of peak speed).
"""
from __future__ import annotations

import dataclasses
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from reachlab.errors import ParameterError, ReachlabError
from reachlab.fields import doc_field
from reachlab.fields import field_docs as _class_docs
from reachlab.ingest.settings import IngestConfig
from reachlab.simulation.settings import SimulationSettings, simulation_settings
from reachlab.study.fit_settings import FitSettings

_f = doc_field


@dataclass(frozen=True)
class SimulateConfig(SimulationSettings):
    """Section ``[simulate]``: the :class:`~reachlab.simulation.settings.SimulationSettings` plus the simulated subject."""

    mass_kg: float = _f(68.59, "simulated body mass, kg (the paper's mean subject)")
    height_m: float = _f(1.6912, "simulated stature, m")
    sex: str = _f("mixed", "'male', 'female' or 'mixed' (de Leva tables weighted 7:8 as in the paper)")

    def __post_init__(self):
        super().__post_init__()
        for name in ("mass_kg", "height_m"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not v > 0:
                raise ParameterError(f"simulate.{name}: expected a positive number, got {v!r}")
        if self.sex not in ("male", "female", "mixed"):
            raise ParameterError(f"simulate.sex: expected 'male', 'female' or 'mixed', got {self.sex!r}")

    @property
    def settings(self) -> SimulationSettings:
        """The simulation settings alone (no subject)."""
        return simulation_settings(self)


@dataclass(frozen=True)
class CompareConfig:
    """Settings of ``reachlab compare`` (section ``[compare]``)."""

    reference: str = _f("paper", "experimental reference: an ingest output directory, or 'paper' (the "
                                 "paper's published mean ± SEM)")
    costs: list = _f((), "extra costs compared with the paper's four, e.g. [\"error+examples/costs/"
                         "discomfort.py:JointDiscomfort\"]")
    correction: str = _f("none", "multiple-comparison correction per table: 'none', 'holm' or 'fdr'")
    alpha: float = _f(0.05, "significance level of the t-tests")

    def __post_init__(self):
        if self.correction not in ("none", "holm", "fdr"):
            raise ParameterError(f"compare.correction: expected 'none', 'holm' or 'fdr', got {self.correction!r}")
        if not (isinstance(self.alpha, (int, float)) and 0 < self.alpha < 1):
            raise ParameterError(f"compare.alpha: expected a number in (0, 1), got {self.alpha!r}")
        if isinstance(self.costs, str) or not isinstance(self.costs, (list, tuple)) or not all(
                isinstance(c, str) and c.strip() for c in self.costs):
            raise ParameterError(f"compare.costs: expected a list of cost names such as [\"torque\"], got {self.costs!r}")
        if not isinstance(self.reference, str) or not self.reference.strip():
            raise ParameterError(f"compare.reference: expected 'paper' or an ingest output directory, got "
                                 f"{self.reference!r}")
        object.__setattr__(self, "costs", tuple(self.costs))


#: section name → config dataclass.  Register new sections here and add a field of the same
#: name to :class:`Config`.
SECTIONS: dict[str, type] = {"ingest": IngestConfig, "simulate": SimulateConfig, "compare": CompareConfig,
                             "fit": FitSettings}


@dataclass(frozen=True)
class Config:
    """The whole configuration: one attribute per section of :data:`SECTIONS`."""

    ingest: IngestConfig = field(default_factory=IngestConfig)
    simulate: SimulateConfig = field(default_factory=SimulateConfig)
    compare: CompareConfig = field(default_factory=CompareConfig)
    fit: FitSettings = field(default_factory=FitSettings)

    def to_dict(self) -> dict[str, dict[str, Any]]:
        """Plain ``{section: {key: value}}`` (JSON-serialisable; stored in the ingest manifest)."""
        return {name: dataclasses.asdict(getattr(self, name)) for name in SECTIONS if hasattr(self, name)}


def field_docs(section: str = "ingest") -> dict[str, str]:
    """``{field name: one-line doc}`` of a section's dataclass."""
    return _class_docs(SECTIONS[section])


#: ``{section: {field: doc}}`` for every registered section.
FIELD_DOCS = {name: field_docs(name) for name in SECTIONS}


def load_config(path=None) -> Config:
    """Read a ``reachlab.toml`` file (``None``: all defaults).

    Raises
    ------
    ReachlabError
        Unreadable TOML, an unknown section or key (naming the key and the file), or a value
        out of range (naming ``section.key`` and the file).
    """
    if path is None:
        return Config()
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise ParameterError(f"config: file {path} does not exist") from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ReachlabError(f"{path}: expected valid TOML, got: {exc}") from None
    sections = {}
    for name, table in data.items():
        if name not in SECTIONS:
            raise ParameterError(f"{path}: unknown section [{name}]: expected one of {sorted(SECTIONS)}")
        if not isinstance(table, dict):
            raise ParameterError(f"{path}: key {name!r}: expected a [{name}] table, got {table!r}")
        known = {f.name for f in dataclasses.fields(SECTIONS[name])}
        for key in table:
            if key not in known:
                raise ParameterError(f"{path}: unknown key {key!r} in [{name}]: expected one of {sorted(known)}")
        try:
            sections[name] = SECTIONS[name](**table)
        except ReachlabError as exc:
            raise ParameterError(f"{path}: {exc}") from None
    return Config(**sections)


def _toml_value(v) -> str:
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_toml_value(x) for x in v) + "]"
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return '"' + v.replace("\\", "\\\\").replace('"', '\\"') + '"'
    return repr(v)


def default_toml() -> str:
    """A commented ``reachlab.toml`` with every setting of every section at its default."""
    lines = ["# reachlab configuration (TOML). Every setting is shown with its default value.", ""]
    for name, cls in SECTIONS.items():
        lines.append(f"[{name}]")
        for f in dataclasses.fields(cls):
            lines.append(f"# {f.metadata.get('doc', '')}")
            default = f.default if f.default is not dataclasses.MISSING else f.default_factory()
            if default is None:
                lines.append(f"# {f.name} = {_toml_value(f.metadata.get('example', ''))}")
            else:
                lines.append(f"{f.name} = {_toml_value(default)}")
        lines.append("")
    return "\n".join(lines)
