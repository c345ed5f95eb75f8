"""The paper's claims over optimiser starts: held only if held at every start (issue 23, item 3).

``reachlab compare`` with ``[simulate] starts`` > 1 evaluates every claim
(:func:`reachlab.stats.claims.paper_claims`) at every start of the robustness runs, per
start-noise level (``[compare] robustness_noise_rad``); :func:`over_starts` turns those counts and
the start-0 verdict into the reported one.

Units
-----
Noise levels in rad; counts.
"""
from __future__ import annotations

from collections.abc import Mapping

import pandas as pd


def share_column(level_rad: float) -> str:
    """The ``claims.csv`` column of the share of starts held at one start-noise level."""
    return f"held_share_{level_rad:g}_rad"


def over_starts(held_start0, shares: Mapping) -> tuple[object, str]:
    """A claim over starts: ``(held at every start, text)``.

    ``shares``: ``{noise level (rad): (n_held, n_evaluated)}`` over starts 0 … N−1 at that level
    (empty: no perturbed starts were run).  Held only if held at start 0 and at every evaluated
    start of every level; the text says which: ``"held at every start (…)"``, ``"held at start 0
    only (…)"``, ``"held at k of n starts at L rad (…)"``, ``"NOT held at start 0 (…)"``,
    ``"held at start 0 (no other starts run)"`` or ``"n/a"`` (start 0 not evaluable).

    Units
    -----
    Levels in rad; counts.
    """
    if held_start0 is pd.NA or held_start0 is None:
        return pd.NA, "n/a"
    detail = "; ".join(f"{level:g} rad: {k} of {n} starts" for level, (k, n) in shares.items())
    if not shares:
        return bool(held_start0), ("held at start 0 (no other starts run)" if held_start0 else "NOT held")
    if not held_start0:
        return False, f"NOT held at start 0 ({detail})"
    if all(k == n for k, n in shares.values()):
        return True, f"held at every start ({detail})"
    if all(k <= 1 for k, _ in shares.values()):
        return False, f"held at start 0 only ({detail})"
    worst = min(shares, key=lambda level: shares[level][0] / max(shares[level][1], 1))
    k, n = shares[worst]
    return False, f"held at {k} of {n} starts at {worst:g} rad ({detail})"
