"""[[variants]] in lesson files: partial scenes merged like an exercise's target, validated the
same way, and reference_image putting them side by side."""

from __future__ import annotations

import copy

import numpy as np
import pytest

from app.analysis.reference import GAP, GAP_COLOR, panels, reference_image, side_by_side
from app.core.lesson import LessonError, Variant, parse_lesson

BASE = {
    "lesson": {"title": "Proba", "size": [16, 12]},
    "shading": {"model": "gouraud"},
    "lights": [{"type": "directional", "direction": [0, 0, 1]}],
    "objects": [
        {"mesh": "sphere", "mesh_params": {"segments": 8, "rings": 4},
         "material": {"base": "gold", "specular": [1, 1, 1]}},
        {"mesh": "cube", "translate": [1, 0, 0], "blend": {"src": "SRC_ALPHA"}},
    ],
}


def load(**extra):
    data = copy.deepcopy(BASE)
    data.update(copy.deepcopy(extra))
    return parse_lesson(data, "proba.toml", ".")


def test_no_variants_by_default():
    le = load()
    assert le.variants == ()
    assert panels(le) == [("Proba", "", le.scene)]


def test_variants_override_the_lessons_scene_like_an_exercise_target():
    le = load(variants=[
        {"label": "laua", "label_en": "flat", "shading": {"model": "flat"}},
        {"label": "berdina"},
        {"label": "argirik gabe", "lighting": False, "background": [1, 0, 0]},
        {"label": "objektuak", "objects": [{"material": {"shininess": 5}}, {"blend": False},
                                           {"mesh": "torus"}]},
        {"label": "argia", "lights": [{"type": "point", "position": [0, 1, 2]}]},
    ])
    flat, same, unlit, objs, point = le.variants
    assert isinstance(flat, Variant) and (flat.label, flat.label_en) == ("laua", "flat")
    assert flat.scene.shading.model == "flat" and le.scene.shading.model == "gouraud"
    assert same.scene == le.scene and same.label_en == ""
    assert not unlit.scene.lighting and unlit.scene.background == (1.0, 0.0, 0.0, 1.0)
    # a table merges key by key: the material keeps its base and colours, shininess replaced
    gold = le.scene.objects[0].material
    assert objs.scene.objects[0].material.shininess == 5 and gold.shininess == 51.2
    assert objs.scene.objects[0].material.diffuse == gold.diffuse
    assert objs.scene.objects[0].material.specular == (1, 1, 1, 1)
    assert objs.scene.objects[0].mesh_params == le.scene.objects[0].mesh_params
    assert objs.scene.objects[1].blend is None and objs.scene.objects[1].translate == (1, 0, 0)
    assert len(objs.scene.objects) == 3 and objs.scene.objects[2].mesh == "torus"
    # a light whose type changes starts afresh
    assert point.scene.lights[0].type == "point" and point.scene.lights[0].position == (0, 1, 2)
    # the lesson's own scene is untouched
    assert le.scene.objects[1].blend is not None


def test_a_material_table_over_a_material_name_starts_from_gl_defaults():
    data = copy.deepcopy(BASE)
    data["objects"][0]["material"] = "gold"
    data["variants"] = [{"label": "a", "objects": [{"material": {"shininess": 5}}]},
                        {"label": "b", "objects": [{"material": "brass"}]}]
    le = parse_lesson(data, "proba.toml", ".")
    assert le.variants[0].scene.objects[0].material.diffuse == (0.8, 0.8, 0.8, 1.0)
    assert le.variants[1].scene.objects[0].material.name == "brass"


def test_variant_and_exercise_target_merge_alike():
    over = {"objects": [{"material": {"diffuse": [0.2, 0.5, 0.8]}}], "fog": {"mode": "exp"}}
    match = {"kind": "match", "title": "t", "task": "x", "target": over,
             "solution": [{"key": "fog.mode", "value": "exp", "wrong": ["linear"]}]}
    le = load(variants=[{"label": "a", **over}], exercises=[match])
    assert le.variants[0].scene == le.exercises[0].target


@pytest.mark.parametrize(
    ("variants", "key_path", "reason"),
    [
        ([], "variants", "at least one"),
        ({"label": "x"}, "variants", "array of tables"),
        (["x"], "variants[0]", "table"),
        ([{}], "variants[0].label", "missing"),
        ([{"label": ""}], "variants[0].label", "empty"),
        ([{"label": 3}], "variants[0].label", "string"),
        ([{"label": "a", "label_en": False}], "variants[0].label_en", "string"),
        ([{"label": "a"}, {"label": "b", "title": "x"}], "variants[1].title", "unknown key"),
        ([{"label": "a", "lights": [{"spot_cutoff": 120}]}], "variants[0].lights[0].spot_cutoff",
         "spot"),
        ([{"label": "a", "objects": [{"material": "goldd"}]}], "variants[0].objects[0].material",
         "gold"),
        ([{"label": "a", "shading": {"model": "smooth"}}], "variants[0].shading.model",
         "must be one of"),
        ([{"label": "a", "scene": {"lecture_form": ["E9"]}}], "variants[0].scene.lecture_form[0]",
         "must be one of"),
        ([{"label": "a", "fog": {"density": -1}}], "variants[0].fog.density", ">= 0"),
    ],
)
def test_bad_variants_are_lesson_errors_naming_the_key_path(variants, key_path, reason):
    with pytest.raises(LessonError) as err:
        load(variants=variants)
    assert err.value.key_path == key_path, str(err.value)
    assert reason in str(err.value)
    assert str(err.value).startswith("proba.toml: ")


def test_side_by_side_puts_a_gap_between_panels():
    a = np.zeros((4, 3, 4), np.uint8)
    b = np.full((4, 2, 4), 7, np.uint8)
    out = side_by_side([a, b, a])
    assert out.shape == (4, 3 + GAP + 2 + GAP + 3, 4)
    assert (out[:, 3:3 + GAP] == GAP_COLOR).all()
    assert (out[:, 3 + GAP:5 + GAP] == 7).all()
    with pytest.raises(ValueError):
        side_by_side([a, np.zeros((5, 3, 4), np.uint8)])


def test_reference_image_renders_each_variant_at_the_lesson_size():
    le = load(variants=[{"label": "a"}, {"label": "b", "lighting": False}])
    img = reference_image(le)
    w, h = le.size
    assert img.shape == (h, 2 * w + GAP, 4) and img.dtype == np.uint8
    left, right = img[:, :w], img[:, w + GAP:]
    assert not np.array_equal(left, right)
    one = reference_image(load())
    assert np.array_equal(one, left)
    assert reference_image(le, opaque=True)[..., 3].min() == 255
