"""One-sample t-tests (and TOST equivalence) of a simulated value against experiment.

The paper (Sha & Thomas, "Data Analysis") compares, for each target height, the
single value predicted by a simulation with the experimental data of 15
subjects using t-tests.  That is a two-sided one-sample t-test of the subjects'
values against the simulated value.  Two routes give identical results:

* **raw**: the subjects' values are available (``sample=``); scipy's
  :func:`scipy.stats.ttest_1samp` is used;
* **summary**: only ``mean``, a dispersion (``sd`` *or* ``sem``) and ``n`` are
  published (as in the paper's tables); the t distribution of
  :data:`scipy.stats.t` gives the p value and confidence interval.

Units
-----
All location arguments (``value``, ``sample``, ``mean``, ``sd``, ``sem``,
``margin``) must be in the same unit (the metric's unit, e.g. mm or J); the
results (``mean_diff``, confidence limits, ``sd``, ``sem``) are in that unit.
``t``, ``p`` and Cohen's ``d`` are dimensionless.
"""
from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
from scipy import stats

from reachlab.errors import ParameterError

NAN_POLICIES = ("omit", "raise")


@dataclass(frozen=True)
class TTestResult:
    """Result of :func:`one_sample_ttest` (two-sided).

    ``mean_diff = mean - value`` with its ``1 - alpha`` confidence interval
    ``[ci_low, ci_high]``; ``d = mean_diff / sd`` (Cohen's d);
    ``marker`` is ``'*'`` if ``p < alpha`` else ``'ns'``.
    """

    t: float
    df: int
    p: float
    mean_diff: float
    ci_low: float
    ci_high: float
    d: float
    n: int
    mean: float
    sd: float
    sem: float
    dispersion_given: str
    marker: str
    value: float
    alpha: float

    def as_dict(self) -> dict:
        """The fields as a plain ``dict``."""
        return asdict(self)


@dataclass(frozen=True)
class TOSTResult:
    """Result of :func:`tost_equivalence`.

    ``p_lower`` tests H0 ``mean - value <= -margin``, ``p_upper`` tests H0
    ``mean - value >= +margin``; ``p = max(p_lower, p_upper)`` and
    ``equivalent`` is ``p < alpha``.
    """

    p: float
    p_lower: float
    p_upper: float
    t_lower: float
    t_upper: float
    df: int
    margin: float
    mean_diff: float
    n: int
    mean: float
    sd: float
    sem: float
    dispersion_given: str
    equivalent: bool
    value: float
    alpha: float

    def as_dict(self) -> dict:
        """The fields as a plain ``dict``."""
        return asdict(self)


@dataclass(frozen=True)
class _Summary:
    mean: float
    sd: float
    sem: float
    n: int
    dispersion: str
    x: np.ndarray | None


def _finite(name: str, x, *, positive: bool = False) -> float:
    """``x`` as a finite float (``> 0`` if ``positive``) or :class:`ParameterError`."""
    if isinstance(x, (bool, np.bool_)):
        raise ParameterError(f"{name}: expected a finite number, got {x!r}")
    try:
        v = float(x)
    except (TypeError, ValueError):
        raise ParameterError(f"{name}: expected a finite number, got {x!r}") from None
    if not math.isfinite(v):
        raise ParameterError(f"{name}: expected a finite number, got {v}")
    if positive and v <= 0:
        raise ParameterError(f"{name}: expected a value > 0, got {v}")
    return v


def _check_n(n) -> int:
    if n is None:
        raise ParameterError("n: expected the number of subjects (an integer >= 2), got None")
    v = _finite("n", n)
    if not v.is_integer() or v < 2:
        raise ParameterError(f"n: expected an integer >= 2, got {n!r}")
    return int(v)


def _check_alpha(alpha) -> float:
    a = _finite("alpha", alpha)
    if not 0.0 < a < 1.0:
        raise ParameterError(f"alpha: expected 0 < alpha < 1, got {alpha!r}")
    return a


def _clean_sample(sample, nan_policy: str) -> np.ndarray:
    """1-D float array of the finite values of ``sample`` (NaN = missing subject)."""
    if nan_policy not in NAN_POLICIES:
        raise ParameterError(f"nan_policy: expected one of {NAN_POLICIES}, got {nan_policy!r}")
    try:
        x = np.asarray(sample, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"sample: expected a 1-D array of numbers, got {type(sample).__name__}") from None
    if x.ndim != 1:
        raise ParameterError(f"sample: expected a 1-D array, got shape {x.shape}")
    if np.isinf(x).any():
        raise ParameterError(f"sample: expected finite values or NaN, got {int(np.isinf(x).sum())} infinite")
    nan = np.isnan(x)
    if nan.any() and nan_policy == "raise":
        raise ParameterError(f"sample: expected no NaN (nan_policy='raise'), got {int(nan.sum())} of {x.size}")
    x = x[~nan]
    if x.size < 2:
        raise ParameterError(f"sample: expected at least 2 finite values, got {x.size}")
    if np.ptp(x) == 0:
        raise ParameterError(f"sample: expected values with non-zero spread, got all equal to {x[0]}")
    return x


def _summary(sample, mean, sd, sem, n, nan_policy) -> _Summary:
    """Validate either route's inputs and return the summary statistics."""
    given = {k: v for k, v in dict(mean=mean, sd=sd, sem=sem, n=n).items() if v is not None}
    if sample is not None:
        if given:
            raise ParameterError(f"sample: expected either sample= or summary statistics, got both "
                                 f"(sample and {', '.join(given)})")
        x = _clean_sample(sample, nan_policy)
        s = float(np.std(x, ddof=1))
        return _Summary(float(x.mean()), s, s / math.sqrt(x.size), int(x.size), "sample", x)
    if not given:
        raise ParameterError("sample/mean: expected sample= or summary statistics (mean=, sd= or sem=, n=), "
                             "got neither")
    if mean is None:
        raise ParameterError("mean: expected the experimental mean with the summary route, got None")
    if sd is not None and sem is not None:
        raise ParameterError(f"sd/sem: expected exactly one of sd= or sem=, got both (sd={sd!r}, sem={sem!r})")
    if sd is None and sem is None:
        raise ParameterError("sd/sem: expected exactly one of sd= or sem=, got neither")
    k, m = _check_n(n), _finite("mean", mean)
    if sd is not None:
        s = _finite("sd", sd, positive=True)
        return _Summary(m, s, s / math.sqrt(k), k, "sd", None)
    e = _finite("sem", sem, positive=True)
    return _Summary(m, e * math.sqrt(k), e, k, "sem", None)


def one_sample_ttest(value, *, sample=None, mean=None, sd=None, sem=None, n=None,
                     alpha: float = 0.05, nan_policy: str = "omit") -> TTestResult:
    """Two-sided one-sample t-test of experimental data against a simulated value.

    Parameters
    ----------
    value : float
        The simulated (hypothesised) value.
    sample : array_like, optional
        Raw experimental values, one per subject (raw route).  NaN entries are
        missing subjects: dropped with ``nan_policy='omit'``, an error with
        ``'raise'``.  At least 2 finite values with non-zero spread are needed.
    mean, sd, sem, n : float, optional
        Summary route: experimental mean, exactly one of the standard
        deviation ``sd`` or the standard error ``sem = sd / sqrt(n)``, and the
        number of subjects ``n >= 2``.
    alpha : float
        Significance level; the confidence interval has level ``1 - alpha``.
    nan_policy : {'omit', 'raise'}
        Treatment of NaN in ``sample``.

    Returns
    -------
    TTestResult
        ``t = (mean - value) / sem``, ``df = n - 1``, two-sided ``p``,
        ``mean_diff = mean - value`` and its confidence interval, Cohen's
        ``d = (mean - value) / sd``, and ``marker`` ('*' if ``p < alpha``).

    Raises
    ------
    ParameterError
        Missing/contradictory/non-finite inputs, ``n < 2``, ``sd``/``sem <= 0``.

    Notes
    -----
    Units: ``value`` and the experimental data share one unit (e.g. mm);
    ``mean_diff``, ``ci_low``, ``ci_high``, ``sd`` and ``sem`` are in it.

    Examples
    --------
    A simulated value against a published mean ± SEM of 15 subjects:

    >>> r = one_sample_ttest(49.1, mean=58.7, sem=17.9, n=15)
    >>> round(r.t, 4), r.df, round(r.p, 4), r.marker
    (0.5363, 14, 0.6002, 'ns')
    >>> one_sample_ttest(0.0, sample=[1.0, 2.0, 3.0]).df
    2
    """
    value, alpha = _finite("value", value), _check_alpha(alpha)
    s = _summary(sample, mean, sd, sem, n, nan_policy)
    diff, df = s.mean - value, s.n - 1
    if s.x is not None:
        res = stats.ttest_1samp(s.x, value)
        ci = res.confidence_interval(confidence_level=1.0 - alpha)
        t, p, lo, hi = float(res.statistic), float(res.pvalue), float(ci.low) - value, float(ci.high) - value
    else:
        t = diff / s.sem
        p = float(min(1.0, 2.0 * stats.t.sf(abs(t), df)))
        q = float(stats.t.ppf(1.0 - alpha / 2.0, df))
        lo, hi = diff - q * s.sem, diff + q * s.sem
    return TTestResult(t=float(t), df=int(df), p=p, mean_diff=diff, ci_low=lo, ci_high=hi, d=diff / s.sd,
                       n=s.n, mean=s.mean, sd=s.sd, sem=s.sem, dispersion_given=s.dispersion,
                       marker="*" if p < alpha else "ns", value=value, alpha=alpha)


def tost_equivalence(value, *, margin, sample=None, mean=None, sd=None, sem=None, n=None,
                     alpha: float = 0.05, nan_policy: str = "omit") -> TOSTResult:
    """Two one-sided t-tests (TOST) for equivalence of experiment and simulation.

    Equivalence means ``|mean - value| < margin``.  The null hypotheses
    ``mean - value <= -margin`` and ``mean - value >= +margin`` are each tested
    with a one-sided t-test; ``p = max(p_lower, p_upper)``.

    Parameters
    ----------
    value : float
        The simulated value.
    margin : float
        Equivalence margin (> 0), in the metric's unit.
    sample, mean, sd, sem, n, nan_policy
        As in :func:`one_sample_ttest`.
    alpha : float
        Level of each one-sided test; ``equivalent = p < alpha``.

    Returns
    -------
    TOSTResult

    Notes
    -----
    Units: ``value``, ``margin`` and the experimental data share one unit.
    The raw route uses :meth:`statsmodels.stats.weightstats.DescrStatsW.ttost_mean`;
    the summary route the same two shifted tests with :data:`scipy.stats.t`.
    """
    value, alpha = _finite("value", value), _check_alpha(alpha)
    margin = _finite("margin", margin, positive=True)
    s = _summary(sample, mean, sd, sem, n, nan_policy)
    diff, df = s.mean - value, s.n - 1
    if s.x is not None:
        from statsmodels.stats.weightstats import DescrStatsW  # statsmodels takes ~0.5 s to import: on first use

        _, (t1, p1, _), (t2, p2, _) = DescrStatsW(s.x).ttost_mean(value - margin, value + margin)
    else:
        t1, t2 = (diff + margin) / s.sem, (diff - margin) / s.sem
        p1, p2 = stats.t.sf(t1, df), stats.t.cdf(t2, df)
    p = float(max(p1, p2))
    return TOSTResult(p=p, p_lower=float(p1), p_upper=float(p2), t_lower=float(t1), t_upper=float(t2),
                      df=int(df), margin=margin, mean_diff=diff, n=s.n, mean=s.mean, sd=s.sd, sem=s.sem,
                      dispersion_given=s.dispersion, equivalent=bool(p < alpha), value=value, alpha=alpha)
