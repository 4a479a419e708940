r"""Triangle rasterization with GL's rules, two ways that must agree.

Both take window coordinates with image rows counted from the top, pixel centres at
(x + 0.5, y + 0.5), and return the covered pixels with their *screen-space* barycentric
weights (the lecture's linear interpolation). A centre exactly on an edge belongs to the
triangle whose interior lies to its right, or below for a horizontal edge (the top-left
rule), so two triangles sharing an edge never both cover a pixel and leave none uncovered.

- `rasterize_edges`: edge functions E_ab(p), vectorized over all triangles; the fast path.
  With snap=True it decides coverage the way Mesa's llvmpipe does (see `snap_window`):
  vertices rounded to a grid of 1/256 pixel, edge functions in exact integers, and
  llvmpipe's fill convention for the framebuffers GL renders into off screen (a horizontal
  edge owns its centres when the triangle lies *above* it in the image). The weights stay
  the exact float64 ones of the unsnapped vertices, as llvmpipe's attribute setup uses the
  unsnapped positions.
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

from ..core.frame import gl_window_y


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


def _min3(a: np.ndarray) -> np.ndarray:
    """a.min(axis=1) of an (N, 3) array, as two elementwise minima (faster than a
    reduction over an axis of three)."""
    return np.minimum(np.minimum(a[:, 0], a[:, 1]), a[:, 2])


def _max3(a: np.ndarray) -> np.ndarray:
    return np.maximum(np.maximum(a[:, 0], a[:, 1]), a[:, 2])


def _pixel_range(lo: np.ndarray, hi: np.ndarray, limit: int) -> tuple[np.ndarray, np.ndarray]:
    """Inclusive pixel indices whose centres lie in [lo, hi], clamped to the screen."""
    first = np.maximum(np.ceil(lo - 0.5), 0)
    last = np.minimum(np.floor(hi - 0.5), limit - 1)
    return first.astype(np.int64), last.astype(np.int64)


# llvmpipe's sub-pixel precision (lp_rast.h): FIXED_ORDER = 8 bits, 1/256 of a pixel.
FIXED_ORDER = 8
FIXED_ONE = 1 << FIXED_ORDER
# Beyond this (in pixels from the origin) a snapped edge function could overflow int64;
# such triangles are left to the exact float64 path (GL's clipper never hands llvmpipe
# vertices this far out: its guard band is far smaller).
SNAP_LIMIT = float(1 << 28)


def snap_gl(window_gl: np.ndarray, height: int) -> np.ndarray:
    """(..., 2) float32 GL window positions (y up) -> int64 positions on llvmpipe's grid in
    1/256 pixel, rows from the top, pixel (x, y)'s centre at (256 x, 256 y).

    llvmpipe (lp_setup_tri.c, calc_fixed_position) subtracts the half-pixel offset in
    float32 and rounds (x - 0.5) * 256 to the nearest integer, ties to even
    (_mm_cvtps_epi32); GL's row j is row H - 1 - j from the top."""
    half, one = np.float32(0.5), np.float32(FIXED_ONE)
    with np.errstate(invalid="ignore", over="ignore"):
        f = np.rint((window_gl.astype(np.float32) - half) * one)
    f = np.where(np.isfinite(f), f, 0.0).astype(np.int64)
    return np.stack([f[..., 0], (height - 1) * FIXED_ONE - f[..., 1]], axis=-1)  # gl_row, 1/256


def snap_window(xy: np.ndarray, height: int) -> np.ndarray:
    """`snap_gl` of (T, 3, 2) window positions with rows from the top, taken to float32
    as a GL window position (y = H - row) first."""
    gl = np.stack([xy[..., 0], gl_window_y(xy[..., 1], height)], axis=-1).astype(np.float32)
    return snap_gl(gl, height)


def rasterize_edges(xy: np.ndarray, width: int, height: int, chunk: int = 1 << 20,
                    snap: bool = False, fixed: np.ndarray | None = None,
                    rows: tuple[int, int] | None = None, weights: bool = True) -> Fragments:
    """All pixels covered by (T, 3, 2) triangles, grouped by bounding-box size (use
    `.sorted()` for triangle order). Zero-area triangles cover nothing; with snap=True,
    those whose snapped area is zero, as in llvmpipe. `fixed` gives the snapped positions
    (from `snap_gl`) instead of snapping `xy` here; it implies snap. `rows` = (r0, r1)
    limits the work to image rows r0 <= y < r1 (a band of a larger image). With
    weights=False the fragments' .lam is None (see `barycentric`: a caller that depth
    tests first computes them only for the fragments that survive)."""
    xy = np.asarray(xy, dtype=np.float64)
    area = signed_area2(xy)
    finite = np.isfinite(area)
    snap = snap or fixed is not None
    if snap:
        corner = np.abs(xy.reshape(len(xy), 6))  # the largest |coordinate| per triangle
        reach = np.maximum(_max3(corner[:, 0::2]), _max3(corner[:, 1::2]))
        snapped = finite & (reach < SNAP_LIMIT)
        if fixed is None:
            fixed = np.zeros(xy.shape, dtype=np.int64)
            fixed[snapped] = snap_window(xy[snapped], height)
        fixed = np.where(snapped[:, None, None], fixed, 0)
        fixed_area = signed_area2(fixed)
        covers = np.where(snapped, fixed_area != 0, finite & (area != 0.0))
    else:
        snapped = np.zeros(len(xy), dtype=bool)
        covers = finite & (area != 0.0)
    keep = np.flatnonzero(covers)
    kx, ky = xy[keep, :, 0], xy[keep, :, 1]
    x0, x1 = _pixel_range(_min3(kx), _max3(kx), width)
    y0, y1 = _pixel_range(_min3(ky), _max3(ky), height)
    if snap:  # the snapped box: the centres 256 x within [min, max] of the fixed positions
        s = snapped[keep]
        fk = fixed[keep[s]]
        fx, fy = fk[..., 0], fk[..., 1]
        x0[s] = np.maximum(-(-_min3(fx) // FIXED_ONE), 0)
        x1[s] = np.minimum(_max3(fx) // FIXED_ONE, width - 1)
        y0[s] = np.maximum(-(-_min3(fy) // FIXED_ONE), 0)
        y1[s] = np.minimum(_max3(fy) // FIXED_ONE, height - 1)
    if rows is not None:
        y0, y1 = np.maximum(y0, rows[0]), np.minimum(y1, rows[1] - 1)
    bw, bh = x1 - x0 + 1, y1 - y0 + 1
    visible = (bw > 0) & (bh > 0)
    keep, x0, y0, bw, bh = keep[visible], x0[visible], y0[visible], bw[visible], bh[visible]
    parts: list[Fragments] = []
    if snap:  # snapped triangles: exact spans per row; the others (far off) by boxes below
        s = snapped[keep]
        k = keep[s]
        parts.append(_cover_spans(fixed[k], k, x0[s], y0[s], bw[s], bh[s]))
        far = ~s
        keep, x0, y0, bw, bh = keep[far], x0[far], y0[far], bw[far], bh[far]
    # Triangles are grouped by the rounded-up size of their bounding boxes, so that each
    # group is one dense (triangles, rows, columns) array: broadcasting instead of gathers.
    gw = _box_size(bw)
    gh = _box_size(bh)
    keys = gw * 65536 + gh
    by_key = np.argsort(keys, kind="stable")  # each group's members in triangle order
    sizes, ends = np.unique(keys[by_key], return_index=True)
    for key, first, last in zip(sizes, ends, np.append(ends, len(keys))[1:], strict=True):
        members = by_key[first:last]
        kw, kh = int(key // 65536), int(key % 65536)
        per_chunk = max(chunk // (kw * kh), 1)
        for start in range(0, len(members), per_chunk):
            m = members[start:start + per_chunk]
            t = keep[m]
            parts.append(_cover_dense(xy[t], t, area[t], x0[m], y0[m], bw[m], bh[m], kw, kh,
                                      fixed[t] if snap else None,
                                      snapped[t] if snap else None))
    parts = [p for p in parts if len(p.tri)]
    if not parts:
        z = np.zeros(0, dtype=np.int64)
        return Fragments(z, z, z, np.zeros((0, 3)) if weights else None)
    if len(parts) == 1:
        tri, x, y = parts[0].tri, parts[0].x, parts[0].y
    else:
        tri, x, y = (np.concatenate([getattr(p, n) for p in parts]) for n in ("tri", "x", "y"))
    lam = barycentric(xy, tri, x, y, fixed if snap else None) if weights else None
    return Fragments(tri, x, y, lam)


# Box sizes of the dense groups: powers of two and 1.5 times them, so padding wastes at
# most a third of a box side.
_BOX_SIZES = np.unique(np.concatenate([2 ** np.arange(15), 3 * 2 ** np.arange(14)]))


def _box_size(n: np.ndarray) -> np.ndarray:
    return _BOX_SIZES[np.searchsorted(_BOX_SIZES, np.maximum(n, 1))]


def _bottom_left(a: np.ndarray, b: np.ndarray, sign: np.ndarray) -> np.ndarray:
    """llvmpipe's ownership of centres exactly on edge a -> b in an off-screen GL
    framebuffer: left edges (inward normal to the right) and, for a horizontal edge, the
    one below the triangle in the image (inward normal up; GL's y-up bottom edge)."""
    gx = -(b[:, 1] - a[:, 1]) * sign
    gy = (b[:, 0] - a[:, 0]) * sign
    return (gx > 0) | ((gx == 0) & (gy < 0))


_EDGES = ((1, 2), (2, 0), (0, 1))  # the edge opposite each vertex: its weight's numerator


def _cover_dense(xy, tri_ids, area, x0, y0, bw, bh, kw: int, kh: int,
                 fixed=None, snapped=None) -> Fragments:
    """Which centres of (T, kh, kw) padded boxes each triangle covers: exactly in int64 on
    the snapped positions where `snapped`, else by float64 edge functions; then the
    weights, at the covered centres only."""
    cols = np.arange(kw)
    rows = np.arange(kh)
    px = x0[:, None] + cols  # (T, kw)
    py = y0[:, None] + rows  # (T, kh)
    if fixed is not None and snapped.all():  # the usual case: in place on the edge tests
        inside = _covers_fixed(fixed, px, py)
        inside &= (cols < bw[:, None])[:, None, :]
        inside &= (rows < bh[:, None])[:, :, None]
    else:
        inside = (cols[None, None, :] < bw[:, None, None]) \
            & (rows[None, :, None] < bh[:, None, None])
        if fixed is None:
            inside &= _covers_float(xy, area, px, py)
        else:
            s = snapped[:, None, None]
            inside &= np.where(s, _covers_fixed(fixed, px, py), _covers_float(xy, area, px, py))
    t, r, c = np.nonzero(inside)
    return Fragments(tri_ids[t], x0[t] + c, y0[t] + r, None)


def _cover_spans(fixed, tri_ids, x0, y0, bw, bh) -> Fragments:
    """The centres (256 x, 256 y) that snapped (T, 3, 2) triangles cover, row by row in
    their boxes (x0, y0, bw, bh): the same exact int64 edge functions as `_covers_fixed`,
    sign * E = a x + R(y) > 0 with R the row's term, solved for each row's column range
    (a > 0: x >= floor(-R / a) + 1; a < 0: x <= ceil(R / |a|) - 1) and, for a horizontal
    edge (a = 0), for the rows (R > 0: linear in y). The fragments then come out of the
    ranges, without padded boxes or a search through them: triangle order, then row,
    then column."""
    count = len(tri_ids)
    if not count:
        z = np.zeros(0, dtype=np.int64)
        return Fragments(z, z, z, None)
    sign = _fixed_sign(fixed)
    y_first, y_last = y0.copy(), y0 + bh - 1
    # Per triangle, each edge as a bound on x: (s y + o) // d, a lower bound (x >= it) for
    # a > 0 and an upper one (x <= it) for a < 0, in two slots of each kind; a triangle
    # with one edge of a kind fills the other slot with a bound that never binds.
    lower = [[np.zeros(count, np.int64), np.full(count, -_FAR), np.ones(count, np.int64)]
             for _ in range(2)]
    upper = [[np.zeros(count, np.int64), np.full(count, _FAR), np.ones(count, np.int64)]
             for _ in range(2)]
    n_lower = np.zeros(count, np.int64)
    n_upper = np.zeros(count, np.int64)
    for i, j in _EDGES:
        p, q = fixed[:, i], fixed[:, j]
        ex, ey = (q[:, 0] - p[:, 0]) * sign, (q[:, 1] - p[:, 1]) * sign
        const = ey * p[:, 0] - ex * p[:, 1] + _bottom_left(p, q, sign)
        a = -ey * FIXED_ONE  # sign * E = a x + ex (256 y) + const
        d = np.abs(a)
        # a > 0: x >= (-R) // a + 1 = (-256 ex y - const + a) // a
        # a < 0: x <= ceil(R / d) - 1 = (R - 1) // d = (256 ex y + const - 1) // d
        for slots, sel, s_, o_, nk in (
                (lower, a > 0, -ex * FIXED_ONE, d - const, n_lower),
                (upper, a < 0, ex * FIXED_ONE, const - 1, n_upper)):
            for k in range(2):
                at = np.flatnonzero(sel & (nk == k))
                slots[k][0][at], slots[k][1][at], slots[k][2][at] = s_[at], o_[at], d[at]
            nk += sel
        flat = np.flatnonzero(a == 0)  # horizontal: 256 ex y + const > 0 bounds the rows
        if len(flat):
            e, c = ex[flat] * FIXED_ONE, const[flat]
            up = e > 0
            bound = np.where(up, (-c) // np.where(up, e, 1) + 1, (c - 1) // np.where(up, 1, -e))
            y_first[flat] = np.where(up, np.maximum(y_first[flat], bound), y_first[flat])
            y_last[flat] = np.where(up, y_last[flat], np.minimum(y_last[flat], bound))
    rows = np.maximum(y_last - y_first + 1, 0)
    # one entry per (triangle, row)
    rt = np.repeat(np.arange(count), rows)
    ry = np.arange(len(rt)) - np.repeat(np.cumsum(rows) - rows - y_first, rows)
    lo = np.take(x0, rt)
    hi = lo + np.take(bw - 1, rt)
    tmp = np.empty(len(rt), dtype=np.int64)
    for slots, combine in ((lower, np.maximum), (upper, np.minimum)):
        for s_, o_, d in slots:
            np.multiply(np.take(s_, rt), ry, out=tmp)
            tmp += np.take(o_, rt)
            tmp //= np.take(d, rt)
            if combine is np.maximum:
                np.maximum(lo, tmp, out=lo)
            else:
                np.minimum(hi, tmp, out=hi)
    n = hi - lo + 1
    np.maximum(n, 0, out=n)
    frag_row = np.repeat(np.arange(len(rt)), n)
    start = np.cumsum(n) - n
    start -= lo
    x = np.arange(len(frag_row)) - np.take(start, frag_row)
    return Fragments(np.take(tri_ids, np.take(rt, frag_row)), x, np.take(ry, frag_row), None)


_FAR = 1 << 62  # a bound on x that never binds (s = 0, d = 1)


def barycentric(xy: np.ndarray, tri: np.ndarray, x: np.ndarray, y: np.ndarray,
                fixed: np.ndarray | None = None) -> np.ndarray:
    """(F, 3) screen-space weights of triangles xy[tri] at pixel centres (x + 0.5,
    y + 0.5): E_ab(p) = (b - a) x (p - a) over twice the area, the edge opposite each
    vertex. Given the snapped positions, a sliver flat in float64 but not once snapped
    (or flipped by the snap) takes its weights from the snapped triangle instead."""
    cx, cy = x + 0.5, y + 0.5
    # per edge a -> b: b_x - a_x, b_y - a_y, a_x, a_y as contiguous (T,) arrays gathered to
    # the fragments one by one; the weights are (3, F) planes, handed out as an (F, 3) view
    xs, ys = np.ascontiguousarray(xy[..., 0].T), np.ascontiguousarray(xy[..., 1].T)
    area_t = signed_area2(xy)
    area_f = np.take(area_t, tri)
    lam = np.empty((3, len(tri)))
    across = np.empty(len(tri))
    for k, (i, j) in enumerate(_EDGES):
        ax, ay = xs[i], ys[i]
        out = lam[k]
        np.subtract(cy, np.take(ay, tri), out=out)
        out *= np.take(xs[j] - ax, tri)
        np.subtract(cx, np.take(ax, tri), out=across)
        across *= np.take(ys[j] - ay, tri)
        out -= across  # (b_x - a_x) (c_y - a_y) - (b_y - a_y) (c_x - a_x)
        with np.errstate(divide="ignore", invalid="ignore"):
            out /= area_f
    weights = lam.T
    if fixed is not None:
        # per triangle, then per fragment: the snapped sign (0 where not snapped: far-off
        # vertices) and whether the snap flipped the triangle
        fixed_sign = _fixed_sign(fixed)
        flipped = (np.sign(area_t) != fixed_sign) & (fixed_sign != 0)
        finite = np.isfinite(weights)
        bad = ~(finite[:, 0] & finite[:, 1] & finite[:, 2]) & np.take(fixed_sign != 0, tri)
        bad |= np.take(flipped, tri)
        if bad.any():
            weights[bad] = _fixed_weights(fixed[tri[bad]], x[bad], y[bad])
    return weights


def _covers_float(xy, area, px, py) -> np.ndarray:
    """(T, kh, kw) coverage by float64 edge functions and the top-left rule."""
    cx, cy = (px + 0.5)[:, None, :], (py + 0.5)[:, :, None]
    sign = np.sign(area)
    ok = True
    for i, j in _EDGES:
        p, q = xy[:, i], xy[:, j]
        ex, ey = (q[:, 0] - p[:, 0])[:, None, None], (q[:, 1] - p[:, 1])[:, None, None]
        se = (ex * (cy - p[:, 1, None, None]) - ey * (cx - p[:, 0, None, None])) \
            * sign[:, None, None]
        ok = ok & ((se > 0) | ((se == 0) & _top_left(p, q, sign)[:, None, None]))
    return ok


def _fixed_sign(fixed: np.ndarray) -> np.ndarray:
    return np.sign(signed_area2(fixed))


def _covers_fixed(fixed: np.ndarray, px: np.ndarray, py: np.ndarray) -> np.ndarray:
    """(T, kh, kw) coverage of centres (256 px, 256 py) by snapped triangles, exact in
    int64. Each edge function is affine, E = A sx + B sy + C; with the fill convention
    folded into C (+1 where the edge owns its centres) a centre is in when E > 0 for all
    three, so each edge costs one broadcast sum of a row term and a column term."""
    sx, sy = px * FIXED_ONE, py * FIXED_ONE  # (T, kw), (T, kh)
    sign = _fixed_sign(fixed)
    ok = True
    for i, j in _EDGES:
        p, q = fixed[:, i], fixed[:, j]
        ex, ey = (q[:, 0] - p[:, 0]) * sign, (q[:, 1] - p[:, 1]) * sign
        # sign * E = ex (sy - p_y) - ey (sx - p_x)
        const = ey * p[:, 0] - ex * p[:, 1] + _bottom_left(p, q, sign)
        row = (ex[:, None] * sy + const[:, None])[:, :, None]
        col = (-ey[:, None] * sx)[:, None, :]
        # row + col > 0, compared as col > -row: no (T, kh, kw) int64 sum
        if ok is True:
            ok = np.greater(col, -row)
        else:
            ok &= np.greater(col, -row)
    return ok


def _fixed_weights(fixed: np.ndarray, x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Barycentric weights at centres (x, y) of snapped (F, 3, 2) triangles."""
    f = fixed.astype(np.float64) / FIXED_ONE
    area = signed_area2(f)
    out = []
    for p, q in ((f[:, 1], f[:, 2]), (f[:, 2], f[:, 0]), (f[:, 0], f[:, 1])):
        out.append((q[:, 0] - p[:, 0]) * (y - p[:, 1]) - (q[:, 1] - p[:, 1]) * (x - p[:, 0]))
    return np.stack(out, axis=1) / area[:, None]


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
