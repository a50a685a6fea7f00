import math

import numpy as np
import pytest
import sympy as sp
from conftest import EDGE_ROTATIONS, SEED, random_unit_quaternions, same_up_to_sign
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import rotations as rot
from rotations import Quaternion, expmap

# the rotation angles where the exponential map most often goes wrong
HARD_ANGLES = {
    "zero": 0.0,
    "1e-300": 1e-300,
    "1e-12": 1e-12,
    "1e-8": 1e-8,
    "pi-minus-1e-8": math.pi - 1e-8,
    "pi": math.pi,
    "pi-plus-1e-8": math.pi + 1e-8,
    "2pi-minus-1e-8": 2 * math.pi - 1e-8,
    "3.5": 3.5,
}
AXES = np.array([[1.0, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [1, -2, 3], [-0.3, 0.4, -0.5]])
AXES /= np.linalg.norm(AXES, axis=1, keepdims=True)


def scipy_quat(q):
    return Rotation.from_quat(np.asarray(q), scalar_first=True)


@pytest.fixture(params=list(HARD_ANGLES), ids=list(HARD_ANGLES))
def hard_rotvecs(request):
    return AXES * HARD_ANGLES[request.param]


# --- rotation vectors --------------------------------------------------------------------


def test_from_rotvec_matches_scipy(rng):
    v = rng.normal(size=(2000, 3)) * rng.uniform(0, 4, size=(2000, 1))
    ours = Quaternion.from_rotvec(v).to_array()
    ref = Rotation.from_rotvec(v).as_quat(scalar_first=True)
    assert np.abs(ours - ref).max() <= 4e-16  # the same formula: no sign freedom
    assert np.allclose(Quaternion.from_rotvec(v[0]).to_array(), ref[0], atol=4e-16, rtol=0)


def test_from_rotvec_hard_cases(hard_rotvecs):
    ours = Quaternion.from_rotvec(hard_rotvecs).to_array()
    ref = Rotation.from_rotvec(hard_rotvecs).as_quat(scalar_first=True)
    assert np.allclose(ours, ref, atol=4e-16, rtol=0)
    # the vector part keeps its relative accuracy at tiny angles (no 0/0, no cancellation)
    theta = np.linalg.norm(hard_rotvecs, axis=1)
    tiny = theta < 1e-6
    if tiny.any():
        assert np.allclose(ours[tiny, 1:], hard_rotvecs[tiny] / 2, rtol=1e-15, atol=0)


def test_from_rotvec_zero_is_exactly_the_identity():
    assert Quaternion.from_rotvec([0, 0, 0]) == Quaternion.identity()
    batch = Quaternion.from_rotvec(np.zeros((3, 3)))
    assert np.array_equal(batch.to_array(), np.tile([1.0, 0, 0, 0], (3, 1)))


def test_to_rotvec_matches_scipy(rng):
    q = rng.normal(size=(2000, 4))  # not normalised: the rotation vector of q / |q|
    ours = Quaternion.from_array(q).to_rotvec()
    ref = scipy_quat(q).as_rotvec()
    assert np.abs(ours - ref).max() <= 2e-15
    assert np.all(np.linalg.norm(ours, axis=1) <= math.pi + 1e-15)


def test_to_rotvec_hard_cases(hard_rotvecs):
    q = Rotation.from_rotvec(hard_rotvecs).as_quat(scalar_first=True)
    ours = Quaternion.from_array(q).to_rotvec()
    ref = scipy_quat(q).as_rotvec()
    assert np.allclose(ours, ref, atol=2e-15, rtol=0)
    theta = np.linalg.norm(hard_rotvecs, axis=1)
    small = (theta > 0) & (theta < 1e-6)
    if small.any():  # a tiny angle comes back with all its digits
        assert np.allclose(ours[small], hard_rotvecs[small], rtol=2e-16, atol=0)
    # and -q is the same rotation
    assert np.allclose(Quaternion.from_array(-q).to_rotvec(), ours, atol=2e-15, rtol=0)


def test_to_rotvec_round_trip_and_range(rng):
    v = rng.normal(size=(500, 3))
    v *= rng.uniform(0, math.pi, size=(500, 1)) / np.linalg.norm(v, axis=1, keepdims=True)
    assert np.allclose(Quaternion.from_rotvec(v).to_rotvec(), v, atol=3e-15, rtol=0)
    # beyond a half turn the vector comes back as the shorter turn the other way
    long = v / np.linalg.norm(v, axis=1, keepdims=True) * 4.0
    back = Quaternion.from_rotvec(long).to_rotvec()
    assert np.allclose(back, -long / 4 * (2 * math.pi - 4.0), atol=3e-15)


def test_half_turn_keeps_the_sign_of_the_vector_part():
    assert np.allclose(Quaternion(0, 0, 0, 1).to_rotvec(), [0, 0, math.pi])
    assert np.allclose(Quaternion(0, 0, 0, -1).to_rotvec(), [0, 0, -math.pi])
    assert np.allclose(Quaternion(-0.0, 0, -1, 0).to_rotvec(), [0, -math.pi, 0])


def test_rotvec_to_matrix_matches_scipy(rng):
    v = rng.normal(size=(1000, 3)) * 2
    assert np.abs(rot.rotvec_to_matrix(v) - Rotation.from_rotvec(v).as_matrix()).max() < 1e-15
    M = rot.rotvec_to_matrix(v[0])
    assert M.shape == (3, 3) and np.allclose(M, Rotation.from_rotvec(v[0]).as_matrix())
    assert rot.rotvec_to_matrix(v.reshape(10, 100, 3)).shape == (10, 100, 3, 3)
    assert np.array_equal(rot.rotvec_to_matrix([0, 0, 0]), np.eye(3))


def test_rotvec_to_matrix_hard_cases(hard_rotvecs):
    ours = rot.rotvec_to_matrix(hard_rotvecs)
    assert np.allclose(ours, Rotation.from_rotvec(hard_rotvecs).as_matrix(), atol=1e-15, rtol=0)
    # the matrix exponential of the skew matrix, to first order for a tiny angle
    theta = np.linalg.norm(hard_rotvecs, axis=1)
    for R, w, th in zip(ours, hard_rotvecs, theta, strict=True):
        if th < 1e-6:
            skew = np.array([[0, -w[2], w[1]], [w[2], 0, -w[0]], [-w[1], w[0], 0]])
            assert np.allclose(R - np.eye(3), skew, atol=1e-20 + th**2, rtol=0)


def test_matrix_to_rotvec_matches_scipy(rng):
    R = Rotation.from_quat(random_unit_quaternions(rng, 1000), scalar_first=True)
    ours = rot.matrix_to_rotvec(R.as_matrix())
    assert np.abs(ours - R.as_rotvec()).max() < 2e-15


def test_matrix_to_rotvec_hard_cases(hard_rotvecs):
    R = Rotation.from_rotvec(hard_rotvecs).as_matrix()
    ours = rot.matrix_to_rotvec(R)
    assert np.all(np.linalg.norm(ours, axis=1) <= math.pi + 1e-15)
    # the vector gives back the matrix (at θ = π both signs do); elsewhere it is scipy's
    assert np.allclose(rot.rotvec_to_matrix(ours), R, atol=2e-15, rtol=0)
    ref = Rotation.from_matrix(R).as_rotvec()
    away = np.abs(np.linalg.norm(ref, axis=1) - math.pi) > 1e-6
    assert np.allclose(ours[away], ref[away], atol=2e-15, rtol=0)


@pytest.mark.parametrize("name", list(EDGE_ROTATIONS))
def test_matrix_to_rotvec_edge_rotations(name):
    axis, angle = EDGE_ROTATIONS[name]
    v = np.array(axis) / np.linalg.norm(axis) * angle
    R = Rotation.from_rotvec(v).as_matrix()
    ours = rot.matrix_to_rotvec(R)
    assert np.allclose(rot.rotvec_to_matrix(ours), R, atol=2e-15, rtol=0)
    if abs(angle) != math.pi:
        assert np.allclose(ours, Rotation.from_matrix(R).as_rotvec(), atol=2e-15, rtol=0)
    else:  # a half turn: the first nonzero component is positive
        assert ours[np.flatnonzero(np.abs(ours) > 1e-9)[0]] > 0


# --- exp, log and powers -----------------------------------------------------------------


def test_exp_and_log_match_sympy_quaternion(rng):
    for x in rng.normal(size=(8, 4)):
        ref_exp = sp.Quaternion(*x).exp()
        ref_log = sp.Quaternion(*x).log()
        q = Quaternion(*x)
        assert np.allclose(q.exp().to_array(), [float(c) for c in ref_exp.args], rtol=1e-14)
        assert np.allclose(q.log().to_array(), [float(c) for c in ref_log.args], rtol=1e-14)


def test_exp_log_inverse(rng):
    x = rng.normal(size=(1000, 4)) * rng.uniform(0.01, 100, (1000, 1))
    error = np.abs(Quaternion.from_array(x).log().exp().to_array() - x).max(axis=1)
    assert np.all(error <= 4e-15 * np.linalg.norm(x, axis=1))  # relative to |q|
    p = rng.normal(size=(1000, 4))
    p[:, 1:] *= rng.uniform(0, 3.1, (1000, 1)) / np.linalg.norm(p[:, 1:], axis=1, keepdims=True)
    back = Quaternion.from_array(p).exp().log().to_array()
    assert np.allclose(back, p, atol=2e-15, rtol=0)


def test_exp_of_a_pure_quaternion_is_the_rotation(rng):
    v = rng.normal(size=(100, 3))
    v *= rng.uniform(0, 3.1, (100, 1)) / np.linalg.norm(v, axis=1, keepdims=True)
    pure = Quaternion(0.0, *(v / 2).T)
    assert np.allclose(pure.exp().to_array(), Quaternion.from_rotvec(v).to_array(), atol=4e-16)
    back = Quaternion.from_rotvec(v).log().to_array()
    assert np.allclose(back, np.hstack([np.zeros((100, 1)), v / 2]), atol=2e-15, rtol=0)


def test_exp_and_log_at_tiny_and_zero_vector_parts():
    assert Quaternion(2.0, 0, 0, 0).exp() == Quaternion(math.exp(2.0), 0, 0, 0)
    assert Quaternion(3.0, 0, 0, 0).log() == Quaternion(math.log(3.0), 0, 0, 0)
    tiny = Quaternion(1.0, 1e-200, -3e-170, 0)
    assert np.allclose(tiny.log().to_array(), [0, 1e-200, -3e-170, 0], rtol=1e-15, atol=0)
    assert np.allclose(tiny.exp().to_array()[1:], math.e * np.array([1e-200, -3e-170, 0]))
    # scale does not matter: tiny and huge quaternions have the angle of their direction
    for s in (1e-300, 1e300):
        q = Quaternion(s, s, 0, 0)
        assert np.allclose(q.log().to_array(), [math.log(s * math.sqrt(2)), math.pi / 4, 0, 0])
        assert np.allclose(q.to_rotvec(), [math.pi / 2, 0, 0])


def test_log_of_a_negative_real_is_refused():
    with pytest.raises(ValueError, match="negative real quaternion is ambiguous"):
        Quaternion(-2.0, 0, 0, 0).log()
    with pytest.raises(ValueError, match="ambiguous"):
        Quaternion.from_array([[1, 0, 0, 0], [-1, 0, 0, 0]]).log()
    # just off the negative real axis the logarithm exists, with angle near π
    q = Quaternion(-1.0, 1e-12, 0, 0).log()
    assert math.isclose(q.b, math.pi - 1e-12, rel_tol=1e-15)


def test_power_matches_products_and_inverse(rng):
    q = Quaternion.from_array(rng.normal(size=(500, 4)))
    assert np.allclose((q**2).to_array(), (q * q).to_array(), rtol=1e-13, atol=1e-13)
    assert np.allclose((q**3).to_array(), (q * q * q).to_array(), rtol=1e-13, atol=1e-13)
    assert np.allclose((q**-1).to_array(), q.inverse().to_array(), rtol=1e-13, atol=1e-14)
    assert np.allclose((q**0).to_array(), np.tile([1.0, 0, 0, 0], (500, 1)), atol=0)
    assert np.allclose((q**1).to_array(), q.to_array(), rtol=1e-14, atol=1e-15)
    root = q**0.5
    assert np.allclose((root * root).to_array(), q.to_array(), rtol=1e-13, atol=1e-13)


def test_power_of_rotations_matches_scipy(rng):
    q = random_unit_quaternions(rng, 400)
    q[q[:, 0] < 0] *= -1  # scipy's power turns the short way: the sign with a ≥ 0
    t = rng.uniform(-3, 3, size=400)
    ours = (Quaternion.from_array(q) ** t).to_array()
    ref = np.array(
        [(scipy_quat(x) ** s).as_quat(scalar_first=True) for x, s in zip(q, t, strict=True)]
    )
    assert same_up_to_sign(ours, ref, atol=1e-13)
    # one rotation, many exponents: the angle is scaled, the axis kept
    one = Quaternion.from_axis_angle([1, 2, 3], 0.9)
    path = one ** np.linspace(0, 2, 5)
    assert path.shape == (5,)
    assert np.allclose(path.to_axis_angle()[1], 0.9 * np.linspace(0, 2, 5))


def test_power_of_negative_reals():
    assert (Quaternion(-2.0, 0, 0, 0) ** 3) == Quaternion(-8.0, 0, 0, 0)
    assert np.allclose((Quaternion(-1.0, 0, 0, 0) ** 2).to_array(), [1, 0, 0, 0], atol=1e-15)
    with pytest.raises(ValueError, match="not an integer"):
        Quaternion(-1.0, 0, 0, 0) ** 0.5


def test_angle_between_matches_scipy(rng):
    q, p = random_unit_quaternions(rng, 1000), random_unit_quaternions(rng, 1000)
    ours = rot.angle_between(Quaternion.from_array(q), Quaternion.from_array(p))
    ref = (scipy_quat(q).inv() * scipy_quat(p)).magnitude()
    assert np.abs(ours - ref).max() < 2e-15
    assert np.array_equal(
        ours, rot.angle_between(-Quaternion.from_array(q), Quaternion.from_array(p))
    )
    assert np.allclose(ours, rot.angle_between(Quaternion.from_array(p), Quaternion.from_array(q)))
    assert np.all((ours >= 0) & (ours <= math.pi))
    # scale does not matter, batches broadcast
    scaled = rot.angle_between(3 * Quaternion.from_array(q), Quaternion.from_array(p))
    assert np.allclose(scaled, ours, atol=2e-15)
    assert rot.angle_between(
        Quaternion.from_array(q[:, None]), Quaternion.from_array(p[:5])
    ).shape == (1000, 5)


def test_angle_between_hard_cases():
    q = Quaternion.from_axis_angle([1, -2, 3], 0.7)
    for name, angle in HARD_ANGLES.items():
        p = q * Quaternion.from_axis_angle([0.3, 0.4, -0.5], angle)
        expected = angle if angle <= math.pi else 2 * math.pi - angle
        got = rot.angle_between(q, p)
        assert isinstance(got, float)
        assert math.isclose(got, expected, rel_tol=1e-9, abs_tol=4e-16), name


def test_same_kernels_on_symbols_and_numbers():
    a, b, c, d, t = sp.symbols("a b c d t", real=True)
    q = Quaternion(a, b, c, d)
    point = {a: 0.3, b: -0.4, c: 1.2, d: 0.5, t: 0.7}
    num = Quaternion(0.3, -0.4, 1.2, 0.5)
    for sym, ref in [
        (q.exp(), num.exp()),
        (q.log(), num.log()),
        (q**t, num**0.7),
        (Quaternion.from_rotvec([b, c, d]), Quaternion.from_rotvec([-0.4, 1.2, 0.5])),
    ]:
        assert sym.symbolic
        assert np.allclose([float(x.subs(point)) for x in sym.components()], ref.to_array())
    rv = q.to_rotvec()
    assert np.allclose([float(x.subs(point)) for x in rv], num.to_rotvec())
    R = rot.rotvec_to_matrix([b, c, d])
    assert np.allclose(np.array(R.subs(point), dtype=float), rot.rotvec_to_matrix([-0.4, 1.2, 0.5]))
    p = Quaternion(d, c, b, a)
    angle = rot.angle_between(q, p)
    assert math.isclose(
        float(angle.subs(point)), rot.angle_between(num, Quaternion(0.5, 1.2, -0.4, 0.3))
    )
    # constants stay exact
    assert not any(x.has(sp.Float) for x in (q**2).components())


def test_matrix_to_rotvec_of_a_batch_is_one_pass_with_the_same_bits(monkeypatch):
    """A batch goes from matrices to vectors block by block, with no batch of quaternions in
    between: the same numbers as to_rotvec(Quaternion.from_matrix(R)), in under twice the
    output's memory."""
    import tracemalloc

    from rotations import _backend

    monkeypatch.setattr(_backend, "THREADS", 2)  # two blocks in flight, whatever the cores
    rng = np.random.default_rng(SEED)
    n = 10**6
    R = Quaternion.from_array(rng.normal(size=(n, 4))).to_matrix()
    for k, (axis, angle) in enumerate(EDGE_ROTATIONS.values()):
        R[k * 99_991] = rot.axis_angle_to_matrix(axis, angle)  # in many blocks
    tracemalloc.start()
    got = expmap.matrix_to_rotvec(R)
    peak = tracemalloc.get_traced_memory()[1]
    tracemalloc.stop()
    assert peak < 2.2 * got.nbytes  # the route through a batch of quaternions took 3.3
    want = expmap.to_rotvec(Quaternion.from_matrix(R))
    assert np.array_equal(got, want) and np.array_equal(np.signbit(got), np.signbit(want))
    bad = R[:5].copy()
    bad[4] = np.diag([1.0, 1.0, -1.0])
    with pytest.raises(ValueError, match="reflection"):
        expmap.matrix_to_rotvec(bad)
    assert expmap.matrix_to_rotvec(np.zeros((2, 0, 3, 3))).shape == (2, 0, 3)


def test_large_batches_are_blocked(monkeypatch):
    from rotations import _backend

    # two workers get at least two blocks each (a batch of fewer than 4 blocks is not shared)
    n = 4 * _backend.BLOCK + 17
    rng = np.random.default_rng(SEED)
    v = rng.normal(size=(n, 3))
    v[n - 3] = 0.0  # a zero vector deep in the last block
    monkeypatch.setattr(_backend, "THREADS", 2)  # whatever the machine's cores
    q = Quaternion.from_rotvec(v)
    assert np.array_equal(q.to_array()[n - 3], [1, 0, 0, 0])
    monkeypatch.setattr(_backend, "THREADS", 1)
    assert np.array_equal(Quaternion.from_rotvec(v).to_array(), q.to_array())
    assert np.array_equal(q[5].to_rotvec(), q.to_rotvec()[5])
    assert np.array_equal(q.log()[n - 3].to_array(), [0, 0, 0, 0])


def test_empty_batches_give_empty_results():
    empty = Quaternion.from_array(np.zeros((0, 4)))
    assert Quaternion.from_rotvec(np.zeros((0, 3))).shape == (0,)
    assert empty.to_rotvec().shape == (0, 3)
    assert empty.exp().shape == empty.log().shape == (empty**2).shape == (0,)
    assert rot.rotvec_to_matrix(np.zeros((0, 3))).shape == (0, 3, 3)
    assert rot.matrix_to_rotvec(np.zeros((0, 3, 3))).shape == (0, 3)
    assert rot.angle_between(empty, empty).shape == (0,)


@pytest.mark.parametrize(
    ("call", "error", "message"),
    [
        (lambda: Quaternion.from_rotvec([np.nan, 0, 0]), ValueError, "NaN or inf"),
        (lambda: Quaternion.from_rotvec([1, 0]), ValueError, r"shape \(\.\.\., 3\)"),
        (lambda: Quaternion.from_rotvec([sp.Symbol("x"), 0]), ValueError, "3 components"),
        (lambda: rot.rotvec_to_matrix(np.ones((2, 4))), ValueError, r"shape \(\.\.\., 3\)"),
        (lambda: rot.rotvec_to_matrix([0, np.inf, 0]), ValueError, "NaN or inf"),
        (lambda: rot.matrix_to_rotvec(np.diag([1.0, 1, -1])), ValueError, "reflection"),
        (lambda: rot.matrix_to_rotvec(np.eye(4)), ValueError, r"shape \(\.\.\., 3, 3\)"),
        (lambda: Quaternion(0, 0, 0, 0).log(), ValueError, "zero quaternion"),
        (lambda: Quaternion(0, 0, 0, 0).to_rotvec(), ValueError, "zero quaternion"),
        (lambda: Quaternion(0, 0, 0, 0) ** 2, ValueError, "zero quaternion"),
        (lambda: Quaternion(1, 0, 0, 0) ** np.nan, ValueError, "NaN or inf"),
        (lambda: Quaternion(1, 0, 0, 0) ** Quaternion(1, 0, 0, 0), TypeError, "unsupported"),
        (lambda: Quaternion(800.0, 0, 0, 0).exp(), ValueError, "overflows"),
        (lambda: Quaternion(2.0, 1, 0, 0) ** 2000, ValueError, "overflows"),
        (lambda: rot.angle_between(Quaternion(0, 0, 0, 0), Quaternion()), ValueError, "zero"),
        (lambda: rot.angle_between(np.array([1, 0, 0, 0]), Quaternion()), TypeError, "Quaternion"),
        (lambda: expmap.exp([1, 0, 0, 0]), TypeError, "Quaternion"),
    ],
)
def test_bad_input(call, error, message):
    with pytest.raises(error, match=message):
        call()


# --- properties --------------------------------------------------------------------------

finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
vectors = st.tuples(finite, finite, finite).map(np.array)


@settings(derandomize=True, max_examples=200, deadline=None)
@given(vectors)
def test_property_rotvec_round_trip(v):
    theta = np.linalg.norm(v)
    back = Quaternion.from_rotvec(v).to_rotvec()
    assert np.allclose(rot.rotvec_to_matrix(back), rot.rotvec_to_matrix(v), atol=1e-14)
    if theta < math.pi - 1e-6:
        assert np.allclose(back, v, atol=1e-14)


@settings(derandomize=True, max_examples=200, deadline=None)
@given(st.tuples(finite, finite, finite, finite))
def test_property_exp_log(x):
    q = Quaternion(*x)
    if q.norm() < 1e-3 or (abs(x[1]) + abs(x[2]) + abs(x[3]) == 0 and x[0] < 0):
        return
    assert np.allclose(q.log().exp().to_array(), q.to_array(), rtol=1e-12, atol=1e-12)
    assert np.allclose((q**2).to_array(), (q * q).to_array(), rtol=1e-12, atol=1e-10)
