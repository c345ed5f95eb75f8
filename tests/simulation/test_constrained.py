"""The constrained formulation: min Σλ₀J s.t. ‖e_f‖ ≤ 2 mm and the joint ranges at every 1 ms sample.

Solver-level tests on small problems with known optima; then the reaching problems (KKT point,
constraints, an independent solver).
"""
import numpy as np
import pytest
from scipy.optimize import Bounds, minimize

from reachlab.body.targets import movement_duration_s, target_position
from reachlab.errors import ParameterError
from reachlab.simulation.constrained import STOP_REASONS, ConstrainedOptions, solve_constrained
from reachlab.simulation.constraints import RangeProjector
from reachlab.simulation.controller import PolynomialController
from reachlab.simulation.costs import PAPER_LAMBDA0
from reachlab.simulation.kkt import LinearRows, kkt_residual
from reachlab.simulation.costspec import CostSpec
from reachlab.simulation.problem import Problem, constrained_callables, evaluate_terms, range_rows
from reachlab.simulation.quadrature import gauss_legendre, uniform

TOL = 0.002


# --- a small analytic problem -----------------------------------------------------------------
# min ‖x − a‖²  s.t.  ‖x[:3]‖ ≤ 1,  x₄ ≤ 0.5,  x₅ ≥ −1,  x₄ + x₆ ≤ 1.
# Optimum x* = (1, 0, 0, 0.5, −1, 0.5); with ∇f* = 2(x* − a) = (−4, 0, 0, −3, 6, −1) the KKT
# multipliers are μ_e = 4 (on ∇‖e‖), 2 (x₄ ≤ 0.5), 6 (x₅ ≥ −1, a lower bound) and 1 (the row).
A_POINT = np.array([3.0, 0.0, 0.0, 2.0, -4.0, 1.0])
X_STAR = np.array([1.0, 0.0, 0.0, 0.5, -1.0, 0.5])
B = np.eye(6)[:3]
G = np.array([[0, 0, 0, 1.0, 0, 0], [0, 0, 0, 0, 1.0, 0], [0, 0, 0, 1.0, 0, 1.0]])
LINEAR = (G, [-np.inf, -1.0, -np.inf], [0.5, np.inf, 1.0])


def quadratic(a=A_POINT):
    return lambda x: (float((x - a) @ (x - a)), 2.0 * (x - a))


def ball_error(x):
    return B @ x, B


def test_analytic_optimum_kkt_and_multipliers():
    res = solve_constrained(quadratic(), ball_error, LINEAR, np.zeros(6), options=ConstrainedOptions(error_tol_m=1.0))
    assert res.stop_reason == "kkt_tolerance" and res.converged
    np.testing.assert_allclose(res.x, X_STAR, atol=1e-7)
    assert res.weighted_cost == pytest.approx(4 + 2.25 + 9 + 0.25, abs=1e-6)
    assert res.kkt_residual <= 1e-6
    assert res.error_bound_active and res.final_error_m == pytest.approx(1.0, abs=1e-9)
    assert res.multipliers["error"] == pytest.approx(4.0, rel=1e-5)
    np.testing.assert_allclose(res.multipliers["linear"], [2.0, -6.0, 1.0], rtol=1e-5)


def test_kkt_residual_is_zero_at_the_optimum_and_not_elsewhere():
    rows = LinearRows.create(LINEAR, 6)
    r, mult = kkt_residual(2 * (X_STAR - A_POINT), B @ X_STAR, B, rows, X_STAR, error_tol=1.0)
    assert r < 1e-12
    assert mult["error"] == pytest.approx(4.0) and mult["linear"] == pytest.approx([2.0, -6.0, 1.0])
    x = X_STAR + np.array([0, 0, 0, 0, 0, -0.1])  # the row no longer active: its pull is missing
    r, _ = kkt_residual(2 * (x - A_POINT), B @ x, B, rows, x, error_tol=1.0)
    assert r > 0.1


def test_interior_optimum_leaves_constraints_inactive():
    a = np.array([0.1, 0.2, 0.0, 0.0, 0.0, 0.0])
    res = solve_constrained(quadratic(a), ball_error, LINEAR, np.zeros(6), options=ConstrainedOptions(error_tol_m=1.0))
    assert res.stop_reason == "kkt_tolerance"
    np.testing.assert_allclose(res.x, a, atol=1e-7)
    assert not res.error_bound_active and res.multipliers["error"] == 0.0


def test_infeasible_error_bound():
    """The ball ‖x[:3] − (5, 0, 0)‖ ≤ 1 lies beyond the bound x₁ ≤ 1."""
    lin = (np.eye(6)[:1], [-np.inf], [1.0])
    res = solve_constrained(quadratic(), lambda x: (B @ x - [5.0, 0, 0], B), lin, np.zeros(6),
                            options=ConstrainedOptions(error_tol_m=1.0))
    assert res.stop_reason == "infeasible" and not res.converged
    assert res.final_error_m == pytest.approx(4.0, abs=1e-6)


def test_infeasible_linear_rows():
    lin = (np.array([[1.0, 1, 0, 0, 0, 0], [1.0, 1, 0, 0, 0, 0]]), [3.0, -np.inf], [np.inf, 1.0])
    res = solve_constrained(quadratic(), ball_error, lin, np.zeros(6), options=ConstrainedOptions(error_tol_m=10.0))
    assert res.stop_reason == "infeasible"
    assert res.max_violation > 0.5


def test_iteration_limit():
    res = solve_constrained(quadratic(), ball_error, LINEAR, np.full(6, 5.0),
                            options=ConstrainedOptions(error_tol_m=1.0, max_iter=1))
    assert res.stop_reason == "iteration_limit" and res.iterations == 1


@pytest.mark.parametrize("x0", [np.full(6, 0.1), np.array([4.0, 3, 0, 0, 0, 0])])
def test_empty_objective_returns_a_feasible_point(x0):
    """f ≡ 0 (min Error has no physiological term): x0 itself if feasible, else a feasible point."""
    zero = lambda x: (0.0, np.zeros(6))  # noqa: E731
    res = solve_constrained(zero, ball_error, LINEAR, x0, options=ConstrainedOptions(error_tol_m=1.0))
    assert res.stop_reason == "kkt_tolerance" and res.kkt_residual == 0.0
    assert res.final_error_m <= 1.0 + 1e-9 and res.max_violation <= 1e-10
    if np.linalg.norm(x0[:3]) <= 1.0:
        np.testing.assert_array_equal(res.x, x0)


def test_sampled_rows_as_envelopes_equal_all_rows():
    """n_series (one envelope per sampled function) gives the optimum of the full row set."""
    phi = np.linspace(0.0, np.pi / 2, 200)
    G2 = np.zeros((400, 6))
    G2[0::2, 0], G2[0::2, 1] = np.cos(phi), np.sin(phi)     # series 0: a polygon ≈ unit circle
    G2[1::2, 3], G2[1::2, 4] = 1.0, phi                      # series 1: x₄ + φ x₅ ≥ −1
    lo, hi = np.tile([-np.inf, -1.0], 200), np.tile([1.0, np.inf], 200)
    a = np.array([2.0, 2.0, 0.0, -3.0, -1.0, 0.0])
    err = lambda x: (np.zeros(3), np.zeros((3, 6)))          # noqa: E731  (no error bound)
    opts = ConstrainedOptions(error_tol_m=1.0)
    env = solve_constrained(quadratic(a), err, LinearRows(G2, lo, hi, n_series=2), np.zeros(6), options=opts)
    full = solve_constrained(quadratic(a), err, (G2, lo, hi), np.zeros(6), options=opts)
    assert env.stop_reason == full.stop_reason == "kkt_tolerance"
    np.testing.assert_allclose(env.x, full.x, atol=1e-8)
    assert env.max_violation <= 1e-10 and np.linalg.norm(env.x[:2]) == pytest.approx(1.0, abs=1e-4)


def test_bad_input_raises_parameter_error():
    with pytest.raises(ParameterError, match="error_tol_m"):
        ConstrainedOptions(error_tol_m=0.0)
    with pytest.raises(ParameterError, match="max_iter"):
        ConstrainedOptions(max_iter=0)
    with pytest.raises(ParameterError, match="method"):
        ConstrainedOptions(method="newton")
    with pytest.raises(ParameterError, match="linear"):
        solve_constrained(quadratic(), ball_error, (np.ones((2, 5)), 0, 1), np.zeros(6))
    with pytest.raises(ParameterError, match="lower ≤ upper"):
        solve_constrained(quadratic(), ball_error, (np.ones((1, 6)), 2.0, 1.0), np.zeros(6))
    with pytest.raises(ParameterError, match="n_series"):
        LinearRows.create(LinearRows(np.ones((3, 6)), np.zeros(3), np.ones(3), n_series=2), 6)
    with pytest.raises(ParameterError, match="x0"):
        solve_constrained(quadratic(), ball_error, LINEAR, np.full(6, np.nan))
    assert set(STOP_REASONS) == {"kkt_tolerance", "iteration_limit", "stalled", "infeasible"}


# --- the reaching problems --------------------------------------------------------------------
CASES = [(t, c) for t in ("high", "middle", "low") for c in ("power", "com", "power+com")]


def reaching_problem(body, target, cost):
    """The paper's problem as simulate builds it: order 6, 30 Gauss nodes, λ₀ presets, 1 ms ranges."""
    duration = movement_duration_s(target)
    ctrl = PolynomialController(duration, np.zeros(36), 6)
    terms = CostSpec.parse(cost).objects()
    lam = [PAPER_LAMBDA0[term.name][target] for term in terms]
    problem = Problem.create(body, ctrl, target_position(body, target), terms, lam, gauss_legendre(duration, 30))
    return problem, RangeProjector(ctrl, body.lower, body.upper, uniform(duration, 1e-3).t)


@pytest.fixture(scope="module")
def solved(body):
    """(problem, projector, result) per case, solved once from the paper's start."""
    cache = {}

    def get(target, cost):
        if (target, cost) not in cache:
            problem, projector = reaching_problem(body, target, cost)
            obj, err, lin = constrained_callables(problem, projector)
            res = solve_constrained(obj, err, lin, problem.controller.initial_params(),
                                    options=ConstrainedOptions(error_tol_m=TOL))
            cache[target, cost] = problem, projector, res
        return cache[target, cost]
    return get


def test_range_rows_are_the_trajectory_on_the_1ms_grid(body):
    problem, projector = reaching_problem(body, "middle", "power")
    rows = range_rows(projector)
    x = np.random.default_rng(0).normal(scale=0.3, size=problem.controller.n_params)
    theta = problem.controller.trajectory(x, uniform(problem.controller.duration_s, 1e-3).t)
    offset = problem.controller.from_basis(np.zeros(x.size), projector.basis).ravel()
    np.testing.assert_allclose(rows.G @ x + offset, theta.ravel(), atol=1e-12)
    assert rows.n_series == 36
    assert rows.violation(x) == pytest.approx(projector.violation(x), abs=1e-12)


def test_callables_value_gradient_and_gauss_newton(body):
    problem, projector = reaching_problem(body, "low", "power+com")
    obj, err, _ = constrained_callables(problem, projector)
    x = problem.controller.initial_params() + np.random.default_rng(1).normal(scale=0.05, size=72)
    f, g = obj(x)
    assert f == pytest.approx(sum(lam * J for lam, J in zip(problem.lambda0, evaluate_terms(problem, x).values())),
                              rel=1e-12)
    assert obj.value(x + 1e-3) == pytest.approx(obj(x + 1e-3)[0], rel=1e-13)
    d = np.random.default_rng(2).normal(size=72)
    h = 1e-6
    fd = (obj.value(x + h * d) - obj.value(x - h * d)) / (2 * h)
    assert g @ d == pytest.approx(fd, rel=1e-6)
    H = obj.gauss_newton(x)
    np.testing.assert_allclose(H, H.T)
    assert np.linalg.eigvalsh(H).min() > -1e-9 * np.abs(H).max()
    e, E = err(x)
    fd_e = (err(x + h * d)[0] - err(x - h * d)[0]) / (2 * h)
    np.testing.assert_allclose(E @ d, fd_e, rtol=1e-6, atol=1e-10)


@pytest.mark.parametrize("target,cost", CASES)
def test_reaching_kkt_point(solved, target, cost):
    problem, projector, res = solved(target, cost)
    assert res.stop_reason == "kkt_tolerance", res.message
    assert res.kkt_residual <= 1e-6
    assert res.final_error_m <= TOL + 1e-9
    assert projector.violation(res.x) <= 1e-10          # every 1 ms sample, by the projector's own check
    f = sum(lam * J for lam, J in zip(problem.lambda0, evaluate_terms(problem, res.x).values()))
    assert res.weighted_cost == pytest.approx(f, rel=1e-12)
    if "power" in cost:  # power pulls away from the target: the bound is active at exactly 2 mm
        assert res.error_bound_active and res.multipliers["error"] > 0
        assert res.final_error_m == pytest.approx(TOL, abs=1e-9)
    else:  # the horizontal COM displacement can be cancelled while reaching: f → 0 inside the bound
        assert res.weighted_cost < 1e-12



def exact_rows_slsqp(obj, err, rows, x, *, margin=1e-2, rounds=15):
    """An independent solve: plain SLSQP on the exact 1 ms rows (no envelopes, preconditioning or
    KKT stop), exchanging rows — the local minima of each DoF's slack (± 2 samples) that are
    within ``margin`` of a bound join — until no row is violated.  Returns (x, total iterations)."""
    m, p = rows.G.shape[0], rows.n_series
    single = np.count_nonzero(rows.G, axis=1) == 1   # θ_f rows at t_f: bounds
    j_of = np.flatnonzero(single) % p
    bounds = Bounds(np.full(x.size, -np.inf), np.full(x.size, np.inf))
    bounds.lb[j_of], bounds.ub[j_of] = rows.lower[single], rows.upper[single]
    work = [np.zeros(m, bool), np.zeros(m, bool)]
    cons_e = {"type": "ineq", "fun": lambda z: np.array([1 - err(z)[0] @ err(z)[0] / TOL**2]),
              "jac": lambda z: (-2 / TOL**2) * (err(z)[1].T @ err(z)[0])[None, :]}
    iterations = 0
    for _ in range(rounds):
        added = 0
        for side, slack in enumerate((rows.G @ x - rows.lower, rows.upper - rows.G @ x)):
            S = slack.reshape(-1, p)
            pad = np.pad(S, ((1, 1), (0, 0)), constant_values=np.inf)
            local = (S <= pad[:-2]) & (S < pad[2:])
            for _ in range(2):
                local = local | np.pad(local[1:], ((0, 1), (0, 0))) | np.pad(local[:-1], ((1, 0), (0, 0)))
            new = (S.ravel() < margin) & local.ravel() & ~single & ~work[side]
            work[side] |= new
            added += int(new.sum())
        if added == 0 and rows.violation(x) <= 1e-10:
            break
        A = np.vstack([rows.G[work[0]], -rows.G[work[1]]])
        b = np.concatenate([rows.lower[work[0]], -rows.upper[work[1]]])
        res = minimize(lambda z: obj(z)[0], x, jac=lambda z: obj(z)[1], method="SLSQP", bounds=bounds,
                       constraints=[cons_e, {"type": "ineq", "fun": lambda z: A @ z - b, "jac": lambda z: A}],
                       options={"maxiter": 1000, "ftol": 1e-12})
        x, iterations = res.x, iterations + res.nit
    return x, iterations


@pytest.mark.parametrize("target,cost", [("low", "power+com"), ("high", "power")])
def test_independent_solver_agrees(solved, target, cost):
    """Plain SLSQP on the exact rows from the same start reaches the same Σλ₀J (within 1 %).

    (scipy's trust-constr was tried first and does not converge on this problem: after 3000
    iterations it is 2.5× above the optimum with rows violated by 0.2 rad.)
    """
    problem, projector, res = solved(target, cost)
    obj, err, rows = constrained_callables(problem, projector)
    x, _ = exact_rows_slsqp(obj, err, rows, problem.controller.initial_params())
    assert projector.violation(x) <= 1e-9 and np.linalg.norm(err(x)[0]) <= TOL * (1 + 1e-6)
    assert obj(x)[0] == pytest.approx(res.weighted_cost, rel=1e-2)
