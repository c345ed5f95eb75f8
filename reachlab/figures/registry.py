"""The one registry of the figures reachlab draws: name → drawing function, title, caption, report section.

Each figure module registers its figures (:func:`register`): :mod:`reachlab.figures.output` the
paper's Figures 2–6 (drawn from a :class:`~reachlab.figures.inputs.StudyCurves`, group
``"study"``), :mod:`reachlab.figures.fitted_weights` Figures 7–8 (from the ``fit.parquet`` table, group
``"fit"``).  Everything else — the files written, the report's sections, titles and captions —
is read from here (:func:`figures_of`).

Examples
--------
>>> import reachlab.figures
>>> list(figures_of("study")), list(figures_of("fit"))
(['figure2', 'figure3', 'figure4', 'figure5', 'figure6'], ['fit_weights', 'fit_heldout'])
>>> REGISTRY["fit_heldout"].section
'Figure 8'
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from reachlab.errors import ParameterError

#: what a figure is drawn from: the study's curves, or the fit table
GROUPS = ("study", "fit")


@dataclass(frozen=True)
class FigureEntry:
    """One figure: its file stem ``name``, ``draw(inputs, **kwargs) -> Figure``, the report's title,
    caption and section (``"Figure 2"`` …), its group (:data:`GROUPS`) and whether it is slow to draw."""

    name: str
    draw: Callable
    title: str
    caption: str
    section: str
    group: str = "study"
    heavy: bool = False


#: name → entry, in registration order (the report's order)
REGISTRY: dict[str, FigureEntry] = {}


def register(entry: FigureEntry, /) -> FigureEntry:
    """Add ``entry`` (a name or section registered twice is an error)."""
    if entry.group not in GROUPS:
        raise ParameterError(f"figure {entry.name!r}: group expected one of {GROUPS}, got {entry.group!r}")
    clash = [e.name for e in REGISTRY.values() if entry.name != e.name and entry.section == e.section]
    if (entry.name in REGISTRY and REGISTRY[entry.name] != entry) or clash:
        raise ParameterError(f"figure {entry.name!r}: name or section {entry.section!r} already registered")
    REGISTRY[entry.name] = entry
    return entry


def figures_of(group: str, /) -> dict[str, FigureEntry]:
    """The entries of one group, in order."""
    if group not in GROUPS:
        raise ParameterError(f"figure group: expected one of {GROUPS}, got {group!r}")
    return {n: e for n, e in REGISTRY.items() if e.group == group}
