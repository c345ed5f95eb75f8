import numpy as np
import pytest

from reachlab.simulation.constraints import RangeProjector
from reachlab.simulation.controller import PolynomialController
from reachlab.simulation.quadrature import uniform

DURATION = 0.575


def _setup(body, order, seed=0):
    rng = np.random.default_rng(seed)
    lo, hi = body.lower, body.upper
    q0 = lo + rng.uniform(0.3, 0.7, lo.size) * (hi - lo)
    ctrl = PolynomialController(DURATION, q0, order)
    return ctrl, RangeProjector(ctrl, lo, hi, uniform(DURATION).t), rng


def _feasible_x(body, ctrl, rng):
    """θ_f strictly inside the ranges and small nonzero d_j (Σ|d_j| ≤ 0.15 of the range)."""
    span = body.upper - body.lower
    X = np.empty((ctrl.n_basis, 36))
    X[0] = body.lower + rng.uniform(0.25, 0.75, 36) * span
    X[1:] = 0.05 * span * rng.uniform(-1, 1, (ctrl.n_basis - 1, 36))
    return X.ravel()


@pytest.mark.parametrize("order", [6, 7, 8])
def test_feasible_point_is_returned_bit_for_bit(body, order):
    ctrl, proj, rng = _setup(body, order)
    for _ in range(3):
        x = _feasible_x(body, ctrl, rng)
        assert proj.violation(x) == 0.0
        out = proj.project(x)
        np.testing.assert_array_equal(out, x)
        assert out is not x
        assert np.all(out[36:72] != 0)  # nonzero d6 survives (min Power runs have ‖p6‖ > 0)


@pytest.mark.parametrize("order", [6, 8])
def test_infeasible_point_is_projected_feasible_and_idempotent(body, order):
    ctrl, proj, rng = _setup(body, order, seed=1)
    span = body.upper - body.lower
    X = np.empty((ctrl.n_basis, 36))
    X[0] = body.lower + rng.uniform(-0.5, 1.5, 36) * span     # some θ_f out of range
    X[1:] = span * rng.normal(size=(ctrl.n_basis - 1, 36))     # large excursions
    x = X.ravel()
    assert proj.violation(x) > 1e-3
    once = proj.project(x)
    assert proj.violation(once) <= 1e-12
    np.testing.assert_array_equal(proj.project(once), once)
    P = once.reshape(ctrl.n_basis, 36)
    np.testing.assert_array_equal(P[0], np.clip(X[0], body.lower, body.upper))
    # each DoF's higher coefficients are a common multiple α ∈ [0, 1] of the originals
    alpha = P[1] / X[1]
    assert np.all((alpha >= 0) & (alpha <= 1))
    np.testing.assert_allclose(P[1:], alpha * X[1:], rtol=1e-15, atol=0)


def test_projection_uses_the_largest_feasible_scale(body):
    """Only the offending DoF is scaled, by the α that puts its extreme sample on the bound.

    Swapped lower/upper bounds (or a smallest-α rule) would zero d6 here.
    """
    ctrl, proj, rng = _setup(body, 6, seed=2)
    x = _feasible_x(body, ctrl, rng)
    X = x.reshape(2, 36).copy()
    k = 3  # a DoF with a wide range
    q = ctrl.trajectory(X.ravel(), uniform(DURATION).t)
    room = body.upper[k] - q[:, k].max()
    X[1, k] += np.sign(X[1, k]) * 4.0 * (body.upper[k] - body.lower[k])
    out = proj.project(X.ravel()).reshape(2, 36)
    np.testing.assert_array_equal(np.delete(out, k, axis=1), np.delete(X, k, axis=1))
    assert room > 0 and 0 < out[1, k] / X[1, k] < 1
    q = ctrl.trajectory(out.ravel(), uniform(DURATION).t)[:, k]
    assert max(q.max() - body.upper[k], body.lower[k] - q.min()) == pytest.approx(0.0, abs=1e-12)
    assert proj.violation(out.ravel()) <= 1e-12


def test_final_posture_is_enforced_exactly(body):
    """θ(t_f) = θ_f exactly, so the clipped θ_f is the final posture."""
    ctrl, proj, rng = _setup(body, 7, seed=3)
    x = _feasible_x(body, ctrl, rng)
    X = x.reshape(ctrl.n_basis, 36)
    X[0, :5] = body.upper[:5] + 0.2
    out = proj.project(X.ravel())
    np.testing.assert_array_equal(ctrl.trajectory(out, [DURATION])[0], np.minimum(X[0], body.upper))


def test_initial_posture_outside_range_widens_it(body):
    q0 = np.clip(np.zeros(36), body.lower, body.upper)
    q0[4] = body.upper[4] + 0.1
    ctrl = PolynomialController(DURATION, q0)
    proj = RangeProjector(ctrl, body.lower, body.upper, uniform(DURATION).t)
    np.testing.assert_array_equal(proj.widened, [4])
    assert proj.upper[4] == q0[4]
    x0 = ctrl.initial_params()
    np.testing.assert_array_equal(proj.project(x0), x0)
    lo, hi = proj.bounds
    np.testing.assert_array_equal(lo[:36], proj.lower)
    assert np.all(np.isinf(lo[36:])) and np.all(np.isinf(hi[36:]))
