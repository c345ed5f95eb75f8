"""The KKT polish of an inner solution: Newton iterations on its active-set KKT equations.

An SLSQP solution of the inner problem (:class:`reachlab.inverse.implicit.InnerProblem`) is a KKT
point to ~1e-6; on its active set 𝒜 (the error bound when ‖e_f‖ = tol, the range rows at their
bound with a positive multiplier) chord-Newton steps on

    ∇f(x; w) + A(x)ᵀλ = 0,   g_𝒜(x) = 0

with the exact Hessian of the Lagrangian, kept fixed, take it to ~1e-12 where the active set is
the optimum's (e.g. only the error bound active).  The steps are solved on orthonormal rows of A
(:func:`orthonormal_rows`, the same step without the ill-conditioning of nearly parallel rows).
A polished point that violates a row or the error bound, or is no better, is rejected and the
SLSQP point kept (what is measured on the real ranges: :mod:`reachlab.inverse.implicit`).

Units
-----
x rad; rows rad; the error bound m (relative to tol²).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
from scipy.linalg import solve_triangular

from reachlab.simulation.problem import hand_error

#: largest range violation a polished point may have (rad): the reporting threshold of a converged run
POLISH_FEAS_TOL_RAD = 1e-9


def orthonormal_rows(A: np.ndarray, /) -> tuple[np.ndarray, np.ndarray]:
    """``(Q, R)`` with orthonormal rows Q (m, n) spanning A's rows and upper-triangular R: A = Rᵀ Q.

    The KKT systems are solved on Q instead of A: they have the same solution in x (it depends on
    A's row space only) but nearly parallel rows no longer make the matrix ill-conditioned.
    """
    if not A.shape[0]:
        return A.copy(), np.zeros((0, 0))
    q, r = np.linalg.qr(A.T)
    return q.T, r


def polish_solution(ip, w, sol, /, *, max_iter: int = 6, rounds: int = 10,
                    tol: float = 1e-12):
    """Newton iterations (exact Hessian, kept fixed) on the active-set KKT equations.

    A step is taken only while it lowers the KKT residual.  Range rows the iterate violates
    (beyond 1e-12 rad) join the active set and the iterations restart (``rounds`` times); the
    result is rejected if it still violates a row or the error bound, or if its KKT residual
    is not below the solver's.  The Hessian is kept in the solution for
    :meth:`~reachlab.inverse.implicit.InnerProblem.hypergradient`.
    """
    nu = sol.multipliers[0] if sol.error_active else 0.0
    H = ip.hessian(w, sol.x, nu)
    A, b, lam, x = sol.active.copy(), sol.bounds.copy(), sol.multipliers.copy(), sol.x.copy()
    ids = list(sol.row_ids)
    for _ in range(rounds):
        x, lam = _newton(ip, w, H, A, b, lam, x, sol.error_active, max_iter=max_iter, tol=tol)
        hi, lo = _worst_violations(ip, x)
        if not (hi.size or lo.size):
            break
        A, b, lam = list(A), list(b), list(lam)
        for sign, rows in ((1, hi), (-1, lo)):
            for r in rows:  # the touching sample moved: replace that joint's row on that side, else add
                same = [k for k, i in enumerate(ids) if i * sign > 0 and (abs(i) - 1) % ip.rows.n_series
                        == r % ip.rows.n_series]
                row, bound = sign * ip.rows.G[r], (ip.rows.upper[r] if sign > 0 else -ip.rows.lower[r])
                if same:
                    A[same[0]], b[same[0]], ids[same[0]] = row, bound, sign * (r + 1)
                else:
                    A.append(row), b.append(bound), lam.append(0.0), ids.append(sign * (r + 1))
        A, b, lam = np.array(A), np.array(b), np.array(lam)
    ok = (ip.rows.violation(x) <= POLISH_FEAS_TOL_RAD
          and float(np.linalg.norm(hand_error(ip.base, x)[0])) <= ip.options.error_tol_m * (1 + 1e-9))
    out = ip._kkt_point(w, x, _Res(sol), polished=True) if ok else sol
    out = out if out.kkt_residual < sol.kkt_residual else sol
    return dataclasses.replace(out, hessian=H)

def _worst_violations(ip, x):
    """Per joint and side, the most violated range row (beyond 1e-12 rad): (upper rows, lower rows).

    One row per joint: a joint touching its bound does so at one sample (a tangency), and its
    neighbours, being nearly parallel, would over-determine the two parameters of the joint.
    """
    out = []
    for slack in ip.rows.slacks(x)[::-1]:
        bad = np.flatnonzero(slack < -1e-12)
        series = bad % ip.rows.n_series
        out.append(np.array([bad[series == j][np.argmin(slack[bad[series == j]])] for j in np.unique(series)],
                            dtype=int))
    return out[0], out[1]

def _newton(ip, w, H, A, b, lam, x, error_active: bool, *, max_iter: int, tol: float):
    """Chord-Newton steps on ∇f + Aᵀλ = 0, A x = b (row 0 the error bound h(x) = 0 if active)."""
    A = A.copy()

    def kkt(x, lam):
        _, grads = ip.term_gradients(x)
        c = A @ x - b
        if error_active:
            e, E = hand_error(ip.base, x, jacobian=True)
            A[0] = 2.0 * (E.T @ e)
            c[0] = float(e @ e) - ip.options.error_tol_m ** 2
        r = np.concatenate([w @ grads + A.T @ lam, c])
        stationarity = float(np.linalg.norm(r[:x.size])) / max(float(np.linalg.norm(w @ grads)), 1.0)
        scale = np.ones(c.size)  # rad for the range rows, the error bound relative to tol²
        if error_active:
            scale[0] = 1.0 / ip.options.error_tol_m ** 2
        return r, stationarity + (float(np.max(np.abs(c * scale))) if c.size else 0.0)

    r, res = kkt(x, lam)
    zero = np.zeros((A.shape[0], A.shape[0]))
    for _ in range(max_iter):
        if res <= tol:
            break
        # on orthonormal rows Q (A = Rᵀ Q): the same step, without the ill-conditioning of nearly
        # parallel active rows (a joint at its bound at t_f and a few samples before)
        Q, R = orthonormal_rows(A)
        c = solve_triangular(R, r[x.size:], trans="T") if A.shape[0] else r[x.size:]
        step = np.linalg.lstsq(np.block([[H, Q.T], [Q, zero]]), -np.concatenate([r[:x.size], c]), rcond=None)[0]
        d_lam = solve_triangular(R, step[x.size:]) if A.shape[0] else step[x.size:]
        xn, ln = x + step[:x.size], lam + d_lam
        rn, resn = kkt(xn, ln)
        if not resn < res:
            break
        x, lam, r, res = xn, ln, rn, resn
    return x, lam


@dataclass(frozen=True)
class _Res:
    """The solver summary of the SLSQP solve an :class:`InnerSolution` was polished from."""

    sol: object

    @property
    def converged(self):
        return self.sol.converged

    @property
    def iterations(self):
        return self.sol.iterations

    @property
    def n_evals(self):
        return self.sol.n_evals

    @property
    def message(self):
        return self.sol.message + "; KKT-polished"
