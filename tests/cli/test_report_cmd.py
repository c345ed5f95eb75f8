"""reachlab report from the command line: exit codes and messages."""
from typer.testing import CliRunner

from reachlab.cli.main import app

runner = CliRunner()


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
    # the simulations moved elsewhere: found with --sim-dir
    import shutil

    moved = shutil.move(str(reports / "simulations"), str(tmp_path / "elsewhere"))
    r = runner.invoke(app, ["report", "--reports", str(reports)])
    assert r.exit_code == 2 and "no simulations" in r.output
    r = runner.invoke(app, ["report", "--reports", str(reports), "--sim-dir", moved, "--jobs", "2"])
    assert r.exit_code == 0, r.output
    assert (reports / "reachlab-report.pdf").stat().st_size > 10_000
    assert sorted(p.name for p in (reports / "figures").glob("figure*.png")) == [f"figure{k}.png" for k in range(2, 7)]
    shutil.move(moved, str(reports / "simulations"))
    # no simulations: the cache was removed
    for p in (reports / "simulations" / "runs").glob("*"):
        p.unlink()
    r = runner.invoke(app, ["report", "--reports", str(reports)])
    assert r.exit_code == 2 and "no simulations" in r.output
