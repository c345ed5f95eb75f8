"""reachlab.stats.paired: the paired t-test equals scipy's ttest_rel; NaN pairs dropped; errors."""
from __future__ import annotations

import numpy as np
import pytest
from scipy import stats as sps

from reachlab.errors import ParameterError
from reachlab.stats.paired import paired_ttest


def test_equals_scipy_ttest_rel():
    rng = np.random.default_rng(2)
    obs, sim = rng.normal(10, 2, 9), rng.normal(9, 2, 9)
    got, ref = paired_ttest(obs, sim), sps.ttest_rel(obs, sim)
    assert got.t == pytest.approx(ref.statistic, rel=1e-12) and got.p == pytest.approx(ref.pvalue, rel=1e-10)
    assert got.df == 8 and got.d == pytest.approx(np.mean(obs - sim) / np.std(obs - sim, ddof=1))


def test_nan_pairs_are_dropped_and_too_few_refused():
    assert paired_ttest([1.0, 2.0, np.nan, 4.5], [0.5, 1.0, 3.0, 2.0]).n == 3
    with pytest.raises(ParameterError, match="expected at least 2 complete pairs, got 1"):
        paired_ttest([1.0, np.nan], [0.0, 1.0])
    with pytest.raises(ParameterError, match="equal length, got 2 and 3"):
        paired_ttest([1.0, 2.0], [1.0, 2.0, 3.0])
