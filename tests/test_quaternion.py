import itertools
import math

import numpy as np
import pytest
import sympy as sp
from conftest import random_unit_quaternions, same_up_to_sign
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import rotations as rot
from rotations import Quaternion

comp = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
quats = st.tuples(comp, comp, comp, comp).map(lambda t: Quaternion(*t))
I, J, K = Quaternion(0, 1, 0, 0), Quaternion(0, 0, 1, 0), Quaternion(0, 0, 0, 1)
ONE = Quaternion(1, 0, 0, 0)


def test_hamilton_convention():
    assert I * I == J * J == K * K == -ONE
    assert I * J == K and J * K == I and K * I == J
    assert J * I == -K and K * J == -I and I * K == -J


def test_hand_typed_product():
    assert (Quaternion(1, 2, 3, 4) * Quaternion(5, 6, 7, 8)).to_array().tolist() == [
        -60,
        12,
        30,
        24,
    ]


def test_product_matches_sympy_quaternion(rng):
    for _ in range(20):
        x, y = rng.normal(size=4), rng.normal(size=4)
        ref = sp.Quaternion(*x) * sp.Quaternion(*y)
        ours = Quaternion(*x) * Quaternion(*y)
        assert np.allclose(ours.to_array(), [float(v) for v in (ref.a, ref.b, ref.c, ref.d)])


def test_product_matches_scipy_composition(rng):
    q, p = random_unit_quaternions(rng, 100), random_unit_quaternions(rng, 100)
    ours = (Quaternion.from_array(q) * Quaternion.from_array(p)).to_array()
    ref = Rotation.from_quat(q, scalar_first=True) * Rotation.from_quat(p, scalar_first=True)
    assert same_up_to_sign(ours, ref.as_quat(scalar_first=True))


def test_operations_and_scalars():
    q = Quaternion(1, 2, 3, 4)
    assert (q + q).to_array().tolist() == [2, 4, 6, 8]
    assert (q - q).to_array().tolist() == [0, 0, 0, 0]
    assert (2 * q) == (q * 2) == Quaternion(2, 4, 6, 8)
    assert (q / 2) == Quaternion(0.5, 1, 1.5, 2)
    assert np.float64(3.0) * q == Quaternion(3, 6, 9, 12)
    assert q.conj() == Quaternion(1, -2, -3, -4)
    assert q.norm_squared() == 30 and q.dot(ONE) == 1
    assert math.isclose(q.norm(), math.sqrt(30))
    assert (q * q.inverse()).to_array() == pytest.approx([1, 0, 0, 0], abs=1e-15)
    assert q.normalized().norm() == pytest.approx(1)
    assert Quaternion.identity() == ONE


def test_matrices_act_as_products(rng):
    for _ in range(10):
        q, p = Quaternion(*rng.normal(size=4)), Quaternion(*rng.normal(size=4))
        assert np.allclose(q.left_matrix() @ p.to_array(), (q * p).to_array())
        assert np.allclose(q.right_matrix() @ p.to_array(), (p * q).to_array())
        assert np.allclose(p.right_matrix() @ q.to_array(), (q * p).to_array())
        r = Quaternion(0, *rng.normal(size=3))
        assert np.allclose(q.conjugation_matrix() @ r.to_array(), (q * r * q.conj()).to_array())
        assert np.allclose(q.conjugation_matrix(), q.right_matrix().T @ q.left_matrix())


def test_batches_broadcast(rng):
    q = Quaternion.from_array(rng.normal(size=(5, 1, 4)))
    p = Quaternion.from_array(rng.normal(size=(3, 4)))
    qp = q * p
    assert qp.shape == (5, 3)
    assert np.allclose(qp[2, 1].to_array(), (q[2, 0] * p[1]).to_array())
    assert q.left_matrix().shape == (5, 1, 4, 4)
    assert q.to_matrix().shape == (5, 1, 3, 3)
    assert len(p) == 3
    assert Quaternion(np.zeros(3), 1, 0, 0).shape == (3,)


def test_to_matrix_matches_scipy_and_sympy(rng):
    q = random_unit_quaternions(rng, 200)
    ours = Quaternion.from_array(q).to_matrix()
    assert np.allclose(ours, Rotation.from_quat(q, scalar_first=True).as_matrix(), atol=1e-14)
    ref = np.array(sp.Quaternion(*q[0]).to_rotation_matrix().evalf(), dtype=float)
    assert np.allclose(ours[0], ref)
    # a non-unit quaternion stands for the rotation of q / |q|
    assert np.allclose(Quaternion.from_array(3 * q).to_matrix(), ours)


def test_to_matrix_is_the_normalised_conjugation_block(rng):
    q = Quaternion.from_array(rng.normal(size=(50, 4)))
    block = q.conjugation_matrix()[..., 1:, 1:] / q.norm_squared()[..., None, None]
    assert np.allclose(q.to_matrix(), block, atol=1e-14)


def test_grid_quaternions(grid_quaternion):
    q = Quaternion.from_array(grid_quaternion)
    R = q.to_matrix()
    assert rot.is_rotation_matrix(R)
    ref = Rotation.from_quat(grid_quaternion, scalar_first=True).as_matrix()
    assert np.allclose(R, ref, atol=1e-14)
    back = Quaternion.from_matrix(R).to_array()
    assert same_up_to_sign(back, grid_quaternion / np.linalg.norm(grid_quaternion))
    ref_q = Rotation.from_matrix(R).as_quat(canonical=True, scalar_first=True)
    assert np.allclose(back, ref_q, atol=1e-14)
    assert not np.any(np.signbit(back) & (back == 0))  # no -0.0


def test_from_matrix_canonical_sign():
    half_x = Quaternion.from_matrix(np.diag([1.0, -1.0, -1.0]))
    assert half_x.to_array().tolist() == [0, 1, 0, 0]
    # a = 0 and b = 0: c decides
    q = Quaternion.from_matrix(Quaternion(0, 0, -1, 1).to_matrix()).to_array()
    assert q[2] > 0 and q[0] == 0 and q[1] == 0
    assert Quaternion.from_matrix(np.eye(3)) == ONE


def test_from_matrix_edge_rotations(edge_rotation):
    axis, angle = edge_rotation
    R = Rotation.from_rotvec(axis * angle).as_matrix()
    ours = Quaternion.from_matrix(R)
    ref = Rotation.from_matrix(R).as_quat(canonical=True, scalar_first=True)
    assert np.allclose(ours.to_array(), ref, atol=1e-14)
    assert np.allclose(ours.to_matrix(), R, atol=1e-14)


def test_from_matrix_random_matches_scipy():
    R = Rotation.random(1000, random_state=3)
    ours = Quaternion.from_matrix(R.as_matrix()).to_array()
    assert np.allclose(ours, R.as_quat(canonical=True, scalar_first=True), atol=1e-14)


def test_from_axis_angle_and_back(edge_rotation):
    axis, angle = edge_rotation
    q = Quaternion.from_axis_angle(axis, angle)
    ref = Rotation.from_rotvec(axis * angle).as_quat(scalar_first=True)
    assert same_up_to_sign(q.to_array(), ref, atol=1e-15)
    ax2, ang2 = q.to_axis_angle()
    assert 0 <= ang2 <= 2 * math.pi
    # to_axis_angle inverts from_axis_angle exactly, sign included
    assert np.allclose(Quaternion.from_axis_angle(ax2, ang2).to_array(), q.to_array(), atol=1e-15)
    if abs(angle) > 1e-9:
        assert np.allclose(ax2, axis * np.sign(angle), atol=1e-15)


def test_from_axis_angle_matches_sympy():
    q = Quaternion.from_axis_angle([1, 2, 3], 0.8)
    ref = sp.Quaternion.from_axis_angle((1, 2, 3), 0.8)
    assert np.allclose(q.to_array(), [float(v) for v in (ref.a, ref.b, ref.c, ref.d)])


def test_to_axis_angle_conventions():
    axis, angle = ONE.to_axis_angle()
    assert axis.tolist() == [1, 0, 0] and angle == 0
    q = Quaternion.from_axis_angle([0, 1, 0], 1.0)
    ax, an = (-q).to_axis_angle()
    assert np.allclose(ax, [0, -1, 0]) and math.isclose(an, 2 * math.pi - 1.0)
    assert np.allclose((-q).to_matrix(), q.to_matrix())


def test_rotate(rng):
    q = random_unit_quaternions(rng, 100)
    v = rng.normal(size=(100, 3))
    ours = Quaternion.from_array(q).rotate(v)
    assert np.allclose(ours, Rotation.from_quat(q, scalar_first=True).apply(v), atol=1e-13)
    assert np.allclose(Quaternion.from_array(2 * q).rotate(v), ours)
    # one rotation, many vectors
    assert Quaternion.from_array(q[0]).rotate(v).shape == (100, 3)
    assert np.allclose(Quaternion(1, 0, 0, 1).rotate([1, 0, 0]), [0, 1, 0], atol=1e-15)


def test_symbolic_components():
    a, b, c, d = sp.symbols("a b c d", real=True)
    q = Quaternion(a, b, c, d)
    assert q.symbolic and isinstance(q.left_matrix(), sp.MatrixBase)
    assert sp.expand((q * q.conj()).a - (a**2 + b**2 + c**2 + d**2)) == 0
    assert sp.simplify(q.norm() - sp.sqrt(a**2 + b**2 + c**2 + d**2)) == 0
    R = q.to_matrix()
    assert sp.simplify(
        R.subs({a: 1, b: 0, c: 0, d: 1}) - sp.Matrix(rot.rot_z(sp.pi / 2))
    ) == sp.zeros(3)
    assert "a" in q._repr_latex_() and repr(q) == "Quaternion(a, b, c, d)"
    v = q.rotate([1, 0, 0])
    assert isinstance(v, sp.MatrixBase)
    t = sp.Symbol("t")
    assert sp.simplify(Quaternion.from_axis_angle([0, 0, 1], t).a - sp.cos(t / 2)) == 0
    assert (t * ONE).symbolic


def test_repr_and_latex():
    assert repr(Quaternion(0, 2, 0, 0).inverse()) == "Quaternion(0.0, -0.5, 0.0, 0.0)"
    assert Quaternion(1, -2, 0.5, 0)._repr_latex_() == "$1 - 2I + 0.5J + 0K$"
    assert "shape=(2,)" in repr(Quaternion.from_array(np.zeros((2, 4))))
    assert Quaternion.from_array(np.zeros((2, 4)))._repr_latex_() is None


@pytest.mark.parametrize(
    ("call", "error", "message"),
    [
        (lambda: Quaternion(0, 0, 0, 0).inverse(), ValueError, "zero quaternion has no inverse"),
        (lambda: Quaternion(0, 0, 0, 0).to_matrix(), ValueError, "zero quaternion"),
        (lambda: Quaternion(0, 0, 0, 0).normalized(), ValueError, "zero quaternion"),
        (lambda: Quaternion(0, 0, 0, 0).rotate([1, 0, 0]), ValueError, "zero quaternion"),
        (lambda: Quaternion(0, 0, 0, 0).to_axis_angle(), ValueError, "zero quaternion"),
        (lambda: Quaternion(np.nan, 0, 0, 0), ValueError, "NaN or inf"),
        (lambda: Quaternion(1, np.inf, 0, 0), ValueError, "NaN or inf"),
        (lambda: Quaternion(np.zeros(2), np.zeros(3)), ValueError, "broadcast"),
        (lambda: Quaternion.from_array(np.zeros((5, 3))), ValueError, r"shape \(\.\.\., 4\)"),
        (lambda: Quaternion.from_matrix(np.eye(4)), ValueError, r"shape \(\.\.\., 3, 3\)"),
        (lambda: Quaternion.from_matrix(np.diag([1.0, 1, -1])), ValueError, "reflection"),
        (lambda: Quaternion.from_matrix(np.ones((3, 3))), ValueError, "nearest_rotation"),
        (lambda: Quaternion.from_matrix(np.full((3, 3), np.nan)), ValueError, "NaN or inf"),
        (lambda: Quaternion.from_axis_angle([0, 0, 0], 1.0), ValueError, "zero length"),
        (lambda: Quaternion.from_axis_angle([0, 0, 1], np.nan), ValueError, "NaN or inf"),
        (lambda: Quaternion(1, 2, 3, 4) / 0, ZeroDivisionError, "divided by zero"),
        (lambda: Quaternion(1, 2, 3, 4) / Quaternion(1, 0, 0, 0), TypeError, "inverse"),
        (lambda: Quaternion(1, 2, 3, 4).rotate([1, 0]), ValueError, r"shape \(\.\.\., 3\)"),
        (lambda: Quaternion.from_array(np.zeros((2, 4)))[0] + 1, TypeError, "unsupported"),
        (lambda: Quaternion(1, 0, 0, 0)[0], TypeError, "batch"),
        (lambda: len(Quaternion(1, 0, 0, 0)), TypeError, "len"),
    ],
)
def test_bad_input(call, error, message):
    with pytest.raises(error, match=message):
        call()


def test_zero_in_a_batch_is_refused():
    batch = Quaternion.from_array([[1, 0, 0, 0], [0, 0, 0, 0]])
    with pytest.raises(ValueError, match="zero quaternion"):
        batch.to_matrix()


@given(quats, quats, quats)
def test_property_associative(q, p, r):
    lhs, rhs = ((q * p) * r).to_array(), (q * (p * r)).to_array()
    assert np.allclose(lhs, rhs, rtol=1e-9, atol=1e-9 * (1 + np.abs(lhs).max()))


@given(quats, quats)
def test_property_norm_is_multiplicative(q, p):
    assert math.isclose((q * p).norm(), q.norm() * p.norm(), rel_tol=1e-9, abs_tol=1e-9)


@given(quats)
def test_property_matrix_round_trip(q):
    if q.norm() < 1e-3:
        return
    back = Quaternion.from_matrix(q.to_matrix()).to_array()
    assert same_up_to_sign(back, q.normalized().to_array(), atol=1e-9)


def test_slerp_endpoints_and_midpoint():
    q0 = Quaternion.identity()
    q1 = Quaternion.from_axis_angle([0, 0, 1], 2.0)
    ends = slerp_arr(q0, q1, [0.0, 1.0])
    assert np.allclose(ends[0], q0.to_array()) and np.allclose(ends[1], q1.to_array())
    _, angle = rot.slerp(q0, q1, 0.25).to_axis_angle()
    assert math.isclose(angle, 0.5)


def slerp_arr(q0, q1, t):
    return rot.slerp(q0, q1, np.asarray(t)).to_array()


def test_slerp_matches_scipy(rng):
    from scipy.spatial.transform import Slerp

    q = random_unit_quaternions(rng, 2)
    t = np.linspace(0, 1, 11)
    ref = Slerp([0, 1], Rotation.from_quat(q, scalar_first=True))(t).as_quat(scalar_first=True)
    ours = rot.slerp(Quaternion(*q[0]), Quaternion(*q[1]), t).to_array()
    assert same_up_to_sign(ours, ref, atol=1e-12)


def test_slerp_short_way_and_long_way():
    q0 = Quaternion.identity()
    q1 = -Quaternion.from_axis_angle([1, 0, 0], 0.5)  # the same rotation, other sign
    _, short = rot.slerp(q0, q1, 0.5).to_axis_angle()
    assert math.isclose(short, 0.25)
    long_mid = rot.slerp(q0, q1, 0.5, shortest=False)
    assert math.isclose(abs(long_mid.dot(q0)), math.cos((2 * math.pi - 0.5) / 4))


def test_slerp_constant_speed(rng):
    q0, q1 = (Quaternion(*x) for x in random_unit_quaternions(rng, 2))
    path = rot.slerp(q0, q1, np.linspace(0, 1, 21))
    steps = [(path[i].conj() * path[i + 1]).to_axis_angle()[1] for i in range(20)]
    assert np.allclose(steps, steps[0], atol=1e-12)


def test_slerp_nearly_equal_and_errors():
    q0 = Quaternion.identity()
    q1 = Quaternion.from_axis_angle([0, 1, 0], 1e-12)
    mid = rot.slerp(q0, q1, 0.5)
    assert np.all(np.isfinite(mid.to_array())) and math.isclose(mid.norm(), 1)
    with pytest.raises(ValueError, match="not defined"):
        rot.slerp(q0, -q0, 0.5, shortest=False)
    with pytest.raises(TypeError):
        rot.slerp(np.zeros(4), q0, 0.5)
    with pytest.raises(ValueError, match="NaN"):
        rot.slerp(q0, q1, np.nan)


def test_every_grid_pair_composes_like_scipy():
    grid = [np.array(g) for g in itertools.product((-1.0, 0.0, 1.0), repeat=4) if any(g)]
    arr = np.array(grid)
    q = Quaternion.from_array(arr[:, None, :])
    p = Quaternion.from_array(arr[None, :, :])
    ours = (q * p).to_matrix().reshape(-1, 3, 3)
    a = Rotation.from_quat(np.repeat(arr, len(arr), axis=0), scalar_first=True)
    b = Rotation.from_quat(np.tile(arr, (len(arr), 1)), scalar_first=True)
    assert np.allclose(ours, (a * b).as_matrix(), atol=1e-14)


def test_errors_deep_in_large_batches(monkeypatch):
    # (threads and bit-identical results: tests/test_hardening.py)
    from rotations import _backend

    n = 4 * _backend.BLOCK + 123  # blocks for two workers, and a partial one
    rng = np.random.default_rng(5)
    x = rng.normal(size=(n, 4))
    q = Quaternion.from_array(x)
    ref = Rotation.from_quat(x, scalar_first=True).as_matrix()
    assert np.allclose(q.to_matrix(), ref, atol=1e-14)
    monkeypatch.setattr(_backend, "THREADS", 2)
    x[n - 5] = 0.0  # a zero quaternion deep in the last block
    with pytest.raises(ValueError, match="zero quaternion"):
        Quaternion.from_array(x).to_matrix()
    R = np.repeat(np.eye(3)[None], n, axis=0)
    R[n - 1] = np.diag([1.0, 1.0, -1.0])
    with pytest.raises(ValueError, match="reflection"):
        Quaternion.from_matrix(R)
    R[n - 1, 0, 0] = np.nan
    with pytest.raises(ValueError, match="NaN or inf"):
        rot.matrix_to_euler(R, "xyz")
