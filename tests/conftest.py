from pathlib import Path

import numpy as np
import pytest

import reachlab as rl


@pytest.fixture(scope="session")
def body():
    """The paper's averaged simulation subject."""
    return rl.build_body(rl.Subject(mass_kg=68.59, height_m=1.6912, sex="mixed"))


@pytest.fixture(scope="session")
def male_body():
    return rl.build_body(rl.Subject(mass_kg=70.0, height_m=1.75, sex="male"))


def smooth_motion(n_dof: int, t: np.ndarray, *, seed: int = 0, amplitude: float = 0.3):
    """A smooth random motion (sum of sines) and its exact derivatives, (T, n_dof) each."""
    rng = np.random.default_rng(seed)
    q = np.zeros((t.size, n_dof)); qd = np.zeros_like(q); qdd = np.zeros_like(q)
    for _ in range(3):
        a = rng.uniform(-amplitude, amplitude, n_dof) / 3
        w = rng.uniform(1.0, 8.0, n_dof)
        ph = rng.uniform(0, 2 * np.pi, n_dof)
        arg = np.outer(t, w) + ph
        q += a * np.sin(arg); qd += a * w * np.cos(arg); qdd -= a * w**2 * np.sin(arg)
    return q, qd, qdd


@pytest.fixture(scope="session")
def small_study(tmp_path_factory):
    """A small synthetic study (3 subjects, 1 trial per target), ingested once per session."""
    from reachlab.ingest import ingest
    from reachlab.synth import synth_cohort

    root = tmp_path_factory.mktemp("study")
    raw, processed = root / "raw", root / "processed"
    synth_cohort(raw, subjects=3, seed=1, trials=1)
    report = ingest(raw, processed)
    assert not report.failed, report.failed
    return raw, processed


# --- the synthetic study drawn by the figure, trajectory-curve and report tests
@pytest.fixture(scope="session")
def study_bundle(body):
    """(StudyCurves, metrics DataFrame) of the small synthetic study."""
    from tests.figures.synthetic import shared_study

    return shared_study(body)


@pytest.fixture(scope="session")
def study(study_bundle):
    return study_bundle[0]


# --- one changed value per SimulationSettings field (tests/cli/test_common.py,
# tests/study/test_compare.py)
CHANGES = {"lambda0": "rule", "formulation": "constrained", "damping": "marquardt", "mu0": 0.5,
           "jacobian": "fd", "target_plane": "midsagittal", "starts": 2, "start_noise_rad": 0.01, "seed": 5,
           "error_tol_m": 0.003, "xtol": 1e-7, "ftol": 1e-7, "kkt_tol": 1e-5, "max_iter": 50, "order": 7,
           "n_nodes": 20, "dt_s": 0.002, "initial_posture": "zero", "hand_load_kg": 5.0, "tie_break": "least_power"}


# --- a comparison against the paper's summary with the angular-jerk example plug-in
# (tests/study/test_compare.py, tests/cli/test_compare_cmd.py); module-scoped: each module
# runs it once, in its own directory
EXAMPLE = str(Path(__file__).resolve().parents[1] / "examples" / "costs" / "angular_jerk.py") + ":MinAngularJerk"
PLUGIN = f"error+{EXAMPLE}"


@pytest.fixture(scope="module")
def result(tmp_path_factory):
    from reachlab.settings import CompareSettings
    from reachlab.study.compare import ComparisonSpec, run_comparison

    out = tmp_path_factory.mktemp("compare")
    return run_comparison(ComparisonSpec(CompareSettings(costs=(PLUGIN,), correction="holm")), out_dir=out), out
