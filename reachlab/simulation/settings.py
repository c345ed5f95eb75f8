"""The one settings object of a simulation: :class:`SimulationSettings`.

Every command that simulates — ``simulate``, ``compare`` (``--personalised`` included),
``sweep`` and ``report`` (which re-reads what ``compare`` recorded) — builds exactly one
:class:`SimulationSettings` from the ``[simulate]`` section of ``reachlab.toml`` with the
command-line options on top (:func:`settings_from`), hashes it into every run's cache key
(:meth:`SimulationSettings.run_fields`) and records it in its outputs.  Each field carries a
one-line ``doc`` in its metadata, which ``reachlab init`` renders as a comment.

Units
-----
SI: ``error_tol_m`` m, ``dt_s`` s, ``start_noise_rad`` rad; tolerances dimensionless.
"""
from __future__ import annotations

import dataclasses
from dataclasses import dataclass

from reachlab.errors import ParameterError
from reachlab.fields import doc_field
from reachlab.vocabulary import TARGET_PLANES

LAMBDA0_RULES = ("paper", "rule", "auto")   # 'auto' is the old name of 'rule'
JACOBIANS = ("analytic", "fd")
FORMULATIONS = ("paper", "constrained")
DAMPINGS = ("identity", "marquardt")
INITIAL_POSTURES = ("auto", "zero")         # … or an ingest output directory

#: settings that do not change a single run's result (left out of its cache key)
NOT_PER_RUN = ("starts", "initial_posture")


def _number(name, v, *, lo=None, hi=None, strict_lo=True, integer=False):
    ok_type = isinstance(v, int) if integer else isinstance(v, (int, float))
    if isinstance(v, bool) or not ok_type:
        kind = "an integer" if integer else "a number"
        raise ParameterError(f"simulate.{name}: expected {kind}, got {v!r}")
    if v != v or (lo is not None and (v <= lo if strict_lo else v < lo)) or (hi is not None and v > hi):
        bound = f"{'>' if strict_lo else '>='} {lo}" if lo is not None else ""
        bound += (" and " if bound and hi is not None else "") + (f"<= {hi}" if hi is not None else "")
        raise ParameterError(f"simulate.{name}: expected a number {bound}, got {v!r}")
    return v if integer else float(v)


def _choice(name, v, allowed):
    if v not in allowed:
        raise ParameterError(f"simulate.{name}: expected one of {', '.join(allowed)}, got {v!r}")
    return v


def check_lambda0(v):
    """'paper', 'rule' ('auto'), a number ≥ 0, or ``{term: one of those}``."""
    if isinstance(v, dict):
        return {str(k): check_lambda0(x) for k, x in v.items()}
    if isinstance(v, str):
        return _choice("lambda0", v, LAMBDA0_RULES)
    return _number("lambda0", v, lo=0.0, strict_lo=False)


@dataclass(frozen=True)
class SimulationSettings:
    """How to simulate (the paper's Methods and reachlab's choices); see the module docstring."""

    lambda0: object = doc_field("paper", "λ₀ of the cost terms: 'paper' (the paper's presets, read in SI), "
                                         "'rule' (the paper's rule λ₀ = 1/J at the min Error solution; 'auto' "
                                         "is an alias), a number, or a table term = value")
    formulation: str = doc_field("paper", "'paper' (Eq. 2 product form, Levenberg-Marquardt) or 'constrained' "
                                          "(min Σλ₀J s.t. final error ≤ error_tol_m and ranges, SLSQP)")
    damping: str = doc_field("identity", "Levenberg-Marquardt damping: 'identity' (σI, the paper's Eq. 7) or "
                                         "'marquardt' (diag(JᵀJ), Moré 1977)")
    mu0: float = doc_field(3.0, "initial Levenberg-Marquardt damping σ₀, relative to max diag(JᵀJ) (identity) or "
                                "as is (marquardt); the paper formulation's answer depends on it (see README)")
    jacobian: str = doc_field("analytic", "'analytic' (Pinocchio derivatives) or 'fd' (finite differences on "
                                          "the 1 ms grid, the paper's method)")
    target_plane: str = doc_field("protocol", "'protocol' (target at the right hand in the paper's protocol "
                                              "posture) or 'midsagittal' (that point projected to y = 0)")
    initial_posture: str = doc_field("auto", "'auto' (mean measured standing posture when there is "
                                             "experimental data, as the paper did; else neutral), 'zero' "
                                             "(neutral standing) or an ingest output directory")
    starts: int = doc_field(1, "optimiser starts per run: start 0 is the paper's (parameters zero), starts "
                               "1…N−1 perturb it (robustness)")
    start_noise_rad: float = doc_field(1e-4, "standard deviation of the start perturbation of every "
                                             "parameter, rad")
    seed: int = doc_field(0, "seed of the start perturbations")
    error_tol_m: float = doc_field(0.002, "final hand error counted as reaching the target, m (paper: 2 mm)")
    xtol: float = doc_field(1e-6, "parameter-step tolerance of the optimiser (paper: 1e-6)")
    ftol: float = doc_field(1e-6, "relative cost-change tolerance of the optimiser (paper: 1e-6)")
    kkt_tol: float = doc_field(1e-6, "KKT-residual tolerance of the constrained formulation (residual relative "
                                     "to max(‖∇f‖, 1))")
    max_iter: int = doc_field(500, "iteration limit of the optimiser (Levenberg-Marquardt, or SLSQP in the "
                                   "constrained formulation)")
    order: int = doc_field(6, "polynomial order of the joint trajectories (≥ 6; 72 parameters at 6)")
    n_nodes: int = doc_field(30, "Gauss-Legendre nodes of the optimiser's cost integrals")
    dt_s: float = doc_field(1e-3, "reporting (and range-constraint) grid step, s (paper: 1 ms)")

    def __post_init__(self):
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731
        set_("lambda0", check_lambda0(self.lambda0))
        for name, allowed in (("formulation", FORMULATIONS), ("damping", DAMPINGS), ("jacobian", JACOBIANS),
                              ("target_plane", TARGET_PLANES)):
            _choice(name, getattr(self, name), allowed)
        if not isinstance(self.initial_posture, str) or not self.initial_posture:
            raise ParameterError(f"simulate.initial_posture: expected 'auto', 'zero' or an ingest output "
                                 f"directory, got {self.initial_posture!r}")
        set_("starts", _number("starts", self.starts, lo=1, strict_lo=False, integer=True))
        set_("start_noise_rad", _number("start_noise_rad", self.start_noise_rad, lo=0.0, strict_lo=False))
        set_("seed", _number("seed", self.seed, lo=0, strict_lo=False, integer=True))
        for name in ("error_tol_m", "xtol", "ftol", "kkt_tol", "mu0"):
            set_(name, _number(name, getattr(self, name), lo=0.0))
        set_("dt_s", _number("dt_s", self.dt_s, lo=0.0, hi=0.1))
        set_("max_iter", _number("max_iter", self.max_iter, lo=1, strict_lo=False, integer=True))
        set_("order", _number("order", self.order, lo=6, strict_lo=False, integer=True))
        set_("n_nodes", _number("n_nodes", self.n_nodes, lo=4, strict_lo=False, integer=True))

    def run_fields(self, start: int = 0) -> dict:
        """The settings that determine one run from start ``start`` (what its cache key hashes)."""
        d = {k: v for k, v in self.to_dict().items() if k not in NOT_PER_RUN}
        if isinstance(d["lambda0"], dict):
            d["lambda0"] = sorted(d["lambda0"].items())
        if start == 0:  # the paper's start does not depend on the perturbation settings
            d.pop("start_noise_rad")
            d.pop("seed")
        return d

    def to_dict(self) -> dict:
        """Plain JSON-serialisable dict of every field."""
        return {f.name: getattr(self, f.name) for f in dataclasses.fields(SimulationSettings)}

    @classmethod
    def from_dict(cls, d: dict) -> "SimulationSettings":
        """Inverse of :meth:`to_dict` (unknown keys → :class:`ParameterError`)."""
        known = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ParameterError(f"simulation settings: unknown keys {unknown}: expected among {sorted(known)}")
        return cls(**d)

    def __repr__(self) -> str:
        """Only the fields that differ from the defaults, e.g. ``SimulationSettings(formulation='constrained')``
        (``eval`` of it gives the same settings)."""
        default = SimulationSettings()
        changed = [f"{f.name}={getattr(self, f.name)!r}" for f in dataclasses.fields(SimulationSettings)
                   if getattr(self, f.name) != getattr(default, f.name)]
        return f"{type(self).__name__}({', '.join(changed)})"


def simulation_settings(cfg) -> SimulationSettings:
    """The :class:`SimulationSettings` part of a ``[simulate]`` config (which adds the subject)."""
    return SimulationSettings(**{f.name: getattr(cfg, f.name) for f in dataclasses.fields(SimulationSettings)})
