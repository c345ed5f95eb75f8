"""Physics checks of the inverse dynamics (analytic answers and cross-checks)."""
import numpy as np
import pytest
from scipy.integrate import simpson

import reachlab as rl
from reachlab.body import forward_kinematics as forward
from reachlab.body import pinocchio_backend as backend
from tests.conftest import smooth_motion

G = 9.81


def _rigid_body_about_ankle(body):
    """Mass, COM height above the ankle and inertia about the ankle's y axis, neutral posture."""
    z = np.zeros((1, 36))
    coms = forward.segment_coms(body, z)[0]
    ankle = body.segments[0].offset_m
    m = np.array([s.mass_kg for s in body.segments])
    r = coms - ankle
    inertia = sum(s.inertia_kgm2[1] + s.mass_kg * (ri[0] ** 2 + ri[2] ** 2) for s, ri in zip(body.segments, r))
    return m.sum(), (m @ r[:, 2]) / m.sum(), inertia


def test_ankle_only_is_inverted_pendulum(body):
    """Only ankle flexion moving: the whole body is a rigid inverted pendulum on the ankle.

    θ is the anatomical ankle angle (foot relative to shank, plantarflexion positive), so the
    body leans back by θ and gravity's moment about the ankle is -m g l sin θ:
    τ = I θ̈ − m g l sin θ + K θ + B θ̇.
    """
    t = np.linspace(0, 1, 201)
    theta = 0.3 * np.sin(2 * np.pi * t)
    thd = 0.3 * 2 * np.pi * np.cos(2 * np.pi * t)
    thdd = -0.3 * (2 * np.pi) ** 2 * np.sin(2 * np.pi * t)
    q = np.zeros((t.size, 36)); qd = np.zeros_like(q); qdd = np.zeros_like(q)
    q[:, 0], qd[:, 0], qdd[:, 0] = theta, thd, thdd
    res = rl.inverse_dynamics(body, q, qd, qdd)
    m, l, inertia = _rigid_body_about_ankle(body)
    expected = inertia * thdd - m * G * l * np.sin(theta) + body.stiffness[0] * theta + body.damping[0] * thd
    np.testing.assert_allclose(res.tau[:, 0], expected, rtol=1e-9, atol=1e-9)
    # the body leans back for positive θ: COM moves posterior
    assert res.com[50, 0] < 0


def test_static_rnea_equals_gravity_from_potential(body):
    """RNEA with q̇ = q̈ = 0 equals ∂V/∂q, V computed independently from segment COM heights."""
    rng = np.random.default_rng(1)
    q0 = rng.uniform(-0.4, 0.4, 36)
    z = np.zeros((1, 36))
    res = rl.inverse_dynamics(body, q0[None], z, z)
    masses = np.array([s.mass_kg for s in body.segments])

    def potential(q):
        return G * forward.segment_coms(body, q[None])[0, :, 2] @ masses

    h = 1e-6
    grad = np.array([(potential(q0 + h * e) - potential(q0 - h * e)) / (2 * h) for e in np.eye(36)])
    np.testing.assert_allclose(res.tau_active[0], grad, atol=1e-6 * np.abs(grad).max())
    # and Pinocchio's own generalized gravity agrees (tree coordinates mapped back)
    data = backend.create_data(body.model)
    g_tree = backend.gravity_torque(body.model, data, body.to_tree(q0[None]))
    np.testing.assert_allclose(body.from_tree(g_tree)[0], res.tau_active[0], atol=1e-10)


def test_energy_balance(body):
    """∫ Σ (τ − τ_passive)·q̇ dt = ΔKE + ΔPE within 0.5 % for a smooth random motion."""
    t = np.linspace(0, 1.0, 2001)
    q, qd, qdd = smooth_motion(36, t, seed=3)
    res = rl.inverse_dynamics(body, q, qd, qdd)
    work = simpson((res.tau_active * qd).sum(axis=1), x=t)
    data = backend.create_data(body.model)
    ke, pe = backend.energies(body.model, data, body.to_tree(q), body.to_tree(qd))
    delta = (ke[-1] - ke[0]) + (pe[-1] - pe[0])
    assert abs(delta) > 1.0  # the test motion does real work
    assert abs(work - delta) <= 0.005 * abs(delta)
    # and at every intermediate time, not only at the end
    from scipy.integrate import cumulative_simpson
    cum = cumulative_simpson((res.tau_active * qd).sum(axis=1), x=t, initial=0.0)
    np.testing.assert_allclose(cum, (ke - ke[0]) + (pe - pe[0]), atol=0.005 * abs(delta))


def test_com_is_mass_weighted_segment_coms(body):
    rng = np.random.default_rng(2)
    q = rng.uniform(-0.5, 0.5, (7, 36))
    z = np.zeros_like(q)
    res = rl.inverse_dynamics(body, q, z, z)
    masses = np.array([s.mass_kg for s in body.segments])
    coms = forward.segment_coms(body, q)
    np.testing.assert_allclose(res.com, np.einsum("s,tsi->ti", masses, coms) / masses.sum(), atol=1e-12)
    # and equals Pinocchio's own centre of mass of the same model
    data = backend.create_data(body.model)
    pin_com, _ = backend.com_and_jacobian(body.model, data, body.to_tree(q))
    np.testing.assert_allclose(res.com, pin_com, atol=1e-12)
    _, pin_com2 = backend.rnea_com(body.model, data, body.to_tree(q), z, z)
    np.testing.assert_allclose(res.com, pin_com2, atol=1e-12)


def _mirror(body):
    """Matrix mapping a motion to its left/right mirror image (y → −y)."""
    names = body.dof_names
    M = np.zeros((36, 36))
    for i, n in enumerate(names):
        joint, ax = n.rsplit("_", 1)
        other = {"r_": "l_", "l_": "r_"}.get(joint[:2], "") + joint[2:] if joint[:2] in ("r_", "l_") else joint
        M[names.index(f"{other}_{ax}"), i] = 1.0 if ax == "flex" else -1.0
    return M


def test_mirrored_arm_motion_gives_mirrored_moments(body):
    t = np.linspace(0, 0.6, 121)
    q, qd, qdd = smooth_motion(36, t, seed=5, amplitude=0.8)
    arms = np.array([n[:2] in ("r_", "l_") for n in body.dof_names])
    q[:, ~arms] = qd[:, ~arms] = qdd[:, ~arms] = 0.0
    M = _mirror(body)
    a = rl.inverse_dynamics(body, q, qd, qdd)
    b = rl.inverse_dynamics(body, q @ M.T, qd @ M.T, qdd @ M.T)
    np.testing.assert_allclose(b.tau, a.tau @ M.T, atol=1e-9)
    np.testing.assert_allclose(b.com[:, 1], -a.com[:, 1], atol=1e-12)


def test_power_and_passive(body):
    t = np.linspace(0, 0.5, 51)
    q, qd, qdd = smooth_motion(36, t, seed=6)
    res = rl.inverse_dynamics(body, q, qd, qdd)
    np.testing.assert_allclose(res.tau_passive, q * body.stiffness + qd * body.damping)
    np.testing.assert_allclose(res.power, res.tau * qd)
    np.testing.assert_allclose(res.total_abs_power, np.abs(res.tau * qd).sum(axis=1))
    np.testing.assert_allclose(res.hand, res.landmark("r_fingertip"))


def test_differentiate_polynomial():
    t = np.linspace(0, 1, 1001)
    x = np.stack([t**3, 2 * t**2], axis=1)
    v = rl.differentiate(x, dt=t[1] - t[0])
    np.testing.assert_allclose(v[:, 0], 3 * t**2, atol=1e-5)
    a = rl.differentiate(x, dt=t[1] - t[0], order=2)
    np.testing.assert_allclose(a[:, 1], 4.0, rtol=1e-5)  # every sample, edges included
    j = rl.differentiate(x, dt=t[1] - t[0], order=3)
    np.testing.assert_allclose(j[:, 0], 6.0, rtol=1e-4)
    # short signals fall back to central differences
    np.testing.assert_allclose(rl.differentiate(x[:5, :1] * 0 + t[:5, None], dt=t[1], order=1), 1.0)


@pytest.mark.parametrize("shape_q, word", [((10, 35), r"q: expected shape \(T, 36\), got \(10, 35\)"),
                                           ((36,), "q: expected shape")])
def test_bad_shapes(body, shape_q, word):
    with pytest.raises(rl.ReachlabError, match=word):
        rl.inverse_dynamics(body, np.zeros(shape_q), np.zeros((10, 36)), np.zeros((10, 36)))


def test_mismatched_and_nonfinite(body):
    z = np.zeros((10, 36))
    with pytest.raises(rl.ReachlabError, match=r"qd: expected shape \(10, 36\), got \(9, 36\)"):
        rl.inverse_dynamics(body, z, np.zeros((9, 36)), z)
    bad = z.copy(); bad[3, 7] = np.nan
    with pytest.raises(rl.ReachlabError, match=r"qdd: expected finite values, got nan at index \(3, 7\)"):
        rl.inverse_dynamics(body, z, z, bad)
    bad[3, 7] = np.inf
    with pytest.raises(ValueError, match="q: expected finite"):
        rl.inverse_dynamics(body, bad, z, z)


def _straightforward_inverse_dynamics(body, q, qd, qdd):
    """Per sample, Pinocchio only: RNEA, frame placements and centre of mass, mapped with the signed
    permutation matrix P (q_tree = P q, τ = Pᵀ τ_tree) — no batching, no vectorised kinematics."""
    import pinocchio as pin
    model, data, P = body.model, body.model.createData(), body.tree_matrix
    ids = [body.frame_ids[n] for n in body.landmark_names]
    n = q.shape[0]
    tau, com, lm = np.empty((n, 36)), np.empty((n, 3)), np.empty((n, len(ids), 3))
    for t in range(n):
        qt = P @ q[t]
        rigid = pin.rnea(model, data, qt, P @ qd[t], P @ qdd[t])
        tau[t] = P.T @ rigid + body.stiffness * q[t] + body.damping * qd[t]
        pin.framesForwardKinematics(model, data, qt)
        lm[t] = [data.oMf[i].translation for i in ids]
        com[t] = pin.centerOfMass(model, data, qt)
    return tau, com, lm


def test_equals_straightforward_per_sample_computation(body):
    """Random states: τ, power, Σ|power|, COM, hand and landmarks to 1e-12 relative."""
    rng = np.random.default_rng(11)
    q, qd, qdd = rng.uniform(-1.2, 1.2, (37, 36)), rng.uniform(-3, 3, (37, 36)), rng.uniform(-20, 20, (37, 36))
    res = rl.inverse_dynamics(body, q, qd, qdd)
    tau, com, lm = _straightforward_inverse_dynamics(body, q, qd, qdd)

    def close(got, ref):
        np.testing.assert_allclose(got, ref, rtol=0, atol=1e-12 * np.abs(ref).max())

    close(res.tau, tau)
    close(res.tau_passive, body.stiffness * q + body.damping * qd)
    close(res.power, tau * qd)
    close(res.total_abs_power, np.abs(tau * qd).sum(axis=1))
    close(res.com, com)
    close(res.landmarks, lm)
    close(res.hand, lm[:, body.landmark_names.index(body.end_effector)])
    # and a single sample goes through the same path
    one = rl.inverse_dynamics(body, q[5:6], qd[5:6], qdd[5:6])
    close(one.tau, tau[5:6])
    close(one.landmarks, lm[5:6])
