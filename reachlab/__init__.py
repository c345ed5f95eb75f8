"""reachlab — optimisation-based full-body reaching (Sha & Thomas) on Pinocchio.

Public API::

    import reachlab as rl
    subj = rl.Subject(mass_kg=68.59, height_m=1.6912, sex="mixed")
    body = rl.build_body(subj)
    dyn = rl.inverse_dynamics(body, q, qd, qdd)
    rl.target_position(body, "high")
    res = rl.simulate(body, target="high", cost="power+com")
    rl.stats.one_sample_ttest(49.1, mean=58.7, sem=17.9, n=15)

Every name (and every subpackage: ``rl.stats``, ``rl.ingest`` …) is imported on first use, so
``import reachlab`` — and ``reachlab --help`` — does not load Pinocchio, SciPy or pandas.
"""
from __future__ import annotations

import importlib
import typing

from reachlab._version import __version__

#: public name → the module that defines it (imported on first use)
_API = {
    "Subject": "reachlab.body.anthropometry", "Body": "reachlab.body.model", "build_body": "reachlab.body.model",
    "movement_duration_s": "reachlab.body.targets", "target_position": "reachlab.body.targets",
    "InverseDynamicsResult": "reachlab.dynamics.inverse", "inverse_dynamics": "reachlab.dynamics.inverse",
    "ReachlabError": "reachlab.errors", "SimulationSettings": "reachlab.settings",
    "differentiate": "reachlab.signals.smoothing", "SimulationResult": "reachlab.simulation.outcome",
    "simulate": "reachlab.simulation.simulate", "DOF_NAMES": "reachlab.vocabulary", "JOINTS": "reachlab.vocabulary",
    "TARGETS": "reachlab.vocabulary",
}
#: subpackages reachable as attributes (``rl.stats`` …), imported on first use
_SUBPACKAGES = ("body", "dynamics", "figures", "ingest", "inverse", "io", "kinematics", "report", "settings",
                "signals", "simulation", "stats", "study", "synth", "trajectory")

if typing.TYPE_CHECKING:  # for type checkers and the architecture test: what the public API re-exports
    from reachlab.body.anthropometry import Subject
    from reachlab.body.model import Body, build_body
    from reachlab.body.targets import movement_duration_s, target_position
    from reachlab.dynamics.inverse import InverseDynamicsResult, inverse_dynamics
    from reachlab.errors import ReachlabError
    from reachlab.settings import SimulationSettings
    from reachlab.signals.smoothing import differentiate
    from reachlab.simulation.outcome import SimulationResult
    from reachlab.simulation.simulate import simulate
    from reachlab.vocabulary import DOF_NAMES, JOINTS, TARGETS


def __getattr__(name):
    if name in _API:
        value = getattr(importlib.import_module(_API[name]), name)
    elif name in _SUBPACKAGES:
        value = importlib.import_module(f".{name}", __name__)
    elif name == "fit":  # rl.fit(processed, subjects_csv, terms=…, out_dir=…) → FitResult
        value = importlib.import_module(".study.fit_subjects", __name__).run_fit
    else:
        raise AttributeError(f"module 'reachlab' has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(_API) | set(_SUBPACKAGES) | {"fit"})


__all__ = [
    "Subject", "Body", "build_body", "inverse_dynamics", "InverseDynamicsResult", "differentiate",
    "target_position", "movement_duration_s", "TARGETS", "DOF_NAMES", "JOINTS", "ReachlabError",
    "simulate", "SimulationResult", "SimulationSettings", "__version__",
]
