"""The body model as URDF and MJCF text, for other engines and viewers.

Both files describe the same 12 segments and 36 revolute joints as the Pinocchio model of
:func:`reachlab.body.model.build_body`: root fixed at the ankle (feet on the ground), each 3-DoF
joint a chain of three hinges in the tree's axis order, segment masses, COMs and principal
inertias in the segment frames, gravity along −z.  Each hinge is *named after its anatomical
DoF* (:data:`reachlab.vocabulary.DOF_NAMES`) and its axis carries the sign of the tree mapping,
so a file's generalised coordinates are reachlab's anatomical angles, listed depth-first from the
ankle (:func:`export_dof_order`, :func:`export_coordinates`; Pinocchio and MuJoCo load them so).  Landmarks are fixed child links (URDF) or sites (MJCF).

* URDF: rigid-body model plus Table 1 ranges.  URDF has no joint stiffness and requires effort
  and velocity limits, which reachlab's model does not have: they are written as
  :data:`URDF_EFFORT_LIMIT_NM` and :data:`URDF_VELOCITY_LIMIT_RAD_S`, values that never bind.
* MJCF: the same, plus Table 1 stiffness K and damping B as joint ``stiffness``/``damping``
  (spring reference 0), so MuJoCo's ``mj_inverse`` returns reachlab's full τ = RNEA + K·q + B·q̇.
  Contacts are disabled, inertias are explicit (``inertiafromgeom="false"``); capsules of
  density :data:`VISUAL_DENSITY_KG_M3` are drawn for viewing only (no contact, no mass).

Units
-----
m, kg, kg·m², rad, N·m/rad, N·m·s/rad, m/s² (both formats are SI; MJCF angles set to radian).
"""
from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from reachlab.body import pinocchio_backend as backend
from reachlab.body.model import Body
from reachlab.errors import ParameterError

#: formats :func:`export_text` writes, and the usual file suffix of each
EXPORT_FORMATS: dict[str, str] = {"urdf": ".urdf", "mjcf": ".xml"}
#: URDF ``<limit effort=…>`` (required by the format; reachlab sets no torque limit), N·m
URDF_EFFORT_LIMIT_NM = 1.0e6
#: URDF ``<limit velocity=…>`` (required by the format; reachlab sets no speed limit), rad/s
URDF_VELOCITY_LIMIT_RAD_S = 1.0e3
#: density of the MJCF visual capsules (their radius follows from segment mass and length), kg/m³
VISUAL_DENSITY_KG_M3 = 1000.0
_UNIT_AXIS = {"X": np.array([1.0, 0.0, 0.0]), "Y": np.array([0.0, 1.0, 0.0]), "Z": np.array([0.0, 0.0, 1.0])}
_ROOT_LINK = "ground"


def _num(x) -> str:
    """A float as text that reads back to the same double."""
    return repr(float(x) + 0.0)  # + 0.0: no "-0.0"


def _vec(v) -> str:
    return " ".join(_num(x) for x in np.asarray(v, dtype=float).ravel())


def _check_body(body) -> None:
    if not isinstance(body, Body):
        raise ParameterError(f"body: expected a reachlab.Body (reachlab.build_body), got {type(body).__name__}")


def _segment_order(body) -> list[int]:
    """Segment indices depth-first from the root, sibling branches by the name of their first hinge.

    URDF readers (urdfdom, hence Pinocchio) number sibling branches by joint name; writing both
    files in that order makes Pinocchio's URDF model and MuJoCo's MJCF model number joints alike.
    """
    _check_body(body)
    names = tuple(body.dof_names[i] for i in body.pin_perm)
    children: dict = {}
    for j, spec in enumerate(body.segments):
        children.setdefault(spec.parent, []).append(j)
    order, stack = [], sorted(children[None], key=lambda j: names[3 * j], reverse=True)
    while stack:
        j = stack.pop()
        order.append(j)
        stack.extend(sorted(children.get(body.segments[j].name, []), key=lambda c: names[3 * c], reverse=True))
    return order


def export_coordinates(body) -> np.ndarray:
    """Anatomical index of each exported coordinate: ``q_file = q[..., export_coordinates(body)]``.

    Exported hinge axes absorb the tree's signs, so the mapping is a pure permutation; joint
    moments map the same way (``tau_file = tau[..., idx]``, back with ``tau[..., idx] = tau_file``).
    """
    return np.array([body.pin_perm[i] for j in _segment_order(body) for i in range(3 * j, 3 * j + 3)])


def export_dof_order(body) -> tuple[str, ...]:
    """DoF names in the order the exported files number their joints once loaded.

    Depth-first from the ankle, sibling branches by joint name (head, left arm, right arm); this is
    the joint order of ``pinocchio.buildModelFromUrdf`` on the URDF and of MuJoCo on the MJCF.
    Coordinate ``i`` is the anatomical angle of that name, same value and sign.
    """
    return tuple(body.dof_names[i] for i in export_coordinates(body))


def _segments_with_hinges(body):
    """``(spec, hinges)`` in export order; hinges ``(dof name, unit axis (3,), lower, upper, K, B)``."""
    letters = backend.joint_axis_order(body.model)
    out = []
    for j in _segment_order(body):
        rows = []
        for i in range(3 * j, 3 * j + 3):
            a = body.pin_perm[i]
            rows.append((body.dof_names[a], body.pin_sign[i] * _UNIT_AXIS[letters[i]], body.lower[a],
                         body.upper[a], body.stiffness[a], body.damping[a]))
        out.append((body.segments[j], rows))
    return out


def _to_text(root: ET.Element) -> str:
    ET.indent(root, space="  ")
    return '<?xml version="1.0" encoding="utf-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _urdf_hinge(robot, name, parent, child, offset, axis, lower, upper):
    joint = ET.SubElement(robot, "joint", name=name, type="revolute")
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=child)
    ET.SubElement(joint, "origin", xyz=_vec(offset), rpy="0 0 0")
    ET.SubElement(joint, "axis", xyz=_vec(axis))
    ET.SubElement(joint, "limit", lower=_num(lower), upper=_num(upper), effort=_num(URDF_EFFORT_LIMIT_NM),
                  velocity=_num(URDF_VELOCITY_LIMIT_RAD_S))


def _urdf_segment_link(robot, spec):
    link = ET.SubElement(robot, "link", name=spec.name)
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz=_vec(spec.com_m), rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=_num(spec.mass_kg))
    ixx, iyy, izz = spec.inertia_kgm2
    ET.SubElement(inertial, "inertia", ixx=_num(ixx), iyy=_num(iyy), izz=_num(izz), ixy="0", ixz="0", iyz="0")


def to_urdf(body) -> str:
    """The body as a URDF document (see the module docstring for conventions).

    Links: ``ground`` (the fixed feet), one massless link ``<dof>_link`` after each of the first two
    hinges of a joint, the segment link after the third, one massless link per landmark.

    Units
    -----
    m, kg, kg·m², rad.
    """
    _check_body(body)
    robot = ET.Element("robot", name=body.model.name)
    ET.SubElement(robot, "link", name=_ROOT_LINK)
    for spec, hinges in _segments_with_hinges(body):
        parent = _ROOT_LINK if spec.parent is None else spec.parent
        for k, (name, axis, lower, upper, _, _) in enumerate(hinges):
            child = spec.name if k == 2 else f"{name}_link"
            _urdf_hinge(robot, name, parent, child, spec.offset_m if k == 0 else np.zeros(3), axis, lower, upper)
            if k < 2:
                ET.SubElement(robot, "link", name=child)
            parent = child
        _urdf_segment_link(robot, spec)
    for lm, (seg, pos) in body.landmarks.items():
        ET.SubElement(robot, "link", name=lm)
        joint = ET.SubElement(robot, "joint", name=f"{lm}_fixed", type="fixed")
        ET.SubElement(joint, "parent", link=seg)
        ET.SubElement(joint, "child", link=lm)
        ET.SubElement(joint, "origin", xyz=_vec(pos), rpy="0 0 0")
    return _to_text(robot)


def _capsule_end(spec) -> np.ndarray:
    """Far end of a segment's visual capsule in its frame: along z, on the side of its COM."""
    return np.array([0.0, 0.0, np.copysign(spec.length_m, spec.com_m[2])])


def _mjcf_body(parent_el, spec, hinges, body):
    el = ET.SubElement(parent_el, "body", name=spec.name, pos=_vec(spec.offset_m))
    ixx, iyy, izz = spec.inertia_kgm2
    ET.SubElement(el, "inertial", pos=_vec(spec.com_m), mass=_num(spec.mass_kg),
                  fullinertia=_vec((ixx, iyy, izz, 0.0, 0.0, 0.0)))
    for name, axis, lower, upper, k, b in hinges:
        ET.SubElement(el, "joint", name=name, type="hinge", pos="0 0 0", axis=_vec(axis), limited="true",
                      range=f"{_num(lower)} {_num(upper)}", stiffness=_num(k), damping=_num(b), springref="0")
    radius = np.sqrt(spec.mass_kg / (VISUAL_DENSITY_KG_M3 * np.pi * spec.length_m))
    ET.SubElement(el, "geom", name=f"{spec.name}_visual", type="capsule", size=_num(radius),
                  fromto=_vec(np.concatenate([np.zeros(3), _capsule_end(spec)])))
    for lm, (seg, pos) in body.landmarks.items():
        if seg == spec.name:
            ET.SubElement(el, "site", name=lm, pos=_vec(pos))
    return el


def to_mjcf(body) -> str:
    """The body as an MJCF (MuJoCo) document (see the module docstring for conventions).

    One ``<body>`` per segment holding its three hinges (MuJoCo composes joints of a body in order,
    as the Pinocchio chain does), explicit ``<inertial>``, a visual capsule and the landmark sites.

    Units
    -----
    m, kg, kg·m², rad, N·m/rad, N·m·s/rad, m/s².
    """
    _check_body(body)
    root = ET.Element("mujoco", model=body.model.name)
    ET.SubElement(root, "compiler", angle="radian", inertiafromgeom="false", autolimits="true")
    option = ET.SubElement(root, "option", gravity=_vec((0.0, 0.0, -body.gravity_m_s2)))
    ET.SubElement(option, "flag", contact="disable")
    default = ET.SubElement(root, "default")
    ET.SubElement(default, "geom", contype="0", conaffinity="0", mass="0", rgba="0.8 0.6 0.4 1")
    world = ET.SubElement(root, "worldbody")
    elements = {None: world}
    for spec, hinges in _segments_with_hinges(body):
        elements[spec.name] = _mjcf_body(elements[spec.parent], spec, hinges, body)
    return _to_text(root)


def export_text(body, /, *, format: str) -> str:
    """The body as ``format`` text: ``"urdf"`` (:func:`to_urdf`) or ``"mjcf"`` (:func:`to_mjcf`)."""
    _check_body(body)
    if format not in EXPORT_FORMATS:
        raise ParameterError(f"format: expected one of {', '.join(EXPORT_FORMATS)}, got {format!r}")
    return to_urdf(body) if format == "urdf" else to_mjcf(body)
