"""Which quantities of a non-unique run depend on the start, and how the tables and claims mark them."""
import numpy as np
import pandas as pd

from reachlab.stats.arbitrary import NOT_UNIQUE, arbitrary_quantities, left_arbitrary
from reachlab.stats.claims import paper_claims
from reachlab.stats.tables import table2, table4


def test_what_each_flat_cost_leaves_to_the_start():
    assert arbitrary_quantities({"cost": "com", "unique": False}) == ("total_power_sq_J2", "total_energy_J",
                                                                       "p6_norm")
    assert arbitrary_quantities({"cost": "error", "unique": False}) == (
        "total_power_sq_J2", "final_com_sq_m2", "com_ap_mm", "com_ml_mm", "total_energy_J", "p6_norm")
    assert arbitrary_quantities({"cost": "power+com", "unique": False}) == ("total_energy_J", "p6_norm")
    assert arbitrary_quantities({"cost": "com", "unique": True}) == ()
    # tie-broken: the stated tie-break's answer, the same from every start; CSV text values read as such
    assert not left_arbitrary({"cost": "com", "unique": False, "tie_break": "nearest_start"})
    assert left_arbitrary({"cost": "com", "unique": "False", "tie_break": "none"})
    assert not left_arbitrary({"cost": "com", "unique": np.nan})


def _sim():
    rows = []
    for t in ("high", "middle", "low"):
        for c in ("error", "power", "com", "power+com"):
            rows.append(dict(target=t, cost=c, formulation="constrained", converged=True, total_power_sq_J2=1.0,
                             final_com_sq_m2=1.0, com_ap_mm=1.0, com_ml_mm=1.0, total_energy_J=1.0, p6_norm=1.0,
                             cpu_s=0.1, iterations=3, final_error_mm=2.0, unique=c in ("power", "power+com"),
                             n_flat=0 if c in ("power", "power+com") else 60, tie_break="none"))
    return pd.DataFrame(rows)


def test_table2_lists_the_start_dependent_quantities():
    t2 = table2(_sim()).set_index(["target", "cost"])
    assert t2.loc[("high", "com"), "start_dependent"] == "total_power_sq_J2, total_energy_J, p6_norm"
    assert t2.loc[("high", "power"), "start_dependent"] == ""
    assert "start_dependent" in t2.attrs["caption"]


def test_table4_marks_min_com_energy_not_min_power(tmp_path):
    from reachlab.stats import compare_to_reference

    sim = _sim()
    comp = compare_to_reference(sim, "paper", metrics=("total_energy_J",))
    t4 = table4(comp).set_index("cost")
    assert t4.loc["com", "high_display"].endswith(NOT_UNIQUE)
    assert not t4.loc["power", "high_display"].endswith(NOT_UNIQUE)
    assert NOT_UNIQUE in t4.attrs["caption"]


def test_claims_evidence_names_the_start_dependent_runs():
    got = paper_claims(_sim(), None, None).set_index("claim")
    assert "not unique, start-dependent: high/error: total_power_sq_J2" in got.loc["C3", "evidence"]
    assert "high/com: total_power_sq_J2, total_energy_J, p6_norm" in got.loc["C1", "evidence"]
    tied = paper_claims(_sim().assign(tie_break="nearest_start"), None, None).set_index("claim")
    assert "not unique" not in tied.loc["C1", "evidence"]
