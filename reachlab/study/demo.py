"""``reachlab demo``: the whole study in one command, on a synthetic cohort.

Stages: synthetic 15-subject cohort (with force plates under both feet) → ingest (top-down ankle moment
checked against the plates) → 12 simulations (+ min jerk) from 4 starts each, the paper's
strategies under both formulations and target planes for its claims, and from 4 starts at each
robustness noise level (1e-4, 1e-2 rad) in both formulations (each claim's share of starts) → statistics against
the ingested data and against the paper's published summary → figures → PDF.  Each stage is
timed; the workspace is laid out like ``reachlab init`` makes it, so every later command can be
re-run by hand.
"""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path

from reachlab.ingest import ingest
from reachlab.settings import CompareSettings, IngestSettings, SimulationSettings
from reachlab.study.compare import ComparisonSpec, run_comparison
from reachlab.study.publish import build_study_report
from reachlab.study.workspace import FIGURES_DIR, PROCESSED_DIR, RAW_DIR, REPORTS_DIR, TABLES_DIR, init_workspace
from reachlab.synth import synth_cohort
from reachlab.synth.plates import PLATE_PATTERN, synth_plates

#: optimiser starts per run in the demo (start 0 the paper's, three perturbed by 1e-4 rad): the
#: report then shows how far each Table 2–4 quantity moves with the start
DEMO_STARTS = 4
STAGES = ("synthetic cohort", "ingest", "simulations + statistics", "figures + PDF report")


@dataclass(frozen=True)
class DemoResult:
    """Where the outputs are and how long each stage took (s)."""

    workspace: Path
    report: Path
    tables: Path
    figures: Path
    stage_s: dict = field(default_factory=dict)
    failed_trials: tuple = ()

    def __repr__(self) -> str:
        """Where the report, tables and figures are, and the stage times (s)."""
        times = ", ".join(f"{name} {s:.1f} s" for name, s in self.stage_s.items())
        return "\n".join([f"DemoResult: workspace {self.workspace}; {len(self.failed_trials)} trials failed to ingest",
                          f"  report:  {self.report}", f"  tables:  {self.tables}", f"  figures: {self.figures}",
                          f"  stages:  {times or 'not timed'} (total {sum(self.stage_s.values()):.1f} s)"])


def run_demo(workspace="reachlab-demo", /, *, subjects: int = 15, seed: int = 0, jobs: int = 2,
             on_stage=None) -> DemoResult:
    """Run the demo study in ``workspace``; ``on_stage(name, seconds)`` is called after each stage."""
    ws = init_workspace(workspace, exist_ok=True)
    raw, processed, reports = ws / RAW_DIR / "synthetic", ws / PROCESSED_DIR, ws / REPORTS_DIR
    times: dict[str, float] = {}

    def stage(name, fn):
        t0 = time.perf_counter()
        out = fn()
        times[name] = time.perf_counter() - t0
        if on_stage is not None:
            on_stage(name, times[name])
        return out

    stage(STAGES[0], lambda: synth_plates(raw, synth_cohort(raw, subjects=subjects, seed=seed, jobs=jobs), seed=seed,
                                          jobs=jobs))
    report = stage(STAGES[1], lambda: ingest(raw, processed, jobs=jobs, settings=IngestSettings(force_plates=PLATE_PATTERN)))
    spec = ComparisonSpec(CompareSettings(reference=str(processed)), simulation=SimulationSettings(starts=DEMO_STARTS))
    result = stage(STAGES[2], lambda: run_comparison(spec, out_dir=reports, jobs=jobs))
    pdf = stage(STAGES[3], lambda: build_study_report(reports, processed_dir=processed, comparison=result, jobs=jobs))
    return DemoResult(ws, pdf, reports / TABLES_DIR, reports / FIGURES_DIR, times, tuple(report.failed))
