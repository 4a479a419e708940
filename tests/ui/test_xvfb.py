"""The viewer in a real X window (Xvfb): it opens, draws frames, and a screenshot of the
window is not blank and shows the panels and the views.

The viewer runs in a process of its own: pyglet chooses headless or X once per process, and
the other UI tests run headless."""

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
from app.core.scene_io import scene_from_toml

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = textwrap.dedent(r"""
    import json, sys
    from app.ui.app import ViewerApp

    app = ViewerApp(None, headless=False, size=(1280, 720), fixed=False, shot_dir=sys.argv[1])
    app.ui.open_panels |= {"shading", "lights", "material", "lesson", "formula"}
    frames = 0
    for _ in range(5):
        app.step()
        frames += 1
    current = app.wait_cpu(30)
    future = app.screenshot("window")
    app.step()
    path = str(future.result(timeout=30))
    out = {"path": path, "frames": frames, "cpu_current": current,
           "window": type(app.window).__name__, "rects": app.widgets.rects,
           "scene": app.scene.__repr__()[:80]}
    app.close()
    print(json.dumps(out))
""")


@pytest.fixture(scope="module")
def xvfb_display():
    """A fresh Xvfb on a display number it picks itself (-displayfd): no clash with a
    server already running."""
    exe = shutil.which("Xvfb")
    if exe is None:
        pytest.skip("Xvfb is not installed (apt-get install xvfb); .ci/run installs it")
    read_fd, write_fd = os.pipe()
    proc = subprocess.Popen([exe, "-displayfd", str(write_fd), "-screen", "0", "1280x720x24",
                             "-nolisten", "tcp"], pass_fds=(write_fd,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    with os.fdopen(read_fd) as f:
        number = f.readline().strip()
    if not number:
        proc.kill()
        pytest.fail("Xvfb started but did not say which display it took")
    yield f":{number}"
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()


def test_the_viewer_opens_a_real_window_draws_and_its_screenshot_shows_the_panels(
        xvfb_display, tmp_path):
    env = dict(os.environ, DISPLAY=xvfb_display)
    env.pop("PYOPENGL_PLATFORM", None)  # GLX under X: PyOpenGL must not be told EGL
    done = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path)], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=180, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    out = json.loads(done.stdout.strip().splitlines()[-1])
    if os.environ.get("ARGITASUNA_KEEP_XVFB_SHOT"):
        shutil.copy(out["path"], os.environ["ARGITASUNA_KEEP_XVFB_SHOT"])
    assert out["window"] == "XlibWindow" and out["frames"] >= 5 and out["cpu_current"]

    rgba, text = read_png(out["path"])
    assert rgba.shape == (720, 1280, 4)
    lum = rgba[..., :3].astype(float).mean(axis=2)
    assert lum.std() > 10, "the window screenshot is blank"
    scene_from_toml(text["argitasuna-scene"])  # the embedded scene reads back

    def region(wid):
        x0, y0, x1, y1 = (int(round(v)) for v in out["rects"][wid])
        return lum[y0:y1, x0:x1]

    # the panels: the shading panel's radio buttons carry bright text
    assert (region("shading.model.gouraud") > 150).sum() > 10
    # the views: the gpu view shows a lit object, not the empty background
    gpu = region("view.gpu")
    assert gpu.std() > 8 and gpu.max() > 100
    cpu = region("view.cpu")
    assert np.abs(gpu.mean() - cpu.mean()) < 3

