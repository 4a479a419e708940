"""The cpu view follows a camera orbit: while a drag or the wheel moves the camera it shows
quarter-resolution frames, marked as coarse, and the difference and live error wait; once
the camera rests the full image replaces them and the difference is of full images."""

from __future__ import annotations

import os
import time

from pyglet.window import mouse

from app.ui.i18n import ui_eu
from app.ui.viewset import COARSE_DIVISOR
from tests.processes import alive
from tests.ui.conftest import center, show, sphere_scene, stats_of, wait_cpu


def _moving_until(app, move, condition, tries: int = 60) -> bool:
    """Send one camera gesture a frame until `condition` holds (the camera never rests)."""
    for k in range(tries):
        move(k)
        app.step()
        if condition():
            return True
        time.sleep(0.01)
    return False


def _coarse_checks(app, w: int, h: int, start_camera) -> None:
    vs = app.views
    c = vs.coarse.shown
    assert c.frame.size == (w // COARSE_DIVISOR, h // COARSE_DIVISOR)
    assert c.scene.camera != start_camera  # a frame of the moved camera
    caption = app.widgets.values["view.cpu.caption"]
    assert caption.endswith(ui_eu.STRINGS["cpu_coarse"]), caption
    # never a coarse cpu image against the full gpu one
    assert not app.views.diff_current(app.session.scene, app.render_size)
    assert app.views.live_error(app.session.scene, app.render_size) is None
    assert stats_of(app)["live_error"] == ui_eu.STRINGS["diff_coarse"]


def _full_checks(app, w: int, h: int) -> None:
    vs = app.views
    assert not vs.cpu_coarse
    shown = app.views.cpu.shown
    assert shown.frame.size == (w, h) and shown.scene == app.session.scene
    assert app.widgets.values["view.cpu.caption"] == ui_eu.STRINGS["view_cpu"]
    assert app.views.diff.diff.shape == (h, w)
    assert app.views.diff.max <= 8, app.views.diff.max  # the full images of the same camera agree


def test_an_orbit_drag_shows_coarse_cpu_frames_then_the_full_image(app):
    show(app, sphere_scene(model="phong"), {"shading"})
    assert wait_cpu(app)
    vs = app.views
    assert not vs.cpu_coarse
    w, h = app.render_size
    start = app.session.scene.camera
    x, y = center(app, "view.cpu")
    app.window.dispatch_event("on_mouse_motion", x, y, 0, 0)
    app.step()
    app.window.dispatch_event("on_mouse_press", x, y, mouse.LEFT, 0)
    app.step()
    pos = [x]

    def move(k):
        pos[0] += 3
        app.window.dispatch_event("on_mouse_drag", pos[0], y, 3, 0, mouse.LEFT, 0)

    assert _moving_until(app, move, lambda: vs.cpu_coarse)
    _coarse_checks(app, w, h, start)
    # still dragging: newer coarse frames follow the camera
    first = vs.coarse.shown
    assert _moving_until(app, move, lambda: vs.coarse.shown is not first)
    assert vs.cpu_coarse
    app.window.dispatch_event("on_mouse_release", pos[0], y, mouse.LEFT, 0)
    app.step()
    assert wait_cpu(app)
    app.step()  # the views window's caption of the frame that shows it
    _full_checks(app, w, h)
    assert app.session.scene.camera != start


def test_the_wheel_zooms_with_coarse_cpu_frames_then_the_full_image(app):
    show(app, sphere_scene(), {"shading"})
    assert wait_cpu(app)
    vs = app.views
    w, h = app.render_size
    start = app.session.scene.camera
    x, y = center(app, "view.gpu")
    app.window.dispatch_event("on_mouse_motion", x, y, 0, 0)
    app.step()

    def scroll(k):
        app.window.dispatch_event("on_mouse_scroll", x, y, 0, 1 if k % 2 == 0 else -0.5)

    assert _moving_until(app, scroll, lambda: vs.cpu_coarse)
    _coarse_checks(app, w, h, start)
    assert wait_cpu(app)
    app.step()
    _full_checks(app, w, h)


def test_the_coarse_frames_are_rendered_in_a_process_that_ends_with_the_views(app):
    """Not on a thread of the viewer's process, where the GUI's GIL held a 4 ms render to
    up to 57 ms (app/cpu/worker.py); and the process goes when the views close."""
    from app.ui.viewset import ViewSet  # noqa: PLC0415

    vs = ViewSet(app.ctx, fixed=False)
    try:
        end = time.perf_counter() + 30
        while vs.coarse.worker.renderer is None and vs.coarse.worker.error is None \
                and time.perf_counter() < end:
            time.sleep(0.01)
        pid = vs.coarse.worker.renderer.pid
        assert pid != os.getpid() and alive(pid)
        vs.coarse.worker.request(sphere_scene(), (16, 12))
        while (r := vs.coarse.worker.poll()) is None:
            assert time.perf_counter() < end, "no coarse frame from the process"
            time.sleep(0.01)
        assert r.error is None and r.frame.size == (16, 12)
    finally:
        vs.close_workers()
        vs.release()
    assert not alive(pid)
