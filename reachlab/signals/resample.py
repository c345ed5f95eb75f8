"""Time normalisation: a curve resampled onto 0–100 % of its movement.

Units
-----
Time in s (only its span matters), movement percentage %, values unchanged.
"""
from __future__ import annotations

import numpy as np

from reachlab.errors import InputShapeError, ParameterError, check_finite_array


def check_n_points(n_points) -> int:
    """``n_points`` as an int ≥ 2, else a :class:`~reachlab.errors.ParameterError` naming it."""
    if isinstance(n_points, bool) or not isinstance(n_points, (int, np.integer)) or n_points < 2:
        raise ParameterError(f"n_points: expected an integer >= 2, got {n_points!r}")
    return int(n_points)


def time_normalise(t, y, /, *, n_points: int = 101) -> tuple[np.ndarray, np.ndarray]:
    """Resample a curve onto 0–100 % of movement time by linear interpolation.

    Parameters
    ----------
    t : array_like, shape (T,)
        Strictly increasing sample times, T >= 2.
    y : array_like, shape (T,) or (T, k)
        Curve values (``k`` channels in columns).
    n_points : int
        Number of output nodes (101 gives 1 % steps).

    Returns
    -------
    pct : numpy.ndarray, shape (n_points,)
        Movement percentage, 0 … 100.
    y_norm : numpy.ndarray, shape (n_points,) or (n_points, k)

    Notes
    -----
    Units: ``t`` in s, ``pct`` in %, ``y_norm`` in the unit of ``y``.
    """
    n_points = check_n_points(n_points)
    t = check_finite_array("t", t, ndim=1)
    y = np.asarray(y, dtype=float)
    if y.ndim not in (1, 2):
        raise InputShapeError(f"y: expected shape (T,) or (T, k), got {y.shape}")
    y = check_finite_array("y", y, shape=(t.size,) + y.shape[1:])
    if t.size < 2 or np.any(np.diff(t) <= 0):
        raise InputShapeError(f"t: expected >= 2 strictly increasing times, got {t.size} samples"
                              + ("" if t.size < 2 else " that are not strictly increasing"))
    pct = np.linspace(0.0, 100.0, n_points)
    tq = t[0] + (t[-1] - t[0]) * pct / 100.0
    if y.ndim == 1:
        return pct, np.interp(tq, t, y)
    return pct, np.column_stack([np.interp(tq, t, y[:, j]) for j in range(y.shape[1])])
