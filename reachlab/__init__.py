"""reachlab — optimisation-based full-body reaching (Sha & Thomas) on Pinocchio.

Public API::

    import reachlab as rl
    subj = rl.Subject(mass_kg=68.59, height_m=1.6912, sex="mixed")
    body = rl.build_body(subj)
    dyn = rl.inverse_dynamics(body, q, qd, qdd)
    rl.target_position(body, "high")
    res = rl.simulate(body, target="high", cost="power+com")
    rl.stats.one_sample_ttest(49.1, mean=58.7, sem=17.9, n=15)
"""
import importlib

from reachlab._version import __version__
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

_LAZY = ("stats", "ingest", "figures", "report", "synth", "study")


def __getattr__(name):  # rl.stats, rl.ingest … imported on first use (keeps `import reachlab` light)
    if name in _LAZY:
        return importlib.import_module(f".{name}", __name__)
    if name == "fit":  # rl.fit(processed, subjects_csv, terms=…, out_dir=…) → FitResult, loaded on first use
        return importlib.import_module(".study.fit_subjects", __name__).run_fit
    raise AttributeError(f"module 'reachlab' has no attribute {name!r}")

__all__ = [
    "Subject", "Body", "build_body", "inverse_dynamics", "InverseDynamicsResult", "differentiate",
    "target_position", "movement_duration_s", "TARGETS", "DOF_NAMES", "JOINTS", "ReachlabError",
    "simulate", "SimulationResult", "SimulationSettings", "__version__",
]
