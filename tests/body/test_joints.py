import numpy as np
import pytest

from reachlab.body import joints


def test_dof_names_order():
    names = joints.DOF_NAMES
    assert len(names) == 36 and len(set(names)) == 36
    assert names[:3] == ("ankle_flex", "ankle_abd", "ankle_rot")
    assert names[18:21] == ("r_shoulder_flex", "r_shoulder_abd", "r_shoulder_rot")


def test_table1_in_si():
    t = joints.joint_table().set_index("dof")
    # knee flexion 141.2° upper, hip flexion to -121.3° (Table 1, printed)
    assert t.loc["knee_flex", "upper_rad"] == pytest.approx(np.deg2rad(141.2))
    assert t.loc["hip_flex", "lower_rad"] == pytest.approx(np.deg2rad(-121.3))
    # ankle flexion K = 1/6 N·m/deg = 9.549 N·m/rad; shoulder B = 0.014 N·m·s/deg
    assert t.loc["ankle_flex", "stiffness_Nm_per_rad"] == pytest.approx(180 / np.pi / 6, rel=1e-9)
    assert t.loc["r_shoulder_abd", "damping_Nms_per_rad"] == pytest.approx(0.014 * 180 / np.pi)
    # blanks are zero
    assert t.loc["knee_abd", "stiffness_Nm_per_rad"] == 0.0


def test_limits_signs_follow_convention():
    lo, hi = joints.limits_rad()
    i = joints.dof_index
    assert hi[i("l_shoulder_abd")] > 3.0 and lo[i("r_shoulder_abd")] < -3.0   # L +, R −
    assert lo[i("r_shoulder_flex")] < -2.8                                     # flexion negative
    assert np.all(lo < hi)


def test_left_right_mirror_consistent():
    lo, hi = joints.limits_rad()
    i = joints.dof_index
    for j in ("shoulder", "elbow", "wrist"):
        for ax, mirrored in (("flex", False), ("abd", True), ("rot", True)):
            r, l = i(f"r_{j}_{ax}"), i(f"l_{j}_{ax}")
            if mirrored:
                assert lo[l] == pytest.approx(-hi[r]) and hi[l] == pytest.approx(-lo[r])
            else:
                assert lo[l] == pytest.approx(lo[r]) and hi[l] == pytest.approx(hi[r])


def test_unknown_dof_name():
    with pytest.raises(ValueError, match="DoF name"):
        joints.dof_index("tail_wag")


def test_inside_limits_moves_a_posture_to_the_nearest_one_in_range():
    import numpy as np

    from reachlab.body.joints import inside_limits, limits_rad

    lower, upper = limits_rad()
    q = np.where(np.arange(36) % 2, upper + 1e-3, lower - 1e-3)
    np.testing.assert_array_equal(inside_limits(q), np.where(np.arange(36) % 2, upper, lower))
    inner = inside_limits(q, margin_rad=1e-6)
    wide = upper - lower > 2e-6
    assert np.all(inner[wide] >= lower[wide] + 1e-6 - 1e-15) and np.all(inner[wide] <= upper[wide] - 1e-6 + 1e-15)
    assert np.all((inner[~wide] >= lower[~wide]) & (inner[~wide] <= upper[~wide]))
    mid = 0.5 * (lower + upper)
    np.testing.assert_array_equal(inside_limits(mid, margin_rad=1e-6), mid)
