"""Compiled loops over the library's own kernels (the optional extra ``compiled``: numba).

Off by default: ``ROTATIONS_COMPILED=1`` in the environment, when rotations is imported,
turns it on (it then needs numba, ``pip install rotations[compiled]``). The numpy kernels
stay the default and the reference; the tests run both and require the same bits.

What is compiled is the kernels themselves, ``_hamilton``, ``_matrix_entries`` and
``_rotated`` (the ones the catalogue proves), called element by element in a loop instead
of once per block on arrays; so a product, a matrix or a rotated vector costs no numpy
calls. Only their common case is compiled: batches of one shape, |q|² within the range
that needs no rescaling, and for a rotation components and vector entries that are 0 or
within [2⁻¹²⁰, 2¹²⁰] in size, where no product in the kernel under- or overflows (the
numpy path would otherwise rescale). In compiled code ``_scaled`` is that case alone: f = 1,
and NaN for |x|² out of range, which the loop reports. Anything else (a broadcast, a zero,
huge or tiny quaternion, an overflow) makes a loop report failure, and the numpy path
computes it, or refuses it, exactly as without the extra.

The loops are compiled in each process at their first call (about half a second each), not
cached on disk: numba's cache would not see a change in the kernels of ``quaternion.py``
that it compiled into them.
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
# vectorises (a sum of the entries times 0 or an early return would keep it scalar).


@numba.njit(nogil=True)
def _product_loop(a1, b1, c1, d1, a2, b2, c2, d2, out) -> bool:
    ok = True
    for i in range(out.shape[1]):
        r = _hamilton(None, a1[i], b1[i], c1[i], d1[i], a2[i], b2[i], c2[i], d2[i])
        out[0, i], out[1, i], out[2, i], out[3, i] = r
        s = r[0] + r[1] + r[2] + r[3]
        ok &= s - s == 0.0  # False for inf or NaN (or a sum that overflows: numpy decides)
    return ok


@numba.njit(nogil=True)
def _matrix_loop(a, b, c, d, out) -> bool:
    ok = True
    for i in range(out.shape[0]):
        r = _matrix_entries(None, a[i], b[i], c[i], d[i])
        out[i, 0, 0], out[i, 0, 1], out[i, 0, 2] = r[0], r[1], r[2]
        out[i, 1, 0], out[i, 1, 1], out[i, 1, 2] = r[3], r[4], r[5]
        out[i, 2, 0], out[i, 2, 1], out[i, 2, 2] = r[6], r[7], r[8]
        ok &= r[0] == r[0]  # NaN where |q|² is out of range
    return ok


@numba.njit(nogil=True)
def _rotate_loop(a, b, c, d, v, out) -> bool:
    ok = True
    for i in range(out.shape[0]):
        x0, x1, x2 = v[i, 0], v[i, 1], v[i, 2]
        r = _rotated(None, a[i], b[i], c[i], d[i], x0, x1, x2)
        out[i, 0], out[i, 1], out[i, 2] = r
        ok &= (_plain(a[i]) & _plain(b[i]) & _plain(c[i]) & _plain(d[i])
               & _plain(x0) & _plain(x1) & _plain(x2) & (r[0] == r[0]))  # fmt: skip
    return ok


def _run(loop, ins: list, out: np.ndarray, n: int, axis: int) -> bool:
    """``loop(*ins, out)``, shared among the worker threads for a long batch (the loops
    release the GIL); ``axis`` is the axis of ``out`` along the batch."""
    workers = min(_backend.THREADS, n // (2 * _backend.BLOCK))
    if workers <= 1:
        return loop(*ins, out)
    bounds = np.linspace(0, n, workers + 1).astype(int).tolist()
    parts = [slice(lo, hi) for lo, hi in zip(bounds[:-1], bounds[1:], strict=True)]
    cut = (slice(None),) * axis
    jobs = [_backend._pool().submit(loop, *(x[s] for x in ins), out[(*cut, s)]) for s in parts]
    return all([job.result() for job in jobs])


def _flat(q, p=None) -> list | None:
    """The components of ``q`` (and ``p``) flattened, if they all are float arrays of one
    shape (no broadcast, no symbols)."""
    comps = (q.a, q.b, q.c, q.d) if p is None else (q.a, q.b, q.c, q.d, p.a, p.b, p.c, p.d)
    shape = q.a.shape if type(q.a) is np.ndarray else None
    for x in comps:
        if type(x) is not np.ndarray or x.shape != shape or x.dtype != _F64:
            return None
    return list(comps) if len(shape) == 1 else [x.reshape(-1) for x in comps]


_F64 = np.dtype(float)


def product(q, p):
    """The products ``q p`` (a Quaternion), or None: the numpy path computes them."""
    ins = _flat(q, p)
    if ins is None:
        return None
    n, shape = len(ins[0]), q.a.shape
    out = np.empty((4, n))
    if not _run(_product_loop, ins, out, n, 1):
        return None
    if len(shape) != 1:
        out = out.reshape((4, *shape))
    return _q.Quaternion._new(out[0], out[1], out[2], out[3], False)


def to_matrix(q) -> np.ndarray | None:
    """The matrices ``(*shape, 3, 3)`` of ``q``, or None: the numpy path computes them."""
    ins = _flat(q)
    if ins is None:
        return None
    n = len(ins[0])
    out = np.empty((n, 3, 3))
    return out.reshape((*q.a.shape, 3, 3)) if _run(_matrix_loop, ins, out, n, 0) else None


def rotate(q, v) -> np.ndarray | None:
    """The vectors ``v`` (a float array of shape ``(*shape, 3)``) rotated by ``q``, or
    None: the numpy path computes them (and checks ``v``; the loop refuses inf and NaN)."""
    ins = _flat(q)
    if ins is None or type(v) is not np.ndarray or v.dtype != _F64:
        return None
    shape = q.a.shape
    if v.shape != (*shape, 3):
        return None
    n = len(ins[0])
    out = np.empty((n, 3))
    ok = _run(_rotate_loop, [*ins, v.reshape(n, 3)], out, n, 0)
    return out.reshape(v.shape) if ok else None
