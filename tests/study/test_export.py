"""reachlab.study.export: processed folders and simulations folders → OpenSim .mot/.sto and CSV, read back
through reachlab's own reader and compared with the trajectory tables they came from."""
from __future__ import annotations

import json
import shutil
import warnings

import numpy as np
import pandas as pd
import pytest

from reachlab.errors import FileFormatError, ParameterError
from reachlab.ingest import ingest, load_trajectory, load_trials
from reachlab.ingest.layout import TRIALS_FILE
from reachlab.io import read_mot
from reachlab.simulation.runner import RUNS_DIR, RunSpec, read_run_trajectory, run_specs
from reachlab.study.export import PROCESSED, SIMULATIONS, detect_kind, export, exported_angles, tables, write_tables
from reachlab.synth import synth_cohort
from reachlab.vocabulary import DOF_NAMES
from reachlab.simulation.costspec import MIN_JERK_MOTION

DEG = np.pi / 180
PRINTED = 0.5e-8 * 1.0001  # half the last of 8 printed decimals


@pytest.fixture(scope="module")
def processed(tmp_path_factory):
    """1 synthetic subject, high and low targets, ingested."""
    root = tmp_path_factory.mktemp("export_study")
    synth_cohort(root / "raw", subjects=1, seed=3, trials=1, targets=("high", "low"))
    rep = ingest(root / "raw", root / "processed")
    assert not rep.failed, rep.failed
    return root / "processed"


@pytest.fixture(scope="module")
def sims(tmp_path_factory):
    """A simulations folder: one error run (joint angles, moments, COM, hand) and one min-jerk run (hand only)."""
    out = tmp_path_factory.mktemp("export_sims")
    records = run_specs([RunSpec(68.59, 1.6912, "mixed", "high", c) for c in ("error", MIN_JERK_MOTION)], out)
    assert (records["error"] == "").all()
    return out


def _read(path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # our files must read without a single warning
        return read_mot(path)


def _check_against(traj: pd.DataFrame, files: dict, *, angles_ext: str):
    """Every exported table equals the trajectory table to the printed precision."""
    t = traj["time_s"].to_numpy()
    ang = _read(files[f"angles.{angles_ext}"])
    assert ang.header["inDegrees"] == "yes" and set(ang.converted_columns) == set(DOF_NAMES)
    assert list(ang.columns.columns) == list(DOF_NAMES)
    np.testing.assert_allclose(ang.time_s, t, rtol=0, atol=PRINTED)
    for n in DOF_NAMES:  # degrees printed to 8 decimals
        np.testing.assert_allclose(ang.columns[n], traj[f"q_{n}"], rtol=0, atol=PRINTED * DEG + 1e-15, err_msg=n)
    mom = _read(files["moments.sto"])
    assert mom.header["inDegrees"] == "no" and list(mom.columns.columns) == [f"{n}_moment" for n in DOF_NAMES]
    for n in DOF_NAMES:
        np.testing.assert_allclose(mom.columns[f"{n}_moment"], traj[f"tau_{n}"], rtol=0, atol=PRINTED, err_msg=n)
    com = _read(files["com.sto"])
    np.testing.assert_allclose(com.columns[["com_px", "com_py", "com_pz"]],
                               traj[["com_x_m", "com_y_m", "com_z_m"]], rtol=0, atol=PRINTED)
    hand = _read(files["hand.sto"])
    assert list(hand.columns.columns) == ["hand_px", "hand_py", "hand_pz", "hand_vx", "hand_vy", "hand_vz"]
    np.testing.assert_allclose(hand.columns.to_numpy(), traj[["hand_x_m", "hand_y_m", "hand_z_m", "hand_vx_m_s",
                                                              "hand_vy_m_s", "hand_vz_m_s"]], rtol=0, atol=PRINTED)
    assert mom.angle_columns == com.angle_columns == hand.angle_columns == ()  # nothing else taken for an angle


def _by_table(paths, item):
    return {p.name[len(item) + 1:]: p for p in paths}


@pytest.mark.parametrize("fmt, angles_ext", [("mot", "mot"), ("sto", "sto")])
def test_a_processed_folder_every_ok_trial_in_opensim_files(processed, tmp_path, fmt, angles_ext):
    res = export(processed, out_dir=tmp_path / "out", fmt=fmt)
    trials = load_trials(processed)
    assert res.kind == PROCESSED and res.format == fmt and res.skipped == ()
    assert res.items == tuple(trials.loc[trials["ok"], "trial_id"]) == ("S01_high_1", "S01_low_1")
    assert sorted(p.name for p in (tmp_path / "out").iterdir()) == sorted([*(p.name for p in res.files), "index.csv"])
    for item, paths in res.written:
        files = _by_table(paths, item)
        assert set(files) == {f"angles.{angles_ext}", "moments.sto", "com.sto", "hand.sto"}
        _check_against(load_trajectory(processed, item), files, angles_ext=angles_ext)
        t, q = exported_angles(files[f"angles.{angles_ext}"])
        np.testing.assert_allclose(q, load_trajectory(processed, item)[[f"q_{n}" for n in DOF_NAMES]],
                                   atol=PRINTED * DEG + 1e-15)


def test_csv_holds_the_same_tables_exactly_in_si(processed, tmp_path):
    res = export(processed, out_dir=tmp_path, fmt="csv")
    item, paths = res.written[0]
    files = _by_table(paths, item)
    traj = load_trajectory(processed, item)
    angles = pd.read_csv(files["angles.csv"], comment="#")
    assert list(angles.columns) == ["time_s", *(f"{n}_rad" for n in DOF_NAMES)]
    np.testing.assert_array_equal(angles.to_numpy(), traj[["time_s", *(f"q_{n}" for n in DOF_NAMES)]].to_numpy())
    moments = pd.read_csv(files["moments.csv"], comment="#")
    np.testing.assert_array_equal(moments[[f"{n}_moment_N_m" for n in DOF_NAMES]].to_numpy(),
                                  traj[[f"tau_{n}" for n in DOF_NAMES]].to_numpy())
    assert list(pd.read_csv(files["com.csv"], comment="#").columns) == ["time_s", "com_x_m", "com_y_m", "com_z_m"]
    hand = pd.read_csv(files["hand.csv"], comment="#")
    np.testing.assert_array_equal(hand.drop(columns="time_s").to_numpy(),
                                  traj[list(hand.columns[1:])].to_numpy())
    np.testing.assert_array_equal(exported_angles(files["angles.csv"])[1],
                                  traj[[f"q_{n}" for n in DOF_NAMES]].to_numpy())


def test_a_simulations_folder_every_succeeded_run(sims, tmp_path):
    (sims_copy := tmp_path / "sims").mkdir()
    shutil.copytree(sims / RUNS_DIR, sims_copy / RUNS_DIR)
    failed = sims_copy / RUNS_DIR / "low__power__paper__000000000000.json"
    failed.write_text(json.dumps({"error": "RuntimeError: boom", "trajectory": ""}))
    res = export(sims_copy, out_dir=tmp_path / "out")
    assert res.kind == SIMULATIONS and len(res.items) == 2
    error_run = next(i for i in res.items if "__error__" in i)
    jerk_run = next(i for i in res.items if "__min-jerk__" in i)
    files = _by_table(dict(res.written)[error_run], error_run)
    _check_against(read_run_trajectory(sims / RUNS_DIR / f"{error_run}.parquet"), files, angles_ext="mot")
    assert _read(files["angles.mot"]).time_s[1] == 0.001  # the 1 ms grid
    # min jerk is a hand path only: its angles, moments and COM are NaN and not written
    assert [p.name for p in dict(res.written)[jerk_run]] == [f"{jerk_run}_hand.sto"]
    reasons = dict(res.skipped)
    assert {f"{jerk_run}_{t}" for t in ("angles", "moments", "com")} <= set(reasons)
    assert reasons["low__power__paper__000000000000"] == "failed run: RuntimeError: boom"


def test_exports_are_deterministic(sims, tmp_path):
    one = export(sims, out_dir=tmp_path / "a")
    two = export(sims, out_dir=tmp_path / "b")
    assert [p.name for p in one.files] == [p.name for p in two.files]
    for a, b in zip(one.files, two.files):
        assert a.read_bytes() == b.read_bytes(), a.name


def test_which_folder_it_is(processed, sims, tmp_path):
    assert detect_kind(processed) == PROCESSED and detect_kind(sims) == SIMULATIONS
    with pytest.raises(ParameterError, match=r"nowhere, which does not exist"):
        detect_kind(tmp_path / "nowhere")
    (tmp_path / "file.txt").write_text("x")
    with pytest.raises(ParameterError, match=r"file.txt, which is not a folder"):
        export(tmp_path / "file.txt", out_dir=tmp_path / "o")
    with pytest.raises(ParameterError, match=rf"processed folder \(with {TRIALS_FILE}.*simulations folder \(with "
                                             rf"{RUNS_DIR}/.*which has neither"):
        export(tmp_path, out_dir=tmp_path / "o")
    with pytest.raises(ParameterError, match="format: expected one of mot, sto, csv, trc, got 'xls'"):
        export(processed, out_dir=tmp_path / "o", fmt="xls")
    assert not (tmp_path / "o").exists()


def test_nothing_to_export_and_broken_folders(processed, tmp_path):
    (tmp_path / "sims" / RUNS_DIR).mkdir(parents=True)
    with pytest.raises(ParameterError, match="expected at least one succeeded run with a trajectory"):
        export(tmp_path / "sims", out_dir=tmp_path / "o")
    broken = tmp_path / "processed"
    shutil.copytree(processed, broken)
    next((broken / "trajectories").glob("*.parquet")).unlink()
    with pytest.raises(FileFormatError, match="trajectory of ok trial .* is missing"):
        export(broken, out_dir=tmp_path / "o")
    trials = load_trials(broken).assign(ok=False)
    trials.to_parquet(broken / TRIALS_FILE)
    with pytest.raises(ParameterError, match="expected at least one ok trial"):
        export(broken, out_dir=tmp_path / "o")


def test_a_table_without_the_schema_columns_is_named():
    with pytest.raises(FileFormatError, match="trajectory table: expected the columns .* without q_ankle_flex"):
        tables(pd.DataFrame({"time_s": [0.0, 1.0]}))
    with pytest.raises(ParameterError, match="format"):
        write_tables(pd.DataFrame({"time_s": [0.0]}), ".", "x", fmt="xls")


# --- index.csv, the frame in every file, the OpenSim frame, TRC (issue 24 item 8)
def test_index_names_every_file_with_its_run_or_trial(processed, sims, tmp_path):
    res = export(sims, out_dir=tmp_path / "s")
    index = pd.read_csv(tmp_path / "s" / "index.csv", keep_default_na=False)
    assert list(index.columns) == ["file", "table", "item", "kind", "subject", "target", "trial", "cost",
                                   "formulation", "start", "frame"]
    assert sorted(index["file"]) == sorted(p.name for p in res.files)
    for stem, paths in res.written:
        rec = json.loads((sims / RUNS_DIR / f"{stem}.json").read_text())
        rows = index[index["item"] == stem]
        assert set(rows["file"]) == {p.name for p in paths} and set(rows["kind"]) == {"run"}
        assert set(rows["cost"]) == {rec["cost"]} and set(rows["target"]) == {"high"}
        assert set(rows["formulation"]) == {rec["formulation"]} and set(rows["start"].astype(int)) == {0}
    assert set(index["cost"]) == {"error", "min-jerk"} and set(index["frame"]) == {"reachlab"}
    assert set(index.loc[index["cost"] == "error", "formulation"]) == {"paper"}
    export(processed, out_dir=tmp_path / "p", fmt="csv")
    trials = load_trials(processed)
    index = pd.read_csv(tmp_path / "p" / "index.csv", keep_default_na=False)
    assert len(index) == 4 * len(trials) and set(index["kind"]) == {"trial"}
    for r in trials.itertuples(index=False):
        rows = index[index["item"] == r.trial_id]
        assert set(rows["subject"]) == {r.subject} and set(rows["target"]) == {r.target}
        assert set(rows["trial"].astype(int)) == {int(r.trial)} and set(rows["table"]) == set(
            ["angles", "moments", "com", "hand"])


def test_the_opensim_frame_is_y_up_and_every_file_says_its_frame(processed, tmp_path):
    tid = str(load_trials(processed)["trial_id"].iloc[0])
    traj = load_trajectory(processed, tid)
    ours = export(processed, out_dir=tmp_path / "r", fmt="sto")
    theirs = export(processed, out_dir=tmp_path / "o", fmt="STO", frame="OpenSim")
    for res, words in ((ours, "Frame: reachlab world, x anterior, y left, z up"),
                       (theirs, "Frame: OpenSim ground, x anterior, y up, z right")):
        for p in res.files:
            head = p.read_text().split("endheader")[0]
            assert words in head, p
    com = _read(tmp_path / "o" / f"{tid}_com.sto").columns
    hand = _read(tmp_path / "o" / f"{tid}_hand.sto").columns
    for a, b, sign in (("x", "x", 1), ("y", "z", 1), ("z", "y", -1)):   # OpenSim (x, y, z) = reachlab (x, z, -y)
        np.testing.assert_allclose(com[f"com_p{a}"], sign * traj[f"com_{b}_m"], rtol=0, atol=PRINTED)
        np.testing.assert_allclose(hand[f"hand_p{a}"], sign * traj[f"hand_{b}_m"], rtol=0, atol=PRINTED)
        np.testing.assert_allclose(hand[f"hand_v{a}"], sign * traj[f"hand_v{b}_m_s"], rtol=0, atol=PRINTED)
    assert (tmp_path / "o" / f"{tid}_angles.sto").read_text().split("endheader")[1] == \
        (tmp_path / "r" / f"{tid}_angles.sto").read_text().split("endheader")[1]   # angles: no frame
    export(processed, out_dir=tmp_path / "c", fmt="csv", frame="opensim")
    assert (tmp_path / "c" / f"{tid}_com.csv").read_text().startswith("# Frame: OpenSim ground, x anterior, y up")


def test_trc_holds_the_com_and_hand_as_points(processed, tmp_path):
    from reachlab.io import read_trc

    tid = str(load_trials(processed)["trial_id"].iloc[0])
    traj = load_trajectory(processed, tid)
    res = export(processed, out_dir=tmp_path, fmt="trc", frame="opensim")
    assert {p.name for p in res.files if p.name.startswith(tid)} == {f"{tid}_angles.mot", f"{tid}_moments.sto",
                                                                     f"{tid}_points.trc"}
    path = tmp_path / f"{tid}_points.trc"
    assert path.read_text().splitlines()[0].endswith("\tFrame: OpenSim ground, x anterior, y up, z right "
                                                     "(reachlab (x, y, z) -> (x, z, -y); positions m, velocities m/s)")
    trc = read_trc(path)
    assert trc.marker_labels == ("COM", "HAND") and trc.header["Units"] == "mm"
    np.testing.assert_allclose(trc.time_s, traj["time_s"], rtol=0, atol=1e-12)
    np.testing.assert_allclose(trc.rate_hz, 120.0, rtol=1e-9)
    for k, name in enumerate(("com", "hand")):
        want = np.column_stack([traj[f"{name}_x_m"], traj[f"{name}_z_m"], -traj[f"{name}_y_m"]])
        np.testing.assert_allclose(trc.markers[:, k], want, rtol=0, atol=1e-12)
    with pytest.raises(ParameterError, match="frame: expected one of reachlab, opensim, got 'yup'"):
        export(processed, out_dir=tmp_path / "x", frame="yup")
