"""Time course of a synthetic trial: quiet standing, min-jerk reach, pause, min-jerk return, standing.

Every DoF follows ``q(t) = q_f · s(τ)`` during the reach (``τ = (t − t_onset) / T_reach``) and
``q_f · (1 − s(τ))`` during the return, with the minimum-jerk profile
``s(τ) = 10τ³ − 15τ⁴ + 6τ⁵`` (zero velocity and acceleration at both ends); q̇ and q̈ are
analytic.  :func:`embed_reach` puts any other reach (e.g. a simulated one, q̇ = q̈ = 0 at both
ends) in the same timeline, the return still min-jerk back to the start posture.

Units
-----
s, rad, rad/s, rad/s².
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from reachlab.errors import ParameterError


@dataclass(frozen=True)
class Timing:
    """Design times of a trial, s: reach starts at ``onset_s``, return starts ``hold_s`` after contact."""

    onset_s: float
    reach_s: float
    hold_s: float
    return_s: float

    @property
    def contact_s(self) -> float:
        """End of the reach (design target contact), s."""
        return self.onset_s + self.reach_s

    @property
    def return_start_s(self) -> float:
        return self.contact_s + self.hold_s

    @property
    def end_s(self) -> float:
        """End of the return, s."""
        return self.return_start_s + self.return_s


def min_jerk(tau) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``s, ds/dτ, d²s/dτ²`` of the minimum-jerk profile, τ clipped to [0, 1]."""
    x = np.clip(np.asarray(tau, dtype=float), 0.0, 1.0)
    s = x**3 * (10 - 15 * x + 6 * x**2)
    ds = 30 * x**2 * (1 - x) ** 2
    dds = 60 * x * (1 - x) * (1 - 2 * x)
    return s, ds, dds


def profile(time_s, timing: Timing) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Scalar activation ``a(t)`` in [0, 1] (0 standing, 1 at the target) and its two derivatives.

    Units
    -----
    1, 1/s, 1/s².
    """
    t = np.asarray(time_s, dtype=float)
    s1, d1, dd1 = min_jerk((t - timing.onset_s) / timing.reach_s)
    s2, d2, dd2 = min_jerk((t - timing.return_start_s) / timing.return_s)
    a = s1 - s2
    ad = d1 / timing.reach_s - d2 / timing.return_s
    add = dd1 / timing.reach_s**2 - dd2 / timing.return_s**2
    return a, ad, add


def trial_motion(time_s, q_final, timing: Timing, /) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, q̇, q̈ ``(T, n)`` moving from 0 to ``q_final`` (n,) and back with the :func:`profile`.

    Units
    -----
    rad, rad/s, rad/s².
    """
    if timing.end_s > float(np.asarray(time_s)[-1]):
        raise ParameterError(f"timing: expected the return to end within the trial "
                             f"({float(np.asarray(time_s)[-1]):.3f} s), got {timing.end_s:.3f} s")
    a, ad, add = profile(time_s, timing)
    qf = np.asarray(q_final, dtype=float)
    return np.outer(a, qf), np.outer(ad, qf), np.outer(add, qf)


def embed_reach(time_s, reach, timing: Timing, /) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """q, q̇, q̈ ``(T, n)``: the reach ``reach`` from onset to contact, the pause, a min-jerk return.

    Parameters
    ----------
    time_s : (T,) trial sample times.
    reach : callable ``reach(t, k)`` → ``(len(t), n)``, the k-th time derivative (k = 0, 1, 2) of
        the reach at times ``t`` in ``[0, timing.reach_s]`` from its onset; it should start and
        end at rest (q̇ = q̈ = 0), as the simulation's polynomial controller does.
    timing : the trial's design times (``reach_s`` the reach's duration).

    Units
    -----
    s in; rad, rad/s, rad/s² out.
    """
    t = np.asarray(time_s, dtype=float)
    if timing.end_s > float(t[-1]):
        raise ParameterError(f"timing: expected the return to end within the trial ({float(t[-1]):.3f} s), "
                             f"got {timing.end_s:.3f} s")
    rel = np.clip(t - timing.onset_s, 0.0, timing.reach_s)
    moving = (t > timing.onset_s) & (t < timing.contact_s)  # outside: at rest in the start or end posture
    q = np.asarray(reach(rel, 0), dtype=float)
    ends = np.asarray(reach(np.array([0.0, timing.reach_s]), 0), dtype=float)
    q0, qf = ends[0], ends[1]
    qd, qdd = np.zeros_like(q), np.zeros_like(q)
    qd[moving], qdd[moving] = reach(rel[moving], 1), reach(rel[moving], 2)
    s2, d2, dd2 = min_jerk((t - timing.return_start_s) / timing.return_s)
    step = qf - q0
    return (q - np.outer(s2, step), qd - np.outer(d2 / timing.return_s, step),
            qdd - np.outer(dd2 / timing.return_s**2, step))


def draw_timing(rng: np.random.Generator, *, reach_s: float, duration_s: float = 5.0) -> Timing:
    """Trial-to-trial variability of the design times (≥ 1 s standing first, 1 s pause).

    onset U(1.1, 1.4) s; reach ``reach_s`` × (1 + N(0, 0.05)); hold 1 ± 0.05 s; return
    1.3 × reach × (1 + N(0, 0.05)); at least 0.4 s of standing at the end.
    """
    onset = rng.uniform(1.1, 1.4)
    reach = reach_s * float(np.clip(1 + rng.normal(0, 0.05), 0.85, 1.15))
    hold = 1.0 + float(np.clip(rng.normal(0, 0.05), -0.1, 0.1))
    ret = 1.3 * reach_s * float(np.clip(1 + rng.normal(0, 0.05), 0.85, 1.15))
    timing = Timing(onset, reach, hold, ret)
    if timing.end_s > duration_s - 0.4:
        raise ParameterError(f"duration_s: expected room for standing + reach + pause + return "
                             f"({timing.end_s + 0.4:.2f} s), got {duration_s!r}")
    return timing
