"""Agreement of simulated and experimental time series (paper Figures 2–6).

Curves are compared on a common 0–100 % movement-time axis
(:func:`reachlab.signals.resample.time_normalise`), then summarised by RMSE, RMSE normalised by the
range of the experimental mean curve, and Pearson's r.  An optional
statistical parametric mapping (SPM1D) one-sample t-test is available through
the GPL-3 package ``spm1d``, which stays an optional dependency
(``pip install "reachlab[spm]"``).

Units
-----
Time in s (any consistent unit works; only its span matters), movement
percentage in %, curve values in their own unit (unchanged); ``rmse`` is in
the curve's unit, ``nrmse`` and ``r`` are dimensionless.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy import stats

from reachlab.errors import InputShapeError, ParameterError, check_finite_array
from reachlab.signals.resample import time_normalise

SPM_INSTALL = 'pip install "reachlab[spm]"'


def curve_agreement(sim, exp_mean, /) -> dict:
    """RMSE, range-normalised RMSE and Pearson r of two curves on the same nodes.

    Parameters
    ----------
    sim, exp_mean : array_like, same shape
        Simulated and experimental mean curves (flattened if 2-D), >= 2 values.

    Returns
    -------
    dict
        ``rmse = sqrt(mean((sim - exp)^2))``, ``nrmse = rmse / (max(exp) -
        min(exp))`` (NaN if the experimental curve is constant) and ``r``
        (:func:`scipy.stats.pearsonr`; NaN, without warning, if either curve
        is constant).

    Notes
    -----
    Units: ``rmse`` in the curves' unit; ``nrmse`` and ``r`` dimensionless.
    """
    a = check_finite_array("sim", sim).ravel()
    b = check_finite_array("exp_mean", exp_mean).ravel()
    if np.shape(sim) != np.shape(exp_mean):
        raise InputShapeError(f"exp_mean: expected the shape of sim {np.shape(sim)}, got {np.shape(exp_mean)}")
    if a.size < 2:
        raise InputShapeError(f"sim: expected at least 2 values, got {a.size}")
    rmse = float(np.sqrt(np.mean((a - b) ** 2)))
    span = float(np.ptp(b))
    nrmse = rmse / span if span > 0 else math.nan
    r = float(stats.pearsonr(a, b).statistic) if span > 0 and np.ptp(a) > 0 else math.nan
    return dict(rmse=rmse, nrmse=nrmse, r=r)


def compare_curves(sim_curves: dict, exp_curves: dict, /, *, n_points: int = 101) -> pd.DataFrame:
    """Compare named simulated curves with experimental mean curves.

    Parameters
    ----------
    sim_curves : dict
        ``name -> (t, y)`` simulated curves (``y`` (T,) or (T, k)).
    exp_curves : dict
        ``name -> (t, y_mean)`` experimental mean curves; every name must be
        in ``sim_curves`` (extra simulated names are ignored).
    n_points : int
        Nodes of the common 0–100 % axis (:func:`reachlab.signals.resample.time_normalise`).

    Returns
    -------
    pandas.DataFrame
        Rows ``curve, rmse, nrmse, r`` (see :func:`curve_agreement`), in the
        order of ``exp_curves``; a k-column curve gives rows ``name[0]`` …
        ``name[k-1]``.

    Notes
    -----
    Units: ``rmse`` in each curve's unit; ``nrmse``, ``r`` dimensionless.
    """
    missing = [name for name in exp_curves if name not in sim_curves]
    if missing:
        raise ParameterError(f"sim_curves: expected every experimental curve name, missing {missing}")
    rows = []
    for name, (te, ye) in exp_curves.items():
        ts, ys = sim_curves[name]
        _, e = time_normalise(te, ye, n_points=n_points)
        _, s = time_normalise(ts, ys, n_points=n_points)
        if s.shape != e.shape:
            raise InputShapeError(f"sim_curves[{name!r}]: expected {e.shape[1:] or 1} channel(s) like "
                                  f"exp_curves, got shape {s.shape[1:] or 1}")
        if e.ndim == 1:
            rows.append(dict(curve=str(name), **curve_agreement(s, e)))
        else:
            rows += [dict(curve=f"{name}[{j}]", **curve_agreement(s[:, j], e[:, j])) for j in range(e.shape[1])]
    return pd.DataFrame(rows, columns=["curve", "rmse", "nrmse", "r"])


def spm1d_ttest(sim, exp_curves, /, *, alpha: float = 0.05, two_tailed: bool = True) -> dict:
    """SPM1D one-sample t-test of subjects' curves against a simulated curve (optional).

    Parameters
    ----------
    sim : array_like, shape (Q,)
        Simulated curve on the same Q time-normalised nodes.
    exp_curves : array_like, shape (J, Q)
        One time-normalised experimental curve per subject, J >= 2.
    alpha : float
        Type I error rate of the random-field-theory inference.
    two_tailed : bool
        Two-tailed inference (default).

    Returns
    -------
    dict
        ``t`` (SPM{t} curve, shape (Q,)), ``t_critical``, ``h0reject`` and
        ``clusters`` (list of ``(start_node, end_node, p)``).

    Raises
    ------
    ParameterError
        If ``spm1d`` (GPL-3, optional) is not installed, or bad shapes.

    Notes
    -----
    Units: ``sim`` and ``exp_curves`` share one unit; the output is dimensionless.
    """
    try:
        import spm1d  # noqa: PLC0415 - optional GPL-3 dependency, imported lazily
    except ImportError:
        raise ParameterError(f"spm1d_ttest: expected the optional package 'spm1d' (GPL-3), not installed; "
                             f"install it with: {SPM_INSTALL}") from None
    y = check_finite_array("exp_curves", exp_curves, ndim=2)
    mu = check_finite_array("sim", sim, shape=(y.shape[1],))
    if y.shape[0] < 2:
        raise InputShapeError(f"exp_curves: expected at least 2 subjects (rows), got {y.shape[0]}")
    ti = spm1d.stats.ttest(y, mu).inference(alpha, two_tailed=two_tailed)
    clusters = [(float(c.endpoints[0]), float(c.endpoints[1]), float(c.P)) for c in ti.clusters]
    return dict(t=np.asarray(ti.z, dtype=float), t_critical=float(ti.zstar), h0reject=bool(ti.h0reject),
                clusters=clusters)
