"""A lesson's reference picture, and the renderers kept for it and for the exercises.

    reference_image(lesson)             the lesson's scene, or its variants side by side,
                                        each at lesson.size, as (H, W, 4) uint8 RGBA
    kept_renderer(kind, slot)           one renderer per kind and slot, kept

The reference PNGs in lessons/ (scripts/make_references.py) are `reference_image(lesson)`
with the cpu renderer; tests/lessons renders them again and compares. The exercises are
judged in app/analysis/exercises.py.
"""

from __future__ import annotations

import numpy as np

GAP = 4  # pixels between two variants
GAP_COLOR = (255, 255, 255, 255)  # opaque white: visible on every lesson's background

_renderers: dict[str, object] = {}


def kept_renderer(kind: str, slot: str = ""):
    """One renderer per kind and slot, kept: gpu and fixed contexts are costly, and a kept
    cpu renderer reuses its geometry pass, so judging attempt after attempt at the same
    geometry (a slider moving a material, a light, the fog) only re-shades. Attempts and
    targets have slots of their own so that they do not evict each other's pass."""
    key = f"{kind}:{slot}"
    if key not in _renderers:
        from ..renderers import make_renderer  # noqa: PLC0415

        _renderers[key] = make_renderer(kind)
    return _renderers[key]


def panels(lesson) -> list[tuple[str, str, object]]:
    """What the reference picture shows, left to right: (label, label_en, scene) for each
    variant, or the lesson's one scene under its title."""
    if lesson.variants:
        return [(v.label, v.label_en, v.scene) for v in lesson.variants]
    return [(lesson.title, lesson.title_en, lesson.scene)]


def side_by_side(images: list[np.ndarray], gap: int = GAP,
                 gap_color: tuple[int, int, int, int] = GAP_COLOR) -> np.ndarray:
    """Images of the same height in a row, `gap` pixels of `gap_color` between them."""
    if not images:
        raise ValueError("no images to put side by side")
    h = images[0].shape[0]
    if any(im.shape[0] != h for im in images):
        raise ValueError("images of different heights")
    parts = []
    for i, im in enumerate(images):
        if i:
            parts.append(np.broadcast_to(np.asarray(gap_color, np.uint8), (h, gap, 4)))
        parts.append(im)
    return np.ascontiguousarray(np.concatenate(parts, axis=1))


def reference_image(lesson, renderer: str = "cpu", size: tuple[int, int] | None = None,
                    opaque: bool = False) -> np.ndarray:
    """(H, W, 4) uint8: the lesson's scene, or its variants side by side with a thin gap,
    each rendered at `size` (default lesson.size) by `renderer` (cpu, gpu or fixed).

    The alpha channel is the framebuffer's, as GL leaves it (blending writes
    sigma_a A_s + delta_a A_d there, e.g. 0.75 for the lecture's 50 % example). A window
    does not show that alpha, but a PNG viewer composites with it and washes the colours
    out; `opaque=True` sets it to 255, which is what the reference PNGs store: the picture
    as it appears on screen."""
    size = tuple(size or lesson.size)
    images = [kept_renderer(renderer).render(scene, size).rgba8 for _, _, scene in panels(lesson)]
    out = side_by_side(images)
    if opaque:
        out[..., 3] = 255
    return out


__all__ = [
    "GAP",
    "kept_renderer",
    "panels",
    "reference_image",
    "side_by_side",
]
