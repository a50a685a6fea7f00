import math

import numpy as np
import pytest
import sympy as sp
from conftest import SEED, random_unit_quaternions, same_up_to_sign
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation, Slerp

import rotations as rot
from rotations import Quaternion

# --- integrate_angular_velocity -------------------------------------------------------------


def scipy_integrate(q0, omega, dt, frame):
    r = Rotation.from_quat(q0, scalar_first=True)
    out = [r]
    dts = np.broadcast_to(dt, len(omega))
    for w, h in zip(omega, dts, strict=True):
        step = Rotation.from_rotvec(w * h)
        r = step * r if frame == "space" else r * step
        out.append(r)
    return Rotation.concatenate(out)


@pytest.mark.parametrize("frame", ["space", "body"])
def test_integration_matches_scipy(rng, frame):
    q0 = random_unit_quaternions(rng, 1)[0]
    omega = rng.normal(size=(300, 3)) * 3
    for dt in (0.01, rng.uniform(0.001, 0.1, 300)):
        path = rot.integrate_angular_velocity(Quaternion(*q0), omega, dt, frame)
        ref = scipy_integrate(q0, omega, dt, frame)
        assert path.shape == (301,)
        assert np.abs(path.to_matrix() - ref.as_matrix()).max() < 1e-13
        assert np.allclose(path.norm(), 1, atol=1e-15)
        assert path[0] == Quaternion(*q0)


def test_integration_of_a_constant_velocity_is_exact():
    omega = np.array([0.3, -1.2, 2.0])
    n, dt = 10_000, 1e-3
    q0 = Quaternion.from_axis_angle([1, 1, 0], 0.4)
    path = rot.integrate_angular_velocity(q0, np.tile(omega, (n, 1)), dt)
    exact = Quaternion.from_rotvec(omega * n * dt) * q0
    assert same_up_to_sign(path[-1].to_array(), exact.to_array(), atol=1e-13)
    # the body frame turns about the body axis: q0 exp(ω T / 2)
    body = rot.integrate_angular_velocity(q0, np.tile(omega, (n, 1)), dt, "body")
    assert same_up_to_sign(
        body[-1].to_array(), (q0 * Quaternion.from_rotvec(omega * n * dt)).to_array(), atol=1e-13
    )
    # a first-order step with renormalisation drifts: its angle per step is 2 atan(|ω| dt / 2)
    q = q0
    for _ in range(n):
        q = (q + 0.5 * Quaternion(0, *(omega * dt)) * q).normalized()
    drift = rot.angle_between(q, exact)
    per_step = abs(2 * math.atan(np.linalg.norm(omega) * dt / 2) - np.linalg.norm(omega) * dt)
    assert math.isclose(drift, n * per_step, rel_tol=1e-3)


def test_integration_batches_and_shapes(rng):
    q0 = Quaternion.from_array(random_unit_quaternions(rng, 4))
    omega = rng.normal(size=(50, 4, 3))
    path = rot.integrate_angular_velocity(q0, omega, 0.02)
    assert path.shape == (51, 4)
    for k in range(4):
        one = rot.integrate_angular_velocity(q0[k], omega[:, k], 0.02)
        assert np.allclose(path[:, k].to_array(), one.to_array(), atol=1e-14)
    # one start, a batch of velocity histories
    many = rot.integrate_angular_velocity(Quaternion.identity(), rng.normal(size=(10, 3, 3)), 0.1)
    assert many.shape == (11, 3)
    # no steps: just the start; a non-unit start is normalised
    assert rot.integrate_angular_velocity(2 * Quaternion.identity(), np.zeros((0, 3)), 0.1) == (
        Quaternion.from_array([[1.0, 0, 0, 0]])
    )


def test_integration_of_long_histories_is_accurate():
    rng = np.random.default_rng(SEED)
    omega = rng.normal(size=(100_000, 3))
    path = rot.integrate_angular_velocity(Quaternion.identity(), omega, 1e-3, "body")
    # the prefix products agree with products formed one after the other
    steps = Quaternion.from_rotvec(omega[:1000] * 1e-3)
    seq = [Quaternion.identity()]
    for k in range(1000):
        seq.append(seq[-1] * steps[k])
    assert np.allclose(path[:1001].to_array(), np.array([s.to_array() for s in seq]), atol=1e-14)
    assert abs(path[-1].norm() - 1) < 1e-15


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: rot.integrate_angular_velocity(Quaternion(), [0, 0, 1], 0.1), r"\(n, 3\)"),
        (
            lambda: rot.integrate_angular_velocity(Quaternion(), [[0, 0]], 0.1),
            r"shape \(\.\.\., 3\)",
        ),
        (lambda: rot.integrate_angular_velocity(Quaternion(), [[0, 0, 1]], 0.0), "positive"),
        (lambda: rot.integrate_angular_velocity(Quaternion(), [[0, 0, 1]], -1), "positive"),
        (
            lambda: rot.integrate_angular_velocity(Quaternion(), [[0, 0, 1]] * 2, [1, 2, 3]),
            r"\(2,\)",
        ),
        (lambda: rot.integrate_angular_velocity(Quaternion(), [[0, np.nan, 1]], 0.1), "NaN"),
        (lambda: rot.integrate_angular_velocity(Quaternion(), [[0, 0, 1]], np.inf), "NaN or inf"),
        (lambda: rot.integrate_angular_velocity(Quaternion(0, 0, 0, 0), [[0, 0, 1]], 0.1), "zero"),
        (lambda: rot.integrate_angular_velocity(Quaternion(), [[0, 0, 1]], 0.1, "world"), "frame"),
        (
            lambda: rot.integrate_angular_velocity(
                Quaternion(*sp.symbols("a b c d")), [[0, 0, 1]], 0.1
            ),
            "numeric",
        ),
    ],
)
def test_integration_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# --- interpolate ---------------------------------------------------------------------------


@pytest.fixture
def keys(rng):
    times = np.array([0.0, 0.5, 2.0, 2.2, 4.0, 7.0])
    return times, Quaternion.from_array(random_unit_quaternions(rng, 6))


def test_piecewise_slerp_matches_scipy(keys):
    times, q = keys
    t = np.concatenate([np.linspace(0, 7, 401), times])
    ours = rot.interpolate(times, q, t)
    ref = Slerp(times, Rotation.from_quat(q.to_array(), scalar_first=True))(t)
    assert ours.shape == t.shape
    assert np.abs(ours.to_matrix() - ref.as_matrix()).max() < 1e-14
    one = rot.interpolate(times, q, 3.1)
    ref_one = Slerp(times, Rotation.from_quat(q.to_array(), scalar_first=True))(3.1)
    assert one.shape == () and np.allclose(one.to_matrix(), ref_one.as_matrix(), atol=1e-14)
    # the keys themselves, up to sign
    assert same_up_to_sign(rot.interpolate(times, q, times).to_array(), q.to_array(), atol=1e-15)


def test_slerp_keys_with_flipped_signs_and_antipodal_keys(keys):
    times, q = keys
    x = q.to_array()
    flipped = Quaternion.from_array(x * np.array([1, -1, 1, -1, -1, 1])[:, None])
    t = np.linspace(0, 7, 101)
    assert np.allclose(
        rot.interpolate(times, flipped, t).to_matrix(),
        rot.interpolate(times, q, t).to_matrix(),
        atol=1e-14,
    )
    # k and -k are the same rotation: the path stands still between them
    still = Quaternion.from_array(np.stack([x[0], -x[0], x[1]]))
    path = rot.interpolate([0, 1, 2], still, np.linspace(0, 1, 11))
    ref = Slerp([0, 1, 2], Rotation.from_quat(still.to_array(), scalar_first=True))(
        np.linspace(0, 1, 11)
    )
    assert np.allclose(path.to_matrix(), ref.as_matrix(), atol=1e-15)
    assert np.allclose(path.to_matrix(), q[0].to_matrix(), atol=1e-15)


def test_slerp_turns_at_constant_speed_on_each_segment(keys):
    times, q = keys
    t = np.linspace(2.2, 4.0, 19)
    path = rot.interpolate(times, q, t)
    steps = rot.angle_between(path[:-1], path[1:])
    assert np.ptp(steps) < 1e-13


def body_velocity(times, q, t, method, eps=1e-6):
    """2 log(q(t)* q(t + eps)) / eps: the body angular velocity, one-sided."""
    a, b = rot.interpolate(times, q, [t, t + eps], method)
    return 2 * (a.conj() * b).log().to_array()[1:] / eps


def test_squad_passes_through_the_keys_and_is_c1(keys):
    times, q = keys
    assert same_up_to_sign(
        rot.interpolate(times, q, times, "squad").to_array(), q.to_array(), atol=1e-14
    )
    eps = 1e-6
    for k in range(1, len(times) - 1):
        left = body_velocity(times, q, times[k] - eps, "squad", eps)
        right = body_velocity(times, q, times[k], "squad", eps)
        assert np.abs(left - right).max() < 1e-4 * (1 + np.abs(left).max())
        # piecewise slerp jumps at the same key
        left_s = body_velocity(times, q, times[k] - eps, "slerp", eps)
        right_s = body_velocity(times, q, times[k], "slerp", eps)
        assert np.abs(left_s - right_s).max() > 0.05


def shoemake_squad(q, h_values):
    """Shoemake's uniform squad, written with scipy: the reference for equally spaced keys."""
    R = Rotation.from_quat(q, scalar_first=True)
    x = R.as_quat(scalar_first=True)
    for i in range(1, len(x)):  # the short way
        if x[i] @ x[i - 1] < 0:
            x[i] = -x[i]

    def log(p):  # the pure quaternion log of a unit quaternion (scalar first), as a 3-vector
        return Rotation.from_quat(p, scalar_first=True).as_rotvec() / 2 * np.sign(p[0] or 1)

    def mul(p, r):
        return (
            Rotation.from_quat(p, scalar_first=True) * Rotation.from_quat(r, scalar_first=True)
        ).as_quat(scalar_first=True)

    def conj(p):
        return p * np.array([1, -1, -1, -1])

    def expo(v):
        return Rotation.from_rotvec(2 * v).as_quat(scalar_first=True)

    def slerp(p, r, h):
        return Slerp([0, 1], Rotation.from_quat(np.stack([p, r]), scalar_first=True))(h).as_quat(
            scalar_first=True
        )

    s = [x[0]]
    for i in range(1, len(x) - 1):
        s.append(
            mul(x[i], expo(-(log(mul(conj(x[i]), x[i + 1])) + log(mul(conj(x[i]), x[i - 1]))) / 4))
        )
    s.append(x[-1])
    out = []
    for i, h in h_values:
        out.append(slerp(slerp(x[i], x[i + 1], h), slerp(s[i], s[i + 1], h), 2 * h * (1 - h)))
    return np.array(out)


def test_squad_with_equal_spacing_is_shoemakes(rng):
    q = Quaternion.from_array(random_unit_quaternions(rng, 5))
    times = np.arange(5.0)
    h_values = [(i, h) for i in range(4) for h in (0.1, 0.37, 0.5, 0.8)]
    t = np.array([i + h for i, h in h_values])
    ours = rot.interpolate(times, q, t, "squad")
    ref = shoemake_squad(q.to_array(), h_values)
    assert same_up_to_sign(ours.to_array(), ref, atol=1e-13)


def test_squad_with_two_keys_is_slerp(rng):
    q = Quaternion.from_array(random_unit_quaternions(rng, 2))
    t = np.linspace(0, 3, 31)
    squad = rot.interpolate([0, 3], q, t, "squad")
    assert np.allclose(squad.to_matrix(), rot.interpolate([0, 3], q, t).to_matrix(), atol=1e-14)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda q: rot.interpolate([0, 1, 1], q, 0.5), "strictly increasing"),
        (lambda q: rot.interpolate([0, 2, 1], q, 0.5), "strictly increasing"),
        (lambda q: rot.interpolate([0], q[:1], 0.0), "at least two"),
        (lambda q: rot.interpolate([0, 1], q, 0.5), "shape"),
        (lambda q: rot.interpolate([[0, 1, 2]], q, 0.5), "one-dimensional"),
        (lambda q: rot.interpolate([0, 1, 2], q, 2.5), r"lie in \[0.0, 2.0\]"),
        (lambda q: rot.interpolate([0, 1, 2], q, -1e-9), r"lie in"),
        (lambda q: rot.interpolate([0, 1, 2], q, np.nan), "NaN"),
        (lambda q: rot.interpolate([0, np.inf, 2], q, 0.5), "NaN or inf"),
        (lambda q: rot.interpolate([0, 1, 2], q, 0.5, "cubic"), "method"),
        (
            lambda q: rot.interpolate([0, 1, 2], Quaternion.from_array(np.zeros((3, 4))), 0.5),
            "zero",
        ),
    ],
)
def test_interpolate_bad_input(call, message):
    q = Quaternion.from_array(random_unit_quaternions(np.random.default_rng(1), 3))
    with pytest.raises(ValueError, match=message):
        call(q)


def test_interpolate_takes_quaternions():
    with pytest.raises(TypeError, match="Quaternion"):
        rot.interpolate([0, 1], np.eye(4)[:2], 0.5)


@settings(derandomize=True, max_examples=50, deadline=None)
@given(st.lists(st.floats(0.01, 5), min_size=2, max_size=6), st.integers(0, 2**32 - 1))
def test_property_paths_pass_through_the_keys(gaps, seed):
    times = np.cumsum(gaps)
    q = Quaternion.from_array(random_unit_quaternions(np.random.default_rng(seed), len(times)))
    for method in ("slerp", "squad"):
        at_keys = rot.interpolate(times, q, times, method).to_array()
        assert same_up_to_sign(at_keys, q.to_array(), atol=1e-12)
