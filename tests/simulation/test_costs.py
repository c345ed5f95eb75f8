"""reachlab.simulation.costs: the cost terms agree with the metrics reported for a simulation."""
import numpy as np
import pytest

import reachlab as rl
from reachlab.simulation.costs import ComFinal, ComIntegral
from reachlab.simulation.problem import Problem, evaluate_terms, unweighted_terms
from reachlab.simulation.quadrature import uniform
from reachlab.simulation.simulate import simulate


@pytest.fixture(scope="module")
def flexed_q0(body):
    """A non-neutral start: 10° lumbar flexion and 10° knee flexion (COM ≈ 68 mm behind x = 0)."""
    q0 = np.zeros(body.n_dof)
    q0[body.dof_names.index("lumbar_flex")] = np.deg2rad(10.0)
    q0[body.dof_names.index("knee_flex")] = np.deg2rad(10.0)
    return q0


@pytest.mark.parametrize("cost", ["com", "power+com"])
def test_com_term_is_the_final_com_metric_from_a_non_neutral_start(body, flexed_q0, cost):
    """J_com = |x_C(t_f) − x_C(0)|²_horizontal = final_com_sq_m2, and 0 at the start parameters.

    The neutral start's COM sits at x = 0, so only a flexed start shows a term that forgets
    the t = 0 reference ``com0``.
    """
    res = simulate(body, "high", cost, initial_posture=flexed_q0)
    assert res.converged, res.message
    target = rl.target_position(body, "high")
    probe = Problem.create(body, res.controller, target, [ComFinal(), ComIntegral()], [1.0, 1.0],
                           uniform(res.controller.duration_s, res.settings.dt_s))
    assert abs(probe.com0[0]) > 0.05  # the start really is away from x = 0
    metric = res.metrics["final_com_sq_m2"]
    assert metric > 0
    # the value the run reports (evaluate_terms on the 1 ms grid) and the reporting helper
    assert res.cost_terms["com"] == pytest.approx(metric, rel=1e-9)
    j = unweighted_terms(body, res.controller, target, [ComFinal()], res.x, dt_s=res.settings.dt_s)
    assert j["com"] == pytest.approx(metric, rel=1e-9)
    assert evaluate_terms(probe, res.x)["com"] == pytest.approx(metric, rel=1e-9)
    # at the start parameters the posture is held: no COM displacement, final or integrated
    start = evaluate_terms(probe, res.controller.initial_params())
    assert start["com"] <= 1e-24 and start["com_integral"] <= 1e-24, start


def test_the_lambda0_presets_are_the_papers_published_values():
    """The paper's Methods, word for word: "λ₀ was set as 10⁻⁸, 10⁻⁹, 10⁻¹⁰ (for high, middle and low targets) and
    7×10³, 10³, 10² (…) for power and COM term respectively"; the power values read with torques in N·mm (×10⁶ in SI,
    the module docstring)."""
    import re
    from pathlib import Path

    from reachlab.simulation.costs import PAPER_LAMBDA0, paper_lambda0

    published = {"power": {"high": 1e-8, "middle": 1e-9, "low": 1e-10}, "com": {"high": 7e3, "middle": 1e3, "low": 1e2}}
    assert PAPER_LAMBDA0["com"] == published["com"]
    assert PAPER_LAMBDA0["power"] == {t: v * 1e6 for t, v in published["power"].items()}
    assert set(PAPER_LAMBDA0) == {"power", "com"}
    for term, values in PAPER_LAMBDA0.items():
        for target, v in values.items():
            assert paper_lambda0(term, target) == v
    paper = Path(__file__).resolve().parents[2] / ".." / "shared" / "paper" / "000_dbca941926b75cc5.txt"
    if paper.is_file():   # the sentence as published, when the paper is at hand
        text = " ".join(paper.read_text(encoding="utf-8").split())
        assert re.search(r"set as \$10\^\{-8\}\$, \$10\^\{-9\}\$, \$10\^\{-10\}\$ \(for high, middle and low targets\) "
                         r"and \$7\\times10\^3\$, \$10\^3\$, \$10\^2\$", text)
