"""Each term of lighting.glsl alone, evaluated on the GPU with run-time inputs (uniforms,
so the compiler folds nothing) against its closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest

from app.core.features import Features
from app.core.model import Fog, Light, LightModel, Material, Object, Scene
from app.gpu import layout
from app.gpu.renderer import pack_fog, pack_material

from .probe import probe
from .scenes import unit

Z = (0.0, 0.0, 1.0)
L45 = tuple(unit([0.0, 1.0, 1.0]))  # 45 degrees from the normal +z
ONES = (1.0, 1.0, 1.0)
EPS = 2e-6


def close(got, want, eps=EPS):
    return np.allclose(got, want, rtol=eps, atol=eps)


# --- GL's power ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("x", "m", "want"),
    [(0.0, 0.0, 1.0), (0.3, 0.0, 1.0), (0.0, 5.0, 0.0), (0.5, 2.0, 0.25), (-0.5, 3.0, 0.0),
     (-0.5, 0.0, 1.0), (0.99, 128.0, 0.99**128), (1.0, 128.0, 1.0)],
)
def test_spec_pow_follows_gl(ctx, x, m, want):
    """0^0 = 1 (GL's rule, where llvmpipe's pow(0, 0) gives 0) and a negative base is
    clamped to 0 before the power."""
    got = probe(ctx, "spec_pow(u_x, u_m)", x=x, m=m)[0]
    assert close(got, want, 1e-5), f"spec_pow({x}, {m}) = {got}, GL gives {want}"


@pytest.mark.parametrize(("x", "m", "want"), [(-0.5, 2.0, 0.25), (-0.5, 3.0, -0.125),
                                              (0.0, 0.0, 1.0), (0.25, 0.5, 0.5)])
def test_lecture_pow_is_the_real_power(ctx, x, m, want):
    got = probe(ctx, "lecture_pow(u_x, u_m)", {"LECTURE_E2": 1, "SPECULAR_PHONG": 1}, x=x, m=m)[0]
    assert close(got, want), f"lecture_pow({x}, {m}) = {got}, want {want}"


# --- Diffuse ---------------------------------------------------------------------------------


def test_i_diff_is_cosine_times_colours(ctx):
    got = probe(ctx, "i_diff(u_n, u_l, u_m * u_s), 1.0", n=Z, l=L45, m=(0.8, 0.6, 0.4),
                s=(1.0, 0.5, 0.25))
    assert close(got[:3], math.sqrt(0.5) * np.array([0.8, 0.3, 0.1]))


def test_i_diff_is_zero_on_the_dark_side_and_negative_in_the_lecture_form(ctx):
    back = (0.0, 0.0, -1.0)
    assert close(probe(ctx, "i_diff(u_n, u_l, u_m * u_s), 1.0", n=Z, l=back, m=ONES, s=ONES)[:3],
                 0.0)
    e7 = probe(ctx, "i_diff(u_n, u_l, u_m * u_s), 1.0", {"LECTURE_E7": 1}, n=Z, l=back, m=ONES,
               s=ONES)
    assert close(e7[:3], -1.0), "E7: n . l as written is -1 here"


# --- Specular --------------------------------------------------------------------------------


def test_i_spec_blinn_closed_form(ctx):
    got = probe(ctx, "i_spec_blinn(u_n, u_l, u_v, u_m, u_ms * u_ss), 1.0", n=Z, l=L45, v=Z,
                m=10.0, ms=(1.0, 0.5, 0.25), ss=ONES)
    n_h = math.cos(math.radians(22.5))  # h halves the 45 degrees between l and v
    assert close(got[:3], n_h**10 * np.array([1.0, 0.5, 0.25]), 1e-5)


def test_i_spec_blinn_pow_zero_zero(ctx):
    """n . h = 0 exactly with n . l > 0 (v below the surface) and m = 0: GL's 0^0 = 1."""
    l = (0.6, 0.0, 0.8)
    v = (0.6, 0.0, -0.8)  # h = (1, 0, 0), perpendicular to n
    got = probe(ctx, "i_spec_blinn(u_n, u_l, u_v, u_m, u_ms * u_ss), 1.0", n=Z, l=l, v=v, m=0.0,
                ms=ONES, ss=ONES)
    assert close(got[:3], 1.0)


def test_i_spec_blinn_is_zero_when_l_is_minus_v_and_on_the_dark_side(ctx):
    expr = "i_spec_blinn(u_n, u_l, u_v, u_m, u_ms * u_ss), 1.0"
    minus_v = probe(ctx, expr, n=(0.0, 0.0, -1.0), l=(0.0, 0.0, -1.0), v=Z, m=0.0, ms=ONES,
                    ss=ONES)
    assert np.isfinite(minus_v).all() and close(minus_v[:3], 0.0), "l = -v: h is undefined"
    dark = probe(ctx, expr, n=Z, l=(0.0, 0.6, -0.8), v=Z, m=1.0, ms=ONES, ss=ONES)
    assert close(dark[:3], 0.0), "f_i = 0 where n . l <= 0"


def test_i_spec_blinn_lecture_form_does_not_depend_on_n(ctx):
    expr = "i_spec_blinn(u_n, u_l, u_v, u_m, u_ms * u_ss), 1.0"
    a = probe(ctx, expr, {"LECTURE_E1": 1}, n=Z, l=L45, v=Z, m=10.0, ms=ONES, ss=ONES)
    b = probe(ctx, expr, {"LECTURE_E1": 1}, n=(1.0, 0.0, 0.0), l=L45, v=Z, m=10.0, ms=ONES,
              ss=ONES)
    h_v = math.cos(math.radians(22.5))
    assert close(a[:3], h_v**10, 1e-5) and close(b, a)


def test_i_spec_phong_closed_form(ctx):
    defines = {"SPECULAR_PHONG": 1}
    expr = "i_spec_phong(u_n, u_l, u_v, u_m, u_ms * u_ss), 1.0"
    got = probe(ctx, expr, defines, n=Z, l=L45, v=Z, m=2.0, ms=(0.8, 0.8, 0.8), ss=ONES)
    assert close(got[:3], 0.5 * 0.8)  # r . v = cos 45 degrees


def test_i_spec_phong_lecture_form_lights_the_back_for_even_m(ctx):
    """E2: n . l = -1, r = -n, r . v = -1: (-1)^2 = 1 is a highlight GL does not have."""
    expr = "i_spec_phong(u_n, u_l, u_v, u_m, u_ms * u_ss), 1.0"
    kw = dict(n=Z, l=(0.0, 0.0, -1.0), v=Z, ms=ONES, ss=ONES)
    gl = probe(ctx, expr, {"SPECULAR_PHONG": 1}, m=2.0, **kw)
    even = probe(ctx, expr, {"SPECULAR_PHONG": 1, "LECTURE_E2": 1}, m=2.0, **kw)
    odd = probe(ctx, expr, {"SPECULAR_PHONG": 1, "LECTURE_E2": 1}, m=3.0, **kw)
    assert close(gl[:3], 0.0) and close(even[:3], 1.0) and close(odd[:3], 0.0)


# --- Attenuation and spotlights ---------------------------------------------------------------

ATT = {"ATTENUATION": 1, "N_POINT": 1}


@pytest.mark.parametrize(("k", "dist", "want"), [((1.0, 0.0, 0.0), 3.0, 1.0),
                                                 ((0.5, 0.25, 0.125), 2.0, 1 / 1.5),
                                                 ((0.0, 0.0, 1.0), 4.0, 1 / 16),
                                                 ((0.0, 0.0, 0.0), 1.0, 1e6),
                                                 ((0.0, 1.0, 0.0), 0.0, 1e6)])
def test_d_attenuation(ctx, k, dist, want):
    got = probe(ctx, "d(u_k, u_dist)", ATT, k=k, dist=dist)[0]
    assert np.isfinite(got) and close(got, want, 1e-5), f"d{k} at {dist} = {got}"


SPOT = {"N_SPOT": 1}
AXIS = (0.0, 0.0, -1.0)  # the spot points down -z; l points back up to it


@pytest.mark.parametrize(
    ("angle", "exponent", "cutoff", "want"),
    [(0.0, 0.0, 30.0, 1.0), (20.0, 2.0, 30.0, math.cos(math.radians(20)) ** 2),
     (40.0, 2.0, 30.0, 0.0), (0.0, 5.0, 0.0, 1.0), (89.0, 0.0, 90.0, 1.0),
     (90.5, 0.0, 90.0, 0.0), (120.0, 3.0, 180.0, 1.0)],
)
def test_c_spot(ctx, angle, exponent, cutoff, want):
    a = math.radians(angle)
    l = (0.0, math.sin(a), math.cos(a))  # from the point towards the light
    cos_cutoff = -1.0 if cutoff == 180.0 else math.cos(math.radians(cutoff))
    got = probe(ctx, "c_spot(u_l, u_s, u_e, u_c)", SPOT, l=l, s=AXIS, e=exponent, c=cos_cutoff)[0]
    assert close(got, want, 1e-5), f"c_spot at {angle} deg, cutoff {cutoff}: {got}, want {want}"


def test_c_spot_lecture_form_has_no_cone(ctx):
    a = math.radians(60.0)
    l = (0.0, math.sin(a), math.cos(a))
    got = probe(ctx, "c_spot(u_l, u_s, u_e, u_c)", {**SPOT, "LECTURE_E6": 1}, l=l, s=AXIS,
                e=1.0, c=math.cos(math.radians(30)))[0]
    assert close(got, 0.5)


# --- Ambient, emission, global ambient ---------------------------------------------------------


def test_ambient_terms_are_the_products_the_renderer_packs():
    """m_emi + a_glob (x) m_amb and i_amb = m_amb (x) s_amb do not vary over an object: the
    renderer packs them (core/lighting.py computes them) and the GLSL adds them as given."""
    m = Material(ambient=(0.2, 0.4, 0.6, 1.0), emission=(0.3, 0.2, 0.1, 1.0),
                 diffuse=(0.5, 0.5, 0.5, 1.5), specular=(1.0, 0.5, 0.25, 1.0), shininess=7.0)
    light = Light(type="point", ambient=(0.5, 0.5, 2.0, 1.0), diffuse=(1.0, 0.5, 0.25, 1.0))
    scene = Scene(light_model=LightModel(ambient=(0.5, 0.25, 1.0, 1.0)), lights=(light,),
                  objects=(Object(material=m),))
    features = Features.from_scene(scene)
    block = pack_material(scene.objects[0], scene, features)
    front = block["face"][0]
    assert close(front["scene"][:3], np.array([0.1, 0.1, 0.6]) + [0.3, 0.2, 0.1])
    assert close(front["scene"][3], 1.0) and front["m"] == 7.0  # GL clamps the lit alpha
    assert close(front["light"][0]["ambient"][:3], [0.1, 0.2, 1.2])
    assert close(front["light"][0]["diffuse"][:3], [0.5, 0.25, 0.125])
    assert close(front["light"][0]["specular"][:3], [1.0, 0.5, 0.25])


# --- Fog ---------------------------------------------------------------------------------------


def _fog_probe(ctx, fog: Fog, z: float, lecture=False, expr="fog_factor(u_z)"):
    defines = {"FOG": 1, f"FOG_{fog.mode.upper()}": 1}
    if lecture:
        defines["LECTURE_E3"] = 1
    blocks = {"FogBlock": (layout.BINDINGS["FogBlock"], pack_fog(fog).tobytes())}
    return probe(ctx, expr, defines, blocks=blocks, z=z)


@pytest.mark.parametrize(
    ("fog", "z", "want"),
    [(Fog(mode="linear", start=2.0, end=6.0), 2.0, 1.0),
     (Fog(mode="linear", start=2.0, end=6.0), 6.0, 0.0),
     (Fog(mode="linear", start=2.0, end=6.0), 5.0, 0.25),
     (Fog(mode="linear", start=2.0, end=6.0), 1.0, 1.0),  # clamped
     (Fog(mode="linear", start=2.0, end=6.0), 9.0, 0.0),
     (Fog(mode="linear", start=4.0, end=4.0), 3.9, 1.0),  # start == end: Mesa's rule
     (Fog(mode="linear", start=4.0, end=4.0), 4.0, 0.0),
     (Fog(mode="exp", density=0.5), 2.0, math.exp(-1.0)),
     (Fog(mode="exp", density=0.0), math.inf, 1.0),  # 0 * inf is not NaN here
     (Fog(mode="exp", density=1e30), 1e30, 0.0),
     (Fog(mode="exp2", density=0.5), 2.0, math.exp(-1.0)),
     (Fog(mode="exp2", density=0.25), 8.0, math.exp(-4.0))],
)
def test_fog_factor(ctx, fog, z, want):
    got = _fog_probe(ctx, fog, z)[0]
    assert np.isfinite(got) and close(got, want, 1e-5), f"{fog.mode} f({z}) = {got}, want {want}"


def test_apply_fog_gl_and_lecture(ctx):
    fog = Fog(mode="exp", density=0.5, color=(0.0, 0.0, 1.0, 1.0))
    f = math.exp(-1.0)
    gl = _fog_probe(ctx, fog, 2.0, expr="apply_fog(vec4(1.0, 0.0, 0.0, 0.5), u_z)")
    assert close(gl, [f, 0.0, 1.0 - f, 0.5]), "C' = f C + (1 - f) C_fog, alpha kept"
    e3 = _fog_probe(ctx, fog, 2.0, lecture=True, expr="apply_fog(vec4(1.0, 0.0, 0.0, 0.5), u_z)")
    assert close(e3, [1.0 - f, 0.0, f, 0.5]), "E3: phi = f weights the fog colour"
    lin = Fog(mode="linear", start=2.0, end=6.0, color=(0.0, 0.0, 1.0, 1.0))
    a = _fog_probe(ctx, lin, 5.0, expr="apply_fog(vec4(1.0, 0.0, 0.0, 1.0), u_z)")
    b = _fog_probe(ctx, lin, 5.0, lecture=True, expr="apply_fog(vec4(1.0, 0.0, 0.0, 1.0), u_z)")
    assert close(a, [0.25, 0.0, 0.75, 1.0]) and close(b, a), "LINEAR: the lecture agrees"
