"""The registry of identities and the decision procedures that prove them.

Every identity is reduced to "this expression is zero" (or to an exact comparison of
integers) and decided by one of these methods:

``expand``
    A polynomial identity: every residual expands to 0.
``cancel``
    A rational identity: every residual cancels to 0 (``together`` then ``cancel``).
``groebner``
    An identity that holds on a variety, such as unit quaternions: the numerator of every
    residual reduces to 0 modulo a Gröbner basis of the defining relations (for example
    :math:`a^2+b^2+c^2+d^2-1`). Membership in the ideal implies the identity wherever the
    relations hold.
``trig``
    A trigonometric identity: ``expand_trig`` turns sines and cosines of sums and
    multiples into those of single symbols; each :math:`\\sin x, \\cos x` then becomes a new
    variable with the relation :math:`\\sin^2 x + \\cos^2 x = 1`, each square root
    :math:`\\sqrt{B}` a variable :math:`s` with :math:`s^2 = B`, and the result is decided as
    for ``groebner``.
``exact``
    A statement about specific numbers (integers, rationals), decided in exact arithmetic.

A residual that does not reduce to zero is a failure; so is any check that cannot be
put in one of these forms. No numeric evaluation is ever used.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field

import sympy as sp

METHODS = ("expand", "cancel", "groebner", "trig", "exact")


class Refused(ValueError):
    """A build or claim that the checker will not decide (it is a failure, never a proof)."""


@dataclass(frozen=True)
class Goal:
    r"""Residuals that must vanish wherever the relations ``assuming`` vanish.

    A ``groebner`` or ``trig`` build that needs relations of its own returns a ``Goal``;
    a plain tuple or list returned by a build is always a list of residuals.

    Parameters
    ----------
    residuals : expression, Matrix, Quaternion or (nested) list of them
        What must be zero.
    assuming : expression, ``Eq`` or (nested) list of them
        The relations, each meaning "= 0" (an ``Eq(x, y)`` means :math:`x - y = 0`).
    """

    residuals: object
    assuming: tuple = ()

    def __post_init__(self):
        a = self.assuming
        if not isinstance(a, (list, tuple)):
            a = (a,)
        object.__setattr__(self, "assuming", tuple(a))


@dataclass(frozen=True)
class Identity:
    """One identity of the catalogue.

    ``build`` returns the residuals (expressions, matrices, quaternions or nested lists of
    them that must vanish) for the methods ``expand``, ``cancel``, ``groebner`` and
    ``trig``; a ``groebner`` or ``trig`` build may return a :class:`Goal` to add relations
    of its own. For ``exact`` it returns a boolean or a list of booleans that were computed
    in exact arithmetic.
    """

    id: str
    section: str
    statement: str
    method: str
    build: Callable[[], object] = field(repr=False)
    relations: tuple = ()
    subs: dict | None = None


@dataclass(frozen=True)
class Result:
    """The outcome of checking one identity."""

    id: str
    section: str
    statement: str
    method: str
    holds: bool
    seconds: float
    detail: str = ""

    @property
    def verdict(self) -> str:
        return "proven" if self.holds else "FAILED"

    def _repr_markdown_(self) -> str:
        mark = "✔ proven" if self.holds else "✘ **failed**"
        extra = f" ({self.detail})" if self.detail and not self.holds else ""
        return (
            f"{mark}: `{self.id}`, ${self.statement}$, by *{self.method}* "
            f"in {self.seconds:.2f} s{extra}"
        )

    def _repr_latex_(self) -> str:
        word = r"\text{proven}" if self.holds else r"\text{FAILED}"
        return rf"$\boxed{{{self.statement}}}\quad {word}\ (\texttt{{{self.method}}})$"

    def __bool__(self) -> bool:
        return self.holds


_REGISTRY: dict[str, Identity] = {}


def identity(id: str, section: str, statement: str, method: str, **kw):
    """Decorator registering ``build`` as the identity ``id``."""
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}")

    def register(build):
        if id in _REGISTRY:
            raise ValueError(f"duplicate identity id {id!r}")
        _REGISTRY[id] = Identity(id, section, statement, method, build, **kw)
        return build

    return register


def registry() -> dict[str, Identity]:
    return _REGISTRY


# --- residual plumbing ---------------------------------------------------------------


def _entries(residuals, what: str = "residual") -> list:
    """Flatten expressions, matrices, quaternions and nested lists into expressions.

    Anything else (a boolean, a relation such as ``x < y``, a float array, a string) is
    refused. For ``what="relation"``, an ``Eq(x, y)`` is read as :math:`x - y`.
    """
    from ..quaternion import Quaternion

    out: list = []
    stack = [residuals]
    while stack:
        r = stack.pop()
        if isinstance(r, Quaternion):
            stack.extend(reversed(r.components()))
        elif isinstance(r, sp.MatrixBase):
            out.extend(r)
        elif isinstance(r, (list, tuple)):
            stack.extend(reversed(r))
        elif what == "relation" and isinstance(r, sp.Equality):
            stack.append(r.lhs - r.rhs)
        elif isinstance(r, sp.Expr) or (isinstance(r, int) and not isinstance(r, bool)):
            out.append(sp.sympify(r))  # (a Symbol is also a sympy Boolean: test Expr first)
        elif isinstance(r, (bool, sp.logic.boolalg.Boolean)):
            raise Refused(f"a {what} must be an expression, got the boolean {r!r}")
        elif isinstance(r, float):
            raise Refused(f"a {what} contains the float {r!r}; constants must be exact")
        else:
            raise Refused(f"cannot read {type(r).__name__} {r!r} as a {what}")
    for e in out:
        if e.has(sp.Float):
            raise Refused(f"a {what} contains a Float ({sp.sstr(e)[:60]}); constants must be exact")
    return out


def _numerator(e) -> sp.Expr:
    num, _ = sp.fraction(sp.together(e))
    return sp.expand(num)


def _algebraize(exprs: list, subs: dict | None):
    """Replace sin, cos and square roots by new variables; return them with relations."""
    relations: list = []
    names: list = []
    trig: dict = {}
    roots: dict = {}
    out = []
    for e in exprs:
        if subs:
            e = e.subs(subs)
        # sin(Ω(1 - u/Ω)) → sin(Ω - u), so that expand_trig sees sums of symbols
        e = e.replace(
            lambda x: isinstance(x, (sp.sin, sp.cos)), lambda x: x.func(sp.expand(x.args[0]))
        )
        e = sp.expand_trig(e)
        for f in sorted(e.atoms(sp.sin, sp.cos), key=sp.default_sort_key):
            x = f.args[0]
            if not x.is_Symbol:
                raise Refused(f"cannot decide: trigonometric function of {x}")
            if x not in trig:
                S, C = sp.Dummy(f"S_{x}"), sp.Dummy(f"C_{x}")
                trig[x] = (S, C)
                relations.append(S**2 + C**2 - 1)
                names += [S, C]
        e = e.xreplace({sp.sin(x): S for x, (S, _) in trig.items()})
        e = e.xreplace({sp.cos(x): C for x, (_, C) in trig.items()})
        for p in sorted(e.atoms(sp.Pow), key=sp.default_sort_key):
            if p.exp.is_Rational and p.exp.q == 2 and p.base not in roots:
                s = sp.Dummy("s")
                roots[p.base] = s
                relations.append(s**2 - p.base)
                names.append(s)
        e = e.replace(
            lambda p: p.is_Pow and p.exp.is_Rational and p.exp.q == 2,
            lambda p: roots[p.base] ** p.exp.p,
        )
        out.append(e)
    return out, relations, names


def _reduce_modulo(exprs: list, relations: list, first: list) -> str:
    """'' if every numerator lies in the ideal of ``relations``; else what is left."""
    nums = [n for n in (_numerator(e) for e in exprs) if n != 0]
    relations = [r for r in (sp.expand(r) for r in relations) if r != 0]
    if any(r.is_number for r in relations):
        raise Refused("the relations are inconsistent: 1 lies in their ideal")
    if not relations:
        return f"remainder {sp.sstr(nums[0])[:80]}" if nums else ""
    others = set().union(*(n.free_symbols for n in nums), *(r.free_symbols for r in relations))
    gens = list(first) + sorted(others - set(first), key=sp.default_sort_key)
    basis = sp.groebner(relations, *gens, order="lex")
    if basis.exprs == [1]:
        raise Refused("the relations are inconsistent: 1 lies in their ideal")
    for n in nums:
        _, rem = basis.reduce(n)
        if sp.expand(rem) != 0:
            return f"remainder {sp.sstr(rem)[:80]}"
    return ""


def _flags(built) -> list:
    """The booleans of an ``exact`` build; anything that is not a boolean is refused."""
    flags = list(built) if isinstance(built, (list, tuple)) else [built]
    if not flags:
        raise Refused("no comparisons: an empty build proves nothing")
    for f in flags:
        if not (isinstance(f, (bool, sp.logic.boolalg.BooleanAtom))):
            raise Refused(f"an exact build must return booleans, got {type(f).__name__} {f!r}")
    return flags


def decide_built(method: str, built, relations=(), subs: dict | None = None) -> str:
    """Decide what a build returned with ``method``; '' when proven, else why not.

    Raises :class:`Refused` when the build does not have the shape its method requires.
    """
    if method not in METHODS:
        raise Refused(f"unknown method {method!r}; valid methods: {', '.join(METHODS)}")
    if method == "exact":
        if isinstance(built, Goal):
            raise Refused("an exact build returns booleans, not a Goal")
        bad = [i for i, f in enumerate(_flags(built)) if f is not True and f != sp.true]
        return f"exact comparison {bad[0]} is false" if bad else ""
    relations = list(relations)
    if isinstance(built, Goal):
        if method not in ("groebner", "trig"):
            raise Refused(f"a {method} build returns residuals, not a Goal with relations")
        relations += list(built.assuming)
        built = built.residuals
    exprs = _entries(built)
    if not exprs:
        raise Refused("no residuals: an empty build proves nothing")
    rels = _entries(relations, "relation")
    if rels and method not in ("groebner", "trig"):
        raise Refused(f"the {method} method takes no relations")
    if method == "expand":
        bad = [e for e in exprs if sp.expand(e) != 0]
        return f"nonzero: {sp.sstr(sp.expand(bad[0]))[:80]}" if bad else ""
    if method == "cancel":
        bad = [e for e in exprs if sp.cancel(sp.together(e)) != 0]
        return f"nonzero: {sp.sstr(sp.cancel(bad[0]))[:80]}" if bad else ""
    if method == "groebner":
        if not rels:
            raise Refused("a groebner identity needs relations")
        return _reduce_modulo(exprs, rels, [])
    exprs, trig_rels, names = _algebraize(exprs + rels, subs)
    exprs, rels = exprs[: len(exprs) - len(rels)], exprs[len(exprs) - len(rels) :]
    return _reduce_modulo(exprs, rels + trig_rels, names)


def decide(ident: Identity) -> str:
    """Run the identity's method on its build; '' when proven, else why not."""
    return decide_built(ident.method, ident.build(), ident.relations, ident.subs)


def check(id: str) -> Result:
    """Decide one identity of the catalogue; an unknown id is a ``KeyError``."""
    if id not in _REGISTRY:
        raise KeyError(f"unknown identity {id!r}; valid ids: {', '.join(_REGISTRY)}")
    ident = _REGISTRY[id]
    start = time.perf_counter()
    try:
        why = decide(ident)
    except Refused as exc:
        why = f"refused: {exc}"
    except Exception as exc:  # a check that cannot run is a failure, never a pass
        why = f"{type(exc).__name__}: {exc}"
    seconds = time.perf_counter() - start
    return Result(ident.id, ident.section, ident.statement, ident.method, not why, seconds, why)


# --- symbols shared by the sections --------------------------------------------------


def quat(tag: str = ""):
    """A quaternion of four fresh symbols ``a{tag}, b{tag}, c{tag}, d{tag}``."""
    from ..quaternion import Quaternion

    return Quaternion(*sp.symbols(f"a{tag} b{tag} c{tag} d{tag}"))


def unit_relation(q) -> sp.Expr:
    """The polynomial :math:`|q|^2 - 1`, zero exactly on unit quaternions."""
    return q.norm_squared() - 1


def rows_and_columns(R: sp.Matrix) -> list:
    """Residuals of the seven properties: RᵀR = I (columns), RRᵀ = I (rows), det R = 1."""
    n = R.shape[0]
    return [R.T * R - sp.eye(n), R * R.T - sp.eye(n), R.det() - 1]
