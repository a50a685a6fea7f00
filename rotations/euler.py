"""Euler angles: three turns about principal axes, in any of the 12 axis sequences.

A sequence is three letters, as in scipy: lowercase ``'xyz'`` turns about the **fixed**
(extrinsic) axes, uppercase ``'XYZ'`` about the **moving** (intrinsic) axes, and
``angles[..., 0]`` is always the first turn applied. Hence

.. math::

    \\texttt{'xyz'}(\\alpha, \\beta, \\gamma) = R_z(\\gamma) R_y(\\beta) R_x(\\alpha), \\qquad
    \\texttt{'XYZ'}(\\alpha, \\beta, \\gamma) = R_x(\\alpha) R_y(\\beta) R_z(\\gamma).

The twelve axis sequences are the six Tait–Bryan ones with three distinct axes
(``xyz xzy yxz yzx zxy zyx``) and the six proper Euler ones whose first and last axes
agree (``xyx xzx yxy yzy zxz zyz``); each is read extrinsically or intrinsically.
"""

from __future__ import annotations

import math
import warnings

import numpy as np
from numpy.typing import ArrayLike

from ._backend import NP, PY, as_finite, blocked, flat, is_symbolic, sympy, trailing_shape
from .matrices import rot_x, rot_y, rot_z

__all__ = ["GimbalLockWarning", "SEQUENCES", "euler_to_matrix", "matrix_to_euler"]

SEQUENCES = (
    "xyz", "xzy", "yxz", "yzx", "zxy", "zyx",
    "xyx", "xzx", "yxy", "yzy", "zxz", "zyz",
)  # fmt: skip

_ELEMENTARY = {"x": rot_x, "y": rot_y, "z": rot_z}
_LOCK_TOL = 1e-10


class GimbalLockWarning(UserWarning):
    """The middle angle is at a singularity, so the outer two are not unique."""


def _parse(seq: str) -> tuple[str, bool]:
    """Lowercase axes and whether the sequence is extrinsic; ValueError if malformed."""
    if not isinstance(seq, str) or len(seq) != 3:
        raise ValueError(f"Euler sequence must be 3 letters such as 'xyz' or 'XYZ', got {seq!r}")
    if not (seq.islower() or seq.isupper()):
        raise ValueError(
            f"Euler sequence {seq!r} mixes cases; use all lowercase (extrinsic, fixed axes) "
            "or all uppercase (intrinsic, moving axes)"
        )
    axes = seq.lower()
    if axes not in SEQUENCES:
        raise ValueError(
            f"Euler sequence {seq!r} is not valid: letters from x, y, z with no two "
            f"consecutive axes equal; valid axis sequences are {', '.join(SEQUENCES)}"
        )
    return axes, seq.islower()


def euler_to_matrix(angles: ArrayLike, seq: str):
    r"""The rotation matrix of three Euler angles.

    For an extrinsic sequence ``'ijk'`` and intrinsic ``'IJK'``,

    .. math::

        R = R_k(\theta_2)\, R_j(\theta_1)\, R_i(\theta_0) \quad\text{(extrinsic)}, \qquad
        R = R_i(\theta_0)\, R_j(\theta_1)\, R_k(\theta_2) \quad\text{(intrinsic)},

    where :math:`\theta_0` is ``angles[..., 0]``, the first turn applied.

    Parameters
    ----------
    angles : array_like, shape (..., 3), or a sequence of 3 sympy expressions
        Angles in radians.
    seq : str
        One of the 12 axis sequences, lowercase (extrinsic) or uppercase (intrinsic).

    Returns
    -------
    ndarray, shape (..., 3, 3), or sympy.Matrix

    Examples
    --------
    The notes' general rotation, x first, then y, then z about the fixed axes:

    >>> a = [0.1, 0.2, 0.3]
    >>> np.allclose(euler_to_matrix(a, "xyz"), rot_z(0.3) @ rot_y(0.2) @ rot_x(0.1))
    True
    >>> np.allclose(euler_to_matrix(a, "XYZ"), rot_x(0.1) @ rot_y(0.2) @ rot_z(0.3))
    True
    """
    axes, extrinsic = _parse(seq)
    if is_symbolic(angles):
        t = [sympy().sympify(v) for v in angles]
        if len(t) != 3:
            raise ValueError(f"angles must have 3 entries, got {len(t)}")
        first, second, third = (_ELEMENTARY[ax](th) for ax, th in zip(axes, t, strict=True))
        return third @ second @ first if extrinsic else first @ second @ third
    # numerically: the product of the three axis quaternions, then its matrix
    # (the two agree: identity 1.1-euler-as-quaternions of the proof catalogue)
    arr = as_finite(angles, "angles")
    trailing_shape(arr, (3,), "angles")
    order = ["xyz".index(ax) for ax in axes]
    if extrinsic:
        order, arr = order[::-1], arr[..., ::-1]
    if arr.ndim == 1:
        return np.array(_euler_matrix(PY, order, *arr.tolist())).reshape(3, 3)
    shape = arr.shape[:-1]
    ins = [flat(arr[..., k], shape) for k in range(3)]
    return blocked(lambda *t: _euler_matrix(NP, order, *t), ins, 9, False, shape, (3, 3))


def _euler_matrix(xp, order, t0, t1, t2) -> tuple:
    """Entries of R(q_i(t0) q_j(t1) q_k(t2)) for the axes ``order = (i, j, k)``."""
    from .quaternion import Quaternion, _matrix_entries

    q = None
    for axis, t in zip(order, (t0, t1, t2), strict=True):
        h = 0.5 * t
        vec = [0.0, 0.0, 0.0]
        vec[axis] = xp.sin(h)
        factor = Quaternion._new(xp.cos(h), *vec, False)
        q = factor if q is None else q * factor
    return _matrix_entries(*q.components())


def _plan(axes: str, extrinsic: bool) -> tuple[int, int, int, int, int]:
    """Indices for reading angles off ``R = R_i(α) R_j(β) R_t(γ)`` (intrinsic form).

    Returns ``(i, j, t, m, eps)``: the three axes, the axis ``m`` other than ``i`` and
    ``j``, and the sign ``eps`` of the permutation ``(i, j, m)``. An extrinsic sequence
    is the intrinsic one read backwards, with its angles reversed.
    """
    idx = ["xyz".index(a) for a in (axes[::-1] if extrinsic else axes)]
    i, j, t = idx
    m = 3 - i - j
    eps = 1 if (i, j, m) in ((0, 1, 2), (1, 2, 0), (2, 0, 1)) else -1
    return i, j, t, m, eps


def _half_angle_parts(q, plan):
    """The four numbers whose angles are half sums and differences of the outer angles.

    For ``q = q_i(α) q_j(β) q_t(γ)`` with components ``q0`` and ``q_i, q_j, q_m`` along
    the axes, and ``S = (α + σγ)/2``, ``D = (α − σγ)/2`` (``σ = 1`` for proper Euler,
    ``eps`` for Tait–Bryan), the parts are, up to a common factor,

    - proper Euler: ``(cos B cos S, cos B sin S, sin B cos D, sin B sin D)``, ``B = β/2``;
    - Tait–Bryan: ``((c+s) cos S, (c+s) sin S, (c−s) cos D, (c−s) sin D)``, ``c, s``
      the cosine and sine of ``β/2``.

    Works on numbers, arrays and sympy expressions alike (the proofs use it).
    """
    i, j, t, m, eps = plan
    vec = (q.b, q.c, q.d)
    q0, qi, qj, qm = q.a, vec[i], vec[j], vec[m]
    if t == i:
        return (q0, qi, qj, eps * qm), 1
    return (q0 + qj, qi + eps * qm, q0 - qj, qi - eps * qm), eps


def matrix_to_euler(R: ArrayLike, seq: str, atol: float = 1e-6) -> np.ndarray:
    r"""Euler angles of a rotation matrix, the inverse of :func:`euler_to_matrix`.

    The matrix is turned into its unit quaternion (:meth:`Quaternion.from_matrix`), and
    the angles are read off half-angle combinations of its components, which keeps full
    accuracy at every angle, near gimbal lock included. Written for the intrinsic form
    :math:`R = R_i(\alpha) R_j(\beta) R_t(\gamma)` (an extrinsic sequence is the intrinsic
    one reversed), a proper Euler sequence (:math:`t = i`) has

    .. math::

        q_0 = \cos\tfrac\beta2 \cos S, \quad q_i = \cos\tfrac\beta2 \sin S, \quad
        q_j = \sin\tfrac\beta2 \cos D, \quad \epsilon q_m = \sin\tfrac\beta2 \sin D,

    with :math:`S = (\alpha+\gamma)/2`, :math:`D = (\alpha-\gamma)/2` and :math:`\epsilon`
    the sign of the permutation :math:`(i, j, m)`, so :math:`\alpha = S + D`,
    :math:`\gamma = S - D`. A Tait–Bryan sequence has the same form in
    :math:`(q_0 + q_j, q_i + \epsilon q_m, q_0 - q_j, q_i - \epsilon q_m)` with
    :math:`\beta/2 + \pi/4` in place of :math:`\beta/2` and :math:`\epsilon\gamma` in place
    of :math:`\gamma`. Both are proved in :mod:`rotations.proofs` (``1.1-euler-half-angles``).

    The outer angles lie in :math:`(-\pi, \pi]`, the middle one in :math:`[-\pi/2, \pi/2]`
    (Tait–Bryan) or :math:`[0, \pi]` (proper Euler). At gimbal lock (the middle angle within
    about 1e-10 of a singular value) only :math:`S` or :math:`D` is defined: the **third**
    angle is set to 0, the first absorbs the turn, a :class:`GimbalLockWarning` is issued,
    and the angles still rebuild ``R``.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
        Rotation matrices.
    seq : str
        One of the 12 axis sequences, lowercase (extrinsic) or uppercase (intrinsic).
    atol : float
        Tolerance of the check that ``R`` is a rotation.

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        For a malformed sequence, a wrong shape, non-finite entries, a non-orthogonal
        matrix or a reflection.

    Examples
    --------
    >>> R = euler_to_matrix([0.1, -0.2, 0.3], "ZYX")
    >>> matrix_to_euler(R, "ZYX").round(12)
    array([ 0.1, -0.2,  0.3])
    """
    from .quaternion import Quaternion

    axes, extrinsic = _parse(seq)
    plan = _plan(axes, extrinsic)
    q = Quaternion.from_matrix(R, atol)  # validates R
    if q.shape == ():
        *angles, locked = _euler_from_quaternion(PY, plan, extrinsic, q)
        out = np.array(angles)
    else:
        locks = []  # one flag per block

        def kernel(*c):
            *angles, lock = _euler_from_quaternion(NP, plan, extrinsic, Quaternion._new(*c, False))
            locks.append(bool(np.any(lock)))
            return angles

        comps = [flat(c, q.shape) for c in q.components()]
        out = blocked(kernel, comps, 3, False, q.shape)
        locked = any(locks)
    if np.any(locked):
        warnings.warn(
            f"gimbal lock in sequence {seq!r}: the middle angle is singular, so the outer "
            "angles are not unique; the third angle is set to 0",
            GimbalLockWarning,
            stacklevel=2,
        )
    return out


def _euler_from_quaternion(xp, plan, extrinsic, q) -> tuple:
    """Angles (first, middle, third) and the lock flag, from the unit quaternion of R."""
    (p0, p1, p2, p3), sign = _half_angle_parts(q, plan)
    big, small = xp.hypot(p0, p1), xp.hypot(p2, p3)
    u = xp.atan2(small, big)  # β/2, or π/4 − β/2 for Tait–Bryan
    beta = 2.0 * u if plan[2] == plan[0] else math.pi / 2 - 2.0 * u
    S, D = xp.atan2(p1, p0), xp.atan2(p3, p2)
    lock_d, lock_s = small <= _LOCK_TOL, big <= _LOCK_TOL
    # At a lock the third angle applied, γ (intrinsic) or α (extrinsic), is set to 0.
    if extrinsic:
        alpha = xp.where(lock_d | lock_s, 0.0, S + D)
        gamma = xp.where(lock_d, 2.0 * sign * S, xp.where(lock_s, -2.0 * sign * D, sign * (S - D)))
        first, third = gamma, alpha
    else:
        first = xp.where(lock_d, 2.0 * S, xp.where(lock_s, 2.0 * D, S + D))
        third = xp.where(lock_d | lock_s, 0.0, sign * (S - D))
    return _wrap(first), beta + 0.0, _wrap(third), lock_d | lock_s


def _wrap(x):
    """Angles to (-π, π]; works on floats and arrays alike."""
    return math.pi - (math.pi - x) % (2.0 * math.pi) + 0.0
