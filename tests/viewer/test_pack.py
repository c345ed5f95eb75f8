"""Packing: what the page decodes is the clip to within half a quantisation step; out-of-range data is refused."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from reachlab.errors import ParameterError
from reachlab.viewer.clips import POINTS, Clip
from reachlab.viewer.pack import POINT_STEP_M, pack, unpack


def _clip(rng, n, scale=1.0):
    pts = np.cumsum(rng.normal(0, 0.01, (n, len(POINTS), 3)), axis=0) + rng.uniform(-1, 1, (1, len(POINTS), 3))
    return Clip(pts, {"hand_speed": scale * rng.normal(size=n), "knee_flex": rng.normal(size=n) * 40}, 0.01,
                {"kind": "trial", "id": "x", "value": np.float64(1.5), "missing": np.nan})


@settings(max_examples=25, deadline=None)
@given(st.integers(0, 2**31 - 1), st.integers(2, 40), st.floats(1e-3, 1e3))
def test_round_trip_within_half_a_step(seed, n, scale):
    rng = np.random.default_rng(seed)
    clips = [_clip(rng, n, scale), _clip(rng, n + 3)]
    meta, data = pack(clips)
    for clip, (pts, curves), m in zip(clips, unpack(meta, data), meta):
        assert np.abs(pts - clip.points).max() <= POINT_STEP_M / 2 + 1e-12
        for i, key in enumerate(m["curves"]):
            assert np.abs(curves[key] - clip.curves[key]).max() <= m["steps"][i] / 2 * (1 + 1e-9)
    assert meta[1]["byte_offset"] == meta[0]["byte_length"] > 0
    assert meta[0]["value"] == 1.5 and meta[0]["missing"] is None


def test_the_same_clips_pack_to_the_same_text():
    a = pack([_clip(np.random.default_rng(3), 30)])
    assert a == pack([_clip(np.random.default_rng(3), 30)])


def test_positions_beyond_the_int16_range_are_refused():
    clip = _clip(np.random.default_rng(0), 5)
    clip.points[2, 0, 0] = 4.0  # 4 m: beyond ±3.2767 m at 0.1 mm
    with pytest.raises(ParameterError, match="int16"):
        pack([clip])
