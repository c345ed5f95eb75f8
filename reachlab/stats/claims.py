"""The paper's qualitative claims (Results, Discussion, Tables 2–4), checked on one simulation configuration.

:func:`paper_claims` evaluates eight claims C1…C8 of Sha & Thomas on a
simulation ``metrics.csv`` table (one configuration), its comparisons with
the experiment (:func:`reachlab.stats.compare_to_reference`) and the
simulated trajectory tables.  Each claim is *held* (True/False) or, when the
data needed are missing or NaN, ``pd.NA`` with the reason in ``evidence``.
"The four strategies" are min Error, min Power, min COM and min Power+COM
(costs ``error, power, com, power+com``); other costs in ``sim`` are ignored.
Comparisons are strict ("smallest" means smaller than each of the others).

Definitions
-----------
- C4 compares magnitudes ``|com_ap_mm|`` (displacement, whatever its sign).
- C5: "not significantly different" means ``p_adj >= alpha`` of the
  comparisons' (possibly corrected) p values, for ``com_ap_mm`` and
  ``com_ml_mm`` at all three targets.
- C6: ``p6_norm`` of min Error ≤ ``P6_ERROR_MAX`` (1e-3; the paper reports
  ≈2e-5) and ``p6_norm`` of min Power+COM ≥ ``P6_RATIO_MIN`` (100) × that of
  min Error, at every target.
- C7, *single-peaked* hand speed: ``hand_speed_m_s`` has exactly one local
  maximum that is at least ``PEAK_FRACTION`` (10 %) of its peak and has a
  prominence above ``NOISE_REL`` (1e-9) × peak; plateaus and round-off
  wiggles therefore do not count, and an end point counts as a maximum when
  the profile falls away from it (:func:`count_speed_peaks`).
- C7, *straight* path: the largest perpendicular distance of the hand path
  (``hand_x_m, hand_y_m, hand_z_m``) from the start–end chord is at most
  ``STRAIGHT_REL`` (1e-6) × the chord length (:func:`path_deviation`); the
  closed-form minimum-jerk path is exactly straight.
- A claim whose evidence includes a run with ``converged`` false is still
  evaluated; its evidence ends with "(not converged: target/cost, …)".
- A claim whose evidence includes a run that is not unique and not tie-broken
  (``unique`` false, :mod:`reachlab.stats.arbitrary`) ends with "(not unique,
  start-dependent: target/cost: the quantities that depend on the start)".

Units
-----
Evidence quotes values in the metrics' units: total power² J², final COM²
m², COM displacement mm, total energy J, ``p6_norm`` in the paper's
controller-coefficient units; speeds m/s and positions m in trajectories.
Numbers are printed to 4 significant digits (1000 ≤ |x| < 1e6 as whole numbers).
"""
from __future__ import annotations

import numbers
from collections.abc import Mapping

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError
from reachlab.signals.shape import count_speed_peaks, path_deviation
from reachlab.stats.arbitrary import arbitrary_quantities
from reachlab.vocabulary import MIN_JERK, PAPER_STRATEGIES, STRATEGY_ABBREVIATIONS, TARGETS

CLAIM_IDS = ("C1", "C2", "C3", "C4", "C5", "C6", "C7", "C8")
CLAIM_COLUMNS = ("claim", "statement", "held", "evidence")
P6_ERROR_MAX = 1e-3
P6_RATIO_MIN = 100.0
STRAIGHT_REL = 1e-6
CLAIM_STATEMENTS = {
    "C1": "Total power squared is smallest under min Power+COM at every target (of the four strategies).",
    "C2": "Final COM squared is smallest under min COM at every target (of the four strategies).",
    "C3": "Min Power has less total power squared than min Error at every target.",
    "C4": "Min Error gives the largest |AP| final COM displacement at each target (of the four strategies), "
          "and it grows high → middle → low.",
    "C5": "Min Power+COM's final COM displacement (AP and ML) is not significantly different from the "
          "experiment at every target (p_adj ≥ alpha).",
    "C6": f"‖p6‖ is tiny for min Error (≤ {P6_ERROR_MAX:g}) and ≥ {P6_RATIO_MIN:g}× larger for min "
          "Power+COM at every target.",
    "C7": "Every strategy (of the four) has a single-peaked hand speed profile, and min jerk a straight "
          "hand path.",
    "C8": "Total energy rises high → middle → low for every strategy (of the four).",
}
_SIM_KEYS = tuple((t, c) for t in TARGETS for c in PAPER_STRATEGIES)


def _g(x) -> str:
    """4 significant digits; whole numbers 1000 ≤ |x| < 1e6 in full (11167, not 1.117e+04)."""
    return f"{x:.0f}" if 1e3 <= abs(x) < 1e6 else f"{x:.4g}"


def _keys_text(keys) -> str:
    return ", ".join(f"{t}/{c}" for t, c in keys)


def truthy(value) -> bool:
    """True only for a true bool-like value (True, 1, 'true'); NaN/None/other → False."""
    if isinstance(value, str):
        return value.strip().lower() in ("true", "1", "yes")
    try:
        return bool(value) and not pd.isna(value)
    except (TypeError, ValueError):
        return False


def _sim_rows(sim) -> dict:
    """``(target, cost) -> row dict`` of the four strategies at the three targets (validated)."""
    if not isinstance(sim, pd.DataFrame):
        raise ParameterError(f"sim: expected a pandas DataFrame (simulation metrics.csv), got {type(sim).__name__}")
    missing = [c for c in ("target", "cost", "converged") if c not in sim.columns]
    if missing:
        raise ParameterError(f"sim: expected columns target, cost, converged, <metrics>; missing {missing}")
    if "formulation" in sim.columns:
        forms = sorted(set(sim["formulation"].dropna().astype(str)))
        if len(forms) > 1:
            raise ParameterError(f"sim: expected ONE configuration (one formulation), got formulations {forms}")
    df = sim.assign(target=sim["target"].astype(str), cost=sim["cost"].astype(str))
    df = df[df["target"].isin(TARGETS) & df["cost"].isin(PAPER_STRATEGIES)]
    dup = df.duplicated(["target", "cost"])
    if dup.any():
        first = df.loc[dup, ["target", "cost"]].iloc[0].to_dict()
        raise ParameterError(f"sim: expected one row per target × cost, got a duplicate {first}")
    return {(r["target"], r["cost"]): r for r in df.to_dict("records")}


def _values(ctx, metric: str, keys):
    """``(values, reason)``: ``{key: float}`` or ``None`` with why it cannot be evaluated."""
    if metric not in ctx["columns"]:
        return None, f"sim has no column {metric!r}"
    absent = [k for k in keys if k not in ctx["rows"]]
    if absent:
        return None, f"sim has no row for {_keys_text(absent)}"
    vals = {k: pd.to_numeric(ctx["rows"][k][metric], errors="coerce") for k in keys}
    bad = [k for k, v in vals.items() if pd.isna(v) or not np.isfinite(float(v))]
    if bad:
        return None, f"{metric} is missing/non-finite for {_keys_text(bad)}"
    return {k: float(v) for k, v in vals.items()}, None


def _smallest(ctx, metric: str, winner: str, unit: str):
    """Claims C1/C2: ``winner`` has the smallest ``metric`` at every target."""
    vals, why = _values(ctx, metric, _SIM_KEYS)
    if why:
        return pd.NA, why, _SIM_KEYS
    held, parts = True, []
    for t in TARGETS:
        others = [c for c in PAPER_STRATEGIES if c != winner]
        w, rest = vals[(t, winner)], [vals[(t, c)] for c in others]
        ok = w < min(rest)
        held &= ok
        listed = ", ".join(f"{STRATEGY_ABBREVIATIONS[c]} {_g(v)}" for c, v in zip(others, rest))
        parts.append(f"{t}: {STRATEGY_ABBREVIATIONS[winner]} {_g(w)} {'<' if ok else '≥'} min({listed})")
    return held, "; ".join(parts) + f" {unit}", _SIM_KEYS


def _least_power_under_power_com(ctx):
    return _smallest(ctx, "total_power_sq_J2", "power+com", "J²")


def _least_com_under_com(ctx):
    return _smallest(ctx, "final_com_sq_m2", "com", "m²")


def _min_power_below_min_error(ctx):
    keys = [(t, c) for t in TARGETS for c in ("power", "error")]
    vals, why = _values(ctx, "total_power_sq_J2", keys)
    if why:
        return pd.NA, why, keys
    held, parts = True, []
    for t in TARGETS:
        p, e = vals[(t, "power")], vals[(t, "error")]
        held &= p < e
        parts.append(f"{t}: P {_g(p)} {'<' if p < e else '≥'} E {_g(e)}")
    return held, "; ".join(parts) + " J²", keys


def _rising(values) -> tuple[bool, str]:
    """Whether ``values`` (high, middle, low) strictly rise, and the chain text."""
    text, ok = _g(values[0]), True
    for a, b in zip(values[:-1], values[1:]):
        text += f" {'<' if a < b else '≥'} {_g(b)}"
        ok &= a < b
    return ok, text


def _min_error_largest_ap_com_growing_downwards(ctx):
    vals, why = _values(ctx, "com_ap_mm", _SIM_KEYS)
    if why:
        return pd.NA, why, _SIM_KEYS
    held, parts = True, []
    for t in TARGETS:
        others = [c for c in PAPER_STRATEGIES if c != "error"]
        e, rest = abs(vals[(t, "error")]), [abs(vals[(t, c)]) for c in others]
        ok = e > max(rest)
        held &= ok
        listed = ", ".join(f"{STRATEGY_ABBREVIATIONS[c]} {_g(v)}" for c, v in zip(others, rest))
        parts.append(f"{t}: E {_g(e)} {'>' if ok else '≤'} max({listed})")
    rise, chain = _rising([abs(vals[(t, "error")]) for t in TARGETS])
    return held and rise, "|AP| " + "; ".join(parts) + f"; E high→low {chain} mm", _SIM_KEYS


def _comparison_rows(ctx):
    """P+C comparison rows of Table 3's metrics for this configuration (validated)."""
    comp = ctx["comparisons"]
    if not isinstance(comp, pd.DataFrame):
        raise ParameterError(f"comparisons: expected compare_to_reference output (a DataFrame) or None, "
                             f"got {type(comp).__name__}")
    missing = [c for c in ("target", "cost", "metric", "p_adj") if c not in comp.columns]
    if missing:
        raise ParameterError(f"comparisons: expected compare_to_reference output, missing columns {missing}")
    sel = comp[(comp["cost"].astype(str) == "power+com") & comp["metric"].isin(["com_ap_mm", "com_ml_mm"])]
    if ctx["formulation"] is not None and "formulation" in sel.columns:
        sel = sel[sel["formulation"].astype(str) == ctx["formulation"]]
    if sel.duplicated(["target", "metric"]).any():
        raise ParameterError("comparisons: expected one row per target × metric for cost 'power+com' "
                             "(one configuration), got several (filter by formulation first)")
    return {(str(r["target"]), r["metric"]): float(r["p_adj"]) for r in sel.to_dict("records")}


def _power_com_com_matches_experiment(ctx):
    used = [(t, "power+com") for t in TARGETS]
    if ctx["comparisons"] is None:
        return pd.NA, "no comparisons given", used
    p = _comparison_rows(ctx)
    keys = [(t, m) for t in TARGETS for m in ("com_ap_mm", "com_ml_mm")]
    absent = [f"{t}/{m}" for t, m in keys if (t, m) not in p]
    if absent:
        return pd.NA, f"comparisons lack power+com rows for {', '.join(absent)}", used
    nan = [f"{t}/{m}" for t, m in keys if not np.isfinite(p[(t, m)])]
    if nan:
        return pd.NA, f"p_adj is NaN for power+com {', '.join(nan)}", used
    alpha = ctx["alpha"]
    held = all(p[k] >= alpha for k in keys)
    parts = [f"{t}: AP {_g(p[(t, 'com_ap_mm')])}, ML {_g(p[(t, 'com_ml_mm')])}" for t in TARGETS]
    sig = [f"{t}/{m}" for t, m in keys if p[(t, m)] < alpha]
    tail = f"; significant: {', '.join(sig)}" if sig else "; all ns"
    comp = ctx["comparisons"]
    corr = comp["correction"].dropna().astype(str).unique() if "correction" in comp.columns else []
    how = f"{', '.join(corr)}, " if len(corr) else ""
    return held, f"P+C p_adj ({how}alpha {alpha:g}) " + "; ".join(parts) + tail, used


def _p6_tiny_for_error_large_for_power_com(ctx):
    keys = [(t, c) for t in TARGETS for c in ("error", "power+com")]
    vals, why = _values(ctx, "p6_norm", keys)
    if why:
        return pd.NA, why, keys
    held, parts = True, []
    for t in TARGETS:
        e, pc = vals[(t, "error")], vals[(t, "power+com")]
        ok = e <= P6_ERROR_MAX and pc >= P6_RATIO_MIN * e
        held &= ok
        ratio = pc / e if e > 0 else np.inf
        parts.append(f"{t}: E {_g(e)} {'≤' if e <= P6_ERROR_MAX else '>'} {P6_ERROR_MAX:g}, "
                     f"P+C {_g(pc)} ({_g(ratio)}× {'≥' if pc >= P6_RATIO_MIN * e else '<'} {P6_RATIO_MIN:g}×)")
    return held, "‖p6‖ " + "; ".join(parts), keys


def _energy_rises_high_to_low(ctx):
    vals, why = _values(ctx, "total_energy_J", _SIM_KEYS)
    if why:
        return pd.NA, why, _SIM_KEYS
    held, parts = True, []
    for c in PAPER_STRATEGIES:
        ok, chain = _rising([vals[(t, c)] for t in TARGETS])
        held &= ok
        parts.append(f"{STRATEGY_ABBREVIATIONS[c]} {chain}")
    return held, "high→low " + "; ".join(parts) + " J", _SIM_KEYS


def _trajectory_column(traj, key, cols) -> np.ndarray | None:
    if not isinstance(traj, pd.DataFrame):
        raise ParameterError(f"trajectories[{key!r}]: expected a trajectory DataFrame, got {type(traj).__name__}")
    missing = [c for c in cols if c not in traj.columns]
    if missing:
        raise ParameterError(f"trajectories[{key!r}]: expected columns {list(cols)}, missing {missing}")
    a = traj[list(cols)].to_numpy(dtype=float)
    return a if a.size and np.all(np.isfinite(a)) else None


def _speed_peaks(trajs) -> tuple[dict, list]:
    counts, bad = {}, []
    for k in _SIM_KEYS:
        v = _trajectory_column(trajs[k], k, ["hand_speed_m_s"])
        if v is None:
            bad.append(k)
        else:
            counts[k] = count_speed_peaks(v[:, 0])
    return counts, bad


def _speed_single_peaked_min_jerk_straight(ctx):
    trajs, jerks = ctx["trajectories"], [(t, MIN_JERK) for t in TARGETS]
    if trajs is None:
        return pd.NA, "no trajectories given", _SIM_KEYS
    absent = [k for k in (*_SIM_KEYS, *jerks) if k not in trajs]
    if absent:
        return pd.NA, f"missing trajectories for {_keys_text(absent)}", _SIM_KEYS
    counts, bad = _speed_peaks(trajs)
    paths = {k: _trajectory_column(trajs[k], k, ["hand_x_m", "hand_y_m", "hand_z_m"]) for k in jerks}
    bad += [k for k, p in paths.items() if p is None]
    if bad:
        return pd.NA, f"empty or non-finite hand data for {_keys_text(bad)}", _SIM_KEYS
    multi = {k: n for k, n in counts.items() if n != 1}
    speed = ("speed maxima: all 1 (single-peaked)" if not multi else
             "not single-peaked: " + ", ".join(f"{t}/{c} {n} maxima" for (t, c), n in multi.items()))
    held, parts = not multi, []
    for (t, _), p in paths.items():
        dev, length = path_deviation(p)
        ok = length > 0 and dev <= STRAIGHT_REL * length
        held &= ok
        rel = dev / length if length > 0 else np.inf
        parts.append(f"{t} {_g(rel)}")
    path = f"jerk path max deviation / chord: {', '.join(parts)} (straight if ≤ {STRAIGHT_REL:g})"
    return held, f"{speed}; {path}", _SIM_KEYS


#: claim id → the check of what it states (the ids C1…C8 are the outputs' names)
_CHECKS = {"C1": _least_power_under_power_com, "C2": _least_com_under_com, "C3": _min_power_below_min_error,
           "C4": _min_error_largest_ap_com_growing_downwards, "C5": _power_com_com_matches_experiment,
           "C6": _p6_tiny_for_error_large_for_power_com, "C7": _speed_single_peaked_min_jerk_straight,
           "C8": _energy_rises_high_to_low}


def _not_converged_note(ctx, used) -> str:
    bad = [k for k in used if k in ctx["rows"] and not truthy(ctx["rows"][k]["converged"])]
    return f" (not converged: {_keys_text(bad)})" if bad else ""


def _not_unique_note(ctx, used) -> str:
    """Which runs of the evidence are not unique and which of their quantities depend on the start."""
    parts = [f"{t}/{c}: {', '.join(q)}" for t, c in used if (t, c) in ctx["rows"]
             for q in [arbitrary_quantities(ctx["rows"][(t, c)])] if q]
    return f" (not unique, start-dependent: {'; '.join(parts)})" if parts else ""


def _context(sim, comparisons, trajectories, alpha) -> dict:
    if isinstance(alpha, bool) or not (isinstance(alpha, numbers.Real) and 0 < alpha < 1):
        raise ParameterError(f"alpha: expected a number in (0, 1), got {alpha!r}")
    if trajectories is not None and not isinstance(trajectories, Mapping):
        raise ParameterError(f"trajectories: expected a mapping (target, cost) -> DataFrame or None, "
                             f"got {type(trajectories).__name__}")
    rows = _sim_rows(sim)
    forms = sim["formulation"].dropna().astype(str).unique() if "formulation" in sim.columns else []
    return dict(rows=rows, columns=set(sim.columns), comparisons=comparisons, trajectories=trajectories,
                alpha=float(alpha), formulation=str(forms[0]) if len(forms) == 1 else None)


def paper_claims(sim: pd.DataFrame, comparisons, trajectories, /, *, alpha: float = 0.05) -> pd.DataFrame:
    """Check the paper's claims C1…C8 on one simulation configuration.

    Parameters
    ----------
    sim : pandas.DataFrame
        Simulation ``metrics.csv`` rows of ONE configuration: ``target, cost,
        converged`` and the metrics ``total_power_sq_J2, final_com_sq_m2,
        com_ap_mm, com_ml_mm, total_energy_J, p6_norm`` (a missing metric
        column makes the claims that need it NA).
    comparisons : pandas.DataFrame or None
        :func:`reachlab.stats.compare_to_reference` output for ``sim`` (used
        by C5; ``None`` makes C5 NA).  If it holds several formulations, the
        one of ``sim`` is used.
    trajectories : mapping or None
        ``(target, cost) -> trajectory DataFrame`` for the four strategies and
        the reference motion ``'min-jerk'`` (used by C7; ``None`` or missing entries make C7 NA).
    alpha : float
        Significance level for C5 (``p_adj >= alpha`` is "not significant").

    Returns
    -------
    pandas.DataFrame
        One row per claim (``CLAIM_IDS``) with columns ``claim, statement,
        held, evidence``; ``held`` has the nullable ``boolean`` dtype (NA when
        the claim cannot be evaluated; ``evidence`` then says why).

    Raises
    ------
    ParameterError
        ``sim`` is not a one-configuration metrics table, ``comparisons`` or
        a trajectory lacks required columns, or ``alpha`` is out of range.

    Units
    -----
    Evidence quotes J², m², mm, J and the paper's ‖p6‖ units (module docstring).
    """
    ctx = _context(sim, comparisons, trajectories, alpha)
    rows = []
    for cid in CLAIM_IDS:
        held, evidence, used = _CHECKS[cid](ctx)
        rows.append(dict(claim=cid, statement=CLAIM_STATEMENTS[cid], held=held,
                         evidence=evidence + _not_converged_note(ctx, used) + _not_unique_note(ctx, used)))
    out = pd.DataFrame(rows, columns=list(CLAIM_COLUMNS))
    out["held"] = out["held"].astype("boolean")
    out.attrs["alpha"] = float(alpha)
    return out


def claims_summary(df: pd.DataFrame, /) -> str:
    """One line: how many claims held, which failed and which could not be evaluated.

    Parameters
    ----------
    df : pandas.DataFrame
        :func:`paper_claims` output (columns ``claim, held``).

    Returns
    -------
    str
        E.g. ``"5 of 8 claims held; failed: C3, C7; not evaluable: C5"``.

    Units
    -----
    Counts only.
    """
    if not isinstance(df, pd.DataFrame) or any(c not in df.columns for c in ("claim", "held")):
        raise ParameterError("df: expected paper_claims output with columns 'claim', 'held'")
    held = df["held"].astype("boolean")
    text = f"{int(held.fillna(False).sum())} of {len(df)} claims held"
    failed = df.loc[(~held).fillna(False).to_numpy(dtype=bool), "claim"].tolist()
    na = df.loc[held.isna().to_numpy(), "claim"].tolist()
    if failed:
        text += f"; failed: {', '.join(map(str, failed))}"
    if na:
        text += f"; not evaluable: {', '.join(map(str, na))}"
    return text


def held_text(held) -> str:
    """'held', 'NOT held' or 'n/a' (not evaluable) for a claim's ``held`` value."""
    return "n/a" if held is pd.NA or held is None else ("held" if bool(held) else "NOT held")


def claims_matrix(claims: pd.DataFrame) -> pd.DataFrame:
    """One row per claim, one column per variant (``formulation / plane``): held / NOT held / n/a, or
    the verdict over starts (``over_starts``) where the claims were evaluated from several starts."""
    variants = list(dict.fromkeys(zip(claims["formulation"], claims["target_plane"])))
    rows = []
    for claim, g in claims.groupby("claim", sort=False):
        row = {"Claim": claim, "Statement": g["statement"].iloc[0]}
        for f, p in variants:
            sel = g[(g["formulation"] == f) & (g["target_plane"] == p)]
            text = held_text(sel["held"].iloc[0]) if len(sel) else ""
            over = str(sel["over_starts"].iloc[0]) if len(sel) and "over_starts" in sel.columns else ""
            if over and over not in ("n/a", "NOT held", "nan"):
                text = over if "no other starts" in over else over.split(" (")[0]
            row[f"{f} / {p}"] = text
        rows.append(row)
    return pd.DataFrame(rows)
