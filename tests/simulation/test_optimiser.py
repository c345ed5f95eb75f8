"""Solver-level tests of the projected Levenberg-Marquardt (no body needed)."""
import numpy as np
import pytest
from scipy.optimize import least_squares

from reachlab.errors import ParameterError
from reachlab.simulation.optimiser import STOP_REASONS, LMOptions, _Damping, levenberg_marquardt

DAMPINGS = ("identity", "marquardt")
TIGHT = dict(xtol=1e-12, ftol=1e-15, max_iter=1000)


def as_model(res, jac):
    """(C, g, A) = (‖r‖², Jᵀr, JᵀJ) from a residual and its Jacobian."""
    def model(x):
        r, J = res(x), jac(x)
        return float(r @ r), J.T @ r, J.T @ J
    return model


def _rosenbrock():
    return (lambda x: np.array([10 * (x[1] - x[0] ** 2), 1 - x[0]]),
            lambda x: np.array([[-20 * x[0], 10.0], [-1.0, 0.0]]))


def _decay():
    rng = np.random.default_rng(0)
    t = np.linspace(0, 4, 40)
    y = 2.5 * np.exp(-1.3 * t) + 0.4 + 0.02 * rng.normal(size=t.size)
    return (lambda p: p[0] * np.exp(-p[1] * t) + p[2] - y,
            lambda p: np.stack([np.exp(-p[1] * t), -p[0] * t * np.exp(-p[1] * t), np.ones_like(t)], axis=1))


def _powell():
    s5, s10 = np.sqrt(5.0), np.sqrt(10.0)

    def jac(x):
        a, b = 2 * (x[1] - 2 * x[2]), 2 * s10 * (x[0] - x[3])
        return np.array([[1, 10, 0, 0], [0, 0, s5, -s5], [0, a, -2 * a, 0], [b, 0, 0, -b]], dtype=float)
    return (lambda x: np.array([x[0] + 10 * x[1], s5 * (x[2] - x[3]), (x[1] - 2 * x[2]) ** 2,
                                s10 * (x[0] - x[3]) ** 2]), jac)


def _brown():
    """Brown's badly scaled function: minimum at (1e6, 2e-6)."""
    return (lambda x: np.array([x[0] - 1e6, x[1] - 2e-6, x[0] * x[1] - 2]),
            lambda x: np.array([[1.0, 0.0], [0.0, 1.0], [x[1], x[0]]]))


def _linear(seed=0, m=20, n=5):
    rng = np.random.default_rng(seed)
    M, b = rng.normal(size=(m, n)), rng.normal(size=m)
    return (lambda x: M @ x - b, lambda x: M), np.linalg.lstsq(M, b, rcond=None)[0]


def _scipy(problem, x0, **kw):
    return least_squares(*problem[:1], x0, jac=problem[1], xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=10_000, **kw)


@pytest.mark.parametrize("damping", DAMPINGS)
@pytest.mark.parametrize("make, x0", [(_rosenbrock, [-1.2, 1.0]), (_decay, [1.0, 0.5, 0.0])])
def test_matches_scipy_unconstrained(make, x0, damping):
    problem = make()
    ref = _scipy(problem, np.array(x0), method="lm")
    res = levenberg_marquardt(as_model(*problem), np.array(x0), options=LMOptions(damping=damping, **TIGHT))
    assert res.stop_reason in ("parameter_tolerance", "cost_tolerance")
    np.testing.assert_allclose(res.x, ref.x, rtol=1e-6)
    assert res.cost == pytest.approx(2 * ref.cost, rel=1e-9, abs=1e-20)  # scipy's cost is ½‖r‖²


@pytest.mark.parametrize("damping", DAMPINGS)
def test_powell_singular(damping):
    """Singular Jacobian at the minimum x* = 0 (linear convergence): absolute comparison."""
    problem = _powell()
    ref = _scipy(problem, np.array([3.0, -1.0, 0.0, 1.0]), method="lm")
    res = levenberg_marquardt(as_model(*problem), np.array([3.0, -1.0, 0.0, 1.0]),
                              options=LMOptions(damping=damping, max_iter=500))
    np.testing.assert_allclose(res.x, ref.x, rtol=0, atol=1e-6)
    assert res.cost <= 1e-20 and 2 * ref.cost <= 1e-20


@pytest.mark.parametrize("damping", DAMPINGS)
@pytest.mark.parametrize("make, x0, lo, hi", [
    (_rosenbrock, [-1.2, 1.0], [-2.0, -2.0], [0.5, 2.0]),
    (_rosenbrock, [-1.2, 0.5], [-2.0, -2.0], [2.0, 0.6]),
    (_decay, [1.0, 0.5, 0.0], [0.0, 0.0, -1.0], [10.0, 10.0, 0.3]),
])
def test_matches_scipy_with_bounds(make, x0, lo, hi, damping):
    """The unconstrained minimum lies outside the box: the solution sits on a bound."""
    problem, lo, hi = make(), np.array(lo), np.array(hi)
    unconstrained = _scipy(problem, np.array(x0), method="lm").x
    assert np.any((unconstrained < lo) | (unconstrained > hi))
    ref = _scipy(problem, np.array(x0), method="trf", bounds=(lo, hi))
    res = levenberg_marquardt(as_model(*problem), np.array(x0), project=lambda x: np.clip(x, lo, hi),
                              bounds=(lo, hi), options=LMOptions(damping=damping, **TIGHT))
    np.testing.assert_allclose(res.x, ref.x, rtol=1e-6)
    assert res.cost == pytest.approx(2 * ref.cost, rel=1e-9)
    assert np.all((res.x >= lo) & (res.x <= hi))


@pytest.mark.parametrize("damping", DAMPINGS)
def test_linear_least_squares_gain_ratio_and_solution(damping):
    """r = Mx − b: the model is exact, so ρ = 1 on the first step and LS is solved at once.

    Dropping the factor 2 in the predicted reduction −(2δᵀg + δᵀAδ) fails this test.
    """
    problem, x_ls = _linear()
    res = levenberg_marquardt(as_model(*problem), np.zeros(5),
                              options=LMOptions(damping=damping, mu0=1e-12, xtol=1e-12, ftol=1e-15))
    assert len(res.rhos) >= 1 and len(res.rhos) == len(res.history) - 1
    assert res.rhos[0] == pytest.approx(1.0, abs=1e-10)
    assert len(res.rhos) <= 3
    # to round-off of the solution's norm (a small component's relative error can exceed 1e-10)
    np.testing.assert_allclose(res.x, x_ls, rtol=1e-10, atol=1e-12 * np.linalg.norm(x_ls))
    assert res.stop_reason in ("parameter_tolerance", "cost_tolerance")


@pytest.mark.parametrize("damping, mu0", [("identity", 0.5), ("marquardt", 0.5), ("identity", 3.0)])
def test_first_step_solves_the_damped_system(damping, mu0):
    """Eq. 7: δ = −(A + μ₀ max(diag A)·I)⁻¹g (identity), −(A + μ₀ diag A)⁻¹g (Marquardt)."""
    (res_fn, jac), _ = _linear(seed=1)
    model = as_model(res_fn, jac)
    x0 = np.zeros(5)
    _, g, A = model(x0)
    D = np.full(5, np.diag(A).max()) if damping == "identity" else np.diag(A)
    expected = np.linalg.solve(A + mu0 * np.diag(D), -g)
    res = levenberg_marquardt(model, x0, options=LMOptions(damping=damping, mu0=mu0, max_iter=1))
    assert res.n_evals == 2  # the first trial step was accepted
    np.testing.assert_allclose(res.x, expected, rtol=1e-12)


def test_stop_reason_error_tolerance():
    problem = _rosenbrock()
    model = as_model(*problem)
    res = levenberg_marquardt(model, np.array([-1.2, 1.0]), done=lambda x: True)
    assert (res.stop_reason, res.done, res.iterations) == ("error_tolerance", True, 0)
    res = levenberg_marquardt(model, np.array([-1.2, 1.0]), done=lambda x: model(x)[0] < 1e-4)
    assert (res.stop_reason, res.done) == ("error_tolerance", True)
    assert res.cost < 1e-4 and res.iterations > 1


def test_stop_reason_parameter_tolerance():
    problem, x_ls = _linear()
    res = levenberg_marquardt(as_model(*problem), x_ls, options=LMOptions(xtol=1e-8))
    assert (res.stop_reason, res.done, res.iterations) == ("parameter_tolerance", False, 1)
    np.testing.assert_array_equal(res.x, x_ls)


def test_stop_reason_cost_tolerance():
    problem = _decay()
    x_min = _scipy(problem, np.array([1.0, 0.5, 0.0]), method="lm").x
    res = levenberg_marquardt(as_model(*problem), x_min + 1e-3, options=LMOptions(xtol=0.0, ftol=1e-2))
    assert (res.stop_reason, res.done, res.iterations) == ("cost_tolerance", False, 1)


def test_stop_reason_iteration_limit():
    model = as_model(*_rosenbrock())
    res = levenberg_marquardt(model, np.array([-1.2, 1.0]), done=lambda x: False, options=LMOptions(max_iter=1))
    assert (res.stop_reason, res.done, res.iterations) == ("iteration_limit", False, 1)
    assert res.reason == "iteration limit reached"
    # done(x) true at the very end: the task tolerance is what is reported
    problem, x_ls = _linear()
    model = as_model(*problem)
    c_min = model(x_ls)[0]
    res = levenberg_marquardt(model, np.zeros(5), done=lambda x: model(x)[0] <= c_min * (1 + 1e-3),
                              options=LMOptions(max_iter=1, mu0=1e-10))
    assert (res.stop_reason, res.done, res.iterations) == ("error_tolerance", True, 1)


@pytest.mark.parametrize("damping", DAMPINGS)
def test_stop_reason_stalled(damping):
    """A model whose gradient points uphill: no trial step ever reduces C."""
    model = as_model(*_rosenbrock())

    def uphill(x):
        c, g, A = model(x)
        return c, -g, A
    res = levenberg_marquardt(uphill, np.array([-1.2, 1.0]), options=LMOptions(xtol=0.0, damping=damping))
    assert (res.stop_reason, res.done, res.iterations) == ("stalled", False, 1)
    np.testing.assert_array_equal(res.x, [-1.2, 1.0])
    assert res.n_evals < 200


def test_stop_reasons_are_the_documented_ones():
    assert STOP_REASONS == ("error_tolerance", "parameter_tolerance", "cost_tolerance", "iteration_limit", "stalled")


@pytest.mark.parametrize("damping", DAMPINGS)
def test_badly_scaled_problem_converges(damping):
    res = levenberg_marquardt(as_model(*_brown()), np.array([1.0, 1.0]), options=LMOptions(damping=damping, **TIGHT))
    np.testing.assert_allclose(res.x, [1e6, 2e-6], rtol=1e-9)
    assert res.stop_reason in ("parameter_tolerance", "cost_tolerance")


@pytest.mark.parametrize("bad", ["Identity", "lm", ""])
def test_invalid_damping(bad):
    with pytest.raises(ParameterError, match=r"damping.*identity.*marquardt.*" + repr(bad)):
        LMOptions(damping=bad)


def test_invalid_mu0():
    with pytest.raises(ParameterError, match="mu0"):
        LMOptions(mu0=0.0)


@pytest.mark.parametrize("damping", DAMPINGS)
@pytest.mark.parametrize("boxed", [False, True])
def test_coordinate_the_model_ignores_takes_an_exact_zero_step(damping, boxed):
    """Like p6 for min Error: a zero row/column of A and zero g ⇒ that coordinate never moves."""
    f, J = _rosenbrock()
    res_fn = lambda x: f(x[[0, 2]])                                              # noqa: E731
    jac = lambda x: np.insert(J(x[[0, 2]]), 1, 0.0, axis=1)                      # noqa: E731
    x0 = np.array([-1.2, 0.1 + 0.2, 1.0])  # x[1] is not an exactly representable decimal
    kw = {}
    if boxed:
        lo, hi = np.array([-2.0, -1.0, -2.0]), np.array([2.0, 1.0, 2.0])
        kw = dict(project=lambda x: np.clip(x, lo, hi), bounds=(lo, hi))
    res = levenberg_marquardt(as_model(res_fn, jac), x0, options=LMOptions(damping=damping, **TIGHT), **kw)
    assert res.x[1] == x0[1]
    np.testing.assert_allclose(res.x[[0, 2]], [1.0, 1.0], rtol=1e-8)


def test_marquardt_scale_is_the_running_max_of_diag_a():
    A0, A1 = np.diag([4.0, 0.0, 1.0]), np.diag([1.0, 0.0, 9.0])
    damping = _Damping("marquardt", A0)
    np.testing.assert_array_equal(damping.scale(A0), [4.0, 1.0, 1.0])   # an always-zero column: D = 1
    np.testing.assert_array_equal(damping.scale(A1), [4.0, 1.0, 9.0])
    np.testing.assert_array_equal(damping.scale(np.diag([0.0, 0.5, 0.0])), [4.0, 0.5, 9.0])
    assert damping.ref == 1.0
    identity = _Damping("identity", A1)
    np.testing.assert_array_equal(identity.scale(A1), 1.0)
    assert identity.ref == 9.0 and _Damping("identity", np.zeros((2, 2))).ref == 1.0
