"""reachlab.kinematics: calibration and joint angles from sensor orientations."""
from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from reachlab.errors import InputShapeError, ParameterError
from reachlab.kinematics import (
    Calibration,
    calibrate,
    joint_angles,
    joint_angles_from_segments,
    mean_rotation,
    static_window,
)
from reachlab.rotations import rot_z
from reachlab.signals.smoothing import savgol
from reachlab.vocabulary import DOF_NAMES

from .helpers import ALL_SENSORS, RATE, known_motion, make_trial

NO_SENSOR = ("cervical", "r_wrist", "l_wrist")
NO_SENSOR_DOFS = [i for i, n in enumerate(DOF_NAMES) if n.rsplit("_", 1)[0] in NO_SENSOR]


def rmse_deg(a, b):
    return np.rad2deg(np.sqrt(np.mean((a - b) ** 2, axis=0)))


def test_exact_recovery_with_random_mountings(body):
    t, q = known_motion(body)
    q[:, NO_SENSOR_DOFS] = 0.0
    trial, _ = make_trial(body, t, q)
    ang = joint_angles(trial, calibrate(trial, static_s=0.5))
    assert ang.q.shape == (t.size, 36)
    assert np.abs(ang.q - q).max() < 1e-9
    assert ang.zero_joints == NO_SENSOR
    assert np.all(ang.q[:, NO_SENSOR_DOFS] == 0.0)


def test_optional_sensors_give_cervical_and_wrists(body):
    t, q = known_motion(body, seed=3)
    trial, _ = make_trial(body, t, q, sensors=ALL_SENSORS)
    ang = joint_angles(trial, calibrate(trial))
    assert ang.zero_joints == ()
    assert np.abs(ang.q - q).max() < 1e-9


def test_noisy_sensors_rmse_below_half_degree_after_smoothing(body):
    t, q = known_motion(body, seed=5)
    trial, _ = make_trial(body, t, q, sensors=ALL_SENSORS, noise_deg=0.5, seed=9)
    ang = joint_angles(trial, calibrate(trial))
    smooth = savgol(ang.q, window=61, order=4, rate_hz=RATE)
    raw, sm = rmse_deg(ang.q, q), rmse_deg(smooth, q)
    assert raw.max() < 1.5  # ~0.5°·√2 per angle; leg DoFs average two sides
    assert sm.max() < 0.5, dict(zip(DOF_NAMES, np.round(sm, 3)))
    assert sm.max() < raw.max()


def test_wrap_around_plus_minus_180(body):
    t = np.arange(480) / RATE
    q = np.zeros((t.size, 36))
    i = DOF_NAMES.index("cervical_rot")
    q[:, i] = np.deg2rad(200.0) * np.clip((t - 1.0) / 2.0, 0, 1)  # turns through 180°
    # head sensor mounted so that its azimuth starts at 170° (transmitter z is down: -170° there)
    trial, _ = make_trial(body, t, q, sensors=ALL_SENSORS, mounting={"head": rot_z(np.deg2rad(-170.0))})
    az = np.rad2deg(trial.orientation_rad["head"][:, 0])
    assert np.abs(np.diff(az)).max() > 300  # the recorded azimuth wraps across ±180°
    ang = joint_angles(trial, calibrate(trial))
    assert np.abs(ang.q[:, i] - q[:, i]).max() < 1e-9
    assert np.rad2deg(ang.q[-1, i]) == pytest.approx(200.0)


def test_leg_mean_right_left(body):
    t, q = known_motion(body, seed=7)
    k = DOF_NAMES.index("knee_flex")
    right, left = q.copy(), q.copy()
    right[:, k] *= 1.1
    left[:, k] *= 0.9
    trial, _ = make_trial(body, t, q, sides={"r": right, "l": left})
    cal = calibrate(trial)
    mean = joint_angles(trial, cal, leg="mean")
    assert np.abs(mean.q[:, k] - q[:, k]).max() < 1e-9
    assert np.abs(joint_angles(trial, cal, leg="right").q[:, k] - right[:, k]).max() < 1e-9
    assert np.abs(joint_angles(trial, cal, leg="left").q[:, k] - left[:, k]).max() < 1e-9
    # the hip closes each side's chain to the shared pelvis; with 3-D leg rotations the mean of the
    # two sides' hip angles equals the one-leg hip to second order in the side difference
    assert np.abs(mean.q[:, :9] - q[:, :9]).max() < 1e-3
    with pytest.raises(ParameterError, match="leg"):
        joint_angles(trial, cal, leg="both")


def test_ankle_is_the_shank_relative_to_the_ground(body):
    t = np.arange(240) / RATE
    q = np.zeros((t.size, 36))
    q[:, DOF_NAMES.index("ankle_flex")] = np.deg2rad(10) * np.clip(t - 1.0, 0, 1)
    trial, _ = make_trial(body, t, q)
    ang = joint_angles(trial, calibrate(trial))
    assert ang.q[-1, 0] == pytest.approx(q[-1, 0], abs=1e-12) and ang.q[-1, 0] > 0


def test_mean_rotation_is_the_projected_mean():
    rng = np.random.default_rng(0)
    R0 = Rotation.random(random_state=rng).as_matrix()
    noise = Rotation.from_rotvec(rng.normal(0, 0.02, (200, 3))).as_matrix()
    R = R0 @ noise
    M = mean_rotation(R)
    assert np.allclose(M @ M.T, np.eye(3)) and np.linalg.det(M) == pytest.approx(1.0)
    assert np.rad2deg(Rotation.from_matrix(M.T @ R0).magnitude()) < 0.5
    assert np.allclose(mean_rotation(R0[None]), R0)
    with pytest.raises(InputShapeError):
        mean_rotation(np.eye(3))


def test_static_window_and_errors(body):
    t, q = known_motion(body)
    assert static_window(t, static_s=0.5) == slice(0, 60)
    with pytest.raises(ParameterError, match=r"x\.txt: static_s=0\.005"):
        static_window(t, static_s=0.005, source="x.txt")
    trial, _ = make_trial(body, t, q)
    cal = calibrate(trial, whole=True)
    assert cal.n_samples == t.size
    partial = Calibration({k: v for k, v in cal.mounting.items() if k != "t1"}, "static.txt", 10)
    with pytest.raises(ParameterError, match=r"\['t1'\].*static\.txt"):
        joint_angles(trial, partial)


def test_missing_segment_is_an_error():
    R = np.broadcast_to(np.eye(3), (5, 3, 3))
    with pytest.raises(ParameterError, match="knee"):
        joint_angles_from_segments({"pelvis": R, "r_shank": R, "l_shank": R})
