"""`argitasuna exercises [--json]`: every lesson's exercises, in order: lesson, number (1 for
a lesson's first), kind, title (one exercise: `argitasuna exercise`, app/exercise_cmd.py)."""

from __future__ import annotations

import json
import sys

from .cli_common import lesson_paths
from .core.lesson import load_lesson


def cmd_exercises(args) -> int:
    rows = []
    for path in lesson_paths():
        lesson = load_lesson(path)
        for ex in lesson.exercises:
            rows.append({"lesson": path.stem, "index": ex.number, "kind": ex.kind,
                         "title": ex.title, "title_en": ex.title_en})
    if args.json:
        json.dump(rows, sys.stdout, indent=1, ensure_ascii=False)
        sys.stdout.write("\n")
    else:
        for r in rows:
            print(f"{r['lesson']:24s} {r['index']:2d}  {r['kind']:8s} {r['title']}")
    return 0


def register(sub) -> None:
    p = sub.add_parser("exercises", help="every lesson's exercises: lesson, number, kind, title")
    p.add_argument("--json", action="store_true", help="as JSON")
    p.set_defaults(func=cmd_exercises)
