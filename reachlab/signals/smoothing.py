"""Smoothing and differentiation of sampled signals — the one place time derivatives are taken.

* :func:`savgol` / :func:`savgol_derivatives`: the Savitzky-Golay filter of experimental trials
  (window and order as the caller says: ``[ingest] window``/``order``, the paper's 61 points, 4th
  order at 120 Hz by default);
* :func:`differentiate`: a short (15-point, 6th-order) Savitzky-Golay derivative for the fine
  1 ms grid of simulations, exact for polynomials of degree ≤ 6;
* :func:`gradient`: central differences, for tables whose derivative columns are missing and
  signals shorter than a filter window.

The filter fits a polynomial of degree ``order`` to each ``window``-sample neighbourhood (least
squares) and returns its value or derivative at the centre; near the ends the polynomial fitted
to the first/last full window is evaluated (``scipy.signal.savgol_filter(mode="interp")``), so a
polynomial of degree ≤ ``order`` and its derivatives come back exactly everywhere.

Units
-----
Signals in any unit ``u``; derivative ``k`` comes out in ``u / s**k`` (``delta = 1 / rate_hz``).
"""
from __future__ import annotations

import numpy as np

from reachlab.errors import InputShapeError, ParameterError

#: third-party modules this module loads on first use; process pools import them before forking
LAZY_MODULES = ("scipy.signal",)


def _check(n: int, window: int, order: int, deriv: int, rate_hz: float, source) -> None:
    where = f"{source}: " if source is not None else ""
    if isinstance(window, bool) or not isinstance(window, (int, np.integer)) or window < 3 or window % 2 == 0:
        raise ParameterError(f"{where}window: expected an odd integer >= 3, got {window!r}")
    if isinstance(order, bool) or not isinstance(order, (int, np.integer)) or not 0 <= order < window:
        raise ParameterError(f"{where}order: expected an integer in [0, window={window}), got {order!r}")
    if isinstance(deriv, bool) or not isinstance(deriv, (int, np.integer)) or deriv < 0:
        raise ParameterError(f"{where}deriv: expected an integer >= 0, got {deriv!r}")
    if not (np.isfinite(rate_hz) and rate_hz > 0):
        raise ParameterError(f"{where}rate_hz: expected a positive sampling rate in Hz, got {rate_hz!r}")
    if n < window:
        raise ParameterError(f"{where}trial too short for the Savitzky-Golay filter: expected at least "
                             f"window={window} samples, got {n}")


def savgol(x, /, *, window: int, order: int, deriv: int = 0, rate_hz: float, source=None) -> np.ndarray:
    """Savitzky-Golay smoothed signal (``deriv=0``) or its ``deriv``-th time derivative.

    Parameters
    ----------
    x : (T,) or (T, ...) array, filtered along axis 0 (time).
    window : odd window length, samples.
    order : polynomial order; derivatives above ``order`` are 0.
    deriv : derivative order (0 = smoothing).
    rate_hz : sampling rate, Hz.
    source : file or name reported in error messages.

    Returns
    -------
    ndarray, same shape as ``x``.

    Raises
    ------
    ParameterError
        Bad ``window``/``order``/``deriv``/``rate_hz``, or fewer than ``window`` samples
        ("trial too short", naming ``source`` and ``window``).

    Units
    -----
    ``x`` in ``u`` → ``u / s**deriv``.
    """
    a = np.asarray(x, dtype=float)
    if a.ndim == 0:
        raise InputShapeError(f"x: expected an array with a time axis, got a scalar {x!r}")
    _check(a.shape[0], window, order, deriv, float(rate_hz), source)
    from scipy.signal import savgol_filter  # scipy.signal takes ~0.8 s to import: only when filtering

    return savgol_filter(a, int(window), int(order), deriv=int(deriv), delta=1.0 / float(rate_hz),
                         axis=0, mode="interp")


def savgol_derivatives(x, /, *, window: int, order: int, rate_hz: float, n: int = 3,
                       source=None) -> tuple[np.ndarray, ...]:
    """``(x̂, ẋ, ẍ, …)``: the smoothed signal and its first ``n`` derivatives (default 3: up to jerk).

    Units
    -----
    ``u``, ``u/s``, ``u/s²``, ``u/s³`` …
    """
    return tuple(savgol(x, window=window, order=order, deriv=k, rate_hz=rate_hz, source=source)
                 for k in range(n + 1))


#: local-polynomial differentiation on uniform grids (exact for polynomials of degree ≤ 6,
#: edges included: scipy's ``mode="interp"`` fits the edge windows)
DIFF_WINDOW, DIFF_ORDER = 15, 6


def differentiate(x, /, *, dt: float, order: int = 1) -> np.ndarray:
    """Time derivative of order 1–3 of a uniformly sampled signal ``(T, ...)``.

    A 15-point, 6th-order Savitzky-Golay derivative (``mode="interp"``): exact for polynomials
    up to degree 6 at every sample, edges included (repeated central differences lose ~60 % of a
    third derivative at the edges).  Signals shorter than the window fall back to repeated
    :func:`gradient`.

    Examples
    --------
    >>> import numpy as np
    >>> t = np.arange(0.0, 1.0, 0.01)
    >>> differentiate(t**2, dt=0.01)[[10, 50]].round(6)   # d(t²)/dt = 2t, edges included
    array([0.2, 1. ])

    Units
    -----
    ``x`` in ``u``, ``dt`` in s → ``u / s**order``.
    """
    if order not in (1, 2, 3):
        raise ParameterError(f"order: expected 1, 2 or 3, got {order!r}")
    if not dt > 0:
        raise ParameterError(f"dt: expected a positive time step in s, got {dt!r}")
    y = np.asarray(x, dtype=float)
    if y.shape[0] >= DIFF_WINDOW:
        from scipy.signal import savgol_filter  # scipy.signal takes ~0.8 s to import: only when filtering

        return savgol_filter(y, DIFF_WINDOW, DIFF_ORDER, deriv=order, delta=dt, axis=0, mode="interp")
    for _ in range(order):
        y = gradient(y, dt)
    return y


def gradient(x, spacing, /) -> np.ndarray:
    """First time derivative by central differences along axis 0 (second order one-sided at the ends).

    ``spacing``: the sample step (s) or the ``(T,)`` sample times (s).  Two-sample signals use
    first-order differences.

    Units
    -----
    ``x`` in ``u`` → ``u / s``.
    """
    y = np.asarray(x, dtype=float)
    return np.gradient(y, spacing, axis=0, edge_order=2 if y.shape[0] > 2 else 1)
