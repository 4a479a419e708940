"""Closed forms at chosen pixels: the triangle (z = 0, normal +z) seen from (0, 0, 4), one
term at a time; fog end points; depth; the framebuffer the viewer hands in."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest

from app.core.features import Features
from app.core.model import (
    ColorMaterial,
    Fog,
    Light,
    LightModel,
    Material,
    Object,
    Scene,
    Shading,
)
from app.core.spaces import clip_from_view, view_from_world

from .scenes import (
    BLACK,
    CENTER,
    DARK,
    GOLD_DIFFUSE,
    SIZE,
    assert_pixel,
    surface_point,
    to8,
    triangle_scene,
    unit,
    white_light,
)

L45 = tuple(unit([0.0, 1.0, 1.0]))
N_L45 = math.sqrt(0.5)
BIG = (("size", 2.0),)  # a triangle that fills most of the 64x64 view


def test_gold_triangle_under_gl_defaults(gpu):
    """The TECH-NOTES check: diffuse + 0.2 * 0.2 = (209, 155, 39)."""
    frame = gpu.render(triangle_scene(Material(diffuse=GOLD_DIFFUSE)), SIZE)
    assert frame.rgba8[CENTER[1], CENTER[0]].tolist() == [209, 155, 39, 255]


def test_emission_alone(gpu):
    scene = triangle_scene(replace(DARK, emission=(0.3, 0.5, 0.7, 1.0)), lights=(),
                           ambient=BLACK)
    assert_pixel(gpu.render(scene, SIZE), (0.3, 0.5, 0.7), what="m_emi")


def test_global_ambient_alone(gpu):
    scene = triangle_scene(replace(DARK, ambient=(0.5, 0.4, 0.3, 1.0)), lights=(),
                           ambient=(0.6, 0.5, 0.4, 1.0))
    assert_pixel(gpu.render(scene, SIZE), (0.3, 0.2, 0.12), what="a_glob (x) m_amb")


def test_light_ambient_alone(gpu):
    scene = triangle_scene(replace(DARK, ambient=(0.8, 0.6, 0.4, 1.0)),
                           lights=(white_light(ambient=(0.5, 0.5, 0.5, 1.0)),), ambient=BLACK)
    assert_pixel(gpu.render(scene, SIZE), (0.4, 0.3, 0.2), what="i_amb")


def test_diffuse_alone(gpu):
    scene = triangle_scene(replace(DARK, diffuse=(0.9, 0.6, 0.3, 1.0)),
                           lights=(white_light(direction=L45),), ambient=BLACK)
    assert_pixel(gpu.render(scene, SIZE), N_L45 * np.array([0.9, 0.6, 0.3]), what="i_diff")


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_blinn_specular_alone(gpu, shading):
    scene = triangle_scene(replace(DARK, specular=(1.0, 0.5, 0.25, 1.0), shininess=10.0),
                           lights=(white_light(direction=L45),), ambient=BLACK, shading=shading)
    n_h = math.cos(math.radians(22.5))
    assert_pixel(gpu.render(scene, SIZE), n_h**10 * np.array([1.0, 0.5, 0.25]),
                 what="i_spec, Blinn")


def test_phong_specular_alone(gpu):
    scene = triangle_scene(replace(DARK, specular=(0.8, 0.8, 0.8, 1.0), shininess=2.0),
                           lights=(white_light(direction=L45),), ambient=BLACK,
                           specular="phong")
    assert_pixel(gpu.render(scene, SIZE), (0.4, 0.4, 0.4), what="i_spec, Phong: (r.v)^2 = 0.5")


def test_shininess_zero_is_full_specular(gpu):
    """pow(0, 0) = 1 territory: with m = 0 the highlight is s_cm s_cl wherever n . l > 0."""
    for specular in ("blinn", "phong"):
        scene = triangle_scene(replace(DARK, specular=(0.4, 0.4, 0.4, 1.0), shininess=0.0),
                               lights=(white_light(direction=unit([0.0, 0.999, 0.04])),),
                               ambient=BLACK, specular=specular, shading="phong")
        assert_pixel(gpu.render(scene, SIZE), (0.4, 0.4, 0.4), what=f"{specular}, m = 0")


def _phong_point_scene(light: Light, material: Material, **kw) -> Scene:
    return triangle_scene(material, lights=(light,), ambient=BLACK, shading="phong",
                          obj={"mesh_params": BIG}, **kw)


@pytest.mark.parametrize("at", [CENTER, (12, 40), (44, 20)])
def test_point_light_attenuation(gpu, at):
    pos = np.array([0.5, 0.5, 2.0])
    k = (0.5, 0.2, 0.1)
    light = white_light(type="point", position=tuple(pos), constant_attenuation=k[0],
                        linear_attenuation=k[1], quadratic_attenuation=k[2])
    scene = _phong_point_scene(light, replace(DARK, diffuse=(0.9, 0.7, 0.5, 1.0)))
    p = surface_point(scene.camera, SIZE, at)
    dist = np.linalg.norm(pos - p)
    n_l = unit(pos - p)[2]
    att = 1.0 / (k[0] + k[1] * dist + k[2] * dist**2)
    assert_pixel(gpu.render(scene, SIZE), att * n_l * np.array([0.9, 0.7, 0.5]), at=at,
                 what=f"d = {att:.4f}, n.l = {n_l:.4f}")


@pytest.mark.parametrize("at", [CENTER, (40, 32), (50, 32), (32, 10)])
def test_spotlight_cone(gpu, at):
    pos = np.array([0.0, 0.0, 2.0])
    light = white_light(type="spot", position=tuple(pos), spot_direction=(0.0, 0.0, -1.0),
                        spot_cutoff=20.0, spot_exponent=2.0)
    scene = _phong_point_scene(light, replace(DARK, diffuse=(1.0, 1.0, 1.0, 1.0)))
    p = surface_point(scene.camera, SIZE, at)
    l = unit(pos - p)
    cos_dir = l[2]  # -l . (0, 0, -1)
    spot = cos_dir**2 if cos_dir >= math.cos(math.radians(20.0)) else 0.0
    assert abs(cos_dir - math.cos(math.radians(20.0))) > 1e-3  # not on the cone's edge
    assert_pixel(gpu.render(scene, SIZE), [spot * l[2]] * 3, at=at,
                 what=f"c_spot = {spot:.4f} at {math.degrees(math.acos(cos_dir)):.1f} deg")


@pytest.mark.parametrize("at", [CENTER, (10, 50)])
def test_local_viewer(gpu, at):
    scene = triangle_scene(replace(DARK, specular=(1.0, 1.0, 1.0, 1.0), shininess=8.0),
                           lights=(white_light(direction=L45),), ambient=BLACK, shading="phong",
                           light_model=LightModel(ambient=BLACK, local_viewer=True),
                           obj={"mesh_params": BIG})
    p = surface_point(scene.camera, SIZE, at)
    v = unit(np.array(scene.camera.eye) - p)
    h = unit(np.array(L45) + v)
    assert_pixel(gpu.render(scene, SIZE), [h[2] ** 8] * 3, at=at, what="local viewer")


@pytest.mark.parametrize("shading", ["flat", "gouraud", "phong"])
def test_two_sided_lighting_shows_the_back_material(gpu, shading):
    back = Material(diffuse=(1.0, 0.0, 0.0, 1.0), ambient=BLACK)
    obj = {"rotate": (0.0, 180.0, 0.0), "back_material": back}
    two = triangle_scene(Material(), shading=shading, obj=obj,
                         light_model=LightModel(two_side=True))
    one = triangle_scene(Material(), shading=shading, obj=obj)
    assert_pixel(gpu.render(two, SIZE), (1.0, 0.0, 0.0), what="back material, -n")
    # one-sided: the front material, n pointing away from the light: global ambient only
    assert_pixel(gpu.render(one, SIZE), (0.04, 0.04, 0.04), what="front material, n away")


def test_alpha_is_the_diffuse_alpha(gpu):
    scene = triangle_scene(Material(diffuse=(0.5, 0.5, 0.5, 0.25)))
    assert gpu.render(scene, SIZE).rgba8[CENTER[1], CENTER[0], 3] == to8(0.25)


def test_color_material_replaces_ambient_and_diffuse(gpu):
    c = (0.2, 0.4, 0.6, 0.5)
    scene = triangle_scene(Material(), lights=(white_light(direction=L45),),
                           obj={"color": c, "color_material": ColorMaterial()})
    frame = gpu.render(scene, SIZE)
    assert_pixel(frame, np.array(c[:3]) * (N_L45 + 0.2), what="glColorMaterial")
    assert frame.rgba8[CENTER[1], CENTER[0], 3] == to8(0.5)


def test_separate_specular_clamps_the_parts_apart(gpu):
    """With E7's negative diffuse (-0.5) and a specular of 0.6: summed first 0.1, clamped
    apart 0 + 0.6."""
    material = replace(DARK, diffuse=(0.5 / N_L45,) * 3 + (1.0,), specular=(0.6, 0.6, 0.6, 1.0),
                       shininess=0.0)
    light = white_light(direction=tuple(unit([0.0, 1.0, -1.0])))
    base = triangle_scene(material, lights=(light,), ambient=BLACK, lecture_form={"E7"},
                          specular="phong", shading="phong")
    # f_i = 0 below the horizon: give the highlight from a second light above it
    up = white_light(direction=L45, diffuse=BLACK)
    base = replace(base, lights=(light, up), lecture_form=frozenset({"E7", "E2"}))
    summed = gpu.render(base, SIZE)
    separate = gpu.render(replace(base, light_model=LightModel(ambient=BLACK,
                                                               separate_specular=True)), SIZE)
    # E2 (no f) puts (r.v)^0 = 1 for both lights: specular 2 * 0.6 = 1.2 -> 1 apart
    assert_pixel(summed, [1.2 - 0.5] * 3, what="clamp(p + s)")
    assert_pixel(separate, [1.0] * 3, what="clamp(p) + clamp(s)")


def test_unlit_takes_the_object_colour(gpu):
    c = (0.32, 0.6, 0.92, 0.8)  # no exact halves (x.5 / 255): GL may round those either way
    scene = triangle_scene(obj={"color": c}, lighting=False)
    frame = gpu.render(scene, SIZE)
    assert frame.rgba8[CENTER[1], CENTER[0]].tolist() == to8(c).tolist()
    assert "lighting" not in frame.info["features"].split()


# --- Fog -------------------------------------------------------------------------------------

C = np.array([0.8, 0.6, 0.4])
C_FOG = np.array([0.2, 0.3, 0.9])


def _fog_scene(fog: Fog, lecture=()) -> Scene:
    return triangle_scene(obj={"color": (*C, 1.0), "mesh_params": BIG}, lighting=False,
                          fog=replace(fog, color=(*C_FOG, 1.0)), lecture_form=frozenset(lecture))


@pytest.mark.parametrize(
    ("fog", "f"),
    [(Fog(mode="linear", start=4.0, end=8.0), 1.0),  # z = 4 at the start: no fog
     (Fog(mode="linear", start=0.0, end=4.0), 0.0),  # z = 4 at the end: only fog
     (Fog(mode="linear", start=2.0, end=6.0), 0.5),
     (Fog(mode="linear", start=5.0, end=5.0), 1.0),  # start == end: 1 before end
     (Fog(mode="linear", start=3.0, end=3.0), 0.0),  # ... and 0 past it
     (Fog(mode="exp", density=0.25), math.exp(-1.0)),
     (Fog(mode="exp", density=0.0), 1.0),
     (Fog(mode="exp2", density=0.25), math.exp(-1.0)),
     (Fog(mode="exp2", density=100.0), 0.0)],
)
def test_fog_end_points(gpu, fog, f):
    """The plane z = 0 is at |z_eye| = 4 everywhere."""
    frame = gpu.render(_fog_scene(fog), SIZE)
    for at in (CENTER, (20, 45)):
        assert_pixel(frame, f * C + (1 - f) * C_FOG, at=at, what=f"{fog.mode}: f = {f:.4f}")


def test_fog_lecture_form_inverts_exp(gpu):
    f = math.exp(-1.0)
    frame = gpu.render(_fog_scene(Fog(mode="exp", density=0.25), lecture=("E3",)), SIZE)
    assert_pixel(frame, (1 - f) * C + f * C_FOG, what="E3: phi = f weights the fog colour")


def test_radial_fog_grows_off_axis(gpu):
    fog = Fog(mode="linear", start=3.0, end=6.0, distance="radial")
    scene = _fog_scene(fog)
    frame = gpu.render(scene, SIZE)
    for at in (CENTER, (25, 12), (50, 40)):
        assert frame.rgba8[at[1], at[0], 3] == 255
        p = surface_point(scene.camera, SIZE, at)
        z = np.linalg.norm(p - np.array(scene.camera.eye))
        f = (6.0 - z) / 3.0
        assert_pixel(frame, f * C + (1 - f) * C_FOG, at=at, what=f"radial z = {z:.4f}")


# --- Depth, framebuffers, timing -------------------------------------------------------------


def test_depth_is_window_z_and_one_where_nothing_is_drawn(gpu):
    scene = triangle_scene()
    frame = gpu.render(scene, SIZE)
    clip = clip_from_view(scene.camera, 1.0) @ view_from_world(scene.camera) @ [0, 0, 0, 1.0]
    z_window = clip[2] / clip[3] * 0.5 + 0.5
    assert frame.depth.shape == (64, 64)
    assert abs(frame.depth[CENTER[1], CENTER[0]] - z_window) < 1e-6
    assert frame.depth[0, 0] == 1.0 and frame.rgba8[0, 0].tolist() == [0, 0, 0, 0]


def test_image_rows_start_at_the_top(gpu):
    """The triangle's apex (-0.2, 1) is up: the top rows hold less of it than the bottom."""
    covered = gpu.render(triangle_scene(), SIZE).rgba8[..., 3] > 0
    assert covered[:32].sum() < covered[32:].sum()


def test_background_is_the_clear_colour(gpu):
    scene = triangle_scene(background=(0.1, 0.2, 0.35, 0.4))
    assert gpu.render(scene, SIZE).rgba8[0, 0].tolist() == to8((0.1, 0.2, 0.35, 0.4)).tolist()


def test_draw_into_a_given_framebuffer(ctx, gpu):
    scene = triangle_scene(Material(diffuse=GOLD_DIFFUSE))
    fbo = ctx.simple_framebuffer((48, 32))
    gpu.draw(scene, fbo)
    image = np.frombuffer(fbo.read(components=4), dtype=np.uint8).reshape(32, 48, 4)[::-1]
    assert (image == gpu.render(scene, (48, 32)).rgba8).all()
    fbo.release()


def test_a_renderer_on_a_given_context_shares_it(ctx):
    from app.gpu.renderer import GpuRenderer  # noqa: PLC0415

    renderer = GpuRenderer(ctx)
    assert renderer.ctx is ctx
    frame = renderer.render(triangle_scene(Material(diffuse=GOLD_DIFFUSE)), SIZE)
    assert frame.rgba8[CENTER[1], CENTER[0]].tolist() == [209, 155, 39, 255]
    renderer.release()  # releases its programs and buffers, not the context
    assert ctx.error == "GL_NO_ERROR"


def test_depth_mask_off_lets_later_objects_through(gpu):
    """A transparent object drawn first without depth writes does not hide what comes
    after; with depth writes it does (the wrong order is a lesson of its own)."""
    from app.core.model import Blend  # noqa: PLC0415

    near = Object(mesh="triangle", translate=(0.0, 0.0, 0.5), color=(0.0, 0.0, 1.0, 0.5),
                  blend=Blend("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA"), depth_mask=False)
    far = Object(mesh="triangle", color=(1.0, 0.0, 0.0, 1.0))
    scene = Scene(objects=(near, far), lighting=False)
    assert_pixel(gpu.render(scene, SIZE), (1.0, 0.0, 0.0), what="far drawn over")
    masked = replace(scene, objects=(replace(near, depth_mask=True), far))
    assert_pixel(gpu.render(masked, SIZE), (0.0, 0.0, 0.5), what="far hidden by depth")


def test_depth_test_off(gpu):
    near = Object(mesh="triangle", translate=(0.0, 0.0, 0.5), color=(0.0, 0.0, 1.0, 1.0))
    far = Object(mesh="triangle", color=(1.0, 0.0, 0.0, 1.0), depth_test=False)
    scene = Scene(objects=(near, far), lighting=False)
    assert_pixel(gpu.render(scene, SIZE), (1.0, 0.0, 0.0), what="no depth test: last wins")


def test_screen_space_interpolation_differs_from_perspective(gpu):
    light = white_light(type="point", position=(0.0, 1.5, 0.5))
    base = triangle_scene(Material(ambient=BLACK), lights=(light,), ambient=BLACK,
                          obj={"mesh_params": BIG, "rotate": (-70.0, 0.0, 0.0)})
    persp = gpu.render(base, SIZE).rgba8.astype(int)
    screen = gpu.render(replace(base, shading=Shading(interpolation="screen")), SIZE)
    assert abs(persp - screen.rgba8.astype(int)).max() > 5


def test_time_frame(gpu):
    scene = triangle_scene()
    t = gpu.time_frame(scene, (64, 64), repeats=5)
    t_all = gpu.time_frame(scene, (64, 64), repeats=5, features=Features.everything())
    assert 0 < t < 1 and 0 < t_all < 1


def test_a_standalone_renderer_is_not_the_process_default_context():
    """The viewer's moderngl.create_context() detects pyglet's context only while no
    default context is recorded: a GpuRenderer made earlier must not become that default."""
    import moderngl  # noqa: PLC0415

    from app.gpu.renderer import GpuRenderer  # noqa: PLC0415

    before = getattr(getattr(moderngl, "_store", None), "default_context", None)
    renderer = GpuRenderer()
    try:
        assert getattr(getattr(moderngl, "_store", None), "default_context", None) is before
    finally:
        renderer.release()


def test_a_renderer_with_its_own_context_leaves_the_callers_current(gpu):
    """Another renderer's own context is current only while it works: the caller's (here
    the session's) is current again after its creation, each render and its release. EGL
    or GLX, whichever the machine gave (app/gl_current.py reads both)."""
    from app.gl_current import helper  # noqa: PLC0415
    from app.gpu.renderer import GpuRenderer  # noqa: PLC0415

    api = gpu._standalone.api
    current = helper(api) if api else None
    if current is None or gpu._standalone.kind == "window":
        pytest.skip(f"the current context cannot be read here ({gpu.gl_context})")
    gpu.ctx.__enter__()
    ours = current.context()
    assert ours
    other = GpuRenderer()
    assert current.context() == ours
    frame = other.render(triangle_scene(Material(diffuse=GOLD_DIFFUSE)), SIZE)
    assert frame.rgba8[CENTER[1], CENTER[0]].tolist() == [209, 155, 39, 255]
    assert current.context() == ours
    other.release()
    assert current.context() == ours
    assert gpu.render(triangle_scene(), (8, 8)).rgba8[4, 4, 3] == 255
