r"""The registry of identities and the decision procedures that prove them.

Every identity is reduced to "this expression is zero" (or to an exact comparison of
integers) and decided by one of these methods:

``expand``
    A polynomial identity: every residual expands to 0.
``cancel``
    A rational identity: every residual, brought over one denominator (``together``), has
    a numerator that expands to 0 (failing that, it is cancelled, ``cancel``, which then
    must give 0, or says what is left), so it is 0 wherever its denominators are not.
``groebner``
    An identity that holds on a variety, such as unit quaternions: the numerator :math:`N`
    of every residual lies in the ideal of the relations :math:`g_i` (for example
    :math:`a^2+b^2+c^2+d^2-1`), shown by cofactors :math:`c_i` with
    :math:`N = \sum_i c_i g_i`. Then :math:`N` vanishes wherever the relations do.
``trig``
    A trigonometric identity: ``expand_trig`` turns sines and cosines of sums and
    multiples into those of single symbols; each :math:`\sin x, \cos x` then becomes a new
    variable with the relation :math:`\sin^2 x + \cos^2 x = 1`, each square root
    :math:`\sqrt{B}` a variable :math:`s` with :math:`s^2 = B`, and the result is decided as
    for ``groebner``.
``exact``
    A statement about specific numbers (integers, rationals), decided in exact arithmetic.

The cofactors of a ``groebner`` or ``trig`` proof are kept as its
:class:`~rotations.proofs._verify.Certificate`, which
:func:`~rotations.proofs._verify.verify` re-checks by polynomial arithmetic alone.

A residual that does not reduce to zero is a failure; so is any check that cannot be
put in one of these forms. The checker *refuses* (a failure with the reason, never a
proof): a build with no residuals; a build whose return does not fit its method (a
:class:`Goal` for ``expand`` or ``cancel``, booleans for any method but ``exact``,
anything but booleans for ``exact``); relations with 1 in their ideal; a ``Float`` in a
residual or a relation (constants must be exact); sines and cosines of anything that
``expand_trig`` cannot bring to single symbols; an assumption divided by a function or a
root (its numerator vanishes where it does only where that denominator is finite). No
numeric evaluation is ever used.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace

import sympy as sp

from . import _groebner
from ._verify import Certificate, Entry

METHODS = ("expand", "cancel", "groebner", "trig", "exact")
SECTIONS = ("1.1", "1.2", "2.1", "2.2", "2.3", "euler", "interp", "expmap", "kinematics", "many")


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

    Examples
    --------
    >>> import sympy as sp
    >>> a, b = sp.symbols("a b")
    >>> Goal(a**4 - 1, assuming=[sp.Eq(a**2, 1)]).assuming
    (Eq(a**2, 1),)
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
    in exact arithmetic. ``covers`` names the public functions and methods of
    :mod:`rotations` (``"slerp"``, ``"Quaternion.to_matrix"``) whose code the identity
    proves.
    """

    id: str
    section: str
    statement: str
    method: str
    build: Callable[[], object] = field(repr=False)
    relations: tuple = ()
    subs: dict | None = None
    covers: tuple = ()


@dataclass(frozen=True)
class Result:
    """The outcome of checking one identity (or one claim of :func:`~rotations.proofs.prove`).

    ``detail`` says why it failed (the residual or remainder that is not zero, or why the
    checker refused); ``certificate`` holds the cofactors of a ``groebner`` or ``trig``
    proof (see ``rotations.proofs._verify``).
    """

    id: str
    section: str
    statement: str
    method: str
    holds: bool
    seconds: float
    detail: str = ""
    certificate: Certificate | None = field(default=None, repr=False, compare=False)

    @property
    def verdict(self) -> str:
        return "proven" if self.holds else "FAILED"

    def _repr_markdown_(self) -> str:
        mark = "✔ proven" if self.holds else "✘ **failed**"
        extra = f" ({self.detail})" if self.detail and not self.holds else ""
        name = f"`{self.id}`, " if self.id != "claim" else ""
        return f"{mark}: {name}${self.statement}$, by *{self.method}*{extra}"

    def _repr_latex_(self) -> str:
        word = r"\text{proven}" if self.holds else r"\text{FAILED}"
        return rf"$\boxed{{{self.statement}}}\quad {word}\ (\texttt{{{self.method}}})$"

    def __bool__(self) -> bool:
        return self.holds


_REGISTRY: dict[str, Identity] = {}


def identity(
    id: str,
    section: str,
    statement: str,
    method: str,
    *,
    relations=(),
    subs: dict | None = None,
    covers: tuple = (),
):
    r"""Decorator registering ``build`` as the identity ``id`` of the catalogue.

    Parameters
    ----------
    id : str
        A unique name that starts with the section, as in ``"2.2-p1-norm"``.
    section : str
        One of ``SECTIONS``.
    statement : str
        The claim, in LaTeX (shown in the tables between dollars).
    method : str
        One of ``METHODS``.
    relations : expressions or ``Eq``, optional
        For ``groebner`` and ``trig``: what the claim assumes, each "= 0".
    subs : dict, optional
        For ``trig``: a change of variables made first, such as ``{theta: 2 * phi}``
        so that :math:`\theta/2` becomes a symbol (it must reach every value).
    covers : tuple of str, optional
        The public names of :mod:`rotations` whose code the identity proves.

    Raises
    ------
    ValueError
        At registration, when the id is taken or does not start with the section, the
        section or method is unknown, relations or ``subs`` do not belong to the method,
        a relation is not an exact expression, or a name in ``covers`` is not public.
    """
    if method not in METHODS:
        raise ValueError(f"unknown method {method!r}; valid methods: {', '.join(METHODS)}")
    if section not in SECTIONS:
        raise ValueError(f"unknown section {section!r}; valid sections: {', '.join(SECTIONS)}")
    if not id.startswith(section + "-"):
        raise ValueError(f"identity id {id!r} must start with its section {section + '-'!r}")
    if not isinstance(statement, str) or not statement.strip():
        raise ValueError(f"identity {id!r} needs a statement")
    relations = tuple(relations) if isinstance(relations, (list, tuple)) else (relations,)
    if relations and method not in ("groebner", "trig"):
        raise ValueError(f"identity {id!r}: the {method} method takes no relations")
    if subs and method != "trig":
        raise ValueError(f"identity {id!r}: only the trig method takes subs")
    _entries(relations, "relation")  # a Refused (a ValueError) for booleans, floats, ...
    covers = (covers,) if isinstance(covers, str) else tuple(covers)
    unknown = [c for c in covers if c not in public_names()]
    if unknown:
        raise ValueError(f"identity {id!r} covers {unknown[0]!r}, which is not a public name")

    def register(build):
        if id in _REGISTRY:
            raise ValueError(f"duplicate identity id {id!r}")
        if not callable(build):
            raise ValueError(f"identity {id!r}: the build must be a function")
        _REGISTRY[id] = Identity(id, section, statement, method, build, relations, subs, covers)
        return build

    return register


def registry() -> dict[str, Identity]:
    """The registered identities by id, in the order of the notes (see ``SECTIONS``)."""
    rank = {s: k for k, s in enumerate(SECTIONS)}
    ordered = sorted(_REGISTRY.values(), key=lambda i: rank.get(i.section, len(rank)))
    return {i.id: i for i in ordered}


# --- what is public ----------------------------------------------------------------------


def public_names() -> list[str]:
    """Every public function and method of :mod:`rotations`, as ``covers`` names them.

    The functions of ``rotations.__all__`` and the public methods (and class methods) of
    :class:`~rotations.Quaternion`, arithmetic operators included (``Quaternion.__mul__``);
    constants and classes that compute nothing (``SEQUENCES``, ``GimbalLockWarning``) are
    not listed.
    """
    import inspect

    import rotations

    names = []
    for name in rotations.__all__:
        obj = getattr(rotations, name)
        if inspect.isfunction(obj):
            names.append(name)
    operators = {"__add__", "__sub__", "__neg__", "__mul__", "__rmul__", "__truediv__", "__pow__"}
    for name, obj in vars(rotations.Quaternion).items():
        if name.startswith("_") and name not in operators:
            continue
        if isinstance(obj, (classmethod, staticmethod, property)) or inspect.isfunction(obj):
            names.append(f"Quaternion.{name}")
    return names


# --- residual plumbing ---------------------------------------------------------------


def _entries(residuals, what: str = "residual") -> list:
    """Flatten expressions, matrices, quaternions and nested lists into expressions.

    Anything else (a boolean, a relation such as ``x < y``, a float, a string) is refused.
    For ``what="relation"``, an ``Eq(x, y)`` is read as :math:`x - y`.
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


def _fraction(e) -> tuple[sp.Expr, sp.Expr]:
    """``(numerator, denominator)`` of ``e`` over one denominator, the numerator expanded."""
    if not any(p.exp.is_negative for p in e.atoms(sp.Pow)):
        return sp.expand(e), sp.S.One  # a polynomial in its atoms: no together needed
    num, den = sp.fraction(sp.together(e))
    return sp.expand(num), den


def _is_half_power(p) -> bool:
    return p.is_Pow and p.exp.is_Rational and p.exp.q == 2


_RECIPROCAL = {
    sp.tan: lambda x: sp.sin(x) / sp.cos(x),
    sp.cot: lambda x: sp.cos(x) / sp.sin(x),
    sp.sec: lambda x: 1 / sp.cos(x),
    sp.csc: lambda x: 1 / sp.sin(x),
}


class _Algebra:
    """Sines, cosines and square roots replaced by variables, with their relations."""

    def __init__(self):
        self.trig: dict = {}  # x -> (S, C)
        self.roots: dict = {}  # B (algebraic) -> s
        self.names: dict = {}  # variable -> meaning
        self.relations: list = []  # S² + C² - 1, s² - B
        self.kinds: list = []

    def order(self) -> list:
        """Roots (the outermost first), then sines and cosines: the first variables of the
        lexicographic order, so that each relation leads with its own square."""
        trig = [v for pair in self.trig.values() for v in pair]
        return list(reversed(self.roots.values())) + trig

    def __call__(self, e, subs):
        if subs:
            e = e.subs(subs)
        e = e.replace(lambda x: type(x) in _RECIPROCAL, lambda x: _RECIPROCAL[type(x)](x.args[0]))
        # sin(Ω(1 - u/Ω)) → sin(Ω - u), so that expand_trig sees sums of symbols
        e = e.replace(
            lambda x: isinstance(x, (sp.sin, sp.cos)), lambda x: x.func(sp.expand(x.args[0]))
        )
        e = sp.expand_trig(e)
        for f in sorted(e.atoms(sp.sin, sp.cos), key=sp.default_sort_key):
            x = f.args[0]
            if not x.is_Symbol:
                raise Refused(f"cannot decide: trigonometric function of {x}")
            if x not in self.trig:
                S, C = sp.Dummy(f"S_{x}"), sp.Dummy(f"C_{x}")
                self.trig[x] = (S, C)
                self.names[S], self.names[C] = sp.sin(x), sp.cos(x)
                self.relations.append(S**2 + C**2 - 1)
                self.kinds.append(("pythagoras", S, C))
        e = e.xreplace({sp.sin(x): S for x, (S, _) in self.trig.items()})
        e = e.xreplace({sp.cos(x): C for x, (_, C) in self.trig.items()})
        while True:  # square roots, the innermost first
            halves = [p for p in e.atoms(sp.Pow) if _is_half_power(p)]
            inner = [p for p in halves if not any(_is_half_power(x) for x in p.base.atoms(sp.Pow))]
            if not inner:
                return e
            # one variable per base, however the base is written: √((a-c)²) and √(a²-2ac+c²)
            bases = {p.base: sp.expand(p.base) for p in inner}
            for base in sorted(set(bases.values()), key=sp.default_sort_key):
                s = self.roots.get(base)
                if s is None:
                    s = self.roots[base] = sp.Dummy("s")
                    self.names[s] = sp.sqrt(base.xreplace(self.names))
                    self.relations.append(s**2 - base)
                    self.kinds.append(("root", s))
            e = e.xreplace({p: self.roots[bases[p.base]] ** p.exp.p for p in inner})


def _polynomials(exprs: list, first: list):
    """The expressions as polynomials of one ring over QQ, lexicographic order.

    The generators are ``first``, then every other symbol or non-polynomial atom
    (a function, ``pi``) sorted; an atom is a variable like any other, which is sound:
    an identity for every value of a variable holds for the value of the atom.
    """
    from sympy.polys.orderings import lex
    from sympy.polys.polytools import parallel_poly_from_expr
    from sympy.polys.rings import PolyRing

    nonconstant = [k for k, e in enumerate(exprs) if not e.is_number]
    found: tuple = ()
    if nonconstant:
        polys, opt = parallel_poly_from_expr([exprs[k] for k in nonconstant], domain=sp.QQ)
        found = tuple(opt.gens)
    gens = [g for g in first if g in found]
    gens += sorted(set(found) - set(gens), key=sp.default_sort_key)
    if not gens:
        gens = [sp.Dummy("x")]
    where = [found.index(g) if g in found else None for g in gens]
    symbols = [g if g.is_Symbol else sp.Dummy() for g in gens]
    ring = PolyRing(symbols, sp.QQ, lex)
    out = [ring(e) if e.is_number else None for e in exprs]
    for k, poly in zip(nonconstant, polys if nonconstant else (), strict=True):
        terms = {}
        for monomial, coefficient in poly.rep.to_dict().items():
            terms[tuple(0 if w is None else monomial[w] for w in where)] = coefficient
        out[k] = ring.from_dict(terms)
    return ring, gens, out


def _modulo(method, residuals, assuming, subs) -> tuple[str, Certificate | None]:
    """Decide ``residuals`` modulo ``assuming`` (and, for trig, the trig relations).

    Returns ``('', certificate)`` when proven, else ``(why, None)``.
    """
    algebra = _Algebra()
    if method == "trig":
        alg = [algebra(e, subs) for e in residuals]
        alg_rel = [algebra(r, subs) for r in assuming]
    else:
        alg, alg_rel = list(residuals), list(assuming)
    fractions = [_fraction(e) for e in alg]
    relations, kinds = [], []
    for k, r in enumerate(alg_rel):
        g, den = _fraction(r)
        poles = den.atoms(sp.Function) | {p for p in den.atoms(sp.Pow) if not p.exp.is_Integer}
        if poles:  # the numerator g vanishes where r does only where den is finite
            f = sorted(poles, key=sp.default_sort_key)[0]
            raise Refused(f"assumption {k} is divided by {f}, which may be infinite where it "
                          "holds; state it without that denominator")  # fmt: skip
        relations.append(g)
        kinds.append(("assumed", k, den))
    relations += algebra.relations
    kinds += algebra.kinds
    if any(g.is_number and g != 0 for g in relations):
        raise Refused("the relations are inconsistent: 1 lies in their ideal")
    if method == "groebner" and not any(g != 0 for g in relations):
        raise Refused("a groebner identity needs relations")

    nums = [n for n, _ in fractions]
    ring, gens, polys = _polynomials(nums + relations, algebra.order())
    P, G = polys[: len(nums)], polys[len(nums) :]
    # divide by each distinct relation once; the others get the cofactor 0
    kept: list[int] = []
    for i, g in enumerate(G):
        if g and all(g.monic() != G[j].monic() for j in kept):
            kept.append(i)
    todo = [k for k, p in enumerate(P) if p]
    cofactors: dict[int, list] = {k: [ring.zero] * len(G) for k in range(len(P))}
    if todo and not kept:
        k = todo[0]
        return f"nonzero residual {k}: {sp.sstr(nums[k].xreplace(algebra.names))[:200]}", None
    if kept:
        lifted, inconsistent = _groebner.lift([P[k] for k in todo], [G[i] for i in kept])
        if inconsistent:
            raise Refused("the relations are inconsistent: 1 lies in their ideal")
        for k, cs in zip(todo, lifted, strict=True):
            if cs is None:
                rem = _groebner.remainder(P[k], [G[i] for i in kept]).as_expr(*gens)
                left = sp.sstr(rem.xreplace(algebra.names))[:200]
                return f"residual {k} leaves the remainder {left}", None
            for i, c in zip(kept, cs, strict=True):
                cofactors[k][i] = c
    for k, p in enumerate(P):  # never hand out a certificate that was not checked
        if sum((c * g for c, g in zip(cofactors[k], G, strict=True)), ring.zero) != p:
            return f"the certificate of residual {k} could not be produced", None
    entries = tuple(
        Entry(residuals[k], alg[k], num, den, tuple(c.as_expr(*gens) for c in cofactors[k]))
        for k, (num, den) in enumerate(fractions)
    )
    cert = Certificate(
        method,
        tuple(assuming),
        tuple((subs or {}).items()),
        tuple(algebra.names.items()),
        tuple(relations),
        tuple(kinds),
        entries,
    )
    return "", cert


def _flags(built) -> list:
    """The booleans of an ``exact`` build; anything that is not a boolean is refused."""
    flags = list(built) if isinstance(built, (list, tuple)) else [built]
    if not flags:
        raise Refused("no comparisons: an empty build proves nothing")
    for f in flags:
        if not (isinstance(f, (bool, sp.logic.boolalg.BooleanAtom))):
            raise Refused(f"an exact build must return booleans, got {type(f).__name__} {f!r}")
    return flags


def decide_built(
    method: str, built, relations=(), subs: dict | None = None
) -> tuple[str, Certificate | None]:
    """Decide what a build returned with ``method``.

    Returns ``('', certificate)`` when proven (the certificate is ``None`` for
    ``expand``, ``cancel`` and ``exact``), else ``(why, None)``. Raises :class:`Refused`
    when the build does not have the shape its method requires.
    """
    if method not in METHODS:
        raise Refused(f"unknown method {method!r}; valid methods: {', '.join(METHODS)}")
    if method == "exact":
        if isinstance(built, Goal):
            raise Refused("an exact build returns booleans, not a Goal")
        bad = [i for i, f in enumerate(_flags(built)) if f is not True and f != sp.true]
        return (f"exact comparison {bad[0]} is false" if bad else ""), None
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
    if subs and method != "trig":
        raise Refused(f"the {method} method takes no change of variables")
    if method == "expand":
        for k, e in enumerate(exprs):
            left = sp.expand(e)
            if left != 0:
                return f"nonzero residual {k}: {sp.sstr(left)[:200]}", None
        return "", None
    if method == "cancel":
        for k, e in enumerate(exprs):
            whole = sp.together(e)
            # a zero numerator decides it; cancelling common factors first takes longer
            if sp.expand(sp.fraction(whole)[0]) != 0:
                left = sp.cancel(whole)
                if left != 0:
                    return f"nonzero residual {k}: {sp.sstr(left)[:200]}", None
        return "", None
    if method == "groebner" and not rels:
        raise Refused("a groebner identity needs relations")
    return _modulo(method, exprs, rels, subs)


def decide(ident: Identity) -> str:
    """Run the identity's method on its build; '' when proven, else why not."""
    return decide_built(ident.method, ident.build(), ident.relations, ident.subs)[0]


def _timed(ident_id, section, statement, method, run) -> Result:
    start = time.perf_counter()
    cert = None
    try:
        why, cert = run()
    except Refused as exc:
        why = f"refused: {exc}"
    except Exception as exc:  # a check that cannot run is a failure, never a pass
        why = f"{type(exc).__name__}: {exc}"
    seconds = time.perf_counter() - start
    return Result(ident_id, section, statement, method, not why, seconds, why, cert)


def check(id: str) -> Result:
    """Decide one identity of the catalogue; an unknown id is a ``KeyError``."""
    if id not in _REGISTRY:
        ids = list(registry())
        shown = ", ".join(ids[:8]) + (f", ... ({len(ids)} in all: --list)" if len(ids) > 8 else "")
        raise KeyError(f"unknown identity {id!r}; valid ids: {shown}")
    i = _REGISTRY[id]
    return _timed(
        i.id,
        i.section,
        i.statement,
        i.method,
        lambda: decide_built(i.method, i.build(), i.relations, i.subs),
    )


# --- the prover for readers ----------------------------------------------------------


def _difference(lhs, rhs, where: str = "") -> list:
    """``lhs - rhs`` entry by entry, for expressions, matrices, quaternions and lists."""
    from ..quaternion import Quaternion

    def kind(x):
        if isinstance(x, Quaternion):
            return "Quaternion"
        if isinstance(x, sp.MatrixBase):
            return "Matrix"
        if isinstance(x, (list, tuple)):
            return "list"
        return "scalar"

    kl, kr = kind(lhs), kind(rhs)
    if kl == kr == "scalar":
        return [_entries(lhs)[0] - _entries(rhs)[0]]
    if kr == "scalar" and _entries(rhs) == [0]:
        return _entries(lhs)
    if kl == "scalar" and _entries(lhs) == [0]:
        return [-e for e in _entries(rhs)]
    if kl == kr == "Matrix":
        if lhs.shape != rhs.shape:
            raise Refused(f"cannot compare a {lhs.shape} matrix with a {rhs.shape} matrix{where}")
        return list(lhs - rhs)
    if kl == kr == "Quaternion":
        return [x - y for x, y in zip(lhs.components(), rhs.components(), strict=True)]
    if {kl, kr} == {"Matrix", "list"} and 1 in (lhs if kl == "Matrix" else rhs).shape:
        lhs, rhs = list(lhs), list(rhs)  # a vector and a list of its entries
        kl = kr = "list"
    if kl == kr == "list":
        if len(lhs) != len(rhs):
            raise Refused(f"cannot compare {len(lhs)} entries with {len(rhs)}{where}")
        out = []
        for k, (x, y) in enumerate(zip(lhs, rhs, strict=True)):
            out += _difference(x, y, f" (entry {k}{where.replace(' (', ' of ', 1)[:-1]})")
        return out
    raise Refused(f"cannot compare a {kl} with a {kr}{where}")


def _latex(x) -> str:
    from ..quaternion import Quaternion

    if isinstance(x, Quaternion):
        x = x.components()
    if isinstance(x, (list, tuple)):
        return r"\left(" + ", ".join(_latex(y) for y in x) + r"\right)"
    if isinstance(x, (bool, sp.logic.boolalg.BooleanAtom)):
        return r"\text{" + str(bool(x)) + "}"
    return sp.latex(x)


def _needs_trig(exprs) -> bool:
    for e in exprs:
        if e.has(sp.sin, sp.cos, sp.tan, sp.cot, sp.sec, sp.csc):
            return True
        if any(_is_half_power(p) for p in e.atoms(sp.Pow)):
            return True
    return False


def _has_denominator(exprs) -> bool:
    return any(p.exp.is_negative for e in exprs for p in e.atoms(sp.Pow))


def prove(lhs, rhs=0, *, assuming=(), method: str | None = None, statement: str | None = None):
    r"""Prove ``lhs = rhs`` (wherever the relations ``assuming`` hold), or say why not.

    The claim is decided by the procedures of the catalogue, with its refusals (see
    ``rotations.proofs._core``): no numeric evaluation is used, and a claim the checker
    cannot put in the form of its method fails with the reason.

    Parameters
    ----------
    lhs, rhs : expression, Matrix, Quaternion, or (nested) list or tuple of them
        The two sides, compared entry by entry (matrices of one shape, quaternions
        component by component). ``rhs = 0`` compares every entry with 0. For
        ``method="exact"``, ``lhs`` is a boolean (or a list of booleans) computed in
        exact arithmetic and ``rhs`` is left out.
    assuming : expression, ``Eq`` or list of them, optional
        Relations, each meaning "= 0" (``Eq(x, y)`` means :math:`x = y`), such as
        :math:`|q|^2 - 1` for a unit quaternion.
    method : {"expand", "cancel", "groebner", "trig", "exact"}, optional
        By default: ``exact`` for booleans, ``trig`` when a sine, cosine or square root
        appears, else ``groebner`` with assumptions, else ``cancel`` when there are
        denominators, else ``expand``.
    statement : str, optional
        The claim in LaTeX, for display; by default built from the two sides.

    Returns
    -------
    Result
        ``holds`` is True when the claim is proven; else ``detail`` is the residual (or
        the remainder modulo the relations) that is not zero, or why the checker
        refused. A ``groebner`` or ``trig`` proof carries its ``certificate``.

    Examples
    --------
    The conjugate of a product, for every pair of quaternions:

    >>> import sympy as sp
    >>> from rotations import Quaternion
    >>> from rotations.proofs import prove
    >>> q, p = Quaternion(*sp.symbols("a b c d")), Quaternion(*sp.symbols("e f g h"))
    >>> r = prove((q * p).conj(), p.conj() * q.conj())
    >>> r.holds, r.method
    (True, 'expand')

    A unit quaternion rotates without stretching: :math:`|R(q)v| = |v|` when
    :math:`|q| = 1` (proved modulo :math:`a^2 + b^2 + c^2 + d^2 - 1`, with a certificate):

    >>> v = sp.Matrix(sp.symbols("x y z"))
    >>> w = q.conjugation_matrix()[1:, 1:] * v
    >>> r = prove(w.dot(w), v.dot(v), assuming=[sp.Eq(q.norm_squared(), 1)])
    >>> r.holds, r.method, r.certificate is not None
    (True, 'groebner', True)

    A wrong claim fails with the residual that is not zero: the conjugate of a product
    taken in the same order.

    >>> r = prove((q * p).conj(), q.conj() * p.conj())
    >>> r.holds
    False
    >>> r.detail
    'nonzero residual 1: -2*c*h + 2*d*g'

    and a claim with an inexact constant is refused, never proven:

    >>> x = sp.Symbol("x")
    >>> prove(x / 2, 0.5 * x).detail
    'refused: a residual contains a Float (0.5*x); constants must be exact'
    """

    def run():
        nonlocal method
        exact = isinstance(lhs, (bool, sp.logic.boolalg.BooleanAtom)) or (
            isinstance(lhs, (list, tuple))
            and lhs
            and all(isinstance(f, (bool, sp.logic.boolalg.BooleanAtom)) for f in lhs)
        )
        if method is None and exact:
            method = "exact"
        if method == "exact":
            if not (isinstance(rhs, int) and rhs == 0) or assuming:
                raise Refused("an exact claim is a boolean (or a list of them), with no rhs")
            return decide_built("exact", lhs)
        residuals = _difference(lhs, rhs)
        relations = _entries(assuming, "relation")
        if method is None:
            if _needs_trig(residuals + relations):
                method = "trig"
            elif relations:
                method = "groebner"
            else:
                method = "cancel" if _has_denominator(residuals) else "expand"
        if relations and method not in ("groebner", "trig"):
            raise Refused(f"the {method} method takes no assumptions; use groebner or trig")
        built = Goal(residuals, relations) if relations else residuals
        return decide_built(method, built)

    if statement is None:
        try:
            statement = f"{_latex(lhs)} = {_latex(rhs)}"
            rels = assuming if isinstance(assuming, (list, tuple)) else [assuming]
            if rels:
                shown = [sp.latex(r) if isinstance(r, sp.Equality) else f"{sp.latex(r)} = 0"
                         for r in rels]  # fmt: skip
                statement += r" \quad\text{if } " + ",\\ ".join(shown)
        except Exception:  # a claim that cannot even be printed is still decided (refused)
            statement = r"\text{(claim)}"
    result = _timed("claim", "", statement, method or "auto", run)
    return replace(result, method=method or "auto")  # the method that auto chose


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
