import shutil
from pathlib import Path

import numpy as np
import pytest

import reachlab as rl
from reachlab.settings import IngestSettings

#: the real quiet-standing Plug-in Gait trial and its plates (tests/data/README.md)
VUA_DIR = Path(__file__).resolve().parent / "data" / "vua-static"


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


@pytest.fixture(scope="session")
def vua(tmp_path_factory):
    """``(raw folder, IngestSettings)``: the real quiet-standing Plug-in Gait trial of tests/data/vua-static as a lab
    would name it — a static (calibration) copy and the trial — with its plates as the described CSV (lab frame)."""
    raw = tmp_path_factory.mktemp("vua")
    shutil.copy2(VUA_DIR / "neu_t169_f250f350.c3d", raw / "vua_static.c3d")
    shutil.copy2(VUA_DIR / "neu_t169_f250f350.c3d", raw / "vua_stand_1.c3d")
    shutil.copy2(VUA_DIR / "neu_t169_f250f350_F1Cop1F2Cop2.csv", raw / "vua_stand_1_plates.csv")
    (raw / "subjects.csv").write_text("subject,sex,age_yr,mass_kg,height_m\nvua,male,,81.0,1.74\n")
    plates = {"delimiter": ",", "header_line": 0, "time_column": 1,
              "plates": [{"name": "1", "force": [2, 3, 4], "cop": [5, 6, 7]},
                         {"name": "2", "force": [8, 9, 10], "cop": [11, 12, 13]}]}
    cfg = IngestSettings(kind="markers", static_file="{subject}_static.c3d", force_plates="{stem}_plates.csv",
                       plate_format=plates, plate_time_offset_s=-5.0)   # the C3D starts at 0, the CSV at 5.0 s
    return raw, cfg
