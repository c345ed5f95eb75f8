"""Final reaching posture of a synthetic trial by a small least-squares inverse kinematics.

The unknowns are the sagittal chain (ankle, knee, hip, lumbar, thoracic flexion), the frontal
chain (ankle, hip, lumbar abduction), trunk rotation (lumbar, thoracic) and the right arm
(shoulder flexion, abduction, rotation, elbow flexion).  Residuals, in order of weight:

1. fingertip − ``target_position(body, target)`` (1 mm scale);
2. horizontal (AP and ML) COM displacement − a desired displacement (10 mm scale) — the
   COM-keeping tendency that makes subjects push the hips back (knee/ankle) instead of toppling
   forward, and their sideways lean (the subject's style, :mod:`reachlab.synth.subject_style`);
3. the angles − a preferred posture (a trial-specific "style": how trunk flexion is shared
   among hip, lumbar and thoracic joints, plus knee bend, scaled by the subject's depth), 15° scale.

Bounds are Table 1's limits (``body.lower``/``body.upper``).

Units
-----
rad, m.
"""
from __future__ import annotations

import numpy as np
from scipy.optimize import least_squares

from reachlab.body.forward_kinematics import landmarks_and_coms, whole_body_com
from reachlab.body.targets import TRUNK_FLEXION_DEG, target_position
from reachlab.synth.subject_style import SubjectStyle
from reachlab.units import deg_to_rad

IK_DOFS = ("ankle_flex", "knee_flex", "hip_flex", "lumbar_flex", "thoracic_flex", "lumbar_rot",
           "thoracic_rot", "r_shoulder_flex", "r_shoulder_abd", "r_shoulder_rot", "r_elbow_flex",
           "ankle_abd", "hip_abd", "lumbar_abd")
#: preferred right-shoulder flexion, deg (negative = arm forward-up): a forward reach with the arm below
#: the horizontal, calibrated with :mod:`reachlab.synth.subject_style` (the shoulder sets the floor of Table 4's energy)
SHOULDER_FLEX_DEG = -45.0
HAND_SCALE_M = 0.001
COM_SCALE_M = 0.010
PREF_SCALE_RAD = deg_to_rad(15.0)
_H = 1e-7  # rad, finite-difference step of the IK Jacobian


def preferred_posture(target: str, rng: np.random.Generator, *, knee_scale: float = 1.0) -> np.ndarray:
    """A trial's preferred values of :data:`IK_DOFS` (rad): the protocol posture shared out, jittered.

    Trunk flexion θ (15/30/60°) is split hip 55 %, lumbar 30 %, thoracic 15 % (hip flexion is
    negative, spine flexion positive in reachlab's convention); the shoulder flexes
    :data:`SHOULDER_FLEX_DEG`; knees bend (4 + θ/6)·``knee_scale``
    degrees; no frontal-plane lean.
    """
    th = TRUNK_FLEXION_DEG[target]
    share = rng.dirichlet([11.0, 6.0, 3.0])
    pref_deg = np.array([
        2.0, (4.0 + th / 6.0) * knee_scale, -share[0] * th, share[1] * th, share[2] * th, 5.0, 5.0,
        SHOULDER_FLEX_DEG, -5.0, 0.0, -10.0, 0.0, 0.0, 0.0,
    ])
    pref_deg = pref_deg + rng.normal(0.0, 3.0, pref_deg.size)
    return deg_to_rad(pref_deg)


def reach_posture(body, target: str, /, *, rng: np.random.Generator, style: SubjectStyle | None = None,
                  extra=None) -> np.ndarray:
    """Final posture ``(36,)`` (rad) putting the fingertip on ``target`` (see module docstring).

    Parameters
    ----------
    body : the subject's body.
    target : ``high``, ``middle`` or ``low``.
    rng : numpy Generator (the trial's desired COM displacement and posture jitter).
    style : the subject's style (default: the average subject); sets the desired AP/ML COM
        displacement and the knee bend.
    extra : optional ``(36,)`` posture (rad) for the DoFs not in :data:`IK_DOFS` (small
        movements of other joints); kept fixed during the fit.

    Units
    -----
    rad, m.
    """
    idx = np.array([body.dof_names.index(d) for d in IK_DOFS])
    goal = target_position(body, target)
    style = SubjectStyle() if style is None else style
    com_goal = np.array(style.com_m(target, rng))
    pref = preferred_posture(target, rng, knee_scale=style.knee_scale)
    base = np.zeros(body.n_dof) if extra is None else np.asarray(extra, dtype=float).copy()
    base[idx] = 0.0
    names = (body.end_effector,)

    def fk(X):
        """Fingertip (n, 3) and COM (n, 3) for n sets of IK angles (one batched FK call)."""
        q = np.repeat(base[None], X.shape[0], axis=0)
        q[:, idx] = X
        lm, seg = landmarks_and_coms(body, q, names)
        return lm[:, 0], whole_body_com(body, seg)

    com0 = whole_body_com(body, landmarks_and_coms(body, np.zeros((1, body.n_dof)), names)[1])[0]  # standing

    def residuals(X):
        hand, com = fk(X)
        return np.concatenate([(hand - goal) / HAND_SCALE_M, (com[:, :2] - com0[:2] - com_goal) / COM_SCALE_M,
                               (X - pref) / PREF_SCALE_RAD], axis=1)

    def jac(x):  # forward differences, all columns in one FK call
        r = residuals(np.vstack([x, x + _H * np.eye(x.size)]))
        return ((r[1:] - r[0]) / _H).T

    lo, hi = body.lower[idx], body.upper[idx]
    x0 = np.clip(pref, lo + 1e-6, hi - 1e-6)
    sol = least_squares(lambda x: residuals(x[None])[0], x0, jac=jac, bounds=(lo, hi), x_scale=0.3,
                        xtol=1e-10, ftol=1e-10)
    q = base.copy()
    q[idx] = sol.x
    return q
