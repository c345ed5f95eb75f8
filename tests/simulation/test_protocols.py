"""reachlab.simulation.protocols: the cost-term Protocols hold for the built-in terms, not for other objects."""
from __future__ import annotations

from reachlab.simulation.costs import REGISTRY
from reachlab.simulation.evaluate import VARIABLES
from reachlab.simulation.protocols import TERM_KINDS, VARIABLE_DIMS, CostTerm, DifferentiableCostTerm


def test_built_in_terms_satisfy_the_protocols():
    for cls in REGISTRY.values():
        term = cls()
        assert isinstance(term, CostTerm) and isinstance(term, DifferentiableCostTerm) and term.kind in TERM_KINDS


def test_a_term_without_partials_is_a_cost_term_only():
    class Plain:
        name, kind = "plain", "integral"

        def u(self, ev):
            return ev.tau
    assert isinstance(Plain(), CostTerm) and not isinstance(Plain(), DifferentiableCostTerm)
    assert not isinstance(object(), CostTerm)


def test_the_variables_are_the_evaluations():
    assert tuple(VARIABLE_DIMS) == VARIABLES
