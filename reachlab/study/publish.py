"""Assembling the study report: comparison results → figures → self-checks → one PDF.

``reachlab report`` re-reads the settings ``reachlab compare`` saved (``reports/compare.json``),
reuses its simulations (never recomputes them: a missing one is an error), recomputes the
statistics against the ingested data and against the paper's published summary, draws Figures
2–6 and builds ``reports/reachlab-report.pdf``.

Units
-----
As in the tables and figures.
"""
from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import pandas as pd

from reachlab import stats
from reachlab.body.anthropometry import ANKLE_HEIGHT_PER_STATURE, SHOULDER_WIDTH_PER_STATURE
from reachlab.body.model import build_body
from reachlab.body.targets import movement_duration_s, target_position
from reachlab.errors import ParameterError
from reachlab.figures import DEFAULT_STYLES, StudyCurves, draw_figure, make_all_figures
from reachlab.ingest import load_trials
from reachlab.ingest.layout import MANIFEST_FILE, TRIALS_FILE
from reachlab.report import ReportInputs, build_report, make_provenance
from reachlab.simulation.runner import read_run_trajectory, succeeded
from reachlab.study.compare import SETTINGS_FILE, experimental_trials, load_settings, recorded_sim_dir, run_comparison
from reachlab.study.selfcheck import self_checks
from reachlab.study.workspace import FIGURES_DIR, SIMULATIONS_DIR, TABLES_DIR
from reachlab.vocabulary import JERK, PAPER_STRATEGIES, TARGETS


def paper_tables(result, settings) -> dict[str, pd.DataFrame]:
    """Tables 3–4 and the ranking of the same simulations against the paper's published summary."""
    ref = stats.load_reference("paper", targets=TARGETS)
    comp = stats.compare_to_reference(result.sim, ref, correction=settings.correction, alpha=settings.alpha)
    return {"table3_paper": stats.table3(result.sim, comp, ref), "table4_paper": stats.table4(result.sim, comp, ref),
            "ranking_paper": stats.ranking_table(comp)}


def _study_curves(result, settings, sim_dir, body, processed):
    sims = {}
    for rec in result.records[succeeded(result.records)].itertuples(index=False):
        sims[(rec.target, rec.cost)] = read_run_trajectory(Path(sim_dir) / rec.trajectory)
    if processed is None:
        experiment = {}
    elif result.experiment and Path(str(settings.reference)).resolve() == Path(processed).resolve():
        experiment = result.experiment  # already read by the comparison
    else:
        experiment = experimental_trials(processed)
    plane = settings.simulation.target_plane
    return StudyCurves(experiment, sims, target_positions={t: target_position(body, t, plane=plane) for t in TARGETS})


def flagged_styles(records: pd.DataFrame):
    """The figure styles with every strategy that did not converge somewhere marked in its legend label."""

    styles = DEFAULT_STYLES.copy()
    ok = records[succeeded(records)]
    bad = ok[(ok["cost"] != JERK) & ~ok["converged"].fillna(False).astype(bool)]
    for cost, g in bad.groupby("cost", sort=False):
        style = styles.style(cost)
        styles.register(cost, replace(style, label=f"{style.label} (not converged: {', '.join(g['target'])})"))
    return styles


def _flags(processed) -> tuple[bool, dict]:
    """(synthetic?, inputs to hash) of an ingest output."""
    if processed is None:
        return False, {}

    trials = load_trials(processed)
    inputs = {p.name: p for p in sorted(Path(processed).glob("*.parquet"))}
    manifest = Path(processed) / MANIFEST_FILE
    if manifest.exists():
        inputs[MANIFEST_FILE] = manifest
    return bool(trials.get("synthetic", pd.Series(dtype=bool)).any()), inputs


def _method_text(o) -> str:
    if o.formulation == "constrained":
        return ("SLSQP on min Σλ₀J s.t. ‖e_f‖ ≤ error tolerance and Table 1 ranges at every sample (KKT residual "
                "reported); min Error by Levenberg-Marquardt on ‖e_f‖²")
    damp = "σI (Eq. 7)" if o.damping == "identity" else "Marquardt diag(JᵀJ)"
    return f"Levenberg-Marquardt on Eq. 2 (projected, active set), damping {damp}"


def _posture_text(spec, settings) -> str:
    if spec == "auto":
        return ("auto: mean measured onset posture of the reference" if str(settings.reference) != "paper"
                else "auto: neutral (no experimental data)")
    return spec


def methods_config(settings, result, processed, body) -> dict:
    """The configuration actually used, grouped for the report's Methods section."""

    ingest_cfg = {}
    manifest = Path(processed) / MANIFEST_FILE if processed is not None else None
    if manifest is not None and manifest.exists():
        ingest_cfg = json.loads(manifest.read_text()).get("config", {}).get("ingest", {})
    o = settings.simulation
    lam = {}
    for rec in result.records.to_dict("records"):
        if isinstance(rec.get("lambda0"), dict) and rec["lambda0"]:
            lam.setdefault(rec["target"], {}).update(rec["lambda0"])
    return {
        "body_model": {"segments": len(body.segments), "dof": body.n_dof, "root": "ankle, fixed (feet flat)",
                       "leg": "one leg in the mid-sagittal plane, thigh and shank mass and inertia doubled",
                       "end_effector": body.end_effector, "gravity_m_s2": body.gravity_m_s2,
                       "dynamics": "Pinocchio RNEA + K q + B qdot (Table 1)"},
        "anthropometrics": {"tables": "de Leva (1996) Table 4", "mass_kg": settings.subject.mass_kg,
                            "height_m": settings.subject.height_m, "sex": settings.subject.sex,
                            "ankle_height_per_stature": ANKLE_HEIGHT_PER_STATURE,
                            "shoulder_width_per_stature": SHOULDER_WIDTH_PER_STATURE},
        "savgol_filter_and_events": {k: ingest_cfg[k] for k in ("window", "order", "speed_threshold",
                                                                 "peak_fraction", "leg", "static_s")
                                     if k in ingest_cfg} or "no ingested data",
        "costs": [*PAPER_STRATEGIES, *settings.costs, JERK],
        "lambda0": {"setting": "rule (1/J of min Error)" if o.lambda0 in ("rule", "auto") else o.lambda0, **lam},
        "optimiser": {"method": _method_text(o), "jacobian": o.jacobian, "formulation": o.formulation,
                      "damping": o.damping, "polynomial_order": o.order, "quadrature_nodes": o.n_nodes,
                      "reporting_grid_s": o.dt_s, "initial_posture": _posture_text(o.initial_posture, settings),
                      "starts": o.starts, "start_noise_rad": o.start_noise_rad, "seed": o.seed},
        "tolerances": {"final_error_m": o.error_tol_m, "parameter": o.xtol, "cost": o.ftol, "kkt": o.kkt_tol,
                       "max_iterations": o.max_iter},
        "targets": {"plane": o.target_plane,
                    **{t: {"position_m": [round(float(v), 4) for v in target_position(body, t, plane=o.target_plane)],
                           "duration_s": movement_duration_s(t)} for t in TARGETS}},
        "statistics": {"reference": str(settings.reference), "correction": settings.correction,
                       "alpha": settings.alpha, "test": "two-sided one-sample t-test per target and metric"},
    }


def build_study_report(reports_dir="reports", /, *, processed_dir=None, out=None, config: dict | None = None,
                       extra_tables: dict | None = None, sim_dir=None) -> Path:
    """Build the PDF of the comparison saved in ``reports_dir`` (see module docstring).

    ``sim_dir``: the simulation folder; default the one ``compare`` recorded in ``compare.json``
    (``--sim-dir``), else ``reports_dir/simulations``.
    """
    reports = Path(reports_dir)
    settings = load_settings(reports / SETTINGS_FILE)
    processed = Path(processed_dir) if processed_dir is not None else (
        Path(settings.reference) if settings.reference != "paper" else None)
    if processed is not None and not (processed / TRIALS_FILE).exists():
        raise ParameterError(f"no processed data in {processed}: expected trials.parquet (run 'reachlab ingest')")
    sim_dir = Path(sim_dir) if sim_dir is not None else (
        recorded_sim_dir(reports / SETTINGS_FILE) or reports / SIMULATIONS_DIR)
    result = run_comparison(settings, out_dir=reports, sim_dir=sim_dir, require_cached=True)
    tables = {k: v for k, v in result.tables.items() if k != "starts"}  # the raw per-start table stays a CSV
    if settings.reference != "paper":
        tables.update(paper_tables(result, settings))
    for name in ("personalised", "personalised_curves"):  # written by 'reachlab compare --personalised'
        csv = reports / TABLES_DIR / f"{name}.csv"
        if csv.exists() and name not in (extra_tables or {}):
            tables[name] = pd.read_csv(csv)
            tables[name].attrs["caption"] = f"{name.replace('_', ' ').capitalize()} (from {csv.name})."
    tables.update(extra_tables or {})
    body = build_body(settings.subject)
    study = _study_curves(result, settings, sim_dir, body, processed)
    synthetic, inputs = _flags(processed)
    cfg = {**methods_config(settings, result, processed, body), **(config or {})}
    prov = make_provenance(cfg, inputs=inputs, synthetic_data=synthetic,
                           reference_is_paper_summary=settings.reference == "paper")
    styles = flagged_styles(result.records)
    make_all_figures(study, reports / FIGURES_DIR, styles=styles)
    figures = {f"figure{k}": (lambda fig, n=f"figure{k}": draw_figure(n, study, fig=fig, styles=styles))
               for k in range(2, 7)}
    trajectories = list(study.simulations.values())
    inputs_ = ReportInputs(prov, tables=tables, study=study, self_checks=self_checks(body, trajectories),
                           figures=figures)
    return build_report(inputs_, Path(out) if out is not None else reports / "reachlab-report.pdf")
