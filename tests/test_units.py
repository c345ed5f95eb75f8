"""reachlab.units: the one place for degrees, mm and cm — exact factors, round trips, clear errors."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from reachlab import units
from reachlab.errors import ParameterError


def test_exact_factors():
    assert units.deg_to_rad(180.0) == math.pi and units.rad_to_deg(math.pi) == 180.0
    assert units.m_to_mm(1.0) == 1000.0 and units.mm_to_m(25.0) == 0.025 and units.m_to_cm(0.5) == 50.0
    assert (units.length_factor("m"), units.length_factor("cm"), units.length_factor("mm")) == (1.0, 0.01, 0.001)
    assert units.angle_factor("rad") == 1.0 and units.angle_factor("Deg") == math.pi / 180


@given(st.floats(-1e6, 1e6, allow_nan=False))
def test_round_trips(x):
    assert units.rad_to_deg(units.deg_to_rad(x)) == pytest.approx(x, rel=1e-12, abs=1e-12)
    assert units.mm_to_m(units.m_to_mm(x)) == pytest.approx(x, rel=1e-12, abs=1e-12)


def test_arrays_in_arrays_out():
    np.testing.assert_allclose(units.deg_to_rad([0, 90, -90]), [0, math.pi / 2, -math.pi / 2])


@pytest.mark.parametrize("fn, bad", [(units.length_factor, "inch"), (units.angle_factor, "grad")])
def test_unknown_units_name_what_is_expected(fn, bad):
    with pytest.raises(ParameterError, match=rf"expected one of \[.*\], got '{bad}'"):
        fn(bad)
