"""Sweeps from every numeric slider (issue 22 item 8): a vector's component (a light's
position, a spot's direction), the blend panel's alpha, with the size and the renderer
chosen in the dialog, and frame labels that do not say a word twice."""

from __future__ import annotations

import pytest
from PIL import Image
from pyglet.window import mouse

from app.core.model import ColorMaterial
from app.sweep import label_text, parse_set, sweep_from_toml
from app.ui.panels.sweep_dialog import key_path
from tests.ui.conftest import center, show, spot_scene
from tests.ui.test_sweep_dialog import click_at, wait_written


def test_every_numeric_slider_names_a_lesson_key_path():
    s = spot_scene()
    assert key_path("light0.position", s, component=1) == "lights[0].position[1]"
    assert key_path("light0.spot_direction", s, component=2) == "lights[0].spot_direction[2]"
    assert key_path("light0.direction", s) == "lights[0].direction[0]"
    assert key_path("light1.position", s) is None  # no such light
    assert key_path("blend.alpha", s, 1) == "objects[1].material.diffuse[3]"
    coloured = s.objects[1].__class__(**{**s.objects[1].__dict__,
                                         "color_material": ColorMaterial()})
    s2 = s.__class__(**{**s.__dict__, "objects": (s.objects[0], coloured)})
    assert key_path("blend.alpha", s2, 1) == "objects[1].color[3]"  # glColor's, as edited
    for wid in ("material.shininess", "light0.spot_exponent", "light0.spot_cutoff",
                "light0.constant_attenuation", "light0.linear_attenuation",
                "light0.quadratic_attenuation"):
        assert key_path(wid, s) is not None, wid


@pytest.mark.parametrize("key, en, eu", [
    ("lights[0].spot_cutoff", "cutoff angle s_cut = 30", "ebaketa-angelua s_cut = 30"),
    ("lights[0].position[1]", "position y = 30", "posizioa y = 30"),
    ("objects[0].material.diffuse[3]", "alpha A_s = 30", "alfa A_s = 30"),
    ("objects[0].material.shininess", "shininess m = 30", "distira m = 30"),
])
def test_frame_labels_say_each_word_once(key, en, eu):
    s = parse_set(f"{key}=0:1")
    assert label_text([s], [30], "en") == en
    if eu is not None:
        assert label_text([s], [30], "eu") == eu
    for lang in ("en", "eu"):
        words = label_text([s], [30], lang).split(" = ")[0].replace("-", " ").lower().split()
        assert len(words) == len(set(words)), words


def test_a_right_click_on_a_position_sweeps_one_component(app):
    show(app, spot_scene(), {"lights"})
    dialog = app.sweep_dialog
    click_at(app, *center(app, "light0.position"), mouse.RIGHT)
    assert dialog.menu_rect is not None
    x0, y0, x1, y1 = dialog.menu_rect
    click_at(app, (x0 + x1) / 2, app.window.height - (y0 + y1) / 2, mouse.LEFT)
    assert dialog.request is not None and dialog.request.key == "lights[0].position[0]"
    assert "sweep.component.y" in app.widgets.rects
    app.widgets.inject["sweep.component"] = "y"
    app.step(force=True)
    app.step(force=True)
    y = app.session.scene.lights[0].position[1]
    r = dialog.request
    assert r.key == "lights[0].position[1]" and r.start < y < r.end  # about its value
    app.widgets.inject["sweep.cancel"] = True
    app.step(force=True)
    assert dialog.request is None


def test_the_dialog_writes_at_the_size_and_with_the_renderer_chosen(app):
    show(app, spot_scene(), {"lights"})
    dialog = app.sweep_dialog
    dialog.open("light0.spot_direction", app.session.scene.lights[0].spot_direction,
                -1.0, 1.0)
    app.step(force=True)
    assert dialog.request.key == "lights[0].spot_direction[0]"
    app.widgets.inject.update({"sweep.frames": 3, "sweep.size": "512x512",
                               "sweep.renderer": "gpu", "sweep.format": "png"})
    app.step(force=True)
    app.widgets.inject["sweep.write"] = True
    app.step(force=True)
    wait_written(app, dialog, 120.0)
    assert dialog.error == "", dialog.error
    out = dialog.written
    with Image.open(out) as im:
        assert im.size == (512, 512) and im.n_frames == 3  # an animated PNG at that size
        about, sweep = sweep_from_toml(im.info["argitasuna-sweep"])
    assert about["size"] == [512, 512] and about["renderer"] == "gpu"
    assert len(sweep.values) == 3
