"""Build the single-PDF report: provenance, methods, Tables 1–4, ranking, diagnostics,
Figures 2–6 (re-drawn as vector graphics) and physics self-checks.

Written with matplotlib's ``PdfPages`` (no LaTeX); text is embedded TrueType
(``pdf.fonttype = 42``), so tables and headings are extractable text.

Units
-----
Tables as built by :mod:`reachlab.stats.tables`; Table 1 in deg, N·m/deg, N·m·s/deg.
"""
from __future__ import annotations

from pathlib import Path

import pandas as pd
from matplotlib.backends.backend_pdf import PdfPages

from reachlab.body.joints import joint_table as default_joint_table
from reachlab.errors import ParameterError
from reachlab.figures.layout import figure_rc
from reachlab.figures.output import FIGURES, draw_figure
from reachlab.io.atomic import atomic_path
from reachlab.report.inputs import FIGURE_SECTIONS, OPTIONAL_TABLE_SECTIONS, SECTIONS, TABLE_SECTIONS, ReportInputs
from reachlab.report.methods import methods_blocks
from reachlab.report.pages import A4_IN, ALERT, MARGIN_PT, Flow, Page, render_page, table_layout
from reachlab.report.provenance import flatten
from reachlab.report.tabletext import text_table
from reachlab.stats.claims import claims_matrix, held_text
from reachlab.units import RAD_PER_DEG

DEFAULT_PATH = Path("reports") / "reachlab-report.pdf"
#: figures drawn on a landscape page (wide layouts; Figure 5's panel grid is tall and fits portrait)
LANDSCAPE_FIGURES = frozenset()
SYNTHETIC_NOTICE = ("SYNTHETIC DATA: the experimental trials behind this report are synthetic (generated, "
                    "not measured on human subjects). No result here is evidence about human movement.")
PAPER_REFERENCE_NOTICE = ("REFERENCE = PAPER SUMMARY: the experiment in Tables 3 and 4 is the paper's published "
                          "group mean ± SEM, not raw subject data; t-tests use the summary route.")


def _notices(inputs: ReportInputs) -> list[str]:
    return ([SYNTHETIC_NOTICE] if inputs.synthetic_data else []) + \
           ([PAPER_REFERENCE_NOTICE] if inputs.reference_is_paper_summary else [])


def _alert(inputs: ReportInputs) -> str:
    marks = (["SYNTHETIC DATA"] if inputs.synthetic_data else []) + \
            (["REFERENCE = PAPER SUMMARY"] if inputs.reference_is_paper_summary else [])
    return " · ".join(marks)


def _kv_table(rows, key: str = "Item", value: str = "Value"):
    return text_table(pd.DataFrame(rows, columns=[key, value]))


def _provenance_flow(inputs: ReportInputs, first_pages: dict) -> Flow:
    flow = Flow("Provenance")
    flow.text(inputs.title, size=15, weight="bold")
    prov = inputs.provenance
    flow.text(f"Date: {prov['date']}    reachlab {prov['versions'].get('reachlab', '?')}", size=9)
    if _notices(inputs):
        flow.notice(_notices(inputs))
    failed = inputs.failed_checks
    if inputs.self_checks:
        msg = (f"Self-checks: {len(failed)} of {len(inputs.self_checks)} FAILED ({', '.join(failed)})" if failed
               else f"Self-checks: all {len(inputs.self_checks)} passed")
        flow.text(msg, size=10, weight="bold", color=ALERT if failed else "black")
    flow.subheading("Contents")
    extra = [OPTIONAL_TABLE_SECTIONS[k] for k in OPTIONAL_TABLE_SECTIONS if k in inputs.tables]
    i = SECTIONS.index("Diagnostics") + 1
    for section in (*SECTIONS[:i], *extra, *SECTIONS[i:]):
        flow.text_later(lambda s=section: f"{s:<28}{first_pages.get(s, '?'):>5}", size=8.5, mono=True)
    flow.space(6)
    flow.subheading("Software versions")
    flow.table(_kv_table(sorted(prov["versions"].items()), "Package", "Version"))
    flags = [("synthetic data", "yes" if inputs.synthetic_data else "no"),
             ("reference is the paper's summary", "yes" if inputs.reference_is_paper_summary else "no"),
             ("platform", str(prov.get("platform", "")))] + flatten(dict(prov.get("extra", {})))
    flow.subheading("Data flags and run")
    flow.table(_kv_table(flags))
    flow.subheading("Input data (SHA-256)")
    if prov["input_hashes"]:
        flow.table(_kv_table(sorted(prov["input_hashes"].items()), "Input", "SHA-256"))
    else:
        flow.text("No input files were recorded.", size=9)
    flow.subheading("Configuration")
    rows = flatten(dict(inputs.config))
    if rows:
        flow.table(_kv_table(rows, "Setting", "Value"))
    else:
        flow.text("The configuration is empty.", size=9)
    return flow


def _methods_flow(inputs: ReportInputs) -> Flow:
    flow = Flow("Methods")
    for kind, text in methods_blocks(dict(inputs.config)):
        if kind == "heading":
            flow.subheading(text)
        elif kind == "item":
            flow.text(text, size=8.5, mono=True, indent=12)
        else:
            flow.text(text, size=9.5)
    return flow


def table1_frame(jt: pd.DataFrame | None = None) -> pd.DataFrame:
    """Table 1 as used, for display: ranges in deg, K in N·m/deg, B in N·m·s/deg.

    Notes
    -----
    Units: deg, N·m/deg, N·m·s/deg (converted from the SI columns with :mod:`reachlab.units`).
    """
    jt = default_joint_table() if jt is None else jt
    need = ["dof", "joint", "plane", "lower_deg", "upper_deg", "stiffness_Nm_per_rad", "damping_Nms_per_rad"]
    missing = [c for c in need if c not in jt.columns]
    if missing:
        raise ParameterError(f"joint_table: expected columns {need}, missing {missing}")
    out = pd.DataFrame({"Joint": jt["joint"], "DoF": jt["dof"], "Plane": jt["plane"],
                        "Lower (deg)": jt["lower_deg"], "Upper (deg)": jt["upper_deg"],
                        "K (N·m/deg)": jt["stiffness_Nm_per_rad"] * RAD_PER_DEG,
                        "B (N·m·s/deg)": jt["damping_Nms_per_rad"] * RAD_PER_DEG})
    if "source_note" in jt.columns:
        out["Source"] = jt["source_note"].fillna("")
    return out


def _table_flow(section: str, df: pd.DataFrame | None, *, caption: str | None = None) -> Flow:
    if df is None:
        flow = Flow(section)
        flow.text("Not provided.", size=10)
        return flow
    table = text_table(df)
    flow = Flow(section, landscape=not table_layout(table, 72 * A4_IN[0] - 2 * MARGIN_PT)[2])
    caption = caption if caption is not None else df.attrs.get("caption", "")
    if caption:
        flow.text(caption, size=9.5)
    flow.table(table)
    if not table.rows:
        flow.text("(no rows)", size=9)
    return flow


def _claims_flow(section: str, df: pd.DataFrame | None) -> Flow:
    """The paper's claims: held per variant, then this configuration's evidence and the reasons."""
    if df is None:
        return _table_flow(section, None)
    flow = Flow(section, landscape=True)
    flow.text(df.attrs.get("caption", ""), size=9.5)
    flow.table(text_table(claims_matrix(df)))
    own = df[df["this_configuration"].astype(bool)]
    flow.subheading("Evidence (this configuration)")
    for r in own.itertuples(index=False):
        flow.text(f"{r.claim} ({held_text(r.held)}): {r.evidence}", size=8.5)
    failed = df[[bool(w) for w in df["why_not"].fillna("")]]
    if len(failed):
        flow.subheading("Why a claim does not hold (as far as established)")
        for (claim, formulation), g in failed.groupby(["claim", "formulation"], sort=False):
            planes = ", ".join(g["target_plane"])
            flow.text(f"{claim}, {formulation} formulation ({planes}): {g['why_not'].iloc[0]}", size=8.5)
    return flow


def _figure_pages(inputs: ReportInputs) -> list[Page]:
    pages = []
    for name, section in FIGURE_SECTIONS.items():
        _, title, caption = FIGURES[name]
        draw = inputs.figures.get(name)
        if draw is None and inputs.study is not None:
            def draw(fig, _name=name):
                draw_figure(_name, inputs.study, fig=fig)
        if draw is None:
            flow = Flow(section, heading=f"{section} - {title}")
            flow.text("No study curves were provided; this figure was not drawn.", size=10)
            pages += flow.pages
        else:
            pages.append(Page(section, f"{section} - {title}", landscape=name in LANDSCAPE_FIGURES, figure=draw,
                              caption=caption))
    return pages


def _self_check_flow(inputs: ReportInputs) -> Flow:
    flow = Flow("Self-checks")
    checks = inputs.self_checks
    if not checks:
        flow.text("No physics self-checks were provided.", size=10)
        return flow
    failed = inputs.failed_checks
    flow.text(f"{len(failed)} of {len(checks)} self-checks FAILED: {', '.join(failed)}." if failed
              else f"All {len(checks)} self-checks passed.", size=11, weight="bold",
              color=ALERT if failed else "black")
    rows = [(k, v, t, "PASS" if k not in failed else "FAIL") for k, (v, t, _) in checks.items()]
    df = pd.DataFrame(rows, columns=["Check", "Value", "Threshold", "Result"])
    flow.table(text_table(df, float_format="{:.3g}"))
    return flow


def plan_report(inputs: ReportInputs, /) -> list[Page]:
    """The report's pages in order (planned, not drawn); see :func:`build_report`."""
    if not isinstance(inputs, ReportInputs):
        raise ParameterError(f"inputs: expected a reachlab.report.ReportInputs, got {type(inputs).__name__}")
    first_pages: dict[str, int] = {}
    flows = [_provenance_flow(inputs, first_pages), _methods_flow(inputs),
             _table_flow("Table 1", table1_frame(inputs.joint_table),
                         caption="Table 1 as used: joint ranges of motion and viscoelastic coefficients "
                                 "(converted from the SI values the model uses).")]
    flows += [(_claims_flow if key == "claims" else _table_flow)(section, inputs.tables.get(key))
              for key, section in TABLE_SECTIONS.items()]
    flows += [_table_flow(section, inputs.tables[key]) for key, section in OPTIONAL_TABLE_SECTIONS.items()
              if key in inputs.tables]
    pages = [p for f in flows for p in f.pages] + _figure_pages(inputs) + _self_check_flow(inputs).pages
    for i, page in enumerate(pages, start=1):
        first_pages.setdefault(page.section, i)
    return pages


def build_report(inputs: ReportInputs, path=DEFAULT_PATH, /) -> Path:
    """Write the PDF report atomically and return its path.

    Parameters
    ----------
    inputs : ReportInputs
    path : path
        Output file (default ``reports/reachlab-report.pdf``; parent created).

    Returns
    -------
    pathlib.Path

    Notes
    -----
    Units: see the tables and figures; nothing is converted here except Table 1 (deg).
    """
    pages = plan_report(inputs)
    path = Path(path)
    prov = inputs.provenance
    footer = f"reachlab {prov['versions'].get('reachlab', '?')} report · {prov['date']}"
    alert = _alert(inputs)
    with figure_rc(), atomic_path(path, suffix=".pdf.tmp") as tmp:
        with PdfPages(tmp, metadata={"Title": inputs.title, "Creator": "reachlab", "Subject": "; ".join(
                _notices(inputs)) or "reachlab report"}) as pdf:
            for i, page in enumerate(pages, start=1):
                pdf.savefig(render_page(page, number=i, total=len(pages), footer=footer, alert=alert))
    return path
