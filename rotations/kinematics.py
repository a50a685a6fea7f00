r"""Rotations in time: integrating an angular velocity, and paths through several keys.

An orientation :math:`q(t)` turning with angular velocity :math:`\omega` (a vector in the fixed
frame, radians per second) obeys

.. math:: \dot q = \tfrac12\, \omega\, q \quad\text{(space frame)}, \qquad
          \dot q = \tfrac12\, q\, \Omega \quad\text{(body frame, } \Omega = R^\mathsf{T}\omega),

with :math:`\omega` and :math:`\Omega` read as pure quaternions. For an angular velocity held
constant over a step :math:`\Delta t` the solution is exact:
:math:`q(t + \Delta t) = \exp(\tfrac12 \omega \Delta t)\, q(t)`, and
:math:`\exp(\tfrac12 \omega\Delta t)` is the quaternion of the rotation vector
:math:`\omega \Delta t`. The catalogue proves both equations and this solution on the
library's kernels.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._backend import _power_of_two_scale, as_finite, blocked, flat, kernel_errors, trailing_shape
from .expmap import XNP, _exp, _log, _power, _rotvec_quaternion, run
from .quaternion import Quaternion, _hamilton

__all__ = ["integrate_angular_velocity", "interpolate"]

FRAMES = ("space", "body")
METHODS = ("slerp", "squad")


# --- kernels -------------------------------------------------------------------------------


def _geodesic(xp, a0, b0, c0, d0, a1, b1, c1, d1, h, real=None) -> tuple:
    r""":math:`p\, (p^* r)^h`: the great arc from the unit p (h = 0) to the unit r (h = 1)."""
    rel = _hamilton(xp, a0, -b0, -c0, -d0, a1, b1, c1, d1)
    return _hamilton(xp, a0, b0, c0, d0, *_power(xp, *rel, h, real))


def _squad(xp, *x) -> tuple:
    r"""Shoemake's squad on one segment: the arcs k₀ → k₁ and s₀ → s₁, blended by 2h(1 − h).

    ``x`` holds k₀, k₁, s₀, s₁ (four components each) and h.
    """
    k0, k1, s0, s1, h = x[0:4], x[4:8], x[8:12], x[12:16], x[16]
    outer = _geodesic(xp, *k0, *k1, h)
    inner = _geodesic(xp, *s0, *s1, h)
    return _geodesic(xp, *outer, *inner, 2 * h * (1 - h))


# --- helpers -------------------------------------------------------------------------------


def _cumulative(P: tuple, later_on_left: bool) -> tuple:
    """Prefix products along axis 0 (log₂ n rounds of batched Hamilton products).

    ``later_on_left``: the k-th result is P_k ⋯ P_1 P_0; else P_0 P_1 ⋯ P_k.
    """
    out = [x.copy() for x in P]
    n, off = len(out[0]), 1
    while off < n:
        hi, lo = [x[off:] for x in out], [x[: n - off] for x in out]
        new = _hamilton(XNP, *hi, *lo) if later_on_left else _hamilton(XNP, *lo, *hi)
        for x, y in zip(out, new, strict=True):
            x[off:] = y
        off *= 2
    return tuple(out)


def _unit_components(q: Quaternion, name: str) -> tuple:
    if not isinstance(q, Quaternion):
        raise TypeError(f"{name} must be a Quaternion, got {type(q).__name__}")
    if q.symbolic:
        raise ValueError(f"{name} must be numeric: this function integrates numbers")
    return q.normalized().components()


# --- public functions ------------------------------------------------------------------------


def integrate_angular_velocity(
    q0: Quaternion, omega: ArrayLike, dt: ArrayLike, frame: str = "space"
) -> Quaternion:
    r"""The orientations :math:`q_0, q_1, \dots, q_n` under angular velocities held for ``dt`` each.

    Step :math:`k` turns by the rotation vector :math:`\omega_k \Delta t_k`, exactly:

    .. math:: q_{k+1} = \exp\bigl(\tfrac12 \omega_k \Delta t_k\bigr)\, q_k \quad
              \text{(space frame)}, \qquad
              q_{k+1} = q_k \exp\bigl(\tfrac12 \omega_k \Delta t_k\bigr) \quad
              \text{(body frame: a gyroscope)},

    which solves :math:`\dot q = \tfrac12 \omega q` (resp. :math:`\dot q = \tfrac12 q \omega`)
    exactly for an angular velocity constant over each step: there is no truncation error,
    and :math:`|q_k| = 1` holds to rounding, without renormalisation. The products are formed
    in :math:`\lceil\log_2 n\rceil` rounds of batched Hamilton products (a prefix product), so
    rounding errors grow with :math:`\log n`, not :math:`n`; the results are normalised.

    Parameters
    ----------
    q0 : Quaternion
        The start orientation (nonzero; normalised), single or a batch of shape ``S``.
    omega : array_like, shape (n, ..., 3)
        The angular velocity of each step, radians per unit time: in the fixed frame for
        ``frame="space"``, in the body frame for ``frame="body"``. Dimensions after the first
        broadcast against ``S``.
    dt : float or array_like, shape (n,)
        The duration of each step, positive.
    frame : {"space", "body"}

    Returns
    -------
    Quaternion
        Shape ``(n + 1, ...)``: ``q0`` first, then the orientation after each step.

    Raises
    ------
    ValueError
        For a wrong shape, non-finite input, a nonpositive ``dt``, an unknown ``frame``, or a
        zero or symbolic ``q0``.

    Examples
    --------
    A quarter turn about z in 100 steps:

    >>> from rotations import Quaternion
    >>> path = integrate_angular_velocity(Quaternion.identity(), [[0, 0, np.pi / 2]] * 100, 0.01)
    >>> path.shape, path[-1].to_array().round(12)
    ((101,), array([0.70710678, 0.        , 0.        , 0.70710678]))
    """
    if frame not in FRAMES:
        raise ValueError(f"frame must be 'space' or 'body', got {frame!r}")
    start = _unit_components(q0, "q0")
    w = as_finite(omega, "omega")
    trailing_shape(w, (3,), "omega")
    if w.ndim < 2:
        raise ValueError(
            f"omega must have shape (n, 3): one angular velocity per step, got {w.shape}"
        )
    n = w.shape[0]
    step = as_finite(dt, "dt")
    if step.ndim > 1 or (step.ndim == 1 and step.shape != (n,)):
        raise ValueError(
            f"dt must be a number or have shape ({n},), one per step, got {step.shape}"
        )
    if np.any(step <= 0):
        raise ValueError("dt must be positive: a step lasts a positive time")
    batch = np.broadcast_shapes(q0.shape, w.shape[1:-1])
    try:
        with kernel_errors(over="raise"):
            rv = w * step.reshape((-1,) + (1,) * (w.ndim - 1)) if step.ndim else w * float(step)
    except FloatingPointError:  # only an overflow raises in this state
        raise ValueError(
            "a step omega * dt overflows the floating-point range (about 1.8e308), and so "
            "does the length of its rotation vector; take shorter steps"
        ) from None
    rv = np.broadcast_to(rv, (n, *batch, 3))
    first = [np.broadcast_to(c, batch) for c in start]
    if n == 0:
        return Quaternion._new(*(np.asarray(c)[None].copy() for c in first), False)
    steps = run(_rotvec_quaternion, [rv[..., k] for k in range(3)], (n, *batch), 4)
    with kernel_errors():  # the kernels' state, not the caller's
        P = _cumulative(tuple(x.reshape(n, -1) for x in steps), frame == "space")
        q = tuple(flat(c, batch)[None] for c in first)
        prod = _hamilton(XNP, *P, *q) if frame == "space" else _hamilton(XNP, *q, *P)
    comps = [np.concatenate([x, y]).reshape((n + 1, *batch)) for x, y in zip(q, prod, strict=True)]
    return Quaternion._new(*comps, False).normalized()


def _keys(times, keys) -> tuple[np.ndarray, np.ndarray]:
    """Validated times and unit keys (4, n), each key's sign chosen to be the short way from
    the one before."""
    T = as_finite(times, "times")
    if T.ndim != 1:
        raise ValueError(f"times must be one-dimensional, got shape {T.shape}")
    if len(T) < 2:
        raise ValueError(f"a path needs at least two keys, got {len(T)}")
    with kernel_errors():
        steps, span = np.diff(T), T[-1] - T[0]
    if not np.all(steps > 0):
        raise ValueError("times must be strictly increasing")
    if not (np.isfinite(steps).all() and np.isfinite(span)):
        raise ValueError(
            "the time between keys overflows the floating-point range (about 1.8e308); "
            "shift or rescale the times"
        )

    if not isinstance(keys, Quaternion):
        raise TypeError(f"keys must be a Quaternion batch, got {type(keys).__name__}")
    if keys.shape != T.shape:
        raise ValueError(f"keys must have the shape {T.shape} of times, got {keys.shape}")
    K = np.stack(_unit_components(keys, "keys"))
    dots = np.einsum("ij,ij->j", K[:, :-1], K[:, 1:])
    signs = np.cumprod(np.concatenate([[1.0], np.where(dots < 0, -1.0, 1.0)]))
    return T, K * signs


def interpolate(
    times: ArrayLike, keys: Quaternion, t: ArrayLike, method: str = "slerp"
) -> Quaternion:
    r"""A path of rotations through the keys: piecewise slerp, or squad (C¹ through the keys).

    Each key is first given the sign nearer to the one before (the same rotation), so that
    every segment turns the short way. On the segment :math:`[t_i, t_{i+1}]`, with
    :math:`h = (t - t_i)/(t_{i+1} - t_i)`:

    ``"slerp"``
        :math:`q(t) = k_i (k_i^* k_{i+1})^h`: constant angular velocity on each segment, with a
        jump at each key (the same path as scipy's ``Slerp``).
    ``"squad"``
        :math:`q(t) = \operatorname{slerp}\bigl(\operatorname{slerp}(k_i, k_{i+1}; h),
        \operatorname{slerp}(a_i, b_{i+1}; h); 2h(1-h)\bigr)`, Shoemake's spherical quadrangle,
        with control points :math:`a_i = k_i \exp\bigl(\tfrac12(\Delta t_i\, \tau_i - L_i)\bigr)`
        and :math:`b_{i+1} = k_{i+1} \exp\bigl(\tfrac12(L_i - \Delta t_i\, \tau_{i+1})\bigr)`,
        where :math:`L_i = \log(k_i^* k_{i+1})`, :math:`\Delta t_i = t_{i+1} - t_i` and
        :math:`\tau_i` is the weighted mean of the neighbouring :math:`L / \Delta t` (the
        three-point derivative; :math:`L_0/\Delta t_0` and :math:`L_{n-2}/\Delta t_{n-2}` at
        the ends). Then the body angular velocity :math:`2 q^* \dot q` equals
        :math:`2\tau_i` on both sides of key :math:`i`: the path is C¹ in time. For equally
        spaced times these are Shoemake's control points
        :math:`k_i \exp\bigl(-\tfrac14(\log(k_i^* k_{i+1}) + \log(k_i^* k_{i-1}))\bigr)`.

    Parameters
    ----------
    times : array_like, shape (n,)
        Strictly increasing times of the keys, n ≥ 2.
    keys : Quaternion, shape (n,)
        Nonzero quaternions (normalised).
    t : float or array_like
        Times in ``[times[0], times[-1]]``.
    method : {"slerp", "squad"}

    Returns
    -------
    Quaternion
        Unit quaternions of the shape of ``t``. At a key time the result is the key, up to
        sign.

    Raises
    ------
    ValueError
        For fewer than two keys, times that are not strictly increasing or whose differences
        overflow (squad: steps that differ by more than 1e300), a ``t`` outside the times, an
        unknown method, or bad shapes.

    Examples
    --------
    >>> from rotations import Quaternion
    >>> keys = Quaternion.from_axis_angle([0, 0, 1], np.array([0.0, 1.0, 3.0]))
    >>> path = interpolate([0, 1, 2], keys, [0.5, 1.5])
    >>> path.to_axis_angle()[1].round(12)
    array([0.5, 2. ])
    """
    if method not in METHODS:
        raise ValueError(f"method must be 'slerp' or 'squad', got {method!r}")
    T, K = _keys(times, keys)
    tt = as_finite(t, "t")
    if np.any(tt < T[0]) or np.any(tt > T[-1]):
        raise ValueError(f"t must lie in [{T[0]}, {T[-1]}], the times of the first and last keys")
    n = len(T)
    i = np.clip(np.searchsorted(T, tt, side="right") - 1, 0, n - 2)
    with kernel_errors():  # a time step that underflows is harmless, as in the kernels
        h = (tt - T[i]) / (T[i + 1] - T[i])
    if method == "slerp":
        comps = [*K[:, i], *K[:, i + 1], h]
        return Quaternion._new(*run(_geodesic, comps, tt.shape, 4), False)
    A, B = _control_points(T, K)
    comps = [*K[:, i], *K[:, i + 1], *A[:, i], *B[:, i], h]
    if tt.shape == ():
        return Quaternion._new(*run(_squad, comps, (), 4), False)
    ins = [flat(c, tt.shape) for c in comps]
    out = blocked(lambda *x: _squad(XNP, *x), ins, 4, True, tt.shape)
    return Quaternion._new(out[0], out[1], out[2], out[3], False)


def _control_points(T: np.ndarray, K: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Squad's control points: a_i leaving key i, b_{i+1} arriving at key i + 1; (4, n − 1)."""
    with kernel_errors():  # the kernels' state, not the caller's
        dt = np.diff(T)
        spread = dt.max() / dt.min()
        if spread > 1e300:  # the ratios of neighbouring steps would overflow or underflow
            raise ValueError("squad: the steps between keys differ by more than 1e300")
        # they do not change when every step is scaled alike: by the power of two that brings the
        # longest to [1/2, 1), so that L / dt cannot overflow for steps below 1e-308
        dt = dt * _power_of_two_scale(dt.max())
        rel = _hamilton(XNP, K[0, :-1], -K[1, :-1], -K[2, :-1], -K[3, :-1], *K[:, 1:])
        L = np.stack(_log(XNP, *rel)[1:])  # (3, n − 1): the half rotation vectors of the segments
        V = L / dt
        tau = np.empty((3, len(T)))
        tau[:, 0], tau[:, -1] = V[:, 0], V[:, -1]
        tau[:, 1:-1] = (dt[1:] * V[:, :-1] + dt[:-1] * V[:, 1:]) / (dt[:-1] + dt[1:])
        zero = np.zeros(len(dt))
        out = (dt * tau[:, :-1] - L) / 2
        into = (L - dt * tau[:, 1:]) / 2
        A = np.stack(_hamilton(XNP, *K[:, :-1], *_exp(XNP, zero, *out)))
        B = np.stack(_hamilton(XNP, *K[:, 1:], *_exp(XNP, zero, *into)))
        return A, B
