"""A light grabbed in a real X window (Xvfb), through the X server's pointer (xdotool): in
lesson 11 the spot's aim point is dragged across the floor; the cone moves, the cpu view
follows, Ctrl+Z puts it back. The viewer runs in a process of its own (pyglet chooses X or
headless once per process)."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = textwrap.dedent(r"""
    import json, subprocess, sys
    import numpy as np
    from app.cli import resolve_lesson
    from app.core.frame import read_png
    from app.ui.app import ViewerApp, wait_cpu
    from app.ui.overlays import light_glyphs
    from tests.ui import window_steps as steps

    app = ViewerApp(str(resolve_lesson("11")), headless=False, size=(1280, 720), fixed=False,
                    shot_dir=sys.argv[1])
    wid = str(app.window._window)
    xdo = ["xdotool"]
    log = {}

    def pump(n=3):
        steps.pump(app, n)

    def aim():  # the spot's aim point in the gpu view, in window pixels (y down)
        rw, rh = app.render_size
        g = light_glyphs(app.shown_scene, (rw, rh))[0]
        x0, y0, x1, y1 = app.widgets.rects["view.gpu"]
        return x0 + g.aim[0] * (x1 - x0) / rw, y0 + g.aim[1] * (y1 - y0) / rh

    def lit_centre():  # where the floor's lit disc is in the gpu view (a window shot)
        # the pointer off the views first, and no inspected pixel: its ring stays where
        # the pointer last was over a view
        subprocess.run(xdo + ["mousemove", "--window", wid, "600", "700"], check=True)
        pump(2)
        app.ui.hover = app.ui.pinned = None
        pump(2)
        future = app.screenshot("window")
        pump(3)
        rgba = read_png(future.result(timeout=30))[0]
        x0, y0, x1, y1 = (int(round(v)) for v in app.widgets.rects["view.gpu"])
        lum = rgba[y0:y1, x0:x1, :3].astype(float).mean(axis=2)
        ys, xs = np.nonzero(lum > 120)
        return [float(xs.mean()), float(ys.mean())], int(len(xs))

    pump(5)
    log["cpu_current"] = wait_cpu(app, 60)
    pump(2)
    before = app.session.scene
    log["lit_before"] = lit_centre()
    x, y = aim()
    subprocess.run(xdo + ["mousemove", "--window", wid, str(int(x)), str(int(y))], check=True)
    pump(4)
    subprocess.run(xdo + ["mousedown", "1"], check=True)
    pump(3)
    dx, dy = 70, 25
    for k in range(1, 8):
        subprocess.run(xdo + ["mousemove", "--window", wid, str(int(x + dx * k / 7)),
                              str(int(y + dy * k / 7))], check=True)
        pump(2)
    subprocess.run(xdo + ["mouseup", "1"], check=True)
    pump(4)
    after = app.session.scene
    log["moved"] = after.lights[0].spot_direction != before.lights[0].spot_direction
    log["camera_kept"] = after.camera == before.camera
    nx, ny = aim()
    log["aim_error"] = [nx - (int(x) + dx), ny - (int(y) + dy)]
    log["cpu_follows"] = wait_cpu(app, 60) and (app.views.cpu.shown.scene == app.shown_scene)
    pump(2)
    log["lit_after"] = lit_centre()
    subprocess.run(xdo + ["windowfocus", wid], check=True)
    subprocess.run(xdo + ["key", "ctrl+z"], check=True)
    steps.wait(app, lambda: app.session.scene == before, 10)
    log["undone"] = app.session.scene == before
    log["cpu_back"] = wait_cpu(app, 60)
    log["lit_undone"] = lit_centre()
    log["window"] = type(app.window).__name__
    app.close()
    print(json.dumps(log))
""")


def test_dragging_the_spots_glyph_moves_the_cone_the_cpu_follows_and_ctrl_z_restores(
        xvfb_display, tmp_path):
    if shutil.which("xdotool") is None:
        pytest.skip("xdotool is not installed; setup.sh --test installs it")
    env = dict(os.environ, DISPLAY=xvfb_display)
    env.pop("PYOPENGL_PLATFORM", None)  # GLX under X
    done = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path)], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    log = json.loads(done.stdout.strip().splitlines()[-1])
    assert log["window"] == "XlibWindow" and log["cpu_current"]
    assert log["moved"] and log["camera_kept"], log
    # the axis now meets the floor under the pointer
    assert max(abs(e) for e in log["aim_error"]) <= 2.0, log
    assert log["cpu_follows"], log
    # the lit disc went the way the pointer did, and came back with Ctrl+Z
    (bx, by), n0 = log["lit_before"]
    (ax, ay), n1 = log["lit_after"]
    (ux, uy), n2 = log["lit_undone"]
    assert n0 > 500 and n1 > 500
    assert ax - bx > 20 and ay - by > 5, log
    assert log["undone"] and log["cpu_back"], log
    assert abs(ux - bx) < 0.5 and abs(uy - by) < 0.5 and abs(n2 - n0) <= 2, log
