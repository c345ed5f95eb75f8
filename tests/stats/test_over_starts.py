"""reachlab.stats.over_starts: a claim over starts is held only if held at every start."""
import pandas as pd

from reachlab.stats.over_starts import over_starts, share_column


def test_a_claim_is_held_over_starts_only_if_held_at_every_start():
    assert over_starts(True, {1e-4: (4, 4), 1e-2: (4, 4)}) == (
        True, "held at every start (0.0001 rad: 4 of 4 starts; 0.01 rad: 4 of 4 starts)")
    held, text = over_starts(True, {1e-4: (1, 4), 1e-2: (1, 4)})
    assert held is False and text.startswith("held at start 0 only")
    held, text = over_starts(True, {1e-4: (4, 4), 1e-2: (3, 4)})
    assert held is False and text.startswith("held at 3 of 4 starts at 0.01 rad")
    assert over_starts(False, {1e-2: (3, 4)})[1].startswith("NOT held at start 0")
    assert over_starts(True, {}) == (True, "held at start 0 (no other starts run)")
    assert over_starts(pd.NA, {1e-2: (3, 4)}) == (pd.NA, "n/a")
    assert share_column(1e-2) == "held_share_0.01_rad"
