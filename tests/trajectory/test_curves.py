"""reachlab.trajectory.curves: curve quantities of a trajectory table, experiment summaries, posture
points."""
from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from reachlab.errors import ReachlabError
from reachlab.figures import experiment_summary, posture_points, quantity
from reachlab.trajectory.schema import finite_columns, has_columns


def _speed_trial(amplitude, duration, t0, n):
    t = t0 + np.linspace(0, duration, n)
    tau = (t - t0) / duration
    return pd.DataFrame({"time_s": t, "hand_speed_m_s": amplitude * np.sin(np.pi * tau)})


def test_experiment_summary_mean_and_se():
    amps, durs = np.array([1.0, 1.5, 2.0, 3.5]), np.array([0.5, 0.6, 0.55, 0.65])
    trials = [_speed_trial(a, d, t0, n) for a, d, t0, n in zip(amps, durs, (0.0, 2.3, 7.1, 1.0), (400, 500, 450, 600))]
    s = experiment_summary(trials, "hand_speed", n_points=51)
    shape = np.sin(np.pi * s.pct / 100)
    np.testing.assert_allclose(s.mean, amps.mean() * shape, atol=1e-4)
    np.testing.assert_allclose(s.se, amps.std(ddof=1) / 2 * shape, atol=1e-4)
    assert s.n == 4 and s.mean_duration_s == pytest.approx(durs.mean())
    np.testing.assert_allclose(s.time_s[[0, -1]], [0.0, durs.mean()])
    one = experiment_summary(trials[:1], "hand_speed")
    assert np.all(np.isnan(one.se))
    for df, subj in zip(trials, ("S1", "S1", "S2", "S2")):  # SE across subject means
        df.attrs["subject"] = subj
    by = experiment_summary(trials, "hand_speed", n_points=51)
    subj_means = np.array([amps[:2].mean(), amps[2:].mean()])
    assert by.n == 2
    np.testing.assert_allclose(by.se, subj_means.std(ddof=1) / np.sqrt(2) * shape, atol=1e-4)
    assert experiment_summary(trials, "hand_speed", by_subject=False).n == 4


def test_hand_derivatives_from_positions_only():
    t = np.linspace(0, 1, 2001)
    x = 0.3 * t**3
    df = pd.DataFrame({"time_s": t, "hand_x_m": x, "hand_y_m": 0 * t, "hand_z_m": 0 * t + 1.0})
    np.testing.assert_allclose(quantity(df, "hand_speed"), 0.9 * t**2, atol=1e-5)
    np.testing.assert_allclose(quantity(df, "hand_acc"), 1.8 * t, atol=1e-3)
    np.testing.assert_allclose(quantity(df, "hand_jerk")[5:-5], 1.8, atol=1e-3)
    np.testing.assert_allclose(quantity(df, "hand_dist", target_position=(0.3, 0, 1.0)), 0.3 - x, atol=1e-12)
    with pytest.raises(ReachlabError, match="hand_dist_m"):
        quantity(df, "hand_dist")


def test_posture_point_formats(study):
    df = study.simulation("high", "com")
    pts = posture_points(df)
    assert {"c7", "r_fingertip", "ankle_jc"} <= set(pts)
    table = pd.DataFrame([{"landmark": k, "x": v[0], "y": v[1], "z": v[2]} for k, v in pts.items()])
    back = posture_points(table)
    np.testing.assert_allclose(back["c7"], pts["c7"])
    back2 = posture_points(table.set_index("landmark").rename(columns=lambda c: c + "_m"))
    np.testing.assert_allclose(back2["r_fingertip"], pts["r_fingertip"])
    with pytest.raises(ReachlabError, match="x, y, z"):
        posture_points(pd.DataFrame({"a": [1.0]}))


def test_finite_columns_and_quantity_fallbacks():
    t = np.linspace(0, 1, 501)
    df = pd.DataFrame({"time_s": t, "hand_x_m": 0.2 * t**2, "hand_y_m": 0 * t, "hand_z_m": 1 + 0 * t,
                       "hand_vx_m_s": 0.4 * t, "hand_vy_m_s": 0 * t, "hand_vz_m_s": 0 * t, "label": "a"})
    np.testing.assert_array_equal(finite_columns(df, ["hand_x_m", "hand_z_m"]),
                                  df[["hand_x_m", "hand_z_m"]].to_numpy())
    assert finite_columns(df, ["hand_x_m", "nope"]) is None
    assert has_columns(df, ["hand_vx_m_s"]) and not has_columns(df, ["hand_vx_m_s", "nope"])
    df.loc[3, "hand_vx_m_s"] = np.nan  # a NaN velocity column: speed from differentiated positions
    assert finite_columns(df, ["hand_vx_m_s"]) is None and not has_columns(df, ["hand_vx_m_s"])
    np.testing.assert_allclose(quantity(df, "hand_speed"), 0.4 * t, atol=1e-9)
    out = quantity(df, "hand_pos")
    out[:] = 0.0  # callers get a copy, never a view on the table
    assert df["hand_x_m"].iloc[-1] == pytest.approx(0.2)
    with pytest.raises(ReachlabError, match=r"missing or NaN \['com_x_m', 'com_y_m', 'com_z_m'\]"):
        quantity(df, "com_disp", where="t")
    with pytest.raises(ReachlabError, match=r"missing or NaN \['total_abs_power_W'\]"):
        quantity(df, "total_power")
