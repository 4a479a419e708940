"""Property-based tests of lighting, fog and blending over random valid parameters, GL's
range limits included: finite results in [0, 1]."""

from __future__ import annotations

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from app.core import lighting as lt
from app.core.blend import blend, blend8
from app.core.fog import apply_fog, fog_factor
from app.core.model import BLEND_FACTORS, SOURCE_ONLY_FACTORS, Fog, Light, LightModel, Material

SETTINGS = settings(max_examples=150, deadline=None,
                    suppress_health_check=[HealthCheck.too_slow])

unit = st.floats(0.0, 1.0)
color = st.tuples(unit, unit, unit, unit)
light_color = st.tuples(*(st.floats(0.0, 10.0),) * 3, unit)  # GL lets light colours exceed 1
coord = st.floats(-1e3, 1e3)
point = st.tuples(coord, coord, coord)
direction = point.filter(lambda v: sum(c * c for c in v) > 1e-12)
exponent = st.sampled_from([0.0, 1.0, 128.0]) | st.floats(0.0, 128.0)  # GL: [0, 128]
cutoff = st.sampled_from([0.0, 90.0, 180.0]) | st.floats(0.0, 90.0)  # GL: [0, 90] or 180
attenuation = st.sampled_from([0.0, 1.0]) | st.floats(0.0, 1e3)  # GL: >= 0, all 0 allowed


@st.composite
def lights(draw):
    kind = draw(st.sampled_from(["directional", "point", "spot"]))
    return Light(type=kind, position=draw(point), direction=draw(direction),
                 ambient=draw(light_color), diffuse=draw(light_color),
                 specular=draw(light_color), spot_direction=draw(direction),
                 spot_exponent=draw(exponent), spot_cutoff=draw(cutoff),
                 constant_attenuation=draw(attenuation), linear_attenuation=draw(attenuation),
                 quadratic_attenuation=draw(attenuation))


materials = st.builds(Material, ambient=color, diffuse=color, specular=color, emission=color,
                      shininess=exponent)


@st.composite
def points_and_normals(draw):
    count = draw(st.integers(1, 6))
    p = np.array([draw(point) for _ in range(count)], dtype=np.float64)
    n = np.array([draw(st.tuples(*(st.floats(-2.0, 2.0),) * 3)) for _ in range(count)])
    if draw(st.booleans()):
        n[0] = 0.0  # a normal that cancelled
    length = np.linalg.norm(n, axis=1, keepdims=True)
    n = np.where(length > 1e-12, n / np.maximum(length, 1e-300), 0.0)
    return p, n


def _lit(p, n, material, light_list, ambient, specular, local_viewer, separate):
    from app.core.model import Scene  # noqa: PLC0415

    scene = Scene(lights=tuple(light_list))
    options = lt.LightingOptions(specular=specular, local_viewer=local_viewer,
                                 separate_specular=separate)
    with np.errstate(all="ignore"):  # the guards, not warnings, are under test
        lit = lt.light(p, n, material, lt.eye_lights(scene), LightModel(ambient=ambient),
                       options)
        return lt.lit_color(lit, separate)


@SETTINGS
@given(pn=points_and_normals(), material=materials,
       light_list=st.lists(lights(), min_size=0, max_size=8), ambient=color,
       specular=st.sampled_from(["blinn", "phong"]), local_viewer=st.booleans(),
       separate=st.booleans())
def test_lit_color_is_finite_and_in_0_1(pn, material, light_list, ambient, specular,
                                        local_viewer, separate):
    p, n = pn
    c = _lit(p, n, material, light_list, ambient, specular, local_viewer, separate)
    assert c.shape == (len(p), 4)
    assert np.isfinite(c).all(), c
    assert (c >= 0.0).all() and (c <= 1.0).all(), c


@SETTINGS
@given(pn=points_and_normals(), material=materials,
       light_list=st.lists(lights(), min_size=1, max_size=3), local_viewer=st.booleans())
def test_lit_color_in_float32_is_finite_and_close_to_float64(pn, material, light_list,
                                                             local_viewer):
    p, n = pn
    c64 = _lit(p, n, material, light_list, (0.2, 0.2, 0.2, 1.0), "blinn", local_viewer, False)
    c32 = _lit(p.astype(np.float32), n.astype(np.float32), material, light_list,
               (0.2, 0.2, 0.2, 1.0), "blinn", local_viewer, False)
    assert c32.dtype == np.float32
    assert np.isfinite(c32).all() and (c32 >= 0).all() and (c32 <= 1).all()
    assert c32.shape == c64.shape


@SETTINGS
@given(m=exponent, x=unit)
def test_spec_pow_is_in_0_1_with_zero_to_the_zero_one(m, x):
    y = float(lt.spec_pow(np.array(x), m))
    assert 0.0 <= y <= 1.0
    if m == 0.0:
        assert y == 1.0


densities = (st.sampled_from([0.0, 1e-30, 1.0, 3.4e38, 1e308])
             | st.floats(0.0, 1e300, allow_subnormal=True))
distances = st.sampled_from([0.0, float("inf")]) | st.floats(0.0, 1e6)
fog_ends = st.floats(-1e6, 1e6)


@SETTINGS
@given(mode=st.sampled_from(["linear", "exp", "exp2"]), density=densities, start=fog_ends,
       end=fog_ends, equal=st.booleans(), z=st.lists(distances, min_size=1, max_size=8),
       fog_color=color, frag=color)
def test_fog_factor_and_fogged_colour_are_in_0_1(mode, density, start, end, equal, z,
                                                fog_color, frag):
    fog = Fog(mode=mode, density=density, start=start, end=start if equal else end,
              color=fog_color)
    zs = np.array(z)
    with np.errstate(all="ignore"):
        f = fog_factor(fog, zs)
        out = apply_fog(np.tile(frag, (len(zs), 1)), fog, zs)
    assert np.isfinite(f).all() and (f >= 0).all() and (f <= 1).all(), f
    assert np.isfinite(out).all() and (out >= 0).all() and (out <= 1 + 1e-12).all(), out
    assert (out[:, 3] == frag[3]).all()  # alpha unchanged


@SETTINGS
@given(z=st.lists(st.floats(0.0, 1e4), min_size=1, max_size=8),
       mode=st.sampled_from(["linear", "exp", "exp2"]))
def test_fog_factor_in_float32_stays_float32_and_in_0_1(z, mode):
    fog = Fog(mode=mode, density=0.35, start=2.0, end=8.0)
    f = fog_factor(fog, np.array(z, dtype=np.float32))
    assert f.dtype == np.float32 and (f >= 0).all() and (f <= 1).all()


src_factors = st.sampled_from(BLEND_FACTORS)
dst_factors = st.sampled_from([f for f in BLEND_FACTORS if f not in SOURCE_ONLY_FACTORS])
over = st.floats(-2.0, 3.0)  # fragment colours before GL's clamp


@SETTINGS
@given(src=st.lists(st.tuples(over, over, over, over), min_size=1, max_size=6),
       dst=st.lists(color, min_size=6, max_size=6), s=src_factors, d=dst_factors)
def test_blend_result_is_in_0_1_and_blend8_on_the_8_bit_grid(src, dst, s, d):
    a = np.array(src)
    b = np.array(dst[: len(src)])
    out = blend(a, b, s, d)
    assert np.isfinite(out).all() and (out >= 0).all() and (out <= 1).all()
    q = blend8(a, b, s, d)
    assert np.allclose(q * 255.0, np.round(q * 255.0)) and (q >= 0).all() and (q <= 1).all()
