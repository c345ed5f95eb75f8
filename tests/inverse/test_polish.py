"""reachlab.inverse.polish: Newton iterations on the active-set KKT equations, on orthonormal rows."""
import numpy as np
import pytest

from reachlab.inverse.implicit import InnerProblem
from reachlab.inverse.polish import orthonormal_rows, polish_solution


def test_orthonormal_rows_span_the_rows_and_refactor_them():
    rng = np.random.default_rng(0)
    A = rng.normal(size=(4, 9))
    A[1] = A[0] + 1e-7 * rng.normal(size=9)   # nearly parallel, as rows at t_f and just before
    Q, R = orthonormal_rows(A)
    np.testing.assert_allclose(Q @ Q.T, np.eye(4), atol=1e-12)
    np.testing.assert_allclose(R.T @ Q, A, atol=1e-12)
    assert orthonormal_rows(np.zeros((0, 9)))[0].shape == (0, 9)


def test_polish_takes_an_slsqp_point_to_a_tight_kkt_point(body):
    """Only the error bound active (ranges widened): the SLSQP point (KKT ~1e-6) polished to < 1e-10, with
    the Hessian kept for the hypergradient; a polished point no better than the start is not accepted."""
    ip = InnerProblem(body, "middle", ("power", "com"), duration_s=0.575, range_margin_rad=3.0)
    w = np.array([0.6, 0.4])
    rough = ip.solve(dict(zip(ip.terms, w)), polish=False)
    assert not rough.polished and rough.kkt_residual > 1e-9
    tight = polish_solution(ip, w, rough)
    assert tight.polished and tight.kkt_residual < 1e-10 and tight.hessian.shape == (72, 72)
    assert np.linalg.norm(tight.x - rough.x) < 1e-3 * np.linalg.norm(rough.x)
    again = polish_solution(ip, w, tight)
    assert again.kkt_residual == pytest.approx(tight.kkt_residual, abs=1e-12)
