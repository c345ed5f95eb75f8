"""Cost terms J = ∫ uᵀRu dt (or u(t_f)ᵀRu(t_f)) — small objects in a registry.

A term gives ``u`` on the grid from an :class:`~reachlab.simulation.evaluate.Evaluation` and,
optionally, the pointwise partial derivatives of ``u`` with respect to the variables it uses
(``q, qd, qdd, qddd, tau, tau_dot, com, hand, hand_jerk``); reachlab chains those with the
analytic Jacobians of the variables.  A term without partials is differentiated numerically
(with a warning).

Plug-in protocol (any class with these attributes; ``R`` is the identity by default)::

    class MyTerm:
        name = "mine"
        kind = "integral"          # or "final" (u at t_f only)
        def u(self, ev):            # -> (N, m) array
            return ev.tau
        def partials(self, ev):     # optional -> {"tau": (N, m, 36) array, or (N, 36) if diagonal}
            ...

The paper's λ₀ presets (read here in SI)
----------------------------------------
The paper gives λ₀ = 1e-8, 1e-9, 1e-10 for power and 7e3, 1e3, 1e2 for COM (high, middle,
low).  With SI power (W) the power weights would make λ₀J ≈ 1e-5 at the min Error solution —
no effect at all, although the paper's min Power results differ strongly from min Error.  The
numbers make sense if the SimMechanics model worked in millimetres (torque in N·mm, so
(τ⊙θ̇)² is 10⁶ × its SI value): then λ₀J ≈ 34, 5.6, 1.1 for the paper's Table 2 values.  reachlab
therefore uses λ₀,power = 1e-2, 1e-3, 1e-4 W⁻²s⁻¹ in SI.  The COM presets are read in m⁻² on
the final horizontal COM displacement squared (Table 2's "final COM squared"), giving
λ₀J ≈ 245, 51, 9.8 at the paper's min Error values.

Units
-----
u in SI; J in u's unit² (× s for integral terms).
"""
from __future__ import annotations

import numpy as np

from reachlab.errors import ParameterError

PAPER_LAMBDA0 = {
    "power": {"high": 1e-8 * 1e6, "middle": 1e-9 * 1e6, "low": 1e-10 * 1e6},  # W⁻² s⁻¹ (see above)
    "com": {"high": 7e3, "middle": 1e3, "low": 1e2},                           # m⁻²
}


def _eye_partial(n_nodes: int, dim: int) -> np.ndarray:
    """The identity as a diagonal partial, (N, dim) ones."""
    return np.ones((n_nodes, dim))


class JointPower:
    """u = τ ⊙ θ̇ (W) — the paper's joint power."""

    name, kind = "power", "integral"

    def u(self, ev):
        return ev.tau * ev.qd

    def partials(self, ev):
        return {"tau": ev.qd, "qd": ev.tau}  # diagonal partials (N, 36)


class JointTorque:
    """u = τ (N·m)."""

    name, kind = "torque", "integral"

    def u(self, ev):
        return ev.tau

    def partials(self, ev):
        return {"tau": _eye_partial(ev.t.size, 36)}


class TorqueChange:
    """u = dτ/dt (N·m/s) — Nakano et al.'s minimum torque change."""

    name, kind = "torque_change", "integral"

    def u(self, ev):
        return ev.tau_dot

    def partials(self, ev):
        return {"tau_dot": _eye_partial(ev.t.size, 36)}


class HandJerk:
    """u = d³x/dt³ of the end-effector (m/s³)."""

    name, kind = "jerk", "integral"

    def u(self, ev):
        return ev.hand_jerk

    def partials(self, ev):
        return {"hand_jerk": _eye_partial(ev.t.size, 3)}


class ComFinal:
    """u = horizontal COM displacement at t_f relative to t = 0 (m); J = u(t_f)ᵀu(t_f)."""

    name, kind = "com", "final"
    _H = np.array([[1.0, 0.0, 0.0], [0.0, 1.0, 0.0]])

    def u(self, ev):
        return (ev.com - ev.problem.com0) @ self._H.T

    def partials(self, ev):
        return {"com": np.broadcast_to(self._H, (ev.t.size, 2, 3))}


class ComIntegral(ComFinal):
    """u = horizontal COM displacement relative to t = 0 (m); J = ∫ uᵀu dt."""

    name, kind = "com_integral", "integral"


REGISTRY: dict[str, type] = {c.name: c for c in (JointPower, JointTorque, TorqueChange, HandJerk,
                                                  ComFinal, ComIntegral)}



def check_term(term) -> object:
    """Validate a cost-term object against the protocol."""
    for attr in ("name", "kind", "u"):
        if not hasattr(term, attr):
            raise ParameterError(f"cost term {type(term).__qualname__}: missing attribute {attr!r}; expected name, kind "
                                 "and u(ev) (see reachlab.simulation.costs)")
    if term.kind not in ("integral", "final"):
        raise ParameterError(f"cost term {term.name!r}: kind must be 'integral' or 'final', got {term.kind!r}")
    return term


def paper_lambda0(term_name: str, target: str) -> float | None:
    """The paper's λ₀ for a built-in term and target (None where the paper gives none)."""
    return PAPER_LAMBDA0.get(term_name, {}).get(target)
