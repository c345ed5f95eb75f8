"""The ``reachlab-sensor-trial 1`` format: its version string, sensors, fields, units and frames.

Constants only, shared by the reader/writer (:mod:`reachlab.io.sensor_trial`), its checks
(:mod:`reachlab.io._sensor_checks`) and the synthetic-data writer; the format itself is described
in ``docs/formats.md``.
"""
from __future__ import annotations

import numpy as np

FORMAT_VERSION = "reachlab-sensor-trial 1"
REQUIRED_SENSORS = ("r_shank", "l_shank", "r_thigh", "l_thigh", "r_upper_arm", "l_upper_arm",
                    "r_forearm", "l_forearm", "t1", "l1", "sacrum")
OPTIONAL_SENSORS = ("head", "r_hand", "l_hand")
SENSORS = REQUIRED_SENSORS + OPTIONAL_SENSORS
ANGLE_FIELDS = ("azimuth", "elevation", "roll")
POSITION_FIELDS = ("x", "y", "z")
ANGLE_UNITS = ("deg", "rad")
POSITION_UNITS = ("m", "cm", "mm")
EULER_SEQUENCES = ("ZYX",)
#: Named transmitter frames → rotation taking transmitter coordinates to world (x ant, y left, z up).
TRANSMITTER_CONVENTIONS = {
    "x_anterior_y_left_z_up": np.eye(3),
    "x_anterior_y_right_z_down": np.diag([1.0, -1.0, -1.0]),
}
REQUIRED_KEYS = ("format_version", "subject", "target", "trial", "rate_hz", "angle_unit",
                 "position_unit", "euler_sequence", "transmitter_to_world")
FIXED_COLUMNS = ("Sample #", "time")


def sensor_columns(sensor: str) -> tuple[str, ...]:
    """The six column names of ``sensor``: angles (azimuth, elevation, roll) then x, y, z."""
    return tuple(f"{sensor}_{f}" for f in ANGLE_FIELDS + POSITION_FIELDS)
