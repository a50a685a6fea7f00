"""Run the chapters in parallel into the execution cache that the book build then reads.

Jupyter Book 1 executes notebooks one after another while it reads them. This runs first, on
all cores, every chapter whose cached outputs are out of date, with jupyter-cache's own MyST
reader (the one MyST-NB uses), so the build finds each chapter in its cache. A chapter that
fails here is not cached: the build executes it again and fails there, with its usual report.

Each chapter runs with the kernel client of kernel_client.py, whose waits cannot oversleep a
reply that has arrived.

Every chapter shows proofs of the catalogue, and the proof catalogue shows them all. So the
whole catalogue is decided first, once, on all cores (with its certificates re-checked), into
a file next to the cache that the chapters' kernels read (rotations.proofs._store). The file
is read only where the library's source files and the versions that decisions depend on are
what they were when the decisions began, so a change to them decides everything again.

Usage: python book/_ext/preexecute.py [CACHE_DIR]   (default: _build/.jupyter_cache)
"""

from __future__ import annotations

import os
import sys
from pathlib import Path

import yaml
from jupyter_cache import get_cache
from jupyter_cache.executors.basic import ExecutionWorkerLocalMProc, JupyterExecutorLocalMproc
from jupyter_cache.executors.utils import single_nb_execution

sys.path.insert(0, str(Path(__file__).resolve().parent))
from kernel_client import CLIENT_OPTIONS  # noqa: E402

ROOT = Path(__file__).resolve().parents[2]
READER = {"type": "plugin", "name": "myst_nb_md"}


class _Worker(ExecutionWorkerLocalMProc):
    """jupyter-cache's parallel worker (in the notebook's folder), with the sliced client."""

    @staticmethod
    def execute(project_nb, data):
        return single_nb_execution(
            project_nb.nb,
            cwd=str(Path(project_nb.uri).parent),
            timeout=data.timeout,
            allow_errors=data.allow_errors,
            **CLIENT_OPTIONS,
        )


class _Executor(JupyterExecutorLocalMproc):
    _EXECUTION_WORKER = _Worker


def toc_files(toc: dict) -> list[str]:
    """Every file of a jb-book table of contents, root first, sections after their chapter."""

    def walk(entries):
        for entry in entries:
            yield entry["file"]
            yield from walk(entry.get("sections", []))

    return [toc["root"], *walk(c for part in toc.get("parts", []) for c in part["chapters"])]


def chapters() -> list[Path]:
    """The notebook chapters of the table of contents."""
    toc = yaml.safe_load((ROOT / "_toc.yml").read_text())
    paths = [ROOT / f"{f}.md" for f in toc_files(toc)]
    return [p for p in paths if p.read_text().startswith("---\njupytext:")]


def store_path(cache_dir: str) -> Path:
    """The file of the catalogue's results, next to the cache: an absolute path, since each
    kernel runs in its chapter's folder."""
    return Path(cache_dir).resolve().parent / "proof-results.json"


def decide_once(store: Path) -> None:
    """Decide the catalogue unless ``store`` holds this code's results; the kernels that run
    the chapters inherit the variable that names it."""
    from rotations import proofs
    from rotations.proofs import _store

    os.environ[_store.VARIABLE] = str(store)
    if len(_store.stored()) < len(proofs.catalogue()):
        key = _store.code_key()  # before deciding: a file edited meanwhile is not trusted
        if not _store.save(store, proofs.certify_all(processes=os.cpu_count()), key):
            print("the library changed while its proofs were decided: nothing stored")


def main(cache_dir: str) -> int:
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    timeout = config.get("execute", {}).get("timeout", 300)
    Path(cache_dir).mkdir(parents=True, exist_ok=True)
    decide_once(store_path(cache_dir))
    cache = get_cache(cache_dir)
    for path in chapters():
        cache.add_nb_to_project(str(path), read_data=READER)
    result = _Executor(cache).run_and_cache(timeout=timeout)
    failed = len(result.errored) + len(result.excepted)
    print(f"pre-executed {len(result.succeeded)} chapters in parallel; {failed} left to the build")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1] if len(sys.argv) > 1 else str(ROOT / "_build" / ".jupyter_cache")))
