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
