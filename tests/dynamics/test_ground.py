"""reachlab.dynamics.ground: the ankle moment bottom-up (plates) vs top-down (RNEA), COP vs COM.

Analytic cases (static standing), cross-checks of two independent top-down routes (RNEA's root-joint
force and Pinocchio's centroidal momentum rate, and a finite difference of the angular momentum), the
round-off acceptance on synthetic plates, a real two-plate GRF file (OpenSim), and properties."""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import reachlab as rl
from reachlab.body import pinocchio_backend as backend
from reachlab.dynamics import ground
from reachlab.errors import InputShapeError, ParameterError
from reachlab.io import read_mot
from reachlab.io.force_plates import ForcePlate
from tests.conftest import smooth_motion

G = 9.81
GRF_MOT = (Path(__file__).parents[2] / ".." / "shared" / "data" / "opensim-core"
           / "gait10dof18musc_subject01_walk_grf.mot")


@pytest.fixture(scope="module")
def motion():
    """A smooth whole-body motion with its exact derivatives, 1 s at 500 Hz."""
    t = np.linspace(0.0, 1.0, 501)
    return (t, *smooth_motion(36, t, seed=11, amplitude=0.2))


def _feet(body):
    return ground.feet_mass_properties(body)


def test_bottom_up_equals_top_down_to_round_off(body, motion):
    """Acceptance: plates synthesised from the model give back the model's ankle moment (and force)."""
    t, q, qd, qdd = motion
    split = 0.5 + 0.3 * np.sin(2 * np.pi * t)   # the load shifts between the feet
    plates = ground.model_ground_reactions(body, q, qd, qdd, split=split, stance_width_m=0.25)
    top = ground.top_down_ankle_wrench(body, q, qd, qdd)
    m_f, c_f = _feet(body)
    bottom = ground.bottom_up_ankle_moment(plates, ground.ankle_position_m(body), foot_mass_kg=m_f, foot_com_m=c_f)
    scale = np.abs(top.moment_Nm).max()
    assert scale > 50.0  # a real load, not a trivially small one
    np.testing.assert_allclose(bottom, top.moment_Nm, rtol=0, atol=1e-12 * scale * 100)
    np.testing.assert_allclose(ground.total_ground_force(plates) + [0, 0, -m_f * G], top.force_N, atol=1e-9)
    # each plate's COP lies on the floor, the two stance_width_m apart, loads split as asked
    left, right = plates
    np.testing.assert_allclose(left.cop_m[:, 2], 0.0)
    np.testing.assert_allclose(left.cop_m[:, 1] - right.cop_m[:, 1], 0.25)
    np.testing.assert_allclose(left.grf_N[:, 2] / (left.grf_N[:, 2] + right.grf_N[:, 2]), split)
    np.testing.assert_allclose(left.free_moment_Nm[:, :2], 0.0)


def test_static_standing_moment_is_com_lever_times_weight(body):
    """Standing still: the feet hold the model's weight, N_A = (G − A) × (M g ẑ), whatever the posture.

    The plates are built by hand: the whole-body COP (model + feet) under the whole-body COM."""
    rng = np.random.default_rng(4)
    q = rng.uniform(-0.3, 0.3, (5, 36))
    z = np.zeros_like(q)
    com = rl.inverse_dynamics(body, q, z, z).com
    ankle = ground.ankle_position_m(body)
    m, (m_f, c_f) = body.total_mass_kg, _feet(body)
    expected = np.cross(com - ankle, [0.0, 0.0, m * G])
    cop = (m * com + m_f * c_f) / (m + m_f)
    cop[:, 2] = 0.0
    share = np.array([0.7, 0.3])
    plates = [ground.PlateSignals(n, np.tile([0.0, 0.0, s * (m + m_f) * G], (5, 1)), cop + [0, dy, 0], np.zeros((5, 3)))
              for n, s, dy in (("left", share[0], 0.3 * 0.1), ("right", share[1], -0.7 * 0.1))]
    bottom = ground.bottom_up_ankle_moment(plates, ankle, foot_mass_kg=m_f, foot_com_m=c_f)
    np.testing.assert_allclose(bottom, expected, atol=1e-9)
    np.testing.assert_allclose(ground.top_down_ankle_moment(body, q, z, z), expected, atol=1e-9)
    assert np.abs(expected[:, :2]).max() > 5.0 and np.allclose(expected[:, 2], 0.0)
    # and the synthetic plates of the same posture put the net COP under the whole-body COM
    synth = ground.model_ground_reactions(body, q, z, z)
    np.testing.assert_allclose(ground.cop_combined(synth)[:, :2], cop[:, :2], atol=1e-12)
    whole = ground.com_with_feet(com, model_mass_kg=m, foot_mass_kg=m_f, foot_com_m=c_f)
    np.testing.assert_allclose(ground.cop_com_distance(synth, whole), 0.0, atol=1e-12)


def test_rnea_ankle_torques_are_the_projection_on_the_ankle_axes(body, motion):
    """τ_ankle (rigid-body part, anatomical order) = axesᵀ-projection of the world root moment."""
    _, q, qd, qdd = motion
    wrench = ground.top_down_ankle_wrench(body, q, qd, qdd)
    res = rl.inverse_dynamics(body, q, qd, qdd)
    np.testing.assert_allclose(wrench.projected(), res.tau_active[:, :3], atol=1e-10)
    # the viscoelastic term is not part of it
    assert np.abs(res.tau[:, :3] - wrench.projected()).max() > 1.0
    # the axes are unit vectors and, in neutral, flexion is about y, ab/adduction about x, rotation about z
    np.testing.assert_allclose(np.linalg.norm(wrench.axes, axis=2), 1.0)
    neutral = ground.top_down_ankle_wrench(body, *(np.zeros((1, 36)),) * 3).axes[0]
    np.testing.assert_allclose(np.abs(neutral), np.eye(3)[[1, 0, 2]], atol=1e-12)


def test_momentum_route_agrees_with_rnea(body, motion):
    """dL_G/dt + (G − A) × M (a_G − g) (centroidal momentum rate) = RNEA's root moment."""
    _, q, qd, qdd = motion
    a = ground.ankle_moment_from_momentum(body, q, qd, qdd)
    b = ground.top_down_ankle_moment(body, q, qd, qdd)
    np.testing.assert_allclose(a, b, atol=1e-9 * np.abs(b).max())


def test_finite_difference_of_angular_momentum_about_the_ankle(body, motion):
    """N_A = d/dt L_A − (G − A) × M g with L_A = L_G + (G − A) × M v_G, differentiated numerically."""
    t, q, qd, qdd = motion
    data = backend.create_data(body.model)
    com, h, _ = backend.centroidal_momentum(body.model, data, body.to_tree(q), body.to_tree(qd))
    ankle = ground.ankle_position_m(body)
    m = backend.total_mass(body.model)
    lin, ang = h[:, :3], h[:, 3:]
    np.testing.assert_allclose(lin[1:-1], m * np.gradient(com, t, axis=0)[1:-1], atol=1e-3 * np.abs(lin).max())
    l_ankle = ang + np.cross(com - ankle, lin)
    dl = (l_ankle[2:] - l_ankle[:-2]) / (t[2:] - t[:-2])[:, None]
    expected = dl - np.cross(com[1:-1] - ankle, [0.0, 0.0, -m * G])
    wrench = ground.top_down_ankle_wrench(body, q, qd, qdd)
    np.testing.assert_allclose(wrench.moment_Nm[1:-1], expected, atol=1e-3 * np.abs(expected).max())
    np.testing.assert_allclose(wrench.force_N[1:-1, 2], m * G + (lin[2:, 2] - lin[:-2, 2]) / (t[2:] - t[:-2]),
                               atol=1e-3 * m * G)


def test_feet_mass_properties_complete_the_subject(male_body, body):
    """Model (12 segments) + both feet = the subject's mass (de Leva's fractions sum to 100 %)."""
    m_f, c_f = ground.feet_mass_properties(male_body)
    assert m_f == pytest.approx(2 * 0.0137 * 70.0)
    assert male_body.total_mass_kg + m_f == pytest.approx(70.0, rel=1e-9)
    m_mixed, _ = ground.feet_mass_properties(body)
    assert body.total_mass_kg + m_mixed == pytest.approx(68.59, rel=2e-4)
    # COM ahead of the ankle (de Leva's 44 % of the foot from the heel, the ankle at 25 %), below it
    foot = 0.2581 * 1.75 / 1.741
    ankle = ground.ankle_position_m(male_body)
    np.testing.assert_allclose(c_f - ankle, [(0.4415 - 0.25) * foot, 0.0, -0.5 * ankle[2]], atol=1e-12)
    with pytest.raises(ParameterError, match="ankle_from_heel_frac"):
        ground.feet_mass_properties(male_body, ankle_from_heel_frac=1.5)


def _plate(name, fz, cop, n=4):
    return ground.PlateSignals(name, np.tile([0.0, 0.0, fz], (n, 1)).astype(float), np.tile(cop, (n, 1)).astype(float),
                               np.zeros((n, 3)))


def test_cop_combined_is_the_vertical_force_weighted_mean():
    a = _plate("a", 300.0, [0.1, 0.1, 0.0])
    b = _plate("b", 100.0, [0.5, -0.3, 0.0])
    np.testing.assert_allclose(ground.cop_combined([a, b])[0], [0.2, 0.0, 0.0])
    unloaded = ground.PlateSignals("c", np.zeros((4, 3)), np.full((4, 3), np.nan), np.full((4, 3), np.nan))
    np.testing.assert_allclose(ground.cop_combined({"a": a, "c": unloaded}), a.cop_m)
    assert np.isnan(ground.cop_combined([unloaded])).all()
    # an unloaded plate adds nothing to the moment either
    ankle = np.array([0.0, 0.0, 0.07])
    kw = {"foot_mass_kg": 0.0, "foot_com_m": ankle}
    np.testing.assert_allclose(ground.bottom_up_ankle_moment([a, unloaded], ankle, **kw),
                               ground.bottom_up_ankle_moment([a], ankle, **kw))


def test_bad_plates_are_rejected(body):
    ankle = ground.ankle_position_m(body)
    kw = {"foot_mass_kg": 1.0, "foot_com_m": ankle}
    loaded_nan = ground.PlateSignals("left", np.tile([0, 0, 400.0], (4, 1)), np.full((4, 3), np.nan), np.zeros((4, 3)))
    with pytest.raises(ParameterError, match=r"'left' sample 0: expected a finite COP.*400\.0 N"):
        ground.bottom_up_ankle_moment([loaded_nan], ankle, **kw)
    with pytest.raises(InputShapeError, match=r"'b' grf_N: expected shape \(4, 3\)"):
        ground.bottom_up_ankle_moment([_plate("a", 1.0, [0, 0, 0]), _plate("b", 1.0, [0, 0, 0], n=5)], ankle, **kw)
    t = np.linspace(0, 1, 4)
    fp = [ForcePlate(n, t + dt, np.ones((4, 3)), np.zeros((4, 3)), np.zeros((4, 3)))
          for n, dt in (("1", 0), ("2", 0.1))]
    with pytest.raises(ParameterError, match=r"'2': expected the time base of plate '1'.*resampled"):
        ground.bottom_up_ankle_moment(fp, ankle, **kw)
    with pytest.raises(ParameterError, match="plates: expected one or more force plates"):
        ground.cop_combined([])
    with pytest.raises(ParameterError, match="foot_mass_kg"):
        ground.bottom_up_ankle_moment(fp[:1], ankle, foot_mass_kg=-1.0, foot_com_m=ankle)
    z = np.zeros((3, 36))
    with pytest.raises(ParameterError, match=r"split: expected a fraction in \[0, 1\]"):
        ground.model_ground_reactions(body, z, z, z, split=1.2)
    weightless = rl.build_body(body.subject, gravity_m_s2=0.0)
    with pytest.raises(ParameterError, match="positive vertical ground force, got 0.0 N at sample 0"):
        ground.model_ground_reactions(weightless, z, z, z)
    with pytest.raises(InputShapeError, match=r"qd: expected shape \(T, 36\)|qd: expected shape"):
        ground.top_down_ankle_wrench(body, z, z[:, :30], z)


@settings(max_examples=40, deadline=None)
@given(shift=st.lists(st.floats(-5, 5), min_size=3, max_size=3),
       seed=st.integers(0, 2**16), n_plates=st.integers(1, 3))
def test_moment_does_not_depend_on_the_lab_origin(shift, seed, n_plates):
    """Moving the plates, the ankle and the feet by one vector leaves the moment about the ankle unchanged."""
    rng = np.random.default_rng(seed)
    plates = [ground.PlateSignals(str(k), rng.normal(0, 200, (6, 3)) + [0, 0, 300], rng.normal(0, 0.2, (6, 3)),
                                  rng.normal(0, 5, (6, 3))) for k in range(n_plates)]
    ankle, foot = rng.normal(0, 0.1, 3), rng.normal(0, 0.1, 3)
    d = np.array(shift)
    moved = [ground.PlateSignals(p.name, p.grf_N, p.cop_m + d, p.free_moment_Nm) for p in plates]
    a = ground.bottom_up_ankle_moment(plates, ankle, foot_mass_kg=2.0, foot_com_m=foot)
    b = ground.bottom_up_ankle_moment(moved, ankle + d, foot_mass_kg=2.0, foot_com_m=foot + d)
    np.testing.assert_allclose(a, b, atol=1e-9 * (1 + np.abs(a).max()))
    # splitting one plate into two at the same COP changes nothing
    p = plates[0]
    halves = [ground.PlateSignals(n, f * p.grf_N, p.cop_m, f * p.free_moment_Nm) for n, f in (("x", 0.4), ("y", 0.6))]
    np.testing.assert_allclose(ground.bottom_up_ankle_moment(halves, ankle, foot_mass_kg=0.0, foot_com_m=foot),
                               ground.bottom_up_ankle_moment([p], ankle, foot_mass_kg=0.0, foot_com_m=foot), atol=1e-9)


def _opensim_plates():
    """The two plates of OpenSim's walking GRF file, axes mapped to x anterior, y left, z up."""
    if not GRF_MOT.is_file():
        pytest.skip(f"real force-plate file absent: {GRF_MOT}")
    mot = read_mot(GRF_MOT)
    c = mot.columns

    def vec(prefix):   # OpenSim (x forward, y up, z right) → (x, -z, y)
        return np.column_stack([c[f"{prefix}x"], -c[f"{prefix}z"], c[f"{prefix}y"]]).astype(float)

    return [ForcePlate(name, mot.time_s, vec(f"{p}ground_force_v"), vec(f"{p}ground_force_p"),
                       vec(f"{p}ground_torque_")) for name, p in (("right", ""), ("left", "1_"))]


def test_real_two_plate_file():
    """OpenSim's walking GRFs: the net COP lies between the plates' COPs, weighted by their loads."""
    plates = _opensim_plates()
    both = np.all([p.grf_N[:, 2] > 50 for p in plates], axis=0)
    assert both.sum() > 50 and (~both).sum() > 50   # double and single support in the file
    cop = ground.cop_combined(plates)[both]
    a, b = (p.cop_m[both] for p in plates)
    w = plates[0].grf_N[both, 2] / (plates[0].grf_N[both, 2] + plates[1].grf_N[both, 2])
    np.testing.assert_allclose(cop[:, :2], (w[:, None] * a + (1 - w[:, None]) * b)[:, :2], atol=1e-12)
    seg = b[:, :2] - a[:, :2]
    frac = np.einsum("ij,ij->i", cop[:, :2] - a[:, :2], seg) / np.einsum("ij,ij->i", seg, seg)
    assert np.all((frac > -1e-9) & (frac < 1 + 1e-9))
    # the moment about any point is finite and translating the frame leaves it unchanged
    ankle = np.array([0.6, 0.0, 0.08])
    kw = {"foot_mass_kg": 2.0, "foot_com_m": ankle + [0.05, 0, -0.04]}
    m = ground.bottom_up_ankle_moment(plates, ankle, **kw)
    assert np.isfinite(m).all() and np.abs(m).max() > 50.0


def test_root_wrench_equals_pinocchio_joint_placements_sample_by_sample(body, motion):
    """The batched orientations of the root coordinates equal Pinocchio's own ``liMi`` products, and the
    wrench equals ``data.f[1]`` rotated by ``liMi[1]``, sample by sample."""
    import pinocchio as pin

    _, q, qd, qdd = motion
    model = body.model
    data = model.createData()
    Q, V, A = ground._motion(body, q[::50], qd[::50], qdd[::50])
    force, moment, axes = backend.root_wrench(model, data, Q, V, A, n_axes=3)
    for t in range(Q.shape[0]):
        pin.rnea(model, data, Q[t], V[t], A[t])
        placement = data.liMi[1]
        rot = placement.rotation.copy()
        np.testing.assert_allclose(force[t], rot @ data.f[1].linear, rtol=0, atol=1e-9)
        np.testing.assert_allclose(moment[t], rot @ data.f[1].angular, rtol=0, atol=1e-9)
        for k in range(3):
            col = ("X", "Y", "Z").index(model.joints[k + 1].shortname()[-1])
            np.testing.assert_allclose(axes[t, k], placement.rotation[:, col], rtol=0, atol=1e-12)
            if k < 2:
                placement = placement * data.liMi[k + 2]
