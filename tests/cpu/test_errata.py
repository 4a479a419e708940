"""Each erratum of the lecture (SEMANTICS.md E1..E8) behind its switch; GL by default."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.core import lighting as lt
from app.core.fog import apply_fog
from app.core.model import Camera, Fog, Light, LightModel, Material, Object, Scene, Shading
from app.cpu.pipeline import CpuRenderer

from .scenes import BLACK, CENTRE, SIZE, facing_triangle_scene, white_light

N = np.array([[0.0, 0.0, 1.0]])
V = np.array([[0.0, 0.0, 1.0]])
WHITE = (1.0, 1.0, 1.0, 1.0)


def at_centre(scene: Scene) -> np.ndarray:
    return CpuRenderer().inspect(scene, SIZE, *CENTRE).fragments[-1].blend.src


def test_e1_lecture_blinn_h_dot_v_ignores_the_normal():
    l = np.array([[0.0, 0.6, 0.8]])
    for n in (N, np.array([[0.0, -1.0, 0.0]]), np.array([[1.0, 0.0, 0.0]])):
        lecture = lt.i_spec_blinn(n, l, V, 10.0, WHITE, WHITE, lecture=True)
        assert lecture[0, 0] == pytest.approx(math.cos(math.atan2(0.6, 0.8) / 2) ** 10)
    assert lt.i_spec_blinn(np.array([[0.0, -1.0, 0.0]]), l, V, 10.0, WHITE, WHITE)[0, 0] == 0.0


def test_e2_lecture_phong_lights_the_back_for_even_m_and_is_nan_for_fractional_m():
    l = np.array([[0.0, 0.0, -1.0]])  # light behind the surface: r = -l... r.v = -1
    assert lt.i_spec_phong(N, l, V, 2.0, WHITE, WHITE)[0, 0] == 0.0
    assert lt.i_spec_phong(N, l, V, 2.0, WHITE, WHITE, lecture=True)[0, 0] == 1.0
    assert np.isnan(lt.i_spec_phong(N, l, V, 2.5, WHITE, WHITE, lecture=True)[0, 0])


def test_e3_lecture_fog_fully_fogs_a_fragment_at_z_zero():
    fog = Fog(mode="exp", color=(0.5, 0.5, 0.5, 1.0), density=1.0)
    c = np.array([[1.0, 0.0, 0.0, 1.0]])
    assert apply_fog(c, fog, np.array([0.0]))[0] == pytest.approx([1.0, 0.0, 0.0, 1.0])
    assert apply_fog(c, fog, np.array([0.0]), lecture=True)[0] == pytest.approx([0.5, 0.5, 0.5, 1])


def test_e3_lecture_linear_fog_agrees_with_gl():
    fog = Fog(mode="linear", color=(0.5, 0.5, 0.5, 1.0), start=1.0, end=5.0)
    c = np.array([[1.0, 0.0, 0.0, 1.0]] * 3)
    z = np.array([0.5, 2.0, 6.0])
    assert apply_fog(c, fog, z, lecture=True) == pytest.approx(apply_fog(c, fog, z))


def test_e4_the_lectures_attenuation_rule_still_amplifies_near_the_light():
    assert 0.1 + 0.0 + 0.0 <= 1.0  # allowed by the lecture's s_c + s_l + s_q <= 1
    assert lt.attenuation_gain_at_source(0.1, 0.0, 0.0) == pytest.approx(10.0)
    assert lt.attenuation_gain_at_source(1.0, 0.0, 0.0) == 1.0  # GL's default


def test_e5_lecture_does_not_attenuate_the_per_light_ambient():
    m = Material(ambient=WHITE, diffuse=(0, 0, 0, 1), specular=BLACK)
    light = Light(type="point", position=(0, 0, 2.0), ambient=(0.5, 0.5, 0.5, 1), diffuse=BLACK,
                  specular=BLACK, constant_attenuation=0.0, quadratic_attenuation=1.0)
    gl = at_centre(facing_triangle_scene(m, lights=[light], shading="phong"))
    lecture = at_centre(facing_triangle_scene(m, lights=[light], shading="phong", lecture=["E5"]))
    assert gl[0] == pytest.approx(0.5 / 4.0)  # d = 1 / (1 * 2^2)
    assert lecture[0] == pytest.approx(0.5)


def test_e6_lecture_spotlight_has_no_cone():
    l = np.array([[0.0, math.sin(math.radians(50)), math.cos(math.radians(50))]])
    s_dir = np.array([0.0, 0.0, -1.0])
    assert lt.c_spot(l, s_dir, 1.0, 30.0)[0] == 0.0
    assert lt.c_spot(l, s_dir, 1.0, 30.0, lecture=True)[0] == pytest.approx(
        math.cos(math.radians(50)))


def test_e7_lecture_diffuse_goes_negative_on_the_dark_side():
    l = np.array([[0.0, -0.6, -0.8]])
    assert lt.i_diff(N, l, WHITE, WHITE)[0, 0] == 0.0
    assert lt.i_diff(N, l, WHITE, WHITE, lecture=True)[0, 0] == pytest.approx(-0.8)


def test_e8_flat_shading_takes_the_last_vertex_and_the_lecture_the_face_normal():
    # A sphere's smooth vertex normals differ around each triangle: GL's flat colour is the
    # last vertex's lit colour, the lecture's is the face normal's at the centroid.

    def scene(lecture):
        return Scene(camera=Camera(eye=(0, 0, 4)), shading=Shading(model="flat"),
                     light_model=LightModel(ambient=BLACK),
                     lights=(white_light(direction=(0.3, 0.5, 1.0)),),
                     objects=(Object(mesh="sphere", mesh_params=(("segments", 8), ("rings", 4)),
                                     material=Material(ambient=BLACK, specular=BLACK)),),
                     lecture_form=frozenset(lecture))

    r = CpuRenderer()
    gl = r.render(scene(()), (64, 64)).rgba8
    lecture = r.render(scene(["E8"]), (64, 64)).rgba8
    assert (np.abs(gl.astype(int) - lecture.astype(int)).max()) > 5
    # GL: every pixel of a triangle has the colour of the triangle's last vertex.
    geo = r.geometry(scene(()), (64, 64))
    g = geo.objects[0]
    lights = lt.eye_lights(scene(()))
    vertex = lt.lit_color(lt.light(g.p_eye, g.n_eye, g.obj.material, lights,
                                   scene(()).light_model, lt.LightingOptions()), False)
    last = g.mesh.triangles[geo.ops.tri, 2]
    expected = np.floor(np.clip(vertex[last], 0, 1) * 255 + 0.5)
    pixels = gl.reshape(-1, 4)[geo.ops.pixel]
    assert np.array_equal(pixels[:, :3], expected[:, :3])
