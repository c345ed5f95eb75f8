"""reachlab.stats.sim_vs_reference: tidy comparisons, corrections and ranking."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest
from statsmodels.stats.multitest import multipletests

from reachlab.errors import ParameterError
from reachlab.stats import compare_to_reference, one_sample_ttest, rank_strategies
from reachlab.stats.sim_vs_reference import COMPARISON_COLUMNS


def test_columns_and_rows(paper_sim):
    out = compare_to_reference(paper_sim, "paper")
    assert list(out.columns[: len(COMPARISON_COLUMNS)]) == list(COMPARISON_COLUMNS)
    assert len(out) == 3 * 4 * 3
    assert not out.duplicated(["target", "cost", "metric"]).any()
    assert list(out["target"].drop_duplicates()) == ["high", "middle", "low"]
    assert (out["route"] == "summary").all() and (out["dispersion_given"] == "sem").all()
    np.testing.assert_array_equal(out["p_adj"], out["p"])


def test_matches_direct_ttest(paper_sim):
    out = compare_to_reference(paper_sim, "paper")
    r = out[(out.target == "high") & (out.cost == "power+com") & (out.metric == "com_ap_mm")].iloc[0]
    direct = one_sample_ttest(49.1, mean=58.7, sem=17.9, n=15)
    assert (r["t"], r["p"], r["mean_diff"], r["ci_low"]) == pytest.approx(
        (direct.t, direct.p, direct.mean_diff, direct.ci_low))
    assert r["marker"] == "ns" and r["simulated"] == 49.1 and r["ref_sd"] == pytest.approx(17.9 * math.sqrt(15))


def test_reproduces_paper_table3_markers(paper_sim):
    from reachlab.stats import load_paper_simulations

    out = compare_to_reference(paper_sim, "paper", metrics=("com_ap_mm", "com_ml_mm"))
    printed = load_paper_simulations().query("table == 3 and marker != ''")
    merged = out.merge(printed, left_on=["target", "cost", "metric"], right_on=["target", "cost", "metric"])
    assert len(merged) == 23
    assert (merged["marker_x"] == merged["marker_y"]).all()


def test_correction_per_family(paper_sim):
    out = compare_to_reference(paper_sim, "paper", correction="holm")
    for family, metrics in (("table3", {"com_ap_mm", "com_ml_mm"}), ("table4", {"total_energy_J"})):
        fam = out[out.family == family]
        assert set(fam["metric"]) == metrics
        np.testing.assert_allclose(fam["p_adj"], multipletests(fam["p"], method="holm")[1])
    assert ((out["p_adj"] < 0.05) == (out["marker"] == "*")).all()
    assert (out["correction"] == "holm").all()


def test_raw_route_from_subject_means(subject_dir):
    path, df = subject_dir
    sim = pd.DataFrame(dict(target=["high", "low"], cost=["power", "power"], com_ap_mm=[40.0, 90.0],
                            com_ml_mm=[1.0, 2.0], total_energy_J=[20.0, 60.0]))
    out = compare_to_reference(sim, path)
    assert (out["route"] == "raw").all() and (out["dispersion_given"] == "sample").all()
    r = out[(out.target == "low") & (out.metric == "total_energy_J")].iloc[0]
    x = df[df.target == "low"]["total_energy_J"].to_numpy()
    direct = one_sample_ttest(60.0, sample=x)
    assert (r["t"], r["p"], r["n"]) == pytest.approx((direct.t, direct.p, 5))


def test_equivalence_columns(paper_sim):
    out = compare_to_reference(paper_sim, "paper", equivalence_margins={"com_ap_mm": 50.0})
    ap = out[out.metric == "com_ap_mm"]
    assert ap["tost_p"].notna().all() and (ap["tost_margin"] == 50.0).all()
    assert out[out.metric == "total_energy_J"]["tost_p"].isna().all()
    with pytest.raises(ParameterError, match="equivalence_margins"):
        compare_to_reference(paper_sim, "paper", equivalence_margins={"cpu_s": 1.0})


def test_nan_simulated_value_gives_na_row(paper_sim):
    sim = paper_sim.copy()
    sim.loc[0, "com_ap_mm"] = np.nan
    out = compare_to_reference(sim, "paper", correction="fdr")
    bad = out[out["simulated"].isna()]
    assert len(bad) == 1 and bad["marker"].iloc[0] == "n/a" and np.isnan(bad["p_adj"].iloc[0])


def test_errors(paper_sim):
    sim = paper_sim.copy()
    sim.loc[0, "target"] = "side"
    with pytest.raises(ParameterError, match=r"missing \['side'\]"):
        compare_to_reference(sim, "paper")
    with pytest.raises(ParameterError, match="unknown|expected 'paper'"):
        compare_to_reference(paper_sim, "nonsense")
    with pytest.raises(ParameterError, match="correction"):
        compare_to_reference(paper_sim, "paper", correction="bonf")
    with pytest.raises(ParameterError, match="missing"):
        compare_to_reference(paper_sim.drop(columns=["com_ml_mm"]), "paper")
    with pytest.raises(ParameterError, match="duplicate"):
        compare_to_reference(pd.concat([paper_sim, paper_sim.iloc[:1]]), "paper")


def test_reference_n_too_small_names_target(tmp_path):
    pd.DataFrame(dict(subject=["a"], target=["high"], com_ap_mm=[1.0])).to_parquet(
        tmp_path / "subject_means.parquet", index=False)
    sim = pd.DataFrame(dict(target=["high"], cost=["com"], com_ap_mm=[2.0]))
    with pytest.raises(ParameterError, match="target='high', cost='com', metric='com_ap_mm'.*at least 2"):
        compare_to_reference(sim, tmp_path, metrics=("com_ap_mm",))


def test_rank_strategies(paper_sim):
    out = compare_to_reference(paper_sim, "paper")
    rank = rank_strategies(out)
    assert list(rank["cost"])[0] == "power+com"
    top = rank.iloc[0]
    assert (top["n_ns"], top["n_tests"], top["rank"]) == (9, 9, 1)
    sub = out[out.cost == "error"]
    err = rank[rank.cost == "error"].iloc[0]
    assert err["n_ns"] == (sub["marker"] == "ns").sum()
    assert err["mean_abs_t"] == pytest.approx(sub["t"].abs().mean())
    assert "n_ns" in rank.attrs["definition"]
    curves = pd.DataFrame(dict(cost=["error", "error", "com"], curve=["a", "b", "a"], nrmse=[0.2, 0.4, 0.1]))
    rank2 = rank_strategies(out, curves=curves)
    assert rank2.set_index("cost")["mean_nrmse"]["error"] == pytest.approx(0.3)
    assert np.isnan(rank2.set_index("cost")["mean_nrmse"]["power"])
    with pytest.raises(ParameterError, match="nrmse"):
        rank_strategies(out, curves=curves.drop(columns=["nrmse"]))


def test_formulations_are_separate_families(paper_sim):
    other = paper_sim.copy()
    other["formulation"] = "direct"
    other["com_ap_mm"] = other["com_ap_mm"] + 5.0
    both = pd.concat([paper_sim, other], ignore_index=True)
    out = compare_to_reference(both, "paper", correction="holm")
    assert len(out) == 2 * 36
    for (_, _), fam in out.groupby(["formulation", "family"]):
        np.testing.assert_allclose(fam["p_adj"], multipletests(fam["p"], method="holm")[1])
    single = compare_to_reference(paper_sim, "paper", correction="holm")
    np.testing.assert_allclose(out[out.formulation == "paper"]["p_adj"], single["p_adj"])
    with pytest.raises(ParameterError, match="metrics"):
        compare_to_reference(paper_sim, "paper", metrics=())


def test_rank_tie_on_n_ns_goes_to_the_smaller_mean_abs_t():
    """Equal numbers of non-significant comparisons: the smaller mean |t| ranks first."""
    comp = pd.DataFrame(dict(
        cost=["a", "a", "b", "b", "c", "c", "d"],
        t=[0.5, -3.0, -0.2, 2.5, 1.9, 1.9, np.nan],   # mean |t|: a 1.75, b 1.35, c 1.9
        p=[0.6, 0.01, 0.8, 0.02, 0.08, 0.08, np.nan],
        marker=["ns", "*", "ns", "*", "ns", "ns", "n/a"]))
    rank = rank_strategies(comp)
    assert list(rank["cost"]) == ["c", "b", "a", "d"]  # c: 2 ns; then b before a on |t|; d: nothing tested
    assert list(rank["n_ns"]) == [2, 1, 1, 0] and list(rank["rank"]) == [1, 2, 3, 4]
    assert rank.set_index("cost")["mean_abs_t"].to_dict() == pytest.approx(
        {"a": 1.75, "b": 1.35, "c": 1.9, "d": np.nan}, nan_ok=True)
