"""The optimisation problem: residual vector and its Jacobian for the two formulations.

``paper`` (Eq. 2, the adaptive weight): C = e_fᵀe_f·[1 + Σₖ λ₀ₖ Jₖ] as the squared norm of
r = e_f ⊗ s, with s = [1, √(λ₀ₖ wᵢ) uₖ(tᵢ) …].

``constrained``: minimise f = Σₖ λ₀ₖ Jₖ subject to ‖e_f‖ ≤ 2 mm and the joint ranges at
every sample.  :func:`constrained_callables` hands f (with ∇f = 2Sᵀs, a value-only f and the
Gauss-Newton matrix 2SᵀS), e_f with ∂e_f/∂x and the ranges as linear rows (:func:`range_rows`)
to :func:`reachlab.simulation.constrained.solve_constrained`; ``residual`` and
``normal_equations`` are the paper form's.

Jacobians are analytic (chained through Pinocchio's derivatives, see
:mod:`~reachlab.simulation.evaluate`) or, with ``jacobian="fd"``, forward finite differences of
the residual on the 1 ms grid (the paper's parameter perturbation).

Units
-----
SI; residuals in m·(1 or √(λJ)).
"""
from __future__ import annotations

import hashlib
import inspect
import threading
import warnings
from collections import OrderedDict
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp

from reachlab.body import pinocchio_backend as backend
from reachlab.body.forward_kinematics import landmarks_and_coms, whole_body_com
from reachlab.errors import ParameterError, ReachlabError
from reachlab.simulation.evaluate import Evaluation
from reachlab.simulation.kkt import LinearRows
from reachlab.simulation.quadrature import Grid, uniform


@dataclass(frozen=True, eq=False)
class Problem:
    """Everything a residual evaluation needs."""

    body: object
    controller: object
    target: np.ndarray
    terms: tuple
    lambda0: tuple
    grid: Grid                 # integration grid of the integral terms
    final_grid: Grid           # t_f only, weight 1 (final-value terms, the hand error)
    data: object = field(repr=False)
    com0: np.ndarray = field(repr=False)
    _basis: dict = field(default_factory=dict, repr=False)
    _recent: OrderedDict = field(default_factory=OrderedDict, repr=False)   # x bytes → _pieces (with Jacobians)

    def basis(self, grid, deriv: int) -> np.ndarray:
        """Controller basis on ``grid`` (memoised per grid and derivative order)."""
        key = (grid.kind, grid.t.size, float(grid.t[0]), float(grid.t[-1]), deriv)
        if key not in self._basis:
            self._basis[key] = self.controller.basis(grid.t, deriv)
        return self._basis[key]

    @classmethod
    def create(cls, body, controller, target, terms, lambda0, grid):
        q0 = controller.q0[None]
        _, seg = landmarks_and_coms(body, q0, ())
        final = Grid(np.array([controller.duration_s]), np.array([1.0]), "final")
        return cls(body, controller, np.asarray(target, float), tuple(terms), tuple(float(v) for v in lambda0),
                   grid, final, backend.create_data(body.model), whole_body_com(body, seg)[0])


def _where(term) -> str:
    """How a term is named in messages: its name, class and (for plug-ins) the file it came from."""
    cls = type(term)
    try:
        src = inspect.getsourcefile(cls)
    except TypeError:
        src = None
    builtin = cls.__module__.startswith("reachlab.")
    return f"cost term {getattr(term, 'name', '?')!r} ({cls.__qualname__}" + ("" if builtin or not src else f" in {src}") + ")"


def _call(term, method: str, ev):
    """``term.<method>(ev)``, with anything the plug-in raises reported as one line naming it."""
    try:
        return getattr(term, method)(ev)
    except ReachlabError:
        raise
    except Exception as exc:  # a plug-in's own failure: name it, the method and the reason
        raise ParameterError(f"{_where(term)}: {method}() raised {type(exc).__name__}: {exc}") from exc


def term_values(term, ev) -> np.ndarray:
    """The residuals ``u`` of one term on ``ev``'s grid as ``(N, m)``; a wrong shape or NaN names the term."""
    n = ev.t.size
    raw = _call(term, "u", ev)
    try:
        u = np.asarray(raw, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ParameterError(f"{_where(term)}: u() must return a float array of shape (N, m) with N = {n}, "
                             f"got {type(raw).__name__} ({exc})") from None
    if u.ndim not in (1, 2) or u.shape[0] != n:
        raise ParameterError(f"{_where(term)}: u() must return shape (N, m) with N = {n} samples of the "
                             f"{ev.grid.kind} grid, got shape {u.shape}")
    if not np.all(np.isfinite(u)):
        raise ParameterError(f"{_where(term)}: u() returned {int(np.count_nonzero(~np.isfinite(u)))} non-finite "
                             f"value(s) (NaN or inf) on the {ev.grid.kind} grid; expected finite residuals")
    return u.reshape(n, -1)


_WARNED: set = set()


def chain_partials(partials: dict, ev) -> np.ndarray:
    """∂u/∂x ``(N, m, n)`` from a term's partials ``{variable: (N, m, dim)}`` chained through ``ev``'s Jacobians;
    a 2-D partial ``(N, dim)`` is diagonal (u_i depends on variable_i only): it scales the Jacobian's rows."""
    return sum(p[..., None] * ev.jacobian(var) if p.ndim == 2 else np.matmul(p, ev.jacobian(var))
               for var, p in partials.items())


def _term_jacobian(term, ev, problem):
    """∂u/∂x ``(N, m, n)`` of one term: chained partials, or numerical if it gives none."""
    partials = _call(term, "partials", ev) if hasattr(term, "partials") else None
    if partials is not None:
        return chain_partials(partials, ev)
    if term.name not in _WARNED:
        warnings.warn(f"cost term {term.name!r} gives no partial derivatives: differentiating it numerically",
                      stacklevel=3)
        _WARNED.add(term.name)
    u0 = term_values(term, ev)
    out = np.empty(u0.shape + (ev.x.size,))
    for i in range(ev.x.size):
        h = 1e-7 * max(1.0, abs(ev.x[i]))
        xp = ev.x.copy()
        xp[i] += h
        out[..., i] = (term_values(term, Evaluation(problem, xp, ev.grid, jacobian=False)) - u0) / h
    return out


def term_rows(problem, ev_int, ev_fin, *, jacobian: bool):
    """Weighted rows ``s_k`` (and ``S_k``) and the values ``J_k`` of every cost term."""
    rows, jacs, values = [], [], []
    for term, lam in zip(problem.terms, problem.lambda0):
        ev = ev_fin if term.kind == "final" else ev_int
        u = term_values(term, ev)
        w = ev.grid.w
        values.append(float(np.sum(w[:, None] * u * u)))
        scale = np.sqrt(lam * w)[:, None]
        rows.append((scale * u).ravel())
        if jacobian:
            du = _term_jacobian(term, ev, problem).reshape(ev.t.size, u.shape[1], -1)
            jacs.append((scale[..., None] * du).reshape(-1, du.shape[-1]))
    return rows, jacs, values


def evaluate_terms(problem, x, grid=None, *, known=None) -> dict[str, float]:
    """J_k of every term at ``x`` (on ``grid``, default the problem's); ``known``: values at ``x`` on
    ``grid`` already computed (:data:`~reachlab.simulation.evaluate.KNOWN`, e.g. from inverse dynamics)."""
    ev = Evaluation(problem, x, grid or problem.grid, jacobian=False, known=known)
    ev_f = Evaluation(problem, x, problem.final_grid, jacobian=False)
    return dict(zip((t.name for t in problem.terms), term_rows(problem, ev, ev_f, jacobian=False)[2]))


def unweighted_terms(body, controller, target, terms, x, *, dt_s: float) -> dict[str, float]:
    """J_k of ``terms`` (λ₀ = 1) at parameters ``x``, on the uniform ``dt_s`` grid (the reporting grid)."""
    probe = Problem.create(body, controller, target, terms, [1.0] * len(terms), uniform(controller.duration_s, dt_s))
    return evaluate_terms(probe, x)


def hand_error(problem, x, *, jacobian: bool = False):
    """Final hand error e_f (3,) and optionally ∂e_f/∂x (3, n)."""
    ev = Evaluation(problem, x, problem.final_grid, jacobian=jacobian)
    e = ev.hand[0] - problem.target
    return (e, ev.d_hand[0]) if jacobian else (e, None)


_RECENT = 2
"""Evaluations with Jacobians on the problem's grid kept per problem: the last accepted iterate is
evaluated again by the stop test's neighbours (the uniqueness test at the reported x, the
constrained objective's gradient after its value) — the same numbers, so not recomputed."""


def pieces(problem, x, grid, jacobian: bool):
    """Hand error e (and E = ∂e/∂x), and the weighted term rows (and their Jacobians).

    With Jacobians on the problem's own grid the result is shared with later calls at the same x
    (:data:`_RECENT`); callers must not modify it.
    """
    x = np.asarray(x, dtype=float)
    key = x.tobytes() if grid is None and jacobian else None
    if key is not None and key in problem._recent:
        return problem._recent[key]
    ev_int = Evaluation(problem, x, grid or problem.grid, jacobian=jacobian)
    ev_fin = Evaluation(problem, x, problem.final_grid, jacobian=jacobian)
    e = ev_fin.hand[0] - problem.target
    E = ev_fin.d_hand[0] if jacobian else None
    rows, jacs, _ = term_rows(problem, ev_int, ev_fin, jacobian=jacobian)
    if key is not None:
        problem._recent[key] = (e, E, rows, jacs)
        if len(problem._recent) > _RECENT:
            problem._recent.popitem(last=False)
    return e, E, rows, jacs


def stacked_pieces(problem, x):
    """(e, E, s, S): :func:`pieces` with Jacobians on the problem's grid, the term rows stacked into one vector s
    and their Jacobians into S ``(len(s), n)``."""
    e, E, rows, jacs = pieces(problem, x, None, True)
    s = np.concatenate(rows) if rows else np.zeros(0)
    S = np.vstack(jacs) if jacs else np.zeros((0, np.size(x)))
    return e, E, s, S


def residual(problem, x, *, jacobian: bool = True, grid=None):
    """Residual vector r = e ⊗ s (and Jacobian J, or None) with ‖r‖² the paper's objective (Eq. 2)."""
    e, E, rows, jacs = pieces(problem, x, grid, jacobian)
    s = np.concatenate([[1.0], *rows])
    r = np.outer(e, s).ravel()
    if not jacobian:
        return r, None
    S = np.vstack([np.zeros((1, x.size)), *jacs])
    Jr = E[:, None, :] * s[None, :, None] + e[:, None, None] * S[None, :, :]
    return r, Jr.reshape(-1, x.size)


def normal_equations(problem, x):
    """(C, Jᵀr, JᵀJ) with the analytic Jacobian, exploiting the product structure r = e ⊗ s.

    For the paper's form JᵀJ = (EᵀE)(sᵀs) + (eᵀe)(SᵀS) + (Eᵀe)(Sᵀs)ᵀ + (Sᵀs)(Eᵀe)ᵀ and
    Jᵀr = (Eᵀe)(sᵀs) + (eᵀe)(Sᵀs), with E = ∂e/∂x and S = ∂s/∂x.
    """
    e, E, s, S = stacked_pieces(problem, x)
    ee, ss = float(e @ e), float(s @ s)
    Ee, Ss = E.T @ e, S.T @ s
    ss1 = 1.0 + ss  # the leading 1 of s
    A = (E.T @ E) * ss1 + ee * (S.T @ S) + np.outer(Ee, Ss) + np.outer(Ss, Ee)
    return ee * ss1, Ee * ss1 + ee * Ss, A


def fd_model(problem, *, grid=None):
    """``model(x) -> (C, g, A)`` with a forward-difference Jacobian (the paper's perturbation)."""
    def model(x):
        r0, _ = residual(problem, x, jacobian=False, grid=grid)
        J = np.empty((r0.size, x.size))
        for i in range(x.size):
            h = 1.5e-8 * max(1.0, abs(x[i]))
            xp = x.copy()
            xp[i] += h
            J[:, i] = (residual(problem, xp, jacobian=False, grid=grid)[0] - r0) / h
        return float(r0 @ r0), J.T @ r0, J.T @ J
    return model


def analytic_model(problem):
    """``model(x) -> (C, g, A)`` with the analytic Jacobian."""
    return lambda x: normal_equations(problem, x)


# --- the constrained formulation as callables for solve_constrained --------------------------
_ROWS: OrderedDict = OrderedDict()   # content key → LinearRows, a small LRU (per process)
_ROWS_LOCK = threading.Lock()
_ROWS_CACHE_SIZE = 4


def range_rows(projector):
    """The joint ranges at every sample as linear rows ``lower ≤ G x ≤ upper``.

    θ_j(t_k) is affine in x: θ(t_k) = θ(t_k; x = 0) + G x, with row ``k·n_dof + j`` for DoF j
    at sample k.  ∂θ_j(t_k)/∂X[b, j] = basis[k, b] (the controller's layout), so G is the
    basis spread over the DoFs, kron(basis, I), exactly.  Rows at t = 0 are zero; rows at t_f
    hold θ_f alone (the solver turns those into bounds).

    The rows (~25 000 × 72, and their CSR form) depend only on the basis, the ranges and θ₀, and
    building them costs more than a paper simulation's solve: the last few are kept (read-only)
    and shared by every simulation, uniqueness test and tie-break with the same ones.

    Returns
    -------
    :class:`~reachlab.simulation.kkt.LinearRows` (G (K·n_dof, n), lower, upper,
    ``n_series = n_dof``; read-only arrays); it unpacks as ``G, lower, upper = rows.G, rows.lower,
    rows.upper``.

    Units
    -----
    rad.
    """
    ctrl, basis = projector.ctrl, np.ascontiguousarray(projector.basis, dtype=float)
    key = hashlib.sha256(b"".join(np.ascontiguousarray(a, dtype=float).tobytes() for a in
                                  (basis, projector.lower, projector.upper, ctrl.q0))).hexdigest()
    key = (key, basis.shape, ctrl.n_dof)
    with _ROWS_LOCK:
        rows = _ROWS.get(key)
        if rows is not None:
            _ROWS.move_to_end(key)
            return rows
    rows = _build_range_rows(ctrl, basis, projector.lower, projector.upper)
    with _ROWS_LOCK:
        _ROWS[key] = rows
        if len(_ROWS) > _ROWS_CACHE_SIZE:
            _ROWS.popitem(last=False)
    return rows


def _build_range_rows(ctrl, basis, lower, upper):
    """:func:`range_rows` computed: G = kron(basis, I) built sparse, then densified once."""
    offset = ctrl.from_basis(np.zeros(ctrl.n_params), basis).ravel()   # (1 − s)θ₀ per row
    S = sp.kron(sp.csr_matrix(basis), sp.identity(ctrl.n_dof, format="csr"), format="csr")
    S.eliminate_zeros()
    S.sort_indices()
    k = basis.shape[0]
    rows = LinearRows.create(LinearRows(S.toarray(), np.tile(lower, k) - offset, np.tile(upper, k) - offset,
                                        n_series=ctrl.n_dof), ctrl.n_params)
    for a in (rows.G, rows.lower, rows.upper, S.data, S.indices, S.indptr):
        a.flags.writeable = False
    return rows.with_sparse(S)


class _ConstrainedObjective:
    """f = Σₖ λ₀ₖ Jₖ and ∇f = 2 Sᵀs (call), f alone (``value``), 2 SᵀS (``gauss_newton``).

    The last full evaluation is kept: the error e_f, ∂e_f/∂x and S at that x come with it.
    """

    def __init__(self, problem):
        self.problem, self._key, self._last = problem, None, None

    def _full(self, x):
        x = np.asarray(x, dtype=float)
        key = x.tobytes()
        if key != self._key:
            e, E, s, S = stacked_pieces(self.problem, x)
            self._key, self._last = key, (float(s @ s), 2.0 * (S.T @ s), e, E, S)
        return self._last

    def __call__(self, x):
        return self._full(x)[:2]

    def value(self, x) -> float:
        if np.asarray(x, dtype=float).tobytes() == self._key:
            return self._last[0]
        _, _, rows, _ = pieces(self.problem, x, None, False)
        return float(sum(r @ r for r in rows))

    def gauss_newton(self, x) -> np.ndarray:
        S = self._full(x)[4]
        return 2.0 * (S.T @ S)

    def error(self, x):
        """(e_f, ∂e_f/∂x): from the last full evaluation if at the same x (free), else computed."""
        if np.asarray(x, dtype=float).tobytes() == self._key:
            return self._last[2], self._last[3]
        return hand_error(self.problem, x, jacobian=True)


def constrained_callables(problem, projector):
    """``(objective, error, linear)`` for :func:`reachlab.simulation.constrained.solve_constrained`.

    ``objective(x) -> (f, ∇f)`` with f = Σₖ λ₀ₖ Jₖ (integral terms on ``problem.grid``, final
    terms at t_f) — also ``objective.value(x)`` (f alone, ~8× cheaper) and
    ``objective.gauss_newton(x)`` (2 SᵀS), which the solver uses when present;
    ``error(x) -> (e_f, ∂e_f/∂x)``; ``linear`` = :func:`range_rows` of ``projector`` (the
    ranges at every sample of the projector's grid).

    Units
    -----
    f in Σ λ₀J (dimensionless with the presets); e_f in m; ranges in rad.
    """
    objective = _ConstrainedObjective(problem)
    return objective, objective.error, range_rows(projector)
