"""reachlab compare against the paper's published summary (no raw data)."""
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from typer.testing import CliRunner

import reachlab as rl
from reachlab.cli.main import app
from reachlab.study.compare import CompareSettings, run_comparison

EXAMPLE = str(Path(__file__).resolve().parents[1] / "examples" / "costs" / "angular_jerk.py") + ":MinAngularJerk"
PLUGIN = f"error+{EXAMPLE}"


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    out = tmp_path_factory.mktemp("compare")
    return run_comparison(CompareSettings(costs=(PLUGIN,), correction="holm"), out_dir=out), out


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
    again = run_comparison(CompareSettings(costs=(PLUGIN,), correction="holm"), out_dir=out)
    assert again.records["cached"].all()
    pd.testing.assert_frame_equal(again.comparisons, res.comparisons)


def test_cli_compare(result):
    _, out = result
    r = CliRunner().invoke(app, ["compare", "--cost", PLUGIN, "--correction", "holm", "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert "Table 3" in r.output and "closest to experiment" in r.output
    assert "0 new" in r.output and "error+angular_jerk" in r.output


@pytest.mark.parametrize("args, word", [(["--reference", "/no/such/dir"], "does not exist"),
                                         (["--correction", "bonferroni"], "correction")])
def test_cli_compare_bad_input(tmp_path, args, word):
    r = CliRunner().invoke(app, ["compare", "--out", str(tmp_path), *args])
    assert r.exit_code != 0
    assert word in r.output


def test_unknown_reference_name(tmp_path):
    with pytest.raises(rl.ReachlabError):
        run_comparison(CompareSettings(reference="nature2031"), out_dir=tmp_path)


def test_cli_tost_margins(result):
    _, out = result
    r = CliRunner().invoke(app, ["compare", "--tost", "com_ap_mm=25,total_energy_J=10", "--out", str(out)])
    assert r.exit_code == 0, r.output
    r = CliRunner().invoke(app, ["compare", "--tost", "com_ap_mm=-1", "--out", str(out)])
    assert r.exit_code != 0 and "--tost" in r.output


def test_tost_columns_in_comparisons(tmp_path):
    res = run_comparison(CompareSettings(equivalence_margins={"com_ap_mm": 25.0}), out_dir=tmp_path)
    c = res.comparisons
    ap = c[c["metric"] == "com_ap_mm"]
    assert {"tost_margin", "tost_p", "equivalent"} <= set(c.columns)
    assert ap["tost_p"].notna().all() and (ap["tost_margin"] == 25.0).all()
    assert c.loc[c["metric"] != "com_ap_mm", "tost_p"].isna().all()
