"""Settings of ``reachlab ingest`` (section ``[ingest]`` of ``reachlab.toml``): :class:`IngestConfig`.

Every field carries a one-line ``doc`` (:func:`reachlab.fields.doc_field`), which ``reachlab init``
renders as a comment.

Units
-----
Each field's unit is in its name or its doc (s, samples, fraction of peak speed).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from reachlab.body.geometry import END_EFFECTORS
from reachlab.errors import ParameterError
from reachlab.fields import doc_field
from reachlab.io.joint_angle_trial import check_mapping_name
from reachlab.io.trial_format import BUILTIN, TrialFormat, trial_format
from reachlab.vocabulary import TARGET_PLANES

LEGS = ("mean", "right", "left")
#: what the trial files hold: sensor orientations (calibrated to joint angles) or joint angles
KINDS = ("sensors", "joint_angles")
RANGE_CHECKS = ("warn", "error", "off")


#: the longest quiet-standing window at the start of a trial, s (a reach trial lasts a few seconds)
MAX_STATIC_S = 30.0
_f = doc_field


@dataclass(frozen=True)
class IngestConfig:
    """Settings of ``reachlab ingest`` (section ``[ingest]``); see :data:`FIELD_DOCS`."""

    window: int = _f(61, "Savitzky-Golay window length, samples (odd; the paper's 61 points at 120 Hz)")
    order: int = _f(4, "Savitzky-Golay polynomial order (3..window-1; the paper's 4th order)")
    static_s: float = _f(0.5, "duration of quiet standing at the start of each trial used for the "
                              "sensor-mounting calibration, s")
    static_file: str | None = _f(None, "static-trial file (relative to the input directory, '{subject}' "
                                       "is replaced by the subject id) used for calibration instead of "
                                       "the first static_s of each trial; unset = first static_s",
                                 example="{subject}_static.txt")
    leg: str = _f("mean", "which leg drives the one-leg model: 'mean' of left and right angles, "
                          "'right' or 'left'")
    speed_threshold: float = _f(0.05, "onset/contact threshold as a fraction of the reach's peak hand speed")
    peak_fraction: float = _f(0.5, "the reach's peak is the first local maximum of hand speed above this "
                                   "fraction of the trial's maximum speed (so the return is not taken)")
    max_gap_samples: int = _f(6, "longest run of missing samples repaired by linear interpolation, samples")
    min_samples: int = _f(61, "shortest acceptable trial, samples")
    pattern: str = _f("*.txt", "glob pattern of the sensor-trial files in the input directory")
    subjects_file: str = _f("subjects.csv", "subjects table in the input directory")
    end_effector: str = _f("r_fingertip", "hand landmark: r_fingertip, r_met3 or r_wrist_jc")
    target_plane: str = _f("protocol", "target plane of the hand-to-target distance: 'protocol' (the right hand "
                                       "in the protocol posture) or 'midsagittal' (projected to y = 0)")
    force_plates: str | None = _f(None, "force-plate file of each trial, relative to the trial's folder ('{stem}' = the "
                                        "trial file name without suffix): a GRF .mot (OpenSim axes, y up) or a C3D "
                                        "(its force platforms, lab axes z up); unset = no plates",
                                  example="{stem}_grf.mot")
    plate_time_offset_s: float = _f(0.0, "added to the force-plate times to put them on the trial clock, s")
    kind: str = _f("sensors", "what the trial files hold: 'sensors' (orientations, calibrated to joint angles) or "
                              "'joint_angles' (OpenSim .mot/.sto or a table, through ingest.mapping)")
    format: str | dict | None = _f(None, "trial-file layout: unset = the built-in 'reachlab-sensor-trial 1' (sensors) "
                                         "or OpenSim/CSV (joint angles); a TOML description file (relative to the "
                                         "input directory), or an [ingest.format] table (docs/formats.md)",
                                   example="lab_format.toml")
    mapping: str = _f("opensim-gait", "joint_angles: column -> DoF mapping, 'opensim-gait' or a CSV file "
                                      "(relative to the input directory; docs/formats.md)")
    range_check: str = _f("warn", "joint_angles: mapped angles outside Table 1 by more than range_margin_rad: "
                                  "'warn', 'error' or 'off'")
    range_margin_rad: float = _f(0.1, "joint_angles: tolerance beyond the Table 1 ranges, rad")

    def __post_init__(self):
        _check_int(self, "window", 3)
        _check_int(self, "order", 3)
        _check_int(self, "max_gap_samples", 0)
        _check_int(self, "min_samples", 2)
        if self.window % 2 == 0:
            raise ParameterError(f"ingest.window: expected an odd number of samples, got {self.window}")
        if self.order >= self.window:
            raise ParameterError(f"ingest.order: expected < window ({self.window}), got {self.order}")
        for name, lo, hi in (("static_s", 0.0, MAX_STATIC_S), ("speed_threshold", 0.0, 1.0), ("peak_fraction", 0.0, 1.0)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not (v > lo and (hi is None or v < hi)):
                rng = f"in ({lo}, {hi})" if hi is not None else f"> {lo}"
                raise ParameterError(f"ingest.{name}: expected a number {rng}, got {v!r}")
            object.__setattr__(self, name, float(v))
        if self.leg not in LEGS:
            raise ParameterError(f"ingest.leg: expected one of {LEGS}, got {self.leg!r}")
        if self.static_file == "":
            object.__setattr__(self, "static_file", None)
        _check_plates(self)
        for name in ("static_file", "pattern", "subjects_file", "end_effector", "target_plane", "force_plates"):
            v = getattr(self, name)
            if v is not None and not isinstance(v, str):
                raise ParameterError(f"ingest.{name}: expected a string, got {v!r}")
        if self.end_effector not in END_EFFECTORS:
            raise ParameterError(f"ingest.end_effector: expected one of {', '.join(END_EFFECTORS)}, "
                                 f"got {self.end_effector!r}")
        _check_inputs(self)
        if self.target_plane not in TARGET_PLANES:
            raise ParameterError(f"ingest.target_plane: expected one of {', '.join(TARGET_PLANES)}, "
                                 f"got {self.target_plane!r}")


def _check_plates(cfg) -> None:
    """``force_plates`` ('' = unset) and ``plate_time_offset_s`` (finite seconds)."""
    if cfg.force_plates == "":
        object.__setattr__(cfg, "force_plates", None)
    off = cfg.plate_time_offset_s
    if isinstance(off, bool) or not isinstance(off, (int, float)) or not math.isfinite(off):
        raise ParameterError(f"ingest.plate_time_offset_s: expected a finite number of seconds, got {off!r}")
    object.__setattr__(cfg, "plate_time_offset_s", float(off))


def _check_inputs(cfg) -> None:
    """``kind``, ``format`` (a table becomes a :class:`~reachlab.io.trial_format.TrialFormat`), ``mapping``,
    the range check."""
    for name, options in (("kind", KINDS), ("range_check", RANGE_CHECKS)):
        if getattr(cfg, name) not in options:
            raise ParameterError(f"ingest.{name}: expected one of {options}, got {getattr(cfg, name)!r}")
    fmt = cfg.format
    if fmt == "" or fmt == BUILTIN:
        object.__setattr__(cfg, "format", None if fmt == "" else fmt)
    elif isinstance(fmt, (dict, TrialFormat)):
        object.__setattr__(cfg, "format", trial_format(fmt, where="ingest.format"))
    elif fmt is not None and not (isinstance(fmt, str) and fmt.lower().endswith(".toml")):
        raise ParameterError(f"ingest.format: expected {BUILTIN!r}, a description file (*.toml) or an "
                             f"[ingest.format] table, got {fmt!r}")
    if cfg.kind == "joint_angles" and cfg.format == BUILTIN:
        raise ParameterError(f"ingest.format: {BUILTIN!r} holds sensor orientations, expected a joint-angle layout "
                             f"with kind = 'joint_angles'")
    check_mapping_name(cfg.mapping)
    m = cfg.range_margin_rad
    if isinstance(m, bool) or not isinstance(m, (int, float)) or not m >= 0:
        raise ParameterError(f"ingest.range_margin_rad: expected a number >= 0 rad, got {m!r}")
    object.__setattr__(cfg, "range_margin_rad", float(m))


def _check_int(cfg, name: str, lo: int) -> None:
    v = getattr(cfg, name)
    if isinstance(v, bool) or not isinstance(v, int) or v < lo:
        raise ParameterError(f"ingest.{name}: expected an integer >= {lo}, got {v!r}")
