"""The reference a fit matches: one subject's mean reach at one target, on normalised time.

A :class:`Reference` holds the mean over trials of the time-normalised (onset → contact)
joint angles, hand path and COM path, the mean onset posture (the simulation's start, as the
paper started from measured standing posture) and the mean movement time.  It is read from a
processed folder (:func:`reference_from_processed`, optionally a subset of trials for
cross-validation and the bootstrap) or made from a simulation (:func:`reference_from_simulation`,
ground truth with known weights).

Units
-----
rad, m, s; the normalised time in % of the movement.
"""
from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from reachlab.body.targets import check_target
from reachlab.errors import ParameterError
from reachlab.ingest.layout import TRIALS_FILE, load_trajectory, load_trials, reaches
from reachlab.signals.events import crossing_time
from reachlab.signals.resample import check_n_points, time_normalise
from reachlab.trajectory.schema import columns, vector
from reachlab.vocabulary import AXES, DOF_NAMES, JOINTS

#: normalised-time nodes of a reference (1 % steps)
N_POINTS = 101
#: how a reference's normalised time was cut (:attr:`Reference.cut`)
CUTS = ("events", "whole")


@dataclass(frozen=True, eq=False)
class Reference:
    """One subject's mean reach at one target, time-normalised onset → contact.

    Attributes
    ----------
    subject, target : who and where (``target`` a target name, or ``"custom"``).
    q_rad : (n, 36) mean joint angles, ``vocabulary.DOF_NAMES`` order.
    hand_m, com_m : (n, 3) mean hand and whole-body COM paths.
    q0_rad : (36,) mean onset posture (the simulations start from it).
    duration_s : mean movement time onset → contact.
    trial_ids : the trials averaged (empty for a reference made from a simulation).
    target_m : (3,) target position, or None (then the body's target of that name is used).
    measured : (36,) bool, the DoFs the data measure; default all.  A joint without a sensor
        (``zero_joints`` of the trials: cervical without a head sensor, wrists without hand
        sensors, as in the paper) is held at 0 by ingest; the discrepancy then sees a simulation
        through the same sensors (:mod:`reachlab.inverse.discrepancy`).
    cut : how the normalised time was cut: ``"events"`` (onset → contact by the 5 %-of-peak-speed
        rule, trials; a simulation is compared over its own such window, :mod:`reachlab.inverse.timing`)
        or ``"whole"`` (the whole movement: a reference made from a simulation).

    Units
    -----
    rad, m, s.
    """

    subject: str
    target: str
    q_rad: np.ndarray = field(repr=False)
    hand_m: np.ndarray = field(repr=False)
    com_m: np.ndarray = field(repr=False)
    q0_rad: np.ndarray = field(repr=False)
    duration_s: float
    trial_ids: tuple = ()
    target_m: np.ndarray | None = field(default=None, repr=False)
    measured: np.ndarray | None = field(default=None, repr=False)
    cut: str = "events"

    def __post_init__(self):
        n = np.asarray(self.q_rad).shape[0]
        for name, shape in (("q_rad", (n, len(DOF_NAMES))), ("hand_m", (n, 3)), ("com_m", (n, 3)),
                            ("q0_rad", (len(DOF_NAMES),))):
            a = np.asarray(getattr(self, name), dtype=float)
            if a.shape != shape or not np.all(np.isfinite(a)):
                raise ParameterError(f"Reference.{name}: expected a finite array of shape {shape}, got shape "
                                     f"{a.shape}" + ("" if a.shape != shape else " with non-finite values"))
            object.__setattr__(self, name, a)
        if n < 2:
            raise ParameterError(f"Reference: expected at least 2 normalised-time nodes, got {n}")
        if not (np.isfinite(self.duration_s) and self.duration_s > 0):
            raise ParameterError(f"Reference.duration_s: expected a positive time in s, got {self.duration_s!r}")
        object.__setattr__(self, "duration_s", float(self.duration_s))
        object.__setattr__(self, "trial_ids", tuple(str(t) for t in self.trial_ids))
        object.__setattr__(self, "measured", _measured(self.measured))
        if self.cut not in CUTS:
            raise ParameterError(f"Reference.cut: expected one of {CUTS}, got {self.cut!r}")

    @property
    def unmeasured(self) -> tuple[str, ...]:
        """Names of the DoFs the data do not measure (``vocabulary.DOF_NAMES`` order)."""
        return tuple(n for n, m in zip(DOF_NAMES, self.measured) if not m)

    @property
    def n_points(self) -> int:
        return int(self.q_rad.shape[0])

    @property
    def pct(self) -> np.ndarray:
        """Normalised time of the nodes, % of the movement."""
        return np.linspace(0.0, 100.0, self.n_points)

    def target_spec(self):
        """What :func:`reachlab.simulation.simulate.simulate` takes as ``target``: the name or the position."""
        return self.target if self.target_m is None else self.target_m


def _measured(measured) -> np.ndarray:
    if measured is None:
        return np.ones(len(DOF_NAMES), dtype=bool)
    m = np.asarray(measured)
    if m.shape != (len(DOF_NAMES),) or m.dtype != bool or not m.any():
        raise ParameterError(f"Reference.measured: expected a ({len(DOF_NAMES)},) boolean mask with at least one "
                             f"measured DoF, got shape {m.shape} of {m.dtype}")
    return m.copy()


def measured_mask(zero_joints, /) -> np.ndarray:
    """(36,) bool: False for the DoFs of the joints in ``zero_joints`` (names, or comma-separated text)."""
    names = zero_joints.split(",") if isinstance(zero_joints, str) else list(zero_joints)
    joints = {str(n).strip() for n in names if str(n).strip()}
    unknown = sorted(joints - set(JOINTS))
    if unknown:
        raise ParameterError(f"zero_joints: expected joint names of the model, got {unknown}")
    return np.repeat([j not in joints for j in JOINTS], len(AXES))  # DOF_NAMES: joint by joint, AXES each


def _normalised(df, n_points: int):
    t = df["time_s"].to_numpy(dtype=float)
    return [time_normalise(t, a, n_points=n_points)[1] for a in (columns(df, "q"), vector(df, "hand"),
                                                                   vector(df, "com"))]


def reference_from_simulation(sim, /, *, n_points: int = N_POINTS, subject: str = "", target_m=None,
                              measured=None) -> Reference:
    """A :class:`Reference` made from one simulation (ground truth with known weights).

    ``target_m``: the (3,) target position, required for a simulation to a custom target.
    ``measured``: the DoFs to compare (default all; see :class:`Reference`).

    Raises
    ------
    ParameterError
        A simulation without joint trajectories (min jerk has only a hand path), or a custom
        target without ``target_m``.

    Units
    -----
    As :class:`Reference`.
    """
    if getattr(sim, "controller", None) is None:
        raise ParameterError(f"sim: expected a simulation with joint trajectories, got cost {sim.cost!r} "
                             "(min jerk has only a hand path)")
    if sim.target == "custom" and target_m is None:
        raise ParameterError("target_m: required for a simulation to a custom target (the position, m)")
    q, hand, com = _normalised(sim.trajectory, check_n_points(n_points))
    return Reference(subject=str(subject), target=sim.target, q_rad=q, hand_m=hand, com_m=com,
                     q0_rad=sim.controller.q0, duration_s=sim.controller.duration_s,
                     target_m=None if target_m is None else np.asarray(target_m, dtype=float), measured=measured,
                     cut="whole")


def _rows(trials, processed_dir, subject: str, target: str):
    ok = trials[reaches(trials)]
    where = Path(processed_dir) / TRIALS_FILE
    mine = ok[ok["subject"].astype(str) == subject]
    if mine.empty:
        known = sorted(set(ok["subject"].astype(str)))
        raise ParameterError(f"{where}: subject {subject!r} has no ok reach trials; expected one of "
                             f"{known[:20]}{' …' if len(known) > 20 else ''}")
    sel = mine[mine["target"] == target]
    if sel.empty:
        have = sorted(set(mine["target"]))
        raise ParameterError(f"{where}: subject {subject!r} has no processed data at target {target!r} "
                             f"(ok reach trials at {have})")
    return sel


def _crossing_times(df, onset: int, contact: int, threshold: float) -> tuple[float, float]:
    """Onset and contact between samples: where the hand speed crosses ``threshold`` × the reach's peak
    (:func:`reachlab.signals.events.crossing_time`)."""
    t, v = df["time_s"].to_numpy(dtype=float), df["hand_speed_m_s"].to_numpy(dtype=float)
    level = threshold * float(v[onset:contact + 1].max())
    return crossing_time(t, v, onset, level), crossing_time(t, v, contact, level)


def _subsample_cut(df, onset: int, contact: int, n_points: int, threshold: float):
    """(q, hand, com) on ``n_points`` nodes between the interpolated crossings, and (t_on, t_off)."""
    t_on, t_off = _crossing_times(df, onset, contact, threshold)
    t, nodes = df["time_s"].to_numpy(dtype=float), np.linspace(t_on, t_off, n_points)
    out = [np.column_stack([np.interp(nodes, t, a[:, k]) for k in range(a.shape[1])])
           for a in (columns(df, "q"), vector(df, "hand"), vector(df, "com"))]
    return out, (t_on, t_off)


def reference_from_processed(processed_dir, subject, target: str, /, *, trial_ids=None,
                             n_points: int = N_POINTS, subsample: bool = False,
                             threshold: float = 0.05) -> Reference:
    """The mean of ``subject``'s ok reach trials at ``target`` (or of ``trial_ids`` among them).

    Each trial is cut onset → contact (``onset_idx``, ``contact_idx``), time-normalised onto
    ``n_points`` nodes and averaged; q0 is the mean ``q0_*`` (onset posture) and the duration
    the mean ``contact_s − onset_s``.  The joints any of the trials held at 0 for want of a sensor
    (``zero_joints``) are unmeasured (:attr:`Reference.measured`).

    ``subsample``: cut each trial where its hand speed crosses ``threshold`` × its peak, placed
    between samples by linear interpolation, rather than at the event samples (at 120 Hz a
    sample is 1.3 % of a reach, and the window-matched fit, :mod:`reachlab.inverse.timing`, needs
    the window to a few 0.1 %); q0 is then the posture at that onset and the duration the mean
    time between the crossings.

    Raises
    ------
    ParameterError
        An unknown target, a subject without ok reach trials, no data at that target, or a
        ``trial_ids`` entry that is not one of them (each naming it).

    Units
    -----
    As :class:`Reference`.
    """
    target, subject, n_points = check_target(target), str(subject), check_n_points(n_points)
    sel = _rows(load_trials(processed_dir), processed_dir, subject, target)
    if trial_ids is not None:
        wanted = [str(t) for t in trial_ids]
        unknown = sorted(set(wanted) - set(sel["trial_id"].astype(str)))
        if unknown or not wanted:
            raise ParameterError(f"trial_ids: expected ok reach trials of subject {subject!r} at {target!r} "
                                 f"({sorted(sel['trial_id'].astype(str))}), got {unknown or wanted}")
        sel = sel.set_index(sel["trial_id"].astype(str)).loc[wanted].reset_index(drop=True)
    curves, spans = [], []
    for row in sel.itertuples(index=False):
        df = load_trajectory(processed_dir, str(row.trial_id))
        if subsample:
            curve, span = _subsample_cut(df, int(row.onset_idx), int(row.contact_idx), n_points, threshold)
            curves.append(curve)
            spans.append(span[1] - span[0])
        else:
            cut = df.iloc[int(row.onset_idx): int(row.contact_idx) + 1].reset_index(drop=True)
            curves.append(_normalised(cut, n_points))
    q, hand, com = (np.mean([c[k] for c in curves], axis=0) for k in range(3))
    if subsample:
        q0, duration = np.mean([c[0][0] for c in curves], axis=0), float(np.mean(spans))
    else:
        q0 = sel[[f"q0_{n}" for n in DOF_NAMES]].to_numpy(dtype=float).mean(axis=0)
        duration = float((sel["contact_s"] - sel["onset_s"]).to_numpy(dtype=float).mean())
    zero = ",".join(str(z) for z in sel["zero_joints"].fillna("")) if "zero_joints" in sel else ""
    return Reference(subject=subject, target=target, q_rad=q, hand_m=hand, com_m=com, q0_rad=q0,
                     duration_s=duration, trial_ids=tuple(sel["trial_id"].astype(str)), measured=measured_mask(zero))
