"""The lab frame of marker data and how it maps to the model's world (x anterior, y left, z up).

``lab_axes`` names which lab axis the subject faces and which points up, e.g. ``"+x+z"`` (the C3D
convention: z up, the subject facing +x), ``"+x+y"`` (OpenSim: y up), ``"-y+z"``; ``"auto"`` detects both
from the static trial (up: from the feet to the trunk; forward: the pelvis's anterior axis), each snapped
to the nearest signed lab axis.  The model's world is that frame, its origin on the floor (height 0 along
the lab's up axis) below the mid-point of the ankle joint centres.

Units
-----
m; rotation matrices.
"""
from __future__ import annotations

import numpy as np

from reachlab.errors import ParameterError
from reachlab.settings.declare import Invalid, SettingError
from reachlab.settings.ingest import lab_axes as check_lab_axes_spec
#: a detected direction further than this from the lab axis it is snapped to is stated in the notes, deg
OFF_AXIS_NOTE_DEG = 20.0


def axis_vector(spec: str) -> np.ndarray:
    """``"+x"``, ``"-z"`` … → the signed unit vector in lab coordinates."""
    v = np.zeros(3)
    v["xyz".index(spec[1])] = 1.0 if spec[0] == "+" else -1.0
    return v


def parse_lab_axes(spec: str, /, *, where: str = "ingest.lab_axes") -> tuple[str, str] | None:
    """``"+x+z"`` → ``("+x", "+z")`` (forward, up); ``"auto"`` → None (the check is the setting's,
    :func:`reachlab.settings.ingest.lab_axes`).

    Raises
    ------
    ParameterError
        Not ``auto`` or two signed axes, or forward and up along the same axis.
    """
    try:
        if not isinstance(spec, str):
            check_lab_axes_spec("")              # the same words as for a string that is not two axes
        spec = check_lab_axes_spec(spec)
    except Invalid as exc:
        raise SettingError(where, str(exc), spec) from None
    return None if spec == "auto" else (spec[:2], spec[2:])


def lab_to_model(forward: str, up: str, /) -> np.ndarray:
    """Rotation ``(3, 3)`` taking lab coordinates to model coordinates (rows: model x, y, z in the lab)."""
    fwd, upv = axis_vector(forward), axis_vector(up)
    return np.vstack([fwd, np.cross(upv, fwd), upv])


def snap(direction, /) -> tuple[str, float]:
    """The signed lab axis nearest ``direction`` and the angle to it, deg."""
    d = np.asarray(direction, dtype=float)
    d = d / np.linalg.norm(d)
    k = int(np.argmax(np.abs(d)))
    name = ("+" if d[k] > 0 else "-") + "xyz"[k]
    return name, float(np.degrees(np.arccos(np.clip(abs(d[k]), -1.0, 1.0))))


def detect_lab_axes(up_direction, forward_direction, /, *, source) -> tuple[tuple[str, str], list[str]]:
    """``((forward, up), notes)`` from the static trial's up (feet → trunk) and forward (pelvis) directions.

    Raises
    ------
    ParameterError
        Forward within 30° of up (the static trial is not a person standing).
    """
    up, up_off = snap(up_direction)
    u = axis_vector(up)
    f = np.asarray(forward_direction, dtype=float)
    horizontal = f - (f @ u) * u
    if np.linalg.norm(horizontal) < 0.5 * np.linalg.norm(f):
        raise ParameterError(f"{source}: the static trial's forward (pelvis) direction is within 30 deg of its up "
                             f"direction (the lab's {up}): expected a person standing upright (check the file's markers)")
    fwd, fwd_off = snap(horizontal)
    notes = [f"{source}: lab axes detected from the static trial: subject facing {fwd}, {up} up "
             f"(ingest.lab_axes = '{fwd}{up}')"]
    for what, name, off in (("up direction", up, up_off), ("facing direction", fwd, fwd_off)):
        if off > OFF_AXIS_NOTE_DEG:
            notes.append(f"{source}: the static trial's {what} is {off:.0f} deg off the lab's {name} axis: the model's "
                         f"axes are the lab's; the difference stays in the measured angles")
    return (fwd, up), notes


def check_lab_axes(given: tuple[str, str], detected: tuple[str, str], /, *, source, spec: str) -> None:
    """A declared ``lab_axes`` that contradicts the static trial is a :class:`ParameterError` naming both."""
    if given != detected:
        raise ParameterError(f"ingest.lab_axes = {spec!r} (facing {given[0]}, {given[1]} up), but the static trial "
                             f"{source} shows the subject facing {detected[0]} with {detected[1]} up: expected "
                             f"lab_axes = '{detected[0]}{detected[1]}' (or 'auto')")


class LabFrame:
    """Where the model's world sits in the lab: ``model = R (lab − origin)``, ``R`` the lab → model rotation and
    ``origin`` the lab point on the floor below the model's ankle joint centre.

    Units
    -----
    m.
    """

    def __init__(self, rotation, origin_lab_m):
        self.rotation = np.asarray(rotation, dtype=float)
        self.origin_lab_m = np.asarray(origin_lab_m, dtype=float)

    @classmethod
    def from_ankle(cls, rotation, ankle_lab_m, ankle_height_m: float) -> "LabFrame":
        """The frame whose model ankle ``(0, 0, ankle_height_m)`` is the lab point ``ankle_lab_m``."""
        R = np.asarray(rotation, dtype=float)
        return cls(R, np.asarray(ankle_lab_m, dtype=float) - ankle_height_m * R[2])

    def as_dict(self) -> dict:
        """``{"rotation": 3×3 list, "origin_lab_m": [x, y, z]}`` (what a trajectory file records)."""
        return {"rotation": self.rotation.tolist(), "origin_lab_m": self.origin_lab_m.tolist()}

    @classmethod
    def from_dict(cls, d: dict, /) -> "LabFrame":
        """The frame :meth:`as_dict` wrote."""
        return cls(d["rotation"], d["origin_lab_m"])

    def points(self, p_lab) -> np.ndarray:
        """Lab points ``(..., 3)`` → model world (NaN stays NaN)."""
        return (np.asarray(p_lab, dtype=float) - self.origin_lab_m) @ self.rotation.T

    def vectors(self, v_lab) -> np.ndarray:
        """Lab vectors (forces, moments) ``(..., 3)`` → model axes."""
        return np.asarray(v_lab, dtype=float) @ self.rotation.T
