"""read_c3d: markers in m, analog channels, ezc3d force platforms in SI with the reaction sign, errors.

Synthetic files are written with ezc3d itself (markers and plate channels with analytic answers);
the real ``walking2.c3d`` (OpenSim, Apache-2.0) is read from ``../shared/data`` when present.
"""
from __future__ import annotations

from pathlib import Path

import ezc3d
import numpy as np
import pytest

from reachlab.io import FileFormatWarning, read_c3d
from tests.io.helpers import raises_at

SHARED = Path(__file__).resolve().parents[2] / ".." / "shared" / "data" / "opensim-core"
WALKING = SHARED / "walking2.c3d"
RATE, RATIO = 100.0, 4  # marker rate, analog samples per marker frame


def _add_ints(c, group: str, name: str, values) -> None:
    """An integer parameter (ezc3d's add_parameter stores numpy ints as floats)."""
    values = np.asarray(values, dtype=int)
    p = ezc3d.ezc3d.Parameter(name, "")
    p.set(ezc3d.ezc3d.VecInt([int(v) for v in values.reshape(-1, order="F")]), ezc3d.ezc3d.VecUInt(list(values.shape)))
    c._storage["parameters"].add_parameter(group, p)


#: plate 1: axes = lab axes (corners c0-c1 along +x, c0-c3 along +y: z up), stores the reaction.
#: plate 2: x along +x, y along -y, so z down, centred at (1000, 0) mm; stores the action on the plate.
CORNERS = np.array([[[300.0, -300, -300, 300], [250, 250, -250, -250], [0, 0, 0, 0]],
                    [[1300.0, 700, 700, 1300], [-250, -250, 250, 250], [0, 0, 0, 0]]]).transpose(1, 2, 0)


def plate_channels(force_p, cop_p_mm, tz_p_nmm):
    """Type-2 channels (Fx, Fy, Fz in N, Mx, My, Mz in N·mm about the plate origin) for a force
    ``force_p`` acting at ``cop_p_mm`` with free moment ``tz_p_nmm``, all in the plate's frame."""
    r = np.array([cop_p_mm[0], cop_p_mm[1], 0.0])
    m = np.cross(r, force_p) + np.array([0.0, 0.0, tz_p_nmm])
    return np.concatenate([force_p, m])


def write_c3d(path, *, n_frames=6, units="mm", plates=True, analog_units=None, labels=("A", "B")):
    """A small C3D: markers ``A``, ``B`` (value = running index, in ``units``) and two type-2 plates."""
    c = ezc3d.c3d()
    c["parameters"]["POINT"]["RATE"]["value"] = [RATE]
    c["parameters"]["POINT"]["LABELS"]["value"] = tuple(labels)
    c["parameters"]["POINT"]["UNITS"]["value"] = [units]
    pts = np.ones((4, len(labels), n_frames))
    pts[:3] = np.arange(3 * len(labels) * n_frames, dtype=float).reshape(3, len(labels), n_frames)
    c["data"]["points"] = pts
    c["parameters"]["ANALOG"]["RATE"]["value"] = [RATE * RATIO]
    c["parameters"]["ANALOG"]["LABELS"]["value"] = tuple(f"{q}{k}" for k in (1, 2) for q in
                                                         ("Fx", "Fy", "Fz", "Mx", "My", "Mz"))
    c["parameters"]["ANALOG"]["UNITS"]["value"] = tuple(analog_units or ("N", "N", "N", "Nmm", "Nmm", "Nmm") * 2)
    ch1 = plate_channels(np.array([10.0, -5.0, 700.0]), (100.0, 200.0), 5000.0)
    ch2 = plate_channels(np.array([-10.0, -5.0, 700.0]), (50.0, 30.0), 3000.0)  # action: pushes down (z down)
    analogs = np.zeros((1, 12, n_frames * RATIO))
    analogs[0] = np.concatenate([ch1, ch2])[:, None]
    analogs[0, :, :RATIO] = 0.0  # first frame unloaded
    c["data"]["analogs"] = analogs
    if plates:
        c.add_parameter("FORCE_PLATFORM", "USED", 2)
        _add_ints(c, "FORCE_PLATFORM", "TYPE", [2, 2])
        c.add_parameter("FORCE_PLATFORM", "CORNERS", CORNERS)
        c.add_parameter("FORCE_PLATFORM", "ORIGIN", np.zeros((3, 2)))
        _add_ints(c, "FORCE_PLATFORM", "CHANNEL", np.arange(1, 13).reshape(2, 6).T)
    c.write(str(path))
    return Path(path)


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    return write_c3d(tmp_path_factory.mktemp("c3d") / "syn.c3d")


def test_markers_are_converted_from_the_point_units_to_metres(synthetic, tmp_path):
    c = read_c3d(synthetic)
    assert c.marker_labels == ("A", "B") and c.marker_rate_hz == RATE and c.markers.shape == (6, 2, 3)
    raw = np.arange(36, dtype=float).reshape(3, 2, 6)  # (xyz, marker, frame) as written, mm
    np.testing.assert_allclose(c.markers, raw.transpose(2, 1, 0) / 1000.0, rtol=1e-15, atol=0)
    np.testing.assert_allclose(c.marker_time_s, np.arange(6) / RATE)
    in_cm = read_c3d(write_c3d(tmp_path / "cm.c3d", units="cm", analog_units=("N", "N", "N", "Ncm", "Ncm", "Ncm") * 2))
    np.testing.assert_allclose(in_cm.markers, raw.transpose(2, 1, 0) / 100.0, rtol=1e-15, atol=0)
    # the same plate channels read as N·cm: COP (100, 200) cm, free moment 5000 N·cm
    np.testing.assert_allclose(in_cm.force_plates[0].cop_m[-1], [1.0, 2.0, 0.0], atol=1e-12)
    np.testing.assert_allclose(in_cm.force_plates[0].free_moment_Nm[-1], [0.0, 0.0, 50.0], atol=1e-9)


def test_analog_channels_keep_their_values_units_and_time_base(synthetic):
    c = read_c3d(synthetic)
    assert c.analog_rate_hz == RATE * RATIO and c.analogs.shape == (24, 12)
    assert c.analog_labels[:3] == ("Fx1", "Fy1", "Fz1") and c.analog_units[3] == "Nmm"
    np.testing.assert_allclose(c.analog_time_s, np.arange(24) / (RATE * RATIO))
    np.testing.assert_allclose(c.analogs[5, :3], [10.0, -5.0, 700.0])
    table = c.analogs_frame()
    assert list(table.columns[:3]) == ["time_s", "Fx1", "Fy1"] and table["Fz2"].iloc[5] == 700.0


def test_plate_with_lab_axes_gives_the_analytic_force_cop_and_free_moment(synthetic):
    p = read_c3d(synthetic).force_plates[0]
    assert p.name == "1" and p.rate_hz == pytest.approx(RATE * RATIO)
    np.testing.assert_allclose(p.grf_N[RATIO:], np.tile([10.0, -5.0, 700.0], (20, 1)), atol=1e-9)
    np.testing.assert_allclose(p.cop_m[RATIO:], np.tile([0.1, 0.2, 0.0], (20, 1)), atol=1e-12)
    np.testing.assert_allclose(p.free_moment_Nm[RATIO:], np.tile([0.0, 0.0, 5.0], (20, 1)), atol=1e-9)
    # unloaded first frame: no centre of pressure, no moment
    assert np.isnan(p.cop_m[:RATIO]).all() and (p.free_moment_Nm[:RATIO] == 0).all()


def test_plate_storing_the_action_is_negated_into_the_reaction_on_the_body(synthetic):
    c = read_c3d(synthetic)
    assert c.reaction_sign == (1, -1)
    p = c.force_plates[1]
    # plate frame (x, -y, -z) in the lab: the action (-10, -5, 700) is (-10, 5, -700) in the lab; reaction negates it
    np.testing.assert_allclose(p.grf_N[-1], [10.0, -5.0, 700.0], atol=1e-9)
    np.testing.assert_allclose(p.cop_m[-1], [1.05, -0.03, 0.0], atol=1e-12)
    np.testing.assert_allclose(p.free_moment_Nm[-1], [0.0, 0.0, 3.0], atol=1e-9)


def test_tidy_tables_hold_the_same_numbers(synthetic):
    c = read_c3d(synthetic)
    m = c.to_frame()
    assert list(m.columns) == ["frame", "time_s", "marker", "x_m", "y_m", "z_m"] and len(m) == 12
    row = m[(m["frame"] == 3) & (m["marker"] == "B")].iloc[0]
    np.testing.assert_array_equal(row[["x_m", "y_m", "z_m"]].to_numpy(dtype=float), c.markers[3, 1])
    plates = c.plates_frame()
    assert len(plates) == 48 and list(pd_unique(plates["plate"])) == ["1", "2"]
    np.testing.assert_array_equal(plates[plates["plate"] == "2"]["grf_z_N"].to_numpy(), c.force_plates[1].grf_N[:, 2])


def pd_unique(series):
    return list(dict.fromkeys(series))


def test_force_plates_false_skips_them(synthetic):
    c = read_c3d(synthetic, force_plates=False)
    assert c.force_plates == () and c.markers.shape == (6, 2, 3)


def test_a_file_without_force_platforms_reads(tmp_path):
    c = read_c3d(write_c3d(tmp_path / "none.c3d", plates=False))
    assert c.force_plates == () and c.analogs.shape == (24, 12)


@pytest.mark.parametrize("content, match", [
    (b"", "not readable as C3D.*empty"),
    (b"Frame#\tTime\nnot a c3d\n" * 50, "not readable as C3D"),
    (bytes(np.random.default_rng(0).integers(0, 256, 4096, dtype=np.uint8)), "not readable as C3D"),
])
def test_garbage_bytes_are_a_file_format_error_naming_the_file(tmp_path, content, match):
    bad = tmp_path / "bad.c3d"
    bad.write_bytes(content)
    with raises_at(bad, match=match):
        read_c3d(bad)


def test_missing_file_and_directory(tmp_path):
    with raises_at(tmp_path / "nope.c3d", match="file not found"):
        read_c3d(tmp_path / "nope.c3d")
    with raises_at(tmp_path, match="is a directory"):
        read_c3d(tmp_path)


def test_truncated_file_is_refused(synthetic, tmp_path):
    data = synthetic.read_bytes()
    for n_cut, frames in ((200, 5), (600, 4)):  # ezc3d itself reads the frames that are there, silently
        cut = tmp_path / f"cut{n_cut}.c3d"
        cut.write_bytes(data[: len(data) - n_cut])
        assert ezc3d.c3d(str(cut))["data"]["points"].shape[2] == frames
        with raises_at(cut, match=f"truncated file: expected 6 marker frames .*got {frames}"):
            read_c3d(cut)


def test_unknown_point_units_and_inconsistent_plate_units_are_refused(tmp_path):
    with raises_at(tmp_path / "ft.c3d", match="POINT:UNITS: expected mm, cm or m, got 'ft'"):
        read_c3d(write_c3d(tmp_path / "ft.c3d", units="ft"))
    units = ("N", "N", "N", "Nm", "Nm", "Nm") * 2  # moments in N·m while positions are in mm
    f = write_c3d(tmp_path / "nm.c3d", analog_units=units)
    with raises_at(f, match="force platform 1: analog channel 4 in 'Nm': expected Nmm"):
        read_c3d(f)
    ok = write_c3d(tmp_path / "dot.c3d", analog_units=("N", "N", "N", "N.mm", "N·mm", "N mm") * 2)
    assert len(read_c3d(ok).force_plates) == 2


# ------------------------------------------------------------------------------------ the real file


@pytest.fixture(scope="module")
def walking():
    if not WALKING.is_file():
        pytest.skip(f"real sample file {WALKING} not present")
    return read_c3d(WALKING)


def test_walking2_markers_in_metres_match_ezc3d_in_millimetres(walking, tmp_path):
    raw = ezc3d.c3d(str(WALKING))["data"]["points"][:3].transpose(2, 1, 0)
    assert walking.markers.shape == (1249, 44, 3) and walking.marker_rate_hz == 250.0
    np.testing.assert_allclose(walking.markers, raw / 1000.0, rtol=1e-15, atol=0)
    z = walking.markers[..., 2]
    assert 0.0 < np.nanmin(z) and np.nanmax(z) < 2.0  # z up, a person's markers within 2 m of the floor
    assert walking.analogs.shape == (9992, 12) and walking.analog_rate_hz == 2000.0
    cut = tmp_path / "walking2_cut.c3d"
    cut.write_bytes(WALKING.read_bytes()[:-10])  # the last frame incomplete
    with raises_at(cut, match="truncated file: expected 1249 marker frames .*got 1248"):
        read_c3d(cut, force_plates=False)


def test_walking2_plates_carry_body_weight_in_double_support(walking):
    p1, p2 = walking.force_plates
    assert (p1.name, p2.name) == ("1", "2") and walking.reaction_sign == (1, 1)
    f1, f2 = p1.grf_N[:, 2], p2.grf_N[:, 2]
    both = (f1 > 50) & (f2 > 50)
    assert both.sum() > 50  # ~0.08 s of double support at 2 kHz
    weight = float(np.mean(f1[both] + f2[both]))
    assert 400.0 <= weight <= 1200.0, weight  # measured: ~734 N
    assert min(f1.min(), f2.min()) > -50.0  # the reaction on the body never pulls down


def test_walking2_cop_lies_on_its_plate_and_the_free_moment_is_vertical(walking):
    corners_m = ezc3d.c3d(str(WALKING))["parameters"]["FORCE_PLATFORM"]["CORNERS"]["value"] / 1000.0
    for k, p in enumerate(walking.force_plates):
        loaded = p.grf_N[:, 2] > 100.0
        lo, hi = corners_m[:2, :, k].min(axis=1), corners_m[:2, :, k].max(axis=1)
        cop = p.cop_m[loaded, :2]
        on_plate = np.all((cop >= lo) & (cop <= hi), axis=1)
        # heel strike at a plate's edge puts a few samples just outside it
        assert on_plate.mean() > 0.95 and np.all((cop >= lo - 0.05) & (cop <= hi + 0.05)), p.name
        assert np.abs(p.free_moment_Nm[:, :2]).max() < 1e-9
        assert 0.5 < np.abs(p.free_moment_Nm[loaded, 2]).max() < 50.0  # N·m, not N·mm


# ------------------------------------------------------------- a header that overstates its frames (issue 24 item 7)
TRUNCATED = Path(__file__).resolve().parents[1] / "data" / "walking2_truncated_40_frames.c3d"


def test_a_truncated_file_is_read_as_far_as_it_goes_with_allow_truncated():
    """The real walking2.c3d cut after 40 of its 1249 frames (tests/data/README.md): refused by default; with
    allow_truncated the 40 frames and their 320 analog samples, and a warning stating both counts."""
    with raises_at(TRUNCATED, match="truncated file: expected 1249 marker frames .*got 40; allow_truncated"):
        read_c3d(TRUNCATED)
    with pytest.warns(FileFormatWarning) as caught:
        c = read_c3d(TRUNCATED, allow_truncated=True)
    assert len(caught) == 1 and "declares 1249 marker frames (frames 1-1249), 40 present" in str(caught[0].message)
    assert str(TRUNCATED) in str(caught[0].message)
    assert c.markers.shape == (40, 44, 3) and c.analogs.shape == (320, 12) and c.marker_rate_hz == 250.0
    np.testing.assert_allclose(c.marker_time_s, np.arange(40) / 250.0, rtol=0, atol=1e-15)
    raw = ezc3d.c3d(str(TRUNCATED))["data"]["points"][:3].transpose(2, 1, 0)
    np.testing.assert_allclose(c.markers, raw / 1000.0, rtol=1e-15, atol=0)
    assert len(c.force_plates) == 2 and c.force_plates[0].time_s.size == 320
    if WALKING.is_file():   # the same numbers as the whole file's first 40 frames
        whole = read_c3d(WALKING)
        np.testing.assert_array_equal(c.markers, whole.markers[:40])
        for k in (0, 1):   # the reaction sign is judged on the frames present (40 frames: plate 2 barely loaded)
            np.testing.assert_array_equal(c.reaction_sign[k] * c.force_plates[k].grf_N,
                                          whole.reaction_sign[k] * whole.force_plates[k].grf_N[:320])


def test_a_complete_file_gives_no_warning_with_allow_truncated(tmp_path):
    import warnings

    f = write_c3d(tmp_path / "whole.c3d")
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert read_c3d(f, allow_truncated=True).markers.shape[0] == read_c3d(f).markers.shape[0] == 6
