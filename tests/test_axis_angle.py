import math

import numpy as np
import pytest
import sympy as sp
from scipy.spatial.transform import Rotation

import rotations as rot


def test_rodrigues_hand_typed():
    assert np.allclose(
        rot.axis_angle_to_matrix([0, 0, 1], math.pi / 2), [[0, -1, 0], [1, 0, 0], [0, 0, 1]]
    )
    for axis, f in (([1, 0, 0], rot.rot_x), ([0, 1, 0], rot.rot_y), ([0, 0, 5], rot.rot_z)):
        assert np.allclose(rot.axis_angle_to_matrix(axis, 0.9), f(0.9))


def test_rodrigues_matches_scipy(rng):
    axis = rng.normal(size=(300, 3))
    angle = rng.uniform(-7, 7, 300)
    unit = axis / np.linalg.norm(axis, axis=1, keepdims=True)
    ref = Rotation.from_rotvec(unit * angle[:, None]).as_matrix()
    assert np.allclose(rot.axis_angle_to_matrix(axis, angle), ref, atol=1e-14)


def test_edge_rotations_round_trip(edge_rotation):
    axis, angle = edge_rotation
    R = rot.axis_angle_to_matrix(axis, angle)
    assert np.allclose(R, Rotation.from_rotvec(axis * angle).as_matrix(), atol=1e-15)
    ax2, ang2 = rot.matrix_to_axis_angle(R)
    assert 0 <= ang2 <= math.pi
    ref = Rotation.from_matrix(R).as_rotvec()
    assert np.allclose(ax2 * ang2, ref, atol=1e-14) or math.isclose(ang2, math.pi, abs_tol=1e-7)
    assert np.allclose(rot.axis_angle_to_matrix(ax2, ang2), R, atol=1e-14)


def test_matrix_to_axis_angle_random():
    R = Rotation.random(500, random_state=5)
    axis, angle = rot.matrix_to_axis_angle(R.as_matrix())
    assert np.allclose(axis * angle[:, None], R.as_rotvec(), atol=1e-13)
    assert np.allclose(np.linalg.norm(axis, axis=1), 1)


def test_identity_axis_is_x():
    axis, angle = rot.matrix_to_axis_angle(np.eye(3))
    assert axis.tolist() == [1, 0, 0] and angle == 0


def test_half_turn_axis_sign_is_canonical():
    # the exact half turn about (-1, 1, 0): 2 n nᵀ - I
    R = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]])
    axis, angle = rot.matrix_to_axis_angle(R)
    assert angle == math.pi and np.allclose(axis, [math.sqrt(0.5), -math.sqrt(0.5), 0])


def test_small_angle_precision():
    R = rot.axis_angle_to_matrix([0, 0, 1], 1e-12)
    assert R[1, 0] == pytest.approx(1e-12, rel=1e-12)
    _, angle = rot.matrix_to_axis_angle(R)
    assert angle == pytest.approx(1e-12, rel=1e-6)


def test_symbolic_rodrigues():
    t = sp.Symbol("t")
    n = sp.symbols("n1:4")
    M = rot.axis_angle_to_matrix(n, t)
    vals = {n[0]: 1.0, n[1]: -2.0, n[2]: 0.5, t: 0.3}
    assert np.allclose(
        np.array(M.subs(vals), dtype=float), rot.axis_angle_to_matrix([1, -2, 0.5], 0.3)
    )
    # the kernel works from the half angle: equal to R_z(t) after the double-angle formulas
    assert sp.simplify(rot.axis_angle_to_matrix([0, 0, 1], t) - rot.rot_z(t)) == sp.zeros(3)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: rot.axis_angle_to_matrix([0, 0, 0], 1.0), "zero length"),
        (lambda: rot.axis_angle_to_matrix([0, 0], 1.0), r"shape \(\.\.\., 3\)"),
        (lambda: rot.axis_angle_to_matrix([0, np.nan, 1], 1.0), "NaN or inf"),
        (lambda: rot.axis_angle_to_matrix([0, 0, 1], np.inf), "NaN or inf"),
        (lambda: rot.axis_angle_to_matrix(sp.symbols("x y"), 1), "3 components"),
        (lambda: rot.axis_angle_to_matrix([0, 0, sp.Integer(0)], 1), "zero length"),
        (lambda: rot.matrix_to_axis_angle(np.diag([-1.0, 1, 1])), "reflection"),
        (lambda: rot.matrix_to_axis_angle(np.zeros((2, 2))), "shape"),
        (lambda: rot.matrix_to_axis_angle(sp.eye(3)), "needs numbers"),
    ],
)
def test_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()
