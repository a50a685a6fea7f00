r"""Quaternions ``a + bI + cJ + dK``, scalar first, with the Hamilton product.

A :class:`Quaternion` holds four components that may be Python numbers, numpy arrays (a
batch; they broadcast against each other) or sympy expressions. Every formula is one
kernel (a function of a namespace ``xp`` and of components) that runs unchanged on Python
floats, on blocks of arrays and on sympy symbols: the proofs in :mod:`rotations.proofs` run
the very kernels that compute the numbers.

The unit quaternion :math:`q` stands for the active rotation :math:`v \mapsto q v q^*` of
column vectors, and :math:`q` and :math:`-q` stand for the same rotation.
"""

from __future__ import annotations

import math
from functools import partial
from typing import Any

import numpy as np
from numpy.typing import ArrayLike

from ._backend import (
    _TINY,
    ATOL,
    BLOCK,
    NP,
    PY,
    SP,
    _power_of_two_scale,
    as_finite,
    assemble,
    blocked,
    evaluate,
    finite_float,
    finite_floats,
    flat,
    flat_or_scalar,
    is_overflow,
    is_symbolic,
    kernel_errors,
    run_kernel,
    sympy,
    trailing_shape,
)
from .matrices import _check_atol, _defects, _det, _entries, _gram, _raise_defects

__all__ = ["Quaternion", "slerp"]

# up to this many items a product is computed on the whole components at once (fewer numpy
# calls than the blockwise path, whose setup costs more than the arithmetic here)
BLOCK_SMALL = 4096


def _hamilton(xp, a1, b1, c1, d1, a2, b2, c2, d2) -> tuple:
    """Components of the Hamilton product ``q p`` (16 multiplications, 12 additions)."""
    return (
        a1 * a2 - b1 * b2 - c1 * c2 - d1 * d2,
        a1 * b2 + b1 * a2 + c1 * d2 - d1 * c2,
        a1 * c2 - b1 * d2 + c1 * a2 + d1 * b2,
        a1 * d2 + b1 * c2 - c1 * b2 + d1 * a2,
    )


def _overflowed(what: str):
    raise ValueError(
        f"{what} overflows the floating-point range (its components exceed about "
        "1.8e308); normalise the quaternions first"
    )


def _finite(q: Quaternion, what: str) -> Quaternion:
    """Refuse a numeric result that overflowed, instead of carrying inf into the next call."""
    if not q.symbolic:
        comps = q.components()
        ok = (all(map(math.isfinite, comps)) if type(q.a) is float
              else all(np.isfinite(x).all() for x in comps))  # fmt: skip
        if not ok:
            _overflowed(what)
    return q


def _plain(a, b, c, d, r) -> bool:
    """Whether one rotation computed on Python floats (which flag no underflow) is right as
    it is: finite, with |q|² in [2⁻⁶⁰, 2⁶⁰], so that t = 2 q⃗ × v / |q|² is of the size of v
    (an underflow then costs at most 2⁻¹⁰⁷⁵ of a result's entries). A finite sum proves
    the entries finite (where it overflows, the slow path is taken for nothing)."""
    return _LO <= _squares(a, b, c, d) <= _HI and math.isfinite(r[0] + r[1] + r[2])


_LO, _HI = 2.0**-60, 2.0**60


def _scalar(x):
    """A 0-d numeric result as a Python float (readable in notebooks); arrays pass."""
    return float(x) if isinstance(x, (np.ndarray, np.floating)) and np.ndim(x) == 0 else x


class Quaternion:
    r"""The quaternion :math:`q = a + bI + cJ + dK = (a, \vec q)`, :math:`\vec q = (b, c, d)`.

    Parameters
    ----------
    a, b, c, d : number, array_like or sympy expression
        The real part ``a`` and the imaginary parts ``b, c, d``. Arrays broadcast, giving a
        batch of quaternions; if any component is a sympy object, all are sympified.

    Raises
    ------
    ValueError
        If a numeric component is NaN or inf, or the shapes do not broadcast.

    Examples
    --------
    The placeholder rules :math:`IJ = K`, :math:`JI = -K`:

    >>> I, J, K = Quaternion(0, 1, 0, 0), Quaternion(0, 0, 1, 0), Quaternion(0, 0, 0, 1)
    >>> I * J == K, J * I == -K
    (True, True)
    >>> q = Quaternion(1, 1, 1, 1)
    >>> q * q.inverse()
    Quaternion(1.0, 0.0, 0.0, 0.0)
    """

    __slots__ = ("a", "b", "c", "d", "symbolic")
    __array_ufunc__ = None  # so that ndarray * Quaternion calls Quaternion.__rmul__

    def __init__(self, a: Any = 1, b: Any = 0, c: Any = 0, d: Any = 0):
        comps = (a, b, c, d)
        self.symbolic = is_symbolic(*comps)
        if self.symbolic:
            a, b, c, d = (sympy().sympify(x) for x in comps)
        elif all(isinstance(x, (int, float)) and not isinstance(x, bool) for x in comps):
            try:
                a, b, c, d = (float(x) for x in comps)
            except OverflowError:
                raise ValueError(
                    "quaternion component is an integer beyond the float range (about 1.8e308)"
                ) from None
            if not all(map(math.isfinite, (a, b, c, d))):
                raise ValueError(
                    "quaternion component contains NaN or inf; expected finite numbers"
                )
        else:
            arrs = [as_finite(x, "quaternion component") for x in comps]
            try:
                shape = np.broadcast_shapes(*(x.shape for x in arrs))
            except ValueError:
                raise ValueError(
                    "quaternion components must broadcast to one shape, got shapes "
                    + ", ".join(str(x.shape) for x in arrs)
                ) from None
            if shape == ():
                a, b, c, d = (float(x) for x in arrs)
            else:
                # copies: a later change to the caller's array must not change q
                a, b, c, d = (np.array(np.broadcast_to(x, shape)) for x in arrs)
        self.a, self.b, self.c, self.d = a, b, c, d

    @classmethod
    def _new(cls, a, b, c, d, symbolic: bool) -> Quaternion:
        """Wrap components already checked (results of operations on checked inputs)."""
        q = object.__new__(cls)
        q.a, q.b, q.c, q.d, q.symbolic = a, b, c, d, symbolic
        return q

    def _like(self, a, b, c, d) -> Quaternion:
        return Quaternion._new(a, b, c, d, self.symbolic)

    # --- construction and arrays -------------------------------------------------------
    @classmethod
    def identity(cls) -> Quaternion:
        """The unit quaternion ``1 = (1, 0, 0, 0)``, the rotation that does nothing.

        >>> Quaternion.identity()
        Quaternion(1.0, 0.0, 0.0, 0.0)
        """
        return cls(1.0, 0.0, 0.0, 0.0)

    @classmethod
    def from_array(cls, arr: ArrayLike) -> Quaternion:
        """A quaternion (or batch) from an array ``(..., 4)`` ordered ``(a, b, c, d)``.

        >>> Quaternion.from_array([[1, 0, 0, 0], [0, 1, 0, 0]]).shape
        (2,)
        """
        x = as_finite(arr, "quaternion array")
        trailing_shape(x, (4,), "quaternion array")
        if x.ndim == 1:
            return cls._new(*x.tolist(), False)
        soa = np.moveaxis(x, -1, 0).copy()  # one contiguous array per component
        return cls._new(soa[0], soa[1], soa[2], soa[3], False)

    def to_array(self) -> np.ndarray:
        """The components as an array ``(..., 4)`` ordered ``(a, b, c, d)``.

        >>> Quaternion(1, 2, 3, 4).to_array()
        array([1., 2., 3., 4.])
        """
        if self.symbolic:
            raise ValueError("to_array() needs numeric components; use components() for sympy")
        if self.shape == ():
            return np.array(self.components(), dtype=float)
        return np.stack(np.broadcast_arrays(self.a, self.b, self.c, self.d), axis=-1)

    def components(self) -> tuple:
        """The tuple ``(a, b, c, d)``."""
        return self.a, self.b, self.c, self.d

    @property
    def shape(self) -> tuple[int, ...]:
        """The batch shape; ``()`` for a single quaternion."""
        return () if self.symbolic else np.shape(self.a)

    def __getitem__(self, index) -> Quaternion:
        if self.symbolic or self.shape == ():
            raise TypeError("only a batch of quaternions can be indexed")
        a, b, c, d = self.a[index], self.b[index], self.c[index], self.d[index]
        if np.ndim(a) == 0:  # one quaternion: Python floats, as the constructor makes them
            return Quaternion._new(float(a), float(b), float(c), float(d), False)
        return Quaternion._new(a, b, c, d, False)

    def __len__(self) -> int:
        if self.shape == ():
            raise TypeError("a single quaternion has no len()")
        return self.shape[0]

    # --- the algebra ---------------------------------------------------------------
    def __add__(self, other: Quaternion) -> Quaternion:
        if not isinstance(other, Quaternion):
            return NotImplemented
        with kernel_errors():
            total = Quaternion._new(
                self.a + other.a, self.b + other.b, self.c + other.c, self.d + other.d,
                self.symbolic or other.symbolic,
            )  # fmt: skip
        return _finite(total, "q + p")

    def __sub__(self, other: Quaternion) -> Quaternion:
        if not isinstance(other, Quaternion):
            return NotImplemented
        with kernel_errors():
            difference = Quaternion._new(
                self.a - other.a, self.b - other.b, self.c - other.c, self.d - other.d,
                self.symbolic or other.symbolic,
            )  # fmt: skip
        return _finite(difference, "q - p")

    def __neg__(self) -> Quaternion:
        return self._like(-self.a, -self.b, -self.c, -self.d)

    def __mul__(self, other: Any) -> Quaternion:
        """The Hamilton product ``q * p``, or scalar multiplication ``q * s``."""
        if type(other) is Quaternion:
            if type(self.a) is float and type(other.a) is float:
                # two single quaternions: Python floats (an inf or NaN makes the sum's
                # product with 0 NaN; a huge finite sum may too, and then each component is
                # looked at)
                a, b, c, d = prod = _hamilton(PY, self.a, self.b, self.c, self.d,
                                              other.a, other.b, other.c, other.d)  # fmt: skip
                if (a + b + c + d) * 0.0 != 0.0 and not all(map(math.isfinite, prod)):
                    _overflowed("q * p")
                q = object.__new__(Quaternion)
                q.a, q.b, q.c, q.d, q.symbolic = a, b, c, d, False
                return q
        elif not isinstance(other, Quaternion):
            return self._scaled(other)
        if _fast is not None:  # the extra's loop: None where it does not apply
            prod = _fast.product(self, other)
            if prod is not None:
                return prod
        comps = (*self.components(), *other.components())
        if self.symbolic or other.symbolic:
            return Quaternion._new(*_hamilton(SP, *comps), True)
        s1, s2 = np.shape(self.a), np.shape(other.a)
        if s1 == s2 == ():
            prod = _hamilton(PY, *map(float, comps))
            if not all(map(math.isfinite, prod)):
                _overflowed("q * p")
            return Quaternion._new(*prod, False)
        # an overflow is refused: numpy raises at the first one (then no product is finite)
        shape = s1 if s1 == s2 else np.broadcast_shapes(s1, s2)
        try:
            if math.prod(shape) <= BLOCK_SMALL:  # one short block: the kernel on the components
                prod = run_kernel(_hamilton, (NP, *comps), over="raise")
                return Quaternion._new(*prod, False)
            ins = [flat_or_scalar(c, shape) for c in comps]
            # a light kernel: long blocks, so that two threads overlap more than they wait
            kernel = partial(_hamilton, NP)
            out = blocked(kernel, ins, 4, True, shape, block=2 * BLOCK, over="raise")
        except FloatingPointError as error:
            if not is_overflow(error):
                raise
            _overflowed("q * p")
        return Quaternion._new(out[0], out[1], out[2], out[3], False)

    def __rmul__(self, other: Any) -> Quaternion:
        return self._scaled(other)

    def _scaled(self, s: Any) -> Quaternion:
        if self.symbolic or is_symbolic(s):
            s = _symbolic_scalar(s, "scalar")
            if not self.symbolic:
                return Quaternion(*(s * x for x in self.components()))
        else:
            s = as_finite(s, "scalar")
            if s.ndim == 0:
                s = float(s)
        with kernel_errors(invalid=True):
            scaled = self._like(s * self.a, s * self.b, s * self.c, s * self.d)
        return _finite(scaled, "s * q")

    def __truediv__(self, s: Any) -> Quaternion:
        """Division by a nonzero scalar."""
        if isinstance(s, Quaternion):
            raise TypeError("q / p is ambiguous for quaternions; write q * p.inverse()")
        if self.symbolic or is_symbolic(s):
            s = _symbolic_scalar(s, "divisor")  # exact: q / 2 is q · 1/2, not q · 0.5
        if not is_symbolic(s):
            s = as_finite(s, "divisor")
            if np.any(s == 0):
                raise ZeroDivisionError("quaternion divided by zero")
        elif s == 0:
            raise ZeroDivisionError("quaternion divided by zero")
        if is_symbolic(s) and not self.symbolic:
            return Quaternion(*(x / s for x in self.components()))
        if isinstance(s, np.ndarray) and s.ndim == 0:
            s = float(s)
        try:  # each component by s (1 / s alone may overflow while q / s does not)
            with kernel_errors():
                quotient = self._like(self.a / s, self.b / s, self.c / s, self.d / s)
        except OverflowError:  # Python floats raise where numpy gives inf
            _overflowed("q / s")
        return _finite(quotient, "q / s")

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Quaternion):
            return NotImplemented
        pairs = zip(self.components(), other.components(), strict=True)
        if self.symbolic or other.symbolic:
            return all(sympy().sympify(x) == sympy().sympify(y) for x, y in pairs)
        return all(np.array_equal(*np.broadcast_arrays(x, y)) for x, y in pairs)

    __hash__ = None

    def __bool__(self) -> bool:
        raise TypeError(
            "the truth value of a quaternion is ambiguous; compare with == or test q.norm() != 0"
        )

    def conj(self) -> Quaternion:
        r"""The conjugate :math:`q^* = (a, -b, -c, -d)`.

        >>> Quaternion(1, 2, 3, 4).conj()
        Quaternion(1.0, -2.0, -3.0, -4.0)
        """
        return self._like(self.a, -self.b, -self.c, -self.d)

    def dot(self, p: Quaternion):
        r"""The dot product :math:`q \cdot p = a_1 a_2 + b_1 b_2 + c_1 c_2 + d_1 d_2`.

        >>> Quaternion(1, 2, 3, 4).dot(Quaternion(1, 1, 1, 1))
        10.0
        """
        if not isinstance(p, Quaternion):
            raise TypeError(f"dot() takes a Quaternion, got {type(p).__name__}")
        with kernel_errors():  # an overflow is refused below
            out = self.a * p.a + self.b * p.b + self.c * p.c + self.d * p.d
        if not (self.symbolic or p.symbolic) and not np.isfinite(out).all():
            raise ValueError("q · p overflows the floating-point range; normalise the quaternions")
        return _scalar(out)

    def norm_squared(self):
        r""":math:`|q|^2 = a^2 + b^2 + c^2 + d^2 = q \cdot q`.

        >>> Quaternion(1, 2, 3, 4).norm_squared()
        30.0
        """
        return self.dot(self)

    def norm(self):
        r"""The norm :math:`|q| = \sqrt{a^2 + b^2 + c^2 + d^2}`, without overflow or underflow.

        >>> Quaternion(0, 3, 0, 4).norm()
        5.0
        >>> Quaternion(0, 3e300, 0, 4e300).norm()
        5e+300
        """
        n = _scalar(self._evaluate(_norm, 1)[0])
        if not self.symbolic and not np.isfinite(n).all():
            raise ValueError("|q| overflows the floating-point range (about 1.8e308)")
        return n

    def inverse(self) -> Quaternion:
        r"""The inverse :math:`q^{-1} = q^* / |q|^2`, so that :math:`q q^{-1} = q^{-1} q = 1`.

        Raises
        ------
        ValueError
            For the zero quaternion (or a batch containing it), or an inverse beyond the
            floating-point range.

        Examples
        --------
        >>> Quaternion(0, 2, 0, 0).inverse()
        Quaternion(0.0, -0.5, 0.0, 0.0)
        """
        try:  # a batch: an overflow raises at once (numpy reads the processor's flag)
            inverse = self._like(*self._evaluate(_inverse, 4, over="raise"))
        except FloatingPointError as error:
            if not is_overflow(error):
                raise
            _overflowed("the inverse of q")
        return _finite(inverse, "the inverse of q")

    def normalized(self) -> Quaternion:
        r"""The unit quaternion :math:`q / |q|`, for any nonzero :math:`q`.

        >>> Quaternion(0, 3, 0, 4).normalized()
        Quaternion(0.0, 0.6, 0.0, 0.8)
        """
        # q / |q| cannot overflow once |q|² is in range: the check of _scaled needs no switch
        return self._like(*self._evaluate(_normalized, 4, over="raise"))

    def _evaluate(self, kernel, count: int, over: str = "ignore") -> tuple:
        """``kernel`` on the components: floats, symbols, or a batch (one array per entry)."""
        if type(self.a) is float:  # a single quaternion: Python floats
            return kernel(PY, *self.components())
        out = evaluate(kernel, self.components(), self.shape, count, symbolic=self.symbolic,
                       over=over)  # fmt: skip
        return tuple(out) if self.symbolic or self.shape == () else tuple(out[:count])

    # --- the matrices of the notes -----------------------------------------------------
    def left_matrix(self):
        r"""The matrix :math:`Q(q)` of left multiplication: :math:`q p = Q(q)\, p`.

        .. math::

            Q(q) = \begin{pmatrix} a & -b & -c & -d \\ b & a & -d & c \\
                                   c & d & a & -b \\ d & -c & b & a \end{pmatrix}

        Returns
        -------
        ndarray, shape (..., 4, 4), or sympy.Matrix

        Examples
        --------
        >>> q, p = Quaternion(1, 2, 3, 4), Quaternion(5, 6, 7, 8)
        >>> np.allclose(q.left_matrix() @ p.to_array(), (q * p).to_array())
        True
        """
        a, b, c, d = self.components()
        return assemble(
            [[a, -b, -c, -d], [b, a, -d, c], [c, d, a, -b], [d, -c, b, a]], self.symbolic
        )

    def right_matrix(self):
        r"""The matrix :math:`\bar Q(q)` of right multiplication: :math:`p q = \bar Q(q)\, p`.

        .. math::

            \bar Q(q) = \begin{pmatrix} a & -b & -c & -d \\ b & a & d & -c \\
                                        c & -d & a & b \\ d & c & -b & a \end{pmatrix}

        Returns
        -------
        ndarray, shape (..., 4, 4), or sympy.Matrix

        Examples
        --------
        >>> q, p = Quaternion(1, 2, 3, 4), Quaternion(5, 6, 7, 8)
        >>> np.allclose(q.right_matrix() @ p.to_array(), (p * q).to_array())
        True
        """
        a, b, c, d = self.components()
        return assemble(
            [[a, -b, -c, -d], [b, a, d, -c], [c, -d, a, b], [d, c, -b, a]], self.symbolic
        )

    def conjugation_matrix(self):
        r"""The 4×4 matrix of :math:`r \mapsto q r q^*`, that is :math:`\bar Q(q)^\mathsf{T} Q(q)`.

        For any :math:`q` (not normalised),

        .. math::

            \bar Q(q)^\mathsf{T} Q(q) = \begin{pmatrix}
            |q|^2 & 0 & 0 & 0 \\
            0 & a^2+b^2-c^2-d^2 & 2(bc-ad) & 2(bd+ac) \\
            0 & 2(bc+ad) & a^2-b^2+c^2-d^2 & 2(cd-ab) \\
            0 & 2(bd-ac) & 2(cd+ab) & a^2-b^2-c^2+d^2 \end{pmatrix},

        whose lower-right 3×3 block is :math:`R(q)`.

        Returns
        -------
        ndarray, shape (..., 4, 4), or sympy.Matrix

        Examples
        --------
        >>> q, r = Quaternion(1, 2, 3, 4), Quaternion(0, 1, -1, 2)
        >>> np.allclose(q.conjugation_matrix() @ r.to_array(), (q * r * q.conj()).to_array())
        True
        """
        a, b, c, d = self.components()
        with kernel_errors(invalid=True):  # an overflow is refused below
            aa, bb, cc, dd = a * a, b * b, c * c, d * d
            ab, ac, ad, bc, bd, cd = a * b, a * c, a * d, b * c, b * d, c * d
        M = assemble(
            [
                [aa + bb + cc + dd, 0, 0, 0],
                [0, aa + bb - cc - dd, 2 * (bc - ad), 2 * (bd + ac)],
                [0, 2 * (bc + ad), aa - bb + cc - dd, 2 * (cd - ab)],
                [0, 2 * (bd - ac), 2 * (cd + ab), aa - bb - cc + dd],
            ],
            self.symbolic,
        )
        if not self.symbolic and not np.isfinite(M).all():
            raise ValueError(
                "the conjugation matrix overflows the floating-point range (its entries are "
                "products of two components); normalise the quaternion first"
            )
        return M

    # --- rotations ---------------------------------------------------------------------
    def to_matrix(self):
        r"""The rotation matrix of :math:`q / |q|`, that is :math:`R(q) / |q|^2`.

        :math:`R(q)` is the lower-right block of :meth:`conjugation_matrix`; dividing by
        :math:`|q|^2` makes any nonzero :math:`q` give a rotation. The kernel computes it as
        :math:`I - \tfrac{2}{|q|^2}(\ldots)` with the products of the components, on
        floats, arrays and symbols alike; the catalogue proves it equals the block over
        :math:`|q|^2`. Components of any magnitude work (they are rescaled by a power of
        two when :math:`|q|^2` would overflow or underflow).

        Returns
        -------
        ndarray, shape (..., 3, 3), or sympy.Matrix

        Raises
        ------
        ValueError
            For the zero quaternion.

        Examples
        --------
        A quarter turn about z:

        >>> Quaternion(1, 0, 0, 1).to_matrix().round(12)
        array([[ 0., -1.,  0.],
               [ 1.,  0.,  0.],
               [ 0.,  0.,  1.]])
        """
        if type(self.a) is float:  # a single one: Python floats
            a, b, c, d = self.a, self.b, self.c, self.d
            # the extra's kernel (None where it does not apply), for floats alone (a slot may
            # have been written after construction)
            if _fast is not None and type(b) is float and type(c) is float and type(d) is float:
                out = _fast.to_matrix_one(a, b, c, d)
                if out is not None:
                    return out
            n2 = _squares(a, b, c, d)
            # in range, what _scaled would give (f = 1), without its steps; else _scaled's
            entries = (_matrix_of(PY, a, b, c, d, n2) if _TINY <= n2 < math.inf
                       else _matrix_entries(PY, a, b, c, d))  # fmt: skip
            return np.array(entries).reshape(3, 3)
        if self.symbolic:
            return assemble(_rows(_matrix_entries(SP, *self.components())), True)
        if self.shape == ():  # numpy scalars or 0-d arrays
            return np.array(_matrix_entries(PY, *self.components())).reshape(3, 3)
        if _fast is not None:  # the extra's loop: None where it does not apply
            out = _fast.to_matrix(self)
            if out is not None:
                return out
        shape = self.shape
        comps = [flat(x, shape) for x in self.components()]
        # entries of at most 3 in size cannot overflow once |q|² is in range (see normalized)
        return blocked(partial(_matrix_entries, NP), comps, 9, False, shape, (3, 3), over="raise")

    def rotate(self, v: ArrayLike):
        r"""Rotate vectors by the rotation :math:`q` stands for: :math:`v \mapsto q v q^* / |q|^2`.

        Computed as :math:`v + 2 a\, t + 2\, \vec q \times t` with
        :math:`t = \vec q \times v / |q|^2` (the kernel ``_rotated``; the catalogue proves it
        equals the vector part of :math:`q v q^* / |q|^2`).

        Parameters
        ----------
        v : array_like, shape (..., 3), or 3 sympy expressions
            Broadcasts against the batch shape of ``q``.

        Returns
        -------
        ndarray, shape (..., 3), or sympy.Matrix (a column)

        Examples
        --------
        >>> Quaternion.from_axis_angle([0, 0, 1], np.pi / 2).rotate([1, 0, 0]).round(12)
        array([0., 1., 0.])
        """
        out, plain = self._rotate(v)
        if plain:
            return out
        # a product in the kernel under- or overflowed (a huge or tiny q or v): rotate again
        # with q scaled to |q| in [1/2, 2) and each vector to entries in [1/2, 1), by powers
        # of two (exact, and the same rotation), and scale back
        x = as_finite(v, "v")
        f = _power_of_two_scale(np.max(np.abs(x), axis=-1, keepdims=True))
        comps = self.components()
        g = _power_of_two_scale(NP.maxabs(*comps))
        with kernel_errors(invalid=True):  # the scaling too: a tiny c g underflows, harmlessly
            q = Quaternion._new(*(c * g for c in comps), False)
            out = q._rotate(x * f, over="ignore", under="ignore")[0] / f
        if not np.isfinite(out).all():
            raise ValueError("the rotated vectors overflow the floating-point range")
        return out

    def _rotate(self, v, over: str = "raise", under: str = "raise") -> tuple:
        """The rotated vectors and whether they are right as they are: no product in the
        kernel under- or overflowed (symbols: always). Else ``(None, False)`` for a batch."""
        if type(self.a) is float:
            x = finite_floats(v, 3)
            if x is not None:  # one rotation of one vector: Python floats
                r = _rotated(PY, *self.components(), *x)
                return np.array(r), _plain(*self.components(), r)
        elif _fast is not None:  # the extra's loop: None where it does not apply
            out = _fast.rotate(self, v)
            if out is not None:
                return out, True
        if self.symbolic or is_symbolic(v):
            x = [sympy().sympify(e) for e in v]
            if len(x) != 3:
                raise ValueError(f"v must have 3 components, got {len(x)}")
            comps = [sympy().sympify(e) for e in self.components()]
            return sympy().Matrix(_rotated(SP, *comps, *x)), True
        x = as_finite(v, "v")
        trailing_shape(x, (3,), "v")
        if self.shape == () and x.ndim == 1:
            r = _rotated(PY, *self.components(), *x.tolist())
            return np.array(r), _plain(*self.components(), r)
        shape, batch = self.shape, x.shape[:-1]
        if shape != batch:
            shape = np.broadcast_shapes(shape, batch)
        ins = [flat_or_scalar(c, shape) for c in self.components()] + [
            flat_or_scalar(x[..., k], shape) for k in range(3)
        ]
        # an under- or overflow anywhere in the kernel raises at once (numpy reads the
        # processor's flags); a huge q, whose |q|² is rescaled, raises too
        try:
            out = blocked(partial(_rotated, NP), ins, 3, False, shape, over=over, under=under)
        except FloatingPointError as error:
            if not is_overflow(error, underflow=True):
                raise
            return None, False
        return out, True

    def to_axis_angle(self):
        r"""Axis and angle of the rotation, read off the components as in the notes.

        For a unit :math:`q = (a, \vec q)`, :math:`\cos(\theta/2) = a` and
        :math:`\sin(\theta/2) = |\vec q|`, so

        .. math:: n = \vec q / |\vec q|, \qquad \theta = 2\operatorname{atan2}(|\vec q|, a)
                  \in [0, 2\pi].

        :math:`-q` gives :math:`-n` and :math:`2\pi - \theta`: the same rotation. For the
        identity (:math:`\vec q = 0`) the axis is not defined and the x axis is returned.
        A non-unit :math:`q` gives the axis and angle of :math:`q / |q|`; the catalogue
        proves ``from_axis_angle(*q.to_axis_angle()) == q / |q|`` for every nonzero q.

        Returns
        -------
        axis : ndarray, shape (..., 3), or a sympy.Matrix (a column)
        angle : ndarray, shape (...), or a sympy expression

        Raises
        ------
        ValueError
            For the zero quaternion.

        Examples
        --------
        >>> axis, angle = Quaternion(0, 0, 0, -1).to_axis_angle()
        >>> axis, round(float(angle), 9)
        (array([ 0.,  0., -1.]), 3.141592654)
        """
        if self.symbolic:
            *n, theta = _axis_angle(SP, *self.components())
            return sympy().Matrix(n), theta
        if type(self.a) is float or self.shape == ():
            *n, theta = _axis_angle(PY, *self.components())
            return np.array(n) + 0.0, theta
        comps = [flat(c, self.shape) for c in self.components()]
        out = blocked(lambda *x: _axis_angle(NP, *x), comps, 4, False, self.shape)
        return out[..., :3] + 0.0, np.ascontiguousarray(out[..., 3])

    @classmethod
    def from_axis_angle(cls, axis: ArrayLike, angle: ArrayLike) -> Quaternion:
        r"""The unit quaternion of the turn by ``angle`` about ``axis`` (right-hand rule).

        .. math:: q = \bigl(\cos(\theta/2),\ \sin(\theta/2)\, n\bigr), \qquad n = w / |w|

        Parameters
        ----------
        axis : array_like, shape (..., 3), or 3 sympy expressions
            Any nonzero vector ``w``; it is normalised (without overflow or underflow).
        angle : array_like, shape (...), or sympy expression
            Radians.

        Examples
        --------
        >>> Quaternion.from_axis_angle([0, 0, 2], np.pi)
        Quaternion(6.123233995736766e-17, 0.0, 0.0, 1.0)
        """
        w, theta = finite_floats(axis, 3), finite_float(angle)
        if w is not None and theta is not None:  # one turn: Python floats
            return cls._new(*_from_axis_angle(PY, *w, theta), False)
        if is_symbolic(axis, angle):
            w = _symbolic_vector(axis, "axis")
            return cls._new(*_from_axis_angle(SP, *w, sympy().sympify(angle)), True)
        w = as_finite(axis, "axis")
        trailing_shape(w, (3,), "axis")
        theta = as_finite(angle, "angle")
        if w.ndim == 1 and theta.ndim == 0:
            return cls._new(*_from_axis_angle(PY, *w.tolist(), float(theta)), False)
        shape = np.broadcast_shapes(w.shape[:-1], theta.shape)
        ins = [flat_or_scalar(w[..., k], shape) for k in range(3)] + [flat_or_scalar(theta, shape)]
        out = blocked(lambda *x: _from_axis_angle(NP, *x), ins, 4, True, shape)
        return cls._new(out[0], out[1], out[2], out[3], False)

    @classmethod
    def from_matrix(cls, R: ArrayLike, atol: float = ATOL) -> Quaternion:
        r"""The unit quaternion of a rotation matrix, robust at every angle.

        From :math:`R = R(q)` with :math:`|q| = 1` the notes read off

        .. math::

            4a^2 = 1 + r_{11} + r_{22} + r_{33}, \quad 4b^2 = 1 + r_{11} - r_{22} - r_{33},\\
            4c^2 = 1 - r_{11} + r_{22} - r_{33}, \quad 4d^2 = 1 - r_{11} - r_{22} + r_{33},\\
            4ab = r_{32} - r_{23}, \quad 4ac = r_{13} - r_{31}, \quad 4ad = r_{21} - r_{12},\\
            4bc = r_{12} + r_{21}, \quad 4bd = r_{13} + r_{31}, \quad 4cd = r_{23} + r_{32}.

        As Shepperd's method does, the column of :math:`4 q q^\mathsf{T}` with the largest
        diagonal entry is taken (that entry is at least 1, so nothing cancels) and
        normalised. The sign is made canonical: :math:`a \ge 0`, ties broken on
        :math:`b`, then :math:`c`, then :math:`d`; no component is ``-0.0``. The catalogue
        proves that each of the four branches returns :math:`\pm q` for
        :math:`R = R(q)`.

        A matrix that is a rotation only to within ``atol`` is used as it is (not
        projected first): the result is the normalised column, the unit quaternion whose
        matrix is nearest to ``R`` to first order. Use :func:`~rotations.nearest_rotation`
        to project a matrix explicitly.

        Parameters
        ----------
        R : array_like, shape (..., 3, 3)
        atol : float
            Tolerance of the check that ``R`` is a rotation (every entry of
            :math:`R^\mathsf{T}R - I`); the default accepts float32 rotations.

        Raises
        ------
        ValueError
            For a wrong shape, non-finite entries, a non-orthogonal matrix (use
            :func:`~rotations.nearest_rotation`), a reflection, or a negative ``atol``.

        Examples
        --------
        A half turn about x, where the trace formula alone would divide by zero:

        >>> Quaternion.from_matrix(np.diag([1.0, -1.0, -1.0]))
        Quaternion(0.0, 1.0, 0.0, 0.0)
        """
        if is_symbolic(R):
            raise ValueError(
                "from_matrix needs numbers: its branch (the largest diagonal entry of 4 q qᵀ) "
                "is not decided by symbols; rotations.proofs proves each branch"
            )
        atol = _check_atol(atol)
        entries, shape = _entries(R, rows=True)
        if shape == ():
            return cls._new(*_from_one_matrix(entries, atol, R), False)
        out = _from_matrices(entries, shape, atol, R)
        return cls._new(out[0], out[1], out[2], out[3], False)

    # --- the exponential map: thin methods over rotations.expmap and rotations.many -----
    def exp(self) -> Quaternion:
        r"""The exponential :math:`e^a \bigl(\cos|\vec q|,\ \sin|\vec q|\, \vec q / |\vec q|\bigr)`.

        See ``rotations.expmap.exp``: any quaternion; :math:`(e^a, \vec 0)` for
        :math:`\vec q = 0`. The exponential of the pure quaternion
        :math:`(0, \tfrac\theta2 n)` is the turn :math:`q(n, \theta)`.

        Examples
        --------
        >>> Quaternion(0, 0, 0, np.pi / 4).exp().to_array().round(12)
        array([0.70710678, 0.        , 0.        , 0.70710678])
        """
        from .expmap import exp

        return exp(self)

    def log(self) -> Quaternion:
        r"""The principal logarithm :math:`\bigl(\ln|q|,\ \varphi\, \vec q / |\vec q|\bigr)`,
        :math:`\varphi = \operatorname{atan2}(|\vec q|, a) \in [0, \pi]`.

        See ``rotations.expmap.log``: any nonzero quaternion; a negative real
        :math:`q` is refused (its logarithm is ambiguous) with a ``ValueError``.

        Examples
        --------
        >>> Quaternion(0, 0, 0, np.e).log().to_array().round(12)  # ln e = 1, angle π/2
        array([1.        , 0.        , 0.        , 1.57079633])
        """
        from .expmap import log

        return log(self)

    def __pow__(self, t) -> Quaternion:
        r"""The real power ``q ** t`` :math:`= \exp(t \log q)`; ``t`` may be an array.

        See ``rotations.expmap.power``. For a unit :math:`q = q(n, \theta)`,
        :math:`q^t = q(n, t\theta)`; :math:`q^2 = q q`.

        Examples
        --------
        >>> q = Quaternion(1, 1, 0, 0)
        >>> np.allclose((q ** 2).to_array(), (q * q).to_array())
        True
        """
        if isinstance(t, Quaternion):
            return NotImplemented
        from .expmap import power

        return power(self, t)

    @classmethod
    def from_rotvec(cls, v: ArrayLike) -> Quaternion:
        r"""The unit quaternion :math:`\exp(v/2) = (\cos\frac\theta2, \sin\frac\theta2\, v/\theta)`
        of the rotation vector :math:`v = \theta n`.

        See ``rotations.expmap.from_rotvec``: batches ``(..., 3)`` or three sympy
        expressions; exact for tiny angles.

        Examples
        --------
        >>> Quaternion.from_rotvec([0, 0, np.pi]).to_array().round(12)
        array([0., 0., 0., 1.])
        """
        from .expmap import from_rotvec

        return from_rotvec(v)

    def to_rotvec(self):
        r"""The rotation vector :math:`\theta n`, :math:`\theta \in [0, \pi]` (as scipy's
        ``as_rotvec``).

        See ``rotations.expmap.to_rotvec``.

        Examples
        --------
        >>> Quaternion(-1, 0, 0, -1).to_rotvec().round(12)  # -q: the same quarter turn
        array([0.        , 0.        , 1.57079633])
        """
        from .expmap import to_rotvec

        return to_rotvec(self)

    @classmethod
    def random(cls, size=None, rng=None) -> Quaternion:
        r"""Uniformly distributed random rotations (Shoemake's method).

        See ``rotations.many.random``: ``size`` is ``None`` (one) or a batch shape;
        ``rng`` a seed or a ``numpy.random.Generator``, so results are reproducible.

        Examples
        --------
        >>> Quaternion.random(3, rng=1).shape
        (3,)
        """
        from .many import random

        return random(size, rng)

    # --- end of the exponential-map methods ----------------------------------------------

    # --- display -------------------------------------------------------------------
    def __repr__(self) -> str:
        if self.symbolic or self.shape == ():
            f = str if self.symbolic else lambda x: repr(float(x) + 0.0)
            return "Quaternion(" + ", ".join(f(x) for x in self.components()) + ")"
        return f"Quaternion(shape={self.shape}, array=\n{self.to_array()!r})"

    def _repr_latex_(self) -> str | None:
        """``a + bI + cJ + dK`` typeset, for notebooks (single quaternions only)."""
        if not self.symbolic and self.shape != ():
            return None
        sp = sympy()

        def tex(x) -> str:
            if not self.symbolic:
                return f"{float(x) + 0.0:g}"
            return rf"\left({sp.latex(x)}\right)" if isinstance(x, sp.Add) else sp.latex(x)

        terms = [tex(self.a)] + [
            f"{tex(x)}{u}" for x, u in zip(self.components()[1:], "IJK", strict=True)
        ]
        return "$" + " + ".join(terms).replace("+ - ", "- ").replace("+ -", "- ") + "$"


_T_MAX = 2.0**52  # beyond, 1 − t is not exact: the weights of q0 and q1 lose their sum


def _t_too_large():
    raise ValueError(
        "slerp's t must be at most 2**52 (4.5e15) in size, where 1 - t is exact in floating "
        "point; farther out the interpolation has no correct digits"
    )


def slerp(q0: Quaternion, q1: Quaternion, t: ArrayLike, shortest: bool = True) -> Quaternion:
    r"""Spherical linear interpolation between the rotations ``q0`` (t = 0) and ``q1`` (t = 1).

    With :math:`\Omega` the angle between the unit quaternions on the 3-sphere
    (:math:`\cos\Omega = q_0 \cdot q_1`),

    .. math:: \operatorname{slerp}(q_0, q_1; t) = \frac{\sin((1-t)\Omega)}{\sin\Omega}\, q_0
              + \frac{\sin(t\Omega)}{\sin\Omega}\, q_1 ,

    which turns at constant angular speed. :math:`\Omega` is computed as
    :math:`2\operatorname{atan2}(|q_1 - q_0|, |q_1 + q_0|)`, accurate at every angle, and
    for :math:`\Omega` below 1e-9 the normalised linear blend is used instead. The
    catalogue proves both branches and the angle on the kernel ``_slerp`` itself.

    Parameters
    ----------
    q0, q1 : Quaternion
        Nonzero quaternions (normalised here), single or batches that broadcast.
    t : array_like
        Interpolation parameter(s), broadcasting against the batch shape. Outside
        :math:`[0, 1]` the path goes on along the same great circle, with an error that
        grows in proportion to :math:`|t|` (about :math:`|t| \cdot 10^{-16}`: the weights
        grow like :math:`|t|` and cancel); at most :math:`2^{52}` in size, where
        :math:`1 - t` is still exact in floating point.
    shortest : bool
        Replace ``q1`` by ``-q1`` (the same rotation) where ``q0 · q1 < 0``, so that the
        path is the shorter of the two.

    Raises
    ------
    ValueError
        If ``shortest=False`` and ``q1 = -q0``: then every great circle through them is
        equally short and the path is not defined; if :math:`|t| > 2^{52}`.

    Examples
    --------
    >>> q0, q1 = Quaternion.identity(), Quaternion.from_axis_angle([0, 0, 1], np.pi / 2)
    >>> _, angle = slerp(q0, q1, 0.5).to_axis_angle()
    >>> round(float(angle), 12) == round(np.pi / 4, 12)
    True
    """
    if not (isinstance(q0, Quaternion) and isinstance(q1, Quaternion)):
        raise TypeError("slerp takes two Quaternion objects")
    kernel = _slerp if shortest else _slerp_long
    tt = finite_float(t)
    if tt is not None and type(q0.a) is float and type(q1.a) is float:  # Python floats
        if abs(tt) > _T_MAX:
            _t_too_large()
        return Quaternion._new(*kernel(PY, *q0.components(), *q1.components(), tt), False)
    if _fast is not None and shortest:  # the extra's loop: None where it does not apply
        out = _fast.slerp(q0, q1, t)
        if out is not None:
            return out
    if q0.symbolic or q1.symbolic or is_symbolic(t):
        raise ValueError(
            "slerp needs numbers: its branches (short way, small angle) are not decided by "
            "symbols; rotations.proofs proves each branch of the kernel"
        )
    t = as_finite(t, "t")
    if t.size and np.max(np.abs(t)) > _T_MAX:
        _t_too_large()
    comps = (*q0.components(), *q1.components())
    shape = np.broadcast_shapes(q0.shape, q1.shape, t.shape)
    if shape == ():
        return Quaternion._new(*kernel(PY, *comps, float(t)), False)
    ins = [flat_or_scalar(x, shape) for x in (*comps, t)]
    out = blocked(lambda *x: kernel(NP, *x), ins, 4, True, shape)
    return Quaternion._new(out[0], out[1], out[2], out[3], False)


def _from_one_matrix(entries: list, atol: float, R) -> list:
    """The unit quaternion of one matrix, given as its nine entries (Python floats, row by
    row), checked as :meth:`Quaternion.from_matrix` checks it."""
    err, det = _defects(PY, *entries)
    _raise_defects(err, det, atol, R)
    return [x + 0.0 for x in _canonical(PY, *_shepperd(PY, *entries))]


def _from_matrices(entries, shape, atol, R, then=None, count=4, soa=True):
    """The unit quaternions of a batch of matrices, given row by row as ``entries`` (N, 9),
    checked as :meth:`Quaternion.from_matrix` checks them (the ValueError comes after the
    batch). With ``then``, ``then(a, b, c, d)`` of each block's quaternions instead, ``count``
    entries (laid out as :func:`blocked` does with ``soa``): a conversion through the
    quaternion is then one pass over the matrices, with no batch of quaternions in between."""
    stats = []  # per block: worst orthogonality error, least determinant

    def kernel(m):
        r = m.T.copy()  # the block's nine entries, each contiguous: read once from memory
        # max |RᵀR − I| over the block, from the six entries of the library's measure
        # (the largest and the smallest of each, without a pass for |·|)
        gram = _gram(NP, *r)
        err = np.max([(g.max(), -g.min()) for g in gram])  # NaN, if any entry is NaN
        stats.append((err, np.fmin.reduce(_det(NP, *r))))  # a NaN det (inf − inf) hides none
        q = [x + 0.0 for x in _canonical(NP, *_shepperd(NP, *r))]
        if then is None:
            return q
        try:
            return then(*q)
        except ValueError as exc:  # only of a matrix that is no rotation: named first, below
            failed.append(exc)
            return [np.full(len(m), np.nan)] * count

    failed: list = []
    out = blocked(kernel, [entries], count, soa, shape, invalid=True)  # NaN: refused below
    if stats:
        err, det = np.array(stats).T
        _raise_defects(np.max(err), np.fmin.reduce(det), atol, R)
    if failed:
        raise failed[0]
    return out


def _symbolic_scalar(s, name: str):
    """A scalar of a symbolic quaternion, or a sympy scalar of any, as sympy reads it (2
    stays exact), or a ValueError: strings, sequences, arrays of one or more dimensions,
    matrices, booleans, NaN, an infinity, a complex number (a symbol may be anything)."""
    sp = sympy()
    from sympy.core.sympify import _sympify

    try:
        e = _sympify(s)  # strict: no parsing of strings
    except sp.SympifyError:
        e = None
    if (not isinstance(e, sp.Expr) or e.has(sp.nan, sp.zoo) or e.is_finite is False
            or e.is_extended_real is False):  # fmt: skip
        raise ValueError(
            f"{name} must be one finite real number or sympy expression, got {s!r:.80}"
        )
    return e


def _symbolic_vector(v, name: str) -> list:
    """Three sympy expressions, or a ValueError naming the length."""
    x = [sympy().sympify(e) for e in v]
    if len(x) != 3:
        raise ValueError(f"{name} must have 3 components, got {len(x)}")
    return x


def _rows(entries) -> list:
    return [list(entries[0:3]), list(entries[3:6]), list(entries[6:9])]


# --- kernels: one formula each, for floats (PY), blocks of arrays (NP) and symbols (SP) ---


def _nonzero(n2, what: str, count: int = 4) -> None:
    """Refuse a zero norm, the one case with no inverse, unit or rotation (or direction)."""
    if type(n2) is float:
        bad = n2 == 0.0
    else:
        bad = not n2.all() if isinstance(n2, np.ndarray) else n2 == 0
    if bad and count == 3:
        raise ValueError(f"{what} has zero length; expected a nonzero 3-vector")
    if bad:
        raise ValueError(f"the zero quaternion has no {what}; expected a nonzero quaternion")


def _squares(*x):
    """x₁² + x₂² + …, summed left to right."""
    if len(x) == 4:  # written out for the common cases: the same operations, fewer steps
        a, b, c, d = x
        return a * a + b * b + c * c + d * d
    if len(x) == 3:
        a, b, c = x
        return a * a + b * b + c * c
    total = x[0] * x[0]
    for v in x[1:]:
        total = total + v * v
    return total


def _scaled(xp, x: tuple, zero: str | None = None) -> tuple:
    """``(f, f x₁, f x₂, …, |f x|²)`` for the components ``x = (x₁, x₂, …)``, with f = 1, or
    a power of two where |x|² would leave the floating-point range (never on symbols).

    With ``zero`` (what a zero x has not, or for a 3-vector what it is), a zero x is refused,
    and |x|² is divided by: it is checked to be at least 2⁻⁹⁰⁰, which proves it nonzero.
    Without, x may be 0, and an exact 0 needs no rescaling (``xp.squares_in_range``).
    """
    divided = zero is not None
    n2 = xp.squares_in_range(_squares, x, divided)
    if n2 is not None:
        return (1, *x, n2)
    f, *y = xp.rescale(_squares, x, divided)
    n2 = _squares(*y)
    if zero is not None:
        _nonzero(n2, zero, len(x))
    return (f, *y, n2)


def _norm(xp, a, b, c, d) -> tuple:
    f, a, b, c, d, n2 = _scaled(xp, (a, b, c, d))
    return (xp.sqrt(n2) / f,)


def _inverse(xp, a, b, c, d) -> tuple:
    """q* / |q|² (computed on f q: q⁻¹ = f (f q)* / |f q|²)."""
    f, a, b, c, d, n2 = _scaled(xp, (a, b, c, d), zero="inverse")
    s = f / n2
    return a * s, -b * s, -c * s, -d * s


def _normalized(xp, a, b, c, d) -> tuple:
    f, a, b, c, d, n2 = _scaled(xp, (a, b, c, d), zero="direction (cannot normalise it)")
    n = xp.sqrt(n2)
    return a / n, b / n, c / n, d / n


def _matrix_entries(xp, a, b, c, d) -> tuple:
    """The nine entries of R(q) / |q|², row by row."""
    f, a, b, c, d, n2 = _scaled(xp, (a, b, c, d), zero="rotation matrix")
    return _matrix_of(xp, a, b, c, d, n2)


def _matrix_of(xp, a, b, c, d, n2) -> tuple:
    """The entries of :func:`_matrix_entries` for ``n2 = |q|²``, in range (see _scaled)."""
    s = 2 / n2
    bs, cs, ds = b * s, c * s, d * s
    ab, ac, ad = a * bs, a * cs, a * ds
    bb, bc, bd = b * bs, b * cs, b * ds
    cc, cd, dd = c * cs, c * ds, d * ds
    return (1 - (cc + dd), bc - ad, bd + ac,
            bc + ad, 1 - (bb + dd), cd - ab,
            bd - ac, cd + ab, 1 - (bb + cc))  # fmt: skip


def _rotated(xp, a, b, c, d, x0, x1, x2) -> tuple:
    """q v q* / |q|² as v + a t + u × t with t = 2 u × v / |q|²: 22 multiplications, 1 division."""
    f, a, b, c, d, n2 = _scaled(xp, (a, b, c, d), zero="rotation")
    s = 2 / n2
    t0, t1, t2 = s * (c * x2 - d * x1), s * (d * x0 - b * x2), s * (b * x1 - c * x0)
    return (x0 + a * t0 + (c * t2 - d * t1),
            x1 + a * t1 + (d * t0 - b * t2),
            x2 + a * t2 + (b * t1 - c * t0))  # fmt: skip


def _axis_angle(xp, a, b, c, d, identity=None) -> tuple:
    """``(n₁, n₂, n₃, θ)`` with n = q⃗/|q⃗| and θ = 2 atan2(|q⃗|, a).

    Branch ``identity``: q⃗ = 0, where the axis is not defined and (1, 0, 0) is returned.
    """
    f, a, b, c, d, n2 = _scaled(xp, (a, b, c, d), zero="rotation")
    # the vector part is rescaled on its own (by g), so that a tiny q⃗ next to a keeps its
    # direction: s = g |q⃗|
    g, b, c, d, v2 = _scaled(xp, (b, c, d))
    s = xp.sqrt(v2)
    if identity is None:
        identity = s == 0
    safe = xp.where(identity, 1, s)
    n1 = xp.where(identity, 1, b / safe)
    n2_, n3 = xp.where(identity, 0, c / safe), xp.where(identity, 0, d / safe)
    return n1, n2_, n3, 2 * xp.atan2(s / g, a)


def _from_axis_angle(xp, w1, w2, w3, theta) -> tuple:
    """(cos θ/2, sin θ/2 · w/|w|)."""
    f, w1, w2, w3, n2 = _scaled(xp, (w1, w2, w3), zero="axis")
    cos, sin = xp.cos_sin(theta / 2)
    s = sin / xp.sqrt(n2)
    return cos, s * w1, s * w2, s * w3


def _shepperd(xp, r11, r12, r13, r21, r22, r23, r31, r32, r33, k=None) -> tuple:
    """Column ``k`` of 4 q qᵀ, normalised: ±q for R = R(q).

    ``k`` is the branch, the largest diagonal entry 4a², 4b², 4c² or 4d² (decided here
    for numbers; a proof names it).
    """
    t0, t1 = 1 + r11 + r22 + r33, 1 + r11 - r22 - r33
    t2, t3 = 1 - r11 + r22 - r33, 1 - r11 - r22 + r33
    ab, ac, ad = r32 - r23, r13 - r31, r21 - r12
    bc, bd, cd = r12 + r21, r13 + r31, r23 + r32
    if k is None:
        k = xp.argmax(t0, t1, t2, t3)
    a = xp.choose(k, (t0, ab, ac, ad))
    b = xp.choose(k, (ab, t1, bc, bd))
    c = xp.choose(k, (ac, bc, t2, cd))
    d = xp.choose(k, (ad, bd, cd, t3))
    n = xp.sqrt(a * a + b * b + c * c + d * d)
    return a / n, b / n, c / n, d / n


def _canonical(xp, a, b, c, d, flip=None) -> tuple:
    """The sign of q with a ≥ 0, ties broken on b, then c, then d (branch ``flip``: −q)."""
    if flip is None:
        flip = (a < 0) | (a == 0) & ((b < 0) | (b == 0) & ((c < 0) | (c == 0) & (d < 0)))
    sign = xp.where(flip, -1, 1)
    return sign * a, sign * b, sign * c, sign * d


def _slerp_angle(xp, a0, b0, c0, d0, a1, b1, c1, d1) -> tuple:
    """Ω = 2 atan2(|q₁ − q₀|, |q₁ + q₀|) of two unit quaternions, and |q₁ + q₀|."""
    da, db, dc, dd = a1 - a0, b1 - b0, c1 - c0, d1 - d0
    sa, sb, sc, sd = a1 + a0, b1 + b0, c1 + c0, d1 + d0
    plus = xp.sqrt(sa * sa + sb * sb + sc * sc + sd * sd)
    return 2 * xp.atan2(xp.sqrt(da * da + db * db + dc * dc + dd * dd), plus), plus


def _slerp_weights(xp, omega, t, small=None) -> tuple:
    """sin((1 − t)Ω)/sin Ω and sin(tΩ)/sin Ω; branch ``small`` (Ω < 1e-9): 1 − t and t."""
    if small is None:  # (numbers only: the proofs name the branch)
        # the blend is within 1e-18 of the sines while |t| Ω, not only Ω, is below 1e-9
        small = omega * xp.where(abs(t) > 1, abs(t), 1) < 1e-9
    s = xp.sin(xp.where(small, 1, omega))
    w0 = xp.where(small, 1 - t, xp.sin((1 - t) * omega) / s)
    w1 = xp.where(small, t, xp.sin(t * omega) / s)
    return w0, w1, small


def _slerp(xp, a0, b0, c0, d0, a1, b1, c1, d1, t, flip=None, small=None, longway=False,
           omega=None):  # fmt: skip
    """The slerp of q₀, q₁ (normalised) at t; branch ``flip``: q₁ → −q₁ (the short way).

    ``omega``, the angle between them, is computed here unless a proof names it.
    """
    a0, b0, c0, d0 = _normalized(xp, a0, b0, c0, d0)
    a1, b1, c1, d1 = _normalized(xp, a1, b1, c1, d1)
    if flip is None:
        flip = False if longway else a0 * a1 + b0 * b1 + c0 * c1 + d0 * d1 < 0
    a1, b1, c1, d1 = _canonical(xp, a1, b1, c1, d1, flip)
    angle, plus = _slerp_angle(xp, a0, b0, c0, d0, a1, b1, c1, d1)
    omega = angle if omega is None else omega
    if longway and xp.any(plus <= 1e-12):
        raise ValueError("slerp between q and -q with shortest=False: the path is not defined")
    w0, w1, small = _slerp_weights(xp, omega, t, small)
    a, b, c, d = w0 * a0 + w1 * a1, w0 * b0 + w1 * b1, w0 * c0 + w1 * c1, w0 * d0 + w1 * d1
    # the linear blend of two nearly equal unit quaternions is renormalised
    n = xp.where(small, xp.sqrt(a * a + b * b + c * c + d * d), 1)
    return a / n, b / n, c / n, d / n


def _slerp_long(xp, *args):
    return _slerp(xp, *args, longway=True)


# the compiled loops over the kernels (rotations._compiled, the optional extra): set by the
# package once every module is loaded, when ROTATIONS_COMPILED=1
_fast = None
