"""Paper-style result tables (Tables 2–4, ranking, diagnostics) and their writer.

Builders return DataFrames whose numeric columns stay plain numbers (so a
written CSV can be read back and compared); Tables 3 and 4 add
``<target>_display`` text columns formatted like the paper ("49.1 (ns)",
"172.3*", "58.7±17.9").  ``df.attrs['text_columns']`` (column -> header)
selects what the Markdown/LaTeX versions show and ``df.attrs['caption']``
their caption; the CSV always holds every column.

A table of synthetic data (``write_table(..., synthetic=True)``, or
``df.attrs['synthetic']``) states it in every file: the CSV's first line is the
comment ``# SYNTHETIC DATA: ...`` (read it back with :func:`read_table_csv`, or
``pandas.read_csv(path, comment="#")``: text cells holding ``#`` are quoted so
that stays lossless), the Markdown starts with an italic line and the LaTeX
caption with the same sentence.  Whether data are synthetic comes from the
data: :func:`synthetic_reference` reads the ingested trials table's
``synthetic`` column.

Units
-----
As the metric names say: ``*_mm`` mm, ``*_J`` J, ``*_J2`` J², ``*_m2`` m²,
``cpu_s`` s; p values, t and counts dimensionless.
"""
from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np
import pandas as pd

from reachlab.errors import ParameterError
from reachlab.io.atomic import atomic_path, write_text
from reachlab.io.processed import TRIALS_FILE, load_trials
from reachlab.stats.arbitrary import LEGEND as NOT_UNIQUE_LEGEND
from reachlab.stats.arbitrary import NOT_UNIQUE, arbitrary_quantities
from reachlab.stats.paper_check import describe_check_row, paper_marker_check
from reachlab.stats.reference import load_paper_simulations, load_reference, ordered
from reachlab.stats.sim_vs_reference import rank_strategies
from reachlab.stats.textfmt import DEFAULT_FLOAT_FORMAT, SYNTHETIC_NOTE, float_formatter, to_latex, to_markdown
from reachlab.vocabulary import MEASURE_LABELS, PAPER_STRATEGIES, STRATEGY_LABELS, TARGETS

TABLE2_COLUMNS = ("total_power_sq_J2", "final_com_sq_m2", "cpu_s", "iterations", "final_error_mm", "converged")
NOT_CONVERGED = "\u2020"  # dagger appended to displays of simulations that did not converge


def write_table(df: pd.DataFrame, out_dir, name: str, /, *, caption: str | None = None,
                float_format=DEFAULT_FLOAT_FORMAT, text_columns=None, synthetic: bool | None = None) -> dict[str, Path]:
    """Write ``<name>.csv``, ``<name>.md`` and ``<name>.tex`` atomically.

    Parameters
    ----------
    df : pandas.DataFrame
        Table; the CSV holds all columns at full precision.
    out_dir : path
        Output directory (created if needed).
    name : str
        Base file name (no directory part).
    caption : str, optional
        Caption of the Markdown/LaTeX versions (default ``df.attrs['caption']``).
    float_format : str or callable
        Float formatting of the Markdown/LaTeX cells, e.g. ``'{:.4g}'``.
    text_columns : sequence or dict, optional
        Columns (or ``column -> header``) shown in Markdown/LaTeX (default
        ``df.attrs['text_columns']``, else all).
    synthetic : bool, optional
        The table rests on synthetic experimental data: each file says so (module
        docstring).  Default ``df.attrs['synthetic']``, else False (real data: no mark).

    Returns
    -------
    dict
        ``{'csv': Path, 'md': Path, 'tex': Path}``.

    Notes
    -----
    Units: values written as given (see module docstring).
    """
    if not isinstance(name, str) or not name or Path(name).name != name or name.startswith("."):
        raise ParameterError(f"name: expected a plain file name without directories, got {name!r}")
    float_formatter(float_format)
    caption = caption if caption is not None else df.attrs.get("caption")
    text = _text_view(df, text_columns if text_columns is not None else df.attrs.get("text_columns"))
    synthetic = df.attrs.get("synthetic", False) if synthetic is None else synthetic
    if not isinstance(synthetic, (bool, np.bool_)):
        raise ParameterError(f"synthetic: expected True or False, got {synthetic!r}")
    out = Path(out_dir)
    paths = {"csv": out / f"{name}.csv", "md": out / f"{name}.md", "tex": out / f"{name}.tex"}
    _write_csv(df, paths["csv"], synthetic=bool(synthetic))
    write_text(paths["md"], to_markdown(text, caption=caption, float_format=float_format, synthetic=bool(synthetic)))
    write_text(paths["tex"], to_latex(text, caption=caption, label=f"tab:{name}", float_format=float_format,
                                      synthetic=bool(synthetic)))
    return paths


def _has_hash(df: pd.DataFrame) -> bool:
    """Whether a header or text cell holds ``#`` (which ``read_csv(comment="#")`` would cut unquoted)."""
    if any("#" in str(c) for c in df.columns):
        return True
    text = df.select_dtypes(exclude=["number", "bool", "datetime"])
    return any(text[c].astype(str).str.contains("#", regex=False).any() for c in text.columns)


def _write_csv(df: pd.DataFrame, path: Path, *, synthetic: bool) -> None:
    quoting = csv.QUOTE_NONNUMERIC if _has_hash(df) else csv.QUOTE_MINIMAL
    with atomic_path(path, suffix=".csv.tmp") as tmp, open(tmp, "w", encoding="utf-8", newline="") as fh:
        if synthetic:
            fh.write(f"# {SYNTHETIC_NOTE}\n")
        df.to_csv(fh, index=False, quoting=quoting, lineterminator="\n")


def read_table_csv(path, /, **kwargs) -> pd.DataFrame:
    """Read a CSV written by :func:`write_table` (``#`` comment lines skipped).

    ``kwargs`` go to :func:`pandas.read_csv`.  ``attrs['synthetic']`` of the result says whether
    the file is marked as synthetic data (its first line is the ``# SYNTHETIC DATA`` comment).
    """
    path = Path(path)
    try:
        with open(path, encoding="utf-8") as fh:
            first = fh.readline()
    except OSError as exc:
        raise ParameterError(f"{path}: expected a table CSV written by reachlab, cannot read it ({exc})") from None
    df = pd.read_csv(path, comment="#", **kwargs)
    df.attrs["synthetic"] = first.startswith(f"# {SYNTHETIC_NOTE.split(':')[0]}")
    return df


def synthetic_reference(reference) -> bool:
    """Whether ``reference`` is an ingested folder whose trials table marks any trial synthetic.

    ``"paper"`` (the published summary), ``None`` or a folder without a trials table are not
    synthetic; the answer comes from the ``synthetic`` column of the folder's trials table.
    """
    if reference is None or str(reference) == "paper" or not (Path(reference) / TRIALS_FILE).is_file():
        return False
    trials = load_trials(reference)
    return bool(trials["synthetic"].any()) if "synthetic" in trials.columns else False


def _text_view(df: pd.DataFrame, columns) -> pd.DataFrame:
    if columns is None:
        return df
    mapping = dict(columns) if isinstance(columns, dict) else {c: c for c in columns}
    missing = [c for c in mapping if c not in df.columns]
    if missing:
        raise ParameterError(f"text_columns: expected columns of the table, missing {missing}")
    return df[list(mapping)].rename(columns=mapping)


def _require(df, what: str, columns) -> None:
    if not isinstance(df, pd.DataFrame):
        raise ParameterError(f"{what}: expected a pandas DataFrame, got {type(df).__name__}")
    missing = [c for c in columns if c not in df.columns]
    if missing:
        raise ParameterError(f"{what}: expected columns {list(columns)}, missing {missing}")


def table2(sim: pd.DataFrame, *, with_paper: bool = False) -> pd.DataFrame:
    """Computational costs per target × strategy (paper Table 2).

    Parameters
    ----------
    sim : pandas.DataFrame
        Simulation ``metrics.csv`` rows.
    with_paper : bool
        Add the paper's values as ``paper_total_power_sq_J2``,
        ``paper_final_com_sq_m2`` and ``paper_cpu_s``.

    Returns
    -------
    pandas.DataFrame
        ``target, cost, [formulation,] total_power_sq_J2, final_com_sq_m2,
        cpu_s, iterations, final_error_mm, converged`` (+ paper columns).

    Notes
    -----
    Units: J², m², s, count, mm, bool.
    """
    _require(sim, "sim", ("target", "cost", *TABLE2_COLUMNS))
    keys = ["target", "cost"] + (["formulation"] if "formulation" in sim.columns else [])
    flat = [c for c in ("unique", "n_flat", "tie_break") if c in sim.columns]
    out = sim[keys + list(TABLE2_COLUMNS) + flat].copy()
    if "unique" in sim.columns:   # the quantities of a non-unique, not tie-broken run that depend on the start
        out["start_dependent"] = [", ".join(arbitrary_quantities(r)) for r in sim.to_dict("records")]
    out["target"], out["cost"] = out["target"].astype(str), out["cost"].astype(str)
    if with_paper:
        paper = load_paper_simulations()
        paper = paper[paper["table"] == 2].pivot(index=["target", "cost"], columns="metric", values="value")
        paper = paper.add_prefix("paper_").reset_index()
        out = out.merge(paper[["target", "cost", "paper_total_power_sq_J2", "paper_final_com_sq_m2",
                               "paper_cpu_s"]], on=["target", "cost"], how="left")
    order_t = {t: i for i, t in enumerate(ordered(out["target"], TARGETS))}
    order_c = {c: i for i, c in enumerate(ordered(out["cost"], PAPER_STRATEGIES))}
    out = out.sort_values(["target", "cost"], key=lambda s: s.map(order_t if s.name == "target" else order_c))
    out = out.reset_index(drop=True)
    out.attrs["caption"] = "Table 2 - Computational costs per target and optimal control strategy." + (
        " unique: no flat direction of the reduced Hessian; start_dependent: the quantities of a non-unique run "
        "(not tie-broken) that depend on the optimiser's start." if "unique" in sim.columns else "")
    return out


def _select_formulation(comparisons: pd.DataFrame, formulation) -> pd.DataFrame:
    forms = sorted(set(comparisons.get("formulation", pd.Series([""] * len(comparisons))).fillna("")))
    if formulation is None:
        if len(forms) > 1:
            raise ParameterError(f"formulation: expected one of {forms} (comparisons hold several), got None")
        return comparisons
    if formulation not in forms:
        raise ParameterError(f"formulation: expected one of {forms}, got {formulation!r}")
    return comparisons[comparisons["formulation"] == formulation]


def _experiment(comparisons, reference, metrics) -> dict:
    """(target, metric) -> (mean, sem) of the experiment."""
    if reference is not None:
        ref = load_reference(reference, metrics=list(metrics))
        sem = ref["sem"].where(np.isfinite(ref["sem"]), ref["sd"] / np.sqrt(ref["n"]))
        return {(r["target"], r["metric"]): (r["mean"], s) for r, s in zip(ref.to_dict("records"), sem)}
    first = comparisons.drop_duplicates(["target", "metric"])
    # a reference with SD only (no SEM): SEM = SD/√n, as in the reference branch
    sem = first["ref_sem"].where(first["ref_sem"].notna(), first["ref_sd"] / np.sqrt(first["n"].astype(float)))
    return {(r["target"], r["metric"]): (r["ref_mean"], s) for r, s in zip(first.to_dict("records"), sem)}


def _sim_display(row: dict, digits: int) -> str:
    v = row["simulated"]
    if not math.isfinite(v):
        return "n/a"
    text = f"{v:.{digits}f}" + ("*" if row["marker"] == "*" else " (ns)" if row["marker"] == "ns" else "")
    conv = row.get("converged")
    failed = conv is not None and not pd.isna(conv) and not bool(conv)
    dep = row.get("start_dependent", False)
    arbitrary = dep is True or (isinstance(dep, (bool, np.bool_)) and bool(dep))
    return text + (NOT_CONVERGED if failed else "") + (NOT_UNIQUE if arbitrary else "")


def _marker_table(comparisons, reference, metrics, *, formulation, digits, caption) -> pd.DataFrame:
    _require(comparisons, "comparisons", ("target", "cost", "metric", "simulated", "p_adj", "marker"))
    comp = _select_formulation(comparisons[comparisons["metric"].isin(metrics)], formulation)
    if comp.empty:
        raise ParameterError(f"comparisons: expected rows for metrics {list(metrics)}, got none")
    targets = ordered(comp["target"], TARGETS)
    lookup = {(r["cost"], r["metric"], r["target"]): r for r in comp.to_dict("records")}
    rows = []
    for cost in ordered(comp["cost"], PAPER_STRATEGIES):
        for m in metrics:
            row = dict(strategy=STRATEGY_LABELS.get(cost, cost), cost=cost, measure=MEASURE_LABELS.get(m, m), metric=m)
            for t in targets:
                r = lookup.get((cost, m, t))
                row.update({t: r["simulated"] if r else np.nan, f"{t}_sem": np.nan,
                            f"{t}_p": r["p_adj"] if r else np.nan, f"{t}_marker": r["marker"] if r else "",
                            f"{t}_display": _sim_display(r, digits) if r else ""})
            rows.append(row)
    exp = _experiment(comp, reference, metrics)
    for m in metrics:
        row = dict(strategy="Experiment", cost="", measure=MEASURE_LABELS.get(m, m), metric=m)
        for t in targets:
            mean, sem = exp.get((t, m), (np.nan, np.nan))
            row.update({t: mean, f"{t}_sem": sem, f"{t}_p": np.nan, f"{t}_marker": "",
                        f"{t}_display": f"{mean:.{digits}f}±{sem:.{digits}f}"})
        rows.append(row)
    out = pd.DataFrame(rows)
    text = {"strategy": "", "measure": ""} if len(metrics) > 1 else {"strategy": ""}
    text.update({f"{t}_display": f"{t.capitalize()} target" for t in targets})
    out.attrs.update(caption=caption, text_columns=text)
    return out


def table3(comparisons: pd.DataFrame, reference=None, *, formulation=None, digits: int = 1) -> pd.DataFrame:
    """Final COM displacement vs experiment (paper Table 3), AP and ML per target.

    Parameters
    ----------
    comparisons : pandas.DataFrame
        :func:`reachlab.stats.sim_vs_reference.compare_to_reference` output.
    reference : optional
        Source of the Experiment rows (default: the comparisons' reference).
    formulation : str, optional
        Which formulation to tabulate when several are present.
    digits : int
        Decimals of the display columns.

    Returns
    -------
    pandas.DataFrame
        Rows per strategy × measure + "Experiment"; per target numeric
        ``<t>`` (simulated value or experimental mean), ``<t>_sem``,
        ``<t>_p`` (p_adj), ``<t>_marker`` and ``<t>_display`` ("49.1 (ns)",
        "172.3*", "58.7±17.9"; a dagger marks non-converged simulations).

    Notes
    -----
    Units: mm.
    """
    return _marker_table(comparisons, reference, ("com_ap_mm", "com_ml_mm"), formulation=formulation, digits=digits,
                         caption="Table 3 - Final COM displacement (mm): simulation vs experiment (mean ± SEM); "
                                 f"* p < alpha, ns not significant; \u2020 not converged; {NOT_UNIQUE_LEGEND}.")


def table4(comparisons: pd.DataFrame, reference=None, *, formulation=None, digits: int = 2) -> pd.DataFrame:
    """Total energy vs experiment (paper Table 4), per target.

    Parameters and returned columns as :func:`table3`, for ``total_energy_J``.

    Notes
    -----
    Units: J.
    """
    return _marker_table(comparisons, reference, ("total_energy_J",), formulation=formulation, digits=digits,
                         caption="Table 4 - Total energy (J): simulation vs experiment (mean ± SEM); "
                                 f"* p < alpha, ns not significant; \u2020 not converged; {NOT_UNIQUE_LEGEND}.")


def ranking_table(comparisons: pd.DataFrame, *, curves: pd.DataFrame | None = None) -> pd.DataFrame:
    """Strategy ranking (:func:`reachlab.stats.sim_vs_reference.rank_strategies`) with labels.

    Returns
    -------
    pandas.DataFrame
        ``rank_strategies`` columns + ``strategy`` label and ``ns_display``
        ("5/6"); the definition is the caption.

    Notes
    -----
    Units: counts and dimensionless.
    """
    out = rank_strategies(comparisons, curves=curves)
    definition = out.attrs["definition"]
    out.insert(1, "strategy", out["cost"].map(lambda c: STRATEGY_LABELS.get(c, c)))
    out["ns_display"] = [f"{a}/{b}" for a, b in zip(out["n_ns"], out["n_tests"])]
    text = {"rank": "Rank", "strategy": "Strategy", "ns_display": "not significant", "mean_abs_t": "mean |t|"}
    if "mean_nrmse" in out.columns:
        text["mean_nrmse"] = "mean NRMSE"
    out.attrs.update(definition=definition, caption="Ranking of strategies. " + definition, text_columns=text)
    return out


DIAGNOSTIC_COLUMNS = ("check", "table", "target", "cost", "formulation", "metric", "value", "ref_mean", "ref_sem",
                      "n", "t", "p", "printed_marker", "recomputed_marker", "p_if_sd", "marker_if_sd",
                      "iterations", "final_error_mm", "message")


def _not_converged_rows(sim: pd.DataFrame) -> list[dict]:
    _require(sim, "sim", ("target", "cost", "converged"))
    bad = sim[~sim["converged"].fillna(False).astype(bool)]
    return [dict(check="not_converged", target=str(r["target"]), cost=str(r["cost"]),
                 formulation=r.get("formulation", ""), iterations=r.get("iterations", np.nan),
                 final_error_mm=r.get("final_error_mm", np.nan), message=str(r.get("message", "") or ""))
            for r in bad.to_dict("records")]


def _paper_rows(alpha: float) -> list[dict]:
    check = paper_marker_check(alpha=alpha)
    rows = []
    for r in check.to_dict("records"):
        if not pd.isna(r["agrees"]) and bool(r["agrees"]):
            continue
        kind = "paper_marker_unprinted" if r["printed_marker"] == "" else "paper_marker_disagrees"
        rows.append(dict(check=kind, **{k: r[k] for k in DIAGNOSTIC_COLUMNS if k in r}, message=describe_check_row(r)))
    return rows


def diagnostics_table(sim: pd.DataFrame | None, *, paper_check: bool = True, alpha: float = 0.05) -> pd.DataFrame:
    """Simulations that did not converge, and the paper's inconsistent markers.

    Parameters
    ----------
    sim : pandas.DataFrame or None
        Simulation metrics (needs ``target, cost, converged``; ``message``,
        ``iterations``, ``final_error_mm`` are copied when present).
    paper_check : bool
        Add every paper Table 3/4 value whose printed marker disagrees with
        the t-test recomputed from the paper's own numbers (mean ± SEM, n = 15),
        or that has no printed marker (:func:`paper_marker_check`).
    alpha : float
        Significance level of the recomputation.

    Returns
    -------
    pandas.DataFrame
        Columns ``DIAGNOSTIC_COLUMNS``; ``check`` is ``'not_converged'``,
        ``'paper_marker_disagrees'`` or ``'paper_marker_unprinted'``.

    Notes
    -----
    Units: ``value``/``ref_mean``/``ref_sem`` mm or J, ``final_error_mm`` mm.
    """
    rows = _not_converged_rows(sim) if sim is not None else []
    if paper_check:
        rows += _paper_rows(alpha)
    out = pd.DataFrame(rows, columns=list(DIAGNOSTIC_COLUMNS))
    out.attrs["caption"] = ("Diagnostics: non-converged simulations and paper markers not reproduced by a "
                            "two-sided one-sample t-test on the paper's own mean ± SEM (n = 15).")
    out.attrs["text_columns"] = ["check", "target", "cost", "metric", "message"]
    return out
