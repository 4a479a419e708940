r"""Blending (OpenGL 2.1, 4.1.8) into an 8-bit (UNORM) colour buffer.

    result = min(1, src * S + dst * D)        per channel, S and D from glBlendFunc

src is the incoming fragment (R_s, G_s, B_s, A_s), dst the colour already in the buffer
(R_d, G_d, B_d, A_d). The buffer holds 8-bit values, so dst is always a multiple of 1/255
and the result is rounded to one again, as GL does.
"""

from __future__ import annotations

import numpy as np

from .frame import to_unorm8


def blend_factor(name: str, src: np.ndarray, dst: np.ndarray) -> np.ndarray:
    """The (N, 4) factor a glBlendFunc constant stands for (the lecture's table)."""
    n = len(src)
    if name == "ZERO":
        return np.zeros((n, 4))
    if name == "ONE":
        return np.ones((n, 4))
    if name == "SRC_COLOR":
        return src
    if name == "ONE_MINUS_SRC_COLOR":
        return 1.0 - src
    if name == "DST_COLOR":
        return dst
    if name == "ONE_MINUS_DST_COLOR":
        return 1.0 - dst
    if name == "SRC_ALPHA":
        return np.repeat(src[:, 3:4], 4, axis=1)
    if name == "ONE_MINUS_SRC_ALPHA":
        return np.repeat(1.0 - src[:, 3:4], 4, axis=1)
    if name == "DST_ALPHA":
        return np.repeat(dst[:, 3:4], 4, axis=1)
    if name == "ONE_MINUS_DST_ALPHA":
        return np.repeat(1.0 - dst[:, 3:4], 4, axis=1)
    if name == "SRC_ALPHA_SATURATE":  # (i, i, i, 1), i = min(A_s, 1 - A_d)
        i = np.minimum(src[:, 3], 1.0 - dst[:, 3])
        return np.stack([i, i, i, np.ones(n)], axis=1)
    raise ValueError(f"unknown blend factor {name!r}")


def blend_terms(src: np.ndarray, dst: np.ndarray, s_factor: str, d_factor: str
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(src * S + dst * D clamped to [0, 1], S, D), in float (before quantization)."""
    src = np.clip(np.asarray(src, dtype=np.float64), 0.0, 1.0)  # GL clamps fragment colours
    dst = np.asarray(dst, dtype=np.float64)
    sigma, delta = blend_factor(s_factor, src, dst), blend_factor(d_factor, src, dst)
    return np.clip(src * sigma + dst * delta, 0.0, 1.0), sigma, delta


def blend(src: np.ndarray, dst: np.ndarray, s_factor: str, d_factor: str) -> np.ndarray:
    """src * S + dst * D clamped to [0, 1], in float (before quantization)."""
    return blend_terms(src, dst, s_factor, d_factor)[0]


def quantize(rgba: np.ndarray) -> np.ndarray:
    """What an RGBA8 buffer stores, back as floats k / 255."""
    return to_unorm8(rgba).astype(np.float64) / 255.0


def blend8(src: np.ndarray, dst: np.ndarray, s_factor: str, d_factor: str) -> np.ndarray:
    """One blend into an 8-bit target: dst is quantized, and so is the result."""
    return quantize(blend(src, quantize(dst), s_factor, d_factor))
