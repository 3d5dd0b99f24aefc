"""The command line: ``python -m evorobotpy2.report docs/results.md`` rewrites the page's
generated blocks from docs/data; ``--collect docs/runs`` first rebuilds docs/data and
docs/figures from the archive; ``--check`` fails when the page is not current; ``--verify
docs/runs`` replays every archived agent against its archived rows.

Every input is checked before anything is written: a page that is not a file or an archive
that is not a folder of conditions is bad input (exit 2, naming the path), and neither
docs/data nor the page changes.
"""

from __future__ import annotations

import argparse
import os
import sys
from collections.abc import Sequence

from ..errors import InputError

PROG = "python -m evorobotpy2.report"


def main(argv: Sequence[str] | None = None, prog: str = PROG) -> int:
    p = argparse.ArgumentParser(
        prog=prog, description="docs/results.md's tables and pictures, from the archive."
    )
    p.add_argument(
        "pages",
        nargs="*",
        metavar="PAGE",
        help="the Markdown pages whose generated blocks to rewrite (docs/results.md, and the "
        "README for its counts)",
    )
    p.add_argument(
        "--data", default=None, help="the data folder (default: data/ beside the first page)"
    )
    p.add_argument("--check", action="store_true", help="fail when the page is not current")
    p.add_argument(
        "--collect",
        nargs="+",
        metavar="ROOT",
        help="first rewrite the data folder and the figures (figures/ beside the page) from "
        "these roots of condition folders (the archive: docs/runs); a replication still "
        "training there is reported from its kept checkpoint, its best agent so far "
        "post-evaluated once (the rows kept beside it)",
    )
    p.add_argument(
        "--verify",
        metavar="ARCHIVE",
        help="replay the archived agents with the archived settings and check that each "
        "reproduces its archived post-evaluation rows exactly (exit 1 on a mismatch)",
    )
    p.add_argument(
        "--sample", type=int, metavar="K", help="with --verify: K replications drawn at random"
    )
    p.add_argument(
        "-w",
        "--workers",
        type=int,
        default=1,
        metavar="N",
        help="with --verify: N replications replayed side by side, a process each (1)",
    )
    p.add_argument(
        "--conditions",
        nargs="+",
        metavar="NAME",
        help="with --verify: only these condition folders of the archive (all by default)",
    )
    args = p.parse_args(argv)
    from ..cli import guarded

    return guarded(prog, lambda: _main(args, prog))


def _check_page(page: str) -> None:
    if not os.path.exists(page):
        raise InputError(f"{page}: no such file (the page is docs/results.md of a checkout)")
    if not os.path.isfile(page):
        raise InputError(f"{page}: not a file (the page is docs/results.md of a checkout)")


def _main(args: argparse.Namespace, prog: str) -> int:
    if args.verify:
        from ..archive import verify

        if not os.path.isdir(args.verify):
            raise InputError(f"--verify {args.verify}: no such folder (the archive: docs/runs)")
        problems = verify(
            args.verify,
            args.sample,
            echo=lambda line: print(line, flush=True),
            only=args.conditions,
            workers=args.workers,
        )
        for problem in problems:
            print(f"MISMATCH {problem}", flush=True)
        print(f"{len(problems)} mismatch(es)")
        return 1 if problems else 0
    if args.sample is not None:
        raise InputError("--sample applies to --verify")
    if args.conditions:
        raise InputError("--conditions applies to --verify")
    if args.workers != 1:
        raise InputError("-w applies to --verify")
    if not args.pages:
        raise InputError("give the page (docs/results.md), or --verify ARCHIVE")
    for page in args.pages:
        _check_page(page)
    where = os.path.dirname(os.path.abspath(args.pages[0]))
    data = args.data or os.path.join(where, "data")
    if args.collect:
        from .collect import check_roots, collect
        from .page import archive_readme

        check_roots(args.collect)
        echo = lambda line: print(line, flush=True)  # noqa: E731
        for path in collect(args.collect, data, os.path.join(where, "figures"), echo):
            print(f"wrote {path}")
        archive_readme(args.collect[0])
    from ..files import save_text
    from .page import render

    stale = []
    for path in args.pages:
        with open(path) as fh:
            text = fh.read()
        new = render(text, data)
        if new == text:
            continue
        if args.check:
            stale.append(path)
        else:
            save_text(path, new)
    if stale:
        print(f"not current: {' '.join(stale)}: {prog} {' '.join(args.pages)}", file=sys.stderr)
        return 1
    return 0
