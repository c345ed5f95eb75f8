"""Force plates of a processed trial: the per-trial checks of the model against the ground reactions.

For a trial processed by :func:`reachlab.ingest.pipeline.process_trial` and its force plates
(:class:`reachlab.io.force_plates.ForcePlate`, e.g. both feet), :func:`plate_metrics` computes the
:data:`reachlab.vocabulary.FORCE_PLATE_METRICS`:

``ankle_moment_rmse_Nm``
    RMS over the samples of the 3-vector difference between the feet's moment on the model at the ankle
    from the plates (bottom-up, :func:`reachlab.dynamics.ground.bottom_up_ankle_moment`) and from inverse
    dynamics (top-down, RNEA's root-joint force), world frame, N·m.
``ankle_moment_r``
    Pearson r of the sagittal components: the bottom-up moment projected on the ankle flexion axis vs
    the model's rigid-body ankle flexion moment (``tau_active``, i.e. without the viscoelastic term,
    which is internal to the joint).
``cop_com_rmse_mm``
    RMS horizontal distance between the net COP of all plates and the ground projection of the
    whole-body COM (the model's 12 segments plus the feet), mm.

and ``ankle_moment_peak_Nm``, the larger of the two ankle moments' peak magnitudes over the same samples
(the scale the plausibility check compares ``ankle_moment_rmse_Nm`` with), N·m.

Samples: the reach, onset → contact inclusive, or the whole trial for a static trial (no events).

Units
-----
SI inside (s, m, N, N·m); mm only in ``cop_com_rmse_mm`` (via :mod:`reachlab.units`).
"""
from __future__ import annotations

from collections.abc import Callable
from dataclasses import replace
from pathlib import Path

import numpy as np

from reachlab.dynamics.ground import (
    ankle_position_m,
    bottom_up_ankle_moment,
    com_with_feet,
    cop_com_distance,
    feet_mass_properties,
    model_ground_reactions,
    project_on_axes,
    top_down_ankle_wrench,
)
from reachlab.errors import FileFormatError, ParameterError, check_finite_array
from reachlab.ingest.layout import PLATE_PEAK_COLUMN
from reachlab.io.c3d import read_c3d
from reachlab.io.force_plates import ForcePlate, read_grf_mot
from reachlab.io.plate_table import PlateFormat, read_plate_table
from reachlab.units import m_to_mm
from reachlab.vocabulary import DOF_NAMES, FORCE_PLATE_METRICS

ANKLE_FLEX = DOF_NAMES.index("ankle_flex")
#: the scale of the ankle-moment comparison: the larger peak magnitude of the two ankle moments over the same
#: samples, N·m (a ``trials`` column beside the metrics; :func:`reachlab.ingest.plausibility.plates_warning`)
PEAK_COLUMN = PLATE_PEAK_COLUMN


def plates_from_model(body, time_s, q, qd, qdd, /, **options) -> tuple[ForcePlate, ForcePlate]:
    """Synthetic left/right :class:`ForcePlate` s carrying the model's motion exactly, on ``time_s``, in the
    model's world (``origin = "model"``).

    ``options`` are those of :func:`reachlab.dynamics.ground.model_ground_reactions` (``split``,
    ``stance_width_m``, ``floor_z_m``, ``foot_mass_kg``, ``foot_com_m``, ``names``).

    Units
    -----
    s, rad, rad/s, rad/s² in; N, m, N·m out (model frame).
    """
    t = check_finite_array("time_s", time_s, ndim=1)
    if t.size != np.shape(q)[0]:
        raise ParameterError(f"time_s: expected {np.shape(q)[0]} samples (one per row of q), got {t.size}")
    return tuple(ForcePlate(s.name, t.copy(), s.grf_N, s.cop_m, s.free_moment_Nm, "model")
                 for s in model_ground_reactions(body, q, qd, qdd, **options))


def find_plate_file(trial_path, /, *, pattern: str) -> Path | None:
    """The force-plate file of a trial, or None when there is none.

    ``pattern`` is relative to the trial's folder; ``{stem}`` is the trial file name without its
    suffix, ``{name}`` the whole name: ``"{stem}_grf.mot"``, ``"{stem}.c3d"``, ``"plates/{stem}.c3d"``.
    """
    trial_path = Path(trial_path)
    try:
        rel = pattern.format(stem=trial_path.stem, name=trial_path.name)
    except (KeyError, IndexError, ValueError, AttributeError) as exc:
        raise ParameterError(f"force-plate pattern: expected a file name with optional {{stem}} / {{name}}, "
                             f"got {pattern!r} ({exc!r})") from None
    path = trial_path.parent / rel
    return path if path.is_file() else None


def read_trial_plates(trial_path, /, *, pattern: str, reader: Callable) -> list[ForcePlate] | None:
    """Find (:func:`find_plate_file`) and read a trial's plates with ``reader(path)`` → ForcePlates.

    ``reader`` returns a sequence (or name → plate mapping) of :class:`ForcePlate`; None when the trial
    has no plate file.
    """
    path = find_plate_file(trial_path, pattern=pattern)
    if path is None:
        return None
    plates = reader(path)
    plates = list(plates.values()) if isinstance(plates, dict) else list(plates)
    if not plates or not all(isinstance(p, ForcePlate) for p in plates):
        raise ParameterError(f"{path}: expected the plate reader to return one or more ForcePlate, got "
                             f"{[type(p).__name__ for p in plates]}")
    return plates


def read_plate_file(path, /, *, allow_truncated: bool = False,
                    plate_format: PlateFormat | None = None) -> tuple[ForcePlate, ...]:
    """The force plates of one file: a C3D's force platforms (lab axes), a GRF ``.mot`` (OpenSim axes → z up)
    or, with ``plate_format`` (``ingest.plate_format``), any other file as the described table
    (:func:`reachlab.io.plate_table.read_plate_table`) — as the ingest reads a trial's plate file.

    ``allow_truncated``: a C3D shorter than its header says is read as far as it goes, with a warning
    (:func:`reachlab.io.read_c3d`).

    Raises
    ------
    FileFormatError
        Not a C3D or a ground-reaction ``.mot``/``.sto`` (nor a described table), or a C3D without force
        platforms.
    """
    path = Path(path)
    if plate_format is not None and path.suffix.lower() not in (".c3d", ".mot", ".sto"):
        return read_plate_table(path, plate_format)
    if path.suffix.lower() == ".c3d":
        plates = read_c3d(path, allow_truncated=allow_truncated).force_plates
        if not plates:
            raise FileFormatError("expected force platforms (FORCE_PLATFORM group), got none", path=path)
        return tuple(plates)
    return read_grf_mot(path)


def _on_trial_clock(result, plates, *, time_offset_s, shift_m):
    """The plates resampled to the trial's samples, COPs moved into the model frame."""
    time_s = result.table["time_s"].to_numpy(dtype=float)
    plates = list(plates.values()) if isinstance(plates, dict) else list(plates)
    if not plates or not all(isinstance(p, ForcePlate) for p in plates):
        raise ParameterError(f"trial {result.trial_id} plates: expected one or more ForcePlate, got {plates!r}")
    out = []
    for p in plates:
        moved = replace(p.delayed(time_offset_s), cop_m=p.cop_m + shift_m)
        try:
            out.append(moved.resampled(time_s))
        except ParameterError as exc:
            raise ParameterError(f"trial {result.trial_id}: {exc} (time_offset_s={time_offset_s:g})") from None
    return out


def _window(result) -> slice:
    ev = result.events
    return slice(None) if ev is None else slice(ev.onset, ev.contact + 1)


def _pearson(a, b) -> float:
    a, b = a - a.mean(), b - b.mean()
    den = np.sqrt((a @ a) * (b @ b))
    return float(a @ b / den) if den > 0 else float("nan")


def _feet(body, foot_mass_kg, foot_com_m):
    default_mass, default_com = feet_mass_properties(body)
    m_f = default_mass if foot_mass_kg is None else float(foot_mass_kg)
    return m_f, default_com if foot_com_m is None else check_finite_array("foot_com_m", foot_com_m, shape=(3,))


def plate_metrics(result, body, plates, /, *, ankle_m=None, time_offset_s: float = 0.0,
                  foot_mass_kg: float | None = None, foot_com_m=None, loads=()) -> dict:
    """The force-plate metrics of one processed trial (module docstring).

    Parameters
    ----------
    result : :class:`reachlab.ingest.pipeline.TrialResult` (its ``table['time_s']``, ``smoothed``,
        ``dynamics``, ``events``).
    body : the subject's :class:`reachlab.body.Body` (the one the trial was processed with).
    plates : ForcePlates (sequence or name → plate) in a z-up frame with the model's axes
        (x anterior, y left); each must cover the trial's time span.
    ankle_m : ``(3,)`` the model's ankle joint centre in the plates' frame; default: the plates are in the
        model frame (origin on the floor below the ankle).
    time_offset_s : added to the plates' times to put them on the trial's clock, s.
    foot_mass_kg, foot_com_m : both feet's mass and COM (model frame); default
        :func:`reachlab.dynamics.ground.feet_mass_properties`.
    loads : the external loads the trial's inverse dynamics had (e.g. hand loads), model world.

    Returns
    -------
    dict keyed by :data:`reachlab.vocabulary.FORCE_PLATE_METRICS` and :data:`PEAK_COLUMN`.

    Raises
    ------
    ParameterError
        A plate does not cover the trial (the message names it), or no plates.

    Units
    -----
    N·m, dimensionless r, mm.
    """
    ankle = ankle_position_m(body)
    shift = np.zeros(3) if ankle_m is None else ankle - check_finite_array("ankle_m", ankle_m, shape=(3,))
    plates = _on_trial_clock(result, plates, time_offset_s=float(time_offset_s), shift_m=shift)
    m_f, c_f = _feet(body, foot_mass_kg, foot_com_m)
    bottom_up = bottom_up_ankle_moment(plates, ankle, foot_mass_kg=m_f, foot_com_m=c_f,
                                       gravity_m_s2=body.gravity_m_s2)
    sm = result.smoothed
    top_down = top_down_ankle_wrench(body, sm.q, sm.qd, sm.qdd, loads=loads)
    w = _window(result)
    diff = (bottom_up - top_down.moment_Nm)[w]
    flex_bottom_up = project_on_axes(bottom_up, top_down.axes)[w, 0]
    flex_top_down = result.dynamics.tau_active[w, ANKLE_FLEX]
    com = com_with_feet(result.dynamics.com, model_mass_kg=body.total_mass_kg, foot_mass_kg=m_f, foot_com_m=c_f)
    dist = cop_com_distance(plates, com)[w]
    dist = dist[np.isfinite(dist)]
    values = (float(np.sqrt(np.mean(np.sum(diff ** 2, axis=1)))), _pearson(flex_bottom_up, flex_top_down),
              float(m_to_mm(np.sqrt(np.mean(dist ** 2)))) if dist.size else float("nan"))
    peak = max(float(np.max(np.linalg.norm(m[w], axis=1))) for m in (bottom_up, top_down.moment_Nm))
    return {**dict(zip(FORCE_PLATE_METRICS, values)), PEAK_COLUMN: peak}


def no_plate_metrics() -> dict:
    """The metrics of a trial without plates: every :data:`FORCE_PLATE_METRICS` (and :data:`PEAK_COLUMN`) NaN."""
    return dict.fromkeys(FORCE_PLATE_METRICS + (PEAK_COLUMN,), float("nan"))
