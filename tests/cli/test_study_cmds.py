"""init, report and demo from the command line: exit codes and messages."""
import tomllib

import pypdf
from typer.testing import CliRunner

from reachlab.cli.main import app
from reachlab.study.config import load_config

runner = CliRunner()


def test_init_creates_workspace(tmp_path):
    ws = tmp_path / "study"
    r = runner.invoke(app, ["init", str(ws)])
    assert r.exit_code == 0, r.output
    for sub in ("data/raw", "data/processed", "reports"):
        assert (ws / sub).is_dir()
    text = (ws / "reachlab.toml").read_text()
    assert {"ingest", "simulate", "compare"} <= set(tomllib.loads(text))
    assert "# Savitzky-Golay window length" in text
    load_config(ws / "reachlab.toml")
    again = runner.invoke(app, ["init", str(ws)])
    assert again.exit_code == 2 and "already exists" in again.output


def test_report_without_comparison(tmp_path):
    r = runner.invoke(app, ["report", "--reports", str(tmp_path)])
    assert r.exit_code == 2
    assert "no comparison found" in r.output and "reachlab compare" in r.output


def test_compare_and_report_errors(small_study, tmp_path):
    _, processed = small_study
    reports = tmp_path / "reports"
    r = runner.invoke(app, ["compare", "--reference", str(processed), "--out", str(reports)])
    assert r.exit_code == 0, r.output
    # no data: the reference directory is empty
    empty = tmp_path / "empty"
    empty.mkdir()
    r = runner.invoke(app, ["report", "--reports", str(reports), "--processed", str(empty)])
    assert r.exit_code == 2 and "no processed data" in r.output
    # no simulations: the cache was removed
    for p in (reports / "simulations" / "runs").glob("*"):
        p.unlink()
    r = runner.invoke(app, ["report", "--reports", str(reports)])
    assert r.exit_code == 2 and "no simulations" in r.output


def test_corrupt_processed_file(small_study, tmp_path):
    import shutil

    _, processed = small_study
    bad = tmp_path / "processed"
    shutil.copytree(processed, bad)
    (bad / "subject_means.parquet").write_bytes(b"not a parquet file")
    r = runner.invoke(app, ["compare", "--reference", str(bad), "--out", str(tmp_path / "r")])
    assert r.exit_code == 2
    assert "subject_means.parquet" in r.output


def test_demo_end_to_end(tmp_path):
    ws = tmp_path / "demo"
    r = runner.invoke(app, ["demo", "--workspace", str(ws), "--subjects", "2", "--jobs", "1"])
    assert r.exit_code == 0, r.output
    for stage in ("synthetic cohort", "ingest", "simulations + statistics", "figures + PDF report", "stage times"):
        assert stage in r.output
    pdf = ws / "reports" / "reachlab-report.pdf"
    assert pdf.exists() and f"PDF report: {pdf}" in r.output.replace("\n", "")
    text = "".join(p.extract_text() for p in pypdf.PdfReader(pdf).pages[:2])
    assert "SYNTHETIC" in text.upper()
    assert (ws / "reports" / "tables" / "table3.csv").exists()
    assert (ws / "reports" / "figures" / "figure5.png").exists()
    # what reproduces: the claims open the results, λ₀ and the spread over the demo's starts follow
    for name in ("claims", "lambda0", "robustness", "starts"):
        assert (ws / "reports" / "tables" / f"{name}.csv").exists(), name
    heads = [p.extract_text().split("\n")[0] for p in pypdf.PdfReader(pdf).pages]
    for section in ("Reproduction of the paper", "Lambda0 in the open", "Robustness over starts"):
        assert section in heads, section
    assert heads.index("Reproduction of the paper") < heads.index("Table 2")


def test_simulate_from_ingested_initial_posture(small_study, tmp_path):
    import numpy as np
    import pandas as pd

    from reachlab.ingest import mean_initial_posture
    from reachlab.trajectory.schema import columns

    _, processed = small_study
    r = runner.invoke(app, ["simulate", "--target", "middle", "--cost", "error", "--initial-posture", str(processed),
                            "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    traj = pd.read_parquet(next((tmp_path / "runs").glob("*.parquet")))
    np.testing.assert_allclose(columns(traj, "q")[0], mean_initial_posture(processed, target="middle"), atol=1e-12)
