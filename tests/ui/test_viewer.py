"""The viewer driven by real pyglet events on a headless window: a click on the shading
toggle, a light slider dragged, the lesson keys, the camera, the inspector."""

from __future__ import annotations

import os
import time
from dataclasses import replace

import numpy as np
import pytest
from pyglet.window import key, mouse

from app.core.model import Camera
from tests.ui.conftest import (
    center,
    click,
    drag,
    inspector_of,
    press_key,
    show,
    sphere_scene,
    spot_scene,
    wait_cpu,
    wait_fixed,
    wait_until,
)


def test_clicking_the_shading_toggle_changes_the_scene_and_the_gpu_pixels(app):
    show(app, sphere_scene(model="gouraud"), {"shading", "lights"})
    before = app.views.gpu.read()
    click(app, "shading.model.flat")
    assert app.session.scene.shading.model == "flat"
    assert app.views.gpu.scene is app.session.scene  # drawn in the frame of the click
    after = app.views.gpu.read()
    changed = np.abs(after.astype(int) - before.astype(int)).max(axis=2) > 0
    assert changed.mean() > 0.01, "flat shading should change many pixels of the sphere"
    click(app, "shading.model.phong")
    assert app.session.scene.shading.model == "phong"


def test_dragging_a_light_slider_updates_the_gpu_and_the_cpu_view(app):
    show(app, spot_scene(), {"lights"})
    assert wait_cpu(app)
    gpu_before, cpu_before = app.views.gpu.read(), app.views.cpu.shown.frame.rgba8.copy()
    cutoff_before = app.session.scene.lights[0].spot_cutoff
    drag(app, "light0.spot_cutoff", 0.3, 0.8)
    cutoff = app.session.scene.lights[0].spot_cutoff
    assert cutoff > cutoff_before + 10, (cutoff_before, cutoff)
    assert app.views.gpu.scene is app.session.scene
    assert not np.array_equal(app.views.gpu.read(), gpu_before)
    assert wait_cpu(app)
    cpu_after = app.views.cpu.shown.frame.rgba8
    assert app.views.cpu.shown.scene == app.session.scene
    assert not np.array_equal(cpu_after, cpu_before)
    # both views show the same wider cone
    assert app.views.diff.max <= 8, app.views.diff.max


def test_the_cpu_view_renders_off_the_ui_thread_and_says_so_until_current(app):
    show(app, spot_scene(), {"lights"})
    assert wait_cpu(app)
    light = app.session.scene.lights[0]
    app.session.scene = replace(app.session.scene, lights=(replace(light, spot_exponent=20.0),))
    t0 = time.perf_counter()
    app.step()
    step_seconds = time.perf_counter() - t0
    # "kalkulatzen..." over the old picture
    assert not app.views.cpu.current(app.session.scene, app.render_size)
    assert app.views.gpu.scene is app.session.scene
    assert wait_cpu(app)
    # the frame that sent the edit did not wait for the cpu reference
    assert step_seconds < app.views.cpu.shown.frame.seconds + 0.05


def test_lesson_keys_move_between_lessons(app):
    if len(app.session.deck) < 3:
        pytest.skip("fewer than three lessons in lessons/")
    assert app.session.deck.index == 0
    press_key(app, key.PAGEDOWN)
    assert app.session.deck.index == 1 and app.session.scene == app.session.lesson.scene
    press_key(app, key.RIGHT)
    assert app.session.deck.index == 2
    press_key(app, key.PAGEUP)
    assert app.session.deck.index == 1
    press_key(app, key.LEFT)
    press_key(app, key.UP)  # stays on the first: a clicker pressed once too often
    assert app.session.deck.index == 0
    press_key(app, key.DOWN)
    assert app.session.deck.index == 1
    assert app.caption.endswith(app.session.lesson.title)


def test_lesson_buttons_and_reset(app):
    if len(app.session.deck) < 2:
        pytest.skip("fewer than two lessons in lessons/")
    app.ui.open_panels.add("lesson")
    app.step()
    click(app, "lesson.next")
    assert app.session.deck.index == 1
    lesson_scene = app.session.lesson.scene
    app.session.scene = replace(app.session.scene, camera=Camera(eye=(3.0, 1.0, 2.0)))
    app.step()
    click(app, "lesson.reset")
    assert app.session.scene == lesson_scene
    click(app, "lesson.prev")
    assert app.session.deck.index == 0


def test_f5_is_presentation_mode_with_large_fonts(app):
    small = app.font_size
    press_key(app, key.F5)
    app.step()
    assert app.ui.presentation
    assert app.font_size > 1.3 * small
    press_key(app, key.F5)
    assert not app.ui.presentation


def test_dragging_a_view_orbits_the_camera_and_the_wheel_zooms(app):
    show(app, sphere_scene(), {"shading"})
    cam = app.session.scene.camera
    r0 = np.linalg.norm(np.subtract(cam.eye, cam.target))
    x, y = center(app, "view.gpu")
    app.window.dispatch_event("on_mouse_motion", x, y, 0, 0)
    app.step()
    app.window.dispatch_event("on_mouse_press", x, y, mouse.LEFT, 0)
    app.step()
    for k in range(1, 4):
        app.window.dispatch_event("on_mouse_drag", x + 10 * k, y, 10, 0, mouse.LEFT, 0)
        app.step()
    app.window.dispatch_event("on_mouse_release", x + 30, y, mouse.LEFT, 0)
    app.step()
    moved = app.session.scene.camera
    assert moved.eye != cam.eye
    assert np.linalg.norm(np.subtract(moved.eye, moved.target)) == pytest.approx(r0)
    assert app.views.gpu.scene is app.session.scene
    app.window.dispatch_event("on_mouse_scroll", x, y, 0, 2)
    app.step()
    r = np.linalg.norm(np.subtract(app.session.scene.camera.eye, app.session.scene.camera.target))
    assert r < r0 * 0.9


def test_the_inspector_shows_the_terms_at_the_pointed_pixel(app):
    show(app, sphere_scene(model="phong"), {"shading", "inspector", "formula"})
    assert wait_cpu(app)
    x, y = center(app, "view.cpu")
    app.window.dispatch_event("on_mouse_motion", x, y, 0, 0)
    assert wait_until(app, lambda: inspector_of(app).terms is not None)
    data = inspector_of(app)
    assert data.pixel.view == "cpu"
    frags = data.terms.fragments
    assert len(frags) == 1 and frags[0].lighting is not None
    lit = frags[0].lighting.lights[0]
    assert lit.h is not None and np.isfinite([lit.n_dot_l, *lit.l, *lit.i_diff]).all()
    assert np.abs(data.gpu.astype(int) - data.cpu.astype(int)).max() <= 3
    # the formula panel now carries this pixel's numbers
    assert wait_until(app, lambda: app.formula._key[-1] == (data.pixel.x, data.pixel.y))
    assert app.formula.text
    # a click pins the pixel; moving away keeps it
    click(app, "view.cpu")
    assert app.ui.pinned is not None
    app.window.dispatch_event("on_mouse_motion", 5, 5, 0, 0)
    app.step()
    assert app.ui.inspected == app.ui.pinned


def test_the_gl_code_panel_copies_the_calls(app):
    show(app, spot_scene(), {"glcode", "lights"})
    click(app, "glcode.copy")
    assert "glLightfv(GL_LIGHT0, GL_SPOT_CUTOFF" in app.clipboard or \
        "GL_SPOT_CUTOFF" in app.clipboard
    assert "glShadeModel" in app.clipboard


def test_the_fixed_function_view_draws_where_it_applies(app):
    show(app, sphere_scene(model="gouraud"), {"shading"})
    app.ui.views["fixed"] = True
    app.step()
    assert "fixed" in app.visible_views()
    if not wait_fixed(app, timeout=60):
        err = app.views.fixed.shown.error if app.views.fixed.shown else "no answer"
        pytest.skip(f"Mesa's fixed function is not available here: {err}")
    assert wait_cpu(app)
    fixed = app.views.fixed.shown.frame.rgba8.astype(int)
    cpu = app.views.cpu.shown.frame.rgba8.astype(int)
    assert np.abs(fixed - cpu).max(axis=2).mean() < 1.0
    # Phong shading is not fixed function's: the view steps aside and says why
    click(app, "shading.model.phong")
    assert "fixed" not in app.visible_views()
    assert "fixed_phong" in app.views.fixed_notes(app.session.scene)


def test_a_material_edit_reaches_the_cpu_view(app):
    show(app, sphere_scene(), {"material"})
    assert wait_cpu(app)
    before = app.views.cpu.shown.frame.rgba8.copy()
    app.widgets.inject["material.pick.emerald"] = True
    app.step()
    assert wait_cpu(app)
    assert not np.array_equal(app.views.cpu.shown.frame.rgba8, before)
    assert app.views.diff.max <= 3, app.views.diff.max


def test_a_headless_viewer_stepped_without_pause_does_not_queue_frames(app):
    """A headless pbuffer's swap does not wait for the frame, and llvmpipe kept queueing
    them: 300 KB a frame, 180 MB over these 600 frames, before step() finished each one."""
    def rss_mb() -> float:
        with open("/proc/self/statm") as f:
            return int(f.read().split()[1]) * os.sysconf("SC_PAGE_SIZE") / 2**20

    app.ui.open_panels = set()
    for _ in range(100):
        app.step(force=True)
    before = rss_mb()
    for _ in range(600):
        app.step(force=True)
    assert rss_mb() - before < 60
