"""A lesson's reference picture and the error of an exercise attempt.

    reference_image(lesson)             the lesson's scene, or its variants side by side,
                                        each at lesson.size, as (H, W, 4) uint8 RGBA
    exercise_error(lesson, scene)       max abs error (1/255) of the cpu render of `scene`
                                        against the exercise's target, away from silhouettes
    exercise_attempt(lesson, scene)     that error and the attempt's picture it judged
    exercise_solved(lesson, scene)      exercise_error <= the exercise's tolerance

The reference PNGs in lessons/ (scripts/make_references.py) are `reference_image(lesson)`
with the cpu renderer; tests/lessons renders them again and compares.
"""

from __future__ import annotations

from collections import OrderedDict
from pathlib import Path

import numpy as np

GAP = 4  # pixels between two variants
GAP_COLOR = (255, 255, 255, 255)  # opaque white: visible on every lesson's background
_TARGET_CACHE_SIZE = 8

_renderers: dict[str, object] = {}
_targets: OrderedDict = OrderedDict()


def _renderer(kind: str, slot: str = ""):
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
    images = [_renderer(renderer).render(scene, size).rgba8 for _, _, scene in panels(lesson)]
    out = side_by_side(images)
    if opaque:
        out[..., 3] = 255
    return out


# --- exercises -----------------------------------------------------------------------------


def _target_frame(scene, size):
    """The cpu frame of a target scene, cached (the viewer asks again at every change)."""
    key = (scene, size)
    try:
        frame = _targets[key]
        _targets.move_to_end(key)
        return frame
    except (KeyError, TypeError):
        pass
    frame = _renderer("cpu", "target").render(scene, size)
    try:
        _targets[key] = frame
        while len(_targets) > _TARGET_CACHE_SIZE:
            _targets.popitem(last=False)
    except TypeError:  # an unhashable scene (should not happen: Scene is frozen)
        pass
    return frame


def exercise_target(lesson) -> tuple[np.ndarray, np.ndarray | None]:
    """The exercise's target picture (H, W, 4 uint8) and, for a target scene, its
    silhouette band (None for a target image)."""
    from ..core.frame import read_png  # noqa: PLC0415
    from .metrics import silhouette_band  # noqa: PLC0415

    ex = lesson.exercise
    if ex is None:
        raise ValueError(f"{lesson.slug}: this lesson has no exercise")
    if ex.target is not None:
        frame = _target_frame(ex.target, tuple(lesson.size))
        return frame.rgba8, silhouette_band(frame.info["object_ids"], frame.depth)
    rgba, _ = read_png(Path(ex.target_image))
    return rgba, None


def exercise_attempt(lesson, scene) -> tuple[float, np.ndarray]:
    """`exercise_error(lesson, scene)` and the attempt's cpu picture it judged (H, W, 4
    uint8, at the target's size): the viewer shows the two side by side."""
    from .metrics import compare, silhouette_band  # noqa: PLC0415

    target, target_band = exercise_target(lesson)
    h, w = target.shape[:2]
    frame = _renderer("cpu", "attempt").render(scene, (w, h))
    band = silhouette_band(frame.info["object_ids"], frame.depth)
    if target_band is not None:
        band = band | target_band
    return compare(target, frame.rgba8, band).max_abs, frame.rgba8


def exercise_error(lesson, scene) -> float:
    """Max abs error, in 1/255 per channel, between the cpu render of `scene` and the
    lesson's exercise target, away from silhouettes (a 1-pixel band around the edges of
    both the attempt and the target scene is masked)."""
    return exercise_attempt(lesson, scene)[0]


def exercise_solved(lesson, scene) -> bool:
    """Whether `scene` matches the exercise's target within its tolerance."""
    return exercise_error(lesson, scene) <= lesson.exercise.tolerance


__all__ = [
    "GAP",
    "exercise_attempt",
    "exercise_error",
    "exercise_solved",
    "exercise_target",
    "panels",
    "reference_image",
    "side_by_side",
]
