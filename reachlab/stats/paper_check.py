"""Re-derive the paper's printed significance markers from its own published numbers.

For every simulated value of the paper's Tables 3 and 4 the two-sided one-sample
t-test against the published experimental mean ± SEM (n = 15) is recomputed
and its marker compared with the printed one.  As a sensitivity check the
same test is repeated reading the printed "±" as a standard deviation
(``sem = sd / sqrt(15)``), in case the paper mislabelled its dispersion.

Units
-----
``value`` and ``ref_mean``/``ref_sem`` in the metric's unit (mm, J); ``t``,
``p`` dimensionless.
"""
from __future__ import annotations

import pandas as pd

from reachlab.stats.reference import load_paper_simulations, load_reference
from reachlab.stats.ttest import one_sample_ttest

CHECK_COLUMNS = ("table", "target", "cost", "metric", "value", "ref_mean", "ref_sem", "n", "t", "df", "p",
                 "recomputed_marker", "printed_marker", "agrees", "p_if_sd", "marker_if_sd", "agrees_if_sd")


def _agree(printed: str, marker: str):
    return pd.NA if printed == "" else bool(printed == marker)


def paper_marker_check(*, alpha: float = 0.05) -> pd.DataFrame:
    """Recompute every t-test marker of the paper's Tables 3 and 4.

    Parameters
    ----------
    alpha : float
        Significance level (the paper: "* indicates p<.05").

    Returns
    -------
    pandas.DataFrame
        One row per paper simulated value of Tables 3–4 (36 rows), columns
        ``CHECK_COLUMNS``: the recomputed t-test (± read as SEM, as printed),
        the printed marker (``''`` if none was printed), ``agrees`` (NA when
        unprinted) and the same under the "± is SD" reading (``*_if_sd``).

    Notes
    -----
    Units: ``value``, ``ref_mean``, ``ref_sem`` in mm (Table 3) or J (Table 4).
    """
    sims = load_paper_simulations()
    sims = sims[sims["table"].isin([3, 4])]
    ref = {(r["target"], r["metric"]): r for r in load_reference("paper").to_dict("records")}
    rows = []
    for s in sims.to_dict("records"):
        r = ref[(s["target"], s["metric"])]
        res = one_sample_ttest(s["value"], mean=r["mean"], sem=r["sem"], n=r["n"], alpha=alpha)
        alt = one_sample_ttest(s["value"], mean=r["mean"], sd=r["sem"], n=r["n"], alpha=alpha)
        rows.append(dict(table=int(s["table"]), target=s["target"], cost=s["cost"], metric=s["metric"],
                         value=float(s["value"]), ref_mean=r["mean"], ref_sem=r["sem"], n=int(r["n"]),
                         t=res.t, df=res.df, p=res.p, recomputed_marker=res.marker,
                         printed_marker=s["marker"], agrees=_agree(s["marker"], res.marker),
                         p_if_sd=alt.p, marker_if_sd=alt.marker, agrees_if_sd=_agree(s["marker"], alt.marker)))
    out = pd.DataFrame(rows, columns=list(CHECK_COLUMNS))
    for col in ("agrees", "agrees_if_sd"):
        out[col] = out[col].astype("boolean")
    return out


def describe_check_row(row: dict) -> str:
    """One-line human-readable account of a :func:`paper_marker_check` row."""
    unit = "mm" if row["metric"].endswith("_mm") else "J"
    printed = row["printed_marker"] or "no marker"
    return (f"Table {row['table']} {row['cost']} {row['target']} {row['metric']}: {row['value']:g} {unit} "
            f"(printed {printed}) vs {row['ref_mean']:g}±{row['ref_sem']:g} (SEM, n={row['n']}): "
            f"t({row['df']})={row['t']:.2f}, p={row['p']:.3g} -> {row['recomputed_marker']}; "
            f"if ± were SD: p={row['p_if_sd']:.3g} -> {row['marker_if_sd']}")


def summarise_check(check: pd.DataFrame) -> pd.DataFrame:
    """Per paper table: printed markers, agreements (± as SEM and as SD), unprinted count.

    Notes
    -----
    Units: counts.
    """
    rows = []
    for table, g in check.groupby("table"):
        printed = g[g["printed_marker"] != ""]
        rows.append(dict(table=int(table), n_values=len(g), n_printed=len(printed),
                         n_agree=int(printed["agrees"].fillna(False).sum()),
                         n_disagree=int((~printed["agrees"].fillna(True)).sum()),
                         n_agree_if_sd=int(printed["agrees_if_sd"].fillna(False).sum()),
                         n_unprinted=int(len(g) - len(printed))))
    return pd.DataFrame(rows)


__all__ = ["paper_marker_check", "describe_check_row", "summarise_check", "CHECK_COLUMNS"]
