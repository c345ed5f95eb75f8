"""A simulation of a reference's reach with given weights, and its discrepancy, the duration matched.

Comparators (each single term, the paper's strategies) and held-out predictions simulate a
:class:`~reachlab.inverse.reference.Reference` with weights fixed in advance: one constrained
solve (min Error for ``None``) from the reference's start, for the duration whose own
5 %-of-peak-speed window would last the measured movement time (:data:`~reachlab.inverse.timing.MIN_JERK`
first guess, ``duration = "window"``), compared over the simulation's own window
(:func:`~reachlab.inverse.timing.own_window`).  Unlike the fit, which iterates the window to
agreement, a prediction is one solve: its window can differ a little from the first guess, and
that mismatch is part of its D.

Units
-----
s; D as :mod:`reachlab.inverse.discrepancy`.
"""
from __future__ import annotations

from reachlab.inverse.discrepancy import DiscrepancyWeights, discrepancy
from reachlab.inverse.implicit import InnerProblem
from reachlab.inverse.timing import first_window, own_window
from reachlab.simulation.simulate import simulate


def simulate_reference(body, ref, weights: dict | None, terms=None, /, *, settings, duration: str = "measured",
                       cache: dict | None = None):
    """``(SimulationResult, Window)``: the constrained simulation of ``ref`` with ``weights`` (None: min Error).

    ``terms``: the inner problem's terms (default the weights' own); ``cache``: inner problems by
    (terms, duration) to reuse across calls with the same reference.
    """
    duration_s = first_window(ref, duration).duration_s(ref.duration_s)
    if weights is None:
        sim = simulate(body, ref.target_spec(), "error", settings=settings, initial_posture=ref.q0_rad,
                       duration_s=duration_s)
    else:
        key = (tuple(sorted(weights)) if terms is None else tuple(terms), duration_s)
        cache = {} if cache is None else cache
        if key not in cache:
            cache[key] = InnerProblem(body, ref.target_spec(), key[0], settings=settings, q0=ref.q0_rad,
                                      duration_s=duration_s)
        sim = cache[key].result(cache[key].solve(weights, polish=False))
    return sim, own_window(sim, ref, duration)


def predicted_discrepancy(body, ref, weights: dict | None, terms=None, /, *, settings,
                          dweights: DiscrepancyWeights = DiscrepancyWeights(), duration: str = "measured",
                          cache: dict | None = None) -> tuple[float, object]:
    """``(D, SimulationResult)`` of :func:`simulate_reference` against ``ref`` over the simulation's own window."""
    sim, window = simulate_reference(body, ref, weights, terms, settings=settings, duration=duration, cache=cache)
    return discrepancy(sim, ref, weights=dweights, body=body, window=window), sim
