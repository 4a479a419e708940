"""Lesson files and the scene's TOML form: values, GL defaults, every error kind, round trips."""

from __future__ import annotations

import copy
import math
import pickle
import tomllib
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from app.core.exercise import MatchExercise
from app.core.lesson import (
    DEFAULT_SIZE,
    MISSING,
    Lesson,
    LessonError,
    load_lesson,
    parse_lesson,
)
from app.core.materials import classic_materials
from app.core.model import (
    BLEND_FACTORS,
    COLOR_MATERIAL_FACES,
    COLOR_MATERIAL_MODES,
    ERRATA,
    FOG_DISTANCES,
    FOG_MODES,
    INTERPOLATIONS,
    LIGHT_TYPES,
    SHADING_MODELS,
    SOURCE_ONLY_FACTORS,
    SPECULAR_MODELS,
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
    default_light,
)
from app.core.scene_io import (
    canonical_scene,
    dumps_toml,
    scene_from_dict,
    scene_from_toml,
    scene_to_dict,
    scene_to_toml,
)

DATA = Path(__file__).parent / "data" / "lessons"


def load(name: str) -> Lesson:
    return load_lesson(DATA / name)


def error_of(name: str) -> LessonError:
    with pytest.raises(LessonError) as info:
        load(name)
    return info.value


def assert_names(err: LessonError, file: str, key_path: str, value: str | None) -> str:
    msg = str(err)
    assert "\n" not in msg
    assert file in msg
    assert key_path in msg
    assert err.key_path.startswith(key_path) or key_path in err.key_path
    if value is not None:
        assert f"= {value}" in msg, msg
    return msg


MINIMAL = {"lesson": {"title": "Proba"}, "objects": [{"mesh": "sphere"}]}


def parse(data: dict, source: str = "proba.toml", base_dir: Path = DATA) -> Lesson:
    return parse_lesson(data, source, base_dir)


def parse_error(data: dict, source: str = "proba.toml", base_dir: Path = DATA) -> LessonError:
    with pytest.raises(LessonError) as info:
        parse(data, source, base_dir)
    return info.value


def with_(path: str, value, base: dict | None = None) -> dict:
    """A copy of `base` (MINIMAL) with `value` set at a dotted path; [i] in a path indexes
    a list (which must exist), a missing table is created."""
    d = copy.deepcopy(MINIMAL if base is None else base)
    node = d
    parts = path.replace("[", ".[").split(".")
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        key: int | str = int(part[1:-1]) if part.startswith("[") else part
        if last:
            node[key] = value
        else:
            if isinstance(key, str) and key not in node:
                node[key] = [] if parts[i + 1].startswith("[") else {}
            if isinstance(key, int) and key >= len(node):
                node.append({})
            node = node[key]
    return d


# --- good lessons --------------------------------------------------------------------------


def test_good_lesson_values():
    lesson = load("good.toml")
    assert lesson.slug == "good"
    assert lesson.path == (DATA / "good.toml").resolve()
    assert lesson.title == "Ispilu-isla"
    assert lesson.title_en == "Specular reflection"
    assert "ispilu" in lesson.text and "$(n \\cdot h)^m$" in lesson.text
    assert lesson.text_en == "Light reflects as in a mirror."
    assert lesson.formula == ("specular", "lighting")
    assert lesson.panels == ("shading", "lights", "material")
    assert lesson.size == (640, 480)
    s = lesson.scene
    assert s.background == (0.1, 0.1, 0.2, 1.0)  # alpha 1 added
    assert s.lecture_form == frozenset({"E1"})
    assert s.lighting is True
    assert s.camera == Camera(eye=(0, 1, 5), target=(0, 0, 0), up=(0, 1, 0), fov_y=40,
                              near=0.25, far=20)
    assert s.shading == Shading(model="phong", specular="phong", interpolation="screen")
    assert s.light_model == LightModel(ambient=(0.1, 0.1, 0.1, 1), local_viewer=True,
                                       two_side=True, separate_specular=False)
    spot, sun, bulb = s.lights
    assert spot.type == "spot" and spot.position == (2, 2, 2)
    assert spot.diffuse == (1, 0.9, 0.8, 1)
    assert spot.specular == (1, 1, 1, 1)  # GL_LIGHT0's default
    assert spot.ambient == (0, 0, 0, 1)
    assert (spot.spot_direction, spot.spot_exponent, spot.spot_cutoff) == ((-1, -1, -1), 10, 30)
    assert spot.attenuation == (1, 0.1, 0)
    assert sun.type == "directional" and sun.direction == (0, 1, 0)
    assert sun.specular == (0, 0, 0, 1)
    assert bulb.type == "point" and not bulb.enabled
    assert bulb.specular == (0, 0, 0, 1)  # GL_LIGHT2's default: black
    assert bulb.attenuation == (1, 0, 0.5)
    ball, tri = s.objects
    assert ball.name == "bola" and ball.mesh == "sphere"
    assert ball.params == {"segments": 16, "rings": 8}
    assert ball.mesh_params == (("rings", 8), ("segments", 16))  # sorted
    assert ball.scale == (1.5, 1.5, 1.5) and ball.rotate == (0, 30, 0)
    gold = classic_materials()["gold"]
    assert ball.material == gold and ball.material.name == "gold"
    assert ball.back_material == Material(
        ambient=gold.ambient, diffuse=(0.5, 0.1, 0.1, 1), specular=gold.specular,
        emission=gold.emission, shininess=gold.shininess, name="",
    )
    assert ball.blend is None and ball.color_material is None
    assert tri.mesh == "triangle" and tri.params == {"size": 2.0, "smooth": False}
    assert isinstance(tri.params["size"], float)
    assert tri.material == Material((0.1, 0.1, 0.1, 1), (0.2, 0.4, 0.8, 0.5), (1, 1, 1, 1),
                                    (0.1, 0, 0, 1), 64.0)
    assert tri.color == (1, 0, 0, 1)
    assert tri.color_material == ColorMaterial(face="front", mode="diffuse")
    assert tri.blend == Blend(src="SRC_ALPHA", dst="ONE_MINUS_SRC_ALPHA")
    assert tri.depth_mask is False and tri.depth_test is True
    assert s.fog == Fog(mode="linear", color=(0.5, 0.5, 0.5, 1), density=1.0, start=2, end=8,
                        distance="radial")


def test_good_lesson_exercise_target_overrides_the_scene():
    lesson = load("good.toml")
    (ex,) = lesson.exercises
    assert isinstance(ex, MatchExercise)
    assert ex.target_image is None
    assert ex.tolerance == 4 and ex.hints == ("Begiratu distirari.",)
    assert ex.explanation == "shininess = 12.8" and ex.scene == lesson.scene
    target = ex.target
    base = lesson.scene
    assert target.shading == replace_shading(base.shading, specular="blinn")
    assert target.objects[0].material.shininess == 12.8
    assert target.objects[0].material.diffuse == classic_materials()["gold"].diffuse
    assert target.objects[0].name == "bola"  # the rest of the entry is kept
    assert target.objects[1] == base.objects[1]
    assert target.lights == base.lights and target.fog == base.fog
    assert target.background == base.background


def replace_shading(s: Shading, **kw) -> Shading:
    from dataclasses import replace  # noqa: PLC0415

    return replace(s, **kw)


def test_minimal_lesson_is_all_gl_defaults():
    lesson = load("minimal.toml")
    assert lesson.scene == Scene()  # the model's defaults are GL's
    assert lesson.size == DEFAULT_SIZE == (512, 512)
    assert (lesson.title_en, lesson.text, lesson.text_en) == ("", "", "")
    assert lesson.formula == () and lesson.panels == () and lesson.exercises == ()
    assert lesson.scene.fog is None
    m = lesson.scene.objects[0].material
    assert (m.ambient, m.diffuse, m.specular, m.emission, m.shininess) == (
        (0.2, 0.2, 0.2, 1), (0.8, 0.8, 0.8, 1), (0, 0, 0, 1), (0, 0, 0, 1), 0)


def test_lights_take_per_index_gl_defaults():
    lights = [{"type": "point", "position": [0, 0, i], "ambient": [0.1, 0.1, 0.1]}
              for i in range(3)]
    s = parse({**MINIMAL, "lights": lights}).scene
    assert s.lights[0].diffuse == (1, 1, 1, 1) == s.lights[0].specular
    for i in (1, 2):
        assert s.lights[i].diffuse == default_light(i).diffuse == (0, 0, 0, 1)
        assert s.lights[i].specular == (0, 0, 0, 1)
    assert all(light.attenuation == (1, 0, 0) for light in s.lights)


def test_no_lights_and_default_lights():
    assert parse({**MINIMAL, "lights": []}).scene.lights == ()
    assert parse(MINIMAL).scene.lights == (Light(),)


def test_light_defaults_to_directional():
    s = parse(with_("lights", [{"direction": [1, 0, 0]}])).scene
    assert s.lights[0].type == "directional" and s.lights[0].direction == (1, 0, 0)


def test_scene_globals_may_sit_at_top_level_in_scene_or_in_lesson():
    for d in (
        {**MINIMAL, "background": [1, 0, 0], "lighting": False},
        {**MINIMAL, "scene": {"background": [1, 0, 0], "lighting": False}},
        with_("lesson.lighting", False, with_("lesson.background", [1, 0, 0])),
    ):
        s = parse(d).scene
        assert s.background == (1, 0, 0, 1) and s.lighting is False


def test_scene_global_given_twice():
    d = with_("lesson.background", [0, 0, 0], {**MINIMAL, "scene": {"background": [1, 1, 1]}})
    msg = assert_names(parse_error(d), "proba.toml", "lesson.background", "[0, 0, 0]")
    assert "scene.background" in msg


def test_blend_factor_names_are_case_insensitive_with_or_without_gl_prefix():
    for src, dst in (("gl_one", "GL_ZERO"), ("Src_Alpha", "one_minus_src_alpha"),
                     ("SRC_ALPHA_SATURATE", "ONE")):
        b = parse(with_("objects[0].blend", {"src": src, "dst": dst})).scene.objects[0].blend
        assert b.src in BLEND_FACTORS and b.dst in BLEND_FACTORS
        assert b.src == src.upper().removeprefix("GL_")


def test_blend_defaults_to_gl():
    assert parse(with_("objects[0].blend", {})).scene.objects[0].blend == Blend("ONE", "ZERO")


def test_color_material_defaults():
    o = parse(with_("objects[0].color_material", {})).scene.objects[0]
    assert o.color_material == ColorMaterial("front_and_back", "ambient_and_diffuse")


def test_material_base_without_changes_keeps_its_name():
    m = parse(with_("objects[0].material", {"base": "jade"})).scene.objects[0].material
    assert m == classic_materials()["jade"] and m.name == "jade"
    m = parse(with_("objects[0].material", {"base": "jade", "name": "nire jadea",
                                            "shininess": 3})).scene.objects[0].material
    assert m.name == "nire jadea" and m.shininess == 3.0


def test_explicitly_black_or_disabled_light_is_fine():
    lights = [{}, {"type": "point", "position": [1, 1, 1], "diffuse": [0, 0, 0]},
              {"type": "point", "position": [1, 1, 1], "enabled": False}]
    s = parse(with_("lights", lights)).scene
    assert len(s.lights) == 3


def test_spot_cutoff_edges():
    for c in (0, 90, 180, 45.5):
        d = with_("lights", [{"type": "spot", "position": [0, 1, 0], "spot_cutoff": c}])
        assert parse(d).scene.lights[0].spot_cutoff == c


def test_obj_mesh_is_resolved_relative_to_the_lesson(tmp_path):
    (tmp_path / "models").mkdir()
    obj = tmp_path / "models" / "kuboa.obj"
    obj.write_text("v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n")
    lesson_file = tmp_path / "obj.toml"
    lesson_file.write_text('[lesson]\ntitle = "OBJ"\n[[objects]]\nmesh = "models/kuboa.obj"\n'
                           "mesh_params = { smooth = false }\n")
    o = load_lesson(lesson_file).scene.objects[0]
    assert Path(o.mesh).is_absolute() and Path(o.mesh) == obj.resolve()
    assert o.params == {"smooth": False}
    # stored absolute: the scene reloads from anywhere
    assert scene_from_toml(scene_to_toml(load_lesson(lesson_file).scene)).objects[0] == o
    err = parse_error(with_("objects[0].mesh_params", {"segments": 3},
                            with_("objects[0].mesh", str(obj))))
    assert_names(err, "proba.toml", "objects[0].mesh_params.segments", "3")


def match(**kw) -> dict:
    """One match exercise of a lesson dict: [[exercises]] = [match(...)]."""
    return {"kind": "match", "title": "t", "task": "x", **kw}


def test_exercise_target_image(tmp_path):
    (tmp_path / "helburua.png").write_bytes(b"\x89PNG\r\n\x1a\n")
    d = {**MINIMAL, "exercises": [match(target_image="helburua.png", hints=["h"],
                                        explanation_en="a")]}
    (ex,) = parse(d, base_dir=tmp_path).exercises
    assert ex.target_image == (tmp_path / "helburua.png").resolve()
    assert ex.target is None and ex.tolerance == 3.0 and ex.hints == ("h",)
    assert ex.explanation_en == "a"
    err = parse_error({**MINIMAL, "exercises": [match(target_image="ez.png")]},
                      base_dir=tmp_path)
    assert_names(err, "proba.toml", "exercises[0].target_image", '"ez.png"')


def test_exercise_target_merging_rules():
    base = {
        "lesson": {"title": "Ariketa"},
        "lights": [{"type": "point", "position": [1, 2, 3], "linear_attenuation": 0.5}],
        "objects": [{"mesh": "sphere", "mesh_params": {"segments": 8},
                     "blend": {"src": "ONE", "dst": "ONE"}}],
        "fog": {"mode": "exp", "density": 0.5},
    }
    target = {
        "lights": [{"type": "directional", "direction": [0, 1, 0]}, {"diffuse": [1, 0, 0]}],
        "objects": [{"mesh": "triangle", "blend": False}],
        "fog": False,
        "background": [0, 0, 1],
    }
    sol = [{"key": "background", "value": [0, 0, 1], "wrong": [[0, 0, 0]]}]
    lesson = parse({**base, "exercises": [match(target=target, solution=sol)]})
    t = lesson.exercises[0].target
    assert t.lights[0] == Light(type="directional", direction=(0, 1, 0))  # type changed: afresh
    assert t.lights[1].diffuse == (1, 0, 0, 1) and t.lights[1].type == "directional"
    assert t.objects[0].mesh == "triangle" and t.objects[0].mesh_params == ()
    assert t.objects[0].blend is None and t.fog is None and t.background == (0, 0, 1, 1)
    assert lesson.scene.fog is not None and lesson.scene.objects[0].blend is not None


def test_load_accepts_str_paths_and_names_them_as_given(monkeypatch):
    monkeypatch.chdir(DATA.parent.parent)
    err = None
    try:
        load_lesson("data/lessons/bad-spot-cutoff.toml")
    except LessonError as e:
        err = e
    assert str(err) == (
        "data/lessons/bad-spot-cutoff.toml: lights[1].spot_cutoff = 120: "
        "must be in [0, 90] or exactly 180 (GL_SPOT_CUTOFF)"
    )
    assert (err.path, err.key_path, err.value) == (
        "data/lessons/bad-spot-cutoff.toml", "lights[1].spot_cutoff", 120)


# --- one test per error kind ---------------------------------------------------------------


def test_unknown_key_at_top_level():
    msg = assert_names(error_of("bad-unknown-top.toml"), "bad-unknown-top.toml", "camra", None)
    assert 'did you mean "camera"' in msg


def test_unknown_key_nested():
    err = error_of("bad-unknown-nested.toml")
    msg = assert_names(err, "bad-unknown-nested.toml", "lights[0].difuse", "[1, 1, 1]")
    assert 'did you mean "diffuse"' in msg


@pytest.mark.parametrize(
    "path, value, key_path",
    [
        ("lesson.titel", "x", "lesson.titel"),
        ("camera.fovy", 30, "camera.fovy"),
        ("shading.modle", "flat", "shading.modle"),
        ("light_model.local_viewr", True, "light_model.local_viewr"),
        ("objects[0].materal", "gold", "objects[0].materal"),
        ("objects[0].material", {"diffuse": [1, 1, 1], "shinyness": 3},
         "objects[0].material.shinyness"),
        ("objects[0].blend", {"src": "ONE", "dest": "ONE"}, "objects[0].blend.dest"),
        ("objects[0].color_material", {"fase": "front"}, "objects[0].color_material.fase"),
        ("fog", {"mode": "exp", "densty": 1}, "fog.densty"),
        ("scene", {"backgrond": [0, 0, 0]}, "scene.backgrond"),
        ("exercises", [match(target={}, tolerence=2)], "exercises[0].tolerence"),
        ("exercises", [match(target={"ligths": []})], "exercises[0].target.ligths"),
    ],
)
def test_unknown_keys_everywhere(path, value, key_path):
    err = parse_error(with_(path, value))
    assert_names(err, "proba.toml", key_path, None)
    assert "unknown key" in str(err) and "did you mean" in str(err)


def test_wrong_type_bool_is_not_a_number():
    err = error_of("bad-type-bool.toml")
    msg = assert_names(err, "bad-type-bool.toml", "lights[0].spot_exponent", "true")
    assert "must be a number, not a boolean" in msg


@pytest.mark.parametrize(
    "path, value, key_path, shown",
    [
        ("camera.eye", [0, 0, True], "camera.eye[2]", "true"),
        ("camera.eye", [0, 0], "camera.eye", "[0, 0]"),
        ("camera.eye", "0 0 4", "camera.eye", '"0 0 4"'),
        ("camera.near", "0.5", "camera.near", '"0.5"'),
        ("shading", "phong", "shading", '"phong"'),
        ("shading.model", 1, "shading.model", "1"),
        ("light_model.two_side", 1, "light_model.two_side", "1"),
        ("lights", {"type": "point"}, "lights", None),
        ("lights", [{"type": "point", "position": [1, 1, 1], "enabled": "yes"}],
         "lights[0].enabled", '"yes"'),
        ("objects", {"mesh": "sphere"}, "objects", None),
        ("objects[0].mesh", 3, "objects[0].mesh", "3"),
        ("objects[0].mesh_params", {"segments": 8.5}, "objects[0].mesh_params.segments", "8.5"),
        ("objects[0].mesh_params", {"segments": True}, "objects[0].mesh_params.segments", "true"),
        ("objects[0].mesh_params", {"radius": "1"}, "objects[0].mesh_params.radius", '"1"'),
        ("objects[0].mesh_params", {"smooth": 1}, "objects[0].mesh_params.smooth", "1"),
        ("objects[0].scale", True, "objects[0].scale", "true"),
        ("objects[0].material", 3, "objects[0].material", "3"),
        ("objects[0].color", [1, 1], "objects[0].color", "[1, 1]"),
        ("objects[0].color", [1, 1, 1, 1, 1], "objects[0].color", "[1, 1, 1, 1, 1]"),
        ("objects[0].depth_mask", "false", "objects[0].depth_mask", '"false"'),
        ("objects[0].name", 7, "objects[0].name", "7"),
        ("objects[0].blend", "SRC_ALPHA", "objects[0].blend", '"SRC_ALPHA"'),
        ("fog", "linear", "fog", '"linear"'),
        ("lecture_form", "E1", "lecture_form", '"E1"'),
        ("lighting", 0, "lighting", "0"),
        ("lesson.title", 5, "lesson.title", "5"),
        ("lesson.size", [512.0, 512], "lesson.size[0]", "512.0"),
        ("lesson.formula", "specular", "lesson.formula", '"specular"'),
        ("exercises", [match(target={}, tolerance=False)], "exercises[0].tolerance", "false"),
    ],
)
def test_wrong_types(path, value, key_path, shown):
    assert_names(parse_error(with_(path, value)), "proba.toml", key_path, shown)


SPOT = {"type": "spot", "position": [0, 2, 0], "spot_direction": [0, -1, 0]}
POINT = {"type": "point", "position": [0, 2, 0]}


@pytest.mark.parametrize(
    "path, value, key_path, shown, reason",
    [
        # material colours in [0, 1]
        ("objects[0].material", {"diffuse": [1.5, 0, 0]}, "objects[0].material.diffuse[0]",
         "1.5", "[0, 1] (GL_DIFFUSE)"),
        ("objects[0].material", {"ambient": [0, -0.1, 0]}, "objects[0].material.ambient[1]",
         "-0.1", "GL_AMBIENT"),
        ("objects[0].material", {"specular": [0, 0, 0, 2]}, "objects[0].material.specular[3]",
         "2", "GL_SPECULAR"),
        ("objects[0].back_material", {"emission": [0, 0, 1.01]},
         "objects[0].back_material.emission[2]", "1.01", "GL_EMISSION"),
        ("objects[0].color", [0, 0, 1.2], "objects[0].color[2]", "1.2", "[0, 1]"),
        ("background", [0, 0, -1], "background[2]", "-1", "[0, 1]"),
        ("fog", {"color": [2, 0, 0]}, "fog.color[0]", "2", "GL_FOG_COLOR"),
        # shininess and spot exponent in [0, 128]
        ("objects[0].material", {"shininess": 128.5}, "objects[0].material.shininess", "128.5",
         "[0, 128] (GL_SHININESS)"),
        ("objects[0].material", {"shininess": -1}, "objects[0].material.shininess", "-1",
         "[0, 128]"),
        ("lights", [{**SPOT, "spot_exponent": 129}], "lights[0].spot_exponent", "129",
         "[0, 128] (GL_SPOT_EXPONENT)"),
        ("lights", [{**SPOT, "spot_exponent": -0.5}], "lights[0].spot_exponent", "-0.5",
         "[0, 128]"),
        # spot cutoff in [0, 90] or 180
        ("lights", [{**SPOT, "spot_cutoff": 120}], "lights[0].spot_cutoff", "120",
         "[0, 90] or exactly 180 (GL_SPOT_CUTOFF)"),
        ("lights", [{**SPOT, "spot_cutoff": 90.5}], "lights[0].spot_cutoff", "90.5", "180"),
        ("lights", [{**SPOT, "spot_cutoff": -1}], "lights[0].spot_cutoff", "-1", "180"),
        ("lights", [{**SPOT, "spot_cutoff": 181}], "lights[0].spot_cutoff", "181", "180"),
        # light colours >= 0
        ("lights", [{**POINT, "diffuse": [-1, 0, 0]}], "lights[0].diffuse[0]", "-1",
         ">= 0 (GL_DIFFUSE)"),
        ("lights", [{**POINT, "ambient": [0, 0, 0, -0.5]}], "lights[0].ambient[3]", "-0.5",
         ">= 0"),
        ("light_model.ambient", [-0.2, 0, 0], "light_model.ambient[0]", "-0.2",
         "GL_LIGHT_MODEL_AMBIENT"),
        # attenuation >= 0
        ("lights", [{**POINT, "constant_attenuation": -1}], "lights[0].constant_attenuation",
         "-1", ">= 0 (GL_CONSTANT_ATTENUATION)"),
        ("lights", [{**SPOT, "linear_attenuation": -0.1}], "lights[0].linear_attenuation",
         "-0.1", "GL_LINEAR_ATTENUATION"),
        ("lights", [{**POINT, "quadratic_attenuation": -2}], "lights[0].quadratic_attenuation",
         "-2", "GL_QUADRATIC_ATTENUATION"),
        # fog density >= 0
        ("fog", {"density": -0.1}, "fog.density", "-0.1", ">= 0 (GL_FOG_DENSITY)"),
        # camera
        ("camera.near", 0, "camera.near", "0", "> 0"),
        ("camera.near", -1, "camera.near", "-1", "> 0"),
        ("camera.far", 0.4, "camera.far", "0.4", "> near (0.5)"),
        ("camera.far", 0.5, "camera.far", "0.5", "> near (0.5)"),
        ("camera.fov_y", 0, "camera.fov_y", "0", "(0, 180)"),
        ("camera.fov_y", 180, "camera.fov_y", "180", "(0, 180)"),
        ("camera.fov_y", -10, "camera.fov_y", "-10", "(0, 180)"),
        ("camera.target", [0, 0, 4], "camera.target", "[0.0, 0.0, 4.0]", "differ from eye"),
        ("camera.up", [0, 0, 2], "camera.up", "[0.0, 0.0, 2.0]", "parallel"),
        ("camera.up", [0, 0, 0], "camera.up", "[0.0, 0.0, 0.0]", "zero"),
        # the rest
        ("objects[0].scale", 0, "objects[0].scale", "0", "must not be 0"),
        ("objects[0].scale", [1, 0, 1], "objects[0].scale", "[1, 0, 1]", "must not be 0"),
        ("lights", [{**SPOT, "spot_direction": [0, 0, 0]}], "lights[0].spot_direction",
         "[0, 0, 0]", "zero vector"),
        ("lights", [{"direction": [0, 0, 0]}], "lights[0].direction", "[0, 0, 0]", "zero"),
        ("lesson.size", [0, 10], "lesson.size[0]", "0", "[1, 8192]"),
        ("lesson.size", [10, 10000], "lesson.size[1]", "10000", "[1, 8192]"),
        ("exercises", [match(target={}, tolerance=-1)], "exercises[0].tolerance", "-1",
         "[0, 255]"),
        ("objects", [], "objects", "[]", "at least one object"),
    ],
)
def test_range_errors(path, value, key_path, shown, reason):
    msg = assert_names(parse_error(with_(path, value)), "proba.toml", key_path, shown)
    assert reason in msg, msg


def test_range_error_in_a_classic_based_material_names_the_inline_key():
    err = parse_error(with_("objects[0].material", {"base": "gold", "diffuse": [0, 0, 9]}))
    assert_names(err, "proba.toml", "objects[0].material.diffuse[2]", "9")


@pytest.mark.parametrize("name, key_path, shown", [
    ("bad-nan.toml", "camera.fov_y", "nan"),
    ("bad-inf.toml", "lights[0].position[1]", "inf"),
])
def test_nan_and_inf_in_files(name, key_path, shown):
    msg = assert_names(error_of(name), name, key_path, shown)
    assert "finite" in msg


@pytest.mark.parametrize("path, value, key_path, shown", [
    ("objects[0].material", {"shininess": math.nan}, "objects[0].material.shininess", "nan"),
    ("objects[0].translate", [0, -math.inf, 0], "objects[0].translate[1]", "-inf"),
    ("objects[0].scale", math.inf, "objects[0].scale", "inf"),
    ("fog", {"start": math.nan}, "fog.start", "nan"),
    ("camera.far", math.inf, "camera.far", "inf"),
    ("lights", [{**POINT, "linear_attenuation": math.inf}], "lights[0].linear_attenuation", "inf"),
    ("objects[0].mesh_params", {"radius": math.nan}, "objects[0].mesh_params.radius", "nan"),
    ("objects[0].rotate", [10**400, 0, 0], "objects[0].rotate[0]", None),
])
def test_nan_and_inf_everywhere(path, value, key_path, shown):
    assert_names(parse_error(with_(path, value)), "proba.toml", key_path, shown)


def test_too_many_lights():
    msg = assert_names(error_of("bad-too-many-lights.toml"), "bad-too-many-lights.toml",
                       "lights", None)
    assert "9 lights" in msg and "at most 8" in msg


def test_eight_lights_are_fine():
    lights = [{**POINT, "diffuse": [0.1, 0.1, 0.1]} for _ in range(8)]
    assert len(parse(with_("lights", lights)).scene.lights) == 8


def test_no_objects():
    err = parse_error({"lesson": {"title": "Hutsa"}})
    assert_names(err, "proba.toml", "objects", None)
    assert "at least one" in str(err)


def test_unknown_mesh():
    msg = assert_names(error_of("bad-mesh.toml"), "bad-mesh.toml", "objects[0].mesh", '"shpere"')
    assert 'did you mean "sphere"' in msg


def test_unknown_mesh_lists_the_known_ones():
    msg = str(parse_error(with_("objects[0].mesh", "zzz")))
    assert '"sphere"' in msg and ".obj" in msg


def test_unknown_mesh_parameter():
    err = error_of("bad-mesh-param.toml")
    msg = assert_names(err, "bad-mesh-param.toml", "objects[0].mesh_params.segmnts", "12")
    assert 'did you mean "segments"' in msg


def test_mesh_builder_errors_are_wrapped():
    err = parse_error(with_("objects[0].mesh_params", {"segments": 2}))
    msg = assert_names(err, "proba.toml", "objects[0].mesh_params", "{ segments = 2 }")
    assert 'mesh "sphere" cannot be built' in msg and "segments" in msg


def test_bad_obj_content(tmp_path):
    (tmp_path / "txarra.obj").write_text("v 0 0 0\nv 1 0 0\nf 1 2 9\n")
    err = parse_error(with_("objects[0].mesh", "txarra.obj"), base_dir=tmp_path)
    msg = assert_names(err, "proba.toml", "objects[0].mesh", '"txarra.obj"')
    assert "cannot be read" in msg and "txarra.obj:3" in msg


def test_unknown_material():
    msg = assert_names(error_of("bad-material.toml"), "bad-material.toml", "objects[0].material",
                       '"gol"')
    assert 'did you mean "gold"' in msg


def test_unknown_base_material_and_display_names():
    err = parse_error(with_("objects[0].material", {"base": "silverr"}))
    assert_names(err, "proba.toml", "objects[0].material.base", '"silverr"')
    assert 'did you mean "silver"' in str(err)
    err = parse_error(with_("objects[0].back_material", "urrea"))
    assert_names(err, "proba.toml", "objects[0].back_material", '"urrea"')
    assert '"gold"' in str(err)


def test_unknown_blend_factor():
    err = error_of("bad-factor.toml")
    msg = assert_names(err, "bad-factor.toml", "objects[0].blend.src", '"SRC_ALHPA"')
    assert 'did you mean "SRC_ALPHA"' in msg


def test_src_alpha_saturate_as_dst():
    err = error_of("bad-saturate-dst.toml")
    msg = assert_names(err, "bad-saturate-dst.toml", "objects[0].blend.dst",
                       '"GL_SRC_ALPHA_SATURATE"')
    assert "source factor only" in msg


@pytest.mark.parametrize("path, value, key_path", [
    ("shading.model", "blin", "shading.model"),
    ("shading.specular", "Blinn", "shading.specular"),
    ("shading.interpolation", "linear", "shading.interpolation"),
    ("fog", {"mode": "exponential"}, "fog.mode"),
    ("fog", {"distance": "radius"}, "fog.distance"),
    ("lights", [{"type": "sun"}], "lights[0].type"),
    ("objects[0].color_material", {"face": "both"}, "objects[0].color_material.face"),
    ("objects[0].color_material", {"mode": "diffuse_and_ambient"},
     "objects[0].color_material.mode"),
    ("lecture_form", ["E1", "E9"], "lecture_form[1]"),
    ("lesson.panels", ["shading", "ligths"], "lesson.panels[1]"),
    ("lesson.formula", ["specullar"], "lesson.formula[0]"),
])
def test_unknown_enumerated_values(path, value, key_path):
    err = parse_error(with_(path, value))
    assert_names(err, "proba.toml", key_path, None)
    assert "must be one of" in str(err)


def test_bad_obj_path():
    err = error_of("bad-obj.toml")
    msg = assert_names(err, "bad-obj.toml", "objects[0].mesh", '"models/ez-dago.obj"')
    assert "no such OBJ file" in msg and str(DATA / "models" / "ez-dago.obj") in msg


def test_toml_syntax_error_names_file_line_and_column():
    err = error_of("bad-syntax.toml")
    msg = str(err)
    assert "bad-syntax.toml" in msg and "\n" not in msg
    assert (err.line, err.column) == (5, 3)
    assert "line 5, column 3" in msg and "invalid TOML" in msg


def test_toml_syntax_error_at_end_of_file(tmp_path):
    f = tmp_path / "bukaera.toml"
    f.write_text('[lesson]\ntitle = "x"\ntext = """never closed\n')
    err = pytest.raises(LessonError, load_lesson, f).value
    assert "bukaera.toml" in str(err) and err.line is not None


def test_unreadable_and_non_utf8_files(tmp_path):
    err = pytest.raises(LessonError, load_lesson, tmp_path / "ez-dago.toml").value
    assert "ez-dago.toml" in str(err) and "cannot read" in str(err)
    f = tmp_path / "latin1.toml"
    f.write_bytes(b'[lesson]\ntitle = "Ar\xe9"\n')
    err = pytest.raises(LessonError, load_lesson, f).value
    assert "latin1.toml" in str(err) and err.line == 2 and "UTF-8" in str(err)


def test_directional_light_with_position_hints_direction():
    err = error_of("bad-directional-position.toml")
    msg = assert_names(err, "bad-directional-position.toml", "lights[0].position", "[1, 1, 1]")
    assert "direction = [x, y, z]" in msg


def test_point_light_with_direction_hints_position():
    err = error_of("bad-point-direction.toml")
    msg = assert_names(err, "bad-point-direction.toml", "lights[0].direction", "[1, 1, 1]")
    assert "position = [x, y, z]" in msg


@pytest.mark.parametrize("light, key", [
    ({**POINT, "spot_cutoff": 30}, "spot_cutoff"),
    ({"type": "directional", "spot_direction": [0, 0, -1]}, "spot_direction"),
    ({"type": "directional", "linear_attenuation": 0.1}, "linear_attenuation"),
    ({"type": "spot", "direction": [0, 0, -1]}, "direction"),
])
def test_keys_a_light_type_ignores(light, key):
    err = parse_error(with_("lights", [light]))
    assert_names(err, "proba.toml", f"lights[0].{key}", None)
    assert "type = " in str(err) or "spot_direction" in str(err)


def test_black_light_explains_gl_defaults():
    err = error_of("bad-black-light.toml")
    msg = assert_names(err, "bad-black-light.toml", "lights[1]", None)
    assert "GL_LIGHT0" in msg and "black" in msg and "diffuse" in msg


def test_missing_lesson_table_and_title():
    err = parse_error({"objects": [{}]})
    assert_names(err, "proba.toml", "lesson", None)
    err = parse_error({"lesson": {"text": "x"}, "objects": [{}]})
    assert_names(err, "proba.toml", "lesson.title", None)
    err = parse_error(with_("lesson.title", "  "))
    assert_names(err, "proba.toml", "lesson.title", '"  "')


def test_exercise_needs_exactly_one_target():
    assert_names(parse_error({**MINIMAL, "exercises": [match()]}), "proba.toml",
                 "exercises[0]", None)
    err = parse_error({**MINIMAL, "exercises": [match(target={}, target_image="a.png")]})
    assert_names(err, "proba.toml", "exercises[0].target", None)


def test_exercise_target_errors_name_the_target_path():
    d = {**MINIMAL, "exercises": [match(target={"objects": [{"material": {"shininess": 300}}]})]}
    err = parse_error(d)
    assert_names(err, "proba.toml", "exercises[0].target.objects[0].material.shininess", "300")


def test_lesson_error_is_one_line_picklable_and_a_value_error():
    err = parse_error(with_("lesson.title", "a\nb", with_("objects[0].name", 3)))
    assert isinstance(err, ValueError)
    again = pickle.loads(pickle.dumps(err))
    assert str(again) == str(err) and again.key_path == err.key_path
    e = LessonError("x.toml", "a.b", MISSING, "multi\nline")
    assert str(e) == "x.toml: a.b: multi line"


# --- inputs at the edges (issue 12) -------------------------------------------------------


def test_numbers_beyond_a_gl_float_are_refused_naming_the_key():
    err = parse_error(with_("lights", [{"diffuse": [1e300, 1, 1]}]))
    assert_names(err, "proba.toml", "lights[0].diffuse[0]", "1e+300")
    assert "32-bit" in str(err)
    ok = parse(with_("lights", [{"diffuse": [3.4e38, 1, 1]}]))  # the largest GLfloat range
    assert ok.scene.lights[0].diffuse[0] == 3.4e38


def test_a_value_nested_too_deep_and_a_huge_integer_are_shown_short():
    deep: object = 1
    for _ in range(2000):  # deeper than Python's recursion limit
        deep = {"a": deep}
    err = parse_error(with_("background", deep))
    msg = assert_names(err, "proba.toml", "background", None)
    assert len(msg) < 300
    err = parse_error(with_("lesson.size", [10 ** 5000, 1]))
    assert "lesson.size[0] = <an integer of about 5000 digits>" in str(err)


def test_bom_long_integers_and_deep_nesting_in_the_text(tmp_path):
    text = '[lesson]\ntitle = "x"\n\n[[objects]]\nmesh = "sphere"\n'
    cases = {
        "bom.toml": ("\ufeff" + text, "line 1, column 1: the file starts with a UTF-8 "
                     "byte-order mark"),
        "int.toml": (text + "[camera]\nfov_y = " + "1" * 5000 + "\n",
                     "line 7, column 9: a number of 5000 digits: at most 4300"),
        "deep.toml": ("x = " + "[" * 40 + "]" * 40 + "\n" + text,
                      "x[0][0][0]"),
    }
    for name, (body, words) in cases.items():
        (tmp_path / name).write_text(body, encoding="utf-8")
        err = pytest.raises(LessonError, load_lesson, tmp_path / name).value
        assert str(err).startswith(f"{tmp_path / name}: ") and words in str(err), str(err)


def test_the_lesson_path_must_be_a_regular_file_of_bounded_size(tmp_path):
    import os  # noqa: PLC0415

    os.mkfifo(tmp_path / "pipe.toml")
    err = pytest.raises(LessonError, load_lesson, tmp_path / "pipe.toml").value
    assert str(err) == f"{tmp_path}/pipe.toml: not a regular file (a FIFO)"
    err = pytest.raises(LessonError, load_lesson, Path("/dev/zero")).value
    assert str(err) == "/dev/zero: not a regular file (a character device)"
    (tmp_path / "big.toml").write_bytes(b"#" * (2 << 20))
    err = pytest.raises(LessonError, load_lesson, tmp_path / "big.toml").value
    assert "2097152 bytes: a lesson file may have at most 1048576 bytes" in str(err)


def test_an_obj_link_keeps_its_name_and_a_folder_is_not_a_file(tmp_path):
    (tmp_path / "suzanne.data").write_bytes((DATA.parent / "pyramid.obj").read_bytes())
    (tmp_path / "good-link.obj").symlink_to("suzanne.data")
    lesson = parse(with_("objects", [{"mesh": "good-link.obj"}]), base_dir=tmp_path)
    assert lesson.scene.objects[0].mesh == (tmp_path / "good-link.obj").as_posix()
    (tmp_path / "dir.obj").mkdir()
    err = parse_error(with_("objects", [{"mesh": "dir.obj"}]), base_dir=tmp_path)
    assert str(err).endswith(f"not a regular file (a folder): {tmp_path}/dir.obj")


# --- nothing but LessonError escapes, nothing half-read comes back -------------------------

toml_scalars = st.one_of(
    st.booleans(),
    st.integers(-(2**63), 2**63 - 1),
    st.floats(),
    st.text(max_size=8),
    st.sampled_from(["sphere", "gold", "SRC_ALPHA", "spot", "point", "phong", "E1", "x.obj"]),
)
toml_values = st.recursive(
    toml_scalars,
    lambda inner: st.one_of(
        st.lists(inner, max_size=5),
        st.dictionaries(st.sampled_from(["type", "mesh", "src", "diffuse", "zz"]), inner,
                        max_size=3),
    ),
    max_leaves=8,
)


def _leaf_paths(node, prefix=()):
    yield prefix
    if isinstance(node, dict):
        for k, v in node.items():
            yield from _leaf_paths(v, (*prefix, k))
    elif isinstance(node, list):
        for i, v in enumerate(node):
            yield from _leaf_paths(v, (*prefix, i))


GOOD = tomllib.loads((DATA / "good.toml").read_text())
GOOD_PATHS = [p for p in _leaf_paths(GOOD) if p]


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    edits=st.lists(
        st.tuples(st.sampled_from(GOOD_PATHS), st.sampled_from(["set", "delete", "add"]),
                  toml_values),
        min_size=1,
        max_size=3,
    )
)
def test_mutated_lessons_raise_only_lesson_errors(edits):
    data = copy.deepcopy(GOOD)
    for path, op, value in edits:
        node = data
        try:
            for key in path[:-1]:
                node = node[key]
            last = path[-1]
            if op == "set":
                node[last] = value
            elif op == "delete":
                del node[last]
            elif isinstance(node, dict):
                node[f"{last}x"] = value
            else:
                node.append(value)
        except (KeyError, IndexError, TypeError, AttributeError):
            continue  # an earlier edit removed this path, or made its parent a scalar
    try:
        lesson = parse_lesson(data, "fuzz.toml", DATA)
    except LessonError as e:
        assert str(e).startswith("fuzz.toml: ") and "\n" not in str(e)
    else:
        assert isinstance(lesson, Lesson) and isinstance(lesson.scene, Scene)
        assert scene_from_toml(scene_to_toml(lesson.scene)) == lesson.scene


# --- scene_io ------------------------------------------------------------------------------


def _fixed_scenes() -> list[Scene]:
    good = load("good.toml")
    return [
        Scene(),
        good.scene,
        good.exercises[0].target,
        load("minimal.toml").scene,
        Scene(lights=(), lighting=False, fog=Fog(), lecture_form=frozenset(ERRATA)),
        Scene(
            lights=tuple(
                replace_light(default_light(i), type=LIGHT_TYPES[i % 3], position=(i, 1.5, -2),
                              direction=(0, 1, i), spot_cutoff=90.0, linear_attenuation=0.25)
                for i in range(8)
            ),
            objects=(
                Object(mesh="triangle", mesh_params=(("size", 0.1),), name='"quoted"\n\t\\ ñ',
                       material=Material(shininess=0.1 + 0.2, name="x\x7fy"),
                       back_material=Material(emission=(1e-300, 5e-324, 0.0, 1.0)),
                       color_material=ColorMaterial("back", "emission"),
                       blend=Blend("SRC_ALPHA_SATURATE", "ONE")),
                Object(scale=(-1.0, 2.0, 1e-5), rotate=(720.0, -45.0, 1e6)),
            ),
            fog=Fog(mode="exp2", density=0.0, start=5.0, end=5.0, distance="radial"),
            background=(1.0, 1.0, 1.0, 1.0),
        ),
    ]


def replace_light(light: Light, **kw) -> Light:
    from dataclasses import replace  # noqa: PLC0415

    return canonical_scene(Scene(lights=(replace(light, **kw),))).lights[0]


@pytest.mark.parametrize("index", range(6))
def test_round_trip_of_fixed_scenes(index):
    scene = _fixed_scenes()[index]
    d = scene_to_dict(scene)
    assert scene_from_dict(d) == scene
    text = scene_to_toml(scene)
    assert tomllib.loads(text) == d  # the emitter writes exactly the dict
    assert scene_from_toml(text) == scene
    assert scene_to_toml(scene_from_toml(text)) == text


def test_scene_dict_is_explicit_and_in_the_lesson_schema():
    d = scene_to_dict(Scene())
    assert set(d) == {"background", "lighting", "lecture_form", "camera", "shading",
                      "light_model", "lights", "objects"}
    assert set(d["camera"]) == {"eye", "target", "up", "fov_y", "near", "far"}
    assert set(d["lights"][0]) == {"type", "direction", "ambient", "diffuse", "specular",
                                   "enabled"}
    assert set(d["objects"][0]["material"]) == {"name", "ambient", "diffuse", "specular",
                                                "emission", "shininess"}
    spot = scene_to_dict(Scene(lights=(Light(type="spot"),)))["lights"][0]
    assert {"position", "spot_cutoff", "constant_attenuation"} <= set(spot)
    assert "direction" not in spot
    # a lesson file made of the scene's TOML plus a [lesson] table loads the same scene
    lesson = parse_lesson({"lesson": {"title": "x"}, **d}, "x.toml", DATA)
    assert lesson.scene == Scene()


def test_canonical_scene_drops_what_a_light_type_ignores():
    stale = Light(type="directional", position=(5.0, 5.0, 5.0), spot_cutoff=10.0,
                  linear_attenuation=2.0)
    scene = Scene(lights=(stale,), objects=(Object(mesh_params=(("segments", 8), ("rings", 4))),))
    back = scene_from_toml(scene_to_toml(scene))
    assert back != scene and back == canonical_scene(scene)
    assert back.lights[0] == Light(type="directional")
    assert back.objects[0].mesh_params == (("rings", 4), ("segments", 8))


def test_scene_from_dict_validates():
    d = scene_to_dict(Scene())
    d["lights"][0]["spot_cutoff"] = 120
    err = pytest.raises(LessonError, scene_from_dict, d).value
    assert str(err).startswith("<embedded>: lights[0].spot_cutoff = 120: ")
    err = pytest.raises(LessonError, scene_from_dict, {**d, "lesson": {}}, "shot.png").value
    assert str(err).startswith("shot.png: lesson = {}: unknown key")
    err = pytest.raises(LessonError, scene_from_dict, [1, 2]).value
    assert "must be a table" in str(err)
    err = pytest.raises(LessonError, scene_from_toml, "a = [1,", "shot.png").value
    assert err.line == 1 and "shot.png" in str(err)


def test_dumps_toml_quotes_odd_keys_and_escapes_strings():
    d = {"a b": "x\"y\\z\n\x00\x7f", "t": {"k.1": [1, 2.5, True], "i": {"q": "ü"}},
         "aot": [{"x": 1}, {"x": -0.0}], "empty": []}
    assert tomllib.loads(dumps_toml(d)) == d


# hypothesis: scenes over GL's valid ranges

def fin(lo: float, hi: float) -> st.SearchStrategy[float]:
    return st.floats(lo, hi, allow_nan=False, allow_infinity=False)


unit = fin(0.0, 1.0)
colors = st.tuples(unit, unit, unit, unit)
light_colors = st.tuples(*[fin(0.0, 1e3)] * 4)
coords = fin(-1e3, 1e3)
vecs = st.tuples(coords, coords, coords)
nonzero_vecs = vecs.filter(any)
materials = st.builds(Material, ambient=colors, diffuse=colors, specular=colors,
                      emission=colors, shininess=fin(0.0, 128.0), name=st.text(max_size=10))
attenuations = st.tuples(fin(0.0, 10.0), fin(0.0, 10.0), fin(0.0, 10.0)).filter(any)


@st.composite
def lights(draw) -> Light:
    kind = draw(st.sampled_from(LIGHT_TYPES))
    kw = {"type": kind, "ambient": draw(light_colors), "diffuse": draw(light_colors),
          "specular": draw(light_colors), "enabled": draw(st.booleans())}
    if kind == "directional":
        kw["direction"] = draw(nonzero_vecs)
    else:
        kw["position"] = draw(vecs)
        k0, k1, k2 = draw(attenuations)
        kw.update(constant_attenuation=k0, linear_attenuation=k1, quadratic_attenuation=k2)
    if kind == "spot":
        kw.update(spot_direction=draw(nonzero_vecs), spot_exponent=draw(fin(0.0, 128.0)),
                  spot_cutoff=draw(st.one_of(fin(0.0, 90.0), st.just(180.0))))
    return Light(**kw)


mesh_choices = st.one_of(
    st.tuples(st.just("sphere"), st.fixed_dictionaries({}, optional={
        "segments": st.integers(3, 10), "rings": st.integers(2, 6),
        "radius": fin(0.01, 10.0), "smooth": st.booleans()})),
    st.tuples(st.just("triangle"), st.fixed_dictionaries({}, optional={
        "size": fin(0.01, 10.0), "smooth": st.booleans()})),
)
scales = st.tuples(*[fin(-10.0, 10.0).filter(lambda x: abs(x) > 1e-6)] * 3)
factors = st.sampled_from(BLEND_FACTORS)
dst_factors = st.sampled_from([f for f in BLEND_FACTORS if f not in SOURCE_ONLY_FACTORS])


@st.composite
def objects(draw) -> Object:
    mesh, params = draw(mesh_choices)
    return Object(
        mesh=mesh,
        mesh_params=tuple(sorted(params.items())),
        translate=draw(vecs),
        rotate=draw(vecs),
        scale=draw(scales),
        material=draw(materials),
        back_material=draw(st.none() | materials),
        color=draw(colors),
        color_material=draw(st.none() | st.builds(ColorMaterial,
                                                   st.sampled_from(COLOR_MATERIAL_FACES),
                                                   st.sampled_from(COLOR_MATERIAL_MODES))),
        blend=draw(st.none() | st.builds(Blend, factors, dst_factors)),
        depth_mask=draw(st.booleans()),
        depth_test=draw(st.booleans()),
        name=draw(st.text(max_size=10)),
    )


@st.composite
def cameras(draw) -> Camera:
    eye, target, up = draw(vecs), draw(vecs), draw(nonzero_vecs)
    f = [t - e for t, e in zip(target, eye, strict=True)]
    lf, lu = math.hypot(*f), math.hypot(*up)
    assume(lf > 0)
    fn = [x / lf for x in f]
    un = [x / lu for x in up]
    cross = (fn[1] * un[2] - fn[2] * un[1], fn[2] * un[0] - fn[0] * un[2],
             fn[0] * un[1] - fn[1] * un[0])
    assume(math.hypot(*cross) > 1e-6)
    near = draw(fin(1e-4, 10.0))
    return Camera(eye=eye, target=target, up=up, fov_y=draw(fin(0.01, 179.99)), near=near,
                  far=near + draw(fin(1e-3, 1e4)))


scenes = st.builds(
    Scene,
    camera=cameras(),
    shading=st.builds(Shading, st.sampled_from(SHADING_MODELS), st.sampled_from(SPECULAR_MODELS),
                      st.sampled_from(INTERPOLATIONS)),
    light_model=st.builds(LightModel, light_colors, st.booleans(), st.booleans(), st.booleans()),
    lights=st.lists(lights(), max_size=8).map(tuple),
    objects=st.lists(objects(), min_size=1, max_size=3).map(tuple),
    fog=st.none() | st.builds(Fog, st.sampled_from(FOG_MODES), colors, fin(0.0, 100.0), coords,
                              coords, st.sampled_from(FOG_DISTANCES)),
    background=colors,
    lighting=st.booleans(),
    lecture_form=st.frozensets(st.sampled_from(sorted(ERRATA))),
)


@settings(max_examples=200, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(scene=scenes)
def test_round_trip_of_generated_scenes(scene):
    assert scene_from_dict(scene_to_dict(scene)) == scene
    assert scene_from_toml(scene_to_toml(scene)) == scene


def test_all_zero_attenuation_is_accepted_and_round_trips():
    # GL allows it (the renderers guard the division); a screenshot of it must reopen.
    from app.core.model import Light  # noqa: PLC0415

    scene = Scene(lights=(Light(type="point", position=(0.0, 1.0, 2.0), constant_attenuation=0.0),))
    assert scene_from_toml(scene_to_toml(scene)) == scene
