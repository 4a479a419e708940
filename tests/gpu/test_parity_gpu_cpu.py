"""gpu against the cpu reference, one feature at a time: within 3/255 per channel away
from silhouettes (SEMANTICS.md, "Tolerances"). tests/parity covers random scenes; these
are chosen so that each Features switch, each erratum and each shading model is checked
on a scene where it matters."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from app.analysis.metrics import compare, silhouette_band
from app.core.materials import classic_materials
from app.core.model import (
    Blend,
    Camera,
    ColorMaterial,
    Fog,
    LightModel,
    Material,
    Object,
    Scene,
    Shading,
)
from app.cpu.pipeline import CpuRenderer

from .scenes import SPHERE, unit, white_light

SIZE = (64, 64)
TOLERANCE = 3  # 1/255 units

GOLD = classic_materials()["gold"]
RUBY = classic_materials()["ruby"]
SUN = white_light(direction=tuple(unit([0.4, 0.6, 1.0])))
LAMP = white_light(type="point", position=(1.2, 1.0, 2.0), constant_attenuation=0.6,
                   linear_attenuation=0.2, quadratic_attenuation=0.05)
SPOT = white_light(type="spot", position=(0.0, 1.5, 2.5), spot_direction=(0.0, -0.5, -1.0),
                   spot_cutoff=25.0, spot_exponent=6.0, constant_attenuation=0.8,
                   quadratic_attenuation=0.05)
COARSE = (("rings", 6), ("segments", 10))  # flat shading: big facets, few creases


def sphere(material=GOLD, params=SPHERE, **kw) -> Object:
    return Object(mesh="sphere", mesh_params=params, material=material, **kw)


NEAR_CAMERA = Camera(eye=(0.0, 0.0, 2.8), near=0.5, far=20.0)  # the sphere fills the view


def scene(objects=None, lights=(SUN,), shading="gouraud", specular="blinn",
          interpolation="perspective", light_model=None, **kw) -> Scene:
    kw.setdefault("camera", NEAR_CAMERA)
    return Scene(
        shading=Shading(model=shading, specular=specular, interpolation=interpolation),
        light_model=light_model or LightModel(),
        lights=tuple(lights),
        objects=tuple(objects or (sphere(),)),
        **kw,
    )


TILTED = Object(mesh="triangle", mesh_params=(("size", 2.0),), rotate=(-65.0, 0.0, 0.0),
                material=RUBY)
INSIDE = Camera(eye=(0.0, 0.0, 0.0), target=(0.3, 0.2, -1.0), near=0.1, far=10.0)
BACK = Material(ambient=(0.1, 0.1, 0.3, 1.0), diffuse=(0.2, 0.4, 0.9, 1.0),
                specular=(0.8, 0.8, 0.8, 1.0), shininess=20.0)
HALO = replace(GOLD, diffuse=(*GOLD.diffuse[:3], 0.5))

SCENES: dict[str, Scene] = {
    "gouraud blinn": scene(),
    "phong blinn": scene(shading="phong"),
    "phong phong": scene(shading="phong", specular="phong"),
    "gouraud phong": scene(specular="phong"),
    "flat": scene(objects=[sphere(params=COARSE)], shading="flat"),
    "flat phong specular": scene(objects=[sphere(params=COARSE)], shading="flat",
                                 specular="phong"),
    "screen gouraud": scene(objects=[TILTED], lights=(LAMP,), interpolation="screen"),
    "screen phong": scene(objects=[TILTED], lights=(LAMP, SPOT), shading="phong",
                          interpolation="screen"),
    "perspective gouraud, tilted": scene(objects=[TILTED], lights=(LAMP,)),
    "point light": scene(lights=(LAMP,), shading="phong"),
    "spotlight phong": scene(lights=(SPOT,), shading="phong"),
    "spotlight gouraud": scene(lights=(SPOT,)),
    "many lights": scene(lights=(SUN, replace(SUN, direction=(-1.0, 0.2, 0.5)), LAMP,
                                 replace(LAMP, position=(-2.0, -1.0, 1.0)), SPOT,
                                 replace(SPOT, position=(1.0, 0.0, 3.0))), shading="phong"),
    "local viewer": scene(shading="phong", light_model=LightModel(local_viewer=True)),
    "separate specular": scene(lights=(SUN, LAMP), light_model=LightModel(
        separate_specular=True)),
    "emission": scene(objects=[sphere(replace(GOLD, emission=(0.3, 0.0, 0.2, 1.0)))]),
    "colour material, ambient and diffuse": scene(objects=[sphere(
        color=(0.2, 0.7, 0.3, 1.0), color_material=ColorMaterial())]),
    "colour material, specular": scene(objects=[sphere(
        color=(0.2, 0.7, 0.9, 1.0), color_material=ColorMaterial("front", "specular"))],
        shading="phong"),
    "colour material, emission": scene(objects=[sphere(
        color=(0.3, 0.1, 0.0, 1.0), color_material=ColorMaterial("front", "emission"))]),
    "two-sided, inside a sphere": scene(
        objects=[sphere(params=(("rings", 12), ("segments", 24), ("radius", 2.0)),
                        back_material=BACK)],
        lights=(white_light(type="point", position=(0.5, 0.5, 0.0)),), camera=INSIDE,
        light_model=LightModel(two_side=True, local_viewer=True), shading="phong"),
    "two-sided gouraud, inside a sphere": scene(
        objects=[sphere(params=(("rings", 12), ("segments", 24), ("radius", 2.0)),
                        back_material=BACK, color=(0.9, 0.1, 0.1, 1.0),
                        color_material=ColorMaterial("back", "diffuse"))],
        lights=(white_light(type="point", position=(0.5, 0.5, 0.0)),), camera=INSIDE,
        light_model=LightModel(two_side=True)),
    "one-sided, inside a sphere": scene(
        objects=[sphere(params=(("rings", 12), ("segments", 24), ("radius", 2.0)))],
        lights=(white_light(type="point", position=(0.5, 0.5, 0.0)),), camera=INSIDE),
    "fog linear": scene(fog=Fog(mode="linear", start=3.0, end=5.0, color=(0.5, 0.6, 0.7, 1.0))),
    "fog exp": scene(fog=Fog(mode="exp", density=0.25, color=(0.5, 0.6, 0.7, 1.0))),
    "fog exp2 phong": scene(shading="phong",
                            fog=Fog(mode="exp2", density=0.2, color=(0.5, 0.6, 0.7, 1.0))),
    "fog radial": scene(objects=[TILTED], lights=(LAMP,), fog=Fog(
        mode="linear", start=2.0, end=8.0, distance="radial", color=(0.9, 0.9, 0.9, 1.0))),
    "unlit with fog": scene(objects=[sphere(color=(0.9, 0.3, 0.1, 1.0))], lighting=False,
                            fog=Fog(mode="exp", density=0.2, color=(0.1, 0.1, 0.4, 1.0))),
    "blending": scene(objects=[
        sphere(translate=(-0.4, 0.0, -1.0)),
        sphere(RUBY, translate=(0.4, 0.2, 0.5), scale=(0.6, 0.6, 0.6), depth_mask=False,
               blend=Blend("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA")),
        sphere(HALO, translate=(0.0, -0.5, 0.8), scale=(0.4, 0.4, 0.4),
               blend=Blend("ONE_MINUS_DST_COLOR", "ONE"))],
        background=(0.1, 0.2, 0.3, 0.5)),
    "E1 blinn as written": scene(lecture_form=frozenset({"E1"}), shading="phong"),
    "E2 phong as written, even m": scene(
        objects=[sphere(replace(GOLD, shininess=2.0))], specular="phong", shading="phong",
        lecture_form=frozenset({"E2"})),
    "E2 phong as written, odd m": scene(
        objects=[sphere(replace(GOLD, shininess=3.0))], specular="phong",
        lecture_form=frozenset({"E2"})),
    "E3 fog as written": scene(lecture_form=frozenset({"E3"}),
                               fog=Fog(mode="exp", density=0.25, color=(0.5, 0.6, 0.7, 1.0))),
    "E3 linear fog as written": scene(lecture_form=frozenset({"E3"}), fog=Fog(
        mode="linear", start=3.0, end=5.0, color=(0.5, 0.6, 0.7, 1.0))),
    "E5 ambient not attenuated": scene(
        lights=(replace(LAMP, ambient=(0.3, 0.3, 0.3, 1.0)),
                replace(SPOT, ambient=(0.2, 0.2, 0.2, 1.0))), shading="phong",
        lecture_form=frozenset({"E5"})),
    "E6 spot without a cone": scene(lights=(replace(SPOT, spot_cutoff=8.0),), shading="phong",
                                    lecture_form=frozenset({"E6"})),
    "E7 diffuse without max": scene(lights=(SUN, LAMP), lecture_form=frozenset({"E7"})),
    "E8 flat face normals": scene(objects=[sphere(params=COARSE, rotate=(10.0, 20.0, 0.0))],
                                  shading="flat", lights=(SUN, LAMP),
                                  lecture_form=frozenset({"E8"})),
    "E8 flat, mirrored object": scene(
        objects=[sphere(params=COARSE, scale=(-1.0, 1.0, 1.0))], shading="flat",
        lecture_form=frozenset({"E8"})),
    # a whole shininess: E2's power of a negative number is NaN for a fractional one, which
    # numpy keeps and llvmpipe's max() drops (SEMANTICS.md E2: CPU and GPU disagree)
    "all errata": scene(objects=[sphere(replace(GOLD, shininess=51.0))],
                        lights=(SUN, LAMP, SPOT), shading="phong", specular="phong",
                        lecture_form=frozenset({"E1", "E2", "E3", "E4", "E5", "E6", "E7"}),
                        fog=Fog(mode="exp2", density=0.2)),
    "two-sided flat with a back light": scene(
        objects=[Object(mesh="triangle", rotate=(0.0, 160.0, 0.0), material=GOLD,
                        back_material=BACK)],
        lights=(white_light(direction=(0.2, 0.1, 1.0)),), shading="flat",
        light_model=LightModel(two_side=True, separate_specular=True)),
}


# Where the cpu reference departs from GL (and the gpu and Mesa's fixed function agree):
# reported to the cpu's owner, checked against the fixed-function oracle below meanwhile.
CPU_KNOWN_DEVIATIONS: dict[str, str] = {}  # none left: separate specular is fixed


def _band(ref, flat: bool) -> np.ndarray:
    """The silhouette band; for flat shading also the creases between facets."""
    if flat:
        return silhouette_band(ref.info["object_ids"], ref.depth,
                               triangle_ids=ref.info["triangle_ids"], rgba8=ref.rgba8)
    return silhouette_band(ref.info["object_ids"], ref.depth)


@pytest.mark.parametrize("name", list(SCENES))
def test_gpu_matches_cpu(gpu, name):
    if name in CPU_KNOWN_DEVIATIONS:
        pytest.xfail(CPU_KNOWN_DEVIATIONS[name])
    s = SCENES[name]
    # a fresh cpu renderer per scene: its geometry cache is not what is tested here
    ref = CpuRenderer().render(s, SIZE)
    got = gpu.render(s, SIZE)
    band = _band(ref, s.shading.model == "flat")
    m = compare(ref.rgba8, got.rgba8, band)
    compared = int(((ref.rgba8[..., 3] > 0) & ~band).sum())
    assert compared > 300, f"{name}: only {compared} covered pixels are compared"
    assert m.max_abs <= TOLERANCE, f"{name}: {describe(m)}"


def describe(m) -> str:
    return (f"max {m.max_abs:.0f}/255, rmse {m.rmse:.2f}, {100 * m.over_2:.2f}% over 2/255, "
            f"{m.pixels} px compared, band {m.band_pixels} px (max {m.band_max_abs:.0f})")


@pytest.mark.parametrize("shading", ["gouraud", "flat"])
def test_separate_specular_matches_the_fixed_function(gpu, shading):
    """GL_SEPARATE_SPECULAR_COLOR as Mesa draws it: primary and secondary clamped at the
    vertices, interpolated apart, summed per fragment."""
    fixed = pytest.importorskip("app.fixed.renderer")
    s = replace(SCENES["separate specular"], shading=Shading(model=shading))
    try:
        oracle = fixed.FixedRenderer()
    except Exception as exc:  # noqa: BLE001  (no compatibility context here)
        pytest.skip(f"fixed-function renderer unavailable: {exc}")
    try:
        want = oracle.render(s, SIZE)
    finally:
        oracle.close()
    got = gpu.render(s, SIZE)
    m = compare(want.rgba8, got.rgba8)
    assert m.max_abs <= TOLERANCE, describe(m)


def test_gpu_depth_matches_cpu(gpu):
    s = SCENES["blending"]
    ref = CpuRenderer().render(s, SIZE)
    got = gpu.render(s, SIZE)
    band = silhouette_band(ref.info["object_ids"], ref.depth)
    keep = ~band
    assert np.abs(ref.depth[keep] - got.depth[keep]).max() < 1e-5


def test_the_scenes_differ_where_their_switch_matters(gpu):
    """Each lecture-form scene really differs from its OpenGL form (else parity proves
    nothing about the erratum); the lecture's LINEAR fog is GL's, as SEMANTICS.md says."""
    for name, s in SCENES.items():
        if not name.startswith("E") or "odd m" in name or "linear" in name:
            continue
        gl = replace(s, lecture_form=frozenset())
        diff = np.abs(gpu.render(s, SIZE).rgba8.astype(int) - gpu.render(gl, SIZE).rgba8).max()
        assert diff > 3, f"{name}: the lecture's form draws the same picture as OpenGL's"

