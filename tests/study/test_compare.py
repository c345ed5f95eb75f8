"""reachlab.study.compare: against the paper's published summary (no raw data), against ingested
data (raw-data route, curves), and the settings a comparison records."""
import json

import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

import reachlab as rl
import reachlab.study.compare
from reachlab.ingest import load_subject_means
from reachlab.settings import CompareSettings, SimulationSettings
from reachlab.study.compare import ComparisonSpec, load_spec, run_comparison, save_spec
from tests.conftest import CHANGES, PLUGIN


def test_plugin_row_in_every_table(result):
    res, out = result
    for name in ("table2", "table3", "table4", "ranking"):
        df = pd.read_csv(out / "tables" / f"{name}.csv")
        col = "cost" if "cost" in df.columns else "strategy"
        assert (df[col].astype(str) == "error+angular_jerk").any(), name
        assert (out / "tables" / f"{name}.md").read_text().count("error+angular_jerk") >= 1
        assert "angular" in (out / "tables" / f"{name}.tex").read_text()


def test_tables_hold_the_computed_numbers(result):
    res, out = result
    t2 = pd.read_csv(out / "tables" / "table2.csv")
    merged = t2.merge(res.sim, on=["target", "cost"], suffixes=("", "_sim"))
    assert len(merged) == 15  # 3 targets × (4 strategies + plug-in)
    np.testing.assert_allclose(merged["total_power_sq_J2"], merged["total_power_sq_J2_sim"], rtol=1e-9)
    t3 = pd.read_csv(out / "tables" / "table3.csv")
    c = res.comparisons.set_index(["target", "cost", "metric"])
    row = t3[(t3["cost"] == "power+com") & (t3["metric"] == "com_ap_mm")].iloc[0]
    for target in rl.TARGETS:
        assert row[target] == pytest.approx(c.loc[(target, "power+com", "com_ap_mm"), "simulated"])
        assert row[f"{target}_marker"] == c.loc[(target, "power+com", "com_ap_mm"), "marker"]


def test_paper_reference_markers_follow_published_summary(result):
    res, _ = result
    c = res.comparisons
    row = c[(c["target"] == "high") & (c["cost"] == "error") & (c["metric"] == "com_ap_mm")].iloc[0]
    # the published experiment: 58.7 ± 17.9 mm (SEM, n = 15)
    assert row["ref_mean"] == pytest.approx(58.7) and row["n"] == 15 and row["dispersion_given"] == "sem"
    t = (58.7 - row["simulated"]) / 17.9
    assert row["t"] == pytest.approx(t, rel=1e-9)


def test_winners_and_ranking(result):
    res, _ = result
    w = res.winners()
    assert set(w["metric"]) == {"com_ap_mm", "com_ml_mm", "total_energy_J"}
    rank = res.tables["ranking"]
    assert rank["rank"].tolist() == sorted(rank["rank"].tolist())


def test_rerun_reuses_simulations(result):
    res, out = result
    again = run_comparison(ComparisonSpec(CompareSettings(costs=(PLUGIN,), correction="holm")), out_dir=out)
    assert again.records["cached"].all()
    pd.testing.assert_frame_equal(again.comparisons, res.comparisons)


def test_unknown_reference_name(tmp_path):
    with pytest.raises(rl.ReachlabError):
        run_comparison(ComparisonSpec(CompareSettings(reference="nature2031")), out_dir=tmp_path)


def test_tost_columns_in_comparisons(tmp_path):
    res = run_comparison(ComparisonSpec(CompareSettings(equivalence_margins={"com_ap_mm": 25.0})), out_dir=tmp_path)
    c = res.comparisons
    ap = c[c["metric"] == "com_ap_mm"]
    assert {"tost_margin", "tost_p", "equivalent"} <= set(c.columns)
    assert ap["tost_p"].notna().all() and (ap["tost_margin"] == 25.0).all()
    assert c.loc[c["metric"] != "com_ap_mm", "tost_p"].isna().all()


# --- against ingested data (the raw-data route)
@pytest.fixture(scope="module")
def raw_result(small_study, tmp_path_factory):
    _, processed = small_study
    out = tmp_path_factory.mktemp("cmp_raw")
    return run_comparison(ComparisonSpec(CompareSettings(reference=str(processed))), out_dir=out), processed, out


def test_raw_route_uses_subject_means(raw_result):
    res, processed, _ = raw_result
    c = res.comparisons
    assert set(c["route"]) == {"raw"} and (c["n"] == 3).all()
    means = load_subject_means(processed)
    row = c[(c["target"] == "low") & (c["cost"] == "power") & (c["metric"] == "total_energy_J")].iloc[0]
    values = means.loc[means["target"] == "low", "total_energy_J"].to_numpy()
    expected = sps.ttest_1samp(values, row["simulated"])
    assert row["t"] == pytest.approx(expected.statistic) and row["p"] == pytest.approx(expected.pvalue)


def test_curve_agreement_table(raw_result):
    res, _, out = raw_result
    curves = pd.read_csv(out / "tables" / "curves.csv", comment="#")  # synthetic data: a '# SYNTHETIC DATA' line
    assert set(curves["cost"]) == {"error", "power", "com", "power+com", "min-jerk"}
    jerk = curves[curves["cost"] == "min-jerk"]
    assert not jerk["curve"].str.startswith("com_disp").any()  # min jerk has no COM
    assert np.isfinite(curves["rmse"]).all() and (curves["rmse"] >= 0).all()
    assert "mean_nrmse" in res.tables["ranking"].columns


def test_any_per_trial_metric_can_be_tested(small_study, tmp_path):
    _, processed = small_study
    metrics = ("com_ap_mm", "com_ml_mm", "total_energy_J", "peak_hand_speed_m_s")
    res = run_comparison(ComparisonSpec(CompareSettings(reference=str(processed), metrics=metrics)), out_dir=tmp_path)
    speed = res.comparisons[res.comparisons["metric"] == "peak_hand_speed_m_s"]
    assert len(speed) == 12 and speed["t"].notna().all()
    assert res.tables["table3"].shape[0] > 0


# --- the settings a comparison records
def test_report_rereads_the_recorded_settings(tmp_path):
    sim = SimulationSettings(**{k: v for k, v in CHANGES.items()})
    spec = ComparisonSpec(CompareSettings(costs=(PLUGIN,), equivalence_margins={"com_ap_mm": 20.0}), simulation=sim)
    path = save_spec(spec, tmp_path / "compare.json", sim_dir=tmp_path / "x")
    assert load_spec(path) == spec
    saved = json.loads(path.read_text())   # the [compare] settings at the top level, as before
    assert {"costs", "reference_motions", "reference", "correction", "alpha", "metrics", "equivalence_margins",
            "robustness_noise_rad", "subject", "simulation",
            "claim_variants", "sim_dir"} == set(saved)
    assert reachlab.study.compare.recorded_sim_dir(path) == tmp_path / "x"


def test_a_broken_reference_fails_before_anything_is_simulated(small_study, tmp_path):
    import shutil

    from reachlab.errors import FileFormatError
    processed = tmp_path / "processed"
    shutil.copytree(small_study[1], processed)
    next((processed / "trajectories").glob("*.parquet")).unlink()
    with pytest.raises(FileFormatError, match="trajectory of ok trial .* is missing"):
        run_comparison(ComparisonSpec(CompareSettings(reference=str(processed))), out_dir=tmp_path / "reports")
    assert not (tmp_path / "reports").exists()


def test_result_and_settings_repr(result):
    res, out = result
    lines = repr(res).splitlines()
    n_conv = int(res.records["converged"].sum())
    assert lines[0] == (f"ComparisonResult: {len(res.records)} simulations (error, power, com, power+com, "
                        f"error+angular_jerk, min-jerk) at 3 targets, {n_conv} converged")
    n_ns = int((res.comparisons["marker"] == "ns").sum())
    assert lines[1].endswith(f"(n = 15); {len(res.comparisons)} t-tests, {n_ns} not significant (ns)")
    rank = res.tables["ranking"]
    assert lines[2].startswith(f"  ranking: 1. {rank['cost'].iloc[0]} ({rank['ns_display'].iloc[0]} ns), 2. ")
    claims = res.tables["claims"]
    own = claims[claims["this_configuration"]]
    assert lines[3] == f"  paper's claims held (this configuration): {int(own['held'].sum())} of {len(own)}"
    assert lines[4].startswith(f"  tables in {out / 'tables'}: table2, table3")
    assert len(lines) == 5 and max(map(len, lines)) < 400
    html = res._repr_html_()
    assert html.count("<tr") == len(rank) + 1 and "<h4>Ranking</h4>" in html
    s = ComparisonSpec(CompareSettings(reference="data/processed", costs=(PLUGIN,)),
                       simulation=SimulationSettings(starts=4))
    assert repr(ComparisonSpec()) == "ComparisonSpec()"
    assert repr(s) == f"ComparisonSpec(compare=CompareSettings(reference='data/processed', costs=({PLUGIN!r},)), " \
                      "simulation=SimulationSettings(starts=4))"
    names = {"ComparisonSpec": ComparisonSpec, "CompareSettings": CompareSettings, "SimulationSettings": SimulationSettings}
    assert eval(repr(s), names) == s


def test_measured_start_postures_lie_within_table1(small_study):
    """The mean onset posture is clipped to the Table 1 ranges (a locked DoF's noise cannot start a run outside)."""
    from reachlab.body.joints import limits_rad
    from reachlab.ingest import mean_initial_posture
    from reachlab.study.compare import initial_postures
    _, processed = small_study
    lower, upper = limits_rad()
    got = initial_postures(str(processed), ["high", "low"])
    for target, q0 in got.items():
        q0 = np.asarray(q0)
        assert np.all(q0 >= lower) and np.all(q0 <= upper)
        np.testing.assert_array_equal(q0, np.clip(mean_initial_posture(processed, target=target), lower, upper))


def test_trials_the_tables_leave_out_are_named():
    import pandas as pd

    from reachlab.study.compare import left_out_trials
    trials = pd.DataFrame({"trial_id": ["S1_high_1", "S1_stoop_1", "S1_high_2", "S1_static_0", "S1_low_1"],
                           "target": ["high", "stoop", "high", "static", "low"], "ok": [True, True, False, True, True],
                           "movement": ["reach", "reach", "", "none", "none"]})
    left = left_out_trials(trials)
    assert list(left["trial_id"]) == ["S1_stoop_1", "S1_static_0", "S1_low_1"]
    assert list(left["reason"]) == ["a task other than high, middle, low"] * 2 + ["no reach (movement none)"]


def test_the_reference_motions_are_those_of_the_settings_and_claim_c7_keeps_min_jerk():
    from reachlab.study.compare import claim_specs, comparison_specs

    def names(specs):
        return sorted({s.cost.name for s in specs})

    default = comparison_specs(ComparisonSpec())
    assert names(default) == ["com", "error", "min-jerk", "power", "power+com"]
    assert [s.formulation for s in default if s.cost.closed_form] == ["closed-form"] * 3
    none = ComparisonSpec(CompareSettings(reference_motions=("none",), costs=("error+jerk",)))
    assert names(comparison_specs(none)) == ["com", "error", "error+jerk", "power", "power+com"]
    assert all("min-jerk" in names(v) for v in claim_specs(none).values())   # C7 tests the min-jerk path
