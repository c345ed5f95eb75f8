"""Predictive simulation: polynomial controller, cost terms, optimiser (paper, Methods).

:func:`check_cost` checks that a cost term (built-in or plug-in) conforms to
:class:`CostTerm` and behaves (shapes, finiteness, gradient, determinism, picklability).
"""
from reachlab.simulation.conformance import CostCheck, CostCheckError, check_cost
from reachlab.simulation.protocols import CostTerm, DifferentiableCostTerm

__all__ = ["CostCheck", "CostCheckError", "CostTerm", "DifferentiableCostTerm", "check_cost"]
