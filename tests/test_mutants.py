"""Mutation testing: the proof catalogue alone catches sign errors in the kernels.

A *kernel* is, by convention, a module-level function of ``rotations/`` whose first parameter
is named ``xp`` (the namespace it computes with: floats, numpy blocks or sympy), plus the
methods of :class:`rotations.Quaternion` that compute a formula themselves (:data:`METHODS`).
A *mutant* plants one sign error in one kernel: ``+`` becomes ``-`` or ``-`` becomes ``+``
(also in ``+=`` and ``-=``), or a unary minus is dropped. The catalogue must report a failure
for at least :data:`THRESHOLD` of the mutants, and every mutant it misses must be argued
harmless in :data:`EQUIVALENT`.

How it stays fast: sympy and the library are imported once. One run of the catalogue, with every
kernel instrumented, records which identities execute which kernel (in two forked processes,
half the catalogue each). Then each mutant runs in a forked child that swaps the kernel's code
object (``__code__``, so that every reference to the function, in every module, runs the mutant)
and checks only the identities that execute that kernel, the fastest first, stopping at the
first failure. Two children run at a time.

``make mutants`` runs this file alone and prints the report.
"""

from __future__ import annotations

import ast
import copy
import importlib
import os
import pkgutil
import signal
import time
from dataclasses import dataclass, field

import pytest

import rotations
from rotations import proofs

#: Methods of Quaternion that compute a formula in their own body (the others call kernels).
METHODS = ("conj", "dot", "left_matrix", "right_matrix", "conjugation_matrix",
           "__add__", "__sub__", "__neg__")  # fmt: skip
THRESHOLD = 0.95
WORKERS = 2
# A mutant may make a proof blow up instead of fail: it is stopped after TIMEOUT seconds plus
# SLOWDOWN times what its identities take on the library as it is, and counted as caught (the
# catalogue would not report it proven), but listed.
TIMEOUT = 10
SLOWDOWN = 4
PROBE = "_mutation_probe_"

#: Mutants the catalogue does not catch, each with the argument that it cannot change what the
#: kernel computes on the inputs it is given (or that no proof can see it). The key is
#: "module.function: before -> after" (with "#k" for the k-th such site in the function).
EQUIVALENT: dict[str, str] = {
    # ln|q| = ½ ln|f q|² − ln f, where f is the power of two that keeps |f q|² in the float
    # range. On symbols f = 1 (SP rescales nothing), so ln f = 0 and the sign of this term
    # is invisible to every proof: equivalent on symbolic input. On numbers it matters, and
    # tests/test_expmap.py::test_exp_and_log_at_tiny_and_zero_vector_parts (norms 1e-300 and
    # 1e300) catches it.
    "expmap._log: xp.log(n2) / 2 - xp.log(f) -> xp.log(n2) / 2 + xp.log(f)": "f = 1 on symbols",
}


@dataclass
class Kernel:
    module: object
    name: str  # "_hamilton" or "Quaternion.conj"
    node: ast.FunctionDef
    function: object = field(repr=False)

    @property
    def label(self) -> str:
        return f"{self.module.__name__.removeprefix('rotations.')}.{self.name}"


@dataclass
class Mutant:
    kernel: Kernel
    site: int
    line: int
    before: str
    after: str
    key: str


def kernel_modules() -> list:
    """Every module of the library (not the catalogue, not the figures)."""
    names = [m.name for m in pkgutil.iter_modules(rotations.__path__) if not m.ispkg]
    # _compiled holds no formula: its loops compile the kernels of the other modules (the
    # compiled form of _scaled there is checked against numpy by tests/test_compiled.py)
    skip = {"plot", "_compiled"}
    return [importlib.import_module(f"rotations.{n}") for n in sorted(names) if n not in skip]


def kernels() -> list[Kernel]:
    found = []
    for module in kernel_modules():
        with open(module.__file__, encoding="utf-8") as f:
            tree = ast.parse(f.read(), module.__file__)
        for node in tree.body:
            first = (
                node.args.args[0].arg
                if isinstance(node, ast.FunctionDef) and node.args.args
                else ""
            )
            if first == "xp":
                found.append(Kernel(module, node.name, node, getattr(module, node.name)))
            if isinstance(node, ast.ClassDef) and node.name == "Quaternion":
                for item in node.body:
                    if isinstance(item, ast.FunctionDef) and item.name in METHODS:
                        fn = vars(rotations.Quaternion)[item.name]
                        found.append(Kernel(module, f"Quaternion.{item.name}", item, fn))
    return found


# --- planting one sign error ------------------------------------------------------------


class Flip(ast.NodeTransformer):
    """Counts the mutation sites of a function; with ``target``, mutates that one site."""

    def __init__(self, target: int | None = None):
        self.target, self.count, self.done = target, 0, None

    def _hit(self) -> bool:
        hit = self.count == self.target
        self.count += 1
        return hit

    def visit_JoinedStr(self, node):  # messages, not formulas
        return node

    def visit_Raise(self, node):
        return node

    def visit_BinOp(self, node):
        self.generic_visit(node)
        if not _is_text(node):
            self._flip(node)
        return node

    def visit_AugAssign(self, node):
        self.generic_visit(node)
        self._flip(node)
        return node

    def _flip(self, node) -> None:
        """+ to − or − to +, if this is the site to mutate."""
        if isinstance(node.op, (ast.Add, ast.Sub)) and self._hit():
            before = ast.unparse(node)
            node.op = ast.Sub() if isinstance(node.op, ast.Add) else ast.Add()
            self.done = (node.lineno, before, ast.unparse(node))

    def visit_UnaryOp(self, node):
        self.generic_visit(node)
        if isinstance(node.op, ast.USub) and self._hit():
            self.done = (node.lineno, ast.unparse(node), ast.unparse(node.operand))
            return node.operand
        return node


def _is_text(node: ast.BinOp) -> bool:
    sides = (node.left, node.right)
    return any(isinstance(s, ast.JoinedStr) or (isinstance(s, ast.Constant) and
               isinstance(s.value, str)) for s in sides)  # fmt: skip


def mutants(kernel: Kernel) -> list[Mutant]:
    counter = Flip()
    counter.visit(copy.deepcopy(kernel.node))
    out, seen = [], {}
    for site in range(counter.count):
        flip = Flip(site)
        flip.visit(copy.deepcopy(kernel.node))
        line, before, after = flip.done
        key = f"{kernel.label}: {before} -> {after}"
        seen[key] = seen.get(key, 0) + 1
        if seen[key] > 1:
            key += f" #{seen[key]}"
        out.append(Mutant(kernel, site, line, before, after, key))
    return out


def compiled(kernel: Kernel, transform) -> object:
    """The code object of the kernel's function after ``transform`` of its syntax tree."""
    node = copy.deepcopy(kernel.node)
    transform(node)
    node.decorator_list = []
    module = ast.fix_missing_locations(ast.Module(body=[node], type_ignores=[]))
    code = compile(module, kernel.module.__file__, "exec")
    (inner,) = [c for c in code.co_consts if getattr(c, "co_name", None) == node.name]
    if inner.co_freevars != kernel.function.__code__.co_freevars:
        raise AssertionError(f"{kernel.label}: cannot swap the code of a closure")
    return inner


def _probe(index: int):
    def transform(node):
        call = ast.parse(f"{PROBE}({index})").body[0]
        node.body.insert(0, call)

    return transform


def _mutate(site: int):
    def transform(node):
        Flip(site).visit(node)

    return transform


# --- running in forked children ---------------------------------------------------------


def _fork(work, timeout: int) -> tuple[int, int]:
    """Run ``work()`` (which returns text) in a child; returns (pid, read end of its pipe)."""
    r, w = os.pipe()
    pid = os.fork()
    if pid == 0:  # the child: never returns into pytest
        os.close(r)
        code = 0
        try:
            signal.alarm(timeout)
            code, text = work()
        except BaseException as exc:  # a mutant may break anything: report it, exit
            code, text = 3, f"{type(exc).__name__}: {exc}"
        os.write(w, text.encode()[:60000])
        os._exit(code)
    os.close(w)
    return pid, r


def _collect(pid: int, r: int, status: int) -> tuple[str, str]:
    with os.fdopen(r, "rb") as f:
        text = f.read().decode(errors="replace")
    if os.WIFSIGNALED(status):
        return ("timeout" if os.WTERMSIG(status) == signal.SIGALRM else "crashed"), text
    return {0: "survived", 1: "killed", 3: "killed"}.get(os.WEXITSTATUS(status), "crashed"), text


def _wait_any(running: dict) -> tuple[int, int]:
    """The first of our children to end (os.wait would also reap a child not ours)."""
    while True:
        for pid in running:
            done, status = os.waitpid(pid, os.WNOHANG)
            if done:
                return done, status
        time.sleep(0.01)


def run_all(jobs: list) -> list:
    """Run the ``(work, timeout)`` pairs of ``jobs`` in children, :data:`WORKERS` at a time."""
    results: list = [None] * len(jobs)
    running: dict[int, tuple[int, int]] = {}
    todo = list(range(len(jobs)))
    while todo or running:
        while todo and len(running) < WORKERS:
            k = todo.pop(0)
            pid, r = _fork(*jobs[k])
            running[pid] = (k, r)
        pid, status = _wait_any(running)
        k, r = running.pop(pid)
        results[k] = _collect(pid, r, status)
    return results


def trace(found: list[Kernel]) -> tuple[dict, dict, list]:
    """Which identities execute which kernel; the time of each identity; baseline failures."""
    ids = [i.id for i in proofs.catalogue()]

    def half(part: list):
        def work():
            hits: set = set()
            for k, kernel in enumerate(found):
                setattr(kernel.module, PROBE, hits.add)
                kernel.function.__code__ = compiled(kernel, _probe(k))
            lines = []
            for i in part:
                hits.clear()
                start = time.perf_counter()
                holds = proofs.check(i).holds
                seconds = time.perf_counter() - start
                lines.append(
                    f"{i}\t{int(holds)}\t{seconds:.4f}\t{','.join(map(str, sorted(hits)))}"
                )
            return 0, "\n".join(lines)

        return work

    parts = [ids[k::WORKERS] for k in range(WORKERS)]
    uses: dict[int, list[str]] = {k: [] for k in range(len(found))}
    seconds: dict[str, float] = {}
    failing = []
    for status, text in run_all([(half(p), 1800) for p in parts]):
        assert status == "survived", f"the traced catalogue did not run: {status} {text}"
        for line in text.splitlines():
            i, holds, t, hit = line.split("\t")
            seconds[i] = float(t)
            if holds != "1":
                failing.append(i)
            for k in filter(None, hit.split(",")):
                uses[int(k)].append(i)
    return uses, seconds, failing


def mutant_job(m: Mutant, ids: list[str]):
    def work():
        m.kernel.function.__code__ = compiled(m.kernel, _mutate(m.site))
        for i in ids:
            r = proofs.check(i)
            if not r.holds:
                return 1, f"{i}: {r.detail[:120]}"
        return 0, ""

    return work


@dataclass
class Outcome:
    mutant: Mutant
    status: str  # killed, survived, timeout, crashed, unexecuted
    by: str


def run_mutation_test() -> tuple[list[Outcome], dict]:
    start = time.perf_counter()
    found = kernels()
    uses, seconds, failing = trace(found)
    traced = time.perf_counter() - start
    every = [m for kernel in found for m in mutants(kernel)]
    index = {id(k): n for n, k in enumerate(found)}
    outcomes: list[Outcome | None] = [None] * len(every)
    jobs, where = [], []
    for n, m in enumerate(every):
        ids = sorted((i for i in uses[index[id(m.kernel)]] if i not in failing), key=seconds.get)
        if not ids:
            outcomes[n] = Outcome(m, "unexecuted", "no identity runs this kernel")
            continue
        budget = TIMEOUT + SLOWDOWN * sum(seconds[i] for i in ids)
        if m.key in EQUIVALENT:  # expected to run every identity to the end: a load spike
            budget *= 10  # must not stop it and count it caught
        jobs.append((mutant_job(m, ids), int(budget) + 1))
        where.append(n)
    for n, (status, text) in zip(where, run_all(jobs), strict=True):
        outcomes[n] = Outcome(every[n], status, text)
    total = time.perf_counter() - start
    info = {"kernels": len(found), "traced": traced, "total": total, "failing": failing}
    return outcomes, info


def report(outcomes: list[Outcome], info: dict) -> tuple[str, float]:
    """The kill rate over the mutants not argued equivalent, and a readable account."""
    caught = [o for o in outcomes if o.status in ("killed", "timeout", "crashed")]
    missed = [o for o in outcomes if o.status in ("survived", "unexecuted")]
    argued = [o for o in missed if o.mutant.key in EQUIVALENT]
    counted = len(outcomes) - len(argued)
    rate = len(caught) / max(1, counted)
    lines = [
        f"{len(outcomes)} mutants in {info['kernels']} kernels: {len(caught)} caught by the "
        f"catalogue, {len(missed)} missed ({len(argued)} of them argued equivalent); kill rate "
        f"{rate:.1%} of the {counted} not argued equivalent ({info['total']:.0f} s, of which "
        f"{info['traced']:.0f} s tracing which identities run which kernel)"
    ]
    by_module: dict[str, list[int]] = {}
    for o in outcomes:
        tally = by_module.setdefault(o.mutant.kernel.module.__name__, [0, 0])
        tally[0] += 1
        tally[1] += o in caught
    lines += [f"  {m}: {c} of {t} caught" for m, (t, c) in sorted(by_module.items())]
    for o in missed:
        note = "  (argued equivalent)" if o.mutant.key in EQUIVALENT else ""
        lines.append(
            f"SURVIVOR {o.mutant.kernel.label} line {o.mutant.line}: {o.mutant.before} -> "
            f"{o.mutant.after} [{o.status}]{note}"
        )
    for o in outcomes:
        if o.status in ("timeout", "crashed"):
            lines.append(f"{o.status.upper()} {o.mutant.key}: {o.by[:100]}")
    if info["failing"]:
        lines.append(f"identities failing without any mutant (left out): {info['failing']}")
    return "\n".join(lines), rate


@pytest.mark.skipif(not hasattr(os, "fork"), reason="the mutants run in forked processes")
def test_the_catalogue_catches_sign_errors_in_every_kernel():
    outcomes, info = run_mutation_test()
    text, rate = report(outcomes, info)
    print("\n" + text)
    missed = {o.mutant.key for o in outcomes if o.status in ("survived", "unexecuted")}
    stale = sorted(set(EQUIVALENT) - missed)
    assert not stale, f"argued equivalent, but caught (remove from EQUIVALENT): {stale}"
    assert rate >= THRESHOLD, text
    unargued = sorted(missed - set(EQUIVALENT))
    assert not unargued, "survivors to kill or argue:\n" + "\n".join(unargued)


def test_the_harness_finds_the_kernels_and_their_sites():
    found = {k.label: k for k in kernels()}
    for name in ("quaternion._hamilton", "quaternion._matrix_entries", "quaternion._shepperd",
                 "matrices._defects", "axis_angle._rodrigues", "Quaternion.conj"):  # fmt: skip
        assert any(label.endswith(name) for label in found), name
    conj = next(k for label, k in found.items() if label.endswith("Quaternion.conj"))
    flips = [(m.before, m.after) for m in mutants(conj)]
    assert ("-self.b", "self.b") in flips and len(flips) == 3
    ham = next(k for label, k in found.items() if label.endswith("._hamilton"))
    assert len(mutants(ham)) == 12  # 3 signs in each of the four components
