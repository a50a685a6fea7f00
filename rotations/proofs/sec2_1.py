"""Section 2.1 of the notes: quaternion operations and the three forms of the product."""

import sympy as sp

from ..quaternion import Quaternion
from ._core import identity, quat, unit_relation

S = "2.1"

# The placeholder rules, and nothing else: II = JJ = KK = -1, IJ = K, JK = I, KI = J, ...
_UNITS = ("1", "I", "J", "K")
_RULES = {
    ("I", "I"): (-1, "1"), ("J", "J"): (-1, "1"), ("K", "K"): (-1, "1"),
    ("I", "J"): (1, "K"), ("J", "K"): (1, "I"), ("K", "I"): (1, "J"),
    ("J", "I"): (-1, "K"), ("K", "J"): (-1, "I"), ("I", "K"): (-1, "J"),
}  # fmt: skip


def placeholder_product(x: tuple, y: tuple) -> tuple:
    """Expand ``(a1 + b1 I + c1 J + d1 K)(a2 + b2 I + …)`` term by term with the rules."""
    out = dict.fromkeys(_UNITS, sp.Integer(0))
    for u, cu in zip(_UNITS, x, strict=True):
        for v, cv in zip(_UNITS, y, strict=True):
            sign, w = (1, v) if u == "1" else (1, u) if v == "1" else _RULES[(u, v)]
            out[w] += sign * cu * cv
    return tuple(out[u] for u in _UNITS)


def vector_product(q: Quaternion, p: Quaternion) -> tuple:
    r"""The vector form :math:`(qp - \vec q\cdot\vec p,\ q\vec p + p\vec q + \vec q\times\vec p)`.

    Built with sympy's own dot and cross products, independently of the library.
    """
    qv, pv = sp.Matrix([q.b, q.c, q.d]), sp.Matrix([p.b, p.c, p.d])
    vec = q.a * pv + p.a * qv + qv.cross(pv)
    return (q.a * p.a - qv.dot(pv), *vec)


def column(q: Quaternion) -> sp.Matrix:
    return sp.Matrix(q.components())


q, p, r = quat("1"), quat("2"), quat("3")


@identity(
    "2.1-product-from-placeholders",
    S,
    r"(a_1 + b_1 I + c_1 J + d_1 K)(a_2 + b_2 I + c_2 J + d_2 K) = q p",
    "expand",
    covers=("Quaternion.__mul__",),
)
def _():
    return (Quaternion(*placeholder_product(q.components(), p.components())) - q * p,)


@identity(
    "2.1-vector-form",
    S,
    r"\mathring q \mathring p = (q p - \vec q \cdot \vec p,\ "
    r"q \vec p + p \vec q + \vec q \times \vec p)",
    "expand",
    covers=("Quaternion.__mul__",),
)
def _():
    return (Quaternion(*vector_product(q, p)) - q * p,)


@identity(
    "2.1-vector-form-imaginary",
    S,
    r"(0, \vec q)(0, \vec p) = (-\vec q \cdot \vec p,\ \vec q \times \vec p)",
    "expand",
)
def _():
    qi, pi = Quaternion(0, q.b, q.c, q.d), Quaternion(0, p.b, p.c, p.d)
    qv, pv = sp.Matrix([q.b, q.c, q.d]), sp.Matrix([p.b, p.c, p.d])
    return (qi * pi - Quaternion(-qv.dot(pv), *qv.cross(pv)),)


@identity("2.1-left-matrix", S, r"q p = Q(q)\, p", "expand", covers=("Quaternion.left_matrix",))
def _():
    return column(q * p) - q.left_matrix() * column(p)


@identity(
    "2.1-right-matrix", S, r"p q = \bar Q(q)\, p", "expand", covers=("Quaternion.right_matrix",)
)
def _():
    return column(p * q) - q.right_matrix() * column(p)


@identity(
    "2.1-right-matrix-swap",
    S,
    r"q p = \bar Q(p)\, q",
    "expand",
    covers=("Quaternion.right_matrix",),
)
def _():
    return column(q * p) - p.right_matrix() * column(q)


@identity(
    "2.1-not-commutative",
    S,
    r"IJ = K \ne -K = JI",
    "exact",
)
def _():
    one = sp.Integer(1)
    zero = sp.Integer(0)
    I, J, K = Quaternion(0, one, 0, 0), Quaternion(zero, 0, one, 0), Quaternion(zero, 0, 0, one)
    return [I * J == K, J * I == -K, I * J != J * I]


@identity(
    "2.1-hamilton-rules",
    S,
    r"I^2 = J^2 = K^2 = IJK = -1",
    "exact",
)
def _():
    one, zero = sp.Integer(1), sp.Integer(0)
    I, J, K = Quaternion(zero, one, 0, 0), Quaternion(zero, 0, one, 0), Quaternion(zero, 0, 0, one)
    minus_one = Quaternion(-one, 0, 0, 0)
    return [minus_one == I * I, minus_one == J * J, minus_one == K * K, minus_one == I * J * K]


@identity(
    "2.1-scalars-are-reals",
    S,
    r"s\,q = (s, 0, 0, 0)\, q = q\, (s, 0, 0, 0)",
    "expand",
    covers=("Quaternion.__rmul__", "Quaternion.__mul__"),
)
def _():
    s = sp.Symbol("s")
    real = Quaternion(s, 0, 0, 0)
    return (s * q - real * q, s * q - q * real)


@identity(
    "2.1-norm",
    S,
    r"|q|^2 = q \cdot q = a^2 + b^2 + c^2 + d^2",
    "expand",
    covers=("Quaternion.dot", "Quaternion.norm_squared", "Quaternion.norm"),
)
def _():
    a, b, c, d = q.components()
    return [q.norm_squared() - q.dot(q), q.norm() ** 2 - (a**2 + b**2 + c**2 + d**2)]


@identity("2.1-inverse", S, r"q q^{-1} = q^{-1} q = 1", "cancel", covers=("Quaternion.inverse",))
def _():
    one = Quaternion(sp.Integer(1), 0, 0, 0)
    return (q * q.inverse() - one, q.inverse() * q - one)


@identity(
    "2.1-conjugation-unit",
    S,
    r"|q| = 1 \Rightarrow q r q^* = q r q^{-1}",
    "groebner",
    relations=(unit_relation(q),),
)
def _():
    return (q * r * q.conj() - q * r * q.inverse(),)


@identity(
    "2.1-algebra",
    S,
    r"q(p + r) = qp + qr,\ (p + r)q = pq + rq,\ (s q) p = s (q p) = q (s p)",
    "expand",
    covers=("Quaternion.__add__", "Quaternion.__mul__", "Quaternion.__rmul__"),
)
def _():
    s = sp.Symbol("s")
    return (q * (p + r) - (q * p + q * r), (p + r) * q - (p * q + r * q),
            (s * q) * p - s * (q * p), q * (s * p) - s * (q * p))  # fmt: skip


@identity(
    "2.1-scalar-division",
    S,
    r"(q / s)\, s = q \ (s \neq 0),\ \texttt{Quaternion.identity()} = (1, 0, 0, 0)",
    "cancel",
    covers=("Quaternion.__truediv__", "Quaternion.identity"),
)
def _():
    s = sp.Symbol("s")
    one = Quaternion.identity()
    # the identity is stored as floats (1.0, 0.0, 0.0, 0.0): compared exactly, as numbers
    exact = [sp.Rational(x) - y for x, y in zip(one.components(), (1, 0, 0, 0), strict=True)]
    return [((q / s) * s - q).components(), exact]
