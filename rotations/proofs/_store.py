"""Results decided once and read again, only by the very code that decided them.

The book shows every identity twice: in its chapter and in the proof catalogue, each page
in a kernel of its own. Its build decides the whole catalogue once (with certificates,
:func:`rotations.proofs.certify_all`), writes the results with :func:`save` and names the
file in the environment variable :data:`VARIABLE`; the pages' ``check``, ``report`` and
``certify`` then read them instead of deciding again.

A file is read only when its key is :func:`code_key` of the code that reads it: a digest of
the source of every module of :mod:`rotations` (the kernels and the proofs), the versions
of Python, sympy and numpy, and the ``ROTATIONS_*`` settings. A change to any of them, a
planted sign error included, makes every identity be decided again. Without the variable
nothing is read or written.
"""

from __future__ import annotations

import functools
import hashlib
import os
import pickle
import sys
from dataclasses import replace
from pathlib import Path

VARIABLE = "ROTATIONS_PROOF_STORE"
_PACKAGE = Path(__file__).resolve().parents[1]


def code_key(package: Path = _PACKAGE) -> str:
    """The digest of what a decision depends on (see the module's docstring)."""
    import numpy
    import sympy

    h = hashlib.sha256()
    settings = sorted(
        (k, v) for k, v in os.environ.items() if k.startswith("ROTATIONS_") and k != VARIABLE
    )
    for part in (sys.version, sympy.__version__, numpy.__version__, repr(settings)):
        h.update(part.encode() + b"\0")
    for path in sorted(package.rglob("*.py")):
        h.update(path.relative_to(package).as_posix().encode() + b"\0")
        h.update(path.read_bytes() + b"\0")
    return h.hexdigest()


def save(path: str | os.PathLike, pairs: list) -> None:
    """Write ``(result, certificate status)`` pairs, as ``certify_all`` returns them.

    The certificates themselves are left out (their status is kept): their dummy variables
    would mean other variables in another process.
    """
    results = {r.id: (replace(r, certificate=None), status) for r, status in pairs}
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    tmp.write_bytes(pickle.dumps({"key": code_key(), "results": results}))
    os.replace(tmp, path)  # a reader sees the old file or the whole new one


@functools.lru_cache(maxsize=4)
def _parse(content: bytes, key: str) -> dict:
    try:
        data = pickle.loads(content)
    except Exception:  # not a file of results: nothing is read from it
        return {}
    if not isinstance(data, dict) or data.get("key") != key:
        return {}
    return data["results"]


def stored() -> dict:
    """``{id: (result, certificate status)}`` from the file that :data:`VARIABLE` names,
    when it was written by this code; else empty."""
    path = os.environ.get(VARIABLE)
    if not path:
        return {}
    try:
        content = Path(path).read_bytes()
    except OSError:
        return {}
    return _parse(content, code_key())
