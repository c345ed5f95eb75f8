"""``reachlab view``: writes the HTML, says where and how big; bad paths are one line, exit code 2."""
from __future__ import annotations

from typer.testing import CliRunner

from reachlab.cli.main import app
from tests.viewer.conftest import view_study  # noqa: F401  (the viewer tests' tiny study)

runner = CliRunner()


def test_view_a_processed_folder(view_study, tmp_path):
    _, processed, _ = view_study
    out = tmp_path / "v.html"
    res = runner.invoke(app, ["view", str(processed), "--out", str(out), "--no-open"])
    assert res.exit_code == 0, res.output
    assert out.is_file() and f"viewer: {out}" in res.output.replace("\n", "") and " MB)" in res.output


def test_default_out_is_inside_the_folder(view_study):
    _, _, sims = view_study
    res = runner.invoke(app, ["view", str(sims), "--no-open"])
    assert res.exit_code == 0, res.output
    assert (sims / "viewer.html").is_file()
    (sims / "viewer.html").unlink()


def test_a_folder_that_is_not_a_study_is_a_one_line_error(tmp_path):
    res = runner.invoke(app, ["view", str(tmp_path), "--no-open"])
    assert res.exit_code == 2
    assert "trials.parquet" in res.output and "Traceback" not in res.output
