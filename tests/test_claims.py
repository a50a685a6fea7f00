"""Every claim box of the book cites an identity of the proof catalogue, and every identity
the book cites exists.

A claim box is a ``{prf:...}`` directive other than ``prf:proof`` and ``prf:definition`` (a
theorem, property, proposition, lemma, corollary, ...). It cites an identity either in its own
text, as inline code (`` `2.2-p1-norm` ``), or in the first code cell after it (after its
``prf:proof``, if one follows), as a string passed to ``check(...)`` or ``report(...)``. No
other claim box may come between a box and the cell that cites for it.
"""

import ast
import re
from dataclasses import dataclass, field
from pathlib import Path

import pytest

from rotations.proofs import catalogue

ROOT = Path(__file__).resolve().parents[1]
CHAPTERS = sorted((ROOT / "book").glob("*.md"))
IDS = {i.id for i in catalogue()}
NOT_CLAIMS = {"proof", "definition"}
FENCE = re.compile(r"^(`{3,})\{([\w:-]+)\}(.*)$")
# an id as the catalogue writes them: lowercase words, digits and dots joined by hyphens
ID_LIKE = re.compile(r"^[A-Za-z0-9.]+(?:-[A-Za-z0-9]+)+$")


@dataclass
class Block:
    kind: str  # the directive name, e.g. "prf:theorem" or "code-cell"
    line: int
    body: str
    label: str = ""
    cited: set = field(default_factory=set)


def blocks(text: str) -> list[Block]:
    """The fenced directives of a MyST page, in order (nested fences are kept in the body)."""
    out, lines, i = [], text.splitlines(), 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        ticks, kind, start = m.group(1), m.group(2), i
        i += 1
        body = []
        while i < len(lines) and lines[i].rstrip() != ticks:
            body.append(lines[i])
            i += 1
        i += 1
        text_body = "\n".join(body)
        label = re.search(r"^:label:\s*(\S+)", text_body, re.M)
        out.append(Block(kind, start + 1, text_body, label.group(1) if label else ""))
    return out


def code(cell: Block) -> str:
    """The Python source of a code cell, without its MyST options."""
    lines = cell.body.splitlines()
    if lines and lines[0].strip() == "---":
        end = next(k for k in range(1, len(lines)) if lines[k].strip() == "---")
        lines = lines[end + 1 :]
    return "\n".join(line for line in lines if not line.startswith(":"))


def cited_by_cell(cell: Block) -> set[str]:
    """The string arguments of every ``check(...)`` and ``report(...)`` call in a code cell."""
    found = set()
    for node in ast.walk(ast.parse(code(cell))):
        if isinstance(node, ast.Call):
            name = getattr(node.func, "id", getattr(node.func, "attr", ""))
            if name in ("check", "report"):
                args = [*node.args, *(k.value for k in node.keywords if k.arg is None)]
                found |= {a.value for a in args if isinstance(a, ast.Constant)
                          and isinstance(a.value, str)}  # fmt: skip
    return found


def cited_in_box(box: Block) -> set[str]:
    # inline code, not the target of a role such as {eq}`general-rotation`
    return {t for t in re.findall(r"(?<![}`])`([^`\n]+)`", box.body) if ID_LIKE.match(t)}


def claims(chapter: Path) -> list[Block]:
    """The claim boxes of a chapter, each with the identities it cites."""
    return claims_in(chapter.read_text())


def claims_in(text: str) -> list[Block]:
    page = blocks(text)
    out = []
    for k, block in enumerate(page):
        if not block.kind.startswith("prf:") or block.kind[4:] in NOT_CLAIMS:
            continue
        block.cited = cited_in_box(block)
        rest = page[k + 1 :]
        if rest and rest[0].kind == "prf:proof":
            rest = rest[1:]
        for later in rest:
            if later.kind == "code-cell":
                block.cited |= cited_by_cell(later)
                break
            if later.kind.startswith("prf:") and later.kind[4:] not in NOT_CLAIMS:
                break  # another claim comes first: the cell is not this box's
        out.append(block)
    return out


ALL_CLAIMS = [(c, b) for c in CHAPTERS for b in claims(c)]


def test_the_walk_finds_the_claim_boxes():
    # the book states theorems and the nine properties: a walk that finds none is broken
    assert len(ALL_CLAIMS) >= 20
    kinds = {b.kind for _, b in ALL_CLAIMS}
    assert {"prf:theorem", "prf:property"} <= kinds


@pytest.mark.parametrize(
    ("chapter", "box"), ALL_CLAIMS, ids=[f"{c.stem}:{b.label or b.line}" for c, b in ALL_CLAIMS]
)
def test_every_claim_box_cites_an_identity(chapter, box):
    assert box.cited, (
        f"{chapter.name}, line {box.line}: the {box.kind} box {box.label!r} cites no catalogue "
        "identity (name one in the box, or check/report it in the code cell right after it)"
    )
    unknown = box.cited - IDS
    assert not unknown, f"{chapter.name}, line {box.line}: unknown identities {sorted(unknown)}"


@pytest.mark.parametrize("chapter", CHAPTERS, ids=lambda p: p.stem)
def test_every_cited_identity_exists(chapter):
    """Every id passed to check/report, and every id named in a claim box, is in the catalogue."""
    page = blocks(chapter.read_text())
    cited = set()
    for block in page:
        if block.kind == "code-cell":
            cited |= cited_by_cell(block)
    for box in claims(chapter):
        cited |= box.cited
    assert cited <= IDS, f"{chapter.name}: unknown identities {sorted(cited - IDS)}"


def test_the_walk_reads_a_box_and_its_cell():
    page = """
```{prf:theorem} A
:label: thm-a

Text citing `2.2-p1-norm`, next to {eq}`an-equation` and {prf:ref}`thm-b`.
```

```{prf:theorem} B
:label: thm-b

Text.
```

```{prf:proof}
Proof.
```

Words.

```{code-cell} ipython3
:tags: [hide-input]

report("2.2-p3-conjugate-of-product", "not-an-identity")
```

```{prf:lemma} C
:label: lem-c

No citation.
```

```{prf:definition} D
:label: def-d

Not a claim.
```
"""
    found = {b.label: b.cited for b in claims_in(page)}
    assert found == {
        "thm-a": {"2.2-p1-norm"},
        "thm-b": {"2.2-p3-conjugate-of-product", "not-an-identity"},
        "lem-c": set(),
    }
