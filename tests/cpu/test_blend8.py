"""Where the cpu reference and Mesa part in blending (issue 23, item 6): llvmpipe blends an
8-bit target in 8-bit fixed point. The fragment colour is rounded to 8 bits first, each
factor product is lp_build_mul_norm's (a b + (a b >> 8) + 128) >> 8, 1 - x is 255 - x and
the sum saturates at 255; the cpu computes min(1, src S + dst D) in float64 from the
unrounded fragment (dst and the result in 8 bits, the buffer's). That model is Mesa's blend
bit for bit; the cpu is within 2/255 of it per blended layer (a factor that multiplies the
source colour doubles its rounding), and layers add theirs up: what stacks of additive
layers show as 3-4/255 on a few pixels."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from app.core.frame import to_unorm8
from app.core.model import BLEND_FACTORS, Blend, Camera, Object, Scene
from app.cpu.pipeline import CpuRenderer


@pytest.fixture(scope="module")
def fixed():
    from app.renderers import make_renderer  # noqa: PLC0415  (GL: Mesa's context, or a skip)

    try:
        r = make_renderer("fixed")
    except Exception as exc:  # noqa: BLE001
        pytest.skip(f"no fixed renderer here: {exc}")
    yield r
    r.close()


def _mul(a, b):
    t = a * b
    return (t + (t >> 8) + 128) >> 8


def _factor(name: str, s: np.ndarray, d: np.ndarray) -> np.ndarray:
    one = np.full(4, 255)
    match name:
        case "ZERO":
            return 0 * one
        case "ONE":
            return one
        case "SRC_COLOR":
            return s
        case "ONE_MINUS_SRC_COLOR":
            return 255 - s
        case "DST_COLOR":
            return d
        case "ONE_MINUS_DST_COLOR":
            return 255 - d
        case "SRC_ALPHA":
            return np.full(4, s[3])
        case "ONE_MINUS_SRC_ALPHA":
            return np.full(4, 255 - s[3])
        case "DST_ALPHA":
            return np.full(4, d[3])
        case "ONE_MINUS_DST_ALPHA":
            return np.full(4, 255 - d[3])
        case "SRC_ALPHA_SATURATE":
            i = min(s[3], 255 - d[3])
            return np.array([i, i, i, 255])
    raise ValueError(name)


def test_mesa_blends_in_8_bit_fixed_point_and_the_cpu_in_float(fixed):
    rng = np.random.default_rng(11)
    count = cpu_equal = 0
    worst = 0
    for _ in range(6):
        c = tuple(float(v) for v in rng.uniform(0, 1, 4))
        bg = tuple(float(v) for v in rng.uniform(0, 1, 4))
        for sf, df in itertools.product(BLEND_FACTORS,
                                        [f for f in BLEND_FACTORS if f != "SRC_ALPHA_SATURATE"]):
            scene = Scene(camera=Camera(eye=(0.0, 0.0, 3.0)), lighting=False, background=bg,
                          objects=(Object(mesh="plane", rotate=(90.0, 0.0, 0.0),
                                          scale=(3.0, 3.0, 3.0), color=c, blend=Blend(sf, df),
                                          depth_mask=False),))
            mesa = fixed.render(scene, (8, 8)).rgba8[4, 4].astype(int)
            cpu = CpuRenderer().render(scene, (8, 8)).rgba8[4, 4].astype(int)
            s8, d8 = (to_unorm8(np.array(x)).astype(int) for x in (c, bg))
            model = np.minimum(_mul(s8, _factor(sf, s8, d8)) + _mul(d8, _factor(df, s8, d8)),
                               255)
            assert np.array_equal(model, mesa), (sf, df, s8, d8, model, mesa)
            count += 1
            cpu_equal += np.array_equal(cpu, mesa)
            worst = max(worst, int(np.abs(cpu - mesa).max()))
    assert count == 11 * 10 * 6
    assert worst == 2  # per layer, and the reason parity allows a little more for stacks
    assert cpu_equal < count  # the difference is there: if it goes, DESIGN.md says otherwise
