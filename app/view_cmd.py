"""`argitasuna [view] [LESSON | SHOT.png]`: the viewer, the command a bare `argitasuna`
runs."""

from __future__ import annotations

from .cli_common import resolve_lesson


def cmd_view(args) -> int:
    from .ui.app import run_viewer  # noqa: PLC0415  (the window toolkit: only the viewer loads it)

    target = str(resolve_lesson(args.target)) if args.target else None
    return run_viewer(target, presentation=args.presentation, lang=args.lang,
                      fresh=args.fresh)


def register(sub) -> None:
    p = sub.add_parser("view", help="the viewer (the default command)")
    p.add_argument("target", nargs="?", help="lesson (path, name or number) or SHOT.png")
    p.add_argument("--presentation", action="store_true", help="large fonts for a projector")
    p.add_argument("--lang", choices=("eu", "en"),
                   help="the viewer's language (default: the last one used, else eu)")
    p.add_argument("--fresh", action="store_true",
                   help="start without the last session's edits (they are kept aside)")
    p.set_defaults(func=cmd_view)
