"""Force-plate data: ground reaction force, centre of pressure and free moment per plate.

The one type that every force-plate source (C3D force platforms, OpenSim GRF ``.mot``, columns of a
trial export) is read into, and that ingest consumes.

Units
-----
s, N, m, N·m; world (lab) frame of the source file, ``z`` up after the reader's axis mapping.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachlab.errors import InputShapeError, ParameterError, check_finite_array


@dataclass(frozen=True, eq=False)
class ForcePlate:
    """One plate's signals on its own time base.

    Attributes
    ----------
    name : plate label (``"1"``, ``"left"``, …).
    time_s : ``(T,)`` sample times, s (strictly increasing).
    grf_N : ``(T, 3)`` ground reaction force acting on the body, N.
    cop_m : ``(T, 3)`` centre of pressure in the world frame, m (NaN where the plate is unloaded).
    free_moment_Nm : ``(T, 3)`` free moment about the COP, N·m (usually only the vertical part is non-zero).
    """

    name: str
    time_s: np.ndarray
    grf_N: np.ndarray
    cop_m: np.ndarray
    free_moment_Nm: np.ndarray

    def __post_init__(self):
        t = check_finite_array(f"force plate {self.name!r} time_s", self.time_s, ndim=1)
        if t.size < 2 or np.any(np.diff(t) <= 0):
            raise ParameterError(f"force plate {self.name!r} time_s: expected >= 2 strictly increasing "
                                 f"samples, got {t.size} samples")
        object.__setattr__(self, "time_s", t)
        for attr in ("grf_N", "cop_m", "free_moment_Nm"):
            a = np.asarray(getattr(self, attr), dtype=float)
            if a.shape != (t.size, 3):
                raise InputShapeError(f"force plate {self.name!r} {attr}: expected shape ({t.size}, 3), "
                                      f"got {a.shape}")
            object.__setattr__(self, attr, a)

    @property
    def rate_hz(self) -> float:
        """Mean sampling rate, Hz."""
        return float((self.time_s.size - 1) / (self.time_s[-1] - self.time_s[0]))

    def resampled(self, time_s, /) -> "ForcePlate":
        """This plate linearly interpolated onto ``time_s`` (must lie within the plate's time span).

        Raises
        ------
        ParameterError
            ``time_s`` reaches outside the plate's recording.
        """
        t = check_finite_array("time_s", time_s, ndim=1)
        lo, hi = self.time_s[0], self.time_s[-1]
        tol = 1e-9 * max(1.0, abs(hi))
        if t.size and (t[0] < lo - tol or t[-1] > hi + tol):
            raise ParameterError(f"force plate {self.name!r}: expected trial times within the plate's "
                                 f"[{lo:.4f}, {hi:.4f}] s, got [{t[0]:.4f}, {t[-1]:.4f}] s")
        cols = [np.column_stack([np.interp(t, self.time_s, a[:, k]) for k in range(3)])
                for a in (self.grf_N, self.cop_m, self.free_moment_Nm)]
        return ForcePlate(self.name, t, *cols)
