"""Adversarial input: every magnitude a float can hold, complex numbers and strings, aliasing,
empty batches, threads and fork, and errors that explain themselves."""

import math
import operator
import subprocess
import sys
import textwrap
import threading
import warnings
from fractions import Fraction

import numpy as np
import pytest
import sympy as sp
from conftest import ROOT, random_unit_quaternions, same_up_to_sign
from hypothesis import assume, given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import rotations as rot
from rotations import Quaternion, _backend

unit = st.lists(st.floats(-1, 1), min_size=4, max_size=4).filter(lambda x: np.linalg.norm(x) > 0.1)
exponents = st.integers(-300, 300)


def scaled(x, k):
    return Quaternion(*(np.array(x) * 10.0**k))


def representable(x, k) -> bool:
    """Whether every nonzero component stays a normal float when scaled by 10^k (a component
    that underflows is another quaternion, not the same one scaled)."""
    y = np.abs(np.array(x) * 10.0**k)
    return bool(np.all((y == 0) == (np.array(x) == 0)) and np.all(y[y > 0] >= 1e-300))


@given(unit, exponents)
def test_any_magnitude_gives_the_same_rotation(x, k):
    assume(representable(x, k))
    q, big = Quaternion(*x), scaled(x, k)
    assert np.allclose(big.to_matrix(), q.to_matrix(), atol=1e-14)
    assert np.allclose(big.rotate([1.0, -2.0, 0.5]), q.rotate([1.0, -2.0, 0.5]), atol=1e-13)
    assert np.allclose(big.normalized().to_array(), q.normalized().to_array(), atol=1e-15)
    axis, angle = big.to_axis_angle()
    axis1, angle1 = q.to_axis_angle()
    assert np.allclose(axis, axis1, atol=1e-12) and math.isclose(angle, angle1, abs_tol=1e-12)
    assert math.isclose(big.norm(), q.norm() * 10.0**k, rel_tol=1e-14)
    product = big.inverse() * big
    assert np.allclose(product.to_array(), [1, 0, 0, 0], atol=1e-14)


@given(st.lists(st.floats(-1, 1), min_size=3, max_size=3).filter(lambda w: np.linalg.norm(w) > 0.1),
       exponents, st.floats(-7, 7))  # fmt: skip
def test_any_axis_length(w, k, theta):
    w = np.array(w)
    assert np.allclose(rot.axis_angle_to_matrix(w * 10.0**k, theta),
                       rot.axis_angle_to_matrix(w, theta), atol=1e-14)  # fmt: skip
    assert np.allclose(Quaternion.from_axis_angle(w * 10.0**k, theta).to_array(),
                       Quaternion.from_axis_angle(w, theta).to_array(), atol=1e-15)  # fmt: skip


@pytest.mark.parametrize(
    "x, expected",
    [
        ((0.0, 1e300, 0.0, 0.0), np.diag([1.0, -1.0, -1.0])),
        ((0.0, 1e-160, 0.0, 0.0), np.diag([1.0, -1.0, -1.0])),
        ((0.0, 5e-324, 0.0, 0.0), np.diag([1.0, -1.0, -1.0])),
        ((1.7e308, 0.0, 0.0, 1.7e308), Rotation.from_rotvec([0, 0, np.pi / 2]).as_matrix()),
        ((1e-310, 0.0, 1e-310, 0.0), Rotation.from_rotvec([0, np.pi / 2, 0]).as_matrix()),
    ],
)
def test_named_magnitudes(x, expected):
    q = Quaternion(*x)
    assert np.allclose(q.to_matrix(), expected, atol=1e-15)
    assert np.allclose(q.rotate([1.0, 2.0, 3.0]), expected @ [1.0, 2.0, 3.0], atol=1e-14)
    batch = Quaternion.from_array(np.array([x, x]))  # the array path rescales too
    assert np.allclose(batch.to_matrix(), [expected, expected], atol=1e-15)


def test_magnitudes_reported_in_the_issue():
    assert np.allclose(Quaternion(1e300, 0, 0, 0).normalized().to_array(), [1, 0, 0, 0])
    assert Quaternion(1e300, 0, 0, 0).inverse().a == pytest.approx(1e-300, rel=1e-15)
    axis, angle = Quaternion(2.0, 1.7e308, 0, 0).to_axis_angle()
    assert math.isclose(angle, math.pi, rel_tol=1e-15) and np.allclose(axis, [1, 0, 0])
    assert rot.is_rotation_matrix(rot.axis_angle_to_matrix([1e200, 1e200, 0], 1.0))
    assert np.allclose(Quaternion.from_axis_angle([1e300, 0, 0], 1).to_array(),
                       [math.cos(0.5), math.sin(0.5), 0, 0])  # fmt: skip


def test_overflowing_results_are_refused():
    big = Quaternion(1e200, 1e200, 0, 0)
    with pytest.raises(ValueError, match="overflows"):
        big * big
    with pytest.raises(ValueError, match="overflows"):
        Quaternion.from_array(np.full((3, 4), 1e200)) * Quaternion.from_array(
            np.full((3, 4), 1e200)
        )
    with pytest.raises(ValueError, match="overflows"):
        big * 1e300
    with pytest.raises(ValueError, match="overflows"):
        Quaternion(5e-324, 0, 0, 0).inverse()
    with warnings.catch_warnings():  # a batch: refused by name, with no warning first
        warnings.simplefilter("error")
        for n in (2, 70_000):
            x = np.tile([1.0, 0, 0, 0], (n, 1))
            x[n // 2] = [5e-324, 0, 0, 0]
            with pytest.raises(ValueError, match="inverse of q overflows"):
                Quaternion.from_array(x).inverse()
    with pytest.raises(ValueError, match="overflows"):
        big.dot(big)


@pytest.mark.parametrize(
    "call",
    [
        lambda: Quaternion.from_matrix(np.eye(3) + 1j * np.ones((3, 3))),
        lambda: rot.matrix_to_euler(np.eye(3) + 0j, "xyz"),
        lambda: rot.is_rotation_matrix(np.eye(3).astype(complex)),
        lambda: rot.rot_x(np.array([0.5 + 1j])),
        lambda: Quaternion(np.array([1 + 1j]), 0, 0, 0),
        lambda: Quaternion(1j, 0, 0, 0),
        lambda: Quaternion.from_array(np.ones(4, dtype=complex)),
        lambda: rot.axis_angle_to_matrix([1j, 0, 0], 0.3),
    ],
)
def test_complex_input_is_refused(call):
    with pytest.raises(ValueError, match="complex|real numbers"):
        call()


@pytest.mark.parametrize(
    "call",
    [
        lambda: rot.rot_x("0.5"),
        lambda: Quaternion("1", 0, 0, 0),
        lambda: Quaternion.from_array(["1", "0", "0", "0"]),
        lambda: rot.euler_to_matrix(["0.1", "0.2", "0.3"], "xyz"),
        lambda: Quaternion.from_matrix([["1", "0", "0"], ["0", "1", "0"], ["0", "0", "1"]]),
    ],
)
def test_strings_are_refused(call):
    with pytest.raises(ValueError, match="real numbers"):
        call()


def test_constructor_copies_the_callers_arrays():
    a = np.ones(2)
    q = Quaternion(a, 0, 0, 0)
    a[0] = np.nan
    assert np.all(np.isfinite(q.to_matrix()))
    arr = np.tile([1.0, 0, 0, 0], (3, 1))
    p = Quaternion.from_array(arr)
    arr[:] = np.nan
    assert np.all(np.isfinite(p.to_array()))


@pytest.mark.parametrize(
    "call, shape",
    [
        (lambda e: Quaternion.from_matrix(np.zeros((0, 3, 3))).shape, (0,)),
        (lambda e: rot.matrix_to_euler(np.zeros((0, 3, 3)), "xyz").shape, (0, 3)),
        (lambda e: rot.matrix_to_axis_angle(np.zeros((0, 3, 3)))[0].shape, (0, 3)),
        (lambda e: rot.matrix_to_axis_angle(np.zeros((0, 3, 3)))[1].shape, (0,)),
        (lambda e: rot.euler_to_matrix(np.zeros((0, 3)), "xyz").shape, (0, 3, 3)),
        (lambda e: rot.axis_angle_to_matrix(np.zeros((0, 3)), np.zeros(0)).shape, (0, 3, 3)),
        (lambda e: rot.is_rotation_matrix(np.zeros((0, 3, 3))).shape, (0,)),
        (lambda e: e.to_matrix().shape, (0, 3, 3)),
        (lambda e: e.rotate(np.zeros((0, 3))).shape, (0, 3)),
        (lambda e: e.normalized().shape, (0,)),
        (lambda e: e.inverse().shape, (0,)),
        (lambda e: (e * e).shape, (0,)),
        (lambda e: e.to_axis_angle()[0].shape, (0, 3)),
        (lambda e: rot.slerp(e, e, 0.5).shape, (0,)),
        (lambda e: Quaternion.from_axis_angle(np.zeros((0, 3)), np.zeros(0)).shape, (0,)),
    ],
)
def test_empty_batches_give_empty_results(call, shape):
    empty = Quaternion.from_array(np.zeros((0, 4)))
    assert call(empty) == shape


@pytest.mark.parametrize(
    "call, exc, message",
    [
        (lambda: Quaternion().dot(1), TypeError, "takes a Quaternion"),
        (lambda: bool(Quaternion()), TypeError, "truth value"),
        (lambda: rot.rot_x([sp.Symbol("x"), 0.5]), ValueError, "one at a time"),
        (lambda: rot.is_rotation_matrix(np.eye(3), atol=-1), ValueError, "atol must be"),
        (lambda: Quaternion.from_matrix(np.eye(3), atol=-1), ValueError, "atol must be"),
        (lambda: rot.matrix_to_euler(np.eye(3), "xyz", atol="x"), ValueError, "atol must be"),
        (lambda: Quaternion(0, 0, 0, 0).to_matrix(), ValueError, "zero quaternion"),
        (lambda: Quaternion(0, 0, 0, 0).to_axis_angle(), ValueError, "zero quaternion"),
        (lambda: Quaternion.from_matrix(sp.eye(3)), ValueError, "needs numbers"),
        (lambda: rot.axis_angle_to_matrix([0, 0, 0], 1.0), ValueError, "zero length"),
        (lambda: rot.axis_angle_to_matrix([5e-324, 0, 0], 1.0) * 0 + 1, None, None),
        (
            lambda: Quaternion.from_matrix(np.stack([np.eye(3)] * 2), atol=10**400),
            ValueError,
            "atol must be",
        ),
        (lambda: rot.matrix_to_euler(np.eye(3), "xyz", atol=10**400), ValueError, "atol must be"),
        (
            lambda: rot.euler_to_matrix([Fraction(1, 2), 0, 0], "xyz"),
            ValueError,
            "must be floats or integers, got a Fraction",
        ),
        (
            lambda: rot.euler_to_matrix(np.array([0.5, 0, None], dtype=object), "xyz"),
            ValueError,
            "got a NoneType",
        ),
        (lambda: rot.euler_to_matrix([10**400, 0, 0], "xyz"), ValueError, "beyond the float"),
    ],
)
def test_errors_name_the_problem(call, exc, message):
    if exc is None:
        call()  # a subnormal axis is a valid axis
        return
    with pytest.raises(exc, match=message):
        call()


X = sp.Symbol("x")


@pytest.mark.parametrize("s", ["x", [1, 2], None, np.ones(2), np.ones(1), math.nan, math.inf,
                               1j, True, sp.oo, -sp.oo, sp.zoo, sp.nan, sp.I, [X], (X, 1),
                               sp.true, sp.Matrix([1, 2]), X + sp.nan])  # fmt: skip
def test_a_quaternion_is_scaled_by_one_real_number_or_expression(s):
    """By a symbolic quaternion, and by a sympy scalar for any quaternion: a ValueError for
    anything but one number or expression that may be real and finite."""
    for q in (Quaternion(sp.Symbol("a"), 0, 0, 1), Quaternion(1.0, 0, 0, 1)):
        if not (q.symbolic or _backend.is_symbolic(s)):
            continue  # numbers by numbers: test_errors_name_the_problem and others
        calls = [operator.mul, operator.truediv]
        if not isinstance(s, (sp.logic.boolalg.Boolean, sp.MatrixBase)):
            calls.append(lambda q, s: s * q)  # (a sympy boolean or matrix raises on its own)
        for call in calls:
            with pytest.raises(ValueError, match="one finite real number or sympy expression"):
                call(q, s)


def test_a_symbolic_quaternion_is_scaled_exactly():
    a, t = sp.symbols("a t")
    q = Quaternion(a, 0, 0, 1)
    assert (q / 2).components() == (a / 2, 0, 0, sp.Rational(1, 2))
    assert (q * Fraction(1, 3)).components() == (a / 3, 0, 0, sp.Rational(1, 3))
    assert (2 * q).components() == (2 * a, 0, 0, 2) and (q / t).components()[0] == a / t
    with pytest.raises(ZeroDivisionError):
        q / 0


def test_an_object_array_of_ints_and_floats_is_numbers():
    angles = np.array([1, 0.5, 0], dtype=object)
    assert np.array_equal(rot.euler_to_matrix(angles, "xyz"),
                          rot.euler_to_matrix([1.0, 0.5, 0.0], "xyz"))  # fmt: skip


def test_default_tolerances_agree():
    # a float32 rotation: accepted by every function, and called a rotation
    R = Rotation.from_rotvec([0.3, -0.2, 1.0]).as_matrix().astype(np.float32).astype(float)
    assert rot.is_rotation_matrix(R)
    Quaternion.from_matrix(R)
    rot.matrix_to_euler(R, "xyz")
    assert rot.ATOL == 1e-6


def test_threads_setting_is_validated():
    for value, ok in (("abc", False), ("0", False), ("-2", False), ("3", True), ("", True)):
        code = "import rotations, rotations._backend as b; print(b.THREADS)"
        env = {"ROTATIONS_THREADS": value, "PATH": "/usr/bin:/bin"}
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                             env=env, cwd=ROOT, timeout=120)  # fmt: skip
        if ok:
            assert out.returncode == 0, out.stderr
        else:
            assert (
                out.returncode != 0 and "ROTATIONS_THREADS must be a positive integer" in out.stderr
            )


def test_large_batches_use_threads_and_give_the_same_bits(monkeypatch):
    n = 4 * _backend.BLOCK + 123  # enough blocks for two workers, and a partial block
    rng = np.random.default_rng(11)
    q = Quaternion.from_array(rng.normal(size=(n, 4)))
    R = q.to_matrix()
    v = rng.normal(size=(n, 3))
    results = {}
    for threads in (1, 2):
        monkeypatch.setattr(_backend, "THREADS", threads)
        submitted = []
        pool = _backend._pool()
        original = pool.submit
        monkeypatch.setattr(
            pool, "submit", lambda *a, s=submitted, o=original, **k: s.append(1) or o(*a, **k)
        )
        results[threads] = (q.to_matrix(), q.rotate(v), Quaternion.from_matrix(R).to_array(),
                            rot.matrix_to_euler(R, "ZYX"))  # fmt: skip
        assert (len(submitted) > 0) == (threads > 1)  # the threads really ran
        monkeypatch.setattr(pool, "submit", original)
    for a, b in zip(results[1], results[2], strict=True):
        assert np.array_equal(a, b)
    assert np.allclose(
        results[1][0], Rotation.from_quat(q.to_array(), scalar_first=True).as_matrix()
    )


@pytest.mark.parametrize("e", [511.9, 511.2, 500.5, -500.5, -511.4, -520.5, 600.5])
def test_a_batch_near_the_ends_of_the_normal_floats_is_the_same_batch_near_one(e):
    # |q|² up to 2^1023.8 and down to 2^-1022.8 is used as it is (no square under- or
    # overflowed); beyond, rescaled. The same quaternions scaled exactly near norm 1 agree
    # within a few units of 2^-52 (2/|q|² is subnormal above 2^1022)
    rng = np.random.default_rng(21)
    u = rng.normal(size=(200, 4))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    v = rng.normal(size=(200, 3))
    m = math.floor(e)
    q, r = Quaternion.from_array(u * 2.0**e), Quaternion.from_array(u * 2.0**e * 2.0**-m)
    for got, want in [(q.to_matrix(), r.to_matrix()), (q.rotate(v), r.rotate(v)),
                      (q.normalized().to_array(), r.normalized().to_array()),
                      (q.inverse().to_array() * 2.0**m, r.inverse().to_array()),
                      (q.to_rotvec(), r.to_rotvec()), (q.log().to_array()[:, 1:],
                                                       r.log().to_array()[:, 1:])]:  # fmt: skip
        assert np.max(np.abs(got - want) / np.maximum(np.abs(want), 1)) <= 8 * 2.0**-52


T520 = 2.0**-520  # its square 2^-1040 is an exact subnormal: no underflow is flagged


@pytest.mark.parametrize("n", [2, 33, 70_000])  # 70,000: three blocks, on two threads
@pytest.mark.parametrize("x", [[T520, 0, 0, 0], [0, T520, T520, 0], [T520] * 4])
def test_quaternions_whose_squares_are_exact_subnormals(monkeypatch, n, x):
    monkeypatch.setattr(_backend, "THREADS", 2)
    q1 = Quaternion(*x)
    q = Quaternion.from_array(np.tile(x, (n, 1)))
    v = np.ones((n, 3))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert np.array_equal(q.to_matrix(), np.broadcast_to(q1.to_matrix(), (n, 3, 3)))
        assert np.array_equal(q.inverse().to_array(), np.tile(q1.inverse().to_array(), (n, 1)))
        assert np.array_equal(q.rotate(v), np.tile(q1.rotate(v[0]), (n, 1)))
        assert np.array_equal(q1.rotate(v), np.tile(q1.rotate(v[0]), (n, 1)))
        assert same_up_to_sign(rot.mean(q).to_array(), q1.normalized().to_array())
    y = np.array(x) * 2.0**520  # the same quaternion near norm 1: q⁻¹ = 2^520 y* / |y|²
    want = np.array([y[0], -y[1], -y[2], -y[3]]) / np.dot(y, y) * 2.0**520
    assert np.allclose(q1.inverse().to_array(), want, rtol=1e-15)


SUBNORMAL_NEXT_TO_ONE = [[1.0, 1.5e-323, 5e-324, 0.0], [1.0, 0.0, 0.0, 5e-324],
                         [1.0, 1e-200, 0.0, 0.0]]  # fmt: skip


@pytest.mark.parametrize("x", SUBNORMAL_NEXT_TO_ONE)
def test_a_batch_keeps_subnormal_components_next_to_one(x):
    # a square that underflows there rescales nothing: a batch gives a single one's bits
    q1, q = Quaternion(*x), Quaternion.from_array(np.array([x] * 40))
    for f in (lambda q: q.to_matrix(), lambda q: q.inverse().to_array(),
              lambda q: q.normalized().to_array(), lambda q: q.log().to_array(),
              lambda q: q.to_rotvec(), lambda q: (q ** 0.5).to_array(),
              lambda q: q.to_axis_angle()[0]):  # fmt: skip
        assert np.array_equal(f(q), np.broadcast_to(f(q1), f(q).shape))
    axis = q.to_axis_angle()[0][0]
    w = np.array(x[1:]) / np.max(np.abs(x[1:]))  # the direction of the tiny vector part
    assert np.allclose(axis, w / np.linalg.norm(w), rtol=1e-15)
    # a neighbour's underflow does not rescale (and round) a quaternion next to it
    pair = Quaternion.from_array(np.array([[1 + 2**-40, 1e-3, 0, 0], x] * 20))
    assert np.array_equal(pair.log().to_array()[0], Quaternion(1 + 2**-40, 1e-3, 0, 0)
                          .log().to_array())  # fmt: skip


@pytest.mark.parametrize("x", [[2.0**401, 0, 0, 1.5e-323], [2.0**511, 2.0**481, 0, 2.0**-89],
                               [2.0**450, 2.0**450, 0, 0], [1.0, 0, 0, 5e-324],
                               [T520, 3 * T520, 0, 0], [2.0**511.9, 0, 0, 2.0**511.9]])  # fmt: skip
def test_an_entry_does_not_depend_on_its_neighbours(x):
    # a neighbour that needs rescaling (its squares overflow or underflow) rescales only
    # itself: the entry gives the bits it gives alone, and as a single quaternion
    q1 = Quaternion(*x)
    for other in ([1e300, 1e300, 0, 0], [1e-170, 0, 0, 0], [0.5, 0.5, 0.5, 0.5]):
        q = Quaternion.from_array(np.array([x, other] * 20))
        for f in (lambda q: q.to_matrix(), lambda q: q.inverse().to_array(),
                  lambda q: q.normalized().to_array(), lambda q: q.log().to_array(),
                  lambda q: q.to_rotvec(), lambda q: q.to_axis_angle()[0],
                  lambda q: np.asarray(q.norm())):  # fmt: skip
            assert np.array_equal(f(q)[0], f(q1)), (x, other)


@pytest.mark.parametrize("k", [-450, -100, 0, 100, 450])  # |q| = 2^k
@pytest.mark.parametrize("j", [-1000, -900, -300, 0, 300, 1000])  # |v| about 2^j
def test_rotate_at_any_magnitude_of_q_and_v(k, j):
    # t = 2 q⃗ × v / |q|² is about |v| / |q|: it underflowed for |q| = 1e140, |v| = 1e-200
    rng = np.random.default_rng(17)
    u = rng.normal(size=(40, 4))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    v = rng.normal(size=(40, 3))
    v[5] = [0, 1, 0]
    want = Rotation.from_quat(u, scalar_first=True).apply(v) * 2.0**j  # |q| = 1
    V = v * 2.0**j
    V[7] = [1e300, 0, 0]  # a huge vector among them
    want[7] = Rotation.from_quat(u[7], scalar_first=True).apply(V[7])
    q = Quaternion.from_array(u * 2.0**k)
    scale = np.abs(want).max(axis=1)
    err = np.abs(q.rotate(V) - want).max(axis=1) / scale
    assert err.max() <= 1e-15, (k, j, err.max())
    for i in (0, 5, 7):  # one at a time, on Python floats
        one = Quaternion(*(u[i] * 2.0**k)).rotate(V[i])
        assert np.abs(one - want[i]).max() <= 1e-15 * scale[i], (k, j, i)


@pytest.mark.parametrize("unit", [2.0**-1074, 2.0**-1030, 2.0**-1000, 2.0**1000])
def test_squad_at_any_time_scale(unit):
    # its control points do not change when every step is scaled alike: L / dt overflowed
    # for steps below 1e-308 (silent NaN). Times are exact multiples of the unit
    keys = Quaternion.from_axis_angle([[0, 0, 1], [0, 1, 0], [1, 0, 0]], [0.3, 1.0, 2.0])
    T, t = np.array([0.0, 1.0, 3.0]), np.array([1.0, 2.0])
    want = rot.interpolate(T, keys, t, "squad").to_array()
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        got = rot.interpolate(T * unit, keys, t * unit, "squad").to_array()
    assert np.allclose(got, want, rtol=0, atol=1e-15)


@pytest.mark.parametrize("mode", ["raise", "call", "warn", "log"])
@pytest.mark.parametrize("n", [5, 200_000])  # one block, and blocks on two threads
def test_the_callers_error_state_does_not_reach_the_kernels(monkeypatch, mode, n):
    monkeypatch.setattr(_backend, "THREADS", 2)
    rng = np.random.default_rng(13)
    x = rng.normal(size=(n, 4))
    x[2] = [1, 1e-200, 0, 0]  # squares and products that underflow, harmlessly
    q, tiny = Quaternion.from_array(x), Quaternion.from_array(np.tile([1e-200, 0, 0, 0], (n, 1)))
    v = rng.normal(size=(n, 3))
    calls = []

    class Log:
        def write(self, message):
            calls.append(message)

    calls_before = np.geterrcall()
    np.seterrcall(Log() if mode == "log" else lambda *a: calls.append(a))
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with np.errstate(all=mode):
                q.to_matrix(), q.normalized(), q.inverse(), q.to_rotvec(), q.log(), q.rotate(v)
                rot.mean(q), tiny * tiny, q**0.5, rot.slerp(q, tiny, 0.3)
                q * 1e-200, q / 1e200, q.dot(q), q.norm_squared(), q + tiny, q - tiny
                rot.integrate_angular_velocity(Quaternion(), np.array([[1e-300, 0, 0]]), 1e-20)
                rot.interpolate([0.0, 3.0], q[:2], 5e-324)  # a time step that underflows
                rot.interpolate([0.0, 3.0, 4.0], q[:3], [5e-324, 3.5], "squad")
    finally:
        np.seterrcall(calls_before)
    assert calls == []


def test_the_rescaling_of_rotate_runs_in_the_kernels_error_state():
    """rotate's second try scales q by a power of two: a tiny component then underflows,
    harmlessly, whatever np.errstate the caller set."""
    batch, single = (
        Quaternion.from_array([[1e200, 1e-300, 0.0, 0.0]] * 2),
        Quaternion(1e200, 1e-300, 0, 0),
    )
    want = batch.rotate(np.ones((2, 3)))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with np.errstate(all="raise"):
            assert np.array_equal(batch.rotate(np.ones((2, 3))), want)
            assert np.array_equal(single.rotate([1.0, 1.0, 1.0]), want[0])


def test_a_quaternion_indexed_out_of_a_batch_is_one_of_python_floats():
    """q[0] and q[0, ...] are single quaternions as the constructor makes them (Python
    floats), so that the caller's error state does not reach their kernels either."""
    b = Quaternion.from_array([[1.0, 1e-170, 0.0, 0.0], [5e-324, 0.0, 1.0, 0.0]])
    for q in (b[0], b[0, ...], b[1], b[-1, ...]):
        assert all(type(x) is float for x in q.components()) and q.shape == ()
        with warnings.catch_warnings():
            warnings.simplefilter("error")
            with np.errstate(all="raise"):
                q.to_matrix(), q.rotate([1.0, 2.0, 3.0]), q.to_axis_angle(), q * q, q.log()
    assert b[0] == Quaternion(1.0, 1e-170, 0.0, 0.0)


@pytest.mark.parametrize("where", [0, 2 * 32768 + 5, -1])  # first, a middle and last block
def test_an_overflow_in_any_block_of_a_threaded_batch_is_seen(monkeypatch, where):
    monkeypatch.setattr(_backend, "THREADS", 2)  # blocks in flight on two threads, any cores
    n = 4 * _backend.BLOCK + 11
    rng = np.random.default_rng(12)
    q = Quaternion.from_array(rng.normal(size=(n, 4)))
    v = rng.normal(size=(n, 3))
    expected = Rotation.from_quat(q.to_array(), scalar_first=True).apply(v)
    # a huge vector (of length 1.005e308, below the largest float) is rotated right, again
    # scaled; one whose rotation leaves the floats is refused
    v[where] = [1e308, 1e307, 0]
    expected[where] = (
        Rotation.from_quat(q.to_array()[where], scalar_first=True).apply(v[where] / 16) * 16
    )
    assert np.isfinite(expected).all()
    assert np.allclose(q.rotate(v), expected, rtol=1e-13, atol=1e-13)
    q45 = Quaternion.from_array(np.tile(Quaternion.from_axis_angle([0, 0, 1], math.pi / 4)
                                        .to_array(), (n, 1)))  # fmt: skip
    v[where] = [1.7e308, 1.7e308, 0]  # to (0, 2.4e308, 0)
    with pytest.raises(ValueError, match="rotated vectors overflow"):
        q45.rotate(v)
    # a huge q: its |q|² is rescaled, the rotation is right
    big = q.to_array()
    big[where] = [1e200, 0, 0, 1e200]
    w = rng.normal(size=(n, 3))
    got = Quaternion.from_array(big).rotate(w)
    assert np.allclose(got[where], [-w[where][1], w[where][0], w[where][2]], rtol=1e-14)
    # a product that overflows, anywhere
    with pytest.raises(ValueError, match="q \\* p overflows"):
        _ = Quaternion.from_array(big) * Quaternion.from_array(big)
    # the caller's raising state does not reach the kernels: an underflow is no overflow
    tiny = q.to_array()
    tiny[where] = [1e-200, 0, 0, 0]
    with np.errstate(under="raise"):
        p = Quaternion.from_array(tiny) * Quaternion.from_array(tiny)
    assert p.a[where] == 0.0 and np.isfinite(p.to_array()).all()


def test_one_pool_when_threads_race(monkeypatch):
    monkeypatch.setattr(_backend, "_POOL", [])
    barrier, seen = threading.Barrier(8), []

    def first_call():
        barrier.wait()
        seen.append(_backend._pool())

    workers = [threading.Thread(target=first_call) for _ in range(8)]
    for w in workers:
        w.start()
    for w in workers:
        w.join(timeout=60)
    assert len(seen) == 8 and len({id(p) for p in seen}) == 1


def test_a_forked_child_runs_large_batches():
    script = textwrap.dedent(
        """
        import multiprocessing as mp
        import numpy as np
        import rotations as rot
        from rotations import _backend
        _backend.THREADS = 2
        n = 4 * _backend.BLOCK
        q = rot.Quaternion.from_array(np.ones((n, 4)))
        q.to_matrix()  # the parent's pool now has threads

        def child(out):
            out.put(float(rot.Quaternion.from_array(np.ones((n, 4))).to_matrix().sum()))

        ctx = mp.get_context("fork")
        out = ctx.Queue()
        p = ctx.Process(target=child, args=(out,))
        p.start()
        print(out.get(timeout=60))
        p.join(timeout=60)
        print(p.exitcode)
        """
    )
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          cwd=ROOT, timeout=180)  # fmt: skip
    assert done.returncode == 0, done.stderr
    total, code = done.stdout.split()
    # R(1, 1, 1, 1) is the cyclic permutation of the axes: three ones per matrix
    assert float(total) == 3 * 4 * _backend.BLOCK and code == "0"


def test_random_batches_still_agree_with_scipy(rng):
    u = random_unit_quaternions(rng, 1000)
    q = Quaternion.from_array(u * 10.0 ** rng.integers(-300, 300, size=(1000, 1)))
    ref = Rotation.from_quat(u, scalar_first=True)
    assert np.allclose(q.to_matrix(), ref.as_matrix(), atol=1e-14)
    assert same_up_to_sign(Quaternion.from_matrix(q.to_matrix()).to_array(),
                           ref.as_quat(scalar_first=True), atol=1e-14)  # fmt: skip


MATRIX_INPUTS = {
    "from_matrix": Quaternion.from_matrix,
    "matrix_to_euler": lambda R: rot.matrix_to_euler(R, "zyz"),
    "matrix_to_axis_angle": rot.matrix_to_axis_angle,
    "matrix_to_rotvec": rot.matrix_to_rotvec,
}


@pytest.mark.parametrize("call", list(MATRIX_INPUTS.values()), ids=list(MATRIX_INPUTS))
@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_a_non_finite_entry_anywhere_is_refused(call, value):
    """At each of the nine places, in a single matrix, a nested list and deep in a batch of
    many blocks: a ValueError that names it, never NaN angles or a warning first."""
    for i in range(3):
        for j in range(3):
            R = np.eye(3)
            R[i, j] = value
            batch = np.repeat(np.eye(3)[None], 2 * _backend.BLOCK + 5, axis=0)
            batch[-2] = R
            for x in (R, R.tolist(), batch):
                with pytest.raises(ValueError, match="NaN or inf"), np.errstate(all="raise"):
                    call(x)
            with pytest.raises(ValueError, match="NaN or inf"):
                rot.is_rotation_matrix(R)


@pytest.mark.parametrize("call", list(MATRIX_INPUTS.values()), ids=list(MATRIX_INPUTS))
def test_huge_matrices_are_named_not_orthogonal_alone_and_in_batches(call):
    # R Rᵀ overflows to inf: the defect is what is wrong, as for a single matrix
    for x in (np.eye(3) * 1e160, np.full((2, 3, 3), 1e200), np.eye(3)[None].repeat(3, 0) * 1e160):
        with pytest.raises(ValueError, match="not orthogonal"):
            call(x)


def test_a_determinant_that_overflows_hides_no_reflection():
    """With a tolerance wide enough to let a huge matrix through, its determinant is
    inf − inf = NaN: the reflection next to it in the batch is still named."""
    huge = 1e120 * np.array([[1.0, 1, 0], [1, 1, 0], [0, 0, 1]])
    batch = np.array([huge, -np.eye(3)])
    calls = (Quaternion.from_matrix, lambda R, atol: rot.matrix_to_euler(R, "xyz", atol),
             rot.matrix_to_axis_angle, rot.matrix_to_rotvec)  # fmt: skip
    for call in calls:
        assert call(huge, atol=1e300) is not None  # alone: let through, as asked
        with pytest.raises(ValueError, match="reflection"):
            call(batch, atol=1e300)
        with pytest.raises(ValueError, match="reflection"):
            call(np.repeat(batch, 2 * _backend.BLOCK + 3, axis=0), atol=1e300)  # many blocks


# Results computed inside the library at the edges of the float range: the right answer, or a
# ValueError that says what overflows; never NaN, inf or a bare arithmetic error.
QUARTER_Z = Quaternion.from_axis_angle([0, 0, 1], np.array([0.1, 0.2, 0.3]))
A2, B2 = np.array([[0, 1, 0], [0, 0, 1.0]]), np.array([[1, 0, 0], [0, 0, 1.0]])  # a quarter turn
RIGHT_AT_THE_EDGES = [
    ("log, tiny vector, a < 0", lambda: Quaternion(-1, 0, 0, 1e-308).log(), [0, 0, 0, math.pi]),
    ("log, huge a < 0", lambda: Quaternion(-1e300, 0, 0, 1e-10).log(),
     [math.log(1e300), 0, 0, math.pi]),
    ("sqrt, tiny vector, a < 0", lambda: Quaternion(-1, 0, 0, 1e-310) ** 0.5, [0, 0, 0, 1]),
    ("rotate a huge vector", lambda: Quaternion(0, 0, 0, 1).rotate([1e308, 0, 0]), [-1e308, 0, 0]),
    ("rotate huge vectors", lambda: Quaternion(1, 0, 0, 1).rotate([[1.7e308, 1.7e308, 0]] * 2),
     [[-1.7e308, 1.7e308, 0]] * 2),
    ("rotate by a huge q", lambda: Quaternion(1e150, 0, 0, 1e150).rotate([[1e160, 0, 0]] * 2),
     [[0, 1e160, 0]] * 2),
    ("rotate huge vectors a third of a turn", lambda: Quaternion(1, 1, 1, 1)
     .rotate([1.7e308, 1.7e308, 1.7e308]), [1.7e308] * 3),
    ("mean, huge weights", lambda: rot.mean(QUARTER_Z, [1e308] * 3),
     Quaternion.from_axis_angle([0, 0, 1], 0.2)),
    ("mean, subnormal weights", lambda: rot.mean(QUARTER_Z, [1e-320] * 3),
     Quaternion.from_axis_angle([0, 0, 1], 0.2)),
    ("align tiny vectors", lambda: rot.align_vectors(A2 * 1e-160, B2 * 1e-160)[0],
     Quaternion.from_axis_angle([0, 0, 1], math.pi / 2)),
    ("align huge vectors", lambda: rot.align_vectors(A2 * 1e160, B2 * 1e160)[0],
     Quaternion.from_axis_angle([0, 0, 1], math.pi / 2)),
    ("align, huge weights", lambda: rot.align_vectors(A2, B2, [1e308] * 2),
     (Quaternion.from_axis_angle([0, 0, 1], math.pi / 2), 0.0)),
    ("random of a small numpy int", lambda: Quaternion.random(np.int16(3), rng=1).shape, (3,)),
]  # fmt: skip


@pytest.mark.parametrize("call, expected", [c[1:] for c in RIGHT_AT_THE_EDGES],
                         ids=[c[0] for c in RIGHT_AT_THE_EDGES])  # fmt: skip
def test_right_answers_at_the_edges_of_the_float_range(call, expected):
    with np.errstate(all="raise"):
        got = call()
    if isinstance(expected, tuple) and isinstance(expected[0], Quaternion):
        assert same_up_to_sign(got[0].to_array(), expected[0].to_array())
        assert got[1] == pytest.approx(expected[1], abs=1e-15)
    elif isinstance(expected, Quaternion):
        assert same_up_to_sign(got.to_array(), expected.to_array())
    elif isinstance(expected, tuple):
        assert got == expected
    else:
        want = np.array(expected, dtype=float)
        have = got.to_array() if isinstance(got, Quaternion) else np.asarray(got)
        assert np.allclose(have, want, rtol=1e-15, atol=1e-15), have


REFUSED_AT_THE_EDGES = [
    ("sum overflows", lambda: Quaternion(1.7e308, 0, 0, 0) + Quaternion(1.7e308, 0, 0, 0),
     "q \\+ p overflows"),
    ("difference overflows", lambda: Quaternion(np.full(2, 1.7e308), 0, 0, 0)
     - Quaternion(-1.7e308, 0, 0, 0), "q - p overflows"),
    # 45° about z: (x, x, 0) goes to (0, √2 x, 0), beyond the floats for x = 1.7e308
    ("rotated vector overflows", lambda: Quaternion.from_axis_angle([0, 0, 1], math.pi / 4)
     .rotate([1.7e308, 1.7e308, 0]), "rotated vectors overflow"),
    ("rotation vector too long", lambda: Quaternion.from_rotvec([1.7e308, 1.7e308, 0]), "length"),
    ("rotation vectors too long", lambda: rot.rotvec_to_matrix([[1.7e308, 1.7e308, 0]] * 2),
     "length"),
    ("angular velocity step too long",
     lambda: rot.integrate_angular_velocity(Quaternion(), [[1e300, 0, 0]], 1e10), "length"),
    ("exp of a too long vector", lambda: Quaternion(0, 1.7e308, 1.7e308, 0).exp(), "length"),
    ("power angle overflows", lambda: Quaternion(-1, 0, 0, 0) ** 1e308, "t times the angle"),
    ("power overflows", lambda: Quaternion(1e300, 0, 0, 0) ** 1.1, "overflows"),
    ("infinite atol", lambda: Quaternion.from_matrix(np.eye(3) * 1e300, atol=np.inf), "atol"),
    ("conjugation matrix overflows",
     lambda: Quaternion(1e200, 1e200, 0, 0).conjugation_matrix(), "conjugation matrix overflows"),
    ("norm overflows", lambda: Quaternion(*[1.7e308] * 4).norm(), "overflows"),
    ("integer beyond floats", lambda: Quaternion(10**400, 0, 0, 0), "integer beyond"),
    ("integer angle beyond floats", lambda: rot.euler_to_matrix([10**400, 0, 0], "xyz"),
     "integer beyond"),
    ("integer axis beyond floats", lambda: Quaternion.from_axis_angle([10**400, 0, 0], 1),
     "integer beyond"),
    ("bool size", lambda: Quaternion.random(True), "size"),
]  # fmt: skip


@pytest.mark.parametrize("call, message", [c[1:] for c in REFUSED_AT_THE_EDGES],
                         ids=[c[0] for c in REFUSED_AT_THE_EDGES])  # fmt: skip
def test_results_beyond_the_float_range_are_refused_by_name(call, message):
    with pytest.raises(ValueError, match=message), np.errstate(all="raise"):
        call()


def test_slerp_far_outside_its_keys():
    """Extrapolation is along the great circle, to about |t|·1e-16; the linear blend is used
    only while |t| Ω is tiny; beyond 2⁵², where 1 − t is not exact, t is refused."""
    q1 = Quaternion.from_axis_angle([0, 0, 1], 2e-10)  # Ω = 1e-10 on the sphere
    for t in (1e3, 1e6, 1e12):
        want = Quaternion.from_axis_angle([0, 0, 1], 2e-10 * t).to_array()
        got = rot.slerp(Quaternion(), q1, t).to_array()
        assert np.abs(got - want).max() <= 4 * t * 1e-16, t
    same = rot.slerp(Quaternion(), Quaternion(), np.array([2.0**52, -3.0, 0.5]))
    assert np.array_equal(same.to_array(), np.tile([1.0, 0, 0, 0], (3, 1)))
    for t in (2.0**53, np.array([0.5, -1e20])):
        with pytest.raises(ValueError, match="2\\*\\*52"):
            rot.slerp(Quaternion(), Quaternion(0, 1, 0, 0), t)


def test_key_times_whose_differences_leave_the_floats_are_refused():
    keys2 = Quaternion.from_axis_angle([0, 0, 1], np.array([0.0, 1.0]))
    keys3 = Quaternion.from_axis_angle([0, 0, 1], np.array([0.0, 1.0, 2.0]))
    with np.errstate(all="raise"):
        for times, keys, method in (([-1e308, 1e308], keys2, "slerp"),
                                    ([-1e308, 0, 1e308], keys3, "squad")):  # fmt: skip
            with pytest.raises(ValueError, match="overflows"):
                rot.interpolate(times, keys, 0.0, method)
        with pytest.raises(ValueError, match="1e300"):
            rot.interpolate([0, 1e-200, 1e200], keys3, 5e199, "squad")
        # slerp takes them: each segment on its own
        half = rot.interpolate([0, 1e-200, 1e200], keys3, 5e199)
    assert same_up_to_sign(half.to_array(), Quaternion.from_axis_angle([0, 0, 1], 1.5).to_array())


def test_division_by_a_tiny_scalar_divides_each_component():
    # 1 / 1e-310 overflows, 1e-10 / 1e-310 = 1e300 does not
    assert (Quaternion(1e-10, 0, 0, 0) / 1e-310).a == 1e-10 / 1e-310
    assert (Quaternion(3.0, 0, 0, 0) / 7.0).a == 3.0 / 7.0  # one rounding, not two
    with pytest.raises(ValueError, match="q / s overflows"):
        Quaternion(np.full(2, 1e300), 0, 0, 0) / 1e-300
