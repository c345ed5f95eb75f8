"""reachlab.body.forward_kinematics: the vectorised forward kinematics against Pinocchio's."""
import numpy as np

from reachlab.body import forward_kinematics as forward
from reachlab.body import pinocchio_backend as backend


def test_vectorised_fk_equals_pinocchio(body):
    rng = np.random.default_rng(4)
    q = rng.uniform(-1.5, 1.5, (9, 36))
    data = backend.create_data(body.model)
    ids = [body.frame_ids[n] for n in body.landmark_names]
    ref = backend.frame_positions(body.model, data, body.to_tree(q), ids)
    np.testing.assert_allclose(forward.landmark_positions(body, q), ref, atol=1e-12)


def _pinocchio_segment_poses(body, q):
    """Per sample and segment, Pinocchio's world placement of the segment's body frame."""
    import pinocchio as pin
    data = backend.create_data(body.model)
    R = np.empty((q.shape[0], len(body.segments), 3, 3))
    p = np.empty((q.shape[0], len(body.segments), 3))
    for t, qt in enumerate(body.to_tree(q)):
        pin.framesForwardKinematics(body.model, data, qt)
        for j, spec in enumerate(body.segments):
            M = data.oMf[body.frame_ids[spec.name]]
            R[t, j], p[t, j] = M.rotation, M.translation
    return R, p


def test_segment_poses_equal_pinocchio(body):
    """Every segment's world rotation and origin, for many samples and for one (T = 1)."""
    rng = np.random.default_rng(5)
    q = rng.uniform(-1.5, 1.5, (11, 36))
    R_ref, p_ref = _pinocchio_segment_poses(body, q)
    for qs, sl in ((q, slice(None)), (q[3:4], slice(3, 4))):
        poses = forward.segment_poses(body, qs)
        for j in range(len(body.segments)):
            assert poses.R[j].shape == (qs.shape[0], 3, 3) and poses.p[j].shape == (qs.shape[0], 3)
            np.testing.assert_allclose(poses.R[j], R_ref[sl, j], atol=1e-13)
            np.testing.assert_allclose(poses.p[j], p_ref[sl, j], atol=1e-13)


def test_segment_coms_follow_pinocchio_placements(body):
    """Each segment's COM is its Pinocchio body frame's placement applied to the segment's local COM."""
    rng = np.random.default_rng(6)
    q = rng.uniform(-1.5, 1.5, (7, 36))
    R_ref, p_ref = _pinocchio_segment_poses(body, q)
    local = np.array([s.com_m for s in body.segments])
    expected = np.einsum("tjab,jb->tja", R_ref, local) + p_ref
    np.testing.assert_allclose(forward.segment_coms(body, q), expected, atol=1e-13)
