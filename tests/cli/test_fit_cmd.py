"""``reachlab fit``: exit codes and output (piped and on a terminal), and each bad input as one line."""
from __future__ import annotations

import io

import pandas as pd
import pytest
from rich.console import Console
from typer.testing import CliRunner

from reachlab.cli import common, fit_cmd
from reachlab.cli.main import app
from reachlab.ingest.batch import ingest
from reachlab.synth import synth_cohort

runner = CliRunner()
#: a very short outer search (the two vertices and one Nelder-Mead step): the command, not the fit, is tested
TOML = "[fit]\nmax_inner_solves = 3\ngrid_step = 1.0\ncross_validation = false\n"


@pytest.fixture(scope="module")
def study(tmp_path_factory):
    root = tmp_path_factory.mktemp("fitcli")
    synth_cohort(root / "raw", subjects=1, seed=2, trials=1, targets=("middle",), weights={"power": 0.6, "com": 0.4},
                 noise=False)
    ingest(root / "raw", root / "processed")
    subjects = root / "subjects.csv"
    subjects.write_text((root / "raw" / "subjects.csv").read_text() + "S09,female,30,60,1.65,true\n")
    (root / "reachlab.toml").write_text(TOML)
    return root, subjects


def _args(root, subjects, *extra, out="out"):
    return ["fit", "--processed", str(root / "processed"), "--subjects", str(subjects), "--out", str(root / out),
            "--config", str(root / "reachlab.toml"), *extra]


def test_fit_piped_lists_failures_and_exits_1(study):
    root, subjects = study
    r = runner.invoke(app, _args(root, subjects, "--terms", "power", "--terms", "com", "--method", "simplex"))
    assert r.exit_code == 1, r.output
    lines = r.stdout.splitlines()
    assert lines[0] == "# reachlab fit — weights of power, com"
    assert lines[1] == "subject,target,w_power,w_com,discrepancy,heldout_fitted,lotrial_fitted,kkt_residual,converged"
    row = lines[2].split(",")
    assert row[:2] == ["S01", "middle"] and abs(float(row[2]) + float(row[3]) - 1) < 2e-3
    assert "1 subject × target fitted (1 units computed, 0 reused), 1 not converged, 1 failed" in r.stdout
    assert "FAILED S09 middle: subject 'S09' has no ok reach trials in" in r.stderr
    # 3 inner solves cannot finish the search: listed with why, and "NO" in the table
    assert "NOT CONVERGED S01 middle: search: " in r.stderr and row[-1] == "NO"
    table = pd.read_parquet(root / "out" / "fit.parquet")
    assert list(table["subject"]) == ["S01", "S09"] and table["error"].iloc[0] == ""
    assert (root / "out" / "tables" / "fit_weights.md").is_file()
    box = set("┏┓┗┛━┃│─╭╮╰╯")
    assert not box & set(r.stdout) and not box & set(r.stderr)


def test_fit_on_a_terminal_reuses_the_units(study, monkeypatch):
    root, subjects = study
    buf = io.StringIO()
    con = Console(file=buf, force_terminal=True, width=200, emoji=False, highlight=False)
    monkeypatch.setattr(common, "console", con)
    monkeypatch.setattr(fit_cmd, "console", con)
    r = runner.invoke(app, _args(root, subjects, "--terms", "power,com", "--method", "simplex"))
    assert r.exit_code == 1, r.output
    out = buf.getvalue()
    assert "┏" in out and "w_power" in out and "S01" in out
    assert "(0 units computed, 1 reused)" in out


def test_fit_exit_0_when_every_subject_fits(study):
    root, _ = study
    r = runner.invoke(app, _args(root, root / "raw" / "subjects.csv", "--terms", "power,com", "--method", "simplex"))
    assert r.exit_code == 0, r.output
    assert "0 failed" in r.stdout and "FAILED" not in r.stderr
    upper = runner.invoke(app, _args(root, root / "raw" / "subjects.csv", "--terms", "power,com", "--method",
                                     "SIMPLEX", "--target", "MIDDLE"))
    assert upper.exit_code == 0 and "reused" in upper.stdout, upper.output   # names in any letter case


@pytest.mark.parametrize("extra, message", [
    (["--terms", "power"], "--terms (fit.terms): nothing to fit: expected at least two terms, got ['power']"),
    (["--terms", "power,speed"], "--terms (fit.terms): unknown term 'speed'"),
    (["--terms", "power,com", "--target", "high"], "target 'high' has no processed data"),
    (["--terms", "power,com", "--target", "top"], "target"),
])
def test_bad_input_one_line_exit_2(study, extra, message):
    root, subjects = study
    r = runner.invoke(app, _args(root, subjects, *extra, out="bad"))
    assert r.exit_code == 2, r.output
    errors = [line for line in r.stderr.splitlines() if line.startswith("error:")]
    assert len(errors) == 1 and message in errors[0]
    assert not (root / "bad").exists()


def test_missing_inputs_and_conflicting_options(study, tmp_path):
    root, subjects = study
    r = runner.invoke(app, ["fit", "--processed", str(tmp_path / "none"), "--subjects", str(subjects), "--terms",
                            "power,com", "--out", str(tmp_path / "o")])
    assert r.exit_code == 2 and "trials.parquet" in r.stderr and "reachlab ingest" in r.stderr
    r = runner.invoke(app, ["fit", "--processed", str(root / "processed"), "--subjects", str(tmp_path / "no.csv"),
                            "--terms", "power,com", "--out", str(tmp_path / "o")])
    assert r.exit_code == 2 and "no.csv" in r.stderr
    r = runner.invoke(app, _args(root, subjects, "--terms", "power,com", "--jobs", "2", "--scheduler", "tcp://x:1"))
    assert r.exit_code == 2 and "not both" in r.output
    bad = tmp_path / "bad.toml"
    bad.write_text("[fit]\nmethod = \"newton\"\n")
    r = runner.invoke(app, ["fit", "--processed", str(root / "processed"), "--subjects", str(subjects), "--terms",
                            "power,com", "--out", str(tmp_path / "o"), "--config", str(bad)])
    assert r.exit_code == 2 and "fit.method" in r.stderr
