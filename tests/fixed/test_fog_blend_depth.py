"""Fog (GL 2.1 section 3.10), blending (4.1.8) and the depth buffer, at known depths.

The triangle lies in the z = 0 plane and the eye at z = 3, so |z_eye| = 3 at every pixel."""

from __future__ import annotations

import math

import numpy as np

from app.core import spaces
from app.core.model import Blend, Camera, Fog, Object, Scene

from .conftest import BLACK, CENTRE, assert_pixel, triangle_scene

ORANGE = (1.0, 0.5, 0.0, 1.0)
FOG_BLUE = (0.0, 0.0, 1.0, 1.0)
Z = 3.0


def fogged(f: float) -> np.ndarray:
    return f * np.array(ORANGE[:3]) + (1.0 - f) * np.array(FOG_BLUE[:3])


def unlit(fog=None, **kw) -> Scene:
    return triangle_scene(lighting=False, fog=fog, object={"color": kw.pop("color", ORANGE)}, **kw)


def test_linear_fog_at_depth_3(renderer):
    frame = renderer.render(unlit(Fog(mode="linear", color=FOG_BLUE, start=1.0, end=5.0)), (64, 64))
    assert_pixel(frame, fogged((5.0 - Z) / (5.0 - 1.0)), what="f = (end - z) / (end - start)")
    assert frame.rgba8[CENTRE][3] == 255, "fog leaves alpha alone"


def test_exp_fog_at_depth_3(renderer):
    frame = renderer.render(unlit(Fog(mode="exp", color=FOG_BLUE, density=0.2)), (64, 64))
    assert_pixel(frame, fogged(math.exp(-0.2 * Z)), what="f = exp(-density z)")


def test_exp2_fog_at_depth_3(renderer):
    frame = renderer.render(unlit(Fog(mode="exp2", color=FOG_BLUE, density=0.2)), (64, 64))
    assert_pixel(frame, fogged(math.exp(-((0.2 * Z) ** 2))), what="f = exp(-(density z)^2)")


def test_fog_distance_is_abs_z_eye_interpolated_perspective_correctly(renderer):
    # A triangle tilted away from the eye: each pixel's |z_eye| comes from its depth.
    scene = Scene(
        camera=Camera(eye=(0.0, 0.0, 3.0), fov_y=60.0),
        lighting=False,
        fog=Fog(mode="linear", color=BLACK, start=0.0, end=8.0),
        objects=(
            Object(
                mesh="triangle",
                mesh_params=(("size", 3.0),),
                rotate=(-70.0, 0.0, 0.0),
                color=(1.0, 1.0, 1.0, 1.0),
            ),
        ),
    )
    frame = renderer.render(scene, (64, 64))
    view_from_clip = np.linalg.inv(spaces.clip_from_view(scene.camera, 1.0))
    checked = 0
    for row, col in ((32, 32), (45, 32), (55, 32), (40, 10), (40, 50)):
        depth = float(frame.depth[row, col])
        assert depth < 1.0, f"pixel {(row, col)} must be on the triangle"
        ndc = np.array([(col + 0.5) / 32 - 1, 1 - (row + 0.5) / 32, 2 * depth - 1, 1.0])
        eye = view_from_clip @ ndc
        z = abs(eye[2] / eye[3])
        assert_pixel(frame, [(8.0 - z) / 8.0] * 3, at=(row, col), what=f"|z_eye| = {z:.3f}")
        checked += 1
    assert checked == 5


def test_radial_fog_is_per_vertex_on_mesa(renderer):
    # GL_NV_fog_distance: Mesa computes sqrt(x^2 + y^2 + z^2) at the vertices and interpolates
    # it, so at the centre the distance lies between the vertices' (3.17 .. 3.32), not the
    # per-pixel 3.0 a per-fragment radial distance gives.
    fog = Fog(mode="linear", color=FOG_BLUE, start=1.0, end=5.0, distance="radial")
    frame = renderer.render(unlit(fog, color=(1.0, 1.0, 1.0, 1.0)), (64, 64))
    if frame.info.get("radial_fog_unavailable"):
        return
    assert frame.info["radial_fog_per_vertex"] is True
    vertex_d = [math.sqrt(x * x + y * y + Z * Z) for x, y in ((-1, -1), (1, -0.6), (-0.2, 1))]
    f_range = sorted((5.0 - d) / 4.0 for d in vertex_d)
    got = frame.rgba8[CENTRE][0] / 255.0
    assert f_range[0] - 3 / 255 <= got <= f_range[1] + 3 / 255, (got, f_range)
    assert got < (5.0 - Z) / 4.0 - 10 / 255, "more fog than the per-pixel distance gives"


def test_linear_fog_with_start_equal_to_end_follows_mesas_rule(renderer):
    # GL leaves it undefined. Mesa (prog_statevars.c) uses scale 1, bias -end:
    # f = clamp(z - end, 0, 1): fully fogged in front of `end`, clearing behind it.
    for end, f in ((2.5, 0.5), (3.0, 0.0), (3.5, 0.0), (1.0, 1.0)):
        fog = Fog(mode="linear", color=FOG_BLUE, start=end, end=end)
        assert_pixel(renderer.render(unlit(fog), (64, 64)), fogged(f), what=f"start=end={end}")


def test_blending_src_alpha_over_a_known_background(renderer):
    background = (0.2, 0.4, 0.6, 1.0)
    src = (1.0, 0.5, 0.0, 0.25)
    scene = unlit(color=src, background=background)
    scene = scene.__class__(
        **{
            **scene.__dict__,
            "objects": (
                Object(mesh="triangle", color=src, blend=Blend("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA")),
            ),
        }
    )
    frame = renderer.render(scene, (64, 64))
    a = src[3]
    expected = a * np.array(src) + (1 - a) * np.array(background)
    assert_pixel(frame, expected, what="A_s src + (1 - A_s) dst", channels=4)


def test_the_lectures_exercise_is_one_minus_dst_color_one(renderer):
    background = (0.2, 0.4, 0.6, 1.0)
    scene = unlit(background=background)
    scene = scene.__class__(
        **{
            **scene.__dict__,
            "objects": (
                Object(mesh="triangle", color=ORANGE, blend=Blend("ONE_MINUS_DST_COLOR", "ONE")),
            ),
        }
    )
    frame = renderer.render(scene, (64, 64))
    d, s = np.array(background[:3]), np.array(ORANGE[:3])
    assert_pixel(frame, (1 - d) * s + d, what="((1 - R_d) R_s, ...) + (R_d, ...)")


def test_window_depth_of_the_plane(renderer):
    frame = renderer.render(unlit(), (64, 64))
    n, f = 0.5, 20.0
    z_ndc = ((f + n) / (n - f) * -Z + 2 * f * n / (n - f)) / Z
    assert abs(float(frame.depth[CENTRE]) - (z_ndc + 1) / 2) < 1e-5
    assert float(frame.depth[0, 0]) == 1.0, "cleared depth where nothing was drawn"


def test_transparent_in_front_with_depth_mask_off(renderer):
    opaque = Object(mesh="triangle", color=(1.0, 0.0, 0.0, 1.0))
    glass = Object(
        mesh="triangle",
        color=(0.0, 0.0, 1.0, 0.5),
        translate=(0.0, 0.0, 0.5),
        blend=Blend("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA"),
        depth_mask=False,
    )
    scene = unlit()
    scene = scene.__class__(**{**scene.__dict__, "objects": (opaque, glass)})
    frame = renderer.render(scene, (64, 64))
    assert_pixel(frame, (0.5, 0.0, 0.5), at=(34, 32), what="half blue over red")
    only_opaque = renderer.render(
        scene.__class__(**{**scene.__dict__, "objects": (opaque,)}), (64, 64)
    )
    assert frame.depth[34, 32] == only_opaque.depth[34, 32], "glDepthMask(GL_FALSE) kept z"


def test_depth_test_off_draws_behind_over_front(renderer):
    near = Object(mesh="triangle", color=(1.0, 0.0, 0.0, 1.0), translate=(0.0, 0.0, 0.5))
    far = Object(mesh="triangle", color=(0.0, 1.0, 0.0, 1.0), depth_test=False)
    scene = unlit()
    tested = renderer.render(
        scene.__class__(
            **{
                **scene.__dict__,
                "objects": (near, Object(mesh="triangle", color=(0.0, 1.0, 0.0, 1.0))),
            }
        ),
        (64, 64),
    )
    untested = renderer.render(
        scene.__class__(**{**scene.__dict__, "objects": (near, far)}), (64, 64)
    )
    assert_pixel(tested, (1.0, 0.0, 0.0), at=(34, 32), what="GL_LESS keeps the near one")
    assert_pixel(untested, (0.0, 1.0, 0.0), at=(34, 32), what="no depth test: last drawn wins")
