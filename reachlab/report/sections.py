"""Typst markup of the report's sections after the first page (provenance, methods, tables, figures,
self-checks).

Units
-----
Tables keep their units (headers say them); Table 1 in deg, N·m/deg, N·m·s/deg.
"""
from __future__ import annotations

import pandas as pd

from reachlab.body.joints import joint_table as default_joint_table
from reachlab.errors import ParameterError
from reachlab.figures.registry import REGISTRY
from reachlab.report.captions import Numbering, table_caption
from reachlab.report.cells import NO, YES, display_table, format_number
from reachlab.report.inputs import FIGURE_SECTIONS, ReportInputs
from reachlab.report.methods import methods_blocks
from reachlab.report.provenance import flatten
from reachlab.report.typeset import ALERT, heading, s, section_figure, table_markup, text_block
from reachlab.report.vector import VectorFigure
from reachlab.stats.claims import claims_matrix, held_text
from reachlab.units import RAD_PER_DEG

#: text width and the height a figure may take on an A4 page, cm
FIGURE_MAX_CM = (17.6, 20.5)
HELD_MARKS = {"held": f"{YES} held", "NOT held": f"{NO} not held", "n/a": "n/a"}
#: ranking columns -> headers in the report
RANKING_COLUMNS = {"rank": "Rank", "strategy": "Strategy", "ns_display": "Not significant (of tests)",
                   "mean_abs_t": "Mean |t|", "mean_nrmse": "Mean NRMSE"}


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


def provenance_section(inputs: ReportInputs, /) -> str:
    """Date, versions, data flags, run facts and input hashes."""
    prov = inputs.provenance
    out = [heading("Provenance"), text_block(f"Report date: {prov['date']}. Platform: {prov.get('platform', '')}.")]
    versions = " · ".join(f"{k} {v}" for k, v in sorted(prov["versions"].items()))
    out.append(f"*Software versions.* #{s(versions)}\n\n")
    flags = [("synthetic data", "yes" if inputs.synthetic_data else "no"),
             ("reference is the paper's published summary", "yes" if inputs.reference_is_paper_summary else "no"),
             *flatten(dict(prov.get("extra", {})))]
    out.append("*Data flags and run.*\n" + _item_list(f"{k}: {v}" for k, v in flags))
    out.append("*Input data (SHA-256).*\n")
    if prov["input_hashes"]:
        items = [f"#{s(k)}: #text(font: \"DejaVu Sans Mono\", size: 7pt)[#{s(v)}]"
                 for k, v in sorted(prov["input_hashes"].items())]
        out.append("#text(size: 8pt)[\n" + "".join(f"- {it}\n" for it in items) + "]\n\n")
    else:
        out.append(text_block("No input files were recorded."))
    return "".join(out)


def _item_list(items) -> str:
    body = "".join(f"- #{s(it)}\n" for it in items)
    return f"#text(size: 8pt)[\n{body}]\n\n" if body else ""


def methods_section(inputs: ReportInputs, /) -> str:
    """The Methods summary from the configuration used (:func:`reachlab.report.methods_blocks`)."""
    out, items = [heading("Methods")], []
    for kind, text in [*methods_blocks(dict(inputs.config)), ("end", "")]:
        if kind != "item" and items:
            out.append(_item_list(items))
            items = []
        if kind == "heading":
            out.append(heading(text, level=2, key=f"methods-{text}"))
        elif kind == "item":
            items.append(text)
        elif kind == "text":
            out.append(text_block(text))
    return "".join(out)


def table_section(key: str, section: str, df: pd.DataFrame | None, inputs: ReportInputs, numbers: Numbering, /,
                  *, caption: str | None = None, columns=None) -> str:
    """A section holding one table (or "not provided")."""
    out = [heading(section)]
    if df is None:
        return out[0] + text_block("Not provided.")
    table = display_table(df, columns=columns)
    base = caption if caption is not None else df.attrs.get("caption", section)
    cap = table_caption(key, base, inputs.statistics, constant=table.constant)
    size = 8.0 if len(table.header) <= 8 else 7.0
    out.append(table_markup(table, caption=cap, number=numbers.table(key), key=key, size=size))
    if not table.rows:
        out.append(text_block("(no rows)", size=8))
    return "".join(out)


def claims_section(key: str, section: str, df: pd.DataFrame | None, inputs: ReportInputs, numbers: Numbering,
                   /) -> str:
    """The paper's claims: held per variant, then this configuration's evidence and the reasons."""
    if df is None:
        return table_section(key, section, None, inputs, numbers)
    matrix = claims_matrix(df)
    for c in matrix.columns[2:]:
        matrix[c] = matrix[c].map(lambda v: HELD_MARKS.get(v, v))
    out = [table_section(key, section, matrix, inputs, numbers, caption=df.attrs.get("caption", section),
                         columns=list(matrix.columns))]
    own = df[df["this_configuration"].astype(bool)]
    out.append(heading("Evidence (this configuration)", level=2, key="claims-evidence"))
    out.append(_item_list(f"{r.claim} ({getattr(r, 'over_starts', '') or held_text(r.held)}): {r.evidence}"
                          for r in own.itertuples(index=False)))
    failed = df[[bool(w) for w in df["why_not"].fillna("")]]
    if len(failed):
        out.append(heading("Why a claim does not hold (as far as established)", level=2, key="claims-why"))
        out.append(_item_list(f"{claim}, {formulation} formulation ({', '.join(g['target_plane'])}): "
                              f"{g['why_not'].iloc[0]}"
                              for (claim, formulation), g in failed.groupby(["claim", "formulation"], sort=False)))
    return "".join(out)


def figure_sections(inputs: ReportInputs, figures: dict[str, VectorFigure], /) -> str:
    """Figures 2–6, each in its section with a numbered caption (the paper's figure numbers)."""
    out = []
    for name, section in FIGURE_SECTIONS.items():
        title, caption = REGISTRY[name].title, REGISTRY[name].caption
        out.append(f"#pagebreak(weak: true)\n{heading(f'{section}: {title}', key=section)}")
        out.append(section_figure(figures.get(name), section=section, title=title, caption=caption, key=name,
                                  max_cm=FIGURE_MAX_CM,
                                  missing="No study curves were provided; this figure was not drawn."))
    return "".join(out)


def self_check_section(inputs: ReportInputs, numbers: Numbering, /) -> str:
    """The physics self-checks, failures in red."""
    out = [heading("Self-checks")]
    checks = inputs.self_checks
    if not checks:
        return out[0] + text_block("No physics self-checks were provided.")
    failed = inputs.failed_checks
    msg = (f"{len(failed)} of {len(checks)} self-checks FAILED: {', '.join(failed)}." if failed
           else f"All {len(checks)} self-checks passed.")
    out.append(text_block(msg, size=10, weight="bold", fill=ALERT if failed else None))
    rows = [(k, format_number(v), format_number(t), f"{NO} FAIL" if k in failed else f"{YES} pass")
            for k, (v, t, _) in checks.items()]
    df = pd.DataFrame(rows, columns=["Check", "Value", "Threshold", "Result"])
    cap = table_caption("self_checks", "Physics self-checks of the simulated trajectories: value, threshold "
                        "(in the unit of each check) and result.", inputs.statistics)
    table = display_table(df, columns=list(df.columns), fold_constant=False)
    table = type(table)(table.header, table.rows, (False, True, True, False))
    out.append(table_markup(table, caption=cap, number=numbers.table("self_checks"), key="self-checks"))
    return "".join(out)
