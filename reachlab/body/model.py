"""The body model: a Pinocchio model plus the anatomical conventions around it.

``build_body(subject)`` returns a :class:`Body` — the *description* (Pinocchio ``Model``,
DoF names, joint limits, viscoelastic coefficients, landmarks).  Scratch space (Pinocchio
``Data``) is created by the algorithms that need it.

Anatomical vs tree coordinates
------------------------------
Users see anatomical angles (child relative to parent, proximal → distal).  The kinematic
tree is rooted at the ankle, so for the leg joints (ankle, knee, hip) the tree rotation is the
inverse of the anatomical one: ``(Ry(f)·Rx(a)·Rz(r))⁻¹ = Rz(-r)·Rx(-a)·Ry(-f)``.  The mapping
is a signed permutation ``P`` with ``q_tree = P q``; joint moments map back as
``τ = Pᵀ τ_tree``, which keeps power ``τ·q̇`` identical in both coordinate sets.

Units
-----
kg, m, rad, N·m/rad (stiffness), N·m·s/rad (damping).
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field

import numpy as np
import pandas as pd

from reachlab.body import pinocchio_backend as backend
from reachlab.body.anthropometry import Subject
from reachlab.body.geometry import SEGMENT_ENDPOINTS, SEGMENTS, BodyGeometry, SegmentSpec, build_segments
from reachlab.body.joints import limits_rad, viscoelastic
from reachlab.errors import ParameterError
from reachlab.limits import MAX_HAND_LOAD_KG
from reachlab.vocabulary import AXES, DOF_NAMES, END_EFFECTORS

GRAVITY_M_S2 = 9.81


@dataclass(frozen=True, eq=False)
class Body:
    """A subject-specific 12-segment, 36-DoF body (description only; see module docstring)."""

    subject: Subject
    model: object  # pinocchio.Model
    dof_names: tuple[str, ...]
    lower: np.ndarray
    upper: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray
    segments: tuple[SegmentSpec, ...]
    landmarks: dict  # name -> (segment, local position (3,))
    end_effector: str
    gravity_m_s2: float
    frame_ids: dict = field(repr=False)
    pin_perm: np.ndarray = field(repr=False)
    pin_sign: np.ndarray = field(repr=False)
    geometry: BodyGeometry = field(default_factory=BodyGeometry, repr=False)
    hand_load_kg: float = 0.0

    @property
    def n_dof(self) -> int:
        """Number of degrees of freedom (36)."""
        return len(self.dof_names)

    @property
    def total_mass_kg(self) -> float:
        """Mass carried by the model's 12 segments (feet excluded: they do not move; a carried hand load
        included), kg."""
        return float(sum(s.mass_kg for s in self.segments))

    @property
    def landmark_names(self) -> tuple[str, ...]:
        """Landmark names in a fixed order."""
        return tuple(self.landmarks)

    @property
    def segment_endpoints(self) -> dict:
        """segment → (first landmark, second landmark), for stick figures."""
        return dict(SEGMENT_ENDPOINTS)

    def to_tree(self, x) -> np.ndarray:
        """Anatomical ``(T, 36)`` angles/velocities/accelerations → Pinocchio coordinates."""
        return np.asarray(x)[..., self.pin_perm] * self.pin_sign

    def from_tree(self, x) -> np.ndarray:
        """Pinocchio coordinates → anatomical (inverse of :meth:`to_tree`, also maps forces)."""
        x = np.asarray(x)
        out = np.empty_like(x)
        out[..., self.pin_perm] = x * self.pin_sign
        return out

    @property
    def tree_matrix(self) -> np.ndarray:
        """The signed permutation ``P`` (36×36) with ``q_tree = P q``."""
        P = np.zeros((self.n_dof, self.n_dof))
        P[np.arange(self.n_dof), self.pin_perm] = self.pin_sign
        return P

    def segment_table(self) -> pd.DataFrame:
        """One row per segment: mass (kg), length (m), COM along the axis (m, in its frame)."""
        return pd.DataFrame({
            "segment": [s.name for s in self.segments],
            "mass_kg": [s.mass_kg for s in self.segments],
            "length_m": [s.length_m for s in self.segments],
            "com_local_z_m": [s.com_m[2] for s in self.segments],
            "Ixx_kgm2": [s.inertia_kgm2[0] for s in self.segments],
            "Iyy_kgm2": [s.inertia_kgm2[1] for s in self.segments],
            "Izz_kgm2": [s.inertia_kgm2[2] for s in self.segments],
        })


def _tree_mapping(segments, axis_order):
    """Signed permutation from anatomical DoFs to Pinocchio coordinates."""
    perm = np.empty(len(DOF_NAMES), dtype=int)
    sign = np.empty(len(DOF_NAMES))
    anat_axis = {"Y": AXES.index("flex"), "X": AXES.index("abd"), "Z": AXES.index("rot")}
    for j, spec in enumerate(segments):
        for k in range(3):
            i = 3 * j + k
            perm[i] = 3 * j + anat_axis[axis_order[i]]
            sign[i] = -1.0 if spec.inverted else 1.0
    return perm, sign


#: the largest load a hand may carry in the model, kg


def carry(segments, landmarks, mass_kg: float, /, *, segment: str = "r_hand", landmark: str = "r_met3"):
    """The segments with a point mass ``mass_kg`` held at ``landmark`` of ``segment`` (a carried load, e.g. a weight
    in the right hand: ``simulate --hand-load-kg``): the segment's mass, COM and inertia combined (parallel axes).

    Raises
    ------
    ParameterError
        A load outside 0..:data:`reachlab.limits.MAX_HAND_LOAD_KG` kg, or a grip point off the segment's axis (the inertia would
        no longer be principal in the segment's frame).

    Units
    -----
    kg, m, kg·m².
    """
    if not (np.isfinite(mass_kg) and 0.0 <= mass_kg <= MAX_HAND_LOAD_KG):
        raise ParameterError(f"hand_load_kg: expected 0..{MAX_HAND_LOAD_KG:g} kg, got {mass_kg!r}")
    if mass_kg == 0:
        return segments
    seg_name, p = landmarks[landmark]
    out = []
    for spec in segments:
        if spec.name != seg_name:
            out.append(spec)
            continue
        m = spec.mass_kg + mass_kg
        com = (spec.mass_kg * spec.com_m + mass_kg * p) / m
        d_seg, d_load = spec.com_m - com, p - com
        inertia = np.diag(spec.inertia_kgm2) + spec.mass_kg * (d_seg @ d_seg * np.eye(3) - np.outer(d_seg, d_seg)) + \
            mass_kg * (d_load @ d_load * np.eye(3) - np.outer(d_load, d_load))
        if np.abs(inertia - np.diag(np.diag(inertia))).max() > 1e-12 * np.abs(inertia).max():
            raise ParameterError(f"hand_load_kg: expected the grip point {landmark} on the {seg_name} axis, got it "
                                 f"{np.linalg.norm(np.cross(p, spec.com_m)) / max(np.linalg.norm(spec.com_m), 1e-12):.3g} "
                                 "m off")
        out.append(dataclasses.replace(spec, mass_kg=m, com_m=com, inertia_kgm2=np.diag(inertia).copy()))
    return tuple(out)


def build_body(subject: Subject, /, *, end_effector: str = "r_fingertip",
               gravity_m_s2: float = GRAVITY_M_S2, geometry: BodyGeometry | None = None,
               hand_load_kg: float = 0.0) -> Body:
    """Build the subject-specific body model.

    Parameters
    ----------
    subject : :class:`Subject` (mass, stature, sex).
    end_effector : landmark used as the hand: ``"r_fingertip"`` (default, tip of the third
        finger, de Leva WJC–DAC3), ``"r_met3"`` (third metacarpale) or ``"r_wrist_jc"``.
    gravity_m_s2 : gravity magnitude along −z (9.81).
    geometry : measured segment lengths, ankle height and shoulder positions (e.g. from a static
        marker trial, :func:`reachlab.kinematics.markers.calibrate_markers`); default: de Leva × stature.
    hand_load_kg : a load held in the right hand, at its grip point (the third metacarpal head), for the
        whole movement (:func:`carry`): the simulator then predicts reaching with a weight.

    Examples
    --------
    >>> import reachlab as rl
    >>> body = rl.build_body(rl.Subject(mass_kg=68.59, height_m=1.6912, sex="mixed"))
    >>> body.n_dof, round(body.total_mass_kg, 2), body.end_effector   # the feet do not move: not carried
    (36, 66.77, 'r_fingertip')
    """
    if not isinstance(subject, Subject):
        raise ParameterError(f"subject: expected a reachlab.Subject, got {type(subject).__name__}")
    if end_effector not in END_EFFECTORS:
        raise ParameterError(f"end_effector: expected one of {END_EFFECTORS}, got {end_effector!r}")
    if not np.isfinite(gravity_m_s2) or gravity_m_s2 < 0:
        raise ParameterError(f"gravity_m_s2: expected a finite number ≥ 0, got {gravity_m_s2!r}")
    if geometry is not None and not isinstance(geometry, BodyGeometry):
        raise ParameterError(f"geometry: expected a reachlab.body.geometry.BodyGeometry, got {type(geometry).__name__}")
    geometry = geometry or BodyGeometry()
    segments, landmarks = build_segments(subject, geometry)
    segments = carry(segments, landmarks, float(hand_load_kg))
    model, _, frame_ids = backend.build_model(segments, landmarks, gravity_m_s2=gravity_m_s2)
    perm, sign = _tree_mapping(segments, backend.joint_axis_order(model))
    lower, upper = limits_rad()
    k, b = viscoelastic()
    assert tuple(s.name for s in segments) == SEGMENTS
    return Body(subject, model, DOF_NAMES, lower, upper, k, b, segments, landmarks, end_effector,
                float(gravity_m_s2), frame_ids, perm, sign, geometry, float(hand_load_kg))
