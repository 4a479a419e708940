"""Every lesson and variant, drawn by the gpu (moderngl on llvmpipe) and by Mesa's fixed
function, equals the cpu reference within 1/255 on every pixel: no silhouette band, since
the cpu covers the pixels llvmpipe covers (test_mesa_coverage.py). What stays different is
pinned below: where two surfaces meet at equal depth, float32 and float64 depths may order
them differently (a depth tie, not coverage)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from app.analysis.compare_cmd import fixed_applies
from app.core.lesson import load_lesson
from app.cpu.pipeline import CpuRenderer

ROOT = Path(__file__).resolve().parents[2]
LESSONS = sorted((ROOT / "lessons").glob("*.toml"))


def renderer(kind: str):
    from app.renderers import make_renderer  # noqa: PLC0415

    try:
        return make_renderer(kind)
    except Exception as exc:  # noqa: BLE001  (no EGL, no Mesa: skip)
        pytest.skip(f"no {kind} renderer here: {exc}")


@pytest.fixture(scope="module")
def gpu():
    r = renderer("gpu")
    yield r
    r.release()


@pytest.fixture(scope="module")
def fixed():
    r = renderer("fixed")
    yield r
    r.close()


def worst(a: np.ndarray, b: np.ndarray) -> tuple[int, tuple[int, int]]:
    d = np.abs(a.astype(int) - b.astype(int)).max(axis=2)
    y, x = np.unravel_index(np.argmax(d), d.shape)
    return int(d.max()), (int(x), int(y))


@pytest.mark.parametrize("path", LESSONS, ids=[p.stem for p in LESSONS])
def test_every_pixel_of_every_variant_within_1_255(path, gpu, fixed):
    lesson = load_lesson(path)
    size = tuple(lesson.size)
    for label, scene in [("", lesson.scene)] + [(v.label, v.scene) for v in lesson.variants]:
        ref = CpuRenderer().render(scene, size).rgba8
        others = [("gpu", gpu)] + ([("fixed", fixed)] if fixed_applies(scene)[0] else [])
        for name, r in others:
            err, at = worst(ref, r.render(scene, size).rgba8)
            assert err <= 1, f"{path.stem} [{label}] {name}: {err}/255 at {at}"


def test_what_stays_different_is_a_depth_tie_not_coverage(gpu):
    # Lesson 17 at 1280x720: one pixel on the bottom edge of a cube standing on the floor.
    # The camera as the lesson had it before issue 20 lowered it to frame the near ball (the
    # lowered view has no such pixel at this size).
    scene = load_lesson(ROOT / "lessons" / "17-lanbroa.toml").scene
    scene = replace(scene, camera=replace(scene.camera, target=(0.0, -0.6, -7.0)))
    size = (1280, 720)
    cpu, ref = CpuRenderer().render(scene, size), gpu.render(scene, size)
    d = np.abs(cpu.rgba8.astype(int) - ref.rgba8.astype(int)).max(axis=2)
    ys, xs = np.nonzero(d > 1)
    assert 0 < len(ys) <= 3
    depths = []
    for oi, obj in enumerate(scene.objects):
        alone = replace(scene, objects=(obj,))
        a, b = CpuRenderer().render(alone, size), gpu.render(alone, size)
        covered_cpu = a.info["object_ids"][ys, xs] >= 0
        covered_gpu = b.depth[ys, xs] < 1.0
        assert np.array_equal(covered_cpu, covered_gpu), f"object {oi} covers differently"
        depths.append(np.where(covered_cpu, a.depth[ys, xs], np.inf))
    depths = np.sort(np.array(depths), axis=0)
    # at each differing pixel the two nearest surfaces are within float32's precision
    assert (depths[1] - depths[0] < 1e-6).all(), depths[:2]


def test_the_viewport_transform_is_fused_as_llvmpipe_fuses_it(gpu):
    # Lesson 13 at 1920x1080: one pixel whose coverage depends on whether a vertex's
    # x * (W / 2) + W / 2 is rounded once (a fused multiply-add, as draw's LLVM code does
    # for the vertices the shader wrote) or twice; the cpu follows llvmpipe.
    scene = load_lesson(ROOT / "lessons" / "13-opengl-argiak.toml").scene
    size = (1920, 1080)
    err, at = worst(CpuRenderer().render(scene, size).rgba8, gpu.render(scene, size).rgba8)
    assert err <= 1, f"{err}/255 at {at}"
