"""Static calibration: each sensor's fixed mounting rotation from a quiet-standing window.

In neutral standing every segment frame is aligned with the world (all joint angles 0).  The
mounting rotation ``M`` of a sensor (segment = sensor · M) is therefore the inverse of the
sensor's mean world orientation during quiet standing: ``M = R̄_wsᵀ``.  The mean of the
window's rotations is the projection of their arithmetic mean onto SO(3) (SVD; the chordal
L2 mean).

Units
-----
s (window), rotation matrices.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachlab.errors import InputShapeError, ParameterError
from reachlab.kinematics.sensors import sensor_world_rotations


def mean_rotation(R, /) -> np.ndarray:
    """The rotation closest (Frobenius norm) to the arithmetic mean of ``R`` ``(N, 3, 3)``.

    ``U·diag(1, 1, det(U Vᵀ))·Vᵀ`` from the SVD of the mean matrix.
    """
    R = np.asarray(R, dtype=float)
    if R.ndim != 3 or R.shape[1:] != (3, 3) or R.shape[0] == 0:
        raise InputShapeError(f"R: expected shape (N, 3, 3) with N >= 1, got {R.shape}")
    u, _, vt = np.linalg.svd(R.mean(axis=0))
    d = np.sign(np.linalg.det(u @ vt)) or 1.0
    return u @ np.diag([1.0, 1.0, d]) @ vt


def static_window(time_s, /, *, static_s: float, source=None) -> slice:
    """Samples of the first ``static_s`` seconds: ``time < time[0] + static_s`` (at least 2)."""
    t = np.asarray(time_s, dtype=float)
    n = int(np.searchsorted(t, t[0] + static_s - 1e-9 * max(1.0, static_s), side="left"))
    if n < 2:
        where = f"{source}: " if source is not None else ""
        raise ParameterError(f"{where}static_s={static_s!r} s: expected a quiet-standing window of at "
                             f"least 2 samples, got {n} (trial of {t.size} samples)")
    return slice(0, n)


@dataclass(frozen=True, eq=False)
class Calibration:
    """Mounting rotations ``M`` (segment = sensor · M) of each sensor and where they came from.

    Attributes
    ----------
    mounting : dict sensor → (3, 3).
    source : the trial or static file the window was taken from (``None`` if in memory).
    n_samples : number of static samples averaged.
    """

    mounting: dict
    source: object = None
    n_samples: int = 0


def calibrate(trial, /, *, static_s: float = 0.5, whole: bool = False) -> Calibration:
    """Mounting rotations from the quiet standing of ``trial``.

    Parameters
    ----------
    trial : :class:`~reachlab.io.SensorTrial` (a reaching trial or a static trial).
    static_s : length of the window at the start of the trial, s.
    whole : use every sample (a dedicated static-trial file) instead of the first ``static_s``.

    Units
    -----
    s.
    """
    world = sensor_world_rotations(trial)
    sl = slice(0, trial.n_samples) if whole else static_window(trial.time_s, static_s=static_s,
                                                                  source=trial.path)
    mounting = {s: mean_rotation(R[sl]).T for s, R in world.items()}
    return Calibration(mounting, trial.path, sl.stop - sl.start)
