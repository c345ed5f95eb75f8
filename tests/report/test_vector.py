"""reachlab.report.vector: figures as vector files (given PDF/SVG as is, or drawn), their aspect ratio."""
from __future__ import annotations

import pytest
from matplotlib.figure import Figure

from reachlab.errors import ReachlabError
from reachlab.report.vector import vector_figures
from tests.report.conftest import make_inputs


def test_given_files_and_callables(tmp_path, tables):
    fig = Figure(figsize=(6, 3))
    fig.add_subplot().plot([0, 1])
    fig.savefig(tmp_path / "f.pdf")
    fig.savefig(tmp_path / "f.svg")
    inputs = make_inputs(tables, figures={"figure2": tmp_path / "f.pdf", "figure3": tmp_path / "f.svg",
                                          "figure4": lambda f: f.add_subplot().plot([1, 2])})
    got = vector_figures(inputs)
    assert set(got) == {"figure2", "figure3", "figure4"}
    assert got["figure2"].aspect == pytest.approx(2.0) and got["figure3"].aspect == pytest.approx(2.0)
    assert got["figure2"].data == (tmp_path / "f.pdf").read_bytes() and got["figure4"].data.startswith(b"%PDF")
    assert got["figure4"].aspect == pytest.approx(7 / 8)


def test_unreadable_figure_file_names_it(tmp_path, tables):
    bad = tmp_path / "bad.pdf"
    bad.write_bytes(b"%PDF-1.4 nothing here")
    with pytest.raises(ReachlabError, match="bad.pdf.*MediaBox"):
        vector_figures(make_inputs(tables, figures={"figure2": bad}))
    with pytest.raises(ReachlabError, match="vector figure file"):
        make_inputs(tables, figures={"figure2": tmp_path / "missing.png"})
