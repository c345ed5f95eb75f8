"""Curves drawn in Figures 2–6, read from trajectory tables, and their experimental mean ± SE.

Quantities (:data:`QUANTITIES`, SI)
-----------------------------------
``hand_dist`` hand–target distance (m); ``hand_speed`` |v| (m/s); ``hand_acc``/``hand_jerk``
hand acceleration/jerk projected on the movement direction (unit vector from the hand at
onset to the hand at contact; signed, m/s², m/s³); ``hand_acc_mag``/``hand_jerk_mag`` their
magnitudes; ``hand_pos`` (T, 3) hand position (m); ``com_disp`` (T, 3) COM displacement from
the first sample (m); ``total_power`` Σ|τᵢq̇ᵢ| (W).  Missing hand derivative columns are
obtained from the lower ones by differentiation in time (:func:`reachlab.signals.smoothing.gradient`).

The experimental summary time-normalises every trial to 0–100 % of its movement
(:func:`reachlab.stats.agreement.time_normalise`) and returns, per node, the mean and the
standard error SE = SD / √n across subjects when every trial table carries
``df.attrs['subject']`` (trials averaged within subject first), else across the tables given.

Units
-----
SI in and out; movement percentage %.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError
from reachlab.signals.resample import time_normalise
from reachlab.signals.smoothing import gradient
from reachlab.trajectory.schema import finite_columns, landmark_names, xyz_columns

QUANTITIES = ("hand_dist", "hand_speed", "hand_acc", "hand_jerk", "hand_acc_mag", "hand_jerk_mag",
              "hand_pos", "com_disp", "total_power")
_DERIV = (("hand", "m"), ("hand_v", "m_s"), ("hand_a", "m_s2"), ("hand_j", "m_s3"))


def _time(df) -> np.ndarray:
    return df["time_s"].to_numpy(dtype=float)


def _missing(df, cols, where) -> ParameterError:
    gone = [c for c in cols if c not in df.columns or not np.all(np.isfinite(df[c].to_numpy(dtype=float)))]
    return ParameterError(f"{where}: expected finite columns {list(cols)}, missing or NaN {gone}")


def _column(df, col, where) -> np.ndarray:
    """One finite column as a float (T,) array, else the :func:`_missing` error."""
    a = finite_columns(df, (col,))
    if a is None:
        raise _missing(df, [col], where)
    return a[:, 0]


def hand_derivative(df: pd.DataFrame, order: int, /, *, where: str = "table") -> np.ndarray:
    """Hand position (order 0), velocity, acceleration or jerk (order 1–3), ``(T, 3)``, SI.

    Uses the table's column when present and finite, else differentiates the next lower one.
    """
    name, unit = _DERIV[order]
    cols = xyz_columns(name, unit)
    values = finite_columns(df, cols)
    if values is not None:
        return values
    if order == 0:
        raise _missing(df, cols, where)
    lower = hand_derivative(df, order - 1, where=where)
    return gradient(lower, _time(df))


def _direction(df, where) -> np.ndarray:
    hand = hand_derivative(df, 0, where=where)
    d = hand[-1] - hand[0]
    n = float(np.linalg.norm(d))
    if not n > 0:
        raise ParameterError(f"{where}: expected the hand to move between onset and contact, it did not")
    return d / n


def _hand_dist(df, where, target_position) -> np.ndarray:
    dist = finite_columns(df, ("hand_dist_m",))
    if dist is not None:
        return dist[:, 0]
    if target_position is None:
        raise _missing(df, ["hand_dist_m"], where + " (and no target position given)")
    return np.linalg.norm(hand_derivative(df, 0, where=where) - np.asarray(target_position, float), axis=1)


def quantity(df: pd.DataFrame, name: str, /, *, where: str = "table", target_position=None) -> np.ndarray:
    """Values of quantity ``name`` (:data:`QUANTITIES`) for every sample of ``df``.

    Returns
    -------
    numpy.ndarray, shape (T,) or (T, 3)

    Raises
    ------
    ParameterError
        Unknown quantity, or the columns it needs are missing/NaN (named in the message,
        with ``where`` telling which table).

    Notes
    -----
    Units: SI (m, m/s, m/s², m/s³, W).
    """
    if name == "hand_dist":
        return _hand_dist(df, where, target_position)
    if name == "hand_speed":
        speed = finite_columns(df, ("hand_speed_m_s",))
        if speed is not None:
            return speed[:, 0]
        return np.linalg.norm(hand_derivative(df, 1, where=where), axis=1)
    if name in ("hand_acc", "hand_jerk"):
        return hand_derivative(df, 2 if name == "hand_acc" else 3, where=where) @ _direction(df, where)
    if name in ("hand_acc_mag", "hand_jerk_mag"):
        return np.linalg.norm(hand_derivative(df, 2 if name == "hand_acc_mag" else 3, where=where), axis=1)
    if name == "hand_pos":
        return hand_derivative(df, 0, where=where)
    if name == "com_disp":
        cols = xyz_columns("com")
        com = finite_columns(df, cols)
        if com is None:
            raise _missing(df, cols, where)
        return com - com[0]
    if name == "total_power":
        return _column(df, "total_abs_power_W", where)
    raise ParameterError(f"quantity: expected one of {QUANTITIES}, got {name!r}")


def available(df: pd.DataFrame, name: str, /, *, target_position=None) -> bool:
    """Whether :func:`quantity` can compute ``name`` from ``df``."""
    try:
        quantity(df, name, target_position=target_position)
    except ParameterError:
        return False
    return True


@dataclass(frozen=True, eq=False)
class CurveSummary:
    """Experimental mean ± SE of a time-normalised curve.

    Attributes
    ----------
    pct : (N,) movement percentage, %.
    mean, se : (N,) or (N, k) mean and standard error (SD/√n, ddof = 1; NaN if n < 2).
    n : number of subjects (or, without subject labels, trials) averaged.
    mean_duration_s : mean movement time of those trials, s.
    """

    pct: np.ndarray
    mean: np.ndarray
    se: np.ndarray
    n: int
    mean_duration_s: float

    @property
    def time_s(self) -> np.ndarray:
        """The nodes mapped back to time from onset with the mean movement time, s."""
        return self.pct / 100.0 * self.mean_duration_s


def normalise_curve(df: pd.DataFrame, name: str, /, *, n_points: int = 101, where: str = "table",
                    target_position=None) -> tuple[np.ndarray, np.ndarray]:
    """Quantity ``name`` of one table on 0–100 % of its movement: ``(pct, values)``.

    Notes
    -----
    Units: % and the quantity's SI unit.
    """
    y = quantity(df, name, where=where, target_position=target_position)
    return time_normalise(_time(df), y, n_points=n_points)


def _by_subject(curves: list, trials: list, by_subject: bool) -> np.ndarray:
    """Stack curves; with subject labels (``df.attrs['subject']``) on every trial, per-subject means."""
    subjects = [df.attrs.get("subject") for df in trials]
    if not by_subject or any(s is None for s in subjects):
        return np.stack(curves)
    groups: dict = {}
    for subj, y in zip(subjects, curves):
        groups.setdefault(subj, []).append(y)
    return np.stack([np.mean(g, axis=0) for g in groups.values()])


def experiment_summary(trials, name: str, /, *, n_points: int = 101, target_position=None,
                       where: str = "experiment", by_subject: bool = True) -> CurveSummary:
    """Mean ± SE across ``trials`` (trajectory tables, onset → contact) of quantity ``name``.

    When every trial carries ``df.attrs['subject']`` (and ``by_subject``), trials are first
    averaged within subject, so the SE is across subjects and ``n`` counts subjects;
    otherwise the SE is across the tables given.

    Raises
    ------
    ParameterError
        No trials, or a trial lacks the columns ``name`` needs.

    Notes
    -----
    Units: % for ``pct``, s for ``mean_duration_s``, the quantity's SI unit otherwise.
    """
    trials = list(trials)
    if not trials:
        raise ParameterError(f"{where}: expected at least one experimental trial, got none")
    curves, durations = [], []
    for i, df in enumerate(trials):
        pct, y = normalise_curve(df, name, n_points=n_points, where=f"{where}[{i}]", target_position=target_position)
        curves.append(y)
        t = _time(df)
        durations.append(t[-1] - t[0])
    stack = _by_subject(curves, trials, by_subject)
    n = stack.shape[0]
    se = stack.std(axis=0, ddof=1) / np.sqrt(n) if n >= 2 else np.full_like(stack[0], np.nan)
    return CurveSummary(pct, stack.mean(axis=0), se, n, float(np.mean(durations)))


def simulation_curve(df: pd.DataFrame, name: str, /, *, where: str = "simulation",
                     target_position=None) -> tuple[np.ndarray, np.ndarray]:
    """Quantity ``name`` of a simulated table vs time from onset: ``(t - t[0], values)``, s and SI."""
    y = quantity(df, name, where=where, target_position=target_position)
    t = _time(df)
    return t - t[0], y


def contact_posture(df: pd.DataFrame) -> dict[str, np.ndarray]:
    """Landmark positions ``name -> (3,)`` (m) at the last sample (target contact) of a table."""
    last = df.iloc[-1]
    out = {}
    for n in landmark_names(df):
        p = np.array([last[c] for c in xyz_columns(f"lm_{n}")], dtype=float)
        if np.all(np.isfinite(p)):
            out[n] = p
    return out


def mean_contact_posture(trials) -> dict[str, np.ndarray]:
    """Mean landmark positions at contact over ``trials`` (landmarks present in all), m."""
    postures = [contact_posture(df) for df in trials]
    if not postures:
        return {}
    common = set.intersection(*(set(p) for p in postures))
    return {n: np.mean([p[n] for p in postures], axis=0) for n in postures[0] if n in common}


def posture_points(obj, /, *, where: str = "observed_posture") -> dict[str, np.ndarray]:
    """Normalise a posture given as dict / trajectory table / landmark table to ``name -> (3,)`` (m)."""
    if isinstance(obj, dict):
        out = {}
        for k, v in obj.items():
            a = np.asarray(v, dtype=float)
            if a.shape != (3,):
                raise ParameterError(f"{where}[{k!r}]: expected a (3,) position in m, got shape {a.shape}")
            out[str(k)] = a
        return out
    if not isinstance(obj, pd.DataFrame):
        raise ParameterError(f"{where}: expected a dict name -> (3,) or a DataFrame, got {type(obj).__name__}")
    if landmark_names(obj):
        return contact_posture(obj)
    cols = next((c for c in (["x", "y", "z"], ["x_m", "y_m", "z_m"]) if all(x in obj.columns for x in c)), None)
    if cols is None:
        raise ParameterError(f"{where}: expected lm_<name>_{{x,y,z}}_m columns or columns x, y, z "
                             f"(or x_m, y_m, z_m), got {list(obj.columns)}")
    names = obj["landmark"] if "landmark" in obj.columns else obj.index
    return {str(n): np.asarray(row, dtype=float) for n, row in zip(names, obj[cols].to_numpy(dtype=float))}
