"""Between-subject variability of the synthetic cohort, calibrated to the paper's experiment.

Each subject has a reaching *style*, drawn once and kept for all their trials: standardised
scores (over the cohort: mean 0, SD 1 exactly when n ≥ 3, like the demographics) for

* ``com_ap_z`` — how far the COM goes forward (hips pushed back or not): the subject's desired AP
  COM displacement is Table 3's mean + ``AP_GAIN`` · SD · z (SD = SEM · √15);
* ``com_ml_z`` — sideways lean: desired ML COM displacement = Table 3's mean + ``ML_GAIN`` · SD · z;
* ``depth_z`` — how much the subject bends the knees (squats) rather than the trunk: the
  preferred knee flexion is scaled by exp(``DEPTH_SD`` · z) — a log-normal factor, since deep
  squatters dominate the spread of total energy (Table 4 is strongly right-skewed: at the low
  target SD = 61.33 · √15 ≈ 238 J for a mean of 98.75 J).

Trial to trial, the desired COM displacements vary by ``TRIAL_COM_SD_MM`` around the subject's.
The gains were tuned (``benchmarks/bench_synth_calibration.py``, ``tests/synth/test_calibration.py``)
so that the 15-subject cohort's true Table 3 COM and Table 4 energy are within one paper SEM of the
paper's means with SEMs within a factor 1.5 of the paper's.

Units
-----
z dimensionless; displacements m (``*_mm`` tables mm).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachlab.units import mm_to_m

#: Paper Table 3: experimental AP / ML COM displacement (mean, SD = SEM·√15), mm.
COM_AP_MM = {"high": (58.7, 17.9 * 15**0.5), "middle": (67.8, 20.8 * 15**0.5), "low": (86.6, 21.2 * 15**0.5)}
COM_ML_MM = {"high": (-8.5, 6.7 * 15**0.5), "middle": (-7.1, 6.8 * 15**0.5), "low": (3.5, 7.1 * 15**0.5)}
AP_GAIN = 1.0
ML_GAIN = 1.0
DEPTH_SD = 1.5
TRIAL_COM_SD_MM = 10.0


def standardised_scores(rng: np.random.Generator, n: int, k: int, /) -> np.ndarray:
    """``(n, k)`` normal scores, each column exactly mean 0 and SD 1 (ddof = 1) when n ≥ 3."""
    z = rng.normal(size=(n, k))
    if n >= 3:
        z = (z - z.mean(axis=0)) / z.std(axis=0, ddof=1)
    return z


@dataclass(frozen=True)
class SubjectStyle:
    """A subject's standardised style scores (see the module docstring)."""

    com_ap_z: float = 0.0
    com_ml_z: float = 0.0
    depth_z: float = 0.0

    def com_m(self, target: str, rng: np.random.Generator, /) -> tuple[float, float]:
        """One trial's desired (AP, ML) COM displacement, m."""
        (ap, ap_sd), (ml, ml_sd) = COM_AP_MM[target], COM_ML_MM[target]
        noise = rng.normal(0.0, TRIAL_COM_SD_MM, 2)
        return (float(mm_to_m(ap + AP_GAIN * ap_sd * self.com_ap_z + noise[0])),
                float(mm_to_m(ml + ML_GAIN * ml_sd * self.com_ml_z + noise[1])))

    @property
    def knee_scale(self) -> float:
        """Factor on the preferred knee flexion (log-normal in ``depth_z``)."""
        return float(np.exp(DEPTH_SD * self.depth_z))


def draw_styles(n: int, rng: np.random.Generator, /) -> list[SubjectStyle]:
    """Styles of ``n`` subjects (standardised scores, see :func:`standardised_scores`)."""
    z = standardised_scores(rng, n, 3)
    return [SubjectStyle(*map(float, row)) for row in z]
