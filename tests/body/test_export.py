"""reachlab.body.export: URDF read back by Pinocchio and MJCF run by MuJoCo give reachlab's model.

Reference values come from reachlab's own model (Pinocchio RNEA + K·q + B·q̇, forward kinematics);
the second engine (MuJoCo ``mj_inverse``) knows nothing of reachlab except the exported file.
"""
import re
import xml.etree.ElementTree as ET

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import reachlab as rl
from reachlab.body import export
from reachlab.body.forward_kinematics import landmark_positions
from reachlab.vocabulary import DOF_NAMES

N_STATES = 50


@pytest.fixture(scope="module")
def body():
    return rl.build_body(rl.Subject(70.0, 1.75, "male"))


def random_states(body, n, seed):
    """q strictly inside Table 1's ranges, q̇ ±3 rad/s, q̈ ±30 rad/s² (anatomical order)."""
    rng = np.random.default_rng(seed)
    mid, half = (body.upper + body.lower) / 2, (body.upper - body.lower) / 2
    q = mid + 0.95 * half * rng.uniform(-1, 1, (n, body.n_dof))
    return q, rng.uniform(-3, 3, (n, body.n_dof)), rng.uniform(-30, 30, (n, body.n_dof))


# ---------------------------------------------------------------- URDF → Pinocchio


def test_urdf_reads_back_as_the_same_model(body, tmp_path):
    path = tmp_path / "body.urdf"
    path.write_text(export.to_urdf(body), encoding="utf-8")
    m, ref = pin.buildModelFromUrdf(str(path)), body.model
    assert (m.nq, m.nv, m.njoints) == (ref.nq, ref.nv, ref.njoints) == (36, 36, 37)
    names = list(m.names)[1:]
    assert names == list(export.export_dof_order(body))
    # reachlab's tree joint carrying each exported name (tree coordinate i is joint i + 1)
    tree_joint = {body.dof_names[a]: i + 1 for i, a in enumerate(body.pin_perm)}
    for j, name in enumerate(names, start=1):
        r = tree_joint[name]
        parent = "universe" if m.parents[j] == 0 else m.names[m.parents[j]]
        assert parent == ("universe" if ref.parents[r] == 0 else
                          body.dof_names[body.pin_perm[ref.parents[r] - 1]])
        np.testing.assert_allclose(m.jointPlacements[j].homogeneous, ref.jointPlacements[r].homogeneous, atol=1e-15)
        assert m.inertias[j].mass == pytest.approx(ref.inertias[r].mass, rel=1e-15, abs=0)
        np.testing.assert_allclose(m.inertias[j].lever, ref.inertias[r].lever, atol=1e-15)
        np.testing.assert_allclose(m.inertias[j].inertia, ref.inertias[r].inertia, atol=1e-15)
    idx = export.export_coordinates(body)
    np.testing.assert_array_equal(m.lowerPositionLimit, body.lower[idx])
    np.testing.assert_array_equal(m.upperPositionLimit, body.upper[idx])
    assert pin.computeTotalMass(m) == pytest.approx(body.total_mass_kg, rel=1e-14)


def test_urdf_rnea_equals_reachlab_rigid_body_torques(body):
    m = pin.buildModelFromXML(export.to_urdf(body))
    data = m.createData()
    q, qd, qdd = random_states(body, N_STATES, seed=1)
    want = rl.inverse_dynamics(body, q, qd, qdd).tau_active
    idx = export.export_coordinates(body)
    got = np.array([pin.rnea(m, data, q[t, idx], qd[t, idx], qdd[t, idx]) for t in range(N_STATES)])
    scale = np.abs(want).max()
    assert scale > 10.0  # the states load the joints: the comparison is not between zeros
    np.testing.assert_allclose(got, want[:, idx], rtol=0, atol=1e-10 * scale)


def test_urdf_landmark_frames_sit_where_reachlab_puts_them(body):
    m = pin.buildModelFromXML(export.to_urdf(body))
    data = m.createData()
    q, _, _ = random_states(body, 5, seed=2)
    want = landmark_positions(body, q)
    idx = export.export_coordinates(body)
    for t in range(5):
        pin.framesForwardKinematics(m, data, q[t, idx])
        got = [data.oMf[m.getFrameId(name, pin.FrameType.BODY)].translation for name in body.landmark_names]
        np.testing.assert_allclose(got, want[t], atol=1e-12)


# ---------------------------------------------------------------- MJCF → MuJoCo


def mujoco_inverse(mujoco, mj_model, q, qd, qdd):
    """``qfrc_inverse`` of every state (file coordinates)."""
    mj_data = mujoco.MjData(mj_model)
    out = np.empty_like(q)
    for t in range(q.shape[0]):
        mj_data.qpos[:], mj_data.qvel[:], mj_data.qacc[:] = q[t], qd[t], qdd[t]
        mujoco.mj_inverse(mj_model, mj_data)
        out[t] = mj_data.qfrc_inverse
    return out


def relative_error(got, want):
    """Per-state ‖got − want‖ / ‖want‖ (norm over the 36 DoF)."""
    return np.linalg.norm(got - want, axis=1) / np.linalg.norm(want, axis=1)


def test_mjcf_model_matches_reachlab_structure(body):
    mujoco = pytest.importorskip("mujoco")
    mm = mujoco.MjModel.from_xml_string(export.to_mjcf(body))
    assert (mm.nq, mm.nv, mm.njnt) == (36, 36, 36)
    names = [mujoco.mj_id2name(mm, mujoco.mjtObj.mjOBJ_JOINT, j) for j in range(mm.njnt)]
    assert names == list(export.export_dof_order(body))
    np.testing.assert_array_equal(mm.opt.gravity, [0.0, 0.0, -body.gravity_m_s2])
    assert mm.opt.disableflags & mujoco.mjtDisableBit.mjDSBL_CONTACT
    assert not mm.dof_armature.any() and not mm.dof_frictionloss.any()
    assert mm.body_mass.sum() == pytest.approx(body.total_mass_kg, rel=1e-14)
    idx = export.export_coordinates(body)
    np.testing.assert_allclose(mm.jnt_range, np.c_[body.lower[idx], body.upper[idx]], atol=1e-15)
    np.testing.assert_allclose(mm.jnt_stiffness, body.stiffness[idx], rtol=1e-15)
    np.testing.assert_allclose(mm.dof_damping, body.damping[idx], rtol=1e-15)


def test_mujoco_inverse_rigid_body_part_agrees_on_50_states(body):
    mujoco = pytest.importorskip("mujoco")
    mm = mujoco.MjModel.from_xml_string(export.to_mjcf(body))
    bit = mujoco.mjtDisableBit
    mm.opt.disableflags |= bit.mjDSBL_SPRING | bit.mjDSBL_DAMPER | bit.mjDSBL_CONSTRAINT
    q, qd, qdd = random_states(body, N_STATES, seed=3)
    q = q + np.random.default_rng(4).uniform(-0.5, 0.5, q.shape)  # limits off: any angle will do
    idx = export.export_coordinates(body)
    got = mujoco_inverse(mujoco, mm, q[:, idx], qd[:, idx], qdd[:, idx])
    want = rl.inverse_dynamics(body, q, qd, qdd).tau_active[:, idx]
    assert relative_error(got, want).max() < 1e-6


def test_mujoco_inverse_of_the_file_as_written_is_reachlabs_full_torque(body):
    """Springs K, dampers B and limits on; states inside the ranges: mj_inverse = RNEA + K·q + B·q̇."""
    mujoco = pytest.importorskip("mujoco")
    mm = mujoco.MjModel.from_xml_string(export.to_mjcf(body))
    q, qd, qdd = random_states(body, N_STATES, seed=5)
    idx = export.export_coordinates(body)
    got = mujoco_inverse(mujoco, mm, q[:, idx], qd[:, idx], qdd[:, idx])
    res = rl.inverse_dynamics(body, q, qd, qdd)
    assert np.abs(res.tau_passive).max() > 1.0  # the passive term is really in play
    assert relative_error(got, res.tau[:, idx]).max() < 1e-6


def test_mujoco_sites_are_reachlab_landmarks(body):
    mujoco = pytest.importorskip("mujoco")
    mm = mujoco.MjModel.from_xml_string(export.to_mjcf(body))
    md = mujoco.MjData(mm)
    q, _, _ = random_states(body, 5, seed=6)
    want = landmark_positions(body, q)
    site = [mujoco.mj_name2id(mm, mujoco.mjtObj.mjOBJ_SITE, name) for name in body.landmark_names]
    for t in range(5):
        md.qpos[:] = q[t, export.export_coordinates(body)]
        mujoco.mj_kinematics(mm, md)
        np.testing.assert_allclose(md.site_xpos[site], want[t], atol=1e-12)


@settings(max_examples=8, deadline=None)
@given(mass=st.floats(45.0, 110.0), height=st.floats(1.45, 2.0), sex=st.sampled_from(["male", "female", "mixed"]),
       seed=st.integers(0, 2**32 - 1))
def test_mujoco_agrees_for_any_subject(mass, height, sex, seed):
    mujoco = pytest.importorskip("mujoco")
    b = rl.build_body(rl.Subject(mass, height, sex))
    q, qd, qdd = random_states(b, 5, seed=seed)
    idx = export.export_coordinates(b)
    got = mujoco_inverse(mujoco, mujoco.MjModel.from_xml_string(export.to_mjcf(b)), q[:, idx], qd[:, idx], qdd[:, idx])
    assert relative_error(got, rl.inverse_dynamics(b, q, qd, qdd).tau[:, idx]).max() < 1e-6


# ---------------------------------------------------------------- the text itself


@pytest.mark.parametrize("fmt", list(export.EXPORT_FORMATS))
def test_documents_are_well_formed_and_name_joints_by_dof(body, fmt):
    root = ET.fromstring(export.export_text(body, format=fmt))
    if fmt == "urdf":
        hinges = [j for j in root.iter("joint") if j.get("type") == "revolute"]
        links = [lk.get("name") for lk in root.iter("link")]
        assert len(links) == len(set(links))
        assert all(j.find("parent").get("link") in links and j.find("child").get("link") in links
                   for j in root.iter("joint"))
    else:
        hinges = list(root.iter("joint"))
        assert root.find("compiler").get("angle") == "radian"
        assert root.find("compiler").get("inertiafromgeom") == "false"
        assert sorted(s.get("name") for s in root.iter("site")) == sorted(body.landmark_names)
    assert [j.get("name") for j in hinges] == list(export.export_dof_order(body))
    assert sorted(j.get("name") for j in hinges) == sorted(DOF_NAMES)
    assert not re.search(r'-0\.0(?=[\s"])', export.export_text(body, format=fmt))  # no negative zeros


def test_export_coordinates_is_a_permutation_keeping_each_joint_together(body):
    idx = export.export_coordinates(body)
    assert sorted(idx) == list(range(36))
    assert all(len({DOF_NAMES[i].rsplit("_", 1)[0] for i in idx[k:k + 3]}) == 1 for k in range(0, 36, 3))
    assert export.export_dof_order(body)[:3] == ("ankle_rot", "ankle_abd", "ankle_flex")  # leg: inverse order


def test_bad_arguments_name_the_parameter(body):
    with pytest.raises(rl.ReachlabError, match="format: expected one of urdf, mjcf, got 'biomod'"):
        export.export_text(body, format="biomod")
    with pytest.raises(rl.ReachlabError, match="body: expected a reachlab.Body"):
        export.to_urdf(body.model)
    with pytest.raises(rl.ReachlabError, match="body: expected a reachlab.Body"):
        export.to_mjcf("body")
