"""Screenshots of the exercise box, for the docs: one exercise of each kind before and after
it is solved, in Basque and English, normal (1280x720) and presentation (1920x1080):

    python scripts/exercise_screenshots.py            docs/screenshots/ariketa-*.png
    python scripts/exercise_screenshots.py --force    replace existing files

    ariketa-match-07-{aurretik,ondoren}[-presentation][-en].png    find m from the highlight
    ariketa-predict-03-{aurretik,ondoren}[...].png                 I_p on the scanline
    ariketa-choose-02-{aurretik,ondoren}[...].png                  name the shading model

The viewer runs on a headless window (EGL, no X), with the edit panels and the lesson
panel open (the lesson panel then spans the bottom); the lesson panel is scrolled, with the
mouse wheel as a student would, to the part of the box that tells: the target beside the
student's picture and where the error is (match), the field and, once answered, the pixel's
computation (predict), the options and the explanation (choose). Progress is kept in
memory, not in the config folder.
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

CASES = (  # (kind, lesson stem, exercise number, the widget to scroll to before, after;
    #         a widget to bring to the bottom of the panel, or "^" one to its top)
    ("match", "07-ispilu-isla-phong", 1, "exercise.picture.target", "^exercise.verdict"),
    ("predict", "03-gouraud-eskaneatzea", 2, "exercise.answer", "^exercise.verdict"),
    ("choose", "02-itzaldura-ereduak", 1, "exercise.option.4", "^exercise.verdict"),
)


def settle(app, timeout: float = 60.0) -> None:
    from app.ui.app import wait_cpu  # noqa: PLC0415  (the window toolkit, after sys.path)

    wait_cpu(app, timeout)
    end = time.perf_counter() + timeout
    while time.perf_counter() < end:
        app.step(force=True)
        if app.views.exercise.idle:
            for _ in range(3):
                app.step(force=True)
            if app.views.exercise.idle:
                return
        time.sleep(0.01)


def scroll_to(app, wid: str) -> None:
    """Wheel steps over the lesson panel until `wid` is at its bottom (what is above it, the
    task and the feedback, in sight as far as it goes) or, for "^wid", at its top."""
    top = wid.startswith("^")
    wid = wid.lstrip("^")
    for _ in range(80):
        app.step(force=True)
        x0, y0, x1, y1 = app.widgets.rects["panel.lesson"]
        r = app.widgets.rects.get(wid)
        # a band wider than a wheel step (about 80 px), or it would step to and fro
        if top and r is not None and y0 + 24 <= r[1] <= y0 + 124:
            return
        if not top and r is not None and y1 - 110 <= r[3] <= y1 - 4:
            return
        down = r is None or (r[1] > y0 + 124 if top else r[3] > y1 - 4)
        cx, cy = (x0 + x1) / 2, app.window.height - (y0 + y1) / 2
        app.window.dispatch_event("on_mouse_motion", cx, cy, 0, 0)
        app.window.dispatch_event("on_mouse_scroll", cx, cy, 0, -1 if down else 1)


def shot(app) -> Path:
    app.window.dispatch_event("on_mouse_motion", 2, 2, 0, 0)  # no tooltip in the picture
    for _ in range(4):
        app.step(force=True)
    app.ui.status = ""
    app.step(force=True)
    future = app.screenshot("window")
    app.step(force=True)
    return Path(future.result(timeout=60))


def solve(app, kind: str, ex) -> None:
    from app.analysis import exercises as judge  # noqa: PLC0415

    if kind == "match":
        app.session.scene = judge.apply_sets(ex.scene, [(s.key, s.value) for s in ex.solution])
    elif kind == "predict":
        app.widgets.inject["exercise.answer"] = ", ".join(f"{v:.4f}" for v in
                                                          judge.expected(ex))
    else:
        app.widgets.inject[f"exercise.option.{ex.right[0]}"] = True
    for _ in range(3):
        app.step(force=True)
    settle(app)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default=str(ROOT / "docs" / "screenshots"))
    parser.add_argument("--force", action="store_true", help="replace existing screenshots")
    parser.add_argument("--mode", choices=("normal", "presentation"),
                        help="one mode only (each runs in a process of its own: a process has "
                             "one headless GL window)")
    args = parser.parse_args(argv)
    if args.mode is None:
        import subprocess  # noqa: PLC0415

        for mode in ("normal", "presentation"):
            subprocess.run([sys.executable, __file__, "--mode", mode, "-o", args.output,
                            *(["--force"] if args.force else [])], check=True)
        return 0

    from app.ui.app import ViewerApp  # noqa: PLC0415
    from app.ui.exercise import Progress  # noqa: PLC0415
    from app.ui.state import EDIT_PANELS  # noqa: PLC0415

    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)
    modes = {"normal": (False, (1280, 720)), "presentation": (True, (1920, 1080))}
    for presentation, size in (modes[args.mode],):
        with tempfile.TemporaryDirectory() as tmp:
            app = ViewerApp(None, headless=True, size=size, presentation=presentation,
                            shot_dir=Path(tmp), fixed=False)
            try:
                for lang in ("eu", "en"):
                    app.ui.lang = lang
                    for kind, stem, n, before_at, after_at in CASES:
                        app.views.exercise.progress = Progress(None)
                        app.views.exercise.verdicts.clear()
                        app.views.exercise.pending.clear()
                        app.views.exercise.answers.clear()
                        app.session.forget()
                        app.do("goto", next(i for i, p in enumerate(app.session.deck.paths)
                                      if p.stem == stem))
                        app.ui.open_panels = {p for p in app.ui.open_panels
                                              if p in EDIT_PANELS} | {"lesson"}
                        app.ui.show_target = kind == "match"
                        app.views.exercise.folded_in.update({False: False, True: False})
                        app.views.exercise.select(app.session.lesson, n)
                        ex = app.session.lesson.exercises[n - 1]
                        settle(app)
                        for when, at in (("aurretik", before_at), ("ondoren", after_at)):
                            if when == "ondoren":
                                solve(app, kind, ex)
                            scroll_to(app, at)
                            suffix = ("-presentation" if presentation else "") + (
                                "" if lang == "eu" else f"-{lang}")
                            dest = out / f"ariketa-{kind}-{stem[:2]}-{when}{suffix}.png"
                            if dest.exists() and not args.force:
                                print(f"{dest}: exists, left alone (--force replaces it)")
                                continue
                            path = shot(app)
                            os.replace(path, dest)
                            print(f"{dest}: {app.widgets.values.get('exercise.state')}")
            finally:
                app.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
