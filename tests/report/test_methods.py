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


def test_the_run_settings_are_listed_from_their_declarations():
    from reachlab.report import SETTINGS_KEY
    from reachlab.settings import IngestSettings, SimulationSettings

    blocks = methods_blocks({SETTINGS_KEY: {"simulate": {"start_noise_rad": 0.001, "lambda0": {"power": 1.0}},
                                            "ingest": {"window": 41, "gone_key": 3, "format": None, "order": 4}}})
    items = [t for k, t in blocks if k == "item"]
    noise = SimulationSettings.declarations()["start_noise_rad"]
    assert f"simulate.start_noise_rad = 0.001 rad — {noise.doc}" in items
    assert any(t.startswith("simulate.lambda0.power = 1.0 — λ₀ of the cost terms") for t in items)
    assert f"ingest.window = 41 samples — {IngestSettings.declarations()['window'].doc}" in items
    assert "gone_key = 3" in items                  # a key of an older manifest: its value alone
    ingest = [t.split(" ")[0] for t in items if t.startswith(("ingest.", "gone"))]
    assert ingest == ["ingest.window", "ingest.order", "ingest.format", "gone_key"]   # declaration order
    assert any(t.startswith("ingest.format = unset — ") for t in items)
    assert [t for k, t in blocks if k == "heading"][-2:] == ["Settings: simulate", "Settings: ingest"]


def test_methods_state_uniqueness_and_the_tie_break_of_the_run():
    from reachlab.report import SETTINGS_KEY

    def text(tb):
        return " ".join(t for k, t in methods_blocks({SETTINGS_KEY: {"simulate": {"tie_break": tb}}}) if k == "text")
    assert "flat directions of the reduced Hessian" in text("none") and "Tie-break of this run: none" in text("none")
    assert "nearest the paper's start parameters" in text("nearest_start")
    assert "least total power squared" in text("least_power")
    assert not any("Tie-break" in t for _, t in methods_blocks({"costs": ["power"]}))
