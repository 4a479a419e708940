"""`argitasuna report [-o DIR] [--quick]`: every shading method's error against the exact
surface and its run time, in one run; CSV, Markdown and log-log plots written to DIR."""

from __future__ import annotations

from dataclasses import replace

from ..cli_common import add_output_arguments, claim_outputs, parse_size, say, shown
from .report import Config, quick_config, report_files, run_report, write_report


def cmd_report(args) -> int:
    claim_outputs(report_files(args.output), args.force)  # before the two minutes of work
    config = quick_config() if args.quick else Config()
    if args.size:
        config = replace(config, size=args.size)
    report = run_report(config, progress=not args.quiet)
    paths = write_report(report, args.output, overwrite=args.force)
    for note in report.notes:
        say(f"note: {note}", err=True)
    say(f"{len(report.rows)} rows in {report.seconds:.0f} s: "
        + ", ".join(shown(p) for p in paths))
    return 0


def register(sub) -> None:
    p = sub.add_parser("report", help="error against run time of every shading method")
    add_output_arguments(p, folder=True, default="report", help="folder for the CSV, Markdown "
                         "and plots (default: ./report; missing folders are created)")
    p.add_argument("--quick", action="store_true", help="a reduced run (64x64, few "
                   "tessellations), for tests")
    p.add_argument("--size", type=parse_size, help="WIDTHxHEIGHT (default 256x256)")
    p.add_argument("--quiet", action="store_true", help="no progress lines on stderr")
    p.set_defaults(func=cmd_report)
