"""The comparison of cost functions with the experiment (``reachlab compare``).

Runs (or reuses) the simulations of the paper's four strategies plus any given cost at all three
targets, tests every simulated metric against the reference (an ingest output directory, or the
paper's published summary), compares curves with the experimental means when trials are
available, and writes Tables 2–4, the ranking, the curve agreement and the diagnostics.

Units
-----
Tables carry the units of their metrics (mm, J, J², m², s).
"""
from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import pandas as pd

from reachlab import stats
from reachlab.body.anthropometry import Subject
from reachlab.body.joints import inside_limits
from reachlab.body.model import build_body
from reachlab.body.targets import target_position
from reachlab.errors import ParameterError
from reachlab.ingest import load_trajectory, load_trials, mean_initial_posture
from reachlab.ingest.layout import REACH, check_processed, reaches
from reachlab.io.atomic import write_text
from reachlab.settings import CompareSettings, SimulationSettings, SubjectSettings
from reachlab.settings.simulate import FORMULATIONS
from reachlab.simulation.costspec import MIN_JERK_MOTION, CostSpec, reference_motions
from reachlab.simulation.runner import (
    RunSpec,
    load_cached,
    metrics_table,
    read_run_trajectory,
    run_specs,
    succeeded,
    with_starts,
)
from reachlab.stats import compare_curves
from reachlab.stats.ground import force_plate_summary
from reachlab.study import reproduction
from reachlab.study.workspace import REPORTS_DIR, SIMULATIONS_DIR, TABLES_DIR
from reachlab.trajectory.curves import available, experiment_summary, simulation_curve
from reachlab.vocabulary import PAPER_METRICS, PAPER_STRATEGIES, REFERENCE_MOTIONS, TARGET_PLANES, TARGETS

#: the paper's mean subject: the declared [simulate] mass_kg, height_m and sex
PAPER_SUBJECT = Subject(**SubjectSettings().to_dict())
#: the curve quantities (reachlab.trajectory.curves.QUANTITIES) tested for agreement with the experiment
AGREEMENT_QUANTITIES = ("hand_dist", "hand_speed", "hand_acc_mag", "hand_jerk_mag", "hand_pos", "com_disp")
TABLE_NAMES = ("claims", "table2", "table3", "table4", "ranking", "lambda0", "robustness", "curves", "diagnostics")
#: the (formulation, target plane) variants under which the paper's claims are always checked
CLAIM_VARIANTS = tuple((f, p) for f in FORMULATIONS for p in TARGET_PLANES)


@dataclass(frozen=True)
class ComparisonSpec:
    """Everything one comparison runs on: the ``[compare]`` settings, the simulated subject, the one
    simulation settings and the (formulation, target plane) variants under which the claims are checked."""

    compare: CompareSettings = field(default_factory=CompareSettings)
    subject: Subject = PAPER_SUBJECT
    simulation: SimulationSettings = field(default_factory=SimulationSettings)
    claim_variants: tuple = CLAIM_VARIANTS

    def __repr__(self) -> str:
        """Only the parts that differ from the defaults, e.g. ``ComparisonSpec(compare=CompareSettings(reference=
        'data/processed'))`` (``eval`` of it, with the names imported, gives the same spec)."""
        default = ComparisonSpec()
        changed = [f"{f.name}={getattr(self, f.name)!r}" for f in dataclasses.fields(self)
                   if getattr(self, f.name) != getattr(default, f.name)]
        return f"ComparisonSpec({', '.join(changed)})"


@dataclass(frozen=True, eq=False)
class ComparisonResult:
    """Everything ``reachlab compare`` computed (``records``: this configuration's start-0 runs)."""

    records: pd.DataFrame
    sim: pd.DataFrame
    reference: pd.DataFrame
    comparisons: pd.DataFrame
    curves: pd.DataFrame | None
    tables: dict
    paths: dict
    experiment: dict = field(default_factory=dict)  # target -> trial tables (onset → contact), if read
    all_records: pd.DataFrame | None = None         # every run: all starts and the claim variants

    def winners(self) -> pd.DataFrame:
        """Per metric: the cost whose simulated values sit closest to the experiment (mean |t|)."""
        c = self.comparisons.assign(abs_t=self.comparisons["t"].abs())
        g = c.groupby(["metric", "cost"], sort=False).agg(mean_abs_t=("abs_t", "mean"),
                                                          n_ns=("marker", lambda m: int((m == "ns").sum())),
                                                          n=("marker", "size")).reset_index()
        best = g.sort_values(["metric", "mean_abs_t"]).groupby("metric", sort=False).head(1)
        return best.reset_index(drop=True)

    def __repr__(self) -> str:
        """Runs, tests, the ranking and where the tables went, in a few lines (no table dumps)."""
        rec, comp = self.records, self.comparisons
        costs = list(dict.fromkeys(rec["cost"])) if "cost" in rec else []
        n_ok = int(rec["converged"].fillna(False).astype(bool).sum()) if "converged" in rec else 0
        ref = self.reference
        where = str(ref["source"].iloc[0]) if "source" in ref and len(ref) else "?"
        n_ref = int(ref["n"].max()) if "n" in ref and len(ref) else 0
        n_ns = int((comp["marker"] == "ns").sum()) if "marker" in comp else 0
        lines = [f"ComparisonResult: {len(rec)} simulations ({', '.join(map(str, costs))}) at "
                 f"{rec['target'].nunique() if 'target' in rec else 0} targets, {n_ok} converged",
                 f"  reference: {where} (n = {n_ref}); {len(comp)} t-tests, {n_ns} not significant (ns)"]
        rank = self.tables.get("ranking")
        if rank is not None and {"rank", "cost"} <= set(rank.columns):
            ns = rank["ns_display"] if "ns_display" in rank else [""] * len(rank)
            lines.append("  ranking: " + ", ".join(f"{r}. {c}" + (f" ({n} ns)" if n else "")
                                                  for r, c, n in zip(rank["rank"], rank["cost"], ns)))
        claims = self.tables.get("claims")
        if claims is not None and {"held", "this_configuration"} <= set(claims.columns):
            own = claims[claims["this_configuration"].astype(bool)]
            lines.append(f"  paper's claims held (this configuration): {int(own['held'].astype(bool).sum())} of "
                         f"{len(own)}")
        csv = [p["csv"] for p in self.paths.values() if isinstance(p, dict) and "csv" in p]
        folder = f" in {Path(csv[0]).parent}" if csv else ""
        lines.append(f"  tables{folder}: {', '.join(self.tables)}")
        return "\n".join(lines)

    def _repr_html_(self) -> str:
        """The summary (as :meth:`__repr__`) and the ranking table (Jupyter)."""
        lines = [s.strip().replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
                 for s in repr(self).splitlines()]
        rank = self.tables.get("ranking")
        table = rank.to_html(index=False, float_format=lambda v: f"{v:.3g}") if rank is not None else ""
        return f"<p><b>{lines[0]}</b><br>{'<br>'.join(lines[1:])}</p><h4>Ranking</h4>{table}"


def strategies(extra=()) -> tuple:
    """The paper's four strategies followed by the extra costs (duplicates dropped)."""
    out = list(PAPER_STRATEGIES)
    for c in extra:
        if c not in out:
            out.append(c)
    return tuple(out)


def initial_postures(spec: str, targets, *, reference=None, subject=None) -> dict:
    """Per-target start posture (rad tuple, or None = neutral) for ``initial_posture = spec``.

    ``zero``: neutral; a directory: the mean onset posture of that ingest output's trials (clipped to
    the Table 1 ranges);
    ``auto``: the mean onset posture of ``reference`` when it is an ingest output (as the paper:
    "the mean values from neutral standing posture derived from experimental data"), else
    neutral.  ``subject`` restricts the mean to one subject's trials (personalised runs).
    """
    if spec == "auto":
        spec = str(reference) if reference is not None and str(reference) != "paper" else "zero"
    if spec == "zero":
        return dict.fromkeys(targets)

    means = {t: mean_initial_posture(Path(spec), target=t, subject=subject) for t in targets}
    return {t: tuple(float(v) for v in inside_limits(q)) for t, q in means.items()}


def start_posture_line(spec: str, *, reference=None) -> str:
    """The start posture ``initial_posture = spec`` gives (with :func:`initial_postures`' ``reference``), in words:
    ``start posture: the mean measured onset posture of data/processed (initial_posture = 'auto')``."""
    used = spec
    if spec == "auto":
        used = str(reference) if reference is not None and str(reference) != "paper" else "zero"
    what = "neutral standing (all joint angles 0)" if used == "zero" else \
        f"the mean measured onset posture of {used} (per target, inside Table 1's ranges)"
    return f"start posture: {what} (initial_posture = {spec!r})"


def _specs(spec: ComparisonSpec, sim: SimulationSettings, costs, q0, motions) -> list[RunSpec]:
    s = spec.subject
    strategies = [*(CostSpec.parse(c, lambda0=sim.lambda0) for c in costs), *motions]   # each cost parsed once
    return [RunSpec(s.mass_kg, s.height_m, s.sex, t, c, sim, q0[t]) for t in TARGETS for c in strategies]


def _postures(spec: ComparisonSpec) -> dict:
    return initial_postures(spec.simulation.initial_posture, TARGETS, reference=spec.compare.reference)


def comparison_specs(spec: ComparisonSpec, *, postures=None) -> list[RunSpec]:
    """Start-0 run specs: every target × (paper strategies + extra costs), plus the reference motions
    (``[compare] reference_motions``, min jerk by default: for the figures).

    ``postures``: the per-target start postures, if already read (see :func:`initial_postures`).
    """
    q0 = _postures(spec) if postures is None else postures
    return _specs(spec, spec.simulation, strategies(spec.compare.costs), q0,
                  reference_motions(spec.compare.reference_motions, where="[compare] reference_motions"))


def claim_specs(spec: ComparisonSpec, *, postures=None) -> dict[tuple, list[RunSpec]]:
    """Per claim variant (formulation, target plane): the paper's strategies + min jerk (claim C7) at start 0."""
    q0 = _postures(spec) if postures is None else postures
    out = {}
    for formulation, plane in spec.claim_variants:
        sim = dataclasses.replace(spec.simulation, formulation=formulation, target_plane=plane)
        out[(formulation, plane)] = _specs(spec, sim, PAPER_STRATEGIES, q0, (MIN_JERK_MOTION,))
    return out


def robustness_specs(spec: ComparisonSpec, *, postures=None) -> dict[tuple, list[RunSpec]]:
    """Per ``("starts", formulation, noise level)``: the paper's strategies + min jerk from every start.

    With ``[simulate] starts`` > 1, both formulations at this configuration's target plane, at each
    ``[compare] robustness_noise_rad`` level; nothing with one start.  Start 0 does not depend on the
    level, so its runs are shared (the cache key says so).
    """
    if spec.simulation.starts <= 1:
        return {}
    q0 = _postures(spec) if postures is None else postures
    out = {}
    for formulation in FORMULATIONS:
        for level in spec.compare.robustness_noise_rad:
            sim = dataclasses.replace(spec.simulation, formulation=formulation, start_noise_rad=level)
            out[("starts", formulation, level)] = with_starts(_specs(spec, sim, PAPER_STRATEGIES, q0, (MIN_JERK_MOTION,)))
    return out


def experimental_trials_by_subject(processed_dir) -> dict[tuple, list[pd.DataFrame]]:
    """Per (subject, target), every ok trial's trajectory table cut from onset to contact."""
    trials = load_trials(processed_dir)
    out: dict[tuple, list] = {}
    for row in trials[reaches(trials)].itertuples(index=False):
        df = load_trajectory(processed_dir, row.trial_id)
        cut = df.iloc[int(row.onset_idx): int(row.contact_idx) + 1].reset_index(drop=True)
        cut.attrs["subject"] = str(row.subject)  # figures average within subject first
        out.setdefault((str(row.subject), row.target), []).append(cut)
    return out


def experimental_trials(processed_dir) -> dict[str, list[pd.DataFrame]]:
    """Per target, every ok trial's trajectory table cut from onset to contact."""
    out: dict[str, list] = {t: [] for t in TARGETS}
    for (_, target), dfs in experimental_trials_by_subject(processed_dir).items():
        out[target].extend(dfs)
    return out


def curve_agreement_table(records, sim_dir, experiment, body, *, n_points: int = 101,
                          plane: str = "protocol") -> pd.DataFrame:
    """RMSE, NRMSE and r of every simulated curve against the experimental mean curve."""
    rows = []
    for target, trials in experiment.items():
        if not trials:
            continue
        tpos = target_position(body, target, plane=plane)
        exp = {n: experiment_summary(trials, n, n_points=n_points, target_position=tpos) for n in AGREEMENT_QUANTITIES}
        exp_curves = {n: (s.pct, s.mean) for n, s in exp.items()}
        for rec in records[(records["target"] == target) & succeeded(records)].itertuples():
            df = read_run_trajectory(Path(sim_dir) / rec.trajectory)
            names = [n for n in AGREEMENT_QUANTITIES if available(df, n, target_position=tpos)]
            sim_curves = {n: simulation_curve(df, n, target_position=tpos) for n in names}
            got = compare_curves(sim_curves, {n: exp_curves[n] for n in names}, n_points=n_points)
            rows.append(got.assign(target=target, cost=rec.cost))
    if not rows:
        return pd.DataFrame(columns=["target", "cost", "curve", "rmse", "nrmse", "r"])
    return pd.concat(rows, ignore_index=True)[["target", "cost", "curve", "rmse", "nrmse", "r"]]


def _is_dir_reference(reference) -> bool:
    return str(reference) != "paper"


def build_tables(sim, records, comparisons, reference, curves, alpha) -> dict[str, pd.DataFrame]:
    """Tables 2–4, ranking, curve agreement and diagnostics as DataFrames."""
    diag_in = sim.merge(records[["target", "cost", "formulation", "message"]], on=["target", "cost", "formulation"],
                        how="left")
    tables = {
        "table2": stats.table2(sim, with_paper=True),
        "table3": stats.table3(comparisons, reference),
        "table4": stats.table4(comparisons, reference),
        "ranking": stats.ranking_table(comparisons, curves=curves if curves is not None and len(curves) else None),
        "diagnostics": stats.diagnostics_table(diag_in, alpha=alpha),
    }
    if curves is not None and len(curves):
        tables["curves"] = curves
    return tables


SETTINGS_FILE = "compare.json"


def save_spec(spec: ComparisonSpec, path, *, sim_dir=None) -> Path:
    """Write what a comparison ran on (``reachlab report`` re-reads it): the ``[compare]`` settings at the
    top level beside ``subject``, ``simulation``, ``claim_variants`` and ``sim_dir``."""
    d = {**spec.compare.to_dict(), "reference": str(spec.compare.reference), "subject": dataclasses.asdict(spec.subject),
         "simulation": spec.simulation.to_dict(), "claim_variants": [list(v) for v in spec.claim_variants],
         "sim_dir": None if sim_dir is None else str(sim_dir)}
    return write_text(path, json.dumps(d, indent=1, sort_keys=True, default=str))


def load_spec(path) -> ComparisonSpec:
    """Read :func:`save_spec` output back."""
    path = Path(path)
    if not path.is_file():
        raise ParameterError(f"no comparison found: expected {path} (run 'reachlab compare' first)")
    try:
        d = json.loads(path.read_text())
        variants = tuple(tuple(v) for v in d.pop("claim_variants", CLAIM_VARIANTS))
        parts = {"subject": Subject(**d.pop("subject")), "simulation": SimulationSettings.from_dict(d.pop("simulation"))}
        d.pop("sim_dir", None)
        return ComparisonSpec(CompareSettings.from_dict(d), claim_variants=variants, **parts)
    except (ValueError, TypeError, KeyError, AttributeError) as exc:
        raise ParameterError(f"{path}: not a reachlab comparison file ({exc})") from None


def recorded_sim_dir(path) -> Path | None:
    """The simulation folder a saved comparison used (None if it used the default)."""
    try:
        value = json.loads(Path(path).read_text()).get("sim_dir")
    except (OSError, ValueError, AttributeError):
        return None
    return Path(value) if value else None


def _run_all(spec, sim_dir, jobs, progress, require_cached):
    """Run (or reuse) this configuration's starts, the claim variants and the robustness runs.

    Returns (records of every run, this configuration's specs — the first records —, and
    ``variant -> record indices``: ``(formulation, plane)`` for the claim variants,
    ``("starts", formulation, level)`` for the robustness runs).  The start postures are read once.
    """
    postures = _postures(spec)
    own = with_starts(comparison_specs(spec, postures=postures))
    specs, where = list(own), {}
    keys = {s.key(): i for i, s in enumerate(specs)}
    for variant, vspecs in {**claim_specs(spec, postures=postures), **robustness_specs(spec, postures=postures)}.items():
        for spec in vspecs:
            key = spec.key()
            if key not in keys:
                keys[key] = len(specs)
                specs.append(spec)
            where.setdefault(variant, []).append(keys[key])
    if require_cached:
        missing = [s.stem() for s in specs if load_cached(s, sim_dir, strict=True) is None]
        if missing:
            raise ParameterError(f"no simulations for {len(missing)} of {len(specs)} runs in {sim_dir} "
                                 f"(e.g. {missing[0]}): run 'reachlab compare' first")
    records = run_specs(specs, sim_dir, jobs=jobs, progress=progress)
    if "error" not in records:
        records["error"] = ""
    return records, own, where


def left_out_trials(trials: pd.DataFrame, /) -> pd.DataFrame:
    """The ok trials of a reference folder that the paper's tables leave out: other tasks than the three targets
    (``stoop``, ``lift`` …) and trials without a reach (quiet standing, gait …), with the reason."""
    ok = trials[trials["ok"].astype(bool)]
    other = ~ok["target"].isin(TARGETS)
    still = ok["movement"].astype(str) != REACH if "movement" in ok else pd.Series(False, index=ok.index)
    out = ok.loc[other | still, ["trial_id", "target", "movement"]].copy()
    out["reason"] = np.where(other[other | still], "a task other than high, middle, low", "no reach (movement none)")
    out.attrs["caption"] = "Ingested trials left out of Tables 2-4 (their angles, torques and plate checks are kept)"
    return out.reset_index(drop=True)


def run_comparison(spec: ComparisonSpec = ComparisonSpec(), /, *, out_dir=REPORTS_DIR, sim_dir=None,
                   jobs: int = 1, progress=None, require_cached: bool = False) -> ComparisonResult:
    """Simulate, test, tabulate; tables go to ``out_dir/tables`` (CSV, Markdown, LaTeX).

    Runs this configuration from ``spec.simulation.starts`` starts and the paper's
    strategies under every claim variant (formulation × target plane), then writes Tables 2–4,
    the ranking, the paper's claims, λ₀, the spread over starts, curve agreement and
    diagnostics.  ``require_cached``: use only simulations already on disk (error if one is
    missing).
    """
    out_dir = Path(out_dir)
    sim_dir = Path(sim_dir) if sim_dir is not None else out_dir / SIMULATIONS_DIR
    if spec.compare.reference != "paper" and Path(spec.compare.reference).is_dir():
        check_processed(spec.compare.reference)   # inputs first: nothing is simulated for a broken folder
    reference = stats.load_reference(spec.compare.reference, targets=TARGETS, metrics=tuple(spec.compare.metrics))
    all_records, own_specs, variants = _run_all(spec, sim_dir, jobs, progress, require_cached)
    own_all = all_records.iloc[:len(own_specs)].reset_index(drop=True)
    bad = own_all[~succeeded(own_all)]
    if len(bad) == len(own_all):
        raise ParameterError("compare: every simulation failed: " + "; ".join(bad["error"].unique()))
    records = own_all[own_all["start"].fillna(0).astype(int) == 0].reset_index(drop=True)
    ok = records[succeeded(records) & ~records["cost"].isin(REFERENCE_MOTIONS)]
    sim = metrics_table(ok, extra=spec.compare.metrics)
    comparisons = stats.compare_to_reference(sim, reference, metrics=tuple(spec.compare.metrics),
                                             correction=spec.compare.correction, alpha=spec.compare.alpha,
                                             equivalence_margins=spec.compare.equivalence_margins)
    body = build_body(spec.subject)
    curves, experiment = None, {}
    if _is_dir_reference(spec.compare.reference):
        experiment = experimental_trials(spec.compare.reference)
        curves = curve_agreement_table(records, sim_dir, experiment, body, plane=spec.simulation.target_plane)
    tables = build_tables(sim, records, comparisons, reference, curves, spec.compare.alpha)
    tables.update(reproduction.reproduction_tables(spec, all_records, variants, own_specs, own_all, reference,
                                                   sim_dir, body))
    if _is_dir_reference(spec.compare.reference):  # only when some trial had force plates (ingest.force_plates)
        plates = force_plate_summary(load_trials(spec.compare.reference))
        if len(plates):
            tables["force_plates"] = plates
        left = left_out_trials(load_trials(spec.compare.reference))
        if len(left):
            tables["left_out"] = left
    synthetic = stats.tables.synthetic_reference(spec.compare.reference)  # from the trials table: files say so
    paths = {name: stats.write_table(df, out_dir / TABLES_DIR, name, caption=df.attrs.get("caption"),
                                     synthetic=synthetic)
             for name, df in tables.items()}
    save_spec(spec, out_dir / SETTINGS_FILE, sim_dir=sim_dir if sim_dir != out_dir / SIMULATIONS_DIR else None)
    return ComparisonResult(records, sim, reference, comparisons, curves, tables, paths, experiment, all_records)
