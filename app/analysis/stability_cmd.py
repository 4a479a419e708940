"""`argitasuna stability [-o DIR]`: the stiff and extreme cases through cpu, gpu and fixed;
a Markdown table, a CSV and one picture per case written to DIR."""

from __future__ import annotations

import time


def cmd_stability(args) -> int:
    from .report import machine_description  # noqa: PLC0415
    from .stability import run_stability, write_stability  # noqa: PLC0415

    t0 = time.perf_counter()
    kinds = tuple(k for k in ("cpu", "gpu", "fixed") if k not in (args.skip or ()))
    results = run_stability(kinds, only=tuple(args.case or ()), progress=not args.quiet)
    seconds = time.perf_counter() - t0
    paths = write_stability(results, args.output, seconds, machine_description())
    bad = [(r.case.key, k) for r in results for k, o in r.outcomes.items()
           if o.applies and k != "fixed" and not o.finite]
    print(f"{len(results)} cases in {seconds:.0f} s: {paths[0]}, {paths[1]} and "
          f"{len(paths) - 2} images")
    for key, kind in bad:
        print(f"NaN/inf or crash: {kind} on {key}")
    return 0


def register(sub) -> None:
    p = sub.add_parser("stability", help="the stiff and extreme cases through every renderer")
    p.add_argument("-o", "--output", default="stability", help="folder for the Markdown, CSV "
                   "and images (default: ./stability; missing folders are created)")
    p.add_argument("--case", action="append", help="run only this case (repeatable)")
    p.add_argument("--skip", action="append", choices=("gpu", "fixed"),
                   help="leave a renderer out (repeatable)")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(func=cmd_stability)
