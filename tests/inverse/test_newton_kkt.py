"""reachlab.inverse.newton_kkt: the exact-Hessian SQP finish of a warm-started inner solve, against SLSQP."""
from __future__ import annotations

import numpy as np
import pytest

from reachlab.errors import ParameterError
from reachlab.inverse import newton_kkt
from reachlab.inverse.newton_kkt import candidate_rows, newton_solve
from reachlab.simulation.kkt import kkt_residual
from reachlab.simulation.problem import hand_error

NEAR = {"power": 0.6, "com": 0.4}


@pytest.fixture(scope="module")
def partial(inner, truth):
    """SLSQP cut short after 50 iterations at w = (0.6, 0.4) from the true weights' solution, and the full SLSQP solve."""
    w = inner.wvec(NEAR)
    short = inner._slsqp(w, truth[0].x, max_iter=50, fallback=False)
    full = inner.solve(NEAR, x0=truth[0].x, polish=False, solver="slsqp")
    assert not short.converged and full.converged  # so the Newton finish has work to do
    return w, short, full


def _active_joints(ip, sol):
    p = ip.rows.n_series
    return sol.error_active, {(int(np.sign(i)), (abs(i) - 1) % p) for i in sol.row_ids if i != 0}


def test_newton_finish_reaches_slsqps_optimum(inner, partial):
    w, short, full = partial
    res = newton_solve(inner, w, short.x)
    assert res is not None and res.converged and res.iterations <= 6
    sol = inner._kkt_point(w, res.x, res)
    f_newton, f_slsqp = float(w @ sol.values), float(w @ full.values)
    assert abs(f_newton - f_slsqp) <= 1e-6 * abs(f_slsqp)
    assert _active_joints(inner, sol) == _active_joints(inner, full)


def test_newton_point_passes_the_independent_kkt_and_feasibility_checks(inner, partial):
    w, short, _ = partial
    x = newton_solve(inner, w, short.x).x
    values, grads = inner.term_gradients(x)
    e, E = hand_error(inner.base, x, jacobian=True)
    o = inner.options
    res, mult = kkt_residual(w @ grads, e, E, inner.rows, x, error_tol=o.error_tol_m, active_tol=o.active_tol,
                             floor=o.kkt_floor)
    assert res <= o.kkt_tol
    assert np.linalg.norm(e) <= o.error_tol_m * (1 + 1e-9) and inner.rows.violation(x) <= o.feas_tol
    assert mult["error"] > 0  # the error bound is active: the hand ends on the 2 mm sphere


def test_solve_with_newton_uses_it_and_agrees_with_slsqp(inner, truth, partial, monkeypatch):
    w, _, full = partial
    monkeypatch.setattr(newton_kkt, "NEWTON_AFTER", 50)
    sol = inner.solve(NEAR, x0=truth[0].x, polish=False, solver="newton")
    assert "Newton-KKT" in sol.message and sol.converged
    assert abs(float(w @ sol.values) - float(w @ full.values)) <= 1e-6 * abs(float(w @ full.values))


def test_candidate_rows_hold_each_joints_least_slack_sample_near_a_bound(inner, partial):
    x = partial[1].x
    ids = set(candidate_rows(inner, x).tolist())
    p = inner.rows.n_series
    s_lo, s_hi = inner.rows.slacks(x)
    for sign, slack in ((1, s_hi), (-1, s_lo)):
        s = slack.reshape(-1, p)
        for j in range(p):
            k = int(np.argmin(s[:, j]))
            assert (sign * (k * p + j + 1) in ids) == (s[k, j] <= 2e-2)


def test_unknown_solver_is_a_parameter_error(inner):
    with pytest.raises(ParameterError, match="solver: expected one of .*'newton'.*got 'ipopt'"):
        inner.solve(NEAR, solver="ipopt")
