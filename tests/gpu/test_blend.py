"""Blending (GL 2.1, 4.1.8) into the RGBA8 target: the lecture's examples and every pair
of glBlendFunc factors against app/core/blend.py's emulation."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from app.core.blend import blend8
from app.core.model import BLEND_FACTORS, SOURCE_ONLY_FACTORS, Blend, Object, Scene

from .scenes import CENTER, assert_pixel, to8

FIRST = (1.0, 0.0, 0.0, 1.0)


def two_layers(second_color, blend: Blend, first=FIRST, background=(0.0, 0.0, 0.0, 0.0)):
    """An opaque first image, then a blended triangle in front of it (unlit colours)."""
    return Scene(
        objects=(Object(mesh="triangle", color=first),
                 Object(mesh="triangle", translate=(0.0, 0.0, 0.5), color=second_color,
                        blend=blend)),
        lighting=False,
        background=background,
    )


def test_half_and_half(gpu):
    """glBlendFunc(SRC_ALPHA, SRC_ALPHA) with alpha 0.5: 0.5 src + 0.5 dst."""
    frame = gpu.render(two_layers((0.0, 0.0, 1.0, 0.5), Blend("SRC_ALPHA", "SRC_ALPHA")),
                       (64, 64))
    assert_pixel(frame, (0.5, 0.0, 0.5), what="50% blend")
    assert abs(int(frame.rgba8[CENTER[1], CENTER[0], 3]) - to8(0.75)) <= 1  # 0.25 + 0.5


def test_quarter_three_quarters(gpu):
    """glBlendFunc(SRC_ALPHA, ONE_MINUS_SRC_ALPHA) with alpha 0.75: 0.75 src + 0.25 dst."""
    frame = gpu.render(two_layers((0.0, 0.0, 1.0, 0.75),
                                  Blend("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA")), (64, 64))
    assert_pixel(frame, (0.25, 0.0, 0.75), what="25/75 blend")
    assert abs(int(frame.rgba8[CENTER[1], CENTER[0], 3]) - to8(0.8125)) <= 1


def test_lecture_exercise_one_minus_dst_color_one(gpu):
    """((1 - R_d) R_s, ...) + (R_d, ...)."""
    src, dst = np.array([0.6, 0.4, 0.2]), np.array([0.25, 0.5, 1.0])
    frame = gpu.render(two_layers((*src, 1.0), Blend("ONE_MINUS_DST_COLOR", "ONE"),
                                  first=(*dst, 1.0)), (64, 64))
    assert_pixel(frame, (1 - dst) * src + dst, what="(1 - R_d) R_s + R_d")


def test_additive_blending_clamps_at_one(gpu):
    frame = gpu.render(two_layers((0.8, 0.8, 0.0, 1.0), Blend("ONE", "ONE"),
                                  first=(0.6, 0.1, 0.0, 1.0)), (64, 64))
    assert_pixel(frame, (1.0, 0.9, 0.0), what="8-bit target clamps")


def test_src_alpha_saturate(gpu):
    """(i, i, i, 1) with i = min(A_s, 1 - A_d); the first image's alpha is 0.3."""
    frame = gpu.render(two_layers((1.0, 0.5, 0.25, 0.9), Blend("SRC_ALPHA_SATURATE", "ZERO"),
                                  first=(0.0, 0.0, 0.0, 0.3)), (64, 64))
    assert_pixel(frame, np.array([1.0, 0.5, 0.25, 0.9]) * [0.7, 0.7, 0.7, 1.0], channels=4,
                 what="SRC_ALPHA_SATURATE")


SRC = (0.9, 0.45, 0.2, 0.65)
DST = (0.3, 0.6, 0.8, 0.4)
BACKGROUND = (0.1, 0.2, 0.3, 0.5)
DST_FACTORS = [f for f in BLEND_FACTORS if f not in SOURCE_ONLY_FACTORS]


@pytest.mark.parametrize("src_factor", BLEND_FACTORS)
def test_every_factor_pair_matches_the_emulation(gpu, src_factor):
    """Each (S, D) pair drawn over an opaque first image, against blend8 (python), within
    one 8-bit level (the Khronos tests allow 4)."""
    bad = []
    for dst_factor in DST_FACTORS:
        scene = two_layers(SRC, Blend(src_factor, dst_factor), first=DST, background=BACKGROUND)
        got = gpu.render(scene, (8, 8)).rgba8[4, 4].astype(int)
        dst8 = to8(DST) / 255.0
        want = to8(blend8(np.array([SRC]), np.array([dst8]), src_factor, dst_factor)[0])
        if np.abs(got - want).max() > 1:
            bad.append(f"({src_factor}, {dst_factor}): gpu {got.tolist()}, want {want.tolist()}")
    assert not bad, "\n".join(bad)


def test_blending_is_per_object(gpu):
    """An unblended object after a blended one replaces the colour (glDisable(GL_BLEND))."""
    scene = two_layers((0.0, 0.0, 1.0, 0.5), Blend("ONE", "ONE"))
    third = Object(mesh="triangle", translate=(0.0, 0.0, 1.0), color=(0.0, 1.0, 0.0, 1.0))
    scene = Scene(objects=(*scene.objects, third), lighting=False)
    assert_pixel(gpu.render(scene, (64, 64)), (0.0, 1.0, 0.0), what="no blend: replace")


def test_factor_table_is_complete():
    from app.gpu.renderer import BLEND_FACTORS as GL_FACTORS  # noqa: PLC0415

    assert set(GL_FACTORS) == set(BLEND_FACTORS)
    assert len(set(GL_FACTORS.values())) == 11
    assert list(itertools.islice(GL_FACTORS, 2)) == ["ZERO", "ONE"]
