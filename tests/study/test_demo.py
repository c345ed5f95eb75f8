"""reachlab.study.demo: the readable summary of a demo run (the run itself: tests/cli/test_demo_cmd.py)."""
from pathlib import Path

from reachlab.study.demo import STAGES, DemoResult


def test_demo_result_repr_lists_outputs_and_stage_times():
    ws = Path("reachlab-demo")
    res = DemoResult(ws, ws / "reports" / "reachlab-report.pdf", ws / "reports" / "tables", ws / "reports" / "figures",
                     dict(zip(STAGES, (1.0, 2.5, 30.0, 12.0))), (("S01_high_1.txt", "bad"),))
    lines = repr(res).splitlines()
    assert lines[0] == "DemoResult: workspace reachlab-demo; 1 trials failed to ingest"
    assert lines[1] == "  report:  reachlab-demo/reports/reachlab-report.pdf"
    assert lines[4] == ("  stages:  synthetic cohort 1.0 s, ingest 2.5 s, simulations + statistics 30.0 s, "
                        "figures + PDF report 12.0 s (total 45.5 s)")
    assert repr(DemoResult(ws, ws, ws, ws)).endswith("not timed (total 0.0 s)")
