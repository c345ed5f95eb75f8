"""The 12-segment, 36-DoF body model: anthropometrics, joints, geometry, targets."""
from reachlab.body.anthropometry import Subject
from reachlab.body.model import Body, build_body
from reachlab.vocabulary import DOF_NAMES, JOINTS

__all__ = ["Subject", "Body", "build_body", "DOF_NAMES", "JOINTS"]
