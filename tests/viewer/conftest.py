"""A tiny study for the viewer tests: one synthetic subject's middle reach and two simulations of that target."""
from __future__ import annotations

import pytest

from reachlab.ingest import ingest
from reachlab.simulation.runner import RunSpec, run_specs
from reachlab.synth import synth_cohort


@pytest.fixture(scope="session")
def view_study(tmp_path_factory):
    """(raw, processed, simulations) folders: 1 subject × middle × 1 trial; min Error and min jerk for middle."""
    root = tmp_path_factory.mktemp("view_study")
    synth_cohort(root / "raw", subjects=1, seed=2, trials=1, targets=("middle",))
    assert not ingest(root / "raw", root / "processed").failed
    run_specs([RunSpec(68.59, 1.6912, "mixed", "middle", c) for c in ("error", "jerk")], root / "sims")
    return root / "raw", root / "processed", root / "sims"
