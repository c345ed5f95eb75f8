"""The input of Figures 2–6: experimental trials and simulated trajectories per target.

Units
-----
Trajectory tables are SI (``docs/CONTRACTS.md``); target positions m.
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError
from reachlab.stats.reference import ordered
from reachlab.trajectory import curves
from reachlab.vocabulary import TARGETS


def _check_table(df, where: str) -> pd.DataFrame:
    if not isinstance(df, pd.DataFrame):
        raise ParameterError(f"{where}: expected a pandas DataFrame (trajectory table), got {type(df).__name__}")
    if "time_s" not in df.columns:
        raise ParameterError(f"{where}: expected a trajectory table with column 'time_s', missing ['time_s']")
    t = df["time_s"].to_numpy(dtype=float)
    if t.size < 2 or not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0):
        raise ParameterError(f"{where}: expected >= 2 finite, strictly increasing 'time_s' values, "
                             f"got {t.size} samples")
    return df


def _check_experiment(experiment) -> dict:
    if experiment is None:
        return {}
    if not isinstance(experiment, Mapping):
        raise ParameterError(f"experiment: expected a dict target -> list of DataFrames, got "
                             f"{type(experiment).__name__}")
    out = {}
    for target, trials in experiment.items():
        if isinstance(trials, pd.DataFrame) or not hasattr(trials, "__iter__"):
            raise ParameterError(f"experiment[{target!r}]: expected a list of trajectory tables, got "
                                 f"{type(trials).__name__}")
        trials = tuple(_check_table(df, f"experiment[{target!r}][{i}]") for i, df in enumerate(trials))
        if trials:
            out[str(target)] = trials
    return out


def _check_simulations(simulations) -> dict:
    if not isinstance(simulations, Mapping) or not simulations:
        raise ParameterError("simulations: expected a non-empty dict (target, cost) -> trajectory table; "
                             "the study has no simulations")
    out = {}
    for key, df in simulations.items():
        if not (isinstance(key, tuple) and len(key) == 2):
            raise ParameterError(f"simulations: expected keys (target, cost), got {key!r}")
        out[(str(key[0]), str(key[1]))] = _check_table(df, f"simulations[{key!r}]")
    return out


def _check_points(mapping, name: str) -> dict:
    if mapping is None:
        return {}
    if not isinstance(mapping, Mapping):
        raise ParameterError(f"{name}: expected a dict target -> value, got {type(mapping).__name__}")
    return {str(k): v for k, v in mapping.items()}


def _check_synthetic(synthetic, experiment) -> bool:
    if synthetic is None:
        return any(bool(df.attrs.get("synthetic", False)) for trials in experiment.values() for df in trials)
    if not isinstance(synthetic, (bool, np.bool_)):
        raise ParameterError(f"synthetic: expected True, False or None (from the trials), got {synthetic!r}")
    return bool(synthetic)


#: the fields held as read-only mappings
_READ_ONLY = ("experiment", "simulations", "observed_posture", "target_positions")


@dataclass(frozen=True, eq=False)
class StudyCurves:
    """Everything Figures 2–6 draw.

    Parameters
    ----------
    experiment : dict
        ``target -> list of DataFrame``: each an experimental trial's trajectory table cut
        from movement onset to target contact (``time_s`` may start anywhere).  Label each
        with ``df.attrs['subject']`` to get the SE across subjects (trials are averaged within
        subject first).  Targets without trials may be omitted; the figures then show
        simulations only.
    simulations : dict
        ``(target, cost) -> DataFrame``: simulated trajectory tables on t = 0 … t_f.  The
        ``"min-jerk"`` entry (a reference motion) may hold only ``time_s`` and ``hand_*`` columns (others NaN or absent).
    observed_posture : dict, optional
        ``target -> landmarks`` of the mean experimental posture at contact: a dict
        ``name -> (3,)``, a DataFrame with ``lm_<name>_{x,y,z}_m`` columns (last row used), or
        a DataFrame indexed by landmark name (or with a ``landmark`` column) and columns
        ``x, y, z`` (or ``x_m, y_m, z_m``).  Default: the mean of the trials' contact postures.
    target_positions : dict, optional
        ``target -> (3,)`` target position (drawn in Figures 3 and 5; used for the hand
        distance when a table lacks ``hand_dist_m``).
    synthetic : bool, optional
        The experimental data are synthetic: every figure then carries a "SYNTHETIC DATA"
        label and its files the same statement in their metadata.  Default: from the data,
        True when any trial table has ``df.attrs['synthetic']`` true (real data: no mark).
        Pass the ``synthetic`` column of the ingested trials table when the trial tables
        do not carry it.

    Notes
    -----
    Units: SI as in the trajectory table; positions m.
    """

    experiment: dict
    simulations: dict
    observed_posture: dict = field(default_factory=dict)
    target_positions: dict = field(default_factory=dict)
    synthetic: bool | None = None

    def __post_init__(self):
        object.__setattr__(self, "experiment", MappingProxyType(_check_experiment(self.experiment)))
        object.__setattr__(self, "simulations", MappingProxyType(_check_simulations(self.simulations)))
        object.__setattr__(self, "observed_posture",
                           MappingProxyType(_check_points(self.observed_posture, "observed_posture")))
        pos = _check_points(self.target_positions, "target_positions")
        for k, v in pos.items():
            a = np.asarray(v, dtype=float)
            if a.shape != (3,) or not np.all(np.isfinite(a)):
                raise ParameterError(f"target_positions[{k!r}]: expected a finite (3,) position in m, got {v!r}")
            pos[k] = a
        object.__setattr__(self, "target_positions", MappingProxyType(pos))
        object.__setattr__(self, "synthetic", _check_synthetic(self.synthetic, self.experiment))
        # Memo of derived data (experimental summaries, observed postures), filled on first use:
        # the figure files and the report re-draw the same figures from the same study.
        object.__setattr__(self, "_memo", {})

    def __getstate__(self) -> dict:
        """Plain dicts instead of the read-only views, so a study can go to a worker process (memo included)."""
        return {k: dict(v) if isinstance(v, MappingProxyType) else v for k, v in self.__dict__.items()}

    def __setstate__(self, state: dict) -> None:
        for k, v in state.items():
            object.__setattr__(self, k, MappingProxyType(v) if k in _READ_ONLY else v)

    @property
    def targets(self) -> list[str]:
        """Targets present (simulated or measured): high, middle, low first."""
        return ordered([t for t, _ in self.simulations] + list(self.experiment), TARGETS)

    @property
    def costs(self) -> list[str]:
        """Simulated cost names in the order they were given (``jerk`` included)."""
        return list(dict.fromkeys(c for _, c in self.simulations))

    def simulation(self, target: str, cost: str) -> pd.DataFrame | None:
        """The simulated table of ``(target, cost)``, or None."""
        return self.simulations.get((target, cost))

    def trials(self, target: str) -> tuple:
        """Experimental trials of ``target`` (possibly empty)."""
        return self.experiment.get(target, ())

    def target_position(self, target: str):
        """Target position (3,) in m, or None if not given."""
        return self.target_positions.get(target)

    def summary(self, target: str, name: str, /, *, n_points: int = 101, target_position=None):
        """Experimental mean ± SE of quantity ``name`` over the trials of ``target``, memoised.

        :func:`reachlab.trajectory.curves.experiment_summary` of :meth:`trials` (``where`` naming
        ``experiment[target]``), with ``target_position`` defaulting to the study's.  Computed
        once per ``(target, name, n_points, target position)``; the arrays of the returned
        :class:`~reachlab.trajectory.curves.CurveSummary` are read-only.  The study's tables are
        treated as immutable: modifying one after the first call is not noticed.

        Raises
        ------
        ParameterError
            No trials for ``target``, or a trial lacks the columns ``name`` needs (not memoised).

        Notes
        -----
        Units: % for ``pct``, s for ``mean_duration_s``, the quantity's SI unit otherwise.
        """
        pos = self.target_position(target) if target_position is None else np.asarray(target_position, float)
        key = ("summary", target, name, int(n_points), None if pos is None else tuple(float(v) for v in pos))

        def compute():
            s = curves.experiment_summary(self.trials(target), name, n_points=n_points, target_position=pos,
                                   where=f"experiment[{target!r}]")
            for a in (s.pct, s.mean, s.se):
                a.flags.writeable = False
            return s
        return self.memo(key, compute)

    def memo(self, key, compute, /):
        """``compute()`` the first time ``key`` is asked for, the remembered value afterwards.

        For data derived from the (immutable) study only; exceptions are not remembered.
        """
        memo = self._memo
        if key not in memo:
            memo[key] = compute()
        return memo[key]
