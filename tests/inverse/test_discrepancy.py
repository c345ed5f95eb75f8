import dataclasses

import numpy as np
import pytest

from reachlab.errors import ParameterError
from reachlab.inverse.discrepancy import DiscrepancyModel, DiscrepancyWeights, discrepancy, discrepancy_parts


def test_a_simulation_against_itself_is_zero(truth, true_reference):
    parts = discrepancy_parts(truth[1], true_reference)
    assert parts.value == 0.0 and parts.components() == {"angles_rad": 0.0, "hand_m": 0.0, "com_m": 0.0}


def test_model_agrees_with_the_resampled_trajectory(inner, truth, true_reference):
    """D from x at the exact normalised times vs D from the 1 ms trajectory, for a shifted posture."""
    sol, sim = truth
    shifted = dataclass_shift(true_reference, dq=0.01)
    model = DiscrepancyModel(inner.body, inner.ctrl, shifted)
    d_model = model(sol.x, gradient=False)[0]
    d_traj = discrepancy_parts(sim, shifted)
    assert d_model.angles_rad == pytest.approx(0.01, rel=1e-3)
    assert d_model.value == pytest.approx(d_traj.value, rel=1e-4)


def dataclass_shift(ref, *, dq):
    return dataclasses.replace(ref, q_rad=ref.q_rad + dq, hand_m=ref.hand_m + [0.01, 0.0, 0.0],
                               com_m=ref.com_m + [0.0, 0.005, 0.0])


def assert_gradient_matches_central_differences(model, x, *, seed: int, h: float = 1e-6):
    """∂D/∂x along three random directions against central differences of D, to 1e-5 relative."""
    _, g = model(x)
    rng = np.random.default_rng(seed)
    for _ in range(3):
        v = rng.normal(size=x.size)
        fd = (model(x + h * v, gradient=False)[0].value - model(x - h * v, gradient=False)[0].value) / (2 * h)
        assert g @ v == pytest.approx(fd, rel=1e-5)


def test_gradient_matches_central_differences(inner, truth, true_reference):
    model = DiscrepancyModel(inner.body, inner.ctrl, dataclass_shift(true_reference, dq=0.02))
    assert_gradient_matches_central_differences(model, truth[0].x, seed=3)


def test_weights_are_applied_linearly(truth, true_reference):
    ref = dataclass_shift(true_reference, dq=0.01)
    p = discrepancy_parts(truth[1], ref, weights=DiscrepancyWeights(1.0, 0.0, 0.0))
    assert p.value == pytest.approx(p.angles_rad)
    both = discrepancy(truth[1], ref, weights=DiscrepancyWeights(2.0, 3.0, 5.0))
    assert both == pytest.approx(2 * p.angles_rad + 3 * p.hand_m + 5 * p.com_m)


@pytest.mark.parametrize("kwargs", [{"angles_per_rad": -1.0}, {"hand_per_m": float("nan")},
                                    {"angles_per_rad": 0.0, "hand_per_m": 0.0, "com_per_m": 0.0}])
def test_bad_weights_name_the_field(kwargs):
    with pytest.raises(ParameterError, match="DiscrepancyWeights"):
        DiscrepancyWeights(**kwargs)


def test_residual_blocks_reproduce_d_and_their_jacobians(inner, truth, true_reference):
    """D = Σ weight·‖r‖/√count from :meth:`DiscrepancyModel.residuals`; ∂r/∂x against central differences."""
    ref = dataclass_shift(true_reference, dq=0.02)
    model = DiscrepancyModel(inner.body, inner.ctrl, ref)
    x = truth[0].x
    blocks = model.residuals(x)
    total = sum(a * np.linalg.norm(r) / np.sqrt(n) for a, r, _, n in blocks)
    assert total == pytest.approx(model(x, gradient=False)[0].value, rel=1e-12)
    v = np.random.default_rng(5).normal(size=x.size)
    h = 1e-6
    plus, minus = model.residuals(x + h * v), model.residuals(x - h * v)
    for (_, _, J, _), (_, rp, _, _), (_, rm, _, _) in zip(blocks, plus, minus):
        np.testing.assert_allclose(J @ v, (rp - rm) / (2 * h), rtol=1e-5, atol=1e-9)


def _unmeasured(ref, joints=("cervical", "r_wrist", "l_wrist")):
    """``ref`` as the paper's 11 sensors see it: those joints held at 0 in the data and unmeasured."""
    from reachlab.inverse.reference import measured_mask

    seen = measured_mask(joints)
    return dataclasses.replace(ref, q_rad=ref.q_rad * seen, q0_rad=ref.q0_rad * seen, measured=seen)


def test_unmeasured_dofs_are_ignored_and_held_at_zero(inner, truth, true_reference):
    """D does not see the parameters of unmeasured DoFs; the paths are those of the posture with them at 0."""
    sol, sim = truth
    ref = _unmeasured(dataclass_shift(true_reference, dq=0.01))
    assert ref.unmeasured == tuple(f"{j}_{a}" for j in ("cervical", "r_wrist", "l_wrist")
                                   for a in ("flex", "abd", "rot"))
    model = DiscrepancyModel(inner.body, inner.ctrl, ref)
    d, g = model(sol.x)
    wrist = np.zeros((inner.ctrl.n_basis, 36))
    wrist[:, [i for i, n in enumerate(model.problem.body.dof_names) if n.startswith("r_wrist")]] = 0.3
    assert model(sol.x + wrist.ravel(), gradient=False)[0].value == pytest.approx(d.value, rel=1e-14, abs=0)
    assert np.all(g.reshape(inner.ctrl.n_basis, 36)[:, ~ref.measured] == 0.0)
    # the angle RMSE counts the 27 measured DoFs only: each is off by 0.01 rad (where the truth moved them)
    assert d.angles_rad == pytest.approx(0.01, rel=2e-2)
    # the hand path with the wrist at 0: differs from the true (moving-wrist) path by the wrist's lever
    seen_hand = model._evaluate(sol.x, False)[0].hand
    assert 0 < np.max(np.linalg.norm(seen_hand - true_reference.hand_m, axis=1))
    # from a simulation: needs the body; then it is the model's D
    with pytest.raises(ParameterError, match=r"body: required .*cervical_flex"):
        discrepancy_parts(sim, ref)
    assert discrepancy(sim, ref, body=inner.body) == pytest.approx(d.value, rel=1e-12)


def test_gradient_with_unmeasured_dofs_matches_central_differences(inner, truth, true_reference):
    model = DiscrepancyModel(inner.body, inner.ctrl, _unmeasured(dataclass_shift(true_reference, dq=0.02)))
    x = truth[0].x
    assert_gradient_matches_central_differences(model, x, seed=4)
    d = model(x, gradient=False)[0]
    blocks = model.residuals(x)
    assert blocks[0][1].size == 101 * 27 and blocks[0][3] == 101 * 27
    assert sum(w * np.linalg.norm(r) / np.sqrt(c) for w, r, _, c in blocks) == pytest.approx(d.value, rel=1e-12)
