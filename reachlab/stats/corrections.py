"""Multiple-comparison corrections of p values (wrapping statsmodels).

Units
-----
p values are probabilities (dimensionless, in [0, 1]).
"""
from __future__ import annotations

import numpy as np

from reachlab.errors import ParameterError

#: reachlab method name -> :func:`statsmodels.stats.multitest.multipletests` method
METHODS = {"holm": "holm", "fdr": "fdr_bh", "none": None}


def adjust_pvalues(p, *, method: str) -> np.ndarray:
    """Adjust a family of p values for multiple comparisons.

    Parameters
    ----------
    p : array_like
        1-D p values of one family of tests.  NaN entries (tests that could not
        be run) are passed through as NaN and are not counted in the family.
    method : {'holm', 'fdr', 'none'}
        ``'holm'``: Holm–Bonferroni step-down (family-wise error rate);
        ``'fdr'``: Benjamini–Hochberg false discovery rate (statsmodels
        ``'fdr_bh'``); ``'none'``: returned unchanged (as a copy).

    Returns
    -------
    numpy.ndarray
        Adjusted p values, same shape as ``p``.

    Raises
    ------
    ParameterError
        Unknown ``method``, ``p`` not 1-D, or values outside [0, 1].

    Notes
    -----
    Units: dimensionless probabilities.  The adjustment is
    :func:`statsmodels.stats.multitest.multipletests` (``is_sorted=False``).
    """
    if method not in METHODS:
        raise ParameterError(f"method: expected one of {sorted(METHODS)}, got {method!r}")
    try:
        arr = np.array(p, dtype=float)
    except (TypeError, ValueError):
        raise ParameterError(f"p: expected a 1-D array of p values, got {type(p).__name__}") from None
    if arr.ndim != 1:
        raise ParameterError(f"p: expected a 1-D array of p values, got shape {arr.shape}")
    ok = ~np.isnan(arr)
    bad = ok & ((arr < 0) | (arr > 1))
    if bad.any():
        raise ParameterError(f"p: expected values in [0, 1], got {arr[bad][0]} at index {int(np.argmax(bad))}")
    if METHODS[method] is None or not ok.any():
        return arr
    from statsmodels.stats.multitest import multipletests  # statsmodels takes ~0.5 s to import: on first use

    out = np.full(arr.shape, np.nan)
    out[ok] = multipletests(arr[ok], method=METHODS[method])[1]
    return out
