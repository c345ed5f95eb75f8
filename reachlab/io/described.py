"""Reader of a lab's own sensor export, laid out as a :class:`~reachlab.io.trial_format.TrialFormat` says.

The file is a delimited table with a column-name row (anywhere: ``header_line`` or the first
line after a ``header_after`` marker such as OpenSim's ``endheader``) and no preamble the reader
needs: subject, target and trial come from the file name and the description.  Cells may pack
several numbers comma-separated (OpenSim ``.sto`` quaternions ``"w,x,y,z"`` in a tab-separated
table).  The result is the same :class:`~reachlab.io.SensorTrial` the built-in reader gives, with
the same checks and repairs (:mod:`reachlab.io._sensor_checks`): a description of a
``reachlab-sensor-trial 1`` file's table (ZYX intrinsic Euler angles) gives bit-for-bit the
same arrays.  Other orientation kinds are converted to ZYX intrinsic angles
(:func:`reachlab.rotations.decompose_euler_zyx` of the rotation matrices).  A description may name
any subset of the sensors (e.g. the lower-body IMUs of an OpenSense recording): the trial holds those,
and the joints of the segments without a sensor are held at 0 (:mod:`reachlab.kinematics.angles`).

Units
-----
Converted from the description's ``angle_unit``/``position_unit`` to rad and m (via
:mod:`reachlab.units`); time in s.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np

from reachlab.errors import FileFormatError, ParameterError
from reachlab.io._sensor_checks import check_angle_unit, check_rate, check_rates, check_time, fill_gaps
from reachlab.io._text import detect_delimiter, emit, parse_table, read_lines, split_fields
from reachlab.io.orientation import (
    MATRIX_TOLERANCE,
    euler_matrices,
    matrices_from_cells,
    matrix_deviation,
    quaternion_matrices,
)
from reachlab.io.sensor_format import (
    MAX_ABS_ANGLE_RAD,
    MAX_ABS_POSITION_M,
    OPTIONAL_SENSORS,
    REQUIRED_SENSORS,
    TRANSMITTER_CONVENTIONS,
)
from reachlab.io.sensor_trial import SensorTrial
from reachlab.io.trial_format import TrialFormat, trial_identity
from reachlab.rotations import decompose_euler_zyx
from reachlab.settings import IngestSettings
from reachlab.units import RAD_PER_DEG, angle_factor, length_factor

#: a quaternion whose length is further than this from 1 is not an orientation (after unit conversion)
QUATERNION_NORM_TOLERANCE = 0.1


def read_table(path: Path, fmt: TrialFormat, /) -> tuple[int, list[str], list[int], np.ndarray]:
    """The described table: ``(header row, column names, file rows, data (T, n))``.

    Packed cells (``"w,x,y,z"`` in a table not delimited by commas) are expanded into columns
    ``name[0]``, ``name[1]``, … (as many as the first data row holds).

    Raises
    ------
    FileFormatError
        No column row, empty or duplicate names, wrong field counts, non-numeric cells.
    """
    lines = read_lines(path, expected=f"a delimited table laid out as the format {fmt.name or 'description'} says")
    idx = _header_index(path, fmt, lines)
    delim = fmt.separator
    if delim == "auto":
        delim = detect_delimiter(lines[idx], whitespace_ok=True)
    names = split_fields(lines[idx], delim)
    while names and not names[-1]:
        names.pop()
    first = next((lines[i] for i in range(idx + 1, len(lines)) if lines[i].strip()), "")
    if delim != "," and "," in first:
        names, lines = _expand_packed(path, names, split_fields(first, delim), lines, idx, delim)
    for j, name in enumerate(names):
        if not name or name in names[:j]:
            raise FileFormatError(f"column row: expected unique, non-empty column names, got {name!r} in field "
                                  f"{j + 1}", path=path, row=idx + 1)
    rows, data = parse_table(path, lines, idx, delim, names, header="column row")
    return idx + 1, names, rows, data


def _header_index(path: Path, fmt: TrialFormat, lines: list[str]) -> int:
    if fmt.header_after:
        marker = fmt.header_after.strip().lower()
        at = next((i for i, s in enumerate(lines) if s.strip().rstrip(",\t ").lower() == marker), None)
        idx = None if at is None else next((i for i in range(at + 1, len(lines)) if lines[i].strip()), None)
        if idx is None:
            raise FileFormatError(f"no column row: expected a line {fmt.header_after!r} followed by the column "
                                  f"names (format header_after), got {'no such line' if at is None else 'nothing after it'}",
                                  path=path, row=len(lines))
        return idx
    if fmt.header_line > len(lines) or not lines[fmt.header_line - 1].strip():
        raise FileFormatError(f"no column row: expected the column names in line {fmt.header_line} (format "
                              f"header_line), got {'end of file' if fmt.header_line > len(lines) else 'a blank line'}",
                              path=path, row=min(fmt.header_line, len(lines)))
    return fmt.header_line - 1


def _expand_packed(path, names, cells, lines, idx, delim):
    widths = [c.count(",") + 1 for c in cells]
    if len(widths) != len(names):
        raise FileFormatError(f"first data row: expected {len(names)} fields (as in the column row), got "
                              f"{len(widths)}", path=path, row=idx + 2)
    expanded = [n if w == 1 else f"{n}[{k}]" for n, w in zip(names, widths) for k in range(w)]
    sep = " " if delim is None else delim
    return expanded, lines[:idx + 1] + [s.replace(",", sep) for s in lines[idx + 1:]]


def check_description(fmt: TrialFormat, /) -> TrialFormat:
    """The checks of a sensor-trial description that need no file: one or more sensors, a rotation as
    ``transmitter_to_world`` — run once before any trial is read (a configuration error, not one per trial).

    Raises
    ------
    ParameterError
        Naming the description and the key.
    """
    if not fmt.sensors:
        raise ParameterError(f"format {fmt.name or 'description'}: sensors: expected one or more sensors (the "
                             f"paper's {', '.join(REQUIRED_SENSORS)}, optional {', '.join(OPTIONAL_SENSORS)}), got none")
    _transmitter(fmt)
    return fmt


def _sensor_indices(path, fmt: TrialFormat, index: dict, header_row: int) -> dict[str, tuple[list, list]]:
    """``{sensor: (orientation column indices, position column indices)}``; packed names resolved."""
    check_description(fmt)
    out = {}
    for spec in fmt.sensors:
        names = list(spec.orientation)
        if len(names) == 1 and fmt.width > 1:
            names = [f"{names[0]}[{k}]" for k in range(fmt.width)]
        cols = []
        for name in names + list(spec.position):
            if name not in index:
                shown = ", ".join(list(index)[:12]) + (" ..." if len(index) > 12 else "")
                raise FileFormatError(f"missing column for sensor {spec.sensor!r}: expected {name!r} (format "
                                      f"description), got columns {shown}", path=path, row=header_row, column=name)
            cols.append(index[name])
        out[spec.sensor] = (cols[:len(names)], cols[len(names):])
    return out


def read_described_trial(path, fmt: TrialFormat, /, *, min_samples: int = IngestSettings.min_samples,
                         max_gap_samples: int = IngestSettings.max_gap_samples) -> SensorTrial:
    """Read one sensor trial laid out as ``fmt`` describes.

    Parameters
    ----------
    path : the export file.
    fmt : its :class:`~reachlab.io.trial_format.TrialFormat`.
    min_samples, max_gap_samples : as :func:`reachlab.io.read_sensor_trial`.

    Raises
    ------
    FileFormatError
        Everything :func:`~reachlab.io.read_sensor_trial` rejects, plus a file name that does
        not match ``fmt.file_name``, missing described columns, quaternions far from unit
        length and cells that are not rotation matrices; naming file, row and column.
    ParameterError
        The description names no sensor.

    Units
    -----
    rad, m, s (converted from the description's units).
    """
    path = Path(path)
    subject, target, trial = trial_identity(fmt, path)
    header_row, names, rows, data = read_table(path, fmt)
    if len(rows) < int(min_samples):
        raise FileFormatError(f"trial too short: expected at least min_samples={min_samples} samples, got "
                              f"{len(rows)}", path=path, row=rows[-1] if rows else header_row)
    index = {c: j for j, c in enumerate(names)}
    sensors = _sensor_indices(path, fmt, index, header_row)
    time, rate = _time(path, fmt, data, rows, index, header_row)
    af, lf, notes = angle_factor(fmt.angle_unit), length_factor(fmt.position_unit), []
    _check_physical(path, fmt, data, rows, sensors, names, af, lf)
    used = [(names[j], j) for o, p in sensors.values() for j in o + p]
    fill_gaps(path, data, time, rows, used, max_gap_samples, notes)
    if fmt.orientation == "euler":
        check_angle_unit(path, data, [(names[j], j) for o, _ in sensors.values() for j in o], fmt.angle_unit,
                         row=header_row)
    orientation = {s: _orientation(path, fmt, data, rows, o, names, af) for s, (o, _) in sensors.items()}
    position = {s: data[:, p] * lf if p else np.zeros((time.size, 3)) for s, (_, p) in sensors.items()}
    info = []
    if no_pos := [s for s, (_, p) in sensors.items() if not p]:
        info.append(f"{path}: no position columns for sensor(s) {', '.join(no_pos)}: positions taken as 0 "
                    f"(only the plausibility checks use them)")
    check_rates(path, time, rows, orientation, position, notes)
    emit(notes + info)
    return SensorTrial(path, subject, target, trial, rate, time, orientation, position, "ZYX",
                       _transmitter(fmt), {"format": fmt.name or "described"}, tuple(notes), tuple(info))


def _time(path, fmt: TrialFormat, data, rows, index, header_row) -> tuple[np.ndarray, float]:
    if not fmt.time_column:
        return np.arange(len(rows)) / fmt.rate_hz, fmt.rate_hz
    if fmt.time_column not in index:
        raise FileFormatError(f"missing time column: expected {fmt.time_column!r} (format time_column), got "
                              f"{', '.join(list(index)[:8])}", path=path, row=header_row, column=fmt.time_column)
    time = check_time(path, data[:, index[fmt.time_column]], rows)
    if time.size < 2:
        raise FileFormatError("trial too short: expected at least 2 samples", path=path, row=rows[-1])
    if fmt.rate_hz is None:
        return time, float(1.0 / np.median(np.diff(time)))
    check_rate(path, time, fmt.rate_hz, row=header_row)
    return time, fmt.rate_hz


def _check_physical(path, fmt: TrialFormat, data, rows, sensors, names, af, lf) -> None:
    """Impossible values (raw cells, before gap filling): Euler angles beyond 10 turns even read as
    degrees, infinite values, positions farther than :data:`MAX_ABS_POSITION_M` from the transmitter."""
    found = []
    for o, p in sensors.values():
        with np.errstate(over="ignore", invalid="ignore"):
            cells = data[:, o]
            bad = np.isinf(cells) | (np.abs(cells) * RAD_PER_DEG > MAX_ABS_ANGLE_RAD
                                     if fmt.orientation == "euler" else np.zeros(cells.shape, bool))
            if bad.any():
                k, j = np.argwhere(bad)[0]
                found.append((k, f"impossible orientation value: expected |angle| <= {MAX_ABS_ANGLE_RAD:.4g} rad "
                                 f"(10 full turns) and finite cells, got {cells[k, j]:.6g}", names[o[j]]))
            if p:
                pos = np.where(np.isnan(data[:, p]), 0.0, data[:, p] * lf)
                dist = np.hypot(np.hypot(pos[:, 0], pos[:, 1]), pos[:, 2])
                if (bad_p := ~np.isfinite(pos).all(axis=1) | (dist > MAX_ABS_POSITION_M)).any():
                    k = int(np.flatnonzero(bad_p)[0])
                    found.append((k, f"impossible position: expected a distance from the transmitter <= "
                                     f"{MAX_ABS_POSITION_M:g} m, got {dist[k]:.6g} m", names[p[int(np.argmax(np.abs(pos[k])))]]))
    if found:
        k, msg, column = min(found, key=lambda f: f[0])
        raise FileFormatError(msg, path=path, row=rows[int(k)], column=column)


def _orientation(path, fmt: TrialFormat, data, rows, cols, names, af) -> np.ndarray:
    """ZYX intrinsic angles ``(T, 3)`` rad of one sensor's orientation cells."""
    cells = data[:, cols]
    if fmt.orientation == "euler":
        if fmt.euler_sequence == "ZYX" and fmt.euler_frame == "intrinsic":
            return cells * af   # exactly as the built-in reader
        R = euler_matrices(cells * af, fmt.euler_sequence, intrinsic=fmt.euler_frame == "intrinsic")
    elif fmt.orientation == "quaternion":
        norm = np.linalg.norm(cells, axis=1)
        if (off := np.flatnonzero(np.abs(norm - 1.0) > QUATERNION_NORM_TOLERANCE)).size:
            k = int(off[0])
            raise FileFormatError(f"not a unit quaternion: expected length 1 +/- {QUATERNION_NORM_TOLERANCE:g}, "
                                  f"got {norm[k]:.6g}", path=path, row=rows[k], column=names[cols[0]])
        R = quaternion_matrices(cells, fmt.quaternion_order)
    else:
        dev = matrix_deviation(cells)
        if (off := np.flatnonzero(~(dev <= MATRIX_TOLERANCE))).size:
            k = int(off[0])
            raise FileFormatError(f"not a rotation matrix: expected orthonormal rows and det +1 (max |R·Rᵀ − I| <= "
                                  f"{MATRIX_TOLERANCE:g}), got {dev[k]:.3g}", path=path, row=rows[k],
                                  column=names[cols[0]])
        R = matrices_from_cells(cells)
    return decompose_euler_zyx(R)


def _transmitter(fmt: TrialFormat) -> np.ndarray:
    t2w = fmt.transmitter_to_world
    if isinstance(t2w, str):
        return TRANSMITTER_CONVENTIONS[t2w].copy()
    r = np.array(t2w, dtype=float).reshape(3, 3)
    if np.abs(r @ r.T - np.eye(3)).max() > MATRIX_TOLERANCE or np.linalg.det(r) < 0:
        raise ParameterError(f"format {fmt.name or 'description'}: transmitter_to_world: expected a rotation "
                             f"matrix (orthonormal rows, det +1), got {list(t2w)}")
    return r
