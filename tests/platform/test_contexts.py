"""Contexts by what the machine has, on this machine with or without EGL: the ways are
tried in order, the first that works is used and says so (--verbose), the refused ones are
named in order, and where none works the renderer exits 2 with one line.

The ways are refused for real: EGL by .ci/run's no-EGL pass (or ARGITASUNA_CONTEXTS leaving
it out), GLX's standalone context and the hidden window by having no X display, or an X
server without GLX (`Xvfb -extension GLX`)."""

from __future__ import annotations

import numpy as np
import pytest

from app.contexts import INSTEAD, Attempt, NoContextError, first_working
from app.core.frame import read_png

from .helpers import EGL, one_line, run, verbose_line, xvfb

# Where EGL works it is left out by name; in the no-EGL pass it is tried, and refused for real
PAST_EGL = "standalone,window" if EGL else "egl,standalone,window"
ONLY_WINDOW = "window" if EGL else "egl,window"
EGL_REFUSED = "not in ARGITASUNA_CONTEXTS" if EGL else "libEGL.so.1 not loaded"


def test_the_first_way_that_works_is_taken_and_the_refusals_kept_in_order(monkeypatch):
    monkeypatch.delenv("ARGITASUNA_CONTEXTS", raising=False)
    tried = []

    def refuse(why):
        def make():
            tried.append(why)
            raise RuntimeError(why + ".\nsecond line")
        return make

    def works():
        tried.append("works")
        return "context"

    never = refuse("never tried")
    chosen, value = first_working("gpu", "an OpenGL 3.3 context", [
        Attempt("egl", "EGL", refuse("no libEGL")), Attempt("standalone", "GLX", refuse("no X")),
        Attempt("window", "hidden window", works), Attempt("later", "later", never)])
    assert value == "context" and tried == ["no libEGL", "no X", "works"]
    assert chosen.kind == "window"
    assert chosen.refused == [("egl", "EGL", "no libEGL"), ("standalone", "GLX", "no X")]
    assert chosen.after() == "; EGL refused: no libEGL; GLX refused: no X"

    monkeypatch.setenv("ARGITASUNA_CONTEXTS", "later")
    with pytest.raises(NoContextError) as refused:
        first_working("fixed", "a compatibility-profile context", [
            Attempt("egl", "EGL", works), Attempt("later", "later", refuse("gone"))])
    message = str(refused.value)
    assert message == ("the fixed renderer needs a compatibility-profile context and none "
                       "could be made here (EGL: not in ARGITASUNA_CONTEXTS; later: gone); "
                       f"{INSTEAD}")
    assert [k for k, _, _ in refused.value.refused] == ["egl", "later"]


@pytest.mark.parametrize("renderer", ["gpu", "fixed"])
def test_without_a_display_every_way_is_refused_in_order_in_one_line(renderer, tmp_path):
    """No X display, EGL left out (or missing): exit 2, one line naming the renderer, each
    way's reason in the order tried, and the cpu renderer."""
    done = run(["render", "02", "-o", str(tmp_path / "out.png"), "--renderer", renderer],
               None, ARGITASUNA_CONTEXTS=PAST_EGL)
    line = one_line(done)
    assert line.startswith(f"argitasuna: the {renderer} renderer needs "), line
    order = ["EGL: " + EGL_REFUSED, "GLX: ", "hidden window (GLX): no X display"] \
        if renderer == "gpu" else ["EGL: " + EGL_REFUSED, "hidden window (GLX): no X display"]
    places = [line.find(part) for part in order]
    assert -1 not in places and places == sorted(places), line
    assert line.endswith("(--renderer cpu)")
    assert not (tmp_path / "out.png").exists()


def _render(tmp_path, name, renderer, display, **env):
    out = tmp_path / f"{name}.png"
    done = run(["render", "02", "-o", str(out), "--renderer", renderer, "--verbose"],
               display, **env)
    return verbose_line(done, renderer), read_png(out)[0]


@pytest.mark.slow
def test_each_way_under_x_draws_what_the_first_one_draws(tmp_path):
    """Under X: GLX's standalone context once EGL is refused, the hidden window once GLX's is
    too, each saying which it is and what it passed over, and each image what the machine's
    first way draws (EGL here, or GLX in the no-EGL pass) within 1/255."""
    with xvfb() as display:
        first, image = _render(tmp_path, "first", "gpu", display)
        assert first.startswith("EGL: " if EGL else "GLX: "), first
        glx, glx_image = _render(tmp_path, "glx", "gpu", display,
                                 ARGITASUNA_CONTEXTS=PAST_EGL)
        assert glx.startswith("GLX: 4.") and glx.endswith(f"; EGL refused: {EGL_REFUSED}"), glx
        window, window_image = _render(tmp_path, "window", "gpu", display,
                                       ARGITASUNA_CONTEXTS=ONLY_WINDOW)
        assert window.startswith("hidden window (GLX): 4."), window
        assert window.endswith(f"; EGL refused: {EGL_REFUSED}; GLX refused: not in "
                               "ARGITASUNA_CONTEXTS"), window
        fixed_first, fixed_image = _render(tmp_path, "fixed", "fixed", display)
        fixed_window, fixed_window_image = _render(tmp_path, "fixed_window", "fixed", display,
                                                   ARGITASUNA_CONTEXTS=ONLY_WINDOW)
    assert fixed_first.startswith("EGL: " if EGL else "hidden window (GLX): "), fixed_first
    assert "Compatibility Profile" in fixed_window, fixed_window
    assert fixed_window.startswith("hidden window (GLX): 4.") and fixed_window.endswith(
        f"; EGL refused: {EGL_REFUSED}, in this process"), fixed_window
    for other in (glx_image, window_image):
        assert np.abs(other.astype(int) - image.astype(int)).max() <= 1
    assert np.abs(fixed_window_image.astype(int) - fixed_image.astype(int)).max() <= 1
    assert image[..., :3].std() > 10 and fixed_image[..., :3].std() > 10  # not blank


def test_an_x_server_without_glx_refuses_the_viewer_in_one_line(tmp_path):
    """Xvfb without its GLX extension: the viewer cannot open an OpenGL window and says so
    in one line (exit 2); the renderers take EGL where it is, else refuse in one line."""
    with xvfb("-extension", "GLX") as display:
        line = one_line(run(["02"], display))
        assert line.startswith("argitasuna: the viewer needs an OpenGL 3.3 window and none "
                               "could be opened here ("), line
        for renderer in ("gpu", "fixed"):
            done = run(["render", "02", "-o", str(tmp_path / f"{renderer}.png"), "--renderer",
                        renderer, "--verbose"], display)
            if EGL:
                assert verbose_line(done, renderer).startswith("EGL: ")
            else:
                line = one_line(done)
                assert f"the {renderer} renderer needs" in line and "hidden window (GLX)" in line


MEND = """
import sys
import pyglet
pyglet.options["headless"] = HEADLESS
from app.ui.x11_selections import mend
mend()
import pyglet.window
print(pyglet.window.Window.__name__, "pyglet.window.xlib" in sys.modules,
      getattr(pyglet.window.Window, "_argitasuna_selections", False))
"""


def test_the_x11_mending_touches_only_pyglets_x11_window():
    """Under X the xlib window class is mended; a headless (EGL) pyglet never loads pyglet's
    X11 window module at all."""
    with xvfb() as display:
        done = run(["-c", MEND.replace("HEADLESS", "False")], display)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split() == ["XlibWindow", "True", "True"]
    if not EGL:
        return  # pyglet's headless windows are EGL's
    done = run(["-c", MEND.replace("HEADLESS", "True")], None)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stdout.split() == ["HeadlessWindow", "False", "False"]
