import numpy as np
import pytest

import reachlab as rl
from reachlab.body.forward_kinematics import landmark_positions
from reachlab.body.targets import target_posture


def test_targets_are_hand_in_protocol_posture(body):
    for t, trunk in (("high", 15), ("middle", 30), ("low", 60)):
        q = target_posture(body, t)
        assert q[body.dof_names.index("hip_flex")] == pytest.approx(-np.deg2rad(trunk))
        hand = landmark_positions(body, q[None], ["r_fingertip"])[0, 0]
        pos = rl.target_position(body, t, plane="protocol")
        np.testing.assert_allclose(pos, hand)
        np.testing.assert_array_equal(rl.target_position(body, t), pos)  # protocol is the default
        mid = rl.target_position(body, t, plane="midsagittal")
        assert mid[1] == 0.0 and mid[0] == pytest.approx(hand[0]) and mid[2] == pytest.approx(hand[2])


def test_target_geometry(body):
    hi, mid, lo = (rl.target_position(body, t) for t in rl.TARGETS)
    assert hi[2] > mid[2] > lo[2]
    # hand of the 90°-flexed arm with a 15° forward trunk: well in front of the body
    assert 0.6 < hi[0] < 1.0
    # the protocol posture puts the target in front of the right shoulder (paper: y ≈ −0.22 m)
    assert -0.26 < rl.target_position(body, "high", plane="protocol")[1] < -0.18


def test_durations():
    assert [rl.movement_duration_s(t) for t in rl.TARGETS] == [0.56, 0.575, 0.68]


@pytest.mark.parametrize("bad", ["top", "", None])
def test_unknown_target(body, bad):
    with pytest.raises(rl.ReachlabError, match="target: expected one of"):
        rl.target_position(body, bad)


def test_unknown_plane(body):
    with pytest.raises(rl.ReachlabError, match="plane"):
        rl.target_position(body, "high", plane="coronal")
