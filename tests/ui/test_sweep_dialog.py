"""The viewer's "Sweep this value...": the dialog a slider's right-click menu opens, driven
in the headless viewer, writes the animation next to the screenshots through the same code
as `argitasuna sweep`."""

from __future__ import annotations

import time

import pytest
from PIL import Image
from pyglet.window import mouse

from app.sweep import sweep_from_toml
from app.ui.panels.sweep_dialog import default_end, key_path, sheet_grid
from tests.ui.conftest import center, show, spot_scene


def wait_written(app, dialog, seconds: float = 60.0) -> None:
    t0 = time.perf_counter()
    while dialog.future is not None and time.perf_counter() - t0 < seconds:
        app.step(force=True)
        time.sleep(0.02)
    app.step(force=True)


def click_at(app, x: float, y: float, button) -> None:
    """Move to (x, y) (pyglet's coordinates, y up), press and release `button`, a frame
    after each event and one more for imgui to act on the click."""
    for event, args in (("on_mouse_motion", (0, 0)), ("on_mouse_press", (button, 0)),
                        ("on_mouse_release", (button, 0))):
        app.window.dispatch_event(event, x, y, *args)
        app.step(force=True)
    app.step(force=True)


def test_slider_ids_name_their_lesson_key_paths():
    s = spot_scene()
    assert key_path("material.shininess", s, 1) == "objects[1].material.shininess"
    assert key_path("light0.spot_exponent", s) == "lights[0].spot_exponent"
    assert key_path("light3.spot_exponent", s) is None  # no such light
    assert key_path("fog.density", s) is None  # no fog in this scene
    assert key_path("blend.alpha", s) == "objects[0].material.diffuse[3]"  # A_s, lit
    assert default_end(0.12, 0.0, 100.0) == 0.24  # the value shown is the middle frame
    assert default_end(100.0, 0.0, 128.0) == 128.0 and default_end(0.0, 0.0, 128.0) == 128.0
    assert sheet_grid(12) == (4, 3) and sheet_grid(3) == (3, 1) and sheet_grid(9) == (4, 3)


def test_a_right_click_on_a_slider_offers_sweep_this_value(app):
    show(app, spot_scene(), {"lights"})
    dialog = app.sweep_dialog
    click_at(app, *center(app, "light0.spot_exponent"), mouse.RIGHT)
    assert dialog.menu_rect is not None  # the menu is open under the mouse
    x0, y0, x1, y1 = dialog.menu_rect
    click_at(app, (x0 + x1) / 2, app.window.height - (y0 + y1) / 2, mouse.LEFT)
    assert dialog.request is not None and dialog.request.key == "lights[0].spot_exponent"
    assert "sweep.write" in app.widgets.rects
    app.widgets.inject["sweep.cancel"] = True
    app.step(force=True)
    assert dialog.request is None


def test_the_dialog_writes_a_log_sweep_beside_the_screenshots(app):
    show(app, spot_scene(), {"lights"})
    dialog = app.sweep_dialog
    dialog.open("light0.spot_exponent", 2.0, 0.0, 128.0)  # what the menu item does
    app.step(force=True)
    assert dialog.request is not None and dialog.request.key == "lights[0].spot_exponent"
    assert "sweep.write" in app.widgets.rects  # the dialog is drawn
    assert (dialog.request.start, dialog.request.end) == (0.0, 4.0)  # 0 .. twice the value
    app.widgets.inject.update({"sweep.from": 1.0, "sweep.to": 128.0, "sweep.spacing": "log",
                               "sweep.frames": 4})
    app.step(force=True)
    app.widgets.inject["sweep.write"] = True
    app.step(force=True)
    wait_written(app, dialog)
    assert dialog.error == ""
    out = dialog.written
    assert out is not None and out.parent == app.ui.shot_dir and out.suffix == ".gif"
    with Image.open(out) as im:
        assert im.n_frames == 4
        _, sweep = sweep_from_toml(im.info["comment"].decode())
    assert [v[0] for v in sweep.values] == pytest.approx([1, 128 ** (1 / 3), 128 ** (2 / 3), 128])
    assert sweep.base == app.session.scene
    assert dialog.request is None  # the dialog closed


def test_a_log_sweep_from_zero_is_refused_in_the_dialog(app):
    show(app, spot_scene(), {"lights"})
    dialog = app.sweep_dialog
    before = set(app.ui.shot_dir.iterdir()) if app.ui.shot_dir.exists() else set()
    dialog.open("light0.spot_exponent", 2.0, 0.0, 128.0)
    app.step(force=True)
    app.widgets.inject.update({"sweep.spacing": "log"})  # from stays 0
    app.step(force=True)
    app.widgets.inject["sweep.write"] = True
    app.step(force=True)
    wait_written(app, dialog)
    assert "log spacing needs FROM and TO > 0" in dialog.error
    assert dialog.request is not None  # still open, with the loader's line in it
    app.widgets.inject["sweep.cancel"] = True
    app.step(force=True)
    assert dialog.request is None
    after = set(app.ui.shot_dir.iterdir()) if app.ui.shot_dir.exists() else set()
    assert after == before
