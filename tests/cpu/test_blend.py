"""Every glBlendFunc factor on chosen colours, and the lecture's blending examples."""

from __future__ import annotations

import numpy as np
import pytest

from app.core.blend import blend, blend8, blend_factor
from app.core.model import Blend, Camera, LightModel, Material, Object, Scene
from app.cpu.pipeline import CpuRenderer

SRC = np.array([[0.8, 0.4, 0.2, 0.6]])
DST = np.array([[0.2, 0.5, 1.0, 0.3]])

FACTORS = {
    "ZERO": [0, 0, 0, 0],
    "ONE": [1, 1, 1, 1],
    "SRC_COLOR": [0.8, 0.4, 0.2, 0.6],
    "ONE_MINUS_SRC_COLOR": [0.2, 0.6, 0.8, 0.4],
    "DST_COLOR": [0.2, 0.5, 1.0, 0.3],
    "ONE_MINUS_DST_COLOR": [0.8, 0.5, 0.0, 0.7],
    "SRC_ALPHA": [0.6] * 4,
    "ONE_MINUS_SRC_ALPHA": [0.4] * 4,
    "DST_ALPHA": [0.3] * 4,
    "ONE_MINUS_DST_ALPHA": [0.7] * 4,
    "SRC_ALPHA_SATURATE": [0.6, 0.6, 0.6, 1.0],  # i = min(A_s, 1 - A_d) = min(0.6, 0.7)
}


@pytest.mark.parametrize("name", sorted(FACTORS))
def test_each_factor_is_the_lecture_table(name):
    assert blend_factor(name, SRC, DST)[0] == pytest.approx(FACTORS[name])


def test_saturate_takes_one_minus_dst_alpha_when_smaller():
    dst = np.array([[0, 0, 0, 0.9]])
    assert blend_factor("SRC_ALPHA_SATURATE", SRC, dst)[0] == pytest.approx([0.1, 0.1, 0.1, 1])


def test_results_clamp_at_one_like_an_8_bit_target():
    out = blend(np.array([[0.9, 0.9, 0.9, 1]]), np.array([[0.8, 0.1, 0.0, 1]]), "ONE", "ONE")
    assert out[0] == pytest.approx([1.0, 1.0, 0.9, 1.0])


def test_8_bit_blend_rounds_dst_and_result_to_multiples_of_1_255():
    out = blend8(SRC, DST, "SRC_ALPHA", "ONE_MINUS_SRC_ALPHA")
    assert np.allclose(out * 255, np.round(out * 255))
    dst8 = np.floor(DST[0] * 255 + 0.5) / 255  # round half up, as GL stores 8 bits
    assert out[0] == pytest.approx(0.6 * SRC[0] + 0.4 * dst8, abs=0.5 / 255)


def test_the_lecture_exercise_is_one_minus_dst_color_one():
    # ((1 - R_d) R_s, ...) + (R_d, ...) = glBlendFunc(GL_ONE_MINUS_DST_COLOR, GL_ONE)
    out = blend(SRC, DST, "ONE_MINUS_DST_COLOR", "ONE")
    assert out[0] == pytest.approx(np.minimum((1 - DST[0]) * SRC[0] + DST[0], 1))


def _two_layer_scene(first, second, alpha, factors) -> Scene:
    """A first image (an emissive triangle), then a second drawn over it with blending."""
    black = (0.0, 0.0, 0.0, 1.0)

    def flat(rgb, a):
        return Material(ambient=black, diffuse=(0, 0, 0, a), specular=black, emission=(*rgb, 1))

    return Scene(
        camera=Camera(eye=(0, 0, 3)), light_model=LightModel(ambient=black), lights=(),
        objects=(
            Object(mesh="triangle", mesh_params=(("size", 3.0),), material=flat(first, 1.0)),
            Object(mesh="triangle", mesh_params=(("size", 3.0),), translate=(0, 0, 0.1),
                   material=flat(second, alpha), blend=Blend(*factors), depth_mask=False),
        ),
        background=black,
    )


def test_lecture_example_fifty_percent_with_src_alpha_src_alpha():
    # glBlendFunc(GL_SRC_ALPHA, GL_SRC_ALPHA), second image with alpha 0.5: half of each.
    scene = _two_layer_scene((1.0, 0.2, 0.0), (0.0, 0.6, 1.0), 0.5, ("SRC_ALPHA", "SRC_ALPHA"))
    px = CpuRenderer().render(scene, (17, 17)).rgba8[8, 8, :3].astype(int)
    expected = np.floor((0.5 * np.array([1.0, 0.2, 0.0]) + 0.5 * np.array([0.0, 0.6, 1.0]))
                        * 255 + 0.5)
    assert np.abs(px - expected).max() <= 1, (px, expected)


def test_lecture_example_25_75_with_src_alpha_one_minus_src_alpha():
    scene = _two_layer_scene((1.0, 0.2, 0.0), (0.0, 0.6, 1.0), 0.75,
                             ("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA"))
    px = CpuRenderer().render(scene, (17, 17)).rgba8[8, 8, :3].astype(int)
    expected = np.floor((0.25 * np.array([1.0, 0.2, 0.0]) + 0.75 * np.array([0.0, 0.6, 1.0]))
                        * 255 + 0.5)
    assert np.abs(px - expected).max() <= 1, (px, expected)
