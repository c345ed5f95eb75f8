"""The shape of a movement: peaks of a speed profile, straightness of a path (the paper's claim C7).

Units
-----
Speeds and positions in any unit (m/s and m in trajectory tables); fractions dimensionless.
"""
from __future__ import annotations

import numpy as np
from scipy.signal import find_peaks

from reachlab.errors import ParameterError

PEAK_FRACTION = 0.1
NOISE_REL = 1e-9


def count_speed_peaks(speed, /, *, peak_fraction: float = PEAK_FRACTION, noise_rel: float = NOISE_REL) -> int:
    """Number of local maxima of a speed profile (see the module docstring's C7 definition).

    Parameters
    ----------
    speed : array_like, shape (T,)
        Hand speed samples, finite.
    peak_fraction : float
        Maxima lower than this fraction of the global peak are ignored.
    noise_rel : float
        Maxima with a prominence ≤ ``noise_rel`` × peak (round-off wiggles,
        plateaus) are ignored.

    Returns
    -------
    int
        Count of qualifying maxima (0 for an all-zero or empty profile); end
        points count when the profile falls away from them.

    Units
    -----
    ``speed`` in any unit (m/s in trajectory tables); fractions dimensionless.
    """
    v = np.asarray(speed, dtype=float).ravel()
    if not np.all(np.isfinite(v)):
        raise ParameterError(f"speed: expected finite values, got {int((~np.isfinite(v)).sum())} non-finite")
    if v.size == 0 or np.max(v) <= 0:
        return 0
    peak = float(np.max(v))
    floor = float(np.min(v)) - peak  # padding makes falling end points peaks
    padded = np.concatenate([[floor], v, [floor]])
    idx, _ = find_peaks(padded, height=peak_fraction * peak, prominence=noise_rel * peak)
    return int(idx.size)


def path_deviation(hand, /) -> tuple[float, float]:
    """Largest perpendicular distance of a path from its start–end chord, and the chord length.

    Parameters
    ----------
    hand : array_like, shape (T, 3)
        Path samples (finite).

    Returns
    -------
    (float, float)
        ``(max_deviation, chord_length)``.

    Units
    -----
    Both in the unit of ``hand`` (m in trajectory tables).
    """
    p = np.asarray(hand, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or p.shape[0] < 2 or not np.all(np.isfinite(p)):
        raise ParameterError(f"hand: expected a finite (T ≥ 2, 3) array, got shape {p.shape}")
    chord = p[-1] - p[0]
    length = float(np.linalg.norm(chord))
    if length == 0.0:
        return float(np.max(np.linalg.norm(p - p[0], axis=1))), 0.0
    dev = np.linalg.norm(np.cross(p - p[0], chord / length), axis=1)
    return float(np.max(dev)), length
