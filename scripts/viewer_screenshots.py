"""Screenshots of the viewer on lessons, for the docs: docs/screenshots/<lesson>.png.

    python scripts/viewer_screenshots.py                  every lesson, 1280x720
    python scripts/viewer_screenshots.py 02 11 16         those lessons
    python scripts/viewer_screenshots.py --size 1920x1080 --presentation 11
    python scripts/viewer_screenshots.py --size 1280x720 --presentation --unfolded 11
    python scripts/viewer_screenshots.py --force          replace existing files

The viewer runs on a headless window (EGL, no X); for each lesson it waits until the cpu
reference (and Mesa's fixed function, where it applies) is current, points the inspector at
the middle of the gpu view so the formula carries a pixel's numbers, and saves the window
with the Scene embedded, like F12 does. An existing file is left alone unless --force.

The exercise box's own screenshots (each kind before and after it is solved):
scripts/exercise_screenshots.py.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from pathlib import Path

from app.ui.app import wait_cpu, wait_fixed

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("lessons", nargs="*", help="lesson numbers or names (default: all)")
    parser.add_argument("--size", default="1280x720", help="window size WxH")
    parser.add_argument("--presentation", action="store_true",
                        help="presentation mode (F5): the views large, the edit panels folded")
    parser.add_argument("--unfolded", action="store_true",
                        help="presentation with the edit panels shown (Tab)")
    parser.add_argument("--help-panel", action="store_true", help="with the F1 help open")
    parser.add_argument("--lang", default="eu", choices=("eu", "en"))
    parser.add_argument("-o", "--output", default=str(ROOT / "docs" / "screenshots"))
    parser.add_argument("--force", action="store_true", help="replace existing screenshots")
    args = parser.parse_args(argv)
    w, h = (int(v) for v in args.size.lower().split("x"))

    from app.cli import resolve_lesson  # noqa: PLC0415
    from app.ui.app import ViewerApp  # noqa: PLC0415  (after pyglet's headless choice)

    paths = [resolve_lesson(name) for name in args.lessons] if args.lessons else None
    out_dir = Path(args.output)
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        app = ViewerApp(None, headless=True, size=(w, h), presentation=args.presentation,
                        shot_dir=Path(tmp))
        app.ui.lang = args.lang
        app.ui.panels_folded = not args.unfolded
        app.ui.show_help = args.help_panel
        try:
            targets = paths or list(app.session.deck.paths)
            for path in targets:
                index = app.session.deck.add(path)
                app.do("goto", index)
                if app.session.lesson_error:
                    print(f"{path.name}: {app.session.lesson_error}", file=sys.stderr)
                    continue
                suffix = "" if (w, h) == (1280, 720) else f"-{w}x{h}"
                suffix += "-presentation" if args.presentation else ""
                suffix += "-panels" if args.presentation and args.unfolded else ""
                suffix += "-help" if args.help_panel else ""
                suffix += "" if args.lang == "eu" else f"-{args.lang}"
                dest = out_dir / f"{app.session.lesson.slug}{suffix}.png"
                if dest.exists() and not args.force:
                    print(f"{dest}: exists, left alone (--force replaces it)")
                    continue
                shot = take(app)
                os.replace(shot, dest) if args.force else os.link(shot, dest)
                print(f"{dest}: {app.session.lesson.title}")
        finally:
            app.close()
    return 0


def take(app) -> Path:
    """Wait for the views to be current, inspect the middle pixel, save the window."""
    for _ in range(3):
        app.step()
    wait_cpu(app, 30)
    if "fixed" in app.visible_views():
        wait_fixed(app, 60)
    wait_exercise(app)
    x0, y0, x1, y1 = app.widgets.rects["view.gpu"]
    app.window.dispatch_event("on_mouse_motion", (x0 + x1) / 2,
                              app.window.height - (y0 + y1) * 0.45, 0, 0)
    end = time.perf_counter() + 30
    while time.perf_counter() < end:
        app.step()
        if app.views.inspector_data(app.session.scene, app.render_size, app.ui.inspected,
                                      app.ui.pinned is not None).terms is not None:
            break
        time.sleep(0.01)
    app.ui.status = ""  # no "saved" message of the lesson before
    for _ in range(3):  # the formula with the pixel's numbers, typeset
        app.step()
    future = app.screenshot("window")
    app.step()
    return Path(future.result(timeout=60))


def wait_exercise(app, timeout: float = 60.0) -> None:
    """Step until the exercise box has nothing left to render or judge."""
    end = time.perf_counter() + timeout
    while time.perf_counter() < end:
        app.step()
        if app.views.exercise.idle:
            return
        time.sleep(0.01)


if __name__ == "__main__":
    raise SystemExit(main())
