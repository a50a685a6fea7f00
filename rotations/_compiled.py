"""Compiled loops over the library's own kernels (the optional extra ``compiled``: numba).

Off by default: ``ROTATIONS_COMPILED=1`` in the environment, when rotations is imported,
turns it on (it then needs numba: ``pip install -e ".[compiled]"`` in the repository). The
numpy kernels stay the default and the reference; the tests run both and require the same
bits.

What is compiled is the kernels themselves, ``_hamilton``, ``_matrix_entries`` and
``_rotated`` (the ones the catalogue proves), called element by element in a loop instead
of once per block on arrays; so a product, a matrix or a rotated vector costs no numpy
calls. Only their common case is compiled: batches of one shape; for the product, finite
results; for a matrix, |q|² within the range that needs no rescaling; for a rotation that
too, and components and vector entries that are 0 or within [2⁻¹²⁰, 2¹²⁰] in size, where
no product in the kernel under- or overflows (the numpy path would otherwise rescale). In
compiled code ``_scaled`` is the in-range case alone: f = 1, and NaN for |x|² out of
range, which the loop reports. Anything else is left to the numpy path, which computes it,
or refuses it, exactly as without the extra: a broadcast, a list or another dtype (turned
away before any loop runs), or a zero, huge or tiny quaternion, a vector entry outside the
range, an overflow (the loop reports failure). The values are
the same to the bit; the memory layout of a result is not promised (the components of a
product are the rows of one C array here, while the numpy path's layout varies with the
batch size).

The loops are compiled in each process at their first call (0.3 to 0.8 s each in the last
run of ``benchmarks/run.py``), and again at the first call with another kind of array (strided or
read-only); not cached on disk: numba's cache would not see a change in the kernels of
``quaternion.py`` that it compiled into them.
"""

from __future__ import annotations

import math

import numba
import numpy as np
from numba.extending import overload, register_jitable

from . import _backend
from . import quaternion as _q

__all__ = ["product", "rotate", "to_matrix"]

_TINY = _backend._TINY
_LO, _HI = 2.0**-120, 2.0**120  # rotate: |entries| in which no product under- or overflows

register_jitable(_q._squares)


@overload(_q._scaled)
def _scaled_in_range(xp, x, zero=None):
    def impl(xp, x, zero=None):
        n2 = _q._squares(*x)
        return (1,) + x + (n2 if _TINY <= n2 < math.inf else math.nan,)

    return impl


_hamilton = numba.njit(_q._hamilton)
_matrix_entries = numba.njit(_q._matrix_entries)
_rotated = numba.njit(_q._rotated)


@numba.njit(inline="always")
def _plain(x) -> bool:
    m = abs(x)
    return (m == 0.0) | ((m >= _LO) & (m <= _HI))


# Each loop computes every entry and folds one flag with &, a reduction the compiler
# vectorises (a sum of the entries times 0 or an early return would keep it scalar), and
# reads and writes flat arrays (the strides of a 2-d one, unknown when compiling, would
# keep it scalar too). A loop computes the items lo to hi, so that the worker threads
# share a batch by their bounds alone (no other kind of array to compile for); it slices
# there and runs from 0 (a loop from lo stays scalar).


@numba.njit(nogil=True)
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


@numba.njit(nogil=True)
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


@numba.njit(inline="always")
def _all_plain(x) -> bool:
    ok = True
    for j in range(len(x)):
        ok &= _plain(x[j])
    return ok


@numba.njit
def _rotate_chunk(a, b, c, d, v, out) -> bool:
    ok = _all_plain(a) & _all_plain(b) & _all_plain(c) & _all_plain(d) & _all_plain(v)
    for i in range(len(a)):
        r = _rotated(None, a[i], b[i], c[i], d[i], v[3 * i], v[3 * i + 1], v[3 * i + 2])
        out[3 * i], out[3 * i + 1], out[3 * i + 2] = r
        ok &= r[0] == r[0]  # NaN where |q|² is out of range (a zero q)
    return ok


@numba.njit(nogil=True)
def _rotate_loop(a, b, c, d, v, out, lo, hi) -> bool:
    """``v``, ``out``: the vectors' entries, flat; the entries are checked a chunk at a
    time, each chunk's just before its rotations (then in the cache)."""
    ok = True
    for i in range(lo, hi, _CHUNK):
        j = min(hi, i + _CHUNK)
        ok &= _rotate_chunk(a[i:j], b[i:j], c[i:j], d[i:j], v[3 * i : 3 * j], out[3 * i : 3 * j])
    return ok


_CHUNK = 4096  # a loop over slices (a loop over start:stop of the whole arrays stays scalar)


def _run(loop, ins: list, n: int) -> bool:
    """``loop(*ins, 0, n)``, shared among the worker threads for a long batch (the loops
    release the GIL)."""
    if n < _SHARED:
        return loop(*ins, 0, n)
    workers = min(_backend.THREADS, n // (2 * _backend.BLOCK))
    if workers <= 1:
        return loop(*ins, 0, n)
    bounds = np.linspace(0, n, workers + 1).astype(int).tolist()
    pool = _backend._pool()
    jobs = [pool.submit(loop, *ins, lo, hi) for lo, hi in zip(bounds, bounds[1:], strict=False)]
    return all([job.result() for job in jobs])


def _flat(q, p=None) -> list | None:
    """The components of ``q`` (and ``p``) flattened, if they all are float64 arrays of
    one shape (no broadcast, no symbols, not 0-d: a single quaternion is the numpy path's)."""
    comps = [q.a, q.b, q.c, q.d] if p is None else [q.a, q.b, q.c, q.d, p.a, p.b, p.c, p.d]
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


_F64 = np.dtype(float)
_SHARED = 4 * _backend.BLOCK  # the least batch the threads share (2 BLOCK items each)


def product(q, p):
    """The products ``q p`` (a Quaternion), or None: the numpy path computes them."""
    ins = _flat(q, p)
    if ins is None:
        return None
    shape = q.a.shape
    out = np.empty((4, *shape))
    flat = out if len(shape) == 1 else out.reshape((4, -1))
    if not _run(_product_loop, [*ins, flat], len(ins[0])):
        return None
    prod = object.__new__(_q.Quaternion)
    prod.a, prod.b, prod.c, prod.d, prod.symbolic = out[0], out[1], out[2], out[3], False
    return prod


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
