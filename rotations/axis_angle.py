"""Axis–angle: a unit axis ``n`` and an angle ``θ``, signed by the right-hand rule.

With the thumb along ``n``, the fingers curl the way of a positive turn.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from . import quaternion as _quaternion
from ._backend import (
    ATOL,
    NP,
    PY,
    SP,
    as_finite,
    assemble,
    blocked,
    finite_float,
    finite_floats,
    flat_or_scalar,
    is_symbolic,
    sympy,
    trailing_shape,
)
from .matrices import _check_atol, _entries
from .quaternion import (
    Quaternion,
    _axis_angle,
    _from_matrices,
    _from_one_matrix,
    _rows,
    _scaled,
    _symbolic_vector,
)

__all__ = ["axis_angle_to_matrix", "matrix_to_axis_angle"]


def axis_angle_to_matrix(axis: ArrayLike, angle: ArrayLike):
    r"""Rodrigues' formula: the matrix of the turn by ``angle`` about ``axis``.

    .. math:: R = I + \sin\theta\, [n]_\times + (1 - \cos\theta)\, [n]_\times^2,
              \qquad [n]_\times = \begin{pmatrix} 0 & -n_3 & n_2 \\ n_3 & 0 & -n_1 \\
                                                  -n_2 & n_1 & 0 \end{pmatrix}

    The kernel computes :math:`1 - \cos\theta` as :math:`2\sin^2(\theta/2)` and
    :math:`\sin\theta` as :math:`2\sin(\theta/2)\cos(\theta/2)`, which keeps the digits
    of small angles; the catalogue proves it equals the formula above, on symbols.

    Parameters
    ----------
    axis : array_like, shape (..., 3), or 3 sympy expressions
        Any nonzero vector; it is normalised.
    angle : array_like, shape (...), or sympy expression
        Radians; broadcasts against the axis batch.

    Returns
    -------
    ndarray, shape (..., 3, 3), or sympy.Matrix

    Examples
    --------
    >>> from rotations import rot_y
    >>> np.allclose(axis_angle_to_matrix([0, 1, 0], 0.7), rot_y(0.7))
    True
    """
    w, theta = finite_floats(axis, 3), finite_float(angle)
    if w is not None and theta is not None:  # one turn: Python floats
        return np.array(_rodrigues(PY, *w, theta)).reshape(3, 3)
    if _quaternion._fast is not None:  # the extra's loop: None where it does not apply
        out = _quaternion._fast.axis_angle_to_matrix(axis, angle)
        if out is not None:
            return out
    if is_symbolic(axis, angle):
        w = _symbolic_vector(axis, "axis")
        return assemble(_rows(_rodrigues(SP, *w, sympy().sympify(angle))), True)
    w = as_finite(axis, "axis")
    trailing_shape(w, (3,), "axis")
    theta = as_finite(angle, "angle")
    if w.ndim == 1 and theta.ndim == 0:
        return np.array(_rodrigues(PY, *w.tolist(), float(theta))).reshape(3, 3)
    shape = np.broadcast_shapes(w.shape[:-1], theta.shape)
    ins = [flat_or_scalar(w[..., k], shape) for k in range(3)] + [flat_or_scalar(theta, shape)]
    return blocked(lambda *x: _rodrigues(NP, *x), ins, 9, False, shape, (3, 3))


def _rodrigues(xp, w1, w2, w3, theta) -> tuple:
    """Entries of Rodrigues' formula, n = w/|w|, from the half angle (1 − cos θ = 2 sin²(θ/2))."""
    f, w1, w2, w3, n2 = _scaled(xp, (w1, w2, w3), zero="axis")
    length = xp.sqrt(n2)
    n1, n2, n3 = w1 / length, w2 / length, w3 / length
    ch, sh = xp.cos_sin(theta / 2)  # of the half angle, instead of three of the angle
    v = 2 * sh * sh
    c, s = 1 - v, 2 * sh * ch
    # each product once (the same operations, in the same order, as written out in full)
    vn1, vn2, vn3 = v * n1, v * n2, v * n3
    p12, p13, p23 = vn1 * n2, vn1 * n3, vn2 * n3
    s1, s2, s3 = s * n1, s * n2, s * n3
    return (c + vn1 * n1, p12 - s3, p13 + s2,
            p12 + s3, c + vn2 * n2, p23 - s1,
            p13 - s2, p23 + s1, c + vn3 * n3)  # fmt: skip


def matrix_to_axis_angle(R: ArrayLike, atol: float = ATOL):
    r"""Unit axis and angle :math:`\theta \in [0, \pi]` of a rotation matrix.

    Goes through :meth:`Quaternion.from_matrix` (Shepperd's method, so a half turn is as
    accurate as a small one), whose canonical sign :math:`a \ge 0` puts the angle in
    :math:`[0, \pi]`:

    .. math:: \theta = 2\operatorname{atan2}(|\vec q|, a), \qquad n = \vec q / |\vec q| .

    For the identity the axis is not defined and the x axis ``(1, 0, 0)`` is returned.
    For a half turn both :math:`n` and :math:`-n` are right; the one returned has its
    first nonzero component positive.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    atol : float
        Tolerance of the check that ``R`` is a rotation.

    Returns
    -------
    axis : ndarray, shape (..., 3)
    angle : ndarray, shape (...)

    Examples
    --------
    >>> axis, angle = matrix_to_axis_angle(axis_angle_to_matrix([1, 1, 0], np.pi))
    >>> (axis * np.sqrt(2)).round(12), round(float(angle), 9)
    (array([1., 1., 0.]), 3.141592654)
    """
    if is_symbolic(R):
        raise ValueError(
            "matrix_to_axis_angle needs numbers (it goes through Quaternion.from_matrix, "
            "whose branch symbols do not decide)"
        )
    atol = _check_atol(atol)
    entries, shape = _entries(R, rows=True)
    if shape == ():
        return Quaternion._new(*_from_one_matrix(entries, atol, R), False).to_axis_angle()
    # one pass: each block's matrices to quaternions (validated) to axes and angles
    out = _from_matrices(entries, shape, atol, R, lambda *q: _axis_angle(NP, *q), 4, False)
    return out[..., :3] + 0.0, np.ascontiguousarray(out[..., 3])
