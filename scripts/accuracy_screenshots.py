"""Screenshots of the accuracy panel (issue 25), for the docs:
docs/screenshots/accuracy-<lesson>[-m<shininess>].png.

    python scripts/accuracy_screenshots.py              02, 07 (m = 20 and 128), 11
    python scripts/accuracy_screenshots.py --size 1280x720 --lang en 07:128
    python scripts/accuracy_screenshots.py --force      replace existing files

A case is LESSON or LESSON:M (the first object's shininess set to M, as a student would with
the material panel's slider). The viewer runs on a headless window with the lesson's edit
panels, the lesson panel and the accuracy panel open; the script waits until the panel's run
is done and the cpu view current, rests the mouse on the scene's own point (its tooltip in
the picture, for the cases --tooltip names) and saves the window with the Scene embedded,
like F12.
"""

from __future__ import annotations

import argparse
import os
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

from app.ui.app import wait_cpu

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
CASES = ("02", "07:20", "07:128", "11")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("cases", nargs="*", default=list(CASES), help="LESSON or LESSON:M")
    parser.add_argument("--size", default="1920x1080", help="window size WxH")
    parser.add_argument("--lang", default="eu", choices=("eu", "en"))
    parser.add_argument("-o", "--output", default=str(ROOT / "docs" / "screenshots"))
    parser.add_argument("--force", action="store_true", help="replace existing screenshots")
    parser.add_argument("--tooltip", nargs="*", default=["07:128"], metavar="CASE",
                        help="cases whose picture shows the own point's tooltip (07:128)")
    args = parser.parse_args(argv)
    w, h = (int(v) for v in args.size.lower().split("x"))

    from app.cli import resolve_lesson  # noqa: PLC0415
    from app.ui.app import ViewerApp  # noqa: PLC0415  (after pyglet's headless choice)

    out_dir = Path(args.output)
    out_dir.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        os.environ.setdefault("XDG_CONFIG_HOME", tmp)
        app = ViewerApp(None, headless=True, size=(w, h), shot_dir=Path(tmp), lang=args.lang)
        try:
            for case in args.cases:
                name, _, m = case.partition(":")
                path = resolve_lesson(name)
                app.do("goto", app.session.deck.add(path))
                s = app.session
                if m:
                    o = s.scene.objects[0]
                    s.scene = replace(s.scene, objects=(replace(o, material=replace(
                        o.material, shininess=float(m))), *s.scene.objects[1:]))
                app.ui.open_panels = (app.ui.open_panels - {"formula", "inspector", "glcode"}
                                      ) | {"lesson", "accuracy"}
                suffix = (f"-m{m}" if m else "") + ("" if (w, h) == (1920, 1080) else
                                                     f"-{w}x{h}") + (
                    "" if args.lang == "eu" else f"-{args.lang}")
                dest = out_dir / f"accuracy-{s.lesson.slug}{suffix}.png"
                if dest.exists() and not args.force:
                    print(f"{dest}: exists, left alone (--force replaces it)")
                    continue
                t0 = time.perf_counter()
                if not app.step_until(lambda: app.accuracy_status is not None
                                      and app.accuracy_status.state in ("done", "failed"), 600):
                    print(f"{case}: the accuracy run did not end", file=sys.stderr)
                    continue
                wait_cpu(app, 60)
                for _ in range(3):
                    app.step(force=True)
                own = app.widgets.values.get("accuracy.points", {}).get(
                    app.accuracy_status.own)
                if own is not None and case in args.tooltip:  # the own point's tooltip
                    app.window.dispatch_event("on_mouse_motion", own[0],
                                              app.window.height - own[1], 0, 0)
                    for _ in range(3):
                        app.step(force=True)
                app.ui.status = ""
                future = app.screenshot("window")
                app.step(force=True)
                shot = Path(future.result(timeout=60))
                os.replace(shot, dest)
                st = app.accuracy_status
                print(f"{dest}: {st.total} points in {time.perf_counter() - t0:.0f} s, "
                      f"first plot after {st.first_plot_s:.1f} s")
        finally:
            app.close()
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
