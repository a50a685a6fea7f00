"""rotations: 3D rotations as matrices, Euler angles, axis–angle and quaternions.

The companion library of the book *Rotations*. One set of conventions holds everywhere:

- **Hamilton product**: :math:`IJ = K`, :math:`JK = I`, :math:`KI = J`.
- **Scalar first**: a quaternion is ``(a, b, c, d) = a + bI + cJ + dK``.
- **Active rotations of column vectors**: ``v' = R @ v``, and a unit quaternion ``q``
  turns ``v`` into ``q v q*``; ``q`` and ``-q`` are the same rotation.
- **Radians** everywhere.
- **Euler sequences as in scipy**: ``'xyz'`` (lowercase) turns about the fixed axes
  (extrinsic), ``'XYZ'`` (uppercase) about the moving axes (intrinsic), and the first
  angle is the first turn applied.
- **Q(q) and Q̄(q)** as in the notes: ``q * p == Q(q) p`` (:meth:`Quaternion.left_matrix`)
  and ``p * q == Q̄(q) p`` (:meth:`Quaternion.right_matrix`).

Numeric functions take single values or batches (arrays whose last axes hold the vector,
quaternion or matrix). Batches are computed block by block, and long ones (from about
130,000 items; the reductions mean and align_vectors excepted) shared among threads, by
default as many as there are cores, up to four; the environment variable
``ROTATIONS_THREADS`` sets the number (``ROTATIONS_THREADS=1``: one). Components of any
finite magnitude are taken: where their squares would leave the floats, they are rescaled by
a power of two first; a result beyond the floats is refused with a ValueError. The formulas
run in a floating-point error state of their own, the same on every thread: the caller's
``np.errstate`` does not reach them (an underflow there is harmless, an overflow is rescaled
or refused). A few steps outside them follow the caller's state: the eigenvalue problems of
``mean`` and ``align_vectors``, the sums of ``align_vectors``, and the determinant and SVD
of ``nearest_rotation``.

numpy is the default and the reference. The optional extra ``compiled`` (numba: ``pip
install -e ".[compiled]"`` in the repository) compiles the very kernels of the product,
``to_matrix``, ``rotate``, ``slerp`` and ``axis_angle_to_matrix`` into loops: with
``ROTATIONS_COMPILED=1`` in the environment when rotations is imported, float64 batches
of one shape run there (for the last two, single keys, one float t or one float angle may
go with a batch), with the same values to the bit (for the last two, where numpy's float64
sin, arctan2 and tan are the C library's; the memory layout of a result, such as whether a
product's components are rows of one array, is not promised: it already varies with the
batch size), and anything else (other broadcasts, magnitudes outside the loops' range, an
error: see ``rotations._compiled``) takes the numpy path.

>>> import rotations as rot
>>> I, J, K = rot.Quaternion(0, 1, 0, 0), rot.Quaternion(0, 0, 1, 0), rot.Quaternion(0, 0, 0, 1)
>>> I * J == K
True
>>> rot.Quaternion.from_axis_angle([0, 0, 1], 1.5707963267948966).rotate([1, 0, 0]).round(12)
array([0., 1., 0.])
"""

from . import _backend
from . import quaternion as _q
from .axis_angle import axis_angle_to_matrix, matrix_to_axis_angle
from .euler import SEQUENCES, GimbalLockWarning, euler_to_matrix, matrix_to_euler
from .expmap import angle_between, matrix_to_rotvec, rotvec_to_matrix
from .kinematics import integrate_angular_velocity, interpolate
from .many import align_vectors, mean
from .matrices import (
    ATOL,
    is_rotation_matrix,
    nearest_rotation,
    plane_rotation,
    rot_x,
    rot_y,
    rot_z,
)
from .quaternion import Quaternion, slerp

if _backend.COMPILED:  # the optional extra: loops compiled from the kernels of the modules above
    try:
        from . import _compiled
    except ModuleNotFoundError as exc:
        if exc.name not in ("numba", "llvmlite"):
            raise
        raise ImportError(
            "ROTATIONS_COMPILED=1 needs numba (pip install numba; in the repository, "
            "pip install -e '.[compiled]')"
        ) from exc
    _q._fast = _compiled

__version__ = "0.1.0"

__all__ = [
    "ATOL",
    "GimbalLockWarning",
    "Quaternion",
    "SEQUENCES",
    "align_vectors",
    "angle_between",
    "axis_angle_to_matrix",
    "euler_to_matrix",
    "integrate_angular_velocity",
    "interpolate",
    "is_rotation_matrix",
    "matrix_to_axis_angle",
    "matrix_to_euler",
    "matrix_to_rotvec",
    "mean",
    "nearest_rotation",
    "plane_rotation",
    "rot_x",
    "rot_y",
    "rot_z",
    "rotvec_to_matrix",
    "slerp",
]
