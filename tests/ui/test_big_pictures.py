"""Pictures big enough for a room (issue 22 item 4, 5): presentation's views cover 80 % of
a 1920x1080 and a 1280x720 window with no empty band, each rendered at its size on screen
and the lesson's picture all in sight; a double-click fills the window with one view; the
UI scale changes the font and is remembered; the A/B split shows the lesson's own Scene
beside the edited one. Real pyglet events on the headless viewer."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from pyglet.window import key, mouse

from app.ui import config as cfg
from app.ui.layouts import arrange, coverage, fitted, shown_views
from app.ui.overlays import Projector, scene_bounds
from app.ui.state import UiState
from tests.ui.conftest import press_key, show, spot_scene, wait_cpu
from tests.ui.test_presentation import sized  # noqa: F401  (the fixture)


@pytest.mark.parametrize("size", [(1920, 1080), (1280, 720), (1920, 1200), (1280, 800)])
@pytest.mark.parametrize("n_views", [2, 3])
def test_presentations_pictures_cover_80_percent_and_fill_the_width(size, n_views):
    w, h = size
    ui = UiState(presentation=True)
    lay = arrange(w, h, 31.0, ["gpu", "cpu", "diff"][:n_views], (320, 256), ui, 27.0, 28.5)
    assert coverage(lay, n_views, w, h) >= 0.80
    iw, ih = lay.image
    assert n_views * iw >= w - 8 * (n_views + 1) - n_views  # across the whole width
    assert lay.render == (int(iw), int(ih))  # rendered at its size on screen
    # no empty band: the pictures' row, then the strip down to the window's bottom
    vx, vy, vw, vh = lay.views
    bx, by, bw, bh = lay.bottom
    assert vy + vh == by and abs(by + bh - h) < 1e-6 and vh - ih <= 16 + 1e-6
    assert bh >= 2.3 * 27.0  # the formula and the lesson keep a few lines


def test_a_pixel_lesson_keeps_its_pixels_in_presentation():
    ui = UiState(presentation=True)
    lay = arrange(1920, 1080, 31.0, ["gpu", "cpu", "diff"], (32, 32), ui, 27.0, 28.5)
    assert lay.render == (32, 32) and lay.fit is None


def test_presentation_shows_three_views_at_most():
    ui = UiState(presentation=True)
    assert shown_views(["gpu", "cpu", "diff", "fixed"], ui) == ["gpu", "cpu", "diff"]
    ui.big_view = "cpu"
    assert shown_views(["gpu", "cpu", "diff"], ui) == ["cpu"]


def test_a_narrower_picture_keeps_the_lessons_horizontal_field():
    scene = spot_scene()
    out = fitted(scene, 1.25, 0.7)
    t = math.tan(math.radians(out.camera.fov_y) / 2) * 0.7
    assert t == pytest.approx(math.tan(math.radians(scene.camera.fov_y) / 2) * 1.25)
    assert fitted(scene, 1.25, 1.6) is scene  # wider: as it is
    # everything the lesson's 320x256 picture shows is in the fitted 224x320 one
    lesson = Projector(scene.camera, (320, 256))
    narrow = Projector(out.camera, (224, 320))
    c, r = scene_bounds(scene)
    pts = c + r * np.random.default_rng(1).uniform(-1, 1, (200, 3))
    a, b = lesson.pixels(pts), narrow.pixels(pts)
    seen = (a[:, 0] >= 0) & (a[:, 0] < 320) & (a[:, 1] >= 0) & (a[:, 1] < 256)
    assert seen.any()
    assert ((b[seen, 0] >= -1e-6) & (b[seen, 0] <= 224 + 1e-6)).all()


def picture_rects(app):
    return [app.widgets.rects[f"view.{v}"] for v in ("gpu", "cpu", "diff", "fixed")
            if f"view.{v}" in app.widgets.rects]


@pytest.mark.parametrize("size", [(1920, 1080), (1280, 720)])
def test_f5_in_the_viewer_covers_80_percent_with_sharp_pictures(sized, size):  # noqa: F811
    w, h = size
    app = sized(w, h)
    show(app, spot_scene(), {"lights", "shading", "lesson", "formula"})
    press_key(app, key.F5)
    for _ in range(3):
        app.step(force=True)
    rects = picture_rects(app)
    area = sum((x1 - x0) * (y1 - y0) for x0, y0, x1, y1 in rects)
    assert len(rects) == 3 and area / (w * h) >= 0.80, (rects, area / (w * h))
    x0, y0, x1, y1 = rects[0]
    assert app.render_size == (int(round(x1 - x0)), int(round(y1 - y0)))  # not enlarged
    # the cpu view follows at that size, within the coarse-then-full scheme
    assert wait_cpu(app, 120)
    assert app.views.cpu.shown.frame.size == app.render_size
    # the strip under the pictures reaches the window's bottom; its navigation is in sight
    lx0, ly0, lx1, ly1 = app.widgets.rects["lesson.next"]
    assert ly1 <= h and max(r[3] for r in rects) <= ly0
    press_key(app, key.F5)


@pytest.mark.parametrize("size", [(1920, 1080), (1280, 720)])
def test_presentations_buttons_never_cover_the_first_pictures_caption(sized, size):  # noqa: F811
    """At 1280x720 the five number buttons, Tab and the overlays ran over 'GPU (GLSL)'; where
    they do not fit beside the caption they go under it."""
    app = sized(*size)
    index = next(i for i, p in enumerate(app.session.deck.paths) if p.stem.startswith("11"))
    app.do("goto", index)
    app.ui.open_panels.update({"lesson", "formula"})
    press_key(app, key.F5)
    for _ in range(3):
        app.step(force=True)
    cx0, cy0, cx1, cy1 = app.widgets.rects["view.gpu.caption"]
    buttons = [app.widgets.rects[w] for w in ("views.variant.0", "views.variant.4",
                                              "views.panels")]
    for bx0, by0, bx1, by1 in buttons:
        assert bx1 <= cx0 or bx0 >= cx1 or by1 <= cy0 or by0 >= cy1, (buttons, cx1)
    gx0, gy0, gx1, gy1 = app.widgets.rects["view.gpu"]
    assert all(gx0 <= b[0] and b[2] <= gx1 for b in buttons)  # still over the picture
    press_key(app, key.F5)


def test_a_double_click_fills_the_window_with_a_view_and_another_brings_them_back(app):
    show(app, spot_scene(), {"lights"})
    x0, y0, x1, y1 = app.widgets.rects["view.cpu"]
    x, y = (x0 + x1) / 2, app.window.height - (y0 + y1) / 2
    ev = app.window.dispatch_event
    ev("on_mouse_motion", x, y, 0, 0)
    app.step(force=True)
    for _ in range(2):  # a double-click: two presses within imgui's double-click time
        ev("on_mouse_press", x, y, mouse.LEFT, 0)
        app.step(force=True)
        ev("on_mouse_release", x, y, mouse.LEFT, 0)
        app.step(force=True)
    app.step(force=True)
    assert app.ui.big_view == "cpu"
    w, h = app.window.get_size()
    (bx0, by0, bx1, by1), = picture_rects(app)
    assert (bx1 - bx0) * (by1 - by0) >= 0.6 * w * h  # the lesson's shape, as large as fits
    press_key(app, key.F)  # F: back
    assert app.ui.big_view is None and len(picture_rects(app)) >= 3
    press_key(app, key.F)
    assert app.ui.big_view is not None
    press_key(app, key.ESCAPE)
    assert app.ui.big_view is None


def test_the_ui_scale_changes_the_font_and_is_remembered(app, tmp_path):
    app.step(force=True)
    before = app.font_size
    press_key(app, key.EQUAL, key.MOD_CTRL)  # Ctrl+plus (the + key without shift)
    press_key(app, key.PLUS, key.MOD_CTRL | key.MOD_SHIFT)
    app.step(force=True)
    assert app.ui.ui_scale == pytest.approx(1.3)
    assert app.font_size == pytest.approx(before * 1.3, rel=0.02)
    saved = cfg.save(app.settings(), tmp_path / "viewer.toml")
    loaded, problem = cfg.load(saved)
    assert problem is None and loaded.ui_scale == pytest.approx(1.3)
    press_key(app, key.MINUS, key.MOD_CTRL)
    assert app.ui.ui_scale == pytest.approx(1.15)
    press_key(app, key._0, key.MOD_CTRL)
    app.step(force=True)
    assert app.ui.ui_scale == 1.0 and app.font_size == pytest.approx(before)
    (tmp_path / "bad.toml").write_text("ui_scale = 40\n")
    _, problem = cfg.load(tmp_path / "bad.toml")
    assert "ui_scale = 40" in problem and "0.5" in problem


def test_the_ab_split_shows_the_lessons_own_scene_beside_the_edited_one(app):
    lesson = app.session.lesson
    original = lesson.scene
    light = original.lights[0]
    edited = replace(original, lights=(replace(light, diffuse=(1.0, 0.1, 0.1, 1.0)),
                                       *original.lights[1:]))
    show(app, edited, {"lights"})
    gpu_before = app.views.gpu.read()
    press_key(app, key.B)
    app.step(force=True)
    assert app.ui.ab_split
    ab = app.views.overlays.ab
    other = ab.view.read()
    # the right half: the lesson's own scene through the view's camera, as the gpu draws it
    fresh = app.views.gpu_frame(replace(original, camera=app.session.scene.camera),
                                app.render_size).rgba8
    assert np.array_equal(other, fresh)
    assert np.array_equal(app.views.gpu.read(), gpu_before)  # the gpu view untouched
    # the divider follows the mouse
    x0, y0, x1, y1 = app.widgets.rects["view.gpu.divider"]
    gx0, _, gx1, _ = app.widgets.rects["view.gpu"]
    x, y = (x0 + x1) / 2, app.window.height - (y0 + y1) / 2
    ev = app.window.dispatch_event
    ev("on_mouse_motion", x, y, 0, 0)
    app.step(force=True)
    ev("on_mouse_press", x, y, mouse.LEFT, 0)
    app.step(force=True)
    ev("on_mouse_drag", x - 40, y, -40, 0, mouse.LEFT, 0)
    app.step(force=True)
    ev("on_mouse_release", x - 40, y, mouse.LEFT, 0)
    app.step(force=True)
    assert app.ui.ab_divider == pytest.approx(0.5 - 40 / (gx1 - gx0), abs=0.01)
    assert app.session.scene.camera == edited.camera  # the divider's drag is not an orbit
    press_key(app, key.B)
    assert not app.ui.ab_split
    app.ui.ab_divider = 0.5
