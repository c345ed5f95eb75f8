"""Section ``[ingest]``: the settings of ``reachlab ingest`` (:class:`IngestSettings`).

``format`` (a description file or an ``[ingest.format]`` table), ``mapping`` (a packaged DoF mapping or
a CSV file), ``marker_set`` (a packaged marker set or a TOML description) and ``plate_format`` (an
``[ingest.plate_format]`` table) stay as written here: the ingest stage reads them
(``reachlab/ingest/inputs.py``) and names them with :meth:`~reachlab.settings.declare.Settings.where`
when they are wrong.

Units
-----
Each setting's unit is declared (s, samples, rad); fractions of the peak hand speed are dimensionless.
"""
from __future__ import annotations

import math
import re

from reachlab.settings.declare import Invalid, Settings, odd, setting
from reachlab.settings.simulate import target_plane
from reachlab.vocabulary import END_EFFECTORS, MARKER_SETS

LEGS = ("mean", "right", "left")
#: what the trial files hold: sensor orientations (calibrated to joint angles), joint angles, or markers
KINDS = ("sensors", "joint_angles", "markers")
#: the paper's filter: 61 points at 120 Hz, s
PAPER_WINDOW_S = 61 / 120
#: default trial-file patterns per kind (several globs joined by "|")
DEFAULT_PATTERNS = {"sensors": "*.txt", "joint_angles": "*.txt", "markers": "*.c3d|*.trc"}
MARKER_METHODS = ("global", "segments")
_LAB_AXES = re.compile(r"^([+-][xyz])([+-][xyz])$")


def lab_axes(v: str):
    """A check: ``"auto"`` or the lab axis the subject faces then the one pointing up (``"+x+z"``, two axes)."""
    m = _LAB_AXES.match(v.strip().lower())
    if v != "auto" and (m is None or m.group(1)[1] == m.group(2)[1]):
        raise Invalid("'auto' or the lab axis the subject faces then the one pointing up (two different signed "
                      "axes, e.g. '+x+z' for C3D, '+x+y' for OpenSim)")
    return v if v == "auto" else v.strip().lower()


def marker_set(v: str):
    """A check: a packaged marker set or a TOML description file."""
    if v not in MARKER_SETS and not v.lower().endswith(".toml"):
        raise Invalid(f"one of {', '.join(MARKER_SETS)} or a marker-set description (*.toml)")
    return v


def point3(v):
    """A check: three finite numbers ``[x, y, z]`` → a tuple of floats."""
    ok = isinstance(v, (list, tuple)) and len(v) == 3 and all(
        isinstance(x, (int, float)) and not isinstance(x, bool) and math.isfinite(x) for x in v)
    if not ok:
        raise Invalid("[x, y, z] in m (three finite numbers)")
    return tuple(float(x) for x in v)


def table(v):
    """A check: a TOML table (its keys are read by the stage)."""
    if not isinstance(v, dict):
        raise Invalid("a table of keys (docs/formats.md)")
    return v
RANGE_CHECKS = ("warn", "error", "off")
#: the longest quiet-standing window at the start of a trial, s (a reach trial lasts a few seconds)
MAX_STATIC_S = 30.0


def window_samples(window_s: float, rate_hz: float) -> int:
    """A Savitzky-Golay window of ``window_s`` seconds at ``rate_hz`` as the nearest odd number of samples (an even
    count rounded up)."""
    n = int(round(window_s * rate_hz))
    return n + 1 if n % 2 == 0 else n


class IngestSettings(Settings, section="ingest"):
    """Settings of ``reachlab ingest`` (section ``[ingest]``); see the module docstring."""

    window: int | None = setting(None, "Savitzky-Golay window length (odd); unset = window_s at each trial's rate",
                                 unit="samples", ge=3, check=odd, example=61)
    window_s: float = setting(PAPER_WINDOW_S, "Savitzky-Golay window length (the paper's 61 points at 120 Hz): the "
                                              "nearest odd number of samples at each trial's rate, so 50, 60, 100 or "
                                              "200 Hz files get the same filter in time", unit="s", gt=0.0,
                              le=MAX_STATIC_S)
    order: int = setting(4, "Savitzky-Golay polynomial order (3..window-1; the paper's 4th order)", ge=3)
    static_s: float = setting(0.5, "duration of quiet standing at the start of each trial used for the "
                                   "sensor-mounting calibration", unit="s", gt=0.0, lt=MAX_STATIC_S)
    static_file: str | None = setting(None, "static-trial file (relative to the input directory, '{subject}' is "
                                            "replaced by the subject id) used for calibration instead of the first "
                                            "static_s of each trial; unset = first static_s",
                                      example="{subject}_static.txt")
    leg: str = setting("mean", "which leg drives the one-leg model: 'mean' of left and right angles, 'right' or "
                               "'left'", choices=LEGS)
    speed_threshold: float = setting(0.05, "onset/contact threshold as a fraction of the reach's peak hand speed",
                                     gt=0.0, lt=1.0)
    peak_fraction: float = setting(0.5, "the reach's peak is the first local maximum of hand speed above this "
                                        "fraction of the trial's maximum speed (so the return is not taken)",
                                   gt=0.0, lt=1.0)
    max_gap_samples: int = setting(6, "longest run of missing samples repaired by linear interpolation",
                                   unit="samples", ge=0)
    min_samples: int = setting(61, "shortest acceptable trial", unit="samples", ge=2)
    pattern: str | None = setting(None, "glob pattern(s) of the trial files in the input directory ('|' between "
                                        "several); unset = '*.txt' (sensors, joint_angles) or '*.c3d|*.trc' "
                                        "(markers)", example="*.txt")
    subjects_file: str = setting("subjects.csv", "subjects table in the input directory")
    end_effector: str = setting("r_fingertip", "hand landmark: r_fingertip, r_met3 or r_wrist_jc",
                                choices=END_EFFECTORS)
    target_plane: str = target_plane()
    force_plates: str | None = setting(None, "force-plate file of each trial, relative to the trial's folder "
                                             "('{stem}' = the trial file name without suffix): a GRF .mot (OpenSim "
                                             "axes, y up) or a C3D (its force platforms, lab axes z up); unset = no "
                                             "plates", example="{stem}_grf.mot")
    plate_time_offset_s: float = setting(0.0, "added to the force-plate times to put them on the trial clock",
                                         unit="s")
    kind: str = setting("sensors", "what the trial files hold: 'sensors' (orientations, calibrated to joint angles), "
                                   "'joint_angles' (OpenSim .mot/.sto or a table, through ingest.mapping) or "
                                   "'markers' (C3D/TRC marker trajectories, through ingest.marker_set and a "
                                   "static_file per subject)", choices=KINDS)
    marker_set: str = setting("plug-in-gait", "markers: 'plug-in-gait' or a marker-set description (TOML file "
                                              "relative to the input directory; docs/formats.md)", check=marker_set)
    marker_method: str = setting("global", "markers: 'global' (the body's inverse kinematics on all markers, Table "
                                           "1's locked DoFs held) or 'segments' (each segment's rigid fit alone)",
                                 choices=MARKER_METHODS)
    lab_axes: str = setting("auto", "markers: the lab axis the subject faces then the one pointing up, e.g. '+x+z' "
                                    "(C3D), '+x+y' (OpenSim); 'auto' detects them from the static trial",
                            check=lab_axes)
    plates: tuple = setting((), "force plates to use, by name or 1-based index (e.g. [\"1\", \"2\"]); empty = every "
                                "plate with a foot over it (a plate under an object is left out, stated)")
    plate_format: object | None = setting(None, "force plates in a CSV table: its layout (an [ingest.plate_format] "
                                                "table, docs/formats.md)", check=table, example={})
    ankle_lab_m: object | None = setting(None, "sensor/joint-angle trials with plates: the mid-point of the ankles in "
                                               "the plates' lab frame [x, y, z] (marker trials find it themselves)",
                                         unit="m", check=point3, example=[0.0, 0.0, 0.08])
    hand_loads: str | None = setting(None, "loads in the hands: a file per trial relative to its folder ('{stem}' = "
                                           "trial name without suffix), OpenSim .mot with r_hand_force_vx/vy/vz, "
                                           "l_hand_force_v* (N; optional _px/py/pz, m); unset = none",
                                     example="{stem}_hands.mot")
    format: str | dict | None = setting(None, "trial-file layout: unset = the built-in 'reachlab-sensor-trial 1' "
                                              "(sensors) or OpenSim/CSV (joint angles); a TOML description file "
                                              "(relative to the input directory), or an [ingest.format] table "
                                              "(docs/formats.md)", example="lab_format.toml")
    mapping: str = setting("opensim-gait", "joint_angles: column -> DoF mapping, 'opensim-gait' or a CSV file "
                                           "(relative to the input directory; docs/formats.md)")
    range_check: str = setting("warn", "joint_angles: mapped angles outside Table 1 by more than range_margin_rad: "
                                       "'warn', 'error' or 'off'", choices=RANGE_CHECKS)
    range_margin_rad: float = setting(0.1, "joint_angles: tolerance beyond the Table 1 ranges", unit="rad", ge=0.0)
    allow_truncated_c3d: bool = setting(False, "C3D files (marker, static and plate files) whose header declares "
                                               "more frames than they hold (e.g. Optotrak exports): read the frames "
                                               "present, with a warning stating both counts; off = refused")
    strict: bool = setting(False, "make every warning a trial gets (feet that move, moments beyond physiological "
                                  "bounds, plates that disagree or cannot be used, angles in the wrong unit, repaired "
                                  "gaps, ...) an error that fails the trial (docs/formats.md, plausibility checks)",
                           flag="--strict")

    def check(self) -> None:
        """The polynomial order fits in a given window; a marker ingest has a static trial per subject."""
        if self.window is not None and self.order >= self.window:
            raise self.invalid("order", f"< window ({self.window})")
        if self.kind == "markers" and not self.static_file:
            raise self.invalid("static_file", "a static (calibration) trial per subject with kind = 'markers', "
                                              "e.g. '{subject}_static.c3d'")

    def window_samples(self, rate_hz: float) -> int:
        """The Savitzky-Golay window at ``rate_hz``: ``window`` if given, else ``window_s`` as the nearest odd number
        of samples (rounded up to odd)."""
        return self.window if self.window is not None else window_samples(self.window_s, rate_hz)

    @property
    def patterns(self) -> tuple[str, ...]:
        """The trial-file globs (``pattern`` split at ``|``, or the kind's default)."""
        return tuple(p.strip() for p in (self.pattern or DEFAULT_PATTERNS[self.kind]).split("|") if p.strip())
