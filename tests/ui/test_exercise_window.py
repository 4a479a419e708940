"""The exercise box in a real X window (Xvfb), driven through the X server with xdotool as a
student's hand would: one exercise of each kind solved (a choose clicked, a predict's number
typed and Return pressed, a match's slider dragged to the target), each saying so; and the
target's hover readout is what `argitasuna inspect` says of the target scene's pixel.

The viewer runs in a process of its own (pyglet picks X or headless once per process)."""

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
    import json, subprocess, sys, time
    from pathlib import Path
    from app.ui.app import ViewerApp, wait_cpu
    from app.ui.exercise import Progress
    from tests.ui import window_steps as steps

    app = ViewerApp(None, headless=False, size=(1280, 720), fixed=False, shot_dir=sys.argv[1])
    app.views.exercise.progress = Progress(Path(sys.argv[1]) / "exercises.toml")
    X = "xdotool"
    log = {}

    def wid():
        return str(app.window._window)

    def pump(n=3):
        steps.pump(app, n)

    def wait(cond, timeout=30.0):
        return steps.wait(app, cond, timeout)

    def settle():
        wait_cpu(app, 30)
        wait(lambda: app.views.exercise.idle, 60)
        pump(4)

    def move(x, y):
        subprocess.run([X, "mousemove", "--window", wid(), str(int(x)), str(int(y))],
                       check=True)
        pump(2)

    def reach(w, panel="panel.lesson"):
        # the panel scrolled with the wheel, through the X server, until w is in it
        for _ in range(80):
            pump(1)
            x0, y0, x1, y1 = app.widgets.rects[panel]
            r = app.widgets.rects.get(w)
            if r is not None and y0 + 24 <= r[1] and r[3] <= y1 - 4:
                pump(2)
                if app.widgets.rects.get(w) == r:
                    return r
                continue
            move((x0 + x1) / 2, (y0 + y1) / 2)
            down = r is None or r[3] > y1 - 4
            subprocess.run([X, "click", "5" if down else "4"], check=True)
        raise SystemExit(f"{w} never came into sight")

    def click(w):
        x0, y0, x1, y1 = reach(w)
        move((x0 + x1) / 2, (y0 + y1) / 2)
        subprocess.run([X, "click", "1"], check=True)
        pump(4)

    def goto(stem, n=1):
        app.do("goto", next(i for i, p in enumerate(app.session.deck.paths) if p.stem == stem))
        app.views.exercise.select(app.session.lesson, n)
        app.ui.open_panels.add("lesson")
        pump(3)
        settle()

    def state():
        return app.widgets.values.get("exercise.state")

    pump(5)
    # a choose: which shading model (02), the right option clicked
    goto("02-itzaldura-ereduak")
    click("exercise.option.3")
    log["choose_wrong"] = state()
    click("exercise.option.2")
    log["choose_right"] = state()
    lesson = app.session.lesson
    log["choose_feedback"] = app.views.exercise.verdict(lesson, lesson.exercises[0]
                                                       ).lines("eu")[0]

    # a predict: the ambient light's colour (05), typed into the field, Return
    goto("05-ingurune-argia")
    click("exercise.answer")
    log["typing"] = app.imgui.get_io().want_text_input
    subprocess.run([X, "type", "--delay", "40", "0.18, 0.48, 0.21"], check=True)
    pump(3)
    subprocess.run([X, "key", "Return"], check=True)
    wait(lambda: state() in ("solved", "above"), 30)
    pump(3)
    log["predict"] = state()
    log["predict_typed"] = app.widgets.values.get("exercise.answer")
    log["computation_rows"] = len(app.widgets.values.get("exercise.computation") or [])

    # a match: find m (07), the shininess slider dragged towards the target
    goto("07-ispilu-isla-phong")
    log["match_start"] = state()
    for attempt in range(4):
        x0, y0, x1, y1 = reach("material.shininess", "window.edit")
        m = app.session.scene.objects[0].material.shininess
        want = 40.0 if attempt == 0 else 40.0 + (40.0 - m) * 0.9  # nudge towards it
        gx = x0 + (x1 - x0) * m / 128.0  # the grab: where the value is
        tx = x0 + (x1 - x0) * min(max(want, 0), 128) / 128.0
        y = (y0 + y1) / 2
        move(gx, y)
        subprocess.run([X, "mousedown", "1"], check=True)
        pump(2)
        for k in range(1, 7):
            move(gx + (tx - gx) * k / 6, y)
        subprocess.run([X, "mouseup", "1"], check=True)
        pump(3)
        if abs(app.session.scene.objects[0].material.shininess - 40.0) <= 3:
            break
    log["shininess"] = app.session.scene.objects[0].material.shininess
    settle()
    log["match"] = state()

    # the target's hover readout: over the target of 11, from the target scene's record
    goto("11-argi-fokua")
    click("exercise.target")
    settle()
    x0, y0, x1, y1 = reach("exercise.picture.target")
    move(x0 + (x1 - x0) * 0.502, y0 + (y1 - y0) * 0.588)  # the floor, in the target's cone
    wait(lambda: "rows" in app.widgets.values.get("exercise.hover.target", {}), 30)
    shown = app.widgets.values.get("exercise.hover.target", {})
    log["hover"] = {"pixel": list(shown.get("pixel", ())), "rgba8": list(shown.get("rgba8") or ()),
                    "rows": [list(r) for r in shown.get("rows", [])]}
    ex = app.session.lesson.exercises[0]
    from app.core.scene_io import scene_to_toml
    target = Path(sys.argv[1]) / "target.toml"
    target.write_text('[lesson]\ntitle = "target"\n' + scene_to_toml(ex.target), encoding="utf-8")
    log["target_file"] = str(target)
    log["size"] = list(ex.size)
    log["progress"] = (Path(sys.argv[1]) / "exercises.toml").read_text(encoding="utf-8")
    future = app.screenshot("window")
    pump(1)
    log["shot"] = str(future.result(timeout=30))
    log["gl_errors"] = app.gl_errors
    app.close()
    print(json.dumps(log))
""")


def test_each_kind_is_solved_through_a_real_window_and_the_target_reads_as_inspect(
        xvfb_display, tmp_path):  # xvfb_display: tests/ui/conftest.py, an Xvfb of our own
    if shutil.which("xdotool") is None:
        pytest.skip("xdotool is not installed (setup.sh --test installs it)")
    env = dict(os.environ, DISPLAY=xvfb_display)
    env.pop("PYOPENGL_PLATFORM", None)  # GLX under X
    done = subprocess.run([sys.executable, "-c", SCRIPT, str(tmp_path)], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stderr[-3000:]
    assert "Traceback" not in done.stderr, done.stderr[-3000:]
    log = json.loads(done.stdout.strip().splitlines()[-1])
    if os.environ.get("ARGITASUNA_KEEP_XVFB_SHOT"):
        shutil.copy(log["shot"], os.environ["ARGITASUNA_KEEP_XVFB_SHOT"])
    assert not log["gl_errors"]
    assert (log["choose_wrong"], log["choose_right"]) == ("above", "solved")
    assert log["choose_feedback"].startswith("Ondo!")
    assert log["typing"] and log["predict_typed"] == "0.18, 0.48, 0.21"
    assert log["predict"] == "solved" and log["computation_rows"] > 5
    assert log["match_start"] == "above" and abs(log["shininess"] - 40) <= 4
    assert log["match"] == "solved", log["shininess"]
    assert 'solved = true' in log["progress"]
    # the hover readout against `argitasuna inspect` on the target scene, same pixel
    x, y = log["hover"]["pixel"]
    w, h = log["size"]
    got = subprocess.run([sys.executable, "-m", "app", "inspect", log["target_file"],
                          "--pixel", f"{x},{y}", "--size", f"{w}x{h}", "--json"], cwd=ROOT,
                         capture_output=True, text=True, timeout=120, check=True)
    inspected = json.loads(got.stdout)
    assert log["hover"]["rgba8"] == inspected["rgba8"]
    rows = {name.strip(): value for name, value in log["hover"]["rows"]}
    light = inspected["fragments"][-1]["lighting"]["lights"][0]
    for key, name in (("c_spot", "c_spot0"), ("spot_cos", "-l·s_dir0"), ("n_dot_l", "n·l0")):
        assert rows[name] == f"{light[key]:.4g}", (name, rows[name], light[key])
    assert inspected["fragments"][-1]["object"] == "lurzorua" and light["c_spot"] > 0.3
