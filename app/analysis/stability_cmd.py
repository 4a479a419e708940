"""`argitasuna stability [-o DIR]`: the stiff and extreme cases through cpu, gpu and fixed;
a Markdown table, a CSV and one picture per case written to DIR."""

from __future__ import annotations

import time

from ..cli_common import UsageError, add_output_arguments, claim_outputs, say, shown
from .report import machine_description
from .stability import case_keys, run_stability, stability_files, write_stability


def cmd_stability(args) -> int:
    keys = case_keys()
    unknown = [k for k in args.case or () if k not in keys]
    if unknown:
        raise UsageError(f"--case {unknown[0]}: no such case (known: {', '.join(keys)})")
    todo = [k for k in keys if not args.case or k in args.case]
    claim_outputs(stability_files(args.output, todo), args.force)  # before any case runs
    t0 = time.perf_counter()
    kinds = tuple(k for k in ("cpu", "gpu", "fixed") if k not in (args.skip or ()))
    results = run_stability(kinds, only=tuple(args.case or ()), progress=not args.quiet)
    seconds = time.perf_counter() - t0
    paths = write_stability(results, args.output, seconds, machine_description(),
                            overwrite=args.force)
    bad = [(r.case.key, k) for r in results for k, o in r.outcomes.items()
           if o.applies and k != "fixed" and not o.finite]
    say(f"{len(results)} cases in {seconds:.0f} s: {shown(paths[0])}, {shown(paths[1])} and "
        f"{len(paths) - 2} images")
    for key, kind in bad:
        say(f"NaN/inf or crash: {kind} on {key}")
    return 0


def register(sub) -> None:
    p = sub.add_parser("stability", help="the stiff and extreme cases through every renderer")
    add_output_arguments(p, folder=True, default="stability", help="folder for the Markdown, "
                         "CSV and images (default: ./stability; missing folders are created)")
    p.add_argument("--case", action="append", help="run only this case (repeatable)")
    p.add_argument("--skip", action="append", choices=("gpu", "fixed"),
                   help="leave a renderer out (repeatable)")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(func=cmd_stability)
