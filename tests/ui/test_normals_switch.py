"""The shading panel's normals switch (lesson 04b, issue 20): the selected object's own vertex
normals or its faces' normals, by a real click, undoable, and drawn as lesson 04b's
pictures show it."""

from __future__ import annotations

import numpy as np
from pyglet.window import key

from app.cli import resolve_lesson
from app.core.lesson import load_lesson
from tests.ui.conftest import click, press_key, show


def test_a_click_gives_the_selected_object_face_normals_and_ctrl_z_takes_them_back(app):
    le = load_lesson(resolve_lesson("04b"))
    averaged, face = le.variants[1].scene, le.variants[0].scene  # the icosphere both ways
    show(app, averaged, {"shading"})
    assert app.widgets.values["shading.normals"] == "vertex"
    click(app, "shading.normals.face")
    assert app.session.scene == face, "the face-normal icosphere is lesson 04b's first picture"
    assert app.widgets.values["shading.normals"] == "face"
    app.step()
    app.step()
    assert app.views.gpu.scene is app.session.scene
    click(app, "shading.normals.vertex")
    assert app.session.scene == averaged  # no `smooth` left behind: the mesh's own normals again
    press_key(app, key.Z, key.MOD_CTRL)
    assert app.session.scene == face
    press_key(app, key.Z, key.MOD_CTRL)
    assert app.session.scene == averaged


def test_the_switch_on_the_obj_cube_is_the_24_vertex_cube(app):
    from app.renderers import make_renderer  # noqa: PLC0415

    le = load_lesson(resolve_lesson("04b"))
    round_cube, face_cube = le.variants[3].scene, le.variants[2].scene
    show(app, round_cube, {"shading"})
    click(app, "shading.normals.face")
    assert dict(app.session.scene.objects[0].mesh_params) == {"smooth": False}
    cpu = make_renderer("cpu")
    a = cpu.render(app.session.scene, le.size).rgba8.astype(int)
    b = cpu.render(face_cube, le.size).rgba8.astype(int)
    assert np.abs(a - b).max() <= 1
