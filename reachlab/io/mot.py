"""Reader for OpenSim motion/storage files (``.mot``, ``.sto``).

Header lines ``key=value`` (``nRows``, ``nColumns``, ``inDegrees``, ``version``,
free text) up to ``endheader``, then a column-name row containing ``time`` and a
numeric table separated by tabs, commas or whitespace (trailing empty fields, as
written by spreadsheet exports, are ignored).  See ``docs/formats.md``.
"""
from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Collection, Mapping

import numpy as np
import pandas as pd

from reachlab.errors import FileFormatError, ParameterError
from reachlab.io._text import detect_delimiter, emit, parse_number, read_lines, split_fields, table_rows
from reachlab.units import deg_to_rad
from reachlab.vocabulary import DOF_NAMES

#: Column names treated as translations (never converted from degrees): OpenSim's
#: ``*_tx/_ty/_tz`` coordinates and anything containing ``trans`` (e.g. ``box_transX``).
TRANSLATIONAL_PATTERN = re.compile(r"(^|_)t[xyz]$|trans", re.IGNORECASE)
_EXPECTED = "OpenSim header lines ending in 'endheader', a column row with 'time' and a numeric table"


@dataclass(frozen=True, eq=False)
class MotionFile:
    """Contents of an OpenSim ``.mot``/``.sto`` file, in SI units.

    Attributes
    ----------
    path : Path or None
        Source file.
    time_s : ndarray (T,)
        The ``time`` column, strictly increasing.
    columns : pandas.DataFrame (T, n)
        All other columns in file order; rotational columns in rad.
    header : dict[str, str]
        ``key=value`` header entries as text; the first free-text line is stored
        under ``"name"``, further free text under ``"description"``.
    warnings : tuple of str
        Problems that did not stop reading (e.g. ``nRows`` disagrees with the table).
    translational : tuple of str
        Columns left unconverted because they are translations (m).
    mapping : dict[str, str] or None
        Default ``{column: DoF name}`` for :meth:`joint_angles` (given to :func:`read_mot`).

    Notes
    -----
    Units: s; rad for rotational columns (converted from degrees when the header
    says ``inDegrees=yes``); m for translational columns; other columns as in the file.
    """

    path: Path | None
    time_s: np.ndarray
    columns: pd.DataFrame
    header: dict = field(default_factory=dict)
    warnings: tuple[str, ...] = ()
    translational: tuple[str, ...] = ()
    mapping: dict | None = None

    def joint_angles(self, mapping: Mapping[str, str] | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Joint angles in reachlab DoF order.

        Parameters
        ----------
        mapping : dict[str, str], optional
            ``{file column: reachlab DoF name}`` (see ``reachlab.body.joints.DOF_NAMES``);
            defaults to the mapping given to :func:`read_mot`.  Unmapped DoFs are 0.

        Returns
        -------
        time_s : ndarray (T,)
        q : ndarray (T, 36)

        Raises
        ------
        ParameterError
            No mapping, unknown DoF name, a DoF given twice, or a translational column.
        FileFormatError
            A mapped column is absent from the file or contains NaN.

        Notes
        -----
        Units: s and rad.  Values are copied as they are (no sign flips or offsets).
        """
        mapping = self.mapping if mapping is None else mapping
        if mapping is None:
            raise ParameterError("mapping: expected {file column: DoF name}, got None "
                                 "(pass it here or to read_mot)")
        dofs = _dof_names()
        _check_mapping(self, mapping, dofs)
        q = np.zeros((self.time_s.size, len(dofs)))
        for column, dof in mapping.items():
            values = self.columns[column].to_numpy(dtype=float)
            if np.isnan(values).any():
                k = int(np.flatnonzero(np.isnan(values))[0])
                raise FileFormatError(f"mapped column contains NaN at sample {k} "
                                      f"(time {float(self.time_s[k])!r} s): expected finite angles for "
                                      f"DoF {dof!r}", path=self.path, column=column)
            q[:, dofs.index(dof)] = values
        return self.time_s.copy(), q


def _dof_names() -> list[str]:
    return list(DOF_NAMES)


def _check_mapping(motion: MotionFile, mapping: Mapping[str, str], dofs: list[str]) -> None:
    seen: dict[str, str] = {}
    for column, dof in mapping.items():
        if column not in motion.columns.columns:
            raise FileFormatError(f"mapping names column {column!r}: expected one of "
                                  f"{', '.join(motion.columns.columns)}, got no such column",
                                  path=motion.path, column=column)
        if dof not in dofs:
            raise ParameterError(f"mapping[{column!r}]: unknown DoF name, expected one of {dofs}, "
                                 f"got {dof!r}")
        if dof in seen:
            raise ParameterError(f"mapping: DoF {dof!r} given for both {seen[dof]!r} and {column!r}")
        if column in motion.translational:
            raise ParameterError(f"mapping[{column!r}]: column is translational (m), cannot feed angle {dof!r}")
        seen[dof] = column


def read_mot(path, /, *, mapping: Mapping[str, str] | None = None,
             translational: Collection[str] | None = None) -> MotionFile:
    """Read an OpenSim ``.mot`` or ``.sto`` file.

    Parameters
    ----------
    path : str or Path
    mapping : dict[str, str], keyword-only
        Default ``{column: DoF name}`` for :meth:`MotionFile.joint_angles`; checked now.
    translational : collection of str, keyword-only
        Columns never converted from degrees; default: names matching
        :data:`TRANSLATIONAL_PATTERN` (``*_tx``, ``*_ty``, ``*_tz``, ``*trans*``).

    Returns
    -------
    MotionFile

    Raises
    ------
    FileFormatError
        No ``endheader``, no ``time`` column, non-numeric cell, short row, bad
        ``inDegrees``, non-increasing time, no data; names file, row and column.
        Header ``nRows``/``nColumns`` that disagree with the table only warn.

    Notes
    -----
    Units: time in s; with ``inDegrees=yes`` rotational columns are converted to
    rad via :mod:`reachlab.units`; translational columns stay in m.  A missing
    ``inDegrees`` warns and is taken as ``no``.
    """
    path = Path(path)
    lines = read_lines(path, expected=_EXPECTED)
    header, rows_of = _read_header(path, lines)
    name_idx = next((i for i in range(rows_of["endheader"], len(lines)) if lines[i].strip()), None)
    if name_idx is None:
        raise FileFormatError("missing column row: expected column names (with 'time') after "
                              "'endheader', got end of file", path=path, row=len(lines))
    delim, names = _read_names(path, lines[name_idx], name_idx + 1)
    rows, data = _read_table(path, lines, name_idx, delim, names)
    notes = _check_counts(path, header, rows_of, len(rows), len(names))
    in_degrees = _in_degrees(path, header, rows_of, notes)
    t = names.index(next(n for n in names if n.lower() == "time"))
    time = data[:, t]
    _check_time(path, time, rows, names[t])
    others = [n for j, n in enumerate(names) if j != t]
    unknown = sorted(set(translational or ()) - set(others))
    if unknown:
        raise ParameterError(f"translational: expected column names of {path}, got unknown {unknown}")
    columns = pd.DataFrame(np.delete(data, t, axis=1), columns=others)
    trans = tuple(n for n in others if (n in translational if translational is not None
                                          else TRANSLATIONAL_PATTERN.search(n)))
    if in_degrees:
        for n in others:
            if n not in trans:
                columns[n] = deg_to_rad(columns[n].to_numpy())
    nan_cols = [n for n in others if columns[n].isna().any()]
    if nan_cols:
        notes.append(f"{path}: NaN values in column(s) {', '.join(nan_cols)}")
    motion = MotionFile(path, time.copy(), columns, header, tuple(notes), trans,
                        None if mapping is None else dict(mapping))
    if mapping is not None:
        _check_mapping(motion, mapping, _dof_names())
    emit(notes)
    return motion


def _read_header(path: Path, lines: list[str]) -> tuple[dict[str, str], dict[str, int]]:
    """Parse lines up to ``endheader`` → (header, {key: row}); ``rows['endheader']`` = its row."""
    header: dict[str, str] = {}
    rows: dict[str, int] = {}
    for i, line in enumerate(lines):
        s = line.strip().rstrip(",\t ").strip()
        if s.lower() == "endheader":
            rows["endheader"] = i + 1
            return header, rows
        key, sep, value = s.partition("=")
        if sep and key.strip():
            header[key.strip()] = value.strip()
            rows[key.strip()] = i + 1
        elif s:
            if "name" in header:
                header["description"] = "\n".join(filter(None, [header.get("description"), s]))
            else:
                header["name"] = s
    raise FileFormatError("missing 'endheader': expected the header to end with a line 'endheader', "
                          "got end of file", path=path, row=len(lines))


def _read_names(path: Path, line: str, row: int) -> tuple[str | None, list[str]]:
    delim = detect_delimiter(line, whitespace_ok=True)
    names = split_fields(line, delim)
    while names and not names[-1]:
        names.pop()
    for j, name in enumerate(names):
        if not name or name in names[:j]:
            raise FileFormatError(f"column row: expected unique, non-empty names, got {name!r} in field {j + 1}",
                                  path=path, row=row, column=name)
    if not any(n.lower() == "time" for n in names):
        raise FileFormatError(f"missing 'time' column: expected it in the column row, got "
                              f"{', '.join(names[:8])}{' ...' if len(names) > 8 else ''}",
                              path=path, row=row, column="time")
    return delim, names


def _read_table(path: Path, lines: list[str], name_idx: int, delim: str | None,
                names: list[str]) -> tuple[list[int], np.ndarray]:
    rows, values = [], []
    for row_no, fields in table_rows(path, lines, name_idx, delim, len(names), header="column row"):
        row = []
        for j, cell in enumerate(fields):
            v = parse_number(cell, allow_missing=cell.lower().lstrip("+-") == "nan")
            if v is None:
                raise FileFormatError(f"non-numeric cell: expected a number, got {cell!r}",
                                      path=path, row=row_no, column=names[j])
            row.append(v)
        rows.append(row_no)
        values.append(row)
    if not rows:
        raise FileFormatError("no data rows: expected at least one row after the column row",
                              path=path, row=name_idx + 1)
    return rows, np.array(values, dtype=float)


def _check_counts(path, header, rows_of, n_rows: int, n_cols: int) -> list[str]:
    """Warn (don't fail) when header ``nRows``/``nColumns`` disagree with the table."""
    notes = []
    for key, actual, what in (("nRows", n_rows, "data rows"), ("nColumns", n_cols, "columns")):
        if key in header and header[key] != str(actual):
            notes.append(f"{path}: row {rows_of[key]}: header says {key}={header[key]} but the table has "
                         f"{actual} {what}; using the table")
    return notes


def _in_degrees(path, header, rows_of, notes: list[str]) -> bool:
    if "inDegrees" not in header:
        notes.append(f"{path}: header has no inDegrees; assuming the angles are in radians")
        return False
    value = header["inDegrees"].lower()
    if value not in ("yes", "no"):
        raise FileFormatError(f"inDegrees: expected yes or no, got {header['inDegrees']!r}",
                              path=path, row=rows_of["inDegrees"])
    return value == "yes"


def _check_time(path, time: np.ndarray, rows: list[int], name: str) -> None:
    if np.isnan(time).any():
        k = int(np.flatnonzero(np.isnan(time))[0])
        raise FileFormatError("missing time value: expected a number", path=path, row=rows[k], column=name)
    bad = np.flatnonzero(np.diff(time) <= 0)
    if bad.size:
        k = int(bad[0])
        raise FileFormatError(f"non-increasing time: expected time > {float(time[k])!r} s (row {rows[k]}), got "
                              f"{float(time[k + 1])!r} s", path=path, row=rows[k + 1], column=name)
