"""Screenshots of the views' overlays and big pictures, for the docs (issue 22):
docs/screenshots/<lesson>-<what>.png.

    python scripts/overlay_screenshots.py            every picture below
    python scripts/overlay_screenshots.py --force    replace existing files

  09-argi-motak-argiak-N.png        lesson 09's pictures N = 1 (directional: the arrow from
                                    the scene's edge), 2 (point: the bulb, its gizmo under
                                    the pointer), 5 (spot: the cone to where it meets the
                                    scene), the lights' glyphs over the gpu and cpu views
  11-argi-fokua-argiak.png          lesson 11's spot and its cone over the floor and sphere
  02-itzaldura-ereduak-triangeluak.png  lesson 02 under Gouraud with the wireframe (the
                                    triangles the rasterizer gets) and the normals
  11-argi-fokua-1920x1080-aurkezpena.png  presentation (F5) at 1920x1080, at screen
                                    resolution, the glyphs on
  11-argi-fokua-ab.png              the A/B split: a wider cone (left) against the lesson's
                                    own 28 degrees (right)
  09-argi-motak-handia.png          the big picture: the gpu view filling the window

The viewer runs on a headless window (EGL, no X); each picture waits until the cpu view is
current and is saved as F12 saves the window, with the overlays kept (ui.shot_overlays).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("-o", "--output", default=str(ROOT / "docs" / "screenshots"))
    parser.add_argument("--force", action="store_true", help="replace existing files")
    parser.add_argument("--lang", default="eu", choices=("eu", "en"))
    parser.add_argument("--presentation-only", action="store_true",
                        help=argparse.SUPPRESS)  # the second viewer, in a process of its own
    args = parser.parse_args(argv)
    out = Path(args.output)
    out.mkdir(parents=True, exist_ok=True)

    import pyglet  # noqa: PLC0415  (headless before pyglet.window loads)

    pyglet.options["headless"] = True
    from app.cli_common import resolve_lesson  # noqa: PLC0415
    from app.ui.app import ViewerApp, wait_cpu  # noqa: PLC0415  (after the headless choice)
    from app.ui.overlays import light_glyphs  # noqa: PLC0415

    def viewer(size, presentation=False):
        app = ViewerApp(None, headless=True, size=size, presentation=presentation,
                        shot_dir=Path(tmp), lang=args.lang)
        app.ui.shot_overlays = True
        return app

    def goto(app, lesson, variant=None):
        app.do("goto", app.session.deck.add(resolve_lesson(lesson)))
        if variant is not None:
            app.do("variant", variant)
        for _ in range(3):
            app.step(force=True)

    def hover(app, view, xy):
        """The pointer over a view at render pixel `xy` (the gizmo shows there)."""
        x0, y0, x1, y1 = app.widgets.rects[f"view.{view}"]
        rw, rh = app.render_size
        x, y = x0 + xy[0] * (x1 - x0) / rw, y0 + xy[1] * (y1 - y0) / rh
        app.window.dispatch_event("on_mouse_motion", x, app.window.height - y, 0, 0)
        for _ in range(3):
            app.step(force=True)

    def save(app, name):
        dest = out / name
        if dest.exists() and not args.force:
            print(f"{dest}: exists (--force replaces it)")
            return
        assert wait_cpu(app, 180), "the cpu view never became current"
        app.ui.status = ""  # the last picture's "saved to" line
        for _ in range(3):
            app.step(force=True)
        future = app.screenshot("window")
        for _ in range(3):
            app.step(force=True)
        Path(future.result(timeout=60)).replace(dest)
        print(dest)

    if args.presentation_only:  # one headless viewer per process (its EGL context)
        with tempfile.TemporaryDirectory() as tmp:
            app = viewer((1920, 1080), presentation=True)
            try:
                goto(app, "11")
                save(app, "11-argi-fokua-1920x1080-aurkezpena.png")
            finally:
                app.close()
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        app = viewer((1280, 720))
        try:
            for k in (0, 1, 4):  # directional, point, spot (Phong)
                goto(app, "09", k)
                if k == 1:  # the bulb's gizmo: the pointer on the light
                    g = light_glyphs(app.shown_scene, app.render_size)[0]
                    hover(app, "gpu", g.anchor)
                save(app, f"09-argi-motak-argiak-{k + 1}.png")
                # the pointer off the views again: no gizmo, no inspected pixel
                app.window.dispatch_event("on_mouse_motion", 5, 5, 0, 0)
                app.step(force=True)
                app.ui.hover = app.ui.pinned = None
            goto(app, "11")
            save(app, "11-argi-fokua-argiak.png")

            goto(app, "02", 1)  # Gouraud: the highlight jumps between the triangles
            for view in ("gpu", "cpu"):
                app.ui.overlays[view] = {"lights", "wire", "vertex_normals"}
            save(app, "02-itzaldura-ereduak-triangeluak.png")
            for view in ("gpu", "cpu"):
                app.ui.overlays[view] = {"lights"}

            goto(app, "11")
            s = app.session.scene
            app.session.scene = replace(s, lights=(replace(s.lights[0], spot_cutoff=40.0),))
            app.ui.ab_split = True
            app.step(force=True)
            save(app, "11-argi-fokua-ab.png")
            app.ui.ab_split = False
            app.do("reset")

            goto(app, "09", 1)
            app.do("big", "gpu")
            save(app, "09-argi-motak-handia.png")
            app.do("big")
        finally:
            app.close()
    rest = [a for a in (argv if argv is not None else sys.argv[1:])]
    return subprocess.call([sys.executable, __file__, *rest, "--presentation-only"])


if __name__ == "__main__":
    raise SystemExit(main())
