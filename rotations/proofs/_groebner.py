r"""Ideal membership with cofactors: :math:`f = \sum_i c_i g_i` over the given :math:`g_i`.

Both ways below end in a division :math:`f = \sum_j q_j b_j + r` by a Gröbner basis
:math:`b_j` of the ideal, so that :math:`f` lies in the ideal exactly when :math:`r = 0`.

* When the leading monomials of the :math:`g_i` are pairwise coprime, the :math:`g_i`
  already form a Gröbner basis (Buchberger's first criterion: the S-polynomial of two of
  them reduces to zero), and the quotients of the division by them *are* the cofactors.
  This is the case for one :math:`|q|^2 - 1`, for :math:`S^2 + C^2 - 1` per angle and for
  :math:`s^2 - B` per square root.
* Otherwise Buchberger's algorithm runs (the improved version of Becker and
  Weispfenning, *Gröbner Bases*, 1993, p. 232, with the Gebauer–Möller criteria), and
  every new element of the basis records how it was made: an S-polynomial of two earlier
  elements minus multiples of others. The cofactors of the basis elements that the
  division uses are then assembled from these records. How large the cofactors grow
  depends much on the monomial order, and no order is best for every ideal: the
  lexicographic and the graded reverse lexicographic computations take turns, each doing
  as much work (counted in products of terms) as the other, and the first to finish
  gives the answer (both agree on membership).

Nothing here is trusted: :func:`rotations.proofs._core` checks every combination it gets
in the polynomial ring, and :func:`rotations.proofs._verify.verify` multiplies the
cofactors out again as expressions.
"""

from __future__ import annotations

from sympy.polys.domains import QQ
from sympy.polys.orderings import grevlex, lex


def coprime_leading_monomials(polys: list) -> bool:
    """True when no variable occurs in the leading monomials of two of ``polys``."""
    seen = [0] * len(polys[0].ring.gens) if polys else []
    for p in polys:
        for k, e in enumerate(p.LM):
            if e:
                if seen[k]:
                    return False
                seen[k] = 1
    return True


def _buchberger(F: list):
    """Steps of Buchberger's algorithm on ``F`` (one ring, one order); a generator.

    Yields after each S-polynomial the work it took (a count of term products), then once
    ``(basis, records, ...)``: a record is ``("input", i, lc)`` or
    ``("pair", a, ua, b, ub, steps, lc)`` with
    ``lc * f_k = ua f_a - ub f_b - sum(q f_j for q, j in steps)``.
    """
    R = F[0].ring
    order = R.order
    mmul, mdiv, mlcm = R.monomial_mul, R.monomial_div, R.monomial_lcm
    f: list = []
    lm: list = []  # the leading monomials, computed once (sympy recomputes .LM each time)
    made: list = []

    def add(h, how) -> int:
        lc = h.LC
        f.append(h.quo_ground(lc))
        lm.append(f[-1].LM)
        made.append((*how, lc))
        return len(f) - 1

    def update(G: set, B: set, ih: int):
        # [BW] p. 230: the new pairs (h, g) and the old pairs that h makes useless
        mh = lm[ih]
        C, D = set(G), set()
        while C:
            ig = C.pop()
            lcm = mlcm(mh, lm[ig])

            def divides(ip, lcm=lcm):
                return mdiv(lcm, mlcm(mh, lm[ip]))

            if mmul(mh, lm[ig]) == lcm or (
                not any(divides(x) for x in C) and not any(divides(p[1]) for p in D)
            ):
                D.add((ih, ig))
        E = {(i, g) for i, g in D if mmul(mh, lm[g]) != mlcm(mh, lm[g])}
        kept = set()
        for i1, i2 in B:
            m1, m2 = lm[i1], lm[i2]
            lcm = mlcm(m1, m2)
            if not mdiv(lcm, mh) or mlcm(m1, mh) == lcm or mlcm(m2, mh) == lcm:
                kept.add((i1, i2))
        G = {g for g in G if not mdiv(lm[g], mh)} | {ih}
        return G, kept | E

    start = [add(p, ("input", i)) for i, p in enumerate(F) if p]
    G: set = set()
    pairs: set = set()
    for ih in sorted(start, key=lambda i: order(lm[i])):
        G, pairs = update(G, pairs, ih)
    while pairs:
        i1, i2 = min(pairs, key=lambda p: (order(mlcm(lm[p[0]], lm[p[1]])), p))
        pairs.remove((i1, i2))
        p1, p2 = f[i1], f[i2]
        lcm = mlcm(lm[i1], lm[i2])
        u1, u2 = R({mdiv(lcm, lm[i1]): QQ(1)}), R({mdiv(lcm, lm[i2]): QQ(1)})
        J = sorted(G, key=lambda g: order(lm[g]))
        qs, r = (u1 * p1 - u2 * p2).div([f[j] for j in J])
        if r:
            steps = [(q, j) for q, j in zip(qs, J, strict=True) if q]
            G, pairs = update(G, pairs, add(r, ("pair", i1, u1, i2, u2, steps)))
        yield (
            len(p1) + len(p2) + sum(len(q) * len(f[j]) for q, j in zip(qs, J, strict=False))
        )  # qs is [] when the S-polynomial is 0
    ordered = sorted(G, key=lambda g: order(lm[g]))
    yield [f[g] for g in ordered], [made[g] for g in ordered], made, ordered


def _attempt(F: list, nums: list, order):
    """Membership of each of ``nums`` in the ideal of ``F``, computed in ``order``.

    A generator: yields the work of each step (an int), then ``(cofactors, inconsistent)``
    with the cofactors in the ring of ``F`` (``None`` for a number not in the ideal).
    """
    R = F[0].ring
    S = R.clone(order=order)
    result = None
    for result in _buchberger([p.set_ring(S) for p in F]):
        if isinstance(result, int):
            yield result
    basis, _, made, indices = result
    if any(b.is_ground for b in basis):
        yield [None] * len(nums), True
        return
    m = len(F)
    cof: dict[int, list] = {}

    def cofactors(k: int):
        todo = [k]
        while todo:  # a record cites earlier elements only
            j = todo[-1]
            how = made[j]
            need = [] if how[0] == "input" else [how[1], how[3]] + [i for _, i in how[5]]
            missing = [i for i in need if i not in cof]
            if missing:
                todo += missing
                continue
            todo.pop()
            if j in cof:
                continue
            if how[0] == "input":
                c = [S.zero] * m
                c[how[1]] = S.one
            else:
                _, a, ua, b, ub, steps, _ = how
                c = [ua * x - ub * y for x, y in zip(cof[a], cof[b], strict=True)]
                for q, i in steps:
                    c = [x - q * y for x, y in zip(c, cof[i], strict=True)]
            cof[j] = [x.quo_ground(how[-1]) for x in c]
            yield sum(len(x) for x in c) * (2 + len(how[5]) if how[0] == "pair" else 1)

    out = []
    for n in nums:
        qs, r = n.set_ring(S).div(basis)
        if r:
            out.append(None)
            continue
        c = [S.zero] * m
        for j, q in enumerate(qs):
            if q:
                yield from cofactors(indices[j])
                c = [x + q * y for x, y in zip(c, cof[indices[j]], strict=True)]
        out.append([x.set_ring(R) for x in c])
    yield out, False


def lift(nums: list, F: list) -> tuple[list, bool]:
    """Cofactors of each of ``nums`` over ``F`` (``None`` where not in the ideal).

    Returns ``(cofactors, inconsistent)``; ``inconsistent`` is True when 1 lies in the
    ideal. ``F`` holds nonzero polynomials of one ring.
    """
    if coprime_leading_monomials(F):
        if any(g.is_ground for g in F):
            return [None] * len(nums), True
        out = []
        for n in nums:
            qs, r = n.div(F)
            out.append(None if r else list(qs))
        return out, False
    runs = [_attempt(F, nums, lex), _attempt(F, nums, grevlex)]
    spent = [0, 0]
    while True:  # advance the run that has done the least work so far (deterministic)
        k = spent.index(min(spent))
        step = next(runs[k])
        if not isinstance(step, int):
            return step
        spent[k] += step + 1


def remainder(n, F: list):
    """What is left of ``n`` after division by a Gröbner basis of ``F`` (for messages)."""
    if coprime_leading_monomials(F):
        return n.div(F)[1]
    for result in _buchberger(F):
        if not isinstance(result, int):
            return n.div(result[0])[1]
    raise AssertionError("unreachable")
