import pytest
from typer.testing import CliRunner

from reachlab.cli.main import app

runner = CliRunner()


def test_model_prints_summary():
    r = runner.invoke(app, ["model", "--mass", "70", "--height", "1.75", "--sex", "male"])
    assert r.exit_code == 0, r.output
    for word in ("thigh", "r_hand", "total model mass", "standing COM height", "target high", "target low"):
        assert word in r.output
    assert "68.082 kg" in r.output  # 70 kg minus both feet (de Leva 2 × 1.37 %)


def test_model_bad_input_exit_code():
    r = runner.invoke(app, ["model", "--mass", "-5"])
    assert r.exit_code == 2
    assert "mass_kg" in r.output


def test_model_export_urdf_writes_a_file_pinocchio_reads(tmp_path):
    import pinocchio as pin

    out = tmp_path / "models" / "subject.urdf"
    r = runner.invoke(app, ["model", "--mass", "70", "--height", "1.75", "--sex", "male", "--export", "urdf",
                            "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert "total model mass" in r.output and "wrote URDF model" in r.output and out.name in r.output
    m = pin.buildModelFromUrdf(str(out))
    assert (m.nq, m.names[1]) == (36, "ankle_rot")
    assert pin.computeTotalMass(m) == pytest.approx(68.082, abs=5e-4)  # the mass the summary prints
    assert sorted(p.name for p in out.parent.iterdir()) == ["subject.urdf"]  # no temporary left behind


def test_model_export_mjcf_writes_a_file_mujoco_compiles(tmp_path):
    mujoco = pytest.importorskip("mujoco")
    out = tmp_path / "subject.xml"
    r = runner.invoke(app, ["model", "--export", "MJCF", "--out", str(out)])
    assert r.exit_code == 0, r.output
    assert "wrote MJCF model" in r.output
    mm = mujoco.MjModel.from_xml_path(str(out))
    assert (mm.nq, mm.nbody) == (36, 13)  # 12 segments + the world


@pytest.mark.parametrize("args, option", [
    (["--export", "biomod", "--out", "x.bioMod"], "--export: expected one of urdf, mjcf, got 'biomod'"),
    (["--export", "urdf"], "--out: expected the file to write for --export urdf, got none"),
    (["--out", "x.urdf"], "--export: expected a format (urdf, mjcf) for --out x.urdf, got none"),
])
def test_model_export_bad_options_one_line_error(tmp_path, monkeypatch, args, option):
    monkeypatch.chdir(tmp_path)
    r = runner.invoke(app, ["model", *args])
    assert list(tmp_path.iterdir()) == []  # nothing written
    assert r.exit_code == 2
    errors = [line for line in r.output.splitlines() if line.startswith("error:")]
    assert errors == [f"error: {option}"]
    assert "target high" not in r.output  # checked before any work


def test_model_export_to_a_folder_is_refused(tmp_path):
    r = runner.invoke(app, ["model", "--export", "mjcf", "--out", str(tmp_path)])
    assert r.exit_code == 2
    assert "--out: expected a file path for the mjcf model, got the folder" in r.output
