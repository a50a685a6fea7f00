"""Shared fixtures: seeded random inputs and the named hard cases of every test module."""

import itertools
import math
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, settings

SEED = 20261213

# The tests decide every proof themselves: results the book's build stored are keyed on the
# source files, and would not see the sign errors the mutation tests plant in memory.
os.environ.pop("ROTATIONS_PROOF_STORE", None)

# Property tests never flake: no deadline (the machine is shared, two cores), and under CI
# the examples are derandomized, so that every run tries the same ones.
settings.register_profile(
    "ci", derandomize=True, deadline=None, database=None, print_blob=True,
    suppress_health_check=[HealthCheck.too_slow],
)  # fmt: skip
settings.register_profile("dev", deadline=None, suppress_health_check=[HealthCheck.too_slow])
settings.load_profile("ci" if os.environ.get("CI") else "dev")


def pytest_configure(config):
    # an unexpected gimbal lock is a test failure; tests that expect one use pytest.warns
    config.addinivalue_line("filterwarnings", "error::rotations.GimbalLockWarning")


# (axis, angle): the rotations where conversions most often go wrong
EDGE_ROTATIONS = {
    "identity": ((1.0, 0.0, 0.0), 0.0),
    "half-turn-x": ((1.0, 0.0, 0.0), math.pi),
    "half-turn-y": ((0.0, 1.0, 0.0), math.pi),
    "half-turn-z": ((0.0, 0.0, 1.0), math.pi),
    "half-turn-110": ((1.0, 1.0, 0.0), math.pi),
    "half-turn-1-23": ((1.0, -2.0, 3.0), math.pi),
    "pi-minus-1e-8": ((1.0, -2.0, 3.0), math.pi - 1e-8),
    "pi-plus-1e-8": ((1.0, -2.0, 3.0), math.pi + 1e-8),
    "tiny-1e-12": ((0.3, 0.4, -0.5), 1e-12),
    "quarter-turn-z": ((0.0, 0.0, 1.0), math.pi / 2),
    "minus-quarter-turn-x": ((1.0, 0.0, 0.0), -math.pi / 2),
}

# every nonzero quaternion whose components lie in {0, ±1}
GRID_QUATERNIONS = [q for q in itertools.product((-1.0, 0.0, 1.0), repeat=4) if any(q)]


@pytest.fixture
def rng():
    return np.random.default_rng(SEED)


@pytest.fixture(params=list(EDGE_ROTATIONS), ids=list(EDGE_ROTATIONS))
def edge_rotation(request):
    axis, angle = EDGE_ROTATIONS[request.param]
    return np.array(axis) / np.linalg.norm(axis), angle


@pytest.fixture(params=range(len(GRID_QUATERNIONS)), ids=lambda i: str(GRID_QUATERNIONS[i]))
def grid_quaternion(request):
    return np.array(GRID_QUATERNIONS[request.param])


def random_unit_quaternions(rng, n):
    q = rng.normal(size=(n, 4))
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def same_up_to_sign(p, q, atol=1e-12):
    """Quaternions ``(..., 4)`` equal up to the free sign of the double cover."""
    p, q = np.asarray(p), np.asarray(q)
    return np.all(np.minimum(np.abs(p - q).max(axis=-1), np.abs(p + q).max(axis=-1)) <= atol)


ROOT = Path(__file__).resolve().parents[1]


def build_book(source: Path, out: Path, *flags: str) -> subprocess.CompletedProcess:
    """``jupyter-book build`` of ``source`` into ``out``, output captured."""
    jb = Path(sys.executable).with_name("jupyter-book")
    return subprocess.run(
        [str(jb), "build", str(source), "--path-output", str(out), *flags],
        capture_output=True,
        text=True,
        timeout=1800,
    )


@pytest.fixture(scope="session")
def built_book(tmp_path_factory):
    """The whole book, built once per test session as `make html` builds it (-W -n)."""
    out = tmp_path_factory.mktemp("book")
    cache = out / "_build" / ".jupyter_cache"
    pre = [sys.executable, str(ROOT / "book" / "_ext" / "preexecute.py"), str(cache)]
    subprocess.run(pre, check=True, capture_output=True, timeout=1800)
    result = build_book(ROOT, out, "-W", "-n", "--keep-going")
    return result, out / "_build" / "html"


# Debian's Chromium, driven by both browser tests (the site's pages and JupyterLab)
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
CHROMIUM_ARGS = [
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
]


@pytest.fixture(scope="module")
def chromium():
    if not Path(CHROMIUM).exists():
        if os.environ.get("CI"):
            pytest.fail("chromium is missing; .ci/run installs Debian's chromium package")
        pytest.skip("no chromium on this machine (apt-get install chromium)")
    pytest.importorskip("playwright.sync_api")
    return CHROMIUM
