"""The viewer where the fixed function has no context: the fixed view shows the one
sentence in its place (never a traceback), the other views go on, and the help window's
About lines say which context each view has. The refusal is real: ARGITASUNA_CONTEXTS
leaves both of the fixed renderer's ways out (EGL, a hidden window), in the viewer and in
its worker process; the viewer's own window is pyglet's X11 one under Xvfb."""

from __future__ import annotations

import json
import textwrap

import pytest

from .helpers import run, xvfb

VIEWER = textwrap.dedent(r"""
    import json, sys
    from app.ui.app import ViewerApp, wait_cpu
    from tests.ui import window_steps as steps

    app = ViewerApp(None, headless=False, size=(1280, 720), shot_dir=sys.argv[1])
    app.ui.views.update(gpu=True, cpu=True, diff=True, fixed=True)
    app.do("goto", 1)  # lesson 02
    steps.wait(app, lambda: app.views.fixed_unavailable is not None, 60)
    log = {"unavailable": app.views.fixed_unavailable, "cpu": wait_cpu(app, 60),
           "visible": app.visible_views()}
    steps.pump(app, 3)
    log["shown"] = app.widgets.values.get("view.fixed.unavailable")
    log["why"] = app.widgets.values.get("view.fixed.unavailable_why")
    log["rect"] = app.widgets.rects.get("view.fixed")
    app.ui.show_help = True
    steps.pump(app, 3)
    log["about"] = app.widgets.values.get("help.about")
    future = app.screenshot("window")
    app.step(force=True)
    log["shot"] = str(future.result(timeout=30))
    log["gl_errors"] = app.gl_errors
    app.close()
    print(json.dumps(log))
""")


@pytest.mark.slow
def test_the_fixed_view_without_a_context_shows_its_sentence_in_its_place(tmp_path):
    with xvfb() as display:
        done = run(["-c", VIEWER, str(tmp_path)], display, timeout=300,
                   ARGITASUNA_CONTEXTS="standalone")
    assert done.returncode == 0, done.stderr[-3000:]
    assert "Traceback" not in done.stderr, done.stderr[-3000:]
    log = json.loads(done.stdout.strip().splitlines()[-1])
    sentence = log["unavailable"]
    assert sentence == ("the fixed renderer needs an OpenGL compatibility-profile context "
                        "(glLight, glMaterial) and none could be made here (EGL: not in "
                        "ARGITASUNA_CONTEXTS; hidden window (GLX): not in ARGITASUNA_CONTEXTS); "
                        "the cpu renderer needs none (--renderer cpu)")
    assert log["shown"] == sentence and "fixed" in log["visible"] and log["rect"]
    # the why in the viewer's language (Basque here) above the sentence, English, the details
    assert log["why"].startswith("Funtzio finkoak (glLight, glMaterial) OpenGL-en ")
    assert log["cpu"] and log["gl_errors"] == []
    about = dict(log["about"])
    assert about["Funtzio finkoa (Mesa)"] == sentence
    assert about["GPU (GLSL)"].startswith("pyglet window (GLX): ")
