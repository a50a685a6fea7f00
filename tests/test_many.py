import math
import warnings

import numpy as np
import pytest
import sympy as sp
from conftest import SEED, random_unit_quaternions, same_up_to_sign
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy import stats
from scipy.spatial.transform import Rotation

import rotations as rot
from rotations import Quaternion
from rotations._backend import BLOCK
from rotations.many import _davenport

# --- random --------------------------------------------------------------------------------


def test_random_shapes_units_and_reproducibility():
    q = Quaternion.random(1000, rng=SEED)
    assert q.shape == (1000,)
    assert np.allclose(q.norm(), 1, atol=1e-15)
    assert Quaternion.random(1000, rng=SEED) == q
    assert Quaternion.random((4, 5), rng=1).shape == (4, 5)
    assert Quaternion.random(0, rng=1).shape == (0,)
    one = Quaternion.random(rng=3)
    assert one.shape == () and one == Quaternion.random(rng=3)
    assert np.array_equal(Quaternion.random(1, rng=3).to_array()[0], one.to_array())
    gen = np.random.default_rng(9)
    first, second = Quaternion.random(2, rng=gen), Quaternion.random(2, rng=gen)
    assert first != second  # a generator advances
    assert Quaternion.random(2, rng=np.random.default_rng(9)) == first
    assert Quaternion.random(5, rng=1) != Quaternion.random(5, rng=2)


def angles_and_axes(q: Quaternion):
    axis, angle = q.to_axis_angle()
    angle = np.where(angle > math.pi, 2 * math.pi - angle, angle)  # the rotation's angle
    axis = np.where((q.to_array()[:, :1] < 0), -axis, axis)
    return angle, axis


def angle_cdf(theta):
    """The distribution of the angle of a uniformly random rotation: (θ − sin θ)/π."""
    return (theta - np.sin(theta)) / math.pi


# With N = 200 000 the Kolmogorov–Smirnov statistic of a correct sampler is about
# 0.9/√N ≈ 0.002; the bound 0.01 is five times that (the chance that a correct sampler
# exceeds it is below e^(-2 N 0.01²) = e^(-40)). The seed is fixed, so the test gives the
# same verdict on every run; the bounds only have to hold for this seed, with room to spare.
N_STAT, KS_BOUND = 200_000, 0.01


def test_random_angle_distribution():
    angle, _ = angles_and_axes(Quaternion.random(N_STAT, rng=SEED))
    D = stats.kstest(angle, angle_cdf).statistic
    assert D < KS_BOUND
    # scipy's sampler passes the same test, and the two samples agree with each other
    ref = Rotation.random(N_STAT, rng=SEED).magnitude()
    assert stats.kstest(ref, angle_cdf).statistic < KS_BOUND
    assert stats.ks_2samp(angle, ref).statistic < 2 * KS_BOUND
    # the density (1 − cos θ)/π has mean π/2 + 2/π
    assert abs(angle.mean() - (math.pi / 2 + 2 / math.pi)) < 0.01


def test_random_axes_are_isotropic():
    _, axis = angles_and_axes(Quaternion.random(N_STAT, rng=SEED + 1))
    # Archimedes: on the uniform sphere z is uniform on [-1, 1], and the azimuth on [-π, π]
    assert stats.kstest(axis[:, 2], stats.uniform(-1, 2).cdf).statistic < KS_BOUND
    azimuth = np.arctan2(axis[:, 1], axis[:, 0])
    assert stats.kstest(azimuth, stats.uniform(-math.pi, 2 * math.pi).cdf).statistic < KS_BOUND
    assert np.abs(axis.mean(axis=0)).max() < 0.01
    assert np.abs(axis.T @ axis / N_STAT - np.eye(3) / 3).max() < 0.01


def test_random_quaternions_cover_both_signs_and_all_of_the_sphere():
    q = Quaternion.random(N_STAT, rng=SEED + 2).to_array()
    # uniform on S³: each component has mean 0 and mean square 1/4
    assert np.abs(q.mean(axis=0)).max() < 0.01
    assert np.abs((q**2).mean(axis=0) - 0.25).max() < 0.01


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: Quaternion.random(-1), "size"),
        (lambda: Quaternion.random(2.5), "size"),
        (lambda: Quaternion.random((2, -1)), "size"),
        (lambda: Quaternion.random(3, rng="seed"), "rng"),
        (lambda: Quaternion.random(3, rng=1.5), "rng"),
    ],
)
def test_random_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()


# --- mean ----------------------------------------------------------------------------------


def scipy_mean(q, w=None):
    return Rotation.from_quat(q, scalar_first=True).mean(w).as_quat(scalar_first=True)


def test_mean_matches_scipy(rng):
    for n in (1, 2, 5, 100, 1000):
        q = random_unit_quaternions(rng, n)
        w = rng.uniform(0, 2, n)
        assert same_up_to_sign(rot.mean(Quaternion.from_array(q)).to_array(), scipy_mean(q))
        ours = rot.mean(Quaternion.from_array(q), w).to_array()
        assert same_up_to_sign(ours, scipy_mean(q, w), atol=1e-12)
        assert ours[0] >= 0  # the canonical sign


def test_mean_of_clustered_rotations(rng):
    centre = Quaternion.from_axis_angle([1, 2, 3], 2.5)
    noise = Quaternion.from_rotvec(0.05 * rng.normal(size=(500, 3)))
    q = centre * noise
    signs = rng.choice([-1.0, 1.0], size=500)
    flipped = Quaternion.from_array(q.to_array() * signs[:, None])
    m = rot.mean(q)
    assert rot.mean(flipped) == m  # the sign of each quaternion does not matter
    assert rot.angle_between(m, centre) < 0.01
    # averaging the components fails when the signs are mixed
    naive = Quaternion(*flipped.to_array().mean(axis=0))
    assert rot.angle_between(naive, centre) > 5 * rot.angle_between(m, centre)
    # the non-unit quaternions of the same rotations have the same mean
    scaled = Quaternion.from_array(q.to_array() * rng.uniform(0.1, 10, (500, 1)))
    assert np.allclose(rot.mean(scaled).to_array(), m.to_array(), atol=1e-14)


def test_mean_minimises_the_chordal_loss(rng):
    q = Quaternion.from_array(random_unit_quaternions(rng, 50))
    w = rng.uniform(0, 1, 50)

    def loss(m):
        return np.sum(w * np.sum((m.to_matrix() - q.to_matrix()) ** 2, axis=(1, 2)))

    m = rot.mean(q, w)
    for p in Quaternion.from_rotvec(1e-3 * rng.normal(size=(20, 3))):
        assert loss(m) < loss(m * p)


def test_mean_single_weights_and_batch_shapes(rng):
    q = Quaternion.from_axis_angle([0, 1, 0], 0.4)
    assert same_up_to_sign(rot.mean(q).to_array(), q.to_array())
    assert same_up_to_sign(rot.mean(-q).to_array(), q.to_array())
    x = random_unit_quaternions(rng, 12)
    assert rot.mean(Quaternion.from_array(x.reshape(3, 4, 4))) == rot.mean(Quaternion.from_array(x))
    # a zero weight removes a rotation
    w = np.ones(12)
    w[5] = 0
    keep = np.delete(x, 5, axis=0)
    assert np.allclose(
        rot.mean(Quaternion.from_array(x), w).to_array(),
        rot.mean(Quaternion.from_array(keep)).to_array(),
        atol=1e-14,
    )


def test_mean_with_a_repeated_top_eigenvalue():
    # the identity and a half turn about x: every turn about x is an equally good mean
    q = Quaternion.from_array([[1.0, 0, 0, 0], [0, 1.0, 0, 0]])
    m = rot.mean(q)
    assert m == Quaternion.identity()  # the documented choice: nearest to the identity
    for p in Quaternion.from_axis_angle([1, 0, 0], np.linspace(0, math.pi, 5)):
        assert math.isclose(
            np.sum((p.to_matrix() - q.to_matrix()) ** 2),
            np.sum((m.to_matrix() - q.to_matrix()) ** 2),
        )
    # q and -q: a single rotation, not degenerate
    p = Quaternion.from_axis_angle([0, 0, 1], 1.0)
    both = Quaternion.from_array(np.stack([p.to_array(), -p.to_array()]))
    assert same_up_to_sign(rot.mean(both).to_array(), p.to_array())
    # half turns about x and y: the eigenspace {(0, b, c, 0)} is orthogonal to the identity;
    # the result is one of its unit vectors, a half turn about an axis in the xy plane
    xy = rot.mean(Quaternion.from_array([[0.0, 1, 0, 0], [0, 0, 1.0, 0]]))
    assert abs(xy.a) < 1e-15 and abs(xy.d) < 1e-15 and math.isclose(xy.norm(), 1)


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: rot.mean(Quaternion.from_array(np.zeros((0, 4)))), "empty"),
        (lambda: rot.mean(Quaternion.from_array([[1, 0, 0, 0], [0, 0, 0, 0]])), "zero"),
        (lambda: rot.mean(Quaternion.from_array(np.eye(4)), [1, 1, 1]), "shape"),
        (lambda: rot.mean(Quaternion.from_array(np.eye(4)), [1, -1, 1, 1]), "nonnegative"),
        (lambda: rot.mean(Quaternion.from_array(np.eye(4)), np.zeros(4)), "all zero"),
        (lambda: rot.mean(Quaternion.from_array(np.eye(4)), [1, np.nan, 1, 1]), "NaN"),
        (lambda: rot.mean(Quaternion(*sp.symbols("a b c d"))), "numeric"),
    ],
)
def test_mean_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()


def test_mean_takes_quaternions():
    with pytest.raises(TypeError, match="Quaternion"):
        rot.mean(np.eye(4))


# --- align_vectors -------------------------------------------------------------------------


def scipy_align(a, b, w=None):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", UserWarning)  # scipy warns on degenerate input
        r, rssd = Rotation.align_vectors(a, b, w)
    return r.as_quat(scalar_first=True), rssd


def test_align_vectors_matches_scipy(rng):
    for n in (2, 3, 10, 200, 2 * BLOCK + 7):  # the last over several blocks
        truth = Rotation.from_quat(random_unit_quaternions(rng, 1), scalar_first=True)[0]
        b = rng.normal(size=(n, 3))
        a = truth.apply(b) + 0.05 * rng.normal(size=(n, 3))
        w = rng.uniform(0.1, 2, n)
        for weights in (None, w):
            q, rssd = rot.align_vectors(a, b, weights)
            ref_q, ref_rssd = scipy_align(a, b, weights)
            assert same_up_to_sign(q.to_array(), ref_q, atol=1e-12)
            assert math.isclose(rssd, ref_rssd, rel_tol=1e-9)
            assert q.a >= 0


def test_align_vectors_over_blocks_of_different_scales(rng):
    """Batches longer than a block are summed block by block: each block's residuals, at
    their own scale (1e-3, 1, 1e3), all count in the root."""
    n = 2 * BLOCK + 7
    truth = Rotation.from_quat(random_unit_quaternions(rng, 1), scalar_first=True)[0]
    scale = np.repeat([1e-3, 1.0, 1e3], [BLOCK, BLOCK, 7])[:, None]
    b = rng.normal(size=(n, 3)) * scale
    a = truth.apply(b) + 0.05 * rng.normal(size=(n, 3)) * scale
    w = rng.uniform(0.1, 2, n)
    for weights in (None, w):
        q, rssd = rot.align_vectors(a, b, weights)
        r = a - q.rotate(b)
        ww = np.ones(n) if weights is None else weights
        exact = math.sqrt(math.fsum((ww[:, None] * r * r).ravel()))
        assert math.isclose(rssd, exact, rel_tol=1e-12)
        assert math.isclose(rssd, scipy_align(a, b, weights)[1], rel_tol=1e-9)


def test_equal_weights_are_no_weights(rng):
    near = [1, 0, 0, 0] + 0.2 * random_unit_quaternions(rng, BLOCK + 3)  # a clear mean
    q = Quaternion.from_array(near).normalized()
    assert same_up_to_sign(rot.mean(q).to_array(), rot.mean(q, np.ones(BLOCK + 3)).to_array(),
                           atol=1e-15)  # fmt: skip
    b = rng.normal(size=(BLOCK + 3, 3))
    a = q[0].rotate(b) + 0.1 * rng.normal(size=b.shape)
    (q1, r1), (q2, r2) = rot.align_vectors(a, b), rot.align_vectors(a, b, np.full(len(b), 3.0))
    assert same_up_to_sign(q1.to_array(), q2.to_array(), atol=1e-15)
    assert math.isclose(r1 * math.sqrt(3), r2, rel_tol=1e-13)


def test_align_vectors_recovers_an_exact_rotation(rng):
    truth = Quaternion.from_axis_angle([1, -1, 2], 2.9)
    b = rng.normal(size=(7, 3))
    q, rssd = rot.align_vectors(truth.rotate(b), b)
    assert same_up_to_sign(q.to_array(), truth.to_array(), atol=1e-14)
    assert rssd < 1e-14
    # the residual is computed from the rotated vectors: no cancellation at a good fit
    a = truth.rotate(b) + 1e-9 * rng.normal(size=(7, 3))
    _, small = rot.align_vectors(a, b)
    assert 1e-10 < small < 1e-8


def test_davenport_matrix_is_the_quadratic_form(rng):
    a, b = rng.normal(size=3), rng.normal(size=3)
    K = np.array(_davenport(rot.expmap.XPY, *np.outer(a, b).ravel())).reshape(4, 4)
    for x in random_unit_quaternions(rng, 10):
        assert math.isclose(a @ Quaternion(*x).to_matrix() @ b, x @ K @ x, abs_tol=1e-14)


def test_align_a_single_pair_is_the_shortest_turn():
    q, rssd = rot.align_vectors([0, 2, 0], [1, 0, 0])
    ref_q, ref_rssd = scipy_align([[0, 2, 0]], [[1, 0, 0]])
    assert np.allclose(q.to_array(), ref_q, atol=1e-15)
    assert math.isclose(rssd, ref_rssd) and math.isclose(rssd, 1.0)
    rng = np.random.default_rng(SEED)
    for a, b in rng.normal(size=(20, 2, 3)):
        q, _ = rot.align_vectors(a, b)
        ref_q, _ = scipy_align(a[None], b[None])
        assert same_up_to_sign(q.to_array(), ref_q, atol=1e-12)
        expected = math.acos(np.clip(a @ b / np.linalg.norm(a) / np.linalg.norm(b), -1, 1))
        assert math.isclose(q.to_axis_angle()[1], expected, rel_tol=1e-10)


def test_align_collinear_and_opposite_vectors():
    # all pairs along one line: the rotation about that line is free; the shortest is returned
    a = [[0, 1, 0], [0, -2, 0], [0, 3, 0]]
    b = [[1, 0, 0], [-2, 0, 0], [3, 0, 0]]
    q, rssd = rot.align_vectors(a, b)
    ref_q, ref_rssd = scipy_align(a, b)
    assert np.allclose(q.to_array(), ref_q, atol=1e-15) and rssd < 1e-15
    assert np.allclose(q.to_array(), Quaternion.from_axis_angle([0, 0, 1], math.pi / 2).to_array())
    # b opposite to a: some half turn about an axis perpendicular to a
    q, rssd = rot.align_vectors([1, 0, 0], [-1, 0, 0])
    assert np.allclose(q.rotate([-1, 0, 0]), [1, 0, 0], atol=1e-15) and rssd < 1e-15
    assert math.isclose(q.to_axis_angle()[1], math.pi)
    # the same vectors: the identity
    assert rot.align_vectors([[1, 2, 3]], [[1, 2, 3]])[0] == Quaternion.identity()


@pytest.mark.parametrize(
    ("call", "message"),
    [
        (lambda: rot.align_vectors(np.zeros((0, 3)), np.zeros((0, 3))), "at least one"),
        (lambda: rot.align_vectors(np.ones((2, 3)), np.ones((3, 3))), "same shape"),
        (lambda: rot.align_vectors(np.ones((2, 4)), np.ones((2, 4))), r"shape \(\.\.\., 3\)"),
        (lambda: rot.align_vectors(np.ones((2, 2, 3)), np.ones((2, 2, 3))), r"\(N, 3\)"),
        (lambda: rot.align_vectors([[np.nan, 0, 0]], [[1, 0, 0]]), "NaN"),
        (lambda: rot.align_vectors(np.eye(3), np.eye(3), [1, 1]), "shape"),
        (lambda: rot.align_vectors(np.eye(3), np.eye(3), [1, -1, 1]), "nonnegative"),
        (lambda: rot.align_vectors(np.eye(3), np.eye(3), [0, 0, 0]), "all zero"),
    ],
)
def test_align_bad_input(call, message):
    with pytest.raises(ValueError, match=message):
        call()


finite = st.floats(-10, 10, allow_nan=False, allow_infinity=False)
vec = st.tuples(finite, finite, finite).map(np.array)


@settings(derandomize=True, max_examples=100, deadline=None)
@given(st.lists(st.tuples(vec, finite, finite, finite), min_size=2, max_size=6))
def test_property_align_is_optimal(pairs):
    b = np.array([p[0] for p in pairs])
    truth = Quaternion.from_rotvec([pairs[0][1], pairs[0][2], pairs[0][3]])
    a = truth.rotate(b)
    if np.linalg.matrix_rank(b, tol=1e-3) < 2:
        return
    q, rssd = rot.align_vectors(a, b)
    assert rssd <= 1e-9 * (1 + np.abs(b).max())
