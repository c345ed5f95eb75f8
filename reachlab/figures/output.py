"""Writing figures: vector PDF + PNG, atomically; all of Figures 2–6 at once.

A figure of synthetic data (labelled by :func:`reachlab.figures.layout.mark_synthetic`) states it
in its files' metadata too: PNG text chunks ``Description`` and ``Comment``, PDF ``Subject`` and
``Keywords``, SVG ``Description`` and ``Keywords``.  Figures of real data carry none of these.

Units
-----
Resolution in dots per inch.
"""
from __future__ import annotations

from pathlib import Path

from matplotlib.layout_engine import PlaceHolderLayoutEngine

from reachlab.errors import ParameterError
from reachlab.figures.inputs import StudyCurves
from reachlab.figures.layout import figure_rc, is_marked_synthetic
from reachlab.figures.paths import figure3, figure4
from reachlab.figures.postures import figure5
from reachlab.figures.registry import FigureEntry, figures_of, register
from reachlab.figures.timeseries import figure2, figure6
from reachlab.io.atomic import atomic_path
from reachlab.processes import map_ordered
from reachlab.stats.textfmt import SYNTHETIC_LABEL, SYNTHETIC_NOTE

DEFAULT_DIR = Path("reports") / "figures"
FORMATS = ("pdf", "png")

for _entry in (
    FigureEntry("figure2", figure2, "End-effector trajectories",
                "Hand distance to the target, speed, acceleration and jerk (acceleration and jerk projected "
                "on the movement direction: unit vector from the hand at onset to the hand at contact) for "
                "the high, middle and low targets. Experiment: mean of the time-normalised trials with a "
                "± SE band, drawn against % of movement × the mean movement time; simulations and the "
                "minimum-jerk reference on their own time from onset.",
                "Figure 2", heavy=True),
    FigureEntry("figure3", figure3, "End-effector paths",
                "Hand paths: A sagittal plane (x–z) and B frontal plane (y–z) for all targets; C–E transverse "
                "plane (x–y) for the high, middle and low targets. Experiment: node-wise mean of the "
                "time-normalised trials. x marks the target.",
                "Figure 3"),
    FigureEntry("figure4", figure4, "Centre-of-mass movement",
                "Whole-body COM displacement from the start posture in the horizontal plane (AP = x, "
                "ML = y). Shaded ellipses: bidirectional standard error of the experiment (semi-axes SE_AP, "
                "SE_ML) every 10 % of the movement; dots: position at target contact.",
                "Figure 4"),
    FigureEntry("figure5", figure5, "Posture adopted at target contact",
                "Stick figures (sagittal view, x–z) at target contact. Upper panels: one row per target, one "
                "column per strategy (in legend order), all on the same scale; lower row: min Power+COM over "
                "the observed mean posture. Line widths by body part (trunk widest), open circles: joints of the "
                "right side and the leg, thin light segments: left side, grey line: floor. x marks the target.",
                "Figure 5", heavy=True),
    FigureEntry("figure6", figure6, "Total joint power",
                "Total joint power Σ|τᵢ·q̇ᵢ| (sum over the 36 DoF of the absolute joint power) over time. "
                "Experiment: mean ± SE of the time-normalised trials against % × mean movement time.",
                "Figure 6"),
):
    register(_entry)
#: name -> (function, title, caption) of the paper's Figures 2–6 (a view of the registry)
FIGURES = {n: (e.draw, e.title, e.caption) for n, e in figures_of("study").items()}
#: the figures that take longest to draw (given to workers first)
HEAVY_FIGURES = tuple(n for n, e in figures_of("study").items() if e.heavy)


def save_figure(fig, out_dir, name: str, /, *, formats=FORMATS, dpi: int = 200,
                synthetic: bool | None = None) -> dict[str, Path]:
    """Write ``fig`` as ``<out_dir>/<name>.<fmt>`` for each format, atomically.

    ``synthetic``: write the synthetic-data statement into each file's metadata (module
    docstring); default: whether ``fig`` carries the synthetic-data label.

    The figure's layout engine (constrained layout) runs once, for the first format; the
    other formats reuse those axes positions, so the PNG matches the PDF.  The engine is
    put back afterwards.

    Returns
    -------
    dict
        ``fmt -> Path``.

    Notes
    -----
    Units: ``dpi`` dots per inch (PNG; the PDF is vector with embedded TrueType text).
    """
    if not isinstance(name, str) or not name or Path(name).name != name or name.startswith("."):
        raise ParameterError(f"name: expected a plain file name without directories, got {name!r}")
    bad = [f for f in formats if f not in ("pdf", "png", "svg")]
    if bad:
        raise ParameterError(f"formats: expected some of ('pdf', 'png', 'svg'), got {bad}")
    synthetic = is_marked_synthetic(fig) if synthetic is None else synthetic
    if not isinstance(synthetic, bool):
        raise ParameterError(f"synthetic: expected True, False or None (from the figure), got {synthetic!r}")
    out = {}
    engine = fig.get_layout_engine()
    try:
        with figure_rc():
            for fmt in formats:
                path = Path(out_dir) / f"{name}.{fmt}"
                with atomic_path(path, suffix=f".{fmt}.tmp") as tmp:
                    fig.savefig(tmp, format=fmt, dpi=dpi, metadata=_metadata(fmt, name, synthetic))
                out[fmt] = path
                if engine is not None and not isinstance(engine, PlaceHolderLayoutEngine):
                    # laid out once (by the first format, the vector PDF by default): the other
                    # formats reuse those axes positions instead of re-running the layout engine
                    fig.set_layout_engine("none")
    finally:
        if fig.get_layout_engine() is not engine:
            fig.set_layout_engine(engine)
    return out


def _metadata(fmt: str, name: str, synthetic: bool) -> dict:
    keywords = f"{SYNTHETIC_LABEL.split(':')[0].lower()}, reachlab"
    if fmt == "pdf":
        mark = {"Subject": SYNTHETIC_NOTE, "Keywords": keywords} if synthetic else {}
        return {"Title": f"reachlab {name}", "Creator": "reachlab", "CreationDate": None, **mark}
    if fmt == "png":
        return {"Software": "reachlab", **({"Description": SYNTHETIC_NOTE, "Comment": SYNTHETIC_NOTE} if synthetic
                                           else {})}
    return {"Title": f"reachlab {name}", **({"Description": SYNTHETIC_NOTE, "Keywords": [keywords]} if synthetic
                                            else {})}


def draw_figure(name: str, study: StudyCurves, /, **kwargs):
    """Draw figure ``name`` (``figure2`` … ``figure6``) of ``study``; ``kwargs`` go to its function."""
    if name not in FIGURES:
        raise ParameterError(f"figure name: expected one of {sorted(FIGURES)}, got {name!r}")
    return FIGURES[name][0](study, **kwargs)


def make_all_figures(study: StudyCurves, out_dir=DEFAULT_DIR, /, *, styles=None, formats=FORMATS,
                     dpi: int = 200, jobs: int = 1) -> dict[str, dict[str, Path]]:
    """Draw and write Figures 2–6 of ``study``.

    Parameters
    ----------
    study : StudyCurves
    out_dir : path
        Output directory (created if needed), default ``reports/figures``.
    styles : StyleRegistry, optional
    formats : sequence of {'pdf', 'png', 'svg'}
    dpi : int
        PNG resolution.
    jobs : int
        Worker processes drawing figures side by side (the files do not depend on ``jobs``).

    Returns
    -------
    dict
        ``"figure2" … "figure6" -> {"pdf": Path, "png": Path}``.

    Notes
    -----
    Units: see each figure function (mm, m/s, m/s², m/s³, W, s).
    """
    if not isinstance(study, StudyCurves):
        raise ParameterError(f"study: expected a reachlab.figures.StudyCurves, got {type(study).__name__}")
    names = sorted(FIGURES, key=lambda n: n not in HEAVY_FIGURES)  # the slowest start first
    written = map_ordered(_draw_and_save, names, study, out_dir, jobs=jobs, styles=styles, formats=formats, dpi=dpi)
    return {name: written[names.index(name)] for name in FIGURES}


def _draw_and_save(name: str, study: StudyCurves, out_dir, /, *, styles, formats, dpi) -> dict[str, Path]:
    return save_figure(draw_figure(name, study, styles=styles), out_dir, name, formats=formats, dpi=dpi)
