"""Work done in blocks (for the cache) gives the numbers of one pass."""

from __future__ import annotations

import numpy as np

from app.core import lighting as lt
from app.core.model import Camera, Light, LightModel, Material, Scene
from app.cpu import geometry


def test_light_in_blocks_gives_the_numbers_of_one_pass():
    # light() works LIGHT_BLOCK points at a time; the breakdown is one pass over all of them.
    rng = np.random.default_rng(4)
    count = lt.LIGHT_BLOCK * 2 + 123
    p = rng.normal(size=(count, 3)) + (0.0, 0.0, -4.0)
    n = rng.normal(size=(count, 3))
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    scene = Scene(camera=Camera(eye=(0.0, 0.0, 3.0)), lights=(
        Light(type="point", position=(1.0, 2.0, 2.0), quadratic_attenuation=0.2),
        Light(type="spot", position=(0.0, 3.0, 0.0), spot_direction=(0.0, -1.0, -0.5),
              spot_cutoff=30.0, spot_exponent=8.0),
        Light(direction=(0.2, 1.0, 0.4))))
    material = Material(shininess=40.0, emission=(0.1, 0.0, 0.0, 1.0))
    for options in (lt.LightingOptions(), lt.LightingOptions(specular="phong",
                                                              local_viewer=True)):
        args = (p, n, material, lt.eye_lights(scene), LightModel(), options)
        blocks, whole = lt.light(*args), lt.light(*args, breakdown=True)
        assert np.array_equal(blocks.primary, whole.primary)
        assert np.array_equal(blocks.secondary, whole.secondary)


def test_interpolation_in_blocks_is_the_sum_of_weighted_corners_in_order():
    rng = np.random.default_rng(5)
    count = geometry.BLOCK * 2 + 7
    attr = rng.normal(size=(50, 4))
    vidx = rng.integers(0, 50, (count, 3))
    w = rng.random((count, 3))
    want = attr[vidx[:, 0]] * w[:, 0, None]
    want += attr[vidx[:, 1]] * w[:, 1, None]
    want += attr[vidx[:, 2]] * w[:, 2, None]
    assert np.array_equal(geometry.interpolate(w, vidx, attr), want)
