"""The report's first page, one a reader can stop at: data, ranking, claims, runs to look at, self-checks.

Each block links to the section with the details (PDF /Link annotations).

Units
-----
As the tables they summarise.
"""
from __future__ import annotations

import pandas as pd

from reachlab.report.captions import statistics_text, table_caption
from reachlab.report.cells import NO, YES, display_table, format_value
from reachlab.report.fit_section import fit_summary_line
from reachlab.report.inputs import FIT_SECTION, TABLE_SECTIONS, ReportInputs
from reachlab.report.typeset import ALERT, heading, link, s, table_markup, text_block
from reachlab.stats.claims import held_text
from reachlab.vocabulary import STRATEGY_LABELS

#: most rows of runs to look at listed on the first page
MAX_LISTED = 6


def _notice_box(lines) -> str:
    body = "\n\n".join(f"#{s(line)}" for line in lines)
    return (f"#block(width: 100%, inset: 7pt, stroke: 1.8pt + {ALERT}, fill: rgb(\"#FDECEE\"))"
            f"[#text(size: 10pt, weight: \"bold\", fill: {ALERT})[{body}]]\n\n")


def _lead(title: str, key: str, section: str) -> str:
    return f"*#{s(title)}* #h(1fr) #text(size: 8pt)[{link(key, '→ ' + section)}]\n\n"


def _data_text(inputs: ReportInputs) -> str:
    d = inputs.data
    source = d.get("source") or ("synthetic (generated) trials" if inputs.synthetic_data else "not described")
    parts = [f"Experimental data: {source}"]
    counts = [f"{d[k]} {k}" for k in ("subjects", "trials") if d.get(k) is not None]
    if counts:
        parts.append(", ".join(counts))
    if d.get("targets"):
        parts.append("targets " + ", ".join(str(t) for t in d["targets"]))
    ref = ("the paper's published group mean ± SEM" if inputs.reference_is_paper_summary
           else "the data above")
    out = "; ".join(parts) + f". Simulations are tested against {ref} ({statistics_text(inputs.statistics)})."
    if d.get("viewer"):
        out += (f" To watch the trials and simulations move: open {d['viewer']} (beside this report; "
                "'reachlab view') in a web browser.")
    return out


def _ranking(inputs: ReportInputs) -> str:
    df = inputs.tables.get("ranking")
    out = _lead("Ranking of strategies", "Ranking", "Ranking")
    if df is None:
        return out + text_block("No ranking was provided.")
    cols = {k: v for k, v in {"rank": "Rank", "strategy": "Strategy", "ns_display": "Not significant (of tests)",
                              "mean_abs_t": "Mean |t|"}.items() if k in df.columns}
    table = display_table(df, columns=cols, fold_constant=False)
    definition = df.attrs.get("definition", "")
    cap = table_caption("summary_ranking", f"Strategies ranked against the experiment. Definition: {definition}",
                        inputs.statistics)
    return out + table_markup(table, caption=cap, number="S1", key="summary-ranking", size=8)


def _verdict(r) -> str:
    """Held / not held at start 0, or over the robustness runs' starts ("held at start 0 only (…)")."""
    mark = {"held": f"{YES} held", "NOT held": f"{NO} not held"}.get(held_text(r.held), "n/a")
    text = str(getattr(r, "over_starts", "") or "")
    if not text or text in ("n/a", "NOT held", "nan"):
        return mark
    return f"{YES if r.held else NO} {text}"


def _claims(inputs: ReportInputs) -> str:
    df = inputs.tables.get("claims")
    out = _lead("The paper's claims", TABLE_SECTIONS["claims"], TABLE_SECTIONS["claims"])
    if df is None:
        return out + text_block("No claims were evaluated.")
    own = df[df["this_configuration"].astype(bool)]
    variants = df.groupby("claim", sort=False)["held"].agg(lambda h: f"{sum(bool(x) for x in h if not pd.isna(x))}"
                                                                     f" of {len(h)}")
    rows = [{"Claim": r.claim, "Statement": r.statement,
             "This configuration": _verdict(r),
             "Variants where held": variants.get(r.claim, "")} for r in own.itertuples(index=False)]
    table = display_table(pd.DataFrame(rows), columns=["Claim", "Statement", "This configuration",
                                                       "Variants where held"], fold_constant=False)
    config = ", ".join(f"{f} formulation, {p} target plane" for f, p in
                       own[["formulation", "target_plane"]].drop_duplicates().itertuples(index=False))
    cap = table_caption("summary_claims", f"The paper's checkable claims: held or not in this configuration "
                        f"({config or 'not marked'}) — held only if it holds at every start of the robustness "
                        "runs, else at which share of them —, and in how many of the evaluated variants "
                        "(formulation × target plane).", inputs.statistics)
    return out + table_markup(table, caption=cap, number="S2", key="summary-claims", size=7.5)


def _runs(inputs: ReportInputs) -> str:
    items = []
    diag = inputs.tables.get("diagnostics")
    if diag is not None and "check" in diag.columns:
        bad = diag[diag["check"] == "not_converged"]
        for r in bad.head(MAX_LISTED).to_dict("records"):
            cost = STRATEGY_LABELS.get(str(r.get("cost")), r.get("cost"))
            items.append(f"Not converged: {cost}, {r.get('target')} target: {r.get('message') or 'no message'}")
        if len(bad) > MAX_LISTED:
            items.append(f"… and {len(bad) - MAX_LISTED} more not-converged runs")
        if not len(bad):
            items.append("Every simulation converged.")
    rob = inputs.tables.get("robustness")
    if rob is not None and "within" in rob.columns:
        off = rob[~rob["within"].astype(bool)]
        items.append(f"{len(rob) - len(off)} of {len(rob)} quantities are within tolerance over the optimiser starts"
                     + (":" if len(off) else "."))
        for r in off.head(MAX_LISTED).to_dict("records"):
            items.append(f"Not robust: {format_value(r.get('cost'), column='cost')}, {r.get('target')} target, "
                         f"{format_value(r.get('metric'), column='metric')}: relative deviation "
                         f"{format_value(r.get('rel_dev'))}")
    if not items:
        items.append("No diagnostics or robustness tables were provided.")
    links = [link("Diagnostics", "→ Diagnostics")] + ([link("Robustness over starts", "→ Robustness")]
                                                       if rob is not None else [])
    head = f"*Runs to look at* #h(1fr) #text(size: 8pt)[{' · '.join(links)}]\n\n"
    return head + "#text(size: 8.5pt)[\n" + "".join(f"- #{s(it)}\n" for it in items) + "]\n\n"


def _self_checks(inputs: ReportInputs) -> str:
    checks, failed = inputs.self_checks, inputs.failed_checks
    out = _lead("Self-checks", "Self-checks", "Self-checks")
    if not checks:
        return out + text_block("No physics self-checks were provided.", size=8.5)
    if failed:
        text = f"{len(failed)} of {len(checks)} self-checks FAILED: " + ", ".join(
            f"{k} = {format_value(checks[k][0])} (threshold {format_value(checks[k][1])})" for k in failed) + "."
        return out + text_block(text, size=9, weight="bold", fill=ALERT)
    return out + text_block(f"All {len(checks)} self-checks passed: {', '.join(checks)}.", size=8.5)


def first_page(inputs: ReportInputs, /) -> str:
    """Typst markup of page 1: title, notices, and the five summary blocks, each linking to its section."""
    prov = inputs.provenance
    out = [f"#text(size: 15pt, weight: \"bold\")[#{s(inputs.title)}]\n\n",
           text_block(f"Report date {prov['date']} · reachlab {prov['versions'].get('reachlab', '?')}", size=8)]
    notices = inputs.notices
    if notices:
        out.append(_notice_box(notices))
    out.append(heading("Summary"))
    out.append(_lead("Data", "Provenance", "Provenance") + text_block(_data_text(inputs), size=8.5))
    out += [_ranking(inputs), _claims(inputs)]
    if inputs.has_fit:
        out.append(_lead("Which cost explains the data", "fit", FIT_SECTION) + text_block(fit_summary_line(inputs),
                                                                                         size=8.5))
    out += [_runs(inputs), _self_checks(inputs)]
    return "".join(out) + "#pagebreak()\n"
