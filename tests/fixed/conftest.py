"""Fixtures for the fixed-function oracle: one renderer for the session, small scenes.

The scenes put one triangle (mesh "triangle", z = 0, normal +z, vertices V0 V1 V2 in
counter-clockwise order) in front of a camera at (0, 0, 3) looking at the origin.
"""

from __future__ import annotations

import numpy as np
import pytest

from app.core.model import Camera, LightModel, Material, Object, Scene, Shading
from app.fixed.renderer import FixedRenderer

SIZE = (64, 64)
CENTRE = (32, 32)  # (row, column), top row first
BLACK = (0.0, 0.0, 0.0, 1.0)
EYE = np.array([0.0, 0.0, 3.0])
# The triangle's vertices (app.core.mesh.single_triangle, size 1): flat shading takes V2.
V0 = np.array([-1.0, -1.0, 0.0])
V1 = np.array([1.0, -0.6, 0.0])
V2 = np.array([-0.2, 1.0, 0.0])
TOLERANCE = 3  # 8-bit levels per channel (piglit's 3/255)

DARK = Material(ambient=BLACK, diffuse=BLACK, specular=BLACK, emission=BLACK)


@pytest.fixture(scope="session")
def renderer() -> FixedRenderer:
    r = FixedRenderer()
    yield r
    r.close()


def triangle_scene(
    material: Material = DARK, lights=(), ambient=BLACK, shading="gouraud", **scene_kw
) -> Scene:
    obj_kw = scene_kw.pop("object", {})
    return Scene(
        camera=Camera(eye=tuple(EYE), near=0.5, far=20.0),
        shading=Shading(model=shading),
        light_model=scene_kw.pop("light_model", LightModel(ambient=ambient)),
        lights=tuple(lights),
        objects=(Object(mesh="triangle", material=material, **obj_kw),),
        background=scene_kw.pop("background", BLACK),
        **scene_kw,
    )


def unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def to8(rgb) -> np.ndarray:
    return np.floor(np.clip(np.asarray(rgb, dtype=float), 0.0, 1.0) * 255.0 + 0.5)


def assert_pixel(frame, expected, at=CENTRE, what="", channels=3):
    """Compare a pixel with a closed form (floats in [0, 1]); print both on failure."""
    got = frame.rgba8[at][:channels].astype(int)
    want = to8(expected)[:channels]
    assert np.all(np.abs(got - want) <= TOLERANCE), (
        f"{what}: pixel {at} is {got.tolist()}, closed form {want.astype(int).tolist()} "
        f"({np.round(np.asarray(expected, dtype=float), 4).tolist()})"
    )
