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
