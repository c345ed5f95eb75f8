"""reachlab.inverse.outer_search: the KKT residual on the simplex, the model gradient, the start points."""
import numpy as np
import pytest

from reachlab.inverse.outer_search import model_gradient, model_step, simplex_kkt
from reachlab.inverse.weight_fit import _start_points


@pytest.mark.parametrize("w, g, expected", [
    ([0.3, 0.7], [0.2, 0.2], 0.0),            # interior, gradient along Σw: stationary
    ([0.5, 0.5], [1.0, 0.0], 0.5),            # interior, D falls towards the second term
    ([1.0, 0.0], [0.0, 1.0], 0.0),            # at a vertex, D rises away from it: KKT holds
    ([1.0, 0.0], [1.0, 0.0], 1.0),            # at a vertex, D falls away from it
    ([0.5, 0.5, 0.0], [0.1, 0.1, 0.4], 0.0),  # on an edge, the third term would raise D
    ([0.5, 0.5, 0.0], [0.1, 0.1, -0.2], 0.3),  # … or lower it
])
def test_simplex_kkt_is_the_largest_violation(w, g, expected):
    assert simplex_kkt(w, g) == pytest.approx(expected, abs=1e-12)


def test_kkt_of_a_quadratic_minimum_over_the_simplex():
    """D = ‖w − c‖² with c outside the simplex: its minimiser is the projection of c, where the residual is 0,
    and nowhere else on a grid of the simplex."""
    c = np.array([0.9, 0.5, -0.3])
    from reachlab.inverse.outer_search import project_simplex, simplex_grid

    w_star = project_simplex(c)
    assert simplex_kkt(w_star, 2 * (w_star - c)) < 1e-12
    assert all(simplex_kkt(w, 2 * (w - c)) > 1e-3 for w in simplex_grid(3, 0.1) if np.abs(w - w_star).max() > 0.05)


def test_model_gradient_is_the_model_slope():
    """The Gauss-Newton model's gradient at δ = 0 against its central differences."""
    rng = np.random.default_rng(3)
    blocks = []
    for a, count in ((1.0, 30), (2.0, 10)):
        J, r = rng.normal(size=(count, 3)), rng.normal(size=count)
        blocks.append((a, J.T @ J, J.T @ r, float(r @ r), count))

    def phi(d):
        return sum(a * np.sqrt((rr + 2 * d @ Jr + d @ JJ @ d) / count) for a, JJ, Jr, rr, count in blocks)
    g, h = model_gradient(blocks, 3), 1e-6
    fd = [(phi(h * e) - phi(-h * e)) / (2 * h) for e in np.eye(3)]
    assert np.allclose(g, fd, rtol=1e-6)
    d, predicted = model_step(blocks, np.full(3, 1 / 3), 0.1)
    assert abs(d.sum()) < 1e-12 and predicted >= 0


def test_start_points_are_distinct_and_include_equal_weights():
    ranking = [(0.1, np.array([0.5, 0.5, 0.0])), (0.2, np.array([1.0, 0.0, 0.0])), (0.3, np.array([0.5, 0.0, 0.5]))]
    pts = _start_points(ranking, 3, 3, None)
    assert [p.tolist() for p in pts] == [[0.5, 0.5, 0.0], [1.0, 0.0, 0.0], [1 / 3, 1 / 3, 1 / 3]]
    # two terms: equal weights is a grid point, so two distinct starts
    two = _start_points([(0.1, np.array([0.5, 0.5])), (0.2, np.array([1.0, 0.0]))], 2, 3, None)
    assert [p.tolist() for p in two] == [[0.5, 0.5], [1.0, 0.0]]
    assert [p.tolist() for p in _start_points(ranking, 3, 3, [0.2, 0.8, 0.0])] == [[0.2, 0.8, 0.0]]
    assert [p.tolist() for p in _start_points(ranking, 3, 1, None)] == [[0.5, 0.5, 0.0]]  # one start: the grid's best
    assert [p.tolist() for p in _start_points([], 3, 3, None)] == [[1 / 3, 1 / 3, 1 / 3]]
