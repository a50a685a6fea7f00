r"""Euler angles: three turns about principal axes, in any of the 12 axis sequences.

A sequence is three letters, as in scipy: lowercase ``'xyz'`` turns about the **fixed**
(extrinsic) axes, uppercase ``'XYZ'`` about the **moving** (intrinsic) axes, and
``angles[..., 0]`` is always the first turn applied. Hence

.. math::

    \texttt{'xyz'}(\alpha, \beta, \gamma) = R_z(\gamma) R_y(\beta) R_x(\alpha), \qquad
    \texttt{'XYZ'}(\alpha, \beta, \gamma) = R_x(\alpha) R_y(\beta) R_z(\gamma).

The twelve axis sequences are the six Tait–Bryan ones with three distinct axes
(``xyz xzy yxz yzx zxy zyx``) and the six proper Euler ones whose first and last axes
agree (``xyx xzx yxy yzy zxz zyz``); each is read extrinsically or intrinsically.
"""

from __future__ import annotations

import functools
import warnings

import numpy as np
from numpy.typing import ArrayLike

from . import quaternion as _quaternion
from ._backend import (
    ATOL,
    NP,
    PY,
    SP,
    as_finite,
    blocked,
    finite_floats,
    flat,
    is_symbolic,
    sympy,
    trailing_shape,
)
from .matrices import _check_atol, _entries, _principal
from .quaternion import _from_matrices, _from_one_matrix

__all__ = ["GimbalLockWarning", "SEQUENCES", "euler_to_matrix", "matrix_to_euler"]

SEQUENCES = (
    "xyz", "xzy", "yxz", "yzx", "zxy", "zyx",
    "xyx", "xzx", "yxy", "yzy", "zxz", "zyz",
)  # fmt: skip

_LOCK_TOL = 1e-10


class GimbalLockWarning(UserWarning):
    """The middle angle is at a singularity, so the outer two are not unique."""


def _parse(seq: str) -> tuple[str, bool]:
    """Lowercase axes and whether the sequence is extrinsic; ValueError if malformed."""
    return _sequence(seq)[:2]


def _sequence(seq: str) -> tuple:
    """:func:`_parse`, the :func:`_order` of the product and its :func:`_turns_product`."""
    if type(seq) is str and len(seq) == 3:
        return _sequence_known(seq)  # a valid sequence is checked once, an invalid one raises
    return _sequence_known.__wrapped__(seq)


@functools.cache
def _sequence_known(seq: str) -> tuple:
    axes, extrinsic = _parse_checked(seq)
    order = _order(axes, extrinsic)
    return axes, extrinsic, order, _turns_product(order)


def _parse_checked(seq: str) -> tuple[str, bool]:
    """Lowercase axes and whether the sequence is extrinsic; ValueError if malformed."""
    if isinstance(seq, str):
        seq = str.__str__(seq)  # the letters of a subclass, not its own == or lower()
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

    >>> from rotations import rot_x, rot_y, rot_z
    >>> a = [0.1, 0.2, 0.3]
    >>> np.allclose(euler_to_matrix(a, "xyz"), rot_z(0.3) @ rot_y(0.2) @ rot_x(0.1))
    True
    >>> np.allclose(euler_to_matrix(a, "XYZ"), rot_x(0.1) @ rot_y(0.2) @ rot_z(0.3))
    True
    """
    # the product in the order it is written: R_i(θ₀) R_j(θ₁) R_k(θ₂) intrinsic, and the
    # extrinsic sequence reversed, R_k(θ₂) R_j(θ₁) R_i(θ₀)
    axes, extrinsic, order, product = _sequence(seq)
    t = finite_floats(angles, 3)
    if t is not None:  # one set of angles: Python floats
        if extrinsic:
            t.reverse()
        if _quaternion._fast is not None:  # the extra's kernel
            return _quaternion._fast.euler_to_matrix_one(order, *t)
        return np.array(_euler_matrix(PY, order, product, *t)).reshape(3, 3)
    if is_symbolic(angles):
        t = [sympy().sympify(v) for v in angles]
        if len(t) != 3:
            raise ValueError(f"angles must have 3 entries, got {len(t)}")
        if extrinsic:
            t = t[::-1]
        e = _euler_matrix(SP, order, product, *t)
        return sympy().Matrix(3, 3, list(e))
    arr = as_finite(angles, "angles")
    trailing_shape(arr, (3,), "angles")
    if extrinsic:
        arr = arr[..., ::-1]
    if arr.ndim == 1:
        return np.array(_euler_matrix(PY, order, product, *arr.tolist())).reshape(3, 3)
    shape = arr.shape[:-1]
    ins = [flat(arr[..., k], shape) for k in range(3)]
    return blocked(lambda *t: _euler_matrix(NP, order, product, *t), ins, 9, False, shape, (3, 3))


@functools.cache
def _order(axes: str, extrinsic: bool) -> tuple[int, int, int]:
    """The axes (0, 1, 2 for x, y, z) of the product as written, R_i R_j R_k."""
    order = tuple("xyz".index(ax) for ax in axes)
    return order[::-1] if extrinsic else order


class _Entry:
    """Stands for an entry of a principal turn that is not a constant (its value, with its
    sign, is the turn's at run time): only the places of the constants 0 and 1 are read."""

    def __neg__(self):
        return self


def _pattern(entries) -> tuple:
    """The integer constants of a 3×3 matrix given row by row, None for the other entries."""
    return tuple(x if type(x) is int else None for x in entries)


def _product_source(pa: tuple, pb: tuple, a: str, b: str) -> tuple[list, tuple]:
    """The entries of the product of two 3×3 matrices as Python expressions in ``a[k]`` and
    ``b[k]``, skipping the integer constants 0 and 1 of the patterns ``pa``, ``pb`` (so that
    a product of principal turns is as short as its written-out formula), and the pattern of
    the product. Each entry is the sum over k in order, ``((t₀ + t₁) + t₂)``."""
    out = []
    for i in range(3):
        for j in range(3):
            total = 0
            for k in range(3):
                x = pa[3 * i + k] if pa[3 * i + k] is not None else f"{a}[{3 * i + k}]"
                y = pb[3 * k + j] if pb[3 * k + j] is not None else f"{b}[{3 * k + j}]"
                if x == 0 or y == 0:
                    continue
                term = y if x == 1 else x if y == 1 else f"{x} * {y}"
                total = term if total == 0 else f"({total} + {term})"
            out.append(total)
    return out, _pattern(out)


@functools.cache
def _turns_product(order: tuple[int, int, int]):
    """``f(A, B, C)``: the entries of A B C for three principal turns about ``order``, each
    given row by row, with the structural zeros and ones skipped.

    The code is written out once per order from the places of the constants in
    :func:`~rotations.matrices._principal`; the values (signs included) are the turns' own at
    every call, so that the same function computes floats, arrays and symbols."""
    i, j, k = order
    pa, pb, pc = (_pattern(_principal(None, axis, _Entry(), _Entry())) for axis in order)
    first, pab = _product_source(pa, pb, "A", "B")
    second, _ = _product_source(pab, pc, "P", "C")
    lines = ["def product(A, B, C):", "    P = (" + ", ".join(map(str, first)) + ",)",
             "    return (" + ", ".join(map(str, second)) + ",)"]  # fmt: skip
    namespace: dict = {}
    exec("\n".join(lines), namespace)  # noqa: S102 - source made above from indices only
    return namespace["product"]


def _euler_matrix(xp, order, product, t0, t1, t2) -> tuple:
    """Entries of R_i(t0) R_j(t1) R_k(t2) for the axes ``order = (i, j, k)``, with
    ``product = _turns_product(order)`` (an argument, so that the extra can compile it)."""
    i, j, k = order
    first = _principal(xp, i, *xp.cos_sin(t0))
    second = _principal(xp, j, *xp.cos_sin(t1))
    third = _principal(xp, k, *xp.cos_sin(t2))
    return product(first, second, third)


@functools.cache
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


def _half_angle_parts(q: tuple, plan):  # q: the components (a, b, c, d)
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
    q0, vec = q[0], (q[1], q[2], q[3])  # (no starred unpacking: the extra compiles it)
    qi, qj, qm = vec[i], vec[j], vec[m]
    if t == i:
        return (q0, qi, qj, eps * qm), 1
    return (q0 + qj, qi + eps * qm, q0 - qj, qi - eps * qm), eps


def matrix_to_euler(R: ArrayLike, seq: str, atol: float = ATOL) -> np.ndarray:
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
    axes, extrinsic = _parse(seq)
    if type(R) is not np.ndarray and is_symbolic(R):  # (an array never is: no call for it)
        raise ValueError(
            "matrix_to_euler needs numbers (it goes through Quaternion.from_matrix, whose "
            "branch symbols do not decide)"
        )
    atol = _check_atol(atol)
    done = None
    if _quaternion._fast is not None:  # the extra's loop: None where it does not apply
        done = _quaternion._fast.matrix_to_euler(R, axes, extrinsic, atol)
    if done is None:
        done = _angles_of_matrices(R, _plan(axes, extrinsic), extrinsic, atol)
    out, locked = done
    if locked:
        warnings.warn(
            f"gimbal lock in sequence {seq!r}: the middle angle is singular, so the outer "
            "angles are not unique; the third angle is set to 0",
            GimbalLockWarning,
            stacklevel=2,
        )
    return out


def _angles_of_matrices(R, plan, extrinsic: bool, atol: float) -> tuple:
    """``matrix_to_euler``'s angles of ``R`` and whether one is at gimbal lock."""
    entries, shape = _entries(R, rows=True)
    if shape == ():
        q = _from_one_matrix(entries, atol, R)  # validates R
        *angles, locked = _euler_angles(PY, plan, extrinsic, *q)
        return np.array([x + 0.0 for x in angles]), locked
    locks = []  # one pass: each block's matrices to quaternions (validated) to angles

    def angles_of(*c):
        *angles, lock = _euler_angles(NP, plan, extrinsic, *c)
        locks.append(bool(np.any(lock)))  # one flag per block
        return [x + 0.0 for x in angles]

    return _from_matrices(entries, shape, atol, R, angles_of, 3, False), any(locks)


def _euler_angles(xp, plan, extrinsic, a, b, c, d, lock=None) -> tuple:
    """Angles (first, middle, third) and the lock flag, from the unit quaternion of R.

    Branch ``lock``: ``"d"`` (the difference D is undefined: β at 0 for proper Euler, at
    +π/2 for Tait–Bryan), ``"s"`` (the sum S is undefined) or ``"none"``; decided here for
    numbers, named by a proof.
    """
    (p0, p1, p2, p3), sign = _half_angle_parts((a, b, c, d), plan)
    big, small = xp.sqrt(p0 * p0 + p1 * p1), xp.sqrt(p2 * p2 + p3 * p3)
    u = xp.atan2(small, big)  # β/2, or π/4 − β/2 for Tait–Bryan
    beta = 2 * u if plan[2] == plan[0] else xp.pi / 2 - 2 * u
    S, D = xp.atan2(p1, p0), xp.atan2(p3, p2)
    if lock is None:
        lock_d, lock_s = small <= _LOCK_TOL, big <= _LOCK_TOL
    else:
        lock_d, lock_s = lock == "d", lock == "s"
    # At a lock the third angle applied, γ (intrinsic) or α (extrinsic), is set to 0.
    if extrinsic:
        alpha = xp.where(lock_d | lock_s, 0, S + D)
        gamma = xp.where(lock_d, 2 * sign * S, xp.where(lock_s, -2 * sign * D, sign * (S - D)))
        first, third = gamma, alpha
    else:
        first = xp.where(lock_d, 2 * S, xp.where(lock_s, 2 * D, S + D))
        third = xp.where(lock_d | lock_s, 0, sign * (S - D))
    return xp.wrap(first), beta, xp.wrap(third), lock_d | lock_s
