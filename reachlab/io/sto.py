"""Reader for OpenSense orientation ``.sto`` files (one quaternion per sensor and sample).

Layout: header lines (``DataRate=100.000000``, ``DataType=Quaternion``, ``version=3``,
``OpenSimVersion=4.2``) up to ``endheader``, a tab-separated column row ``time  <sensor> …``, then
rows whose sensor cells are ``w,x,y,z`` (scalar first, comma-joined).  See ``docs/formats.md``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from reachlab.errors import FileFormatError, ParameterError
from reachlab.io._text import emit, parse_number, read_lines, split_fields, table_rows
from reachlab.rotations import quaternion_to_matrix

#: A quaternion whose norm differs from 1 by more than this is normalised with a warning.
NORM_TOLERANCE = 1e-3
#: Relative disagreement between ``DataRate`` and the time column above which the reader warns.
RATE_TOLERANCE = 0.01
_EXPECTED = "an OpenSense orientation .sto (header ending 'endheader', 'time' and sensor columns of w,x,y,z cells)"


@dataclass(frozen=True, eq=False)
class OrientationFile:
    """Contents of an OpenSense orientation file.

    Attributes
    ----------
    path : Path or None
    time_s : ndarray (T,)
        Strictly increasing.
    rate_hz : float
        ``DataRate`` of the header (else the time column's mean rate).
    sensors : tuple of str
        Column names after ``time`` (e.g. ``pelvis_imu``).
    quaternions : ndarray (T, S, 4)
        Unit quaternions, scalar first (w, x, y, z), sensor order as :attr:`sensors`.
    header : dict[str, str]
    warnings : tuple of str

    Units
    -----
    s, Hz; quaternions are dimensionless (the sensor's orientation in the file's world frame).
    """

    path: Path | None
    time_s: np.ndarray
    rate_hz: float
    sensors: tuple[str, ...]
    quaternions: np.ndarray
    header: dict = field(default_factory=dict)
    warnings: tuple[str, ...] = ()

    def quaternion(self, sensor: str) -> np.ndarray:
        """``(T, 4)`` unit quaternions (w, x, y, z) of one sensor."""
        return self.quaternions[:, self._index(sensor)]

    def rotation_matrices(self, sensor: str | None = None) -> np.ndarray:
        """Rotation matrices: ``(T, 3, 3)`` of ``sensor``, or ``(T, S, 3, 3)`` of all sensors.

        Uses :func:`reachlab.rotations.quaternion_to_matrix`; ``R @ v`` takes a vector from the sensor
        frame to the world frame.
        """
        q = self.quaternions if sensor is None else self.quaternion(sensor)
        return quaternion_to_matrix(q)

    def to_frame(self) -> pd.DataFrame:
        """Long table ``time_s, sensor, qw, qx, qy, qz``, one row per sample and sensor (time-major)."""
        n, s = self.quaternions.shape[:2]
        flat = self.quaternions.reshape(-1, 4)
        return pd.DataFrame({"time_s": np.repeat(self.time_s, s),
                             "sensor": np.tile(np.asarray(self.sensors, dtype=object), n),
                             "qw": flat[:, 0], "qx": flat[:, 1], "qy": flat[:, 2], "qz": flat[:, 3]})

    def _index(self, sensor: str) -> int:
        if sensor not in self.sensors:
            raise ParameterError(f"sensor: expected one of {', '.join(self.sensors)}, got {sensor!r}")
        return self.sensors.index(sensor)


def read_orientations_sto(path, /) -> OrientationFile:
    """Read an OpenSense orientation ``.sto`` file (quaternions).

    Parameters
    ----------
    path : str or Path

    Returns
    -------
    OrientationFile

    Raises
    ------
    FileFormatError
        No ``endheader``; ``DataType`` other than ``Quaternion``; bad ``DataRate``; no ``time`` column,
        duplicate names; a row with the wrong number of fields; a sensor cell that is not four
        comma-separated finite numbers or has norm 0; a bad time, non-increasing time; no data rows.
        Names file, row and column.  A ``DataRate`` more than 1 % from the time column's rate, or a
        quaternion norm off 1 by more than :data:`NORM_TOLERANCE`, only warns.

    Units
    -----
    Time in s; quaternions normalised to unit length, scalar first.
    """
    path = Path(path)
    lines = read_lines(path, expected=_EXPECTED)
    header, end = _read_header(path, lines)
    name_idx = next((i for i in range(end, len(lines)) if lines[i].strip()), None)
    if name_idx is None:
        raise FileFormatError("missing column row: expected 'time' and sensor names after 'endheader', "
                              "got end of file", path=path, row=len(lines))
    names = _read_names(path, lines[name_idx], name_idx + 1)
    rows, time, quats = _read_rows(path, lines, name_idx, names)
    notes = _normalise(path, quats, rows, names[1:])
    rate = _rate(path, header, time, notes)
    emit(notes)
    return OrientationFile(path, time, rate, tuple(names[1:]), quats, header, tuple(notes))


def _read_header(path: Path, lines: list[str]) -> tuple[dict[str, str], int]:
    """``key=value`` lines up to ``endheader`` → (header, index after it); checks ``DataType``."""
    header: dict[str, str] = {}
    for i, line in enumerate(lines):
        s = line.strip()
        if s.lower() == "endheader":
            data_type = header.get("DataType", "Quaternion")
            if data_type.lower() != "quaternion":
                row = next(j for j, ln in enumerate(lines) if ln.strip().startswith("DataType")) + 1
                raise FileFormatError(f"DataType: expected Quaternion, got {data_type!r}", path=path, row=row)
            return header, i + 1
        key, sep, value = s.partition("=")
        if sep and key.strip():
            header[key.strip()] = value.strip()
    raise FileFormatError("missing 'endheader': expected the header to end with a line 'endheader', "
                          "got end of file", path=path, row=len(lines))


def _read_names(path: Path, line: str, row: int) -> list[str]:
    names = split_fields(line, "\t")
    while names and not names[-1]:
        names.pop()
    if not names or names[0].lower() != "time":
        raise FileFormatError(f"column row: expected 'time' first, then sensor names, got "
                              f"{', '.join(names[:4])}", path=path, row=row)
    for j, name in enumerate(names):
        if not name or name in names[:j]:
            raise FileFormatError(f"column row: expected unique, non-empty names, got {name!r} in field {j + 1}",
                                  path=path, row=row, column=name)
    if len(names) < 2:
        raise FileFormatError("column row: expected at least one sensor after 'time', got none", path=path, row=row)
    return names


def _read_rows(path: Path, lines: list[str], name_idx: int, names: list[str]):
    """Rows → (file rows, time (T,), quaternions (T, S, 4) as written)."""
    rows, times, quats = [], [], []
    for row_no, fields in table_rows(path, lines, name_idx, "\t", len(names), header="column row"):
        t = parse_number(fields[0], allow_missing=False)
        if t is None:
            raise FileFormatError(f"expected a time in s, got {fields[0]!r}", path=path, row=row_no, column=names[0])
        quats.append([_quaternion(path, cell, row_no, name) for cell, name in zip(fields[1:], names[1:])])
        rows.append(row_no)
        times.append(t)
    if not rows:
        raise FileFormatError("no data rows: expected at least one row after the column row",
                              path=path, row=name_idx + 1)
    time = np.array(times)
    step = np.flatnonzero(np.diff(time) <= 0)
    if step.size:
        k = int(step[0])
        raise FileFormatError(f"non-increasing time: expected > {time[k]!r} s (row {rows[k]}), got {time[k + 1]!r} s",
                              path=path, row=rows[k + 1], column=names[0])
    return rows, time, np.array(quats, dtype=float).reshape(len(rows), len(names) - 1, 4)


def _quaternion(path: Path, cell: str, row: int, column: str) -> list[float]:
    parts = cell.split(",")
    values = [parse_number(p, allow_missing=False) for p in parts]
    if len(parts) != 4 or None in values:
        raise FileFormatError(f"quaternion cell: expected 4 comma-separated finite numbers w,x,y,z, got "
                              f"{len(parts)} part(s): {cell[:60]!r}", path=path, row=row, column=column)
    if not any(values):
        raise FileFormatError("quaternion cell: expected a non-zero quaternion, got 0,0,0,0", path=path, row=row,
                              column=column)
    return values


def _normalise(path: Path, quats: np.ndarray, rows: list[int], sensors: list[str]) -> list[str]:
    """Normalise ``quats`` in place; a note per sensor whose norms stray beyond :data:`NORM_TOLERANCE`."""
    norm = np.linalg.norm(quats, axis=-1)
    notes = []
    for j, sensor in enumerate(sensors):
        off = np.flatnonzero(np.abs(norm[:, j] - 1.0) > NORM_TOLERANCE)
        if off.size:
            notes.append(f"{path}: row {rows[off[0]]}, column {sensor!r}: quaternion norm {norm[off[0], j]:.6g} "
                         f"(expected 1 +/- {NORM_TOLERANCE:g}); {off.size} such sample(s) normalised")
    quats /= norm[..., None]
    return notes


def _rate(path: Path, header: dict[str, str], time: np.ndarray, notes: list[str]) -> float:
    measured = (time.size - 1) / (time[-1] - time[0]) if time.size > 1 else float("nan")
    if "DataRate" not in header:
        if not np.isfinite(measured):
            raise FileFormatError("DataRate: expected it in the header for a one-sample file, got none", path=path)
        return float(measured)
    try:
        rate = float(header["DataRate"])
    except ValueError:
        rate = float("nan")
    if not (np.isfinite(rate) and rate > 0):
        raise FileFormatError(f"DataRate: expected a rate > 0 Hz, got {header['DataRate']!r}", path=path)
    if np.isfinite(measured) and abs(measured - rate) > RATE_TOLERANCE * rate:
        notes.append(f"{path}: DataRate={rate:g} Hz but the time column's mean rate is {measured:.6g} Hz; "
                     f"using DataRate")
    return rate
