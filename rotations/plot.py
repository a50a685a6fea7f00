"""Figures for the chapters. Each function returns a :class:`matplotlib.figure.Figure`.

The drawings use the library itself: every turned point is computed with
:mod:`rotations`, so a figure can never show a convention the code does not follow.
"""

from __future__ import annotations

import math
import re

import numpy as np

try:
    import matplotlib  # noqa: F401  (every figure below draws with it)
except ImportError as exc:  # pragma: no cover - depends on the environment
    raise ImportError(
        "rotations.plot draws with matplotlib, which is not installed. Install the plot "
        "extra: pip install 'rotations[plot]' (or, in a clone of the repository, "
        "pip install -e '.[plot]')"
    ) from exc

from .axis_angle import axis_angle_to_matrix
from .matrices import plane_rotation, rot_x, rot_y, rot_z

__all__ = [
    "axis_angle_explorer",
    "composition_order_figure",
    "euler_explorer",
    "frame_figure",
    "half_turns_figure",
    "quaternion_explorer",
    "drift_figure",
    "frame_animation",
    "interpolation_figure",
    "double_cover_figure",
    "operation_counts_figure",
    "plane_rotation_figure",
    "principal_axes_figure",
    "right_hand_rule_figure",
]

_COLORS = ("tab:red", "tab:green", "tab:blue")
# an asymmetric "F" shape, so that a turn or a mirror image is obvious
_F = np.array([[0, 0, 0], [0, 0, 1], [0.6, 0, 1], [0, 0, 1], [0, 0, 0.55], [0.4, 0, 0.55]])


def _pyplot():
    import matplotlib.pyplot as plt

    return plt


def _done(fig):
    """Close the figure in pyplot's registry, so a notebook shows it once, as the result."""
    _pyplot().close(fig)
    return fig


def _axes3d(ax, lim: float = 1.1, title: str = "") -> None:
    ax.set_xlim(-lim, lim)
    ax.set_ylim(-lim, lim)
    ax.set_zlim(-lim, lim)
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_zlabel("z")
    ax.set_box_aspect((1, 1, 1))
    ax.set_title(title)


def _frame(ax, R, alpha: float = 1.0, labels: bool = True, lw: float = 2.5) -> None:
    for k in range(3):
        col = R[:, k]
        ax.quiver(0, 0, 0, *col, color=_COLORS[k], alpha=alpha, lw=lw, arrow_length_ratio=0.12)
        if labels:
            ax.text(*(1.12 * col), rf"$R\,e_{k + 1}$", color=_COLORS[k])


def plane_rotation_figure(theta: float = math.pi / 6):
    """The plane rotation acting on the two unit vectors and on an "F" shape."""
    plt = _pyplot()
    R = plane_rotation(theta)
    fig, ax = plt.subplots(figsize=(5, 5))
    shape = _F[:, [0, 2]].T
    ax.plot(*shape, color="0.6", lw=3, label="before")
    ax.plot(*(R @ shape), color="tab:purple", lw=3, label=r"after $R(\theta)$")
    for k, name in enumerate(("(1, 0)", "(0, 1)")):
        e = np.eye(2)[:, k]
        ax.annotate(
            "", R @ e, (0, 0), arrowprops={"arrowstyle": "->", "color": _COLORS[k], "lw": 2}
        )
        ax.annotate("", e, (0, 0), arrowprops={"arrowstyle": "->", "color": "0.6", "lw": 1})
        ax.text(*(1.08 * e), name, color="0.4")
        ax.text(*(1.1 * (R @ e)), rf"$R(\theta)\,{name}$", color=_COLORS[k])
    arc = np.linspace(0, theta, 30)
    ax.plot(0.3 * np.cos(arc), 0.3 * np.sin(arc), color="k", lw=1)
    ax.text(0.33 * math.cos(theta / 2), 0.33 * math.sin(theta / 2), r"$\theta$")
    ax.set_aspect("equal")
    ax.set_xlim(-1.1, 1.4)
    ax.set_ylim(-0.3, 1.4)
    ax.axhline(0, color="0.85", lw=0.8)
    ax.axvline(0, color="0.85", lw=0.8)
    ax.legend(loc="upper right")
    return _done(fig)


def principal_axes_figure(theta: float = math.pi / 4):
    """The three principal axes before (faint) and after a turn about x, y and z."""
    plt = _pyplot()
    fig = plt.figure(figsize=(12, 4.2))
    for n, (f, name) in enumerate(((rot_x, "x"), (rot_y, "y"), (rot_z, "z"))):
        ax = fig.add_subplot(1, 3, n + 1, projection="3d")
        _frame(ax, np.eye(3), alpha=0.25, labels=False, lw=1.5)
        _frame(ax, f(theta))
        _axes3d(ax, title=rf"$R_{name}(\theta)$, $\theta = {math.degrees(theta):.0f}°$")
    fig.tight_layout()
    return _done(fig)


def composition_order_figure():
    """An "F" turned by a quarter turn about x and one about z, in both orders."""
    plt = _pyplot()
    q = math.pi / 2
    cases = ((rot_z(q) @ rot_x(q), r"$R_z R_x$: x first, then z"),
             (rot_x(q) @ rot_z(q), r"$R_x R_z$: z first, then x"))  # fmt: skip
    fig = plt.figure(figsize=(9, 4.5))
    for n, (R, title) in enumerate(cases):
        ax = fig.add_subplot(1, 2, n + 1, projection="3d")
        ax.plot(*_F.T, color="0.7", lw=3)
        ax.plot(*(R @ _F.T), color="tab:purple", lw=4)
        _frame(ax, np.eye(3), alpha=0.3, labels=False, lw=1)
        _axes3d(ax, title=title)
    fig.tight_layout()
    return _done(fig)


def right_hand_rule_figure(axis=(1.0, 1.0, 1.0), vector=(1.0, 0.0, 0.0)):
    """A vector turned about ``axis`` by growing positive angles: the right-hand rule."""
    plt = _pyplot()
    n = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    v = np.asarray(vector, dtype=float)
    fig = plt.figure(figsize=(5.5, 5.5))
    ax = fig.add_subplot(projection="3d")
    ax.quiver(0, 0, 0, *(1.3 * n), color="k", lw=2.5, arrow_length_ratio=0.1)
    ax.text(*(1.3 * n + [0.0, -0.55, 0.3]), r"$n$ (thumb)")
    angles = np.linspace(0, 2 * math.pi, 100)
    path = np.einsum("kij,j->ki", axis_angle_to_matrix(n, angles), v)
    ax.plot(*path.T, color="tab:orange", lw=1.5)
    for t in (0.0, 1.4, 2.8):
        w = axis_angle_to_matrix(n, t) @ v
        ax.quiver(0, 0, 0, *w, color="tab:blue", alpha=0.4 + 0.2 * t / 1.4, lw=2,
                  arrow_length_ratio=0.1)  # fmt: skip
        ax.text(*(1.08 * w), rf"$\theta = {t:.1f}$", color="tab:blue")
    mid = path[12]
    step = path[14] - path[12]
    ax.quiver(*mid, *(3 * step), color="tab:orange", lw=2.5, arrow_length_ratio=0.6)
    _axes3d(ax, lim=1.2, title="positive angles turn the way the fingers curl")
    # look from the side of the tip of n, about 35° off the axis: the circle shows as an
    # ellipse turning counter-clockwise, and the axis is still seen as an arrow
    elev, azim = _view_near(n, 35.0)
    ax.view_init(elev=elev, azim=azim)
    return _done(fig)


def _view_near(n, degrees: float) -> tuple[float, float]:
    """Elevation and azimuth of a viewing direction ``degrees`` away from the unit vector n."""
    n = np.asarray(n, dtype=float)
    side = np.cross(n, [0.0, 0.0, 1.0])
    if np.linalg.norm(side) < 1e-9:
        side = np.array([1.0, 0.0, 0.0])
    side /= np.linalg.norm(side)
    t = math.radians(degrees)
    view = math.cos(t) * n + math.sin(t) * side  # tilted sideways, not upwards
    elev = math.degrees(math.asin(max(-1.0, min(1.0, view[2]))))
    azim = math.degrees(math.atan2(view[1], view[0]))
    return elev, azim


def double_cover_figure(theta: float = 2 * math.pi / 3):
    """The half-angle circle: q at θ/2 and -q at θ/2 + π give the same rotation."""
    plt = _pyplot()
    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4.8))
    t = np.linspace(0, 2 * math.pi, 200)
    ax.plot(np.cos(t), np.sin(t), color="0.8")
    h = theta / 2
    for point, label, color in ((h, r"$q$", "tab:blue"), (h + math.pi, r"$-q$", "tab:red")):
        ax.plot([0, math.cos(point)], [0, math.sin(point)], color=color, lw=2)
        ax.plot(math.cos(point), math.sin(point), "o", color=color, ms=9)
        ax.text(1.12 * math.cos(point), 1.12 * math.sin(point), label, color=color, fontsize=14)
    ax.set_xlabel(r"real part $q_0$")
    ax.set_ylabel(r"signed component $\vec q \cdot n$ along the axis $n$")
    ax.text(0.35 * math.cos(h / 2), 0.35 * math.sin(h / 2), r"$\theta/2$")
    ax.plot(0.25 * np.cos(np.linspace(0, h, 30)), 0.25 * np.sin(np.linspace(0, h, 30)), color="k",
            lw=1)  # fmt: skip
    ax.set_title(r"$q = (\cos\frac{\theta}{2}, \sin\frac{\theta}{2}\,n)$ and $-q$: opposite points")
    ax.set_aspect("equal")
    ax.set_xlim(-1.4, 1.4)
    ax.set_ylim(-1.4, 1.4)
    turn = np.linspace(0, 4 * math.pi, 400)
    bx.plot(turn, np.cos(turn / 2), label=r"$q_0 = \cos(\theta/2)$: period $4\pi$")
    bx.plot(turn, np.cos(turn), label=r"$\cos\theta$ (in the matrix): period $2\pi$")
    bx.axvline(2 * math.pi, color="0.6", ls="--")
    bx.set_xticks([0, math.pi, 2 * math.pi, 3 * math.pi, 4 * math.pi],
                  ["0", r"$\pi$", r"$2\pi$", r"$3\pi$", r"$4\pi$"])  # fmt: skip
    bx.set_xlabel(r"angle turned $\theta$")
    bx.set_title("a full turn brings the matrix back, but not the quaternion")
    bx.legend(loc="lower left")
    fig.tight_layout()
    return _done(fig)


def operation_counts_figure(quaternion: tuple[int, int], matrix: tuple[int, int]):
    """Bar chart of (multiplications, additions) for the two kinds of composition."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(6, 3.6))
    x = np.arange(2)
    ax.bar(x - 0.18, quaternion, 0.36, label="quaternion product", color="tab:blue")
    ax.bar(x + 0.18, matrix, 0.36, label="3×3 matrix product", color="tab:gray")
    for k in range(2):
        ax.text(x[k] - 0.18, quaternion[k] + 0.5, str(quaternion[k]), ha="center")
        ax.text(x[k] + 0.18, matrix[k] + 0.5, str(matrix[k]), ha="center")
    ax.set_xticks(x, ["multiplications", "additions"])
    ax.set_ylabel("operations per composition")
    ax.set_ylim(0, max(matrix) + 5)
    ax.legend()
    fig.tight_layout()
    return _done(fig)


def frame_animation(matrices, alt: str, labels=None, title: str = "", fps: int = 8):
    """An animation of the principal axes turned by each matrix in turn, as embedded HTML.

    The frames are PNG images inside the page (no network needed); ``alt`` describes the
    animation for readers who cannot see it and is set on the image element.
    """
    from IPython.display import HTML
    from matplotlib.animation import FuncAnimation

    plt = _pyplot()
    mats = np.asarray(matrices)
    fig = plt.figure(figsize=(3.6, 3.6), dpi=64)
    ax = fig.add_subplot(projection="3d")

    def draw(k: int):
        ax.cla()
        _frame(ax, np.eye(3), alpha=0.2, labels=False, lw=1)
        _frame(ax, mats[k])
        _axes3d(ax, title=labels[k] if labels is not None else title)
        ax.set_xticks([])
        ax.set_yticks([])
        ax.set_zticks([])

    anim = FuncAnimation(fig, draw, frames=len(mats), interval=1000 / fps)
    html = anim.to_jshtml(fps=fps, embed_frames=True, default_mode="loop")
    plt.close(fig)
    # matplotlib links Font Awesome 4 from a CDN for the buttons; the book's theme ships Font
    # Awesome already, and a page must not fetch anything from outside
    html = re.sub(r'<link rel="stylesheet"\s+href="https?://[^"]*"\s*>', "", html)
    safe = alt.replace('"', "&quot;")
    return HTML(html.replace("<img id=", f'<img alt="{safe}" id=', 1))


def interpolation_figure(q0, q1, steps: int = 41):
    """Angle travelled and orthogonality error along slerp, nlerp and the lerp of matrices."""
    from .quaternion import Quaternion, slerp

    plt = _pyplot()
    t = np.linspace(0.0, 1.0, steps)
    s_path = slerp(q0, q1, t)
    a0, a1 = q0.normalized().to_array(), q1.normalized().to_array()
    if a0 @ a1 < 0:
        a1 = -a1
    n_path = Quaternion.from_array((1 - t)[:, None] * a0 + t[:, None] * a1)
    R0, R1 = q0.to_matrix(), q1.to_matrix()
    lerped = (1 - t)[:, None, None] * R0 + t[:, None, None] * R1

    def travelled(path):
        rel = Quaternion.from_array(np.broadcast_to(q0.to_array(), (steps, 4))).conj() * path
        return np.degrees(rel.to_axis_angle()[1])

    fig, (ax, bx) = plt.subplots(1, 2, figsize=(11, 4))
    ax.plot(t, travelled(s_path), label="slerp", lw=2)
    ax.plot(t, travelled(n_path), "--", label="nlerp (normalised lerp)")
    ax.set_xlabel("t")
    ax.set_ylabel("angle turned from the start (degrees)")
    ax.set_title("slerp turns at constant speed")
    ax.legend()
    err = np.abs(np.einsum("kji,kjl->kil", lerped, lerped) - np.eye(3)).max(axis=(1, 2))
    bx.plot(t, err, color="tab:red", label=r"lerp of matrices: max $|R^TR - I|$")
    bx.plot(t, np.linalg.det(lerped), color="tab:gray", label=r"lerp of matrices: $\det R$")
    bx.set_xlabel("t")
    bx.set_title("lerping matrices leaves the rotations")
    bx.legend()
    fig.tight_layout()
    return _done(fig)


def drift_figure(steps, curves: dict):
    """Orthogonality error against the number of products, one curve per method (log scale)."""
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    for label, values in curves.items():
        ax.semilogy(steps, np.maximum(values, 1e-17), label=label)
    ax.set_xlabel("number of compositions")
    ax.set_ylabel(r"max $|R^TR - I|$")
    ax.legend()
    fig.tight_layout()
    return _done(fig)


def frame_figure(R, title: str = ""):
    """The principal axes (faint) and their images under ``R`` (bold): one still frame."""
    plt = _pyplot()
    fig = plt.figure(figsize=(4.2, 4.2))
    ax = fig.add_subplot(projection="3d")
    _frame(ax, np.eye(3), alpha=0.2, labels=False, lw=1)
    _frame(ax, np.asarray(R))
    _axes3d(ax, title=title)
    return _done(fig)


def half_turns_figure(theta: float = 2 * math.pi / 3, v=(1.0, 0.0, 0.7)):
    r"""Conjugation as two half turns: :math:`v_\perp \to q v_\perp \to q v_\perp q^*`.

    The axis is :math:`n = e_z`. Left, in space: :math:`v = v_\parallel + v_\perp`, the
    part :math:`v_\parallel` along the axis that conjugation keeps, and the perpendicular
    part turned by :math:`\theta/2` by the left factor and by another :math:`\theta/2` by the
    right factor. Right, the plane perpendicular to :math:`n` seen from the tip of
    :math:`n`. Every point is computed with :class:`~rotations.Quaternion` products.
    """
    from .quaternion import Quaternion

    plt = _pyplot()
    n = np.array([0.0, 0.0, 1.0])
    v = np.asarray(v, dtype=float)
    q = Quaternion.from_axis_angle(n, theta)
    v_par = (v @ n) * n
    v_perp = v - v_par
    left = q * Quaternion(0.0, *v_perp)  # q v⊥: still a vector, since n ⊥ v⊥
    both = left * q.conj()  # q v⊥ q*
    image = q * Quaternion(0.0, *v) * q.conj()  # q v q* = v∥ + q v⊥ q*
    half = np.array([left.b, left.c, left.d])
    full = np.array([both.b, both.c, both.d])
    turned = np.array([image.b, image.c, image.d])

    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1, projection="3d")
    ax.quiver(0, 0, 0, *(1.25 * n), color="k", lw=2, arrow_length_ratio=0.08)
    ax.text(*(1.3 * n), r"$n$")
    ring = np.linspace(0, 2 * math.pi, 100)
    radius = np.linalg.norm(v_perp)
    for height in (0.0, v @ n):
        ax.plot(radius * np.cos(ring), radius * np.sin(ring), np.full_like(ring, height),
                color="0.85", lw=1)  # fmt: skip
    ax.quiver(0, 0, 0, *v, color="0.45", lw=2, arrow_length_ratio=0.08)
    ax.text(*(1.08 * v), r"$v$", color="0.3")
    ax.quiver(0, 0, 0, *turned, color="tab:orange", lw=2.5, arrow_length_ratio=0.08)
    ax.text(*(1.08 * turned), r"$q v q^*$", color="tab:orange")
    ax.plot(*np.stack([v_par, v]).T, ls=":", color="0.45")
    ax.plot(*np.stack([v_par, turned]).T, ls=":", color="tab:orange")
    for w, color, name in ((v_perp, "tab:blue", r"$v_\perp$"), (half, "tab:purple", r"$q v_\perp$"),
                           (full, "tab:red", r"$q v_\perp q^*$")):  # fmt: skip
        ax.quiver(0, 0, 0, *w, color=color, lw=2, arrow_length_ratio=0.1)
        ax.text(*(1.12 * w), name, color=color)
    _axes3d(ax, lim=1.1, title=r"$q v q^* = v_\parallel + q v_\perp q^*$")
    ax.view_init(elev=28, azim=-30)
    ax.set_xticks([])
    ax.set_yticks([])
    ax.set_zticks([])

    bx = fig.add_subplot(1, 2, 2)
    bx.plot(radius * np.cos(ring), radius * np.sin(ring), color="0.85", lw=1)
    start = math.atan2(v_perp[1], v_perp[0])
    for w, color, name in ((v_perp, "tab:blue", r"$v_\perp$"), (half, "tab:purple", r"$q v_\perp$"),
                           (full, "tab:red", r"$q v_\perp q^*$")):  # fmt: skip
        bx.annotate("", w[:2], (0, 0), arrowprops={"arrowstyle": "->", "color": color, "lw": 2})
        bx.text(*(1.1 * w[:2]), name, color=color, ha="center")
    for k, (label, r) in enumerate(((r"left factor $q$: $\theta/2$", 0.35),
                                    (r"right factor $q^*$: $\theta/2$", 0.55))):  # fmt: skip
        arc = np.linspace(start + k * theta / 2, start + (k + 1) * theta / 2, 30)
        bx.plot(r * np.cos(arc), r * np.sin(arc), color="k", lw=1)
        mid = arc[len(arc) // 2]
        bx.text((r + 0.05) * math.cos(mid), (r + 0.05) * math.sin(mid), label, fontsize=9)
    bx.set_aspect("equal")
    bx.set_xlim(-1.3, 1.3)
    bx.set_ylim(-1.3, 1.3)
    bx.set_xticks([])
    bx.set_yticks([])
    bx.set_title(
        rf"the plane $\perp n$ seen from the tip of $n$; $\theta = {math.degrees(theta):.0f}°$"
    )
    fig.tight_layout()
    return _done(fig)


def _explorer(sliders: dict, draw):
    """Sliders that redraw a frame: live in Jupyter (ipywidgets), nothing on a static page."""
    import ipywidgets as widgets
    from IPython.display import display

    out = widgets.Output()

    def update(**values):
        with out:
            out.clear_output(wait=True)
            fig, text = draw(**values)
            display(fig)
            print(text)

    box = widgets.interactive(update, **sliders)
    return widgets.VBox([box, out])


def euler_explorer(seq: str = "xyz"):
    """Three sliders for the Euler angles of ``seq`` (degrees) moving a frame."""
    import ipywidgets as widgets

    from .euler import euler_to_matrix

    def slider(name):
        return widgets.FloatSlider(value=0.0, min=-180, max=180, step=1, description=name)

    def draw(first, second, third):
        angles = np.radians([first, second, third])
        R = euler_to_matrix(angles, seq)
        return frame_figure(R, f"'{seq}' ({first:.0f}°, {second:.0f}°, {third:.0f}°)"), R.round(3)

    return _explorer({"first": slider("first"), "second": slider("second"),
                      "third": slider("third")}, draw)  # fmt: skip


def quaternion_explorer():
    """Four sliders for the components of q; the frame shows the rotation of q / |q|."""
    import ipywidgets as widgets

    from .quaternion import Quaternion

    def slider(name, value):
        return widgets.FloatSlider(value=value, min=-1, max=1, step=0.01, description=name)

    def draw(a, b, c, d):
        q = Quaternion(a, b, c, d)
        if q.norm() < 1e-9:
            return frame_figure(np.eye(3), "q = 0 is no rotation"), "choose a nonzero q"
        axis, angle = q.to_axis_angle()
        text = f"|q| = {q.norm():.3f}; axis {axis.round(3)}, angle {np.degrees(angle):.1f}°"
        return frame_figure(q.to_matrix(), f"q = ({a:.2f}, {b:.2f}, {c:.2f}, {d:.2f})"), text

    return _explorer({"a": slider("a", 1.0), "b": slider("b", 0.0), "c": slider("c", 0.0),
                      "d": slider("d", 0.0)}, draw)  # fmt: skip


def axis_angle_explorer():
    """Sliders for an axis (three components) and an angle (degrees)."""
    import ipywidgets as widgets

    from .axis_angle import axis_angle_to_matrix

    def slider(name, value, low, high):
        return widgets.FloatSlider(value=value, min=low, max=high, step=0.01, description=name)

    def draw(n1, n2, n3, angle):
        if n1 * n1 + n2 * n2 + n3 * n3 < 1e-12:
            return frame_figure(np.eye(3), "the zero vector is no axis"), "choose a nonzero axis"
        R = axis_angle_to_matrix([n1, n2, n3], np.radians(angle))
        return frame_figure(R, f"{angle:.0f}° about ({n1:.2f}, {n2:.2f}, {n3:.2f})"), R.round(3)

    return _explorer({"n1": slider("n1", 1.0, -1, 1), "n2": slider("n2", 1.0, -1, 1),
                      "n3": slider("n3", 1.0, -1, 1),
                      "angle": slider("angle", 60.0, -180, 180)}, draw)  # fmt: skip
