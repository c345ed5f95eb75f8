"""The viewer's one self-contained HTML page: template, style, script and data inlined (no server, no network).

The renderer is a hand-written canvas-2D orthographic projection (``static/viewer.js``, no library): the
body is 13 line segments, a head, a hand marker, the COM and its ground projection per clip, so a
library's scene graph buys nothing; the choice was measured against three.js and plotly.js
(``benchmarks/bench_viewer.py``, docs/viewer.md).  Colours, labels and line dashes come from
:mod:`reachlab.figures.strategy_style`, the synthetic-data label from the figures too.

Units
-----
Scene size in CSS pixels.
"""
from __future__ import annotations

import html
import json
from importlib import resources
from pathlib import Path

from reachlab.figures.layout import SYNTHETIC_LABEL
from reachlab.figures.strategy_style import DEFAULT_STYLES
from reachlab.io.atomic import write_text
from reachlab.viewer.clips import CURVES, GROUP_LABELS, POINTS, SEGMENT_INDEX
from reachlab.viewer.pack import MISSING, POINT_STEP_M, pack
from reachlab.vocabulary import EXPERIMENT, TARGETS

SCENE_W, SCENE_H = 640, 560
#: radius of the end-effector disc drawn in each clip's colour, px
HAND_MARKER_PX = 4
#: drawn length of the ground reaction per newton, m (1 m per kN) and its colour
GRF_M_PER_N = 1e-3
GRF_COLOR = "#7B3294"
#: a marker trial's markers: the measured ones as rings (cyan), the model's as discs (brown), radius px and colours
#: (outside the strategies' Okabe-Ito palette and the GRF's purple)
MARKER_PX = 4
MEASURED_MARKER_COLOR = "#17BECF"
MODEL_MARKER_COLOR = "#8C510A"


def _static(name: str) -> str:
    return resources.files("reachlab.viewer").joinpath("static", name).read_text(encoding="utf-8")


def _dash(linestyle) -> list[float]:
    named = {"-": [], "--": [6, 3], "-.": [6, 2, 1.5, 2], ":": [1.5, 2.5]}
    if isinstance(linestyle, str):
        return named.get(linestyle, [])
    return [float(x) * 1.5 for x in linestyle[1]] if isinstance(linestyle, tuple) else []


def _styles(costs) -> dict:
    out = {}
    for name, s in DEFAULT_STYLES.resolve([EXPERIMENT, *costs]).items():
        out[name] = {"label": s.label, "color": s.color, "dash": _dash(s.linestyle), "width": s.linewidth / 1.4}
    return out


def _groups(clips) -> dict:
    present = set().union(*(c.curves for c in clips)) if clips else set()
    groups: dict = {}
    for key, (_, _, group, _) in CURVES.items():
        if key in present:
            groups.setdefault(group, {"label": GROUP_LABELS[group], "keys": []})["keys"].append(key)
    return groups


def page_meta(clips, clip_meta, /, *, title: str, synthetic: bool, end_effector: str = "r_fingertip") -> dict:
    """The page's JSON: clips' metadata, strategies in legend order with their styles, points, segments, curves."""
    costs = DEFAULT_STYLES.order(m["cost"] for m in clip_meta if m["kind"] == "sim")
    return {"title": title, "synthetic": bool(synthetic), "clips": clip_meta, "costs": costs,
            "styles": _styles(costs), "points": list(POINTS), "segments": SEGMENT_INDEX,
            "point_step_m": POINT_STEP_M, "targets": list(TARGETS), "groups": _groups(clips),
            "curve_labels": {k: v[3] for k, v in CURVES.items()}, "end_effector": end_effector,
            "hand_marker_px": HAND_MARKER_PX, "grf_m_per_N": GRF_M_PER_N, "grf_color": GRF_COLOR,
            "marker_px": MARKER_PX, "marker_missing": MISSING, "measured_marker_color": MEASURED_MARKER_COLOR,
            "model_marker_color": MODEL_MARKER_COLOR}


def render(clips, /, *, title: str, synthetic: bool = False, footer: str = "") -> str:
    """The HTML text of the viewer for ``clips`` (see :mod:`reachlab.viewer.clips`)."""
    clip_meta, data = pack(clips)
    meta = json.dumps(page_meta(clips, clip_meta, title=title, synthetic=synthetic), separators=(",", ":"),
                      allow_nan=False).replace("</", "<\\/")
    parts = {"__TITLE__": html.escape(title), "__CSS__": _static("viewer.css"), "__SYNTHETIC_LABEL__": SYNTHETIC_LABEL,
             "__SCENE_W__": str(SCENE_W), "__SCENE_H__": str(SCENE_H), "__FOOTER__": html.escape(footer),
             "__META__": meta, "__DATA__": data, "__JS__": _static("viewer.js")}
    text = _static("viewer.html")
    for key, value in parts.items():  # data last: nothing is substituted inside it afterwards
        text = text.replace(key, value, 1)
    return text


def write_page(clips, out, /, *, title: str, synthetic: bool = False, footer: str = "") -> Path:
    """Write the viewer for ``clips`` to ``out`` atomically (temporary name, then rename)."""
    return write_text(Path(out), render(clips, title=title, synthetic=synthetic, footer=footer))
