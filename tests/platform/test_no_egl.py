"""A machine without EGL (what macOS and most Windows machines are), as .ci/run's second
pass makes one: scripts/no_egl.sh hides every libEGL the loader could take. Skipped where
libEGL loads.

- the gpu renderer takes GLX's standalone context, then a hidden window;
- the fixed renderer draws through a hidden GLX window, or is refused in one line;
- with no display either, both are one line and exit 2, and the cpu renderer draws;
- every lesson's pictures agree with the EGL pass's within 1/255
  (ARGITASUNA_EGL_PICTURES: the folder `python -m tests.platform.lesson_images` wrote);
- the viewer, in a real X window, pages through every lesson with the fixed view on,
  without a traceback."""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest

from app.core.frame import read_png

from .helpers import ROOT, environment, needs_no_egl, one_line, run, verbose_line, xvfb

pytestmark = needs_no_egl


def test_the_gpu_renderer_takes_glx_then_a_hidden_window(tmp_path):
    with xvfb() as display:
        done = run(["render", "02", "-o", str(tmp_path / "glx.png"), "--renderer", "gpu",
                    "--verbose"], display)
        glx = verbose_line(done, "gpu")
        # glcontext's own GLX, pointed at a libGL that is not there: refused, pyglet's works
        done = run(["render", "02", "-o", str(tmp_path / "window.png"), "--renderer", "gpu",
                    "--verbose"], display, GLCONTEXT_LINUX_LIBGL="/nonexistent/libGL.so.1")
        window = verbose_line(done, "gpu")
    assert glx.startswith("GLX: 4.") and glx.endswith("; EGL refused: libEGL.so.1 not loaded")
    assert window.startswith("hidden window (GLX): 4."), window
    egl_at, glx_at = window.find("; EGL refused: "), window.find("; GLX refused: ")
    assert 0 < egl_at < glx_at, window
    a, b = (read_png(tmp_path / name)[0].astype(int) for name in ("glx.png", "window.png"))
    assert np.abs(a - b).max() <= 1 and a[..., :3].std() > 10


def test_the_fixed_renderer_draws_through_a_hidden_glx_window_or_says_why(tmp_path):
    with xvfb() as display:
        done = run(["render", "02", "-o", str(tmp_path / "fixed.png"), "--renderer", "fixed",
                    "--verbose"], display)
    if done.returncode == 2:  # a driver without a compatibility profile: one line, no more
        line = one_line(done)
        assert "the fixed renderer needs" in line and "(--renderer cpu)" in line
        return
    used = verbose_line(done, "fixed")
    assert used.startswith("hidden window (GLX): ") and "Compatibility Profile" in used
    assert used.endswith("; EGL refused: libEGL.so.1 not loaded, in this process"), used
    assert read_png(tmp_path / "fixed.png")[0][..., :3].std() > 10


def test_with_no_display_either_the_gl_renderers_are_one_line_and_cpu_draws(tmp_path):
    done = run(["render", "02", "-o", str(tmp_path / "cpu.png"), "--renderer", "cpu"], None)
    assert done.returncode == 0 and (tmp_path / "cpu.png").exists(), done.stderr
    for renderer in ("gpu", "fixed"):
        line = one_line(run(["render", "02", "-o", str(tmp_path / f"{renderer}.png"),
                             "--renderer", renderer], None))
        assert line.startswith(f"argitasuna: the {renderer} renderer needs "), line
        assert "EGL: libEGL.so.1 not loaded" in line and "no X display" in line, line
        assert line.endswith("the cpu renderer needs none (--renderer cpu)"), line
        assert not (tmp_path / f"{renderer}.png").exists()


@pytest.mark.slow
def test_every_lessons_pictures_agree_with_the_egl_pass(tmp_path):
    """cpu, gpu (GLX) and fixed (a hidden GLX window) draw every lesson's reference picture
    as the EGL pass drew it, within 1/255."""
    folder = os.environ.get("ARGITASUNA_EGL_PICTURES")
    if not folder:
        pytest.skip("ARGITASUNA_EGL_PICTURES is not set: .ci/run renders them with EGL first")
    egl = Path(folder)
    with xvfb() as display:
        done = subprocess.run([sys.executable, "-m", "tests.platform.lesson_images",
                               str(tmp_path)], cwd=ROOT, env=environment(display),
                              capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0 and "Traceback" not in done.stderr, done.stderr[-3000:]
    used = json.loads((tmp_path / "contexts.json").read_text())
    before = json.loads((egl / "contexts.json").read_text())
    assert before["gpu"].startswith("EGL: ") and before["fixed"].startswith("EGL: "), before
    assert used["gpu"].startswith("GLX: ") and used["fixed"].startswith("hidden window (GLX)")
    pictures = sorted(egl.glob("*.png"))
    assert len(pictures) >= 3 * 18, len(pictures)
    worst = {}
    for path in pictures:
        a = read_png(path)[0].astype(int)
        b = read_png(tmp_path / path.name)[0].astype(int)
        assert a.shape == b.shape, path.name
        worst[path.name] = int(np.abs(a - b).max())
    assert max(worst.values()) <= 1, {k: v for k, v in worst.items() if v > 1}


# The viewer in a real X window with the fixed view on: every lesson, forward; each one's
# fixed view drawn (where fixed function applies to it) or its one sentence; the About box.
VIEWER = textwrap.dedent(r"""
    import json, sys
    from app.ui.app import ViewerApp, wait_cpu, wait_fixed
    from tests.ui import window_steps as steps

    app = ViewerApp(None, headless=False, size=(1280, 720), shot_dir=sys.argv[1])
    app.ui.views.update(gpu=True, cpu=True, diff=True, fixed=True)
    deck = app.session.deck
    log = {"window": type(app.window).__name__, "lessons": [], "shot": None}
    for index in range(len(deck)):
        if index:
            app.do("next")
        steps.pump(app, 2)
        applies = app.views.fixed_applies(app.session.scene)
        drawn = wait_fixed(app, 60) if applies else None
        log["lessons"].append({"index": deck.index, "fixed_applies": applies,
                               "fixed_drawn": drawn, "cpu": wait_cpu(app, 60),
                               "unavailable": app.views.fixed_unavailable})
        if deck.index == 1:  # lesson 02, the one the issue names: a screenshot
            app.ui.show_help = True
            steps.pump(app, 3)
            log["about"] = app.widgets.values.get("help.about")
            app.ui.show_help = False
            steps.pump(app, 3)
            future = app.screenshot("window")
            app.step(force=True)
            log["shot"] = str(future.result(timeout=30))
    log["errors"] = {str(k): v for k, v in deck.errors.items()}
    log["gl_errors"] = app.gl_errors
    app.close()
    print(json.dumps(log))
""")


@pytest.mark.slow
def test_the_viewer_pages_through_every_lesson_without_a_traceback(tmp_path):
    with xvfb() as display:
        done = run(["-c", VIEWER, str(tmp_path)], display, timeout=900)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "Traceback" not in done.stderr, done.stderr[-3000:]
    log = json.loads(done.stdout.strip().splitlines()[-1])
    assert log["window"] == "XlibWindow"
    assert [entry["index"] for entry in log["lessons"]] == list(range(len(log["lessons"])))
    assert len(log["lessons"]) >= 18 and log["errors"] == {} and log["gl_errors"] == []
    for entry in log["lessons"]:
        assert entry["cpu"], entry
        # drawn by a hidden GLX window in the worker, or refused in one sentence
        assert entry["fixed_drawn"] is not False or entry["unavailable"], entry
    about = dict(log["about"])
    assert about["GPU (GLSL)"].startswith("pyglet window (GLX): 4."), about
    fixed = about["Funtzio finkoa (Mesa)"]
    assert fixed.startswith("hidden window (GLX)") and fixed.endswith("in a worker process") \
        or fixed.startswith("the fixed renderer needs"), fixed
    keep = os.environ.get("ARGITASUNA_KEEP_NO_EGL_SHOT")
    if keep:  # docs/screenshots/no-egl-02.png is made so
        shutil.copyfile(log["shot"], keep)
    rgba = read_png(log["shot"])[0]
    assert rgba.shape == (720, 1280, 4) and rgba[..., :3].std() > 10
