"""Joint angles from magnetic-sensor orientations: sensor → segment → anatomical joint angles."""
from reachlab.kinematics.angles import JOINT_SEGMENTS, JointAngles, joint_angles, joint_angles_from_segments
from reachlab.kinematics.calibration import Calibration, calibrate, mean_rotation, static_window
from reachlab.kinematics.sensors import SENSOR_SEGMENT, segment_rotations, sensor_world_rotations

__all__ = [
    "SENSOR_SEGMENT", "JOINT_SEGMENTS", "Calibration", "JointAngles", "calibrate", "joint_angles",
    "joint_angles_from_segments", "mean_rotation", "segment_rotations", "sensor_world_rotations",
    "static_window",
]
