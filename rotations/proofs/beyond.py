"""Beyond the notes: gimbal lock of Euler angles, and spherical interpolation."""

import sympy as sp

from .. import euler_to_matrix
from .._backend import SP
from ..euler import SEQUENCES, _half_angle_parts
from ..quaternion import Quaternion
from ._core import Goal, identity, quat, unit_relation
from .sec2_3 import tidy_roots

ALPHA, BETA, GAMMA = sp.symbols("alpha beta gamma")


def vee(S: sp.Matrix) -> sp.Matrix:
    """The vector ω of a skew matrix S = [ω]×."""
    return sp.Matrix([S[2, 1], S[0, 2], S[1, 0]])


def euler_jacobian(seq: str) -> sp.Matrix:
    r"""The matrix J with ω = J (α̇, β̇, γ̇), ω the angular velocity in the fixed frame.

    Column k is :math:`\operatorname{vee}(\partial R/\partial\theta_k\, R^\mathsf{T})`, built on the
    library's ``euler_to_matrix``.
    """
    R = euler_to_matrix([ALPHA, BETA, GAMMA], seq)
    return sp.Matrix.hstack(*(vee(R.diff(t) * R.T) for t in (ALPHA, BETA, GAMMA)))


@identity(
    "euler-jacobian-skew",
    "euler",
    r"\dot R R^\mathsf{T} + (\dot R R^\mathsf{T})^\mathsf{T} = \tfrac{d}{dt}(R R^\mathsf{T}) = 0"
    r"\text{, so } \dot R R^\mathsf{T} = [\omega]_\times \text{ for every rotation-valued } R(t)",
    "expand",
)
def _():
    # a general 3×3 matrix of functions of t: the identity holds for all of them, and
    # R Rᵀ = I (an Euler matrix is a product of principal turns, each orthogonal by
    # 1.1-principal-orthogonal) makes the right side zero
    t = sp.Symbol("t")
    R = sp.Matrix(3, 3, lambda i, j: sp.Function(f"r{i + 1}{j + 1}")(t))
    S = R.diff(t) * R.T
    return S + S.T - (R * R.T).diff(t)


@identity(
    "euler-jacobian-det",
    "euler",
    r"\det J = \pm\cos\beta \text{ (Tait–Bryan)}, \ \pm\sin\beta \text{ (proper Euler)}: "
    r"J \text{ loses rank exactly at gimbal lock (12 extrinsic sequences; intrinsic ones are "
    r"their reversals, which permute the columns of } J)",
    "trig",
)
def _():
    out = []
    for s in SEQUENCES:
        det = euler_jacobian(s).det()
        # the sign, read off exactly at one point where the expected value is 1
        if s[0] == s[2]:
            expected, sign = sp.sin(BETA), det.subs({ALPHA: 0, BETA: sp.pi / 2, GAMMA: 0})
        else:
            expected, sign = sp.cos(BETA), det.subs({ALPHA: 0, BETA: 0, GAMMA: 0})
        out.append(det - sp.nsimplify(sign) * expected)
    return out


@identity(
    "euler-lock-one-parameter",
    "euler",
    r"\texttt{'xyz'}(\alpha, \tfrac\pi2, \gamma) \text{ depends on } \alpha - \gamma \text{ only}",
    "trig",
)
def _():
    delta = sp.Symbol("delta")
    locked = euler_to_matrix([ALPHA, sp.pi / 2, GAMMA], "xyz")
    shifted = euler_to_matrix([ALPHA + delta, sp.pi / 2, GAMMA + delta], "xyz")
    return locked - shifted


T, OMEGA, U = sp.symbols("t Omega u")
W = sp.symbols("w1 w2 w3")


def slerp_formula(q0: Quaternion, q1: Quaternion, omega, t) -> Quaternion:
    r"""Shoemake's formula :math:`\frac{\sin((1-t)\Omega)}{\sin\Omega} q_0
    + \frac{\sin(t\Omega)}{\sin\Omega} q_1`, written with the library's operations."""
    return (sp.sin((1 - t) * omega) / sp.sin(omega)) * q0 + (sp.sin(t * omega) / sp.sin(omega)) * q1


def kernel_slerp(q0: Quaternion, q1: Quaternion, t, **branch) -> Quaternion:
    """The library's slerp kernel on symbols, with its branches named."""
    from ..quaternion import _slerp

    return Quaternion(*_slerp(SP, *q0.components(), *q1.components(), t, **branch))


@identity(
    "interp-slerp-kernel",
    "interp",
    r"\texttt{slerp}(q_0, q_1; t) = \frac{\sin((1-t)\Omega)}{\sin\Omega}\, \hat q_0"
    r" + \frac{\sin(t\Omega)}{\sin\Omega}\, \hat q_1,\ \hat q = q/|q|"
    r"\text{; the short way replaces } \hat q_1 \text{ by } -\hat q_1",
    "expand",
    covers=("slerp",),
)
def _():
    q0, q1 = quat("x"), quat("y")
    u0, u1 = q0.normalized(), q1.normalized()
    out = []
    for flip, target in ((False, u1), (True, -u1)):
        got = kernel_slerp(q0, q1, T, flip=flip, small=False, omega=OMEGA)
        out.append(got - slerp_formula(u0, target, OMEGA, T))
    return out


@identity(
    "interp-slerp-short-way",
    "interp",
    r"\texttt{slerp} \text{ takes } -\hat q_1 \text{ exactly where } \hat q_0 \cdot \hat q_1 < 0"
    r"\text{ (the condition of its short-way branch is the dot product)}",
    "expand",
    covers=("slerp",),
)
def _():
    q0, q1 = quat("x"), quat("y")
    got = kernel_slerp(q0, q1, T, small=False, omega=OMEGA)  # the kernel decides the branch
    pieces = set().union(*(sp.sympify(x).atoms(sp.Piecewise) for x in got.components()))
    conditions = {c for pw in pieces for _, c in pw.args if c is not sp.true}
    if not conditions or not all(isinstance(c, sp.StrictLessThan) and c.rhs == 0
                                 for c in conditions):  # fmt: skip
        raise ValueError(f"expected the branch condition 'dot < 0', found {conditions}")
    dot = q0.normalized().dot(q1.normalized())
    return [c.lhs - dot for c in conditions]


@identity(
    "interp-slerp-small-angle",
    "interp",
    r"\Omega < 10^{-9}:\ \texttt{slerp}(q_0, q_1; t) = "
    r"\frac{(1-t)\hat q_0 + t \hat q_1}{|(1-t)\hat q_0 + t \hat q_1|}",
    "cancel",
    covers=("slerp",),
)
def _():
    q0, q1 = quat("x"), quat("y")
    u0, u1 = q0.normalized(), q1.normalized()
    blend = (1 - T) * u0 + T * u1
    got = kernel_slerp(q0, q1, T, flip=False, small=True)
    return [(got - blend.normalized()).components()]


@identity(
    "interp-slerp-angle",
    "interp",
    r"|q_0| = |q_1| = 1 \Rightarrow \cos\Omega = q_0 \cdot q_1 \text{ for the kernel's }"
    r"\Omega = 2\operatorname{atan2}(|q_1 - q_0|, |q_1 + q_0|) \in [0, \pi]",
    "trig",
    covers=("slerp",),
)
def _():
    from ..quaternion import _slerp_angle

    q0, q1 = quat("x"), quat("y")
    omega, _ = _slerp_angle(SP, *q0.components(), *q1.components())
    residual = tidy_roots(sp.expand_trig(sp.cos(omega))) - q0.dot(q1)
    return Goal(residual, (unit_relation(q0), unit_relation(q1)))


@identity(
    "interp-slerp-geodesic",
    "interp",
    r"\texttt{slerp}\bigl(1, q(n, 2\Omega); t\bigr) = q(n, 2t\Omega)"
    r"\text{ on the library's kernel: the angle grows linearly in } t",
    "trig",
    subs={T: U / OMEGA},
    covers=("slerp",),
)
def _():
    one = Quaternion(sp.Integer(1), 0, 0, 0)
    q1 = Quaternion.from_axis_angle(list(W), 2 * OMEGA)
    got = kernel_slerp(one, q1, T, flip=False, small=False, omega=OMEGA)
    return [tidy_roots(x) for x in (got - Quaternion.from_axis_angle(list(W), 2 * T * OMEGA))
            .components()]  # fmt: skip


@identity(
    "interp-slerp-left-invariant",
    "interp",
    r"|p| = 1 \Rightarrow p \cdot \operatorname{slerp}(q_0, q_1; t) = "
    r"\operatorname{slerp}(p q_0, p q_1; t)\text{: } (p q_0) \cdot (p q_1) = q_0 \cdot q_1"
    r"\text{ keeps } \Omega \text{, and the blend commutes with } p",
    "groebner",
    covers=("slerp",),
)
def _():
    p, q0, q1 = (Quaternion(*sp.symbols(f"a{k} b{k} c{k} d{k}")) for k in "pxy")
    w0, w1 = sp.symbols("w_0 w_1")  # the two weights, functions of Ω and t only
    blend = p * (w0 * q0 + w1 * q1) - (w0 * (p * q0) + w1 * (p * q1))
    return Goal([blend, (p * q0).dot(p * q1) - q0.dot(q1)], (unit_relation(p),))


@identity(
    "interp-lerp-not-orthogonal",
    "interp",
    r"\tfrac12\bigl(I + R_z(\pi)\bigr) \text{ is singular: lerping matrices leaves the rotations}",
    "exact",
)
def _():
    from .. import rot_z

    mid = (sp.eye(3) + rot_z(sp.pi)) / 2
    return [mid.det() == 0, mid.T * mid != sp.eye(3)]


# --- matrix_to_euler, proved on its kernel by symbolic round trip ------------------------

ALL_SEQUENCES = tuple(s for axes in SEQUENCES for s in (axes, axes.upper()))


def _euler_round_trip(seq: str, lock: str):
    from ..euler import _euler_angles, _parse, _plan

    q = quat()
    axes, extrinsic = _parse(seq)
    plan = _plan(axes, extrinsic)
    if lock != "none":
        # the quaternions at the lock: the two half-angle parts of the undefined angle
        # vanish (two linear equations, solved for two components)
        (p0, p1, p2, p3), _ = _half_angle_parts(q.components(), plan)
        zero = (p2, p3) if lock == "d" else (p0, p1)
        unknowns: list = []
        for z in zero:  # each equation solved for a component of its own
            unknowns.append([x for x in q.components() if z.has(x) and x not in unknowns][-1])
        (solution,) = sp.solve(zero, unknowns, dict=True)
        q = Quaternion(*(x.subs(solution) for x in q.components()))
    *angles, _ = _euler_angles(SP, plan, extrinsic, *q.components(), lock=lock)
    R = euler_to_matrix(angles, seq)
    target = q.conjugation_matrix()[1:, 1:]
    # one variable per square root: the same radicand, written two ways, is one root
    residual = (R - target).applyfunc(lambda e: tidy_roots(sp.expand_trig(e)))
    return Goal(residual, (unit_relation(q),))


for _seq in ALL_SEQUENCES:
    identity(
        f"euler-round-trip-{_seq}",
        "euler",
        rf"\texttt{{euler_to_matrix}}(\texttt{{matrix_to_euler}}(R(q), \texttt{{'{_seq}'}}))"
        r" = R(q),\ |q| = 1 \text{, away from the lock}",
        "trig",
        covers=("matrix_to_euler", "euler_to_matrix"),
    )(lambda s=_seq: _euler_round_trip(s, "none"))
    for _lock, _where in (("d", "first"), ("s", "second")):
        identity(
            f"euler-lock-{_lock}-{_seq}",
            "euler",
            rf"\text{{at the {_where} lock of }} \texttt{{'{_seq}'}}"
            r"\text{, with the third angle } 0: "
            r"\texttt{euler_to_matrix}(\texttt{matrix_to_euler}(R(q))) = R(q)",
            "trig",
            covers=("matrix_to_euler",),
        )(lambda s=_seq, k=_lock: _euler_round_trip(s, k))
