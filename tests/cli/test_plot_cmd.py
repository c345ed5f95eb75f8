"""``reachlab plot`` and ``reachlab ingest --plots``: pages written where said, exit codes."""
from __future__ import annotations

import shutil

from typer.testing import CliRunner

from reachlab.cli.main import app
from tests.viewer.conftest import view_study  # noqa: F401  (a tiny synthetic study with plates)

runner = CliRunner()


def test_plot_one_trial(view_study, tmp_path):
    raw, processed, _ = view_study
    res = runner.invoke(app, ["plot", "S01_middle_1", "--processed", str(processed), "--raw", str(raw),
                              "--out", str(tmp_path), "--format", "pdf,png"])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "S01_middle_1.pdf").is_file() and (tmp_path / "S01_middle_1.png").is_file()
    assert "S01_middle_1:" in res.output


def test_an_unknown_trial_fails_with_exit_code_1(view_study, tmp_path):
    _, processed, _ = view_study
    res = runner.invoke(app, ["plot", "S09_low_3", "--processed", str(processed), "--out", str(tmp_path)])
    assert res.exit_code == 1
    assert "S09_low_3" in res.output and "Traceback" not in res.output


def test_ingest_plots(view_study, tmp_path):
    raw, _, _ = view_study
    out = tmp_path / "processed"
    res = runner.invoke(app, ["ingest", str(raw), "--out", str(out), "--plots"])
    assert res.exit_code == 0, res.output
    assert (out / "plots" / "S01_middle_1.pdf").is_file() and "plots: 1 trial page(s)" in res.output
    shutil.rmtree(out)
