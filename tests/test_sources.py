r"""The sources hold no invisible characters, and a docstring with TeX in it is a raw string.

In a docstring that is not a raw string, ``\tfrac`` starts with a TAB, ``\alpha`` with a BEL,
``\beta`` with a backspace and ``\frac`` with a form feed: ``help()`` then prints garbage, and
the library reference on the site shows MathJax errors where the formulas were.
"""

import ast
import io
import re
import tokenize
import unicodedata
from pathlib import Path

import pytest
from conftest import ROOT

import rotations

FOLDERS = ("rotations", "book", "tests", "benchmarks")
SUFFIXES = {".py", ".md", ".css", ".js", ".yml", ".yaml", ".toml"}
TOP_LEVEL = ("README.md", "_config.yml", "_toc.yml", "pyproject.toml")
SKIP_PARTS = {"__pycache__", ".ipynb_checkpoints", "_build"}

# Every control character (Unicode category Cc) but the newline: the sources use LF line ends
# and spaces, never tabs or carriage returns. Also the invisible characters that change how text
# reads without showing: zero-width spaces and joiners, the bidirectional controls, the BOM.
FORBIDDEN = re.compile(
    "[\x00-\x09\x0b-\x1f\x7f-\x9f\u200b-\u200f\u202a-\u202e\u2060\u2066-\u2069\ufeff]"
)
TEX_COMMAND = re.compile(r"\\[A-Za-z]+")
# in the source of a string that is not raw: a backslash and a letter, other than the escapes
# that spell a character by its code or name (\u00e9, \x41, \N{...})
LETTER_ESCAPE = re.compile(r"(?<!\\)(?:\\\\)*\\(?![uU][0-9a-fA-F]|x[0-9a-fA-F]|N\{)[A-Za-z]")


def sources() -> list[Path]:
    files = [ROOT / name for name in TOP_LEVEL if (ROOT / name).is_file()]
    for folder in FOLDERS:
        files += [
            p
            for p in (ROOT / folder).rglob("*")
            if p.suffix in SUFFIXES and p.is_file() and not SKIP_PARTS & set(p.parts)
        ]
    return sorted(files)


def forbidden_characters(text: str) -> list[str]:
    """``line:column U+XXXX NAME`` of each forbidden character in ``text``."""
    found = []
    for m in FORBIDDEN.finditer(text):
        line = text.count("\n", 0, m.start()) + 1
        column = m.start() - (text.rfind("\n", 0, m.start()) + 1) + 1
        char = m.group()
        name = unicodedata.name(char, "control character")
        found.append(f"{line}:{column} U+{ord(char):04X} {name}")
    return found


def _docstring_nodes(tree: ast.AST):
    for node in ast.walk(tree):
        if (
            isinstance(node, (ast.Module, ast.ClassDef, ast.FunctionDef, ast.AsyncFunctionDef))
            and node.body
        ):
            first = node.body[0]
            if (
                isinstance(first, ast.Expr)
                and isinstance(first.value, ast.Constant)
                and isinstance(first.value.value, str)
            ):
                yield first.value


def docstring_problems(source: str) -> list[str]:
    """Docstrings with TeX that are not raw strings, or that hold control characters."""
    starts = {}
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type == tokenize.STRING:
            starts[tok.start] = tok.string
    problems = []
    for node in _docstring_nodes(ast.parse(source)):
        token = starts[(node.lineno, node.col_offset)]
        prefix = token[: len(token) - len(token.lstrip("rRbBuUfF"))]
        first_line = node.value.strip().splitlines()[0] if node.value.strip() else ""
        where = f"line {node.lineno} ({first_line[:40]!r})"
        if "r" not in prefix.lower() and (
            TEX_COMMAND.search(node.value) or LETTER_ESCAPE.search(token)
        ):
            problems.append(f"{where}: TeX in a docstring that is not a raw string")
        if FORBIDDEN.search(node.value):
            problems.append(f"{where}: control characters {forbidden_characters(node.value)}")
    return problems


@pytest.mark.parametrize("path", sources(), ids=lambda p: p.relative_to(ROOT).as_posix())
def test_no_control_characters(path):
    assert forbidden_characters(path.read_text(encoding="utf-8")) == []


PYTHON = [p for p in sources() if p.suffix == ".py"]


@pytest.mark.parametrize("path", PYTHON, ids=lambda p: p.relative_to(ROOT).as_posix())
def test_docstrings_with_tex_are_raw_strings(path):
    assert docstring_problems(path.read_text(encoding="utf-8")) == []


def test_the_checks_catch_what_they_are_for():
    # the escapes of a docstring that is not raw: \t, \a, \b, \f became TAB, BEL, BS, FF
    broken = 'def f():\n    """$\\tfrac12 \\alpha \\beta \\frac{1}{2}$"""\n'
    problems = docstring_problems(broken)
    assert len(problems) == 2 and "not a raw string" in problems[0]
    assert all(f"U+{c:04X}" in problems[1] for c in (0x09, 0x07, 0x08, 0x0C))
    assert docstring_problems(broken.replace('"""$', 'r"""$')) == []
    # TeX written with doubled backslashes is still TeX: it belongs in a raw string
    assert docstring_problems('"""$\\\\alpha$"""\n') != []
    # escapes that spell a character are not TeX
    assert docstring_problems('"""\\u00e9 \\x41 \\N{DEGREE SIGN}"""\n') == []
    assert forbidden_characters("a\tb\r\n\u202ec") == [
        "1:2 U+0009 control character",
        "1:4 U+000D control character",
        "2:1 U+202E RIGHT-TO-LEFT OVERRIDE",
    ]


def test_matrix_to_euler_documents_its_formulas():
    # the docstring whose TeX had become control characters: help() and the site show the TeX
    doc = rotations.matrix_to_euler.__doc__
    assert forbidden_characters(doc) == []
    for command in (r"\alpha", r"\beta", r"\tfrac"):
        assert command in doc
