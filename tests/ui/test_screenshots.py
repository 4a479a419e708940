"""Screenshots: the window or one view at a chosen size, the Scene embedded as an iTXt
chunk, numbered names that never overwrite, and `argitasuna SHOT.png` opening it again."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest
from pyglet.window import key

from app.core.frame import read_png, write_png_atomic
from app.core.scene_io import scene_from_toml
from app.ui import screenshot as shot
from app.ui.session import LessonSession, TargetError
from app.ui.state import LessonDeck
from app.ui.views import orbit
from tests.ui.conftest import press_key, show, spot_scene, wait_until


def edited_scene(app):
    s = spot_scene()
    light = replace(s.lights[0], diffuse=(0.9, 0.7, 0.2, 1.0), spot_exponent=12.5)
    return replace(s, lights=(light,), camera=orbit(s.camera, 33.0, -7.0))


def test_a_view_screenshot_embeds_the_scene_and_reloads_equal(app):
    show(app, edited_scene(app), {"lights"})
    for view in ("gpu", "cpu", "diff"):
        path = app.screenshot(view, (96, 64)).result(timeout=30)
        rgba, text = read_png(path)
        assert rgba.shape == (64, 96, 4)
        assert text[shot.VIEW_KEY] == view
        assert scene_from_toml(text[shot.SCENE_KEY]) == app.session.scene
        scene, lesson_name, _ = shot.load(path)
        assert scene == app.session.scene
        if app.session.lesson is not None:
            assert lesson_name == app.session.lesson.path.name


def test_the_window_screenshot_is_the_window_with_the_scene(app):
    show(app, edited_scene(app), {"lights", "shading"})
    press_key(app, key.F12)  # F12: the window, read back at the end of the frame
    path = app.files.last_shot.result(timeout=30)
    rgba, text = read_png(path)
    assert rgba.shape == (720, 1280, 4)
    assert rgba[..., :3].std() > 10
    assert scene_from_toml(text[shot.SCENE_KEY]) == app.session.scene
    assert wait_until(app, lambda: str(path) in app.ui.status)


def test_screenshots_get_new_numbered_names_and_never_overwrite(tmp_path):
    rgba = np.zeros((4, 4, 4), np.uint8)
    a = shot.save(tmp_path, "x-gpu", rgba, {"k": "1"})
    b = shot.save(tmp_path, "x-gpu", rgba, {"k": "2"})
    assert (a.name, b.name) == ("x-gpu-001.png", "x-gpu-002.png")
    assert read_png(a)[1]["k"] == "1"
    # a name taken behind our back: the next free number, the other file untouched
    (tmp_path / "x-gpu-003.png").write_bytes(b"not ours")
    c = shot.save(tmp_path, "x-gpu", rgba, {})
    assert c.name == "x-gpu-004.png"
    assert (tmp_path / "x-gpu-003.png").read_bytes() == b"not ours"
    assert not list(tmp_path.glob(".*.tmp"))


def test_opening_a_screenshot_restores_its_scene(app, tmp_path):
    show(app, edited_scene(app), {"lights"})
    wanted = app.session.scene
    path = app.screenshot("gpu", (32, 32)).result(timeout=30)
    app.do("reset")  # (a lesson change keeps the edit now)
    assert app.session.scene != wanted
    app.session.open_target(str(path))
    assert app.session.scene == wanted


def test_a_png_without_a_scene_is_refused_with_one_line(tmp_path):
    p = write_png_atomic(tmp_path / "plain.png", np.zeros((2, 2, 4), np.uint8))
    session = LessonSession(LessonDeck([]))  # only the target logic: no window
    with pytest.raises(TargetError) as e:
        session.open_target(str(p))
    assert "argitasuna-scene" in str(e.value) and "\n" not in str(e.value)


def test_every_attenuation_0_saves_and_reopens(app):
    """Every attenuation 0 is a state GL allows (d = 1/0) and the sliders reach: its
    screenshot opens again, like any other."""
    s = spot_scene()
    light = replace(s.lights[0], constant_attenuation=0.0)
    show(app, replace(s, lights=(light,)), {"lights"})
    path = app.screenshot("gpu", (16, 16)).result(timeout=30)
    assert wait_until(app, lambda: str(path) in app.ui.status)
    assert shot.load(path)[0] == app.session.scene


def test_a_scene_that_would_not_reopen_is_named_when_saved():
    assert shot.reload_problem({shot.SCENE_KEY: "lights = [{ type = 'laser' }]"})
    assert shot.reload_problem(shot.metadata(spot_scene(), "gpu")) is None
