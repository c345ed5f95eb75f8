"""The tie-break: among the minimisers of a flat problem, one answer whatever the start."""
import numpy as np

from reachlab.simulation.simulate import simulate
from reachlab.vocabulary import DOF_NAMES
from tests.simulation.test_uniqueness import FREE, Angles

EVERY = np.arange(len(DOF_NAMES))
NOISE = dict(start_noise_rad=1e-2, formulation="constrained", lambda0=1.0)


def _head(body, start, tie_break):
    return simulate(body, "high", [Angles(EVERY[EVERY != FREE], "angles_but_head")], start=start,
                    tie_break=tie_break, **NOISE)


def _head_params(r):
    per_dof = r.x.size // len(DOF_NAMES)
    return r.x.reshape(per_dof, len(DOF_NAMES))[:, FREE]


def test_without_tie_break_the_ignored_parameters_stay_where_the_start_put_them(body):
    a, b = _head(body, 1, "none"), _head(body, 2, "none")
    assert a.converged and b.converged and a.row()["tie_break"] == "none"
    assert np.abs(_head_params(a) - _head_params(b)).max() > 1e-3


def test_nearest_start_puts_them_at_the_paper_start_from_any_start(body):
    got = [_head(body, k, "nearest_start") for k in (1, 2)]
    x0 = got[0].controller.initial_params().reshape(-1, len(DOF_NAMES))[:, FREE]
    for r in got:
        assert r.converged and r.row()["tie_break"] == "nearest_start" and not r.unique  # the stated cost is flat
        np.testing.assert_allclose(_head_params(r), x0, atol=1e-6)
    np.testing.assert_allclose(got[0].x, got[1].x, atol=1e-5)
    untied = _head(body, 1, "none")        # the cost is as low as without the tie-break
    assert got[0].metrics["weighted_cost"] <= untied.metrics["weighted_cost"] + 1.5e-6  # + the stated slack 1e-6


def test_least_power_picks_one_min_com_posture_from_different_starts(body):
    got = [simulate(body, "middle", "com", start=k, tie_break="least_power", start_noise_rad=1e-2,
                    formulation="constrained") for k in (0, 1)]
    untied = [simulate(body, "middle", "com", start=k, tie_break="none", start_noise_rad=1e-2,
                       formulation="constrained") for k in (0, 1)]
    p = [r.metrics["total_power_sq_J2"] for r in got]
    assert all(r.converged and r.row()["tie_break"] == "least_power" for r in got)
    assert abs(p[0] - p[1]) <= 1e-3 * p[0]
    assert p[0] < min(r.metrics["total_power_sq_J2"] for r in untied)   # the least of the minimisers
    assert all(r.metrics["final_com_sq_m2"] <= 1e-6 / r.lambda0["com"] * 1.001 for r in got)  # within the slack


def test_a_unique_optimum_and_the_paper_formulation_are_left_alone(body):
    tied, untied = (simulate(body, "high", "power+com", formulation="constrained", tie_break=t)
                    for t in ("least_power", "none"))
    assert tied.row()["tie_break"] == "none" and np.array_equal(tied.x, untied.x)
    paper = simulate(body, "high", "com", tie_break="least_power")
    assert paper.row()["tie_break"] == "none" and not paper.unique
