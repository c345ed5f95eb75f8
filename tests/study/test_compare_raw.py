"""compare against ingested data (raw-data route), curves, personalised paired tests."""
import numpy as np
import pandas as pd
import pytest
from scipy import stats as sps

from reachlab.study.compare import CompareSettings, run_comparison
from reachlab.ingest import load_subject_means
from reachlab.study.personalised import run_personalised


@pytest.fixture(scope="module")
def raw_result(small_study, tmp_path_factory):
    _, processed = small_study
    out = tmp_path_factory.mktemp("cmp_raw")
    return run_comparison(CompareSettings(reference=str(processed)), out_dir=out), processed, out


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
    curves = pd.read_csv(out / "tables" / "curves.csv")
    assert set(curves["cost"]) == {"error", "power", "com", "power+com", "jerk"}
    jerk = curves[curves["cost"] == "jerk"]
    assert not jerk["curve"].str.startswith("com_disp").any()  # min jerk has no COM
    assert np.isfinite(curves["rmse"]).all() and (curves["rmse"] >= 0).all()
    assert "mean_nrmse" in res.tables["ranking"].columns


def test_personalised_paired_tests(small_study, tmp_path):
    raw, processed = small_study
    tables = run_personalised(raw / "subjects.csv", processed, out_dir=tmp_path, jobs=1)
    paired = tables["personalised"]
    assert set(paired["cost"]) == {"error", "power", "com", "power+com"} and (paired["n"] == 3).all()
    sweep = pd.read_parquet(tmp_path / "simulations" / "sweep.parquet")
    means = load_subject_means(processed)
    row = paired[(paired["target"] == "high") & (paired["cost"] == "com") & (paired["metric"] == "com_ap_mm")].iloc[0]
    sims = sweep[(sweep["target"] == "high") & (sweep["cost"] == "com")].set_index("subject")["com_ap_mm"]
    obs = means[means["target"] == "high"].set_index("subject")["com_ap_mm"]
    ref = sps.ttest_rel(obs.loc[sims.index], sims)
    assert row["t"] == pytest.approx(ref.statistic) and row["p"] == pytest.approx(ref.pvalue)
    curves = tables["personalised_curves"]
    assert set(curves["subject"]) == set(means["subject"].astype(str))
    assert (tmp_path / "tables" / "personalised.csv").exists()


def test_any_per_trial_metric_can_be_tested(small_study, tmp_path):
    _, processed = small_study
    metrics = ("com_ap_mm", "com_ml_mm", "total_energy_J", "peak_hand_speed_m_s")
    res = run_comparison(CompareSettings(reference=str(processed), metrics=metrics), out_dir=tmp_path)
    speed = res.comparisons[res.comparisons["metric"] == "peak_hand_speed_m_s"]
    assert len(speed) == 12 and speed["t"].notna().all()
    assert res.tables["table3"].shape[0] > 0
