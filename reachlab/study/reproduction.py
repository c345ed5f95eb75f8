"""What reproduces: the paper's claims per variant, λ₀ in the open, and the spread over starts.

Three tables that ``reachlab compare`` writes beside Tables 2–4 (and the report prints):

- ``claims`` — the paper's checkable claims C1–C8 (:mod:`reachlab.stats.claims`) under every
  claim variant (formulation × target plane), each marked ``this_configuration`` when it is the
  comparison's own;
- ``lambda0`` — per term and target: the λ₀ used, the paper's rule λ₀ = 1/J(min Error) and
  λ₀·J at the min Error solution (1 = the rule; the paper's presets are far from it);
- ``robustness`` — per target × cost × quantity: the spread over the configuration's starts
  (:mod:`reachlab.stats.robustness`), when there is more than one start; ``starts`` has the raw
  one-row-per-start table.

Units
-----
λ₀ in SI (W⁻²·s⁻¹ for power, m⁻² for COM); J in the term's SI unit; spreads in each metric's unit.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from reachlab import stats
from reachlab.body.targets import movement_duration_s, target_position
from reachlab.simulation.controller import PolynomialController
from reachlab.simulation.problem import unweighted_terms
from reachlab.simulation.runner import metrics_table, read_run_trajectory, starts_table, succeeded
from reachlab.stats.claims import paper_claims
from reachlab.stats.over_starts import over_starts, share_column
from reachlab.stats.robustness import spread_summary, start_spread, weighted_cost_spread
from reachlab.vocabulary import REFERENCE_MOTIONS, TABLE_METRICS, TARGETS

#: trajectory columns the claims need (C7: hand speed profile and path)
CLAIM_COLUMNS = ["time_s", "hand_speed_m_s", "hand_x_m", "hand_y_m", "hand_z_m"]


def _terms_by_name(costs) -> dict:
    out = {}
    for cost in costs:
        if not cost.closed_form:
            for term in cost.objects():
                out.setdefault(term.name, term)
    return out


def lambda0_table(specs, records: pd.DataFrame, body) -> pd.DataFrame:
    """λ₀ used, the rule 1/J(min Error) and λ₀·J(min Error), per term and target (start-0 runs)."""
    recs = records[succeeded(records) & (records["start"].fillna(0).astype(int) == 0)]
    by_key = {r["key"]: r for r in recs.to_dict("records")}
    terms = _terms_by_name(s.cost for s in specs)
    rows = []
    for target in TARGETS:
        err = next((s for s in specs if s.target == target and s.cost.text == "error" and s.start == 0
                    and s.key() in by_key), None)
        if err is None or not terms:
            continue
        q0 = np.zeros(body.n_dof) if err.initial_posture is None else np.asarray(err.initial_posture)
        duration = movement_duration_s(target)
        ctrl = PolynomialController(duration, q0, err.settings.order)
        pos = target_position(body, target, plane=err.settings.target_plane)
        j0 = unweighted_terms(body, ctrl, pos, list(terms.values()), np.asarray(by_key[err.key()]["x"], dtype=float),
                              dt_s=err.settings.dt_s)
        for name in terms:
            used = sorted({float(r["lambda0"][name]) for r in recs.to_dict("records")
                           if r["target"] == target and isinstance(r.get("lambda0"), dict)
                           and name in r["lambda0"]})
            lam = used[0] if len(used) == 1 else np.nan
            rule = 1.0 / j0[name] if j0[name] > 0 else np.inf
            rows.append({"term": name, "target": target, "lambda0_used": lam,
                         "lambda0_used_all": ";".join(f"{v:.6g}" for v in used),
                         "lambda0_rule": rule, "J_min_error": j0[name], "lambda0_J_min_error": lam * j0[name]})
    out = pd.DataFrame(rows, columns=["term", "target", "lambda0_used", "lambda0_used_all", "lambda0_rule",
                                      "J_min_error", "lambda0_J_min_error"])
    out.attrs["caption"] = ("λ₀ in the open: the λ₀ used per term and target, the paper's rule λ₀ = 1/J at the min "
                            "Error solution, and λ₀·J there (1 under the rule; = λ₀ used / rule). SI units: power W⁻²·s⁻¹, COM m⁻².")
    return out


def _trajectories(records: pd.DataFrame, sim_dir) -> dict:
    out = {}
    for rec in records[succeeded(records)].itertuples(index=False):
        path = Path(sim_dir) / str(rec.trajectory)
        if rec.trajectory and path.is_file():
            out[(rec.target, rec.cost)] = read_run_trajectory(path, columns=CLAIM_COLUMNS)
    return out


PATH_DEPENDENT = ("the paper formulation's cost C = e_fᵀe_f·[1 + Σλ₀J] is zero on the whole set e_f = 0, so "
                  "its answer is where the descent path first meets the 2 mm ball — a property of λ₀, the start "
                  "and the damping σ₀ as much as of the cost terms")
C5_WHY = ("a test against the reference in use (the paper's summary or data): with the paper's COM presets λ₀ is "
          "10–150× the paper's own rule 1/J(min Error) (tables/lambda0), so min Power+COM cancels most of the "
          "COM shift, while the experiment moved 59–87 mm forward")
#: why a claim can fail, per formulation (what could be established, not a guess about the data)
WHY_NOT = {
    ("C1", "constrained"): "cannot hold by construction: at a constrained optimum min Power has the least power² "
                           "any reach within 2 mm can have, and min Power+COM also pays for COM",
    ("C1", "paper"): PATH_DEPENDENT,
    ("C2", "constrained"): "min COM reaches final COM² ≈ 0; a failure means a run stopped early (see stop_reason)",
    ("C2", "paper"): PATH_DEPENDENT,
    ("C3", "constrained"): "holds at a global optimum (min Error's reach is feasible for min Power); a failure is "
                           "a local optimum or an early stop",
    ("C3", "paper"): PATH_DEPENDENT,
    ("C4", "constrained"): "min Error is min ‖e_f‖² in both formulations: its COM displacement is set by the "
                           "descent path, not by a physiological cost",
    ("C4", "paper"): PATH_DEPENDENT,
    ("C5", "constrained"): C5_WHY,
    ("C5", "paper"): C5_WHY,
    ("C6", "constrained"): "a final-value-only cost (COM) does not use p₆ at all; see the evidence",
    ("C6", "paper"): "a final-value-only cost (COM) does not use p₆ at all; see the evidence",
    ("C7", "constrained"): "a constrained optimum may use p₆ to reshape the speed profile",
    ("C7", "paper"): "see the evidence: the number of speed peaks per run",
    ("C8", "constrained"): "the energy of a constrained optimum need not be monotone in target height when the "
                           "λ₀ presets differ by target",
    ("C8", "paper"): PATH_DEPENDENT,
}


NOT_WITHIN = ("Where a quantity is not within its target, the start changed the answer: in the paper formulation "
              "because its result is where the descent path first meets the 2 mm ball (its cost is zero on the "
              "whole set e_f = 0, so no unique minimiser exists); in the constrained formulation because the "
              "perturbed start led to another local optimum, or because the optimum is not unique (unique false "
              "in metrics: min Error and min COM with tie_break 'none').")


def _why(claim: str, formulation: str, held) -> str:
    if held is pd.NA or held is None:
        return "not evaluable (see evidence)"
    return "" if bool(held) else WHY_NOT.get((claim, formulation), "")


def _variant_claims(spec, recs: pd.DataFrame, reference, sim_dir) -> pd.DataFrame:
    """The claims C1–C8 on one variant's start-0 records (min jerk included)."""
    ok = recs[succeeded(recs) & ~recs["cost"].isin(REFERENCE_MOTIONS)]
    sim = metrics_table(ok, extra=spec.compare.metrics)
    metrics = tuple(m for m in ("com_ap_mm", "com_ml_mm") if m in set(reference["metric"]))
    comp = (stats.compare_to_reference(sim, reference, metrics=metrics, correction=spec.compare.correction,
                                       alpha=spec.compare.alpha) if metrics and len(sim) else None)
    return paper_claims(sim, comp, _trajectories(recs, sim_dir), alpha=spec.compare.alpha)


def claims_per_start(spec, recs: pd.DataFrame, reference, sim_dir) -> dict[str, tuple[int, int]]:
    """``claim -> (starts held, starts evaluable)`` over every start of one robustness run set.

    Each start k is evaluated as its own configuration (its runs, with the start-0 min jerk path,
    which has no optimiser); a claim not evaluable at a start (NA) is left out of the count.
    """
    starts = recs["start"].fillna(0).astype(int)
    jerk = recs[recs["cost"].isin(REFERENCE_MOTIONS) & (starts == 0)]
    counts: dict[str, list[int]] = {}
    for k in sorted(set(starts)):
        one = pd.concat([recs[(starts == k) & ~recs["cost"].isin(REFERENCE_MOTIONS)], jerk]).assign(start=0)
        got = _variant_claims(spec, one, reference, sim_dir)
        for claim, held in zip(got["claim"], got["held"]):
            c = counts.setdefault(claim, [0, 0])
            if not pd.isna(held):
                c[0] += bool(held)
                c[1] += 1
    return {claim: (k, n) for claim, (k, n) in counts.items()}


def claims_table(spec, all_records: pd.DataFrame, variants: dict, reference, sim_dir) -> pd.DataFrame:
    """The paper's claims C1–C8 under every variant ``(formulation, target_plane) -> record indices``.

    With robustness runs (``("starts", formulation, level) -> record indices``), each claim of the
    variants at this configuration's target plane also gets its share of starts held per level
    (``held_share_<level>_rad``), ``held_start0`` (start 0 alone) and ``held`` = held at every start
    run, with the verdict in words in ``over_starts`` (:func:`reachlab.stats.claims.over_starts`).
    """
    own = (spec.simulation.formulation, spec.simulation.target_plane)
    levels = tuple(spec.compare.robustness_noise_rad)
    per_start = {(key[1], key[2]): claims_per_start(spec, all_records.iloc[idx].reset_index(drop=True), reference,
                                                    sim_dir)
                 for key, idx in variants.items() if key[0] == "starts"}
    parts = []
    for (formulation, plane), idx in ((k, v) for k, v in variants.items() if k[0] != "starts"):
        got = _variant_claims(spec, all_records.iloc[idx].reset_index(drop=True), reference, sim_dir)
        got["held_start0"] = got["held"]
        ran = {lv: per_start[(formulation, lv)] for lv in levels
               if plane == own[1] and (formulation, lv) in per_start}
        verdicts = [over_starts(h, {lv: ran[lv][c] for lv in ran if c in ran[lv]})
                    for c, h in zip(got["claim"], got["held_start0"])]
        got["held"] = pd.array([v[0] for v in verdicts], dtype="boolean")
        got["over_starts"] = [v[1] for v in verdicts]
        for lv in levels:
            got[share_column(lv)] = [ran[lv][c][0] / ran[lv][c][1] if lv in ran and ran[lv].get(c, (0, 0))[1]
                                     else np.nan for c in got["claim"]]
        got["why_not"] = [_why(c, formulation, h) for c, h in zip(got["claim"], got["held"])]
        parts.append(got.assign(formulation=formulation, target_plane=plane,
                                this_configuration=(formulation, plane) == own))
    out = pd.concat(parts, ignore_index=True)
    out = out[["formulation", "target_plane", "this_configuration", "claim", "statement", "held", "over_starts",
               "held_start0", *[share_column(lv) for lv in levels], "evidence", "why_not"]]
    runs = (f"; held = at every start of the robustness runs ({spec.simulation.starts} starts at "
            f"{', '.join(f'{lv:g}' for lv in levels)} rad, {own[1]} plane), else the share"
            if per_start else "; evaluated at start 0 only (one start)")
    out.attrs["caption"] = ("Reproduction of the paper: its checkable claims C1–C8 under both formulations and both "
                            f"target planes (α = {spec.compare.alpha:g}, correction: {spec.compare.correction})"
                            + runs + ".")
    out.attrs["text_columns"] = ["formulation", "target_plane", "claim", "over_starts", "evidence"]
    return out


def _spread(starts: pd.DataFrame, formulation: str) -> pd.DataFrame:
    spread = start_spread(starts, metrics=TABLE_METRICS)
    if formulation == "constrained":
        w = weighted_cost_spread(starts).rename(columns={"rel_spread": "rel_dev"}).assign(metric="weighted_cost")
        spread = pd.concat([spread, w], ignore_index=True)
    return spread


def robustness_tables(spec, own_all: pd.DataFrame, all_records: pd.DataFrame | None = None,
                      variants: dict | None = None) -> dict[str, pd.DataFrame]:
    """``starts`` (one row per start) and ``robustness`` (spread over starts), if starts > 1.

    With robustness runs (``("starts", formulation, level)`` in ``variants``) the spread covers both
    formulations at every level (column ``start_noise_rad``); else this configuration's starts.
    """
    if spec.simulation.starts <= 1:
        return {}
    sim = spec.simulation
    sets = [((k[1], k[2]), all_records.iloc[idx]) for k, idx in (variants or {}).items() if k[0] == "starts"]
    if not sets:
        sets = [((sim.formulation, sim.start_noise_rad), own_all)]
    spreads, own_starts = [], None
    for (formulation, level), recs in sets:
        runs = recs[succeeded(recs) & ~recs["cost"].isin(REFERENCE_MOTIONS)]
        starts = starts_table(runs, extra=spec.compare.metrics)
        spreads.append(_spread(starts, formulation).assign(start_noise_rad=level))
        if own_starts is None and formulation == sim.formulation and level == sim.start_noise_rad:
            own_starts = starts
    if own_starts is None:
        runs = own_all[succeeded(own_all) & ~own_all["cost"].isin(REFERENCE_MOTIONS)]
        own_starts = starts_table(runs, extra=spec.compare.metrics)
    spread = pd.concat(spreads, ignore_index=True)
    levels = ", ".join(f"{lv:g}" for lv in dict.fromkeys(lv for (_, lv), _ in sets))
    spread.attrs["caption"] = (f"Robustness: spread of each Table 2–4 quantity over {sim.starts} starts (start 0 = "
                               f"the paper's; others + N(0, σ²) with σ = {levels} rad, seed {sim.seed}), per "
                               "formulation and σ. within: deviation from start 0 ≤ 2 % (or ≤ 2 mm for mm "
                               f"quantities); constrained weighted cost: spread ≤ 1 %. Measured: {spread_summary(spread)}."
                               + ("" if spread["within"].astype(bool).all() else " " + NOT_WITHIN))
    spread.attrs["text_columns"] = ["formulation", "start_noise_rad", "target", "cost", "metric", "value_start0", "min",
                                    "max", "rel_dev", "within"]
    own_starts.attrs["caption"] = (f"Every start of every run of this configuration ({sim.formulation} formulation, "
                                   f"σ = {sim.start_noise_rad:g} rad; start 0 = the paper's start).")
    return {"starts": own_starts, "robustness": spread}


def reproduction_tables(spec, all_records, variants, own_specs, own_all, reference, sim_dir,
                        body) -> dict[str, pd.DataFrame]:
    """The claims, λ₀ and robustness tables of a comparison (see the module docstring)."""
    tables = {"claims": claims_table(spec, all_records, variants, reference, sim_dir),
              "lambda0": lambda0_table(own_specs, own_all, body)}
    tables.update(robustness_tables(spec, own_all, all_records, variants))
    return tables
