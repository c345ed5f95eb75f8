"""examples/quickstart.ipynb: stored clean, explained, and executed end to end in a fresh folder.

The notebook is executed with nbclient on the ``python3`` kernel (ipykernel's native kernel:
jupyter_client starts it with this interpreter, so it sees the same reachlab) in a temporary
working directory; it must run without an error, write its study into ``quickstart-study/`` there
and nowhere else, and show the readable result objects (text and HTML).
"""
from pathlib import Path

import nbclient
import nbformat
import pandas as pd
import pytest
from pypdf import PdfReader

NOTEBOOK = Path(__file__).resolve().parents[1] / "examples" / "quickstart.ipynb"
WORK = "quickstart-study"


def _text(cell) -> str:
    """Every text/plain and stream output of a code cell, joined."""
    return "\n".join(str(o.get("text", "")) + str(o.get("data", {}).get("text/plain", "")) for o in cell.outputs)


def _cell(nb, source_contains: str):
    hits = [c for c in nb.cells if c.cell_type == "code" and source_contains in c.source]
    assert len(hits) == 1, f"expected one code cell containing {source_contains!r}, found {len(hits)}"
    return hits[0]


def test_notebook_is_stored_clean_and_explained():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    nbformat.validate(nb)
    code = [c for c in nb.cells if c.cell_type == "code"]
    assert code and all(c.outputs == [] and c.execution_count is None for c in code), "store it without outputs"
    assert nb.cells[0].cell_type == "markdown" and nb.cells[-1].cell_type == "markdown"
    kinds = "".join("c" if c.cell_type == "code" else "m" for c in nb.cells)
    assert "ccc" not in kinds, f"at most two code cells in a row without an explanation: {kinds}"
    assert nb.metadata["kernelspec"]["name"] == "python3"
    assert NOTEBOOK.stat().st_size < 30_000


@pytest.fixture(scope="module")
def executed(tmp_path_factory):
    """The notebook executed in a fresh working directory: (notebook with outputs, that directory)."""
    cwd = tmp_path_factory.mktemp("quickstart")
    nb = nbformat.read(NOTEBOOK, as_version=4)
    client = nbclient.NotebookClient(nb, timeout=600, kernel_name="python3", allow_errors=False,
                                     resources={"metadata": {"path": str(cwd)}})
    client.execute()  # a failing cell raises CellExecutionError naming the cell
    return nb, cwd


def test_notebook_runs_the_whole_study_in_its_own_folder(executed):
    nb, cwd = executed
    assert not [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert sorted(p.name for p in cwd.iterdir()) == [WORK]  # nothing written beside its folder
    work = cwd / WORK
    assert len(list((work / "raw").glob("*.txt"))) == 9     # 3 subjects × 3 targets × 1 trial
    trials = pd.read_parquet(work / "processed" / "trials.parquet")
    assert len(trials) == 9 and trials["ok"].all()
    table3 = pd.read_csv(work / "reports" / "tables" / "table3.csv", comment="#")  # '# SYNTHETIC DATA' line
    assert {"min Error", "min Power", "min COM", "min Power+COM"} <= set(table3["strategy"])
    png = work / "figures" / "figure2.png"
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    pdf = work / "reports" / "reachlab-report.pdf"
    assert pdf.read_bytes()[:5] == b"%PDF-" and len(PdfReader(pdf).pages) >= 2


def test_notebook_shows_readable_results(executed):
    nb, _ = executed
    ingest_out = _text(_cell(nb, "ingest_report = ingest("))
    assert ingest_out.startswith("IngestReport: 9 processed, 0 up to date, 0 failed"), ingest_out
    reach = _cell(nb, "reach = rl.simulate(")
    assert _text(reach).startswith("SimulationResult: high target, cost 'power+com'") and "converged" in _text(reach)
    html = "".join(o.get("data", {}).get("text/html", "") for o in reach.outputs)
    assert "<table" in html and "final_error_mm" in html
    comparison = _cell(nb, "comparison = run_comparison(")
    assert _text(comparison).startswith("ComparisonResult: 15 simulations")
    html = "".join(o.get("data", {}).get("text/html", "") for o in comparison.outputs)
    assert "<h4>Ranking</h4>" in html and "<table" in html
    for cell in (reach, comparison):
        assert len(_text(cell)) < 1500  # a few lines, not a dump of arrays or tables
    figure = _cell(nb, "save_figure(figure2(")
    assert any("image/png" in o.get("data", {}) for o in figure.outputs)
