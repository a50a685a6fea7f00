r"""Proof certificates, and their check by polynomial expansion alone.

A ``groebner`` or ``trig`` proof ends with a polynomial identity

.. math:: N = \sum_i c_i\, g_i ,

where :math:`N` is the numerator of a residual and the :math:`g_i` are relations that
vanish wherever the claim is made: the relations the identity assumes, and for ``trig``
the relations :math:`S^2 + C^2 - 1` (with :math:`S = \sin x`, :math:`C = \cos x`) and
:math:`s^2 - B` (with :math:`s = \sqrt B`). The cofactors :math:`c_i` are the
*certificate*: whoever doubts the proof multiplies out :math:`\sum_i c_i g_i` and compares
it with :math:`N`. Nothing else is needed, which is the point: this module imports no
Gröbner code and none of the code that found the cofactors. It multiplies out with
sympy's sparse polynomials over the rationals (and ``sympy.expand``
with ``trig=True``, to tie a residual to its algebraic form: it expands sines and
cosines of sums and multiples), ``together`` and ``fraction`` (to put a rational
expression over one denominator), and substitution.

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


def _zero(e) -> bool:
    """True when the rational expression ``e`` is identically zero (over one denominator)."""
    if e == 0:
        return True
    if not any(p.exp.is_negative for p in e.atoms(sp.Pow)):
        return sp.expand(e) == 0  # a polynomial in its atoms
    num, _ = sp.fraction(sp.together(e))  # e = num / den as rational functions
    return sp.expand(num) == 0


def _same(x, y) -> bool:
    """``x`` and ``y`` are the same function once sines and cosines are expanded."""
    return _zero(sp.expand(x, trig=True) - sp.expand(y, trig=True))


def _combination(numerator, cofactors, relations) -> bool:
    """``numerator == sum(c * g)``, multiplied out as sparse polynomials over QQ.

    Every symbol or other atom (a function, ``pi``) is a variable; the products and the sum
    are exact. (This is ``expand``, done on dictionaries of monomials, which is much faster
    than on expression trees.)
    """
    from sympy.polys.polytools import parallel_poly_from_expr
    from sympy.polys.rings import PolyRing

    exprs = [sp.sympify(e) for e in (numerator, *cofactors, *relations)]
    if all(e.is_number for e in exprs):
        total = sum((c * g for c, g in zip(cofactors, relations, strict=True)), sp.S.Zero)
        return sp.expand(numerator - total) == 0
    polys, opt = parallel_poly_from_expr(exprs, domain=sp.QQ)
    ring = PolyRing([sp.Dummy() for _ in opt.gens], sp.QQ)
    N, *rest = (ring.from_dict(p.rep.to_dict()) for p in polys)
    C, G = rest[: len(cofactors)], rest[len(cofactors) :]
    total = sum((c * g for c, g in zip(C, G, strict=True)), ring.zero)
    return total == N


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
