"""Issue 21 in a real X window (Xvfb, keys and the pointer through the X server with
xdotool): a lesson's third picture chosen with the key 3, Ctrl+Q or SIGTERM, and the next
`argitasuna 11` shows it (its F12 screenshot's scene renders as `render 11 --variant 2`);
W1's steps leave lesson 12 unchanged; the inspector's rings stay inside their views while
the window shrinks (W2); "Copy picture" gives another program the views as a PNG."""

from __future__ import annotations

import json
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import numpy as np
import pytest

from app.core.frame import read_png
from app.core.lesson import load_lesson
from app.core.scene_io import canonical_scene, read_scene_png

ROOT = Path(__file__).resolve().parents[2]
XDOTOOL = shutil.which("xdotool")
pytestmark = pytest.mark.skipif(XDOTOOL is None, reason="xdotool is not installed "
                                "(setup.sh --test installs it)")


def _env(display, tmp_path) -> dict:
    env = dict(os.environ, DISPLAY=display, XDG_CONFIG_HOME=str(tmp_path / "config"))
    for k in ("PYOPENGL_PLATFORM", "ARGITASUNA_HEADLESS", "ARGITASUNA_FRAMES"):
        env.pop(k, None)  # GLX under X: PyOpenGL must not be told EGL
    return env


def _xdo(env, *args, check=True) -> str:
    done = subprocess.run([XDOTOOL, *args], env=env, capture_output=True, text=True,
                          timeout=60, check=check)
    return done.stdout.strip()


def _window(env, proc, timeout=60.0) -> str:
    """The viewer's X window, once it is mapped (its caption starts with Argitasuna)."""
    end = time.monotonic() + timeout
    while time.monotonic() < end:
        assert proc.poll() is None, proc.communicate()[1][-3000:]
        got = _xdo(env, "search", "--onlyvisible", "--name", "^Argitasuna", check=False)
        if got:
            return got.splitlines()[-1]
        time.sleep(0.3)
    pytest.fail("the viewer's window did not appear")


def _keys(env, wid, *names, pause=0.6) -> None:
    for name in names:
        _xdo(env, "windowfocus", "--sync", wid, check=False)
        _xdo(env, "key", name)
        time.sleep(pause)


def _start(env, tmp_path, *args):
    return subprocess.Popen([sys.executable, "-m", "app", *args], cwd=tmp_path, env=env,
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)


def _rendered(env, tmp_path, *args) -> np.ndarray:
    out = tmp_path / f"r{len(list(tmp_path.glob('r*.png')))}.png"
    e = dict(env)
    e.pop("DISPLAY", None)
    done = subprocess.run([sys.executable, "-m", "app", "render", *args, "-o", str(out),
                           "--size", "96x54"], cwd=ROOT, env=e, capture_output=True,
                          text=True, timeout=120, check=False)
    assert done.returncode == 0, done.stderr[-2000:]
    return read_png(out)[0]


@pytest.mark.parametrize("ending", ["ctrl+q", "sigterm"])
def test_press_3_on_lesson_11_end_the_viewer_and_the_next_start_shows_it(xvfb_display,
                                                                         tmp_path, ending):
    env = _env(xvfb_display, tmp_path)
    proc = _start(env, tmp_path, "11")
    wid = _window(env, proc)
    time.sleep(2.0)  # drawing
    _keys(env, wid, "3")
    if ending == "ctrl+q":
        _keys(env, wid, "ctrl+q")
    else:
        proc.send_signal(signal.SIGTERM)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 0 and "Traceback" not in err, err[-3000:]
    assert (tmp_path / "config" / "argitasuna" / "session.json.gz").exists()

    proc = _start(env, tmp_path, "11")  # argitasuna 11, again
    wid = _window(env, proc)
    time.sleep(3.0)
    _keys(env, wid, "F12", pause=2.0)
    shots = sorted((tmp_path / "screenshots").glob("*.png"))
    _keys(env, wid, "ctrl+q")
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 0, err[-3000:]
    assert len(shots) == 1, (shots, err[-2000:])
    scene, _ = read_scene_png(shots[0])
    # the screenshot's scene is lesson 11's third picture: the same scene the command line
    # renders with --variant 2 (counting from 0), pixel for pixel
    lesson = load_lesson(ROOT / "lessons" / "11-argi-fokua.toml")
    assert canonical_scene(scene) == canonical_scene(lesson.variants[2].scene)
    assert canonical_scene(scene) != canonical_scene(lesson.scene)
    shot = _rendered(env, tmp_path, str(shots[0]))
    expected = _rendered(env, tmp_path, "11", "--variant", "2")
    assert np.array_equal(shot, expected)


IN_WINDOW = textwrap.dedent(r"""
    import json, shutil, subprocess, sys, time
    from pathlib import Path
    from app.ui.app import ViewerApp, wait_cpu
    from tests.ui import window_steps as steps

    app = ViewerApp(None, headless=False, size=(1600, 900), fixed=False, shot_dir=sys.argv[1])
    xdo = shutil.which("xdotool")
    wid = lambda: str(app.window._window)
    log = {}

    def pump(n=3):
        steps.pump(app, n)

    def x(*args):
        subprocess.run([xdo, *args], check=True)

    def key(name):
        x("windowfocus", "--sync", wid())
        x("key", name)
        pump(3)

    def at(widget, along=0.5):
        x0, y0, x1, y1 = app.widgets.rects[widget]
        return str(int(x0 + (x1 - x0) * along)), str(int((y0 + y1) / 2))

    pump(5)
    # W1: Ctrl+click lesson 11's spot exponent, type 77, PageDown before Enter, then Enter
    s = app.session
    app.do("goto", s.deck.find(Path("lessons/11-argi-fokua.toml")))
    app.ui.open_panels = {"lights", "lesson"}
    pump(4)
    before11 = s.scene.lights[0].spot_exponent
    x("mousemove", "--window", wid(), *at("light0.spot_exponent", 0.3))
    pump(2)
    x("keydown", "ctrl"); pump(1); x("click", "1"); pump(1); x("keyup", "ctrl")
    pump(3)
    log["w1_typing"] = app.imgui.get_io().want_text_input
    key("7")  # a key at a time, frames between, as a hand types (xdotool's "type 77"
    key("7")  # while the viewer drew no frame came as one 7: the script's artefact)
    pump(2)
    key("Next")
    app.ui.open_panels = {"lights", "lesson"}  # the same slider in sight in lesson 12
    pump(3)
    key("Return")
    log["w1_lesson"] = s.lesson.slug
    log["w1_12_unchanged"] = s.scene == s.lesson.scene
    key("Prior")
    log["w1_11"] = [before11, s.scene.lights[0].spot_exponent]

    # W2: a pixel hovered near the views' far corner in presentation, the window shrinks
    key("F5")
    pump(4)
    wait_cpu(app, 30)
    x0, y0, x1, y1 = app.widgets.rects["view.gpu"]
    x("mousemove", "--window", wid(), str(int(x1 - 3)), str(int(y1 - 3)))
    pump(4)
    log["w2_hovered"] = app.ui.inspected is not None
    x("click", "1")  # pinned there
    pump(3)
    x("mousemove", "--window", wid(), "5", "5")  # the pointer off the views
    pump(2)
    outside = []
    for w, h in ((1280, 720), (900, 600), (640, 480), (1100, 640)):
        x("windowsize", wid(), str(w), str(h))
        steps.wait(app, lambda: tuple(app.window.get_size()) == (w, h), 10)
        pump(4)
        p = app.ui.inspected
        rw, rh = app.render_size
        for name in [n for n in ("gpu", "cpu", "diff") if f"view.{n}" in app.widgets.rects]:
            vx0, vy0, vx1, vy1 = app.widgets.rects[f"view.{name}"]
            cx = vx0 + (p.x + 0.5) * (vx1 - vx0) / rw
            cy = vy0 + (p.y + 0.5) * (vy1 - vy0) / rh
            if not (vx0 <= cx <= vx1 and vy0 <= cy <= vy1):
                outside.append([w, h, name, cx, cy, [vx0, vy0, vx1, vy1]])
    log["w2_outside"] = outside
    log["w2_pinned"] = app.ui.pinned is not None

    # Copy picture: another program pastes the views as a PNG
    key("ctrl+shift+c")
    pump(2)
    log["copy_status"] = app.ui.status
    if shutil.which("xclip"):
        def paste(*args):
            p = subprocess.Popen(["xclip", "-o", "-selection", "clipboard", *args],
                                 stdout=subprocess.PIPE)
            # the app answers xclip from its own frame loop: under load (a full suite beside
            # benchmarks) 10 s once cut the PNG short; it returns as soon as xclip ends
            steps.wait(app, lambda: p.poll() is not None, 45)
            if p.poll() is None:
                p.kill()
            return p.communicate()[0]
        log["targets"] = paste("-t", "TARGETS").decode("utf-8", "replace").split()
        Path(sys.argv[1], "pasted.png").write_bytes(paste("-t", "image/png"))
        import numpy as np
        np.save(Path(sys.argv[1], "copied.npy"), app.copied_picture)
    log["gl_errors"] = app.gl_errors
    app.close()
    print(json.dumps(log))
""")


def test_w1_w2_and_copy_picture_in_a_real_window(xvfb_display, tmp_path):
    env = _env(xvfb_display, tmp_path)
    done = subprocess.run([sys.executable, "-c", IN_WINDOW, str(tmp_path)], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=300, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "Traceback" not in done.stderr, done.stderr[-3000:]
    log = json.loads(done.stdout.strip().splitlines()[-1])
    assert log["w1_typing"], log
    assert log["w1_lesson"].startswith("12-") and log["w1_12_unchanged"], log
    assert log["w1_11"][1] == 77.0 != log["w1_11"][0], log
    assert log["w2_hovered"] and log["w2_pinned"], log
    assert log["w2_outside"] == [], log["w2_outside"]
    assert log["gl_errors"] == []
    if shutil.which("xclip"):
        assert "image/png" in log["targets"], log
        pasted, _ = read_png(tmp_path / "pasted.png")
        copied = np.load(tmp_path / "copied.npy")
        assert pasted.shape == copied.shape and np.array_equal(pasted, copied)
        assert copied[..., :3].astype(float).std() > 5  # the views, not an empty frame
