"""Compiled loops over the library's own kernels (the optional extra ``compiled``: numba).

Off by default: ``ROTATIONS_COMPILED=1`` in the environment, when rotations is imported,
turns it on (it then needs numba: ``pip install -e ".[compiled]"`` in the repository). The
numpy kernels stay the default and the reference; the tests run both and compare them.

What is compiled is the kernels themselves, ``_hamilton``, ``_matrix_entries``,
``_rotated``, ``_slerp`` and ``_rodrigues``, for ``matrix_to_euler`` ``_defects``,
``_shepperd``, ``_canonical`` and ``_euler_angles``, and for one set of Euler angles
``_euler_matrix`` (the ones the catalogue proves), called element by element in a loop
instead of once per block on arrays; so a product, a matrix, a rotated vector, a slerp, the
matrix of an axis and angle or the Euler angles of a matrix cost no numpy arithmetic, only
the allocation of the result. In compiled code their ``xp`` is one number at a time,
computed as the numpy namespace computes it: the C library's sqrt, sin, atan2 and tan, and
the cosine and sine from the tangent of the half angle; for one set of Euler angles, as the
namespace PY does, the C library's cosine and sine.

Only the common case is compiled: float64 arrays of one shape (for slerp, q0, q1 and t each
a single one, Python floats, or a batch of that shape, the short way only, and not two
single keys with a t of a block (32768) or more, where the numpy path, which finds their
angle once instead of per item, is quicker; for an axis and angle, one Python float angle
may go with a batch of axes; for Euler angles, one float64 matrix or a batch of any strides,
in any of the 24 sequences; for a matrix, one quaternion of Python floats too; for Euler
angles to a matrix, one set of angles alone). Then, for the product, finite results; for the
others, |q|² (or |axis|²) within the range that needs no rescaling; for a rotation, also
components and vector entries that are 0 or within [2⁻¹²⁰, 2¹²⁰] in size, where no product
in the kernel under- or overflows (the numpy path would otherwise rescale); for slerp, a
finite t of at most 2⁵² in size. In compiled code ``_scaled`` is the in-range case alone: f
= 1, and NaN for |x|² out of range, which the loop reports. Anything else goes to the numpy
path, with the same results and errors as without the extra: other broadcasts, lists, other
dtypes (turned away before any loop runs), or,
found by the loop, which has then computed the whole batch once for nothing, a non-finite
product, a zero, huge or tiny quaternion or axis, a vector entry outside the range, a t out
of range, a matrix that is not a rotation within ``atol`` (the loop stops at the first; the
numpy path names what is wrong). (Where the numpy path rescales a rotation and computes it
again, the second computation may run in the loop.)

The product of two 1-d batches of fewer than 4096 items is a single call, with no
check in Python but that the components are float64 ndarrays (not a subclass, the dtype
object itself) and the first of each quaternion has one dimension: numba types the
arguments at each call, and the code it compiled for another rank, or for components of
other lengths, computes nothing and says so.

The values are the same to the bit (for slerp, an axis and angle and Euler angles, where
numpy's float64 sin, arctan2 and tan are the C library's, as on the x86-64 machine without
AVX-512 that the tests ran on; numpy's own loops for other processors may differ in the last
bit, and the tests then allow 4 ulps); the memory layout of a result is not promised (the
components of a product are the rows of one C array here, while the numpy path's layout
varies with the batch size).

The loops are compiled in each process at their first call (the last run of
``benchmarks/run.py`` quotes the time of each, in its results), and again at the first call
with another kind of array (strided, Fortran-ordered or read-only) or another mix of single
and batch inputs, and, for one set of Euler angles, once for each of the 12 orders of the
product; not cached on disk: numba's cache would not see a change in the kernels of the
other modules (``quaternion.py``, ``axis_angle.py``, ``euler.py``, ``matrices.py``,
``_backend.py``, and the product of turns that ``euler.py`` writes out) compiled into them.
Module constants such as ``_TINY`` or ``_LOCK_TOL`` are read when a loop compiles.
"""

from __future__ import annotations

import math
from functools import cache, partial

import numba
import numpy as np
from numba import types
from numba.core.imputils import lower_constant
from numba.extending import (
    models,
    overload,
    overload_attribute,
    overload_method,
    register_jitable,
    register_model,
    typeof_impl,
)

from . import _backend
from . import axis_angle as _axis_angle
from . import euler as _euler
from . import matrices as _matrices
from . import quaternion as _q

__all__ = [
    "axis_angle_to_matrix",
    "euler_to_matrix_one",
    "matrix_to_euler",
    "product",
    "rotate",
    "slerp",
    "to_matrix",
    "to_matrix_one",
]

_TINY = _backend._TINY
_LO, _HI = 2.0**-120, 2.0**120  # rotate: |entries| in which no product under- or overflows
_T_MAX = _q._T_MAX  # slerp: the largest |t|

register_jitable(_q._squares)


@overload(_q._scaled)
def _scaled_in_range(xp, x, zero=None):
    def impl(xp, x, zero=None):
        n2 = _q._squares(*x)
        return (1,) + x + (n2 if _TINY <= n2 < math.inf else math.nan,)

    return impl


def _namespace(name: str):
    """An object that compiled code takes for a constant of its own type (returned too), on
    which the namespace's functions are registered as methods."""
    kind = type(f"{name}Type", (types.Dummy,), {})
    instance_type = kind(f"rotations.{name}")
    register_model(kind)(models.OpaqueModel)
    lower_constant(kind)(lambda context, builder, ty, value: context.get_dummy_value())
    value = type(name, (), {})()
    typeof_impl.register(type(value))(lambda value, context: instance_type)
    return value, kind


# xp of the kernels in compiled code: one number at a time, computed as the numpy namespace
# NP computes it (math's sqrt, sin, atan2 and tan are the C library's, as numpy's float64
# ones are where it has no loops of its own)
_MATH, _MathType = _namespace("xp")
overload_method(_MathType, "sqrt")(lambda xp, x: lambda xp, x: math.sqrt(x))
overload_method(_MathType, "sin")(lambda xp, x: lambda xp, x: math.sin(x))
overload_method(_MathType, "atan2")(lambda xp, y, x: lambda xp, y, x: math.atan2(y, x))
overload_method(_MathType, "where")(lambda xp, c, x, y: lambda xp, c, x, y: x if c else y)
overload_method(_MathType, "any")(lambda xp, x: lambda xp, x: bool(x))
overload_method(_MathType, "cos_sin")(
    lambda xp, x: lambda xp, x: _backend._cos_sin_of_tan(math.tan(x * 0.5))
)
overload_attribute(_MathType, "pi")(lambda xp: lambda xp: math.pi)
overload_method(_MathType, "choose")(lambda xp, k, options: lambda xp, k, options: options[k])


@overload_method(_MathType, "argmax")
def _argmax(xp, v0, v1, v2, v3):  # the first of the largest (finite here), as np.argmax
    def impl(xp, v0, v1, v2, v3):
        k, best = 0, v0
        if v1 > best:
            k, best = 1, v1
        if v2 > best:
            k, best = 2, v2
        return 3 if v3 > best else k

    return impl


@overload_method(_MathType, "maxabs")
def _maxabs(xp, v0, v1, v2, v3, v4, v5):  # NaN if any is NaN, as np.maximum
    def impl(xp, v0, v1, v2, v3, v4, v5):
        m = abs(v0)
        for v in (v1, v2, v3, v4, v5):
            x = abs(v)
            if x > m or x != x:  # (a NaN m stays)
                m = x
        return m

    return impl


# the angle wrap of one number: PY's, which computes NP.wrap's bits (tests/test_fast_paths.py)
_wrap = register_jitable(_backend.PY.wrap)
overload_method(_MathType, "wrap")(lambda xp, x: lambda xp, x: _wrap(x))


# xp of the kernels of one rotation: Python's math, as the namespace PY computes (numpy's
# path for one set of Euler angles takes math's cosine and sine, not the half tangent)
_PY_MATH, _PyMathType = _namespace("py")
overload_method(_PyMathType, "cos_sin")(lambda xp, x: lambda xp, x: (math.cos(x), math.sin(x)))

for _kernel in (_q._normalized, _q._canonical, _q._slerp_angle, _q._slerp_weights,
                _q._matrix_of, _q._shepperd, _backend._cos_sin_of_tan, _matrices._gram,
                _matrices._det, _matrices._defects, _matrices._rejected, _matrices._principal,
                _euler._half_angle_parts):  # fmt: skip
    register_jitable(_kernel)
# numpy's rules for floats: x / 0 is ±inf or NaN, as in the numpy kernels (not an error)
_jit = partial(numba.njit, error_model="numpy")
_loop = partial(_jit, nogil=True)
_hamilton = _jit(_q._hamilton)
_matrix_entries = _jit(_q._matrix_entries)
_rotated = _jit(_q._rotated)
_slerp = _jit(_q._slerp)
_rodrigues = _jit(_axis_angle._rodrigues)
_euler_angles = _jit(_euler._euler_angles)
_euler_matrix = _jit(_euler._euler_matrix)


def _at(x, i):
    """``x[i]``, or ``x`` itself if it is a number (a single quaternion or t)."""
    return x[i] if isinstance(x, np.ndarray) else x


@overload(_at)
def _at_compiled(x, i):
    if isinstance(x, types.Array):
        return lambda x, i: x[i]
    return lambda x, i: x


@_jit(inline="always")
def _plain(x) -> bool:
    m = abs(x)
    return (m == 0.0) | ((m >= _LO) & (m <= _HI))


# Each loop computes every entry and folds one flag with &, a reduction the compiler
# vectorises (a sum of the entries times 0 or an early return would keep it scalar), and
# reads and writes flat arrays (the strides of a 2-d one, unknown when compiling, would
# keep it scalar too). A loop computes the items lo to hi, so that the worker threads
# share a batch by their bounds alone (no other kind of array to compile for); it slices
# there and runs from 0 (a loop from lo stays scalar).


@_loop
def _product_loop(a1, b1, c1, d1, a2, b2, c2, d2, out, lo, hi) -> bool:
    """``out``: (4, n), C order, one row per component."""
    a1, b1, c1, d1 = a1[lo:hi], b1[lo:hi], c1[lo:hi], d1[lo:hi]
    a2, b2, c2, d2 = a2[lo:hi], b2[lo:hi], c2[lo:hi], d2[lo:hi]
    o0, o1, o2, o3 = out[0, lo:hi], out[1, lo:hi], out[2, lo:hi], out[3, lo:hi]
    ok = True
    for i in range(hi - lo):
        r = _hamilton(None, a1[i], b1[i], c1[i], d1[i], a2[i], b2[i], c2[i], d2[i])
        o0[i], o1[i], o2[i], o3[i] = r
        s = r[0] + r[1] + r[2] + r[3]
        ok &= s - s == 0.0  # False for inf or NaN (or a sum that overflows: numpy decides)
    return ok


@_loop
def _matrix_loop(a, b, c, d, out, lo, hi) -> bool:
    """``out``: the matrices' entries, flat, row by row."""
    a, b, c, d, out = a[lo:hi], b[lo:hi], c[lo:hi], d[lo:hi], out[9 * lo : 9 * hi]
    ok = True
    for i in range(hi - lo):
        r = _matrix_entries(None, a[i], b[i], c[i], d[i])
        for k in range(9):
            out[9 * i + k] = r[k]
        ok &= r[0] == r[0]  # NaN where |q|² is out of range
    return ok


@_jit(inline="always")
def _all_plain(x) -> bool:
    ok = True
    for j in range(len(x)):
        ok &= _plain(x[j])
    return ok


@_jit
def _rotate_chunk(a, b, c, d, v, out) -> bool:
    ok = _all_plain(a) & _all_plain(b) & _all_plain(c) & _all_plain(d) & _all_plain(v)
    for i in range(len(a)):
        r = _rotated(None, a[i], b[i], c[i], d[i], v[3 * i], v[3 * i + 1], v[3 * i + 2])
        out[3 * i], out[3 * i + 1], out[3 * i + 2] = r
        ok &= r[0] == r[0]  # NaN where |q|² is out of range (a zero q)
    return ok


@_loop
def _rotate_loop(a, b, c, d, v, out, lo, hi) -> bool:
    """``v``, ``out``: the vectors' entries, flat; the entries are checked a chunk at a
    time, each chunk's just before its rotations (then in the cache)."""
    ok = True
    for i in range(lo, hi, _CHUNK):
        j = min(hi, i + _CHUNK)
        ok &= _rotate_chunk(a[i:j], b[i:j], c[i:j], d[i:j], v[3 * i : 3 * j], out[3 * i : 3 * j])
    return ok


@_loop
def _slerp_loop(a0, b0, c0, d0, a1, b1, c1, d1, t, out, lo, hi) -> bool:
    """Each input a flat array or one number; ``out``: (4, n), one row per component."""
    o0, o1, o2, o3 = out[0], out[1], out[2], out[3]
    ok = True
    for i in range(lo, hi):  # sines and atan2 are calls: no vector loop to keep
        ti = _at(t, i)
        r = _slerp(_MATH, _at(a0, i), _at(b0, i), _at(c0, i), _at(d0, i),
                   _at(a1, i), _at(b1, i), _at(c1, i), _at(d1, i), ti)  # fmt: skip
        o0[i], o1[i], o2[i], o3[i] = r
        # False for NaN (|q|² out of range) and for a t that is not finite or too large
        ok &= (r[0] == r[0]) & (abs(ti) <= _T_MAX)
    return ok


@_loop
def _rodrigues_loop(w, theta, out, lo, hi) -> bool:
    """``w``, ``out``: the axes' and the matrices' entries, flat; ``theta`` flat or one."""
    w, out = w[3 * lo : 3 * hi], out[9 * lo : 9 * hi]
    ok = True
    for i in range(hi - lo):
        r = _rodrigues(_MATH, w[3 * i], w[3 * i + 1], w[3 * i + 2], _at(theta, lo + i))
        for k in range(9):
            out[9 * i + k] = r[k]
        ok &= r[0] == r[0]  # NaN where |w|² is out of range or θ not finite
    return ok


# matrix_to_euler: the 24 sequences by number (quicker to pass than the plan, a tuple)
_SEQUENCES = [(axes, extrinsic) for axes in _euler.SEQUENCES for extrinsic in (True, False)]
_CODES = {parsed: k for k, parsed in enumerate(_SEQUENCES)}
_PLANS = tuple(_euler._plan(axes, extrinsic) for axes, extrinsic in _SEQUENCES)
_EXTRINSIC = tuple(extrinsic for _, extrinsic in _SEQUENCES)


@_jit(inline="always")
def _euler_of(r, code, atol) -> tuple:
    """(status, the three angles) of the matrix of entries ``r`` (row by row): status 0, or
    1 at gimbal lock, or 2 for a matrix that is no rotation, or not finite (the numpy path
    then names what is wrong)."""
    err, det = _matrices._defects(_MATH, *r)
    if _matrices._rejected(err, det, atol):
        return 2, 0.0, 0.0, 0.0
    a, b, c, d = _q._canonical(_MATH, *_q._shepperd(_MATH, *r))
    first, beta, third, lock = _euler_angles(_MATH, _PLANS[code], _EXTRINSIC[code],
                                             a + 0.0, b + 0.0, c + 0.0, d + 0.0)  # fmt: skip
    return 1 if lock else 0, first + 0.0, beta + 0.0, third + 0.0


@_jit
def _euler_one(R, code, atol, out) -> int:
    """One matrix ``R`` (3, 3) into ``out`` (3,)."""
    r = (R[0, 0], R[0, 1], R[0, 2], R[1, 0], R[1, 1], R[1, 2], R[2, 0], R[2, 1], R[2, 2])
    status, out[0], out[1], out[2] = _euler_of(r, code, atol)
    return status


@_loop
def _euler_loop(m, code, atol, out, lo, hi) -> int:
    """``m``: (n, 9), the matrices row by row; ``out``: (n, 3). The largest status (2 at
    the first matrix that is no rotation)."""
    worst = 0
    for i in range(lo, hi):
        r = (m[i, 0], m[i, 1], m[i, 2], m[i, 3], m[i, 4], m[i, 5], m[i, 6], m[i, 7], m[i, 8])
        status, out[i, 0], out[i, 1], out[i, 2] = _euler_of(r, code, atol)
        if status == 2:
            return 2
        worst = max(worst, status)
    return worst


_CHUNK = 4096  # a loop over slices (a loop over start:stop of the whole arrays stays scalar)


def _run(loop, ins: list, n: int, join=all) -> bool | int:
    """``loop(*ins, 0, n)``, shared among the worker threads for a long batch (the loops
    release the GIL); ``join`` makes one result of the parts'."""
    if n < _SHARED:
        return loop(*ins, 0, n)
    workers = min(_backend.THREADS, n // (2 * _backend.BLOCK))
    if workers <= 1:
        return loop(*ins, 0, n)
    bounds = np.linspace(0, n, workers + 1).astype(int).tolist()
    pool = _backend._pool()
    jobs = [pool.submit(loop, *ins, lo, hi) for lo, hi in zip(bounds, bounds[1:], strict=False)]
    return join([job.result() for job in jobs])


def _flat(q) -> list | None:
    """The components of ``q`` flattened, if they are float64 arrays of one shape (no
    broadcast, no symbols, not 0-d: a single quaternion is the numpy path's)."""
    comps = [q.a, q.b, q.c, q.d]
    if not _same(comps):
        return None
    return comps if comps[0].ndim == 1 else [x.reshape(-1) for x in comps]


def _same(arrays: list) -> bool:
    """Whether ``arrays`` are float64 ndarrays of one shape, not 0-d."""
    shape = arrays[0].shape if type(arrays[0]) is np.ndarray else ()
    for x in arrays:  # one loop, "is" for float64: the quickest tests in Python
        if type(x) is not np.ndarray or x.shape != shape or x.dtype is not _F64:
            # an unpickled float64 array has another dtype object
            return bool(shape) and all(
                type(x) is np.ndarray and x.shape == shape and x.dtype == _F64 for x in arrays
            )
    return bool(shape)


_F64 = _backend._F64  # float64 (an array's dtype is this object, unless unpickled)
_SHARED = 4 * _backend.BLOCK  # the least batch the threads share (2 BLOCK items each)


def _product_short(a1, b1, c1, d1, a2, b2, c2, d2, out) -> int:
    """The products of short 1-d float64 batches into ``out`` (4, n): 0, or 1 where a product
    is not finite, or 2, nothing computed: the arrays are of another kind or length."""


@overload(_product_short)
def _product_short_typed(a1, b1, c1, d1, a2, b2, c2, d2, out):
    ins = (a1, b1, c1, d1, a2, b2, c2, d2)
    if not all(isinstance(x, types.Array) and x.ndim == 1 and x.dtype == types.float64
               for x in ins) or out != types.Array(types.float64, 2, "C"):  # fmt: skip
        return lambda a1, b1, c1, d1, a2, b2, c2, d2, out: 2  # decided when compiling

    def impl(a1, b1, c1, d1, a2, b2, c2, d2, out):
        n = out.shape[1]
        if not (len(a1) == n and len(b1) == n and len(c1) == n and len(d1) == n
                and len(a2) == n and len(b2) == n and len(c2) == n and len(d2) == n):  # fmt: skip
            return 2
        return 0 if _product_loop(a1, b1, c1, d1, a2, b2, c2, d2, out, 0, n) else 1

    return impl


@_jit  # with the GIL (releasing it costs more than these few items take)
def _short(a1, b1, c1, d1, a2, b2, c2, d2, out) -> int:
    """_product_short, compiled for each kind of arguments at its first call: numba's own
    typing of them, at every call, picks the code (the caller has checked in Python only
    what numba cannot: the class, the dtype, and the rank of the first components)."""
    return _product_short(a1, b1, c1, d1, a2, b2, c2, d2, out)


def product(q, p):
    """The products ``q p`` (a Quaternion), or None: the numpy path computes them."""
    a1, b1, c1, d1, a2, b2, c2, d2 = q.a, q.b, q.c, q.d, p.a, p.b, p.c, p.d
    # ndarray subclasses (numba would read a masked array's data alone), dtypes numba has
    # no code for (float16, another byte order: an error, or a failed compilation at each
    # call), broadcasts and batches of _SHORT or more (computed without the GIL, so that
    # Python threads multiply at the same time) go the general way
    if type(a1) is type(b1) is type(c1) is type(d1) is type(a2) is type(b2) is type(c2) \
            is type(d2) is _ND and a1.dtype is b1.dtype is c1.dtype is d1.dtype is a2.dtype \
            is b2.dtype is c2.dtype is d2.dtype is _F64 and a1.ndim == a2.ndim == 1 \
            and (n := len(a1)) < _SHORT:  # fmt: skip
        out = _empty((4, n))
        status = _short(a1, b1, c1, d1, a2, b2, c2, d2, out)  # not *ins: quicker
        if status == 0:
            prod = _new(_Quaternion)  # Quaternion._new, one call fewer
            prod.a, prod.b, prod.c, prod.d, prod.symbolic = out[0], out[1], out[2], out[3], False
            return prod
        if status == 1:
            return None
    ins = [a1, b1, c1, d1, a2, b2, c2, d2]
    if not _same(ins):
        return None
    flat = [x.reshape(-1) for x in ins]
    out = np.empty((4, *ins[0].shape))
    if not _run(_product_loop, [*flat, out.reshape((4, -1))], len(flat[0])):
        return None
    return _q.Quaternion._new(out[0], out[1], out[2], out[3], False)


_ND, _empty, _new, _Quaternion = np.ndarray, np.empty, object.__new__, _q.Quaternion
_SHORT = 4096  # the items of a short product: at most about 10 µs with the GIL held


@_jit(inline="always")
def _store3x3(r, out) -> None:
    """The nine entries ``r`` (row by row) into ``out`` (3, 3)."""
    out[0, 0], out[0, 1], out[0, 2] = r[0], r[1], r[2]
    out[1, 0], out[1, 1], out[1, 2] = r[3], r[4], r[5]
    out[2, 0], out[2, 1], out[2, 2] = r[6], r[7], r[8]


@_jit
def _one_matrix(a, b, c, d, out) -> bool:
    """The matrix of one quaternion into ``out`` (3, 3); False where |q|² is out of range."""
    r = _matrix_entries(None, a, b, c, d)
    _store3x3(r, out)
    return r[0] == r[0]


def to_matrix_one(a: float, b: float, c: float, d: float) -> np.ndarray | None:
    """The matrix (3, 3) of the quaternion of Python floats ``(a, b, c, d)``, or None: the
    numpy path computes it (|q|² out of range)."""
    out = _empty((3, 3))
    return out if _one_matrix(a, b, c, d, out) else None


@cache  # (two threads at the first call of an order may both compile it: no harm)
def _angles_matrix(order: tuple):
    """``f(t0, t1, t2, out)``: the matrix of one set of Euler angles (Python floats, in the
    order of the product) into ``out`` (3, 3), for the axes ``order`` (a constant of f,
    compiled at its first call: once per order, 12 in all)."""
    product = _jit(_euler._turns_product(order))

    @_jit
    def one(t0, t1, t2, out):
        _store3x3(_euler_matrix(_PY_MATH, order, product, t0, t1, t2), out)

    return one


def euler_to_matrix_one(order: tuple, t0: float, t1: float, t2: float) -> np.ndarray:
    """The matrix (3, 3) of one set of finite Euler angles (Python floats, in the order of
    the product ``order``), computed as the numpy path computes it."""
    out = _empty((3, 3))
    _angles_matrix(order)(t0, t1, t2, out)
    return out


def to_matrix(q) -> np.ndarray | None:
    """The matrices ``(*shape, 3, 3)`` of ``q``, or None: the numpy path computes them."""
    ins = _flat(q)
    if ins is None:
        return None
    n = len(ins[0])
    out = np.empty(9 * n)
    return out.reshape((*q.a.shape, 3, 3)) if _run(_matrix_loop, [*ins, out], n) else None


def rotate(q, v) -> np.ndarray | None:
    """The vectors ``v`` (a float array of shape ``(*shape, 3)``) rotated by ``q``, or
    None: the numpy path computes them (and checks ``v``; the loop refuses inf and NaN)."""
    ins = _flat(q)
    if ins is None or not _same([v]) or v.shape != (*q.a.shape, 3):
        return None
    out = np.empty(v.size)
    ok = _run(_rotate_loop, [*ins, v.reshape(-1), out], len(ins[0]))
    return out.reshape(v.shape) if ok else None


def slerp(q0, q1, t):
    """``slerp(q0, q1, t)`` the short way (a Quaternion), or None: the numpy path computes
    it. Each of q0, q1 and t is a single one (Python floats) or a batch, and the batches
    have one shape."""
    ins, shape = [], None
    for group in ([q0.a, q0.b, q0.c, q0.d], [q1.a, q1.b, q1.c, q1.d], [t]):
        if type(group[0]) is float:
            if not all([type(x) is float for x in group]):
                return None
        elif not _same(group) or shape is not None and group[0].shape != shape:
            return None
        else:
            shape = group[0].shape
            if len(shape) != 1:
                group = [x.reshape(-1) for x in group]
        ins += group
    if shape is None:  # no batch: the Python floats' path
        return None
    if type(q0.a) is float and type(q1.a) is float and ins[-1].size >= _backend.BLOCK:
        # two single keys and a long t: the numpy path finds their angle once, not per item
        return None
    out = np.empty((4, *shape))
    n = out[0].size
    if not _run(_slerp_loop, [*ins, out if len(shape) == 1 else out.reshape((4, -1))], n):
        return None
    return _q.Quaternion._new(out[0], out[1], out[2], out[3], False)


def axis_angle_to_matrix(axis, angle) -> np.ndarray | None:
    """The matrices ``(*shape, 3, 3)`` for the axes ``(*shape, 3)`` and the angles (of
    ``shape``, or one Python float), or None: the numpy path computes them."""
    if not _same([axis]) or axis.ndim < 2 or axis.shape[-1] != 3:
        return None
    shape = axis.shape[:-1]
    if type(angle) is not float:
        if not _same([angle]) or angle.shape != shape:
            return None
        angle = angle.reshape(-1)
    w = axis.reshape(-1)
    n = len(w) // 3
    out = np.empty(9 * n)
    return out.reshape((*shape, 3, 3)) if _run(_rodrigues_loop, [w, angle, out], n) else None


def matrix_to_euler(R, axes: str, extrinsic: bool, atol: float) -> tuple[np.ndarray, bool] | None:
    """``(angles, locked)``: the angles ``(*shape, 3)`` of the matrices ``R`` (a float64 array
    of shape ``(*shape, 3, 3)``) in the sequence that ``euler._parse`` read as ``axes,
    extrinsic``, and whether one is at gimbal lock; or None: the numpy path computes them
    (and says what is wrong with R)."""
    if type(R) is not _ND or R.dtype is not _F64:
        return None
    code = _CODES.get((axes, extrinsic))
    if R.shape == (3, 3) and code is not None:
        out = _empty(3)
        status = _euler_one(R, code, atol, out)
    elif R.shape[-2:] == (3, 3) and code is not None:
        m = R.reshape(-1, 9)
        out = _empty((len(m), 3))
        status = _run(_euler_loop, [m, code, atol, out], len(m), max)
        out = out.reshape(R.shape[:-1])
    else:
        return None
    return None if status == 2 else (out, status == 1)
