"""The one image difference (app/analysis/metrics.py): `compare`, the viewer's statistics
panel and its difference view measure alike (issue 23)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from app.analysis import report as rp
from app.analysis.compare_cmd import run_compare
from app.analysis.metrics import (
    against_cpu,
    compare,
    comparison_band,
    diff_heatmap,
    needs_band,
    reference_band,
)
from app.core.lesson import load_lesson
from app.cpu.pipeline import CpuRenderer

ROOT = Path(__file__).resolve().parents[2]
LESSONS = sorted((ROOT / "lessons").glob("*.toml"))


def test_against_cpu_of_identical_frames_is_zero_and_counts_a_changed_pixel():
    scene = rp.study_scene("sphere", 16, "gouraud", 8.0)
    frame = CpuRenderer().render(scene, (32, 32))
    assert against_cpu(frame, frame.rgba8).max_abs == 0.0
    other = frame.rgba8.copy()
    other[16, 16, 0] = (int(other[16, 16, 0]) + 9) % 256
    e = against_cpu(frame, other)
    assert e.max_abs == 9 and e.over_2 > 0
    assert e.pixels == 32 * 32  # an opaque scene with Mesa's coverage: every pixel
    with pytest.raises(ValueError, match="sizes differ"):
        against_cpu(frame, other[:16])


@pytest.mark.parametrize("path", LESSONS, ids=[p.stem[:3] for p in LESSONS])
def test_the_band_is_decided_from_the_cpu_frame_as_from_the_scene(path):
    le = load_lesson(path)
    for scene in [le.scene] + [v.scene for v in le.variants]:
        for snap in (True, False):
            ref = CpuRenderer(snap=snap).render(scene, (40, 30))
            band = comparison_band(ref)
            if needs_band(scene, snap):
                assert np.array_equal(band, reference_band(ref))
            else:
                assert not band.any()


@pytest.mark.parametrize("stem", ["02-itzaldura-ereduak", "15-nahasketa"])
def test_compare_and_the_statistics_panel_print_the_same_numbers(stem):
    """`compare`'s row for the gpu and what the viewer's panel gets for the same images
    (`against_cpu`, as ViewSet.live_error computes it) are one Metrics."""
    path = next(p for p in LESSONS if p.stem.startswith(stem[:2]))
    scene = load_lesson(path).scene
    try:
        result = run_compare(scene, (96, 72), ("cpu", "gpu"))
    except Exception as exc:  # noqa: BLE001  (no EGL here)
        pytest.skip(f"no gpu renderer: {exc}")
    ref, gpu = result["frames"]["cpu"], result["frames"]["gpu"]
    assert result["metrics"]["gpu"] == against_cpu(ref, gpu.rgba8)
    assert result["metrics"]["gpu"] == compare(ref.rgba8, gpu.rgba8, result["band"])
    heat = diff_heatmap(gpu.rgba8, ref.rgba8)  # the difference view: every pixel
    assert heat.max == int(compare(ref.rgba8, gpu.rgba8).max_abs)


def test_heat_map_with_a_scale_bar_for_files():
    a = np.full((40, 50, 4), 100, np.uint8)
    b = a.copy()
    b[5, 5, 2] = 108  # 8/255: the top of an 8/255 scale
    d = diff_heatmap(a, b, 8, scale_bar=True)
    assert d.scale == 8 and d.max == 8
    assert tuple(d.rgba8[5, 5, :3]) == tuple(d.rgba8[-1, -1, :3])  # pale yellow, the top
    assert tuple(d.rgba8[6, 6, :3]) == (30, 30, 30)  # equal: the image, dim grey
    assert (d.rgba8[..., 3] == 255).all()
