"""``reachlab export``: exit codes, the summary (a CSV table when piped), one-line errors for bad input."""
from __future__ import annotations

import csv
import io

import numpy as np
import pytest
from typer.testing import CliRunner

from reachlab.cli.main import app
from reachlab.ingest import ingest, load_trajectory
from reachlab.io import read_mot
from reachlab.simulation.runner import RunSpec, run_specs
from reachlab.synth import synth_cohort
from reachlab.vocabulary import DOF_NAMES
from reachlab.simulation.costspec import MIN_JERK_MOTION

runner = CliRunner()


@pytest.fixture(scope="module")
def processed(tmp_path_factory):
    root = tmp_path_factory.mktemp("cli_export")
    synth_cohort(root / "raw", subjects=1, seed=2, trials=1, targets=("middle",))
    assert not ingest(root / "raw", root / "processed").failed
    return root / "processed"


@pytest.fixture(scope="module")
def sims(tmp_path_factory):
    out = tmp_path_factory.mktemp("cli_export_sims")
    run_specs([RunSpec(68.59, 1.6912, "mixed", "low", c) for c in ("error", MIN_JERK_MOTION)], out)
    return out


def _table(output: str) -> list[list[str]]:
    """The CSV table printed when piped (after its '# title' line), up to the summary line."""
    lines = output.splitlines()
    start = next(i for i, ln in enumerate(lines) if ln.startswith("# reachlab export"))
    end = next(i for i, ln in enumerate(lines) if ln.startswith("wrote "))
    return list(csv.reader(io.StringIO("\n".join(lines[start + 1:end]))))


def test_export_a_processed_folder(processed, tmp_path):
    out = tmp_path / "out"
    r = runner.invoke(app, ["export", str(processed), "--out", str(out)])
    assert r.exit_code == 0, r.output
    names = ["S01_middle_1_angles.mot", "S01_middle_1_moments.sto", "S01_middle_1_com.sto", "S01_middle_1_hand.sto"]
    assert _table(r.output) == [["trial", "files"], ["S01_middle_1", ", ".join(names)]]
    assert f"wrote 4 files (format mot) for 1 trial (processed folder) to {out}" in " ".join(r.output.split())
    assert sorted(p.name for p in out.iterdir()) == sorted([*names, "index.csv"])
    m = read_mot(out / names[0])
    traj = load_trajectory(processed, "S01_middle_1")
    np.testing.assert_allclose(m.columns[list(DOF_NAMES)], traj[[f"q_{n}" for n in DOF_NAMES]],
                               atol=0.5e-8 * np.pi / 180 * 1.0001)


def test_export_a_simulations_folder_as_csv(sims, tmp_path):
    r = runner.invoke(app, ["export", str(sims), "--format", "csv", "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    rows = _table(r.output)
    assert rows[0] == ["run", "files"] and len(rows) == 3
    jerk = next(row for row in rows if "__min-jerk__" in row[0])
    assert jerk[1] == f"{jerk[0]}_hand.csv"  # min jerk: hand path only
    assert f"warning: skipped {jerk[0]}_angles: every value is NaN" in r.output
    assert "wrote 5 files (format csv) for 2 runs (simulations folder)" in " ".join(r.output.split())
    assert "; 3 skipped" in r.output


@pytest.mark.parametrize("argv, message", [
    (["export", "{tmp}/missing", "--out", "{tmp}/o"], "error: folder: expected a processed folder or a simulations "
                                                     "folder, got {tmp}/missing, which does not exist"),
    (["export", "{processed}", "--format", "xls", "--out", "{tmp}/o"],
     "error: format: expected one of mot, sto, csv, trc, got 'xls'"),
    (["export", "{tmp}", "--out", "{tmp}/o"], "error: folder: expected a processed folder (with trials.parquet"),
])
def test_bad_input_is_one_line_and_exit_code_2(processed, tmp_path, argv, message):
    fill = {"tmp": str(tmp_path), "processed": str(processed)}
    r = runner.invoke(app, [a.format(**fill) for a in argv])
    assert r.exit_code == 2, r.output
    lines = [ln for ln in r.output.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith(message.format(**fill)), r.output
    assert not (tmp_path / "o").exists()


def test_out_is_required(processed):
    r = runner.invoke(app, ["export", str(processed)])
    assert r.exit_code == 2 and "--out" in r.output


@pytest.mark.parametrize("fmt, ext", [("MOT", ".mot"), ("Csv", ".csv")])
def test_the_format_is_named_in_any_letter_case(sims, tmp_path, fmt, ext):
    r = runner.invoke(app, ["export", str(sims), "--format", fmt, "--out", str(tmp_path)])
    assert r.exit_code == 0, r.output
    assert any(p.suffix == ext for p in tmp_path.iterdir())


def test_choices_of_the_settings_and_targets_in_any_letter_case(tmp_path):
    r = runner.invoke(app, ["simulate", "--target", "LOW", "--cost", "ERROR", "--formulation", "Paper", "--out",
                            str(tmp_path)])
    assert r.exit_code == 0, r.output
    assert "low,error,paper," in r.stdout
