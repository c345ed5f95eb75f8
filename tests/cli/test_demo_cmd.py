"""reachlab demo from the command line: the whole study, end to end."""
import pypdf
from typer.testing import CliRunner

from reachlab.cli.main import app

runner = CliRunner()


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
    heads = [item.title for item in pypdf.PdfReader(pdf).outline if not isinstance(item, list)]  # sections flow
    for section in ("Reproduction of the paper", "Lambda0 in the open", "Robustness over starts"):
        assert section in heads, section
    assert heads.index("Reproduction of the paper") < heads.index("Table 2")
