"""The one place where non-SI units are converted.

reachlab computes in SI (m, s, rad, N·m, W, kg).  Degrees, millimetres and
centimetres appear only at the edges (file readers, tables, figures) and are
converted here.
"""
from __future__ import annotations

import numpy as np

from reachlab.errors import ParameterError

DEG_PER_RAD = 180.0 / np.pi
RAD_PER_DEG = np.pi / 180.0
MM_PER_M = 1000.0
CM_PER_M = 100.0

_LENGTH_TO_M = {"m": 1.0, "cm": 1.0 / CM_PER_M, "mm": 1.0 / MM_PER_M}
_ANGLE_TO_RAD = {"rad": 1.0, "deg": RAD_PER_DEG, "degrees": RAD_PER_DEG, "radians": 1.0}


def deg_to_rad(x):
    """Degrees → radians.

    Examples
    --------
    >>> float(deg_to_rad(180.0))
    3.141592653589793
    """
    return np.asarray(x, dtype=float) * RAD_PER_DEG


def rad_to_deg(x):
    """Radians → degrees."""
    return np.asarray(x, dtype=float) * DEG_PER_RAD


def m_to_mm(x):
    """Metres → millimetres."""
    return np.asarray(x, dtype=float) * MM_PER_M


def mm_to_m(x):
    """Millimetres → metres.

    Examples
    --------
    >>> float(mm_to_m(25.0))
    0.025
    """
    return np.asarray(x, dtype=float) / MM_PER_M


def m_to_cm(x):
    """Metres → centimetres."""
    return np.asarray(x, dtype=float) * CM_PER_M


def length_factor(unit: str) -> float:
    """Factor converting ``unit`` (m, cm, mm) to metres.

    Examples
    --------
    >>> length_factor("cm"), length_factor(" MM ")
    (0.01, 0.001)
    """
    try:
        return _LENGTH_TO_M[unit.strip().lower()]
    except KeyError:
        raise ParameterError(f"length unit: expected one of {sorted(_LENGTH_TO_M)}, got {unit!r}") from None


def angle_factor(unit: str) -> float:
    """Factor converting ``unit`` (deg, rad) to radians."""
    try:
        return _ANGLE_TO_RAD[unit.strip().lower()]
    except KeyError:
        raise ParameterError(f"angle unit: expected one of {sorted(_ANGLE_TO_RAD)}, got {unit!r}") from None
