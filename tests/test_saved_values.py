"""A saved lesson's numbers (issue 21 item 6): each float written as the shortest decimal
that reads back to the same float32 (`spot_cutoff = 50.9`, not 50.900001525878906, what a
slider's float32 50.9 is as a float64), while the scene a PNG embeds stays exact."""

from __future__ import annotations

import tomllib
from dataclasses import replace
from pathlib import Path

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from app.core.lesson import load_lesson
from app.core.scene_io import dumps_toml, scene_from_toml, scene_to_toml
from app.ui.files import lesson_toml

ROOT = Path(__file__).resolve().parent.parent
L11 = ROOT / "lessons" / "11-argi-fokua.toml"


def slider(x: float) -> float:
    """What an imgui slider hands back for x: a float32, widened."""
    return float(np.float32(x))


def test_ctrl_s_writes_the_slider_value_as_the_lecturer_typed_it(tmp_path):
    lesson = load_lesson(L11)
    light = replace(lesson.scene.lights[0], spot_cutoff=slider(50.9),
                    spot_exponent=slider(0.3))
    scene = replace(lesson.scene, lights=(light, *lesson.scene.lights[1:]))
    assert scene.lights[0].spot_cutoff == 50.900001525878906
    text = lesson_toml(scene, lesson)  # the viewer's Ctrl+S writer
    assert "spot_cutoff = 50.9\n" in text and "spot_exponent = 0.3\n" in text
    assert "50.900001525878906" not in text and "0.30000001192092896" not in text
    saved = tmp_path / "saved.toml"
    saved.write_text(text, encoding="utf-8")
    again = load_lesson(saved).scene
    assert np.float32(again.lights[0].spot_cutoff) == np.float32(50.9)  # what GL is given
    # every other value of the scene reads back to the same float32 too
    a, b = tomllib.loads(scene_to_toml(scene)), tomllib.loads(scene_to_toml(again))
    assert np.array_equal(np.float32(_floats(a)), np.float32(_floats(b)))


def _floats(v) -> list[float]:
    if isinstance(v, float):
        return [v]
    if isinstance(v, dict):
        return [x for k in sorted(v) for x in _floats(v[k])]
    if isinstance(v, list):
        return [x for item in v for x in _floats(item)]
    return []


def test_a_pngs_scene_is_still_exact():
    lesson = load_lesson(L11)
    light = replace(lesson.scene.lights[0], spot_cutoff=slider(50.9))
    scene = replace(lesson.scene, lights=(light,))
    text = scene_to_toml(scene)
    assert "spot_cutoff = 50.900001525878906" in text
    assert scene_from_toml(text) == scene


finite32 = st.floats(width=32, allow_nan=False, allow_infinity=False)


@given(finite32)
def test_the_decimal_is_the_shortest_that_reads_back_to_the_float32(x):
    text = dumps_toml({"v": x})
    written = text.split(" = ", 1)[1].strip()
    back = tomllib.loads(text)["v"]
    assert np.float32(back) == np.float32(x)
    mantissa = written.lower().split("e")[0].replace("-", "").replace(".", "")
    digits = len(mantissa.strip("0")) or 1  # significant digits
    for fewer in range(1, digits):  # no decimal with fewer significant digits reads back to it
        with np.errstate(over="ignore"):  # 4e+38, rounded up from float32's largest, is inf
            assert np.float32(float(f"{x:.{fewer}g}")) != np.float32(x), (written, fewer)


def test_integers_and_booleans_stay_what_they_are():
    text = dumps_toml({"a": 3, "b": True, "c": [1.5, 2], "t": {"x": slider(0.1)}})
    assert tomllib.loads(text) == {"a": 3, "b": True, "c": [1.5, 2], "t": {"x": 0.1}}
