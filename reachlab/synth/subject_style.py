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

Energy spread: measured, not met
--------------------------------
The cohort's Table 4 energy means are within one paper SEM but its SEMs are 0.2–0.3× the
paper's (37.4 ± 3.0 / 61.4 ± 5.0 / 137.0 ± 11.2 J vs 27.6 ± 12.4 / 50.9 ± 21.5 / 98.8 ± 61.3 J;
the paper's subject SDs are 1.7–2.4× its means, so a few subjects must spend several times the
mean).  What was tried (15 subjects, ``bench_synth_calibration.py`` set-up):

* knee depth exp(μ + σz), up to (−2, 3.5): SEMs 17/24/47 J but means 55/84/176 J;
* trunk flexion and knee bend scaled together by a mean-preserving log-normal factor (σ ≤ 1.2):
  high-target SEM ≤ 5.5 J — the preferred posture (15° scale) is weak against the IK's hand
  (1 mm) and COM (10 mm) residuals, and the high target's largest subject stays at ~62 J;
* a shoulder posture of −30° or −15° instead of −45°: means −2…−6 J, SEMs unchanged;
* speed: the whole cohort's reach time × 0.7 / × 0.5 raises energy × 1.36 / × 2.1, so a
  subject at several times the mean would reach in ~0.2 s.

None is physiological enough to adopt; the gap stays stated (``tests/synth/test_calibration.py``).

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
