r"""Many rotations at once: uniform random rotations, the mean rotation, and Wahba's problem.

The mean and the best alignment are both the top eigenvector of a symmetric 4×4 matrix built
from the data, because for unit quaternions the chordal distance of two rotations and the fit
of a rotation to vector pairs are quadratic forms in :math:`q`:

.. math:: \|R(q) - R(p)\|_F^2 = 8\bigl(1 - (q \cdot p)^2\bigr), \qquad
          a^\mathsf{T} R(q)\, b = q^\mathsf{T} K(a b^\mathsf{T})\, q .

Both are proved in :mod:`rotations.proofs` on the library's own ``to_matrix`` and on the
kernel ``_davenport`` below.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ._backend import (
    BLOCK,
    _power_of_two_scale,
    as_finite,
    blocked,
    kernel_errors,
    trailing_shape,
)
from .expmap import XNP, XPY
from .quaternion import Quaternion, _canonical, _scaled

__all__ = ["align_vectors", "mean", "random"]


# --- kernels -------------------------------------------------------------------------------


def _shoemake(xp, u1, u2, u3) -> tuple:
    r"""Shoemake's map from the unit cube to the unit quaternions (uniform to uniform)."""
    r1, r2 = xp.sqrt(1 - u1), xp.sqrt(u1)
    t2, t3 = 2 * xp.pi * u2, 2 * xp.pi * u3
    return r2 * xp.cos(t3), r1 * xp.sin(t2), r1 * xp.cos(t2), r2 * xp.sin(t3)


def _outer(xp, a, b, c, d) -> tuple:
    r"""The ten entries of :math:`q q^\mathsf{T} / |q|^2` on and above the diagonal, row by row."""
    f, a, b, c, d, n2 = _scaled(xp, (a, b, c, d), zero="rotation")
    r = 1 / n2
    ar, br, cr, dr = a * r, b * r, c * r, d * r
    return (a * ar, a * br, a * cr, a * dr,
            b * br, b * cr, b * dr,
            c * cr, c * dr,
            d * dr)  # fmt: skip


def _davenport(xp, b11, b12, b13, b21, b22, b23, b31, b32, b33) -> tuple:
    r"""Davenport's matrix K(B), row by row: :math:`\sum w\, a^\mathsf{T} R(q) b = q^\mathsf{T} K q`
    for :math:`B = \sum w\, a b^\mathsf{T}` and unit :math:`q`."""
    tr = b11 + b22 + b33
    z1, z2, z3 = b32 - b23, b13 - b31, b21 - b12
    s12, s13, s23 = b12 + b21, b13 + b31, b23 + b32
    return (tr, z1, z2, z3,
            z1, 2 * b11 - tr, s12, s13,
            z2, s12, 2 * b22 - tr, s23,
            z3, s13, s23, 2 * b33 - tr)  # fmt: skip


# --- helpers -------------------------------------------------------------------------------

# the 4×4 symmetric matrix from its ten entries on and above the diagonal (row by row)
_SYMMETRIC = np.array([[0, 1, 2, 3], [1, 4, 5, 6], [2, 5, 7, 8], [3, 6, 8, 9]])

# eigenvalues within this fraction of the largest |eigenvalue| of the top one count as equal
_DEGENERATE = 1e-10


def _top_eigenvector(M: np.ndarray) -> tuple[np.ndarray, bool]:
    """The unit eigenvector of the largest eigenvalue of the symmetric M, and whether that
    eigenvalue is repeated.

    For a repeated top eigenvalue every unit vector of its eigenspace is an answer; the one
    returned is the one nearest to (1, 0, 0, 0), the identity rotation (the normalised
    projection of (1, 0, 0, 0) on the eigenspace), or, if the eigenspace is orthogonal to it,
    the eigenvector ``numpy.linalg.eigh`` returns last.
    """
    values, vectors = np.linalg.eigh(M)
    scale = max(float(np.abs(values).max()), np.finfo(float).tiny)
    top = values >= values[-1] - _DEGENERATE * scale
    if top.sum() == 1:
        return vectors[:, -1], False
    E = vectors[:, top]
    p = E @ E[0]  # E Eᵀ (1, 0, 0, 0)
    n = float(np.linalg.norm(p))
    return (p / n if n > 1e-8 else vectors[:, -1]), True


def _unit_quaternion(x: np.ndarray) -> Quaternion:
    a, b, c, d = _canonical(XPY, *(float(v) for v in x / np.linalg.norm(x)))
    return Quaternion(a + 0.0, b + 0.0, c + 0.0, d + 0.0)


def _weights(weights, shape: tuple, what: str) -> tuple:
    """``(w, f)``: the weights flattened (a view) and the power of two f that scales them
    (the results do not depend on it; f w is exact), or ``(None, 1.0)`` for equal weights.
    Callers multiply by f block by block, so that no scaled copy of w is kept."""
    if weights is None:
        return None, 1.0
    w = as_finite(weights, "weights")
    if w.shape != shape:
        raise ValueError(f"weights must have the shape {shape} of the {what}, got {w.shape}")
    if np.any(w < 0):
        raise ValueError("weights must be nonnegative")
    if not np.any(w > 0):
        raise ValueError("weights are all zero: nothing to average")
    return w.reshape(-1), _unit_scale(w)


def _unit_scale(x: np.ndarray) -> float:
    """The power of two that brings the largest |x| into [1/2, 1) (exact): sums of products
    of the scaled values neither overflow nor underflow."""
    return float(_power_of_two_scale(max(x.max(), -x.min())))  # no temporary |x|


# --- public functions ------------------------------------------------------------------------


def random(size=None, rng=None) -> Quaternion:
    r"""Uniformly distributed random rotations, by Shoemake's method.

    With :math:`u_1, u_2, u_3` uniform on :math:`[0, 1)`,

    .. math:: q = \bigl(\sqrt{u_1}\cos 2\pi u_3,\ \sqrt{1 - u_1}\sin 2\pi u_2,\
              \sqrt{1 - u_1}\cos 2\pi u_2,\ \sqrt{u_1}\sin 2\pi u_3\bigr)

    is uniform on the unit sphere of :math:`\mathbb{R}^4` (the catalogue proves that the map
    stretches every volume by the same factor), so :math:`R(q)` is uniform on the rotations:
    its angle has the density :math:`(1 - \cos\theta)/\pi` on :math:`[0, \pi]` and its axis is
    uniform on the sphere. Both signs of :math:`q` occur.

    Parameters
    ----------
    size : None, int or tuple of ints
        ``None`` for one quaternion, else the batch shape.
    rng : None, int or numpy.random.Generator
        A seed or a generator (as for ``numpy.random.default_rng``); the same seed gives the
        same rotations.

    Returns
    -------
    Quaternion
        Unit quaternions, single or of shape ``size``.

    Examples
    --------
    >>> q = random(1000, rng=7)
    >>> q.shape, bool(np.allclose(q.norm(), 1))
    ((1000,), True)
    >>> random(rng=7) == random(rng=7)
    True
    """
    try:
        gen = np.random.default_rng(rng)
    except (TypeError, ValueError) as exc:
        raise ValueError(
            f"rng must be None, an integer seed or a numpy Generator, got {rng!r}"
        ) from exc
    if size is None:
        return Quaternion._new(*_shoemake(XPY, *gen.random(3).tolist()), False)
    try:
        shape = (size,) if isinstance(size, (int, np.integer)) else tuple(size)
    except TypeError:
        shape = (size,)
    if not all(
        isinstance(n, (int, np.integer)) and not isinstance(n, (bool, np.bool_)) and n >= 0
        for n in shape
    ):
        raise ValueError(
            f"size must be None, a nonnegative integer or a tuple of them, got {size!r}"
        )
    shape = tuple(int(n) for n in shape)  # Python ints: numpy's small ones overflow in sizes
    u = gen.random((3, *shape)).reshape(3, -1)
    out = blocked(lambda *x: _shoemake(XNP, *x), list(u), 4, True, shape)
    return Quaternion._new(out[0], out[1], out[2], out[3], False)


def mean(q: Quaternion, weights: ArrayLike | None = None) -> Quaternion:
    r"""The weighted mean rotation, by Markley's eigenvector method.

    The mean minimises :math:`\sum_i w_i \|R(\bar q) - R(q_i)\|_F^2
    = 8 \sum_i w_i \bigl(1 - (\bar q \cdot q_i)^2 / |q_i|^2\bigr)` over unit
    :math:`\bar q`, so :math:`\bar q` is the unit eigenvector of the largest eigenvalue of

    .. math:: M = \sum_i w_i\, q_i q_i^\mathsf{T} / |q_i|^2

    (the kernel ``_outer`` gives the entries of each term).

    The sign of each :math:`q_i` does not matter (it cancels in :math:`q_i q_i^\mathsf{T}`),
    so the mean of :math:`q` and of :math:`-q` is the same, unlike the average of the
    components. The result has the canonical sign of :meth:`Quaternion.from_matrix
    <rotations.Quaternion.from_matrix>` (:math:`a \ge 0`).

    When the largest eigenvalue is repeated the mean is not unique: every unit quaternion of
    its eigenspace minimises the sum equally (the identity and a half turn about x, equally
    weighted, have every turn about x as a mean). ``mean`` then returns the one nearest to the
    identity, the normalised projection of :math:`(1, 0, 0, 0)` on the eigenspace (here the
    identity itself); if the eigenspace is orthogonal to :math:`(1, 0, 0, 0)`, the
    eigenvector that ``numpy.linalg.eigh`` returns.

    Parameters
    ----------
    q : Quaternion
        Nonzero quaternions, a batch of any shape (or a single one).
    weights : array_like, optional
        Nonnegative weights of the shape of ``q``, not all zero; equal weights by default.

    Returns
    -------
    Quaternion
        A single unit quaternion.

    Raises
    ------
    ValueError
        For an empty batch, a zero quaternion, symbolic input, or bad weights.

    Examples
    --------
    >>> from rotations import Quaternion
    >>> q = Quaternion.from_axis_angle([0, 0, 1], np.array([0.1, 0.2, 0.3]))
    >>> flipped = Quaternion.from_array(q.to_array() * [[1], [-1], [1]])  # signs do not matter
    >>> round(float(mean(flipped).to_axis_angle()[1]), 12)
    0.2
    """
    if not isinstance(q, Quaternion):
        raise TypeError(f"mean takes a Quaternion (a batch), got {type(q).__name__}")
    if q.symbolic:
        raise ValueError("mean needs numeric quaternions: its result is an eigenvector")
    if q.shape != () and math.prod(q.shape) == 0:
        raise ValueError("the mean of no rotations is not defined: the batch is empty")
    w, fw = _weights(weights, q.shape, "quaternions")
    comps = [np.reshape(x, -1) for x in q.components()]
    upper = np.zeros(10)  # Σ w q qᵀ/|q|², accumulated block by block
    with kernel_errors():  # the kernels' state, not the caller's
        for start in range(0, len(comps[0]), BLOCK):
            block = slice(start, start + BLOCK)
            outer = np.stack(_outer(XNP, *(x[block] for x in comps)))
            upper += outer.sum(axis=1) if w is None else outer @ (w[block] * fw)
    top, _ = _top_eigenvector(upper[_SYMMETRIC])
    return _unit_quaternion(top)


def align_vectors(a: ArrayLike, b: ArrayLike, weights: ArrayLike | None = None):
    r"""The rotation that best carries the vectors ``b`` onto ``a`` (Wahba's problem).

    Minimises :math:`\sum_i w_i \|a_i - R\, b_i\|^2` over the rotations. For unit :math:`q`,
    :math:`\sum_i w_i\, a_i^\mathsf{T} R(q)\, b_i = q^\mathsf{T} K q` with Davenport's matrix

    .. math:: K = \begin{pmatrix} \operatorname{tr} B & z^\mathsf{T} \\
              z & B + B^\mathsf{T} - (\operatorname{tr} B) I \end{pmatrix}, \quad
              B = \sum_i w_i\, a_i b_i^\mathsf{T}, \quad
              z = \begin{pmatrix} B_{32} - B_{23} \\ B_{13} - B_{31} \\ B_{21} - B_{12}
              \end{pmatrix},

    so the best :math:`q` is the unit eigenvector of the largest eigenvalue of :math:`K`
    (Davenport's q-method). The vectors keep their lengths (as in scipy's
    ``Rotation.align_vectors``, whose convention this is).

    When the vectors do not determine the rotation (a single pair, or all pairs along one
    line) the largest eigenvalue is repeated; the rotation returned is then the smallest of
    the best ones, the normalised projection of :math:`(1, 0, 0, 0)` on the eigenspace (for
    one pair: the shortest turn carrying :math:`b` onto :math:`a`, as scipy returns). If
    :math:`b` and :math:`a` point in opposite directions every half turn about an axis
    perpendicular to them is equally short, and one of them is returned.

    Parameters
    ----------
    a, b : array_like, shape (N, 3) or (3,)
        The target vectors and the vectors to turn; the same shape.
    weights : array_like, shape (N,), optional
        Nonnegative weights, not all zero; equal weights by default.

    Returns
    -------
    q : Quaternion
        The unit quaternion of the best rotation (:math:`a \ge 0`).
    rssd : float
        :math:`\sqrt{\sum_i w_i \|a_i - R(q)\, b_i\|^2}`, computed from the rotated vectors.

    Raises
    ------
    ValueError
        For non-finite input, shapes that are not (N, 3) or differ, no vectors, or bad
        weights.

    Examples
    --------
    >>> q, rssd = align_vectors([[0, 1, 0], [0, 0, 1]], [[1, 0, 0], [0, 0, 1]])
    >>> q.to_array().round(12), round(rssd, 12)  # a quarter turn about z
    (array([0.70710678, 0.        , 0.        , 0.70710678]), 0.0)
    """
    A = as_finite(a, "a")
    B = as_finite(b, "b")
    for x, name in ((A, "a"), (B, "b")):
        trailing_shape(x, (3,), name)
        if x.ndim > 2:
            raise ValueError(f"{name} must have shape (N, 3) or (3,), got shape {x.shape}")
    if A.shape != B.shape:
        raise ValueError(f"a and b must have the same shape, got {A.shape} and {B.shape}")
    A, B = A.reshape(-1, 3), B.reshape(-1, 3)
    if len(A) == 0:
        raise ValueError("align_vectors needs at least one pair of vectors, got none")
    w, fw = _weights(weights, (len(A),), "vectors")
    blocks = [slice(start, start + BLOCK) for start in range(0, len(A), BLOCK)]
    # Σ w a bᵀ of a and b each scaled by a power of two (exact): its top eigenvector, the
    # answer, does not depend on the scale, and tiny or huge vectors neither underflow nor
    # overflow in the products; block by block, so that no temporary is as long as a or b
    fa, fb = _unit_scale(A), _unit_scale(B)
    Bw = np.zeros((3, 3))
    for s in blocks:
        As = A[s] * fa
        Bw += (As if w is None else As * (w[s, None] * fw)).T @ (B[s] * fb)
    K = np.array(_davenport(XPY, *Bw.ravel().tolist())).reshape(4, 4)
    top, _ = _top_eigenvector(K)
    q = _unit_quaternion(top)
    # the root of Σ w |a − R b|²: each block's sum on its residuals scaled by a power of two
    # f, the sums then brought to the scale F of the largest residuals (F / f ≤ 1: no
    # overflow) and the scales undone
    sums, scales = [], []
    for s in blocks:
        residual = A[s] - q.rotate(B[s])
        f = _unit_scale(residual)
        r2 = np.einsum("ij,ij->i", residual * f, residual * f)
        sums.append(float(r2.sum() if w is None else (w[s] * fw) @ r2))
        scales.append(f)
    F = min(scales)
    total = sum(t * (F / f) ** 2 for t, f in zip(sums, scales, strict=True))
    back = 1.0 if w is None else 1 / math.sqrt(fw)  # Σ f_w w |a − R b|² / f_w
    back /= F
    return q, math.sqrt(total) * back
