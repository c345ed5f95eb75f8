"""Trial-format descriptions: a lab's own export, described instead of rewritten.

A :class:`TrialFormat` says where everything is in a plain delimited table: the delimiter, the
column-name row, the time column or the rate, the orientation and position columns of each
sensor (Euler angles in any of the 12 sequences, intrinsic or extrinsic; quaternions; rotation
matrices), units, the transmitter frame, which reachlab sensor (hence body segment) each lab
sensor is, and how subject, target and trial are known (a file-name pattern such as
``"{subject}_{target}_{trial}.tsv"`` and/or fixed values).  It is given as the
``[ingest.format]`` table of ``reachlab.toml`` or as a TOML file of its own (the same keys at
the top level); ``docs/formats.md`` has worked examples.  :data:`BUILTIN` names the built-in
``reachlab-sensor-trial 1`` format, whose files describe themselves in their preamble.

Units
-----
Declared per format (``angle_unit`` deg|rad, ``position_unit`` m|cm|mm); ``rate_hz`` in Hz.
"""
from __future__ import annotations

import re
import tomllib
from dataclasses import dataclass, fields
from pathlib import Path
from typing import Mapping

from reachlab.errors import FileFormatError, ParameterError
from reachlab.io.orientation import ORIENTATION_KINDS, QUATERNION_ORDERS, check_sequence
from reachlab.io.sensor_format import ANGLE_UNITS, POSITION_UNITS, SENSORS, TRANSMITTER_CONVENTIONS
from reachlab.vocabulary import TARGETS

#: the built-in format (read by :func:`reachlab.io.read_sensor_trial`)
BUILTIN = "reachlab-sensor-trial 1"
DELIMITERS = {"\t": "\t", "tab": "\t", ",": ",", "comma": ",", ";": ";", "whitespace": None, "auto": "auto"}
EULER_FRAMES = ("intrinsic", "extrinsic")
#: segment names accepted in place of the sensor names (``pelvis`` → ``sacrum``, ...)
SEGMENT_SENSOR = {"thorax": "t1", "abdomen": "l1", "pelvis": "sacrum"}
_PLACEHOLDER = re.compile(r"\{(subject|target|trial|\*)\}")
_GROUP = {"subject": r"(?P<subject>.+?)", "target": r"(?P<target>.+?)", "trial": r"(?P<trial>\d+)", "*": r".*?"}


@dataclass(frozen=True)
class SensorColumns:
    """The columns of one sensor: ``orientation`` (3, 4 or 9 names, or one name of a cell holding
    the numbers comma-separated, e.g. an OpenSim ``"w,x,y,z"`` cell) and ``position`` (3 names, or none:
    the positions are then taken as 0, which only the plausibility checks use)."""

    sensor: str
    orientation: tuple[str, ...]
    position: tuple[str, ...] = ()


@dataclass(frozen=True)
class TrialFormat:
    """A description of a delimited trial export (see the module docs and ``docs/formats.md``)."""

    name: str = ""
    delimiter: str = "auto"
    header_line: int = 1
    header_after: str = ""
    time_column: str = "time"
    rate_hz: float | None = None
    angle_unit: str = "deg"
    position_unit: str = "m"
    orientation: str = "euler"
    euler_sequence: str = "ZYX"
    euler_frame: str = "intrinsic"
    quaternion_order: str = "wxyz"
    transmitter_to_world: str | tuple = "x_anterior_y_left_z_up"
    file_name: str = "{subject}_{target}_{trial}.*"
    subject: str = ""
    target: str = ""
    trial: int | None = None
    targets: tuple[tuple[str, str], ...] = ()
    sensors: tuple[SensorColumns, ...] = ()

    @property
    def separator(self) -> str | None:
        """The delimiter character (``None``: whitespace, ``"auto"``: detected from the column row)."""
        return DELIMITERS[self.delimiter]

    @property
    def width(self) -> int:
        """Numbers per orientation sample (3, 4 or 9)."""
        return ORIENTATION_KINDS[self.orientation]


def trial_format(table: Mapping, /, *, where: str = "ingest.format") -> TrialFormat:
    """Build and check a :class:`TrialFormat` from a TOML table (``where`` names it in errors).

    Besides the fields of :class:`TrialFormat`, the table may hold ``orientation_columns`` and
    ``position_columns``: templates with ``{label}``, used for sensors given as a plain label
    (``r_shank = "S1"``) instead of a table with ``orientation``/``position`` column lists.

    Raises
    ------
    ParameterError
        Unknown key, wrong type or value, naming ``where.key``.
    """
    if isinstance(table, TrialFormat):
        return table
    if not isinstance(table, Mapping):
        raise ParameterError(f"{where}: expected a table of format keys, got {table!r}")
    data = dict(table)
    templates = {k: data.pop(k, None) for k in ("orientation_columns", "position_columns")}
    known = {f.name for f in fields(TrialFormat)}
    if unknown := sorted(set(data) - known):
        raise ParameterError(f"{where}: unknown key {unknown[0]!r}: expected one of "
                             f"{sorted(known | set(templates))}")
    if "targets" in data:
        data["targets"] = _targets(data["targets"], where)
    data["sensors"] = _sensors(data.get("sensors", {}), templates, where)
    if isinstance(data.get("transmitter_to_world"), list):
        data["transmitter_to_world"] = tuple(data["transmitter_to_world"])
    fmt = TrialFormat(**data)
    _check(fmt, where)
    return fmt


def load_trial_format(path, /) -> TrialFormat:
    """Read a format description from its own TOML file (the keys of ``[ingest.format]`` at the top level).

    Raises
    ------
    FileFormatError
        Missing file or invalid TOML.
    ParameterError
        A bad key or value, naming the file.
    """
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except FileNotFoundError:
        raise FileFormatError("format description not found: expected a TOML file", path=path) from None
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise FileFormatError(f"expected a TOML format description, got: {exc}", path=path) from None
    return trial_format(data, where=str(path))


def _targets(value, where: str) -> tuple[tuple[str, str], ...]:
    if not isinstance(value, Mapping):
        raise ParameterError(f"{where}.targets: expected a table {{lab label = reachlab target}}, got {value!r}")
    for label, target in value.items():
        if target not in TARGETS:
            raise ParameterError(f"{where}.targets.{label}: expected one of {TARGETS}, got {target!r}")
    return tuple((str(k), str(v)) for k, v in value.items())


def _sensors(value, templates: dict, where: str) -> tuple[SensorColumns, ...]:
    if isinstance(value, (tuple, list)) and all(isinstance(s, SensorColumns) for s in value):
        return tuple(value)
    if not isinstance(value, Mapping):
        raise ParameterError(f"{where}.sensors: expected a table {{sensor = columns}}, got {value!r}")
    out = []
    for key, spec in value.items():
        sensor = SEGMENT_SENSOR.get(key, key)
        if sensor not in SENSORS:
            raise ParameterError(f"{where}.sensors.{key}: expected a reachlab sensor ({', '.join(SENSORS)}) or "
                                 f"segment ({', '.join(SEGMENT_SENSOR)}), got {key!r}")
        if isinstance(spec, str):
            cols = {k[:-len("_columns")]: [t.replace("{label}", spec) for t in (tpl or [])]
                    for k, tpl in templates.items()}
        elif isinstance(spec, Mapping) and set(spec) <= {"orientation", "position"}:
            cols = {k: spec.get(k, []) for k in ("orientation", "position")}
        else:
            raise ParameterError(f"{where}.sensors.{key}: expected a label (with orientation_columns/"
                                 f"position_columns templates) or {{orientation = [...], position = [...]}}, "
                                 f"got {spec!r}")
        for k, names in cols.items():
            if isinstance(names, str):
                names = [names]
            if not all(isinstance(n, str) and n for n in names):
                raise ParameterError(f"{where}.sensors.{key}.{k}: expected column names, got {names!r}")
            cols[k] = tuple(names)
        if any(s.sensor == sensor for s in out):
            raise ParameterError(f"{where}.sensors.{key}: sensor {sensor!r} is given twice")
        out.append(SensorColumns(sensor, cols["orientation"], cols["position"]))
    return tuple(sorted(out, key=lambda s: SENSORS.index(s.sensor)))


def _choice(where: str, key: str, value, options) -> None:
    if value not in options:
        raise ParameterError(f"{where}.{key}: expected one of {', '.join(map(repr, options))}, got {value!r}")


def _check(fmt: TrialFormat, where: str) -> None:
    _choice(where, "delimiter", fmt.delimiter, tuple(DELIMITERS))
    _choice(where, "angle_unit", fmt.angle_unit, ANGLE_UNITS)
    _choice(where, "position_unit", fmt.position_unit, POSITION_UNITS)
    _choice(where, "orientation", fmt.orientation, tuple(ORIENTATION_KINDS))
    _choice(where, "euler_frame", fmt.euler_frame, EULER_FRAMES)
    _choice(where, "quaternion_order", fmt.quaternion_order, QUATERNION_ORDERS)
    try:
        object.__setattr__(fmt, "euler_sequence", check_sequence(fmt.euler_sequence))
    except ParameterError as exc:
        raise ParameterError(f"{where}.{exc}") from None
    h = fmt.header_line
    if isinstance(h, bool) or not isinstance(h, int) or h < 0 or (h == 0) == (not fmt.header_after):
        raise ParameterError(f"{where}.header_line: expected the 1-based line of the column names (or 0 with "
                             f"header_after = '<marker line>'), got header_line={h!r}, "
                             f"header_after={fmt.header_after!r}")
    r = fmt.rate_hz
    if r is not None and (isinstance(r, bool) or not isinstance(r, (int, float)) or not r > 0):
        raise ParameterError(f"{where}.rate_hz: expected a positive number of Hz, got {r!r}")
    if r is not None:
        object.__setattr__(fmt, "rate_hz", float(r))
    if not fmt.time_column and r is None:
        raise ParameterError(f"{where}.rate_hz: expected a rate when there is no time_column, got none")
    t2w = fmt.transmitter_to_world
    if not (t2w in TRANSMITTER_CONVENTIONS or (isinstance(t2w, tuple) and len(t2w) == 9)):
        raise ParameterError(f"{where}.transmitter_to_world: expected one of {', '.join(TRANSMITTER_CONVENTIONS)} "
                             f"or 9 numbers (row-major 3x3), got {t2w!r}")
    if fmt.target and fmt.target not in TARGETS:
        raise ParameterError(f"{where}.target: expected one of {TARGETS}, got {fmt.target!r}")
    if fmt.trial is not None and (isinstance(fmt.trial, bool) or not isinstance(fmt.trial, int)):
        raise ParameterError(f"{where}.trial: expected an integer trial number, got {fmt.trial!r}")
    for s in fmt.sensors:
        if len(s.orientation) not in (1, fmt.width) or len(s.position) not in (0, 3):
            raise ParameterError(f"{where}.sensors.{s.sensor}: expected {fmt.width} orientation columns for "
                                 f"orientation = {fmt.orientation!r} (or 1 column of packed cells) and 0 or 3 "
                                 f"position columns, got {len(s.orientation)} and {len(s.position)}")
    file_name_regex(fmt.file_name, where=where)


def file_name_regex(template: str, *, where: str = "ingest.format") -> re.Pattern:
    """Regex of a file-name pattern: ``{subject}``, ``{target}``, ``{trial}`` (digits) and ``{*}`` / ``*`` (anything)."""
    if not isinstance(template, str) or not template:
        raise ParameterError(f"{where}.file_name: expected a pattern such as '{{subject}}_{{target}}_{{trial}}.tsv', "
                             f"got {template!r}")
    parts, pos = [], 0
    for m in _PLACEHOLDER.finditer(template):
        parts += [re.escape(template[pos:m.start()]).replace(r"\*", ".*?"), _GROUP[m.group(1)]]
        pos = m.end()
    parts.append(re.escape(template[pos:]).replace(r"\*", ".*?"))
    try:
        return re.compile("^" + "".join(parts) + "$")
    except re.error as exc:
        raise ParameterError(f"{where}.file_name: {template!r} repeats a placeholder ({exc})") from None


def trial_identity(fmt: TrialFormat, path, /) -> tuple[str, str, int]:
    """``(subject, target, trial)`` of a file: its name matched against ``fmt.file_name``, the fixed
    ``subject``/``target``/``trial`` of the format filling what the name does not give.

    Raises
    ------
    FileFormatError
        The name does not match, the target is unknown (after ``fmt.targets``), or something is not given.
    """
    path = Path(path)
    m = file_name_regex(fmt.file_name).match(path.name)
    if m is None:
        raise FileFormatError(f"file name does not match the format's file_name {fmt.file_name!r}: expected e.g. "
                              f"{_example(fmt.file_name)!r}, got {path.name!r}", path=path)
    got = {k: v for k, v in m.groupdict().items() if v is not None}
    subject = got.get("subject", fmt.subject)
    label = got.get("target", fmt.target)
    target = dict(fmt.targets).get(label, label)
    trial = int(got["trial"]) if "trial" in got else fmt.trial
    if not subject or trial is None:
        raise FileFormatError(f"no {'subject' if not subject else 'trial'}: expected it in the file name "
                              f"({fmt.file_name!r}) or fixed in the format description", path=path)
    if target not in TARGETS:
        mapped = f" (mapped by targets from {label!r})" if label != target else ""
        raise FileFormatError(f"unknown target {target!r}{mapped}: expected one of {TARGETS} — add a "
                              f"targets = {{{label or 'label'} = \"high\", ...}} table to the format", path=path)
    return subject, target, trial


def _example(template: str) -> str:
    return (template.replace("{subject}", "S01").replace("{target}", "high").replace("{trial}", "1")
            .replace("{*}", "x").replace("*", "x"))


def peek_subject(fmt: TrialFormat, path, /) -> str:
    """The subject of a file by its name (``""`` if it cannot be told): for grouping, never raises."""
    m = file_name_regex(fmt.file_name).match(Path(path).name)
    return (m.groupdict().get("subject") if m else None) or fmt.subject
