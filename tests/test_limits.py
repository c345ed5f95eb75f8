"""reachlab.limits: the body-size bounds, pinned (the subjects reader and the body model share them)."""
from __future__ import annotations

import pytest

from reachlab import limits
from reachlab.body.anthropometry import PlausibilityWarning, Subject
from reachlab.errors import ParameterError


def test_the_published_bounds():
    assert limits.MASS_LIMITS_KG == (0.0, 500.0) and limits.HEIGHT_LIMITS_M == (0.0, 3.0)
    assert limits.MASS_PLAUSIBLE_KG == (20.0, 250.0) and limits.HEIGHT_PLAUSIBLE_M == (1.0, 2.3)
    assert limits.MAX_HAND_LOAD_KG == 100.0


def test_the_body_model_uses_them_at_the_boundaries():
    with pytest.raises(ParameterError):
        Subject(mass_kg=500.1, height_m=1.7)
    with pytest.warns(PlausibilityWarning):
        Subject(mass_kg=250.5, height_m=1.7)
    with pytest.warns(PlausibilityWarning):
        Subject(mass_kg=70.0, height_m=0.99)
