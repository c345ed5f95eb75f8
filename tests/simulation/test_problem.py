"""Analytic Jacobians (chained through Pinocchio's derivatives) against finite differences."""
import numpy as np
import pytest

import reachlab as rl
from reachlab.simulation.controller import PolynomialController
from reachlab.simulation.costs import REGISTRY
from reachlab.simulation.evaluate import Evaluation
from reachlab.simulation.problem import Problem, normal_equations, residual
from reachlab.simulation.quadrature import gauss_legendre


def _problem(body, terms, order=6):
    ctrl = PolynomialController(0.575, np.zeros(36), order)
    return Problem.create(body, ctrl, rl.target_position(body, "middle"), terms, [1e-2] * len(terms),
                          gauss_legendre(0.575, 20))


def _fd_jacobian(pb, x, h):
    cols = []
    for i in range(x.size):
        step = h * max(1.0, abs(x[i]))
        xp, xm = x.copy(), x.copy()
        xp[i] += step
        xm[i] -= step
        rp = residual(pb, xp, jacobian=False)[0]
        rm = residual(pb, xm, jacobian=False)[0]
        cols.append((rp - rm) / (2 * step))
    return np.stack(cols, axis=1)


@pytest.mark.parametrize("name", sorted(REGISTRY))
def test_analytic_jacobian_matches_finite_differences(body, name):
    pb = _problem(body, [REGISTRY[name]()])
    x = np.random.default_rng(len(name)).normal(scale=0.2, size=pb.controller.n_params)
    r, J = residual(pb, x)
    Jn = _fd_jacobian(pb, x, 1e-4 if name == "jerk" else 1e-6)
    rel = np.abs(J - Jn).max() / np.abs(Jn).max()
    assert rel < 1e-5, rel


def test_normal_equations_equal_explicit_products(body):
    pb = _problem(body, [REGISTRY["power"](), REGISTRY["com"]()])
    x = np.random.default_rng(3).normal(scale=0.2, size=pb.controller.n_params)
    r, J = residual(pb, x)
    C, g, A = normal_equations(pb, x)
    assert C == pytest.approx(r @ r, rel=1e-12)
    np.testing.assert_allclose(g, J.T @ r, rtol=1e-10, atol=1e-12 * np.abs(g).max())
    np.testing.assert_allclose(A, J.T @ J, rtol=1e-10, atol=1e-12 * np.abs(A).max())


def test_paper_cost_is_product_form(body):
    """‖r‖² = e·e (1 + Σ λ J) (Eq. 2)."""
    pb = _problem(body, [REGISTRY["power"](), REGISTRY["com"]()])
    x = np.random.default_rng(4).normal(scale=0.2, size=pb.controller.n_params)
    r, _ = residual(pb, x, jacobian=False)
    ev = Evaluation(pb, x, pb.grid, jacobian=False)
    ev_f = Evaluation(pb, x, pb.final_grid, jacobian=False)
    e = ev_f.hand[0] - pb.target
    j_power = pb.grid.w @ np.sum((ev.tau * ev.qd) ** 2, axis=1)
    j_com = np.sum((ev_f.com[0] - pb.com0)[:2] ** 2)
    assert r @ r == pytest.approx(e @ e * (1 + 1e-2 * j_power + 1e-2 * j_com), rel=1e-12)


def test_evaluation_torques_equal_inverse_dynamics(body):
    """The optimiser's torques are the experimental pipeline's: rl.inverse_dynamics."""
    pb = _problem(body, [REGISTRY["power"]()], order=7)
    x = np.random.default_rng(5).normal(scale=0.3, size=pb.controller.n_params)
    ev = Evaluation(pb, x, pb.grid)
    ref = rl.inverse_dynamics(body, ev.q, ev.qd, ev.qdd)
    np.testing.assert_allclose(ev.tau, ref.tau, atol=1e-9)
    np.testing.assert_allclose(ev.com, ref.com, atol=1e-12)
    np.testing.assert_allclose(ev.hand, ref.hand, atol=1e-12)
    plain = Evaluation(pb, x, pb.grid, jacobian=False)
    np.testing.assert_allclose(plain.tau, ref.tau, atol=1e-9)


def _projector(body, duration_s=0.575, q0=None, lower_shift_rad=0.0):
    from reachlab.simulation.constraints import RangeProjector
    from reachlab.simulation.quadrature import uniform
    ctrl = PolynomialController(duration_s, np.zeros(36) if q0 is None else q0, 6)
    return RangeProjector(ctrl, body.lower + lower_shift_rad, body.upper, uniform(duration_s, 1e-3).t)


def test_range_rows_equal_the_kronecker_construction_and_are_shared_read_only(body):
    """The cached rows are kron(basis, I) with the ranges minus the θ₀ blend, whatever the cache holds."""
    from reachlab.simulation.problem import range_rows
    proj = _projector(body)
    rows = range_rows(proj)
    basis, ctrl = proj.basis, proj.ctrl
    offset = ctrl.from_basis(np.zeros(ctrl.n_params), basis).ravel()
    np.testing.assert_array_equal(rows.G, np.kron(basis, np.eye(36)))
    np.testing.assert_array_equal(rows.sparse.toarray(), rows.G)
    np.testing.assert_array_equal(rows.row_nnz, np.count_nonzero(rows.G, axis=1))
    np.testing.assert_array_equal(rows.lower, np.tile(proj.lower, basis.shape[0]) - offset)
    np.testing.assert_array_equal(rows.upper, np.tile(proj.upper, basis.shape[0]) - offset)
    assert range_rows(_projector(body)) is rows          # an equal projector: the same rows
    with pytest.raises(ValueError):
        rows.G[0, 0] = 1.0                                 # shared: nobody may change them


def test_range_rows_cache_tells_ranges_postures_and_durations_apart(body):
    from reachlab.simulation.problem import range_rows
    base = _projector(body)
    narrow = _projector(body, lower_shift_rad=0.01)
    bent = _projector(body, q0=0.25 * (body.lower + body.upper))   # inside every range: the same bounds
    np.testing.assert_array_equal(bent.lower, base.lower)
    longer = _projector(body, duration_s=0.6)
    rows = [range_rows(p) for p in (base, narrow, bent, longer)]
    assert not np.array_equal(rows[0].lower, rows[1].lower)
    np.testing.assert_array_equal(rows[0].upper, rows[1].upper)
    assert not np.array_equal(rows[0].lower, rows[2].lower)
    assert rows[3].G.shape[0] > rows[0].G.shape[0]


def test_repeated_evaluation_at_a_point_is_that_points(body):
    """The per-problem memo of evaluations with Jacobians returns each x's own numbers."""
    from reachlab.simulation.problem import pieces
    pb = _problem(body, [REGISTRY["power"](), REGISTRY["com"]()])
    rng = np.random.default_rng(7)
    xs = [rng.normal(scale=0.2, size=pb.controller.n_params) for _ in range(3)]
    first = [normal_equations(pb, x) for x in xs]
    again = [normal_equations(pb, x) for x in xs[::-1]][::-1]
    for a, b, x in zip(first, again, xs):
        fresh = normal_equations(_problem(body, [REGISTRY["power"](), REGISTRY["com"]()]), x)
        for u, v, w in zip(a, b, fresh):
            np.testing.assert_array_equal(u, w)
            np.testing.assert_array_equal(v, w)
    assert pieces(pb, xs[0], None, True)[0] is not pieces(pb, xs[1], None, True)[0]


def test_known_values_replace_computed_ones_in_the_reported_terms(body):
    """evaluate_terms(known=…) uses the given τ (the 1 ms trajectory's), not its own: doubling τ quadruples J_power."""
    from reachlab.errors import ParameterError
    from reachlab.simulation.problem import evaluate_terms
    pb = _problem(body, [REGISTRY["power"]()])
    x = np.random.default_rng(8).normal(scale=0.2, size=pb.controller.n_params)
    ev = Evaluation(pb, x, pb.grid, jacobian=False)
    plain = evaluate_terms(pb, x)["power"]
    same = evaluate_terms(pb, x, known={"tau": ev.tau, "qd": ev.qd})["power"]
    doubled = evaluate_terms(pb, x, known={"tau": 2.0 * ev.tau})["power"]
    assert same == plain
    assert doubled == pytest.approx(4.0 * plain, rel=1e-12)
    with pytest.raises(ParameterError, match="known"):
        Evaluation(pb, x, pb.grid, jacobian=True, known={"tau": ev.tau})
    with pytest.raises(ParameterError, match="known"):
        Evaluation(pb, x, pb.grid, jacobian=False, known={"d_tau": ev.tau})
