"""Section 1.1 of the notes: plane rotations, principal axes, the seven properties."""

import itertools

import sympy as sp

from .. import euler_to_matrix, plane_rotation, rot_x, rot_y, rot_z
from ..euler import SEQUENCES, _half_angle_parts, _plan
from ..quaternion import Quaternion
from ._core import Goal, identity, rows_and_columns

S = "1.1"
theta, alpha, beta = sp.symbols("theta alpha beta")
tx, ty, tz = sp.symbols("theta_x theta_y theta_z")
phi, th, psi = sp.symbols("phi vartheta psi")
E = [sp.Matrix([1, 0, 0]), sp.Matrix([0, 1, 0]), sp.Matrix([0, 0, 1])]
# the cyclic relabelling x → y → z → x: C e_x = e_y, C e_y = e_z, C e_z = e_x
CYCLE = sp.Matrix([[0, 0, 1], [1, 0, 0], [0, 1, 0]])


def general():
    """The notes' general rotation: x first, then y, then z, about the fixed axes."""
    return euler_to_matrix([tx, ty, tz], "xyz")


@identity(
    "1.1-plane-sign",
    S,
    r"R(\theta)(1,0)^\mathsf{T} = (\cos\theta, \sin\theta)^\mathsf{T},\ "
    r"R(\theta)(0,1)^\mathsf{T} = (-\sin\theta, \cos\theta)^\mathsf{T}",
    "expand",
    covers=("plane_rotation",),
)
def _():
    R = plane_rotation(theta)
    c, s = sp.cos(theta), sp.sin(theta)
    return [R * sp.Matrix([1, 0]) - sp.Matrix([c, s]), R * sp.Matrix([0, 1]) - sp.Matrix([-s, c])]


@identity(
    "1.1-plane-compose",
    S,
    r"R(\alpha)R(\beta) = R(\alpha+\beta)",
    "trig",
    covers=("plane_rotation",),
)
def _():
    return plane_rotation(alpha) * plane_rotation(beta) - plane_rotation(alpha + beta)


@identity(
    "1.1-plane-orthogonal",
    S,
    r"R(\theta)^\mathsf{T}R(\theta) = I,\ \det R(\theta) = 1",
    "trig",
    covers=("plane_rotation",),
)
def _():
    return rows_and_columns(plane_rotation(theta))


@identity(
    "1.1-rz-is-plane",
    S,
    r"R_z(\theta) = \begin{pmatrix} R(\theta) & 0 \\ 0 & 1 \end{pmatrix}",
    "expand",
    covers=("rot_z",),
)
def _():
    Rz = rot_z(theta)
    return [Rz[:2, :2] - plane_rotation(theta), Rz * E[2] - E[2], Rz[2, :2], Rz[:2, 2]]


@identity(
    "1.1-rx-from-rz", S, r"R_x(\theta) = C R_z(\theta) C^\mathsf{T}", "expand", covers=("rot_x",)
)
def _():
    return rot_x(theta) - CYCLE * rot_z(theta) * CYCLE.T


@identity(
    "1.1-ry-from-rx", S, r"R_y(\theta) = C R_x(\theta) C^\mathsf{T}", "expand", covers=("rot_y",)
)
def _():
    return rot_y(theta) - CYCLE * rot_x(theta) * CYCLE.T


@identity(
    "1.1-principal-orthogonal",
    S,
    r"R_a^\mathsf{T}R_a = R_a R_a^\mathsf{T} = I,\ \det R_a = 1 \ (a = x, y, z)",
    "trig",
    covers=("rot_x", "rot_y", "rot_z"),
)
def _():
    return [rows_and_columns(f(theta)) for f in (rot_x, rot_y, rot_z)]


@identity(
    "1.1-principal-axis-fixed",
    S,
    r"R_x e_x = e_x,\ R_y e_y = e_y,\ R_z e_z = e_z",
    "expand",
    covers=("rot_x", "rot_y", "rot_z"),
)
def _():
    return [f(theta) * e - e for f, e in zip((rot_x, rot_y, rot_z), E, strict=True)]


@identity(
    "1.1-general-product",
    S,
    r"R = R_z(\theta_z) R_y(\theta_y) R_x(\theta_x) = \texttt{euler_to_matrix}"
    r"((\theta_x, \theta_y, \theta_z), \texttt{'xyz'})",
    "expand",
    covers=("euler_to_matrix",),
)
def _():
    return general() - rot_z(tz) * rot_y(ty) * rot_x(tx)


@identity(
    "1.1-general-columns",
    S,
    r"r_i \cdot r_j = \delta_{ij} \text{ (properties 1–6) for } R = R_z R_y R_x",
    "trig",
)
def _():
    R = general()
    return [R[:, i].dot(R[:, j]) - (1 if i == j else 0) for i in range(3) for j in range(i, 3)]


@identity("1.1-general-rows", S, r"\text{the rows of } R_z R_y R_x \text{ are orthonormal}", "trig")
def _():
    R = general()
    return R * R.T - sp.eye(3)


@identity("1.1-general-det", S, r"\det(R_z R_y R_x) = +1 \text{ (property 7)}", "trig")
def _():
    return general().det() - 1


@identity("1.1-general-cross", S, r"r_1 \times r_2 = r_3 \text{ for } R = R_z R_y R_x", "trig")
def _():
    R = general()
    return R[:, 0].cross(R[:, 1]) - R[:, 2]


@identity(
    "1.1-euler-zyz-product",
    S,
    r"\texttt{euler_to_matrix}((\varphi, \vartheta, \psi), \texttt{'zyz'}) = "
    r"R_z(\psi) R_y(\vartheta) R_z(\varphi)",
    "expand",
    covers=("euler_to_matrix",),
)
def _():
    return euler_to_matrix([phi, th, psi], "zyz") - rot_z(psi) * rot_y(th) * rot_z(phi)


@identity(
    "1.1-euler-zyz-properties",
    S,
    r"R_z(\psi) R_y(\vartheta) R_z(\varphi) \text{ satisfies properties 1–7, rows and columns}",
    "trig",
)
def _():
    return rows_and_columns(euler_to_matrix([phi, th, psi], "zyz"))


@identity(
    "1.1-twelve-sequences",
    S,
    r"\text{there are } 3 \cdot 2 \cdot 2 = 12 \text{ axis sequences: "
    r"6 Tait–Bryan, 6 proper Euler}",
    "exact",
)
def _():
    seqs = {"".join(s) for s in itertools.product("xyz", repeat=3) if s[0] != s[1] != s[2]}
    tait = {s for s in seqs if len(set(s)) == 3}
    return [len(seqs) == 12, len(tait) == 6, seqs == set(SEQUENCES)]


@identity(
    "1.1-props-imply-det",
    S,
    r"(\det M)^2 = \det(M^\mathsf{T}M),\ \text{so } M^\mathsf{T}M = I \Rightarrow \det M = \pm 1",
    "expand",
)
def _():
    M = sp.Matrix(3, 3, sp.symbols("m11 m12 m13 m21 m22 m23 m31 m32 m33"))
    return M.det() ** 2 - (M.T * M).det()


@identity(
    "1.1-props-imply-det-ideal",
    S,
    r"\det(M)^2 - 1 \in \langle r_i \cdot r_j - \delta_{ij} \rangle",
    "groebner",
)
def _():
    M = sp.Matrix(3, 3, sp.symbols("m11 m12 m13 m21 m22 m23 m31 m32 m33"))
    G = M.T * M - sp.eye(3)
    return Goal(M.det() ** 2 - 1, assuming=[G[i, j] for i in range(3) for j in range(i, 3)])


@identity(
    "1.1-reflection",
    S,
    r"\operatorname{diag}(1, 1, -1) \text{ satisfies 1–6 but } \det = -1",
    "exact",
)
def _():
    F = sp.diag(1, 1, -1)
    return [sp.eye(3) == F.T * F, sp.eye(3) == F * F.T, F.det() == -1]


@identity("1.1-columns-are-images", S, r"R\, e_i = r_i \ (i = 1, 2, 3)", "expand")
def _():
    R = general()
    return [R * E[i] - R[:, i] for i in range(3)]


@identity(
    "1.1-intrinsic-is-extrinsic-reversed",
    S,
    r"\texttt{'IJK'}(\alpha, \beta, \gamma) = \texttt{'kji'}(\gamma, \beta, \alpha) "
    r"\text{ for all 12 sequences}",
    "expand",
    covers=("euler_to_matrix",),
)
def _():
    a, b, c = sp.symbols("alpha beta gamma")
    return [
        euler_to_matrix([a, b, c], s.upper()) - euler_to_matrix([c, b, a], s[::-1])
        for s in SEQUENCES
    ]


def axis_quaternion(axis: int, angle):
    return Quaternion.from_axis_angle(list(sp.eye(3)[:, axis]), angle)


def euler_quaternion(seq: str, extrinsic: bool, halves):
    """The product of axis quaternions of an intrinsic form ``q_i(α) q_j(β) q_t(γ)``.

    ``halves`` are ``(α/2, β/2, γ/2)``; an extrinsic sequence uses its reversed plan.
    """
    i, j, t, _, _ = _plan(seq, extrinsic)
    A, B, G = halves
    return axis_quaternion(i, 2 * A) * axis_quaternion(j, 2 * B) * axis_quaternion(t, 2 * G)


HALVES = sp.symbols("A B G")


@identity(
    "1.1-euler-as-quaternions",
    S,
    r"\texttt{euler_to_matrix} = R\bigl(q_i(\alpha)\, q_j(\beta)\, q_t(\gamma)\bigr) "
    r"\text{ (12 extrinsic sequences; the intrinsic ones are their reversals)}",
    "trig",
)
def _():
    out = []
    for seq in SEQUENCES:
        for extrinsic in (True,):
            A, B, G = HALVES
            q = euler_quaternion(seq, extrinsic, HALVES)
            angles = [2 * G, 2 * B, 2 * A] if extrinsic else [2 * A, 2 * B, 2 * G]
            name = seq if extrinsic else seq.upper()
            out.append(euler_to_matrix(angles, name) - q.conjugation_matrix()[1:, 1:])
    return out


def half_angle_claims(seq: str, extrinsic: bool, halves):
    """What ``matrix_to_euler`` assumes of its four parts, as functions of the half angles."""
    A, B, G = halves
    plan = _plan(seq, extrinsic)
    _, sign = _half_angle_parts(euler_quaternion(seq, extrinsic, halves).components(), plan)
    Sh, Dh = A + sign * G, A - sign * G
    if plan[2] == plan[0]:
        big, small = sp.cos(B), sp.sin(B)
    else:
        big, small = sp.cos(B) + sp.sin(B), sp.cos(B) - sp.sin(B)
    return (big * sp.cos(Sh), big * sp.sin(Sh), small * sp.cos(Dh), small * sp.sin(Dh))


@identity(
    "1.1-euler-half-angles",
    S,
    r"\text{the parts read by } \texttt{matrix_to_euler} \text{ are } "
    r"(\cos\tfrac\beta2 \cos S, \cos\tfrac\beta2 \sin S, \sin\tfrac\beta2 \cos D, "
    r"\sin\tfrac\beta2 \sin D) \text{ (and the Tait–Bryan analogue), all 24}",
    "trig",
    covers=("matrix_to_euler",),
)
def _():
    out = []
    for seq in SEQUENCES:
        for extrinsic in (True, False):
            q = euler_quaternion(seq, extrinsic, HALVES)
            parts, _ = _half_angle_parts(q.components(), _plan(seq, extrinsic))
            claims = half_angle_claims(seq, extrinsic, HALVES)
            out += [x - y for x, y in zip(parts, claims, strict=True)]
    return out


# --- every rotation, not only the products of principal turns -----------------------------

M = sp.Matrix(3, 3, sp.symbols("m11 m12 m13 m21 m22 m23 m31 m32 m33"))


def rotation_relations(R: sp.Matrix = M) -> list:
    """The seven properties as polynomials: RᵀR − I (on and above the diagonal), and property 7
    in its cross-product form r₁ × r₂ − r₃ (which gives det R = 1: 1.1-cross-form-det)."""
    G = R.T * R - sp.eye(3)
    columns = [R[:, j] for j in range(3)]
    return [G[i, j] for i in range(3) for j in range(i, 3)] + list(
        columns[0].cross(columns[1]) - columns[2]
    )


@identity(
    "1.1-cross-form-det",
    S,
    r"\text{properties 1–6 and } r_1 \times r_2 = r_3 \Rightarrow \det R = 1",
    "groebner",
    covers=("is_rotation_matrix",),
)
def _():
    return Goal(M.det() - 1, tuple(rotation_relations()))


@identity(
    "1.1-euler-rotation-theorem",
    S,
    r"R^\mathsf{T} R = I,\ r_1 \times r_2 = r_3 \Rightarrow \det(R - I) = 0"
    r"\text{: every rotation fixes an axis}",
    "groebner",
    covers=("is_rotation_matrix",),
)
def _():
    return Goal((M - sp.eye(3)).det(), rotation_relations())


@identity(
    "1.1-defects",
    S,
    r"\text{the measure of } \texttt{is_rotation_matrix}\text{: } R^\mathsf{T}R - I"
    r" \text{ and } \det R \text{ as the library computes them, on every } M",
    "expand",
    covers=("is_rotation_matrix", "Quaternion.from_matrix"),
)
def _():
    from .._backend import SP
    from ..matrices import _det, _gram

    G = M.T * M - sp.eye(3)
    upper = [G[0, 0], G[1, 1], G[2, 2], G[0, 1], G[0, 2], G[1, 2]]
    return [g - x for g, x in zip(_gram(SP, *M), upper, strict=True)] + [_det(SP, *M) - M.det()]


def _converse(k: int) -> Goal:
    from .._backend import SP
    from ..quaternion import _shepperd

    q = Quaternion(*_shepperd(SP, *M, k=k))
    # R(q) for the unit q: the block of the conjugation matrix
    return Goal(q.conjugation_matrix()[1:, 1:] - M, tuple(rotation_relations()))


_DIAGONAL = ("1 + r_{11} + r_{22} + r_{33}", "1 + r_{11} - r_{22} - r_{33}",
             "1 - r_{11} + r_{22} - r_{33}", "1 - r_{11} - r_{22} + r_{33}")  # fmt: skip
for _k, _x in enumerate("abcd"):
    identity(
        f"1.1-seven-properties-converse-{_x}",
        S,
        r"R^\mathsf{T} R = I,\ r_1 \times r_2 = r_3,\ " + _DIAGONAL[_k] + r" \neq 0"
        r" \Rightarrow R = R(q) \text{ for the unit } q \text{ of } \texttt{from_matrix}"
        rf"\text{{ (branch {_x})}}",
        "trig",
        covers=("Quaternion.from_matrix",),
    )(lambda k=_k: _converse(k))


@identity(
    "1.1-euler-products",
    S,
    r"\texttt{euler_to_matrix}((\theta_0, \theta_1, \theta_2), s) = R_k(\theta_2) R_j(\theta_1)"
    r" R_i(\theta_0) \text{ for } s = \texttt{'ijk'}\text{, } R_i(\theta_0) R_j(\theta_1)"
    r" R_k(\theta_2) \text{ for } s = \texttt{'IJK'} \text{ (all 24)}",
    "expand",
    covers=("euler_to_matrix",),
)
def _():
    turn = {"x": rot_x, "y": rot_y, "z": rot_z}
    t = (tx, ty, tz)
    out = []
    for axes in SEQUENCES:
        first, second, third = (turn[a](x) for a, x in zip(axes, t, strict=True))
        out.append(euler_to_matrix(list(t), axes) - third * second * first)
        out.append(euler_to_matrix(list(t), axes.upper()) - first * second * third)
    return out
