"""Section 2.3 of the notes: axis and angle from q, the double cover, the cost of products."""

import functools

import sympy as sp

from .. import axis_angle_to_matrix
from .._backend import SP
from ..quaternion import Quaternion
from ._core import Goal, identity, quat, unit_relation

S = "2.3"
theta, phi, alpha, beta = sp.symbols("theta phi alpha beta")
W = sp.symbols("w1 w2 w3")  # any nonzero axis; the library normalises it
HALF = {theta: 2 * phi}  # θ = 2φ, so θ/2 is a symbol and expand_trig can work


def from_axis_angle(axis, angle) -> Quaternion:
    return Quaternion.from_axis_angle(list(axis), angle)


@identity(
    "2.3-half-angles",
    S,
    r"q = q(n, \theta):\ a = \cos(\theta/2),\ |\vec q| = \sin(\theta/2) \ (0 \le \theta \le 2\pi)",
    "trig",
    subs=HALF,
    covers=("Quaternion.from_axis_angle",),
)
def _():
    q = from_axis_angle(W, theta)
    # |q⃗|² = sin²(θ/2); with both sides ≥ 0 on [0, 2π] this is |q⃗| = sin(θ/2)
    return [q.a - sp.cos(theta / 2), q.b**2 + q.c**2 + q.d**2 - sp.sin(theta / 2) ** 2]


@identity(
    "2.3-unit", S, r"|q(n, \theta)| = 1", "trig", subs=HALF, covers=("Quaternion.from_axis_angle",)
)
def _():
    return from_axis_angle(W, theta).norm_squared() - 1


@identity(
    "2.3-axis-from-q",
    S,
    r"\vec q / \sin(\theta/2) = n",
    "trig",
    subs=HALF,
    covers=("Quaternion.from_axis_angle",),
)
def _():
    q = from_axis_angle(W, theta)
    n = sp.Matrix(W) / sp.sqrt(sum(w**2 for w in W))
    return sp.Matrix([q.b, q.c, q.d]) - sp.sin(theta / 2) * n


@identity(
    "2.3-q-gives-rodrigues",
    S,
    r"R\bigl(q(n, \theta)\bigr) = I + \sin\theta\,[n]_\times + (1 - \cos\theta)[n]_\times^2",
    "trig",
    subs=HALF,
    covers=("Quaternion.from_axis_angle", "Quaternion.to_matrix"),
)
def _():
    return from_axis_angle(W, theta).to_matrix() - axis_angle_to_matrix(list(W), theta)


@identity(
    "2.3-minus-q",
    S,
    r"q(-n, 2\pi - \theta) = -q(n, \theta)",
    "trig",
    subs=HALF,
    covers=("Quaternion.from_axis_angle",),
)
def _():
    neg = [-w for w in W]
    return (from_axis_angle(neg, 2 * sp.pi - theta) + from_axis_angle(W, theta),)


@identity(
    "2.3-minus-q-same-rotation",
    S,
    r"R(-n, 2\pi - \theta) = R(n, \theta)",
    "trig",
)
def _():
    neg = [-w for w in W]
    return axis_angle_to_matrix(neg, 2 * sp.pi - theta) - axis_angle_to_matrix(list(W), theta)


@identity(
    "2.3-same-axis-composition",
    S,
    r"q(n, \alpha)\, q(n, \beta) = q(n, \alpha + \beta)",
    "trig",
    subs={alpha: 2 * sp.Symbol("u"), beta: 2 * sp.Symbol("v")},
    covers=("Quaternion.from_axis_angle",),
)
def _():
    return (
        from_axis_angle(W, alpha) * from_axis_angle(W, beta) - from_axis_angle(W, alpha + beta),
    )


def operation_counts(exprs) -> dict[str, int]:
    """Operations in a list of expressions, by kind (``MUL``, ``ADD``, ``SUB``, …)."""
    visual = sum((sp.count_ops(e, visual=True) for e in exprs), sp.Integer(0))
    return {str(k): int(v) for k, v in visual.as_coefficients_dict().items()}


def cost(exprs) -> tuple[int, int]:
    """(multiplications, additions and subtractions); any other operation is an error."""
    ops = operation_counts(exprs)
    other = set(ops) - {"MUL", "ADD", "SUB"}
    if other:
        raise ValueError(f"unexpected operations {sorted(other)}")
    return ops.get("MUL", 0), ops.get("ADD", 0) + ops.get("SUB", 0)


def quaternion_product_cost() -> tuple[int, int]:
    """Counted on the library's own product of two symbolic quaternions."""
    return cost((quat("1") * quat("2")).components())


def matrix_product_cost() -> tuple[int, int]:
    """Counted on the product of two symbolic 3×3 matrices."""
    A = sp.Matrix(3, 3, sp.symbols("x1:10"))
    B = sp.Matrix(3, 3, sp.symbols("y1:10"))
    return cost(list(A * B))


@identity(
    "2.3-cost-quaternion-product",
    S,
    r"q p \text{ costs 16 multiplications and 12 additions}",
    "exact",
)
def _():
    return [quaternion_product_cost() == (16, 12)]


@identity(
    "2.3-cost-matrix-product",
    S,
    r"\text{a } 3 \times 3 \text{ matrix product costs 27 multiplications and 18 additions}",
    "exact",
)
def _():
    return [matrix_product_cost() == (27, 18)]


# --- the inverse maps, proved on their own kernels by symbolic round trip -----------------


def tidy_roots(e):
    """Write every radicand in one canonical form, expanded and cancelled (an exact rewriting):
    √(B/B) becomes 1, and one radicand written two ways becomes one root."""

    return sp.sympify(e).replace(
        lambda x: x.is_Pow and x.exp.is_Rational and x.exp.q == 2,
        lambda x: _canonical_radicand(x.base) ** x.exp,
    )


@functools.lru_cache(maxsize=4096)
def _canonical_radicand(base):
    if base.has(sp.sin, sp.cos):  # sin² + cos² under a root is 1
        base = sp.trigsimp(base)
    if base.is_polynomial():
        return sp.expand(base)
    num, den = sp.fraction(sp.cancel(sp.together(base)))
    return sp.expand(num) / sp.expand(den)


def _rotation_of(q: Quaternion) -> list:
    """The entries of R(q), the lower-right block of the conjugation matrix (row by row)."""
    return list(q.conjugation_matrix()[1:, 1:])


def _root(exprs) -> sp.Expr:
    """The one square root √B in the kernel's output (the length it divided by)."""
    bases = {
        x.base
        for e in exprs
        for x in sp.sympify(e).atoms(sp.Pow)
        if x.exp.is_Rational and x.exp.q == 2
    }
    if len(bases) != 1:
        raise ValueError(f"expected one square root in the kernel's output, found {len(bases)}")
    return sp.sqrt(bases.pop())


def _from_matrix_branch(k: int) -> Goal:
    from ..quaternion import _shepperd

    q = quat()
    got = _shepperd(SP, *_rotation_of(q), k=k)
    # the kernel divides column k of 4 q qᵀ (= 4 q_k q on unit q) by its length n, so
    # got = λ q with λ = 4 q_k / n, and λ² = 1: got = ±q (λ = sign(q_k), as n > 0)
    lam = 4 * q.components()[k] / _root(got)
    return Goal(
        [*(g - lam * x for g, x in zip(got, q.components(), strict=True)), lam**2 - 1],
        (unit_relation(q),),
    )


for _k, _x in enumerate("abcd"):
    identity(
        f"2.3-from-matrix-branch-{_x}",
        S,
        rf"R = R(q),\ |q| = 1,\ 4{_x}^2 \text{{ the largest diagonal entry of }} 4qq^\mathsf{{T}}"
        rf" \Rightarrow \texttt{{from_matrix}}(R) = \pm q \ (\text{{the sign of }} {_x})",
        "trig",
        covers=("Quaternion.from_matrix", "matrix_to_axis_angle", "matrix_to_euler"),
    )(lambda k=_k: _from_matrix_branch(k))


@identity(
    "2.3-from-matrix-sign",
    S,
    r"\text{the canonical sign step returns } q \text{ or } -q \text{ (and nothing else)}",
    "expand",
    covers=("Quaternion.from_matrix",),
)
def _():
    from ..quaternion import _canonical

    q = quat()
    keep, flip = (
        _canonical(SP, *q.components(), flip=False),
        _canonical(SP, *q.components(), flip=True),
    )
    return [k - x for k, x in zip(keep, q.components(), strict=True)] + [
        f + x for f, x in zip(flip, q.components(), strict=True)
    ]


@identity(
    "2.3-double-cover",
    S,
    r"R(p) = R(q),\ |p| = |q| = 1 \Rightarrow p p^\mathsf{T} = q q^\mathsf{T}"
    r"\text{, hence } p = \pm q",
    "groebner",
    covers=("Quaternion.from_matrix",),
)
def _():
    p, q = quat("p"), quat("q")
    same = [x - y for x, y in zip(_rotation_of(p), _rotation_of(q), strict=True)]
    pc, qc = p.components(), q.components()
    outer = [pc[i] * pc[j] - qc[i] * qc[j] for i in range(4) for j in range(i, 4)]
    return Goal(outer, (*same, unit_relation(p), unit_relation(q)))


@identity(
    "2.3-axis-angle-round-trip",
    S,
    r"q \ne 0,\ \vec q \ne 0:\ (n, \theta) = \texttt{q.to_axis_angle()} \Rightarrow"
    r" q(n, \theta) = q / |q|,\ \theta = 2\operatorname{atan2}(|\vec q|, a)",
    "trig",
    covers=("Quaternion.to_axis_angle", "Quaternion.from_axis_angle"),
)
def _():
    q = quat()
    n, angle = q.to_axis_angle()
    back = Quaternion.from_axis_angle(list(n), angle)
    # sympy evaluates cos(atan2(y, x)) = x/√(x²+y²), sin(atan2(y, x)) = y/√(x²+y²), exact
    # for every (x, y) ≠ (0, 0)
    unit = q.normalized()
    return [tidy_roots(x - y) for x, y in zip(back.components(), unit.components(), strict=True)]


@identity(
    "2.3-axis-angle-identity-branch",
    S,
    r"\vec q = 0:\ \texttt{to_axis_angle} \text{ gives } (e_x, 0) \text{ for } a > 0,"
    r"\ (e_x, 2\pi) \text{ for } a < 0 \text{, and } q(e_x, \theta) = q / |q|",
    "trig",
    covers=("Quaternion.to_axis_angle",),
)
def _():
    from ..quaternion import _axis_angle

    out = []
    for a in (sp.Symbol("a", positive=True), -sp.Symbol("a", positive=True)):
        *n, angle = _axis_angle(SP, a, 0, 0, 0, identity=True)
        back = Quaternion.from_axis_angle(n, angle)
        one = Quaternion(a, 0, 0, 0).normalized()
        out += [tidy_roots(x - y) for x, y in zip(back.components(), one.components(), strict=True)]
    return out


@identity(
    "1.2-matrix-to-axis-angle-round-trip",
    "1.2",
    r"\vec q \neq 0:\ \texttt{axis_angle_to_matrix}(\texttt{q.to_axis_angle()})"
    r" = \texttt{q.to_matrix()}\text{; with the four branches of } \texttt{from_matrix}"
    r"\text{, } \texttt{matrix_to_axis_angle} \text{ inverts Rodrigues}",
    "trig",
    covers=(
        "matrix_to_axis_angle",
        "Quaternion.to_axis_angle",
        "axis_angle_to_matrix",
        "Quaternion.to_matrix",
    ),
)
def _():
    q = quat()
    n, angle = q.to_axis_angle()
    got = axis_angle_to_matrix(list(n), angle)
    return [tidy_roots(sp.expand_trig(x)) for x in got - q.to_matrix()]
