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
    press_key,
    show,
    sphere_scene,
    spot_scene,
    wait_until,
)


def test_clicking_the_shading_toggle_changes_the_scene_and_the_gpu_pixels(app):
    show(app, sphere_scene(model="gouraud"), {"shading", "lights"})
    before = app.gpu.read()
    click(app, "shading.model.flat")
    assert app.scene.shading.model == "flat"
    assert app.gpu.scene is app.scene  # drawn in the frame of the click
    after = app.gpu.read()
    changed = np.abs(after.astype(int) - before.astype(int)).max(axis=2) > 0
    assert changed.mean() > 0.01, "flat shading should change many pixels of the sphere"
    click(app, "shading.model.phong")
    assert app.scene.shading.model == "phong"


def test_dragging_a_light_slider_updates_the_gpu_and_the_cpu_view(app):
    show(app, spot_scene(), {"lights"})
    assert app.wait_cpu()
    gpu_before, cpu_before = app.gpu.read(), app.cpu_shown.frame.rgba8.copy()
    cutoff_before = app.scene.lights[0].spot_cutoff
    drag(app, "light0.spot_cutoff", 0.3, 0.8)
    cutoff = app.scene.lights[0].spot_cutoff
    assert cutoff > cutoff_before + 10, (cutoff_before, cutoff)
    assert app.gpu.scene is app.scene
    assert not np.array_equal(app.gpu.read(), gpu_before)
    assert app.wait_cpu()
    cpu_after = app.cpu_shown.frame.rgba8
    assert app.cpu_shown.scene == app.scene
    assert not np.array_equal(cpu_after, cpu_before)
    # both views show the same wider cone
    assert app.diff.max <= 8, app.diff.max


def test_the_cpu_view_renders_off_the_ui_thread_and_says_so_until_current(app):
    show(app, spot_scene(), {"lights"})
    assert app.wait_cpu()
    light = app.scene.lights[0]
    app.set_scene(replace(app.scene, lights=(replace(light, spot_exponent=20.0),)))
    t0 = time.perf_counter()
    app.step()
    step_seconds = time.perf_counter() - t0
    assert not app.cpu_current()  # "kalkulatzen..." over the old picture
    assert app.gpu.scene is app.scene
    assert app.wait_cpu()
    # the frame that sent the edit did not wait for the cpu reference
    assert step_seconds < app.cpu_shown.frame.seconds + 0.05


def test_lesson_keys_move_between_lessons(app):
    if len(app.deck) < 3:
        pytest.skip("fewer than three lessons in lessons/")
    assert app.deck.index == 0
    press_key(app, key.PAGEDOWN)
    assert app.deck.index == 1 and app.scene == app.lesson.scene
    press_key(app, key.RIGHT)
    assert app.deck.index == 2
    press_key(app, key.PAGEUP)
    assert app.deck.index == 1
    press_key(app, key.LEFT)
    press_key(app, key.UP)  # stays on the first: a clicker pressed once too often
    assert app.deck.index == 0
    press_key(app, key.DOWN)
    assert app.deck.index == 1
    assert app.caption.endswith(app.lesson.title)


def test_lesson_buttons_and_reset(app):
    if len(app.deck) < 2:
        pytest.skip("fewer than two lessons in lessons/")
    app.ui.open_panels.add("lesson")
    app.step()
    click(app, "lesson.next")
    assert app.deck.index == 1
    lesson_scene = app.lesson.scene
    app.set_scene(replace(app.scene, camera=Camera(eye=(3.0, 1.0, 2.0))))
    app.step()
    click(app, "lesson.reset")
    assert app.scene == lesson_scene
    click(app, "lesson.prev")
    assert app.deck.index == 0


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
    cam = app.scene.camera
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
    moved = app.scene.camera
    assert moved.eye != cam.eye
    assert np.linalg.norm(np.subtract(moved.eye, moved.target)) == pytest.approx(r0)
    assert app.gpu.scene is app.scene
    app.window.dispatch_event("on_mouse_scroll", x, y, 0, 2)
    app.step()
    r = np.linalg.norm(np.subtract(app.scene.camera.eye, app.scene.camera.target))
    assert r < r0 * 0.9


def test_the_inspector_shows_the_terms_at_the_pointed_pixel(app):
    show(app, sphere_scene(model="phong"), {"shading", "inspector", "formula"})
    assert app.wait_cpu()
    x, y = center(app, "view.cpu")
    app.window.dispatch_event("on_mouse_motion", x, y, 0, 0)
    assert wait_until(app, lambda: app.inspector_data().terms is not None)
    data = app.inspector_data()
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
    if not app.wait_fixed(timeout=60):
        err = app.fixed_shown.error if app.fixed_shown else "no answer"
        pytest.skip(f"Mesa's fixed function is not available here: {err}")
    assert app.wait_cpu()
    fixed = app.fixed_shown.frame.rgba8.astype(int)
    cpu = app.cpu_shown.frame.rgba8.astype(int)
    assert np.abs(fixed - cpu).max(axis=2).mean() < 1.0
    # Phong shading is not fixed function's: the view steps aside and says why
    click(app, "shading.model.phong")
    assert "fixed" not in app.visible_views()
    assert "fixed_phong" in app.fixed_notes()


def test_a_material_edit_reaches_the_cpu_view(app):
    show(app, sphere_scene(), {"material"})
    assert app.wait_cpu()
    before = app.cpu_shown.frame.rgba8.copy()
    app.widgets.inject["material.pick.emerald"] = True
    app.step()
    assert app.wait_cpu()
    assert not np.array_equal(app.cpu_shown.frame.rgba8, before)
    assert app.diff.max <= 3, app.diff.max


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
