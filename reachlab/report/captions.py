"""Table and figure captions of the report: numbering, and α and the correction in every table caption.

Units
-----
None (text).
"""
from __future__ import annotations

import re

from reachlab.vocabulary import CORRECTION_LABELS

#: table keys whose cells come from significance tests (markers, counts of 'ns', claims)
TESTED_TABLES = frozenset({"claims", "table3", "table4", "ranking", "diagnostics", "table3_paper", "table4_paper",
                           "ranking_paper", "personalised", "summary_ranking", "summary_claims"})
#: the paper's own table numbers; every other table is numbered from 5 in order of appearance
PAPER_TABLE_NUMBERS = {"table1": "1", "table2": "2", "table3": "3", "table4": "4"}
_PREFIX = re.compile(r"^\s*Table\s+\d+\s*[-–—:.]\s*")
_OWN_STATS = re.compile(r"\s*\(α = [^)]*\)")


class Numbering:
    """Hands out table numbers: the paper's Tables 1–4 keep theirs, the others count from 5."""

    def __init__(self, *, first: int = 5):
        self._next = first

    def table(self, key: str, /) -> str:
        """The number of table ``key`` (a new one for every call with a non-paper key)."""
        if key in PAPER_TABLE_NUMBERS:
            return PAPER_TABLE_NUMBERS[key]
        number, self._next = str(self._next), self._next + 1
        return number


def statistics_text(statistics, /) -> str:
    """``α = 0.05, correction: none (uncorrected p values)`` from the study's settings."""
    alpha, correction = statistics.get("alpha"), statistics.get("correction")
    a = f"α = {alpha:g}" if alpha is not None else "α not recorded"
    c = CORRECTION_LABELS.get(correction, "not recorded") if correction is not None else "not recorded"
    return f"{a}, multiple-comparison correction: {c}"


def marker_text(statistics, /) -> str:
    """What the markers of Tables 3 and 4 mean, with α and the correction used."""
    alpha = statistics.get("alpha")
    a = f"{alpha:g}" if alpha is not None else "α (not recorded)"
    return (f"Markers: * p < α = {a} (two-sided one-sample t-test of the simulated value against the "
            f"experimental mean; p after correction), (ns) not significant (p ≥ α), † not converged; "
            f"{statistics_text(statistics)}.")


def table_caption(key: str, base: str, statistics, /, *, constant=()) -> str:
    """Caption of table ``key``: ``base`` without a leading "Table N -" or its own α, plus the statistics.

    ``constant``: ``(header, value)`` of columns left out because every row holds the same value.
    """
    base = _OWN_STATS.sub("", _PREFIX.sub("", str(base or "").strip()))
    if key in ("table3", "table4", "table3_paper", "table4_paper"):
        base = base.split("; *")[0].rstrip(" .;") + "."
    parts = [base.strip()] if base.strip() else []
    if constant:
        parts.append("All rows: " + "; ".join(f"{h.lower()} {v}" for h, v in constant) + ".")
    if key in ("table3", "table4", "table3_paper", "table4_paper"):
        parts.append(marker_text(statistics))
    elif key in TESTED_TABLES:
        parts.append(f"Tests: {statistics_text(statistics)}.")
    else:
        parts.append(f"No significance tests in this table (the study's tests: {statistics_text(statistics)}).")
    return " ".join(parts)
