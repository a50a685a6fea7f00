"""The checker cannot be fooled: builds of the wrong shape, empty builds, inconsistent
relations and inexact constants are refused, never reported as proven."""

import pytest
import sympy as sp

import rotations as rot
from rotations.proofs._core import Goal, Identity, Refused, decide, decide_built

x, y, a, b = sp.symbols("x y a b")
UNIT = a**2 + b**2 - 1


def verdict(method, build, relations=(), subs=None):
    """What ``check`` would report for an identity with this build."""
    ident = Identity("t-x", "0", "", method, lambda: build, tuple(relations), subs)
    try:
        return decide(ident) or "proven"
    except Refused as exc:
        return f"refused: {exc}"


@pytest.mark.parametrize(
    ("method", "build", "relations", "reason"),
    [
        ("expand", [], (), "no residuals"),
        ("expand", (), (), "no residuals"),
        ("groebner", Goal([], assuming=[UNIT]), (), "no residuals"),
        ("exact", [], (), "no comparisons"),
        ("expand", Goal(x - x, assuming=[x]), (), "not a Goal"),
        ("cancel", Goal(x - x, assuming=[x]), (), "not a Goal"),
        ("exact", Goal(x - x), (), "not a Goal"),
        ("expand", [True], (), "boolean"),
        ("trig", sp.Eq(x, x), (), "boolean"),
        ("groebner", [x < y], (UNIT,), "boolean"),
        ("exact", [x - x], (), "booleans"),
        ("exact", [True, 1], (), "booleans"),
        ("expand", x * (y + 0.5) - x * y - x / 2, (), "Float"),
        ("expand", [x - x, 1.0 - 1], (), "float"),
        ("expand", rot.Quaternion.identity() - rot.Quaternion.identity(), (), "float|Float"),
        ("groebner", a - a, (a**2 - 0.25,), "Float"),
        ("groebner", Goal(a - a, assuming=[a - 1, a - 2]), (), "inconsistent"),
        ("groebner", a - a, (x * a - 1, x * a), "inconsistent"),
        ("trig", a - a, (sp.cos(x) ** 2 + sp.sin(x) ** 2 - 2,), "inconsistent"),
        ("groebner", a - 1, (), "needs relations"),
        ("expand", x - x, (x,), "takes no relations"),
        ("expand", "x - x", (), "cannot read"),
        ("trig", sp.sin(x**2) ** 2 + sp.cos(x**2) ** 2 - 1, (), "cannot decide"),
        ("trig", sp.cos(x / 2) ** 2 - (1 + sp.cos(x)) / 2, (), "cannot decide"),
    ],
)
def test_refused(method, build, relations, reason):
    out = verdict(method, build, relations)
    assert out.startswith("refused: "), out
    assert __import__("re").search(reason, out), out


def test_a_tuple_is_always_residuals():
    # two residuals, the second one false: it must not be read as a list of relations
    assert verdict("groebner", (a**2 - 1, [a - 1]), (UNIT,)) != "proven"
    assert verdict("groebner", (a**2 + b**2 - 1, [b**2 + a**2 - 1]), (UNIT,)) == "proven"


def test_goal_relations_are_used():
    assert verdict("groebner", Goal(a**4 - 1, assuming=[a**2 - 1])) == "proven"
    assert verdict("groebner", Goal(a**3 - 1, assuming=[sp.Eq(a**2, 1)])) != "proven"
    assert verdict("groebner", Goal(a**4 - 1, assuming=[sp.Eq(a**2, 1)])) == "proven"
    assert verdict("trig", Goal(sp.sin(x) - 1, assuming=[sp.cos(x)])) != "proven"
    assert verdict("trig", Goal(sp.sin(x) ** 2 - 1, assuming=[sp.cos(x)])) == "proven"


def test_exact_booleans():
    assert verdict("exact", [True, sp.true]) == "proven"
    assert verdict("exact", True) == "proven"
    assert verdict("exact", [True, False]).startswith("exact comparison 1")


def test_decide_built_unknown_method():
    with pytest.raises(Refused, match="unknown method"):
        decide_built("numeric", x)


# --- the prover for readers --------------------------------------------------------------

q = rot.Quaternion(*sp.symbols("a1 b1 c1 d1"))
p = rot.Quaternion(*sp.symbols("a2 b2 c2 d2"))
UNIT_Q = sp.Eq(q.norm_squared(), 1)


@pytest.mark.parametrize(
    ("lhs", "rhs", "assuming", "method"),
    [
        ((q * p).conj(), p.conj() * q.conj(), (), "expand"),
        (
            q.left_matrix() * sp.Matrix(p.components()),
            sp.Matrix((q * p).components()),
            (),
            "expand",
        ),
        ([x * (x + y), [y**2]], [x**2 + x * y, [y * y]], (), "expand"),
        (q.inverse() * q, rot.Quaternion(sp.Integer(1), 0, 0, 0), (), "cancel"),
        (q.inverse(), q.conj(), [UNIT_Q], "groebner"),
        ((q.to_matrix().T * q.to_matrix())[0, 0], 1, (), "cancel"),
        (rot.rot_z(x) * rot.rot_z(y), rot.rot_z(x + y), (), "trig"),
        (sp.sqrt(x) ** 2 + sp.sin(y) ** 2, x + 1 - sp.cos(y) ** 2, (), "trig"),
        (sp.tan(x) * sp.cos(x), sp.sin(x), (), "trig"),
        ([True, sp.Integer(2) == 2], 0, (), "exact"),
    ],
)
def test_prove_proves(lhs, rhs, assuming, method):
    r = rot.proofs.prove(lhs, rhs, assuming=assuming)
    assert r.holds, r.detail
    assert r.method == method
    assert isinstance(r, rot.proofs.Result) and r.statement
    assert (r.certificate is not None) == (method in ("groebner", "trig"))


def test_prove_says_why_not():
    r = rot.proofs.prove(q * p, p * q)
    assert not r.holds and r.detail.startswith("nonzero residual 1: ")
    r = rot.proofs.prove(q.inverse(), q.conj())  # true only for unit q
    assert not r.holds and r.method == "cancel"
    r = rot.proofs.prove(q.norm_squared(), 2, assuming=[UNIT_Q])
    assert not r.holds and "remainder" in r.detail and r.certificate is None
    r = rot.proofs.prove(sp.sin(x), sp.cos(x))
    assert not r.holds and r.method == "trig"
    assert not rot.proofs.prove([True, False]).holds


@pytest.mark.parametrize(
    ("kwargs", "reason"),
    [
        ({"lhs": x / 2, "rhs": 0.5 * x}, "Float"),
        ({"lhs": x, "rhs": sp.Float(1)}, "Float"),
        ({"lhs": sp.eye(2), "rhs": sp.eye(3)}, "matrix"),
        ({"lhs": [x, y], "rhs": [x]}, "2 entries with 1"),
        ({"lhs": q, "rhs": sp.eye(2)}, "Quaternion with a Matrix"),
        ({"lhs": sp.eye(2), "rhs": 1}, "Matrix with a scalar"),
        ({"lhs": [], "rhs": []}, "no residuals"),
        ({"lhs": x, "rhs": x, "assuming": [x - 1, x - 2]}, "inconsistent"),
        ({"lhs": x, "rhs": x, "assuming": [x], "method": "expand"}, "no assumptions"),
        ({"lhs": x, "rhs": x, "method": "groebner"}, "needs relations"),
        ({"lhs": True, "rhs": 1, "method": "exact"}, "no rhs"),
        ({"lhs": x, "method": "exact"}, "booleans"),
        ({"lhs": x, "method": "numeric"}, "unknown method"),
        ({"lhs": sp.cos(x / 2) ** 2, "rhs": (1 + sp.cos(x)) / 2}, "cannot decide"),
        ({"lhs": x, "rhs": x, "assuming": [x < 1]}, "boolean"),
    ],
)
def test_prove_refuses(kwargs, reason):
    r = rot.proofs.prove(**kwargs)
    assert not r.holds
    assert r.detail.startswith("refused: ") and reason in r.detail, r.detail


def test_prove_statement():
    r = rot.proofs.prove(x**2 - 1, (x - 1) * (x + 1), assuming=[sp.Eq(x, 2), y])
    assert (
        r.statement == r"x^{2} - 1 = \left(x - 1\right) \left(x + 1\right) \quad\text{if } "
        r"x = 2,\ y = 0"
    )
    assert rot.proofs.prove(x, x, statement=r"x = x").statement == "x = x"
    assert "claim" not in r._repr_markdown_() and "proven" in r._repr_markdown_()


# --- certificates --------------------------------------------------------------------------

from dataclasses import replace  # noqa: E402

from rotations.proofs import _groebner, _verify  # noqa: E402


def certificate(*args, **kwargs):
    r = rot.proofs.prove(*args, **kwargs)
    assert r.holds and r.certificate is not None, r.detail
    assert _verify.verify(r.certificate) == ""
    return r.certificate


def test_certificates_are_combinations_of_the_relations():
    cert = certificate(q.inverse(), q.conj(), assuming=[UNIT_Q])
    (g,) = cert.relations
    assert sp.expand(g - (q.norm_squared() - 1)) == 0 and cert.kinds[0][0] == "assumed"
    for e in cert.entries:
        assert sp.expand(e.numerator - e.cofactors[0] * g) == 0
    trig = certificate(rot.rot_x(x).T * rot.rot_x(x), sp.eye(3))
    assert {k[0] for k in trig.kinds} == {"pythagoras"}
    root = certificate(
        sp.sqrt(x**2 + y**2) * (sp.sqrt(y**2 + x**2) + 1), x**2 + y**2 + sp.sqrt(x**2 + y**2)
    )
    assert root.method == "trig" and [k[0] for k in root.kinds] == ["root"]


def test_relations_that_are_not_a_groebner_basis():
    # x y - 1 and x² - y share the variable x in their leading monomials
    rels = [x * y - 1, x**2 - y]
    cert = certificate(y**3, 1, assuming=rels)
    assert len(cert.entries[0].cofactors) == 2
    M = sp.Matrix(3, 3, sp.symbols("m1:10"))
    G = M.T * M - sp.eye(3)
    cert = certificate(M.det() ** 2, 1, assuming=[G[i, j] for i in range(3) for j in range(i, 3)])
    relations = [G[i, j] for i in range(3) for j in range(i, 3)]
    assert not rot.proofs.prove(M.det(), 1, assuming=relations).holds  # det = -1 is allowed too


def test_lift_agrees_on_membership():
    from sympy.polys.orderings import lex
    from sympy.polys.rings import PolyRing

    R = PolyRing([x, y], sp.QQ, lex)
    F = [R(x * y - 1), R(x**2 - y)]
    assert not _groebner.coprime_leading_monomials(F)
    (cs,), inconsistent = _groebner.lift([R(y**3 - 1)], F)
    assert not inconsistent
    assert sum((c * f for c, f in zip(cs, F, strict=True)), R.zero) == R(y**3 - 1)
    assert _groebner.lift([R(y - 1)], F)[0] == [None]
    assert _groebner.lift([R(y)], [R(x * y - 1), R(x * y)])[1]  # 1 is in the ideal


def tampered(cert, **changes):
    return _verify.verify(replace(cert, **changes))


def test_a_tampered_certificate_fails():
    cert = certificate(q.inverse(), q.conj(), assuming=[UNIT_Q])
    e = cert.entries[0]
    bad = replace(e, cofactors=(e.cofactors[0] + 1,))
    assert "combination" in tampered(cert, entries=(bad, *cert.entries[1:]))
    bad = replace(e, residual=e.residual + 1)
    assert "not the residual" in tampered(cert, entries=(bad, *cert.entries[1:]))
    bad = replace(e, denominator=e.denominator * 2)
    assert "denominator" in tampered(cert, entries=(bad, *cert.entries[1:]))
    assert "not assumption" in tampered(cert, relations=(q.a**2 - 1,))  # a relation made up
    assert "does not exist" in tampered(cert, kinds=(("assumed", 3, 1),))
    assert "reason" in tampered(cert, kinds=())
    assert "known reason" in tampered(cert, kinds=(("axiom",),))
    trig = certificate(sp.sin(x) ** 2, 1 - sp.cos(x) ** 2)
    S, C = trig.kinds[0][1:]
    assert "sin² + cos² - 1" in tampered(trig, relations=(S**2 - C**2 - 1,))
    names = tuple((k, sp.cos(x) if v == sp.sin(x) else v) for k, v in trig.names)
    assert tampered(trig, names=names) != ""
    root = certificate(sp.sqrt(y) * (sp.sqrt(y) + 1), y + sp.sqrt(y))
    s = root.kinds[0][1]
    assert tampered(root, relations=(s**2 - y - 1,)) != ""
    assert "square root" in tampered(root, names=((s, y),))


def forged(method, assuming, names, relations, kinds, entries):
    return _verify.Certificate(method, assuming, (), names, relations, kinds, entries)


def test_forged_certificates_of_false_claims_fail():
    """Certificates made up for false claims, each exploiting a step a checker could skip."""
    U = a**2 + b**2 - 1
    R = a + b - 7  # false on the unit circle
    S, C, s = sp.Dummy("S"), sp.Dummy("C"), sp.Dummy("s")
    zero = (a + b) ** 2 - a**2 - 2 * a * b - b**2  # 0, not written as 0
    cases = {
        # an assumed relation divided by a non-polynomial: g = 1 passes as U times 1/U
        "assumption 0 times a polynomial": forged(
            "groebner",
            (U,),
            (),
            (sp.S.One,),
            (("assumed", 0, 1 / U),),
            (_verify.Entry(R, R, R, sp.S.One, (R,)),),
        ),
        # the entry's denominator a - b vanishes where the assumption a = b holds
        "not the residual": forged(
            "groebner",
            (a - b,),
            (),
            (a - b,),
            (("assumed", 0, 1),),
            (_verify.Entry(sp.S.One, 1, a - b, a - b + zero, (sp.S.One,)),),
        ),
        # names belong to trig proofs: b named a turns b² - 1 into the assumption a² - 1
        "named variables": forged(
            "groebner",
            (a**2 - 1,),
            ((b, a),),
            (b**2 - 1,),
            (("assumed", 0, 1),),
            (_verify.Entry(b**2 - 1, b**2 - 1, b**2 - 1, sp.S.One, (sp.S.One,)),),
        ),
        # a root of 1/h, h = 0 written otherwise: 1 enters the ideal
        "s² - B": forged(
            "trig",
            (),
            ((S, sp.sin(x)), (C, sp.cos(x)), (s, sp.sqrt(1 / zero.subs(b, x)))),
            (s**2 * (S**2 + C**2 - 1) - 1, S**2 + C**2 - 1),
            (("root", s), ("pythagoras", S, C)),
            (_verify.Entry(sp.sin(x), S, S, sp.S.One, (-S, S * s**2)),),
        ),
    }
    for why, cert in cases.items():
        claim = ([e.residual for e in cert.entries], list(cert.assuming), None)
        assert why in _verify.verify(cert, claim), why
    # a claim's own symbol named for something else: x "stands for" exp(y), so x = exp(y)
    r = x - sp.exp(y)
    named = forged("trig", (), ((x, sp.exp(y)),), (), (), (_verify.Entry(r, 0, 0, 1, ()),))
    assert "named variable" in _verify.verify(named, ([r], [], None))
    # the certificate's residual equals the claim's once expanded, but has a pole at a = 0,
    # where the claim y = 7 is made: the claim's own residual is checked
    padded = y - 7 + (a + 1) / a - 1 - 1 / a
    cert = forged("groebner", (a,), (), (a,), (("assumed", 0, 1),),
                  (_verify.Entry(padded, padded, a * (y - 7), a, (y - 7,)),))  # fmt: skip
    assert "not the residual" in _verify.verify(cert, ([y - 7], [a], None))
    A, B = sp.symbols("A B", commutative=False)
    assert not _verify._equal(A * B - B * A, 0)  # noncommuting symbols are not polynomial variables
    inverted = 1 / (y + 1 / zero)  # 1 / (y + 1/0): a zero denominator, inverted
    assert not _verify._equal(x + inverted, x)
    assert not _verify._equal(sp.sin(sp.Float(0.5) * x), sp.sin(sp.Float(0.5) * x) + 0)


def test_an_assumption_divided_by_a_function_is_refused():
    # x / Γ(x) = 0 also at x = -1, -2, ... (poles of Γ), where x = 0 is false
    r = rot.proofs.prove(x, 0, assuming=[x / sp.gamma(x)])
    assert not r.holds and "infinite" in r.detail
    assert rot.proofs.prove(x * sp.gamma(y), 0, assuming=[x]).holds  # a function elsewhere is fine


def test_atoms_with_arguments_that_are_not_expressions():
    f = sp.Function("f")
    for atom in (sp.Derivative(f(x), x), sp.Integral(f(x), (x, 0, 1))):
        r = rot.proofs.prove(atom * a, atom, assuming=[a - 1])
        assert r.holds and _verify.verify(r.certificate) == ""
    assert _verify._same(sp.sinh(x * (1 + y)), sp.sinh(x + x * y))


def test_the_verifier_multiplies_out_and_cancels_nothing():
    """The re-check's arithmetic: over one denominator by products alone, exact numbers."""
    assert _verify._equal(x / (x - y) - y / (x - y) - 1, 0)  # holds wherever x != y
    assert not _verify._equal(x**2, x) and not _verify._equal(1 / x, 1 / y)
    never = sp.Pow(sp.Add(x, -x, evaluate=False), -1, evaluate=False)  # 1 / (x - x)
    # 0 / (x - x): a denominator that is zero proves nothing
    assert not _verify._equal(sp.Mul(0, never, evaluate=False), 0)

    def entry(residual, cofactors, relations):
        e = _verify.Entry(residual, residual, residual, sp.S.One, tuple(cofactors))
        return _verify._entry(residual, e, relations, {})

    assert "float" in entry(x / 2, [x], [sp.Float(0.5)])  # floats are not exact
    assert "not a polynomial" in entry(x, [1 / y], [x * y])  # a cofactor must be a polynomial
    assert entry(x, [sp.Rational(1, 2)], [2 * x]) == ""
    # a function or a root is one variable however its argument is written
    assert _verify._equal(sp.sqrt((a - b) ** 2) + 1, 1 + sp.sqrt(a**2 - 2 * a * b + b**2))
    assert _verify._same(sp.sin(x * (1 - y / x)), sp.sin(x) * sp.cos(y) - sp.cos(x) * sp.sin(y))
    assert not _verify._same(sp.sin(x + y), sp.sin(x) + sp.sin(y))


def test_catalogue_certificates_are_checked(monkeypatch):
    # a lift that hands out wrong cofactors: the proof is reported as unproduced, not proven
    monkeypatch.setattr(
        _groebner, "lift", lambda nums, F: ([[f.ring.zero for f in F] for _ in nums], False)
    )
    r = rot.proofs.check("2.2-unit-is-rotation")
    assert not r.holds and "could not be produced" in r.detail


# --- the registry --------------------------------------------------------------------------

from rotations.proofs import _core  # noqa: E402


@pytest.fixture
def scratch_registry(monkeypatch):
    monkeypatch.setattr(_core, "_REGISTRY", dict(_core._REGISTRY))
    return _core._REGISTRY


def test_the_documented_way_to_add_an_identity(scratch_registry):
    from rotations.proofs._core import quat, unit_relation

    q = quat("1")

    @rot.proofs.identity(
        "2.2-unit-inverse-is-conjugate",
        "2.2",
        r"|q| = 1 \Rightarrow q^{-1} = q^*",
        "groebner",
        covers=("Quaternion.inverse", "Quaternion.conj"),
    )
    def _():
        return Goal(q.inverse() - q.conj(), assuming=[unit_relation(q)])

    r = rot.proofs.check("2.2-unit-inverse-is-conjugate")
    assert r.holds and r.certificate is not None
    ids = [i.id for i in rot.proofs.catalogue("2.2")]
    assert ids[-1] == "2.2-unit-inverse-is-conjugate"
    assert rot.proofs.certify("2.2-unit-inverse-is-conjugate")[1] == "re-verified"


@pytest.mark.parametrize(
    ("args", "kwargs", "reason"),
    [
        (("2.2-p1-norm", "2.2", "s", "expand"), {}, "duplicate"),
        (("2.2-new", "2.2", "s", "numeric"), {}, "unknown method"),
        (("9.9-new", "9.9", "s", "expand"), {}, "unknown section"),
        (("new", "2.2", "s", "expand"), {}, "must start with its section"),
        (("2.2-new", "2.2", "", "expand"), {}, "statement"),
        (("2.2-new", "2.2", "s", "expand"), {"relations": (x,)}, "takes no relations"),
        (("2.2-new", "2.2", "s", "groebner"), {"subs": {x: 2 * y}}, "only the trig"),
        (("2.2-new", "2.2", "s", "groebner"), {"relations": (x - 0.5,)}, "Float"),
        (("2.2-new", "2.2", "s", "expand"), {"covers": ("Quaternion.spin",)}, "not a public"),
    ],
)
def test_registration_checks(scratch_registry, args, kwargs, reason):
    with pytest.raises(ValueError, match=reason):
        rot.proofs.identity(*args, **kwargs)(lambda: x - x)


def test_registry_keeps_the_order_of_the_notes(monkeypatch):
    shuffled = dict(reversed(list(_core._REGISTRY.items())))
    monkeypatch.setattr(_core, "_REGISTRY", shuffled)
    rot.proofs.identity("1.1-late", "1.1", "s", "expand")(lambda: x - x)
    sections = [i.section for i in rot.proofs.catalogue()]
    assert sections == sorted(sections, key=rot.proofs.SECTIONS.index)
    assert [i.id for i in rot.proofs.catalogue("1.1")][-1] == "1.1-late"


def test_a_certificate_must_be_about_the_claim():
    cert = certificate(q.inverse(), q.conj(), assuming=[UNIT_Q])
    residuals = _core._difference(q.inverse(), q.conj())
    assert _verify.verify(cert, (Goal(residuals, [UNIT_Q]), (), None)) == ""
    assert _verify.verify(cert, (residuals, [UNIT_Q], None)) == ""  # relations of the identity
    wrong = _verify.verify(cert, (Goal(residuals[:3], [UNIT_Q]), (), None))
    assert "residuals are not" in wrong
    assert "assumptions are not" in _verify.verify(cert, (Goal(residuals, [UNIT_Q, x]), (), None))
    changed = _verify.verify(cert, (Goal(residuals, [UNIT_Q]), (), {x: 2 * y}))
    assert "change of variables" in changed


def test_certify_builds_the_claim_again(scratch_registry):
    calls = []

    def build():  # a build that changes between runs: its certificate is not about the claim
        calls.append(1)
        return Goal(a ** (2 * len(calls)) - 1, assuming=[a**2 - 1])

    rot.proofs.identity("2.2-moving", "2.2", "s", "groebner")(build)
    result, status = rot.proofs.certify("2.2-moving")
    assert result.holds and status == "FAILED: the certificate's residuals are not the identity's"
