"""Which reported quantities a non-unique simulation leaves arbitrary (issue 23, item 1).

A simulation whose reduced Hessian has flat directions (``unique`` false in ``metrics.csv``,
:mod:`reachlab.simulation.uniqueness`) has a whole set of equally good postures; the optimiser's
start picks one.  What the cost and the task fix is still a property of the question: the final
hand error (the task), final COM² and its AP/ML components under a COM term, power² under a power
term.  Every other quantity of Tables 2–4 — power² and energy under min COM, everything but the
error under min Error, ‖p₆‖ — belongs to the start.  A run made unique by a stated tie-break
(``tie_break`` other than ``"none"``, :mod:`reachlab.simulation.tiebreak`) has none arbitrary: its
answer is the tie-break's, the same from every start.

Units
-----
None (metric names).
"""
from __future__ import annotations

import pandas as pd

#: the marker appended to a displayed value that depends on the start (the run is not unique)
NOT_UNIQUE = "\u2021"
#: the reported quantities each cost term (or the task) fixes
FIXED_BY = {"": ("final_error_mm",), "power": ("total_power_sq_J2",),
            "com": ("final_com_sq_m2", "com_ap_mm", "com_ml_mm")}
#: the quantities assessed (Tables 2–4 and ‖p₆‖)
REPORTED = ("total_power_sq_J2", "final_com_sq_m2", "com_ap_mm", "com_ml_mm", "total_energy_J", "p6_norm")
LEGEND = (f"{NOT_UNIQUE} not unique: the cost leaves part of the posture free (flat directions of the reduced "
          "Hessian), so this value depends on the optimiser's start")


def left_arbitrary(row) -> bool:
    """The run of ``row`` (a metrics row: ``unique``, optional ``tie_break``) is not unique and not tie-broken."""
    unique = row.get("unique", True)
    if unique is None or (not isinstance(unique, str) and pd.isna(unique)):
        return False
    tb = row.get("tie_break", "none")
    tie_broken = isinstance(tb, str) and tb not in ("", "none")
    unique = unique.strip().lower() in ("true", "1") if isinstance(unique, str) else bool(unique)
    return not unique and not tie_broken


def arbitrary_quantities(row) -> tuple[str, ...]:
    """The :data:`REPORTED` quantities of ``row`` that depend on the start (empty for a unique run)."""
    if not left_arbitrary(row):
        return ()
    terms = [t for t in str(row.get("cost", "")).split("+") if t != "error"]
    fixed = set(FIXED_BY[""]).union(*(FIXED_BY.get(t, ()) for t in terms))
    return tuple(q for q in REPORTED if q not in fixed)
