"""The proof catalogue: it proves everything, it catches planted errors, and it is tied to
the numeric-only functions by evaluating the proved expressions on random inputs."""

import math
import re

import numpy as np
import pytest
import sympy as sp
from scipy.spatial.transform import Rotation

import rotations as rot
import rotations.quaternion as quaternion_module
from rotations import proofs
from rotations.proofs import sec1_1, sec1_2, sec2_2
from rotations.proofs.__main__ import main
from rotations.proofs._core import METHODS, Identity, decide


@pytest.fixture(scope="module")
def results():
    return proofs.check_all(processes=2)


def test_everything_is_proven(results):
    assert len(results) >= 45
    failed = [(r.id, r.detail) for r in results if not r.holds]
    assert failed == []


def test_registry_is_well_formed():
    ids = [i.id for i in proofs.catalogue()]
    assert len(ids) == len(set(ids))
    for ident in proofs.catalogue():
        assert ident.method in METHODS
        assert ident.id.startswith(ident.section + "-")
        assert ident.section in proofs.SECTIONS
    for n in range(1, 10):  # the nine properties of 2.2 each have their own proof
        assert any(i.startswith(f"2.2-p{n}-") for i in ids), n


def test_sections_and_unknowns():
    assert {i.section for i in proofs.catalogue("2.2")} == {"2.2"}
    with pytest.raises(KeyError, match="valid sections"):
        proofs.catalogue("9.9")
    with pytest.raises(KeyError, match=r"valid ids: 1\.1-plane-sign, .*in all: --list"):
        proofs.check("no-such-identity")


def test_catalogue_in_the_order_of_the_notes():
    sections = [i.section for i in proofs.catalogue()]
    assert sections == sorted(sections, key=proofs.SECTIONS.index)
    assert proofs.SECTIONS[:5] == ("1.1", "1.2", "2.1", "2.2", "2.3")


@pytest.mark.parametrize(
    ("method", "residual", "relations"),
    [
        ("expand", lambda: sp.Symbol("x") ** 2 - sp.Symbol("x"), ()),
        ("cancel", lambda: 1 / sp.Symbol("x") - 1, ()),
        (
            "groebner",
            lambda: sp.Symbol("a") ** 2 - 1,
            (sp.Symbol("a") ** 2 + sp.Symbol("b") ** 2 - 1,),
        ),
        ("trig", lambda: sp.sin(sp.Symbol("t")) ** 2 - 1, ()),
        ("trig", lambda: sp.sqrt(sp.Symbol("w")) - 1, ()),
        ("trig", lambda: sp.sin(sp.Symbol("t") ** 2), ()),  # undecidable form: a failure
        ("exact", lambda: [True, sp.Integer(1) == 2], ()),
    ],
)
def test_false_claims_fail(method, residual, relations):
    ident = Identity("x", "0", "", method, residual, relations)
    proofs._core._REGISTRY["test-false"] = ident
    try:
        assert not proofs.check("test-false").holds
    finally:
        del proofs._core._REGISTRY["test-false"]


def test_groebner_without_relations_is_a_failure():
    with pytest.raises(ValueError, match="relations"):
        decide(Identity("x", "0", "", "groebner", lambda: sp.Integer(0)))


def test_result_display(results):
    r = results[0]
    assert "proven" in r._repr_markdown_() and r.id in r._repr_markdown_()
    assert r._repr_latex_().startswith("$") and bool(r)


# --- planted errors ---------------------------------------------------------------------


def _flip_entry(method, i, j):
    original = getattr(rot.Quaternion, method)

    def planted(self):
        m = original(self)
        if self.symbolic:
            m = m.copy()
            m[i, j] = -m[i, j]
        return m

    return planted


def _bad_product(xp, a1, b1, c1, d1, a2, b2, c2, d2):
    a, b, c, d = ORIGINAL_PRODUCT(xp, a1, b1, c1, d1, a2, b2, c2, d2)
    return a, b, c + 2 * d1 * b2, d  # the sign of d1 b2 in the J part


ORIGINAL_PRODUCT = quaternion_module._hamilton


@pytest.mark.parametrize(
    ("target", "replacement", "must_fail"),
    [
        ("_hamilton", _bad_product, "2.1-product-from-placeholders"),
        ("conj", lambda self: self._like(self.a, -self.b, self.c, -self.d), "2.2-p1-norm"),
        ("left_matrix", _flip_entry("left_matrix", 1, 2), "2.1-left-matrix"),
        ("right_matrix", _flip_entry("right_matrix", 3, 1), "2.1-right-matrix"),
        ("conjugation_matrix", _flip_entry("conjugation_matrix", 2, 3), "2.2-conjugation-matrix"),
        ("conjugation_matrix", _flip_entry("conjugation_matrix", 0, 0), "2.2-conjugation-matrix"),
    ],
)
def test_planted_sign_error_is_caught(monkeypatch, target, replacement, must_fail):
    if target == "_hamilton":
        monkeypatch.setattr(quaternion_module, "_hamilton", replacement)
    else:
        monkeypatch.setattr(rot.Quaternion, target, replacement)
    result = proofs.check(must_fail)
    assert not result.holds
    assert result.detail.startswith(("nonzero residual", "residual")), result.detail  # not a crash


def test_planted_error_in_euler_extraction_is_caught(monkeypatch):
    original = sec1_1._half_angle_parts

    def planted(q, plan):
        (p0, p1, p2, p3), sign = original(q, plan)
        return (p0, p1, p2, -p3), sign

    monkeypatch.setattr(sec1_1, "_half_angle_parts", planted)
    assert not proofs.check("1.1-euler-half-angles").holds


# --- the numeric-only functions, tied to what was proved --------------------------------


def test_from_matrix_satisfies_the_proved_equations():
    assert proofs.check("2.2-matrix-to-quaternion-magnitudes").holds
    assert proofs.check("2.2-matrix-to-quaternion-signs").holds
    R = Rotation.random(200, random_state=11).as_matrix()
    q = rot.Quaternion.from_matrix(R)
    comp = dict(zip("abcd", q.components(), strict=True))
    r = {(i + 1, j + 1): R[:, i, j] for i in range(3) for j in range(3)}
    for k, f in sec2_2.MAGNITUDES.items():
        assert np.allclose(4 * comp[k] ** 2, f(r), atol=1e-13)
    for (x, y), f in sec2_2.SIGNS.items():
        assert np.allclose(4 * comp[x] * comp[y], f(r), atol=1e-13)


def test_to_matrix_is_the_proved_block(rng):
    a, b, c, d = sp.symbols("a b c d")
    block = sec2_2.block(rot.Quaternion(a, b, c, d))
    f = sp.lambdify((a, b, c, d), block, "numpy")
    for x in rng.normal(size=(20, 4)):
        numeric = rot.Quaternion(*x).to_matrix()
        assert np.allclose(numeric, np.array(f(*x), dtype=float) / (x @ x), atol=1e-14)


@pytest.mark.parametrize("seq", rot.SEQUENCES)
@pytest.mark.parametrize("extrinsic", [True, False])
def test_matrix_to_euler_reads_the_proved_parts(seq, extrinsic):
    assert proofs.check("1.1-euler-half-angles").holds
    claims = sp.lambdify(sec1_1.HALVES, sec1_1.half_angle_claims(seq, extrinsic, sec1_1.HALVES))
    name = seq if extrinsic else seq.upper()
    R = Rotation.random(50, random_state=12).as_matrix()
    ang = rot.matrix_to_euler(R, name)
    alpha, beta, gamma = (ang[:, 2], ang[:, 1], ang[:, 0]) if extrinsic else ang.T
    expected = np.array(claims(alpha / 2, beta / 2, gamma / 2))
    plan = rot.euler._plan(seq, extrinsic)
    parts, _ = rot.euler._half_angle_parts(rot.Quaternion.from_matrix(R).components(), plan)
    parts = np.array(parts)
    sign = np.sign(np.sum(parts * expected, axis=0))  # q and -q give the same matrix
    assert np.allclose(parts * sign, expected, atol=1e-12)


def test_matrix_to_axis_angle_satisfies_the_proved_identities():
    for ident in ("1.2-trace", "1.2-axis-eigenvector", "1.2-rodrigues-formula"):
        assert proofs.check(ident).holds
    theta = sp.Symbol("theta")
    rodrigues = sp.lambdify((*sec1_2.W, theta), rot.axis_angle_to_matrix(list(sec1_2.W), theta))
    R = Rotation.random(100, random_state=13).as_matrix()
    axis, angle = rot.matrix_to_axis_angle(R)
    assert np.allclose(np.trace(R, axis1=1, axis2=2), 1 + 2 * np.cos(angle), atol=1e-13)
    assert np.allclose(np.einsum("nij,nj->ni", R, axis), axis, atol=1e-13)
    for k in range(100):
        assert np.allclose(np.array(rodrigues(*axis[k], angle[k]), dtype=float), R[k], atol=1e-13)


def test_counts_are_counted_on_the_library():
    from rotations.proofs import sec2_3

    assert sec2_3.quaternion_product_cost() == (16, 12)
    assert sec2_3.matrix_product_cost() == (27, 18)


# --- the command line --------------------------------------------------------------------


def test_cli_runs_a_section(capsys):
    assert main(["--section", "2.1", "--processes", "1"]) == 0
    out = capsys.readouterr().out
    assert re.search(r"^(\d+) identities checked: \1 proven, 0 failed \(\d+\.\d s\)$", out, re.M)


def test_cli_markdown_and_list(capsys):
    assert main(["--markdown", "--id", "2.2-p9-composition"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("| id | section |") and "`2.2-p9-composition`" in out
    assert "| function or method | proved by |" in out and "`Quaternion.conj`" in out
    assert main(["--list", "--section", "1.2"]) == 0
    assert "1.2-trace" in capsys.readouterr().out


def test_cli_list_keeps_the_order_of_the_notes(capsys):
    assert main(["--list"]) == 0
    listed = [line.split()[0] for line in capsys.readouterr().out.splitlines()]
    assert listed == [i.id for i in proofs.catalogue()]
    sections = [proofs._core.registry()[i].section for i in listed]
    assert sections == sorted(sections, key=proofs.SECTIONS.index)
    assert main(["--list", "--id", "2.1-norm", "--id", "1.1-plane-sign"]) == 0
    assert [line.split()[0] for line in capsys.readouterr().out.splitlines()] == [
        "1.1-plane-sign",
        "2.1-norm",
    ]


def test_cli_unknown_names(capsys):
    assert main(["--id", "nope"]) == 2
    assert "valid ids" in capsys.readouterr().err
    assert main(["--section", "7"]) == 2
    assert "valid sections: 1.1, 1.2, 2.1, 2.2, 2.3" in capsys.readouterr().err


def test_cli_id_outside_its_section(capsys):
    assert main(["--section", "2.1", "--id", "2.2-p1-norm"]) == 2
    err = capsys.readouterr().err
    assert "'2.2-p1-norm' is in section '2.2', not in '2.1'" in err
    assert main(["--section", "2.2", "--id", "2.2-p1-norm", "--list"]) == 0


def test_cli_failure_exit_code(monkeypatch, capsys):
    monkeypatch.setattr(quaternion_module, "_hamilton", _bad_product)
    assert main(["--section", "2.1", "--processes", "1"]) == 1
    assert "FAILED" in capsys.readouterr().err


def test_cli_verifies_certificates(capsys):
    assert main(["--verify-certificates", "--section", "2.2", "--processes", "1"]) == 0
    out = capsys.readouterr().out
    assert "certificate" in out.splitlines()[0]
    assert re.search(r"^2\.2-unit-is-rotation .* re-verified$", out, re.M)
    assert re.search(r"^2\.2-p1-norm .* none needed$", out, re.M)
    assert re.search(r"^(\d+) certificates re-verified, 0 missing or failed$", out, re.M)


def test_cli_reports_a_certificate_that_fails(monkeypatch, capsys):
    from rotations.proofs import _verify

    monkeypatch.setattr(_verify, "verify", lambda cert, claim=None: "a step fails")
    assert main(["--verify-certificates", "--id", "2.2-unit-is-rotation"]) == 1
    captured = capsys.readouterr()
    assert "CERTIFICATE 2.2-unit-is-rotation: FAILED: a step fails" in captured.err
    assert "0 certificates re-verified, 1 missing or failed" in captured.out


def test_workers_are_spawned_where_fork_is_missing(monkeypatch):
    import multiprocessing

    monkeypatch.setattr(multiprocessing, "get_all_start_methods", lambda: ["spawn"])
    assert proofs._context().get_start_method() == "spawn"
    results = proofs.check_all("2.1", processes=2)
    assert [r.id for r in results] == [i.id for i in proofs.catalogue("2.1")]
    assert all(r.holds for r in results)


def test_whole_catalogue_as_a_module():
    """``python -m rotations.proofs --verify-certificates``: every identity proven, every
    certificate re-verified."""
    import subprocess
    import sys

    out = subprocess.run(
        [sys.executable, "-m", "rotations.proofs", "--verify-certificates", "--processes", "2"],
        capture_output=True,
        text=True,
        timeout=900,
    )
    assert out.returncode == 0, out.stderr
    checked, certified = out.stdout.strip().splitlines()[-2:]
    n = int(checked.split()[0])
    assert checked.startswith(f"{n} identities checked: {n} proven, 0 failed") and n >= 45
    assert math.isfinite(float(checked.rsplit("(", 1)[1].split()[0]))
    assert re.fullmatch(r"\d+ certificates re-verified, 0 missing or failed", certified)


def test_report_shows_a_table():
    rep = proofs.report("2.2-p1-norm", "2.1-inverse")
    assert rep.holds and len(rep) == 2
    text = rep._repr_markdown_()
    assert text.startswith("| identity | statement | method | verdict |\n|---|---|---|---|\n")
    assert "seconds" not in text and " s)" not in text
    assert "2 identities checked: 2 proven" in text
    assert "\\|q\\|" in text  # pipes in statements are escaped for the table
    assert len(proofs.report(section="2.3")) == len(proofs.catalogue("2.3"))


# --- the table of what is proved ----------------------------------------------------------


def test_public_names():
    names = proofs._core.public_names()
    for name in rot.__all__:
        if callable(getattr(rot, name)) and not isinstance(getattr(rot, name), type):
            assert name in names
    assert {"Quaternion.to_matrix", "Quaternion.from_matrix", "Quaternion.__mul__"} <= set(names)
    assert "Quaternion.__pow__" in names and "Quaternion.__repr__" not in names
    assert "SEQUENCES" not in names and "Quaternion._like" not in names
    assert set(proofs.NOT_PROVED) <= set(names)  # nothing stale in the list


def test_every_covers_name_is_public():
    names = set(proofs._core.public_names())
    for ident in proofs.catalogue():
        assert set(ident.covers) <= names, ident.id


def test_coverage_table_lists_every_public_name():
    rows = proofs.coverage()
    assert [n for n, _, _ in rows] == proofs._core.public_names()
    text = proofs.coverage_markdown()
    assert "`nearest_rotation` | tested, not proved: an SVD" in text
    for name, ids, note in rows:
        assert not (ids and note), f"{name} is covered by {ids} and listed as not proved"


def test_every_public_name_is_proved_or_explained():
    missing = [n for n, ids, note in proofs.coverage() if not ids and not note]
    assert missing == []


def test_report_with_certificates():
    pairs = [proofs.certify(i) for i in ("2.2-p1-norm", "2.2-unit-is-rotation")]
    rep = proofs.Report([r for r, _ in pairs], [s for _, s in pairs])
    lines = rep._repr_markdown_().splitlines()
    assert lines[0].replace("\u00ad", "").endswith("| verdict | certificate |")
    assert lines[2].endswith("| ✔ proven | not needed |")
    assert lines[3].endswith("| ✔ proven | ✔ re-verified |")
    assert rep.holds and rep.summary().endswith("; 1 certificate re-verified")
    assert rep.section("2.2").certificates == [s for _, s in pairs] and not rep.section("1.1")
    assert rep.details().startswith("| identity | seconds | detail |")
    bad = proofs.Report([pairs[1][0]], ["FAILED: a step"])
    assert not bad.holds and "✘ **FAILED: a step**" in bad._repr_markdown_()
    with pytest.raises(ValueError, match="one certificate status per result"):
        proofs.Report([pairs[0][0]], [])


# --- results decided once by the book's build -----------------------------------------------

import json  # noqa: E402
import os  # noqa: E402
from dataclasses import replace  # noqa: E402

from rotations.proofs import _store  # noqa: E402


def test_stored_results_are_read_where_the_code_is_the_same(tmp_path, monkeypatch):
    path = tmp_path / "results.json"
    pairs = [proofs.certify("2.2-unit-is-rotation"), proofs.certify("2.2-p1-norm")]
    # doctored, so that a result read from the file cannot pass for one decided again
    marked = [(replace(r, detail="from the file"), s) for r, s in pairs]
    assert _store.save(path, marked, _store.code_key())
    assert proofs.check("2.2-unit-is-rotation").detail == ""  # no variable: nothing is read
    monkeypatch.setenv(_store.VARIABLE, str(path))
    assert proofs.check("2.2-unit-is-rotation").detail == "from the file"
    assert proofs.check("2.2-unit-is-rotation").certificate is None  # kept out of the file
    assert proofs.certify("2.2-p1-norm") == (replace(marked[1][0], certificate=None), "none needed")
    assert proofs.report("2.2-p1-norm")[0].detail == "from the file"
    # an identity that is not in the file is decided
    assert proofs.check("2.2-p3-conjugate-of-product").holds
    assert proofs.check("2.2-p3-conjugate-of-product").detail == ""
    # the command line decides afresh
    assert main(["--id", "2.2-p1-norm"]) == 0 and _store.VARIABLE not in os.environ
    monkeypatch.setenv(_store.VARIABLE, str(path))
    # a stored failure stays a failure
    failed = [(replace(pairs[1][0], holds=False, detail="failed"), "none needed")]
    assert _store.save(path, failed, _store.code_key())
    assert not proofs.report("2.2-p1-norm").holds
    # results decided by code that has changed since its key was taken are not saved
    assert not _store.save(path, marked, "the key of other code")
    assert not proofs.report("2.2-p1-norm").holds


def test_results_of_other_code_or_odd_files_are_not_read(tmp_path, monkeypatch):
    path = tmp_path / "results.json"
    r, status = proofs.certify("2.2-p1-norm")
    key = _store.code_key()
    assert _store.save(path, [(replace(r, detail="x"), status)], key)
    good = json.loads(path.read_text())
    monkeypatch.setenv(_store.VARIABLE, str(path))
    assert proofs.check("2.2-p1-norm").detail == "x"
    odd = [
        {**good, "key": "other code"},
        {"key": key},
        {"key": key, "results": None},
        {"key": key, "results": ["yes"]},
        {
            "key": key,
            "results": [{"result": {**good["results"][0]["result"], "holds": 1}, "status": status}],
        },  # fmt: skip
        [good],
    ]
    for content in [json.dumps(x) for x in odd] + ["not json", ""]:
        path.write_text(content)
        assert proofs.check("2.2-p1-norm").detail == "", content
    path.write_bytes(b"\xff\xfe")
    assert proofs.check("2.2-p1-norm").detail == ""
    path.unlink()
    assert proofs.check("2.2-p1-norm").detail == ""


def test_the_key_changes_with_the_source_and_the_settings(tmp_path, monkeypatch):
    import shutil

    package = tmp_path / "rotations"
    shutil.copytree(_store._PACKAGE, package, ignore=shutil.ignore_patterns("__pycache__"))
    key = _store.code_key(package)
    assert key == _store.code_key(package) and key == _store.code_key()
    kernel = package / "quaternion.py"
    kernel.write_text(kernel.read_text().replace("a1 * b2", "a1 * -b2", 1))
    assert _store.code_key(package) != key  # a planted sign error decides everything again
    monkeypatch.setenv("ROTATIONS_THREADS", "7")
    monkeypatch.setenv(_store.VARIABLE, "elsewhere")  # where the file is does not count
    assert _store.code_key() != key
