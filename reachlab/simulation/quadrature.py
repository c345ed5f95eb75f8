"""Time grids: Gauss-Legendre nodes with a spectral differentiation matrix, and the 1 ms grid.

The optimiser integrates its cost terms on ``n`` Gauss-Legendre nodes on [0, t_f] (exact for
polynomial integrands of degree < 2n); time derivatives of sampled quantities (hand jerk, torque
change) on those nodes use the barycentric Lagrange differentiation matrix, exact for
polynomials of degree < n.  Reported metrics always use the fixed 1 ms grid.

Units
-----
s.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from reachlab.signals.smoothing import differentiate


@dataclass(frozen=True, eq=False)
class Grid:
    """Sample times ``t`` (s), quadrature weights ``w`` (s) and a first-derivative matrix ``D``."""

    t: np.ndarray
    w: np.ndarray
    kind: str

    @cached_property
    def D(self) -> np.ndarray:
        """First-derivative matrix (1/s): ``D @ f(t) ≈ f'(t)``."""
        return self.derivative(1)

    def derivative(self, order: int) -> np.ndarray:
        """Matrix of the ``order``-th time derivative on this grid.

        Gauss nodes: powers of the spectral matrix; uniform grid: the same local-polynomial
        operator as :func:`reachlab.differentiate` (so reported and optimised values agree).
        """
        if self.kind == "uniform":
            return differentiate(np.eye(self.t.size), dt=self.t[1] - self.t[0], order=order)
        return np.linalg.matrix_power(differentiation_matrix(self.t), order)


def gauss_legendre(duration_s: float, n: int) -> Grid:
    """``n`` Gauss-Legendre nodes and weights on [0, duration_s]."""
    x, w = np.polynomial.legendre.leggauss(n)
    return Grid(0.5 * duration_s * (x + 1.0), 0.5 * duration_s * w, "gauss")


def uniform(duration_s: float, dt_s: float = 1e-3) -> Grid:
    """The uniform grid 0, dt, …, t_f with trapezoidal weights (the reporting grid)."""
    n = int(round(duration_s / dt_s)) + 1
    t = np.linspace(0.0, duration_s, n)
    w = np.full(n, t[1] - t[0])
    w[0] = w[-1] = 0.5 * (t[1] - t[0])
    return Grid(t, w, "uniform")


def differentiation_matrix(x) -> np.ndarray:
    """Barycentric Lagrange differentiation matrix on distinct nodes ``x``."""
    x = np.asarray(x, dtype=float)
    diff = x[:, None] - x[None, :]
    np.fill_diagonal(diff, 1.0)
    c = 1.0 / np.prod(diff, axis=1)  # barycentric weights
    D = (c[None, :] / c[:, None]) / diff
    np.fill_diagonal(D, 0.0)
    np.fill_diagonal(D, -D.sum(axis=1))
    return D
