"""reachlab compare from the command line: exit codes, messages, options."""
import pytest
from typer.testing import CliRunner

from reachlab.cli.main import app
from tests.conftest import PLUGIN

runner = CliRunner()


def test_corrupt_processed_file(small_study, tmp_path):
    import shutil

    _, processed = small_study
    bad = tmp_path / "processed"
    shutil.copytree(processed, bad)
    (bad / "subject_means.parquet").write_bytes(b"not a parquet file")
    r = runner.invoke(app, ["compare", "--reference", str(bad), "--out", str(tmp_path / "r")])
    assert r.exit_code == 2
    assert "subject_means.parquet" in r.output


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


def test_cli_tost_margins(result):
    _, out = result
    r = CliRunner().invoke(app, ["compare", "--tost", "com_ap_mm=25,total_energy_J=10", "--out", str(out)])
    assert r.exit_code == 0, r.output
    r = CliRunner().invoke(app, ["compare", "--tost", "com_ap_mm=-1", "--out", str(out)])
    assert r.exit_code != 0 and "--tost" in r.output
