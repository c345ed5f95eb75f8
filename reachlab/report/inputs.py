"""What the PDF report is built from.

Units
-----
Tables keep their own units (see :mod:`reachlab.stats.tables`); self-check values and
thresholds are in the unit of each check.
"""
from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from types import MappingProxyType

import pandas as pd

from reachlab.errors import ParameterError
from reachlab.figures.inputs import StudyCurves
from reachlab.figures.registry import figures_of
from reachlab.report.provenance import check_provenance
from reachlab.vocabulary import CORRECTION_LABELS

#: table key -> report section title, in report order.
TABLE_SECTIONS = {"claims": "Reproduction of the paper", "table2": "Table 2", "table3": "Table 3",
                  "table4": "Table 4", "ranking": "Ranking", "diagnostics": "Diagnostics"}
#: tables shown only when given (after the core tables), in report order.
OPTIONAL_TABLE_SECTIONS = {"lambda0": "Lambda0 in the open", "robustness": "Robustness over starts",
                           "table3_paper": "Table 3 vs paper summary", "table4_paper": "Table 4 vs paper summary",
                           "ranking_paper": "Ranking vs paper summary", "curves": "Curve agreement",
                           "personalised": "Personalised tests", "personalised_curves": "Personalised curves",
                           "force_plates": "Force plates"}
#: figure name -> report section, in report order (views of reachlab.figures.registry)
FIGURE_SECTIONS = {n: e.section for n, e in figures_of("study").items()}
#: the section of a ``reachlab fit`` (shown only when its outputs are given), its tables and figures.
FIT_SECTION = "Which cost explains the data"
FIT_TABLE_SECTIONS = {"fit_summary": "Fitted weights per target", "fit_heldout": "Held-out tests"}
FIT_FIGURE_SECTIONS = {n: e.section for n, e in figures_of("fit").items()}
#: every section of the report, in order (the fit section, when present, comes after Figure 6).
SECTIONS = ("Summary", "Provenance", "Methods", "Table 1", *TABLE_SECTIONS.values(), *FIGURE_SECTIONS.values(),
            "Self-checks")
FIGURE_SUFFIXES = (".pdf", ".svg")
SYNTHETIC_NOTICE = ("SYNTHETIC DATA: the experimental trials behind this report are synthetic (generated, "
                    "not measured on human subjects). No result here is evidence about human movement.")
PAPER_REFERENCE_NOTICE = ("REFERENCE = PAPER SUMMARY: the experiment in Tables 3 and 4 is the paper's published "
                          "group mean ± SEM, not raw subject data; t-tests use the summary route.")


def _check_tables(tables) -> dict:
    if not isinstance(tables, dict):
        raise ParameterError(f"tables: expected a dict name -> DataFrame, got {type(tables).__name__}")
    known = {**TABLE_SECTIONS, **OPTIONAL_TABLE_SECTIONS, **FIT_TABLE_SECTIONS}
    unknown = [k for k in tables if k not in known]
    if unknown:
        raise ParameterError(f"tables: expected keys among {list(known)}, got unknown {unknown}")
    for k, df in tables.items():
        if not isinstance(df, pd.DataFrame):
            raise ParameterError(f"tables[{k!r}]: expected a pandas DataFrame, got {type(df).__name__}")
    return dict(tables)


def _check_self_checks(checks) -> dict:
    if not isinstance(checks, dict):
        raise ParameterError(f"self_checks: expected a dict name -> (value, threshold, passed), got "
                             f"{type(checks).__name__}")
    out = {}
    for name, entry in checks.items():
        if not (isinstance(entry, (tuple, list)) and len(entry) == 3):
            raise ParameterError(f"self_checks[{name!r}]: expected (value, threshold, passed), got {entry!r}")
        value, threshold, passed = entry
        try:
            value, threshold = float(value), float(threshold)
        except (TypeError, ValueError):
            raise ParameterError(f"self_checks[{name!r}]: expected numeric value and threshold, got "
                                 f"{entry!r}") from None
        if not isinstance(passed, bool) and type(passed).__name__ != "bool_":
            raise ParameterError(f"self_checks[{name!r}]: expected passed to be a bool, got {passed!r}")
        out[str(name)] = (value, threshold, bool(passed))
    return out


def _check_figures(figures) -> dict:
    if not isinstance(figures, dict):
        raise ParameterError(f"figures: expected a dict name -> callable(fig) or PDF/SVG path, got "
                             f"{type(figures).__name__}")
    out = {}
    for k, f in figures.items():
        if k not in FIGURE_SECTIONS and k not in FIT_FIGURE_SECTIONS:
            raise ParameterError(f"figures: expected keys among {[*FIGURE_SECTIONS, *FIT_FIGURE_SECTIONS]}, "
                                 f"got {k!r}")
        if callable(f):
            out[k] = f
            continue
        if not isinstance(f, (str, Path)) or Path(f).suffix.lower() not in FIGURE_SUFFIXES or not Path(f).is_file():
            raise ParameterError(f"figures[{k!r}]: expected a callable drawing into a matplotlib (Sub)Figure or "
                                 f"an existing vector figure file {FIGURE_SUFFIXES}, got {f!r}")
        out[k] = Path(f)
    return out


def _check_statistics(statistics, config) -> dict:
    if statistics is None:
        statistics = config.get("statistics") if isinstance(config.get("statistics"), dict) else {}
    if not isinstance(statistics, Mapping):
        raise ParameterError(f"statistics: expected a dict with 'alpha' and 'correction', got "
                             f"{type(statistics).__name__}")
    alpha, correction = statistics.get("alpha"), statistics.get("correction")
    if alpha is not None and not (isinstance(alpha, (int, float)) and 0 < float(alpha) < 1):
        raise ParameterError(f"statistics['alpha']: expected a significance level in (0, 1), got {alpha!r}")
    if correction is not None and correction not in CORRECTION_LABELS:
        raise ParameterError(f"statistics['correction']: expected one of {list(CORRECTION_LABELS)}, got "
                             f"{correction!r}")
    return {"alpha": None if alpha is None else float(alpha), "correction": correction}


def _check_data(data) -> dict:
    if not isinstance(data, Mapping):
        raise ParameterError(f"data: expected a dict (source, subjects, trials, targets), got {type(data).__name__}")
    for key in ("subjects", "trials"):
        value = data.get(key)
        if value is not None and not (isinstance(value, int) and value >= 0):
            raise ParameterError(f"data[{key!r}]: expected a count (int >= 0), got {value!r}")
    return dict(data)


@dataclass(frozen=True, eq=False)
class ReportInputs:
    """Everything :func:`reachlab.report.build_report` renders.

    Parameters
    ----------
    provenance : dict
        From :func:`reachlab.report.make_provenance`: ``versions, config, date, input_hashes,
        synthetic_data, reference_is_paper_summary`` (+ ``platform``, ``extra``).  Either flag
        puts a prominent notice on the title page and an alert in every footer.
    tables : dict
        ``table2, table3, table4, ranking, diagnostics -> DataFrame`` as returned by
        :mod:`reachlab.stats.tables` (``attrs['text_columns']`` selects the columns shown,
        ``attrs['caption']`` the caption).  Missing ones are reported as "not provided".
    study : StudyCurves, optional
        Figures 2–6 are re-drawn from it as vector graphics.
    self_checks : dict
        ``name -> (value, threshold, passed)``, e.g. energy-balance residual, Jacobian check,
        joint-range check.
    joint_table : DataFrame, optional
        Table 1 as used (default :func:`reachlab.body.joints.joint_table`).
    figures : dict, optional
        ``figure2 … figure6 -> callable(fig)`` drawing into a matplotlib Figure, or the path of
        that figure already written as PDF/SVG (embedded as is); replaces the re-drawing from
        ``study`` for that figure.
    statistics : dict, optional
        ``alpha`` and ``correction`` of the tests behind Tables 3–4, the ranking and the claims
        (stated in every table caption); default ``config['statistics']``.
    data : dict, optional
        What the experimental data are, for the first page: ``source`` (text), ``subjects``,
        ``trials`` (counts), ``targets`` (names), ``viewer`` (the study viewer's file name, beside the PDF).
    title : str
        Title-page title.
    fit : DataFrame, optional
        The ``fit.parquet`` table of ``reachlab fit``: adds the section :data:`FIT_SECTION` (its
        figures drawn from it unless given in ``figures``, its tables ``fit_summary`` and
        ``fit_heldout`` from ``tables``) and a line on the first page.
    fit_truth : DataFrame, optional
        True weights of a synthetic cohort (``truth/weights.csv``), drawn in the weights figure.

    Notes
    -----
    Units: see each table; Table 1 is printed in degrees and N·m/deg, N·m·s/deg.
    """

    provenance: dict
    tables: dict = field(default_factory=dict)
    study: StudyCurves | None = None
    self_checks: dict = field(default_factory=dict)
    joint_table: pd.DataFrame | None = None
    figures: dict = field(default_factory=dict)
    statistics: Mapping | None = None
    data: Mapping = field(default_factory=dict)
    title: str = "reachlab report: optimisation-based full-body reaching (Sha & Thomas)"
    fit: pd.DataFrame | None = None
    fit_truth: pd.DataFrame | None = None

    def __post_init__(self):
        prov = dict(self.provenance) if isinstance(self.provenance, Mapping) else self.provenance
        object.__setattr__(self, "provenance", MappingProxyType(check_provenance(prov)))
        object.__setattr__(self, "tables", MappingProxyType(_check_tables(self.tables)))
        object.__setattr__(self, "self_checks", MappingProxyType(_check_self_checks(self.self_checks)))
        object.__setattr__(self, "figures", MappingProxyType(_check_figures(self.figures)))
        object.__setattr__(self, "statistics", MappingProxyType(_check_statistics(self.statistics, self.config)))
        object.__setattr__(self, "data", MappingProxyType(_check_data(self.data)))
        if self.study is not None and not isinstance(self.study, StudyCurves):
            raise ParameterError(f"study: expected a reachlab.figures.StudyCurves or None, got "
                                 f"{type(self.study).__name__}")
        for name in ("fit", "fit_truth"):
            value = getattr(self, name)
            if value is not None and not isinstance(value, pd.DataFrame):
                raise ParameterError(f"{name}: expected a DataFrame (fit.parquet / truth/weights.csv) or None, "
                                     f"got {type(value).__name__}")
        if self.joint_table is not None and not isinstance(self.joint_table, pd.DataFrame):
            raise ParameterError(f"joint_table: expected a DataFrame like reachlab.body.joints.joint_table(), "
                                 f"got {type(self.joint_table).__name__}")

    @property
    def config(self) -> dict:
        """The configuration used (``provenance['config']``)."""
        return self.provenance["config"]

    @property
    def has_fit(self) -> bool:
        """Whether a ``reachlab fit`` is reported (its table or one of its summary tables given)."""
        return self.fit is not None or any(k in self.tables for k in FIT_TABLE_SECTIONS)

    @property
    def fit_statistics(self) -> dict:
        """``alpha`` and ``correction`` of the fit's held-out tests: the ``fit_heldout`` table's own
        (columns or attrs), else the study's α and Holm."""
        tests = self.tables.get("fit_heldout")
        out = {"alpha": self.statistics.get("alpha") or 0.05, "correction": "holm"}
        for key in out:
            if tests is not None and key in tests.columns and tests[key].notna().any():
                out[key] = tests[key].dropna().iloc[0]
            elif tests is not None and key in tests.attrs:
                out[key] = tests.attrs[key]
        return {"alpha": float(out["alpha"]), "correction": str(out["correction"])}

    @property
    def synthetic_data(self) -> bool:
        """The experimental data are synthetic."""
        return self.provenance["synthetic_data"]

    @property
    def reference_is_paper_summary(self) -> bool:
        """The experimental reference is the paper's published summary."""
        return self.provenance["reference_is_paper_summary"]

    @property
    def notices(self) -> list[str]:
        """The prominent first-page notices (synthetic data, reference = the paper's summary)."""
        return ([SYNTHETIC_NOTICE] if self.synthetic_data else []) + \
               ([PAPER_REFERENCE_NOTICE] if self.reference_is_paper_summary else [])

    @property
    def alert(self) -> str:
        """The short alert printed in every footer ('' when neither flag is set)."""
        return " · ".join(n.split(":")[0] for n in self.notices)

    @property
    def failed_checks(self) -> list[str]:
        """Names of self-checks that did not pass (or whose value is not finite)."""
        return [k for k, (v, _, ok) in self.self_checks.items() if not ok or not math.isfinite(v)]
