"""reachlab.body.pinocchio_backend: the batch RNEA against the per-sample Pinocchio loop."""
import numpy as np
import pinocchio as pin

from reachlab.body import pinocchio_backend as backend


def _states(n, seed):
    rng = np.random.default_rng(seed)
    return tuple(rng.uniform(-1.0, 1.0, (n, 36)) for _ in range(3))


def test_rnea_batch_equals_per_sample_rnea(body):
    """Same numbers as the per-sample loop, for many samples, one sample and none."""
    data = backend.create_data(body.model)
    q, v, a = _states(40, 1)
    for sl in (slice(None), slice(7, 8), slice(0, 0)):
        got = backend.rnea_batch(body.model, q[sl], v[sl], a[sl])
        assert got.shape == (q[sl].shape[0], 36)
        np.testing.assert_array_equal(got, backend.rnea(body.model, data, q[sl], v[sl], a[sl]))


def test_rnea_batch_takes_non_contiguous_inputs(body):
    """Strided views (every other sample, a transposed copy) give the same torques."""
    q, v, a = _states(20, 2)
    data = backend.create_data(body.model)
    ref = backend.rnea(body.model, data, q[::2], v[::2], a[::2])
    np.testing.assert_array_equal(backend.rnea_batch(body.model, q[::2], v[::2], a[::2]), ref)
    qf = np.asfortranarray(q)
    np.testing.assert_array_equal(backend.rnea_batch(body.model, qf, v, a),
                                  backend.rnea(body.model, data, q, v, a))


def test_rnea_batch_follows_a_changed_model(body):
    """The cached pool is rebuilt when the model changes (gravity here), and each model gets its own."""
    model = body.model.copy()
    q, v, a = _states(5, 3)
    before = backend.rnea_batch(model, q, v, a)
    model.gravity = pin.Motion(np.array([0.0, 0.0, -1.62, 0.0, 0.0, 0.0]))  # the Moon
    after = backend.rnea_batch(model, q, v, a)
    np.testing.assert_array_equal(after, backend.rnea(model, model.createData(), q, v, a))
    assert np.abs(after - before).max() > 1.0
    np.testing.assert_array_equal(backend.rnea_batch(body.model, q, v, a), before)



def test_rnea_derivatives_against_finite_differences_and_crba(body):
    """τ equals RNEA; ∂τ/∂q and ∂τ/∂v equal central differences of RNEA; ∂τ/∂a is the full (symmetric)
    mass matrix of CRBA — at every node of a batch."""
    model, data = body.model, backend.create_data(body.model)
    q, v, a = _states(4, 4)
    tau, dq, dv, da = backend.rnea_derivatives(model, data, q, v, a)
    np.testing.assert_allclose(tau, backend.rnea(model, data, q, v, a), rtol=0, atol=1e-10)
    h = 1e-6
    for t in range(q.shape[0]):
        mass = pin.crba(model, data, q[t])
        mass = np.triu(mass) + np.triu(mass, 1).T
        np.testing.assert_allclose(da[t], mass, rtol=0, atol=1e-12)
        for k in range(0, 36, 5):
            e = np.zeros(36)
            e[k] = h
            fd_q = (pin.rnea(model, data, q[t] + e, v[t], a[t]) - pin.rnea(model, data, q[t] - e, v[t], a[t])) / (2 * h)
            fd_v = (pin.rnea(model, data, q[t], v[t] + e, a[t]) - pin.rnea(model, data, q[t], v[t] - e, a[t])) / (2 * h)
            np.testing.assert_allclose(dq[t][:, k], fd_q, rtol=0, atol=1e-6 * max(1.0, np.abs(fd_q).max()))
            np.testing.assert_allclose(dv[t][:, k], fd_v, rtol=0, atol=1e-6 * max(1.0, np.abs(fd_v).max()))
