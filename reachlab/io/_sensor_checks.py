"""Consistency checks and repairs for :mod:`reachlab.io.sensor_trial` (private).

Kept apart so each module stays short; all functions work on raw file values
(before unit conversion) and raise :class:`FileFormatError` naming file/row/column.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np

from reachlab.errors import FileFormatError, InputShapeError, ParameterError, check_finite_array
from reachlab.io._text import rows_text
from reachlab.io.sensor_format import EULER_SEQUENCES, REQUIRED_SENSORS, SENSORS
from reachlab.vocabulary import TARGETS

#: With ``angle_unit: deg``, if every angle cell satisfies |value| <= this (and some
#: column varies) the file is taken to hold radians.  Recorded angles in radians lie in
#: [-pi, pi]; a real degree recording has at least one sensor angle beyond a few degrees
#: (mounting orientations alone put azimuths/rolls far from 0), even in quiet standing.
RADIAN_LIKE_MAX_ABS = 3.2
#: With ``angle_unit: rad``, any |value| above this (2*pi + 0.1) means the file holds degrees.
DEGREE_LIKE_MAX_ABS = 2.0 * math.pi + 0.1
#: Relative tolerance between the preamble ``rate_hz`` and the rate of the time column.
RATE_TOLERANCE = 0.01


def check_time(path, time: np.ndarray, rows: list[int]) -> np.ndarray:
    """Require a complete, strictly increasing time column; return it."""
    missing = np.flatnonzero(np.isnan(time))
    if missing.size:
        raise FileFormatError("missing time value: expected a number in every row",
                              path=path, row=rows[missing[0]], column="time")
    bad = np.flatnonzero(np.diff(time) <= 0)
    if bad.size:
        i = int(bad[0])
        kind = "duplicate time" if time[i + 1] == time[i] else "non-increasing time"
        raise FileFormatError(f"{kind}: expected time > {float(time[i])!r} s (row {rows[i]}), "
                              f"got {float(time[i + 1])!r} s", path=path, row=rows[i + 1], column="time")
    return time.copy()


def check_rate(path, time: np.ndarray, rate_hz: float, *, row: int) -> None:
    """Require ``rate_hz`` to match 1 / median sample interval within :data:`RATE_TOLERANCE`."""
    dt = float(np.median(np.diff(time)))
    measured = 1.0 / dt
    if abs(measured - rate_hz) > RATE_TOLERANCE * rate_hz:
        raise FileFormatError(
            f"rate_hz mismatch: preamble declares {rate_hz:g} Hz but the time column is sampled at "
            f"{measured:.6g} Hz (median interval {dt:.6g} s); expected agreement within "
            f"{RATE_TOLERANCE:.0%}", path=path, row=row, column="time")


def fill_gaps(path, data: np.ndarray, time: np.ndarray, rows: list[int], columns, max_gap: int,
              notes: list[str]) -> None:
    """Interpolate runs of <= ``max_gap`` NaN samples in place; longer runs are an error.

    ``columns`` is a list of ``(name, index)``.  Interior gaps are filled linearly in
    time; gaps touching the start/end repeat the nearest valid sample.  One note per
    repaired column is appended to ``notes``.
    """
    for name, j in columns:
        col = data[:, j]
        nan = np.isnan(col)
        if not nan.any():
            continue
        edges = np.flatnonzero(np.diff(np.concatenate(([0], nan.astype(int), [0]))))
        runs = list(zip(edges[::2], edges[1::2]))
        for a, b in runs:
            if b - a > max_gap or nan.all():
                raise FileFormatError(
                    f"gap of {b - a} consecutive missing samples ({rows_text(rows[a:b])}): expected at most "
                    f"max_gap_samples={max_gap} (shorter gaps are interpolated)",
                    path=path, row=rows[a], column=name)
        col[nan] = np.interp(time[nan], time[~nan], col[~nan])
        where = ", ".join(rows_text(rows[a:b]) for a, b in runs)
        notes.append(f"{path}: column {name!r}: interpolated {int(nan.sum())} missing sample(s) "
                     f"in {len(runs)} gap(s) ({where})")


def check_angle_unit(path, data: np.ndarray, columns, unit: str, *, row: int) -> None:
    """Reject angle values inconsistent with the declared ``angle_unit`` (see module constants)."""
    if not columns:
        return
    block = data[:, [j for _, j in columns]]
    absmax = np.abs(block).max(axis=0)
    k = int(np.argmax(absmax))
    name, biggest = columns[k][0], float(absmax[k])
    varies = bool((np.ptp(block, axis=0) > 0).any())
    if unit == "deg" and biggest <= RADIAN_LIKE_MAX_ABS and varies:
        raise FileFormatError(
            f"angles look like radians: angle_unit is 'deg' but every angle column lies within "
            f"+/-{RADIAN_LIKE_MAX_ABS} (largest |value| {biggest:.4g} in column {name!r}); "
            f"expected degrees — declare 'angle_unit: rad' or export degrees", path=path, row=row,
            column=name)
    if unit == "rad" and biggest > DEGREE_LIKE_MAX_ABS:
        raise FileFormatError(
            f"angles look like degrees: angle_unit is 'rad' but column {name!r} reaches |value| "
            f"{biggest:.4g} > 2*pi; expected radians — declare 'angle_unit: deg'", path=path, row=row,
            column=name)


def validate_trial_fields(trial) -> dict:
    """Check a :class:`SensorTrial`'s fields; return normalised (read-only) values."""

    if not isinstance(trial.subject, str) or not trial.subject.strip() or "\n" in trial.subject:
        raise ParameterError(f"subject: expected a non-empty one-line string, got {trial.subject!r}")
    if trial.target not in TARGETS:
        raise ParameterError(f"target: expected one of {TARGETS}, got {trial.target!r}")
    if isinstance(trial.trial, (bool, str)) or not float(trial.trial).is_integer():
        raise ParameterError(f"trial: expected an integer, got {trial.trial!r}")
    rate = float(trial.rate_hz)
    if not (math.isfinite(rate) and rate > 0):
        raise ParameterError(f"rate_hz: expected a positive finite number, got {trial.rate_hz!r}")
    if trial.euler_sequence not in EULER_SEQUENCES:
        raise ParameterError(f"euler_sequence: expected one of {EULER_SEQUENCES}, got {trial.euler_sequence!r}")
    time = _frozen(check_finite_array("time_s", trial.time_s, ndim=1))
    if time.size == 0 or np.any(np.diff(time) <= 0):
        raise InputShapeError("time_s: expected a non-empty, strictly increasing array")
    names = set(trial.orientation_rad)
    if names != set(trial.position_m):
        raise ParameterError(f"orientation_rad/position_m: expected the same sensors, got "
                             f"{sorted(names)} and {sorted(trial.position_m)}")
    unknown, missing = names - set(SENSORS), set(REQUIRED_SENSORS) - names
    if unknown or missing:
        optional = SENSORS[len(REQUIRED_SENSORS):]
        raise ParameterError(f"sensors: expected {REQUIRED_SENSORS} (+ optional {optional}), "
                             f"got unknown {sorted(unknown)}, missing {sorted(missing)}")
    order = [s for s in SENSORS if s in names]
    shape = (time.size, 3)
    return {
        "path": None if trial.path is None else Path(trial.path),
        "rate_hz": rate, "trial": int(trial.trial), "time_s": time,
        "orientation_rad": {s: _frozen(check_finite_array(f"orientation_rad[{s!r}]",
                                                          trial.orientation_rad[s], shape=shape)) for s in order},
        "position_m": {s: _frozen(check_finite_array(f"position_m[{s!r}]", trial.position_m[s], shape=shape))
                       for s in order},
        "transmitter_to_world": _frozen(check_finite_array("transmitter_to_world", trial.transmitter_to_world,
                                                           shape=(3, 3))),
        "meta": dict(trial.meta), "warnings": tuple(str(w) for w in trial.warnings),
    }


def _frozen(a: np.ndarray) -> np.ndarray:
    a = np.array(a, dtype=float, copy=True)
    a.flags.writeable = False
    return a
