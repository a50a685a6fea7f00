r"""The exponential map: rotation vectors, and the exponential, logarithm and powers of quaternions.

A rotation vector :math:`v = \theta n` is the turn by :math:`\theta = |v|` about the unit axis
:math:`n`. The pure quaternion :math:`v/2` is its logarithm:

.. math:: \exp\bigl(\tfrac12 (0, v)\bigr) = \bigl(\cos\tfrac\theta2,\ \sin\tfrac\theta2\, n\bigr)
          = q(n, \theta).

Every formula here is one kernel, a function whose first argument is a namespace ``xp``: the
same code runs on Python floats (a single rotation), on blocks of numpy arrays (a batch) and on
sympy symbols (the proofs in :mod:`rotations.proofs` run it). Where a formula divides by
:math:`|\vec q|` or :math:`\theta`, the kernel has a second branch for the value 0, its exact
limit, so that there is no 0/0 and tiny angles keep all their digits.

The quaternion methods :meth:`~rotations.Quaternion.exp`, :meth:`~rotations.Quaternion.log`,
``q ** t``, :meth:`~rotations.Quaternion.from_rotvec` and
:meth:`~rotations.Quaternion.to_rotvec` call the functions of the same names here.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from ._backend import (
    ATOL,
    NP,
    PY,
    SP,
    as_finite,
    assemble,
    blocked,
    flat,
    is_symbolic,
    sympy,
    trailing_shape,
)
from .matrices import _check_atol, _entries
from .quaternion import (
    Quaternion,
    _finite,
    _from_matrices,
    _hamilton,
    _matrix_entries,
    _rows,
    _scaled,
    _symbolic_vector,
)

__all__ = [
    "angle_between",
    "exp",
    "from_rotvec",
    "log",
    "matrix_to_rotvec",
    "power",
    "rotvec_to_matrix",
    "to_rotvec",
]


# --- the three namespaces, with the exponential and the logarithm ---------------------------


class XPY(PY):
    """Python floats, with ``exp`` and ``log``."""

    exp, log = math.exp, math.log


class XNP(NP):
    """numpy blocks, with ``exp`` and ``log``."""

    exp, log = np.exp, np.log


class _XSymbolic(type(SP)):
    """sympy, with ``exp`` and ``log``."""

    @staticmethod
    def exp(x):
        return sympy().exp(x)

    @staticmethod
    def log(x):
        return sympy().log(x)


XSP = _XSymbolic()

# the largest |t| of q ** t: t φ stays a float for every angle φ ∈ [0, π]
_T_MAX = np.finfo(float).max / math.pi
# exp(a) overflows above log(largest float)
_EXP_MAX = math.log(np.finfo(float).max)


def run(kernel, comps, shape, count, symbolic=False, **branches):
    """``kernel`` on symbols, on floats (shape ``()``) or blockwise on arrays: its entries.

    For a batch the entries are arrays of ``shape``; ``branches`` are passed to the kernel.
    """
    if symbolic:
        return tuple(kernel(XSP, *(sympy().sympify(c) for c in comps), **branches))
    if shape == ():
        return tuple(kernel(XPY, *(float(c) for c in comps), **branches))
    ins = [flat(c, shape) for c in comps]
    out = blocked(lambda *x: kernel(XNP, *x, **branches), ins, count, True, shape)
    return tuple(out[:count])


# --- kernels ---------------------------------------------------------------------------------


def _length(xp, x, y, z):
    """|(x, y, z)|, rescaled by a power of two where the squares would leave the float range;
    a length beyond the floats (only possible where they were rescaled) is refused."""
    f, x, y, z, n2 = _scaled(xp, (x, y, z))
    s = xp.sqrt(n2)
    if type(f) is int:  # f is the int 1 unless the squares were rescaled
        return s
    s = s / f
    if xp.any(s == math.inf):
        raise ValueError(
            "the length of a vector overflows the floating-point range (about 1.8e308); "
            "for a rotation vector, reduce its angle modulo 2π first"
        )
    return s


def _exp(xp, a, b, c, d, real=None) -> tuple:
    r"""exp(a + v) = e^a (cos|v|, sin|v| v / |v|).

    Branch ``real`` (v = 0): the division by |v| = 0 is replaced by one, so the vector part is
    0 · v = 0, the limit.
    """
    s = _length(xp, b, c, d)
    if real is None:
        real = s == 0
    e = xp.exp(a)
    cos, sin = xp.cos_sin(s)
    k = e * sin / xp.where(real, 1, s)
    return e * cos, k * b, k * c, k * d


def _log(xp, a, b, c, d, real=None) -> tuple:
    r"""log q = (ln|q|, φ v / |v|), φ = atan2(|v|, a). Branch ``real`` (v = 0, a > 0): the
    division by |v| = 0 is replaced by one, and the vector part is φ v = 0.

    Computed on f q (f a power of two, 1 unless |q|² leaves the float range): the angle and
    the direction do not change, and ln|q| = ½ ln|f q|² − ln f.
    """
    f, a, b, c, d, n2 = _scaled(xp, (a, b, c, d), zero="logarithm")
    s = _length(xp, b, c, d)
    if real is None:
        real = s == 0
    if xp.any(real & (a < 0)):
        raise ValueError(
            "the logarithm of a negative real quaternion is ambiguous: exp(π n) = -1 for every "
            "unit vector n, so no logarithm is chosen; pass a quaternion that is not a negative "
            "real number"
        )
    phi, r = xp.atan2(s, a), xp.where(real, 1, s)
    # ln|q| = ½ ln|f q|² − ln f. On symbols f = 1 and ln f = 0, so no proof sees the sign of
    # the last term; the tests check it on quaternions of norm 1e-300 and 1e300. The direction
    # v / |v| before φ: φ / |v| overflows when v is tiny and a < 0 (φ near π)
    return xp.log(n2) / 2 - xp.log(f), phi * (b / r), phi * (c / r), phi * (d / r)


def _power(xp, a, b, c, d, t, real=None) -> tuple:
    r"""q^t = exp(t log q) = |q|^t (cos tφ, sin tφ v / |v|), φ = atan2(|v|, a).

    Branch ``real`` (v = 0): the division by |v| = 0 is replaced by one, the vector part is 0,
    and the real part |q|^t cos(tφ) is the power of a real number (for a negative one,
    cos(tπ) = (−1)^t, defined for integers t only).
    """
    f, a, b, c, d, n2 = _scaled(xp, (a, b, c, d), zero="logarithm (q ** t is exp(t log q))")
    s = _length(xp, b, c, d)
    if real is None:
        real = s == 0
    if xp.any(real & (a < 0) & (t % 1 != 0)):
        raise ValueError(
            "q ** t of a negative real quaternion q is ambiguous for a t that is not an "
            "integer: log q is not defined (exp(π n) = -1 for every unit vector n)"
        )
    phi = xp.atan2(s, a)
    m = n2 ** (t / 2) / f**t  # |q|^t
    cos, sin = xp.cos_sin(t * phi)
    k, r = m * sin, xp.where(real, 1, s)  # the direction v / |v| first, as in _log
    return m * cos, k * (b / r), k * (c / r), k * (d / r)


def _rotvec_quaternion(xp, x, y, z, zero=None) -> tuple:
    r"""(cos θ/2, sin(θ/2) v / θ) with θ = |v|.

    Branch ``zero`` (v = 0): the division by θ = 0 is replaced by one, giving (1, 0). Where
    v ≠ 0, θ > 0 however small v is (the length is rescaled), and sin(θ/2)/θ keeps all digits.
    """
    theta = _length(xp, x, y, z)
    if zero is None:
        zero = theta == 0
    cos, sin = xp.cos_sin(theta / 2)
    k = sin / xp.where(zero, 1, theta)
    return cos, k * x, k * y, k * z


def _quaternion_rotvec(xp, a, b, c, d, negative=None, real=None) -> tuple:
    r"""θ n with θ = 2 atan2(|v|, |a|) ∈ [0, π] and n = ±v / |v| (the sign of a).

    Branch ``negative`` (a < 0): the rotation vector of −q, the same rotation. Branch
    ``real`` (v = 0): the division by |v| = 0 is replaced by one, giving 0.
    """
    f, a, b, c, d, n2 = _scaled(xp, (a, b, c, d), zero="rotation")
    s = _length(xp, b, c, d)
    if negative is None:
        negative = a < 0
    if real is None:
        real = s == 0
    sign = xp.where(negative, -1, 1)
    k = 2 * sign * xp.atan2(s, sign * a) / xp.where(real, 1, s)
    return k * b, k * c, k * d


def _rotvec_matrix(xp, x, y, z, zero=None) -> tuple:
    """R(q) of q = exp(v / 2): the nine entries, row by row."""
    return _matrix_entries(xp, *_rotvec_quaternion(xp, x, y, z, zero))


def _angle_between(xp, a1, b1, c1, d1, a2, b2, c2, d2, negative=None) -> tuple:
    r"""θ = 2 atan2(|r⃗|, |r₀|) ∈ [0, π] for r = q* p. Branch ``negative``: r₀ < 0 (r → −r)."""
    _, a1, b1, c1, d1, n1 = _scaled(xp, (a1, b1, c1, d1), zero="rotation")
    _, a2, b2, c2, d2, n2 = _scaled(xp, (a2, b2, c2, d2), zero="rotation")
    w, x, y, z = _hamilton(xp, a1, -b1, -c1, -d1, a2, b2, c2, d2)
    if negative is None:
        negative = w < 0
    return (2 * xp.atan2(_length(xp, x, y, z), xp.where(negative, -w, w)),)


# --- public functions --------------------------------------------------------------------


def _quaternion(q, name: str = "q") -> Quaternion:
    if not isinstance(q, Quaternion):
        raise TypeError(f"{name} must be a Quaternion, got {type(q).__name__}")
    return q


def exp(q: Quaternion) -> Quaternion:
    r"""The exponential of a quaternion, :math:`\exp q = \sum_k q^k / k!`.

    For :math:`q = (a, \vec v)` with :math:`\theta = |\vec v|`,

    .. math:: \exp q = e^a \Bigl(\cos\theta,\ \frac{\sin\theta}{\theta}\, \vec v\Bigr),

    and :math:`\exp q = (e^a, \vec 0)` for :math:`\vec v = 0` (the limit: no 0/0). The
    exponential of a pure quaternion :math:`(0, \tfrac\theta2 n)`, :math:`|n| = 1`, is the
    unit quaternion :math:`q(n, \theta)` of the turn by :math:`\theta` about :math:`n`.

    Parameters
    ----------
    q : Quaternion
        Any quaternion, single, batch or symbolic.

    Returns
    -------
    Quaternion

    Raises
    ------
    ValueError
        If :math:`e^a` overflows (real part above about 709.78).

    Examples
    --------
    >>> exp(Quaternion(0, 0, 0, np.pi / 4)).to_array().round(12)  # a quarter turn about z
    array([0.70710678, 0.        , 0.        , 0.70710678])
    """
    q = _quaternion(q)
    if not q.symbolic and np.size(q.a) and np.max(q.a) > _EXP_MAX:
        raise ValueError(
            f"exp(q) overflows: the real part of q exceeds log(largest float) ≈ {_EXP_MAX:.2f}"
        )
    out = run(_exp, q.components(), q.shape, 4, q.symbolic)
    return _finite(Quaternion._new(*out, q.symbolic), "exp(q)")


def log(q: Quaternion) -> Quaternion:
    r"""The principal logarithm of a nonzero quaternion: :math:`\exp(\log q) = q`.

    For :math:`q = (a, \vec v)` with :math:`\varphi = \operatorname{atan2}(|\vec v|, a)
    \in [0, \pi]`,

    .. math:: \log q = \Bigl(\ln|q|,\ \frac{\varphi}{|\vec v|}\, \vec v\Bigr),

    and :math:`\log q = (\ln a, \vec 0)` for :math:`\vec v = 0`, :math:`a > 0`. For a
    unit :math:`q = q(n, \theta)` with :math:`\theta \in [0, 2\pi)` this is
    :math:`(0, \tfrac\theta2 n)`.

    Parameters
    ----------
    q : Quaternion
        A nonzero quaternion, single, batch or symbolic.

    Returns
    -------
    Quaternion

    Raises
    ------
    ValueError
        For the zero quaternion, and for a negative real :math:`q = (a, 0, 0, 0)`,
        :math:`a < 0`, whose logarithm is ambiguous: :math:`\exp(\pi n) = -1` for every unit
        vector :math:`n`.

    Examples
    --------
    >>> log(Quaternion.from_axis_angle([0, 0, 1], 1.0)).to_array().round(12)
    array([0. , 0. , 0. , 0.5])
    """
    q = _quaternion(q)
    out = run(_log, q.components(), q.shape, 4, q.symbolic)
    return Quaternion._new(*out, q.symbolic)


def power(q: Quaternion, t) -> Quaternion:
    r"""The real power :math:`q^t = \exp(t \log q)`.

    With :math:`\varphi = \operatorname{atan2}(|\vec v|, a)`,

    .. math:: q^t = |q|^t \Bigl(\cos t\varphi,\ \frac{\sin t\varphi}{|\vec v|}\, \vec v\Bigr).

    For a unit :math:`q = q(n, \theta)` this is :math:`q(n, t\theta)`: the same axis, the angle
    scaled by :math:`t`. :math:`q^2 = q q` and :math:`q^{-1}` is the inverse (the catalogue
    proves both on this kernel). A negative real :math:`q` has integer powers only.

    Parameters
    ----------
    q : Quaternion
        A nonzero quaternion, single, batch or symbolic.
    t : number, array_like or sympy expression
        The exponent(s); an array broadcasts against the batch shape of ``q``.

    Returns
    -------
    Quaternion

    Raises
    ------
    ValueError
        For the zero quaternion; for a negative real :math:`q` and a ``t`` that is not an
        integer; for non-finite ``t``, or a result beyond the float range.

    Examples
    --------
    >>> q = Quaternion.from_axis_angle([1, 0, 0], 1.2)
    >>> np.allclose(power(q, 0.5).to_array(), Quaternion.from_axis_angle([1, 0, 0], 0.6).to_array())
    True
    """
    q = _quaternion(q)
    if q.symbolic or is_symbolic(t):
        if isinstance(t, (list, tuple, np.ndarray)):
            raise ValueError("a symbolic power takes one exponent t, not an array")
        out = run(_power, (*q.components(), t), (), 4, True)
        return Quaternion._new(*out, True)
    t = as_finite(t, "exponent t")
    if t.size and np.max(np.abs(t)) > _T_MAX:  # t φ, φ ≤ π, would overflow
        raise ValueError("q ** t: t times the angle of q overflows the floating-point range")
    shape = np.broadcast_shapes(q.shape, t.shape)
    try:
        out = run(_power, (*q.components(), t), shape, 4)
    except (OverflowError, ZeroDivisionError):  # Python floats raise where numpy gives inf
        out = (math.inf,) * 4
    return _finite(Quaternion._new(*out, False), "q ** t")


def from_rotvec(v: ArrayLike) -> Quaternion:
    r"""The unit quaternion of the rotation vector :math:`v = \theta n`: :math:`\exp(v/2)`.

    .. math:: q = \Bigl(\cos\frac\theta2,\ \frac{\sin(\theta/2)}{\theta}\, v\Bigr),
              \qquad \theta = |v|,

    and :math:`q = 1` for :math:`v = 0` (no 0/0; a tiny angle keeps all its digits).

    Parameters
    ----------
    v : array_like, shape (..., 3), or 3 sympy expressions
        Rotation vectors, radians.

    Returns
    -------
    Quaternion

    Examples
    --------
    >>> from_rotvec([0, 0, np.pi / 2]).to_array().round(12)
    array([0.70710678, 0.        , 0.        , 0.70710678])
    """
    if is_symbolic(v):
        out = run(_rotvec_quaternion, _symbolic_vector(v, "rotation vector"), (), 4, True)
        return Quaternion._new(*out, True)
    x = as_finite(v, "rotation vector")
    trailing_shape(x, (3,), "rotation vector")
    out = run(_rotvec_quaternion, [x[..., k] for k in range(3)], x.shape[:-1], 4)
    return Quaternion._new(*out, False)


def to_rotvec(q: Quaternion):
    r"""The rotation vector :math:`\theta n` of a nonzero quaternion, :math:`\theta \in [0, \pi]`.

    The sign is chosen first (:math:`q \to -q` where :math:`a < 0`, the same rotation), then

    .. math:: \theta n = \frac{2\operatorname{atan2}(|\vec v|, a)}{|\vec v|}\, \vec v,

    and :math:`0` for :math:`\vec v = 0`. A non-unit :math:`q` gives the rotation
    vector of :math:`q / |q|`. At :math:`\theta = \pi` (:math:`a = 0`) both :math:`\pm\pi n`
    are right; the sign of :math:`\vec v` is kept. This is the convention of scipy's
    ``Rotation.as_rotvec``.

    Parameters
    ----------
    q : Quaternion

    Returns
    -------
    ndarray, shape (..., 3), or sympy.Matrix (a column)

    Raises
    ------
    ValueError
        For the zero quaternion.

    Examples
    --------
    >>> to_rotvec(Quaternion.from_axis_angle([0, 1, 0], 3 * np.pi / 2)).round(12)
    array([ 0.        , -1.57079633,  0.        ])
    """
    q = _quaternion(q)
    out = run(_quaternion_rotvec, q.components(), q.shape, 3, q.symbolic)
    if q.symbolic:
        return sympy().Matrix(out)
    return np.stack(out, axis=-1) + 0.0 if q.shape else np.array(out) + 0.0


def rotvec_to_matrix(v: ArrayLike):
    r"""The rotation matrix of a rotation vector: the matrix exponential of :math:`[v]_\times`.

    .. math:: e^{[v]_\times} = I + \frac{\sin\theta}{\theta}[v]_\times
              + \frac{1 - \cos\theta}{\theta^2}[v]_\times^2, \qquad \theta = |v| ,

    computed as :math:`R(q)` of :math:`q = \exp(v/2)` (no 0/0 at :math:`\theta = 0`). The
    catalogue proves that it solves :math:`\dot R = [n]_\times R`, :math:`R(0) = I` along
    :math:`v = \theta n`, the equation that defines the matrix exponential, and that it is
    Rodrigues' formula.

    Parameters
    ----------
    v : array_like, shape (..., 3), or 3 sympy expressions

    Returns
    -------
    ndarray, shape (..., 3, 3), or sympy.Matrix

    Examples
    --------
    >>> from rotations import rot_z
    >>> np.allclose(rotvec_to_matrix([0, 0, 0.3]), rot_z(0.3))
    True
    """
    if is_symbolic(v):
        entries = _rotvec_matrix(XSP, *_symbolic_vector(v, "rotation vector"))
        return assemble(_rows(entries), True)
    x = as_finite(v, "rotation vector")
    trailing_shape(x, (3,), "rotation vector")
    if x.ndim == 1:
        return np.array(_rotvec_matrix(XPY, *x.tolist())).reshape(3, 3)
    shape = x.shape[:-1]
    ins = [flat(x[..., k], shape) for k in range(3)]
    return blocked(lambda *y: _rotvec_matrix(XNP, *y), ins, 9, False, shape, (3, 3))


def matrix_to_rotvec(R: ArrayLike, atol: float = ATOL) -> np.ndarray:
    r"""The rotation vector :math:`\theta n`, :math:`\theta \in [0, \pi]`, of a rotation matrix.

    The matrix logarithm: :math:`[\theta n]_\times = \log R`. Computed through
    :meth:`Quaternion.from_matrix <rotations.Quaternion.from_matrix>` (Shepperd's method,
    accurate at every angle, half turns included) and
    :meth:`Quaternion.to_rotvec <rotations.Quaternion.to_rotvec>`. At
    :math:`\theta = \pi` both :math:`\pm\pi n` are right; the one returned has its first
    nonzero component positive.

    Parameters
    ----------
    R : array_like, shape (..., 3, 3)
    atol : float
        Tolerance of the check that ``R`` is a rotation.

    Returns
    -------
    ndarray, shape (..., 3)

    Raises
    ------
    ValueError
        For a wrong shape, non-finite entries, a matrix that is not a rotation, or symbolic
        input (the branch of Shepperd's method is not decided by symbols).

    Examples
    --------
    >>> matrix_to_rotvec(np.diag([-1.0, 1.0, -1.0])).round(12)  # a half turn about y
    array([0.        , 3.14159265, 0.        ])
    """
    if not is_symbolic(R):
        atol = _check_atol(atol)
        entries, shape = _entries(R, rows=True)
        if shape != ():  # one pass: each block's matrices to quaternions (checked) to vectors
            return _from_matrices(entries, shape, atol, R, _block_rotvec, 3, False)
        if type(R) is not np.ndarray:  # a nested list, say: converted once, here
            R = np.array(entries).reshape(3, 3)
    return to_rotvec(Quaternion.from_matrix(R, atol))


def _block_rotvec(a, b, c, d) -> list:
    # the rotation vectors of one block of unit quaternions, as to_rotvec computes them
    return [x + 0.0 for x in _quaternion_rotvec(XNP, a, b, c, d)]


def angle_between(q: Quaternion, p: Quaternion):
    r"""The angle of the rotation that carries :math:`q` to :math:`p`: the geodesic distance.

    With :math:`r = q^* p` (normalised: :math:`q` and :math:`p` may have any nonzero norm),

    .. math:: \theta = 2 \operatorname{atan2}(|\vec r|, |r_0|) \in [0, \pi],

    the same for :math:`-q` or :math:`-p`. It is the angle of :math:`R(q)^\mathsf{T} R(p)`,
    and :math:`\|R(q) - R(p)\|_F = 2\sqrt2 \sin(\theta/2)` (the chordal distance; the
    catalogue proves it).

    Parameters
    ----------
    q, p : Quaternion
        Nonzero quaternions, single or batches that broadcast, or symbolic.

    Returns
    -------
    float, ndarray of shape (...) or sympy expression

    Examples
    --------
    >>> q = Quaternion.from_axis_angle([0, 0, 1], 0.5)
    >>> p = Quaternion.from_axis_angle([0, 0, 1], -0.25)
    >>> round(angle_between(q, p), 12), round(angle_between(q, -p), 12)
    (0.75, 0.75)
    """
    q, p = _quaternion(q, "q"), _quaternion(p, "p")
    comps = (*q.components(), *p.components())
    if q.symbolic or p.symbolic:
        return run(_angle_between, comps, (), 1, True)[0]
    shape = np.broadcast_shapes(q.shape, p.shape)
    out = run(_angle_between, comps, shape, 1)[0]
    return out if shape else float(out)
