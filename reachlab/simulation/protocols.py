"""The contract a plug-in cost term meets (the body backend's is :mod:`reachlab.body.protocols`).

:class:`typing.Protocol` classes (structural: no base class to inherit, as bioptim's
``BioModel``); the built-in terms of :mod:`reachlab.simulation.costs` satisfy them, and
:func:`reachlab.simulation.check_cost` checks a term's behaviour beyond its shape.

Units
-----
SI throughout (rad, s, N·m, m): ``u`` in the unit its term states.
"""
from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

#: what an evaluation offers a term, and each variable's dimension per sample (36 DoF; xyz)
VARIABLE_DIMS = {"q": 36, "qd": 36, "qdd": 36, "qddd": 36, "tau": 36, "tau_dot": 36, "com": 3, "hand": 3,
                 "hand_jerk": 3}
#: when a term is evaluated: over the movement (quadrature) or at its end only
TERM_KINDS = ("integral", "final")


@runtime_checkable
class CostTerm(Protocol):
    """A cost term J = ∫ uᵀu dt (``kind = "integral"``) or u(t_f)ᵀu(t_f) (``"final"``).

    ``u(ev)`` returns an ``(N, m)`` float array on the evaluation's N grid times from its
    variables (``ev.q``, ``ev.tau``, ``ev.hand`` …: :data:`VARIABLE_DIMS`).  It must be
    deterministic and picklable (runs go to worker processes).

    Examples
    --------
    >>> from reachlab.simulation.costs import JointPower
    >>> isinstance(JointPower(), CostTerm), isinstance(object(), CostTerm)
    (True, False)
    """

    name: str
    kind: str

    def u(self, ev) -> np.ndarray: ...


@runtime_checkable
class DifferentiableCostTerm(CostTerm, Protocol):
    """A :class:`CostTerm` that also gives the pointwise partials of ``u``.

    ``partials(ev)`` → ``{variable: ∂u/∂variable}``, each ``(N, m, dim)`` or, when ``u_i``
    depends on ``variable_i`` only, the diagonal ``(N, m)`` (``m == dim``); reachlab chains them
    with the variables' Jacobians (a term without partials is differentiated numerically).
    """

    def partials(self, ev) -> dict: ...
