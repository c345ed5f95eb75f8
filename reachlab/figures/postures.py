"""Figure 5: stick figures of the posture at target contact (sagittal view).

Segments are the landmark pairs of :data:`reachlab.body.geometry.SEGMENT_ENDPOINTS`, read
from the ``lm_<name>_{x,y,z}_m`` columns of the last sample (contact); x–z projection.
Upper part: by default one small panel per target (rows) and strategy (columns, legend
order), all on the same scale; or, per target, one panel with the strategies overlaid or
shifted along x.  Lower row: one strategy (min Power+COM) over the observed mean posture.

Units
-----
mm (converted with :mod:`reachlab.units`), spacing in m.
"""
from __future__ import annotations

from dataclasses import replace
from types import MappingProxyType

import numpy as np
from matplotlib.colors import to_rgba
from matplotlib.patches import Circle

from reachlab.body.geometry import SEGMENT_ENDPOINTS
from reachlab.errors import ParameterError
from reachlab.figures.inputs import StudyCurves
from reachlab.figures.layout import LegendEntries, figure_rc, mark_synthetic, new_figure, note, target_title
from reachlab.figures.timeseries import _check_study
from reachlab.trajectory.curves import contact_posture, mean_contact_posture, posture_points
from reachlab.units import m_to_mm
from reachlab.vocabulary import EXPERIMENT, REFERENCE_MOTIONS

LAYOUTS = ("side_by_side", "overlay", "shifted")
REQUIRED_LANDMARKS = tuple(dict.fromkeys(n for pair in SEGMENT_ENDPOINTS.values() for n in pair))


#: line width of each segment relative to the strategy's line width: trunk widest, hands thinnest
SEGMENT_WIDTHS = MappingProxyType({"pelvis": 2.8, "abdomen": 2.8, "thorax": 2.8, "thigh": 2.4, "shank": 2.0,
                                   "upper_arm": 1.7, "forearm": 1.35, "hand": 0.9, "shoulder": 1.4, "head": 0.9})
#: landmark pairs drawn to join the arms to the trunk (a drawing aid, not model segments)
SHOULDER_LINKS = MappingProxyType({f"{s}_shoulder": ("c7", f"{s}_shoulder_jc") for s in "rl"})
#: landmarks marked as joints (open circles) on the right side and the single leg
JOINT_LANDMARKS = ("ankle_jc", "knee_jc", "hip_jc", "c7", "r_shoulder_jc", "r_elbow_jc", "r_wrist_jc")
#: head circle: radius as a fraction of the vertex–C7 distance (its top touches the vertex)
HEAD_RADIUS_FRACTION = 0.36
LEFT_ALPHA, LEFT_WIDTH = 0.4, 0.6
#: base line width (pt) of the observed posture drawn over a simulated one (lower row)
OBSERVED_LINEWIDTH = 1.0


def _xz_mm(points: dict, name: str, dx_m: float) -> np.ndarray:
    return m_to_mm(np.asarray(points[name], float) + np.array([dx_m, 0.0, 0.0]))[[0, 2]]


def _segment_width(seg: str, style) -> float:
    kind = seg.removeprefix("l_").removeprefix("r_")
    return style.linewidth * SEGMENT_WIDTHS.get(kind, 1.0) * (LEFT_WIDTH if seg.startswith("l_") else 1.0)


def _draw_head(ax, points: dict, style, dx_m: float) -> None:
    """The head as a lightly filled circle on a neck line from C7."""
    top, c7 = _xz_mm(points, "vertex", dx_m), _xz_mm(points, "c7", dx_m)
    length = float(np.linalg.norm(top - c7))
    if length <= 0:
        return
    r = HEAD_RADIUS_FRACTION * length
    centre = top + (c7 - top) * (r / length)
    neck = centre + (c7 - centre) * (r / float(np.linalg.norm(c7 - centre)))
    ax.plot([neck[0], c7[0]], [neck[1], c7[1]], color=style.color, linewidth=_segment_width("head", style),
            solid_capstyle="round", zorder=style.zorder, gid="segment:neck")
    ax.add_patch(Circle(centre, r, facecolor=to_rgba(style.color, 0.18), edgecolor=style.color,
                        linewidth=_segment_width("head", style), zorder=style.zorder, gid="head"))


def draw_stick(ax, points: dict, style, /, *, dx_m: float = 0.0, target=None) -> None:
    """Draw one stick figure (x–z projection, mm) shifted by ``dx_m`` along x.

    ``points``: landmark name -> (3,) position in m; segments with a missing end are skipped.
    Segments are drawn solid in the strategy's colour with widths by body part
    (:data:`SEGMENT_WIDTHS`: trunk widest, hands thinnest), the head as a circle, the arms
    joined to C7, the joints of the right side and the leg as open circles
    (:data:`JOINT_LANDMARKS`), the left side thinner and lighter behind, the floor (z = 0) as a
    thin grey line, and the target as x.  Artists carry ``gid`` ``segment:<name>``, ``head``,
    ``joints`` and ``floor``.

    Notes
    -----
    Units: ``points``, ``dx_m`` and ``target`` in m; drawn in mm; widths in points.
    """
    segments = {**SEGMENT_ENDPOINTS, **SHOULDER_LINKS}
    for seg, (a, b) in segments.items():
        if seg == "head" or a not in points or b not in points:
            continue
        p = np.array([_xz_mm(points, a, dx_m), _xz_mm(points, b, dx_m)])
        left = seg.startswith("l_")
        ax.plot(p[:, 0], p[:, 1], color=style.color, linestyle="-", solid_capstyle="round",
                linewidth=_segment_width(seg, style), alpha=LEFT_ALPHA if left else 1.0,
                zorder=style.zorder - (0.5 if left else 0.0), gid=f"segment:{seg}")
    if "vertex" in points and "c7" in points:
        _draw_head(ax, points, style, dx_m)
    joints = np.array([_xz_mm(points, n, dx_m) for n in JOINT_LANDMARKS if n in points]).reshape(-1, 2)
    ax.plot(joints[:, 0], joints[:, 1], linestyle="none", marker="o", markersize=2.2 + style.linewidth,
            markerfacecolor="white", markeredgecolor=style.color, markeredgewidth=0.9, zorder=style.zorder + 0.5,
            gid="joints")
    if not any(line.get_gid() == "floor" for line in ax.lines):
        ax.axhline(0.0, color="0.65", linewidth=0.8, zorder=0, gid="floor")
    if target is not None:
        t = m_to_mm(np.asarray(target, float) + np.array([dx_m, 0.0, 0.0]))
        ax.plot(t[0], t[2], marker="x", color="k", markersize=5, linestyle="none", zorder=5)


def simulated_posture(study: StudyCurves, target: str, cost: str) -> dict | None:
    """Landmarks at contact of a simulation (None if absent; the jerk reference has none)."""
    df = study.simulation(target, cost)
    if df is None:
        return None
    pts = contact_posture(df)
    if not pts and cost not in REFERENCE_MOTIONS:
        raise ParameterError(f"simulations[({target!r}, {cost!r})]: expected landmark columns "
                             f"lm_<name>_{{x,y,z}}_m for {list(REQUIRED_LANDMARKS)}, found none")
    return pts or None


def observed_posture(study: StudyCurves, target: str) -> dict | None:
    """The observed mean contact posture of ``target``: given, else the trials' mean, else None."""
    if target in study.observed_posture:
        return posture_points(study.observed_posture[target], where=f"observed_posture[{target!r}]")
    return study.memo(("observed_posture", target), lambda: mean_contact_posture(study.trials(target)) or None)


def _width_m(postures) -> float:
    xs = [p[0] for pts in postures for p in pts.values()]
    return (max(xs) - min(xs)) if xs else 0.5


def _strategy_postures(study, target, costs) -> list:
    """``[(cost, landmarks or None)]`` at contact for ``target`` (jerk reference excluded)."""
    return [(c, simulated_posture(study, target, c)) for c in costs]


def _bounds_mm(postures, targets, pad_mm: float = 60.0):
    """``(xlim, zlim)`` in mm enclosing every landmark and target position (x–z), padded."""
    pts = [p for pose in postures for p in pose.values()] + [t for t in targets if t is not None]
    if not pts:
        return None
    xz = m_to_mm(np.array(pts))[:, [0, 2]]
    lo, hi = xz.min(axis=0) - pad_mm, xz.max(axis=0) + pad_mm
    lo[1] = min(lo[1], -0.5 * pad_mm)  # the floor line (z = 0) stays in view
    return (lo[0], hi[0]), (lo[1], hi[1])


def _upper_panels(fig, spec, study, targets, legend, styles) -> None:
    """One small panel per (target, strategy): targets in rows, strategies in columns, same scale."""
    costs = [c for c in legend.styles.order(study.costs) if c not in REFERENCE_MOTIONS]
    rows = {t: dict(_strategy_postures(study, t, costs)) for t in targets}
    costs = [c for c in costs if any(rows[t].get(c) for t in targets)] or costs[:1]
    grid = spec.subgridspec(len(targets), max(len(costs), 1), wspace=0.04, hspace=0.04)
    bounds = _bounds_mm([p for r in rows.values() for p in r.values() if p],
                        [study.target_position(t) for t in targets])
    first = None
    for i, target in enumerate(targets):
        for j, cost in enumerate(costs or [None]):
            ax = fig.add_subplot(grid[i, j], sharex=first, sharey=first)
            first = first or ax
            pts = rows[target].get(cost) if cost is not None else None
            if pts:
                draw_stick(ax, pts, styles[cost], target=study.target_position(target))
                legend.add_style_line(cost, replace(styles[cost], linestyle="-"))
            else:
                note(ax, "no simulated posture")
            if i == 0 and cost is not None:
                ax.set_title(legend.styles.label(cost), fontsize=8, color=styles[cost].color)
            # axes only on the outer panels (shared scale); hidden axes also skip tick layout
            if j == 0:
                ax.set_ylabel(f"{target_title(target)}\nVertical z (mm)")
            else:
                ax.yaxis.set_visible(False)
                ax.spines["left"].set_visible(False)
            if i == len(targets) - 1:
                ax.set_xlabel("Anterior x (mm)")
            else:
                ax.xaxis.set_visible(False)
                ax.spines["bottom"].set_visible(False)
    if bounds is not None:
        first.set_xlim(*bounds[0])
        first.set_ylim(*bounds[1])
    for ax in first.get_shared_x_axes().get_siblings(first):
        ax.set_aspect("equal", adjustable="box")
        ax.locator_params(axis="x", nbins=3)
        ax.locator_params(axis="y", nbins=4)


def _upper(ax, study, target, legend, styles, layout, spacing_m) -> None:
    """All strategies of one target in one panel: overlaid, or shifted along x (``shifted``)."""
    costs = [c for c in legend.styles.order(study.costs) if c not in REFERENCE_MOTIONS]
    postures = [(c, p) for c, p in _strategy_postures(study, target, costs) if p]
    if not postures:
        note(ax, "no simulated posture")
        return
    step = spacing_m if spacing_m is not None else _width_m([p for _, p in postures]) + 0.2
    for k, (cost, pts) in enumerate(postures):
        dx = k * step if layout == "shifted" else 0.0
        draw_stick(ax, pts, styles[cost], dx_m=dx, target=study.target_position(target))
        legend.add_style_line(cost, replace(styles[cost], linestyle="-"))
    if layout == "shifted":
        ax.set_xticks([])
        ax.set_xlabel("strategies left → right in legend order")


def _lower(ax, study, target, legend, styles, compare) -> None:
    obs = observed_posture(study, target)
    sim = simulated_posture(study, target, compare) if compare in study.costs else None
    if obs:  # thinner, over the simulation: the strategy's posture shows around the observed one
        observed = replace(styles[EXPERIMENT], linewidth=OBSERVED_LINEWIDTH)
        draw_stick(ax, obs, observed, target=study.target_position(target))
        legend.add_style_line(EXPERIMENT, observed)
    if sim:
        draw_stick(ax, sim, styles[compare], target=study.target_position(target))
        legend.add_style_line(compare, replace(styles[compare], linestyle="-"))
    missing = ([] if obs else ["no observed posture"]) + ([] if sim else [f"no {legend.styles.label(compare)} simulation"])
    if missing:
        note(ax, "; ".join(missing))
    ax.set_xlabel("Anterior x (mm)")


#: default figure size (in) per layout: the panel grid needs one row of panels per target.
FIGSIZES = {"side_by_side": (7.5, 9.5), "overlay": (7.5, 6.0), "shifted": (7.5, 6.0)}


def figure5(study: StudyCurves, /, *, fig=None, styles=None, layout: str = "side_by_side",
            compare: str = "power+com", spacing_m: float | None = None, figsize=None):
    """Figure 5: postures at target contact.

    Parameters
    ----------
    layout : {'side_by_side', 'overlay', 'shifted'}
        Upper part: ``side_by_side`` one small panel per strategy (columns, legend order)
        and target (rows), all on the same scale; ``overlay`` one panel per target with the
        strategies on the same feet; ``shifted`` one panel per target with the strategies
        shifted along x by ``spacing_m`` (default: the widest posture + 0.2 m).
    compare : str
        Strategy drawn over the observed mean posture in the lower row (one panel per target).
    figsize : (float, float), optional
        Size of a new figure, in; default :data:`FIGSIZES` of ``layout``.

    Returns
    -------
    matplotlib.figure.Figure or SubFigure

    Notes
    -----
    Units: mm on the axes, ``spacing_m`` in m.
    """
    study = _check_study(study)
    if layout not in LAYOUTS:
        raise ParameterError(f"layout: expected one of {LAYOUTS}, got {layout!r}")
    if spacing_m is not None and not (np.isfinite(spacing_m) and spacing_m > 0):
        raise ParameterError(f"spacing_m: expected a positive distance in m, got {spacing_m!r}")
    with figure_rc():
        fig = new_figure(fig, FIGSIZES[layout] if figsize is None else figsize)
        targets = study.targets
        legend = LegendEntries(styles, experiment_suffix=" (observed mean posture)")
        resolved = legend.styles.resolve([EXPERIMENT, *study.costs, compare])
        if layout == "side_by_side":
            outer = fig.add_gridspec(2, 1, height_ratios=(max(len(targets), 1) * 0.62, 1.0))
            _upper_panels(fig, outer[0], study, targets, legend, resolved)
            lower = outer[1].subgridspec(1, len(targets))
            lower_axes = [fig.add_subplot(lower[0, j]) for j in range(len(targets))]
        else:
            axes = fig.subplots(2, len(targets), squeeze=False,
                                gridspec_kw={"height_ratios": (0.55, 1.0) if layout == "shifted" else (1, 1)})
            lower_axes = list(axes[1])
            for j, target in enumerate(targets):
                _upper(axes[0, j], study, target, legend, resolved, layout, spacing_m)
                axes[0, j].set_title(target_title(target))
                axes[0, j].set_aspect("equal", adjustable="box" if layout == "shifted" else "datalim")
                if j == 0:
                    axes[0, j].set_ylabel("Vertical z (mm)")
        for j, (ax, target) in enumerate(zip(lower_axes, targets)):
            _lower(ax, study, target, legend, resolved, compare)
            title = f"{legend.styles.label(compare)} vs observed"
            ax.set_title(f"{target_title(target)}\n{title}" if layout == "side_by_side" else title, fontsize=8)
            ax.set_aspect("equal", adjustable="datalim")
            if j == 0:
                ax.set_ylabel("Vertical z (mm)")
        legend.draw(fig)
        mark_synthetic(fig, study.synthetic)
    return fig
