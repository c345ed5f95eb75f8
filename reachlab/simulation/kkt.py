"""The constraints of the constrained formulation and an independent KKT check.

:class:`LinearRows` describes ``lower ≤ G x ≤ upper`` (for a reach: the joint ranges at every
1 ms sample); :func:`kkt_residual` measures, at any point and independently of the solver that
produced it, how far it is from satisfying the KKT conditions of min f s.t. ‖e‖ ≤ tol and the
rows (multipliers from non-negative least squares).

Units
-----
Those of the rows (rad for joint ranges), e in m, f in its own unit.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np
import scipy.sparse as sp
from scipy.optimize import nnls

from reachlab.errors import ParameterError


@dataclass(frozen=True, eq=False)
class LinearRows:
    """Linear inequalities ``lower ≤ G x ≤ upper`` (G dense (m, n); ±inf for a missing side).

    ``n_series`` (optional): the rows sample ``n_series`` functions at K ordered points, row
    ``k·n_series + j`` for function j at point k (a semi-infinite constraint on a grid, such
    as a joint angle at every sample).  The solver then imposes one envelope constraint per
    function and side.  Without it every row is its own constraint (fine for small m).

    Units
    -----
    Those of the rows.
    """

    G: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    n_series: int | None = None

    @classmethod
    def create(cls, linear, n: int) -> "LinearRows":
        """From ``None``, a ``(G, lower, upper)`` triple or a :class:`LinearRows`, validated.

        A :class:`LinearRows` that this method has already validated for ``n`` columns is returned
        as it is (with its CSR form, if computed)."""
        if isinstance(linear, cls) and linear.__dict__.get("_validated_n") == n:
            return linear
        if linear is None:
            return cls(np.zeros((0, n)), np.zeros(0), np.zeros(0))
        p = linear.n_series if isinstance(linear, cls) else None
        G, lo, hi = (linear.G, linear.lower, linear.upper) if isinstance(linear, cls) else linear
        G = np.atleast_2d(np.asarray(G, dtype=float))
        if G.ndim != 2 or G.shape[1] != n or not np.all(np.isfinite(G)):
            raise ParameterError(f"linear: expected a finite G of shape (m, {n}), got shape {G.shape}")
        m = G.shape[0]
        lo = np.broadcast_to(np.asarray(lo, dtype=float), (m,)).copy()
        hi = np.broadcast_to(np.asarray(hi, dtype=float), (m,)).copy()
        if np.any(np.isnan(lo) | np.isnan(hi) | (lo > hi)):
            bad = int(np.flatnonzero(np.isnan(lo) | np.isnan(hi) | (lo > hi))[0])
            raise ParameterError(f"linear: expected lower ≤ upper in every row, got [{lo[bad]}, {hi[bad]}] "
                                 f"in row {bad}")
        if p is not None and (isinstance(p, bool) or int(p) != p or p < 1 or m % p):
            raise ParameterError(f"linear.n_series: expected a divisor of the {m} rows, got {p!r}")
        out = cls(G, lo, hi, None if p is None else int(p))
        if isinstance(linear, cls) and G is linear.G and "sparse" in linear.__dict__:
            out = out.with_sparse(linear.sparse)
        out.__dict__["_validated_n"] = n
        return out

    def with_sparse(self, S) -> "LinearRows":
        """These rows with their CSR form ``S`` given (it must equal G, without explicit zeros)."""
        self.__dict__["sparse"] = S
        return self

    @cached_property
    def sparse(self):
        """G as a CSR matrix (the joint-range rows have n_basis non-zeros in 72)."""
        return sp.csr_matrix(self.G)

    @cached_property
    def row_nnz(self) -> np.ndarray:
        """Non-zeros of every row of G, ``(m,)``."""
        return np.diff(self.sparse.indptr)

    def slacks(self, x) -> tuple[np.ndarray, np.ndarray]:
        """(G x − lower, upper − G x): both ≥ 0 when x satisfies every row."""
        gx = self.sparse @ np.asarray(x, dtype=float)
        return gx - self.lower, self.upper - gx

    def violation(self, x) -> float:
        """Largest violation of any row (0 when feasible)."""
        if self.G.shape[0] == 0:
            return 0.0
        s_lo, s_hi = self.slacks(x)
        return float(max(0.0, -s_lo.min(), -s_hi.min()))


def split_bounds(rows: LinearRows):
    """Rows with one non-zero → variable bounds (lb, ub); a mask of the other (general) rows."""
    n = rows.G.shape[1]
    nnz = rows.row_nnz
    zero_bad = (nnz == 0) & ((rows.lower > 0) | (rows.upper < 0))
    if zero_bad.any():
        raise ParameterError(f"linear: expected satisfiable rows, got row {int(np.flatnonzero(zero_bad)[0])} "
                             "= 0 with 0 outside [lower, upper]")
    lb, ub = np.full(n, -np.inf), np.full(n, np.inf)
    for r in np.flatnonzero(nnz == 1):
        j = int(np.flatnonzero(rows.G[r])[0])
        lo, hi = sorted((rows.lower[r] / rows.G[r, j], rows.upper[r] / rows.G[r, j]))
        lb[j], ub[j] = max(lb[j], lo), min(ub[j], hi)
    if np.any(lb > ub):
        j = int(np.flatnonzero(lb > ub)[0])
        raise ParameterError(f"linear: expected satisfiable bounds, got [{lb[j]}, {ub[j]}] for variable {j}")
    return lb, ub, nnz > 1


def kkt_residual(grad, e, E, rows: LinearRows, x, *, error_tol: float, active_tol: float = 1e-8,
                 floor: float = 1.0):
    """KKT residual and multipliers at ``x``, independent of any solver.

    Active set: the error bound if ‖e‖ ≥ error_tol·(1 − 1e-6), and every row within
    ``active_tol`` of a bound.  With the constraints written gᵢ(x) ≤ 0 — ‖e‖ − tol,
    (G x − upper)ᵢ, (lower − G x)ᵢ — the multipliers μ ≥ 0 minimise ‖∇f + Σ μᵢ ∇gᵢ‖
    (non-negative least squares on unit-normalised gradients) and

        residual = min ‖∇f + Σ μᵢ ∇gᵢ‖ / max(‖∇f‖, floor)

    — relative to the gradient, absolute once ‖∇f‖ < floor (an interior optimum).

    Returns
    -------
    (residual, multipliers) with multipliers ``{"error": μ_e, "linear": (m,)}``: μ_e ≥ 0
    multiplies ∇‖e‖; ``linear[i] > 0`` for an active upper bound of row i, ``< 0`` for an
    active lower bound, 0 otherwise.

    Units
    -----
    residual dimensionless; μ_e in f's unit per m; linear μ in f's unit per row unit; floor in
    f's unit per x unit.
    """
    grad = np.asarray(grad, dtype=float)
    norm_e = float(np.linalg.norm(e))
    cols, owners = [], []
    if norm_e > 0 and norm_e >= error_tol * (1.0 - 1e-6):
        cols.append(np.asarray(E, dtype=float).T @ np.asarray(e, dtype=float) / norm_e)
        owners.append((-1, 1.0))
    if rows.G.shape[0]:
        s_lo, s_hi = rows.slacks(x)
        for sign, idx in ((1.0, np.flatnonzero(s_hi <= active_tol)), (-1.0, np.flatnonzero(s_lo <= active_tol))):
            cols.extend(sign * rows.G[idx])
            owners.extend((int(i), sign) for i in idx)
    mult = {"error": 0.0, "linear": np.zeros(rows.G.shape[0])}
    scale = max(float(np.linalg.norm(grad)), floor)
    if not cols:
        return float(np.linalg.norm(grad)) / scale, mult
    A = np.stack(cols, axis=1)
    norms = np.linalg.norm(A, axis=0)
    norms[norms == 0] = 1.0
    mu, rnorm = nnls(A / norms, -grad, maxiter=50 * A.shape[1])
    for (i, sign), m in zip(owners, mu / norms):
        if i < 0:
            mult["error"] = float(m)
        else:
            mult["linear"][i] += sign * m
    return float(rnorm) / scale, mult


class Envelope:
    """The rows of a :class:`LinearRows` with ``n_series`` as one constraint per series and side.

    The constraint value is the minimum slack over the series' samples (smooth almost everywhere;
    its gradient is the row of the active sample, Danskin), so "every row holds" ⇔ every
    envelope value ≥ 0.  ``general``: mask of the rows that enter (the others are bounds).
    """

    def __init__(self, rows: LinearRows, general):
        self.rows, self.Gs = rows, rows.sparse
        self.p = rows.n_series or max(rows.G.shape[0], 1)
        self.K = rows.G.shape[0] // self.p
        self.sides = []
        for sign, bound in ((1.0, rows.lower), (-1.0, rows.upper)):
            usable = (general & np.isfinite(bound)).reshape(self.K, self.p)
            self.sides.append((sign, bound, usable, np.flatnonzero(usable.any(axis=0))))
        self.key, self.value = None, None

    @property
    def size(self) -> int:
        return sum(cols.size for *_, cols in self.sides)

    def _eval(self, x):
        key = x.tobytes()
        if key != self.key:
            gx = self.Gs @ x
            vals, grads = [], []
            for sign, bound, usable, cols in self.sides:
                S = np.where(usable, sign * (gx - bound).reshape(self.K, self.p), np.inf)[:, cols]
                k = S.argmin(axis=0)
                vals.append(S[k, np.arange(cols.size)])
                grads.append(sign * self.rows.G[k * self.p + cols])
            self.key, self.value = key, (np.concatenate(vals), np.vstack(grads))
        return self.value

    def c(self, x):
        return self._eval(np.asarray(x, dtype=float))[0]

    def dc(self, x):
        return self._eval(np.asarray(x, dtype=float))[1]
