"""Output faults through every command (issue 24 item 1): a read-only folder, a full disk, ``--out`` an
existing file → no traceback, one line ``error: cannot write <path>: <cause>``, exit code 2 (not 1, "some
trials/runs/units failed"), no temporary left, no half-written output.  The read-only and full folders are
faked at the system calls (tests/cli/outfaults.py); a real ``chmod`` folder is checked too when not root."""
from __future__ import annotations

import os

import pytest
from typer.testing import CliRunner

from reachlab.cli.main import app
from reachlab.ingest import ingest
from reachlab.simulation.runner import RunSpec, run_specs
from reachlab.synth import synth_cohort
from tests.cli.outfaults import full_disk, leftovers, read_only

runner = CliRunner()
FIT_TOML = "[fit]\nmax_inner_solves = 3\ngrid_step = 1.0\ncross_validation = false\n"


@pytest.fixture(scope="module")
def inputs(tmp_path_factory):
    root = tmp_path_factory.mktemp("outfaults")
    synth_cohort(root / "raw", subjects=1, seed=2, trials=1, targets=("middle",), noise=False)
    assert not ingest(root / "raw", root / "processed").failed
    run_specs([RunSpec(68.59, 1.6912, "mixed", "low", "error")], root / "sims")
    (root / "fit.toml").write_text(FIT_TOML)
    return root


#: command → its arguments with the output folder OUT (commands cheap enough to run to their first write)
COMMANDS = {
    "export": lambda r, out: ["export", str(r / "sims"), "--out", out],
    "ingest": lambda r, out: ["ingest", str(r / "raw"), "--out", out],
    "synth": lambda r, out: ["synth", "--subjects", "1", "--trials", "1", "--no-noise", "--out", out],
    "simulate": lambda r, out: ["simulate", "--target", "low", "--cost", "error", "--out", out],
    "sweep": lambda r, out: ["sweep", "--subjects", str(r / "raw" / "subjects.csv"), "--target", "low", "--cost",
                             "error", "--jobs", "1", "--out", out],
    "fit": lambda r, out: ["fit", "--processed", str(r / "processed"), "--subjects", str(r / "raw" / "subjects.csv"),
                           "--out", out, "--config", str(r / "fit.toml"), "--terms", "power,com"],
}
#: where the first write under OUT goes (a fault there stops the batch: it is not one failed trial or run)
FIRST = {"export": "low__error__", "ingest": "trajectories/S01_middle_1.parquet", "synth": "subjects.csv",
         "simulate": "runs/low__error__", "sweep": "runs/low__error__", "fit": "units/s01__middle__"}
#: commands whose work is long: checked before any work starts (file in the way, read-only folder)
EARLY = {
    "compare": lambda r, out: ["compare", "--reference", "paper", "--out", out],
    "report": lambda r, out: ["report", "--reports", out],
    "demo": lambda r, out: ["demo", "--workspace", out, "--subjects", "2"],
}


def _one_error_line(r, path, cause: str) -> None:
    assert r.exit_code == 2, r.output
    assert "Traceback" not in r.output and not isinstance(r.exception, OSError), r.output
    lines = [ln for ln in r.output.splitlines() if ln.startswith("error:")]
    assert len(lines) == 1 and f"cannot write {path}" in lines[0] and cause in lines[0], r.output


@pytest.mark.parametrize("name", [*COMMANDS, *EARLY])
def test_out_an_existing_file(inputs, tmp_path, name):
    out = tmp_path / "taken"
    out.write_text("not a folder")
    r = runner.invoke(app, {**COMMANDS, **EARLY}[name](inputs, str(out)))
    _one_error_line(r, out, f"{out} exists and is a file, not a folder")
    assert out.read_text() == "not a folder" and not leftovers(tmp_path)


@pytest.mark.parametrize("name", [*COMMANDS, *EARLY])
def test_a_read_only_folder(inputs, tmp_path, monkeypatch, name):
    out = tmp_path / "ro"
    out.mkdir()
    read_only(monkeypatch, out)
    r = runner.invoke(app, {**COMMANDS, **EARLY}[name](inputs, str(out / "sub")))
    _one_error_line(r, out / "sub", "read-only file system")
    assert not any(out.iterdir())


@pytest.mark.parametrize("name", COMMANDS)
def test_a_full_disk(inputs, tmp_path, monkeypatch, name):
    out = tmp_path / "full"
    full_disk(monkeypatch, out)
    r = runner.invoke(app, COMMANDS[name](inputs, str(out)))
    assert r.exit_code == 2, r.output
    lines = [ln for ln in r.output.splitlines() if ln.startswith("error:")]
    assert len(lines) == 1 and f"cannot write {out}" in lines[0] and "no space left on the device" in lines[0], \
        r.output
    assert f"{out / FIRST[name]}" in lines[0], "the first file that could not be written is named"
    assert "Traceback" not in r.output and not leftovers(out)
    assert not [p for p in out.rglob("*") if p.is_file()], "nothing may be half-written"


def test_fit_names_the_tables_it_could_not_write(inputs, tmp_path, monkeypatch):
    """The disk fills after the units: fit.parquet and every table are listed as not written; a rerun with space
    writes them from the kept units."""
    out = tmp_path / "fit"
    args = COMMANDS["fit"](inputs, str(out))
    with monkeypatch.context() as m:
        full_disk(m, out / "tables")
        r = runner.invoke(app, args)
    assert r.exit_code == 2, r.output
    line = " ".join(r.output.split())
    assert "no space left on the device" in line and "not written: tables/fit_weights, tables/fit_summary, " \
        "tables/fit_heldout" in line, r.output
    assert not (out / "tables").exists() or not list((out / "tables").glob("fit_*"))
    r = runner.invoke(app, args)
    assert r.exit_code == 0 and "0 units computed" in " ".join(r.output.split()), r.output
    assert (out / "tables" / "fit_heldout.csv").is_file()


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a 0555 folder")
def test_a_real_read_only_folder(inputs, tmp_path):
    out = tmp_path / "ro"
    out.mkdir()
    out.chmod(0o555)
    try:
        r = runner.invoke(app, COMMANDS["export"](inputs, str(out)))
    finally:
        out.chmod(0o755)
    _one_error_line(r, out, "permission denied")
