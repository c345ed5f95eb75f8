"""A weighted mix of cost terms: min Σ wₖ Jₖ/Jₖ⁰ subject to ‖e_f‖ ≤ tol and the ranges.

The building block of inverse optimal control (``reachlab fit``) and of synthetic cohorts with
known weights (``reachlab synth --from-weights``).  Each term is normalised by its value Jₖ⁰ at
the min Error solution of the same body, target, start posture and duration (the paper's rule
λ₀ = 1/J(min Error)), so weights on the simplex (w ≥ 0, Σw = 1) are comparable between terms.

Units
-----
Weights dimensionless; Jₖ⁰ in each term's unit (see :mod:`reachlab.simulation.costs`).
"""
from __future__ import annotations

import dataclasses
from collections.abc import Mapping

import numpy as np

from reachlab.body.targets import target_position
from reachlab.errors import ParameterError
from reachlab.settings import SimulationSettings
from reachlab.simulation.controller import PolynomialController
from reachlab.simulation.costspec import cost_of_terms
from reachlab.simulation.problem import unweighted_terms
from reachlab.simulation.simulate import simulate, untied

#: weights below this are treated as zero (the term is dropped from the cost)
ZERO_WEIGHT = 1e-12


def check_weights(weights: Mapping[str, float], /, *, where: str = "weights") -> dict[str, float]:
    """``weights`` as ``{term: w}`` on the simplex (each w ≥ 0 and finite, Σw = 1 within 1e-9).

    Raises
    ------
    ParameterError
        Empty, a negative or non-finite weight, or a sum other than 1 (names the weights).
    """
    if not isinstance(weights, Mapping) or not weights:
        raise ParameterError(f"{where}: expected a mapping term → weight with at least one term, got {weights!r}")
    out = {}
    for term, w in weights.items():
        if isinstance(w, bool) or not isinstance(w, (int, float, np.floating)) or not np.isfinite(w) or w < 0:
            raise ParameterError(f"{where}[{term!r}]: expected a finite weight ≥ 0, got {w!r}")
        out[str(term)] = float(w)
    total = sum(out.values())
    if abs(total - 1.0) > 1e-9:
        raise ParameterError(f"{where}: expected weights summing to 1 (the simplex), got sum {total:.6g} for {out}")
    return out


def term_normalisers(body, target, terms, /, *, settings: SimulationSettings | None = None,
                     initial_posture=None, duration_s: float | None = None) -> dict[str, float]:
    """Jₖ⁰: each term's value at the min Error solution (start 0), on the 1 ms reporting grid.

    ``target`` is a target name or a (3,) position (then ``duration_s`` is required), as in
    :func:`reachlab.simulation.simulate.simulate`.

    Raises
    ------
    ParameterError
        An unknown term, or a term that is zero at the min Error solution (it cannot be normalised).
    """
    settings = settings or SimulationSettings()
    objs = cost_of_terms(terms).objects()
    base = simulate(body, target, "error", settings=untied(settings), initial_posture=initial_posture,
                    duration_s=duration_s)
    q0 = np.zeros(body.n_dof) if initial_posture is None else np.asarray(initial_posture, dtype=float)
    pos = target_position(body, target, plane=settings.target_plane) if isinstance(target, str) else target
    ctrl = PolynomialController(base.controller.duration_s, q0, settings.order)
    values = unweighted_terms(body, ctrl, pos, objs, base.x, dt_s=settings.dt_s)
    for name, v in values.items():
        if not (np.isfinite(v) and v > 0):
            raise ParameterError(f"term {name!r}: expected a positive value at the min Error solution to normalise "
                                 f"by, got {v!r}")
    return values


def simulate_weighted(body, target, weights: Mapping[str, float], /, *, normalisers: Mapping[str, float],
                      settings: SimulationSettings | None = None, initial_posture=None,
                      duration_s: float | None = None, start: int = 0, x0=None):
    """The constrained simulation minimising Σ wₖ Jₖ/Jₖ⁰ (terms with w = 0 dropped).

    ``x0``: warm-start parameters (see :func:`reachlab.simulation.simulate.simulate`).

    Returns
    -------
    SimulationResult
        With ``cost`` the ``+``-joined terms kept and ``lambda0`` = wₖ/Jₖ⁰.

    Raises
    ------
    ParameterError
        Weights not on the simplex, or a term without a normaliser.
    """
    w = check_weights(weights)
    missing = sorted(set(w) - set(normalisers))
    if missing:
        raise ParameterError(f"normalisers: expected a value for every weighted term, missing {missing}")
    kept = {t: v for t, v in w.items() if v > ZERO_WEIGHT}
    settings = dataclasses.replace(settings or SimulationSettings(), formulation="constrained",
                                   lambda0={t: v / float(normalisers[t]) for t, v in kept.items()})
    cost = cost_of_terms(kept, lambda0=settings.lambda0)
    return simulate(body, target, cost, settings=settings, initial_posture=initial_posture,
                    duration_s=duration_s, start=start, x0=x0)
