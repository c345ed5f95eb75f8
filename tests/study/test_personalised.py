"""reachlab.study.personalised: per-subject simulations, paired tests against each subject's data."""
import pandas as pd
import pytest
from scipy import stats as sps

from reachlab.ingest import load_subject_means
from reachlab.study.personalised import run_personalised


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
