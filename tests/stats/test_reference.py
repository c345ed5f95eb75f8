"""reachlab.stats.reference: paper data files and ingest subject means."""
from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from reachlab.errors import FileFormatError, ParameterError, ReachlabError
from reachlab.stats import load_paper_simulations, load_reference


def test_paper_reference_rows():
    ref = load_reference("paper")
    assert len(ref) == 9
    assert set(ref["metric"]) == {"com_ap_mm", "com_ml_mm", "total_energy_J"}
    assert (ref["n"] == 15).all()
    row = ref[(ref.target == "high") & (ref.metric == "com_ap_mm")].iloc[0]
    assert (row["mean"], row["sem"], row["unit"]) == (58.7, 17.9, "mm")
    assert row["sd"] == pytest.approx(17.9 * math.sqrt(15))
    assert row["values"] is None
    e = ref[(ref.target == "middle") & (ref.metric == "total_energy_J")].iloc[0]
    assert (e["mean"], e["sem"], e["unit"]) == (50.86, 21.47, "J")
    assert "Table 4" in e["source"]


def test_paper_simulations_file():
    sims = load_paper_simulations()
    assert len(sims) == 72
    assert set(sims["cost"]) == {"error", "power", "com", "power+com"}
    cpu = sims[(sims.metric == "cpu_s") & (sims.target == "high") & (sims.cost == "power+com")]
    assert cpu["value"].iloc[0] == pytest.approx(5.43 * 3600)
    t3 = sims[sims.table == 3]
    assert (t3["marker"] == "").sum() == 1  # min Error / ML / low printed without marker
    row = sims[(sims.table == 4) & (sims.cost == "error") & (sims.target == "middle")].iloc[0]
    assert (row["value"], row["marker"]) == (61.64, "ns")
    assert set(sims[sims.table == 2]["metric"]) == {"total_power_sq_J2", "final_com_sq_m2", "cpu_s"}


def test_subject_means_directory(subject_dir):
    path, df = subject_dir
    ref = load_reference(path)
    assert set(ref["target"]) == {"high", "middle", "low"}
    assert "n_trials" not in set(ref["metric"])
    row = ref[(ref.target == "low") & (ref.metric == "com_ap_mm")].iloc[0]
    expected = df[df.target == "low"]["com_ap_mm"].to_numpy()
    np.testing.assert_allclose(np.sort(row["values"]), np.sort(expected))
    assert row["n"] == 5
    assert row["sd"] == pytest.approx(expected.std(ddof=1))
    assert row["sem"] == pytest.approx(expected.std(ddof=1) / math.sqrt(5))
    # the file itself is accepted too
    assert len(load_reference(path / "subject_means.parquet")) == len(ref)


def test_subject_means_nan_is_missing_subject(tmp_path):
    df = pd.DataFrame(dict(subject=["a", "b", "c"], target="high", n_trials=3, com_ap_mm=[1.0, np.nan, 3.0]))
    df.to_parquet(tmp_path / "subject_means.parquet", index=False)
    row = load_reference(tmp_path).iloc[0]
    assert row["n"] == 2 and row["mean"] == 2.0


def test_unknown_name_and_missing_dir(tmp_path):
    with pytest.raises(ParameterError, match="expected 'paper' or an ingest output directory"):
        load_reference("papers")
    with pytest.raises(ReachlabError, match="subject_means.parquet"):
        load_reference(tmp_path / "nowhere")
    with pytest.raises(ParameterError, match="got int"):
        load_reference(3)


def test_missing_target_and_metric():
    with pytest.raises(ParameterError, match=r"missing \['side'\]"):
        load_reference("paper", targets=["high", "side"])
    with pytest.raises(ParameterError, match=r"missing \['peak_hand_speed_m_s'\]"):
        load_reference("paper", metrics=["peak_hand_speed_m_s"])


def test_malformed_subject_means(tmp_path):
    (tmp_path / "subject_means.parquet").write_text("not parquet")
    with pytest.raises(FileFormatError, match="Parquet"):
        load_reference(tmp_path)
    pd.DataFrame(dict(subject=["a", "a"], target=["high", "high"], com_ap_mm=[1.0, 2.0])).to_parquet(
        tmp_path / "subject_means.parquet", index=False)
    with pytest.raises(FileFormatError, match="duplicate"):
        load_reference(tmp_path)
    pd.DataFrame(dict(subject=["a"], com_ap_mm=[1.0])).to_parquet(tmp_path / "subject_means.parquet", index=False)
    with pytest.raises(FileFormatError, match="'target'"):
        load_reference(tmp_path)


def test_reference_dataframe_passthrough():
    table = pd.DataFrame(dict(target=["high"], metric=["com_ap_mm"], mean=[10.0], sem=[2.0], n=[12]))
    ref = load_reference(table)
    assert ref.loc[0, "values"] is None and ref.loc[0, "mean"] == 10.0
    with pytest.raises(ParameterError, match="missing"):
        load_reference(table.drop(columns=["n"]))
