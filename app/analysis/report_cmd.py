"""`argitasuna report [-o DIR] [--quick]`: every shading method's error against the exact
surface and its run time, in one run; CSV, Markdown and log-log plots written to DIR."""

from __future__ import annotations

import sys


def cmd_report(args) -> int:
    from .report import Config, quick_config, run_report, write_report  # noqa: PLC0415

    config = quick_config() if args.quick else Config()
    if args.size:
        from dataclasses import replace  # noqa: PLC0415

        config = replace(config, size=args.size)
    report = run_report(config, progress=not args.quiet)
    paths = write_report(report, args.output)
    for note in report.notes:
        print(f"note: {note}", file=sys.stderr)
    print(f"{len(report.rows)} rows in {report.seconds:.0f} s: "
          + ", ".join(str(p) for p in paths))
    return 0


def register(sub) -> None:
    from ..cli import parse_size  # noqa: PLC0415

    p = sub.add_parser("report", help="error against run time of every shading method")
    p.add_argument("-o", "--output", default="report", help="folder for the CSV, Markdown "
                   "and plots (default: ./report; missing folders are created)")
    p.add_argument("--quick", action="store_true", help="a reduced run (64x64, few "
                   "tessellations), for tests")
    p.add_argument("--size", type=parse_size, help="WIDTHxHEIGHT (default 256x256)")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(func=cmd_report)
