"""Per-movement metrics — the same functions for experimental trials and simulations.

A movement runs from onset to target contact (for a simulation: t = 0 to t_f).

Definitions (paper, Tables 2–4)
--------------------------------
- ``movement_time_s``: contact − onset.
- ``final_error_mm``: hand–target distance at contact.
- ``com_ap_mm``, ``com_ml_mm``: final COM displacement (contact − onset) along x (anterior +)
  and y (left +) — Table 3.
- ``final_com_sq_m2``: x_Cfᵀx_Cf with x_Cf the horizontal COM displacement at contact
  (Table 2; e.g. min Error high 172.3² + 73.6² mm² = 0.0351 m², as printed).
- ``total_energy_J``: ∫ Σ|τᵢ q̇ᵢ| dt — Table 4.
- ``total_power_sq_J2``: ∫ (τ⊙q̇)ᵀ(τ⊙q̇) dt — Table 2 (the paper's unit label "J²").
- ``peak_hand_speed_m_s``: maximum hand speed.

Integrals use the trapezoidal rule on the samples between onset and contact.

Units
-----
Inputs SI; outputs in the units their names carry (mm only in the ``*_mm`` metrics).
"""
from __future__ import annotations

import numpy as np
from scipy.integrate import trapezoid

from reachlab.signals.smoothing import gradient
from reachlab.units import MM_PER_M


def movement_metrics(time_s, power, com, hand, target, /, *, onset: int = 0, contact: int | None = None,
                     hand_speed=None) -> dict[str, float]:
    """Metrics of one movement between sample indices ``onset`` and ``contact`` (inclusive).

    Parameters
    ----------
    time_s : (T,) sample times, s.
    power : (T, n_dof) joint power τ ⊙ q̇, W.
    com : (T, 3) whole-body COM, m.
    hand : (T, 3) end-effector position, m.
    target : (3,) target position, m.
    onset, contact : sample indices (contact defaults to the last sample).
    hand_speed : (T,) hand speed, m/s (default: :func:`~reachlab.signals.smoothing.gradient` of ``hand``).
    """
    t = np.asarray(time_s, dtype=float)
    contact = t.size - 1 if contact is None else int(contact)
    sl = slice(int(onset), contact + 1)
    p = np.asarray(power, dtype=float)[sl]
    d_com = np.asarray(com, dtype=float)[contact] - np.asarray(com, dtype=float)[onset]
    if hand_speed is None:
        hand_speed = np.linalg.norm(gradient(hand, t), axis=1)
    err = np.asarray(hand, dtype=float)[contact] - np.asarray(target, dtype=float)
    return {
        "movement_time_s": float(t[contact] - t[onset]),
        "final_error_mm": float(np.linalg.norm(err) * MM_PER_M),
        "total_power_sq_J2": float(trapezoid((p * p).sum(axis=1), t[sl])),
        "final_com_sq_m2": float(d_com[0] ** 2 + d_com[1] ** 2),
        "com_ap_mm": float(d_com[0] * MM_PER_M),
        "com_ml_mm": float(d_com[1] * MM_PER_M),
        "total_energy_J": float(trapezoid(np.abs(p).sum(axis=1), t[sl])),
        "peak_hand_speed_m_s": float(np.max(np.asarray(hand_speed)[sl])),
    }
