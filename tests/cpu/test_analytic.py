"""pbrt-style checks: closed forms against what the cpu reference computes at chosen pixels."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.core.lighting import c_spot
from app.core.model import Camera, Fog, Light, LightModel, Material, Object, Scene, Shading
from app.cpu.pipeline import CpuRenderer

from .scenes import BLACK, CENTRE, SIZE, facing_triangle_scene, white_light


def centre_color(scene: Scene, size=SIZE, at=CENTRE) -> np.ndarray:
    """The float colour that reaches the buffer at a pixel (before 8-bit rounding)."""
    info = CpuRenderer().inspect(scene, size, *at)
    assert info.fragments, "nothing drawn at the pixel"
    return info.fragments[-1].blend.src


def test_centre_pixel_of_a_lit_sphere_is_kd_times_intensity_times_cos_theta():
    # Unit sphere at the origin, eye on +z, directional light at 40 degrees from the view
    # axis: at the centre pixel n = (0, 0, 1), so the colour is kd * I * cos(40 deg).
    kd = np.array([0.6, 0.5, 0.4])
    theta = math.radians(40.0)
    scene = Scene(
        camera=Camera(eye=(0.0, 0.0, 4.0)),
        shading=Shading(model="phong"),
        light_model=LightModel(ambient=BLACK),
        lights=(white_light(direction=(0.0, math.sin(theta), math.cos(theta))),),
        objects=(Object(mesh="sphere", mesh_params=(("rings", 16), ("segments", 32)),
                        material=Material(ambient=BLACK, diffuse=(*kd, 1.0), specular=BLACK)),),
    )
    got = centre_color(scene)
    expected = kd * 1.0 * math.cos(theta)
    assert got[:3] == pytest.approx(expected, abs=1e-9), f"got {got[:3]}, closed form {expected}"
    frame = CpuRenderer().render(scene, SIZE)
    assert tuple(frame.rgba8[CENTRE[1], CENTRE[0], :3]) == tuple(
        int(math.floor(v * 255 + 0.5)) for v in expected)


def test_emission_alone():
    m = Material(ambient=BLACK, diffuse=(0, 0, 0, 1), specular=BLACK, emission=(0.3, 0.2, 0.1, 1))
    assert centre_color(facing_triangle_scene(m))[:3] == pytest.approx([0.3, 0.2, 0.1])


def test_global_ambient_alone_is_a_glob_times_m_amb():
    m = Material(ambient=(0.8, 0.6, 0.4, 1), diffuse=(0, 0, 0, 1), specular=BLACK)
    got = centre_color(facing_triangle_scene(m, ambient=(0.5, 0.4, 0.3, 1)))
    assert got[:3] == pytest.approx([0.4, 0.24, 0.12])


def test_light_ambient_alone_is_m_amb_times_s_amb():
    m = Material(ambient=(0.8, 0.6, 0.4, 1), diffuse=(0, 0, 0, 1), specular=BLACK)
    light = Light(ambient=(0.5, 0.5, 1.0, 1), diffuse=BLACK, specular=BLACK)
    got = centre_color(facing_triangle_scene(m, lights=[light]))
    assert got[:3] == pytest.approx([0.4, 0.3, 0.4])


@pytest.mark.parametrize("degrees", [0.0, 30.0, 60.0, 89.0, 120.0])
def test_diffuse_alone_is_kd_cos_angle_and_zero_behind(degrees):
    a = math.radians(degrees)
    m = Material(ambient=BLACK, diffuse=(0.9, 0.7, 0.5, 1), specular=BLACK)
    scene = facing_triangle_scene(m, lights=[white_light(direction=(math.sin(a), 0, math.cos(a)))])
    expected = np.array([0.9, 0.7, 0.5]) * max(math.cos(a), 0.0)
    assert centre_color(scene)[:3] == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("degrees,shininess", [(0.0, 10.0), (40.0, 5.0), (70.0, 128.0)])
def test_blinn_specular_alone_is_cos_half_angle_to_the_m(degrees, shininess):
    # Infinite viewer v = (0, 0, 1), l at angle a from n = v: h bisects them, n.h = cos(a/2).
    a = math.radians(degrees)
    m = Material(ambient=BLACK, diffuse=(0, 0, 0, 1), specular=(0.5, 0.6, 0.7, 1),
                 shininess=shininess)
    scene = facing_triangle_scene(m, lights=[white_light(direction=(0, math.sin(a), math.cos(a)))])
    expected = np.array([0.5, 0.6, 0.7]) * math.cos(a / 2) ** shininess
    assert centre_color(scene)[:3] == pytest.approx(expected, abs=1e-12)


@pytest.mark.parametrize("degrees,shininess", [(0.0, 10.0), (20.0, 7.5), (50.0, 3.0)])
def test_phong_specular_alone_is_cos_angle_between_r_and_v_to_the_m(degrees, shininess):
    # r is l mirrored about n, at angle a on the other side: r . v = cos(a).
    a = math.radians(degrees)
    m = Material(ambient=BLACK, diffuse=(0, 0, 0, 1), specular=(0.5, 0.6, 0.7, 1),
                 shininess=shininess)
    scene = facing_triangle_scene(m, specular="phong",
                                  lights=[white_light(direction=(math.sin(a), 0, math.cos(a)))])
    expected = np.array([0.5, 0.6, 0.7]) * math.cos(a) ** shininess
    assert centre_color(scene)[:3] == pytest.approx(expected, abs=1e-12)


def test_shininess_zero_follows_gl_zero_to_the_zero_is_one():
    m = Material(ambient=BLACK, diffuse=(0, 0, 0, 1), specular=(0.25, 0.25, 0.25, 1), shininess=0)
    scene = facing_triangle_scene(m, lights=[white_light(direction=(0.0, 0.8, 0.6))])
    assert centre_color(scene)[:3] == pytest.approx([0.25, 0.25, 0.25])


@pytest.mark.parametrize("k", [(1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0), (0.5, 0.25, 0.1)])
@pytest.mark.parametrize("distance", [1.0, 2.0, 4.0])
def test_attenuation_at_known_distances(k, distance):
    m = Material(ambient=BLACK, diffuse=(1, 1, 1, 1), specular=BLACK)
    light = white_light(type="point", position=(0.0, 0.0, distance), constant_attenuation=k[0],
                        linear_attenuation=k[1], quadratic_attenuation=k[2])
    expected = 1.0 / (k[0] + k[1] * distance + k[2] * distance**2)
    # Per-pixel (Phong) shading: Gouraud would interpolate the vertices' attenuation.
    got = centre_color(facing_triangle_scene(m, lights=[light], shading="phong"))
    assert got[0] == pytest.approx(min(expected, 1.0), abs=1e-12)


def _spot_scene(tilt_deg: float, cutoff: float, exponent: float) -> Scene:
    t = math.radians(tilt_deg)
    light = white_light(type="spot", position=(0.0, 0.0, 2.0),
                        spot_direction=(math.sin(t), 0.0, -math.cos(t)),
                        spot_cutoff=cutoff, spot_exponent=exponent)
    m = Material(ambient=BLACK, diffuse=(1, 1, 1, 1), specular=BLACK)
    return facing_triangle_scene(m, lights=[light], shading="phong")


def test_spot_inside_the_cone_is_cos_to_the_exponent():
    got = centre_color(_spot_scene(tilt_deg=20.0, cutoff=30.0, exponent=8.0))
    assert got[0] == pytest.approx(math.cos(math.radians(20.0)) ** 8, abs=1e-12)


def test_spot_outside_the_cone_is_dark():
    assert centre_color(_spot_scene(tilt_deg=35.0, cutoff=30.0, exponent=8.0))[0] == 0.0


def test_spot_on_the_cone_counts_as_inside():
    # -l . s_dir == cos(cutoff) exactly: GL's inequality is >=.
    cut = math.radians(30.0)
    l = np.array([[0.0, math.sin(cut), math.cos(cut)]])
    s_dir = np.array([0.0, 0.0, -1.0])
    assert c_spot(l, s_dir, 2.0, 30.0)[0] == pytest.approx(math.cos(cut) ** 2)
    assert c_spot(l, s_dir, 2.0, 29.999)[0] == 0.0
    assert c_spot(l, s_dir, 2.0, 180.0)[0] == 1.0


EMISSIVE = Material(ambient=BLACK, diffuse=(0, 0, 0, 1), specular=BLACK, emission=(1, 0.5, 0, 1))
FOG_GREY = (0.5, 0.5, 0.5, 1.0)


@pytest.mark.parametrize(
    "fog,f",
    [
        (Fog(mode="linear", color=FOG_GREY, start=3.0, end=8.0), 1.0),  # z = start: no fog
        (Fog(mode="linear", color=FOG_GREY, start=0.0, end=3.0), 0.0),  # z = end: all fog
        (Fog(mode="linear", color=FOG_GREY, start=1.0, end=5.0), 0.5),
        (Fog(mode="exp", color=FOG_GREY, density=0.0), 1.0),
        (Fog(mode="exp", color=FOG_GREY, density=0.2), math.exp(-0.6)),
        (Fog(mode="exp", color=FOG_GREY, density=50.0), 0.0),
        (Fog(mode="exp2", color=FOG_GREY, density=0.0), 1.0),
        (Fog(mode="exp2", color=FOG_GREY, density=0.2), math.exp(-0.36)),
        (Fog(mode="exp2", color=FOG_GREY, density=50.0), 0.0),
    ],
)
def test_fog_at_the_triangle_three_units_away(fog, f):
    got = centre_color(facing_triangle_scene(EMISSIVE, fog=fog))
    expected = f * np.array([1.0, 0.5, 0.0]) + (1 - f) * 0.5
    assert got[:3] == pytest.approx(expected, abs=1e-12)
    assert got[3] == 1.0  # alpha untouched by fog
