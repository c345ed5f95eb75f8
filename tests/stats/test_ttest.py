"""Known-answer and consistency tests of reachlab.stats.ttest."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachlab.errors import ParameterError, ReachlabError
from reachlab.stats import one_sample_ttest, tost_equivalence


def _t4_cdf(t: float) -> float:
    """Closed-form CDF of Student's t with 4 degrees of freedom (independent of scipy)."""
    u = t / math.sqrt(1 + t * t / 4)
    return 0.5 + 0.375 * u * (1 - t * t / (12 * (1 + t * t / 4)))


def test_known_answer_raw_sample():
    res = one_sample_ttest(2.0, sample=[1, 2, 3, 4, 5])
    # mean 3, sd sqrt(2.5), sem sqrt(2.5)/sqrt(5) = sqrt(0.5), t = 1 / sqrt(0.5) = sqrt(2)
    assert res.mean == pytest.approx(3.0)
    assert res.sd == pytest.approx(math.sqrt(2.5))
    assert res.sem == pytest.approx(math.sqrt(0.5))
    assert res.t == pytest.approx(math.sqrt(2), rel=1e-12)
    assert res.df == 4 and res.n == 5
    assert res.p == pytest.approx(0.2302, abs=5e-5)  # printed tables: 0.2302
    assert res.p == pytest.approx(2 * (1 - _t4_cdf(math.sqrt(2))), rel=1e-10)
    assert res.mean_diff == pytest.approx(1.0)
    assert res.d == pytest.approx(1 / math.sqrt(2.5))
    # 95 % CI: 1 ± t_{0.975,4} * sqrt(0.5), t_{0.975,4} = 2.776445 (textbook value)
    half = 2.776445105 * math.sqrt(0.5)
    assert (res.ci_low, res.ci_high) == pytest.approx((1 - half, 1 + half), rel=1e-8)
    assert res.marker == "ns" and res.dispersion_given == "sample"


def test_known_answer_significant_summary():
    # t = (10 - 0) / 1 = 10 with df = 4: p = 2 (1 - F4(10))
    res = one_sample_ttest(0.0, mean=10.0, sem=1.0, n=5)
    assert res.t == pytest.approx(10.0)
    assert res.p == pytest.approx(2 * (1 - _t4_cdf(10.0)), rel=1e-8)
    assert res.marker == "*"
    assert res.sd == pytest.approx(math.sqrt(5))


def test_paper_row_table3_power_com_high_ap():
    # 49.1 vs 58.7 ± 17.9 (SEM), n = 15: t = 9.6 / 17.9 = 0.5363, p ≈ 0.600 → ns
    res = one_sample_ttest(49.1, mean=58.7, sem=17.9, n=15)
    assert res.t == pytest.approx(9.6 / 17.9)
    assert res.df == 14
    assert res.p == pytest.approx(0.6002, abs=5e-4)
    assert res.marker == "ns"


def test_raw_and_summary_routes_agree():
    x = np.array([3.1, 4.7, 2.2, 5.9, 4.4, 3.8, 6.1])
    raw = one_sample_ttest(2.5, sample=x)
    sd = one_sample_ttest(2.5, mean=x.mean(), sd=x.std(ddof=1), n=x.size)
    sem = one_sample_ttest(2.5, mean=x.mean(), sem=x.std(ddof=1) / math.sqrt(x.size), n=x.size)
    for other in (sd, sem):
        for field in ("t", "df", "p", "mean_diff", "ci_low", "ci_high", "d", "sd", "sem"):
            assert getattr(other, field) == pytest.approx(getattr(raw, field), rel=1e-10), field
    assert (sd.dispersion_given, sem.dispersion_given) == ("sd", "sem")


@settings(max_examples=60, deadline=None, database=None)
@given(st.lists(st.floats(-1e3, 1e3), min_size=2, max_size=30), st.floats(-1e3, 1e3))
def test_raw_summary_agreement_property(values, value):
    x = np.asarray(values)
    if np.ptp(x) < 1e-6 * max(1.0, np.abs(x).max()):
        return
    raw = one_sample_ttest(value, sample=x)
    summ = one_sample_ttest(value, mean=x.mean(), sd=x.std(ddof=1), n=x.size)
    assert summ.t == pytest.approx(raw.t, rel=1e-7, abs=1e-9)
    assert summ.p == pytest.approx(raw.p, rel=1e-6, abs=1e-12)
    assert summ.ci_low == pytest.approx(raw.ci_low, rel=1e-7, abs=1e-7)


def test_nan_in_sample_omitted_or_raised():
    res = one_sample_ttest(2.0, sample=[1, 2, np.nan, 3, 4, 5])
    assert res.n == 5 and res.t == pytest.approx(math.sqrt(2))
    with pytest.raises(ParameterError, match="nan_policy"):
        one_sample_ttest(2.0, sample=[1, 2, np.nan, 3], nan_policy="raise")


@pytest.mark.parametrize("kwargs, match", [
    (dict(mean=1.0, sem=0.5, n=1), "n: expected an integer >= 2, got 1"),
    (dict(mean=1.0, sem=0.5, n=2.5), "n: expected an integer >= 2"),
    (dict(mean=1.0, sem=-0.5, n=15), "sem: expected a value > 0, got -0.5"),
    (dict(mean=1.0, sd=0.0, n=15), "sd: expected a value > 0, got 0.0"),
    (dict(mean=1.0, sd=1.0, sem=0.5, n=15), "exactly one of sd= or sem=, got both"),
    (dict(mean=1.0, n=15), "got neither"),
    (dict(), "got neither"),
    (dict(mean=float("nan"), sem=1.0, n=15), "mean: expected a finite number, got nan"),
    (dict(sample=[1.0, np.nan]), "at least 2 finite values, got 1"),
    (dict(sample=[1.0]), "at least 2 finite values, got 1"),
    (dict(sample=[2.0, 2.0, 2.0]), "non-zero spread"),
    (dict(sample=[1.0, np.inf, 2.0]), "infinite"),
    (dict(sample=[1, 2, 3], mean=2.0), "not both|got both"),
    (dict(mean=1.0, sem=1.0, n=None), "n: expected"),
])
def test_bad_input_raises(kwargs, match):
    with pytest.raises(ParameterError, match=match):
        one_sample_ttest(0.0, **kwargs)


def test_bad_value_and_alpha():
    with pytest.raises(ReachlabError, match="value: expected a finite number"):
        one_sample_ttest(float("nan"), mean=1.0, sem=1.0, n=10)
    with pytest.raises(ReachlabError, match="alpha"):
        one_sample_ttest(0.0, mean=1.0, sem=1.0, n=10, alpha=1.5)


def test_result_is_frozen():
    res = one_sample_ttest(0.0, mean=1.0, sem=1.0, n=10)
    with pytest.raises(AttributeError):
        res.t = 3.0  # type: ignore[misc]
    assert set(res.as_dict()) >= {"t", "df", "p", "mean_diff", "ci_low", "ci_high", "d", "marker"}


def test_ci_matches_significance():
    for mean in (0.5, 2.0, 4.0):
        res = one_sample_ttest(0.0, mean=mean, sem=1.0, n=8)
        assert (res.ci_low > 0) == (res.p < 0.05)


def test_tost_known_answer_summary():
    # diff = 1, sem = 1, df = 9, margin 3: t_lower = 4, t_upper = -2
    from scipy import stats

    res = tost_equivalence(0.0, margin=3.0, mean=1.0, sem=1.0, n=10)
    assert (res.t_lower, res.t_upper) == pytest.approx((4.0, -2.0))
    assert res.p_lower == pytest.approx(stats.t.sf(4.0, 9))
    assert res.p_upper == pytest.approx(stats.t.cdf(-2.0, 9))
    assert res.p == pytest.approx(max(res.p_lower, res.p_upper))
    assert res.equivalent  # p ≈ 0.038 < 0.05
    assert not tost_equivalence(0.0, margin=1.5, mean=1.0, sem=1.0, n=10).equivalent


def test_tost_raw_matches_summary():
    x = np.array([3.1, 4.7, 2.2, 5.9, 4.4, 3.8, 6.1])
    raw = tost_equivalence(4.0, margin=1.5, sample=x)
    summ = tost_equivalence(4.0, margin=1.5, mean=x.mean(), sd=x.std(ddof=1), n=x.size)
    for field in ("p", "p_lower", "p_upper", "t_lower", "t_upper"):
        assert getattr(summ, field) == pytest.approx(getattr(raw, field), rel=1e-9), field
    with pytest.raises(ParameterError, match="margin: expected a value > 0"):
        tost_equivalence(4.0, margin=0.0, sample=x)


def test_p_exactly_alpha_is_not_significant():
    """The marker boundary is strict: '*' needs p < alpha, so p == alpha is 'ns' (and not equivalent)."""
    first = one_sample_ttest(49.1, mean=58.7, sem=17.9, n=15)
    at = one_sample_ttest(49.1, mean=58.7, sem=17.9, n=15, alpha=first.p)
    assert at.p == at.alpha  # the same computation: bit for bit
    assert at.marker == "ns"
    below = one_sample_ttest(49.1, mean=58.7, sem=17.9, n=15, alpha=float(np.nextafter(first.p, 1.0)))
    assert below.marker == "*"
    tost = tost_equivalence(49.1, margin=20.0, mean=58.7, sem=17.9, n=15)
    assert not tost_equivalence(49.1, margin=20.0, mean=58.7, sem=17.9, n=15, alpha=tost.p).equivalent
