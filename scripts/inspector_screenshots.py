"""Screenshots of the pixel inspector and the formula panel on a pixel (issue 10):
docs/inspector/<lesson>[-en].png.

    python scripts/inspector_screenshots.py              lessons 03 and 04, Basque
    python scripts/inspector_screenshots.py 03 --lang en --size 1920x1080

The viewer runs headless (EGL); each lesson opens with its panels plus the inspector and the
formula, the pointer rests on the middle of the cpu view (lesson 03: the triangle, lesson
04: the sphere), and the window is saved once the record and its formula are current.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from app.cli import resolve_lesson  # noqa: E402
from app.ui.app import ViewerApp, wait_cpu  # noqa: E402


def take(app, fx: float, fy: float) -> Path:
    for _ in range(3):
        app.step()
    wait_cpu(app, 30)
    x0, y0, x1, y1 = app.widgets.rects["view.cpu"]
    app.window.dispatch_event("on_mouse_motion", x0 + (x1 - x0) * fx,
                              app.window.height - (y0 + (y1 - y0) * fy), 0, 0)
    end = time.perf_counter() + 30
    while time.perf_counter() < end:
        app.step()
        data = app.views.inspector_data(app.session.scene, app.render_size, app.ui.inspected,
                                        app.ui.pinned is not None)
        if data.terms is not None and app.formula.entry is not None:
            break
        time.sleep(0.01)
    app.ui.status = ""
    for _ in range(4):  # the formula typeset with the pixel's numbers
        app.step(force=True)
    future = app.screenshot("window")
    app.step()
    return Path(future.result(timeout=60))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("lessons", nargs="*", default=["03", "04"])
    parser.add_argument("--size", default="1600x1000", help="window size WxH")
    parser.add_argument("--lang", default="eu", choices=("eu", "en"))
    parser.add_argument("--at", default="0.5,0.5",
                        help="where in the cpu view the pointer rests (fractions x,y)")
    parser.add_argument("-o", "--output", default=str(ROOT / "docs" / "inspector"))
    args = parser.parse_args(argv)
    w, h = (int(v) for v in args.size.lower().split("x"))
    fx, fy = (float(v) for v in args.at.split(","))

    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        app = ViewerApp(None, headless=True, size=(w, h), shot_dir=Path(tmp))
        app.ui.lang = args.lang
        try:
            for name in args.lessons:
                index = app.session.deck.add(resolve_lesson(name))
                app.do("goto", index)
                if app.session.lesson_error:
                    print(f"{name}: {app.session.lesson_error}", file=sys.stderr)
                    continue
                app.ui.open_panels = set(app.ui.open_panels) | {"inspector", "formula"}
                # the exercise box folded: open on 03's predict, it withholds the rows shown here
                app.views.exercise.folded = True
                shot = take(app, fx, fy)
                suffix = "" if args.lang == "eu" else f"-{args.lang}"
                dest = out / f"{app.session.lesson.slug}{suffix}.png"
                os.replace(shot, dest)
                print(f"{dest}: {app.session.lesson.title}")
        finally:
            app.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
