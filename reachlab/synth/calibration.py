"""The synthetic cohort's true Table 3 / Table 4 quantities, without writing any file.

Every trial of :func:`~reachlab.synth.cohort.cohort_trials` (the same motions ``reachlab synth``
writes) goes through reachlab's own inverse dynamics and movement metrics between its true
onset and contact (the ingest event rule on the true hand speed); subjects' means over their
trials are then summarised per target as mean ± SEM (ddof = 1), as the paper reports them.

Units
-----
``com_ap_mm``/``com_ml_mm`` mm, ``total_energy_J`` J, ``movement_time_s`` s.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from reachlab.body.targets import target_position
from reachlab.dynamics.inverse import inverse_dynamics
from reachlab.signals.metrics import movement_metrics
from reachlab.synth.cohort import cohort_trials
from reachlab.synth.truth import true_events, true_hand_speed
from reachlab.vocabulary import TARGETS

#: the calibrated quantities (paper Table 3 COM AP/ML, Table 4 energy) and the movement time
CALIBRATED_METRICS = ("com_ap_mm", "com_ml_mm", "total_energy_J")
SUMMARY_METRICS = (*CALIBRATED_METRICS, "movement_time_s")


def truth_metrics(*, subjects: int = 15, seed: int = 0, trials: int = 3, targets=TARGETS, **cohort) -> pd.DataFrame:
    """One row per trial: ``subject, target, trial`` and the movement metrics of its true motion.

    ``cohort`` is passed to :func:`~reachlab.synth.cohort.cohort_trials` (e.g. ``weights``).
    """
    _, trials_iter = cohort_trials(subjects=subjects, seed=seed, trials=trials, targets=targets, **cohort)
    rows = []
    for t in trials_iter:
        m = t.motion
        ev = true_events(true_hand_speed(t.body, m.q, m.qd))
        dyn = inverse_dynamics(t.body, m.q, m.qd, m.qdd)
        metrics = movement_metrics(m.time_s, dyn.power, dyn.com, dyn.hand, target_position(t.body, t.target),
                                   onset=ev.onset, contact=ev.contact)
        rows.append({"subject": t.subject, "target": t.target, "trial": t.trial, **metrics})
    return pd.DataFrame(rows)


def cohort_summary(per_trial: pd.DataFrame, /, *, metrics=SUMMARY_METRICS) -> pd.DataFrame:
    """``target, metric, mean, sem, n`` over the subjects' means (targets in the paper's order)."""
    means = per_trial.groupby(["target", "subject"], sort=False)[list(metrics)].mean()
    rows = []
    for target in [t for t in TARGETS if t in means.index.get_level_values(0)]:
        sub = means.loc[target]
        for metric in metrics:
            v = sub[metric].to_numpy(dtype=float)
            sem = float(np.std(v, ddof=1) / np.sqrt(v.size)) if v.size > 1 else float("nan")
            rows.append({"target": target, "metric": metric, "mean": float(v.mean()), "sem": sem, "n": int(v.size)})
    return pd.DataFrame(rows)
