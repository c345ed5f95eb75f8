"""The 12-segment, 36-DoF body model: anthropometrics, joints, geometry, targets."""
from reachlab.body.anthropometry import Subject
from reachlab.body.joints import DOF_NAMES, JOINTS
from reachlab.body.model import Body, build_body

__all__ = ["Subject", "Body", "build_body", "DOF_NAMES", "JOINTS"]
