"""A simulation of a reference's reach with given weights, and its discrepancy, the duration matched.

Comparators (each single term, the paper's strategies) and held-out predictions simulate a
:class:`~reachlab.inverse.reference.Reference` with weights fixed in advance: one constrained
solve (min Error for ``None``) from the reference's start, for the duration whose own
5 %-of-peak-speed window would last the measured movement time (``duration = "window"``: first
the minimum-jerk guess, :func:`~reachlab.inverse.timing.min_jerk_window`, then once more for the
window measured on that simulation, warm-started), compared over the simulation's own window
(:func:`~reachlab.inverse.timing.own_window`).  Unlike the fit, which iterates the window to
agreement, a prediction stops after that second solve: what is left of the mismatch is part of
its D.  ``x0`` warm-starts the first solve (e.g. the fitted solution at that target) and
``solver`` is the inner solver (:meth:`~reachlab.inverse.implicit.InnerProblem.solve`); with a
``cache`` a simulation already run with the same terms, duration, weights, warm start and solver
is reused (the ``term_power`` and ``paper_power`` comparators are one simulation).

Units
-----
s; D as :mod:`reachlab.inverse.discrepancy`.
"""
from __future__ import annotations

import numpy as np

from reachlab.inverse.discrepancy import DiscrepancyWeights, discrepancy
from reachlab.inverse.implicit import InnerProblem
from reachlab.inverse.timing import first_window, matched, own_window
from reachlab.simulation.simulate import simulate


def simulate_reference(body, ref, weights: dict | None, terms=None, /, *, settings=None, duration: str = "window",
                       cache: dict | None = None, x0=None, solver: str = "slsqp"):
    """``(SimulationResult, Window)``: the constrained simulation of ``ref`` with ``weights`` (None: min Error).

    ``terms``: the inner problem's terms (default the weights' own); ``cache``: inner problems and
    their solutions, to reuse across calls with the same reference; ``x0``, ``solver``: module docstring.
    """
    window = first_window(ref, duration)
    cache = {} if cache is None else cache
    for _ in range(2 if matched(ref, duration) else 1):
        sim = _simulate(body, ref, weights, terms, window.duration_s(ref.duration_s), settings, cache, x0, solver)
        window, x0 = own_window(sim, ref, duration, body), sim.x
    return sim, window


def _simulate(body, ref, weights, terms, duration_s: float, settings, cache: dict, x0, solver: str):
    if weights is None:
        return simulate(body, ref.target_spec(), "error", settings=settings, initial_posture=ref.q0_rad,
                        duration_s=duration_s)
    key = (tuple(sorted(weights)) if terms is None else tuple(terms), duration_s)
    if key not in cache:
        cache[key] = InnerProblem(body, ref.target_spec(), key[0], settings=settings, q0=ref.q0_rad,
                                  duration_s=duration_s)
    w = cache[key].wvec(weights)
    done = ("solution", key, tuple(w.tolist()), None if x0 is None else np.asarray(x0, dtype=float).tobytes(), solver)
    if done not in cache:
        cache[done] = cache[key].result(cache[key].solve(weights, polish=False, x0=x0, solver=solver))
    return cache[done]


def predicted_discrepancy(body, ref, weights: dict | None, terms=None, /, *, settings=None,
                          dweights: DiscrepancyWeights = DiscrepancyWeights(), duration: str = "window",
                          cache: dict | None = None, x0=None, solver: str = "slsqp") -> tuple[float, object]:
    """``(D, SimulationResult)`` of :func:`simulate_reference` against ``ref`` over the simulation's own window."""
    sim, window = simulate_reference(body, ref, weights, terms, settings=settings, duration=duration, cache=cache,
                                     x0=x0, solver=solver)
    return discrepancy(sim, ref, weights=dweights, body=body, window=window), sim
