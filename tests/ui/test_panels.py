"""Each panel round-trips its values: a value given to a widget goes into the Scene (through
the panel's own code and the widget's clamping), the next frame the widget shows it, and a
frame with no input changes nothing."""

from __future__ import annotations

from dataclasses import replace

import pytest

from app.core.materials import classic_materials
from app.core.model import BLEND_FACTORS, Blend, Fog, Light
from app.ui.panels.widgets import Widgets
from tests.ui.conftest import show, sphere_scene, spot_scene


@pytest.fixture(autouse=True)
def gpu_only(app):
    """The panels' own round trips need no reference: the cpu stays idle, which keeps the
    UI thread (and this file) quick on two cores."""
    app.ui.views.update(cpu=False, diff=False)
    yield
    app.ui.views.update(cpu=True, diff=True)


def two_objects():
    s = spot_scene()
    return replace(s, objects=(s.objects[0], replace(s.objects[1], blend=Blend("SRC_ALPHA",
                                                                                "ONE_MINUS_SRC_ALPHA"))))


def point_light_scene():
    s = sphere_scene()
    return replace(s, lights=(Light(type="point", position=(1.0, 2.0, 3.0),
                                    linear_attenuation=0.1),))


# (panel, scene factory, widget id, value, what the Scene then holds)
CASES = [
    ("shading", sphere_scene, "shading.model", "phong", lambda s: s.shading.model),
    ("shading", sphere_scene, "shading.specular", "phong", lambda s: s.shading.specular),
    ("shading", sphere_scene, "shading.interpolation", "screen",
     lambda s: s.shading.interpolation),
    ("shading", sphere_scene, "shading.lighting", False, lambda s: s.lighting),
    ("lights", sphere_scene, "light0.type", "point", lambda s: s.lights[0].type),
    ("lights", sphere_scene, "light0.direction", (0.0, 1.0, 0.5), lambda s: s.lights[0].direction),
    ("lights", sphere_scene, "light0.enabled", False, lambda s: s.lights[0].enabled),
    ("lights", sphere_scene, "light0.diffuse", (0.5, 0.25, 0.125, 1.0),
     lambda s: s.lights[0].diffuse),
    ("lights", sphere_scene, "light0.ambient", (0.1, 0.2, 0.3, 1.0), lambda s: s.lights[0].ambient),
    ("lights", sphere_scene, "light0.specular", (2.0, 2.0, 2.0, 1.0),
     lambda s: s.lights[0].specular),
    ("lights", point_light_scene, "light0.position", (-1.5, 2.5, 0.5),
     lambda s: s.lights[0].position),
    ("lights", point_light_scene, "light0.constant_attenuation", 0.5,
     lambda s: s.lights[0].constant_attenuation),
    ("lights", point_light_scene, "light0.linear_attenuation", 0.25,
     lambda s: s.lights[0].linear_attenuation),
    ("lights", point_light_scene, "light0.quadratic_attenuation", 0.125,
     lambda s: s.lights[0].quadratic_attenuation),
    ("lights", spot_scene, "light0.spot_direction", (0.0, -1.0, 0.0),
     lambda s: s.lights[0].spot_direction),
    ("lights", spot_scene, "light0.spot_exponent", 64.0, lambda s: s.lights[0].spot_exponent),
    ("lights", spot_scene, "light0.spot_cutoff", 12.5, lambda s: s.lights[0].spot_cutoff),
    ("lights", spot_scene, "light0.no_cone", True, lambda s: s.lights[0].spot_cutoff == 180.0),
    ("light_model", sphere_scene, "light_model.ambient", (0.5, 0.0, 0.25, 1.0),
     lambda s: s.light_model.ambient),
    ("light_model", sphere_scene, "light_model.local_viewer", True,
     lambda s: s.light_model.local_viewer),
    ("light_model", sphere_scene, "light_model.two_side", True, lambda s: s.light_model.two_side),
    ("light_model", sphere_scene, "light_model.separate_specular", True,
     lambda s: s.light_model.separate_specular),
    ("material", sphere_scene, "material.ambient", (0.1, 0.2, 0.3, 1.0),
     lambda s: s.objects[0].material.ambient),
    ("material", sphere_scene, "material.diffuse", (0.25, 0.5, 0.75, 0.5),
     lambda s: s.objects[0].material.diffuse),
    ("material", sphere_scene, "material.specular", (1.0, 1.0, 1.0, 1.0),
     lambda s: s.objects[0].material.specular),
    ("material", sphere_scene, "material.emission", (0.0, 0.25, 0.0, 1.0),
     lambda s: s.objects[0].material.emission),
    ("material", sphere_scene, "material.shininess", 100.0,
     lambda s: s.objects[0].material.shininess),
    ("material", sphere_scene, "material.color_material", True,
     lambda s: s.objects[0].color_material is not None),
    ("blend", two_objects, "blend.on", True, lambda s: s.objects[0].blend is not None),
    ("blend", two_objects, "blend.alpha", 0.25, lambda s: s.objects[0].material.diffuse[3]),
    ("blend", two_objects, "blend.depth_mask", False, lambda s: s.objects[0].depth_mask),
    ("fog", sphere_scene, "fog.on", True, lambda s: s.fog is not None),
]


@pytest.mark.parametrize("panel, make, wid, value, held", CASES,
                         ids=[c[2] for c in CASES])
def test_a_widget_value_goes_into_the_scene_and_comes_back(app, panel, make, wid, value, held):
    show(app, make(), {panel})
    before = app.session.scene
    app.step()
    assert app.session.scene is before, "a frame without input must not touch the Scene"
    assert wid in app.widgets.values, sorted(app.widgets.values)
    app.widgets.inject[wid] = value
    app.step()
    assert app.session.scene is not before
    got = held(app.session.scene)
    assert got == pytest.approx(value) if not isinstance(value, str) else got == value
    app.step()
    shown = app.widgets.values.get(wid)
    if isinstance(value, tuple):
        assert tuple(shown) == pytest.approx(value)
    elif not isinstance(value, str):
        assert shown == pytest.approx(value)


def test_blend_factors_every_one_of_the_eleven(app):
    show(app, two_objects(), {"blend"})
    app.ui.selected_object = 1
    for src in BLEND_FACTORS:
        app.widgets.inject["blend.src"] = src
        app.step()
        assert app.session.scene.objects[1].blend.src == src
    for dst in BLEND_FACTORS:
        app.widgets.inject["blend.dst"] = dst
        app.step()
        if dst == "SRC_ALPHA_SATURATE":  # GL allows it as a source factor only
            assert app.session.scene.objects[1].blend.dst != dst
        else:
            assert app.session.scene.objects[1].blend.dst == dst


def test_blend_presets_are_the_lectures_examples(app):
    show(app, two_objects(), {"blend"})
    app.ui.selected_object = 1
    app.step()
    app.widgets.inject["blend.preset_half"] = True
    app.step()
    obj = app.session.scene.objects[1]
    assert obj.blend == Blend("SRC_ALPHA", "SRC_ALPHA") and obj.material.diffuse[3] == 0.5
    app.widgets.inject["blend.preset_quarter"] = True
    app.step()
    obj = app.session.scene.objects[1]
    assert obj.blend == Blend("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA")
    assert obj.material.diffuse[3] == 0.75
    app.widgets.inject["blend.preset_additive"] = True
    app.step()
    assert app.session.scene.objects[1].blend == Blend("SRC_ALPHA", "ONE")
    # 3D: opaque first, the transparent ones after with glDepthMask(GL_FALSE)
    s = app.session
    s.scene = replace(s.scene, objects=tuple(reversed(s.scene.objects)))
    app.step()
    app.widgets.inject["blend.preset_3d"] = True
    app.step()
    objs = app.session.scene.objects
    assert objs[0].blend is None and objs[0].depth_mask
    assert objs[1].blend is not None and not objs[1].depth_mask


def test_draw_order_moves_the_selected_object(app):
    show(app, two_objects(), {"blend"})
    names = [o.name or o.mesh for o in app.session.scene.objects]
    app.ui.selected_object = 1
    app.step()
    app.widgets.inject["blend.up"] = True
    app.step()
    assert [o.name or o.mesh for o in app.session.scene.objects] == names[::-1]
    assert app.ui.selected_object == 0


def test_the_material_table_picker_sets_a_classic_material(app):
    show(app, sphere_scene(), {"material"})
    assert "material.pick.emerald" in app.widgets.rects
    app.widgets.inject["material.pick.emerald"] = True
    app.step()
    assert app.session.scene.objects[0].material == classic_materials()["emerald"]
    app.widgets.inject["material.shininess"] = 3.0
    app.step()
    assert app.session.scene.objects[0].material.name == ""  # edited: no longer the table's


def test_fog_panel_round_trips_mode_start_end_density_distance(app):
    show(app, replace(sphere_scene(), fog=Fog(mode="linear", start=1.0, end=10.0)), {"fog"})
    for wid, value, held in [("fog.start", 2.0, lambda f: f.start), ("fog.end", 6.0,
                                                                     lambda f: f.end),
                             ("fog.color", (0.5, 0.5, 0.5, 0.0), lambda f: f.color),
                             ("fog.distance", "radial", lambda f: f.distance),
                             ("fog.mode", "exp2", lambda f: f.mode),
                             ("fog.density", 0.35, lambda f: f.density)]:
        app.widgets.inject[wid] = value
        app.step()
        got = held(app.session.scene.fog)
        assert (got == value if isinstance(value, str) else got == pytest.approx(value)), (wid, got)
    app.step()
    plot = app.widgets.values["fog.plot"]
    assert plot[0] == pytest.approx(1.0) and plot[-1] < plot[0]


def test_lights_add_up_to_eight_remove_and_change_type(app):
    show(app, sphere_scene(), {"lights"})
    for n in range(2, 9):
        app.widgets.inject["lights.add"] = True
        app.step()
        assert len(app.session.scene.lights) == n
        assert app.session.scene.lights[-1].diffuse[:3] != (0.0, 0.0, 0.0)
    app.step()
    assert "lights.add" not in app.widgets.rects  # GL has GL_LIGHT0..7
    app.ui.selected_light = 3
    app.step()
    app.widgets.inject["light3.type"] = "spot"
    app.step()
    spot = app.session.scene.lights[3]
    assert spot.type == "spot" and spot.spot_cutoff <= 90
    app.widgets.inject["light3.type"] = "directional"
    app.step()
    d = app.session.scene.lights[3]
    assert d.type == "directional" and d.spot_cutoff == Light().spot_cutoff
    app.widgets.inject["lights.remove"] = True
    app.step()
    assert len(app.session.scene.lights) == 7


def test_sliders_keep_to_gls_ranges(app):
    show(app, spot_scene(), {"lights", "material"})
    for wid, value, held, limit in [
        ("light0.spot_cutoff", 120.0, lambda s: s.lights[0].spot_cutoff, 90.0),
        ("light0.spot_exponent", 500.0, lambda s: s.lights[0].spot_exponent, 128.0),
        ("material.shininess", 1000.0, lambda s: s.objects[0].material.shininess, 128.0),
        ("light0.constant_attenuation", -1.0, lambda s: s.lights[0].constant_attenuation, 0.0),
        ("material.diffuse", (2.0, -1.0, float("nan"), 1.0),
         lambda s: s.objects[0].material.diffuse[0], 1.0),
    ]:
        app.widgets.inject[wid] = value
        app.step()
        assert held(app.session.scene) == limit, wid
    assert app.session.scene.objects[0].material.diffuse[1] == 0.0
    objects = app.session.scene.objects
    assert objects[0].material.diffuse[2] == objects[0].material.diffuse[2]


def test_every_panel_draws_in_both_languages_without_touching_the_scene(app):
    scene = replace(two_objects(), fog=Fog(mode="linear", start=1.0, end=8.0))
    show(app, scene, {"shading", "lights", "light_model", "material", "blend", "fog", "lesson",
                      "formula", "inspector", "glcode", "stats"})
    for lang in ("eu", "en"):
        app.ui.lang = lang
        app.step()
        app.step()
        assert app.session.scene is scene
    assert isinstance(app.widgets, Widgets) and len(app.widgets.values) > 30
