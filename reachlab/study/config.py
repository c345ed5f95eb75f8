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
from reachlab.simulation.settings import TARGET_PLANES, SimulationSettings, doc_field, simulation_settings

LEGS = ("mean", "right", "left")


_f = doc_field


@dataclass(frozen=True)
class IngestConfig:
    """Settings of ``reachlab ingest`` (section ``[ingest]``); see :data:`FIELD_DOCS`."""

    window: int = _f(61, "Savitzky-Golay window length, samples (odd; the paper's 61 points at 120 Hz)")
    order: int = _f(4, "Savitzky-Golay polynomial order (3..window-1; the paper's 4th order)")
    static_s: float = _f(0.5, "duration of quiet standing at the start of each trial used for the "
                              "sensor-mounting calibration, s")
    static_file: str | None = _f(None, "static-trial file (relative to the input directory, '{subject}' "
                                       "is replaced by the subject id) used for calibration instead of "
                                       "the first static_s of each trial; unset = first static_s",
                                 example="{subject}_static.txt")
    leg: str = _f("mean", "which leg drives the one-leg model: 'mean' of left and right angles, "
                          "'right' or 'left'")
    speed_threshold: float = _f(0.05, "onset/contact threshold as a fraction of the reach's peak hand speed")
    peak_fraction: float = _f(0.5, "the reach's peak is the first local maximum of hand speed above this "
                                   "fraction of the trial's maximum speed (so the return is not taken)")
    max_gap_samples: int = _f(6, "longest run of missing samples repaired by linear interpolation, samples")
    min_samples: int = _f(61, "shortest acceptable trial, samples")
    pattern: str = _f("*.txt", "glob pattern of the sensor-trial files in the input directory")
    subjects_file: str = _f("subjects.csv", "subjects table in the input directory")
    end_effector: str = _f("r_fingertip", "hand landmark: r_fingertip, r_met3 or r_wrist_jc")
    target_plane: str = _f("protocol", "target plane of the hand-to-target distance: 'protocol' (the right hand "
                                       "in the protocol posture) or 'midsagittal' (projected to y = 0)")

    def __post_init__(self):
        _check_int(self, "window", 3)
        _check_int(self, "order", 3)
        _check_int(self, "max_gap_samples", 0)
        _check_int(self, "min_samples", 2)
        if self.window % 2 == 0:
            raise ParameterError(f"ingest.window: expected an odd number of samples, got {self.window}")
        if self.order >= self.window:
            raise ParameterError(f"ingest.order: expected < window ({self.window}), got {self.order}")
        for name, lo, hi in (("static_s", 0.0, None), ("speed_threshold", 0.0, 1.0), ("peak_fraction", 0.0, 1.0)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (v > lo and (hi is None or v < hi)):
                rng = f"in ({lo}, {hi})" if hi is not None else f"> {lo}"
                raise ParameterError(f"ingest.{name}: expected a number {rng}, got {v!r}")
            object.__setattr__(self, name, float(v))
        if self.leg not in LEGS:
            raise ParameterError(f"ingest.leg: expected one of {LEGS}, got {self.leg!r}")
        if self.static_file == "":
            object.__setattr__(self, "static_file", None)
        for name in ("static_file", "pattern", "subjects_file", "end_effector", "target_plane"):
            v = getattr(self, name)
            if v is not None and not isinstance(v, str):
                raise ParameterError(f"ingest.{name}: expected a string, got {v!r}")
        if self.target_plane not in TARGET_PLANES:
            raise ParameterError(f"ingest.target_plane: expected one of {', '.join(TARGET_PLANES)}, "
                                 f"got {self.target_plane!r}")


def _check_int(cfg, name: str, lo: int) -> None:
    v = getattr(cfg, name)
    if isinstance(v, bool) or not isinstance(v, int) or v < lo:
        raise ParameterError(f"{_section_of(cfg)}.{name}: expected an integer >= {lo}, got {v!r}")


def _section_of(cfg) -> str:
    return next((k for k, cls in SECTIONS.items() if isinstance(cfg, cls)), type(cfg).__name__)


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
        object.__setattr__(self, "costs", tuple(self.costs))


#: section name → config dataclass.  Register new sections here and add a field of the same
#: name to :class:`Config`.
SECTIONS: dict[str, type] = {"ingest": IngestConfig, "simulate": SimulateConfig, "compare": CompareConfig}


@dataclass(frozen=True)
class Config:
    """The whole configuration: one attribute per section of :data:`SECTIONS`."""

    ingest: IngestConfig = field(default_factory=IngestConfig)
    simulate: SimulateConfig = field(default_factory=SimulateConfig)
    compare: CompareConfig = field(default_factory=CompareConfig)

    def to_dict(self) -> dict[str, dict[str, Any]]:
        """Plain ``{section: {key: value}}`` (JSON-serialisable; stored in the ingest manifest)."""
        return {name: dataclasses.asdict(getattr(self, name)) for name in SECTIONS if hasattr(self, name)}


def field_docs(section: str = "ingest") -> dict[str, str]:
    """``{field name: one-line doc}`` of a section's dataclass."""
    return {f.name: f.metadata.get("doc", "") for f in dataclasses.fields(SECTIONS[section])}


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
