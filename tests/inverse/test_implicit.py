import numpy as np
import pytest

from reachlab.errors import ParameterError
from reachlab.inverse.discrepancy import DiscrepancyModel
from reachlab.inverse.implicit import InnerProblem
from reachlab.inverse.reference import reference_from_simulation


@pytest.fixture(scope="module")
def at_w0(inner, true_reference, truth):
    """The inner solution at w = (0.6, 0.4), its D and ∂D/∂x against the truth at (0.7, 0.3)."""
    model = DiscrepancyModel(inner.body, inner.ctrl, true_reference)
    sol = inner.solve({"power": 0.6, "com": 0.4}, x0=truth[0].x)
    return sol, model, model(sol.x)


def test_polished_solution_is_a_tight_kkt_point(at_w0):
    sol = at_w0[0]
    assert sol.converged and sol.error_active
    assert sol.kkt_residual < 1e-6


def test_hypergradient_is_orthogonal_to_w(inner, at_w0):
    """f is homogeneous of degree 1 in w: x*(c w) = x*(w), so w · dD/dw = 0."""
    sol, _, (_, g) = at_w0
    hg = inner.hypergradient(sol, g)
    w = np.array([sol.weights[t] for t in inner.terms])
    assert abs(w @ hg) <= 1e-6 * np.abs(hg).max()


def _central_difference(inner, model, sol, v, h):
    d = []
    for sign in (1, -1):
        w = np.array([sol.weights[t] for t in inner.terms]) + sign * h * v
        d.append(model(inner.solve(dict(zip(inner.terms, w)), x0=sol.x).x, gradient=False)[0].value)
    return (d[0] - d[1]) / (2 * h)


@pytest.fixture(scope="module")
def interior(body):
    """Fixed active set: ranges widened by 3 rad, so only the error bound is active and x*(w) is smooth.

    Returns (inner problem, polished solution at w = (0.6, 0.4), D model against the truth at (0.7, 0.3)).
    """
    ip = InnerProblem(body, "middle", ("power", "com"), duration_s=0.575, range_margin_rad=3.0)
    truth = ip.solve({"power": 0.7, "com": 0.3})
    model = DiscrepancyModel(body, ip.ctrl, reference_from_simulation(ip.result(truth)))
    return ip, ip.solve({"power": 0.6, "com": 0.4}, x0=truth.x), model


def test_hypergradient_matches_central_differences_to_1e4(interior):
    """The acceptance check (issue 14) on a fixed-active-set problem: only the error bound is active
    (ranges widened), the polish is accepted (KKT residual ~1e-13) and dD/dw along power − com agrees
    with central differences of D(x*(w)) at h = 1e-4 to 1e-4 relative (measured 2e-6)."""
    ip, sol, model = interior
    assert sol.polished and sol.kkt_residual < 1e-10 and list(sol.row_ids) == [0]
    hg = ip.hypergradient(sol, model(sol.x)[1])
    v = np.array([1.0, -1.0])
    assert hg @ v == pytest.approx(_central_difference(ip, model, sol, v, 1e-4), rel=1e-4)
    w = np.array([0.6, 0.4])
    assert abs(w @ hg) <= 1e-9 * np.abs(hg).max()


def test_gauss_newton_sensitivity_is_close_to_the_exact_one(interior):
    """dx*/dw with the Gauss-Newton Hessian (the fit's cheap route) vs the exact one; both satisfy
    dx*/dw · w = 0 (homogeneity) and the linearised active constraints A dx = 0.  The Gauss-Newton one is
    crude (measured 57 % relative difference in norm: the power and COM terms are far from zero-residual),
    which is why the outer Gauss-Newton converges linearly (6-9 steps) rather than quadratically."""
    ip, sol, _ = interior
    exact, gn = ip.sensitivity(sol), ip.sensitivity(sol, hessian="gauss_newton")
    w = np.array([0.6, 0.4])
    for s in (exact, gn):
        assert np.abs(s @ w).max() <= 1e-8 * np.abs(s).max()
        assert np.abs(sol.active @ s).max() <= 1e-8 * np.abs(sol.active).max() * np.abs(s).max()
    assert np.linalg.norm(gn - exact) <= 0.75 * np.linalg.norm(exact)
    with pytest.raises(ParameterError, match="hessian"):
        ip.sensitivity(sol, hessian="bfgs")


def test_hypergradient_with_range_tangencies_is_approximate(inner, at_w0):
    """With joint-range tangencies active (the real problem) hypergradient and finite differences differ by
    2.7 % (measured; FD stable for h = 1e-6 … 1e-3 with inner solves tightened to KKT ~3e-9).  The implicit
    dx*/dw satisfies the linearised KKT equations on the active set to 1e-13 while the FD one misses them
    by the inner KKT residual over h, along directions where the reduced Hessian is ~1e-6 of its largest
    eigenvalue; larger steps cross active-set changes (see reachlab.inverse.implicit).  This bounds the
    difference; the 1e-4 acceptance is the fixed-active-set test above."""
    sol, model, (_, g) = at_w0
    v = np.array([1.0, -1.0])
    fd = _central_difference(inner, model, sol, v, 3e-4)
    assert inner.hypergradient(sol, g) @ v == pytest.approx(fd, rel=5e-2)


def test_weights_must_be_on_the_simplex_and_known(inner):
    with pytest.raises(ParameterError, match="simplex"):
        inner.solve({"power": 0.5, "com": 0.6})
    with pytest.raises(ParameterError, match="jerk"):
        inner.solve({"power": 0.5, "jerk": 0.5})


def test_implicit_sensitivity_solves_the_linearised_kkt_equations_on_the_real_active_set(inner, at_w0):
    """On the real problem (23 active rows) dx*/dw keeps the active rows at their bounds (A dx = 0) and makes
    the reduced stationarity Zᵀ(H dx + ∇f·v) vanish: the derivative of the active-set KKT point, exactly."""
    sol = at_w0[0]
    v = np.array([1.0, -1.0])
    dx = inner.sensitivity(sol) @ v
    A, H, g = sol.active, sol.hessian, sol.grads.T @ v
    assert A.shape[0] > 5 and np.abs(A @ dx).max() <= 1e-10 * np.abs(dx).max()
    Z = np.linalg.svd(A)[2][A.shape[0]:].T
    assert np.linalg.norm(Z.T @ (H @ dx + g)) <= 1e-9 * np.linalg.norm(Z.T @ g)


def test_flat_directions_tell_a_determined_mix_from_one_that_leaves_the_posture_free(inner, at_w0):
    """COM alone is met exactly (f ~ 0) by a manifold of postures: most reduced-Hessian directions are flat,
    so x*(w) is the start's, not the weights'.  The power/com mix has none (measured ratio ≥ 2e-8 vs 1e-16)."""
    assert inner.flat_directions(at_w0[0]) == 0
    com = inner.solve({"power": 0.0, "com": 1.0}, polish=False)
    assert com.converged and float(com.values @ [0.0, 1.0]) < 1e-12
    assert inner.flat_directions(com) > 30


def test_sensitivity_at_a_solution_that_is_not_unique_is_the_minimum_norm_one(inner):
    """The KKT matrix is singular at COM alone; dx*/dw is then the minimum-norm solution (no motion along the
    flat directions), finite and keeping the active rows, instead of a LinAlgError."""
    com = inner.solve({"power": 0.0, "com": 1.0}, polish=False)
    dx = inner.sensitivity(com, hessian="gauss_newton")
    assert np.all(np.isfinite(dx)) and np.abs(dx).max() > 0
    if com.active.shape[0]:
        assert np.abs(com.active @ dx).max() <= 1e-8 * np.abs(com.active).max() * np.abs(dx).max()


def test_solve_iteration_limit_and_no_fallback(inner, truth):
    """``max_iter`` bounds SLSQP's iterations of one solve; ``fallback=False`` keeps a warm start that ran
    out of iterations instead of retrying from the paper's start."""
    sol = inner.solve({"power": 0.3, "com": 0.7}, x0=truth[0].x, polish=False, max_iter=5, fallback=False)
    assert sol.iterations <= 5 and not sol.converged


def test_the_real_problem_is_degenerate_at_the_check_point(at_w0):
    """Why finite differences cannot check the hypergradient on the real ranges (reachlab.inverse.implicit):
    some active range rows are only weakly active — multipliers below 1e-3 of the largest range row's
    (measured four, 3e-6 … 1.6e-5 vs 2.1e-2) — so strict complementarity fails and x*(w) has kinks at this w."""
    sol = at_w0[0]
    lam = np.asarray(sol.multipliers)[np.asarray(sol.row_ids) != 0]
    assert lam.size > 5 and (lam > 0).all()
    assert np.count_nonzero(lam < 1e-3 * lam.max()) >= 2
