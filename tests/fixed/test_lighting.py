"""Mesa's fixed-function lighting against the closed forms of GL 2.1 section 2.14.1, one term
at a time, at a pixel (SEMANTICS.md). Flat shading is used where a term varies over the
triangle: the pixel then has exactly the lighting of the last vertex, V2."""

from __future__ import annotations

import math

import numpy as np

from app.core.model import ColorMaterial, Light, LightModel, Material, Object

from .conftest import BLACK, CENTRE, DARK, EYE, V0, V2, assert_pixel, triangle_scene, unit

GOLD = (0.780392, 0.568627, 0.113725, 1.0)
WHITE = (1.0, 1.0, 1.0, 1.0)


def white_light(**kw) -> Light:
    return Light(ambient=BLACK, diffuse=WHITE, specular=WHITE, **kw)


def test_gold_triangle_facing_a_directional_light_reads_back_209_155_39(renderer):
    # TECH-NOTES' known value: diffuse + 0.2 * 0.2 with everything else GL's defaults.
    scene = triangle_scene(Material(diffuse=GOLD), lights=(Light(),), ambient=(0.2, 0.2, 0.2, 1.0))
    frame = renderer.render(scene, (64, 64))
    assert frame.rgba8[CENTRE].tolist() == [209, 155, 39, 255]
    assert frame.info["gl_version"].startswith("4.5 (Compatibility Profile) Mesa")


def test_emission_alone_is_the_colour(renderer):
    material = Material(ambient=BLACK, diffuse=BLACK, specular=BLACK, emission=(0.3, 0.6, 0.9, 1.0))
    frame = renderer.render(triangle_scene(material), (64, 64))
    assert_pixel(frame, (0.3, 0.6, 0.9), what="e_cm only")


def test_global_ambient_alone_is_a_cm_times_a_cs(renderer):
    a_cs = (0.5, 0.4, 0.3, 1.0)
    a_cm = (0.6, 0.5, 1.0, 1.0)
    frame = renderer.render(
        triangle_scene(Material(ambient=a_cm, diffuse=BLACK), ambient=a_cs), (64, 64)
    )
    assert_pixel(frame, np.multiply(a_cm, a_cs)[:3], what="a_cm * a_cs")


def test_diffuse_at_60_degrees_is_half(renderer):
    theta = math.radians(60.0)
    d_cm = (0.8, 0.6, 0.4, 1.0)
    light = white_light(direction=(0.0, math.sin(theta), math.cos(theta)))
    frame = renderer.render(
        triangle_scene(Material(ambient=BLACK, diffuse=d_cm), (light,)), (64, 64)
    )
    assert_pixel(frame, np.multiply(d_cm[:3], math.cos(theta)), what="(n . l) d_cm d_cl")


def test_diffuse_on_the_dark_side_is_zero_not_negative(renderer):
    theta = math.radians(120.0)
    light = white_light(direction=(0.0, math.sin(theta), math.cos(theta)))
    material = Material(ambient=BLACK, diffuse=(0.8, 0.6, 0.4, 1.0), emission=(0.2, 0.2, 0.2, 1))
    frame = renderer.render(triangle_scene(material, (light,)), (64, 64))
    assert_pixel(frame, (0.2, 0.2, 0.2), what="max(n . l, 0) = 0 leaves the emission")


def test_blinn_specular_with_the_infinite_viewer(renderer):
    theta = math.radians(60.0)
    light = white_light(direction=(0.0, math.sin(theta), math.cos(theta)))
    material = Material(ambient=BLACK, diffuse=BLACK, specular=(0.5, 0.5, 0.5, 1.0), shininess=10)
    frame = renderer.render(triangle_scene(material, (light,)), (64, 64))
    n_dot_h = math.cos(theta / 2.0)  # h = normalize(l + (0, 0, 1)), n = (0, 0, 1)
    assert_pixel(frame, [0.5 * n_dot_h**10] * 3, what="(n . h)^s s_cm s_cl, h = l + z")


def test_no_highlight_on_the_dark_side(renderer):
    theta = math.radians(100.0)  # n . l < 0 but n . h = cos 50 > 0: f_i = 0 removes it
    light = white_light(direction=(0.0, math.sin(theta), math.cos(theta)))
    material = Material(ambient=BLACK, diffuse=BLACK, specular=WHITE, shininess=1)
    frame = renderer.render(triangle_scene(material, (light,)), (64, 64))
    assert_pixel(frame, (0.0, 0.0, 0.0), what="f_i = 0 when n . l <= 0")


def test_local_viewer_uses_the_direction_to_the_eye(renderer):
    l = unit((0.0, 0.3, 1.0))
    light = white_light(direction=tuple(l))
    material = Material(ambient=BLACK, diffuse=BLACK, specular=WHITE, shininess=20)
    scene = triangle_scene(
        material, (light,), shading="flat", light_model=LightModel(ambient=BLACK, local_viewer=True)
    )
    frame = renderer.render(scene, (64, 64))
    h_local = unit(l + unit(EYE - V2))
    h_infinite = unit(l + np.array([0.0, 0.0, 1.0]))
    expected = h_local[2] ** 20
    assert abs(expected - h_infinite[2] ** 20) * 255 > 10, "the scene must tell them apart"
    assert_pixel(frame, [expected] * 3, what="(n . h)^s with h = VP + VP_e at V2")


def test_point_light_attenuation_at_distance_2(renderer):
    k0, k1, k2 = 1.0, 0.5, 0.25
    d_cm = (0.9, 0.6, 0.3, 1.0)
    light = white_light(
        type="point",
        position=tuple(V2 + (0.0, 0.0, 2.0)),
        constant_attenuation=k0,
        linear_attenuation=k1,
        quadratic_attenuation=k2,
    )
    scene = triangle_scene(Material(ambient=BLACK, diffuse=d_cm), (light,), shading="flat")
    frame = renderer.render(scene, (64, 64))
    att = 1.0 / (k0 + k1 * 2.0 + k2 * 4.0)
    assert_pixel(frame, np.multiply(d_cm[:3], att), what=f"att = 1/(k0 + k1 d + k2 d^2) = {att}")


def test_attenuation_scales_the_lights_ambient_too(renderer):
    # GL: att * (a_cm a_cl + ...); the lecture (E5) leaves i_amb unattenuated.
    light = Light(
        type="point",
        position=tuple(V2 + (0.0, 0.0, 2.0)),
        ambient=(0.6, 0.6, 0.6, 1),
        diffuse=BLACK,
        specular=BLACK,
        linear_attenuation=0.5,
        quadratic_attenuation=0.25,
    )
    scene = triangle_scene(Material(ambient=WHITE, diffuse=BLACK), (light,), shading="flat")
    assert_pixel(renderer.render(scene, (64, 64)), [0.6 / 3.0] * 3, what="att * a_cm * a_cl")
    lecture = triangle_scene(
        Material(ambient=WHITE, diffuse=BLACK),
        (light,),
        shading="flat",
        lecture_form=frozenset({"E5"}),
    )
    frame = renderer.render(lecture, (64, 64))
    assert "lecture_form_unsupported" not in frame.info
    assert_pixel(frame, [0.6] * 3, what="E5: i_amb + d (i_diff + i_spec)")


def _spot(tilt_degrees: float, cutoff: float, exponent: float) -> Light:
    tilt = math.radians(tilt_degrees)
    return white_light(
        type="spot",
        position=tuple(V2 + (0.0, 0.0, 1.0)),
        spot_direction=(math.sin(tilt), 0.0, -math.cos(tilt)),
        spot_cutoff=cutoff,
        spot_exponent=exponent,
    )


def test_spot_inside_the_cone_is_cos_to_the_exponent(renderer):
    scene = triangle_scene(
        Material(ambient=BLACK, diffuse=WHITE), (_spot(20, 30, 4),), shading="flat"
    )
    frame = renderer.render(scene, (64, 64))
    assert_pixel(frame, [math.cos(math.radians(20)) ** 4] * 3, what="(-VP . s_d)^s_e inside")


def test_spot_outside_the_cone_is_dark(renderer):
    scene = triangle_scene(
        Material(ambient=BLACK, diffuse=WHITE), (_spot(40, 30, 4),), shading="flat"
    )
    assert_pixel(renderer.render(scene, (64, 64)), (0.0, 0.0, 0.0), what="outside the cone")


def test_lecture_spot_without_a_cone(renderer):
    # E6: max(-l . s_dir, 0)^e with no cutoff is GL's formula with cutoff 90.
    scene = triangle_scene(
        Material(ambient=BLACK, diffuse=WHITE),
        (_spot(60, 30, 2),),
        shading="flat",
        lecture_form=frozenset({"E6"}),
    )
    frame = renderer.render(scene, (64, 64))
    assert "lecture_form_unsupported" not in frame.info
    assert_pixel(frame, [math.cos(math.radians(60)) ** 2] * 3, what="E6: no cone")


def test_flat_shading_takes_the_last_vertex(renderer):
    # A point light just above V0: the three vertices get very different colours.
    p = V0 + (0.0, 0.0, 0.5)
    light = white_light(type="point", position=tuple(p))
    material = Material(ambient=BLACK, diffuse=WHITE)
    lit = {name: unit(p - v)[2] for name, v in (("V0", V0), ("V2", V2))}
    near_v0, near_v1, near_v2 = (47, 14), (44, 47), (14, 26)
    flat = renderer.render(triangle_scene(material, (light,), shading="flat"), (64, 64))
    for at in (CENTRE, near_v0, near_v1, near_v2):
        assert_pixel(flat, [lit["V2"]] * 3, at=at, what="the last vertex's colour everywhere")
    smooth = renderer.render(triangle_scene(material, (light,)), (64, 64))
    assert smooth.rgba8[near_v0][0] > flat.rgba8[near_v0][0] + 100, "Gouraud varies"


def test_phong_shading_is_drawn_gouraud_and_said_so(renderer):
    light = white_light(type="point", position=tuple(V0 + (0.0, 0.0, 0.5)))
    material = Material(ambient=BLACK, diffuse=WHITE)
    phong = renderer.render(triangle_scene(material, (light,), shading="phong"), (64, 64))
    gouraud = renderer.render(triangle_scene(material, (light,)), (64, 64))
    assert phong.info["phong_unavailable"] is True
    assert np.array_equal(phong.rgba8, gouraud.rgba8)


def test_two_sided_lighting_uses_the_back_material_and_minus_n(renderer):
    front = Material(ambient=BLACK, diffuse=(0.8, 0.2, 0.2, 1.0))
    back = Material(ambient=BLACK, diffuse=(0.2, 0.8, 0.2, 1.0))
    light = white_light(direction=(0.0, 0.0, -1.0))  # behind the triangle, where we look from
    for two_side, expected in ((True, (0.2, 0.8, 0.2)), (False, (0.0, 0.0, 0.0))):
        scene = triangle_scene(
            front,
            (light,),
            object={"back_material": back},
            light_model=LightModel(ambient=BLACK, two_side=two_side),
        )
        scene = scene.__class__(
            **{**scene.__dict__, "camera": scene.camera.__class__(eye=(0.0, 0.0, -3.0))}
        )
        frame = renderer.render(scene, (64, 64))
        assert_pixel(frame, expected, what=f"back face, two_side={two_side}")


def test_colour_material_tracks_glcolor_and_stops_at_the_next_object(renderer):
    light = white_light(direction=(0.0, 0.0, 1.0))
    blue = Material(ambient=BLACK, diffuse=(0.0, 0.0, 1.0, 1.0))
    tracked = Object(
        mesh="triangle",
        material=blue,
        scale=(0.5, 0.5, 0.5),
        translate=(-0.6, 0.0, 0.0),
        color=(0.5, 0.25, 0.1, 1.0),
        color_material=ColorMaterial(face="front", mode="diffuse"),
    )
    plain = Object(mesh="triangle", material=blue, scale=(0.5, 0.5, 0.5), translate=(0.6, 0.0, 0.0))
    scene = triangle_scene(lights=(light,))
    scene = scene.__class__(**{**scene.__dict__, "objects": (tracked, plain)})
    frame = renderer.render(scene, (64, 64))
    assert_pixel(frame, (0.5, 0.25, 0.1), at=(34, 16), what="glColor as d_cm")
    assert_pixel(frame, (0.0, 0.0, 1.0), at=(34, 46), what="the next object's own material")


def test_lighting_off_draws_the_object_colour(renderer):
    scene = triangle_scene(
        Material(diffuse=GOLD), (Light(),), lighting=False, object={"color": (0.1, 0.7, 0.3, 1.0)}
    )
    assert_pixel(renderer.render(scene, (64, 64)), (0.1, 0.7, 0.3), what="glColor, unlit")


def test_non_uniform_scale_keeps_normals_unit(renderer):
    # The inverse transpose turns (0, 0, 1) into (0, 0, 5); GL_NORMALIZE brings it back.
    scene = triangle_scene(
        Material(diffuse=GOLD),
        (Light(),),
        ambient=(0.2, 0.2, 0.2, 1.0),
        object={"scale": (1.5, 1.0, 0.2)},
    )
    assert renderer.render(scene, (64, 64)).rgba8[CENTRE].tolist() == [209, 155, 39, 255]


def test_material_alpha_is_the_diffuse_alpha(renderer):
    material = Material(ambient=(0.2, 0.2, 0.2, 0.9), diffuse=(0.8, 0.8, 0.8, 0.3))
    frame = renderer.render(triangle_scene(material, (Light(),)), (64, 64))
    assert abs(int(frame.rgba8[CENTRE][3]) - 0.3 * 255) <= 3


def test_values_out_of_gls_range_are_clamped_and_reported(renderer):
    material = Material(ambient=BLACK, diffuse=BLACK, specular=WHITE, shininess=1000.0)
    frame = renderer.render(triangle_scene(material, (white_light(),)), (64, 64))
    assert any("shininess 1000 -> 128" in m for m in frame.info["gl_range_clamped"])
    assert frame.rgba8[CENTRE][0] == 255  # n . h = 1 at any exponent


def test_zero_attenuation_saturates_instead_of_nan(renderer):
    light = white_light(type="point", position=(0.0, 0.0, 1.0), constant_attenuation=0.0)
    scene = triangle_scene(Material(ambient=BLACK, diffuse=(0.5, 0.5, 0.5, 1.0)), (light,))
    assert renderer.render(scene, (64, 64)).rgba8[CENTRE].tolist() == [255, 255, 255, 255]


def test_lecture_forms_fixed_function_cannot_draw_are_listed(renderer):
    scene = triangle_scene(Material(), (Light(),), lecture_form=frozenset({"E1", "E6", "E7"}))
    frame = renderer.render(scene, (64, 64))
    assert frame.info["lecture_form_unsupported"] == ["E1", "E7"]
    assert DARK.diffuse == BLACK


def _row_of_triangles(flags, color):
    """Small triangles along x; flags[i]: whether triangle i uses colour material."""
    blue = Material(ambient=BLACK, diffuse=(0.0, 0.0, 1.0, 1.0))
    cm = ColorMaterial(face="front", mode="diffuse")
    return tuple(
        Object(
            mesh="triangle",
            material=blue,
            scale=(0.3, 0.3, 0.3),
            translate=(-0.9 + 0.6 * i, 0.0, 0.0),
            color=color,
            color_material=cm if tracked else None,
        )
        for i, tracked in enumerate(flags)
    )


COLUMNS = (8, 24, 39, 55)


def test_colour_material_holds_when_the_colour_does_not_change(renderer):
    # Mesa 22.3 lets a pending glMaterial of a tracked parameter win over an unchanged
    # glColor; the call list leaves tracked parameters to glColor alone.
    color = (0.5, 0.25, 0.1, 1.0)
    for flags in ((True, True), (False, False, True, True), (True, False, True, False)):
        scene = triangle_scene(lights=(white_light(direction=(0.0, 0.0, 1.0)),))
        scene = scene.__class__(**{**scene.__dict__, "objects": _row_of_triangles(flags, color)})
        frame = renderer.render(scene, (64, 64))
        for column, tracked in zip(COLUMNS, flags, strict=False):
            expected = color[:3] if tracked else (0.0, 0.0, 1.0)
            assert_pixel(frame, expected, at=(33, column), what=f"{flags}, triangle at {column}")


def test_lecture_flat_with_the_face_normal_for_directional_lights(renderer):
    # E8: the face normal, not the last vertex's: exact for directional lights.
    light = white_light(direction=tuple(unit((0.3, 0.5, 1.0))))
    sphere = {"mesh": "sphere", "mesh_params": (("rings", 6), ("segments", 8))}
    material = Material(ambient=BLACK, diffuse=WHITE)

    def sphere_scene(lecture):
        scene = triangle_scene(material, (light,), shading="flat", lecture_form=lecture)
        obj = Object(material=material, **sphere)
        return scene.__class__(**{**scene.__dict__, "objects": (obj,)})

    gl_form = renderer.render(sphere_scene(frozenset()), (64, 64))
    lecture = renderer.render(sphere_scene(frozenset({"E8"})), (64, 64))
    assert "lecture_form_unsupported" not in lecture.info
    assert np.abs(gl_form.rgba8.astype(int) - lecture.rgba8).max() > 10
    point = triangle_scene(
        material,
        (white_light(type="point", position=(0, 0, 2)),),
        shading="flat",
        lecture_form=frozenset({"E8"}),
    )
    assert renderer.render(point, (64, 64)).info["lecture_form_unsupported"] == ["E8"]


def test_separate_specular_colour_draws_the_same_sum_without_textures(renderer):
    theta = math.radians(40.0)
    light = white_light(direction=(0.0, math.sin(theta), math.cos(theta)))
    material = Material(ambient=BLACK, diffuse=(0.3, 0.2, 0.1, 1.0), specular=WHITE, shininess=8)
    single = renderer.render(triangle_scene(material, (light,)), (64, 64))
    separate = renderer.render(
        triangle_scene(
            material, (light,), light_model=LightModel(ambient=BLACK, separate_specular=True)
        ),
        (64, 64),
    )
    assert np.abs(single.rgba8.astype(int) - separate.rgba8).max() <= 1
