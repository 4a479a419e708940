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
    from app.ui.app import ViewerApp, wait_cpu

    app = ViewerApp(None, headless=False, size=(1280, 720), fixed=False, shot_dir=sys.argv[1])
    app.ui.open_panels |= {"shading", "lights", "material", "lesson", "formula"}
    frames = 0
    for _ in range(5):
        app.step()
        frames += 1
    current = wait_cpu(app, 30)
    future = app.screenshot("window")
    app.step()
    path = str(future.result(timeout=30))
    out = {"path": path, "frames": frames, "cpu_current": current,
           "window": type(app.window).__name__, "rects": app.widgets.rects,
           "scene": app.session.scene.__repr__()[:80]}
    app.close()
    print(json.dumps(out))
""")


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



# A lecturer's session in a real X window: resizes from outside (xdotool, as a window manager
# or a hand does; pyglet's own set_size where xdotool is missing), F11, the clicker's
# PageDown through every lesson and back. Keys go through the X server (xdotool's XTEST) or,
# without xdotool, through pyglet's event dispatch.
CLASSROOM = textwrap.dedent(r"""
    import json, shutil, subprocess, sys
    from dataclasses import replace
    from pathlib import Path
    from app.ui.app import ViewerApp, wait_cpu
    from tests.ui import window_steps as steps

    app = ViewerApp(None, headless=False, size=(1280, 720), fixed=False, shot_dir=sys.argv[1])
    xdotool = shutil.which("xdotool")
    def wid():  # pyglet makes a new X window for fullscreen and back
        return str(app.window._window)
    key_mod = app._pyglet.window.key
    log = {"resizes": [], "during_cpu": 0, "after_lesson_change": 0, "xdotool": bool(xdotool)}

    def pump(frames=3):
        steps.pump(app, frames)

    def wait(cond, timeout=20.0):
        return steps.wait(app, cond, timeout)

    def resize(w, h):
        if xdotool:
            subprocess.run([xdotool, "windowsize", wid(), str(w), str(h)], check=True)
        else:
            app.window.set_size(w, h)
        ok = wait(lambda: tuple(app.window.get_size()) == (w, h))
        pump(2)
        log["resizes"].append([w, h, ok, list(app.render_size)])

    def press(name):
        if xdotool:
            # through the X server's keyboard (XTEST) into the focused window
            subprocess.run([xdotool, "windowfocus", wid()], check=True)
            subprocess.run([xdotool, "key", name], check=True)
        else:  # "ctrl+shift+z" as pyglet's symbol and modifiers
            *mods, last = name.split("+")
            bits = {"ctrl": key_mod.MOD_CTRL, "shift": key_mod.MOD_SHIFT}
            modifiers = sum(bits[m] for m in mods)
            symbol = getattr(key_mod, {"Next": "PAGEDOWN", "Prior": "PAGEUP"}.get(
                last, last.upper()))
            app.window.dispatch_event("on_key_press", symbol, modifiers)
            app.window.dispatch_event("on_key_release", symbol, modifiers)

    def point_at(widget):  # the pointer on a widget's centre, through the X server
        x0, y0, x1, y1 = app.widgets.rects[widget]
        subprocess.run([xdotool, "mousemove", "--window", wid(), str(int((x0 + x1) / 2)),
                        str(int((y0 + y1) / 2))], check=True)
        pump(3)

    pump(5)
    app.do("goto", 10)  # lesson 11, the spotlight: the report's case
    pump(3)
    sizes = [(640, 480), (800, 600), (1920, 1080), (1024, 768), (640, 480), (1280, 720),
             (1600, 900), (700, 520), (1366, 768), (1920, 1080), (800, 600), (1280, 720)]
    for k, (w, h) in enumerate(sizes):
        if k % 3 == 1:  # right after a lesson change
            index = app.session.deck.index
            press("Next")
            wait(lambda: app.session.deck.index != index, 10)
            log["after_lesson_change"] += 1
        elif k % 3 == 2:  # while the cpu reference renders a new scene
            cam = app.session.scene.camera
            app.session.scene = (replace(app.session.scene, camera=replace(
                cam, eye=(cam.eye[0] + 0.3, cam.eye[1], cam.eye[2]))))
            app.step(force=True)
            if not app.views.cpu.worker.idle:
                log["during_cpu"] += 1
        resize(w, h)
    wait_cpu(app, 30)

    press("F11")
    log["fullscreen_on"] = wait(lambda: app.window.fullscreen, 10) and wait(
        lambda: tuple(app.window.get_size()) == (1920, 1080), 10)
    pump(3)
    # presentation on the full screen: a variant of lesson 07 clicked in the lesson's
    # pictures, whose buttons must be in sight in the short lesson strip
    if xdotool:
        app.do("goto", app.session.deck.find(Path("lessons/07-ispilu-isla-phong.toml")))
        press("F5"); pump(5)
        before_variant = app.session.scene
        point_at("views.variant.3")  # presentation's own buttons, over the pictures
        subprocess.run([xdotool, "click", "1"], check=True)
        pump(4)
        log["variant_clicked"] = app.session.scene == app.session.lesson.variants[3].scene
        press("ctrl+z"); pump(3)
        log["variant_undone"] = app.session.scene == before_variant
        press("F5"); pump(3)
    press("F11")
    log["fullscreen_off"] = wait(lambda: not app.window.fullscreen, 10) and wait(
        lambda: tuple(app.window.get_size()) == (1280, 720), 10)
    log["size_after_fullscreen"] = list(app.window.get_size())
    pump(3)

    app.do("goto", 0)
    pump(2)
    seen = [app.session.deck.index]
    for name in ("Next", "Prior"):  # every lesson forward, then back
        for _ in range(len(app.session.deck) - 1):
            index = app.session.deck.index
            press(name)
            wait(lambda: app.session.deck.index != index, 10)
            pump(1)
            seen.append(app.session.deck.index)
    log["seen"] = seen
    log["errors"] = {str(k): v for k, v in app.session.deck.errors.items()}

    # an edit with the mouse, a lesson change and back, undo and redo, Ctrl+S
    from app.core.lesson import load_lesson
    from app.core.scene_io import canonical_scene
    app.do("goto", app.session.deck.find(Path("lessons/11-argi-fokua.toml")))
    pump(5)
    original = app.session.scene
    if xdotool:  # a click through the X server on the flat shading button
        point_at("shading.model.flat")
        subprocess.run([xdotool, "click", "1"], check=True)
        pump(4)
    else:
        s = app.session
        s.scene = replace(s.scene, shading=replace(s.scene.shading, model="flat"))
        pump(2)
    edited = app.session.scene
    log["edited"] = edited != original
    press("Next"); pump(3)
    press("Prior"); pump(3)
    log["edit_kept"] = app.session.scene == edited
    press("ctrl+z"); pump(3)
    log["undone"] = app.session.scene == original
    press("ctrl+shift+z"); pump(3)
    log["redone"] = app.session.scene == edited
    before = set(Path(sys.argv[1]).glob("*.toml"))
    press("ctrl+s"); pump(3)
    saved = sorted(set(Path(sys.argv[1]).glob("*.toml")) - before)
    log["saved_equal"] = bool(saved) and load_lesson(saved[0]).scene == canonical_scene(
        app.session.scene)
    # Esc while typing a value through the X server: the field is left, the viewer stays
    scene_before = app.session.scene
    if xdotool:
        point_at("light0.constant_attenuation")
        subprocess.run([xdotool, "click", "--repeat", "2", "--delay", "80", "1"], check=True)
        pump(4)
        log["typing"] = app.imgui.get_io().want_text_input
        subprocess.run([xdotool, "type", "2.5"], check=True)
        pump(3)
        press("Escape"); pump(4)
        log["esc_left_field"] = not app.imgui.get_io().want_text_input
    log["esc_alive"] = not app.closed and app.session.scene == scene_before
    app.closed = False
    # files dropped on the window through the X server, as a file manager drops them
    from tests.ui.xdnd import XdndSource
    source = XdndSource()
    x0, y0, x1, y1 = app.widgets.rects["view.gpu"]
    at = (int((x0 + x1) / 2), int((y0 + y1) / 2))
    n = len(app.session.scene.objects)
    obj = Path("tests/core/data/pyramid.obj").resolve()
    # one type offered, in XdndEnter itself (pyglet's own code died on it: x11_selections.py)
    log["drop_obj_finished"] = source.drop(int(wid()), [obj], *at, pump=lambda: pump(1))
    objects = app.session.scene.objects
    log["dropped_obj"] = len(objects) == n + 1 and objects[-1].mesh == str(obj)
    lesson = Path("lessons/03-gouraud-eskaneatzea.toml").resolve()
    # five types, in the XdndTypeList property, as a file manager offers them
    log["drop_lesson_finished"] = source.drop(int(wid()), [lesson], *at,
                                              pump=lambda: pump(1), types=5)
    log["dropped_lesson"] = app.session.lesson.path == lesson
    source.close()
    # what the viewer copies, pasted by another program (xclip) through the X server
    if shutil.which("xclip"):
        text = "I = 0.392 ÷ x"
        app.do("copy", text)
        paste = subprocess.Popen(["xclip", "-o", "-selection", "clipboard"],
                                 stdout=subprocess.PIPE)
        wait(lambda: paste.poll() is not None, 10)
        if paste.poll() is None:
            paste.kill()
        log["pasted"] = paste.communicate()[0].decode("utf-8", "replace") == text
    wait_cpu(app, 30)
    future = app.screenshot("window")
    app.step(force=True)
    log["shot"] = str(future.result(timeout=30))
    log["gl_errors"] = app.gl_errors
    log["lessons"] = len(app.session.deck)
    app.close()
    print(json.dumps(log))
""")


def test_a_classroom_session_resizes_fullscreen_and_every_lesson_keep_the_window_alive(
        xvfb_display, tmp_path):
    env = dict(os.environ, DISPLAY=xvfb_display)
    env.pop("PYOPENGL_PLATFORM", None)
    done = subprocess.run([sys.executable, "-c", CLASSROOM, str(tmp_path)], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "Traceback" not in done.stderr, done.stderr[-3000:]
    assert "GL_INVALID" not in done.stderr, done.stderr[-3000:]
    log = json.loads(done.stdout.strip().splitlines()[-1])
    assert log["gl_errors"] == []
    assert len(log["resizes"]) >= 10
    assert all(ok for _, _, ok, _ in log["resizes"]), log["resizes"]
    sizes = {(w, h) for w, h, _, _ in log["resizes"]}
    assert (640, 480) in sizes and (1920, 1080) in sizes
    assert log["after_lesson_change"] >= 3
    assert log["during_cpu"] >= 1, "no resize came while the cpu reference was rendering"
    assert log["fullscreen_on"] and log["fullscreen_off"], log["size_after_fullscreen"]
    n = log["lessons"]
    assert log["seen"] == list(range(n)) + list(range(n - 2, -1, -1))
    assert log["errors"] == {}
    steps = {k: log[k] for k in ("edited", "edit_kept", "undone", "redone", "saved_equal")}
    assert all(steps.values()), steps
    assert log["esc_alive"], "Esc in a text field closed the viewer"
    drops = {k: log[k] for k in ("drop_obj_finished", "dropped_obj", "drop_lesson_finished",
                                 "dropped_lesson")}
    assert all(drops.values()), drops
    assert log.get("pasted", True), "another program could not paste what the viewer copied"
    if log["xdotool"]:
        assert log["typing"] and log["esc_left_field"], log
        assert log["variant_clicked"] and log["variant_undone"], log
    rgba, _ = read_png(log["shot"])
    assert rgba.shape == (720, 1280, 4)
    assert rgba[..., :3].astype(float).mean(axis=2).std() > 10, "the screenshot is blank"


# Maximise needs a window manager: Xvfb has none, so this test starts openbox on a display
# of its own and asks it (wmctrl, EWMH) to maximise the window and restore it.
MAXIMISE = textwrap.dedent(r"""
    import json, subprocess, sys
    from app.ui.app import ViewerApp, wait_cpu
    from tests.ui.window_steps import wait as wait_for

    app = ViewerApp(None, headless=False, size=(1280, 720), fixed=False, shot_dir=sys.argv[1])
    def wait(cond, timeout=20.0):
        return wait_for(app, cond, timeout)
    wait(lambda: False, 0.5)
    wid = hex(app.window._window)
    log = {"before": list(app.window.get_size()), "render_before": list(app.render_size)}
    def wm(action):
        subprocess.run(["wmctrl", "-i", "-r", wid, "-b",
                        f"{action},maximized_vert,maximized_horz"], check=True)
    wm("add")
    log["maximised"] = wait(lambda: app.window.get_size()[0] >= 1900)
    wait(lambda: False, 0.5)
    log["max_size"] = list(app.window.get_size())
    log["render_max"] = list(app.render_size)
    future = app.screenshot("window")
    app.step(force=True)
    log["shot"] = str(future.result(timeout=30))
    wm("remove")
    log["restored"] = wait(lambda: tuple(app.window.get_size()) == (1280, 720))
    wait(lambda: False, 0.5)
    log["gl_errors"] = app.gl_errors
    log["alive"] = not app.closed
    app.close()
    print(json.dumps(log))
""")


def test_maximise_and_restore_under_a_window_manager(xvfb_display, tmp_path):
    if not (shutil.which("openbox") and shutil.which("wmctrl")):
        pytest.skip("openbox and wmctrl are not installed; setup.sh --test installs them")
    env = dict(os.environ, DISPLAY=xvfb_display)
    env.pop("PYOPENGL_PLATFORM", None)
    wm = subprocess.Popen(["openbox"], env=env, stdout=subprocess.DEVNULL,
                          stderr=subprocess.DEVNULL)
    try:
        done = subprocess.run([sys.executable, "-c", MAXIMISE, str(tmp_path)], cwd=ROOT,
                              env=env, capture_output=True, text=True, timeout=180,
                              check=False)
    finally:
        wm.terminate()
        wm.wait(timeout=10)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "Traceback" not in done.stderr, done.stderr[-3000:]
    log = json.loads(done.stdout.strip().splitlines()[-1])
    assert log["maximised"] and log["restored"] and log["alive"], log
    assert log["gl_errors"] == []
    assert log["render_max"][0] > log["render_before"][0]  # the views grew with the window
    rgba, _ = read_png(log["shot"])
    assert rgba.shape[1] >= 1900
    assert rgba[..., :3].astype(float).mean(axis=2).std() > 10, "the screenshot is blank"
