"""Polynomial joint-trajectory controller (paper Eqs. 3–4).

Each DoF follows θ(t) = p₀ + p₁t + … + pₙtⁿ with θ(0) = θ₀, θ̇(0) = θ̈(0) = 0, θ(t_f) = θ_f,
θ̇(t_f) = θ̈(t_f) = 0.  With τ = t/t_f this is

    θ(t) = (1 − s(τ))·θ₀ + s(τ)·θ_f + Σ_{j=6..n} p_j t_fʲ g_j(τ),
    s(τ) = 10τ³ − 15τ⁴ + 6τ⁵,   g_j(τ) = τʲ − a₃τ³ − a₄τ⁴ − a₅τ⁵,

the a's chosen so that g_j, g_j′, g_j″ vanish at τ = 0 and τ = 1: g_j has triple roots there,
g_j = τ³(τ−1)³·h_j(τ) with h_j of degree j − 6 and exact rational coefficients (g₆ = τ³(τ−1)³,
which reproduces the paper's Eq. 4).  θ, θ̇, θ̈ are linear in the parameters.

Exactness
---------
The basis is evaluated in its factored form (Leibniz rule over τ³, (τ−1)³ and h_j; s′ as the
derivatives of 30τ²(τ−1)²), so at t = 0 and t = t_f the higher-order terms and their first
two time derivatives are exactly 0.0 and s is exactly 0 or 1: θ(0) = θ₀ and θ(t_f) = θ_f to
the last bit, and a coefficient d_j cannot move the final posture (∂θ(t_f)/∂d_j = 0 exactly).

Parameter vector
----------------
``x`` has shape ``(n_basis, 36)`` flattened row-major: row 0 is θ_f (rad); row ``j−5`` holds
the *scaled* coefficient ``d_j = p_j t_fʲ max|g_j|`` (rad: the largest excursion the term
adds), which keeps the problem well conditioned.  :meth:`PolynomialController.paper_coefficients`
converts back to the paper's p_j (rad/sʲ).

Units
-----
rad, s.
"""
from __future__ import annotations

from dataclasses import dataclass
from fractions import Fraction
from functools import cached_property, lru_cache
from math import factorial

import numpy as np
from numpy.polynomial import polynomial as P

from reachlab.errors import ParameterError

S_COEFFS = np.array([0, 0, 0, 10.0, -15.0, 6.0])
"""Power series (in τ) of the minimum-jerk blend s(τ)."""

_CUBE_AT_ONE = (Fraction(-1), Fraction(3), Fraction(-3), Fraction(1))  # (τ − 1)³, ascending


@lru_cache(maxsize=None)
def h_coefficients(j: int) -> tuple[Fraction, ...]:
    """Exact coefficients (ascending in τ) of h_j, where g_j(τ) = τ³(τ − 1)³ h_j(τ).

    g_j = τ³(τ^(j−3) − a₃ − a₄τ − a₅τ²) and the bracket is divisible by (τ − 1)³, so h_j is
    the quotient of τ^(j−3) by (τ − 1)³ (the remainder is a₃ + a₄τ + a₅τ²).

    Parameters
    ----------
    j : polynomial order of the term, ≥ 6.

    Units
    -----
    Dimensionless (a polynomial in τ = t/t_f).
    """
    if int(j) != j or j < 6:
        raise ParameterError(f"j: expected an integer order ≥ 6, got {j!r}")
    m = int(j) - 3
    rem = [Fraction(0)] * m + [Fraction(1)]
    quotient = [Fraction(0)] * (m - 2)
    for deg in range(m, 2, -1):
        c = rem[deg]
        quotient[deg - 3] = c
        for i, di in enumerate(_CUBE_AT_ONE):
            rem[deg - 3 + i] -= c * di
    return tuple(quotient)


def _frac_mul(a, b) -> list[Fraction]:
    """Product of two exact polynomials (ascending coefficient sequences)."""
    out = [Fraction(0)] * (len(a) + len(b) - 1)
    for i, ai in enumerate(a):
        for k, bk in enumerate(b):
            out[i + k] += ai * bk
    return out


def g_power_series(j: int) -> tuple[Fraction, ...]:
    """Exact power series (ascending in τ, length j + 1) of g_j = τ³(τ − 1)³ h_j.

    Units
    -----
    Dimensionless.
    """
    cube = _frac_mul(_CUBE_AT_ONE, [Fraction(0)] * 3 + [Fraction(1)])
    return tuple(_frac_mul(cube, h_coefficients(j)))


def _power_derivative(z: np.ndarray, p: int, k: int) -> np.ndarray:
    """k-th derivative of zᵖ (dz/dτ = 1): p!/(p−k)!·z^(p−k), 0 for k > p."""
    if k > p:
        return np.zeros_like(z)
    return (factorial(p) // factorial(p - k)) * z ** (p - k)


def _factored_derivative(tau, u, a: int, b: int, h: np.ndarray, k: int) -> np.ndarray:
    """k-th τ-derivative of τᵃ·uᵇ·h(τ) (u = τ − 1) by the Leibniz rule over the three factors.

    Every term of the sum carries τ^(a−i)·u^(b−j) with i + j ≤ k, so for k < a (k < b) the
    result is exactly 0.0 at τ = 0 (τ = 1).
    """
    out = np.zeros_like(tau)
    for i in range(min(a, k) + 1):
        for j in range(min(b, k - i) + 1):
            m = k - i - j
            if m >= h.size:
                continue
            hm = P.polyval(tau, P.polyder(h, m) if m else h)
            coef = factorial(k) // (factorial(i) * factorial(j) * factorial(m))
            out = out + coef * _power_derivative(tau, a, i) * _power_derivative(u, b, j) * hm
    return out


@lru_cache(maxsize=None)
def g_scale(j: int) -> float:
    """max_{τ∈[0,1]} |g_j(τ)|, the scale in d_j = p_j t_fʲ max|g_j| (1/64 for j = 6).

    The maximum is at an interior critical point, a root of
    g_j′/(τ²(τ−1)²) = 3(2τ − 1)h_j + τ(τ − 1)h_j′ (found by numpy; a dense grid backs it up).

    Parameters
    ----------
    j : polynomial order of the term, ≥ 6.

    Units
    -----
    Dimensionless.
    """
    h = h_coefficients(j)
    dh = [k * c for k, c in enumerate(h)][1:] or [Fraction(0)]
    a, b = _frac_mul([-3, 6], h), _frac_mul([0, -1, 1], dh)
    n = max(len(a), len(b))
    crit = np.trim_zeros(np.array([x + y for x, y in zip(_pad(a, n), _pad(b, n))], dtype=float), "b")
    roots = P.polyroots(crit)
    cand = roots.real[(np.abs(roots.imag) <= 1e-9) & (roots.real >= 0) & (roots.real <= 1)]
    tau = np.concatenate([cand, np.linspace(0.0, 1.0, 1025)])
    hf = np.array(h, dtype=float)
    return float(np.abs(_factored_derivative(tau, tau - 1.0, 3, 3, hf, 0)).max())


def _pad(p, n: int) -> list:
    return list(p) + [Fraction(0)] * (n - len(p))


_S_FACTOR = np.array([10.0, -15.0, 6.0])   # s = τ³(10 − 15τ + 6τ²)
_DS_FACTOR = np.array([30.0])              # s′ = 30τ²(τ − 1)²  (d/dτ)


@dataclass(frozen=True, eq=False)
class PolynomialController:
    """θ(t) for all 36 DoF from parameters ``x`` (see module docstring).

    Parameters
    ----------
    duration_s : movement time t_f (> 0).
    q0 : (36,) initial posture.
    order : polynomial order n ≥ 6.

    Units
    -----
    duration_s in s; q0 in rad.
    """

    duration_s: float
    q0: np.ndarray
    order: int = 6

    def __post_init__(self):
        if not (np.isfinite(self.duration_s) and self.duration_s > 0):
            raise ParameterError(f"duration_s: expected a positive time in s, got {self.duration_s!r}")
        if int(self.order) != self.order or self.order < 6:
            raise ParameterError(f"order: expected an integer polynomial order ≥ 6, got {self.order!r}")
        q0 = np.asarray(self.q0, dtype=float)
        if q0.ndim != 1 or not np.all(np.isfinite(q0)):
            raise ParameterError(f"q0: expected a finite 1-D posture, got shape {q0.shape}")
        object.__setattr__(self, "q0", q0)

    @property
    def n_dof(self) -> int:
        return self.q0.size

    @property
    def n_basis(self) -> int:
        """θ_f plus one coefficient per order above 5."""
        return self.order - 4

    @property
    def n_params(self) -> int:
        return self.n_basis * self.n_dof

    @cached_property
    def _g_factors(self) -> list[np.ndarray]:
        """h_j / max|g_j| for j = 6..n (the basis column of d_j is τ³(τ−1)³ times this)."""
        return [np.array(h_coefficients(j), dtype=float) / g_scale(j) for j in range(6, self.order + 1)]

    def basis(self, t, deriv: int = 0) -> np.ndarray:
        """Basis of the ``deriv``-th time derivative at times ``t``: ``(len(t), n_basis)``.

        Column 0 is s^(deriv) (the factor of θ_f), column ``j − 5`` is the d_j-term
        g_j^(deriv)/max|g_j|.  ∂θ^(deriv)_i(t)/∂X[b, i] = ``basis[t, b]``.

        Units
        -----
        t in s; entries in s^(−deriv).
        """
        if isinstance(deriv, bool) or int(deriv) != deriv or deriv < 0:
            raise ParameterError(f"deriv: expected an integer ≥ 0, got {deriv!r}")
        deriv = int(deriv)
        tau = np.asarray(t, dtype=float) / self.duration_s
        u = tau - 1.0
        if deriv == 0:
            cols = [_factored_derivative(tau, u, 3, 0, _S_FACTOR, 0)]
        else:
            cols = [_factored_derivative(tau, u, 2, 2, _DS_FACTOR, deriv - 1)]
        cols += [_factored_derivative(tau, u, 3, 3, h, deriv) for h in self._g_factors]
        out = np.stack(cols, axis=-1)
        return out * self.duration_s ** (-deriv) if deriv else out

    def initial_params(self) -> np.ndarray:
        """The paper's start: θ_f = θ₀ and all higher coefficients zero."""
        x = np.zeros((self.n_basis, self.n_dof))
        x[0] = self.q0
        return x.ravel()

    def trajectory(self, x, t, deriv: int = 0) -> np.ndarray:
        """θ (deriv=0) or its derivatives at times ``t``: ``(len(t), 36)``, rad/s^deriv."""
        return self.from_basis(x, self.basis(t, deriv), deriv)

    def from_basis(self, x, basis, deriv: int = 0) -> np.ndarray:
        """:meth:`trajectory` from a precomputed ``basis(t, deriv)`` (reused across iterates).

        θ^(d) = basis @ X + w₀·θ₀ with w₀ = 1 − s for d = 0 and −s^(d) otherwise.
        """
        X = np.asarray(x, dtype=float).reshape(self.n_basis, self.n_dof)
        basis = np.asarray(basis, dtype=float)
        w0 = 1.0 - basis[..., 0] if deriv == 0 else -basis[..., 0]
        return basis @ X + w0[..., None] * self.q0

    def paper_coefficients(self, x) -> np.ndarray:
        """The paper's p_j, ``(order − 5, 36)``, from the scaled parameters: p_j = d_j/(t_fʲ max|g_j|).

        Units
        -----
        rad/sʲ (row k is p_{k+6}).
        """
        X = np.asarray(x, dtype=float).reshape(self.n_basis, self.n_dof)
        return np.array([X[k] / (g_scale(j) * self.duration_s**j)
                         for k, j in enumerate(range(6, self.order + 1), start=1)])

    def full_polynomial(self, x) -> np.ndarray:
        """All coefficients p₀ … pₙ per DoF, ``(order + 1, 36)`` — Eq. 3 (Eq. 4 for n = 6).

        Units
        -----
        Row k in rad/sᵏ.
        """
        X = np.asarray(x, dtype=float).reshape(self.n_basis, self.n_dof)
        tf = self.duration_s
        out = np.zeros((self.order + 1, self.n_dof))
        out[:6] += (S_COEFFS / tf ** np.arange(6))[:, None] * (X[0] - self.q0)
        for k, j in enumerate(range(6, self.order + 1), start=1):
            c = np.array(g_power_series(j), dtype=float) / g_scale(j)
            out[: j + 1] += (c / tf ** np.arange(j + 1))[:, None] * X[k]
        out[0] += self.q0
        return out
