"""Screenshots of the viewer on lessons, for the docs: docs/screenshots/<lesson>.png.

    python scripts/viewer_screenshots.py                  every lesson, 1280x720
    python scripts/viewer_screenshots.py 02 11 16         those lessons
    python scripts/viewer_screenshots.py --size 1920x1080 --presentation 11
    python scripts/viewer_screenshots.py --size 1280x720 --presentation --unfolded 11
    python scripts/viewer_screenshots.py --force          replace existing files
    python scripts/viewer_screenshots.py --exercise 06 15 (default 15) those lessons' exercise

The viewer runs on a headless window (EGL, no X); for each lesson it waits until the cpu
reference (and Mesa's fixed function, where it applies) is current, points the inspector at
the middle of the gpu view so the formula carries a pixel's numbers, and saves the window
with the Scene embedded, like F12 does. An existing file is left alone unless --force.

A lesson named by --exercise (lesson 15 unless told otherwise) gets a second picture,
<lesson>-ariketa.png: the lesson panel with the exercise's error against the target and the
target shown beside the student's picture, and the statistics panel open beside it (the
live error of the gpu view against the cpu reference, the frame-time plot).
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
    parser.add_argument("--exercise", nargs="*", default=["15"], metavar="LESSON",
                        help="lessons that also get an exercise picture (default: 15)")
    args = parser.parse_args(argv)
    w, h = (int(v) for v in args.size.lower().split("x"))

    from app.cli import resolve_lesson  # noqa: PLC0415
    from app.ui.app import ViewerApp  # noqa: PLC0415  (after pyglet's headless choice)

    paths = [resolve_lesson(name) for name in args.lessons] if args.lessons else None
    exercise = {resolve_lesson(name).resolve() for name in args.exercise}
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
                if path.resolve() in exercise and app.session.lesson.exercise is not None:
                    dest = out_dir / f"{app.session.lesson.slug}-ariketa{suffix}.png"
                    if dest.exists() and not args.force:
                        print(f"{dest}: exists, left alone (--force replaces it)")
                        continue
                    shot = take_exercise(app)
                    os.replace(shot, dest) if args.force else os.link(shot, dest)
                    s = app.session
                    status = app.views.exercise.status(s.lesson, s.scene)
                    print(f"{dest}: {s.lesson.title}, {status}")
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


def wait_exercise(app, pictures: bool = False, timeout: float = 60.0) -> None:
    """Step until the lesson panel's exercise error is for the scene shown (and, with
    `pictures`, the target and the attempt are in their textures)."""
    end = time.perf_counter() + timeout
    while time.perf_counter() < end:
        app.step()
        st = app.views.exercise.status(app.session.lesson, app.session.scene)
        if st is None or (not st.computing and (not pictures or (
                app.views.target_tex.has_image and app.views.attempt_tex.has_image))):
            return
        time.sleep(0.01)


def take_exercise(app) -> Path:
    """The lesson as it opens, its panel showing the exercise with the target beside the
    student's picture, the statistics panel beside it; saved once every number is current."""
    from app.ui.state import EDIT_PANELS  # noqa: PLC0415

    app.do("goto", app.session.deck.index)  # the lesson's own scene and panels, no pixel pinned
    app.ui.open_panels = {p for p in app.ui.open_panels if p in EDIT_PANELS} | {"lesson",
                                                                                 "stats"}
    app.ui.show_target = True
    app.ui.hover = app.ui.pinned = None
    app.window.dispatch_event("on_mouse_motion", 1, 1, 0, 0)  # the pointer off the views
    wait_exercise(app, pictures=True)
    wait_cpu(app, 30)
    for _ in range(30):  # a few frames in the plot
        app.step(force=True)
    app.ui.status = ""
    app.step(force=True)
    future = app.screenshot("window")
    app.step()
    return Path(future.result(timeout=60))


if __name__ == "__main__":
    raise SystemExit(main())
