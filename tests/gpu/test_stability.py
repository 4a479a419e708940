"""Stiff and extreme cases (SEMANTICS.md): the shaders write finite colours, read back from
an RGBA32F target so a NaN cannot hide behind the 8-bit target's NaN -> 0."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from app.core.model import Light, LightModel, Material, Object, Scene, Shading

from .scenes import SPHERE, WHITE, white_light

SHINY = Material(specular=WHITE, shininess=128.0)

CASES = {
    "shininess 0": dict(material=replace(SHINY, shininess=0.0)),
    "shininess 128": dict(material=SHINY),
    "spot cutoff 0": dict(lights=(white_light(type="spot", position=(0.0, 0.0, 3.0),
                                              spot_cutoff=0.0, spot_exponent=128.0),)),
    "spot cutoff 90": dict(lights=(white_light(type="spot", position=(0.0, 0.0, 3.0),
                                               spot_cutoff=90.0, spot_exponent=0.0),)),
    "spot direction 0": dict(lights=(white_light(type="spot", position=(0.0, 0.0, 3.0),
                                                 spot_direction=(0.0, 0.0, 0.0),
                                                 spot_cutoff=45.0),)),
    "attenuation all 0": dict(lights=(white_light(type="point", position=(0.0, 0.0, 3.0),
                                                  constant_attenuation=0.0),)),
    "light on the surface": dict(lights=(white_light(type="point", position=(0.0, 0.0, 1.0),
                                                     constant_attenuation=0.0,
                                                     quadratic_attenuation=1.0),)),
    "l = -v": dict(lights=(white_light(direction=(0.0, 0.0, -1.0)),),
                   light_model=LightModel(two_side=True)),
    "directional light of length 0": dict(lights=(white_light(direction=(0.0, 0.0, 0.0)),)),
    "huge light": dict(lights=(white_light(diffuse=(1e30, 1e30, 1e30, 1.0),
                                           specular=(1e30, 1e30, 1e30, 1.0)),)),
    "local viewer, m = 0": dict(material=replace(SHINY, shininess=0.0),
                                light_model=LightModel(local_viewer=True)),
}


GL_LIGHTS = (Light(),)
GL_LIGHT_MODEL = LightModel()


def _scene(shading: str, specular: str, material=SHINY, lights=GL_LIGHTS,
           light_model=GL_LIGHT_MODEL) -> Scene:
    return Scene(
        shading=Shading(model=shading, specular=specular),
        light_model=light_model,
        lights=lights,
        objects=(Object(mesh="sphere", mesh_params=SPHERE, material=material),),
    )


@pytest.mark.parametrize("case", list(CASES))
def test_extreme_values_stay_finite(gpu, case):
    bad = []
    for shading in ("flat", "gouraud", "phong"):
        for specular in ("blinn", "phong"):
            rgba = gpu.render_float(_scene(shading, specular, **CASES[case]), (32, 32))
            if not np.isfinite(rgba).all():
                bad.append(f"{shading}/{specular}: {np.isnan(rgba).sum()} NaN")
            elif rgba.min() < 0 or rgba.max() > 1:
                bad.append(f"{shading}/{specular}: outside [0, 1]: {rgba.min()} .. {rgba.max()}")
    assert not bad, f"{case}: " + "; ".join(bad)


def test_fog_extremes_stay_finite(gpu):
    from app.core.model import Fog  # noqa: PLC0415

    for fog in (Fog(mode="exp", density=1e30), Fog(mode="exp2", density=1e20),
                Fog(mode="exp", density=0.0), Fog(mode="linear", start=4.0, end=4.0),
                Fog(mode="linear", start=1e30, end=-1e30)):
        rgba = gpu.render_float(replace(_scene("phong", "blinn"), fog=fog), (16, 16))
        assert np.isfinite(rgba).all(), fog


def test_shininess_zero_lights_the_whole_lit_side(gpu):
    """GL's 0^0 = 1: with m = 0 the specular is s_cm s_cl wherever n . l > 0, even where
    n . h rounds to 0, so no dark ring at the terminator."""
    material = Material(ambient=(0, 0, 0, 1), diffuse=(0, 0, 0, 1), specular=WHITE,
                        shininess=0.0)
    scene = replace(_scene("phong", "blinn", material=material,
                           light_model=LightModel(ambient=(0, 0, 0, 1))),
                    lights=(white_light(direction=(1.0, 0.0, 0.0)),))
    rgba = gpu.render_float(scene, (32, 32))
    covered = rgba[..., 3] > 0
    lit = covered.copy()
    lit[:, :18] = False  # the half facing +x (the sphere's centre is at column 16)
    assert lit.sum() > 50 and (rgba[lit, 0] == 1.0).all()


@pytest.mark.parametrize("shading", ["gouraud", "phong"])
def test_screen_space_interpolation_survives_clipping(gpu, shading):
    """A triangle reaching far outside the view is clipped; llvmpipe's `noperspective`
    outputs come out NaN there, our screen-space interpolation must not."""
    from app.core.model import Camera  # noqa: PLC0415

    obj = Object(mesh="triangle", mesh_params=(("size", 2.0),), rotate=(-65.0, 0.0, 0.0))
    scene = Scene(camera=Camera(eye=(0.0, 0.0, 2.8)), objects=(obj,),
                  shading=Shading(model=shading, interpolation="screen"),
                  lights=(white_light(type="point", position=(1.2, 1.0, 2.0)),))
    rgba = gpu.render_float(scene, (64, 64))
    covered = gpu.render(scene, (64, 64)).depth < 1.0
    assert covered.sum() > 1000
    assert np.isfinite(rgba).all() and (abs(rgba[covered, 3] - 1.0) < 1e-6).all()
