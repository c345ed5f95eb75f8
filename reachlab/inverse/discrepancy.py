"""How far a simulated reach is from a :class:`~reachlab.inverse.reference.Reference`.

D = a·RMSE(θ) + h·RMSE(hand) + c·RMSE(COM), each RMSE over the reference's normalised-time
nodes (onset → contact; the simulation's onset is t = 0 and its contact t_f):

- RMSE(θ) = √(mean over nodes and the measured DoF of (θ_sim − θ_ref)²), rad;
- RMSE(hand) = √(mean over nodes of ‖hand_sim − hand_ref‖²), m; RMSE(COM) likewise.

The simulation is seen through the data's sensors: DoFs the reference does not measure
(:attr:`~reachlab.inverse.reference.Reference.measured`: joints ingest held at 0 for want of a
sensor, e.g. cervical and wrists with the paper's 11 sensors) are left out of RMSE(θ) and held
at 0 for the simulated hand and COM paths too, as ingest computed the measured ones.

:func:`discrepancy` reads the simulation's 1 ms trajectory, resampled by
:func:`reachlab.signals.resample.time_normalise` like the trials.  :class:`DiscrepancyModel`
evaluates the same D directly at the normalised times from the controller parameters x, with
the exact gradient ∂D/∂x: θ(t) = basis(t)·X + (1 − s(t))θ₀ is linear in x (the controller's
basis), and the hand and COM paths chain their Pinocchio Jacobians (∂p/∂θ) with the basis.  The
two agree to the linear interpolation of the 1 ms grid (~1e-6 relative; tested).

Units
-----
D dimensionless (each RMSE times its weight per unit); RMSEs in rad and m.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from reachlab.errors import ParameterError
from reachlab.inverse.timing import WHOLE
from reachlab.settings import FitSettings
from reachlab.signals.resample import time_normalise
from reachlab.simulation.evaluate import Evaluation
from reachlab.simulation.problem import Problem
from reachlab.simulation.quadrature import Grid
from reachlab.trajectory.schema import columns, vector


@dataclass(frozen=True)
class DiscrepancyWeights:
    """Weights of the three RMSEs in D.

    Defaults: 1 per rad of joint-angle RMSE, 2 per m of hand-path RMSE, 10 per m of COM-path
    RMSE.  They make the three comparable in a whole-body reach: a joint rotation of δ rad
    moves the hand by about δ × 0.5 m (the shoulder-to-hand lever), so 2/m puts a hand error
    on the same footing as the joint error that causes it; the COM travels about a fifth as
    far as the hand (a few cm against 0.3–0.5 m, the paper's Table 3), so 10/m gives a COM
    path error the same weight relative to its range.

    Units
    -----
    ``angles_per_rad`` 1/rad; ``hand_per_m``, ``com_per_m`` 1/m.
    """

    angles_per_rad: float = FitSettings.angles_per_rad   # the declared [fit] defaults
    hand_per_m: float = FitSettings.hand_per_m
    com_per_m: float = FitSettings.com_per_m

    def __post_init__(self):
        values = (self.angles_per_rad, self.hand_per_m, self.com_per_m)
        for name, v in zip(("angles_per_rad", "hand_per_m", "com_per_m"), values):
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v) or v < 0:
                raise ParameterError(f"DiscrepancyWeights.{name}: expected a finite number ≥ 0, got {v!r}")
        if not any(values):
            raise ParameterError("DiscrepancyWeights: expected at least one weight > 0, got all zero")


@dataclass(frozen=True)
class Discrepancy:
    """D and its components.

    Units
    -----
    ``value`` dimensionless; ``angles_rad`` rad; ``hand_m``, ``com_m`` m.
    """

    value: float
    angles_rad: float
    hand_m: float
    com_m: float

    def components(self) -> dict[str, float]:
        """``{"angles_rad", "hand_m", "com_m"}`` (the three RMSEs)."""
        return {"angles_rad": self.angles_rad, "hand_m": self.hand_m, "com_m": self.com_m}


def _combine(dq, dh, dc, weights: DiscrepancyWeights, measured=None) -> Discrepancy:
    dq = dq if measured is None else dq[:, measured]
    a = float(np.sqrt(np.mean(dq * dq)))
    h = float(np.sqrt(np.mean(np.sum(dh * dh, axis=1))))
    c = float(np.sqrt(np.mean(np.sum(dc * dc, axis=1))))
    value = weights.angles_per_rad * a + weights.hand_per_m * h + weights.com_per_m * c
    return Discrepancy(value, a, h, c)


def discrepancy_parts(sim, ref, /, *, weights: DiscrepancyWeights = DiscrepancyWeights(),
                      body=None, window=None) -> Discrepancy:
    """D of simulation ``sim`` against reference ``ref``, with its components.

    With every DoF measured and the whole simulation compared, from the simulation's 1 ms
    trajectory; otherwise (unmeasured DoFs held at 0, module docstring, or a ``window``) from
    its parameters through :class:`DiscrepancyModel`, which needs the simulated ``body``.
    ``window``: the part of the simulation compared with the reference
    (:class:`~reachlab.inverse.timing.Window`; default the whole simulation).

    Raises
    ------
    ParameterError
        A simulation without joint trajectories (min jerk) or with non-finite paths; no ``body``
        for a reference with unmeasured DoFs.

    Units
    -----
    See :class:`Discrepancy`.
    """
    df = sim.trajectory
    q = columns(df, "q")
    if getattr(sim, "controller", None) is None or not np.all(np.isfinite(q)):
        raise ParameterError(f"sim: expected a simulation with joint trajectories, got cost {sim.cost!r}")
    window = WHOLE if window is None else window
    if not ref.measured.all() or window != WHOLE:
        if body is None:
            why = (f"a reference with unmeasured DoFs ({', '.join(ref.unmeasured)}): the simulated paths are "
                   "recomputed with them held at 0") if not ref.measured.all() else "a window of the simulation"
            raise ParameterError(f"body: required for {why}")
        return DiscrepancyModel(body, sim.controller, ref, weights=weights, window=window)(sim.x, gradient=False)[0]
    t = df["time_s"].to_numpy(dtype=float)
    qn, hn, cn = (time_normalise(t, a, n_points=ref.n_points)[1] for a in (q, vector(df, "hand"), vector(df, "com")))
    return _combine(qn - ref.q_rad, hn - ref.hand_m, cn - ref.com_m, weights)


def discrepancy(sim, ref, /, *, weights: DiscrepancyWeights = DiscrepancyWeights(), body=None,
                window=None) -> float:
    """D of ``sim`` against ``ref`` (see :func:`discrepancy_parts`); 0 for a reference made from ``sim``."""
    return discrepancy_parts(sim, ref, weights=weights, body=body, window=window).value


class DiscrepancyModel:
    """D(x) and ∂D/∂x for controller parameters x of ``controller`` (see the module docstring).

    Parameters
    ----------
    body : the simulated :class:`~reachlab.body.Body`.
    controller : the :class:`~reachlab.simulation.controller.PolynomialController` (its duration
        maps the reference's normalised nodes to time).
    ref : :class:`~reachlab.inverse.reference.Reference`.
    weights : :class:`DiscrepancyWeights`.
    window : the part of the controller's duration the reference's normalised time spans
        (:class:`~reachlab.inverse.timing.Window`; default the whole duration).

    The reference's unmeasured DoFs are held at 0 (their parameters and start angle zeroed, so
    θ = 0 there at every node) before the paths are computed, and their columns of ∂D/∂x are 0.

    Units
    -----
    x as the controller's (rad); gradient per unit of x.
    """

    def __init__(self, body, controller, ref, /, *, weights: DiscrepancyWeights = DiscrepancyWeights(),
                 window=None):
        self.window = WHOLE if window is None else window
        t = self.window.times_s(controller.duration_s, ref.pct)
        self.grid = Grid(t, np.ones_like(t), "normalised")
        self.seen = ref.measured                                            # (36,) DoFs compared
        self.x_mask = np.tile(self.seen, controller.n_basis)  # x laid out (n_basis, 36)
        seen_ctrl = dataclasses.replace(controller, q0=np.where(self.seen, controller.q0, 0.0))
        self.problem = Problem.create(body, seen_ctrl, np.zeros(3), [], [], self.grid)
        self.ref, self.weights = ref, weights
        self.basis = self.problem.basis(self.grid, 0)

    def _evaluate(self, x, jacobian: bool):
        ev = Evaluation(self.problem, np.where(self.x_mask, np.asarray(x, dtype=float), 0.0), self.grid,
                        jacobian=jacobian)
        return ev, ev.q - self.ref.q_rad, ev.hand - self.ref.hand_m, ev.com - self.ref.com_m

    def __call__(self, x, *, gradient: bool = True):
        """``(Discrepancy, ∂D/∂x or None)`` at parameters ``x``."""
        ev, dq, dh, dc = self._evaluate(x, gradient)
        parts = _combine(dq, dh, dc, self.weights, self.seen)
        if not gradient:
            return parts, None
        n = dq.shape[0]
        w = self.weights
        g = np.zeros(np.asarray(x).size)
        if parts.angles_rad > 0:
            dq_seen = dq * self.seen
            g += w.angles_per_rad * (self.basis.T @ dq_seen).ravel() / (n * self.seen.sum() * parts.angles_rad)
        for weight, rmse, diff, jac in ((w.hand_per_m, parts.hand_m, dh, ev.d_hand),
                                        (w.com_per_m, parts.com_m, dc, ev.d_com)):
            if rmse > 0:
                g += weight * np.einsum("ik,ikn->n", diff, jac) / (n * rmse)
        return parts, np.where(self.x_mask, g, 0.0)

    def residuals(self, x) -> list[tuple[float, np.ndarray, np.ndarray, int]]:
        """The three blocks of D as ``(weight, r, ∂r/∂x, count)``: D = Σ weight·‖r‖/√count.

        ``r`` is the flattened difference (angles (n·36,), hand and COM (n·3,)) and ``count`` the
        number of means it is averaged over (n·36 for the angles, n nodes for the paths), so that
        ‖r‖/√count is the block's RMSE.  The Gauss-Newton model of the outer fit linearises r.

        Units
        -----
        r in rad (angles) and m (paths); ∂r/∂x per unit of x.  The angle block holds the measured
        DoFs only (count n·measured).
        """
        ev, dq, dh, dc = self._evaluate(x, True)
        n, nd = dq.shape
        seen = np.flatnonzero(self.seen)
        jq = np.einsum("ib,jk->ijbk", self.basis, np.eye(nd)[seen]).reshape(n * seen.size, -1)  # θ = basis·X
        w, m = self.weights, self.x_mask
        return [(w.angles_per_rad, dq[:, seen].ravel(), jq, n * seen.size),
                (w.hand_per_m, dh.ravel(), np.where(m, ev.d_hand.reshape(n * 3, -1), 0.0), n),
                (w.com_per_m, dc.ravel(), np.where(m, ev.d_com.reshape(n * 3, -1), 0.0), n)]

