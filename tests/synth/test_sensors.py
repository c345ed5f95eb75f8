"""reachlab.synth.sensors: the sensors' published resolution is the synthetic noise."""
from __future__ import annotations

import numpy as np

from reachlab.synth.sensors import ORIENTATION_NOISE_RAD, POSITION_NOISE_M


def test_the_noise_is_the_papers_sensor_resolution():
    """Methods: "six-degree-of-freedom magnetic sensors with a spatial resolution of 1.8mm in position and 0.5deg in
    orientation" — one SD of the synthetic noise, in SI."""
    assert POSITION_NOISE_M == 1.8e-3
    assert ORIENTATION_NOISE_RAD == np.deg2rad(0.5)
