"""The GL code panel's text: the calls a student would type, short and faithful."""

from __future__ import annotations

from dataclasses import replace

from app.core.model import (
    Blend,
    Camera,
    ColorMaterial,
    Fog,
    Light,
    LightModel,
    Material,
    Object,
    Scene,
    Shading,
)
from app.fixed.glcode import build_calls, format_call, gl_calls

GOLD = Material(
    ambient=(0.24725, 0.1995, 0.0745, 1.0),
    diffuse=(0.75164, 0.60648, 0.22648, 1.0),
    specular=(0.628281, 0.555802, 0.366065, 1.0),
    shininess=51.2,
    name="gold",
)


def lesson_scene() -> Scene:
    return Scene(
        camera=Camera(eye=(0.0, 1.0, 5.0), fov_y=40.0, near=1.0, far=30.0),
        shading=Shading(model="flat"),
        lights=(
            Light(),
            Light(
                type="spot",
                position=(2.0, 2.0, 2.0),
                spot_direction=(-1.0, -1.0, -1.0),
                spot_cutoff=30.0,
                spot_exponent=10.0,
                linear_attenuation=0.1,
                enabled=False,
            ),
            Light(
                type="point",
                position=(-2.0, 1.0, 1.0),
                diffuse=(0.5, 0.5, 0.5, 1.0),
                quadratic_attenuation=0.05,
            ),
        ),
        objects=(
            Object(
                mesh="sphere",
                mesh_params=(("rings", 12), ("segments", 24)),
                material=GOLD,
                translate=(0.0, 0.5, 0.0),
                rotate=(0.0, 30.0, 0.0),
                scale=(1.0, 2.0, 1.0),
            ),
            Object(
                mesh="triangle",
                material=Material(diffuse=(0.2, 0.4, 0.8, 0.5)),
                blend=Blend("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA"),
                depth_mask=False,
            ),
        ),
        fog=Fog(mode="linear", color=(0.5, 0.5, 0.5, 1.0), start=2.0, end=8.0),
        background=(0.1, 0.1, 0.1, 1.0),
    )


def test_the_scene_as_c_calls():
    text = gl_calls(lesson_scene(), (640, 480))
    for expected in (
        "glViewport(0, 0, 640, 480);",
        "glClearColor(0.1f, 0.1f, 0.1f, 1.0f);",
        "gluPerspective(40.0, 1.33333, 1.0, 30.0);",
        "gluLookAt(0.0, 1.0, 5.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);",
        "glShadeModel(GL_FLAT);",
        "glEnable(GL_DEPTH_TEST);",
        "glEnable(GL_NORMALIZE);",
        "glEnable(GL_LIGHTING);",
        "glEnable(GL_LIGHT0);",
        "glLightfv(GL_LIGHT0, GL_POSITION, (GLfloat[]){0.0f, 0.0f, 1.0f, 0.0f});",
        "glLightfv(GL_LIGHT2, GL_POSITION, (GLfloat[]){-2.0f, 1.0f, 1.0f, 1.0f});",
        "glLightfv(GL_LIGHT2, GL_DIFFUSE, (GLfloat[]){0.5f, 0.5f, 0.5f, 1.0f});",
        "glLightfv(GL_LIGHT2, GL_SPECULAR, (GLfloat[]){1.0f, 1.0f, 1.0f, 1.0f});",
        "glLightf(GL_LIGHT2, GL_QUADRATIC_ATTENUATION, 0.05f);",
        "glEnable(GL_FOG);",
        "glFogi(GL_FOG_MODE, GL_LINEAR);",
        "glFogfv(GL_FOG_COLOR, (GLfloat[]){0.5f, 0.5f, 0.5f, 1.0f});",
        "glFogf(GL_FOG_START, 2.0f);",
        "glFogf(GL_FOG_END, 8.0f);",
        "glMaterialfv(GL_FRONT, GL_DIFFUSE, (GLfloat[]){0.75164f, 0.60648f, 0.22648f, 1.0f});",
        "glMaterialf(GL_FRONT, GL_SHININESS, 51.2f);",
        "glPushMatrix();",
        "    glTranslatef(0.0f, 0.5f, 0.0f);",
        "    glRotatef(30.0f, 0.0f, 1.0f, 0.0f);",
        "    glScalef(1.0f, 2.0f, 1.0f);",
        "    glDrawElements(GL_TRIANGLES, 1584, GL_UNSIGNED_INT, sphere_12_24);",
        "glPopMatrix();",
        "glEnable(GL_BLEND);",
        "glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);",
        "glDepthMask(GL_FALSE);",
        "glDepthMask(GL_TRUE);",
        "glDisable(GL_BLEND);",
    ):
        assert expected in text.splitlines(), f"missing {expected!r} in:\n{text}"
    # the order of the lecture's transparency recipe
    lines = text.splitlines()
    assert lines.index("glEnable(GL_BLEND);") < lines.index("glDepthMask(GL_FALSE);")
    assert lines.index("glDepthMask(GL_FALSE);") < lines.index("glDepthMask(GL_TRUE);")


def test_only_enabled_lights_are_listed():
    text = gl_calls(lesson_scene())
    assert "GL_LIGHT0" in text and "GL_LIGHT2" in text
    assert "GL_LIGHT1" not in text, text


def test_gl_defaults_are_left_out():
    text = gl_calls(Scene())
    assert "glMaterial" not in text  # the default material
    assert "GL_DIFFUSE" not in text and "GL_SPOT" not in text  # LIGHT0's defaults
    assert "glFog" not in text and "glBlendFunc" not in text and "glDepthMask" not in text
    assert "glClearColor" not in text and "glTranslatef" not in text
    assert "glLoadMatrixd" not in text  # the renderer's own way of loading the matrices
    assert "gluPerspective(45.0, (GLdouble)width / height, 0.5, 50.0);" in text
    assert len(text.splitlines()) < 20, text


def test_a_second_object_with_the_same_state_repeats_nothing():
    obj = Object(
        mesh="triangle",
        material=Material(diffuse=(0.1, 0.2, 0.3, 1.0)),
        blend=Blend("SRC_ALPHA", "ONE"),
    )
    text = gl_calls(Scene(objects=(obj, obj)))
    assert text.count("glMaterialfv(GL_FRONT, GL_DIFFUSE") == 1
    assert text.count("glBlendFunc(GL_SRC_ALPHA, GL_ONE);") == 1
    assert text.count("glDrawElements") == 2


def test_colour_material_is_written_as_in_the_lecture():
    obj = Object(
        mesh="triangle",
        color=(0.2, 0.5, 0.8, 1.0),
        color_material=ColorMaterial(face="front", mode="diffuse"),
    )
    lines = gl_calls(Scene(objects=(obj,))).splitlines()
    i = lines.index("glColorMaterial(GL_FRONT, GL_DIFFUSE);")
    assert lines[i + 1] == "glColor4f(0.2f, 0.5f, 0.8f, 1.0f);"
    assert lines[i + 2] == "glEnable(GL_COLOR_MATERIAL);"
    assert not any(line.startswith("glMaterialfv(GL_FRONT, GL_DIFFUSE") for line in lines)


def test_unlit_scene_sets_glcolor_and_no_lights():
    text = gl_calls(Scene(lighting=False, objects=(Object(color=(1.0, 0.0, 0.0, 1.0)),)))
    assert "glColor4f(1.0f, 0.0f, 0.0f, 1.0f);" in text
    assert "GL_LIGHT" not in text and "glMaterial" not in text


def test_light_model_switches_are_written_when_on():
    scene = Scene(
        light_model=LightModel(
            ambient=(0.0, 0.0, 0.0, 1.0), local_viewer=True, two_side=True, separate_specular=True
        )
    )
    text = gl_calls(scene)
    assert "glLightModelfv(GL_LIGHT_MODEL_AMBIENT, (GLfloat[]){0.0f, 0.0f, 0.0f, 1.0f});" in text
    assert "glLightModeli(GL_LIGHT_MODEL_LOCAL_VIEWER, GL_TRUE);" in text
    assert "glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);" in text
    assert "glLightModeli(GL_LIGHT_MODEL_COLOR_CONTROL, GL_SEPARATE_SPECULAR_COLOR);" in text


def test_the_text_is_the_renderers_call_list():
    # One list drives both: every shown call that the renderer also runs is printed as is,
    # and the shown-only calls are the camera and transform helpers and comments.
    calls = build_calls(lesson_scene(), (64, 64)).calls
    text = gl_calls(lesson_scene(), (64, 64))
    printed = [line.strip() for line in text.splitlines()]
    shown = [format_call(c) for c in calls if c.shown]
    assert printed == shown
    shown_only = {c.name for c in calls if c.shown and not c.run}
    assert shown_only <= {
        "//",
        "glLoadIdentity",
        "gluPerspective",
        "gluLookAt",
        "glTranslatef",
        "glRotatef",
        "glScalef",
    }
    assert {c.name for c in calls if c.run and not c.shown} <= {
        "glLoadMatrixd",
        "glDepthMask",
        "glDepthFunc",
        "glDisable",
        "glEnable",
        "glLightfv",
        "glLightf",
        "glLightModeli",
        "glLightModelfv",
        "glMaterialfv",
        "glMaterialf",
        "glFogi",
        "glFogf",
        "glClearColor",
        "glColor4f",
        "glBlendFunc",
    }


def test_what_the_fixed_function_cannot_draw_is_said_beside_the_calls():
    """Under Phong, Phong's r.v or screen-linear interpolation the panel still shows
    glShadeModel(GL_SMOOTH); a comment says what those calls draw instead (issue 20)."""
    base = lesson_scene()
    plain = gl_calls(replace(base, shading=Shading(model="gouraud")))
    assert "not in the fixed function" not in plain
    phong = gl_calls(replace(base, shading=Shading(model="phong", specular="phong",
                                                   interpolation="screen")))
    lines = phong.splitlines()
    shade = lines.index("glShadeModel(GL_SMOOTH);")
    comments = lines[shade + 1:shade + 4]
    assert [c.startswith("/* ") for c in comments] == [True] * 3
    assert "GL_SMOOTH is Gouraud" in comments[0]
    assert "(n.h)^m" in comments[1]
    assert "perspective-correct" in comments[2]


def test_face_normals_name_a_mesh_of_their_own():
    """mesh_params.smooth = false draws other vertices and normals than the smooth mesh:
    the call names them apart (lesson 04b's first two pictures printed the same line)."""
    obj = Object(mesh="icosphere", mesh_params=(("subdivisions", 1),))
    flat = replace(obj, mesh_params=(("smooth", False), ("subdivisions", 1)))
    smooth_text = gl_calls(Scene(objects=(obj,)))
    faceted_text = gl_calls(Scene(objects=(flat,)))
    assert "icosphere_1);" in smooth_text and "icosphere_1_faceted);" in faceted_text
