"""The [ingest] section of reachlab.toml (IngestConfig): the paper's defaults, each field validated."""
from __future__ import annotations

import pytest

from reachlab.study.config import load_config
from reachlab.errors import ReachlabError


def test_defaults_are_the_papers():
    c = load_config(None).ingest
    assert (c.window, c.order, c.static_s, c.static_file) == (61, 4, 0.5, None)
    assert (c.leg, c.speed_threshold) == ("mean", 0.05)
    assert c.max_gap_samples == 6


@pytest.mark.parametrize("text, match", [
    ("[ingest]\nwindow = 60\n", r"reachlab\.toml: ingest\.window: expected an odd"),
    ("[ingest]\norder = 61\n", r"ingest\.order"),
    ("[ingest]\nleg = \"both\"\n", r"ingest\.leg"),
    ("[ingest]\nspeed_threshold = 5\n", r"ingest\.speed_threshold"),
    ("[ingest]\nwindow = \"61\"\n", r"ingest\.window: expected an integer"),
    ("[ingest]\nend_effector = \"nose\"\n", r"ingest\.end_effector: expected one of r_fingertip, r_met3, r_wrist_jc, got 'nose'"),
    ("[ingest]\nstatic_s = 100\n", r"ingest\.static_s: expected a number in \(0\.0, 30\.0\), got 100"),
    ("[ingest]\nstatic_s = \"half\"\n", r"ingest\.static_s: expected a number"),
])
def test_errors_name_key_and_file(tmp_path, text, match):
    p = tmp_path / "reachlab.toml"
    p.write_text(text)
    with pytest.raises(ReachlabError, match=match):
        load_config(p)
