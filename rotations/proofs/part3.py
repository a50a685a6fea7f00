r"""Part III: the exponential map, angular velocity and many rotations, on their own kernels.

Every build runs a kernel of :mod:`rotations.expmap`, :mod:`rotations.kinematics` or
:mod:`rotations.many` on sympy symbols (the namespace ``XSP``), with each branch named, and
hands the result to the checker. Two exact rewritings prepare the results of kernels that
divide by a length or take an angle:

- every radicand is written over one denominator and factored, so that sympy evaluates
  :math:`\sqrt{4\varphi^2 B / B} = 2|\varphi|` (``tidy``);
- :math:`|\operatorname{atan2}(y, x)| = \operatorname{atan2}(y, x)` for :math:`y \ge 0`,
  since atan2 then lies in :math:`[0, \pi]`.

sympy itself evaluates :math:`\cos\operatorname{atan2}(y, x) = x/\sqrt{x^2+y^2}` and
:math:`\sin\operatorname{atan2}(y, x) = y/\sqrt{x^2+y^2}`, exact for :math:`(x, y) \ne 0`.
Where an angle is multiplied by a free exponent :math:`t`, the angle becomes a symbol
:math:`\varphi` with exactly these two relations.
"""

import functools

import sympy as sp

from .. import axis_angle_to_matrix
from ..expmap import (
    XSP,
    _angle_between,
    _exp,
    _log,
    _power,
    _quaternion_rotvec,
    _rotvec_matrix,
    _rotvec_quaternion,
)
from ..kinematics import _geodesic, _squad
from ..many import _davenport, _outer, _shoemake
from ..quaternion import Quaternion, _hamilton, _matrix_entries, _normalized
from ._core import Goal, identity, public_names

a, b, c, d = Q = sp.symbols("a b c d", real=True)
W = sp.symbols("w1 w2 w3", real=True)
B = W[0] ** 2 + W[1] ** 2 + W[2] ** 2  # |w|²
N = sp.sqrt(a * a + b * b + c * c + d * d)  # |q|
S = sp.sqrt(b * b + c * c + d * d)  # |q⃗|
t, u, h = sp.symbols("t u h", real=True)
phi = sp.Symbol("phi", nonnegative=True)
ONE = (sp.Integer(1), sp.Integer(0), sp.Integer(0), sp.Integer(0))


def covers(*names: str) -> tuple:
    """The names among ``names`` that the table of what is proved lists as public."""
    public = set(public_names())
    return tuple(n for n in names if n in public)


@functools.cache  # the same few radicands come back in many identities
def _canonical(base):
    num, den = sp.fraction(sp.cancel(sp.together(base)))
    return sp.factor(sp.expand(num)) / sp.factor(sp.expand(den))


def tidy(e):
    """The two exact rewritings of the module docstring, applied to an expression."""
    e = sp.sympify(e).replace(
        lambda x: x.is_Pow and x.exp.is_Rational and x.exp.q == 2,
        lambda x: _canonical(x.base) ** x.exp,
    )
    return e.replace(
        lambda x: (
            isinstance(x, sp.Abs)
            and isinstance(x.args[0], sp.atan2)
            and x.args[0].args[0].is_nonnegative
        ),
        lambda x: x.args[0],
    )


def tidied(entries) -> list:
    return [tidy(x) for x in entries]


def skew(w) -> sp.Matrix:
    return sp.Matrix([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])


def angle_symbol(exprs, y, x):
    r"""``atan2(y, x)`` replaced by :math:`\varphi`, with :math:`\cos\varphi \sqrt{x^2+y^2} = x`
    and :math:`\sin\varphi \sqrt{x^2+y^2} = y`: the exact relations of atan2."""
    r = sp.sqrt(x * x + y * y)
    out = [sp.sympify(e).xreplace({sp.atan2(y, x): phi}) for e in exprs]
    return out, [sp.Eq(sp.cos(phi) * r, x), sp.Eq(sp.sin(phi) * r, y)]


# --- the exponential map ---------------------------------------------------------------------
E = "expmap"


@identity(
    "expmap-exp-of-pure-is-rotvec",
    E,
    r"\exp\bigl(\tfrac12 (0, v)\bigr) = \texttt{from\_rotvec}(v) = "
    r"\bigl(\cos\tfrac\theta2, \tfrac{\sin(\theta/2)}{\theta} v\bigr),\ \theta = |v| > 0",
    "cancel",
    covers=covers("Quaternion.exp", "Quaternion.from_rotvec"),
)
def _():
    half = [w / 2 for w in W]
    return [
        x - y
        for x, y in zip(
            tidied(_exp(XSP, 0, *half, real=False)),
            tidied(_rotvec_quaternion(XSP, *W, zero=False)),
            strict=True,
        )
    ]


@identity(
    "expmap-rotvec-is-axis-angle",
    E,
    r"\texttt{from\_rotvec}(v) = q(v/|v|, |v|) \text{ (\texttt{from\_axis\_angle}) for } v \ne 0",
    "cancel",
    covers=covers("Quaternion.from_rotvec"),
)
def _():
    mine = tidied(_rotvec_quaternion(XSP, *W, zero=False))
    theirs = Quaternion.from_axis_angle(list(W), sp.sqrt(B)).components()
    return [x - tidy(y) for x, y in zip(mine, theirs, strict=True)]


@identity(
    "expmap-rotvec-zero-branch",
    E,
    r"\texttt{from\_rotvec}(0) = 1, \text{ the limit of the main branch: }"
    r"\lim_{\theta\to0} \tfrac{2\sin(\theta/2)}{\theta} = 1",
    "exact",
    covers=covers("Quaternion.from_rotvec"),
)
def _():
    theta = sp.Symbol("theta", positive=True)
    at_zero = _rotvec_quaternion(XSP, sp.Integer(0), sp.Integer(0), sp.Integer(0), zero=True)
    main = _rotvec_quaternion(XSP, theta, sp.Integer(0), sp.Integer(0), zero=False)[1] / theta
    return [tuple(at_zero) == ONE, sp.limit(2 * main, theta, 0) == 1]


def _rotvec_round_trip(negative: bool) -> list:
    rv = _quaternion_rotvec(XSP, *Q, negative=negative, real=False)
    back = tidied(_rotvec_quaternion(XSP, *tidied(rv), zero=False))
    sign = -1 if negative else 1
    return [tidy(x - sign * y / N) for x, y in zip(back, Q, strict=True)]


@identity(
    "expmap-rotvec-round-trip",
    E,
    r"q \ne 0,\ \vec q \ne 0:\ \texttt{from\_rotvec}(\texttt{q.to\_rotvec()}) = q/|q| "
    r"\text{ (branch } a \ge 0\text{)}",
    "trig",
    covers=covers("Quaternion.to_rotvec", "Quaternion.from_rotvec"),
)
def _():
    return _rotvec_round_trip(False)


@identity(
    "expmap-rotvec-round-trip-negative",
    E,
    r"a < 0,\ \vec q \ne 0:\ \texttt{from\_rotvec}(\texttt{q.to\_rotvec()}) = -q/|q| "
    r"\text{, the same rotation (branch } a < 0\text{)}",
    "trig",
    covers=covers("Quaternion.to_rotvec"),
)
def _():
    return _rotvec_round_trip(True)


@identity(
    "expmap-rotvec-round-trip-real",
    E,
    r"\vec q = 0,\ a \ne 0:\ \texttt{q.to\_rotvec()} = 0 \text{ and } "
    r"\texttt{from\_rotvec}(0) = 1 = \pm q/|q|",
    "expand",
    covers=covers("Quaternion.to_rotvec"),
)
def _():
    out = []
    x = sp.Symbol("x", positive=True)
    for value, sign in ((x, 1), (-x, -1)):
        rv = _quaternion_rotvec(XSP, value, 0, 0, 0, negative=sign < 0, real=True)
        back = _rotvec_quaternion(XSP, *rv, zero=True)
        q = (value, 0, 0, 0)
        out += list(rv) + [y - sign * z / sp.sqrt(value**2) for y, z in zip(back, q, strict=True)]
    return out


@identity(
    "expmap-rotvec-angle",
    E,
    r"|\texttt{q.to\_rotvec()}| = 2\operatorname{atan2}(|\vec q|, |a|) \text{ (both branches)}",
    "cancel",
    covers=covers("Quaternion.to_rotvec", "matrix_to_rotvec"),
)
def _():
    out = []
    for negative, aa in ((False, a), (True, -a)):
        rv = tidied(_quaternion_rotvec(XSP, *Q, negative=negative, real=False))
        out.append(sum(x * x for x in rv) - 4 * sp.atan2(S, aa) ** 2)
    return out


@identity(
    "expmap-rotvec-matrix-round-trip",
    E,
    r"\texttt{rotvec\_to\_matrix}(\texttt{q.to\_rotvec()}) = R(q) \text{ for } q \ne 0,"
    r"\ \vec q \ne 0 \text{ (both sign branches)}",
    "trig",
    covers=covers("matrix_to_rotvec", "rotvec_to_matrix"),
)
def _():
    # _rotvec_matrix is _matrix_entries after _rotvec_quaternion; the exact rewriting is
    # applied to the quaternion in between
    out = []
    R = Quaternion(*Q).to_matrix()
    for negative in (False, True):
        rv = tidied(_quaternion_rotvec(XSP, *Q, negative=negative, real=False))
        M = _matrix_entries(XSP, *tidied(_rotvec_quaternion(XSP, *rv, zero=False)))
        out += [tidy(x - y) for x, y in zip(M, R, strict=True)]
    return out


THETA_HALF = sp.Symbol("psi")  # θ/2 where θ = |w|: the relation 4 ψ² = |w|² (either root)


@identity(
    "expmap-rodrigues",
    E,
    r"\texttt{rotvec\_to\_matrix}(v) = I + \sin\theta\,[n]_\times + (1 - \cos\theta)[n]_\times^2"
    r",\ v = \theta n,\ \theta > 0",
    "trig",
    covers=covers("rotvec_to_matrix"),
)
def _():
    R = tidied(_rotvec_matrix(XSP, *W, zero=False))
    rodrigues = axis_angle_to_matrix(list(W), sp.sqrt(B))
    res = [
        (x - tidy(y)).subs(sp.sqrt(B), 2 * THETA_HALF) for x, y in zip(R, rodrigues, strict=True)
    ]
    return Goal(res, [4 * THETA_HALF**2 - B])


@identity(
    "expmap-matrix-exponential",
    E,
    r"R(\theta) = I + \sin\theta\,[n]_\times + (1 - \cos\theta)[n]_\times^2 \text{ solves }"
    r" \tfrac{dR}{d\theta} = [n]_\times R,\ R(0) = I"
    r" \text{ (the equation whose one solution is } e^{\theta [n]_\times})",
    "trig",
    subs={sp.Symbol("theta", real=True): 2 * THETA_HALF},
    covers=covers("rotvec_to_matrix", "axis_angle_to_matrix"),
)
def _():
    theta = sp.Symbol("theta", real=True)
    R = axis_angle_to_matrix(list(W), theta)
    n = [w / sp.sqrt(B) for w in W]
    return [R.diff(theta) - skew(n) * R, R.subs(theta, 0) - sp.eye(3)]


@identity(
    "expmap-exp-log",
    E,
    r"\exp(\log q) = q \text{ for } q \ne 0 \text{ (both branches: } \vec q \ne 0\text{; }"
    r"\vec q = 0,\ a > 0)",
    "trig",
    covers=covers("Quaternion.exp", "Quaternion.log"),
)
def _():
    main = tidied(_exp(XSP, *tidied(_log(XSP, *Q, real=False)), real=False))
    x = sp.Symbol("x", positive=True)
    real = _exp(XSP, *_log(XSP, x, 0, 0, 0, real=True), real=True)
    return [m - y for m, y in zip(main, Q, strict=True)] + [
        r - y for r, y in zip(real, (x, 0, 0, 0), strict=True)
    ]


@identity(
    "expmap-exp-ode",
    E,
    r"E(t) = \exp(t q) \text{ solves } \dot E = q E,\ E(0) = 1 \text{ (the equation whose one"
    r" solution is } \textstyle\sum_k t^k q^k/k!\text{), for } \vec q \ne 0",
    "trig",
    subs={t: u / S},
    covers=covers("Quaternion.exp"),
)
def _():
    tp = sp.Symbol("t", positive=True)
    Et = tidied(_exp(XSP, *(tp * x for x in Q), real=False))
    q = Quaternion(*Q)
    lhs = [sp.diff(x, tp) for x in Et]
    rhs = (q * Quaternion(*Et)).components()
    at_zero = _exp(XSP, *(sp.Integer(0),) * 4, real=True)
    return [(x - y).xreplace({tp: t}) for x, y in zip(lhs, rhs, strict=True)] + [
        x - y for x, y in zip(at_zero, ONE, strict=True)
    ]


@identity(
    "expmap-power-square",
    E,
    r"q^2 = q\,q \text{ and } q^{-1} = q^*/|q|^2 \text{ for the power kernel } "
    r"q^t = |q|^t(\cos t\varphi, \sin t\varphi\, \vec q/|\vec q|)",
    "cancel",
    covers=covers("Quaternion.__pow__"),
)
def _():
    q = Quaternion(*Q)
    out = []
    for k, ref in ((2, q * q), (-1, q.inverse()), (3, q * q * q)):
        got = [sp.expand_trig(x) for x in tidied(_power(XSP, *Q, sp.Integer(k), real=False))]
        out += [x - y for x, y in zip(got, ref.components(), strict=True)]
    return out


def _power_angle(exprs):
    return angle_symbol([tidy(e) for e in exprs], S, a)


@identity(
    "expmap-power-is-slerp",
    E,
    r"q^t = |q|^t\Bigl(\tfrac{\sin((1-t)\Omega)}{\sin\Omega} 1 + \tfrac{\sin t\Omega}{\sin\Omega}"
    r" \tfrac{q}{|q|}\Bigr),\ \Omega = \operatorname{atan2}(|\vec q|, a)"
    r"\text{: the power is slerp from 1 to } q/|q|",
    "trig",
    subs={t: u / phi},
    covers=covers("Quaternion.__pow__", "interpolate"),
)
def _():
    got, rels = _power_angle(_power(XSP, *Q, t, real=False))
    m = (a * a + b * b + c * c + d * d) ** (t / 2)
    w0, w1 = sp.sin((1 - t) * phi) / sp.sin(phi), sp.sin(t * phi) / sp.sin(phi)
    slerp = [m * (w0 * one + w1 * x / N) for one, x in zip(ONE, Q, strict=True)]
    return Goal([x - y for x, y in zip(got, slerp, strict=True)], rels)


@identity(
    "expmap-power-derivative",
    E,
    r"\tfrac{d}{dt} q^t = q^t \log q = (\log q)\, q^t \text{ for } \vec q \ne 0",
    "trig",
    subs={t: u / phi},
    covers=covers("Quaternion.__pow__", "Quaternion.log", "interpolate"),
)
def _():
    power = tidied(_power(XSP, *Q, t, real=False))
    log = Quaternion(*tidied(_log(XSP, *Q, real=False)))
    dq = [sp.diff(x, t) for x in power]
    right = (Quaternion(*power) * log).components()
    left = (log * Quaternion(*power)).components()
    res, rels = angle_symbol(
        [x - y for x, y in zip(dq, right, strict=True)]
        + [x - y for x, y in zip(dq, left, strict=True)],
        S,
        a,
    )
    return Goal(res, rels)


@identity(
    "expmap-geodesic-endpoints",
    E,
    r"\text{the interpolation kernel } p\,(p^* r)^h \text{ is } p \text{ at } h = 0 "
    r"\text{ and } r \text{ at } h = 1 \text{ (} |p| = 1,\ p^* r \ne 0\text{)}",
    "trig",
    covers=covers("interpolate"),
)
def _():
    p = sp.symbols("a0 b0 c0 d0", real=True)
    at0 = _geodesic(XSP, *p, *Q, sp.Integer(0), real=False)
    at1 = [tidy(sp.expand_trig(x)) for x in _geodesic(XSP, *p, *Q, sp.Integer(1), real=False)]
    unit = p[0] ** 2 + p[1] ** 2 + p[2] ** 2 + p[3] ** 2 - 1
    return Goal(
        [x - y for x, y in zip(at0, p, strict=True)] + [x - y for x, y in zip(at1, Q, strict=True)],
        [unit],
    )


@identity(
    "expmap-squad-keys",
    E,
    r"\operatorname{squad}(k_0, k_1, s_0, s_1; 0) = k_0 \text{ for all quaternions, and }"
    r" \operatorname{squad}(1, r, 1, 1; 1) = r\text{: the blend } 2h(1-h) \text{ vanishes at }"
    r" h = 0 \text{ and } h = 1",
    "trig",
    covers=covers("interpolate"),
)
def _():
    k0 = sp.symbols("a0 b0 c0 d0", real=True)
    s0, s1 = sp.symbols("a2 b2 c2 d2", real=True), sp.symbols("a3 b3 c3 d3", real=True)
    at0 = _squad(XSP, *k0, *Q, *s0, *s1, sp.Integer(0))
    # at h = 1 with the identity as the first key and as both control points (the blend then
    # compares the end of the outer arc with the identity), small enough to decide fast
    at1 = [tidy(sp.expand_trig(x)) for x in _squad(XSP, *ONE, *Q, *ONE, *ONE, sp.Integer(1))]
    return [x - y for x, y in zip(at0, k0, strict=True)] + [
        x - y for x, y in zip(at1, Q, strict=True)
    ]


@identity(
    "expmap-exp-pi-is-minus-one",
    E,
    r"\exp(\pi n) = -1 \text{ for every unit } n \text{: the log of a negative real is "
    r"ambiguous}",
    "cancel",
    covers=covers("Quaternion.log"),
)
def _():
    s_, w_ = sp.symbols("s w", real=True)
    den = 1 + s_**2 + w_**2
    n = (2 * s_ / den, 2 * w_ / den, (1 - s_**2 - w_**2) / den)  # every unit vector but -e_z
    out = []
    for vec in (n, (0, 0, -1)):
        got = tidied(_exp(XSP, sp.Integer(0), *(sp.pi * x for x in vec), real=False))
        out += [x + y for x, y in zip(got, ONE, strict=True)]
    return out


# --- angular velocity ------------------------------------------------------------------------
K = "kinematics"
DQ = sp.symbols("ad bd cd dd", real=True)  # the derivative of q


def _rate(R: sp.Matrix) -> sp.Matrix:
    """Ṙ along q̇ = DQ: the chain rule on the entries of R(q)."""
    return sum((R.diff(x) * dx for x, dx in zip(Q, DQ, strict=True)), sp.zeros(3, 3))


def _rates():
    q, dq = Quaternion(*Q), Quaternion(*DQ)
    R = q.to_matrix()
    n2 = sum(x * x for x in Q)
    space = (2 * dq * q.conj()).components()[1:]
    body = (2 * q.conj() * dq).components()[1:]
    return q, dq, R, n2, space, body


@identity(
    "kinematics-space",
    K,
    r"q(t) \ne 0,\ R = R(q/|q|):\ \dot R R^\mathsf{T} = [\omega]_\times \text{ with }"
    r" \omega = \operatorname{vec}(2 \dot q q^*) / |q|^2",
    "cancel",
    covers=covers("integrate_angular_velocity"),
)
def _():
    q, dq, R, n2, space, body = _rates()
    return _rate(R) * R.T - skew([w / n2 for w in space])


@identity(
    "kinematics-body",
    K,
    r"q(t) \ne 0:\ R^\mathsf{T} \dot R = [\Omega]_\times \text{ with }"
    r" \Omega = \operatorname{vec}(2 q^* \dot q) / |q|^2 \text{, and } \omega = R\,\Omega",
    "cancel",
    covers=covers("integrate_angular_velocity"),
)
def _():
    q, dq, R, n2, space, body = _rates()
    return [R.T * _rate(R) - skew([w / n2 for w in body]), q.rotate(list(body)) - sp.Matrix(space)]


@identity(
    "kinematics-unit-rate",
    K,
    r"|q(t)| = 1:\ 2\dot q q^* = (0, \omega),\ 2 q^* \dot q = (0, \Omega) \text{ are pure, and }"
    r" \dot q = \tfrac12 \omega\, q = \tfrac12 q\, \Omega",
    "groebner",
    covers=covers("integrate_angular_velocity"),
)
def _():
    q, dq, R, n2, space, body = _rates()
    half = sp.Rational(1, 2)
    from_space = (Quaternion(0, *space) * q * half).components()
    from_body = (q * Quaternion(0, *body) * half).components()
    unit = [n2 - 1, sum(x * y for x, y in zip(Q, DQ, strict=True))]  # |q|² = 1 and its rate
    return Goal(
        [(2 * dq * q.conj()).a, (2 * q.conj() * dq).a]
        + [x - y for x, y in zip(from_space, DQ, strict=True)]
        + [x - y for x, y in zip(from_body, DQ, strict=True)],
        unit,
    )


@identity(
    "kinematics-exact-step",
    K,
    r"E(t) = \texttt{from\_rotvec}(\omega t) \text{ solves } \dot E = \tfrac12 \omega E = "
    r"\tfrac12 E\, \omega,\ E(0) = 1 \text{ (the step of }"
    r" \texttt{integrate\_angular\_velocity})",
    "trig",
    subs={t: 2 * u / sp.sqrt(B)},
    covers=covers("integrate_angular_velocity"),
)
def _():
    tp = sp.Symbol("t", positive=True)
    Et = Quaternion(*tidied(_rotvec_quaternion(XSP, *(tp * w for w in W), zero=False)))
    dE = [sp.diff(x, tp) for x in Et.components()]
    w = Quaternion(0, *W)
    res = []
    for other in (w * Et, Et * w):
        res += [(x - y / 2).xreplace({tp: t}) for x, y in zip(dE, other.components(), strict=True)]
    at_zero = _rotvec_quaternion(XSP, *(sp.Integer(0),) * 3, zero=True)
    return res + [x - y for x, y in zip(at_zero, ONE, strict=True)]


@identity(
    "kinematics-first-order-norm",
    K,
    r"\bigl|(1 + \tfrac12 \omega\, \Delta t)\, q\bigr|^2 = "
    r"\bigl(1 + \tfrac14 |\omega|^2 \Delta t^2\bigr) |q|^2 \text{: the first-order step grows}",
    "expand",
)
def _():
    dt = sp.Symbol("Delta_t", real=True)
    q = Quaternion(*Q)
    step = (Quaternion(*ONE) + Quaternion(0, *W) * (dt / 2)) * q
    return step.norm_squared() - (1 + B * dt**2 / 4) * q.norm_squared()


@identity(
    "kinematics-first-order-angle",
    K,
    r"\frac{1 + \frac12 \omega \Delta t}{|1 + \frac12 \omega \Delta t|} = "
    r"q\bigl(\hat\omega,\ 2\arctan\tfrac{|\omega| \Delta t}{2}\bigr)"
    r"\text{: renormalised, it turns by } 2\arctan\tfrac{|\omega|\Delta t}2 "
    r"\text{ instead of } |\omega| \Delta t",
    "trig",
)
def _():
    dt = sp.Symbol("Delta_t", positive=True)
    step = _normalized(XSP, sp.Integer(1), *(w * dt / 2 for w in W))
    angle = 2 * sp.atan(sp.sqrt(B) * dt / 2)
    turn = Quaternion.from_axis_angle(list(W), angle).components()
    return [tidy(x - y) for x, y in zip(step, turn, strict=True)]


# --- many rotations --------------------------------------------------------------------------
M = "many"
P = sp.symbols("e f g k", real=True)  # a second quaternion p


def _chordal2(q, p) -> sp.Expr:
    D = Quaternion(*q).to_matrix() - Quaternion(*p).to_matrix()
    return sum(x * x for x in D)


@identity(
    "many-chordal-dot",
    M,
    r"q, p \ne 0:\ \lVert R(q) - R(p)\rVert_F^2 = 8\bigl(1 - (\hat q \cdot \hat p)^2\bigr)"
    r" = 8\bigl(1 - \hat p^\mathsf{T} (\hat q \hat q^\mathsf{T}) \hat p\bigr),\ "
    r"\hat q = q/|q|\text{: the loss of the mean}",
    "cancel",
    covers=covers("mean"),
)
def _():
    dot = sum(x * y for x, y in zip(Q, P, strict=True))
    nq, np_ = sum(x * x for x in Q), sum(x * x for x in P)
    outer = _outer(XSP, *Q)
    idx = [(i, j) for i in range(4) for j in range(i, 4)]
    form = sum((1 if i == j else 2) * e * P[i] * P[j] for e, (i, j) in zip(outer, idx, strict=True))
    return [_chordal2(Q, P) - 8 * (1 - dot**2 / (nq * np_)), form - dot**2 / nq]


@identity(
    "many-chordal-angle",
    M,
    r"\sin^2(\theta/2) = 1 - (\hat q \cdot \hat p)^2 \text{ for } "
    r"\theta = \texttt{angle\_between}(q, p) \text{ (both branches)}",
    "cancel",
    covers=covers("angle_between"),
)
def _():
    dot = sum(x * y for x, y in zip(Q, P, strict=True))
    nq, np_ = sum(x * x for x in Q), sum(x * x for x in P)
    out = []
    for negative in (False, True):
        (theta,) = _angle_between(XSP, *Q, *P, negative=negative)
        out.append(sp.sin(theta / 2) ** 2 - (1 - dot**2 / (nq * np_)))
    return out


@identity(
    "many-angle-between-is-relative-rotvec",
    M,
    r"\texttt{angle\_between}(q, p) = |(q^* p)\texttt{.to\_rotvec()}|"
    r" \text{ (both branches)}",
    "cancel",
    covers=covers("angle_between"),
)
def _():
    r = _hamilton(XSP, a, -b, -c, -d, *P)
    out = []
    for negative in (False, True):
        (theta,) = _angle_between(XSP, *Q, *P, negative=negative)
        rv = _quaternion_rotvec(XSP, *r, negative=negative, real=False)
        out.append(theta**2 - sum(x * x for x in rv))
    return out


@identity(
    "many-davenport",
    M,
    r"\textstyle\sum_{ij} R(q)_{ij} B_{ij} = q^\mathsf{T} K(B)\, q / |q|^2 \text{, so }"
    r"\sum w\, a^\mathsf{T} R(q) b = q^\mathsf{T} K q \text{ for unit } q"
    r",\ B = \sum w\, a b^\mathsf{T}",
    "cancel",
    covers=covers("align_vectors"),
)
def _():
    Bm = sp.Matrix(3, 3, sp.symbols("B11 B12 B13 B21 B22 B23 B31 B32 B33", real=True))
    Km = sp.Matrix(4, 4, _davenport(XSP, *Bm))
    q = sp.Matrix(Q)
    R = Quaternion(*Q).to_matrix()
    lhs = sum(R[i, j] * Bm[i, j] for i in range(3) for j in range(3))
    return [lhs - (q.T * Km * q)[0] / sum(x * x for x in Q), Km - Km.T]


U1 = sp.Symbol("u1", positive=True)
ALPHA, BETA = sp.symbols("alpha beta", real=True)


def _shoemake_of(u1, alpha, beta):
    """The kernel at u₂ = α/2π, u₃ = β/2π: the map in the angles it turns."""
    return _shoemake(XSP, u1, alpha / (2 * sp.pi), beta / (2 * sp.pi))


@identity(
    "many-shoemake-unit",
    M,
    r"|\texttt{random}(u_1, u_2, u_3)| = 1 \text{ (Shoemake's map)}",
    "trig",
    covers=covers("Quaternion.random"),
)
def _():
    return sum(x * x for x in _shoemake_of(U1, ALPHA, BETA)) - 1


@identity(
    "many-shoemake-uniform",
    M,
    r"\det(J^\mathsf{T} J) = \tfrac14 \text{ for } J = \partial q / \partial(u_1, \alpha, \beta)"
    r"\text{: Shoemake's map stretches every 3-volume by the same factor}",
    "trig",
    covers=covers("Quaternion.random"),
)
def _():
    q = sp.Matrix(_shoemake_of(U1, ALPHA, BETA))
    J = q.jacobian([U1, ALPHA, BETA])
    return (J.T * J).det() - sp.Rational(1, 4)
