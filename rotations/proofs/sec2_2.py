"""Section 2.2 of the notes: the nine properties, the conjugation matrix, R(q)."""

import sympy as sp

from ..quaternion import Quaternion
from ._core import identity, quat, rows_and_columns, unit_relation
from .sec2_1 import column

S = "2.2"
q, p, r, s = quat("1"), quat("2"), quat("3"), quat("4")
ONE = Quaternion(sp.Integer(1), 0, 0, 0)


def block(x: Quaternion) -> sp.Matrix:
    """R(x): the lower-right 3×3 block of the conjugation matrix (not normalised)."""
    return x.conjugation_matrix()[1:, 1:]


def r_entries(x: Quaternion) -> dict:
    """The entries r_ij (1-based) of R(x), as the notes name them."""
    R = block(x)
    return {(i + 1, j + 1): R[i, j] for i in range(3) for j in range(3)}


@identity("2.2-p1-norm", S, r"q q^* = q^* q = |q|^2", "expand", covers=("Quaternion.conj",))
def _():
    n2 = Quaternion(q.norm_squared(), 0, 0, 0)
    return (q * q.conj() - n2, q.conj() * q - n2)


@identity(
    "2.2-p2-inverse",
    S,
    r"q^{-1} = q^* / |q|^2 \text{ when } |q| \neq 0",
    "cancel",
    covers=("Quaternion.inverse",),
)
def _():
    candidate = q.conj() / q.norm_squared()
    return (q.inverse() - candidate, q * candidate - ONE, candidate * q - ONE)


@identity(
    "2.2-p3-conjugate-of-product",
    S,
    r"(q p)^* = p^* q^*",
    "expand",
    covers=("Quaternion.conj", "Quaternion.__mul__"),
)
def _():
    return ((q * p).conj() - p.conj() * q.conj(),)


@identity("2.2-p4-inverse-of-product", S, r"(q p)^{-1} = p^{-1} q^{-1}", "cancel")
def _():
    return ((q * p).inverse() - p.inverse() * q.inverse(),)


@identity("2.2-p5-associativity", S, r"(q p) r = q (p r)", "expand", covers=("Quaternion.__mul__",))
def _():
    return ((q * p) * r - q * (p * r),)


@identity("2.2-p5-matrices-commute", S, r"Q(q) \bar Q(r) = \bar Q(r) Q(q)", "expand")
def _():
    return q.left_matrix() * r.right_matrix() - r.right_matrix() * q.left_matrix()


@identity(
    "2.2-p5-equivalence",
    S,
    r"(q p) r = \bar Q(r) Q(q)\, p,\quad q (p r) = Q(q) \bar Q(r)\, p",
    "expand",
)
def _():
    return (
        column((q * p) * r) - r.right_matrix() * q.left_matrix() * column(p),
        column(q * (p * r)) - q.left_matrix() * r.right_matrix() * column(p),
    )


@identity(
    "2.2-commutator",
    S,
    r"q p - p q = (0,\ 2\, \vec q \times \vec p)",
    "expand",
    covers=("Quaternion.__sub__", "Quaternion.__mul__"),
)
def _():
    cross = sp.Matrix([q.b, q.c, q.d]).cross(sp.Matrix([p.b, p.c, p.d]))
    return (q * p - p * q - Quaternion(0, *(2 * cross)),)


@identity("2.2-p6-left-transpose", S, r"Q(q^*) = Q(q)^\mathsf{T}", "expand")
def _():
    return q.conj().left_matrix() - q.left_matrix().T


@identity("2.2-p6-right-transpose", S, r"\bar Q(q^*) = \bar Q(q)^\mathsf{T}", "expand")
def _():
    return q.conj().right_matrix() - q.right_matrix().T


@identity(
    "2.2-p7-conjugation",
    S,
    r"q r q^* = Q(q) \bar Q(q^*)\, r = \bar Q(q)^\mathsf{T} Q(q)\, r",
    "expand",
    covers=("Quaternion.conjugation_matrix", "Quaternion.left_matrix", "Quaternion.right_matrix"),
)
def _():
    rc = column(r)
    return (
        column(q * r * q.conj()) - q.left_matrix() * q.conj().right_matrix() * rc,
        column(q * r * q.conj()) - q.right_matrix().T * q.left_matrix() * rc,
    )


@identity("2.2-p8-linear-additive", S, r"q (r + s) q^* = q r q^* + q s q^*", "expand")
def _():
    return (q * (r + s) * q.conj() - (q * r * q.conj() + q * s * q.conj()),)


@identity("2.2-p8-linear-homogeneous", S, r"q (\alpha r) q^* = \alpha (q r q^*)", "expand")
def _():
    alpha = sp.Symbol("alpha")
    return (q * (alpha * r) * q.conj() - alpha * (q * r * q.conj()),)


@identity("2.2-p9-composition", S, r"p (q r q^*) p^* = (p q) r (p q)^*", "expand")
def _():
    return (p * (q * r * q.conj()) * p.conj() - (p * q) * r * (p * q).conj(),)


@identity(
    "2.2-conjugation-matrix",
    S,
    r"\bar Q(q)^\mathsf{T} Q(q) = \begin{pmatrix} |q|^2 & 0 \\ 0 & R(q) \end{pmatrix},\ "
    r"R(q) \text{ as in the notes}",
    "expand",
    covers=("Quaternion.conjugation_matrix",),
)
def _():
    a, b, c, d = q.components()
    expected = sp.Matrix(
        [
            [a**2 + b**2 + c**2 + d**2, 0, 0, 0],
            [0, a**2 + b**2 - c**2 - d**2, 2 * (b * c - a * d), 2 * (b * d + a * c)],
            [0, 2 * (b * c + a * d), a**2 - b**2 + c**2 - d**2, 2 * (c * d - a * b)],
            [0, 2 * (b * d - a * c), 2 * (c * d + a * b), a**2 - b**2 - c**2 + d**2],
        ]
    )
    product = q.right_matrix().T * q.left_matrix()
    return (q.conjugation_matrix() - product, product - expected)


@identity(
    "2.2-imaginary-to-imaginary",
    S,
    r"\operatorname{Re}(q r q^*) = |q|^2 \operatorname{Re}(r):\ "
    r"\text{imaginary quaternions stay imaginary}",
    "expand",
)
def _():
    return ((q * r * q.conj()).a - q.norm_squared() * r.a,)


@identity(
    "2.2-block-columns",
    S,
    r"R(q)^\mathsf{T} R(q) = |q|^4 I \text{ (column norms } |q|^4 \text{, orthogonal columns)}",
    "expand",
)
def _():
    R = block(q)
    return R.T * R - q.norm_squared() ** 2 * sp.eye(3)


@identity(
    "2.2-block-rows",
    S,
    r"R(q) R(q)^\mathsf{T} = |q|^4 I \text{ (row norms } |q|^4 \text{, orthogonal rows)}",
    "expand",
)
def _():
    R = block(q)
    return R * R.T - q.norm_squared() ** 2 * sp.eye(3)


@identity("2.2-block-det", S, r"\det R(q) = |q|^6", "expand")
def _():
    return block(q).det() - q.norm_squared() ** 3


@identity(
    "2.2-unit-is-rotation",
    S,
    r"|q| = 1 \Rightarrow R(q)^\mathsf{T} R(q) = I,\ \det R(q) = 1",
    "groebner",
    relations=(unit_relation(q),),
)
def _():
    return rows_and_columns(block(q))


@identity(
    "2.2-to-matrix-rotation",
    S,
    r"q \neq 0 \Rightarrow R(q)/|q|^2 \text{ is a rotation}",
    "cancel",
    covers=("Quaternion.to_matrix",),
)
def _():
    return rows_and_columns(q.to_matrix()) + [q.to_matrix() - block(q) / q.norm_squared()]


@identity("2.2-double-cover", S, r"R(-q) = R(q)", "expand", covers=("Quaternion.__neg__",))
def _():
    return block(-q) - block(q)


@identity("2.2-homomorphism", S, r"R(p q) = R(p) R(q)", "expand")
def _():
    return block(p * q) - block(p) * block(q)


@identity(
    "2.2-rotate-is-conjugation",
    S,
    r"\texttt{q.rotate}(v) = \operatorname{Im}(q\, (0, v)\, q^*) / |q|^2",
    "cancel",
    covers=("Quaternion.rotate",),
)
def _():
    v = sp.symbols("v1 v2 v3")
    conj = q * Quaternion(0, *v) * q.conj()
    return q.rotate(list(v)) - sp.Matrix([conj.b, conj.c, conj.d]) / q.norm_squared()


MAGNITUDES = {
    "a": lambda r: 1 + r[1, 1] + r[2, 2] + r[3, 3],
    "b": lambda r: 1 + r[1, 1] - r[2, 2] - r[3, 3],
    "c": lambda r: 1 - r[1, 1] + r[2, 2] - r[3, 3],
    "d": lambda r: 1 - r[1, 1] - r[2, 2] + r[3, 3],
}
SIGNS = {
    ("a", "b"): lambda r: r[3, 2] - r[2, 3],
    ("a", "c"): lambda r: r[1, 3] - r[3, 1],
    ("a", "d"): lambda r: r[2, 1] - r[1, 2],
    ("b", "c"): lambda r: r[1, 2] + r[2, 1],
    ("b", "d"): lambda r: r[1, 3] + r[3, 1],
    ("c", "d"): lambda r: r[2, 3] + r[3, 2],
}


def _component(x: Quaternion, name: str):
    return dict(zip("abcd", x.components(), strict=True))[name]


@identity(
    "2.2-matrix-to-quaternion-magnitudes",
    S,
    r"|q| = 1 \Rightarrow 4a^2 = 1 + r_{11} + r_{22} + r_{33},\ "
    r"4b^2 = 1 + r_{11} - r_{22} - r_{33},\ \dots",
    "groebner",
    relations=(unit_relation(q),),
)
def _():
    rr = r_entries(q)
    return [4 * _component(q, k) ** 2 - f(rr) for k, f in MAGNITUDES.items()]


@identity(
    "2.2-matrix-to-quaternion-signs",
    S,
    r"4ab = r_{32} - r_{23},\ 4ac = r_{13} - r_{31},\ 4ad = r_{21} - r_{12},\ "
    r"4bc = r_{12} + r_{21},\ \dots \text{ (for every } q)",
    "expand",
)
def _():
    rr = r_entries(q)
    return [4 * _component(q, x) * _component(q, y) - f(rr) for (x, y), f in SIGNS.items()]


@identity(
    "2.2-magnitudes-sum",
    S,
    r"\textstyle\sum 4x^2 = 4 \text{ for unit } q\text{, so the largest } 4x^2 \geq 1",
    "groebner",
    relations=(unit_relation(q),),
)
def _():
    rr = r_entries(q)
    return sum(f(rr) for f in MAGNITUDES.values()) - 4


@identity(
    "2.2-p2-only-if",
    S,
    r"q p = 1 \Rightarrow |q|^2 |p|^2 = 1\text{, so a quaternion with an inverse has }"
    r" |q| \neq 0",
    "groebner",
)
def _():
    from ._core import Goal

    return Goal(q.norm_squared() * p.norm_squared() - 1, ((q * p - ONE).components(),))


@identity(
    "2.2-norm-kernels",
    S,
    r"\texttt{q.norm()}^2 = |q|^2,\ \texttt{q.normalized()} \cdot |q| = q,\ "
    r"|\texttt{q.normalized()}|^2 = 1,\ \texttt{q.inverse()} = q^* / |q|^2",
    "cancel",
    covers=("Quaternion.norm", "Quaternion.normalized", "Quaternion.inverse"),
)
def _():
    u = q.normalized()
    return [
        q.norm() ** 2 - q.norm_squared(),
        (u * q.norm() - q).components(),
        u.norm_squared() - 1,
        (q.inverse() - q.conj() * (1 / q.norm_squared())).components(),
    ]
