r"""Triangle rasterization with GL's rules, two ways that must agree.

Both take window coordinates with image rows counted from the top, pixel centres at
(x + 0.5, y + 0.5), and return the covered pixels with their *screen-space* barycentric
weights (the lecture's linear interpolation). A centre exactly on an edge belongs to the
triangle whose interior lies to its right, or below for a horizontal edge (the top-left
rule), so two triangles sharing an edge never both cover a pixel and leave none uncovered.

- `rasterize_edges`: edge functions E_ab(p), vectorized over all triangles; the fast path.
- `rasterize_scanline`: the lecture's algorithm, row by row:

      I_a = (I_1 (y - y_2) + I_2 (y_1 - y)) / (y_1 - y_2)
      I_b = (I_1 (y - y_3) + I_3 (y_1 - y)) / (y_1 - y_3)
      I_p = (I_a (x_b - x) + I_b (x - x_a)) / (x_b - x_a),   or   I_{x+1} = I_x + dI

  with I the three barycentric weights (any attribute is a weighted sum of them), and the
  incremental form stepped in a chosen float type to show its error growth.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class Fragments:
    tri: np.ndarray  # (F,) int64, index of the triangle
    x: np.ndarray  # (F,) int64 column
    y: np.ndarray  # (F,) int64 row, 0 at the top
    lam: np.ndarray  # (F, 3) screen-space barycentric weights of the triangle's vertices

    def __len__(self) -> int:
        return len(self.tri)

    def sorted(self) -> Fragments:
        """By triangle, then row, then column: a canonical order for comparisons."""
        order = np.lexsort((self.x, self.y, self.tri))
        return Fragments(self.tri[order], self.x[order], self.y[order], self.lam[order])


def signed_area2(xy: np.ndarray) -> np.ndarray:
    """Twice the signed area of (T, 3, 2) triangles in window coordinates (rows down);
    negative for triangles that are counter-clockwise in GL's y-up window, i.e. front
    facing under glFrontFace(GL_CCW)."""
    a, b, c = xy[:, 0], xy[:, 1], xy[:, 2]
    return (b[:, 0] - a[:, 0]) * (c[:, 1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (c[:, 0] - a[:, 0])


def _top_left(a: np.ndarray, b: np.ndarray, sign: np.ndarray) -> np.ndarray:
    """Whether edge a -> b owns the centres lying exactly on it: its inward normal points
    right (a left edge) or, for a horizontal edge, down (a top edge)."""
    gx = -(b[:, 1] - a[:, 1]) * sign
    gy = (b[:, 0] - a[:, 0]) * sign
    return (gx > 0) | ((gx == 0) & (gy > 0))


def _pixel_range(lo: np.ndarray, hi: np.ndarray, limit: int) -> tuple[np.ndarray, np.ndarray]:
    """Inclusive pixel indices whose centres lie in [lo, hi], clamped to the screen."""
    first = np.maximum(np.ceil(lo - 0.5), 0)
    last = np.minimum(np.floor(hi - 0.5), limit - 1)
    return first.astype(np.int64), last.astype(np.int64)


def rasterize_edges(xy: np.ndarray, width: int, height: int, chunk: int = 1 << 20) -> Fragments:
    """All pixels covered by (T, 3, 2) triangles, grouped by bounding-box size (use
    `.sorted()` for triangle order). Zero-area triangles cover nothing."""
    xy = np.asarray(xy, dtype=np.float64)
    area = signed_area2(xy)
    keep = np.flatnonzero(np.isfinite(area) & (area != 0.0))
    x0, x1 = _pixel_range(xy[keep, :, 0].min(axis=1), xy[keep, :, 0].max(axis=1), width)
    y0, y1 = _pixel_range(xy[keep, :, 1].min(axis=1), xy[keep, :, 1].max(axis=1), height)
    bw, bh = x1 - x0 + 1, y1 - y0 + 1
    visible = (bw > 0) & (bh > 0)
    keep, x0, y0, bw, bh = keep[visible], x0[visible], y0[visible], bw[visible], bh[visible]
    # Triangles are grouped by the rounded-up size of their bounding boxes, so that each
    # group is one dense (triangles, rows, columns) array: broadcasting instead of gathers.
    parts: list[Fragments] = []
    gw = _box_size(bw)
    gh = _box_size(bh)
    for key in np.unique(gw * 65536 + gh):
        members = np.flatnonzero(gw * 65536 + gh == key)
        kw, kh = int(key // 65536), int(key % 65536)
        per_chunk = max(chunk // (kw * kh), 1)
        for start in range(0, len(members), per_chunk):
            m = members[start:start + per_chunk]
            parts.append(_cover_dense(xy[keep[m]], keep[m], area[keep[m]], x0[m], y0[m],
                                      bw[m], bh[m], kw, kh))
    if not parts:
        z = np.zeros(0, dtype=np.int64)
        return Fragments(z, z, z, np.zeros((0, 3)))
    return Fragments(*(np.concatenate([getattr(p, n) for p in parts])
                       for n in ("tri", "x", "y", "lam")))


# Box sizes of the dense groups: powers of two and 1.5 times them, so padding wastes at
# most a third of a box side.
_BOX_SIZES = np.unique(np.concatenate([2 ** np.arange(15), 3 * 2 ** np.arange(14)]))


def _box_size(n: np.ndarray) -> np.ndarray:
    return _BOX_SIZES[np.searchsorted(_BOX_SIZES, np.maximum(n, 1))]


def _cover_dense(xy, tri_ids, area, x0, y0, bw, bh, kw: int, kh: int) -> Fragments:
    """Evaluate the three edge functions at every centre of (T, kh, kw) padded boxes."""
    cols = np.arange(kw)[None, None, :]
    rows = np.arange(kh)[None, :, None]
    px = x0[:, None, None] + cols
    py = y0[:, None, None] + rows
    inside = (cols < bw[:, None, None]) & (rows < bh[:, None, None])
    cx, cy = px + 0.5, py + 0.5
    sign = np.sign(area)
    lam = []
    # E_ab(p) = (b - a) x (p - a); the weight of a vertex is the edge opposite to it.
    for p, q in ((xy[:, 1], xy[:, 2]), (xy[:, 2], xy[:, 0]), (xy[:, 0], xy[:, 1])):
        ex, ey = (q[:, 0] - p[:, 0])[:, None, None], (q[:, 1] - p[:, 1])[:, None, None]
        e = ex * (cy - p[:, 1, None, None]) - ey * (cx - p[:, 0, None, None])
        se = e * sign[:, None, None]
        inside &= (se > 0) | ((se == 0) & _top_left(p, q, sign)[:, None, None])
        lam.append(e)
    t, r, c = np.nonzero(inside)
    weights = np.stack([e[t, r, c] for e in lam], axis=1) / area[t, None]
    return Fragments(tri_ids[t], px[t, 0, c], py[t, r, 0], weights)


def rasterize_scanline(
    xy: np.ndarray,
    width: int,
    height: int,
    incremental: bool = False,
    dtype=np.float64,
) -> Fragments:
    """The lecture's scanline algorithm, triangle by triangle and row by row. With
    incremental=True, I_{x+1} = I_x + dI is stepped along each span in `dtype`."""
    tris, xs, ys, lams = [], [], [], []
    identity = np.identity(3)
    for t, v in enumerate(np.asarray(xy, dtype=np.float64)):
        area = signed_area2(v[None])[0]
        if not math.isfinite(area) or area == 0.0:
            continue
        order = np.argsort(v[:, 1], kind="stable")  # 1 = top, 3 = bottom (rows grow down)
        (x1, y1), (x2, y2), (x3, y3) = v[order]
        i1, i2, i3 = identity[order]
        row0, row1 = _pixel_range(np.array(y1), np.array(y3), height)
        for row in range(int(row0), int(row1) + 1):
            y = row + 0.5
            if not (y1 <= y < y3):
                continue
            # The long edge 1-3, and the short edge 1-2 above the middle vertex, 2-3 below.
            xb = (x1 * (y - y3) + x3 * (y1 - y)) / (y1 - y3)
            ib = (i1 * (y - y3) + i3 * (y1 - y)) / (y1 - y3)
            if y < y2:
                xa = (x1 * (y - y2) + x2 * (y1 - y)) / (y1 - y2)
                ia = (i1 * (y - y2) + i2 * (y1 - y)) / (y1 - y2)
            else:
                xa = (x2 * (y - y3) + x3 * (y2 - y)) / (y2 - y3)
                ia = (i2 * (y - y3) + i3 * (y2 - y)) / (y2 - y3)
            if xa > xb:
                xa, xb, ia, ib = xb, xa, ib, ia
            if xb == xa:
                continue
            c0 = max(math.ceil(xa - 0.5), 0)
            c1 = min(math.ceil(xb - 0.5) - 1, width - 1)  # x + 0.5 < x_b: right edge excluded
            if c1 < c0:
                continue
            cols = np.arange(c0, c1 + 1)
            if incremental:
                lam = span_incremental(ia, ib, xa, xb, c0 + 0.5, len(cols), dtype)
            else:
                x = cols + 0.5
                lam = (ia * (xb - x)[:, None] + ib * (x - xa)[:, None]) / (xb - xa)
            tris.append(np.full(len(cols), t))
            xs.append(cols)
            ys.append(np.full(len(cols), row))
            lams.append(lam)
    if not tris:
        z = np.zeros(0, dtype=np.int64)
        return Fragments(z, z, z, np.zeros((0, 3)))
    return Fragments(np.concatenate(tris).astype(np.int64), np.concatenate(xs).astype(np.int64),
                     np.concatenate(ys).astype(np.int64),
                     np.concatenate(lams).astype(np.float64))


def span_incremental(i_a, i_b, x_a: float, x_b: float, x_first: float, count: int,
                     dtype=np.float64) -> np.ndarray:
    """I_p at x_first, x_first + 1, ...: the first value directly, then I_{x+1} = I_x + dI
    with dI = (I_b - I_a) / (x_b - x_a), every addition rounded to `dtype`."""
    i_a = np.atleast_1d(np.asarray(i_a, dtype=np.float64))
    i_b = np.atleast_1d(np.asarray(i_b, dtype=np.float64))
    first = (i_a * (x_b - x_first) + i_b * (x_first - x_a)) / (x_b - x_a)
    step = ((i_b - i_a) / (x_b - x_a)).astype(dtype)
    terms = np.empty((count, len(i_a)), dtype=dtype)
    terms[0] = first.astype(dtype)
    terms[1:] = step
    # add.accumulate adds one term at a time, rounding each sum to dtype: the lecture's loop
    return np.add.accumulate(terms, axis=0, dtype=dtype)
