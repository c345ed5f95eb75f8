"""Statistics layer: t-tests against experiment, corrections, reference data, curves, tables.

Reproduces the "Data Analysis" of Sha & Thomas: each simulated COM displacement
and total energy is compared with the 15 subjects by a two-sided one-sample
t-test, per target height (paper Tables 3 and 4).

Units
-----
Each function documents its units; values are compared in the metric's unit
(mm for COM displacement, J for energy), as in the paper's tables.
"""
from __future__ import annotations

from reachlab.stats.agreement import compare_curves, curve_agreement, spm1d_ttest
from reachlab.stats.claims import CLAIM_IDS, CLAIM_STATEMENTS, claims_summary, paper_claims
from reachlab.stats.corrections import adjust_pvalues
from reachlab.stats.paired import paired_ttest
from reachlab.stats.paper_check import paper_marker_check
from reachlab.stats.reference import load_paper_simulations, load_reference
from reachlab.stats.robustness import spread_summary, start_spread, weighted_cost_spread
from reachlab.stats.sim_vs_reference import compare_to_reference, rank_strategies
from reachlab.stats.tables import diagnostics_table, ranking_table, table2, table3, table4, write_table
from reachlab.stats.ttest import TOSTResult, TTestResult, one_sample_ttest, tost_equivalence

__all__ = [
    "one_sample_ttest", "tost_equivalence", "TTestResult", "TOSTResult",
    "adjust_pvalues",
    "load_reference", "load_paper_simulations",
    "compare_to_reference", "rank_strategies",
    "curve_agreement", "compare_curves", "spm1d_ttest",
    "write_table", "table2", "table3", "table4", "ranking_table", "diagnostics_table",
    "paper_marker_check", "paired_ttest",
    "paper_claims", "claims_summary", "CLAIM_IDS", "CLAIM_STATEMENTS",
    "start_spread", "weighted_cost_spread", "spread_summary",
]
