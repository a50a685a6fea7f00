"""Section 1.2 of the notes: axis and angle, and why a matrix hides them."""

import sympy as sp

from .. import axis_angle_to_matrix, rot_x, rot_y, rot_z
from ._core import identity, rows_and_columns

S = "1.2"
theta = sp.Symbol("theta")
# the kernel works from sin(θ/2) and cos(θ/2): θ = 2u makes every angle a multiple of u
HALF = {theta: 2 * sp.Symbol("u")}
W = sp.Matrix(sp.symbols("w1 w2 w3"))  # any nonzero axis; the library normalises it


def unit(w: sp.Matrix) -> sp.Matrix:
    return w / sp.sqrt(w.dot(w))


def cross_matrix(n: sp.Matrix) -> sp.Matrix:
    r"""The matrix :math:`[n]_\times` with :math:`[n]_\times v = n \times v`."""
    return sp.Matrix([[0, -n[2], n[1]], [n[2], 0, -n[0]], [-n[1], n[0], 0]])


@identity(
    "1.2-ry-fixes-y", S, r"R_y(\theta)\,(0, 1, 0)^\mathsf{T} = (0, 1, 0)^\mathsf{T}", "expand"
)
def _():
    e = sp.Matrix([0, 1, 0])
    return rot_y(theta) * e - e


@identity(
    "1.2-rodrigues-principal",
    S,
    r"\text{Rodrigues about } e_x, e_y, e_z \text{ gives } R_x, R_y, R_z",
    "trig",
    subs=HALF,
    covers=("axis_angle_to_matrix",),
)
def _():
    return [
        axis_angle_to_matrix(list(e), theta) - f(theta)
        for e, f in zip(sp.eye(3).columnspace(), (rot_x, rot_y, rot_z), strict=True)
    ]


@identity(
    "1.2-rodrigues-formula",
    S,
    r"\texttt{axis_angle_to_matrix}(n, \theta) = I + \sin\theta\,[n]_\times "
    r"+ (1 - \cos\theta)[n]_\times^2",
    "trig",
    subs=HALF,
    covers=("axis_angle_to_matrix",),
)
def _():
    n = unit(W)
    K = cross_matrix(n)
    return axis_angle_to_matrix(list(W), theta) - (
        sp.eye(3) + sp.sin(theta) * K + (1 - sp.cos(theta)) * K * K
    )


@identity(
    "1.2-rodrigues-geometric",
    S,
    r"R v = (n \cdot v) n + \cos\theta\,(v - (n \cdot v) n) + \sin\theta\,(n \times v)",
    "trig",
    subs=HALF,
    covers=("axis_angle_to_matrix",),
)
def _():
    n = unit(W)
    v = sp.Matrix(sp.symbols("v1 v2 v3"))
    along = n.dot(v) * n
    turned = along + sp.cos(theta) * (v - along) + sp.sin(theta) * n.cross(v)
    return axis_angle_to_matrix(list(W), theta) * v - turned


@identity(
    "1.2-rodrigues-rotation",
    S,
    r"R(n, \theta)^\mathsf{T} R(n, \theta) = I,\ \det R(n, \theta) = 1",
    "trig",
    subs=HALF,
    covers=("axis_angle_to_matrix",),
)
def _():
    return rows_and_columns(axis_angle_to_matrix(list(W), theta))


@identity(
    "1.2-axis-eigenvector",
    S,
    r"R(n, \theta)\, n = n",
    "trig",
    subs=HALF,
    covers=("axis_angle_to_matrix",),
)
def _():
    return axis_angle_to_matrix(list(W), theta) * W - W


@identity(
    "1.2-trace",
    S,
    r"\operatorname{tr} R(n, \theta) = 1 + 2\cos\theta",
    "trig",
    subs=HALF,
    covers=("axis_angle_to_matrix",),
)
def _():
    return axis_angle_to_matrix(list(W), theta).trace() - (1 + 2 * sp.cos(theta))


@identity(
    "1.2-antisymmetric-part",
    S,
    r"R - R^\mathsf{T} = 2\sin\theta\,[n]_\times",
    "trig",
    subs=HALF,
    covers=("axis_angle_to_matrix",),
)
def _():
    R = axis_angle_to_matrix(list(W), theta)
    return R - R.T - 2 * sp.sin(theta) * cross_matrix(unit(W))
