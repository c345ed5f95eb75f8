"""The contract of the rigid-body engine behind :class:`~reachlab.body.model.Body` (as bioptim's ``BioModel``).

A :class:`typing.Protocol` (structural): :mod:`reachlab.body.pinocchio_backend` is the one
implementation, checked by the tests member by member (names and parameters).

Units
-----
SI (rad, s, N·m, m, kg).
"""
from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np


@runtime_checkable
class BodyBackend(Protocol):
    """The rigid-body engine behind :class:`~reachlab.body.model.Body` (Pinocchio's Model/Data split).

    Free functions over a ``model`` (the description) and a ``data`` (scratch space from
    :meth:`create_data`); ``q, v, a`` are stacks ``(T, n_q)`` in the engine's tree order
    (:meth:`~reachlab.body.model.Body.to_tree`).  :mod:`reachlab.body.pinocchio_backend` is the
    one implementation; another engine (e.g. a MuJoCo or RBDL wrapper) would provide these.

    Examples
    --------
    >>> from reachlab.body import pinocchio_backend
    >>> isinstance(pinocchio_backend, BodyBackend)
    True
    """

    def build_model(self, segments, landmarks, *, gravity_m_s2: float = 9.81): ...

    def create_data(self, model): ...

    def joint_axis_order(self, model) -> list[str]: ...

    def rnea(self, model, data, q, v, a) -> np.ndarray: ...

    def rnea_derivatives(self, model, data, q, v, a): ...

    def rnea_derivatives_stacked(self, model, data, q, v, a): ...

    def rnea_external(self, model, data, q, v, a, loads) -> np.ndarray: ...

    def com_and_jacobian(self, model, data, q): ...

    def frame_position_and_jacobian(self, model, data, q, frame_id): ...

    def frame_acceleration(self, model, data, q, v, a, frame_id: int) -> np.ndarray: ...

    def energies(self, model, data, q, v): ...

    def total_mass(self, model) -> float: ...

    def root_wrench(self, model, data, q, v, a, *, n_axes: int = 3, loads=None): ...

    def centroidal_momentum(self, model, data, q, v, a=None): ...
