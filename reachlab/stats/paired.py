"""Paired tests for personalised comparisons: each subject's simulation vs that subject's trials.

A paired two-sided t-test of observed − simulated across subjects (equal to scipy's
``ttest_rel``), reported with the same fields as :func:`one_sample_ttest` (``d`` is then
Cohen's d_z, the mean difference over the SD of the differences).

Units
-----
The metric's unit for the differences; t, p, d dimensionless.
"""
from __future__ import annotations

import numpy as np

from reachlab.errors import ParameterError
from reachlab.stats.ttest import TTestResult, one_sample_ttest


def paired_ttest(observed, simulated, /, *, alpha: float = 0.05) -> TTestResult:
    """Paired t-test of ``observed`` against ``simulated`` (one value per subject, same order).

    Pairs with a NaN on either side are dropped; at least two pairs must remain.
    """
    obs = np.asarray(observed, dtype=float).ravel()
    sim = np.asarray(simulated, dtype=float).ravel()
    if obs.shape != sim.shape:
        raise ParameterError(f"paired_ttest: expected observed and simulated of equal length, "
                             f"got {obs.size} and {sim.size}")
    keep = np.isfinite(obs) & np.isfinite(sim)
    if keep.sum() < 2:
        raise ParameterError(f"paired_ttest: expected at least 2 complete pairs, got {int(keep.sum())}")
    return one_sample_ttest(0.0, sample=obs[keep] - sim[keep], alpha=alpha)
