"""A tiny study for the viewer and per-trial plot tests: one synthetic subject's middle reach with its force
plates, and two simulations of that target."""
from __future__ import annotations

import pytest

from reachlab.ingest import ingest
from reachlab.settings import IngestSettings
from reachlab.simulation.costspec import MIN_JERK_MOTION
from reachlab.simulation.runner import RunSpec, run_specs
from reachlab.synth import synth_cohort
from reachlab.synth.plates import PLATE_PATTERN, synth_plates


@pytest.fixture(scope="session")
def view_study(tmp_path_factory):
    """(raw, processed, simulations) folders: 1 subject × middle × 1 trial with plates; min Error and min jerk."""
    root = tmp_path_factory.mktemp("view_study")
    trials = synth_cohort(root / "raw", subjects=1, seed=2, trials=1, targets=("middle",))
    synth_plates(root / "raw", trials, seed=2)
    assert not ingest(root / "raw", root / "processed", settings=IngestSettings(force_plates=PLATE_PATTERN)).failed
    run_specs([RunSpec(68.59, 1.6912, "mixed", "middle", c) for c in ("error", MIN_JERK_MOTION)], root / "sims")
    return root / "raw", root / "processed", root / "sims"


@pytest.fixture(scope="session")
def marker_study(tmp_path_factory):
    """(raw, processed) folders of a marker ingest: 1 synthetic subject × middle × 1 trial as noise-free virtual
    Plug-in Gait markers (``reachlab synth --markers plug-in-gait``) with its two force plates in the lab, ingested
    with the folder's settings (the plates placed by the lab frame the markers give)."""
    from reachlab.synth.marker_cohort import MarkerOptions

    root = tmp_path_factory.mktemp("view_markers")
    synth_cohort(root / "cohort", subjects=1, seed=4, trials=1, targets=("middle",), markers=MarkerOptions())
    raw = root / "cohort" / "markers" / "c3d"
    cfg = IngestSettings(kind="markers", static_file="{subject}_static.c3d", force_plates="{stem}_grf.mot")
    failed = ingest(raw, root / "processed", settings=cfg).failed
    assert not failed, failed
    return raw, root / "processed"
