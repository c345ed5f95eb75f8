"""The page: one file, nothing fetched from outside, its data and styles from the figures' registry."""
from __future__ import annotations

import json
import re

from reachlab.figures.strategy_style import DEFAULT_STYLES
from reachlab.viewer.page import render, write_page
from reachlab.viewer.pack import unpack
from reachlab.viewer.source import Source, study_clips


def _meta(text):
    return json.loads(re.search(r'<script type="application/json" id="rl-meta">(.*?)</script>', text, re.S)
                      .group(1).replace("<\\/", "</"))


def test_self_contained_page_with_the_figure_styles(view_study, tmp_path):
    _, processed, sims = view_study
    clips = study_clips(Source("comparison", processed, sims))
    text = render(clips, title="a </script> title", synthetic=True)
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", text)  # no script, style or image from outside
    assert "</script> title" not in text.split("<body>")[1]  # the title is escaped
    meta = _meta(text)
    assert meta["synthetic"] and meta["costs"] == ["error", "min-jerk"]
    for name in ("experiment", "error", "min-jerk"):
        assert meta["styles"][name]["color"] == DEFAULT_STYLES.style(name).color
    assert meta["styles"]["min-jerk"]["dash"] and not meta["styles"]["error"]["dash"]
    data = re.search(r'<script type="text/plain" id="rl-data">(.*?)</script>', text, re.S).group(1)
    decoded = unpack(meta["clips"], data)
    assert len(decoded) == len(clips) and abs(decoded[0][0] - clips[0].points).max() < 1e-4
    out = write_page(clips, tmp_path / "v.html", title="t")
    assert out.read_text(encoding="utf-8").startswith("<!DOCTYPE html>") and not list(tmp_path.glob("*.tmp"))
