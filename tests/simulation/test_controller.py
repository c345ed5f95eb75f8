from fractions import Fraction

import numpy as np
import pytest

from reachlab.errors import ReachlabError
from reachlab.simulation.controller import PolynomialController, g_power_series, g_scale, h_coefficients

P = np.polynomial.polynomial
DURATIONS = (0.56, 0.575, 0.68)


def _random(order, duration, seed=0):
    rng = np.random.default_rng(seed)
    c = PolynomialController(duration, rng.uniform(-0.5, 0.5, 36), order)
    return c, rng.normal(size=c.n_params)


@pytest.mark.parametrize("order", [6, 7, 8])
@pytest.mark.parametrize("duration", DURATIONS)
def test_boundary_conditions_bit_exact(order, duration):
    """θ(0) = θ₀, θ(t_f) = θ_f and θ̇ = θ̈ = 0 at both ends, to the last bit."""
    for seed in range(3):
        c, x = _random(order, duration, seed)
        t = np.array([0.0, duration])
        q = c.trajectory(x, t)
        np.testing.assert_array_equal(q[0], c.q0)
        np.testing.assert_array_equal(q[1], x[:36])
        for d in (1, 2):
            np.testing.assert_array_equal(c.trajectory(x, t, d), 0.0)
        np.testing.assert_array_equal(c.basis(t)[:, 1:], 0.0)    # d_j cannot move θ(0), θ(t_f)
        np.testing.assert_array_equal(c.basis(t)[:, 0], [0.0, 1.0])
    assert c.n_params == 36 * (order - 4)


def test_third_derivative_is_not_constrained():
    c, x = _random(7, 0.575)
    assert np.all(np.abs(c.trajectory(x, np.array([0.0, 0.575]), 3)) > 0)


def test_h_is_exact_and_g_has_the_required_form():
    """g_j = τʲ − a₃τ³ − a₄τ⁴ − a₅τ⁵ (exact) with g_j = g_j′ = g_j″ = 0 at τ = 1."""
    assert h_coefficients(6) == (Fraction(1),)
    for j in range(6, 11):
        g = g_power_series(j)
        assert len(g) == j + 1 and g[j] == 1
        assert all(g[k] == 0 for k in (0, 1, 2, *range(6, j)))
        for k in range(3):  # k-th derivative at τ = 1, exactly
            assert sum(c * Fraction(np.prod(range(i - k + 1, i + 1))) for i, c in enumerate(g) if i >= k) == 0
    with pytest.raises(ReachlabError, match="j"):
        h_coefficients(5)


def test_g_scale():
    assert g_scale(6) == 1 / 64
    tau = np.linspace(0, 1, 200_001)
    for j in range(6, 11):
        dense = np.abs(P.polyval(tau, np.array(g_power_series(j), dtype=float))).max()
        assert g_scale(j) == pytest.approx(dense, rel=1e-9)
        assert g_scale(j) >= dense * (1 - 1e-14)


@pytest.mark.parametrize("duration", DURATIONS)
def test_g6_column_is_tau3_tau_minus_1_cubed_times_64(duration):
    c = PolynomialController(duration, np.zeros(36))
    t = np.linspace(0, duration, 101)
    tau = t / duration
    np.testing.assert_allclose(c.basis(t)[:, 1], 64 * tau**3 * (tau - 1) ** 3, rtol=0, atol=1e-15)
    np.testing.assert_allclose(c.basis(t)[:, 0], 10 * tau**3 - 15 * tau**4 + 6 * tau**5, rtol=0, atol=1e-14)


@pytest.mark.parametrize("order", [6, 7, 8])
@pytest.mark.parametrize("duration", DURATIONS)
def test_derivatives_match_numpy_polynomials(order, duration):
    """Every basis derivative equals the time derivative of the full power series."""
    c, x = _random(order, duration, order)
    p = c.full_polynomial(x)
    t = np.linspace(0, duration, 37)
    for d in range(4):
        ref = P.polyval(t, P.polyder(p, d)).T
        scale = np.abs(ref).max()
        np.testing.assert_allclose(c.trajectory(x, t, d), ref, rtol=0, atol=1e-11 * scale)


@pytest.mark.parametrize("order", [6, 8])
def test_derivatives_match_finite_differences(order):
    c, x = _random(order, 0.575, 3)
    t = np.linspace(0.01, 0.565, 23)
    h = 1e-6
    for d in range(3):
        fd = (c.trajectory(x, t + h, d) - c.trajectory(x, t - h, d)) / (2 * h)
        exact = c.trajectory(x, t, d + 1)
        np.testing.assert_allclose(fd, exact, rtol=0, atol=1e-6 * max(1.0, np.abs(exact).max()))


@pytest.mark.parametrize("tf", [0.56, 0.68])
def test_default_has_72_parameters_and_matches_eq4(tf):
    """n = 6: p3, p4, p5 as printed in the paper's Eq. 4."""
    rng = np.random.default_rng(1)
    q0 = rng.uniform(-0.3, 0.3, 36)
    c = PolynomialController(tf, q0)
    assert c.n_params == 72
    x = rng.normal(size=72)
    p = c.full_polynomial(x)
    thf, p6 = x[:36], c.paper_coefficients(x)[0]
    d = thf - q0
    np.testing.assert_allclose(p[0], q0)
    np.testing.assert_allclose(p[1:3], 0.0, atol=1e-12)
    np.testing.assert_allclose(p[3], (10 * d - p6 * tf**6) / tf**3, rtol=1e-10)
    np.testing.assert_allclose(p[4], (-15 * d + 3 * p6 * tf**6) / tf**4, rtol=1e-10)
    np.testing.assert_allclose(p[5], (6 * d - 3 * p6 * tf**6) / tf**5, rtol=1e-10)
    np.testing.assert_allclose(p[6], p6)
    t = np.linspace(0, tf, 7)
    np.testing.assert_allclose(P.polyval(t, p).T, c.trajectory(x, t), atol=1e-12)


@pytest.mark.parametrize("order", [6, 7, 8])
def test_paper_coefficients_round_trip(order):
    """x → p_j → x, and p_j is the tⁱ coefficient of the full polynomial for j ≥ 6."""
    c, x = _random(order, 0.575, 5)
    p = c.paper_coefficients(x)
    assert p.shape == (order - 5, 36)
    np.testing.assert_allclose(c.full_polynomial(x)[-1], p[-1], rtol=1e-12)
    tf = c.duration_s
    back = np.array([p[k - 6] * tf**k * g_scale(k) for k in range(6, order + 1)])
    np.testing.assert_allclose(back, x.reshape(-1, 36)[1:], rtol=1e-13)
    # d_j = p_j tfʲ max|g_j|: the term's largest excursion in rad equals |d_j|
    X = np.zeros((c.n_basis, 36))
    X[0], X[-1] = c.q0, 1.0
    t = np.linspace(0, tf, 20_001)
    np.testing.assert_allclose(np.abs(c.trajectory(X.ravel(), t) - c.q0).max(axis=0), 1.0, rtol=1e-6)


def test_linear_in_parameters():
    c = PolynomialController(0.6, np.zeros(36), 7)
    rng = np.random.default_rng(2)
    a, b = rng.normal(size=(2, c.n_params))
    t = np.linspace(0, 0.6, 11)
    for d in range(3):
        np.testing.assert_allclose(c.trajectory(a + 2 * b, t, d), c.trajectory(a, t, d) + 2 * c.trajectory(b, t, d),
                                   atol=1e-10)


def test_basis_is_the_jacobian():
    """∂θ_j(t)/∂X[b, j] = basis[t, b] (other code relies on it)."""
    c, x = _random(7, 0.575, 4)
    t = np.linspace(0, 0.575, 9)
    for d in range(3):
        B = c.basis(t, d)
        for b in range(c.n_basis):
            e = np.zeros((c.n_basis, 36))
            e[b, 5] = 1.0
            diff = c.trajectory(x + e.ravel(), t, d) - c.trajectory(x, t, d)
            np.testing.assert_allclose(diff[:, 5], B[:, b], atol=1e-9 * max(1.0, np.abs(B).max()))
            np.testing.assert_array_equal(np.delete(diff, 5, axis=1), 0.0)


def test_initial_params_is_standing_still():
    q0 = np.full(36, 0.1)
    c = PolynomialController(0.6, q0)
    x = c.initial_params()
    np.testing.assert_array_equal(c.trajectory(x, np.linspace(0, 0.6, 5)), 0.1)


@pytest.mark.parametrize("kwargs, word", [(dict(duration_s=0.0), "duration_s"), (dict(order=5), "order"),
                                          (dict(order=6.5), "order")])
def test_bad_controller(kwargs, word):
    args = dict(duration_s=0.5, q0=np.zeros(36)) | kwargs
    with pytest.raises(ReachlabError, match=word):
        PolynomialController(**args)


def test_bad_deriv():
    with pytest.raises(ReachlabError, match="deriv"):
        PolynomialController(0.5, np.zeros(36)).basis([0.1], -1)
