"""The cpu renderer's memory is bounded by the band of rows it works on and by the mesh,
not by the fragments of the whole image; and what it refuses, it refuses in one line.

Peak memory is measured in a fresh process (resource.getrusage's ru_maxrss), so nothing
the test session holds counts. benchmarks/bench_cpu.py --memory prints the large cases
(a lesson at 8192x8192, a 4M-triangle mesh at 128x128)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import app.cpu.pipeline as pl
from app.core.lesson import load_lesson
from app.core.mesh import MeshError
from app.core.model import Camera, Light, Object, Scene
from app.cpu import geometry

ROOT = Path(__file__).resolve().parents[2]
LESSON = ROOT / "lessons" / "02-itzaldura-ereduak.toml"

_PEAK = """
import resource, sys
from pathlib import Path
from app.core.lesson import load_lesson
from app.core.model import Camera, Light, Object, Scene
import app.cpu.pipeline as pl
from app.cpu.pipeline import CpuRenderer
what, w, h = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
pl.BAND_PIXELS = int(sys.argv[5]) if len(sys.argv) > 5 else pl.BAND_PIXELS
if what == "lesson":
    scene = load_lesson(Path(sys.argv[4])).scene
else:  # a procedural mesh of many triangles
    scene = Scene(camera=Camera(eye=(0.0, 0.0, 3.0)), lights=(Light(),),
                  objects=(Object(mesh="icosphere", mesh_params=(("subdivisions", 8),)),))
before = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
frame = CpuRenderer().render(scene, (w, h))
assert frame.info["fragments"] > 0
print(before // 1024, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024)
"""


def peak_mb(*args: str) -> tuple[int, int]:
    """(peak MB before rendering, peak MB after) of a render in a fresh process."""
    out = subprocess.run([sys.executable, "-c", _PEAK, *args], capture_output=True,
                         text=True, cwd=ROOT, timeout=300, check=True)
    before, after = out.stdout.split()
    return int(before), int(after)


def test_a_larger_image_costs_its_output_buffers_not_its_fragments():
    # Output per pixel: RGBA8 (4 B), depth (8 B), object and triangle ids and their one
    # layer (4 x 4 B) = 28 B, some copies of it while the frame is assembled. Without
    # bands the geometry pass alone keeps about 250 B a pixel.
    band = str(1 << 18)  # both images in bands (of 256 rows at 1024, 128 at 2048)
    _, small = peak_mb("lesson", "1024", "1024", str(LESSON), band)
    _, large = peak_mb("lesson", "2048", "2048", str(LESSON), band)
    extra_pixels = 2048 * 2048 - 1024 * 1024
    per_pixel = (large - small) * 2**20 / extra_pixels
    assert per_pixel < 70, f"{per_pixel:.0f} bytes a pixel ({small} MB -> {large} MB)"


def test_a_million_triangles_at_128x128_stay_within_a_bound():
    before, after = peak_mb("mesh", "128", "128")
    # 1.3M triangles: the mesh itself (~80 MB) and ~700 B a triangle while it is clipped
    # and rasterized, about 1 GB; fragments are few at this size.
    assert after - before < 1200, f"{before} MB -> {after} MB"


@pytest.mark.parametrize("name", ["02-itzaldura-ereduak", "16-objektu-gardenak"])
def test_bands_give_the_whole_images_frame(name, monkeypatch):
    scene = load_lesson(ROOT / "lessons" / f"{name}.toml").scene
    whole = pl.CpuRenderer().render(scene, (121, 83))
    monkeypatch.setattr(pl, "BAND_PIXELS", 121 * 9)  # bands of 9 rows, the last short
    banded = pl.CpuRenderer().render(scene, (121, 83))
    assert np.array_equal(whole.rgba8, banded.rgba8)
    assert np.array_equal(whole.depth, banded.depth)
    for key in ("object_ids", "triangle_ids", "layer_object_ids", "layer_triangle_ids"):
        assert np.array_equal(whole.info[key], banded.info[key]), key
    assert whole.info["fragments"] == banded.info["fragments"]


def test_a_scene_over_the_triangle_limit_is_refused_in_one_line(monkeypatch):
    monkeypatch.setattr(geometry, "MAX_SCENE_TRIANGLES", 1000)
    ball = Object(mesh="icosphere", mesh_params=(("subdivisions", 3),))  # 1280 triangles
    scene = Scene(camera=Camera(eye=(0.0, 0.0, 3.0)), lights=(Light(),), objects=(ball,))
    with pytest.raises(MeshError) as err:
        pl.CpuRenderer().render(scene, (16, 16))
    assert str(err.value) == "scene: 1280 triangles in all its objects is over the limit of 1000"
