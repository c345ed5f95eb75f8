"""One colour, line style and label per strategy, shared by every figure and the report.

Every figure takes its strategy colours and line styles from here (:meth:`StyleRegistry.resolve`),
so a strategy looks the same in Figures 2–6 and the report; the experimental ± SE band and the
SE ellipses use :func:`band_kwargs` (a translucent fill in the experiment's colour with a thin,
darker edge, visible even where the band is narrower than the mean line).

Built-in strategies have fixed styles (Okabe–Ito colour-blind-safe colours); any other
(plug-in) cost name gets a colour from :data:`PLUGIN_PALETTE` chosen deterministically from
its name (CRC-32), with collisions between the plug-ins of one figure resolved by probing the
palette in name order, so plug-ins are always distinct from each other and from the built-ins.

Units
-----
Line widths in points, font sizes in points.
"""
from __future__ import annotations

import zlib
from dataclasses import dataclass
from types import MappingProxyType

from matplotlib.colors import to_rgba

from reachlab.errors import ParameterError
from reachlab.vocabulary import EXPERIMENT, MIN_JERK, PAPER_STRATEGIES, REFERENCE_MOTIONS, STRATEGY_LABELS

#: Built-in strategy order in legends and tables.
BUILTIN_ORDER = (EXPERIMENT, *PAPER_STRATEGIES, *REFERENCE_MOTIONS)


@dataclass(frozen=True)
class StrategyStyle:
    """Appearance of one strategy: legend label, matplotlib colour, line style and width."""

    label: str
    color: str
    linestyle: object = "-"
    linewidth: float = 1.4
    zorder: float = 2.0

    def line_kwargs(self) -> dict:
        """Keyword arguments for ``Axes.plot``."""
        return dict(color=self.color, linestyle=self.linestyle, linewidth=self.linewidth,
                    zorder=self.zorder, label=self.label)


_BUILTIN = MappingProxyType({
    "experiment": StrategyStyle(STRATEGY_LABELS["experiment"], "#000000", "-", 2.0, 3.0),
    "error": StrategyStyle(STRATEGY_LABELS["error"], "#D55E00", "-"),
    "power": StrategyStyle(STRATEGY_LABELS["power"], "#0072B2", "--"),
    "com": StrategyStyle(STRATEGY_LABELS["com"], "#009E73", "-."),
    "power+com": StrategyStyle(STRATEGY_LABELS["power+com"], "#CC79A7", "-", 1.8),
    MIN_JERK: StrategyStyle(STRATEGY_LABELS[MIN_JERK], "#E69F00", ":", 1.8),
})
#: Colours for plug-in costs (none used by a built-in strategy).
PLUGIN_PALETTE = ("#56B4E9", "#8C564B", "#9467BD", "#17BECF", "#BCBD22", "#7F7F7F", "#1F3A93",
                  "#B22222", "#2E8B57", "#FF69B4")
_PLUGIN_LINESTYLES = ((0, (5, 1.5, 1, 1.5)), (0, (1, 1)), (0, (8, 2)), "-")

#: The ± SE band / SE ellipses: fill opacity, edge opacity and edge width (pt), in the band's colour.
BAND_FACE_ALPHA = 0.25
BAND_EDGE_ALPHA = 0.8
BAND_EDGE_WIDTH_PT = 0.7


def band_kwargs(color) -> dict:
    """``facecolor``, ``edgecolor`` and ``linewidth`` of an SE band or ellipse in ``color``.

    The fill is translucent (:data:`BAND_FACE_ALPHA`) and the outline darker
    (:data:`BAND_EDGE_ALPHA`, :data:`BAND_EDGE_WIDTH_PT` pt), so the band's extent reads even
    where it is barely wider than the mean line drawn over it.

    Notes
    -----
    Units: ``linewidth`` in points.
    """
    return dict(facecolor=to_rgba(color, BAND_FACE_ALPHA), edgecolor=to_rgba(color, BAND_EDGE_ALPHA),
                linewidth=BAND_EDGE_WIDTH_PT)


#: matplotlib rc settings of every reachlab figure: print-size fonts, real text in PDFs.
RC_PARAMS = MappingProxyType({
    "font.size": 8.0, "axes.titlesize": 9.0, "axes.labelsize": 8.0, "xtick.labelsize": 7.0,
    "ytick.labelsize": 7.0, "legend.fontsize": 7.5, "figure.titlesize": 11.0,
    "pdf.fonttype": 42, "ps.fonttype": 42, "svg.fonttype": "none", "axes.spines.top": False,
    "axes.spines.right": False, "savefig.dpi": 200, "lines.solid_capstyle": "round",
})


class StyleRegistry:
    """Strategy name → :class:`StrategyStyle`, with deterministic styles for unknown names.

    Parameters
    ----------
    overrides : dict, optional
        ``name -> StrategyStyle`` replacing or adding fixed styles.
    """

    def __init__(self, overrides: dict | None = None):
        self._fixed = dict(_BUILTIN)
        for name, style in (overrides or {}).items():
            self.register(name, style)

    def register(self, name: str, style: StrategyStyle) -> None:
        """Fix the style of ``name`` (e.g. a plug-in cost with a preferred colour)."""
        if not isinstance(name, str) or not name:
            raise ParameterError(f"strategy name: expected a non-empty str, got {name!r}")
        if not isinstance(style, StrategyStyle):
            raise ParameterError(f"style of {name!r}: expected a StrategyStyle, got {type(style).__name__}")
        self._fixed[name] = style

    def label(self, name: str) -> str:
        """Human legend label: "min Power+COM", "Experiment", a plug-in by its name."""
        return self._fixed[name].label if name in self._fixed else str(name)

    def order(self, names) -> list[str]:
        """Distinct ``names``: built-ins in :data:`BUILTIN_ORDER`, plug-ins sorted, the reference motions (min jerk) last."""
        names = list(dict.fromkeys(str(n) for n in names))
        builtin = [n for n in BUILTIN_ORDER if n in names and n not in REFERENCE_MOTIONS]
        fixed = sorted(n for n in names if n in self._fixed and n not in BUILTIN_ORDER)
        plugins = sorted(n for n in names if n not in self._fixed)
        return builtin + fixed + plugins + [m for m in REFERENCE_MOTIONS if m in names]

    def resolve(self, names) -> dict[str, StrategyStyle]:
        """Styles of all ``names`` at once; plug-ins distinct from each other (see module doc)."""
        out, taken = {}, set()
        for name in self.order(names):
            if name in self._fixed:
                out[name] = self._fixed[name]
                continue
            n_col = len(PLUGIN_PALETTE)
            start = zlib.crc32(name.encode("utf-8")) % n_col
            slots = [r * n_col + (start + k) % n_col for r in range(len(_PLUGIN_LINESTYLES)) for k in range(n_col)]
            slot = next((s for s in slots if s not in taken), slots[0])  # next free colour, then line style
            taken.add(slot)
            color = PLUGIN_PALETTE[slot % len(PLUGIN_PALETTE)]
            ls = _PLUGIN_LINESTYLES[slot // len(PLUGIN_PALETTE)]
            out[name] = StrategyStyle(str(name), color, ls, 1.5)
        return out

    def style(self, name: str) -> StrategyStyle:
        """Style of one name (a plug-in gets its preferred palette colour)."""
        return self.resolve([name])[name]

    def copy(self) -> "StyleRegistry":
        """An independent copy (register on it without touching the default registry)."""
        new = StyleRegistry()
        new._fixed = dict(self._fixed)
        return new


#: The registry used when a figure function gets ``styles=None``.
DEFAULT_STYLES = StyleRegistry()


def strategy_label(name: str, *, styles: StyleRegistry | None = None) -> str:
    """Human label of a strategy name (see :meth:`StyleRegistry.label`)."""
    return (styles or DEFAULT_STYLES).label(name)

