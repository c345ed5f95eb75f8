"""reachlab.figures.strategy_style: strategy labels and colours, plug-in styles, the default registry."""
from __future__ import annotations

import pytest
from matplotlib.colors import to_hex, to_rgba
from matplotlib.lines import Line2D

from reachlab.errors import ReachlabError
from reachlab.figures import FIGURES, PLUGIN_PALETTE, StyleRegistry, draw_figure
from reachlab.figures.strategy_style import BAND_EDGE_WIDTH_PT, DEFAULT_STYLES, band_kwargs


def test_style_registry_labels_and_distinct_plugin_colours():
    reg = StyleRegistry()
    assert [reg.label(n) for n in ("error", "power", "com", "power+com", "min-jerk", "experiment")] == \
        ["min Error", "min Power", "min COM", "min Power+COM", "min Jerk", "Experiment"]
    names = ["error", "power", "com", "power+com", "min-jerk", "experiment"] + [f"plug{i}" for i in range(12)]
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
    assert reg.order(["min-jerk", "zz", "power", "experiment", "aa"]) == ["experiment", "power", "aa", "zz", "min-jerk"]
    with pytest.raises(ReachlabError, match="StrategyStyle"):
        reg.register("x", "red")


def test_default_registry_untouched_by_copy():
    reg = DEFAULT_STYLES.copy()
    from reachlab.figures import StrategyStyle

    reg.register("mine", StrategyStyle("My cost", "#123456"))
    assert reg.label("mine") == "My cost" and DEFAULT_STYLES.label("mine") == "mine"


def _drawn_styles(fig) -> dict:
    """label -> {(colour, linestyle)} of every labelled line and legend handle of a figure."""
    out: dict = {}
    lines = [ln for ax in fig.axes for ln in ax.lines if not ln.get_label().startswith("_")]
    for leg in fig.legends:
        for handle, text in zip(leg.legend_handles, leg.get_texts()):
            if isinstance(handle, Line2D):
                handle.set_label(text.get_text().split(" (")[0])
                lines.append(handle)
    for ln in lines:
        out.setdefault(ln.get_label(), set()).add((to_hex(ln.get_color()), str(ln.get_linestyle())))
    return out


def test_every_strategy_looks_the_same_in_every_figure(study):
    """One colour and line style per strategy across Figures 2, 3, 4 and 6 (lines and legend), and the
    same colour in Figure 5 (postures solid: dash patterns do not read on short thick segments)."""
    expected = {DEFAULT_STYLES.label(n): (to_hex(s.color), s.linestyle)
                for n, s in DEFAULT_STYLES.resolve(["experiment", *study.costs]).items()}
    seen: dict = {}
    for name in FIGURES:
        for label, styles in _drawn_styles(draw_figure(name, study)).items():
            assert label in expected, (name, label)
            colours = {c for c, _ in styles}
            assert colours == {expected[label][0]}, (name, label, styles)
            if name != "figure5":
                seen.setdefault(label, set()).update(styles)
    assert set(seen) == set(expected)
    for label, styles in seen.items():
        assert len(styles) == 1, (label, styles)
        drawn_ls = next(iter(styles))[1]
        assert drawn_ls == Line2D([], [], linestyle=expected[label][1]).get_linestyle(), label


def test_band_kwargs_fill_lighter_than_edge():
    kw = band_kwargs("#0072B2")
    assert kw["facecolor"][:3] == kw["edgecolor"][:3] == to_rgba("#0072B2")[:3]
    assert 0 < kw["facecolor"][3] < kw["edgecolor"][3] <= 1 and kw["linewidth"] == BAND_EDGE_WIDTH_PT > 0
