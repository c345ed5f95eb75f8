"""The quality page of one trial: the page a researcher checks before trusting it.

Four panels on one time axis, the detected movement onset and target contact marked on each:
selected joint angles, net joint moments, the hand speed (with the onset/contact threshold and the
peak), and the ankle flexion moment bottom-up (force plates) against top-down (inverse dynamics) —
or a note that the trial has no plates; below them the trial's numbers and every warning.

Input: the trial's trajectory table (``docs/CONTRACTS.md`` columns), its row of ``trials.parquet`` as
a dict, and optionally the two ankle moments (computed by :mod:`reachlab.study.trial_plots`, which
owns the dynamics).

Units
-----
Angles in deg (converted with :mod:`reachlab.units`), moments N·m, speed m/s, time s.
"""
from __future__ import annotations

import textwrap
from collections.abc import Mapping

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError
from reachlab.figures.layout import mark_synthetic, new_figure
from reachlab.units import rad_to_deg

#: joint angles drawn (flexion of the leg, trunk and right arm) and moments drawn
ANGLES = ("ankle_flex", "knee_flex", "hip_flex", "lumbar_flex", "r_shoulder_flex", "r_elbow_flex")
MOMENTS = ("ankle_flex", "hip_flex", "lumbar_flex", "r_shoulder_flex")
PAGE_SIZE_IN = (8.27, 11.0)
#: gids of the artists the tests look for
ONSET_GID, CONTACT_GID, PLATE_GID, WARNINGS_GID = "onset", "contact", "plate-moments", "warnings"


def _events(ax, time_s, row) -> None:
    for key, gid, colour in (("onset_idx", ONSET_GID, "#0072B2"), ("contact_idx", CONTACT_GID, "#D55E00")):
        idx = row.get(key)
        if idx is not None and np.isfinite(idx) and 0 <= int(idx) < time_s.size:
            ax.axvline(time_s[int(idx)], color=colour, linewidth=0.9, linestyle="--", gid=gid)


def _lines(ax, table, prefix, names, convert, ylabel, row) -> None:
    t = table["time_s"].to_numpy(float)
    for name in names:
        col = f"{prefix}{name}"
        if col in table:
            v = table[col].to_numpy(float)
            ax.plot(t, convert(v) if convert else v, linewidth=1.0, label=name.replace("_", " "))
    ax.set_ylabel(ylabel)
    ax.legend(loc="upper right", ncols=3, fontsize=6.5, frameon=False)
    _events(ax, t, row)


def _hand(ax, table, row, threshold: float | None) -> None:
    t, v = table["time_s"].to_numpy(float), table["hand_speed_m_s"].to_numpy(float)
    ax.plot(t, v, color="black", linewidth=1.1, label="hand speed")
    peak = row.get("peak_idx")
    if peak is not None and np.isfinite(peak) and 0 <= int(peak) < t.size:
        ax.plot(t[int(peak)], v[int(peak)], "o", color="black", markersize=3, label="peak")
        if threshold is not None:
            ax.axhline(threshold * v[int(peak)], color="#777777", linewidth=0.7, linestyle=":",
                       label=f"onset/contact threshold ({threshold:g} × peak)")
    ax.set_ylabel("hand speed (m/s)")
    ax.legend(loc="upper right", fontsize=6.5, frameon=False)
    _events(ax, t, row)


def _plates(ax, table, row, plate) -> None:
    t = table["time_s"].to_numpy(float)
    if plate is None:
        ax.text(0.5, 0.5, "no force plates for this trial: bottom-up vs top-down not checked",
                transform=ax.transAxes, ha="center", va="center", fontsize=8, color="#555555", gid=PLATE_GID)
    else:
        ax.plot(t, plate["bottom_up_Nm"], color="#0072B2", linewidth=1.1, label="bottom-up (force plates)",
                gid=PLATE_GID)
        ax.plot(t, plate["top_down_Nm"], color="#D55E00", linewidth=1.0, linestyle="--",
                label="top-down (inverse dynamics, rigid body)")
        ax.legend(loc="upper right", fontsize=6.5, frameon=False)
    ax.set_ylabel("ankle flexion moment (N·m)")
    ax.set_xlabel("time (s)")
    _events(ax, t, row)


def _summary(row) -> str:
    def num(key, fmt):
        v = row.get(key)
        return "–" if v is None or not np.isfinite(v) else format(v, fmt)
    return (f"final error {num('final_error_mm', '.1f')} mm · movement time {num('movement_time_s', '.3f')} s · "
            f"peak hand speed {num('peak_hand_speed_m_s', '.2f')} m/s · ankle moment RMSE bottom-up vs top-down "
            f"{num('ankle_moment_rmse_Nm', '.1f')} N·m (r {num('ankle_moment_r', '.2f')}) · COP–COM "
            f"{num('cop_com_rmse_mm', '.1f')} mm"
            + (f" · markers: RMSE {num('marker_rmse_mm', '.1f')} mm, worst {row.get('marker_worst')}"
               if num("marker_rmse_mm", ".1f") != "–" else ""))


def trial_page(table: pd.DataFrame, row: Mapping, /, *, plate: Mapping | None = None,
               speed_threshold: float | None = None, fig=None):
    """Draw the quality page of one trial (module docstring); returns the figure.

    ``row``: the trial's ``trials.parquet`` row (``trial_id``, ``onset_idx``, ``contact_idx``, ``peak_idx``,
    ``warnings``, metrics, ``synthetic``).  ``plate``: ``bottom_up_Nm`` and ``top_down_Nm``, ``(T,)`` each, or
    None (no plates).  ``speed_threshold``: the ingest's onset/contact threshold (fraction of the peak).
    """
    for col in ("time_s", "hand_speed_m_s"):
        if col not in table:
            raise ParameterError(f"trial {row.get('trial_id', '?')}: expected a trajectory table with {col!r}")
    if plate is not None and any(np.shape(plate[k]) != (len(table),) for k in ("bottom_up_Nm", "top_down_Nm")):
        raise ParameterError(f"plate: expected bottom_up_Nm and top_down_Nm of {len(table)} samples each")
    fig = new_figure(fig, PAGE_SIZE_IN)
    axes = fig.subplots(4, 1, sharex=True, gridspec_kw={"height_ratios": [1, 1, 0.8, 0.8]})
    _lines(axes[0], table, "q_", ANGLES, rad_to_deg, "joint angle (deg)", row)
    _lines(axes[1], table, "tau_", MOMENTS, None, "net joint moment (N·m)", row)
    _hand(axes[2], table, row, speed_threshold)
    _plates(axes[3], table, row, plate)
    axes[0].set_title(f"{row.get('trial_id', '?')} — subject {row.get('subject', '?')}, target "
                      f"{row.get('target', '?')}, trial {row.get('trial', '?')} (dashed: onset blue, contact red)",
                      fontsize=9)
    warnings = str(row.get("warnings") or "").strip()
    text = _summary(row) + "\n" + ("warnings: " + warnings if warnings else "no warnings")
    fig.text(0.01, 0.005, "\n".join(textwrap.fill(line, 150) for line in text.split("\n")), fontsize=6.5,
             va="bottom", ha="left", gid=WARNINGS_GID, color="#B22222" if warnings else "#333333")
    engine = fig.get_layout_engine() if hasattr(fig, "get_layout_engine") else None
    if engine is not None and hasattr(engine, "set"):
        engine.set(rect=(0, 0.06, 1, 0.94))  # room for the warnings below the panels
    mark_synthetic(fig, bool(row.get("synthetic", False)))
    return fig
