"""reachlab.report.methods: the Methods section rendered from the run configuration."""
from __future__ import annotations

from reachlab.report import methods_blocks


def test_methods_rendered_from_config():
    blocks = methods_blocks({"filter": {"window_s": 0.123, "polyorder": 5}, "lambda0": {"com": 42.5},
                             "costs": ["power", "my_plugin"], "xyz_unknown": 7})
    items = [t for k, t in blocks if k == "item"]
    assert "filter.window_s: 0.123" in items and "lambda0.com: 42.5" in items and "xyz_unknown: 7" in items
    heads = [t for k, t in blocks if k == "heading"]
    assert heads.index("Signal filtering") < heads.index("Other settings")
    assert any("min Power, my_plugin" in t for k, t in blocks if k == "text")
    assert not any("0.05" in t for _, t in methods_blocks({}))
