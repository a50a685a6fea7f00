r"""Rotation matrices: the plane rotation, the three principal-axis rotations, and checks.

Matrices act on column vectors (``v' = R @ v``), rotations are active and angles are in
radians. Every function here accepts a scalar or an array of angles (returning a batch
``(..., 3, 3)``) or a sympy expression (returning a ``sympy.Matrix``).

``ATOL`` is the one default tolerance of every check that a matrix is a rotation
(:func:`is_rotation_matrix`, :meth:`Quaternion.from_matrix`, :func:`matrix_to_euler`, ...):
1e-6 on every entry of :math:`R^\mathsf{T} R - I` and on :math:`\det R - 1`, loose enough
for matrices stored in single precision (about 1e-7) and tight enough to refuse a matrix
that is visibly not a rotation.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ._backend import (
    ATOL,
    NP,
    PY,
    as_finite,
    assemble,
    blocked,
    cos_sin,
    is_symbolic,
    trailing_shape,
)

__all__ = [
    "plane_rotation",
    "rot_x",
    "rot_y",
    "rot_z",
    "is_rotation_matrix",
    "nearest_rotation",
    "ATOL",
]


def plane_rotation(theta: ArrayLike):
    r"""The 2×2 matrix that turns the plane about the origin by ``theta``.

    .. math::

        R(\theta) = \begin{pmatrix} \cos\theta & -\sin\theta \\
                                    \sin\theta & \cos\theta \end{pmatrix}

    A positive angle turns counter-clockwise: :math:`(1, 0) \mapsto (\cos\theta, \sin\theta)`.

    Parameters
    ----------
    theta : array_like or sympy expression
        Angle(s) in radians; shape ``(...)``.

    Returns
    -------
    ndarray, shape (..., 2, 2), or sympy.Matrix

    Examples
    --------
    >>> import numpy as np
    >>> plane_rotation(np.pi / 2) @ [1.0, 0.0]
    array([6.123234e-17, 1.000000e+00])
    """
    sym = is_symbolic(theta)
    e = _plane(None, *cos_sin(theta, sym))
    return assemble([list(e[:2]), list(e[2:])], sym)


def rot_z(theta: ArrayLike):
    r"""Rotation about the z axis: the plane rotation on (x, y), z kept.

    .. math::

        R_z(\theta) = \begin{pmatrix} \cos\theta & -\sin\theta & 0 \\
                                      \sin\theta & \cos\theta & 0 \\ 0 & 0 & 1 \end{pmatrix}

    Parameters
    ----------
    theta : array_like or sympy expression
        Angle(s) in radians; shape ``(...)``.

    Returns
    -------
    ndarray, shape (..., 3, 3), or sympy.Matrix

    Examples
    --------
    >>> rot_z(np.pi / 2).round(12) @ [1, 0, 0]
    array([0., 1., 0.])
    """
    return _turn(2, theta)


def rot_x(theta: ArrayLike):
    r"""Rotation about the x axis: the (y, z) plane turns, x kept.

    .. math::

        R_x(\theta) = \begin{pmatrix} 1 & 0 & 0 \\ 0 & \cos\theta & -\sin\theta \\
                                      0 & \sin\theta & \cos\theta \end{pmatrix}

    Parameters
    ----------
    theta : array_like or sympy expression
        Angle(s) in radians; shape ``(...)``.

    Returns
    -------
    ndarray, shape (..., 3, 3), or sympy.Matrix

    Examples
    --------
    >>> rot_x(np.pi / 2).round(12) @ [0, 1, 0]
    array([0., 0., 1.])
    """
    return _turn(0, theta)


def rot_y(theta: ArrayLike):
    r"""Rotation about the y axis: the (z, x) plane turns, y kept.

    The sign of :math:`\sin\theta` sits below the diagonal, because the positive turn about
    y carries z towards x.

    .. math::

        R_y(\theta) = \begin{pmatrix} \cos\theta & 0 & \sin\theta \\ 0 & 1 & 0 \\
                                      -\sin\theta & 0 & \cos\theta \end{pmatrix}

    Parameters
    ----------
    theta : array_like or sympy expression
        Angle(s) in radians; shape ``(...)``.

    Returns
    -------
    ndarray, shape (..., 3, 3), or sympy.Matrix

    Examples
    --------
    >>> rot_y(np.pi / 2).round(12) @ [0, 0, 1]
    array([1., 0., 0.])
    """
    return _turn(1, theta)


def _turn(axis: int, theta):
    sym = is_symbolic(theta)
    e = _principal(None, axis, *cos_sin(theta, sym))
    return assemble([list(e[0:3]), list(e[3:6]), list(e[6:9])], sym)


def _plane(xp, c, s) -> tuple:
    """The entries of the plane rotation with cosine c and sine s, row by row."""
    return c, -s, s, c


def _principal(xp, axis: int, c, s) -> tuple:
    """The entries of the turn about axis 0 (x), 1 (y) or 2 (z), cosine c and sine s.

    The constants are the integers 0 and 1, so that products of these matrices can skip
    them (see :func:`rotations.euler._product`).
    """
    if axis == 0:
        return 1, 0, 0, 0, c, -s, 0, s, c
    if axis == 1:
        return c, 0, s, 0, 1, 0, -s, 0, c
    return c, -s, 0, s, c, 0, 0, 0, 1


def _as_matrices(R: ArrayLike, name: str = "R") -> np.ndarray:
    arr = as_finite(R, name)
    trailing_shape(arr, (3, 3), name)
    return arr


def _entries(R: ArrayLike, name: str = "R", rows: bool = False):
    """The nine entries of R (floats, or flat strided views for a batch) and the batch shape;
    with ``rows``, for a batch the array ``(N, 9)`` of the matrices row by row instead.

    Non-finite entries are not refused here: they make the defects NaN, and
    :func:`_raise_defects` then names them.
    """
    if type(R) is np.ndarray and R.shape == (3, 3) and R.dtype == np.float64:
        return R.ravel().tolist(), ()  # one matrix, the common case
    try:
        arr = np.asarray(R)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be real numbers in a regular array, got {R!r:.80}") from exc
    if arr.dtype.kind not in "biuf":
        as_finite(arr, name)  # raises, naming complex numbers, symbols or strings
    arr = arr.astype(float, copy=False)
    trailing_shape(arr, (3, 3), name)
    if arr.ndim == 2:
        return arr.ravel().tolist(), ()
    shape = arr.shape[:-2]
    m = arr.reshape(-1, 9)
    return (m if rows else [m[:, k] for k in range(9)]), shape


def _gram(xp, r11, r12, r13, r21, r22, r23, r31, r32, r33) -> tuple:
    """The six entries of RᵀR − I on and above the diagonal."""
    return (
        r11 * r11 + r21 * r21 + r31 * r31 - 1,
        r12 * r12 + r22 * r22 + r32 * r32 - 1,
        r13 * r13 + r23 * r23 + r33 * r33 - 1,
        r11 * r12 + r21 * r22 + r31 * r32,
        r11 * r13 + r21 * r23 + r31 * r33,
        r12 * r13 + r22 * r23 + r32 * r33,
    )


def _det(xp, r11, r12, r13, r21, r22, r23, r31, r32, r33):
    """det R by the first row."""
    return (
        r11 * (r22 * r33 - r23 * r32)
        - r12 * (r21 * r33 - r23 * r31)
        + r13 * (r21 * r32 - r22 * r31)
    )


def _defects(xp, *r):
    """max |RᵀR − I| and det R, from the entries."""
    return xp.maxabs(*_gram(xp, *r)), _det(xp, *r)


def _check_atol(atol) -> float:
    """``atol`` as the float every check compares with, or a ValueError."""
    if type(atol) is float and 0 <= atol < math.inf:  # the common case, in one step
        return atol
    ok = (
        isinstance(atol, (int, float, np.integer, np.floating))
        and not isinstance(atol, (bool, np.bool_))
        and 0 <= atol < math.inf
    )
    if ok:  # and as a float, which the batches use (10**400 or a long double 1e400 is not)
        try:
            with np.errstate(over="ignore"):
                ok = math.isfinite(float(atol))
        except OverflowError:
            ok = False
    if not ok:
        raise ValueError(f"atol must be a finite number >= 0 (as a float), got {atol!r:.80}")
    return float(atol)


def _rejected(err: float, det: float, atol: float) -> bool:
    """Whether defects (numbers: the largest, and the least determinant) make a matrix no
    rotation: max |RᵀR − I| above atol, or NaN, or a negative determinant."""
    return not err <= atol or det < 0


def _raise_defects(err: float, det: float, atol: float, R, name: str = "R") -> None:
    """ValueError naming what is wrong with R, if :func:`_rejected` says so."""
    if not _rejected(err, det, atol):
        return
    if not err <= atol:
        if not np.isfinite(np.asarray(R, dtype=float)).all():
            raise ValueError(f"{name} contains NaN or inf; expected finite real numbers")
        raise ValueError(
            f"{name} is not orthogonal (max |RᵀR − I| = {err:.3g} > atol = {atol:g}); "
            "use nearest_rotation() to project a drifted matrix onto the rotations"
        )
    raise ValueError(f"{name} is a reflection (det = -1), not a rotation (det = +1)")


def is_rotation_matrix(R: ArrayLike, atol: float = ATOL):
    r"""Whether ``R`` is a rotation: orthonormal columns and determinant +1.

    .. math:: R^\mathsf{T} R = I, \qquad \det R = +1

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    atol : float
        Absolute tolerance on every entry of :math:`R^\mathsf{T}R - I` and on the determinant
        (default ``ATOL``, the same as every other function's).

    Returns
    -------
    bool or ndarray of bool, shape (...)

    Raises
    ------
    ValueError
        If ``R`` is not of shape ``(..., 3, 3)`` or has NaN or inf entries.

    Examples
    --------
    >>> is_rotation_matrix(rot_x(0.3))
    True
    >>> is_rotation_matrix(np.diag([1.0, 1.0, -1.0]))  # a reflection
    False
    """
    atol = _check_atol(atol)
    entries, shape = _entries(_as_matrices(R))
    if shape == ():
        err, det = _defects(PY, *entries)
        return bool(err <= atol and abs(det - 1.0) <= atol)
    err, det = blocked(lambda *r: _defects(NP, *r), entries, 2, True, shape)
    return (err <= atol) & (np.abs(det - 1.0) <= atol)


def nearest_rotation(M: ArrayLike) -> np.ndarray:
    r"""The rotation matrix closest to ``M`` in the Frobenius norm.

    With the singular value decomposition :math:`M = U \Sigma V^\mathsf{T}`,

    .. math:: R = U \,\operatorname{diag}(1, 1, \det(U V^\mathsf{T}))\, V^\mathsf{T}.

    This repairs matrices that drifted from orthogonality after many products. For a
    reflection the result is the nearest *rotation*, not the reflection itself.

    Parameters
    ----------
    M : array_like, shape (..., 3, 3)

    Returns
    -------
    ndarray, shape (..., 3, 3)

    Examples
    --------
    >>> drifted = rot_z(0.5) + 1e-4
    >>> bool(is_rotation_matrix(drifted)), bool(is_rotation_matrix(nearest_rotation(drifted)))
    (False, True)
    """
    arr = _as_matrices(M, "M")
    u, _, vt = np.linalg.svd(arr)
    d = np.sign(np.linalg.det(u @ vt))
    d = np.where(d == 0, 1.0, d)
    u[..., :, 2] *= d[..., None]
    return u @ vt
