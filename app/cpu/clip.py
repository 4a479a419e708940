r"""Clipping triangles in clip space, the way Mesa's llvmpipe does it.

GL clips against the view volume -w <= x, y, z <= w. The cpu reference does it in float64
for the interpolation weights; for *coverage* it also replays llvmpipe's clipper in float32
(gallium's draw module, `draw_pipe_clip.c`: `do_clip_tri`, `interp`), because the new
vertices it makes are what llvmpipe snaps and rasterizes. llvmpipe runs without a guard
band (`lp_context.c`: "enabled, with no guardband"), so a triangle crossing the window's
border is cut there too, not only at the near and far planes. Its rules, kept here:

- planes in the order x <= w, x >= -w, y <= w, y >= -w, z >= -w (near), z <= w (far), each
  only for triangles with a vertex outside it; a triangle with every vertex outside one
  plane is dropped; a clip distance that is not finite drops the triangle;
- Sutherland-Hodgman round the polygon from its first vertex; a new vertex is interpolated
  from the end nearer the plane, t = d_near / (d_near - d_far), as LINTERP(t, out, in) =
  out + t (in - out) in float32;
- the new vertex's window position is x * (1 / w) * scale + translate in float32;
- the polygon is fanned from its first vertex.

The exact rasterization (snap off) clips only at the near and far planes, as before: with
exact edge functions, cutting at the window's border changes no covered pixel.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

# (plane row, which clip coordinate, sign): distance = w + sign * coordinate
_PLANES = ((0, -1), (0, 1), (1, -1), (1, 1), (2, 1), (2, -1))
MESA_PLANES = (0, 1, 2, 3, 4, 5)
DEPTH_PLANES = (4, 5)


@dataclass(frozen=True, eq=False)
class Clipped:
    src: np.ndarray  # (T',) source triangle of each output triangle
    weights: np.ndarray  # (T', 3, 3) float64: output vertices as weights over the source's
    clip32: np.ndarray  # (T', 3, 4) float32 clip positions as llvmpipe computes them
    unclipped: bool  # every triangle passed whole, in order (weights are the identity)

    @property
    def original(self) -> np.ndarray:
        """(T', 3) bool: the vertices that are the source's own (not made by the clipper)."""
        if self.unclipped:
            return np.ones(self.weights.shape[:2], dtype=bool)
        w = self.weights
        return (w[..., 0] == 1.0) | (w[..., 1] == 1.0) | (w[..., 2] == 1.0)


def _distances(c: np.ndarray, plane: int) -> np.ndarray:
    axis, sign = _PLANES[plane]
    return c[..., 3] + sign * c[..., axis] if sign > 0 else c[..., 3] - c[..., axis]


def vertex_clip32(clip_from_object: np.ndarray, positions: np.ndarray,
                  fma: bool = False) -> np.ndarray:
    """(V, 4) float32 clip positions as a vertex shader computes gl_Position =
    M * vec4(p, 1.0) from the float32 matrix and positions it is given: the columns
    summed in order, M_0 x + M_1 y + M_2 z + M_3, every product and sum rounded to
    float32. Only coverage uses these (llvmpipe snaps what its shader computed); the
    float64 clip positions stay the ones interpolated."""
    m = np.asarray(clip_from_object).astype(np.float32)
    p = np.asarray(positions).astype(np.float32)
    x, y, z = p[:, 0:1], p[:, 1:2], p[:, 2:3]
    if fma:  # each step a fused multiply-add: one rounding (exact product in float64)
        def fused(a, b, c):
            return (a.astype(np.float64) * b + c).astype(np.float32)
        return fused(m[:, 2][None], z, fused(m[:, 1][None], y, m[:, 0][None] * x)) + m[:, 3]
    return ((m[:, 0] * x + m[:, 1] * y) + m[:, 2] * z) + m[:, 3]


def clip_triangles(clip: np.ndarray, planes=MESA_PLANES,
                   clip32: np.ndarray | None = None) -> Clipped:
    """Clip (T, 3, 4) float64 triangles against `planes` (indices into the order above).
    `clip32`: the float32 positions llvmpipe works with (default: `clip` rounded)."""
    c64 = np.asarray(clip, dtype=np.float64)
    c32 = c64.astype(np.float32) if clip32 is None else np.asarray(clip32, dtype=np.float32)
    count = len(c64)
    outside = np.zeros((count, 3), dtype=np.int64)  # per vertex, a bit per plane outside
    with np.errstate(invalid="ignore", over="ignore"):
        for k in planes:
            outside |= (_distances(c32, k) < 0).astype(np.int64) << k
    mask = outside[:, 0] | outside[:, 1] | outside[:, 2]
    rejected = (outside[:, 0] & outside[:, 1] & outside[:, 2]) != 0
    whole = mask == 0
    if whole.all():
        eye = np.broadcast_to(np.identity(3), (count, 3, 3))
        return Clipped(np.arange(count), eye, c32, True)
    todo = np.flatnonzero(~whole & ~rejected)
    src_p, w_p, c_p = _clip_polygons(c32[todo], mask[todo], planes)
    keep = np.flatnonzero(whole)
    src = np.concatenate([keep, todo[src_p]])
    weights = np.concatenate([np.broadcast_to(np.identity(3), (len(keep), 3, 3)), w_p])
    c_out = np.concatenate([c32[keep], c_p])
    # GL draws triangles in order, the clipped pieces in place of their source
    order = np.argsort(src, kind="stable")
    return Clipped(src[order], weights[order], c_out[order], False)


def _clip_polygons(c32: np.ndarray, mask: np.ndarray, planes):
    """Sutherland-Hodgman on P triangles at once, polygons padded to `cap` vertices."""
    p = len(c32)
    cap = 3 + len(planes) + 1
    pos = np.zeros((p, cap, 4), dtype=np.float32)
    wts = np.zeros((p, cap, 3))
    pos[:, :3] = c32
    wts[:, :3] = np.identity(3)
    n = np.full(p, 3)
    alive = np.ones(p, dtype=bool)
    rows = np.arange(p)[:, None]
    for k in planes:
        act = alive & ((mask >> k) & 1).astype(bool) & (n >= 3)
        if not act.any():
            continue
        a = np.flatnonzero(act)
        pa, wa, na = pos[a], wts[a], n[a]
        j = np.arange(cap)[None, :]
        valid = j < na[:, None]
        nxt = np.where(j + 1 < na[:, None], j + 1, 0)
        with np.errstate(invalid="ignore", over="ignore"):
            d = _distances(pa, k)  # float32
        bad = ~np.isfinite(np.where(valid, d, 0)).all(axis=1)
        prev_d, cur_d = d, np.take_along_axis(d, nxt, axis=1)
        cur_p = np.take_along_axis(pa, nxt[..., None], axis=1)
        cur_w = np.take_along_axis(wa, nxt[..., None], axis=1)
        keep_prev = valid & (prev_d >= 0)
        cross = valid & ((prev_d >= 0) != (cur_d >= 0))
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            denom = cur_d - prev_d
            going_out = cur_d < 0
            # from the end nearer the plane: (t, out, in) as in draw_pipe_clip.c
            from_cur = np.where(going_out, -cur_d < prev_d, ~(-prev_d < cur_d))
            t = np.where(from_cur, cur_d / denom, -prev_d / denom).astype(np.float32)
            o_p = np.where(from_cur[..., None], cur_p, pa)
            i_p = np.where(from_cur[..., None], pa, cur_p)
            new_p = o_p + t[..., None] * (i_p - o_p)  # float32 throughout
            o_w = np.where(from_cur[..., None], cur_w, wa)
            i_w = np.where(from_cur[..., None], wa, cur_w)
            new_w = o_w + t[..., None].astype(np.float64) * (i_w - o_w)
        # interleave: (prev if inside, new if crossing) per edge, then compact each row
        emit = np.stack([keep_prev, cross], axis=2).reshape(len(a), 2 * cap)
        cand_p = np.stack([pa, new_p], axis=2).reshape(len(a), 2 * cap, 4)
        cand_w = np.stack([wa, new_w], axis=2).reshape(len(a), 2 * cap, 3)
        order = np.argsort(~emit, axis=1, kind="stable")[:, :cap]
        r = rows[:len(a)]
        pos[a] = cand_p[r, order]
        wts[a] = cand_w[r, order]
        n[a] = np.minimum(emit.sum(axis=1), cap)
        alive[a[bad]] = False
    alive &= n >= 3
    # fan each polygon from its first vertex
    src, w_out, c_out = [], [], []
    for m in range(3, cap + 1):
        sel = np.flatnonzero(alive & (n == m))
        if not len(sel):
            continue
        for i in range(1, m - 1):
            idx = np.array([0, i, i + 1])
            src.append(sel)
            w_out.append(wts[sel][:, idx])
            c_out.append(pos[sel][:, idx])
    if not src:
        return (np.zeros(0, dtype=np.int64), np.zeros((0, 3, 3)),
                np.zeros((0, 3, 4), dtype=np.float32))
    src = np.concatenate(src)
    w_out, c_out = np.concatenate(w_out), np.concatenate(c_out)
    order = np.argsort(src, kind="stable")  # each polygon's fan stays in order
    return src[order], w_out[order], c_out[order]


def window32(clip32: np.ndarray, width: int, height: int,
             fused: np.ndarray | None = None) -> np.ndarray:
    """(..., 4) float32 clip positions -> (..., 2) float32 window x and GL's y (up), as
    gallium's viewport transform: ndc = x * (1 / w), then ndc * (w / 2) + w / 2. Where
    `fused` (the vertices the shader stage wrote: draw's LLVM code, lp_build_fmuladd) the
    last step is one fused multiply-add; elsewhere (vertices the clipper made, in C) a
    multiply and an add, each rounded."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        oow = np.float32(1.0) / clip32[..., 3]
        out = []
        for axis, size in ((0, width), (1, height)):
            ndc = clip32[..., axis] * oow
            half = np.float32(size / 2)
            every = fused is not None and bool(np.all(fused))
            plain = None if every else ndc * half + half
            if fused is not None:
                # the exact product and sum in float64, rounded once to float32
                fma = (ndc.astype(np.float64) * half + half).astype(np.float32)
                plain = fma if every else np.where(fused, fma, plain)
            out.append(plain)
    return np.stack(out, axis=-1)
