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
