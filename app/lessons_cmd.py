"""`argitasuna lessons`: the lessons in order, each with its title."""

from __future__ import annotations

from .cli_common import lesson_paths, say
from .core.lesson import load_lesson


def cmd_lessons(args) -> int:  # noqa: ARG001
    for path in lesson_paths():
        say(f"{path.stem:28s} {load_lesson(path).title}")
    return 0


def register(sub) -> None:
    p = sub.add_parser("lessons", help="list the lessons")
    p.set_defaults(func=cmd_lessons)
