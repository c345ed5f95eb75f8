"""Section ``[simulate]``: how to simulate (:class:`SimulationSettings`) and whom (:class:`SubjectSettings`).

Every command that simulates — ``simulate``, ``compare`` (``--personalised`` included), ``sweep``,
``fit`` (its inner problems) and ``report`` (which re-reads what ``compare`` recorded) — is handed
exactly one :class:`SimulationSettings`, hashes it into every run's cache key
(:meth:`SimulationSettings.run_fields`) and records it in its outputs.  The simulated subject of
``simulate`` and ``compare`` (``[simulate] mass_kg``, ``height_m``, ``sex``) is not part of it: a
run's body is part of the run itself (sweeps and personalised runs take each subject's own); a load
held in the right hand (``hand_load_kg``) is part of the task, so it is a simulation setting: every
run's body is built holding it (:func:`reachlab.body.model.build_body`).

Units
-----
SI: ``error_tol_m`` m, ``dt_s`` s, ``start_noise_rad`` rad, ``mass_kg`` and ``hand_load_kg`` kg, ``height_m`` m;
tolerances dimensionless.
"""
from __future__ import annotations

from collections.abc import Mapping

from reachlab.limits import MAX_HAND_LOAD_KG
from reachlab.settings.declare import Invalid, Settings, setting
from reachlab.vocabulary import SEXES, TARGET_PLANES

LAMBDA0_RULES = ("paper", "rule", "auto")   # 'auto' is the old name of 'rule'
JACOBIANS = ("analytic", "fd")
FORMULATIONS = ("paper", "constrained")
DAMPINGS = ("identity", "marquardt")
INITIAL_POSTURES = ("auto", "zero")         # … or an ingest output directory
TIE_BREAKS = ("none", "least_power", "nearest_start")


def check_lambda0(v):
    """'paper', 'rule' ('auto'), a number ≥ 0, or ``{term: one of those}``."""
    if isinstance(v, Mapping):
        return {str(k): check_lambda0(x) for k, x in v.items()}
    if isinstance(v, str) and v in LAMBDA0_RULES:
        return v
    if isinstance(v, (int, float)) and not isinstance(v, bool) and v >= 0 and v != float("inf"):
        return float(v)
    raise Invalid(f"one of {', '.join(LAMBDA0_RULES)}, a number ≥ 0 or a table term = value")


def number_or_text(text: str):
    """Command-line text → a number if it reads as one (``--lambda0 1e-3``), else the text (``--lambda0 rule``)."""
    try:
        return float(text)
    except ValueError:
        return text


def _posture(v: str) -> str:
    if not v:
        raise Invalid("'auto', 'zero' or an ingest output directory")
    return v


def target_plane():
    """The one declaration of ``target_plane``: ingest measures the trials' hand-to-target distance in it,
    the simulations aim at it (each stage has its own value)."""
    return setting("protocol", "target plane: 'protocol' (the right hand in the paper's protocol posture) or "
                               "'midsagittal' (that point projected to y = 0)", choices=TARGET_PLANES,
                   flag="--target-plane")


class SimulationSettings(Settings, section="simulate"):
    """How to simulate (the paper's Methods and reachlab's choices); see the module docstring."""

    lambda0: object = setting("paper", "λ₀ of the cost terms: 'paper' (the paper's presets, read in SI), 'rule' "
                                       "(the paper's rule λ₀ = 1/J at the min Error solution; 'auto' is an alias), "
                                       "a number, or a table term = value",
                              check=check_lambda0, flag="--lambda0", parse=number_or_text)
    formulation: str = setting("paper", "'paper' (Eq. 2 product form, Levenberg-Marquardt) or 'constrained' "
                                        "(min Σλ₀J s.t. final error ≤ error_tol_m and ranges, SLSQP)",
                               choices=FORMULATIONS, flag="--formulation")
    damping: str = setting("identity", "Levenberg-Marquardt damping: 'identity' (σI, the paper's Eq. 7) or "
                                       "'marquardt' (diag(JᵀJ), Moré 1977)", choices=DAMPINGS, flag="--damping")
    mu0: float = setting(3.0, "initial Levenberg-Marquardt damping σ₀, relative to max diag(JᵀJ) (identity) or as "
                              "is (marquardt); the paper formulation's answer depends on it (see README)", gt=0.0)
    jacobian: str = setting("analytic", "'analytic' (Pinocchio derivatives) or 'fd' (finite differences on the "
                                        "1 ms grid, the paper's method)", choices=JACOBIANS, flag="--jacobian")
    target_plane: str = target_plane()
    initial_posture: str = setting("auto", "'auto' (mean measured standing posture when there is experimental "
                                           "data, as the paper did; else neutral), 'zero' (neutral standing) or an "
                                           "ingest output directory", check=_posture, flag="--initial-posture",
                                   cache="none")
    starts: int = setting(1, "optimiser starts per run: start 0 is the paper's (parameters zero), starts 1…N−1 "
                             "perturb it (robustness)", ge=1, flag="--starts", cache="none")
    start_noise_rad: float = setting(1e-4, "standard deviation of the start perturbation of every parameter",
                                     unit="rad", ge=0.0, flag="--start-noise", cache="perturbed")
    seed: int = setting(0, "seed of the start perturbations", ge=0, flag="--seed", cache="perturbed")
    error_tol_m: float = setting(0.002, "final hand error counted as reaching the target (paper: 2 mm)", unit="m",
                                 gt=0.0)
    xtol: float = setting(1e-6, "parameter-step tolerance of the optimiser (paper: 1e-6)", gt=0.0)
    ftol: float = setting(1e-6, "relative cost-change tolerance of the optimiser (paper: 1e-6)", gt=0.0)
    kkt_tol: float = setting(1e-6, "KKT-residual tolerance of the constrained formulation (residual relative to "
                                   "max(‖∇f‖, 1))", gt=0.0)
    max_iter: int = setting(500, "iteration limit of the optimiser (Levenberg-Marquardt, or SLSQP in the "
                                 "constrained formulation)", ge=1)
    order: int = setting(6, "polynomial order of the joint trajectories (≥ 6; 72 parameters at 6)", ge=6)
    n_nodes: int = setting(30, "Gauss-Legendre nodes of the optimiser's cost integrals", ge=4)
    dt_s: float = setting(1e-3, "reporting (and range-constraint) grid step (paper: 1 ms)", unit="s", gt=0.0,
                          le=0.1)
    hand_load_kg: float = setting(0.0, "a load held in the right hand (at the third metacarpal head) for the whole "
                                       "reach: how each cost predicts reaching with a weight (0 = none, the paper)",
                                  unit="kg", ge=0.0, le=MAX_HAND_LOAD_KG, flag="--hand-load-kg")

    tie_break: str = setting("nearest_start", "a constrained optimum that is not unique (flat directions of its reduced "
                                     "Hessian, e.g. min COM, min Error): 'nearest_start' (among its minimisers the one "
                                     "nearest the paper's start parameters), 'least_power' (the one with least "
                                     "power²) or 'none' (the unmodified problem: the answer depends on the start)",
                             choices=TIE_BREAKS, flag="--tie-break")

    def run_fields(self, start: int = 0) -> dict:
        """The settings that determine one run from start ``start`` (what its cache key hashes).

        The declared ``cache`` of each setting says: ``starts`` and ``initial_posture`` change no
        single run (the posture is part of the run spec), ``start_noise_rad`` and ``seed`` only a
        perturbed start (the paper's start 0 does not depend on them).
        """
        d = self.cache_fields(perturbed=start != 0)
        if d["hand_load_kg"] == 0.0:    # no load: the keys of the runs made before the setting existed
            del d["hand_load_kg"]
        if d["tie_break"] == "none" or d["formulation"] != "constrained":  # no effect: the keys of before
            del d["tie_break"]
        if isinstance(d["lambda0"], dict):
            d["lambda0"] = sorted(d["lambda0"].items())
        return d


class SubjectSettings(Settings, section="simulate"):
    """The simulated subject of ``simulate``, ``compare`` and ``model`` (keys of ``[simulate]``)."""

    mass_kg: float = setting(68.59, "simulated body mass (the paper's mean subject)", unit="kg", gt=0.0,
                             flag="--mass")
    height_m: float = setting(1.6912, "simulated stature", unit="m", gt=0.0, flag="--height")
    sex: str = setting("mixed", "'male', 'female' or 'mixed' (de Leva tables weighted 7:8 as in the paper)",
                       choices=SEXES, flag="--sex")
