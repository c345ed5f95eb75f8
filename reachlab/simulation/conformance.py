"""``check_cost(MyCost())``: the conformance check any cost term (built-in or plug-in) can run.

In the spirit of scikit-learn's ``check_estimator``: the term is evaluated on a real
trajectory of the paper's averaged subject (a seeded random polynomial motion, Gauss-Legendre
nodes, Pinocchio's dynamics) and checked for

1. the protocol (:class:`~reachlab.simulation.protocols.CostTerm`): a non-empty ``name``, a
   ``kind`` in :data:`~reachlab.simulation.protocols.TERM_KINDS`, a callable ``u``;
2. ``u(ev)``: a finite ``(N, m)`` float array on the grid's N nodes;
3. determinism: the same ``u`` on a fresh evaluation of the same motion, and from a pickled
   copy (runs are computed in worker processes);
4. ``partials(ev)``, if the term gives them: known variables, shapes ``(N, m, dim)`` or diagonal
   ``(N, m)``, finite, and the chained gradient equal to central finite differences of ``u``
   along :data:`N_DIRECTIONS` random directions in parameter space (relative error ≤ ``rtol``).

Every failed check is listed in one :class:`CostCheckError`; a conforming term gives a
:class:`CostCheck` summary.

Units
-----
``u`` in the term's unit; the gradient error is relative (dimensionless).
"""
from __future__ import annotations

import pickle
from dataclasses import dataclass

import numpy as np

from reachlab.body.anthropometry import Subject
from reachlab.body.model import build_body
from reachlab.body.targets import target_position
from reachlab.errors import ParameterError
from reachlab.simulation.controller import PolynomialController
from reachlab.simulation.evaluate import Evaluation
from reachlab.simulation.problem import Problem, chain_partials, term_values
from reachlab.simulation.protocols import TERM_KINDS, VARIABLE_DIMS
from reachlab.simulation.quadrature import gauss_legendre

#: random directions of the finite-difference gradient check, and its step (× the motion's scale)
N_DIRECTIONS, FD_STEP = 3, 1e-6
#: the check's motion: duration s, polynomial order, Gauss-Legendre nodes, parameter scale
DURATION_S, ORDER, NODES, SCALE = 0.575, 6, 12, 0.1


class CostCheckError(ParameterError):
    """A cost term failed the conformance check (the message lists every failed check)."""


@dataclass(frozen=True)
class CostCheck:
    """What :func:`check_cost` found for a conforming term.

    Attributes
    ----------
    name, kind : the term's.
    n_outputs : ``m``, the columns of ``u``.
    has_partials : whether it gives analytic partials (else it is differentiated numerically).
    gradient_error : the largest relative error of the chained gradient against finite
        differences (NaN without partials).
    """

    name: str
    kind: str
    n_outputs: int
    has_partials: bool
    gradient_error: float


_BODY: list = []


def _problem(term, body):
    if body is None:
        if not _BODY:
            _BODY.append(build_body(Subject(mass_kg=68.59, height_m=1.6912, sex="mixed")))
        body = _BODY[0]
    ctrl = PolynomialController(DURATION_S, np.zeros(body.n_dof), ORDER)
    return Problem.create(body, ctrl, target_position(body, "middle"), [term], [1.0],
                          gauss_legendre(DURATION_S, NODES))


def _evaluation(problem, term, x, *, jacobian: bool = False):
    grid = problem.final_grid if term.kind == "final" else problem.grid
    return Evaluation(problem, x, grid, jacobian=jacobian)


def _protocol(term) -> list[str]:
    bad = []
    if not isinstance(getattr(term, "name", None), str) or not term.name:
        bad.append(f"name: expected a non-empty str, got {getattr(term, 'name', None)!r}")
    if getattr(term, "kind", None) not in TERM_KINDS:
        bad.append(f"kind: expected one of {TERM_KINDS}, got {getattr(term, 'kind', None)!r}")
    if not callable(getattr(term, "u", None)):
        bad.append("u: expected a method u(ev) returning an (N, m) array")
    if hasattr(term, "partials") and not callable(term.partials):
        bad.append("partials: expected a method partials(ev) returning {variable: array}")
    return bad


def _determinism(term, problem, x, u) -> list[str]:
    bad = []
    if not np.array_equal(term_values(term, _evaluation(problem, term, x)), u):
        bad.append("determinism: u differs between two evaluations of the same motion")
    try:
        copy = pickle.loads(pickle.dumps(term))
    except Exception as exc:  # any pickling failure is the finding
        return bad + [f"pickle: the term cannot be pickled for worker processes ({type(exc).__name__}: {exc})"]
    if not np.array_equal(term_values(copy, _evaluation(problem, copy, x)), u):
        bad.append("pickle: a pickled copy of the term gives a different u")
    return bad


def _partials_shape(var, p, n, m) -> str | None:
    if var not in VARIABLE_DIMS:
        return f"partials: unknown variable {var!r}; expected some of {sorted(VARIABLE_DIMS)}"
    dim = VARIABLE_DIMS[var]
    if p.shape not in ((n, m, dim), (n, m)) or (p.ndim == 2 and m != dim):
        return (f"partials[{var!r}]: expected shape ({n}, {m}, {dim})" + (f" or diagonal ({n}, {m})" if m == dim else "")
                + f", got {p.shape}")
    if not np.all(np.isfinite(p)):
        return f"partials[{var!r}]: {int(np.count_nonzero(~np.isfinite(p)))} non-finite value(s)"
    return None


def _gradient(term, problem, x, u, rtol: float, rng) -> tuple[list[str], float]:
    """Chained partials · Jacobians against central differences of u along random directions."""
    ev = _evaluation(problem, term, x, jacobian=True)
    raw = term.partials(ev)
    if not isinstance(raw, dict):
        return [f"partials: expected a dict {{variable: array}}, got {type(raw).__name__}"], np.nan
    n, m = u.shape
    parts = {var: np.asarray(p, dtype=float) for var, p in raw.items()}
    bad = [msg for var, p in parts.items() if (msg := _partials_shape(var, p, n, m))]
    if bad:
        return bad, np.nan
    jac = chain_partials(parts, ev)
    worst = 0.0
    for _ in range(N_DIRECTIONS):
        d = rng.normal(size=x.size)
        h = FD_STEP / np.linalg.norm(d)
        fd = (term_values(term, _evaluation(problem, term, x + h * d))
              - term_values(term, _evaluation(problem, term, x - h * d))) / (2 * h)
        an = np.zeros_like(u) + (jac @ d if np.ndim(jac) else 0.0)
        worst = max(worst, float(np.max(np.abs(an - fd)) / max(np.max(np.abs(fd)), np.max(np.abs(an)), 1e-12)))
    if worst > rtol:
        return [f"partials: the chained gradient differs from finite differences of u by {worst:.2e} (relative; "
                f"expected ≤ {rtol:g}): a partial has a wrong sign, factor or variable"], worst
    return [], worst


def check_cost(term, /, *, body=None, seed: int = 0, rtol: float = 1e-4) -> CostCheck:
    """Check that ``term`` behaves as a reachlab cost term (module docstring); raise listing what fails.

    Parameters
    ----------
    term : a cost-term object (built-in or plug-in).
    body : the body to evaluate it on (default: the paper's averaged subject).
    seed : seed of the random motion and directions (the check is deterministic).
    rtol : bound on the relative gradient error.

    Returns
    -------
    CostCheck

    Raises
    ------
    CostCheckError
        One line per failed check, naming the term.

    Examples
    --------
    >>> from reachlab.simulation.costs import JointPower
    >>> check_cost(JointPower()).has_partials
    True
    >>> class Broken(JointPower):
    ...     def partials(self, ev):
    ...         return {"tau": ev.qd, "qd": -ev.tau}   # a sign slip
    >>> check_cost(Broken())   # (a class typed in a session cannot be pickled either: also listed)
    Traceback (most recent call last):
    ...
    reachlab.simulation.conformance.CostCheckError: cost term 'power' (Broken) fails 2 checks: pickle: ...; partials: the chained gradient differs ...
    """
    who = f"cost term {getattr(term, 'name', '?')!r} ({type(term).__qualname__})"
    bad = _protocol(term)
    if bad:
        raise CostCheckError(f"{who} fails {len(bad)} check(s): " + "; ".join(bad))
    rng = np.random.default_rng(seed)
    problem = _problem(term, body)
    x = rng.normal(scale=SCALE, size=problem.controller.n_params)
    try:
        u = term_values(term, _evaluation(problem, term, x))
    except ParameterError as exc:
        raise CostCheckError(f"{who} fails 1 check: u: {exc}") from None
    bad = _determinism(term, problem, x, u)
    worst = np.nan
    if hasattr(term, "partials"):
        found, worst = _gradient(term, problem, x, u, rtol, rng)
        bad += found
    if bad:
        raise CostCheckError(f"{who} fails {len(bad)} check{'s' if len(bad) > 1 else ''}: " + "; ".join(bad))
    return CostCheck(term.name, term.kind, int(u.shape[1]), hasattr(term, "partials"), float(worst))
