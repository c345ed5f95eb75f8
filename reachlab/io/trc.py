"""Reader and writer for TRC marker files (Motion Analysis / OpenSim ``.trc``).

Layout (tab-separated)::

    PathFileType  4  (X/Y/Z)  name.trc
    DataRate  CameraRate  NumFrames  NumMarkers  Units  OrigDataRate  OrigDataStartFrame  OrigNumFrames
    60.0      60.0        73         31          mm     60.0          1                   73
    Frame#    Time        Sternum              R.Acromium    ...
                          X1  Y1  Z1           X2  Y2  Z2    ...
    (blank line)
    1         0.0         670.76  1396.1  -25.1  ...

See ``docs/formats.md``.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from reachlab.errors import FileFormatError, InputShapeError, ParameterError
from reachlab.io._text import detect_delimiter, emit, parse_table, read_lines, split_fields
from reachlab.io.atomic import write_text
from reachlab.io.force_plates import axis_mapping, map_axes
from reachlab.units import length_factor

#: Header keys written by :func:`write_trc` (and by OpenSim and Cortex), in order.
HEADER_KEYS = ("DataRate", "CameraRate", "NumFrames", "NumMarkers", "Units", "OrigDataRate",
               "OrigDataStartFrame", "OrigNumFrames")
#: Relative disagreement between ``DataRate`` and the time column above which the reader warns.
RATE_TOLERANCE = 0.01
_EXPECTED = "a TRC marker file ('PathFileType' line, DataRate/Units header, 'Frame#  Time  <markers>' row)"


@dataclass(frozen=True, eq=False)
class TRCFile:
    """Contents of a TRC file, in SI units.

    Attributes
    ----------
    path : Path or None
    marker_labels : tuple of str
    rate_hz : float
        ``DataRate`` of the header.
    frame : ndarray of int (F,)
        The ``Frame#`` column.
    time_s : ndarray (F,)
        The ``Time`` column, strictly increasing.
    markers : ndarray (F, M, 3)
        Positions, m, after the reader's axis mapping; NaN where a coordinate is blank.
    header : dict[str, str]
        The header's key/value pairs as text (``Units`` is the file's unit).
    warnings : tuple of str

    Units
    -----
    s, Hz, m (converted from the header's ``Units``: mm, cm or m).
    """

    path: Path | None
    marker_labels: tuple[str, ...]
    rate_hz: float
    frame: np.ndarray
    time_s: np.ndarray
    markers: np.ndarray
    header: dict = field(default_factory=dict)
    warnings: tuple[str, ...] = ()

    def __post_init__(self):
        m = np.asarray(self.markers, dtype=float)
        n = np.asarray(self.time_s).size
        if m.shape != (n, len(self.marker_labels), 3) or np.asarray(self.frame).shape != (n,):
            raise InputShapeError(f"TRC markers: expected shape ({n}, {len(self.marker_labels)}, 3) and frame "
                                  f"({n},), got {m.shape} and {np.asarray(self.frame).shape}")
        if not (np.isfinite(self.rate_hz) and self.rate_hz > 0):
            raise ParameterError(f"TRC rate_hz: expected a finite rate > 0 Hz, got {self.rate_hz!r}")
        object.__setattr__(self, "markers", m)

    def marker(self, label: str) -> np.ndarray:
        """``(F, 3)`` positions of one marker, m (:class:`ParameterError` for an unknown label)."""
        if label not in self.marker_labels:
            raise ParameterError(f"marker: expected one of {', '.join(self.marker_labels)}, got {label!r}")
        return self.markers[:, self.marker_labels.index(label)]

    def to_frame(self) -> pd.DataFrame:
        """Long table ``frame, time_s, marker, x_m, y_m, z_m`` (:func:`markers_to_frame`)."""
        return markers_to_frame(self.time_s, self.marker_labels, self.markers, frames=self.frame)


def markers_to_frame(time_s, labels, markers_m, /, *, frames=None) -> pd.DataFrame:
    """Marker trajectories as a long table, one row per frame and marker (frame-major).

    Parameters
    ----------
    time_s : array (F,)
    labels : sequence of str (M,)
    markers_m : array (F, M, 3)
    frames : array of int (F,), keyword-only
        Frame numbers; default ``0 … F-1``.

    Returns
    -------
    pandas.DataFrame
        Columns ``frame, time_s, marker, x_m, y_m, z_m``.

    Units
    -----
    s, m.
    """
    m = np.asarray(markers_m, dtype=float)
    t = np.asarray(time_s, dtype=float)
    if m.ndim != 3 or m.shape[0] != t.size or m.shape[1] != len(labels) or m.shape[2] != 3:
        raise InputShapeError(f"markers_m: expected shape ({t.size}, {len(labels)}, 3), got {m.shape}")
    f = np.arange(t.size) if frames is None else np.asarray(frames)
    n_m = len(labels)
    flat = m.reshape(-1, 3)
    return pd.DataFrame({"frame": np.repeat(f, n_m), "time_s": np.repeat(t, n_m),
                         "marker": np.tile(np.asarray(labels, dtype=object), t.size),
                         "x_m": flat[:, 0], "y_m": flat[:, 1], "z_m": flat[:, 2]})


def read_trc(path, /, *, frame: str = "file") -> TRCFile:
    """Read a TRC marker file.

    Parameters
    ----------
    path : str or Path
    frame : {"file", "opensim"}, keyword-only
        Axis mapping (:data:`reachlab.io.force_plates.AXIS_MAPPINGS`): ``"file"`` (default) keeps the
        file's axes; ``"opensim"`` maps a y-up OpenSim file to reachlab's z-up world.

    Returns
    -------
    TRCFile

    Raises
    ------
    FileFormatError
        No ``PathFileType`` line, header keys and values that do not pair up, missing or bad
        ``DataRate``/``Units``, no ``Frame#``/``Time`` marker row, duplicate labels, a row with fewer
        fields than ``2 + 3 × markers`` or too many, non-numeric cells, missing or non-increasing
        time, non-integer frame numbers, no data; names file, row and column.  ``NumFrames`` or
        ``NumMarkers`` that disagree with the table, or a ``DataRate`` more than 1 % from the time
        column's mean rate, only warn.

    Units
    -----
    Positions converted from ``Units`` (mm, cm, m) to m via :mod:`reachlab.units`; time in s.
    Blank coordinates (and ``nan``) become NaN; trailing tabs are ignored.
    """
    path = Path(path)
    rot = axis_mapping(frame)
    lines = read_lines(path, expected=_EXPECTED)
    header, start = _read_header(path, lines)
    factor, rate = _units_and_rate(path, header)
    delim, labels, n_header = _read_labels(path, lines, start)
    columns = ["Frame#", "Time"] + [f"{lab}.{a}" for lab in labels for a in "XYZ"]
    rows, data = parse_table(path, lines, n_header, delim, columns, header="marker row")
    if not rows:
        raise FileFormatError("no data rows: expected at least one frame after the marker row",
                              path=path, row=n_header + 1)
    frames, time = _check_index(path, rows, data)
    markers = map_axes(data[:, 2:].reshape(len(rows), len(labels), 3) * factor, rot)
    notes = _notes(path, header, len(rows), len(labels), rate, time)
    emit(notes)
    return TRCFile(path, tuple(labels), rate, frames, time, markers, header, tuple(notes))


def _read_header(path: Path, lines: list[str]) -> tuple[dict[str, str], int]:
    """``PathFileType`` line, header keys and values → (header, index of the marker row)."""
    if not lines[0].strip().lower().startswith("pathfiletype"):
        raise FileFormatError(f"first line: expected 'PathFileType ...', got {lines[0].strip()[:40]!r}",
                              path=path, row=1)
    if len(lines) < 4:
        raise FileFormatError("header: expected a key row, a value row and a marker row after 'PathFileType', "
                              f"got {len(lines) - 1} more line(s)", path=path, row=len(lines))
    delim = detect_delimiter(lines[1], whitespace_ok=True)
    keys = [k for k in split_fields(lines[1], delim) if k]
    values = split_fields(lines[2], delim)
    while len(values) > len(keys) and not values[-1]:
        values.pop()
    if len(values) != len(keys):
        raise FileFormatError(f"header values: expected {len(keys)} (one per key of row 2), got {len(values)}",
                              path=path, row=3)
    return dict(zip(keys, values)), 3


def _units_and_rate(path: Path, header: dict[str, str]) -> tuple[float, float]:
    for key in ("DataRate", "Units"):
        if key not in header:
            raise FileFormatError(f"header: expected key {key!r}, got {', '.join(header) or 'none'}", path=path,
                                  row=2)
    try:
        factor = length_factor(header["Units"])
    except ParameterError:
        raise FileFormatError(f"Units: expected mm, cm or m, got {header['Units']!r}", path=path, row=3) from None
    try:
        rate = float(header["DataRate"])
    except ValueError:
        rate = float("nan")
    if not (np.isfinite(rate) and rate > 0):
        raise FileFormatError(f"DataRate: expected a rate > 0 Hz, got {header['DataRate']!r}", path=path, row=3)
    return factor, rate


def _read_labels(path: Path, lines: list[str], start: int) -> tuple[str | None, list[str], int]:
    """Marker row (``Frame#``, ``Time``, labels) → (delimiter, labels, index of the last header line)."""
    delim = detect_delimiter(lines[start], whitespace_ok=True)
    fields = split_fields(lines[start], delim)
    if len(fields) < 2 or fields[0].lower().rstrip("#") != "frame" or fields[1].lower() != "time":
        raise FileFormatError(f"marker row: expected 'Frame#', 'Time' then marker names, got "
                              f"{', '.join(fields[:3])}", path=path, row=start + 1)
    labels = [f for f in fields[2:] if f]
    for j, lab in enumerate(labels):
        if lab in labels[:j]:
            raise FileFormatError(f"marker row: expected unique marker names, got {lab!r} twice",
                                  path=path, row=start + 1, column=lab)
    if not labels:
        raise FileFormatError("marker row: expected at least one marker name after 'Time', got none",
                              path=path, row=start + 1)
    last = start
    if start + 1 < len(lines):
        coords = [f for f in split_fields(lines[start + 1], delim) if f]
        if coords and all(c[:1].upper() in "XYZ" and c[1:].isdigit() for c in coords):
            last = start + 1
    return delim, labels, last


def _check_index(path: Path, rows: list[int], data: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``Frame#`` integers and ``Time`` present and strictly increasing."""
    for j, name in ((0, "Frame#"), (1, "Time")):
        bad = np.flatnonzero(np.isnan(data[:, j]) | ((data[:, j] != np.round(data[:, j])) if j == 0 else False))
        if bad.size:
            what = "an integer frame number" if j == 0 else "a time in s"
            raise FileFormatError(f"expected {what}, got {data[bad[0], j]!r}", path=path, row=rows[bad[0]],
                                  column=name)
    time = data[:, 1].copy()
    step = np.flatnonzero(np.diff(time) <= 0)
    if step.size:
        k = int(step[0])
        raise FileFormatError(f"non-increasing time: expected > {time[k]!r} s (row {rows[k]}), got {time[k + 1]!r} s",
                              path=path, row=rows[k + 1], column="Time")
    return data[:, 0].astype(np.int64), time


def _notes(path: Path, header: dict[str, str], n_rows: int, n_markers: int, rate: float,
           time: np.ndarray) -> list[str]:
    notes = []
    for key, actual, what in (("NumFrames", n_rows, "frames"), ("NumMarkers", n_markers, "markers")):
        if key in header and header[key].strip() != str(actual):
            notes.append(f"{path}: row 3: header says {key}={header[key]} but the table has {actual} {what}; "
                         f"using the table")
    if time.size > 1:
        measured = (time.size - 1) / (time[-1] - time[0])
        if abs(measured - rate) > RATE_TOLERANCE * rate:
            notes.append(f"{path}: row 3: DataRate={rate:g} Hz but the Time column's mean rate is "
                         f"{measured:.6g} Hz; using DataRate")
    return notes


def write_trc(trc: TRCFile, path, /, *, units: str = "mm", comment: str = "") -> Path:
    """Write ``trc`` as a tab-separated TRC file (atomically), readable by :func:`read_trc`.

    Parameters
    ----------
    trc : TRCFile
        Markers in m, world axes (written as they are: no axis mapping).
    path : str or Path
    units : {"mm", "cm", "m"}, keyword-only
        Length unit of the file.
    comment : str, keyword-only
        Free text (one line, no tab) after the file name on the ``PathFileType`` line (e.g. the frame).

    Returns
    -------
    Path

    Units
    -----
    Positions converted from m to ``units``; numbers written with ``repr`` precision; NaN as a blank cell.
    """
    factor = length_factor(units)
    n, labels = trc.time_s.size, trc.marker_labels
    if "\t" in comment or "\n" in comment:
        raise ParameterError(f"comment: expected one line without tabs, got {comment!r}")
    head = [f"PathFileType\t4\t(X/Y/Z)\t{Path(path).name}" + (f"\t{comment}" if comment else ""), "\t".join(HEADER_KEYS),
            "\t".join(map(str, (repr(float(trc.rate_hz)), repr(float(trc.rate_hz)), n, len(labels), units,
                                repr(float(trc.rate_hz)), int(trc.frame[0]) if n else 1, n))),
            "Frame#\tTime\t" + "\t".join(f"{lab}\t\t" for lab in labels).rstrip("\t"),
            "\t\t" + "\t".join(f"X{k}\tY{k}\tZ{k}" for k in range(1, len(labels) + 1)), ""]
    values = trc.markers.reshape(n, -1) / factor
    body = ["\t".join([str(int(f)), repr(float(t))] + ["" if np.isnan(v) else repr(float(v)) for v in row])
            for f, t, row in zip(trc.frame, trc.time_s, values)]
    return write_text(path, "\n".join(head + body) + "\n")
