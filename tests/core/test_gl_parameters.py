"""One table of the scalar GL parameters (core/model.py GL_PARAMETERS, issue 23): the loader
checks against it, the fixed renderer's call list clamps to it, the sliders run over it and
sweeps label with its symbols; a change of the table reaches each of them."""

from __future__ import annotations

import math

import pytest

from app.core.lesson import LessonError, parse_scene
from app.core.model import GL_PARAMETERS, NO_CONE, GLParameter, Light, Material, Object, Scene
from app.fixed.glcode import build_calls
from app.sweep import label_text, parse_set
from app.ui.panels import fog as fog_panel
from app.ui.panels import lights as lights_panel
from app.ui.panels import material as material_panel

# where each parameter lives in a lesson's scene, and a valid rest of its table
WHERE = {
    "shininess": ("objects", {"mesh": "sphere", "material": {}}, "material"),
    "spot_exponent": ("lights", {"type": "spot", "position": [0, 0, 2]}, None),
    "spot_cutoff": ("lights", {"type": "spot", "position": [0, 0, 2]}, None),
    "constant_attenuation": ("lights", {"type": "point", "position": [0, 0, 2]}, None),
    "linear_attenuation": ("lights", {"type": "point", "position": [0, 0, 2]}, None),
    "quadratic_attenuation": ("lights", {"type": "point", "position": [0, 0, 2]}, None),
    "density": ("fog", {}, None),
    "start": ("fog", {"mode": "linear"}, None),
    "end": ("fog", {"mode": "linear"}, None),
}


def _scene_with(key: str, value: float) -> Scene:
    section, table, inner = WHERE[key]
    table = {k: (dict(v) if isinstance(v, dict) else v) for k, v in table.items()}
    (table[inner] if inner else table)[key] = value
    data = {"objects": [{"mesh": "sphere"}], section: [table] if section != "fog" else table}
    return parse_scene(data)


def test_every_parameter_of_the_table_is_one_the_scene_has():
    fields = set(Material.__dataclass_fields__) | set(Light.__dataclass_fields__) | {
        "density", "start", "end"}
    assert set(GL_PARAMETERS) <= fields
    assert set(WHERE) == set(GL_PARAMETERS)


@pytest.mark.parametrize("key", list(GL_PARAMETERS))
def test_the_loader_accepts_what_gl_accepts_and_names_the_range(key):
    p = GL_PARAMETERS[key]
    for x in (p.lo, p.hi, p.also):
        if x is not None:
            _scene_with(key, x)
    for x in ((p.lo - 0.5) if p.lo is not None else None,
              (p.hi + 0.5) if p.hi is not None else None):
        if x is None or x == p.also:
            continue
        with pytest.raises(LessonError) as err:
            _scene_with(key, x)
        assert str(err.value).endswith(f"must be {p.range_text} ({p.gl})")


def test_range_texts_are_the_loaders_words():
    assert GL_PARAMETERS["shininess"].range_text == "in [0, 128]"
    assert GL_PARAMETERS["spot_cutoff"].range_text == "in [0, 90] or exactly 180"
    assert GL_PARAMETERS["density"].range_text == ">= 0"
    assert GL_PARAMETERS["spot_cutoff"].accepts(NO_CONE)
    assert GL_PARAMETERS["spot_cutoff"].clamped(95.0) == 90.0


def test_a_change_of_the_table_reaches_the_loader_and_the_call_list(monkeypatch):
    narrower = GLParameter("GL_SHININESS", 0.0, 64.0, "m", 0.1, (0.0, 64.0))
    monkeypatch.setitem(GL_PARAMETERS, "shininess", narrower)
    with pytest.raises(LessonError, match=r"must be in \[0, 64\] \(GL_SHININESS\)"):
        _scene_with("shininess", 100.0)
    scene = Scene(objects=(Object(material=Material(shininess=100.0)),))
    calls = build_calls(scene)
    shininess = [c.args[2] for c in calls.calls if c.args[1:2] == ("GL_SHININESS",)]
    assert shininess == [64.0]
    assert calls.info["gl_range_clamped"] == [
        "object 0 shininess 100 -> 64 (GL accepts GL_SHININESS in [0, 64])"]


def test_the_sliders_and_the_sweep_labels_read_the_table():
    assert material_panel.SHININESS is GL_PARAMETERS["shininess"]
    assert lights_panel.GL is GL_PARAMETERS
    assert fog_panel.DENSITY is GL_PARAMETERS["density"]
    assert math.isfinite(GL_PARAMETERS["constant_attenuation"].view[1])  # a drag needs an end
    s = parse_set("lights[0].spot_cutoff=10:40")
    assert label_text([s], [20.0], "en") == "cutoff angle s_cut = 20"
    s = parse_set("fog.density=0:1")
    assert label_text([s], [0.5], "eu") == "lanbroaren dentsitatea λ = 0.5"
