"""Every closed set (fog modes and distances, shading and specular models) is matched
exhaustively: a value outside it is an error where it is used, never a silent fall into the
last case (issue 23: a new fog mode fell into EXP2 in five places)."""

from __future__ import annotations

import numpy as np
import pytest

from app.analysis import stability
from app.core import fog as fog_mod
from app.core import lighting as lt
from app.core.model import Camera, Fog, LightModel, Material, Object, Scene, Shading
from app.cpu.pipeline import CpuRenderer
from app.fixed.glcode import build_calls
from app.ui import formulas

Z = np.array([0.5, 2.0])


@pytest.mark.parametrize("call", [
    lambda f: fog_mod.fog_factor(f, Z),
    lambda f: fog_mod.phi_lecture(f, Z),
    lambda f: fog_mod.apply_fog(np.ones((2, 4)), f, Z),
    lambda f: stability.careful_fog_factor(f, Z),
    lambda f: build_calls(Scene(fog=f)),
    lambda f: formulas._fog_exponent(f.mode, formulas.LAMBDA, formulas.M("z", "z")),
], ids=["fog_factor", "phi_lecture", "apply_fog", "careful", "glcode", "formulas"])
def test_an_unknown_fog_mode_is_an_error(call):
    with pytest.raises((ValueError, KeyError)):
        call(Fog(mode="exp3"))


def test_an_unknown_fog_distance_is_an_error():
    with pytest.raises(ValueError, match="unknown fog distance 'manhattan'"):
        fog_mod.fog_distance(Fog(distance="manhattan"), np.zeros((1, 3)))


def test_an_unknown_shading_or_specular_model_is_an_error():
    scene = Scene(camera=Camera(eye=(0.0, 0.0, 3.0)), objects=(Object(mesh="triangle"),))
    with pytest.raises(ValueError, match="unknown shading model 'toon'"):
        CpuRenderer().render(Scene(**{**scene.__dict__, "shading": Shading(model="toon")}),
                             (8, 8))
    with pytest.raises(KeyError):
        build_calls(Scene(shading=Shading(model="toon")))
    with pytest.raises(ValueError, match="unknown specular model 'ward'"):
        lt.light(np.zeros((1, 3)), np.array([[0.0, 0.0, 1.0]]), Material(),
                 lt.eye_lights(scene), LightModel(), lt.LightingOptions(specular="ward"))
