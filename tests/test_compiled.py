"""The compiled loops (rotations._compiled, the optional extra) against the numpy kernels:
the same bits (or the same error) with the extra on as on the numpy path, whether the loops
compute a batch or hand it to the numpy path; the tests of ordinary batches check that the
loops do compute them."""

import math
import os
import pickle
import subprocess
import sys
import warnings

import numpy as np
import pytest
import sympy
from conftest import EDGE_ROTATIONS, GRID_QUATERNIONS, ROOT, SEED
from hypothesis import given, settings
from hypothesis import strategies as st

import rotations._backend as backend
import rotations.quaternion as qmod
from rotations import (
    ATOL,
    SEQUENCES,
    Quaternion,
    axis_angle_to_matrix,
    euler_to_matrix,
    matrix_to_euler,
    slerp,
)

if os.environ.get("CI"):
    import numba  # under CI the extra is tested, never skipped
else:
    numba = pytest.importorskip("numba")

from rotations import _compiled  # noqa: E402
from rotations.euler import _parse  # noqa: E402

OPS = {
    "product": lambda q, p, v: (q * p).to_array(),
    "to_matrix": lambda q, p, v: q.to_matrix(),
    "rotate": lambda q, p, v: q.rotate(v),
    "slerp": lambda q, p, v: slerp(q, p, v[..., 0]).to_array(),  # t outside [0, 1] too
    "slerp at one t": lambda q, p, v: slerp(q, p, 0.7).to_array(),
    "axis-angle": lambda q, p, v: axis_angle_to_matrix(v, angles(q)),
}

# each operation's loop called directly: None where it hands the batch to the numpy path
TAKEN = {
    "product": lambda q, p, v: _compiled.product(q, p),
    "to_matrix": lambda q, p, v: _compiled.to_matrix(q),
    "rotate": lambda q, p, v: _compiled.rotate(q, v),
    "slerp": lambda q, p, v: _compiled.slerp(q, p, v[..., 0]),
    "slerp at one t": lambda q, p, v: _compiled.slerp(q, p, 0.7),
    "axis-angle": lambda q, p, v: _compiled.axis_angle_to_matrix(v, angles(q)),
}


def angles(q):
    """4 a: angles past ±2π (and inf, refused, for the huge a of the property test)."""
    with np.errstate(over="ignore"):
        return 4 * q.a


# The compiled slerp and axis-angle call the C library's sin, atan2 and tan; numpy's float64
# ones are the same functions unless it has loops of its own for the processor (with
# AVX-512, say), which may differ by an ulp. Then they are compared to 4 ulps.
_x = np.random.default_rng(SEED).uniform(-4, 4, size=(2, 1000))
LIBM = all(np.sin(x) == math.sin(x) and np.arctan2(x, y) == math.atan2(x, y)
           and np.tan(x) == math.tan(x) for x, y in _x.T)  # fmt: skip


# numba's math.cos and math.sin are calls of the C library's, as Python's are, on the machines
# the tests ran on; elsewhere they might differ in the last bit, and are compared to 4 ulps
_cos_sin = numba.njit(lambda x: (math.cos(x), math.sin(x)))
NUMBA_LIBM = all(_cos_sin(x) == (math.cos(x), math.sin(x)) for x in _x.ravel())


def both(op, q, p, v):
    """The result (or the ValueError's message) of ``op`` on the numpy path and compiled."""
    out = []
    for fast in (None, _compiled):
        saved, qmod._fast = qmod._fast, fast
        try:
            out.append(OPS[op](q, p, v))
        except ValueError as exc:
            out.append(str(exc))
        finally:
            qmod._fast = saved
    return out


def assert_same(op, q, p, v):
    numpy_path, compiled = both(op, q, p, v)
    if isinstance(numpy_path, str):
        assert compiled == numpy_path
    elif op in ("slerp", "slerp at one t", "axis-angle") and not LIBM:
        assert compiled.shape == numpy_path.shape
        np.testing.assert_array_max_ulp(compiled, numpy_path, maxulp=4)
    else:
        assert compiled.shape == numpy_path.shape and compiled.dtype == numpy_path.dtype
        assert np.array_equal(compiled, numpy_path)  # every bit, signed zeros aside
        assert np.array_equal(np.signbit(compiled), np.signbit(numpy_path))


def batch(x) -> Quaternion:
    return Quaternion.from_array(np.asarray(x, dtype=float))


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("shape", [(1,), (10,), (7, 5), (1000,)])
def test_random_batches_give_the_same_bits(op, shape):
    rng = np.random.default_rng(SEED)
    q, p = batch(rng.normal(size=(*shape, 4))), batch(rng.normal(size=(*shape, 4)))
    assert_same(op, q, p, rng.normal(size=(*shape, 3)))


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("threads", [2, 3, 4])
@pytest.mark.parametrize("hard", [None, "tiny q", "zero q"])
def test_a_batch_shared_among_threads(op, threads, hard, monkeypatch):
    """Long enough to be split into up to four parts (computed by the worker pool, whatever
    its size); a hard row first, last, and at the bounds of the parts."""
    monkeypatch.setattr(backend, "THREADS", threads)
    n = 4 * 2 * backend.BLOCK + 5
    rng = np.random.default_rng(SEED)
    q = rng.normal(size=(n, 4))
    if hard is not None:
        for k in [0, n // 4, n // 3, n // 2, n // 2 - 1, 2 * n // 3, 3 * n // 4, n - 1]:
            q[k] = [1e-200, 0.0, 3e-201, 0.0] if hard == "tiny q" else 0.0
    p, v = batch(rng.normal(size=(n, 4))), rng.normal(size=(n, 3))
    if hard is None:
        assert TAKEN[op](batch(q), p, v) is not None
    assert_same(op, batch(q), p, v)


@pytest.mark.parametrize("op", OPS)
def test_named_hard_cases(op):
    edges = [
        Quaternion.from_axis_angle(np.array(axis) / np.linalg.norm(axis), angle).to_array()
        for axis, angle in EDGE_ROTATIONS.values()
    ]
    q = batch(edges + GRID_QUATERNIONS)
    p = batch(GRID_QUATERNIONS + edges)
    v = np.array([[1.0, 0.0, 0.0], [0.0, -1.0, 1.0], [1e-8, 2.0, -3.0]] * 30)[: len(q)]
    assert_same(op, q, p, v)


def test_the_compiled_loops_are_taken():
    """Ordinary input runs compiled (the loops do not give up on it)."""
    rng = np.random.default_rng(SEED)
    for shape in [(50,), (5, 10)]:
        q, p = batch(rng.normal(size=(*shape, 4))), batch(rng.normal(size=(*shape, 4)))
        for op in OPS:
            assert TAKEN[op](q, p, rng.normal(size=(*shape, 3))) is not None
    assert _compiled.rotate(q, np.ones((5, 10, 3)).tolist()) is None  # a list: the numpy path


def test_axis_angle_with_one_angle_or_a_broadcast():
    """One Python float angle for a batch of axes runs compiled; an angle that broadcasts,
    a list, an int, a 0-d array or one axis is the numpy path's."""
    rng = np.random.default_rng(SEED)
    axes, angles = rng.normal(size=(4, 5, 3)), rng.uniform(-7, 7, size=(4, 5))
    for angle in [angles, 0.3, -1e300, 2.0**60]:
        assert _compiled.axis_angle_to_matrix(axes, angle) is not None
        assert_same("axis-angle", Quaternion._new(angle, 0, 0, 0, False), None, axes)
    refused = [(axes, angles[0]), (axes, 1), (axes, np.array(0.3)), (axes, angles.tolist()),
               (axes[0, 0], 0.5), (axes.tolist(), angles)]  # fmt: skip
    for axis, angle in refused:
        assert _compiled.axis_angle_to_matrix(axis, angle) is None
    assert_same("axis-angle", batch(rng.normal(size=(5, 4))), None, axes)  # a broadcast


def test_slerp_with_single_quaternions_or_a_single_t():
    """Interpolation between two keys at many times (fewer than a block), or of two batches
    at one time, runs compiled; a t that broadcasts, a list, an int or a 0-d array is the
    numpy path's."""
    rng = np.random.default_rng(SEED)
    k0, k1 = batch(rng.normal(size=(2, 4)))
    q, p = batch(rng.normal(size=(6, 4))), batch(rng.normal(size=(6, 4)))
    t = np.linspace(-0.5, 1.5, 12).reshape(2, 6)
    for args in [(k0, k1, t), (k0, p, t[0]), (q, k1, t[1]), (q, p, 0.3), (k0, p, -2.0)]:
        assert _compiled.slerp(*args) is not None
    long = np.linspace(0, 1, backend.BLOCK)  # two keys and a long t: numpy finds Ω once
    for args in [(q, p, t), (q, p, [0.5] * 6), (q, p, 1), (q, p, np.array(0.5)), (k0, k1, 0.5),
                 (k0, k1, long)]:  # fmt: skip
        assert _compiled.slerp(*args) is None
    assert _compiled.slerp(k0, k1, long[:-1]) is not None
    for q0, q1, tt in [(k0, k1, t), (k0, p, t[0]), (q, p, 0.3), (q, p, t), (q, p, np.array(0.5)),
                       (q, k1, np.full(6, 2.0**52)), (q, k1, np.full(6, 2.0**53))]:  # fmt: skip
        assert_same("slerp", q0, q1, np.stack([tt + 0 * q1.a * q0.a] * 3, axis=-1))


HARD = {
    "a zero quaternion": ([0.0, 0.0, 0.0, 0.0], [1.0, 2.0, 3.0]),
    "huge components": ([1e200, -3e199, 0.0, 2e200], [1.0, 2.0, 3.0]),
    "tiny components": ([1e-200, 3e-201, 0.0, -2e-200], [1.0, 2.0, 3.0]),
    "subnormal components": ([5e-324, 0.0, 1e-310, 0.0], [1.0, 2.0, 3.0]),
    "a tiny vector entry": ([0.5, 0.5, -0.5, 0.5], [1.0, 1e-300, 0.0]),
    "subnormal vector entries": ([0.5, 0.5, -0.5, 0.5], [1e-310, 3e-310, -2e-310]),
    "a product that underflows": ([1.0, 1e-160, 0.0, 0.0], [0.0, 1e-160, 1.0]),
    "a tiny q and a tiny vector": ([1e-100, 2e-100, 3e-100, 1e-100], [1e-220, 0.0, 1e-210]),
    "a huge vector": ([0.5, 0.5, -0.5, 0.5], [1e300, -1e300, 1e299]),
    "components past the compiled range": ([2.0**121, 1.0, 0.0, 0.0], [1.0, 2.0, 3.0]),
    "entries just inside it": ([2.0**-120, 2.0**120, 0.0, 0.0], [2.0**-120, 0.0, 2.0**120]),
    "a product that overflows": ([1e200, 1e200, 1e200, 1e200], [1.0, 0.0, 0.0]),
}


@pytest.mark.parametrize("op", OPS)
@pytest.mark.parametrize("case", HARD, ids=list(HARD))
def test_hard_input_gives_what_the_numpy_path_gives(op, case):
    """One hard row among ordinary ones: the same result or message as the numpy path,
    whether the loop computes the batch (the row is in its range) or hands it over."""
    rng = np.random.default_rng(SEED)
    q = rng.normal(size=(9, 4))
    v = rng.normal(size=(9, 3))
    q[4], v[4] = HARD[case]
    p = q[::-1]  # row 4 meets itself: q₄ q₄ overflows for the huge components
    assert_same(op, batch(q), batch(p), v)


def test_single_quaternions_and_unpickled_arrays():
    """One quaternion (indexed out of a batch) stays on the numpy path, with Python floats;
    float64 arrays that come back from pickle (another dtype object) are compiled."""
    b = batch([[0.5, 0.5, -0.5, 0.5], [1.0, 2.0, 3.0, 4.0]])
    for q in (b[0], b[0, ...]):
        assert type(q.a) is float and _compiled.product(q, q) is None
        for op in OPS:
            assert_same(op, q, b[1], np.array([1.0, 2.0, 3.0]))
    x = pickle.loads(pickle.dumps(np.random.default_rng(SEED).normal(size=(6, 4))))
    q = Quaternion.from_array(x)
    assert _compiled.product(q, q) is not None and _compiled.to_matrix(q) is not None
    assert _compiled.rotate(q, pickle.loads(pickle.dumps(x[:, :3]))) is not None
    for op in OPS:
        assert_same(op, q, q, x[:, 1:])


def test_the_matrix_of_one_quaternion():
    """One quaternion of Python floats: compiled where |q|² is in range, the numpy path's
    (which rescales, or names the zero quaternion) elsewhere; the same bits either way."""
    singles = [Quaternion(*x) for x, _ in HARD.values()]
    singles += [Quaternion(*q) for q in GRID_QUATERNIONS]
    singles += list(batch(np.random.default_rng(SEED).normal(size=(50, 4))))
    for q in singles:
        assert type(q.a) is float
        n2 = q.a * q.a + q.b * q.b + q.c * q.c + q.d * q.d
        taken = _compiled.to_matrix_one(q.a, q.b, q.c, q.d) is not None
        assert taken == (backend._TINY <= n2 < math.inf)
        assert_same("to_matrix", q, None, None)


def test_the_matrix_of_one_quaternion_with_a_slot_written_later():
    """Components written after construction (an int past 2³¹, a float32) are the numpy
    path's: the compiled kernel takes four Python floats alone."""
    for value in (2**32, 2**70, np.float32(0.7), np.int8(100)):
        q = Quaternion(1.0, 0.0, 0.5, 0.0)
        q.b = value
        with np.errstate(over="ignore"):
            assert_same("to_matrix", q, None, None)


def test_broadcasts_strided_and_read_only_components():
    rng = np.random.default_rng(SEED)
    q, p = batch(rng.normal(size=(5, 1, 4))), batch(rng.normal(size=(1, 4, 4)))
    assert_same("product", q, p, None)  # a broadcast: the numpy path
    assert_same("rotate", q, p, rng.normal(size=(5, 4, 3)))
    long = batch(rng.normal(size=(42, 4)))
    strided = long[::3]  # components that are strided views
    assert not strided.a.flags.c_contiguous
    v = rng.normal(size=(14, 6))[:, ::2]
    for op in OPS:
        assert TAKEN[op](strided, long[1::3], v) is not None
        assert_same(op, strided, long[1::3], v)
    frozen = batch(rng.normal(size=(14, 4)))  # read-only components and vectors
    for x in (frozen.a, frozen.b, frozen.c, frozen.d, v):
        x.flags.writeable = False
    for op in OPS:
        assert TAKEN[op](frozen, long[1::3], v) is not None
        assert_same(op, frozen, long[1::3], v)


def test_the_short_product_checks_its_arguments(monkeypatch):
    """A product of 1-d batches shorter than a shared one goes through a loop compiled for
    float64 arrays alone; every other kind of component goes the general way or to numpy,
    and a dtype that numba cannot compile for never reaches it."""
    rng = np.random.default_rng(SEED)
    x = rng.normal(size=(2, 12, 4))
    q, p = batch(x[0]), batch(x[1])
    short, calls = _compiled._short, []
    monkeypatch.setattr(_compiled, "_short", lambda *args: calls.append(args) or short(*args))
    assert TAKEN["product"](q, p, None) is not None and len(calls) == 1  # the short way
    n = _compiled._SHORT
    long = batch(rng.normal(size=(n, 4)))
    assert TAKEN["product"](long, long, None) is not None and len(calls) == 1  # the loop's
    assert _compiled._product_loop.targetoptions["nogil"]  # so threads multiply at once

    def with_components(q, *comps):
        out = Quaternion.from_array(q.to_array())
        out.a, out.b, out.c, out.d = comps
        return out

    class Sub(np.ndarray):
        pass

    masked = np.ma.array(q.a, mask=[True] + [False] * 11)
    unaligned = np.frombuffer(b"\0" + q.a.tobytes(), dtype=np.float64, offset=1)
    cases = {
        "mixed layouts": (q.a, x[0, :, 1], q.c, q.d),  # a strided column among rows
        "a masked component": (masked, q.b, q.c, q.d),
        "an ndarray subclass": (q.a.view(Sub), q.b, q.c, q.d),
        "big-endian": (q.a.astype(">f8"), q.b, q.c, q.d),
        "unaligned": (unaligned, q.b, q.c, q.d),
        "read-only": (np.broadcast_to(q.a, (12,)), q.b, q.c, q.d),
        "stride 0": (np.lib.stride_tricks.as_strided(q.a, (12,), (0,)), q.b, q.c, q.d),
        "float32": (q.a.astype(np.float32), q.b, q.c, q.d),
        "float16": (q.a.astype(np.float16), q.b, q.c, q.d),  # numba has no float16
        "object": (q.a.astype(object), q.b, q.c, q.d),
        "long double": (q.a.astype(np.longdouble), q.b, q.c, q.d),
        "a shorter component": (q.a[:11], q.b, q.c, q.d),
    }
    for name, comps in cases.items():
        r = with_components(q, *comps)
        for left, right in ((r, p), (p, r)):
            fast = _compiled.product(left, right)
            if name in ("a masked component", "an ndarray subclass", "big-endian", "float32",
                        "float16", "object", "long double", "a shorter component"):  # fmt: skip
                assert fast is None, name  # the numpy path's
            else:
                assert fast is not None, name
                expected = Quaternion.from_array(np.stack(comps, axis=-1)) * right
                if left is p:
                    expected = p * Quaternion.from_array(np.stack(comps, axis=-1))
                assert np.array_equal(fast.to_array(), expected.to_array()), name
    calls.clear()
    for name in ("big-endian", "float16", "object", "long double", "float32"):
        assert _compiled.product(with_components(q, *cases[name]), p) is None
    assert not calls  # (numba failed a compilation at each call, or crashed on float16)
    empty = batch(np.empty((0, 4)))
    assert _compiled.product(empty, empty).to_array().shape == (0, 4)
    huge = batch(np.full((3, 4), 1e200))
    assert _compiled.product(huge, huge) is None  # not finite: the numpy path names it


# --- matrix_to_euler ------------------------------------------------------------------

SEQS = [*SEQUENCES, *(seq.upper() for seq in SEQUENCES)]


def spy(monkeypatch, name: str) -> list:
    """What each call of the extra's function ``name`` returns, recorded in the list (the
    library calls it through the module, as ``_fast.name``)."""
    results: list = []
    original = getattr(_compiled, name)

    def recorded(*args):
        results.append(original(*args))
        return results[-1]

    monkeypatch.setattr(_compiled, name, recorded)
    return results


def test_the_library_calls_the_single_and_euler_kernels(monkeypatch):
    """With the extra on, the library's functions do reach its kernels, which compute."""
    monkeypatch.setattr(qmod, "_fast", _compiled)
    calls = {name: spy(monkeypatch, name)
             for name in ("matrix_to_euler", "to_matrix_one", "euler_to_matrix_one")}  # fmt: skip
    R = matrices((4,))
    matrix_to_euler(R, "zxz")
    matrix_to_euler(R[0], "ZXZ")
    matrix_to_euler(R[0], np.str_("xyz"))  # (read by its letters)
    Quaternion(0.5, 0.1, -0.3, 0.8).to_matrix()
    euler_to_matrix([0.1, 0.2, 0.3], "yzy")
    euler_to_matrix(np.array([0.1, 0.2, 0.3]), "YZY")
    assert [len(c) for c in calls.values()] == [3, 1, 2]
    assert all(x is not None for c in calls.values() for x in c)


def euler_both(R, seq, atol=ATOL):
    """The angles (or the ValueError's message) of ``matrix_to_euler`` and the gimbal-lock
    warnings it gave, on the numpy path and compiled."""
    out = []
    for fast in (None, _compiled):
        saved, qmod._fast = qmod._fast, fast
        try:
            with warnings.catch_warnings(record=True) as seen:
                warnings.simplefilter("always")
                try:
                    angles = matrix_to_euler(R, seq, atol)
                except ValueError as exc:
                    angles = str(exc)
            out.append((angles, [str(w.message) for w in seen]))
        finally:
            qmod._fast = saved
    return out


def assert_same_angles(R, seq, atol=ATOL):
    """The numpy path's result (or message) after comparing it with the compiled one."""
    (numpy_path, warned), (compiled, warned_compiled) = euler_both(R, seq, atol)
    assert warned_compiled == warned
    if isinstance(numpy_path, str):
        assert compiled == numpy_path
    elif not LIBM:
        assert compiled.shape == numpy_path.shape
        np.testing.assert_array_max_ulp(compiled, numpy_path, maxulp=4)
    else:
        assert compiled.shape == numpy_path.shape and compiled.dtype == numpy_path.dtype
        assert np.array_equal(compiled, numpy_path)
        assert np.array_equal(np.signbit(compiled), np.signbit(numpy_path))
    return numpy_path


def matrices(shape, seed=SEED):
    rng = np.random.default_rng(seed)
    return batch(rng.normal(size=(*shape, 4))).to_matrix()


@pytest.mark.parametrize("seq", SEQS)
@pytest.mark.parametrize("shape", [(), (1,), (10,), (7, 5), (1000,)])
def test_matrix_to_euler_gives_the_same_bits(seq, shape):
    R = matrices(shape)
    assert _compiled.matrix_to_euler(R, *_parse(seq), ATOL) is not None  # computed by the loop
    assert_same_angles(R, seq)


@pytest.mark.parametrize("seq", SEQS)
def test_the_matrix_of_one_set_of_euler_angles(seq):
    """One set of angles (Python floats in the end: an array, a list, ints) is compiled, with
    the numpy path's bits; batches stay on the numpy path."""
    rng = np.random.default_rng(SEED)
    sets = [*rng.uniform(-7, 7, size=(20, 3)), [1e300, -1e-300, 5e-324], [math.pi, -math.pi / 2, 0],
            [-0.0, 0.0, 1e22], [2.0**60, -(2.0**-60), 7], [0, 1, 2]]  # fmt: skip
    for angles in sets:
        for x in (np.array(angles, dtype=float), list(angles)):
            out = []
            for fast in (None, _compiled):
                saved, qmod._fast = qmod._fast, fast
                try:
                    out.append(euler_to_matrix(x, seq))
                finally:
                    qmod._fast = saved
            assert out[0].shape == out[1].shape == (3, 3)
            if not NUMBA_LIBM:
                np.testing.assert_array_max_ulp(out[1], out[0], maxulp=4)
                continue
            assert np.array_equal(out[0], out[1])
            assert np.array_equal(np.signbit(out[0]), np.signbit(out[1]))


def locked_matrices(seq: str) -> np.ndarray:
    """Matrices at gimbal lock in ``seq`` and next to it (the middle angle 1e-11 and 1e-9
    from the singular value), as euler_to_matrix builds them."""
    proper = seq[0].lower() == seq[2].lower()
    out = []
    for singular in (0.0, math.pi) if proper else (math.pi / 2, -math.pi / 2):
        for off in (0.0, 1e-11, -1e-11, 1e-9, -1e-9):
            for outer in ((0.3, -1.2), (0.0, 0.0), (math.pi, -math.pi / 2)):
                out.append(euler_to_matrix([outer[0], singular + off, outer[1]], seq))
    return np.array(out)


@pytest.mark.parametrize("seq", SEQS)
def test_matrix_to_euler_at_named_hard_cases(seq):
    """Half turns, π ± 1e-8, the identity, the {0, ±1} grid and gimbal lock (with its
    warning): one matrix at a time, and as one batch."""
    edges = [Quaternion.from_axis_angle(np.array(axis) / np.linalg.norm(axis), angle).to_array()
             for axis, angle in EDGE_ROTATIONS.values()]  # fmt: skip
    R = np.concatenate([batch(edges + GRID_QUATERNIONS).to_matrix(), locked_matrices(seq)])
    assert _compiled.matrix_to_euler(R, *_parse(seq), ATOL) is not None
    for one in R:
        assert_same_angles(one, seq)
    assert_same_angles(R, seq)


def put(R, index, value):
    R = R.copy()
    R[index] = value
    return R


EULER_HARD = {
    "a NaN": lambda R: put(R, (0, 0), np.nan),
    "a NaN last": lambda R: put(R, (2, 2), np.nan),
    "an inf": lambda R: put(R, (0, 0), np.inf),
    "an inf in the middle": lambda R: put(R, (1, 1), -np.inf),
    "a reflection": lambda R: -R,
    "a drifted matrix": lambda R: R * (1 + 1e-6),
    "drifted within atol": lambda R: R * (1 + 1e-9),
    "huge entries": lambda R: R * 1e200,
    "tiny entries": lambda R: R * 1e-200,
    "a zero matrix": lambda R: 0 * R,
    "a shear": lambda R: R + np.triu(np.ones((3, 3)), 1) * 1e-3,
}


@pytest.mark.parametrize("case", EULER_HARD, ids=list(EULER_HARD))
@pytest.mark.parametrize("seq", ["xyz", "ZYX", "zxz", "YXY"])
def test_matrix_to_euler_of_hard_input(case, seq):
    """Hard input, alone and as one row of a batch: the same angles or message."""
    R = matrices((9,))
    R[4] = EULER_HARD[case](R[4])
    assert_same_angles(R[4], seq)
    assert_same_angles(R, seq)
    assert_same_angles(R, seq, atol=0.0)
    assert_same_angles(R, seq, atol=1.0)  # a wide tolerance lets more through


class _Lying(float):
    def __float__(self):
        return 1e300


def test_matrix_to_euler_with_an_atol_that_is_not_a_float(monkeypatch):
    """Both paths compare with the float an atol converts to, a long double just below the
    defect, an int past 2⁵³ and a float subclass included, and the loop computes them."""
    taken = spy(monkeypatch, "matrix_to_euler")
    R = euler_to_matrix([0.1, 0.2, 0.3], "xyz") * (1 + 1e-7)
    err = float(np.max(np.abs(R.T @ R - np.eye(3))))
    below = np.longdouble(err) * (1 - np.longdouble(2) ** -60)  # float(below) may be err
    big = np.diag([2.0**30, 1.0, 1.0])  # its defect is 2⁶⁰ exactly
    cases = [(R, below), (big, 2**60 - 1), (big, 2**60), (np.diag([2.0, 1, 1]), _Lying(1e-6)),
             (R, np.float64(err)), (R, np.float32(1e-6)), (R, 1), (R, 0)]  # fmt: skip
    for M, atol in cases:
        for x in (M, M[None], np.repeat(M[None], 3, axis=0)):
            refused = isinstance(assert_same_angles(x, "xyz", atol), str)
            assert (taken[-1] is None) == refused  # the loop refuses what numpy refuses
    assert len(taken) == 3 * len(cases)


@pytest.mark.parametrize("threads", [2, 3, 4])
@pytest.mark.parametrize("hard", [None, "lock", "reflection", "NaN"])
def test_matrix_to_euler_shared_among_threads(threads, hard, monkeypatch):
    monkeypatch.setattr(backend, "THREADS", threads)
    n = 4 * 2 * backend.BLOCK + 5
    R = matrices((n,))
    if hard is not None:
        row = {"lock": euler_to_matrix([0.2, math.pi / 2, 0.1], "xyz"), "reflection": -R[0],
               "NaN": np.full((3, 3), np.nan)}[hard]  # fmt: skip
        for k in [0, n // 4, n // 3, n // 2, n // 2 - 1, 2 * n // 3, 3 * n // 4, n - 1]:
            R[k] = row
    assert_same_angles(R, "xyz")


def test_matrix_to_euler_of_other_kinds_of_input():
    """Strided, read-only, unpickled and empty batches are compiled; other dtypes, lists, other
    shapes and symbols are the numpy path's (with its messages)."""
    R = matrices((6,))
    frozen = R.copy()
    frozen.flags.writeable = False
    unpickled = pickle.loads(pickle.dumps(R))
    kinds = [R.transpose(0, 2, 1), R[::2], frozen, frozen[0], R[2].T, np.empty((0, 3, 3)),
             np.empty((2, 0, 3, 3))]  # fmt: skip
    for x in kinds:
        assert _compiled.matrix_to_euler(x, *_parse("zyx"), ATOL) is not None
        assert_same_angles(x, "zyx")
    others = [
        R.astype(np.float32),
        R.astype(np.longdouble),
        R.tolist(),
        R[0].tolist(),
        np.eye(3, dtype=int),
        np.ma.masked_array(R),
        unpickled,
        R[:, :2],
        R[0, 0],
    ]
    for x in others:
        if _compiled.matrix_to_euler(x, *_parse("zyx"), ATOL) is not None:
            assert x is unpickled  # (another dtype object: the numpy path, as for products)
        assert_same_angles(x, "zyx")
    assert _compiled.matrix_to_euler(R, "xyzz", True, ATOL) is None  # (never a valid sequence)
    assert _compiled.matrix_to_euler(R, *_parse(np.str_("xyz")), ATOL) is not None  # its letters
    assert_same_angles(R, np.str_("xyz"))
    symbols = np.array(sympy.symbols("r:9"), dtype=object).reshape(3, 3)
    assert_same_angles(symbols, "xyz")  # refused by name, before the extra is asked


finite = st.floats(allow_nan=False, allow_infinity=False, width=64)


@settings(max_examples=300)
@given(st.lists(finite, min_size=4, max_size=4), st.lists(finite, min_size=4, max_size=4),
       st.lists(finite, min_size=3, max_size=3))  # fmt: skip
def test_property_any_floats(q, p, v):
    """Any finite components, the extreme ones included: the same bits or the same error."""
    qs, ps, vs = batch([q, [0.5, 0.5, 0.5, 0.5]]), batch([p, q]), np.array([v, v])
    for op in OPS:
        assert_same(op, qs, ps, vs)


def run(code: str, **env) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-c", code], cwd=ROOT, capture_output=True,
                          text=True, env={**os.environ, **env}, timeout=600)  # fmt: skip


def test_switched_on_and_checked_at_import():
    on = run("import rotations.quaternion as q; print(q._fast.__name__)", ROTATIONS_COMPILED="1")
    assert on.returncode == 0 and on.stdout.strip() == "rotations._compiled"
    off = run("import rotations.quaternion as q; print(q._fast)", ROTATIONS_COMPILED="0")
    assert off.returncode == 0 and off.stdout.strip() == "None"
    bad = run("import rotations", ROTATIONS_COMPILED="yes")
    assert bad.returncode != 0 and "ROTATIONS_COMPILED must be 0 or 1, got 'yes'" in bad.stderr
    no_numba = run("import sys; sys.modules['numba'] = None; import rotations",
                   ROTATIONS_COMPILED="1")  # fmt: skip
    assert no_numba.returncode != 0
    assert "ROTATIONS_COMPILED=1 needs numba (pip install numba;" in no_numba.stderr
    without = run("import sys; sys.modules['numba'] = None; import rotations; print('ok')",
                  ROTATIONS_COMPILED="0")  # fmt: skip
    assert without.returncode == 0 and without.stdout.strip() == "ok"  # numba is optional


def test_the_same_tests_pass_compiled():
    """The library's doctests and the suite (but the book, the site, JupyterLab, the planted
    mutants of the numpy kernels and this file), run again with the compiled loops."""
    skip = ["book", "site", "lab", "mutants", "compiled"]
    done = subprocess.run(
        [sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-x", "rotations",
         "tests", *(f"--ignore=tests/test_{name}.py" for name in skip)],
        cwd=ROOT, capture_output=True, text=True, timeout=1800,
        env={**os.environ, "ROTATIONS_COMPILED": "1"},
    )  # fmt: skip
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    assert " passed" in done.stdout
