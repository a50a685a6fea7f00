r"""Proof certificates, and their check by polynomial arithmetic alone.

A ``groebner`` or ``trig`` proof ends with a polynomial identity

.. math:: N = \sum_i c_i\, g_i ,

where :math:`N` is the numerator of a residual and the :math:`g_i` are relations that
vanish wherever the claim is made: the relations the identity assumes, and for ``trig``
the relations :math:`S^2 + C^2 - 1` (with :math:`S = \sin x`, :math:`C = \cos x`) and
:math:`s^2 - B` (with :math:`s = \sqrt B`). The cofactors :math:`c_i` are the
*certificate*: whoever doubts the proof multiplies out :math:`\sum_i c_i g_i` and compares
it with :math:`N`. Nothing else is needed, which is the point: this module imports no
Gröbner code and none of the code that found the cofactors. Its arithmetic is
multiplication with sympy's sparse polynomials over the rationals: a rational expression
goes over one denominator by products alone, with no gcd taken (:func:`_fractions`), two
of them are equal when their cross products are, and one polynomial divides another
exactly or not. Besides that it uses substitution, ``sympy.expand`` of arguments and
``sympy.expand_trig`` (sines and cosines of sums and multiples expanded).

Given the claim itself (what the identity's build returns, run again), the check first
makes sure that the certificate is about it: the same residuals, the same assumptions and
the same change of variables; it then checks the claim's own residuals and assumptions. A
change of variables (``subs``) is part of the identity's statement: the check does not ask
whether it reaches every value.

Why the check proves the claim. Each named variable is a symbol of its own, outside the
claim, and stands for the sine or cosine of a symbol or for a square root, as one relation
says. Each relation is checked to vanish wherever the assumptions hold: an assumed one is
a polynomial in symbols (finite everywhere) times the assumption as stated;
:math:`S^2 + C^2 - 1` has :math:`S = \sin x`, :math:`C = \cos x`; :math:`s^2 - B` has
:math:`s = \sqrt B` with :math:`B` a polynomial. The residual itself, trigonometric
functions expanded and each atom that a variable stands for replaced by it, is written
:math:`n / d` over the product :math:`d` of its own denominators; the check asks that
:math:`D` divide :math:`d` exactly, :math:`d = F D`, and that :math:`D n = N d`, so that
:math:`n = F N`. Then wherever the assumptions hold, :math:`N = \sum c_i g_i = 0`, so
:math:`n = 0`, and the residual is 0 wherever its denominators are not 0 and its atoms
are defined. (Any other atom, and a variable of the certificate that is not named, is a
free variable, which is sound: what holds for every value holds for the atom's. The
certificate's ``algebraic`` form is kept for the reader; the check does not rely on it.)
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import sympy as sp
from sympy.functions.elementary.hyperbolic import HyperbolicFunction
from sympy.functions.elementary.trigonometric import TrigonometricFunction
from sympy.polys.rings import PolyRing


@dataclass(frozen=True)
class Entry:
    """The certificate of one residual: ``numerator = sum(cofactors[i] * relations[i])``.

    ``algebraic`` is the residual with sines, cosines and square roots replaced by their
    variables, and ``numerator / denominator`` equals it.
    """

    residual: sp.Expr
    algebraic: sp.Expr
    numerator: sp.Expr
    denominator: sp.Expr
    cofactors: tuple


@dataclass(frozen=True)
class Certificate:
    r"""Everything needed to re-check a ``groebner`` or ``trig`` proof by polynomial arithmetic.

    Attributes
    ----------
    method : str
        ``"groebner"`` or ``"trig"``.
    assuming : tuple
        The relations the claim assumes (each "= 0"), as stated.
    subs : tuple
        Pairs ``(old, new)``: the change of variables applied first (``trig`` only).
    names : tuple
        Pairs ``(variable, meaning)``: ``S`` means :math:`\\sin x`, ``C`` means
        :math:`\\cos x`, ``s`` means :math:`\\sqrt B`.
    relations : tuple
        The polynomials :math:`g_i` of the proof.
    kinds : tuple
        Why each :math:`g_i` vanishes: ``("assumed", k, denominator)`` (it is relation
        ``k`` of ``assuming`` times ``denominator``, a nonzero polynomial: its numerator),
        ``("pythagoras", S, C)`` or ``("root", s)``.
    entries : tuple of Entry
        One per residual.
    """

    method: str
    assuming: tuple
    subs: tuple
    names: tuple
    relations: tuple
    kinds: tuple
    entries: tuple

    @property
    def size(self) -> int:
        """The number of terms in all cofactors (a measure of the certificate)."""
        return sum(len(sp.Add.make_args(c)) for e in self.entries for c in e.cofactors if c != 0)


def _variables(e, found: dict) -> None:
    """The atoms of ``e`` that are not sums, products, integer powers or numbers."""
    if e.is_Number:
        return
    if e.is_Add or e.is_Mul:
        for a in e.args:
            _variables(a, found)
    elif e.is_Pow and e.exp.is_Integer:
        _variables(e.base, found)
    elif e.is_Pow and e.exp.is_Rational:  # B^(p/q) = (B^(1/q))^p: one variable, B^(1/q)
        root = _root(e)
        found.setdefault(root, root)
    elif e not in found:
        found[e] = _form(e)


def _form(e):
    """What makes atoms one variable, however their arguments are written: √((a-c)²) and
    √(a²-2ac+c²), sin(x(1 + y)) and sin(x + xy)."""
    if e.is_Pow and e.exp.is_Rational and not e.exp.is_Integer:
        return _root(e) ** e.exp.p
    plain = e.args and all(isinstance(a, sp.Expr) for a in e.args)
    return e.func(*(sp.expand(a) for a in e.args)) if plain else e


def _root(e):
    """``B^(1/q)``, B expanded, for ``e = B^(p/q)``."""
    return sp.Pow(sp.expand(e.base), sp.Rational(1, e.exp.q))


def _named(e, alias: dict):
    """``e`` with each atom that a variable stands for replaced by it (innermost first, so
    that ``exp(a/√B)`` becomes ``exp(a/s)``), the atoms compared by :func:`_form`."""

    def name(x):
        if x.is_Pow and x.exp.is_Rational and not x.exp.is_Integer:
            v = alias.get(_root(x))
            return None if v is None else v**x.exp.p
        return alias.get(_form(x)) if isinstance(x, sp.Function) else None

    return e.replace(lambda x: name(x) is not None, name)


def _fractions(exprs) -> list:
    """Each expression as ``(numerator, denominator)``, sparse polynomials over QQ of one
    ring, by multiplying out alone: a sum over different denominators goes over their
    product, and nothing is cancelled (no gcd is taken).

    Every atom that is not a sum, a product, an integer power or a rational number (a
    symbol, a function, ``pi``, a square root) is a variable, which is sound: what holds
    for every value of a variable holds for the value of the atom. A float raises
    ``ValueError``.
    """
    exprs = [sp.sympify(e) for e in exprs]
    if not all(e.is_commutative for e in exprs):
        raise ValueError("a noncommutative expression is not a polynomial")
    if any(e.has(sp.Float) for e in exprs):
        raise ValueError("a float is not an exact number")
    found: dict = {}
    for e in exprs:
        _variables(e, found)
    forms = list(dict.fromkeys(found.values()))
    ring = PolyRing([sp.Dummy() for _ in forms] or [sp.Dummy()], sp.QQ)
    variable = {e: ring.gens[forms.index(form)] for e, form in found.items()}

    def over_one(e):
        if e.is_Number:
            if not e.is_Rational:
                raise ValueError(f"not an exact number: {e}")
            return ring(sp.QQ(e.p, e.q)), ring.one
        if e.is_Add or e.is_Mul:
            n, d = (ring.zero if e.is_Add else ring.one), ring.one
            for a in e.args:
                an, ad = over_one(a)
                if e.is_Mul:
                    n, d = n * an, d * ad
                elif ad == d:
                    n = n + an
                else:
                    n, d = n * ad + an * d, d * ad
            return n, d
        if e.is_Pow and e.exp.is_Rational:
            bn, bd = over_one(e.base) if e.exp.is_Integer else (variable[_root(e)], ring.one)
            k = int(e.exp.p)
            if k >= 0:
                return bn**k, bd**k
            if not bn:  # 1 / 0, however it is written
                raise ValueError("a denominator is zero")
            return bd**-k, bn**-k
        return variable[e], ring.one

    return [over_one(e) for e in exprs]


def _equal(x, y) -> bool:
    """``x == y`` as rational functions: ``nx * dy == ny * dx``, with no zero denominator."""
    try:
        (nx, dx), (ny, dy) = _fractions([x, y])
    except ValueError:
        return False
    return bool(dx) and bool(dy) and nx * dy == ny * dx


_AS_SIN_COS = {
    sp.tan: lambda u: sp.sin(u) / sp.cos(u),
    sp.cot: lambda u: sp.cos(u) / sp.sin(u),
    sp.sec: lambda u: 1 / sp.cos(u),
    sp.csc: lambda u: 1 / sp.sin(u),
}


def _trig_expanded(x):
    """Sines and cosines of sums and multiples expanded (their arguments expanded first, so
    that ``sin(Ω(1 - u/Ω))`` is seen as ``sin(Ω - u)``; tan, cot, sec and csc written with
    them); hyperbolic functions of sums expanded too."""
    x = x.replace(lambda f: type(f) in _AS_SIN_COS, lambda f: _AS_SIN_COS[type(f)](f.args[0]))
    x = x.replace(
        lambda f: isinstance(f, (TrigonometricFunction, HyperbolicFunction)),
        lambda f: f.func(sp.expand(f.args[0])),
    )
    return sp.expand_trig(x)


def _same(x, y) -> bool:
    """``x`` and ``y`` are the same function once sines and cosines are expanded."""
    return _equal(_trig_expanded(x), _trig_expanded(y))


def _flat(x, relation: bool = False) -> list:
    """Expressions, matrices, quaternions (anything with ``components()``) and nested lists,
    flattened into expressions; a relation ``Eq(x, y)`` is ``x - y``."""
    if hasattr(x, "components"):
        return [sp.sympify(c) for c in x.components()]
    if isinstance(x, sp.MatrixBase):
        return list(x)
    if isinstance(x, (list, tuple)):
        return [e for item in x for e in _flat(item, relation)]
    if relation and isinstance(x, sp.Equality):
        return [x.lhs - x.rhs]
    return [sp.sympify(x)]


def _claim(cert: Certificate, claim) -> tuple[str, list, list]:
    """``('', residuals, assumptions)`` when the certificate is about ``claim = (built,
    relations, subs)``: what a build returned, with the identity's own relations and change
    of variables; else ``(why, [], [])``."""
    built, relations, subs = claim
    assuming = list(relations) if isinstance(relations, (list, tuple)) else [relations]
    if hasattr(built, "residuals") and hasattr(built, "assuming"):  # a Goal
        assuming += list(built.assuming)
        built = built.residuals
    residuals, assumed = _flat(built), _flat(assuming, relation=True)
    if dict(cert.subs) != dict(subs or {}):
        return "the certificate's change of variables is not the identity's", [], []
    if len(residuals) != len(cert.entries) or any(
        r != e.residual and sp.expand(r - e.residual) != 0
        for r, e in zip(residuals, cert.entries, strict=True)
    ):
        return "the certificate's residuals are not the identity's", [], []
    if len(assumed) != len(cert.assuming) or any(
        a != b and sp.expand(a - b) != 0 for a, b in zip(assumed, cert.assuming, strict=True)
    ):
        return "the certificate's assumptions are not the identity's", [], []
    return "", residuals, assumed


def verify(cert: Certificate, claim=None) -> str:
    """Re-check a certificate; '' when every step holds, else the first step that fails.

    With ``claim = (built, relations, subs)`` (what the identity's build returns, and its
    relations and change of variables), the certificate must also be about that claim: the
    same residuals, the same assumptions, nothing left out and nothing added.
    """
    if cert.method not in ("groebner", "trig"):
        return f"unknown method {cert.method!r}"
    if claim is not None:
        why, residuals, assumed = _claim(cert, claim)
        if why:
            return why
        # from here on, the claim's own expressions (the certificate's were only compared
        # by expansion, which may cancel a denominator)
        entries = tuple(
            replace(e, residual=r) for e, r in zip(cert.entries, residuals, strict=True)
        )
        cert = replace(cert, assuming=tuple(assumed), entries=entries)
    back = dict(cert.names)
    subs = dict(cert.subs)
    if (subs or back) and cert.method != "trig":
        return "a change of variables or named variables belong to a trig proof"
    if len(cert.kinds) != len(cert.relations):
        return "every relation needs a reason"
    why = _names(cert, back, subs)
    if why:
        return why
    for i, (g, kind) in enumerate(zip(cert.relations, cert.kinds, strict=True)):
        if kind[0] == "assumed":
            _, k, den = kind
            if not 0 <= k < len(cert.assuming):
                return f"relation {i} cites assumption {k}, which does not exist"
            stated = sp.sympify(cert.assuming[k])
            if subs:
                stated = stated.subs(subs)
            if not (
                _polynomial(den, nonzero=True)
                and all(v.is_Symbol for v in _atoms(den))  # finite everywhere
                and _same(stated, (g / den).xreplace(back))
            ):
                return f"relation {i} is not assumption {k} times a polynomial"
        elif kind[0] == "pythagoras":
            _, S, C = kind
            x = back.get(S, sp.S.Zero).args
            if not (
                len(x) == 1
                and x[0].is_Symbol
                and back[S] == sp.sin(x[0])
                and back.get(C) == sp.cos(x[0])
                and sp.expand(g - (S**2 + C**2 - 1)) == 0
            ):
                return f"relation {i} is not sin² + cos² - 1"
        elif kind[0] == "root":
            _, s = kind
            meaning = back.get(s)
            if not (meaning is not None and meaning.is_Pow and meaning.exp == sp.S.Half):
                return f"relation {i}: {s} does not stand for a square root"
            # g = s² - B, B a polynomial without s, and s stands for √B: then g is √B² - B,
            # zero wherever B is defined, which a polynomial B is everywhere
            B = sp.expand(s**2 - g)
            if B.has(s) or not _polynomial(B) or not _equal(meaning.base, B.xreplace(back)):
                return f"relation {i} is not s² - B for s = √B"
        else:
            return f"relation {i} has no known reason {kind[0]!r}"
    for k, e in enumerate(cert.entries):
        if len(e.cofactors) != len(cert.relations):
            return f"residual {k}: one cofactor per relation is needed"
        residual = sp.sympify(e.residual)
        if subs:
            residual = residual.subs(subs)
        if cert.method == "trig":
            residual = _trig_expanded(residual)
        why = _entry(residual, e, cert.relations, back)
        if why:
            return f"residual {k}: {why}"
    return ""


def _atoms(e) -> list:
    found: dict = {}
    _variables(sp.sympify(e), found)
    return list(found)


def _names(cert: Certificate, back: dict, subs: dict) -> str:
    """'' when every named variable is a symbol of its own, not in the claim, and stands
    for what a relation's kind says (sin x or cos x of a symbol x, or √B): the kinds'
    checks then fix every meaning."""
    if len(back) != len(cert.names) or not all(v.is_Symbol for v in back):
        return "each named variable must be one symbol, named once"
    stated = [*cert.assuming, *(e.residual for e in cert.entries)]
    claimed = set().union(
        *(sp.sympify(x).subs(subs).free_symbols for x in stated),
        *(m.free_symbols for m in back.values()),
    )
    if claimed & set(back):
        return "a named variable is also a symbol of the claim or of a meaning"
    cited = [v for kind in cert.kinds if kind[0] == "pythagoras" for v in kind[1:]]
    cited += [kind[1] for kind in cert.kinds if kind[0] == "root"]
    if sorted(map(str, cited)) != sorted(map(str, back)) or set(cited) != set(back):
        return "each named variable must be the sine, cosine or root of exactly one relation"
    return ""


def _polynomial(e, nonzero: bool = False) -> bool:
    """``e`` is a polynomial (no denominator; with ``nonzero``, not the zero polynomial)."""
    try:
        ((n, d),) = _fractions([e])
    except ValueError:
        return False
    return d == 1 and (bool(n) or not nonzero)


def _entry(residual, e: Entry, relations, back: dict) -> str:
    """'' when the residual, ``n / d`` over the product ``d`` of its own denominators, has
    ``n = F N`` with ``N = sum(c * g)``: then n vanishes where the relations do, and so does
    the residual wherever d is not zero.

    Everything is read in one ring whose variables are the residual's atoms: the numerator
    N, the denominator D, the cofactors c and the relations g with their variables replaced
    by what they stand for (``S`` by ``sin x``, ...). Checked: N and D are polynomials, D is
    not the zero polynomial, D divides d exactly (F = d / D), and D n = N d; then
    D (n - F N) = 0, so n = F N. (The certificate's algebraic form is not needed.)
    """
    named = _named(residual, {_form(meaning): var for var, meaning in back.items()})
    try:
        (n, d), (N, n1), (D, d1), *rest = _fractions(
            [named, e.numerator, e.denominator, *e.cofactors, *relations]
        )
    except ValueError as exc:
        return str(exc)
    if n1 != 1 or d1 != 1 or not D:
        return "the numerator and the denominator must be polynomials, the denominator nonzero"
    (F,), remainder = d.div([D])
    if remainder or D * n != N * d:
        return "the numerator over the denominator is not the residual"
    if any(c != 1 for _, c in rest):
        return "a cofactor or a relation is not a polynomial"
    C, G = [c for c, _ in rest[: len(e.cofactors)]], [g for g, _ in rest[len(e.cofactors) :]]
    if sum((c * g for c, g in zip(C, G, strict=True)), N.ring.zero) != N:
        return "the numerator is not the combination of the relations"
    return ""
