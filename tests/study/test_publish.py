"""reachlab.study.publish: what the study report draws (legends of non-converged strategies)."""
import pandas as pd
import pytest

import reachlab as rl
from reachlab.stats import write_table
from reachlab.study.fit_subjects import FIT_FILE, write_fit_table
from reachlab.study.publish import _fit_parts, fit_outputs, flagged_styles
from reachlab.study.workspace import FIGURES_DIR, FIT_DIR, TABLES_DIR
from tests.figures.fit_frames import TERMS3, fit_frame, tables, truth_frame


def test_figure_legends_mark_non_converged_strategies():
    records = pd.DataFrame({"target": ["high", "low", "low"], "cost": ["power", "power", "com"],
                            "converged": [True, False, True], "error": ["", "", ""]})
    styles = flagged_styles(records)
    assert styles.label("power") == "min Power (not converged: low)"
    assert styles.label("com") == "min COM"
    assert rl.figures.DEFAULT_STYLES.label("power") == "min Power"  # the default registry is untouched


def test_fit_outputs_found_in_the_reports_fit_folder(tmp_path):
    """reachlab fit's outputs in reports/fit: read back with their statistics, figures written for the report."""
    assert fit_outputs(tmp_path) is None
    fit = fit_frame(subjects=4)
    fit_dir = tmp_path / FIT_DIR
    write_fit_table(fit, fit_dir / FIT_FILE, terms=TERMS3, synthetic=False, alpha=0.01)
    for name, df in tables(fit, alpha=0.01).items():
        write_table(df, fit_dir / TABLES_DIR, name, caption=df.attrs.get("caption"))
    found = fit_outputs(tmp_path)
    assert set(found["tables"]) == {"fit_summary", "fit_heldout"} and found["truth"] is None
    held = found["tables"]["fit_heldout"]
    assert held.attrs["alpha"] == 0.01 and held.attrs["correction"] == "holm"
    assert not found["fit"].attrs["synthetic"]
    truth = truth_frame(fit, {"power": 0.5, "com": 0.5, "torque_change": 0.0})
    (fit_dir / "truth").mkdir()
    truth.to_csv(fit_dir / "truth" / "weights.csv", index=False)
    study_tables = {}
    kwargs, figures = _fit_parts(tmp_path, False, study_tables, None)
    assert kwargs["fit_truth"] is not None and kwargs["fit"].attrs["synthetic"], "a ground truth: synthetic cohort"
    assert set(study_tables) == {"fit_summary", "fit_heldout"}
    assert figures == {name: tmp_path / FIGURES_DIR / f"{name}.pdf" for name in ("fit_weights", "fit_heldout")}
    assert all(p.is_file() and p.with_suffix(".png").is_file() for p in figures.values())


def test_a_comparison_handed_over_gives_the_report_it_would_recompute(small_study, tmp_path):
    """``reachlab demo`` passes run_comparison's result to the report: the same tables and figures as the
    report recomputing it from the cached simulations (and the figures drawn on two workers)."""
    from reachlab.settings import CompareSettings
    from reachlab.study.compare import ComparisonSpec, run_comparison
    from reachlab.study.publish import study_report_inputs

    _, processed = small_study
    reports = tmp_path / "reports"
    result = run_comparison(ComparisonSpec(CompareSettings(reference=str(processed))), out_dir=reports)
    handed = study_report_inputs(reports, comparison=result, jobs=2)
    again = study_report_inputs(reports)
    assert list(handed.tables) == list(again.tables)
    for name in handed.tables:
        pd.testing.assert_frame_equal(handed.tables[name], again.tables[name], obj=name)
    assert handed.figures == again.figures and len(handed.figures) >= 5
    assert dict(handed.statistics) == dict(again.statistics)
    # the study viewer beside the report, named on the first page, with the comparison's trials and simulations
    assert handed.data["viewer"] == "viewer.html"
    page = (reports / "viewer.html").read_text(encoding="utf-8")
    assert '"kind":"trial"' in page and '"kind":"sim"' in page and '"cost":"power+com"' in page


def test_a_study_the_viewer_cannot_show_warns_and_the_report_goes_on(tmp_path):
    from reachlab.study.publish import _viewer

    with pytest.warns(UserWarning, match="study viewer not written: PATH"):
        assert _viewer(tmp_path, None, None) == {}
    assert not (tmp_path / "viewer.html").exists()
