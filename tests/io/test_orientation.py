"""Orientation cells → rotation matrices, cross-checked against SciPy's Rotation (an independent implementation)."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from reachlab.errors import InputShapeError, ParameterError
from reachlab.io.orientation import (
    EULER_SEQUENCES,
    euler_matrices,
    matrices_from_cells,
    matrix_deviation,
    quaternion_matrices,
)
from reachlab.rotations import euler_zyx

angles = st.lists(st.floats(-3.0, 3.0), min_size=3, max_size=3)


@settings(max_examples=40, deadline=None)
@given(a=angles, seq=st.sampled_from(EULER_SEQUENCES), intrinsic=st.booleans())
def test_euler_matches_scipy_for_all_12_sequences(a, seq, intrinsic):
    ours = euler_matrices(np.array([a]), seq, intrinsic=intrinsic)[0]
    ref = Rotation.from_euler(seq if intrinsic else seq.lower(), a).as_matrix()
    np.testing.assert_allclose(ours, ref, atol=1e-12)


def test_intrinsic_zyx_is_the_flock_of_birds_convention():
    a = np.array([[0.3, -0.2, 1.1]])
    np.testing.assert_array_equal(euler_matrices(a, "zyx")[0], euler_zyx(0.3, -0.2, 1.1))
    # extrinsic XYZ about fixed axes = intrinsic ZYX with the angles reversed
    np.testing.assert_allclose(euler_matrices(a[:, ::-1], "XYZ", intrinsic=False), euler_zyx(0.3, -0.2, 1.1)[None],
                               atol=1e-15)


@settings(max_examples=30, deadline=None)
@given(q=st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda v: np.linalg.norm(v) > 0.1),
       scale=st.floats(0.5, 2.0))
def test_quaternions_both_orders_match_scipy(q, scale):
    q = np.array(q)
    ref = Rotation.from_quat(q[[1, 2, 3, 0]]).as_matrix()   # scipy: scalar last
    np.testing.assert_allclose(quaternion_matrices(scale * q[None], "wxyz")[0], ref, atol=1e-12)
    np.testing.assert_allclose(quaternion_matrices(q[None, [1, 2, 3, 0]], "xyzw")[0], ref, atol=1e-12)


def test_matrix_cells_and_their_deviation():
    R = euler_zyx(np.array([0.1, 2.0]), np.array([0.2, -1.0]), np.array([0.3, 0.5]))
    cells = R.reshape(2, 9)
    assert (matrix_deviation(cells) < 1e-14).all()
    np.testing.assert_allclose(matrices_from_cells(np.round(cells, 6)), R, atol=2e-6)
    mirrored = cells.copy()
    mirrored[:, :3] *= -1   # det -1: orthonormal but not a rotation
    assert np.isinf(matrix_deviation(mirrored)).all()
    assert matrix_deviation(2 * cells)[0] == pytest.approx(3.0)


def test_bad_arguments():
    with pytest.raises(ParameterError, match="euler_sequence: expected one of XYZ"):
        euler_matrices(np.zeros((1, 3)), "XXY")
    with pytest.raises(InputShapeError, match=r"\(T, 3\)"):
        euler_matrices(np.zeros(3), "ZYX")
    with pytest.raises(ParameterError, match="quaternion_order"):
        quaternion_matrices(np.ones((1, 4)), "wzyx")
    with pytest.raises(InputShapeError, match="non-zero length"):
        quaternion_matrices(np.zeros((2, 4)))
