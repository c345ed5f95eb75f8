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

# Physical bounds of the recorded values (SI, after unit conversion); see docs/formats.md.
#: |angle| beyond this (10 full turns, 3600 deg) is impossible: the device reports angles within
#: one turn (azimuth/roll +/-180 deg, elevation +/-90 deg) and even an unwrapped export of a
#: body-worn sensor stays within a few turns → error.
MAX_ABS_ANGLE_RAD = 10 * 2 * np.pi
#: Distance of a sensor from the transmitter (norm of x, y, z) beyond this is impossible: magnetic
#: trackers reach ~1-4 m (extended-range transmitter), a lab is < 100 m across → error.
MAX_ABS_POSITION_M = 100.0
#: Sample-to-sample angular rate of a sensor (angle of the relative rotation / time step) above
#: this warns.  Even fast reaching stays below ~15 rad/s per segment; the synthetic cohort (15 subjects,
#: seeds 0-2, 0.5 deg noise, 120 Hz) stays below 11 rad/s; 50 rad/s (2900 deg/s) is a glitch.
MAX_ANGULAR_RATE_RAD_S = 50.0
#: Sample-to-sample speed of a sensor above this warns.  Hand speed in reaching peaks at
#: ~1.5-3 m/s; the synthetic cohort (as above, 1.8 mm noise) stays below 4.1 m/s; 20 m/s is a glitch.
MAX_LINEAR_RATE_M_S = 20.0


def sensor_columns(sensor: str) -> tuple[str, ...]:
    """The six column names of ``sensor``: angles (azimuth, elevation, roll) then x, y, z."""
    return tuple(f"{sensor}_{f}" for f in ANGLE_FIELDS + POSITION_FIELDS)
