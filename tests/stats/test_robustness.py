"""reachlab.stats.robustness: spreads over optimiser starts."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from reachlab.errors import ParameterError
from reachlab.stats import spread_summary, start_spread, weighted_cost_spread
from reachlab.stats.robustness import SPREAD_COLUMNS, WEIGHTED_COLUMNS


def frame(values: dict, *, target="high", cost="power", formulation="paper", converged=None, **extra):
    """One group's starts: ``values`` = metric -> list over starts 0, 1, …."""
    n = len(next(iter(values.values())))
    df = pd.DataFrame(dict(target=target, cost=cost, formulation=formulation, start=range(n), **values, **extra))
    if converged is not None:
        df["converged"] = converged
    return df


def row(out, metric):
    return out.set_index("metric").loc[metric]


def test_known_spread():
    starts = frame({"total_energy_J": [100.0, 101.0, 97.0]}, converged=[True, False, True])
    out = start_spread(starts, metrics=["total_energy_J"])
    assert list(out.columns) == list(SPREAD_COLUMNS) and len(out) == 1
    r = out.iloc[0]
    assert (r.n_starts, r.value_start0, r["min"], r["max"], r.max_abs_dev) == (3, 100.0, 97.0, 101.0, 3.0)
    assert r.rel_dev == pytest.approx(0.03) and not r.within
    assert r.n_not_converged == 1 and r.n_missing == 0
    assert start_spread(starts, metrics=["total_energy_J"], rel_tol=0.05)["within"].item()
    assert out.attrs == {"rel_tol": 0.02, "abs_tol_mm": 2.0}


def test_two_mm_rule_applies_to_mm_metrics_only():
    starts = frame({"com_ap_mm": [50.0, 51.5, 49.0], "com_ml_mm": [5.0, 7.5, 5.0],
                    "final_com_sq_m2": [0.001, 0.0011, 0.001]})
    out = start_spread(starts, metrics=["com_ap_mm", "com_ml_mm", "final_com_sq_m2"])
    ap, ml, sq = row(out, "com_ap_mm"), row(out, "com_ml_mm"), row(out, "final_com_sq_m2")
    assert ap.rel_dev == pytest.approx(0.03) and ap.within            # 1.5 mm ≤ 2 mm
    assert ml.max_abs_dev == pytest.approx(2.5) and not ml.within     # 2.5 mm and 50 %
    assert sq.max_abs_dev == pytest.approx(1e-4) and not sq.within    # tiny absolute, 10 % relative
    assert start_spread(starts, metrics=["com_ml_mm"], abs_tol_mm=3.0)["within"].item()


def test_default_metrics_and_paper_order():
    metrics = ("total_power_sq_J2", "final_com_sq_m2", "com_ap_mm", "com_ml_mm", "total_energy_J")
    parts = [frame({m: [1.0, 1.0] for m in metrics}, target=t, cost=c)
             for t in ("low", "high", "middle") for c in ("power+com", "error")]
    out = start_spread(pd.concat(parts, ignore_index=True))
    assert len(out) == 6 * 5 and out["within"].all() and (out["rel_dev"] == 0).all()
    assert list(out["target"].drop_duplicates()) == ["high", "middle", "low"]
    assert list(out["cost"].drop_duplicates()) == ["error", "power+com"]
    assert list(out["metric"][:5]) == list(metrics)
    assert out["n_not_converged"].isna().all()  # no converged column


def test_single_start_is_within():
    out = start_spread(frame({"com_ap_mm": [12.0]}), metrics=["com_ap_mm"])
    r = out.iloc[0]
    assert (r.n_starts, r.max_abs_dev, r.rel_dev, bool(r.within)) == (1, 0.0, 0.0, True)


def test_nan_handling():
    out = start_spread(frame({"total_energy_J": [10.0, np.nan, 10.1]}), metrics=["total_energy_J"])
    r = out.iloc[0]
    assert r.n_missing == 1 and r.max_abs_dev == pytest.approx(0.1) and r.rel_dev == pytest.approx(0.01)
    assert not r.within  # a start without a value is not robust
    r = start_spread(frame({"total_energy_J": [np.nan, 1.0, 2.0]}), metrics=["total_energy_J"]).iloc[0]
    assert math.isnan(r.max_abs_dev) and math.isnan(r.rel_dev) and not r.within and r["min"] == 1.0
    r = start_spread(frame({"com_ap_mm": [np.nan, np.nan]}), metrics=["com_ap_mm"]).iloc[0]
    assert math.isnan(r["min"]) and r.n_missing == 2 and not r.within


def test_zero_start0_value():
    out = start_spread(frame({"a_J": [0.0, 0.0], "b_J": [0.0, 1e-3]}), metrics=["a_J", "b_J"])
    assert row(out, "a_J").rel_dev == 0.0 and row(out, "a_J").within
    assert row(out, "b_J").rel_dev == math.inf and not row(out, "b_J").within


def test_converged_strings_and_nan_count_as_not_converged():
    starts = frame({"total_energy_J": [1.0, 1.0, 1.0, 1.0]}, converged=["True", "false", np.nan, True])
    assert start_spread(starts, metrics=["total_energy_J"])["n_not_converged"].item() == 2


def test_errors():
    good = frame({"total_energy_J": [1.0, 1.1]})
    with pytest.raises(ParameterError, match=r"missing \['com_ap_mm'\]"):
        start_spread(good, metrics=["com_ap_mm"])
    with pytest.raises(ParameterError, match=r"missing \['formulation'\]"):
        start_spread(good.drop(columns="formulation"), metrics=["total_energy_J"])
    with pytest.raises(ParameterError, match="start 0"):
        start_spread(good.assign(start=[1, 2]), metrics=["total_energy_J"])
    with pytest.raises(ParameterError, match="duplicate"):
        start_spread(good.assign(start=[0, 0]), metrics=["total_energy_J"])
    with pytest.raises(ParameterError, match="'start' expected integers"):
        start_spread(good.assign(start=[0, 1.5]), metrics=["total_energy_J"])
    with pytest.raises(ParameterError, match="rel_tol"):
        start_spread(good, metrics=["total_energy_J"], rel_tol=-1)
    with pytest.raises(ParameterError, match="abs_tol_mm"):
        start_spread(good, metrics=["total_energy_J"], abs_tol_mm=float("nan"))
    with pytest.raises(ParameterError, match="metrics"):
        start_spread(good, metrics=[])
    with pytest.raises(ParameterError, match="starts"):
        start_spread({"a": 1})
    with pytest.raises(ParameterError, match=r"missing \['weighted_cost'\]"):
        weighted_cost_spread(good)
    with pytest.raises(ParameterError, match="spread_df"):
        spread_summary(pd.DataFrame({"x": [1]}))


def test_weighted_cost_spread():
    starts = pd.concat([frame({"weighted_cost": [10.0, 10.2, 9.9]}, converged=[True, True, False]),
                        frame({"weighted_cost": [5.0, 5.01]}, target="low")], ignore_index=True)
    out = weighted_cost_spread(starts)
    assert list(out.columns) == list(WEIGHTED_COLUMNS) and list(out["target"]) == ["high", "low"]
    hi, lo = out.iloc[0], out.iloc[1]
    assert (hi.value_start0, hi["min"], hi["max"], hi.best_start, hi.n_not_converged) == (10.0, 9.9, 10.2, 2, 1)
    assert hi.rel_spread == pytest.approx(0.3 / 9.9) and not hi.within
    assert lo.rel_spread == pytest.approx(0.002) and lo.within and lo.best_start == 0
    assert weighted_cost_spread(starts, rel_tol=0.05)["within"].all()
    one = weighted_cost_spread(frame({"weighted_cost": [3.0]})).iloc[0]
    assert one.rel_spread == 0.0 and one.within
    # a zero optimum (min COM cancels the COM shift): relative spread is meaningless, absolute counts
    zero = weighted_cost_spread(frame({"weighted_cost": [9e-18, 4e-26, 1.6e-17]})).iloc[0]
    assert zero.rel_spread > 1e6 and zero.within
    assert not weighted_cost_spread(frame({"weighted_cost": [9e-18, 1e-9]}), abs_tol=1e-12).iloc[0].within


def test_spread_summary():
    starts = pd.concat([frame({"com_ap_mm": [80.0, 85.0, 79.0], "total_energy_J": [10.0, 10.1, 10.0]},
                              converged=[True, False, True]),
                        frame({"com_ap_mm": [60.0, 60.5], "total_energy_J": [20.0, 20.0]}, target="low")],
                       ignore_index=True)
    text = spread_summary(start_spread(starts, metrics=["com_ap_mm", "total_energy_J"]))
    assert text.startswith("3 of 4 quantities within tolerance; worst: high/power/paper com_ap_mm: rel_dev 0.0625")
    assert "start 0 80 mm" in text and "range 79–85 mm" in text and "max |Δ| 5 mm" in text
    assert "1 not converged" in text
    ok = spread_summary(start_spread(starts[starts.target == "low"], metrics=["total_energy_J"]))
    assert ok.startswith("1 of 1 quantities within tolerance; worst: low/power/paper total_energy_J")
    w = spread_summary(weighted_cost_spread(starts.assign(weighted_cost=[1.0, 1.5, 1.0, 2.0, 2.0])))
    assert w.startswith("1 of 2 quantities within tolerance; worst: high/power/paper weighted_cost: rel_spread 0.5")
    assert spread_summary(start_spread(starts.iloc[:0], metrics=["com_ap_mm"])) == "0 quantities assessed"
