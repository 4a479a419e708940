"""[[exercises]] in a lesson file: parsed strictly, each mistake one line naming the file, the
key path and what is allowed (like the rest of the loader); the quantity names, answers and
--set values."""

from __future__ import annotations

import copy

import pytest

from app.core import exercise as exm
from app.core.lesson import LessonError, parse_lesson

BASE = {"lesson": {"title": "Proba", "size": [64, 48]}, "objects": [{"mesh": "sphere"}],
        "variants": [{"label": "a"}, {"label": "b", "shading": {"model": "phong"}}]}
PREDICT = {"kind": "predict", "title": "t", "task": "x", "pixel": [10, 20], "quantity": "rgb",
           "tolerance": 0.01}
CHOOSE = {"kind": "choose", "title": "t", "task": "x",
          "options": [{"label": "a", "explanation": "ea", "correct": True},
                      {"label": "b", "explanation": "eb"}]}
MATCH = {"kind": "match", "title": "t", "task": "x", "target": {"shading": {"model": "flat"}},
         "solution": [{"key": "shading.model", "value": "flat", "wrong": ["gouraud"]}]}


def parse(*exercises):
    d = copy.deepcopy(BASE)
    d["exercises"] = list(exercises)
    return parse_lesson(d, "proba.toml", ".")


def error(*exercises) -> str:
    with pytest.raises(LessonError) as e:
        parse(*exercises)
    msg = str(e.value)
    assert "\n" not in msg and msg.startswith("proba.toml: ")
    return msg


def test_the_three_kinds_parse():
    m, p, c = parse(MATCH, PREDICT, {**CHOOSE, "variant": 1}).exercises
    assert (m.number, p.number, c.number) == (1, 2, 3)
    assert isinstance(m, exm.MatchExercise) and m.target.shading.model == "flat"
    assert m.solution[0].set_text == "shading.model=flat"
    assert isinstance(p, exm.PredictExercise) and p.pixel == (10, 20) and p.size == (64, 48)
    assert isinstance(c, exm.ChooseExercise) and c.right == (1,)
    assert c.scene.shading.model == "phong"  # the variant it names


def test_a_target_merges_onto_the_lessons_scene_not_the_variant():
    ex = parse({**MATCH, "variant": 1, "target": {"background": [0, 0, 1]}}).exercises[0]
    assert ex.scene.shading.model == "phong" and ex.target.shading.model == "gouraud"


@pytest.mark.parametrize("change, where, words", [
    ({"quantity": "light.d"}, "exercises[0].quantity", "light[0].d"),
    ({"quantity": "fog.zz"}, "exercises[0].quantity", "not a quantity"),
    ({"quantity": "fog.f.r"}, "exercises[0].quantity", "one number"),
    ({"pixel": [64, 0]}, "exercises[0].pixel = [64, 0]", "outside the lesson's 64x48"),
    ({"pixel": [1, 2, 3]}, "exercises[0].pixel", "[x, y]"),
    ({"tolerance": 0}, "exercises[0].tolerance = 0", "> 0"),
    ({"given": ["fog.q"]}, "exercises[0].given[0]", "not a quantity"),
    ({"given_keys": ["fog..density"]}, "exercises[0].given_keys[0]", "not a key path"),
    ({"options": []}, "exercises[0].options", "choose exercise"),
    ({"solution": []}, "exercises[0].solution", "match exercise"),
    ({"hints": ["a"], "hints_en": ["a", "b"]}, "exercises[0].hints_en", "both"),
    ({"variant": 5}, "exercises[0].variant = 5", "0..1"),
    ({"scene": {"shadng": {}}}, "exercises[0].scene.shadng", "unknown key"),
    ({"title": " "}, "exercises[0].title", "empty"),
])
def test_predict_errors_are_one_line(change, where, words):
    msg = error({**PREDICT, **change})
    assert where in msg and words in msg, msg


@pytest.mark.parametrize("exercise, where, words", [
    ({**CHOOSE, "options": [{"label": "a", "explanation": "e"}]}, "exercises[0].options",
     "at least two"),
    ({**CHOOSE, "options": [{"label": "a", "explanation": "e"}, {"label": "b",
                                                                  "explanation": "e"}]},
     "exercises[0].options", "no option has correct = true"),
    ({**CHOOSE, "options": [{"label": "a", "correct": True}, {"label": "b",
                                                              "explanation": "e"}]},
     "exercises[0].options[0].explanation", "says why"),
    ({**MATCH, "solution": [{"key": "shading.model", "value": "flat"}]},
     "exercises[0].solution[0]", "step = "),
    ({**MATCH, "solution": [{"key": "x..y", "value": 1, "step": 1}]},
     "exercises[0].solution[0].key", "not a key path"),
    ({**MATCH, "solution": [{"key": "shading.model", "value": "flat", "step": 1}]},
     "exercises[0].solution[0].step", "only a number"),
    ({k: v for k, v in MATCH.items() if k != "solution"}, "exercises[0].solution",
     "missing"),
    ({k: v for k, v in MATCH.items() if k != "target"}, "exercises[0]", "target"),
    ({**MATCH, "kind": "quiz"}, "exercises[0].kind", '"match", "predict", "choose"'),
    ({"title": "t", "task": "x"}, "exercises[0].kind", "missing"),
])
def test_match_and_choose_errors_are_one_line(exercise, where, words):
    msg = error(exercise)
    assert where in msg and words in msg, msg


def test_the_single_exercise_table_of_before_says_what_it_became():
    d = copy.deepcopy(BASE)
    d["exercise"] = {"target": {}}
    with pytest.raises(LessonError, match=r"now \[\[exercises\]\]"):
        parse_lesson(d, "proba.toml", ".")


def test_given_keys_take_the_lectures_symbols():
    ex = parse({**PREDICT, "given_keys": ["lights[0].spot_exponent", "fog.density",
                                          "objects[0].material.ambient",
                                          {"key": "camera.eye", "symbol": "E"}]}).exercises[0]
    assert [g.symbol for g in ex.given] == ["s_exp", "λ", "m_amb", "E"]


@pytest.mark.parametrize("text, base, light, comp, length", [
    ("rgb", "rgb", None, None, False),
    ("fog.z", "fog.z", None, None, False),
    ("light[2].c_spot", "light.c_spot", 2, None, False),
    ("scanline.Ip.g", "scanline.Ip", None, 1, False),
    ("lighting.n.length", "lighting.n", None, None, True),
    ("light[0].l.z", "light.l", 0, 2, False),
])
def test_quantities(text, base, light, comp, length):
    q = exm.parse_quantity(text)
    assert (q.base, q.light, q.component, q.length) == (base, light, comp, length)
    assert q.shape == ("scalar" if comp is not None or length or q.info.shape == "scalar"
                       else "triple")


@pytest.mark.parametrize("text, count, values", [
    ("0.25", 1, (0.25,)), ("0.2, 0.5, 0.8", 3, (0.2, 0.5, 0.8)),
    ("(0.2 0.5 0.8)", 3, (0.2, 0.5, 0.8)), ("[1,2,3]", 3, (1, 2, 3)), ("-1e-3", 1, (-0.001,)),
])
def test_answers_read(text, count, values):
    assert exm.parse_numbers(text, count) == values


@pytest.mark.parametrize("text, count, words", [
    ("", 1, "expected a number"), ("abc", 1, "not a number"), ("0.1, 0.2", 3, "2 numbers"),
    ("0,2, 0,5, 0,8", 3, "not 0,25"), ("nan", 1, "not a number"),
])
def test_bad_answers_say_what_is_expected(text, count, words):
    with pytest.raises(exm.AnswerError, match=words):
        exm.parse_numbers(text, count)


@pytest.mark.parametrize("text, key, value", [
    ("objects[0].material.shininess=40", "objects[0].material.shininess", 40),
    ("shading.model=phong", "shading.model", "phong"),
    ("objects[0].material.diffuse=[0.2, 0.5, 0.8]", "objects[0].material.diffuse",
     [0.2, 0.5, 0.8]),
    ("objects[1].depth_mask=false", "objects[1].depth_mask", False),
    ("objects=[0,1,3,2]", "objects", [0, 1, 3, 2]),
])
def test_assignments(text, key, value):
    assert exm.parse_assignment(text) == (key, value)


@pytest.mark.parametrize("text, words", [
    ("shininess", "KEY=VALUE"), ("a..b=1", "not a key path"), ("fog.density=", "no value"),
    ("fog.density=1 2", "not a value"),
])
def test_bad_assignments(text, words):
    with pytest.raises(exm.AnswerError, match=words):
        exm.parse_assignment(text)
