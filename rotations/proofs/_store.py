"""Results decided once by the book's build, and read again by its pages.

The book shows every identity twice: in its chapter and in the proof catalogue, each page
in a kernel of its own. Its build names a file in the environment variable
:data:`VARIABLE`, decides the whole catalogue once (with certificates,
:func:`rotations.proofs.certify_all`) and writes the results there with :func:`save`; the
pages' ``check``, ``report``, ``certify`` and ``certify_all``, in kernels that inherit the
variable, then read them instead of deciding again. Without the variable nothing is read.

Each file carries a key, and is read only where :func:`code_key` gives the same key: a
digest of the source files of :mod:`rotations` on disk (every ``*.py``: the kernels and
the proofs), the versions of Python, sympy, mpmath and of the libraries sympy's polynomial
arithmetic may use (gmpy2, python-flint), sympy's ground types, and the ``ROTATIONS_*``
settings. The key is taken before the decisions, and :func:`save` writes nothing if it has
changed by the end (a source file edited meanwhile). A change made in memory, such as the
sign errors that ``tests/test_mutants.py`` plants in a running process, is not seen: the
tests run without the variable, and ``python -m rotations.proofs`` ignores it.

The file is JSON, so reading it runs no code; anything but a list of results of the
expected form is ignored.
"""

from __future__ import annotations

import hashlib
import json
import os
import sys
from importlib import metadata
from pathlib import Path

VARIABLE = "ROTATIONS_PROOF_STORE"
_PACKAGE = Path(__file__).resolve().parents[1]
_TYPES = {"str": str, "bool": bool, "float": float}


def _fields() -> dict:
    """Result's fields but the certificate, with their types (read off the dataclass, so
    that a field added there is kept here too)."""
    from dataclasses import fields

    from ._core import Result

    return {f.name: _TYPES[f.type] for f in fields(Result) if f.name != "certificate"}


def _version(name: str) -> str:
    try:
        return metadata.version(name)
    except metadata.PackageNotFoundError:
        return "absent"


def code_key(package: Path = _PACKAGE) -> str:
    """The digest of what a decision depends on (see the module's docstring)."""
    import numpy
    import sympy
    from sympy.external.gmpy import GROUND_TYPES

    h = hashlib.sha256()
    settings = sorted(
        (k, v) for k, v in os.environ.items() if k.startswith("ROTATIONS_") and k != VARIABLE
    )
    versions = [sys.version, sympy.__version__, numpy.__version__, GROUND_TYPES]
    versions += [_version(name) for name in ("mpmath", "gmpy2", "python-flint")]
    for part in (*versions, repr(settings)):
        h.update(part.encode() + b"\0")
    for path in sorted(package.rglob("*.py")):
        h.update(path.relative_to(package).as_posix().encode() + b"\0")
        h.update(path.read_bytes() + b"\0")
    return h.hexdigest()


def save(path: str | os.PathLike, pairs: list, key: str) -> bool:
    """Write ``(result, certificate status)`` pairs, as ``certify_all`` returns them,
    under ``key`` (:func:`code_key` taken before they were decided); False, and nothing
    written, if the code's key is no longer ``key``.

    The certificates themselves are left out (their status is kept).
    """
    if code_key() != key:
        return False
    results = [
        {"result": {f: getattr(r, f) for f in _fields()}, "status": status} for r, status in pairs
    ]
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f"{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps({"key": key, "results": results}))
    os.replace(tmp, path)  # a reader sees the old file or the whole new one
    return True


def _parse(text: str, key: str) -> dict:
    from ._core import Result

    expected = _fields()
    try:
        data = json.loads(text)
    except ValueError:
        return {}
    if not isinstance(data, dict) or data.get("key") != key:
        return {}
    out = {}
    for item in data.get("results") if isinstance(data.get("results"), list) else ():
        fields = item.get("result") if isinstance(item, dict) else None
        status = item.get("status") if isinstance(item, dict) else None
        if not (
            isinstance(fields, dict)
            and isinstance(status, str)
            and fields.keys() == expected.keys()
            and all(type(fields[f]) is t for f, t in expected.items())
        ):
            return {}  # not a file of results: nothing is read from it
        out[fields["id"]] = (Result(**fields, certificate=None), status)
    return out


_cache: dict = {}


def stored() -> dict:
    """``{id: (result, certificate status)}`` from the file that :data:`VARIABLE` names,
    when its key is this code's; else empty."""
    path = os.environ.get(VARIABLE)
    if not path:
        return {}
    try:
        text = Path(path).read_text()
    except (OSError, UnicodeDecodeError):
        return {}
    key = code_key()
    if (text, key) not in _cache:
        _cache.clear()
        _cache[text, key] = _parse(text, key)
    return _cache[text, key]
