"""Movement onset and target contact from the hand speed.

The reach is the *first* movement of the trial (the return to standing comes later):

1. ``peak``: the first local maximum of hand speed above ``peak_fraction`` (50 %) of the trial's
   maximum speed — the largest sample of the first run of samples above that level.
2. ``onset``: the first sample of the run above ``threshold`` (5 %) × peak speed that contains
   the peak (i.e. the sample after the last one below the threshold before the peak).
3. ``contact``: the first sample below ``threshold`` × peak speed after the peak.

Units
-----
Speeds in m/s (any unit works: only ratios matter); indices are sample numbers (0-based).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachlab.errors import InputShapeError, ParameterError, ReachlabError


class EventError(ReachlabError):
    """Movement onset or target contact cannot be found in a trial."""


class NoMovement(EventError):
    """The hand never moves faster than the floor speed: a quiet-standing (static) trial."""


#: a reach peaks near 1 m/s; a hand slower than this throughout did not move (quiet standing,
#: sensor noise or round-off), whatever the fraction thresholds say
MIN_PEAK_SPEED_M_S = 0.05


@dataclass(frozen=True)
class Events:
    """Sample indices of the reach: ``onset <= peak < contact``; ``peak_speed`` in m/s."""

    onset: int
    peak: int
    contact: int
    peak_speed: float


def detect_events(speed, /, *, threshold: float = 0.05, peak_fraction: float = 0.5,
                  min_peak_speed: float = MIN_PEAK_SPEED_M_S, source=None) -> Events:
    """Onset, peak and contact of the first movement in a hand-speed trace ``(T,)``.

    Raises
    ------
    NoMovement
        The peak speed is below ``min_peak_speed`` (m/s): no reach in the trial.
    EventError
        The speed never falls below the threshold after the peak
        (no contact) or never rises from below it (movement already under way at the start);
        the message names ``source``.

    Units
    -----
    m/s.
    """
    where = f"{source}: " if source is not None else ""
    v = np.asarray(speed, dtype=float)
    if v.ndim != 1 or v.size < 3 or not np.all(np.isfinite(v)):
        raise InputShapeError(f"{where}speed: expected a finite (T,) array with T >= 3, got shape {v.shape}")
    for name, x in (("threshold", threshold), ("peak_fraction", peak_fraction)):
        if not 0 < x < 1:
            raise ParameterError(f"{where}{name}: expected a fraction in (0, 1), got {x!r}")
    vmax = float(v.max())
    if not vmax >= min_peak_speed:
        raise NoMovement(f"{where}no movement: peak hand speed {vmax:.3g} m/s is below the floor of "
                         f"{min_peak_speed:g} m/s (a quiet-standing trial)")
    above = np.flatnonzero(v > peak_fraction * vmax)
    start = int(above[0])
    below_after = np.flatnonzero(v[start:] <= peak_fraction * vmax)
    stop = start + int(below_after[0]) if below_after.size else v.size
    peak = start + int(np.argmax(v[start:stop]))
    level = threshold * float(v[peak])
    before = np.flatnonzero(v[:peak] < level)
    if before.size == 0:
        raise EventError(f"{where}no movement onset: hand speed is above {threshold:.0%} of the peak "
                         f"({level:.4g} m/s) from the first sample to the peak (sample {peak})")
    after = np.flatnonzero(v[peak:] < level)
    if after.size == 0:
        raise EventError(f"{where}no target contact: hand speed stays above {threshold:.0%} of the peak "
                         f"({level:.4g} m/s) from the peak (sample {peak}) to the end of the trial")
    return Events(int(before[-1]) + 1, peak, peak + int(after[0]), float(v[peak]))


def crossing_time(t, v, i: int, level: float, /) -> float:
    """The time between samples ``i − 1`` and ``i`` where ``v`` crosses ``level`` (linear interpolation, clipped to
    that interval; ``t[i]`` at the first sample or on a flat step): an event of :func:`detect_events` (the first
    sample at or above the level, or the first below it) placed between samples.

    Units
    -----
    As ``t``.
    """
    if i <= 0 or v[i] == v[i - 1]:
        return float(t[i])
    return float(t[i - 1] + np.clip((level - v[i - 1]) / (v[i] - v[i - 1]), 0.0, 1.0) * (t[i] - t[i - 1]))
