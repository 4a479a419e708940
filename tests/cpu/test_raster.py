"""The two rasterizers agree, and both follow GL's coverage rules."""

from __future__ import annotations

import numpy as np
import pytest

from app.cpu.raster import rasterize_edges, rasterize_scanline, span_incremental


def random_triangles(seed: int, count: int = 300, lo: float = -8.0, hi: float = 72.0):
    return np.random.default_rng(seed).uniform(lo, hi, (count, 3, 2))


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_scanline_and_edge_functions_cover_the_same_pixels_and_weights(seed):
    xy = random_triangles(seed)
    a = rasterize_edges(xy, 64, 64).sorted()
    b = rasterize_scanline(xy, 64, 64).sorted()
    assert len(a) == len(b) > 1000
    assert np.array_equal(a.tri, b.tri) and np.array_equal(a.x, b.x) and np.array_equal(a.y, b.y)
    assert np.abs(a.lam - b.lam).max() < 1e-9


def test_incremental_scanline_in_float64_matches_direct_evaluation():
    xy = random_triangles(5, count=50)
    a = rasterize_edges(xy, 64, 64).sorted()
    c = rasterize_scanline(xy, 64, 64, incremental=True).sorted()
    assert np.array_equal(a.x, c.x) and np.abs(a.lam - c.lam).max() < 1e-9


def test_barycentric_weights_sum_to_one_and_rebuild_the_pixel_centre():
    xy = random_triangles(7, count=40)
    f = rasterize_edges(xy, 64, 64)
    assert np.allclose(f.lam.sum(axis=1), 1.0, atol=1e-12)
    centre = np.einsum("fk,fkc->fc", f.lam, xy[f.tri])
    assert np.allclose(centre, np.stack([f.x + 0.5, f.y + 0.5], axis=1), atol=1e-9)


@pytest.mark.parametrize("rasterize", [rasterize_edges, rasterize_scanline])
def test_shared_edges_cover_every_pixel_exactly_once(rasterize):
    # A grid of quads with integer and half-integer corners (centres fall exactly on edges),
    # each split along a diagonal: every pixel of the grid is covered exactly once.
    tris = []
    for gy in range(4):
        for gx in range(4):
            x0, y0, x1, y1 = gx * 8.0, gy * 8.0, gx * 8.0 + 8.0, gy * 8.0 + 8.0
            if (gx + gy) % 2:
                tris += [[(x0, y0), (x1, y0), (x1, y1)], [(x0, y0), (x1, y1), (x0, y1)]]
            else:
                tris += [[(x0, y0), (x1, y0), (x0, y1)], [(x1, y0), (x1, y1), (x0, y1)]]
    tris.append([(0.5, 0.5), (16.5, 0.5), (8.5, 16.5)])  # centres exactly on its edges
    xy = np.asarray(tris[:-1])
    f = rasterize(xy, 32, 32)
    counts = np.zeros((32, 32), dtype=int)
    np.add.at(counts, (f.y, f.x), 1)
    assert (counts == 1).all()


def test_top_left_rule_on_a_single_square():
    # Square [2, 6] x [2, 6]: pixel centres 2.5 .. 5.5 lie inside; its left and top edges
    # pass between pixels, so 4 x 4 pixels, whichever diagonal splits it.
    xy = np.array([[(2, 2), (6, 2), (6, 6)], [(2, 2), (6, 6), (2, 6)]], dtype=float)
    f = rasterize_edges(xy, 10, 10)
    assert len(f) == 16 and set(f.x) == {2, 3, 4, 5} and set(f.y) == {2, 3, 4, 5}
    # Shifted by half a pixel: centres on the left/top edges are in, on right/bottom out.
    g = rasterize_edges(xy + 0.5, 10, 10)
    assert set(g.x) == {2, 3, 4, 5} and set(g.y) == {2, 3, 4, 5} and len(g) == 16


def test_zero_area_and_non_finite_triangles_cover_nothing():
    xy = np.array([[(1, 1), (5, 5), (9, 9)], [(3, 3), (3, 3), (3, 3)],
                   [(1, 1), (np.nan, 2), (4, 4)]], dtype=float)
    assert len(rasterize_edges(xy, 16, 16)) == 0
    assert len(rasterize_scanline(xy, 16, 16)) == 0


def test_incremental_stepping_error_grows_in_float32_and_float16():
    # One span of 10 000 pixels: I goes from 0 to 1.
    n = 10_000
    exact = (np.arange(n) + 0.5) / n
    errors = {}
    for dtype in (np.float64, np.float32, np.float16):
        got = span_incremental([0.0], [1.0], 0.0, float(n), 0.5, n, dtype)[:, 0]
        errors[dtype] = float(np.abs(got.astype(np.float64) - exact).max())
    assert errors[np.float64] < 1e-9
    assert errors[np.float32] > 1e-6
    assert errors[np.float16] > 0.1  # float16 stops moving: dI is lost against I


def _dense_fixed_coverage(fixed: np.ndarray, width: int, height: int) -> set:
    """Every centre of the screen tested against every snapped triangle by
    `_covers_fixed`'s int64 edge functions: the reference the spans must reproduce."""
    from app.cpu.raster import _covers_fixed, signed_area2  # noqa: PLC0415

    fixed = fixed[signed_area2(fixed) != 0]
    count = len(fixed)
    px = np.broadcast_to(np.arange(width), (count, width))
    py = np.broadcast_to(np.arange(height), (count, height))
    t, y, x = np.nonzero(_covers_fixed(fixed, px, py))
    return set(zip(t.tolist(), x.tolist(), y.tolist(), strict=True)), fixed


@pytest.mark.parametrize("seed", [0, 1, 2, 3])
def test_snapped_spans_cover_what_the_dense_edge_functions_cover(seed):
    # Random, on-centre (multiples of 1/2 pixel), on-tie and sliver triangles, horizontal
    # edges included: the per-row spans are exactly the int64 edge tests over the screen.
    from app.cpu.raster import FIXED_ONE, _cover_spans, signed_area2  # noqa: PLC0415

    rng = np.random.default_rng(seed)
    width, height = 37, 29
    fixed = rng.integers(-4 * FIXED_ONE, 41 * FIXED_ONE, (200, 3, 2))
    fixed[:50] = fixed[:50] // (FIXED_ONE // 2) * (FIXED_ONE // 2)  # centres on edges
    fixed[50:80, 1, 1] = fixed[50:80, 0, 1]  # a horizontal edge
    fixed[80:100, 2] = (fixed[80:100, 0] + fixed[80:100, 1]) // 2 + 1  # slivers
    want, kept = _dense_fixed_coverage(fixed, width, height)
    lo, hi = kept.min(axis=1), kept.max(axis=1)
    x0 = np.maximum(-(-lo[:, 0] // FIXED_ONE), 0)
    y0 = np.maximum(-(-lo[:, 1] // FIXED_ONE), 0)
    x1 = np.minimum(hi[:, 0] // FIXED_ONE, width - 1)
    y1 = np.minimum(hi[:, 1] // FIXED_ONE, height - 1)
    box = (x1 >= x0) & (y1 >= y0)
    ids = np.flatnonzero(box)
    f = _cover_spans(kept[ids], ids, x0[ids], y0[ids], (x1 - x0 + 1)[ids], (y1 - y0 + 1)[ids])
    got = set(zip(f.tri.tolist(), f.x.tolist(), f.y.tolist(), strict=True))
    assert len(got) == len(f.tri) and got == want and len(want) > 1000
    assert (np.diff(f.tri) >= 0).all()  # triangle order, as GL draws them
    assert signed_area2(kept).all()
