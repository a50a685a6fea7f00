"""python -m rotations.proofs: decide the catalogue and print a table."""

from __future__ import annotations

import argparse
import os
import sys
import time

from . import SECTIONS, _store, catalogue, certify, certify_all, check, check_all, coverage_markdown
from ._core import registry


def _table(rows: list[tuple], head: tuple, markdown: bool) -> str:
    if markdown:
        lines = ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
        lines += ["| `" + r[0] + "` | " + " | ".join(r[1:]) + " |" for r in rows]
        return "\n".join(lines)
    widths = [max(len(x) for x in col) for col in zip(head, *rows, strict=True)]
    fmt = "  ".join(f"{{:<{w}}}" for w in widths)
    return "\n".join([fmt.format(*head), fmt.format(*("-" * w for w in widths))] +
                     [fmt.format(*r).rstrip() for r in rows])  # fmt: skip


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m rotations.proofs",
        description="Prove the identities of the notes on the library's own functions.",
    )
    parser.add_argument("--section", help=f"only one section: {', '.join(SECTIONS)}")
    parser.add_argument("--id", action="append", help="only this identity (repeatable)")
    parser.add_argument("--list", action="store_true", help="list the identities, prove nothing")
    parser.add_argument(
        "--markdown", action="store_true",
        help="print the tables as Markdown, with the table of what is proved",
    )  # fmt: skip
    parser.add_argument(
        "--verify-certificates", action="store_true",
        help="re-check the certificate of every groebner and trig proof by polynomial arithmetic",
    )  # fmt: skip
    parser.add_argument(
        "--processes", type=int, default=os.cpu_count() or 1,
        help="worker processes (default: the number of cores; 1 for none)",
    )  # fmt: skip
    args = parser.parse_args(argv)
    os.environ.pop(_store.VARIABLE, None)  # the command line decides afresh, whatever is stored

    if args.section is not None and args.section not in SECTIONS:
        print(f"unknown section {args.section!r}; valid sections: {', '.join(SECTIONS)}",
              file=sys.stderr)  # fmt: skip
        return 2
    idents = catalogue(args.section)
    if args.id:
        unknown = [i for i in args.id if i not in registry()]
        if unknown:
            print(f"unknown identity {unknown[0]!r}; valid ids:\n  " + "\n  ".join(registry()),
                  file=sys.stderr)  # fmt: skip
            return 2
        outside = [
            i for i in args.id if registry()[i].section != (args.section or registry()[i].section)
        ]
        if outside:
            i = outside[0]
            print(f"identity {i!r} is in section {registry()[i].section!r}, not in "
                  f"{args.section!r}", file=sys.stderr)  # fmt: skip
            return 2
        idents = [i for i in idents if i.id in args.id]  # in the order of the notes
    if args.list:
        for i in idents:
            print(f"{i.id:<40} {i.section:<6} {i.method:<9} {i.statement}")
        return 0

    start = time.perf_counter()
    chosen = [i.id for i in idents] if args.id else None
    if args.verify_certificates:
        pairs = (
            [certify(i) for i in chosen] if chosen else certify_all(args.section, args.processes)
        )
        results = [r for r, _ in pairs]
        status = [s for _, s in pairs]
    else:
        results = [check(i) for i in chosen] if chosen else check_all(args.section, args.processes)
        status = None
    total = time.perf_counter() - start

    head = ("id", "section", "method", "result", "seconds")
    rows = [(r.id, r.section, r.method, r.verdict, f"{r.seconds:.2f}") for r in results]
    if status is not None:
        head += ("certificate",)
        rows = [row + (s,) for row, s in zip(rows, status, strict=True)]
    print(_table(rows, head, args.markdown))
    if args.markdown:
        print("\nWhat is proved:\n")
        print(coverage_markdown())
    failed = [r for r in results if not r.holds]
    for r in failed:
        print(f"\nFAILED {r.id}: {r.detail}", file=sys.stderr)
    bad = []
    if status is not None:
        bad = [(r.id, s) for r, s in zip(results, status, strict=True)
               if r.holds and s not in ("re-verified", "none needed")]  # fmt: skip
        for i, s in bad:
            print(f"\nCERTIFICATE {i}: {s}", file=sys.stderr)
    print(
        f"\n{len(results)} identities checked: {len(results) - len(failed)} proven, "
        f"{len(failed)} failed ({total:.1f} s)"
    )
    if status is not None:
        verified = status.count("re-verified")
        print(f"{verified} certificates re-verified, {len(bad)} missing or failed")
    return 1 if failed or bad else 0


if __name__ == "__main__":
    sys.exit(main())
