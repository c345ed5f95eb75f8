"""Ground truth shared by the inverse tests: a constrained simulation with known weights (power, com)."""
from __future__ import annotations

import pytest

from reachlab.inverse.implicit import InnerProblem
from reachlab.inverse.reference import reference_from_simulation

TRUE_WEIGHTS = {"power": 0.7, "com": 0.3}
TARGET, DURATION_S = "middle", 0.575


@pytest.fixture(scope="session")
def inner(body):
    """The inner problem of the power/com mix at the middle target, neutral start."""
    return InnerProblem(body, TARGET, tuple(TRUE_WEIGHTS), duration_s=DURATION_S)


@pytest.fixture(scope="session")
def truth(inner):
    """(InnerSolution, SimulationResult) at the true weights."""
    sol = inner.solve(TRUE_WEIGHTS, polish=False)
    return sol, inner.result(sol)


@pytest.fixture(scope="session")
def true_reference(truth):
    return reference_from_simulation(truth[1], subject="S01")
