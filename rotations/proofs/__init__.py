r"""The catalogue of identities of the notes, each proved on the library's own code.

Every identity builds both of its sides with the functions of :mod:`rotations` applied to
sympy symbols and decides the difference with a decision procedure: ``expand``,
``cancel``, ``groebner`` (the numerator is a combination :math:`\sum c_i g_i` of the
relations, such as :math:`|q|^2 - 1`), ``trig`` (``expand_trig`` and the Pythagorean
identity, then as ``groebner``) or ``exact``. See ``rotations.proofs._core`` for what each
method decides and what the checker refuses, and ``rotations.proofs._verify`` for the
certificates that re-check every ``groebner`` and ``trig`` proof by polynomial arithmetic alone.

>>> from rotations.proofs import check
>>> result = check("2.2-p5-associativity")
>>> result.holds, result.method
(True, 'expand')

The book's build decides the catalogue once and its pages read the results, only where
the library's source files and versions are still the ones decided on
(``rotations.proofs._store``).

Run ``python -m rotations.proofs`` for the whole catalogue, and
``python -m rotations.proofs --verify-certificates`` to re-check the certificates.

A claim of one's own is decided by :func:`prove`, with the same procedures:

>>> import sympy as sp
>>> from rotations import rot_z
>>> a, b = sp.symbols("alpha beta")
>>> prove(rot_z(a) * rot_z(b), rot_z(a + b)).holds
True

Adding an identity to the catalogue
-----------------------------------
The decorator :func:`identity` registers a *build*: a function of no arguments that
returns the residuals, what must be zero, computed with the library's own functions. Its
section decides where the identity is listed (``SECTIONS``, in the order of the
notes), its id must start with the section, and ``covers`` names the public functions
whose code it proves. A ``groebner`` or ``trig`` build that needs relations returns a
:class:`Goal`; a tuple or list is always a list of residuals. The checks of
:func:`prove` apply: no residuals, a build of the wrong shape, ``Float`` constants,
inconsistent relations are refused. For example (in a module of this package, imported
by this file)::

    from ..quaternion import Quaternion
    from ._core import Goal, identity, quat, unit_relation

    q = quat("1")

    @identity(
        "2.2-unit-inverse-is-conjugate",
        "2.2",
        r"|q| = 1 \Rightarrow q^{-1} = q^*",
        "groebner",
        covers=("Quaternion.inverse", "Quaternion.conj"),
    )
    def _():
        return Goal(q.inverse() - q.conj(), assuming=[unit_relation(q)])

``check("2.2-unit-inverse-is-conjugate")`` then decides it, and ``python -m
rotations.proofs`` lists it with the identities of section 2.2.
"""

from __future__ import annotations

import multiprocessing

from . import _store, _verify, beyond, part3, sec1_1, sec1_2, sec2_1, sec2_2, sec2_3  # noqa: F401  (registers them)
from ._core import (
    SECTIONS,
    Goal,
    Identity,
    Refused,
    Result,
    identity,
    prove,
    public_names,
    registry,
)
from ._core import check as _check

__all__ = [
    "NOT_PROVED",
    "Goal",
    "Identity",
    "Refused",
    "Report",
    "Result",
    "SECTIONS",
    "catalogue",
    "certify",
    "certify_all",
    "check",
    "check_all",
    "coverage",
    "coverage_markdown",
    "identity",
    "prove",
    "report",
]

#: Public functions that are tested but not proved, and why (the table of what is proved
#: lists them so; every other public name must be covered by some identity).
NOT_PROVED = {
    "nearest_rotation": "an SVD (numpy.linalg.svd), a numeric algorithm with no symbolic "
    "form; tested against scipy and on perturbed rotations",
    "Quaternion.from_array": "moves numbers into the four components: no formula to prove",
    "Quaternion.to_array": "moves the four components into an array: no formula to prove",
    "Quaternion.components": "returns the four components: no formula to prove",
    "Quaternion.shape": "the shape of a batch: no formula to prove",
}


def catalogue(section: str | None = None) -> list[Identity]:
    """The identities, in the order of the notes; optionally those of one section."""
    if section is not None and section not in SECTIONS:
        raise KeyError(f"unknown section {section!r}; valid sections: {', '.join(SECTIONS)}")
    return [i for i in registry().values() if section is None or i.section == section]


def check(id: str) -> Result:
    """Decide the identity ``id``; returns a :class:`Result` with ``.holds``.

    In a page of the book's build, which has decided it already on the same source files,
    the stored result is read instead (without its certificate: ``rotations.proofs._store``).
    """
    hit = _store.stored().get(id)
    return hit[0] if hit else _check(id)


def certify(id: str) -> tuple[Result, str]:
    """Decide ``id`` and re-check its certificate with ``rotations.proofs._verify``.

    The build runs again, and the certificate must be about what it returns (the same
    residuals and assumptions) before its cofactors are multiplied out.

    Returns the result and the certificate's status: ``"re-verified"``; ``"none needed"``
    for ``expand``, ``cancel`` and ``exact`` (their proof is itself an expansion or an
    exact comparison); else a failure, ``"missing"`` or ``"FAILED: <step>"``.

    >>> certify("2.2-unit-is-rotation")[1]
    're-verified'

    In a page of the book's build, it reads the stored result and status instead, as
    :func:`check` does.
    """
    hit = _store.stored().get(id)
    if hit:
        return hit
    result = _check(id)
    if result.method not in ("groebner", "trig"):
        return result, "none needed"
    if not result.holds:
        return result, "no proof"
    if result.certificate is None:
        return result, "missing"
    ident = registry()[id]
    try:  # the claim, built again: the certificate must be about it
        claim = (ident.build(), ident.relations, ident.subs)
    except Exception as exc:
        return result, f"FAILED: the build does not run again ({type(exc).__name__})"
    why = _verify.verify(result.certificate, claim)
    return result, ("FAILED: " + why) if why else "re-verified"


def _context():
    """Fork where the platform has it (fast, nothing to re-import), else spawn."""
    methods = multiprocessing.get_all_start_methods()
    return multiprocessing.get_context("fork" if "fork" in methods else "spawn")


def _parallel(function, ids: list, processes: int | None) -> list:
    if set(ids) <= _store.stored().keys():
        processes = None  # everything is read: no worker to start
    if not processes or processes < 2 or len(ids) < 2:
        return [function(i) for i in ids]
    from concurrent.futures import ProcessPoolExecutor

    with ProcessPoolExecutor(min(processes, len(ids)), mp_context=_context()) as pool:
        return list(pool.map(function, ids, chunksize=1))


def check_all(section: str | None = None, processes: int | None = None) -> list[Result]:
    """Decide every identity (of one section), in catalogue order.

    With ``processes`` above 1 the identities are shared among worker processes (the
    decisions are independent, and sympy holds the GIL); the results are the same.
    Workers are forked where the platform allows it, else spawned.
    """
    return _parallel(check, [i.id for i in catalogue(section)], processes)


def certify_all(section: str | None = None, processes: int | None = None) -> list:
    """:func:`certify` for every identity (of one section), in catalogue order."""
    return _parallel(certify, [i.id for i in catalogue(section)], processes)


def _cell(text: str) -> str:
    # a pipe, as in |q|, would end the table cell: escape it
    return text.replace("|", "\\|")


def _status(status: str) -> str:
    """A certificate status in a table cell (short: the column is narrow)."""
    if status == "re-verified":
        return "✔ re-verified"
    if status in ("none needed", "no proof"):
        return "not needed" if status == "none needed" else "—"
    return f"✘ **{_cell(status)}**"


class Report(list):
    """A list of :class:`Result` that a notebook shows as a table.

    The table has the columns identity, statement, method and verdict, and a column
    certificate when ``certificates`` (the statuses of :func:`certify`) are given. The time
    each decision took, and why one failed, are in :meth:`details`.
    """

    def __init__(self, results=(), certificates=None):
        super().__init__(results)
        self.certificates = None if certificates is None else list(certificates)
        if self.certificates is not None and len(self.certificates) != len(self):
            raise ValueError("one certificate status per result is needed")

    def section(self, name: str) -> Report:
        """The results of one section, in order."""
        keep = [k for k, r in enumerate(self) if r.section == name]
        statuses = None if self.certificates is None else [self.certificates[k] for k in keep]
        return Report([self[k] for k in keep], statuses)

    def summary(self) -> str:
        proven = sum(r.holds for r in self)
        text = f"{len(self)} identities checked: {proven} proven, {len(self) - proven} failed"
        if self.certificates is not None:
            n = self.certificates.count("re-verified")
            text += f"; {n} certificate{'s' if n != 1 else ''} re-verified"
        return text

    def _repr_markdown_(self) -> str:
        head = "| identity | statement | method | verdict |"
        if self.certificates is not None:
            head += " certif\u00adicate |"  # a soft hyphen: the column is narrow on the site
        lines = [head, "|---" * head.count(" | ") + "|---|"]
        for k, r in enumerate(self):
            verdict = "✔ proven" if r.holds else "✘ **failed**"
            row = f"| `{r.id}` | ${_cell(r.statement)}$ | {r.method} | {verdict} |"
            if self.certificates is not None:
                row += f" {_status(self.certificates[k])} |"
            lines.append(row)
        lines.append("\n" + self.summary())
        return "\n".join(lines)

    def details(self) -> str:
        """A Markdown table of the time each decision took, and why any failed."""
        lines = ["| identity | seconds | detail |", "|---|---|---|"]
        for r in self:
            lines.append(f"| `{r.id}` | {r.seconds:.2f} | {_cell(r.detail) or '—'} |")
        return "\n".join(lines)

    @property
    def holds(self) -> bool:
        """Every identity proven (and, with certificates, every certificate re-verified)."""
        ok = all(r.holds for r in self)
        if self.certificates is not None:
            ok = ok and all(s in ("re-verified", "none needed") for s in self.certificates)
        return ok


def report(*ids: str, section: str | None = None, processes: int | None = None) -> Report:
    """Check the named identities (or a whole section) for display in a chapter.

    >>> report("2.2-p1-norm", "2.2-p3-conjugate-of-product").holds
    True
    """
    if not ids:
        return Report(check_all(section, processes))
    return Report(check(i) for i in ids)


def coverage() -> list[tuple[str, list[str], str]]:
    """What is proved: every public function and method of :mod:`rotations`.

    One row ``(name, ids, note)`` per name of :func:`~rotations.proofs._core.public_names`:
    the ids of the identities that cover it, and for a name in :data:`NOT_PROVED` why it
    is tested but not proved.
    """
    covering: dict[str, list[str]] = {}
    for i in catalogue():
        for name in i.covers:
            covering.setdefault(name, []).append(i.id)
    return [(n, covering.get(n, []), NOT_PROVED.get(n, "")) for n in public_names()]


def _families(ids: list[str]) -> list[str]:
    """Ids grouped by what precedes their last dash: ``euler-lock-d-…`` (24 identities)."""
    groups: dict[str, list[str]] = {}
    for i in ids:
        groups.setdefault(i.rsplit("-", 1)[0], []).append(i)
    out = []
    for prefix, members in groups.items():
        if len(members) < 3:
            out += [f"`{i}`" for i in members]
        elif len(members) <= 4:
            suffixes = ",".join(i.rsplit("-", 1)[1] for i in members)
            out.append(f"`{prefix}-{{{suffixes}}}`")
        else:
            out.append(f"`{prefix}-…` ({len(members)} identities)")
    return out


def coverage_markdown() -> str:
    """:func:`coverage` as a Markdown table (families of ids shown once, with their count)."""
    lines = ["| function or method | proved by |", "|---|---|"]
    for name, ids, note in coverage():
        if ids:
            cell = ", ".join(_families(ids))
        elif note:
            cell = f"tested, not proved: {_cell(note)}"
        else:
            cell = "**neither proved nor listed as tested**"
        lines.append(f"| `{_cell(name)}` | {cell} |")
    return "\n".join(lines)
