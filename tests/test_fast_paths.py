"""The numeric shortcuts of the array namespace agree with numpy's own functions.

``rotations._backend.NP`` computes some functions in fewer or faster passes than numpy does
(the cosine and sine from one tangent, the choice among arrays by weights, the angle wrap
without ``%``, a sign between two integers without ``np.where``), and ``blocked`` passes a
component that is the same for the whole batch as a scalar. Each is checked here against the
plain numpy result, at the inputs where it could lose digits.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import rotations as rot
from rotations import Quaternion, _backend
from rotations._backend import NP, PY, blocked, kernel_errors

SEED = 20261215
RNG = np.random.default_rng(SEED)  # the module's constants only; each test seeds its own

# angles where a half-angle tangent could lose digits: near 0, ±π/2 (the cosine cancels),
# ±π (the tangent is huge), odd multiples of π, large and tiny angles, subnormals
HARD_ANGLES = np.concatenate(
    [
        RNG.uniform(-np.pi, np.pi, 2000),
        np.pi - RNG.uniform(0, 1e-6, 200),
        -np.pi + RNG.uniform(0, 1e-6, 200),
        np.pi / 2 + RNG.uniform(-1e-6, 1e-6, 200),
        -np.pi / 2 + RNG.uniform(-1e-6, 1e-6, 200),
        [0.0, -0.0, np.pi, -np.pi, np.pi / 2, -np.pi / 2, 2 * np.pi, 3 * np.pi, -5 * np.pi],
        np.nextafter(np.pi, 0) * np.arange(-7, 8),
        RNG.uniform(-1e-8, 1e-8, 200),
        [1e-300, -1e-300, 5e-324, 1e-310, 2.0**-1022],
        RNG.uniform(-100, 100, 500),
        RNG.uniform(-1e6, 1e6, 200),
        RNG.uniform(-1e15, 1e15, 100),
        [1e300, -1e300, 1.7e308],
    ]
)


@pytest.mark.parametrize("x", [HARD_ANGLES, np.linspace(-20, 20, 2_000_001)], ids=["hard", "grid"])
def test_cos_sin_from_one_tangent(x):
    cos, sin = NP.cos_sin(x)
    # the sine within 3 units in the last place, relative, everywhere (as documented)
    ulp = np.spacing(np.abs(np.sin(x)))
    assert np.all(np.abs(sin - np.sin(x)) <= 3 * ulp)
    # the cosine within 2⁻⁵¹, absolute (near its zeros the relative error grows, as that of
    # any cosine of a rounded angle does)
    assert np.max(np.abs(cos - np.cos(x))) <= 2.0**-51
    # cos² + sin² = 1 to rounding, and the exact values at 0
    assert np.max(np.abs(cos * cos + sin * sin - 1)) <= 2.0**-50
    c0, s0 = NP.cos_sin(np.array([0.0]))
    assert c0[0] == 1.0 and s0[0] == 0.0


def test_cos_sin_small_angles_keep_every_digit():
    rng = np.random.default_rng(SEED)
    x = np.concatenate([rng.uniform(-1e-8, 1e-8, 500), [1e-300, -1e-200, 2.0**-1000]])
    cos, sin = NP.cos_sin(x)
    assert np.array_equal(sin, np.sin(x)) and np.array_equal(cos, np.cos(x))


def test_cos_sin_of_a_scalar_and_of_symbols():
    cos, sin = NP.cos_sin(np.float64(0.5))
    assert math.isclose(cos, math.cos(0.5), abs_tol=4e-16)
    assert math.isclose(sin, math.sin(0.5), rel_tol=4e-16)
    assert PY.cos_sin(0.5) == (math.cos(0.5), math.sin(0.5))
    import sympy as sp

    t = sp.Symbol("t")
    assert _backend.SP.cos_sin(t) == (sp.cos(t), sp.sin(t))


@pytest.mark.parametrize("k", [2, 3, 4])
def test_choice_by_weights_is_argmax_and_choose(k):
    rng = np.random.default_rng(SEED)
    values = [rng.integers(-3, 4, 1000).astype(float) for _ in range(k)]  # many ties
    values[0][:5] = np.nan  # NaN is never the largest and is chosen by neither
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        choice = NP.argmax(*values)
    weights = np.array(choice.weights)
    assert np.all(weights.sum(axis=0) == 1) and set(np.unique(weights)) <= {0.0, 1.0}
    expected = np.argmax(np.stack(values)[:, 5:], axis=0)
    assert np.array_equal(np.argmax(weights[:, 5:], axis=0), expected)
    options = [rng.normal(size=1000) for _ in range(k)]
    got = NP.choose(choice, options)
    assert np.array_equal(got[5:], np.choose(expected, [o[5:] for o in options]))
    assert np.array_equal(NP.choose(expected, [o[5:] for o in options]), got[5:])


def test_choice_in_a_short_block_is_argmax_and_choose():
    rng = np.random.default_rng(SEED)
    values = [rng.integers(-3, 4, 10).astype(float) for _ in range(4)]
    options = [rng.normal(size=10) for _ in range(4)]
    expected = np.argmax(np.stack(values), axis=0)
    got = NP.choose(NP.argmax(*values), options)
    assert np.array_equal(got, np.choose(expected, options))


def test_scalar_argmax_and_maxabs_are_numpys():
    """PY's argmax is the first of the largest, and maxabs is NaN for any NaN, as numpy's
    argmax and max of |x| are (maxabs looks at each entry when their sum is NaN)."""
    nan, inf = math.nan, math.inf
    rng = np.random.default_rng(SEED)
    cases = [(1.0, 1.0, 0.0, 0.0), (0.0, 2.0, 2.0, 1.0), (-1.0, -1.0, -2.0, -1.0),
             (inf, -inf, 1.0, 2.0), (1e308, 1e308, -1e308, 0.0), (-0.0, 0.0, -0.0, 0.0),
             *map(tuple, rng.integers(-2, 3, size=(200, 4)).astype(float))]  # fmt: skip
    for values in cases:
        assert PY.argmax(*values) == np.argmax(values), values
        assert PY.maxabs(*values) == np.max(np.abs(values)), values
    for values in [(nan, 1.0, 2.0), (1.0, nan, 2.0), (1.0, 2.0, nan), (inf, nan), (nan,)]:
        assert math.isnan(PY.maxabs(*values)), values
    assert PY.maxabs(inf, -inf) == inf and PY.maxabs(-inf) == inf


def test_scalar_wrap_is_numpys_to_the_bit():
    """PY.wrap and NP.wrap compute the same angle in (-π, π], small angles exactly."""
    rng = np.random.default_rng(SEED)
    x = np.concatenate([rng.uniform(-7, 7, 2000), [0.0, -0.0, 1e-10, -1e-300, 5e-324],
                        np.pi * np.array([1, -1, 2, -2, 3, -3]), [np.nextafter(np.pi, 0),
                        np.nextafter(-np.pi, 0)], rng.uniform(-1e6, 1e6, 200)])  # fmt: skip
    got = np.array([PY.wrap(float(v)) for v in x])
    expected = NP.wrap(x)
    assert np.array_equal(got, expected) and ((got > -np.pi) & (got <= np.pi)).all()
    assert np.array_equal(np.signbit(got), np.signbit(expected))  # -0.0 gives 0.0, as numpy
    assert PY.wrap(1e-10) == 1e-10 and PY.wrap(-np.pi) == np.pi
    with np.errstate(invalid="ignore"):
        assert all(math.isnan(PY.wrap(v)) and np.isnan(NP.wrap(np.array(v)))
                   for v in (math.inf, -math.inf, math.nan))  # fmt: skip


def test_one_matrix_gives_its_batch_angles():
    """matrix_to_euler of one matrix gives the bits of the same matrix in a batch."""
    rng = np.random.default_rng(SEED)
    R = Quaternion.from_array(rng.normal(size=(300, 4))).to_matrix()
    small = rot.euler_to_matrix([1e-10, 0.2, 0.3], "xyz")
    R = np.concatenate([R, small[None]])
    for seq in ("xyz", "ZYX", "zxz", "YXY"):
        batch = rot.matrix_to_euler(R, seq)
        single = np.array([rot.matrix_to_euler(m, seq) for m in R])
        assert np.array_equal(single, batch), seq
    assert rot.matrix_to_euler(small, "xyz")[0] == pytest.approx(1e-10, rel=1e-12)


def test_is_symbolic_sees_sympy_inside_lists_and_nothing_else():
    import sympy as sp

    x = sp.Symbol("x")
    assert _backend.is_symbolic(x) and _backend.is_symbolic(sp.Integer(2))
    assert _backend.is_symbolic(1.0, [np.ones(3), (2, x)]) and _backend.is_symbolic(True, x)
    for plain in (np.eye(3), 1.0, 3, True, np.float64(1.0), [1.0, 2], (), "xyz"):
        assert not _backend.is_symbolic(plain), plain

    class Meta(type):
        __hash__ = None  # a type that cannot be hashed is still looked at

    assert not _backend.is_symbolic(Meta("Odd", (float,), {})(1.0))


def test_wrap_without_remainder():
    rng = np.random.default_rng(SEED)
    x = np.concatenate(
        [
            rng.uniform(-4 * np.pi, 4 * np.pi, 5000),
            np.pi * np.arange(-9, 10),
            np.nextafter(np.pi * np.arange(-9, 10), np.inf),
            np.nextafter(np.pi * np.arange(-9, 10), -np.inf),
            [0.0, -0.0, 1e-300, 1e6, -1e6, 123456.789],
        ]
    )
    got = NP.wrap(x)
    assert np.all(got > -np.pi) and np.all(got <= np.pi)
    old = np.pi - (np.pi - x) % (2.0 * np.pi)
    # the same angle: equal up to rounding, or π against -π (both in range only for π)
    assert np.allclose(np.cos(got), np.cos(x), atol=1e-9)
    assert np.allclose(np.sin(got), np.sin(x), atol=1e-9)
    assert np.max(np.abs(got - old)[np.abs(old) < 3.1]) <= 1e-9 * np.max(np.abs(x))
    assert NP.wrap(np.array([np.pi]))[0] == np.pi and NP.wrap(np.array([-np.pi]))[0] == np.pi


def test_where_between_integers_is_exact():
    rng = np.random.default_rng(SEED)
    cond = rng.random(1000) < 0.5
    got = NP.where(cond, -1, 1)
    assert got.dtype == float and np.array_equal(got, np.where(cond, -1.0, 1.0))
    assert np.array_equal(NP.where(cond, 3, -7), np.where(cond, 3.0, -7.0))
    x = rng.normal(size=1000)
    assert np.array_equal(NP.where(cond, x, 1), np.where(cond, x, 1))  # not two integers


def test_canonical_sign_keeps_the_zero_signs():
    from rotations.quaternion import _canonical

    q = [np.array([0.0, -0.0, -1.0, 2.0]), np.array([-0.0, 0.0, 3.0, -1.0])] * 2
    got = _canonical(NP, *q)
    flip = np.array([False, False, True, False])  # a == 0: ties broken on b, c, d
    for g, x in zip(got, q, strict=True):
        want = np.where(flip, -x, x)
        assert np.array_equal(g, want) and np.array_equal(np.signbit(g), np.signbit(want))


def test_one_component_for_the_whole_batch_goes_in_as_a_scalar():
    rng = np.random.default_rng(SEED)
    seen = []

    def kernel(a, b):
        seen.append((type(a), type(b)))
        return a * b, a + b

    x = rng.normal(size=3 * _backend.BLOCK + 5)
    out = blocked(kernel, [np.float64(2.0), x], 2, True, x.shape)
    assert np.array_equal(out[0], 2.0 * x) and np.array_equal(out[1], 2.0 + x)
    assert all(a is np.float64 and b is np.ndarray for a, b in seen)


def test_a_single_rotation_against_a_batch_as_scalars_and_as_arrays():
    rng = np.random.default_rng(SEED)
    q = Quaternion.from_array(rng.normal(size=4))
    batch = Quaternion.from_array(rng.normal(size=(2 * _backend.BLOCK + 3, 4)))
    v = rng.normal(size=(2 * _backend.BLOCK + 3, 3))
    as_batch = Quaternion(*(np.full(batch.shape, x) for x in q.components()))
    assert np.array_equal((q * batch).to_array(), (as_batch * batch).to_array())
    assert np.array_equal((batch * q).to_array(), (batch * as_batch).to_array())
    assert np.array_equal(q.rotate(v), as_batch.rotate(v))
    t = np.linspace(0, 1, 2 * _backend.BLOCK + 3)
    p = Quaternion.from_array(rng.normal(size=4))
    as_batch_p = Quaternion(*(np.full(t.shape, x) for x in p.components()))
    assert np.array_equal(
        rot.slerp(q, p, t).to_array(),
        rot.slerp(Quaternion(*(np.full(t.shape, x) for x in q.components())), as_batch_p, t)
        .to_array(),
    )  # fmt: skip


def test_the_kernels_error_state_is_theirs_and_the_callers_comes_back():
    before, callback = np.geterr(), np.geterrcall()
    np.seterrcall(lambda *a: None)
    try:
        with np.errstate(all="call"):
            with kernel_errors():  # whatever the caller's: a worker thread's is numpy's default
                assert np.geterr() == {"divide": "warn", "over": "ignore", "under": "ignore",
                                       "invalid": "warn"} and np.geterrcall() is None  # fmt: skip
                big = np.array([1e300]) * 1e300
            with kernel_errors(invalid=True, over="raise", under="raise"):
                assert np.geterr()["invalid"] == "ignore" and np.geterr()["over"] == "raise"
                assert np.geterr()["under"] == "raise"
            assert np.geterr() == dict.fromkeys(before, "call")
    finally:
        np.seterrcall(callback)
    assert np.geterr() == before and np.isinf(big[0])


def test_product_overflow_is_refused_in_every_block():
    rng = np.random.default_rng(SEED)
    q = Quaternion.from_array(rng.normal(size=(3 * _backend.BLOCK, 4)))
    huge = q.to_array()
    huge[-1] = [1e300, 1e300, 0, 0]
    with pytest.raises(ValueError, match="overflows"):
        _ = Quaternion.from_array(huge) * Quaternion.from_array(huge)
    # huge but finite components whose sum overflows are not refused
    big = Quaternion.from_array(np.tile([1.3e154, 0.0, 0.0, 0.0], (10, 1)))
    p = big * big  # every real part is 1.69e308, their sum is inf
    assert np.all(np.isfinite(p.a)) and np.all(p.a > 1e308)


def test_single_inputs_take_the_float_path_or_the_general_one():
    from rotations._backend import finite_float, finite_floats

    assert finite_floats([1, 2.5, np.float64(3)], 3) == [1.0, 2.5, 3.0]
    assert finite_floats(np.array([1, 2, 3]), 3) == [1.0, 2.0, 3.0]
    for bad in ([1.0, 2.0], [1.0, np.nan, 0.0], [True, 0.0, 1.0], "abc", np.zeros((1, 3)),
                np.array([1 + 2j, 0, 0]), [1.0, "x", 2.0]):  # fmt: skip
        assert finite_floats(bad, 3) is None
    assert finite_float(0.5) == 0.5 and finite_float(np.float64(2)) == 2.0
    assert finite_float(np.array(3.0)) == 3.0
    assert finite_float(np.inf) is None and finite_float(True) is None
    # the general path then names the problem
    with pytest.raises(ValueError, match="NaN or inf"):
        rot.euler_to_matrix([0.0, np.nan, 0.0], "xyz")
    with pytest.raises(ValueError, match="shape"):
        rot.axis_angle_to_matrix([1.0, 0.0], 0.3)
    with pytest.raises(ValueError, match="NaN or inf"):
        Quaternion.from_axis_angle([1.0, 0.0, 0.0], np.inf)
    # and lists, tuples and arrays give the same matrix
    a = [0.1, -0.2, 0.3]
    assert np.array_equal(rot.euler_to_matrix(a, "ZYX"), rot.euler_to_matrix(np.array(a), "ZYX"))
    assert np.array_equal(rot.euler_to_matrix(tuple(a), "zyx"), rot.euler_to_matrix(a, "zyx"))


def _reference_product(A, B):
    """The matrix product skipping the integer constants 0 and 1, written as loops."""
    out = []
    for i in range(3):
        for j in range(3):
            total = 0
            for k in range(3):
                x, y = A[3 * i + k], B[3 * k + j]
                if type(x) is int and x == 0 or type(y) is int and y == 0:
                    continue
                term = y if type(x) is int and x == 1 else x if type(y) is int and y == 1 else x * y
                total = term if type(total) is int and total == 0 else total + term
            out.append(total)
    return tuple(out)


@pytest.mark.parametrize("seq", rot.SEQUENCES)
def test_written_out_product_of_turns_is_the_loop(seq):
    rng = np.random.default_rng(SEED)
    from rotations.euler import _euler_matrix, _order, _turns_product
    from rotations.matrices import _principal

    angles = rng.uniform(-3, 3, size=3)
    for extrinsic in (True, False):
        order = _order(seq, extrinsic)
        turns = [
            _principal(PY, axis, math.cos(t), math.sin(t))
            for axis, t in zip(order, angles, strict=True)
        ]
        want = _reference_product(_reference_product(turns[0], turns[1]), turns[2])
        got = _euler_matrix(PY, order, _turns_product(order), *angles)
        assert got == want  # the same operations in the same order: the same bits


def test_exact_zero_vectors_need_no_rescaling_and_tiny_ones_are_rescaled():
    from rotations.quaternion import _scaled

    rng = np.random.default_rng(SEED)
    for n in (5, 1000):  # a short block (Python floats in the range check) and a long one
        x = rng.normal(size=(3, n))
        x[:, ::4] = 0.0
        f, *_, n2 = _scaled(NP, tuple(x))  # a zero vector is allowed: no pass rescales the block
        assert type(f) is int and np.array_equal(n2, (x * x).sum(axis=0))
        for tiny in ([1e-170, 0, 0], [1.0, 1e-200, 0], [5e-324, 5e-324, 0]):
            x[:, 1] = tiny  # squares that underflow: the block is rescaled, lengths right
            f, *_, n2 = _scaled(NP, tuple(x))
            assert type(f) is not int
            assert np.sqrt(n2[1]) / f[1] == pytest.approx(math.hypot(*tiny), rel=1e-15)
        with pytest.raises(ValueError, match="zero quaternion has no rotation"):
            _scaled(NP, tuple(np.zeros((4, n))), zero="rotation")
    assert _scaled(PY, (0.0, 0.0, 0.0)) == (1, 0.0, 0.0, 0.0, 0.0)
    f, *_, n2 = _scaled(PY, (1e-170, 0.0, 0.0))
    assert f != 1 and math.sqrt(n2) / f == pytest.approx(1e-170, rel=1e-15)
    with pytest.raises(ValueError, match="axis has zero length"):
        _scaled(PY, (0.0, 0.0, 0.0), zero="axis")
