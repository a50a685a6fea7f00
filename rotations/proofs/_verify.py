r"""Proof certificates, and their check by polynomial expansion alone.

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
goes over one denominator by products alone, with nothing cancelled and no gcd taken
(:func:`_fractions`), and two of them are equal when their cross products are. Besides
that it uses substitution and ``sympy.expand_trig`` (to tie a residual to its algebraic
form: it expands sines and cosines of sums and multiples).

Given the claim itself (what the identity's build returns, run again), the check first
makes sure that the certificate is about it: the same residuals and the same assumptions.

Why the check proves the claim: substitute the meanings :math:`S = \sin x, \dots` into
:math:`N = \sum c_i g_i`. Every :math:`g_i` then vanishes where the assumptions hold
(:math:`\sin^2 x + \cos^2 x = 1` and :math:`\sqrt B^{\,2} = B` everywhere), so :math:`N`
does, and so does the residual :math:`N / D` wherever its denominator :math:`D` is not
zero.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp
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
    r"""Everything needed to re-check a ``groebner`` or ``trig`` proof by expansion.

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
        Why each :math:`g_i` vanishes: ``("assumed", k, denominator)`` (it is the numerator
        of relation ``k`` of ``assuming``), ``("pythagoras", S, C)`` or ``("root", s)``.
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
    elif e not in found:  # one variable however its arguments are written: √((a-c)²), √(a²-2ac+c²)
        found[e] = e.func(*(sp.expand(a) for a in e.args)) if e.args else e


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
        if e.is_Pow and e.exp.is_Integer:
            bn, bd = over_one(e.base)
            k = int(e.exp)
            return (bn**k, bd**k) if k >= 0 else (bd**-k, bn**-k)
        return variable[e], ring.one

    return [over_one(e) for e in exprs]


def _equal(x, y) -> bool:
    """``x == y`` as rational functions: ``nx * dy == ny * dx``, with no zero denominator."""
    try:
        (nx, dx), (ny, dy) = _fractions([x, y])
    except ValueError:
        return False
    return bool(dx) and bool(dy) and nx * dy == ny * dx


def _zero(e) -> bool:
    """True when the rational expression ``e`` is identically zero."""
    return e == 0 or _equal(e, 0)


def _trig_expanded(x):
    """Sines and cosines of sums and multiples expanded (their arguments expanded first, so
    that ``sin(Ω(1 - u/Ω))`` is seen as ``sin(Ω - u)``)."""
    x = x.replace(
        lambda f: isinstance(f, TrigonometricFunction), lambda f: f.func(sp.expand(f.args[0]))
    )
    return sp.expand_trig(x)


def _same(x, y) -> bool:
    """``x`` and ``y`` are the same function once sines and cosines are expanded."""
    return _equal(_trig_expanded(x), _trig_expanded(y))


def _combination(numerator, cofactors, relations) -> bool:
    """``numerator == sum(c * g)``, multiplied out as sparse polynomials over QQ.

    Every symbol or other atom (a function, ``pi``) is a variable; the products and the sum
    are exact, and every term must be a polynomial (no denominator).
    """
    try:
        polys = _fractions([numerator, *cofactors, *relations])
    except ValueError:
        return False
    if any(d != 1 for _, d in polys):
        return False
    N, *rest = (n for n, _ in polys)
    C, G = rest[: len(cofactors)], rest[len(cofactors) :]
    return sum((c * g for c, g in zip(C, G, strict=True)), N.ring.zero) == N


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


def _claim(cert: Certificate, claim) -> str:
    """'' when the certificate is about ``claim = (built, relations, subs)``: what a build
    returned, with the identity's own relations and change of variables."""
    built, relations, subs = claim
    assuming = list(relations) if isinstance(relations, (list, tuple)) else [relations]
    if hasattr(built, "residuals") and hasattr(built, "assuming"):  # a Goal
        assuming += list(built.assuming)
        built = built.residuals
    residuals, assumed = _flat(built), _flat(assuming, relation=True)
    if dict(cert.subs) != dict(subs or {}):
        return "the certificate's change of variables is not the identity's"
    if len(residuals) != len(cert.entries) or any(
        r != e.residual and sp.expand(r - e.residual) != 0
        for r, e in zip(residuals, cert.entries, strict=True)
    ):
        return "the certificate's residuals are not the identity's"
    if len(assumed) != len(cert.assuming) or any(
        a != b and sp.expand(a - b) != 0 for a, b in zip(assumed, cert.assuming, strict=True)
    ):
        return "the certificate's assumptions are not the identity's"
    return ""


def verify(cert: Certificate, claim=None) -> str:
    """Re-check a certificate; '' when every step holds, else the first step that fails.

    With ``claim = (built, relations, subs)`` (what the identity's build returns, and its
    relations and change of variables), the certificate must also be about that claim: the
    same residuals, the same assumptions, nothing left out and nothing added.
    """
    if cert.method not in ("groebner", "trig"):
        return f"unknown method {cert.method!r}"
    if claim is not None:
        why = _claim(cert, claim)
        if why:
            return why
    back = dict(cert.names)
    subs = dict(cert.subs)
    if subs and cert.method != "trig":
        return "a change of variables belongs to a trig proof"
    if len(cert.kinds) != len(cert.relations):
        return "every relation needs a reason"
    for i, (g, kind) in enumerate(zip(cert.relations, cert.kinds, strict=True)):
        if kind[0] == "assumed":
            _, k, den = kind
            if not 0 <= k < len(cert.assuming):
                return f"relation {i} cites assumption {k}, which does not exist"
            stated = sp.sympify(cert.assuming[k])
            if subs:
                stated = stated.subs(subs)
            if den == 0 or not _same(stated, (g / den).xreplace(back)):
                return f"relation {i} is not assumption {k}"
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
            # s² - B with s = √B: after the substitution it is √B² - B, identically zero
            if not _zero(g.xreplace(back)):
                return f"relation {i} is not s² - B for s = √B"
        else:
            return f"relation {i} has no known reason {kind[0]!r}"
    for k, e in enumerate(cert.entries):
        if len(e.cofactors) != len(cert.relations):
            return f"residual {k}: one cofactor per relation is needed"
        residual = sp.sympify(e.residual)
        if subs:
            residual = residual.subs(subs)
        tied = (
            _same(residual, e.algebraic.xreplace(back))
            if cert.method == "trig"
            else _zero(residual - e.algebraic)
        )
        if not tied:
            return f"residual {k} is not its algebraic form"
        if e.denominator == 0 or not _zero(e.algebraic - e.numerator / e.denominator):
            return f"residual {k}: the numerator over the denominator is not the residual"
        if not _combination(e.numerator, e.cofactors, cert.relations):
            return f"residual {k}: the numerator is not the combination of the relations"
    return ""
