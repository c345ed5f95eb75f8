"""reachlab.figures.style: strategy labels and colours, plug-in styles, the default registry."""
from __future__ import annotations

import pytest

from reachlab.errors import ReachlabError
from reachlab.figures import PLUGIN_PALETTE, StyleRegistry
from reachlab.figures.style import DEFAULT_STYLES


def test_style_registry_labels_and_distinct_plugin_colours():
    reg = StyleRegistry()
    assert [reg.label(n) for n in ("error", "power", "com", "power+com", "jerk", "experiment")] == \
        ["min Error", "min Power", "min COM", "min Power+COM", "min Jerk", "Experiment"]
    names = ["error", "power", "com", "power+com", "jerk", "experiment"] + [f"plug{i}" for i in range(12)]
    styles = reg.resolve(names)
    builtin_colours = {styles[n].color for n in names[:6]}
    plugins = [n for n in reg.order(names) if n.startswith("plug")]  # resolved in this (sorted) order
    plugin_styles = [(styles[n].color, str(styles[n].linestyle)) for n in plugins]
    assert len(set(plugin_styles)) == 12, "plug-in styles must be distinct"
    assert {c for c, _ in plugin_styles}.isdisjoint(builtin_colours)
    assert len({c for c, _ in plugin_styles[:10]}) == len(PLUGIN_PALETTE), "first 10 plug-ins: distinct colours"
    assert reg.resolve(names) == styles, "deterministic"
    assert reg.style("my_cost") == StyleRegistry().style("my_cost")
    assert reg.label("my_cost") == "my_cost"
    assert reg.order(["jerk", "zz", "power", "experiment", "aa"]) == ["experiment", "power", "aa", "zz", "jerk"]
    with pytest.raises(ReachlabError, match="StrategyStyle"):
        reg.register("x", "red")


def test_default_registry_untouched_by_copy():
    reg = DEFAULT_STYLES.copy()
    from reachlab.figures import StrategyStyle

    reg.register("mine", StrategyStyle("My cost", "#123456"))
    assert reg.label("mine") == "My cost" and DEFAULT_STYLES.label("mine") == "mine"
