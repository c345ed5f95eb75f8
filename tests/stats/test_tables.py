"""reachlab.stats.tables: builders, round trips of the written files, diagnostics."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from reachlab.errors import ParameterError
from reachlab.ingest import load_trials
from reachlab.ingest.layout import TRIALS_FILE
from reachlab.io.atomic import write_parquet
from reachlab.stats import (
    compare_to_reference,
    diagnostics_table,
    paper_marker_check,
    ranking_table,
    table2,
    table3,
    table4,
    write_table,
)
from reachlab.stats.tables import read_table_csv, synthetic_reference
from reachlab.stats.textfmt import SYNTHETIC_NOTE, latex_escape, to_latex, to_markdown


@pytest.fixture
def comparisons(paper_sim):
    return compare_to_reference(paper_sim, "paper")


def test_table2_columns_and_paper(paper_sim):
    t2 = table2(paper_sim, with_paper=True)
    assert list(t2.columns[:3]) == ["target", "cost", "formulation"]
    assert len(t2) == 12 and list(t2["target"].drop_duplicates()) == ["high", "middle", "low"]
    row = t2[(t2.target == "low") & (t2.cost == "com")].iloc[0]
    assert row["paper_total_power_sq_J2"] == 13940 and row["paper_cpu_s"] == pytest.approx(2.99 * 3600)
    with pytest.raises(ParameterError, match="iterations"):
        table2(paper_sim.drop(columns=["iterations"]))


def test_table3_paper_format(paper_sim, comparisons):
    t3 = table3(comparisons)
    ap = t3[(t3.cost == "power+com") & (t3.metric == "com_ap_mm")].iloc[0]
    assert ap["high"] == 49.1 and ap["high_display"] == "49.1 (ns)" and ap["high_marker"] == "ns"
    err = t3[(t3.cost == "error") & (t3.metric == "com_ap_mm")].iloc[0]
    assert err["high_display"] == "172.3*"
    exp = t3[(t3.strategy == "Experiment") & (t3.metric == "com_ap_mm")].iloc[0]
    assert (exp["high"], exp["high_sem"], exp["high_display"]) == (58.7, 17.9, "58.7±17.9")
    assert len(t3) == 4 * 2 + 2


def test_table4_and_nonconverged_dagger(paper_sim):
    sim = paper_sim.copy()
    sim.loc[(sim.cost == "com") & (sim.target == "low"), "converged"] = False
    t4 = table4(compare_to_reference(sim, "paper"))
    row = t4[t4.cost == "com"].iloc[0]
    assert row["low_display"].endswith("\u2020") and not row["high_display"].endswith("\u2020")
    assert t4[t4.strategy == "Experiment"]["middle_display"].iloc[0] == "50.86±21.47"
    assert set(t4["metric"]) == {"total_energy_J"}


def test_write_table_round_trip(tmp_path, paper_sim, comparisons):
    t3 = table3(comparisons)
    paths = write_table(t3, tmp_path, "table3")
    assert set(paths) == {"csv", "md", "tex"} and all(p.exists() for p in paths.values())
    back = pd.read_csv(paths["csv"], keep_default_na=False, na_values=[""])
    num = ["high", "middle", "low", "high_sem", "high_p", "low_p"]
    np.testing.assert_allclose(back[num].to_numpy(float), t3[num].to_numpy(float), rtol=1e-15, equal_nan=True)
    md, tex = paths["md"].read_text(), paths["tex"].read_text()
    for text in t3["high_display"]:
        assert text in md
    assert "49.1 (ns)" in tex and r"58.7$\pm$17.9" in tex and "min Power+COM" in tex
    assert r"\toprule" in tex and r"\bottomrule" in tex


def test_write_comparisons_numbers_in_text(tmp_path, comparisons):
    cols = ["target", "cost", "metric", "simulated", "t", "p"]
    paths = write_table(comparisons[cols], tmp_path, "comparisons", float_format="{:.4g}")
    back = pd.read_csv(paths["csv"])
    pd.testing.assert_frame_equal(back, comparisons[cols].reset_index(drop=True), check_dtype=False,
                                  check_exact=False, rtol=1e-15)
    md, tex = paths["md"].read_text(), paths["tex"].read_text()
    for v in comparisons["t"]:
        assert f"{v:.4g}" in md and f"{v:.4g}" in tex
    assert r"com\_ap\_mm" in tex and "com_ap_mm" in md


def test_write_table_bad_name(tmp_path, comparisons):
    with pytest.raises(ParameterError, match="name"):
        write_table(comparisons, tmp_path, "../evil")
    with pytest.raises(ParameterError, match="float_format"):
        write_table(comparisons, tmp_path, "x", float_format="{:.q}")
    assert not (tmp_path / "x.csv").exists()


def test_formatters():
    df = pd.DataFrame({"a_b": ["x|y", "50%"], "n": [1, 2], "v": [0.5, np.nan]})
    md = to_markdown(df, caption="Cap")
    assert md.startswith("Cap\n\n| a_b | n | v |") and r"x\|y" in md and "---:" in md
    tex = to_latex(df)
    assert r"a\_b" in tex and r"50\%" in tex and "{lrr}" in tex
    assert latex_escape("a&b#c_d%") == r"a\&b\#c\_d\%"


def test_ranking_table(comparisons, tmp_path):
    rt = ranking_table(comparisons)
    assert rt.iloc[0]["strategy"] == "min Power+COM" and rt.iloc[0]["ns_display"] == "9/9"
    paths = write_table(rt, tmp_path, "ranking")
    assert "n_ns" in paths["md"].read_text()  # definition in caption


def test_paper_check_rederives_own_rows():
    check = paper_marker_check()
    assert len(check) == 36
    row = check[(check.table == 3) & (check.cost == "power+com") & (check.target == "high")
                & (check.metric == "com_ap_mm")].iloc[0]
    assert (row["value"], row["ref_mean"], row["ref_sem"]) == (49.1, 58.7, 17.9)
    assert row["recomputed_marker"] == "ns" and row["printed_marker"] == "ns" and bool(row["agrees"])
    assert row["p"] == pytest.approx(0.6002, abs=5e-4)
    t3 = check[check.table == 3]
    assert t3["agrees"].dropna().all()  # all 23 printed Table 3 markers reproduced
    mid = check[(check.table == 4) & (check.cost == "error") & (check.target == "middle")].iloc[0]
    assert mid["recomputed_marker"] == "ns" and bool(mid["agrees"])  # 61.64 vs 50.86±21.47: p = 0.62


def test_diagnostics_lists_all_paper_disagreements(paper_sim):
    sim = paper_sim.copy()
    sim.loc[0, ["converged", "message"]] = [False, "iteration limit reached"]
    diag = diagnostics_table(sim)
    nc = diag[diag.check == "not_converged"]
    assert len(nc) == 1 and nc["message"].iloc[0] == "iteration limit reached"
    dis = diag[diag.check == "paper_marker_disagrees"]
    assert len(dis) == 11 and set(dis["table"]) == {4}
    assert ((dis["printed_marker"] == "*") & (dis["recomputed_marker"] == "ns")).all()
    assert set(dis["cost"] + "/" + dis["target"]) == {
        "error/high", "error/low", "power/high", "power/middle", "power/low", "com/high", "com/middle",
        "com/low", "power+com/high", "power+com/middle", "power+com/low"}
    unp = diag[diag.check == "paper_marker_unprinted"]
    assert len(unp) == 1 and unp["recomputed_marker"].iloc[0] == "*"
    assert len(diagnostics_table(sim, paper_check=False)) == 1
    assert len(diagnostics_table(None)) == 12


def test_table3_needs_formulation_when_several(paper_sim):
    other = paper_sim.assign(formulation="direct", com_ap_mm=paper_sim["com_ap_mm"] + 1.0)
    comp = compare_to_reference(pd.concat([paper_sim, other], ignore_index=True), "paper")
    with pytest.raises(ParameterError, match="formulation"):
        table3(comp)
    t3 = table3(comp, formulation="direct")
    assert t3[(t3.cost == "power+com") & (t3.metric == "com_ap_mm")]["high"].iloc[0] == pytest.approx(50.1)
    t3p = table3(comp, reference="paper", formulation="paper")
    assert t3p[t3p.strategy == "Experiment"]["low_sem"].iloc[0] == 21.2


def test_p_exactly_alpha_is_ns_in_the_tables(paper_sim):
    """Tables 3–4 markers: '*' needs p_adj < alpha; a p value exactly equal to alpha is 'ns'."""
    base = compare_to_reference(paper_sim, "paper")
    pick = (base.target == "high") & (base.cost == "power+com") & (base.metric == "com_ap_mm")
    alpha = float(base.loc[pick, "p"].iloc[0])  # ≈ 0.60
    comp = compare_to_reference(paper_sim, "paper", alpha=alpha)
    row = comp[pick].iloc[0]
    assert row["p_adj"] == alpha and row["marker"] == "ns"
    t3 = table3(comp)
    ap = t3[(t3.cost == "power+com") & (t3.metric == "com_ap_mm")].iloc[0]
    assert (ap["high_marker"], ap["high_display"]) == ("ns", "49.1 (ns)")
    # just above the p value it is significant
    above = compare_to_reference(paper_sim, "paper", alpha=float(np.nextafter(alpha, 1.0)))
    assert above[pick]["marker"].iloc[0] == "*"
    e_pick = (base.target == "middle") & (base.cost == "error") & (base.metric == "total_energy_J")
    alpha4 = float(base.loc[e_pick, "p"].iloc[0])  # ≈ 0.62
    t4 = table4(compare_to_reference(paper_sim, "paper", alpha=alpha4))
    assert t4[t4.cost == "error"]["middle_display"].iloc[0] == "61.64 (ns)"


def _sd_only_reference():
    """The paper's reference with the SEM column removed: only mean, SD (= SEM·√15) and n."""
    from reachlab.stats import load_reference

    ref = load_reference("paper").drop(columns=["sem"])
    assert "sem" not in ref.columns
    return ref


@pytest.mark.parametrize("explicit", [True, False], ids=["reference-given", "from-comparisons"])
def test_tables_3_4_sem_from_sd_only_reference(paper_sim, explicit):
    """A reference with SD but no SEM: the Experiment row shows SEM = SD/√n (here the paper's SEM)."""
    ref = _sd_only_reference()
    comp = compare_to_reference(paper_sim, ref)
    assert comp["ref_sem"].isna().all() and (comp["dispersion_given"] == "sd").all()
    kw = dict(reference=ref) if explicit else {}
    t3 = table3(comp, **kw)
    exp = t3[(t3.strategy == "Experiment") & (t3.metric == "com_ap_mm")].iloc[0]
    assert exp["high_sem"] == pytest.approx(17.9, rel=1e-12)
    assert exp["high_display"] == "58.7±17.9"
    ml = t3[(t3.strategy == "Experiment") & (t3.metric == "com_ml_mm")].iloc[0]
    assert ml["low_sem"] == pytest.approx(ref.query("target == 'low' and metric == 'com_ml_mm'")["sd"].iloc[0]
                                          / np.sqrt(15), rel=1e-12)
    t4 = table4(comp, **kw)
    exp4 = t4[t4.strategy == "Experiment"].iloc[0]
    assert exp4["middle_sem"] == pytest.approx(21.47, rel=1e-12) and exp4["middle_display"] == "50.86±21.47"


def test_synthetic_table_files_say_so_and_read_back(tmp_path, paper_sim, comparisons):
    t3 = table3(comparisons)
    t3.loc[0, "strategy"] = "min Error #1, ok"  # a '#' and a comma in a text cell survive comment="#"
    paths = write_table(t3, tmp_path / "syn", "table3", synthetic=True)
    csv_lines = paths["csv"].read_text().splitlines()
    assert csv_lines[0] == f"# {SYNTHETIC_NOTE}"
    back = read_table_csv(paths["csv"], keep_default_na=False, na_values=[""])
    assert back.attrs["synthetic"] is True
    plain = pd.read_csv(paths["csv"], comment="#", keep_default_na=False, na_values=[""])  # a pandas user
    for got in (back, plain):
        assert list(got.columns) == list(t3.columns) and got["strategy"].iloc[0] == "min Error #1, ok"
        num = ["high", "middle", "low", "high_sem", "high_p", "low_p"]
        np.testing.assert_allclose(got[num].to_numpy(float), t3[num].to_numpy(float), rtol=1e-15, equal_nan=True)
        assert list(got["high_display"]) == list(t3["high_display"])
    md, tex = paths["md"].read_text(), paths["tex"].read_text()
    assert md.startswith(f"*{SYNTHETIC_NOTE}.*\n\n{t3.attrs['caption']}")
    assert tex.startswith(f"% {SYNTHETIC_NOTE}\n") and r"\caption{SYNTHETIC DATA: the experimental" in tex


def test_real_table_files_carry_no_mark(tmp_path, paper_sim, comparisons):
    t3 = table3(comparisons)
    paths = write_table(t3, tmp_path, "table3")
    text = {k: p.read_text() for k, p in paths.items()}
    assert all("SYNTHETIC" not in t and "synthetic" not in t.lower() for t in text.values())
    assert text["csv"].splitlines()[0].startswith("strategy,cost,measure")
    assert read_table_csv(paths["csv"]).attrs["synthetic"] is False
    # the flag may ride on the table itself; an explicit argument wins
    t3.attrs["synthetic"] = True
    assert write_table(t3, tmp_path / "a", "t")["csv"].read_text().startswith("# SYNTHETIC DATA")
    assert not write_table(t3, tmp_path / "b", "t", synthetic=False)["csv"].read_text().startswith("#")
    with pytest.raises(ParameterError, match="synthetic: expected True or False"):
        write_table(t3, tmp_path / "c", "t", synthetic="yes")
    assert not (tmp_path / "c").exists() or not any((tmp_path / "c").iterdir())


def test_synthetic_reference_reads_the_trials_table(small_study, tmp_path):
    _, processed = small_study
    assert load_trials(processed)["synthetic"].all()
    assert synthetic_reference(processed) is True and synthetic_reference(str(processed)) is True
    assert synthetic_reference("paper") is False and synthetic_reference(None) is False
    assert synthetic_reference(tmp_path) is False  # no trials table
    real = tmp_path / "real"
    real.mkdir()
    write_parquet(load_trials(processed).assign(synthetic=False), real / TRIALS_FILE)
    assert synthetic_reference(real) is False
    write_parquet(load_trials(processed).assign(synthetic=[True] + [False] * (len(load_trials(processed)) - 1)),
                  real / TRIALS_FILE)
    assert synthetic_reference(real) is True, "any synthetic trial marks the reference"
