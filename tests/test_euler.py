import math
import warnings

import numpy as np
import pytest
import sympy as sp
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

import rotations as rot

ALL_SEQS = [s for base in rot.SEQUENCES for s in (base, base.upper())]


def random_angles(rng, seq, n):
    ang = rng.uniform(-math.pi, math.pi, (n, 3))
    proper = seq[0].lower() == seq[2].lower()
    ang[:, 1] = rng.uniform(0, math.pi, n) if proper else rng.uniform(-math.pi / 2, math.pi / 2, n)
    return ang


def lock_angles(seq, n, rng, which):
    ang = random_angles(rng, seq, n)
    proper = seq[0].lower() == seq[2].lower()
    ang[:, 1] = (
        (0.0 if proper else math.pi / 2) if which == 0 else (math.pi if proper else -math.pi / 2)
    )
    return ang


def test_twelve_axis_sequences():
    assert len(rot.SEQUENCES) == 12 == len(set(rot.SEQUENCES))


def test_hand_typed_conventions():
    a, b, c = 0.1, 0.2, 0.3
    assert np.allclose(
        rot.euler_to_matrix([a, b, c], "xyz"), rot.rot_z(c) @ rot.rot_y(b) @ rot.rot_x(a)
    )
    assert np.allclose(
        rot.euler_to_matrix([a, b, c], "XYZ"), rot.rot_x(a) @ rot.rot_y(b) @ rot.rot_z(c)
    )
    # the notes' Euler angles: z by phi, then y by theta, then z by psi
    assert np.allclose(
        rot.euler_to_matrix([a, b, c], "zyz"), rot.rot_z(c) @ rot.rot_y(b) @ rot.rot_z(a)
    )


@pytest.mark.parametrize("seq", ALL_SEQS)
def test_euler_to_matrix_matches_scipy(seq, rng):
    ang = rng.uniform(-4, 4, (200, 3))
    assert np.allclose(
        rot.euler_to_matrix(ang, seq), Rotation.from_euler(seq, ang).as_matrix(), atol=1e-13
    )


@pytest.mark.parametrize("seq", ALL_SEQS)
def test_matrix_to_euler_round_trip_and_scipy(seq, rng):
    ang = random_angles(rng, seq, 500)
    R = rot.euler_to_matrix(ang, seq)
    ours = rot.matrix_to_euler(R, seq)
    assert np.allclose(ours, ang, atol=1e-10)
    assert np.allclose(ours, Rotation.from_matrix(R).as_euler(seq), atol=1e-10)


@pytest.mark.parametrize("seq", ALL_SEQS)
def test_matrix_to_euler_of_random_rotations(seq):
    R = Rotation.random(300, random_state=7).as_matrix()
    ang = rot.matrix_to_euler(R, seq)
    assert np.allclose(rot.euler_to_matrix(ang, seq), R, atol=1e-12)
    lo = 0.0 if seq[0].lower() == seq[2].lower() else -math.pi / 2
    assert np.all((ang[:, [0, 2]] > -math.pi) & (ang[:, [0, 2]] <= math.pi))
    assert np.all((ang[:, 1] >= lo) & (ang[:, 1] <= lo + math.pi))


@pytest.mark.parametrize("which", [0, 1])
@pytest.mark.parametrize("seq", ALL_SEQS)
def test_gimbal_lock(seq, which, rng):
    ang = lock_angles(seq, 50, rng, which)
    R = rot.euler_to_matrix(ang, seq)
    with pytest.warns(rot.GimbalLockWarning, match="gimbal lock"):
        ours = rot.matrix_to_euler(R, seq)
    assert np.all(ours[:, 2] == 0.0)
    assert np.allclose(rot.euler_to_matrix(ours, seq), R, atol=1e-12)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        ref = Rotation.from_matrix(R).as_euler(seq)
    assert np.allclose(rot.euler_to_matrix(ref, seq), R, atol=1e-12)
    # scipy and we agree up to the 2π ambiguity of the first angle
    assert np.allclose(np.angle(np.exp(1j * (ours - ref))), 0, atol=1e-9)


def test_no_warning_just_off_the_lock():
    R = rot.euler_to_matrix([0.3, math.pi / 2 - 1e-4, 0.2], "xyz")
    ang = rot.matrix_to_euler(R, "xyz")  # GimbalLockWarning is an error in this suite
    assert np.allclose(ang, [0.3, math.pi / 2 - 1e-4, 0.2], atol=1e-9)


@pytest.mark.parametrize("seq", rot.SEQUENCES)
def test_intrinsic_is_extrinsic_reversed(seq, rng):
    ang = rng.uniform(-3, 3, (20, 3))
    assert np.allclose(
        rot.euler_to_matrix(ang, seq.upper()), rot.euler_to_matrix(ang[:, ::-1], seq[::-1])
    )


@pytest.mark.parametrize("seq", ["xyz", "ZYX", "zyz", "XZX"])
def test_against_sympy_quaternion_from_euler(seq):
    ang = [0.4, -0.9, 1.3]
    q = sp.Quaternion.from_euler(ang, seq)
    ref = np.array(q.to_rotation_matrix().evalf(), dtype=float)
    assert np.allclose(rot.euler_to_matrix(ang, seq), ref, atol=1e-12)
    back = [float(v) for v in q.to_euler(seq)]
    assert np.allclose(rot.euler_to_matrix(back, seq), ref, atol=1e-12)


def test_symbolic_euler_matches_numeric():
    a, b, c = sp.symbols("alpha beta gamma")
    M = rot.euler_to_matrix([a, b, c], "YXZ")
    vals = {a: 0.2, b: -1.0, c: 2.5}
    assert np.allclose(
        np.array(M.subs(vals), dtype=float), rot.euler_to_matrix([0.2, -1.0, 2.5], "YXZ")
    )


@pytest.mark.parametrize(
    ("seq", "message"),
    [("xxy", "not valid"), ("xYz", "mixes cases"), ("xy", "3 letters"), ("xyzx", "3 letters"),
     ("abc", "not valid"), (3, "3 letters")],
)  # fmt: skip
def test_bad_sequences(seq, message):
    with pytest.raises(ValueError, match=message):
        rot.euler_to_matrix([0, 0, 0], seq)
    with pytest.raises(ValueError, match=message):
        rot.matrix_to_euler(np.eye(3), seq)


def test_bad_angles_and_matrices():
    with pytest.raises(ValueError, match=r"shape \(\.\.\., 3\)"):
        rot.euler_to_matrix([0, 0], "xyz")
    with pytest.raises(ValueError, match="NaN or inf"):
        rot.euler_to_matrix([0, np.nan, 0], "xyz")
    with pytest.raises(ValueError, match="reflection"):
        rot.matrix_to_euler(np.diag([1.0, 1.0, -1.0]), "xyz")
    with pytest.raises(ValueError, match="nearest_rotation"):
        rot.matrix_to_euler(2 * np.eye(3), "xyz")
    with pytest.raises(ValueError, match="3 entries"):
        rot.euler_to_matrix(sp.symbols("a b"), "xyz")


@given(
    st.sampled_from(ALL_SEQS),
    st.lists(st.floats(-math.pi, math.pi, allow_nan=False), min_size=3, max_size=3),
)
def test_property_round_trip(seq, ang):
    R = rot.euler_to_matrix(ang, seq)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", rot.GimbalLockWarning)
        back = rot.matrix_to_euler(R, seq)
    assert np.allclose(rot.euler_to_matrix(back, seq), R, atol=1e-9)


@pytest.mark.parametrize("offset", [1e-9, 1e-6, -1e-9])
@pytest.mark.parametrize("seq", ALL_SEQS)
def test_near_the_lock_stays_accurate(seq, offset, rng):
    proper = seq[0].lower() == seq[2].lower()
    ang = random_angles(rng, seq, 50)
    singular = np.where(rng.random(50) < 0.5, 0.0, math.pi) if proper else math.pi / 2
    ang[:, 1] = (
        np.abs(singular - abs(offset)) if proper else np.sign(offset) * (singular - abs(offset))
    )
    R = rot.euler_to_matrix(ang, seq)
    back = rot.matrix_to_euler(R, seq)  # no warning: not at the lock itself
    assert np.allclose(rot.euler_to_matrix(back, seq), R, atol=1e-13)
    assert np.allclose(back[:, 1], ang[:, 1], atol=1e-13)


class _Agreeable(str):
    """A str whose == is always True and whose lower() keeps it so."""

    def __eq__(self, other):
        return True

    __hash__ = str.__hash__

    def lower(self):
        return _Agreeable(str.lower(self))


def test_a_sequence_is_read_by_its_letters():
    """A str subclass is read by its letters, not by its own == or lower()."""
    with pytest.raises(ValueError, match="is not valid"):
        rot.euler_to_matrix([0.1, 0.2, 0.3], _Agreeable("xxx"))
    R = rot.euler_to_matrix([0.1, 0.2, 0.3], _Agreeable("zyx"))
    assert np.array_equal(R, rot.euler_to_matrix([0.1, 0.2, 0.3], "zyx"))
