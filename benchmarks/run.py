"""Benchmarks: rotations against the libraries one would pick instead, side by side, in one run.

The peers are scipy's ``Rotation``, numpy-quaternion, quaternionic, rowan, pytransform3d,
transforms3d and pyquaternion (each when installed: ``benchmarks/requirements.txt``, which
``make bench`` installs). The library itself never imports them.

For every operation and batch size N each library gets the same inputs, prepared outside the
timed region in its own types and conventions (scalar-last quaternions, extrinsic or
intrinsic angles, ...), and its result is checked to be the same mathematical object as
rotations' (up to the sign of a quaternion) before anything is timed. The timings are
interleaved: every round times every case once, and the best of k rounds is kept, so that
the load of a shared machine falls on all libraries alike. rotations is timed with its
default threads and with one thread (``rotations._backend.THREADS = 1``, what
``ROTATIONS_THREADS=1`` sets at import), and where it has them with the compiled loops of
the optional extra (``rotations.quaternion._fast``, what ``ROTATIONS_COMPILED=1`` sets). At
the largest N the memory floor of an operation is a plain ``np.add`` that moves as many
bytes as the operation reads and writes, and the peak memory of rotations is measured with
tracemalloc and compared with its output.

Run with ``make bench`` (or ``python benchmarks/run.py``; ``--quick`` for a short run).
"""

from __future__ import annotations

import argparse
import gc
import importlib
import importlib.metadata
import json
import math
import os
import platform
import time
import tracemalloc
import warnings
from collections.abc import Callable
from dataclasses import dataclass, field
from datetime import date
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

import rotations as rot
import rotations._backend as backend
import rotations.quaternion as qmod
from rotations import Quaternion

try:  # the optional extra: numba's loops over the kernels of some operations
    from rotations import _compiled
except ImportError:
    _compiled = None

HERE = Path(__file__).resolve().parent

OURS, OURS_1 = "rotations", "rotations (1 thread)"
OURS_C, OURS_C1 = "rotations (compiled)", "rotations (compiled, 1 thread)"
OURS_ALL = (OURS, OURS_1, OURS_C, OURS_C1)
FLOOR = "memory floor"
# (import name, distribution name); the distribution gives the version
PEERS = {
    "scipy": ("scipy", "scipy"),
    "numpy-quaternion": ("quaternion", "numpy-quaternion"),
    "quaternionic": ("quaternionic", "quaternionic"),
    "rowan": ("rowan", "rowan"),
    "pytransform3d": ("pytransform3d.rotations", "pytransform3d"),
    "transforms3d": ("transforms3d", "transforms3d"),
    "pyquaternion": ("pyquaternion", "pyquaternion"),
}
# compiled element-wise kernels (a C ufunc, numba): reported, not a target at N = 1
COMPILED = {"numpy-quaternion", "quaternionic"}


def _load(name: str):
    try:
        return importlib.import_module(PEERS[name][0])
    except ImportError:
        return None


MODULES = {name: _load(name) for name in PEERS}
if MODULES["numpy-quaternion"] is not None:
    npq = MODULES["numpy-quaternion"]
if MODULES["quaternionic"] is not None:
    qtn = MODULES["quaternionic"]
if MODULES["rowan"] is not None:
    rowan = MODULES["rowan"]
    importlib.import_module("rowan.interpolate")
if MODULES["pytransform3d"] is not None:
    pr = MODULES["pytransform3d"]
    pb = importlib.import_module("pytransform3d.batch_rotations")
if MODULES["transforms3d"] is not None:
    t3 = MODULES["transforms3d"]
    for _m in ("quaternions", "euler", "axangles"):
        importlib.import_module(f"transforms3d.{_m}")
if MODULES["pyquaternion"] is not None:
    PyQ = MODULES["pyquaternion"].Quaternion


_COSTS = """
import time
t = time.perf_counter()
import numpy as np
import rotations
from rotations import Quaternion
out = {"import_s": time.perf_counter() - t}
q, v = Quaternion.from_array(np.random.default_rng(0).normal(size=(5, 4))), np.ones((5, 3))
q1 = q[0]  # Python floats
M1 = rotations.rot_x(0.3)  # (no loop of the extra builds these)
M = np.array([rotations.rot_x(0.1 * k) for k in range(5)])
for name, call in [("product", lambda: q * q), ("to_matrix", q.to_matrix),
                   ("rotate", lambda: q.rotate(v)),
                   ("slerp", lambda: rotations.slerp(q, q, v[:, 0])),
                   ("axis_angle", lambda: rotations.axis_angle_to_matrix(v, v[:, 0])),
                   ("matrix_to_euler", lambda: rotations.matrix_to_euler(M, "xyz")),
                   ("to_matrix_one", q1.to_matrix),
                   ("matrix_to_euler_one", lambda: rotations.matrix_to_euler(M1, "xyz")),
                   ("euler_to_matrix_one", lambda: rotations.euler_to_matrix(v[0], "xyz"))]:
    t = time.perf_counter()
    call()
    out[name + "_first_call_s"] = time.perf_counter() - t
print(repr(out))
"""


def compiled_costs() -> dict:
    """Import time of rotations, and the first calls (which compile the loops), in a fresh
    process with ``ROTATIONS_COMPILED=1`` and without (the best of three processes each)."""
    import ast
    import subprocess
    import sys

    costs = {}
    for flag in ("0", "1"):
        runs = []
        for _ in range(3):
            env = {**os.environ, "ROTATIONS_COMPILED": flag}
            done = subprocess.run([sys.executable, "-c", _COSTS], capture_output=True, text=True,
                                  env=env, check=True)  # fmt: skip
            runs.append(ast.literal_eval(done.stdout.strip().splitlines()[-1]))
        costs["compiled" if flag == "1" else "plain"] = {
            k: min(r[k] for r in runs) for k in runs[0]
        }
    return costs


def version(name: str) -> str:
    return importlib.metadata.version(PEERS[name][1])


# --- the inputs, as plain arrays ---------------------------------------------------------


def data(n: int, seed: int = 0) -> dict:
    """Unit quaternions q, p, vectors, angles, matrices; single items (no batch axis) for n = 1."""
    rng = np.random.default_rng(seed)

    def unit(shape):
        x = rng.normal(size=shape)
        return x / np.linalg.norm(x, axis=-1, keepdims=True)

    q, p, axis = unit((n, 4)), unit((n, 4)), unit((n, 3))
    k0, k1 = unit(4), unit(4)
    k1 = k1 if k0 @ k1 >= 0 else -k1  # every library then takes the same (short) way
    d = {
        "q": q,
        "p": p,
        "M": Rotation.from_quat(q, scalar_first=True).as_matrix(),
        "v": rng.normal(size=(n, 3)),
        "euler": rng.uniform(-math.pi / 2, math.pi / 2, size=(n, 3)),
        "axis": axis,
        "angle": rng.uniform(-math.pi, math.pi, size=n),
        "t": np.linspace(0, 1, n) if n > 1 else np.array([0.3]),
        "pure": axis * rng.uniform(-1.5, 1.5, size=(n, 1)),
        "a": rng.normal(size=(n, 3)),
        "b": rng.normal(size=(n, 3)),
        "key0": k0,
        "key1": k1,
        "n": n,
    }
    d["rotvec"] = d["axis"] * d["angle"][:, None]
    if n == 1:
        for key in ("q", "p", "M", "v", "euler", "axis", "pure", "rotvec"):
            d[key] = d[key][0]
        d["angle"], d["t"] = float(d["angle"][0]), float(d["t"][0])
    return d


# --- the cases -----------------------------------------------------------------------------


@dataclass
class Case:
    """One library doing one operation: ``prepare`` turns the plain inputs into its own
    types (untimed), ``call`` is timed, ``common`` turns its result into a plain array in
    the conventions of rotations (scalar-first quaternions, active matrices, angles in the
    order applied) for the check of equality."""

    lib: str
    prepare: Callable[[dict], Any]
    call: Callable[[Any], Any]
    common: Callable[[Any], np.ndarray] = np.asarray
    single: bool = True  # has an N = 1 form
    batch: bool = True  # has a batch form


@dataclass
class Operation:
    name: str
    compare: str | None  # "quat" (up to sign), "array", "angles" (mod 2π), or None
    cases: list[Case] = field(default_factory=list)
    floats_moved: int = 0  # floats read and written per item, for the memory floor
    main: bool = True  # in the table against every peer (else against scipy only)


def _quat_of(q: Quaternion) -> np.ndarray:
    return q.to_array()


def _ours(prepare, call, common=np.asarray, compiled: bool | str = False) -> list[Case]:
    """rotations on the numpy path, and with the extra if it has a loop for the operation
    (``compiled="single"``: for N = 1 alone; batches are then the numpy path's)."""
    cases = [Case(OURS, prepare, call, common), Case(OURS_1, prepare, call, common)]
    if compiled and _compiled is not None:
        batch = compiled != "single"
        cases += [Case(OURS_C, prepare, call, common, batch=batch),
                  Case(OURS_C1, prepare, call, common, batch=batch)]  # fmt: skip
    return cases


def _Q(d, key="q"):
    return Quaternion.from_array(d[key])


def _scipy_q(d, key="q"):
    return Rotation.from_quat(d[key], scalar_first=True)


def _npq(x):
    return npq.as_quat_array(x) if x.ndim > 1 else npq.quaternion(*x)


def _pyq(x):
    return PyQ(*x)


def _rotate_by_product(q, v):
    """q v q* for the quaternion arrays of numpy-quaternion and quaternionic."""
    return q * v * q.conjugate()


def operations() -> list[Operation]:
    ops = []

    def op(name, compare, floats, *cases, main=True):
        o = Operation(name, compare, floats_moved=floats, main=main)
        for c in cases:
            o.cases.extend(c if isinstance(c, list) else [c])
        ops.append(o)

    have = {name for name, m in MODULES.items() if m is not None}

    def peers(**cases):
        return [c for name, c in cases.items() if name.replace("_", "-") in have]

    qa = np.asarray
    op(
        "product", "quat", 12,
        _ours(lambda d: (_Q(d), _Q(d, "p")), lambda x: x[0] * x[1], _quat_of, compiled=True),
        *peers(
            scipy=Case("scipy", lambda d: (_scipy_q(d), _scipy_q(d, "p")),
                       lambda x: x[0] * x[1], lambda r: r.as_quat(scalar_first=True)),
            numpy_quaternion=Case("numpy-quaternion", lambda d: (_npq(d["q"]), _npq(d["p"])),
                                  lambda x: x[0] * x[1], lambda r: npq.as_float_array(r)),
            quaternionic=Case("quaternionic", lambda d: (qtn.array(d["q"]), qtn.array(d["p"])),
                              lambda x: x[0] * x[1], lambda r: r.ndarray),
            rowan=Case("rowan", lambda d: (d["q"], d["p"]), lambda x: rowan.multiply(*x)),
            pytransform3d=Case("pytransform3d", lambda d: (d["q"], d["p"]),
                               lambda x: (pr.concatenate_quaternions(*x) if x[0].ndim == 1
                                          else pb.batch_concatenate_quaternions(*x))),
            transforms3d=Case("transforms3d", lambda d: (d["q"], d["p"]),
                              lambda x: t3.quaternions.qmult(*x), batch=False),
            pyquaternion=Case("pyquaternion", lambda d: (_pyq(d["q"]), _pyq(d["p"])),
                              lambda x: x[0] * x[1], lambda r: r.elements, batch=False),
        ),
    )  # fmt: skip
    op(
        "quaternion → matrix", "array", 13,
        _ours(_Q, lambda q: q.to_matrix(), compiled=True),
        *peers(
            scipy=Case("scipy", _scipy_q, lambda r: r.as_matrix()),
            numpy_quaternion=Case("numpy-quaternion", lambda d: _npq(d["q"]),
                                  npq.as_rotation_matrix if "numpy-quaternion" in have else None),
            quaternionic=Case("quaternionic", lambda d: qtn.array(d["q"]),
                              lambda q: q.to_rotation_matrix),
            rowan=Case("rowan", lambda d: d["q"], lambda q: rowan.to_matrix(q)),
            pytransform3d=Case("pytransform3d", lambda d: d["q"],
                               lambda q: (pr.matrix_from_quaternion(q) if q.ndim == 1
                                          else pb.matrices_from_quaternions(q))),
            transforms3d=Case("transforms3d", lambda d: d["q"],
                              lambda q: t3.quaternions.quat2mat(q), batch=False),
            pyquaternion=Case("pyquaternion", lambda d: _pyq(d["q"]), lambda q: q.rotation_matrix,
                              batch=False),
        ),
    )  # fmt: skip
    op(
        "matrix → quaternion", "quat", 13,
        _ours(lambda d: d["M"], Quaternion.from_matrix, _quat_of),
        *peers(
            scipy=Case("scipy", lambda d: d["M"], Rotation.from_matrix,
                       lambda r: r.as_quat(scalar_first=True)),
            # nonorthogonal=False: Markley's direct method, not the eigenvalue fit
            numpy_quaternion=Case("numpy-quaternion", lambda d: d["M"],
                                  lambda M: npq.from_rotation_matrix(M, nonorthogonal=False),
                                  lambda r: npq.as_float_array(r)),
            quaternionic=Case("quaternionic", lambda d: d["M"],
                              lambda M: qtn.array.from_rotation_matrix(M, nonorthogonal=False),
                              lambda r: r.ndarray),
            rowan=Case("rowan", lambda d: d["M"], lambda M: rowan.from_matrix(M)),
            pytransform3d=Case("pytransform3d", lambda d: d["M"],
                               lambda M: (pr.quaternion_from_matrix(M) if M.ndim == 2
                                          else pb.quaternions_from_matrices(M))),
            transforms3d=Case("transforms3d", lambda d: d["M"],
                              lambda M: t3.quaternions.mat2quat(M), batch=False),
            pyquaternion=Case("pyquaternion", lambda d: d["M"], lambda M: PyQ(matrix=M),
                              lambda r: r.elements, batch=False),
        ),
    )  # fmt: skip
    op(
        "rotate vectors", "array", 10,
        _ours(lambda d: (_Q(d), d["v"]), lambda x: x[0].rotate(x[1]), compiled=True),
        *peers(
            scipy=Case("scipy", lambda d: (_scipy_q(d), d["v"]), lambda x: x[0].apply(x[1])),
            # their rotate_vectors rotates every vector by every quaternion (an outer
            # product): the element-wise rotation is the product q v q*
            numpy_quaternion=Case("numpy-quaternion",
                                  lambda d: (_npq(d["q"]), npq.from_vector_part(d["v"])),
                                  lambda x: _rotate_by_product(*x), npq.as_vector_part),
            quaternionic=Case("quaternionic",
                              lambda d: (qtn.array(d["q"]), qtn.array.from_vector_part(d["v"])),
                              lambda x: _rotate_by_product(*x), lambda r: r.vector),
            rowan=Case("rowan", lambda d: (d["q"], d["v"]), lambda x: rowan.rotate(*x)),
            pytransform3d=Case("pytransform3d", lambda d: (d["q"], d["v"]),
                               lambda x: pr.q_prod_vector(*x), batch=False),
            transforms3d=Case("transforms3d", lambda d: (d["q"], d["v"]),
                              lambda x: t3.quaternions.rotate_vector(x[1], x[0]), batch=False),
            pyquaternion=Case("pyquaternion", lambda d: (_pyq(d["q"]), d["v"]),
                              lambda x: x[0].rotate(x[1]), batch=False),
        ),
    )  # fmt: skip
    # numpy-quaternion and quaternionic know the z-y-z angles only
    op(
        "euler xyz → matrix", "array", 12,
        _ours(lambda d: d["euler"], lambda e: rot.euler_to_matrix(e, "xyz"), compiled="single"),
        *peers(
            scipy=Case("scipy", lambda d: d["euler"],
                       lambda e: Rotation.from_euler("xyz", e).as_matrix()),
            rowan=Case("rowan", lambda d: tuple(d["euler"].T),
                       lambda e: rowan.to_matrix(rowan.from_euler(*e, "xyz", "extrinsic"))),
            pytransform3d=Case("pytransform3d", lambda d: d["euler"],
                               lambda e: (pr.matrix_from_euler(e, 0, 1, 2, True) if e.ndim == 1
                                          else pb.active_matrices_from_extrinsic_euler_angles(
                                              0, 1, 2, e))),
            transforms3d=Case("transforms3d", lambda d: d["euler"],
                              lambda e: t3.euler.euler2mat(*e, "sxyz"), batch=False),
        ),
    )  # fmt: skip
    op(
        "matrix → euler xyz", "angles", 12,
        _ours(lambda d: d["M"], lambda M: rot.matrix_to_euler(M, "xyz"), compiled=True),
        *peers(
            scipy=Case("scipy", lambda d: d["M"],
                       lambda M: Rotation.from_matrix(M).as_euler("xyz")),
            rowan=Case("rowan", lambda d: d["M"],
                       lambda M: rowan.to_euler(rowan.from_matrix(M), "xyz", "extrinsic")),
            pytransform3d=Case("pytransform3d", lambda d: d["M"],
                               lambda M: pr.euler_from_matrix(M, 0, 1, 2, True), batch=False),
            transforms3d=Case("transforms3d", lambda d: d["M"],
                              lambda M: t3.euler.mat2euler(M, "sxyz"), batch=False),
        ),
    )  # fmt: skip
    op(
        "axis–angle → matrix", "array", 13,
        _ours(lambda d: (d["axis"], d["angle"]), lambda x: rot.axis_angle_to_matrix(*x),
              compiled=True),
        *peers(
            # scipy takes rotation vectors only
            scipy=Case("scipy", lambda d: d["rotvec"],
                       lambda v: Rotation.from_rotvec(v).as_matrix()),
            numpy_quaternion=Case("numpy-quaternion", lambda d: d["rotvec"],
                                  lambda v: npq.as_rotation_matrix(npq.from_rotation_vector(v))),
            quaternionic=Case("quaternionic", lambda d: d["rotvec"],
                              lambda v: qtn.array.from_rotation_vector(v).to_rotation_matrix),
            rowan=Case("rowan", lambda d: (d["axis"], d["angle"]),
                       lambda x: rowan.to_matrix(rowan.from_axis_angle(*x))),
            pytransform3d=Case("pytransform3d", lambda d: (d["axis"], d["angle"]),
                               lambda x: (pr.matrix_from_axis_angle(np.r_[x[0], x[1]])
                                          if x[0].ndim == 1 else
                                          pb.matrices_from_compact_axis_angles(axes=x[0],
                                                                               angles=x[1]))),
            transforms3d=Case("transforms3d", lambda d: (d["axis"], d["angle"]),
                              lambda x: t3.axangles.axangle2mat(*x), batch=False),
            pyquaternion=Case("pyquaternion", lambda d: (d["axis"], d["angle"]),
                              lambda x: PyQ(axis=x[0], angle=x[1]).rotation_matrix, batch=False),
        ),
    )  # fmt: skip
    op(
        "slerp", "quat", 5,
        _ours(lambda d: (_Q(d, "key0"), _Q(d, "key1"), d["t"]), lambda x: rot.slerp(*x),
              _quat_of, compiled=True),
        *peers(
            scipy=Case("scipy",
                       lambda d: (Slerp([0, 1], Rotation.from_quat(
                           np.stack([d["key0"], d["key1"]]), scalar_first=True)), d["t"]),
                       lambda x: x[0](x[1]), lambda r: r.as_quat(scalar_first=True)),
            numpy_quaternion=Case("numpy-quaternion",
                                  lambda d: (_npq(d["key0"]), _npq(d["key1"]), d["t"]),
                                  lambda x: np.slerp_vectorized(*x),
                                  lambda r: npq.as_float_array(r)),
            quaternionic=Case("quaternionic",
                              lambda d: (qtn.array(d["key0"]), qtn.array(d["key1"]),
                                         np.asarray(d["t"])),
                              lambda x: qtn.slerp(*x), lambda r: r.ndarray),
            rowan=Case("rowan", lambda d: (d["key0"], d["key1"], d["t"]),
                       lambda x: rowan.interpolate.slerp(*x)),
            pytransform3d=Case("pytransform3d", lambda d: (d["key0"], d["key1"], d["t"]),
                               lambda x: (pr.quaternion_slerp(*x, shortest_path=True)
                                          if np.ndim(x[2]) == 0 else
                                          pb.quaternion_slerp_batch(*x, shortest_path=True))),
            pyquaternion=Case("pyquaternion", lambda d: (_pyq(d["key0"]), _pyq(d["key1"]), d["t"]),
                              lambda x: PyQ.slerp(*x), lambda r: r.elements, batch=False),
        ),
    )  # fmt: skip

    # Operations of Part III, against scipy only (the nearest scipy operation): name, what
    # to compare, floats moved per item, rotations' call and its result as an array, scipy's
    # inputs, call and result as an array.
    sq = lambda r: r.as_quat(scalar_first=True)  # noqa: E731
    part3 = [
        ("rotvec → quaternion", "quat", 7, lambda d: Quaternion.from_rotvec(d["rotvec"]),
         _quat_of, lambda d: d["rotvec"], Rotation.from_rotvec, sq),
        ("quaternion → rotvec", "array", 7, lambda d: d["Q"].to_rotvec(), qa,
         _scipy_q, lambda r: r.as_rotvec(), qa),
        ("rotvec → matrix", "array", 12, lambda d: rot.rotvec_to_matrix(d["rotvec"]), qa,
         lambda d: d["rotvec"], lambda v: Rotation.from_rotvec(v).as_matrix(), qa),
        ("matrix → rotvec", "array", 12, lambda d: rot.matrix_to_rotvec(d["M"]), qa,
         lambda d: d["M"], lambda M: Rotation.from_matrix(M).as_rotvec(), qa),
        # scipy has no quaternion exp and log: the nearest operations are the rotation vectors
        ("exp (scipy: from_rotvec)", "quat", 7, lambda d: d["pure_q"].exp(), _quat_of,
         lambda d: 2 * d["pure"], Rotation.from_rotvec, sq),
        ("log (scipy: as_rotvec)", None, 8, lambda d: d["Q"].log(), _quat_of,
         _scipy_q, lambda r: r.as_rotvec(), qa),
        # q ** t takes the angle of q in [0, 2π], scipy's power the rotation's in [0, π]
        ("power q ** 0.3", None, 8, lambda d: d["Q"] ** 0.3, _quat_of,
         _scipy_q, lambda r: r**0.3, sq),
        ("mean", "quat", 4, lambda d: rot.mean(d["Q"]), _quat_of,
         _scipy_q, lambda r: r.mean(), sq),
        ("align_vectors", "quat", 6, lambda d: rot.align_vectors(d["a2"], d["b2"]),
         lambda x: x[0].to_array(), lambda d: (d["a2"], d["b2"]),
         lambda x: Rotation.align_vectors(*x), lambda x: x[0].as_quat(scalar_first=True)),
        ("random", None, 4, lambda d: Quaternion.random(None if d["n"] == 1 else d["n"], rng=0),
         _quat_of, lambda d: d["n"], lambda n: Rotation.random(None if n == 1 else n, rng=0), sq),
    ]  # fmt: skip
    for name, compare, floats, ours, ours_common, prepare, theirs, their_common in part3:
        op(name, compare, floats, _ours(lambda d: d, ours, ours_common),
           Case("scipy", prepare, theirs, their_common), main=False)  # fmt: skip
    return ops


def _extra(d: dict) -> dict:
    """Inputs of the Part III operations in rotations' own types (prepared once)."""
    d = dict(d)
    d["Q"] = Quaternion.from_array(d["q"])
    d["pure_q"] = Quaternion(0.0, *np.moveaxis(np.asarray(d["pure"]), -1, 0))
    d["a2"], d["b2"] = np.atleast_2d(d["a"]), np.atleast_2d(d["b"])
    return d


# --- equality --------------------------------------------------------------------------------


def _wrap(x):
    return (x + np.pi) % (2 * np.pi) - np.pi


def difference(kind: str, x, y) -> float:
    x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if x.size != y.size:
        return math.inf
    x = x.reshape(y.shape)  # a single item may come back as a batch of one
    if kind == "quat":
        plus = np.max(np.abs(x - y), axis=-1)
        minus = np.max(np.abs(x + y), axis=-1)
        return float(np.max(np.minimum(plus, minus), initial=0))
    if kind == "angles":
        return float(np.max(np.abs(_wrap(x - y)), initial=0))
    return float(np.max(np.abs(x - y), initial=0))


# --- timing ----------------------------------------------------------------------------------


def _sample(f, x, calls: int, threads: int, compiled: bool = False) -> tuple[float, float]:
    """Seconds per call: elapsed, and processor time of the whole process (all threads)."""
    backend.THREADS = threads
    qmod._fast = _compiled if compiled else None
    try:
        start, cpu = time.perf_counter(), time.process_time()
        for _ in range(calls):
            f(x)
        return (time.perf_counter() - start) / calls, (time.process_time() - cpu) / calls
    finally:
        backend.THREADS = DEFAULT_THREADS
        qmod._fast = None


def _calls(f, x, threads: int, target: float, compiled: bool) -> int:
    """Calls per sample so that one sample lasts about ``target`` seconds."""
    calls = 1
    while True:
        t = _sample(f, x, calls, threads, compiled)[0] * calls
        if t >= target or calls >= 1 << 16:
            return calls
        calls = min(1 << 16, max(calls * 2, int(calls * target / max(t, 1e-9) * 1.2)))


DEFAULT_THREADS = backend.THREADS
MISMATCHES: list[str] = []


@dataclass
class Timed:
    op: str
    lib: str
    f: Callable
    x: Any
    threads: int
    compiled: bool = False
    calls: int = 1
    best: float = math.inf
    best_cpu: float = math.inf


def measure(ops: list[Operation], n: int, rounds: int, target: float, floor: bool) -> dict:
    """Best-of-``rounds`` seconds per call of every case, interleaved; results checked."""
    base = _extra(data(n))
    timed: list[Timed] = []
    checks: dict = {}
    for o in ops:
        ref = None
        for c in o.cases:
            if not (c.single if n == 1 else c.batch):
                continue
            x = c.prepare(base)
            compiled = c.lib in (OURS_C, OURS_C1)
            qmod._fast = _compiled if compiled else None
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                out = c.call(x)  # also compiles numba code before timing
            qmod._fast = None
            if c.lib == OURS:
                ref = c.common(out)
            elif c.lib not in (OURS_1, OURS_C1) and o.compare is not None:
                err = difference(o.compare, c.common(out), ref)
                checks[(o.name, c.lib)] = err
                if not err <= 1e-8:
                    MISMATCHES.append(
                        f"{o.name}, N = {n}: {c.lib} differs from rotations by {err:.3g}; the "
                        "two do not compute the same thing"
                    )
                    continue
            threads = 1 if c.lib in (OURS_1, OURS_C1) else DEFAULT_THREADS
            timed.append(Timed(o.name, c.lib, c.call, x, threads, compiled))
        if floor and o.floats_moved:
            length = o.floats_moved * n // 3  # np.add reads two arrays and writes one
            a, b, out = np.ones(length), np.ones(length), np.empty(length)
            timed.append(Timed(o.name, FLOOR, lambda x: np.add(x[0], x[1], out=x[2]),
                               (a, b, out), 1))  # fmt: skip
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for t in timed:
            t.calls = _calls(t.f, t.x, t.threads, target, t.compiled)
        gc.collect()
        gc.disable()
        try:
            for r in range(rounds):
                # a different starting point every round, so that no case always follows
                # the same neighbour
                shift = (r * 7) % len(timed)
                for t in timed[shift:] + timed[:shift]:
                    wall, cpu = _sample(t.f, t.x, t.calls, t.threads, t.compiled)
                    t.best, t.best_cpu = min(t.best, wall), min(t.best_cpu, cpu)
        finally:
            gc.enable()
    return {
        "times": {(t.op, t.lib): t.best for t in timed},
        "cpu": {(t.op, t.lib): t.best_cpu for t in timed},
        "checks": checks,
    }


def peak_memory(o: Operation, n: int) -> tuple[int, int]:
    base = _extra(data(n))
    case = next(c for c in o.cases if c.lib == OURS)
    x = case.prepare(base)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        tracemalloc.start()
        tracemalloc.reset_peak()
        out = case.call(x)
        _, peak = tracemalloc.get_traced_memory()
        tracemalloc.stop()
    if isinstance(out, tuple):
        out = out[0]
    size = 4 * np.asarray(out.a).nbytes if isinstance(out, Quaternion) else np.asarray(out).nbytes
    return peak, size


# --- the report ------------------------------------------------------------------------------


def rows_of(ops, results, sizes) -> list[dict]:
    rows = []
    for o in ops:
        for n in sizes:
            times = results[n]["times"]
            ours = times[(o.name, OURS)]
            peers = {lib: t for (name, lib), t in times.items()
                     if name == o.name and lib not in (*OURS_ALL, FLOOR)}  # fmt: skip
            row = {"operation": o.name, "n": n, "ours_s": ours,
                   "ours_1thread_s": times[(o.name, OURS_1)]}  # fmt: skip
            if "scipy" in peers:  # the keys the why-quaternions chapter reads
                row["scipy_s"] = peers["scipy"]
                row["ratio"] = ours / peers["scipy"]
            row["peers_s"] = peers
            if peers:
                fastest = min(peers, key=peers.get)
                row["fastest_peer"], row["fastest_peer_s"] = fastest, peers[fastest]
                row["ratio_fastest"] = ours / peers[fastest]
                row["ratio_fastest_1thread"] = row["ours_1thread_s"] / peers[fastest]
                # with the optional extra on: the compiled loops where an operation has them
                row["ratio_fastest_extra"] = row["ratio_fastest"]
                if (o.name, OURS_C) in times:
                    row["ours_compiled_s"] = times[(o.name, OURS_C)]
                    row["ratio_fastest_compiled"] = row["ours_compiled_s"] / peers[fastest]
                    row["ratio_fastest_extra"] = row["ratio_fastest_compiled"]
                plain = {k: v for k, v in peers.items() if k not in COMPILED}
                if plain:
                    best = min(plain, key=plain.get)
                    row["fastest_plain_peer"], row["ratio_fastest_plain"] = best, ours / plain[best]
                    row["ratio_fastest_plain_extra"] = (row.get("ours_compiled_s", ours)
                                                        / plain[best])  # fmt: skip
            if (o.name, FLOOR) in times:
                row["floor_s"] = times[(o.name, FLOOR)]
                row["floor_multiple"] = ours / row["floor_s"]
                row["floor_multiple_1thread"] = row["ours_1thread_s"] / row["floor_s"]
            cpu = {lib: t for (name, lib), t in results[n]["cpu"].items() if name == o.name}
            row["cpu_s"] = cpu  # processor time, which the load of other processes does not inflate
            peers_cpu = {lib: t for lib, t in cpu.items() if lib in peers}
            if peers_cpu:
                fastest = min(peers_cpu, key=peers_cpu.get)
                row["fastest_peer_cpu"] = fastest
                row["ratio_fastest_1thread_cpu"] = cpu[OURS_1] / peers_cpu[fastest]
                if OURS_C1 in cpu:
                    row["ratio_fastest_compiled_1thread_cpu"] = cpu[OURS_C1] / peers_cpu[fastest]
            row["checked_against"] = sorted(lib for (name, lib) in results[n]["checks"]
                                            if name == o.name)  # fmt: skip
            rows.append(row)
    return rows


SHORT = {
    "numpy-quaternion": "npq",
    "quaternionic": "qtnc",
    "pytransform3d": "pt3d",
    "transforms3d": "t3d",
    "pyquaternion": "pyq",
}


def _peak(mem, out) -> str:
    if not mem:
        return "–"
    if out < 1 << 16:  # a reduction (mean, align_vectors): the peak alone
        return f"{mem / 2**20:.0f} MB (output {out} B)"
    return f"{mem / out:.2f}"


def targets(main_ops, get, sizes) -> list[str]:
    """The performance targets, each with the operations that miss it in this run."""
    out = ["## Targets", "", "| target | met | missed by |", "|---|---|---|"]
    if not main_ops:  # --only chose none of the operations the targets are about
        return []

    def check(text, n, key, limit, fmt="{:.2f}"):
        rs = [(o.name, get.get((o.name, n))) for o in main_ops]
        rs = [(name, r[key]) for name, r in rs if r is not None and key in r]
        if not rs:
            return
        bad = [f"{name} " + fmt.format(v) for name, v in rs if v > limit]
        out.append(f"| {text} | {'yes' if not bad else 'no'} | {', '.join(bad) or '–'} |")

    big = max(sizes)
    if big >= 10**6:
        check(f"N = {big:,}: ≤ 1.0 × the fastest peer", big, "ratio_fastest", 1.0)
        check(f"N = {big:,}, one thread: ≤ 1.3 × (processor time)", big,
              "ratio_fastest_1thread_cpu", 1.3)  # fmt: skip
        rows = [(o, get.get((o, big))) for o in ("product", "quaternion → matrix",
                                                 "rotate vectors")]  # fmt: skip
        bad = [f"{o} {r['floor_multiple']:.1f}" for o, r in rows
               if r and "floor_multiple" in r and r["floor_multiple"] > 4]  # fmt: skip
        if any(r and "floor_multiple" in r for _, r in rows):
            out.append("| product, quaternion → matrix, rotate within 4 × the memory floor | "
                       f"{'yes' if not bad else 'no'} | {', '.join(bad) or '–'} |")  # fmt: skip
    extra = any("ratio_fastest_compiled" in r for r in get.values())
    for key, how in [("ratio_fastest", "")] + [("ratio_fastest_extra", ", compiled extra")] * extra:
        if 1000 in sizes:
            check(f"N = 1,000{how}: ≤ 2.0 × the fastest peer", 1000, key, 2.0)
            ratios = [get[(o.name, 1000)][key] for o in main_ops]
            geo = math.exp(sum(map(math.log, ratios)) / len(ratios))
            out.append(f"| N = 1,000{how}: geometric mean ≤ 1.2 | "
                       f"{'yes' if geo <= 1.2 else 'no'} | {geo:.2f} |")  # fmt: skip
        if 10 in sizes:
            check(f"N = 10{how}: ≤ 5 × the fastest peer", 10, key, 5.0)
        if big >= 10**6 and how:
            check(f"N = {big:,}{how}: ≤ 1.0 × the fastest peer", big, key, 1.0)
            check(f"N = {big:,}, one thread{how}: ≤ 1.3 × (processor time)", big,
                  "ratio_fastest_compiled_1thread_cpu", 1.3)  # fmt: skip
            rows = [(o, get.get((o, big))) for o in ("product", "quaternion → matrix",
                                                     "rotate vectors")]  # fmt: skip
            multiple = {o: r["ours_compiled_s"] / r["floor_s"] for o, r in rows
                        if r and "floor_s" in r and "ours_compiled_s" in r}  # fmt: skip
            if multiple:
                bad = [f"{o} {m:.1f}" for o, m in multiple.items() if m > 4]
                out.append(
                    "| product, quaternion → matrix, rotate within 4 × the memory floor"
                    f"{how} | {'yes' if not bad else 'no'} | {', '.join(bad) or '–'} |"
                )
    if 1 in sizes:
        check("N = 1: ≤ 1.0 × the fastest pure-Python/NumPy peer", 1, "ratio_fastest_plain", 1.0)
        if extra:
            check("N = 1, compiled extra: ≤ 1.0 × the fastest pure-Python/NumPy peer", 1,
                  "ratio_fastest_plain_extra", 1.0)  # fmt: skip
        r = get.get(("product", 1))
        if r:
            us = r["ours_s"] * 1e6
            out.append(f"| N = 1: a product ≤ 1 µs | {'yes' if us <= 1 else 'no'} | "
                       f"{us:.2f} µs |")  # fmt: skip
    return out


def summary(ops, rows, meta) -> str:
    sizes = sorted({r["n"] for r in rows})
    big = sizes[-1]
    get = {(r["operation"], r["n"]): r for r in rows}
    head = "| operation | " + " | ".join(f"N = {n:,}" for n in sizes)
    lines = [
        f"Measured {meta['date']} on {meta['machine']}, Python {meta['python']}, numpy "
        f"{meta['numpy']}, {meta['threads']} threads by default; load average "
        f"{meta['load_before']} before and {meta['load_after']} after the run (1, 5 and 15 "
        "minutes; on a machine shared with other work absolute times are inflated, so the "
        "timings are interleaved and the best of "
        f"{meta['rounds']} rounds ({meta.get('big_rounds', meta['rounds'])} at N ≥ 100,000) "
        "is kept: the ratios are what to read).",
        "",
        "Peers: " + ", ".join(f"{k} {v}" for k, v in meta["peers"].items()) + ".",
        "",
        "## Ratio to the fastest peer (default threads)",
        "",
        "Time of rotations / time of the fastest peer that does the operation (below 1: "
        "rotations is faster); the peer is named after the ratio. "
        + ", ".join(f"{v} = {k}" for k, v in SHORT.items())
        + ".",
        "",
        head + " |",
        "|---|" + "---|" * len(sizes),
    ]

    def cell(r, key, peer_key):
        if r is None or key not in r:
            return "–"
        return f"{r[key]:.2f} ({SHORT.get(r[peer_key], r[peer_key])})"

    main_ops = [o for o in ops if o.main]
    for o in main_ops:
        cells = [cell(get.get((o.name, n)), "ratio_fastest", "fastest_peer") for n in sizes]
        lines.append(f"| {o.name} | " + " | ".join(cells) + " |")
    compiled = [o for o in main_ops if any("ratio_fastest_compiled" in get.get((o.name, n), {})
                                           for n in sizes)]  # fmt: skip
    if compiled:
        lines += [
            "",
            "With the optional extra `compiled` (`ROTATIONS_COMPILED=1`: numba's loops over "
            'the kernels of the operations below; the others, and a "–" here, are the '
            "numpy path's, as above):",
            "",
            head + " |",
            "|---|" + "---|" * len(sizes),
        ]
        for o in compiled:
            cells = [cell(get.get((o.name, n)), "ratio_fastest_compiled", "fastest_peer")
                     for n in sizes]  # fmt: skip
            lines.append(f"| {o.name} | " + " | ".join(cells) + " |")
    for n in sizes:
        ratios = [get[(o.name, n)]["ratio_fastest"] for o in main_ops]
        if not ratios:  # --only chose none of the main operations
            continue
        geo = math.exp(sum(map(math.log, ratios)) / len(ratios))
        lines.append(f"\nGeometric mean at N = {n:,}: {geo:.2f}; worst "
                     f"{max(ratios):.2f}.")  # fmt: skip
    lines += ["", *targets(main_ops, get, sizes)]
    lines += [
        "",
        "## At N = 1, against the pure-Python/NumPy peers",
        "",
        "numpy-quaternion and quaternionic compute single quaternions in compiled element-wise "
        "kernels; the ratio here is to the fastest of the others (scipy, whose `Rotation` is "
        "written in Cython, rowan, pytransform3d, transforms3d, pyquaternion).",
        "",
        "| operation | rotations µs | fastest plain peer | ratio | fastest compiled peer µs |",
        "|---|---|---|---|---|",
    ]
    for o in main_ops:
        r = get.get((o.name, 1))
        if r is None:
            continue
        comp = [r["peers_s"][k] for k in COMPILED if k in r["peers_s"]]
        lines.append(
            f"| {o.name} | {r['ours_s'] * 1e6:.2f} | {r.get('fastest_plain_peer', '–')} | "
            f"{r.get('ratio_fastest_plain', float('nan')):.2f} | "
            + (f"{min(comp) * 1e6:.2f}" if comp else "–")
            + " |"
        )
    costs = meta.get("compiled_costs")
    if costs:
        plain, comp = costs["plain"], costs["compiled"]
        lines += [
            "",
            "## What the compiled extra costs",
            "",
            "In a fresh process, the best of three: importing numpy and rotations, and the "
            "first call of each operation on a batch of 5, or on one quaternion, matrix or "
            "set of angles in the last three columns (with the extra, the call that compiles "
            "its loop; one set of Euler angles compiles once for each order of the product, "
            "xyz's here).",
            "",
            "| | import | first product | first quaternion → matrix | first rotate | first slerp "
            "| first axis–angle → matrix | first matrix → Euler | one quaternion → matrix "
            "| one matrix → Euler | one set of Euler angles → matrix |",
            "|---|---|---|---|---|---|---|---|---|---|---|",
        ]

        def secs(x):
            return f"{x:.2f} s" if x >= 0.01 else f"{x * 1e3:.2f} ms"

        for name, c in (("plain numpy", plain), ("`ROTATIONS_COMPILED=1`", comp)):
            keys = ("import_s", "product_first_call_s", "to_matrix_first_call_s",
                    "rotate_first_call_s", "slerp_first_call_s",
                    "axis_angle_first_call_s", "matrix_to_euler_first_call_s",
                    "to_matrix_one_first_call_s", "matrix_to_euler_one_first_call_s",
                    "euler_to_matrix_one_first_call_s")  # fmt: skip
            cells = (secs(c[k]) if k in c else "–" for k in keys)  # "–": not measured then
            lines.append(f"| {name} | " + " | ".join(cells) + " |")
    lines += [
        "",
        "## One thread",
        "",
        "rotations with one thread (`ROTATIONS_THREADS=1`) / the fastest peer, by elapsed "
        "time, and in brackets by processor time (which other processes on the machine do not "
        "inflate; every peer computes in one thread).",
        "",
        head + " |",
        "|---|" + "---|" * len(sizes),
    ]

    def both(r):
        if r is None or "ratio_fastest_1thread" not in r:
            return "–"
        peer = SHORT.get(r["fastest_peer"], r["fastest_peer"])
        return f"{r['ratio_fastest_1thread']:.2f} [{r['ratio_fastest_1thread_cpu']:.2f}] ({peer})"

    for o in main_ops:
        cells = [both(get.get((o.name, n))) for n in sizes]
        lines.append(f"| {o.name} | " + " | ".join(cells) + " |")
    lines += [
        "",
        f"## Memory at N = {big:,}",
        "",
        "The floor is a plain `np.add` on one thread moving as many bytes as the operation "
        "reads and writes (a loop on two threads that reads and writes each byte once can go "
        "below it); peak is the memory rotations allocates (tracemalloc) over the size of its "
        "output.",
        "",
        "| operation | floor ms | rotations / floor | 1 thread / floor | compiled / floor "
        "| peak / output |",
        "|---|---|---|---|---|---|",
    ]
    for o in ops:
        r = get.get((o.name, big))
        if r is None or "floor_s" not in r:
            continue
        mem = r.get("ours_peak_bytes")
        comp = f"{r['ours_compiled_s'] / r['floor_s']:.1f}" if "ours_compiled_s" in r else "–"
        lines.append(
            f"| {o.name} | {r['floor_s'] * 1e3:.2f} | {r['floor_multiple']:.1f} | "
            f"{r['floor_multiple_1thread']:.1f} | {comp} | " + _peak(mem, r["output_bytes"]) + " |"
        )
    other = [o for o in ops if o not in main_ops]
    if other:
        lines += [
            "",
            "## Part III operations, against scipy",
            "",
            "Time of rotations / time of scipy's nearest operation.",
            "",
            head + " |",
            "|---|" + "---|" * len(sizes),
        ]
        for o in other:
            cells = [f"{get[(o.name, n)]['ratio']:.2f}" for n in sizes]
            lines.append(f"| {o.name} | " + " | ".join(cells) + " |")
        unchecked = [o.name for o in ops if o.compare is None]
        lines.append("")
        lines.append("Every result was checked to agree with rotations' to 1e-8 (a quaternion "
                     "up to its sign) before timing" + (", except " + ", ".join(unchecked)
                     + " (not the same mathematical operation, or random)"
                     if unchecked else "") + ".")  # fmt: skip
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", default="1,10,1000,1000000")
    parser.add_argument("--rounds", type=int, default=15, help="timings per case (best kept)")
    parser.add_argument("--big-rounds", type=int, default=7, help="rounds at N >= 100000")
    parser.add_argument("--target", type=float, default=0.004, help="seconds per timing")
    parser.add_argument("--only", default="", help="comma-separated operations")
    parser.add_argument("--quick", action="store_true", help="3 rounds, shorter timings")
    parser.add_argument("--out", default=str(HERE / "results.json"))
    parser.add_argument("--render", action="store_true", help="only rewrite the .md from --out")
    args = parser.parse_args()
    if args.render:
        saved = json.loads(Path(args.out).read_text())
        rows = saved["rows"]
        names = {r["operation"] for r in rows}
        ops = [o for o in operations() if o.name in names]
        text = summary(ops, rows, saved["meta"])
        Path(args.out).with_suffix(".md").write_text("# Benchmarks\n\n" + text + "\n")
        return
    if args.quick:
        args.rounds, args.target = 3, 0.002
    sizes = [int(s) for s in args.sizes.split(",")]
    ops = operations()
    if args.only:
        keep = {s.strip() for s in args.only.split(",")}
        ops = [o for o in ops if o.name in keep]
    load_before = os.getloadavg()
    results = {}
    for n in sizes:
        print(f"N = {n:,} ...", flush=True)
        rounds = args.big_rounds if n >= 100_000 else args.rounds
        results[n] = measure(ops, n, rounds, args.target, floor=n == max(sizes) and n > 1)
    if MISMATCHES:
        raise SystemExit("\n".join(MISMATCHES))
    rows = rows_of(ops, results, sizes)
    if max(sizes) > 1:
        for o in ops:
            row = next(r for r in rows if r["operation"] == o.name and r["n"] == max(sizes))
            row["ours_peak_bytes"], row["output_bytes"] = peak_memory(o, max(sizes))
    meta = {
        "date": date.today().isoformat(),
        "machine": f"{platform.machine()}, {os.cpu_count()} cores, {platform.system()}",
        "python": platform.python_version(),
        "numpy": np.__version__,
        "scipy": version("scipy"),
        "peers": {name: version(name) for name, m in MODULES.items() if m is not None},
        "threads": DEFAULT_THREADS,
        "rounds": args.rounds,
        "big_rounds": args.big_rounds,
        "load_before": " ".join(f"{x:.1f}" for x in load_before),
        "load_after": " ".join(f"{x:.1f}" for x in os.getloadavg()),
        "openblas_coretype": os.environ.get("OPENBLAS_CORETYPE", ""),
        "compiled_costs": compiled_costs() if _compiled is not None else None,
    }
    Path(args.out).write_text(json.dumps({"meta": meta, "rows": rows}, indent=1) + "\n")
    text = summary(ops, rows, meta)
    Path(args.out).with_suffix(".md").write_text("# Benchmarks\n\n" + text + "\n")
    print()
    print(text)


if __name__ == "__main__":
    main()
