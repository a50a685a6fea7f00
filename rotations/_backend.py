"""Private helpers: numeric vs symbolic dispatch, validation, assembly of matrices."""

from __future__ import annotations

import math
import os
import threading
from typing import Any

import numpy as np

try:  # numpy >= 2: the floating-point error state is a context variable
    from numpy._core._ufunc_config import _extobj_contextvar, _make_extobj
except ImportError:  # pragma: no cover - numpy 1.26
    _extobj_contextvar = _make_extobj = None


def is_symbolic(*values: Any) -> bool:
    """True when any value (or any item of a list/tuple) is a sympy object.

    sympy is imported only when it is needed, so numeric users never pay for it.
    """
    for v in values:
        t = type(v)
        if t is np.ndarray or t is float or t is int:  # the common cases, in one step
            continue
        if isinstance(v, (list, tuple)):
            if is_symbolic(*v):
                return True
        elif type(v).__module__.startswith("sympy"):
            return True
    return False


def sympy():
    import sympy as sp

    return sp


def as_finite(x: Any, name: str) -> np.ndarray:
    """``x`` as a float array; NaN, inf, complex numbers and strings are errors."""
    arr = _as_real(x, name)
    if not np.isfinite(arr).all():  # the method: np.all's dispatch costs as much again
        raise ValueError(f"{name} contains NaN or inf; expected finite real numbers")
    return arr


def _as_real(x: Any, name: str) -> np.ndarray:
    try:
        arr = np.asarray(x)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} must be real numbers in a regular array, got {x!r:.80}") from exc
    if arr.dtype.kind not in "biuf":
        if arr.dtype.kind == "c":
            raise ValueError(f"{name} must be real numbers, got complex values")
        if arr.dtype.kind == "O" and not all(map(fits_float, arr.flat)):
            raise ValueError(f"{name} has an integer beyond the float range (about 1.8e308)")
        if is_symbolic(x) or arr.dtype.kind == "O" and any(map(is_symbolic, arr.flat)):
            raise ValueError(
                f"{name} mixes sympy expressions with numbers or arrays; symbolic input is "
                "taken as single sympy expressions, not as arrays"
            )
        if arr.dtype.kind == "O" and arr.size:  # numpy keeps a Fraction or a Decimal as is
            others = [v for v in arr.flat if not isinstance(v, _NUMBERS)]
            if not others:  # ints and floats in an object array: numbers all the same
                return arr.astype(float)
            raise ValueError(f"{name} must be floats or integers, got a "
                             f"{type(others[0]).__name__} in {x!r:.80}")  # fmt: skip
        raise ValueError(f"{name} must be real numbers, got {x!r:.80}")
    return arr.astype(float, copy=False)


def fits_float(v: Any) -> bool:
    """False for a Python int beyond the float range, else True."""
    if type(v) is not int:
        return True
    try:
        float(v)
    except OverflowError:
        return False
    return True


_REAL_TYPES = (float, int, np.float64, np.float32, np.int64, np.int32)
_NUMBERS = (int, float, np.integer, np.floating, np.bool_)  # bool is an int
_F64 = np.dtype(float)


def finite_floats(x: Any, n: int):
    """The ``n`` numbers of a flat list, tuple or 1-d array as Python floats, if that is what
    ``x`` is and they are finite reals; else None (and the caller takes the general path,
    which names the problem). The fast way in for a single rotation."""
    if type(x) is np.ndarray:
        if x.dtype is _F64 and x.shape == (n,):  # the common case, in the fewest steps
            values = x.tolist()  # a finite sum has finite terms; else each is looked at
            finite = math.isfinite(sum(values)) or all(map(math.isfinite, values))
            return values if finite else None
        if x.shape != (n,) or x.dtype.kind not in "iuf":
            return None
        values = x.tolist()
        if x.dtype.kind == "f" and x.dtype.itemsize <= 8:  # tolist gave Python floats
            return values if all(map(math.isfinite, values)) else None
    elif type(x) in (list, tuple) and len(x) == n:
        if not all(type(v) in _REAL_TYPES for v in x):
            return None
        values = x
    else:
        return None
    try:
        values = [float(v) for v in values]
    except OverflowError:  # an integer beyond the float range: the general path names it
        return None
    return values if all(map(math.isfinite, values)) else None


def finite_float(x: Any):
    """``x`` as a Python float if it is one finite real number (not a bool); else None."""
    if type(x) in _REAL_TYPES or type(x) is np.ndarray and x.shape == () and x.dtype.kind in "iuf":
        try:
            x = float(x)
        except OverflowError:  # an integer beyond the float range: the general path names it
            return None
        return x if math.isfinite(x) else None
    return None


def trailing_shape(arr: np.ndarray, shape: tuple[int, ...], name: str) -> None:
    """Require ``arr.shape`` to end in ``shape``."""
    n = len(shape)
    if arr.ndim < n or arr.shape[arr.ndim - n :] != shape:
        want = "(..., " + ", ".join(map(str, shape)) + ")"
        raise ValueError(f"{name} must have shape {want}, got shape {arr.shape}")


def cos_sin(theta: Any, symbolic: bool):
    """``(cos θ, sin θ)``: of one sympy expression, or of a float array checked to be finite."""
    if symbolic:
        if isinstance(theta, (list, tuple, np.ndarray)):
            raise ValueError(
                "symbolic angles are taken one at a time: pass a single sympy expression, "
                f"got {type(theta).__name__}"
            )
        t = sympy().sympify(theta)
        return SP.cos(t), SP.sin(t)
    t = as_finite(theta, "angle")
    return np.cos(t), np.sin(t)


def assemble(rows: list[list[Any]], symbolic: bool):
    """A matrix from nested rows: ``sympy.Matrix`` or a float array ``(..., m, n)``.

    Numeric entries broadcast against each other, so constant entries (0, 1) can be
    plain numbers next to arrays.
    """
    if symbolic:
        return sympy().Matrix(rows)
    m, n = len(rows), len(rows[0])
    shape = np.broadcast_shapes(*(np.shape(e) for row in rows for e in row))
    out = np.empty(shape + (m, n))
    for i, row in enumerate(rows):
        for j, e in enumerate(row):
            out[..., i, j] = e
    return out


# --- evaluation of formulas on floats, blockwise on arrays, and on symbols ----------------
#
# A kernel is a module-level function whose first parameter is a namespace ``xp`` and whose
# other parameters are components (floats, arrays or sympy expressions). It returns a tuple of
# entries, written once with arithmetic operators and the functions of ``xp``, and with exact
# constants (``2 / n2``, never ``2.0 / n2``). On single inputs it runs on Python floats
# (:class:`PY`), on batches block by block on arrays (:class:`NP`, so that its temporaries
# stay in the processor's cache), and on sympy symbols (:class:`SP`): the proofs of
# :mod:`rotations.proofs` run the very kernels that compute the numbers. A kernel that
# branches takes the branch as an optional keyword; the numeric namespaces decide it, and a
# proof names it, so that each branch is proved under its own condition.

# Items per block, so that a block's arrays and temporaries are short (for the light kernels
# they fit in the L2 cache; chosen by timing, 4096 to 65536 tried): BLOCK when threads share a
# batch (each numpy call then runs long enough without the GIL for two threads to overlap;
# with shorter blocks they take turns at the GIL instead), the shorter SINGLE_BLOCK when one
# thread computes it.
BLOCK = 32768
SINGLE_BLOCK = 16384

# The default tolerance of every check that a matrix is a rotation (rotations.matrices.ATOL).
ATOL = 1e-6

# |q|² (or |w|²) outside [2⁻⁹⁰⁰, 2¹⁰⁰⁰] has lost digits to underflow or is near overflow: the
# components are then divided by a power of two first, which is exact.
_TINY = 2.0**-900  # the least |q|² divided by without rescaling
_NORMAL = 2.0**-1022  # the least normal float
_MIN = np.minimum.reduce  # x.min() without its Python wrapper


def _threads() -> int:
    """Worker threads for large batches: ROTATIONS_THREADS, else the cores (at most 4)."""
    env = os.environ.get("ROTATIONS_THREADS", "").strip()
    if env:
        try:
            value = int(env)
        except ValueError:
            raise ValueError(f"ROTATIONS_THREADS must be a positive integer, got {env!r}") from None
        if value < 1:
            raise ValueError(f"ROTATIONS_THREADS must be a positive integer, got {env!r}")
        return value
    return max(1, min(4, os.cpu_count() or 1))


THREADS = _threads()


def _compiled() -> bool:
    """Whether ROTATIONS_COMPILED asks for the compiled loops (rotations._compiled)."""
    env = os.environ.get("ROTATIONS_COMPILED", "").strip()
    if env not in ("", "0", "1"):
        raise ValueError(f"ROTATIONS_COMPILED must be 0 or 1, got {env!r}")
    return env == "1"


COMPILED = _compiled()
_POOL: list = []
_POOL_LOCK = threading.Lock()


def _pool():
    with _POOL_LOCK:  # two threads making their first large call get one pool
        if not _POOL:
            from concurrent.futures import ThreadPoolExecutor

            _POOL.append(ThreadPoolExecutor(THREADS, thread_name_prefix="rotations"))
        return _POOL[0]


def _forget_pool() -> None:
    """In a forked child the parent's worker threads do not exist: start a new pool."""
    global _POOL_LOCK
    _POOL_LOCK = threading.Lock()
    _POOL.clear()


if hasattr(os, "register_at_fork"):
    os.register_at_fork(after_in_child=_forget_pool)


def _power_of_two_scale(m):
    """The power of two 2⁻ᵉ with m·2⁻ᵉ in [1/2, 1) (1 where m is 0), at most 2¹⁰⁰⁰ so that it
    is itself a float (a subnormal m then lands near 2⁻⁷⁴, far from underflow)."""
    _, e = np.frexp(m)
    return np.ldexp(1.0, np.minimum(1000, -e))


class PY:
    """Scalar namespace: Python floats and ``math``."""

    sqrt, cos, sin, atan2, pi = math.sqrt, math.cos, math.sin, math.atan2, math.pi

    @staticmethod
    def cos_sin(x):
        return math.cos(x), math.sin(x)

    @staticmethod
    def where(cond, x, y):
        return x if cond else y

    any = staticmethod(bool)

    @staticmethod
    def argmax(*values):
        return values.index(max(values))  # the first of the largest, as max with a key

    @staticmethod
    def maxabs(*values):
        # Python's max drops a NaN that is not first: a NaN entry must give a NaN defect (a
        # sum that is a number has none)
        total = sum(values)
        if total != total and any(map(math.isnan, values)):
            return math.nan
        return max(map(abs, values))

    @staticmethod
    def choose(k, options):
        return options[k]

    @staticmethod
    def wrap(x):
        """The angle in (-π, π], as :meth:`NP.wrap` computes it (π − (π − x) mod 2π would
        keep only the digits of x that π has: 1e-10 became 1.00000008e-10)."""
        if not math.isfinite(x):
            return math.nan
        turn = 2.0 * math.pi
        # the nearest integer, ties to even, with the sign of x (rint(-0.3) is -0.0)
        k = math.copysign(round(x * (1.0 / turn)), x)
        y = x - turn * k
        if y <= -math.pi:
            y += turn
        return y - turn if y > math.pi else y

    @staticmethod
    def squares_in_range(squares, x, divided: bool):
        """``squares(*x)`` where it needs no rescaling, else None: as :meth:`NP.rescale` keeps
        an entry of a batch (so that a single quaternion gives the batch's bits)."""
        n2 = squares(*x)
        if (_TINY if divided else _NORMAL) <= n2 < math.inf:
            return n2
        if not divided and n2 == 0.0 and not any(x):  # x = 0, allowed: nothing to rescale
            return n2
        return None

    @staticmethod
    def rescale(squares, values, divided: bool):
        """``(f, f v₁, f v₂, …)`` with f the power of two that brings max |vᵢ| into [1/2, 1)."""
        m = max(map(abs, values))
        f = math.ldexp(1.0, min(1000, -math.frexp(m)[1])) if m else 1.0
        return (f, *(v * f for v in values))


class _Choice:
    """Which of several arrays is the largest, element by element, as 0/1 weights (one 1 per
    element: the first of equal largest values, as ``np.argmax``). A short block keeps the
    index instead (``np.choose`` is then one call where the weights take several)."""

    __slots__ = ("index", "weights")

    def __init__(self, values):
        self.index = self.weights = None
        if np.size(values[0]) <= 64:
            self.index = np.argmax(np.stack(np.broadcast_arrays(*values)), axis=0)
            return
        largest = values[0]
        for v in values[1:]:
            largest = np.maximum(largest, v)
        taken = values[0] == largest
        weights = [taken.astype(float)]
        for v in values[1:-1]:
            mine = (v == largest) & ~taken
            taken = taken | mine
            weights.append(mine.astype(float))
        weights.append((~taken).astype(float))
        self.weights = weights


def _cos_sin_of_tan(t):
    """(cos x, sin x) from t = tan(x/2) (:meth:`NP.cos_sin`; compiled too)."""
    t2 = t * t
    r = 1.0 / (1.0 + t2)
    return 1.0 - (t2 + t2) * r, (t + t) * r


class NP:
    """Array namespace: numpy.

    Where numpy's own loop is slow on this kind of block, the namespace computes the same
    function in fewer or faster passes: the cosine and sine of one angle from one vectorised
    tangent, the choice among arrays by 0/1 weights instead of ``np.choose``, the angle wrap
    without ``%``. The tests check each against numpy's function at the inputs where it
    could lose digits. A component that is the same for the whole batch may come as a
    scalar (``np.float64``): every function here broadcasts.
    """

    sqrt, cos, sin, atan2, pi = np.sqrt, np.cos, np.sin, np.arctan2, np.pi

    any = staticmethod(np.any)

    @staticmethod
    def where(cond, x, y):
        """``np.where``; between two integers (a sign, say) as y + (x − y)·cond in floats, exact
        and without ``np.where``'s slow loop on a mask that changes from element to element."""
        if type(x) is int and type(y) is int and isinstance(cond, np.ndarray):
            out = np.multiply(cond, float(x - y))
            out += y
            return out
        return np.where(cond, x, y)

    @staticmethod
    def cos_sin(x):
        """(cos x, sin x) from t = tan(x/2): cos x = 1 − 2t²/(1 + t²), sin x = 2t/(1 + t²).

        One vectorised tangent instead of numpy's scalar sine and cosine loops. The sine is
        within 3 ulp of sin x, the cosine within 2⁻⁵¹ ≈ 4.4e-16 of cos x (absolutely: near a zero of
        the cosine its relative error grows, as that of any cosine of a rounded angle would);
        both are exact for 2⁻¹⁰²¹ ≤ |x| < 1e-8 and for 0; below, x/2 rounds an odd multiple
        of 2⁻¹⁰⁷⁴, and the sine loses that bit (5e-324 gives 0). |t| stays below about 1e19
        for every float, so t² does not overflow.
        """
        return _cos_sin_of_tan(np.tan(x * 0.5))

    @staticmethod
    def argmax(*values):
        return _Choice(values)

    @staticmethod
    def maxabs(*values):
        out = np.abs(values[0])
        for v in values[1:]:
            out = np.maximum(out, np.abs(v))
        return out

    @staticmethod
    def choose(k, options):
        """``options[k]`` element by element: a weighted sum with one weight 1, the others 0
        (exact: x·1 = x, and the other terms are zeros)."""
        if not isinstance(k, _Choice):
            return np.choose(k, options)
        if k.weights is None:
            return np.choose(k.index, options)
        w = k.weights
        total = options[0] * w[0]
        for x, wx in zip(options[1:], w[1:], strict=True):
            total += x * wx
        return total

    @staticmethod
    def wrap(x):
        """The angles in (-π, π]: x − 2πk with k the integer nearest to x/(2π), then the
        ends moved in (a value at −π, or rounded past π, by one turn)."""
        turn = 2.0 * np.pi
        y = x - turn * np.rint(x * (1.0 / turn))
        y = np.where(y <= -np.pi, y + turn, y)
        return np.where(y > np.pi, y - turn, y)

    @staticmethod
    def squares_in_range(squares, x, divided: bool):
        """``squares(*x)`` where it needs no rescaling, else None.

        An overflow is seen by the processor's flag, which numpy reads after every operation
        (no pass over the block). Where |x|² is ``divided`` by, it must also be at least
        2⁻⁹⁰⁰ (one reduction, which proves it nonzero too): 1/|x|² and 2/|x|² are then at
        most 2⁹⁰¹, and lose at most 2 ulp as subnormals for |x|² > 2¹⁰²² (|x| > 6.7e153);
        a square that underflowed next to it weighs less than 2⁻¹²². Where only its square
        root is taken (a length, and x may be 0), no square or sum may underflow either: an
        underflow sets the flag where it rounds, so |x|² is then normal, or exact (an exact
        0 of x = 0, or an exact subnormal such as (2⁻⁵²⁰)²), and so is its square root.
        """
        # a kernel run with overflow raising (to_matrix, rotate) needs no switch of state
        now = _extobj_contextvar.get() if _extobj_contextvar is not None else None
        try:
            if now in (_OVER_RAISES if divided else _BOTH_RAISE):
                n2 = squares(*x)
            else:
                n2 = run_kernel(squares, x, False, "raise", "ignore" if divided else "raise")
        except FloatingPointError as error:
            if not is_overflow(error, underflow=True):
                raise
            return None
        if not divided:
            return n2
        if n2.size <= 32:  # Python floats: cheaper than a numpy call on a short block
            lo = n2.tolist()
            lo = lo if type(lo) is float else min(lo)
        else:
            lo = _MIN(n2)
        return n2 if lo >= _TINY else None

    @staticmethod
    def rescale(squares, values, divided: bool):
        """``(f, f v₁, f v₂, …)``, f a power of two for each entry: 1 where its |v|²
        (``squares(*values)``, overflowing to inf) passes on its own, as one
        :meth:`PY.squares_in_range` passes (finite, and at least 2⁻⁹⁰⁰ where ``divided``
        by, or normal), else the one that brings max |vᵢ| into [1/2, 1). An entry's result
        does not depend on the others of its block (a square that underflowed next to a
        normal one, 5e-324 next to 1, is kept as it is)."""
        with kernel_errors():
            n2 = squares(*values)
        keep = (n2 >= (_TINY if divided else _NORMAL)) & (n2 < math.inf)
        f = np.where(keep, 1.0, _power_of_two_scale(NP.maxabs(*values)))
        return (f, *(v * f for v in values))


class _Symbolic:
    """Symbolic namespace: sympy, exact. Branches must be named by the caller.

    Exact arithmetic neither overflows nor underflows, so :meth:`squares_in_range` asks for
    no rescaling (but of an exact 0, which changes nothing), and :meth:`wrap` keeps an angle
    as it is (the numeric namespaces only add a multiple of 2π, which changes no sine or
    cosine).
    """

    @staticmethod
    def sqrt(x):
        return sympy().sqrt(x)

    @staticmethod
    def cos(x):
        return sympy().cos(x)

    @staticmethod
    def sin(x):
        return sympy().sin(x)

    @staticmethod
    def atan2(y, x):
        return sympy().atan2(y, x)

    @staticmethod
    def cos_sin(x):
        return sympy().cos(x), sympy().sin(x)

    @staticmethod
    def where(cond, x, y):
        if cond is True or cond is False:
            return x if cond else y
        return sympy().Piecewise((x, cond), (y, True))

    @staticmethod
    def any(x) -> bool:
        if x is True or x is False:
            return x
        return bool(sympy().sympify(x) == sympy().true)

    @staticmethod
    def argmax(*values):
        raise ValueError(
            "the branch of this formula depends on which value is largest, which symbols do "
            "not decide; rotations.proofs proves each branch separately"
        )

    @staticmethod
    def maxabs(*values):
        sp = sympy()
        return sp.Max(*(sp.Abs(v) for v in values))

    @staticmethod
    def choose(k, options):
        return options[k]

    @staticmethod
    def wrap(x):
        return x

    @staticmethod
    def squares_in_range(squares, x, divided: bool):
        n2 = squares(*x)
        return None if n2 == 0 else n2  # a zero: "rescaled" by 1, then refused or kept

    @staticmethod
    def rescale(squares, values, divided: bool):
        return (1, *values)

    @property
    def pi(self):
        return sympy().pi


SP = _Symbolic()


def namespace(*values):
    """SP if any value is symbolic, else PY (callers use NP for batches)."""
    return SP if is_symbolic(*values) else PY


_STATES: dict = {}  # (invalid, over, under) -> the floating-point error state of the kernels
_OVER_RAISES: set = set()  # those of them in which an overflow raises
_BOTH_RAISE: set = set()  # and an underflow too


def _kernel_state(invalid: bool = False, over: str = "ignore", under: str = "ignore"):
    """The floating-point error state the kernels run in, whatever the caller's.

    Overflow is ignored (the kernels rescale, the callers refuse) or, with ``over="raise"``,
    raises FloatingPointError; so does underflow with ``under="raise"``, else it is ignored;
    division by zero and invalid operations are warned of (invalid ones ignored with
    ``invalid``). A worker thread starts from numpy's default state, not the caller's: a
    fixed state keeps a batch shared among threads and one that is not alike.
    """
    key = (invalid, over, under)
    extobj = _STATES.get(key)
    if extobj is None:
        extobj = _STATES[key] = _make_extobj(
            divide="warn", over=over, under=under, invalid="ignore" if invalid else "warn",
            call=None, bufsize=8192,
        )  # fmt: skip
        if over == "raise":
            _OVER_RAISES.add(extobj)
            if under == "raise":
                _BOTH_RAISE.add(extobj)
    return extobj


class kernel_errors:  # noqa: N801 - used like np.errstate
    """The kernels' error state (:func:`_kernel_state`) inside a ``with`` block, at a fraction
    of the cost of ``np.errstate``."""

    __slots__ = ("state", "token")

    def __init__(self, invalid: bool = False, over: str = "ignore", under: str = "ignore"):
        self.state = (invalid, over, under)

    def __enter__(self):
        if _extobj_contextvar is None:  # pragma: no cover - numpy 1.26
            invalid, over, under = self.state
            self.token = np.errstate(divide="warn", over=over, under=under,
                                     invalid="ignore" if invalid else "warn")  # fmt: skip
            self.token.__enter__()
        else:
            self.token = _extobj_contextvar.set(_kernel_state(*self.state))

    def __exit__(self, *exc):
        if _extobj_contextvar is None:  # pragma: no cover
            self.token.__exit__(*exc)
        else:
            _extobj_contextvar.reset(self.token)


def run_kernel(kernel, inputs, invalid: bool = False, over: str = "ignore", under="ignore"):
    """``kernel(*inputs)`` in the kernels' error state (the fast form of
    :class:`kernel_errors`). With ``over="raise"`` an overflow is seen for free: numpy reads
    the processor's flag after every operation, and raises FloatingPointError."""
    if _extobj_contextvar is None:  # pragma: no cover - numpy 1.26
        with kernel_errors(invalid, over, under):
            return kernel(*inputs)
    token = _extobj_contextvar.set(_kernel_state(invalid, over, under))
    try:
        return kernel(*inputs)
    finally:
        _extobj_contextvar.reset(token)


def is_overflow(error: FloatingPointError, underflow: bool = False) -> bool:
    """Whether numpy raised ``error`` for an overflow (``over="raise"``), or with
    ``underflow`` for an underflow too, and not for another error a state raises on."""
    message = str(error)
    return message.startswith("overflow") or underflow and message.startswith("underflow")


def blocked(kernel, inputs: list, count: int, soa: bool, shape: tuple, trailing=None,
            block: int | None = None, invalid: bool = False, over: str = "ignore",
            under: str = "ignore"):  # fmt: skip
    """Run ``kernel`` over flat, equally long input arrays (or scalars), block by block.

    Returns an array ``(count, *shape)`` (structure of arrays) if ``soa``, else
    ``(*shape, *trailing)`` with the ``count`` entries laid out along the last axes. Large
    batches are shared among :data:`THREADS` worker threads: numpy releases the GIL inside
    its loops, so the blocks of different threads run at the same time. A batch of one
    block runs in the calling thread, with no buffer. An overflow gives inf without a warning
    (the kernels rescale, the callers refuse), and so does inf − inf with ``invalid``; with
    ``over="raise"`` an overflow raises FloatingPointError instead (an underflow too, with
    ``under="raise"``).
    """
    n = math.prod(shape)
    if block is None:
        workers = min(THREADS, n // (2 * BLOCK))
        block = BLOCK if workers > 1 else SINGLE_BLOCK
    else:
        workers = min(THREADS, n // (2 * block))
    if 0 < n <= block:  # an overflowing |q|² is rescaled by the kernel
        values = run_kernel(kernel, inputs, invalid, over, under)
        if soa:
            out = np.empty((count, n))
            for j, v in enumerate(values):
                out[j] = v
            return out.reshape((count, *shape))
        if n <= 2048 and count >= 9:  # matrices: contiguous rows, one transposing copy
            rows = np.empty((count, n))
            for j, v in enumerate(values):
                rows[j] = v
            out = rows.T.copy()
        else:
            out = np.empty((n, count))
            for j, v in enumerate(values):
                out[:, j] = v
        return out.reshape((*shape, *(trailing or (count,))))
    out = np.empty((count, n)) if soa else np.empty((n, count))

    def run(first: int, step: int) -> None:
        run_kernel(blocks, (first, step), invalid, over, under)

    sliced = [isinstance(x, np.ndarray) for x in inputs]  # scalars go in whole

    def blocks(first: int, step: int) -> None:
        buffer = None if soa else np.empty((count, block))
        for start in range(first * block, n, step * block):
            stop = min(n, start + block)
            part_in = [x[start:stop] if s else x for x, s in zip(inputs, sliced, strict=True)]
            values = kernel(*part_in)
            if soa:
                for j, v in enumerate(values):
                    out[j, start:stop] = v
            else:  # contiguous copies into a buffer, then one transposing copy
                part = buffer[:, : stop - start]
                for j, v in enumerate(values):
                    part[j] = v
                out[start:stop] = part.T

    if workers > 1:
        for job in [_pool().submit(run, k, workers) for k in range(workers)]:
            job.result()
    else:
        run(0, 1)
    if soa:
        return out.reshape((count, *shape))
    return out.reshape((*shape, *(trailing or (count,))))


def flat(x, shape) -> np.ndarray:
    """``x`` broadcast to ``shape`` and flattened (a view when it can be)."""
    if isinstance(x, np.ndarray) and x.shape == shape:
        return x.reshape(-1)
    return np.broadcast_to(x, shape).reshape(-1)


def flat_or_scalar(x, shape):
    """``x`` flattened over ``shape``, or as one ``np.float64`` if it is a single number: a
    kernel then computes what depends on it once per block instead of once per element."""
    if np.ndim(x) == 0:
        return np.float64(x)
    return flat(x, shape)


def evaluate(kernel, comps, shape, count, *, soa=True, trailing=None, symbolic=False,
             over="ignore"):  # fmt: skip
    """Run ``kernel`` on sympy (``symbolic``), on floats (shape ``()``) or blockwise on arrays
    (``over="raise"`` for a kernel that cannot overflow once |q|² is in range).

    Returns the kernel's tuple of entries for symbols and floats, and for arrays what
    :func:`blocked` returns.
    """
    if symbolic:
        return kernel(SP, *comps)
    if shape == ():
        return kernel(PY, *(float(c) for c in comps))
    ins = [flat_or_scalar(c, shape) for c in comps]
    return blocked(lambda *x: kernel(NP, *x), ins, count, soa, shape, trailing, over=over)
