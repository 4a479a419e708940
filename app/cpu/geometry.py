"""The cpu reference's geometry pass: everything that does not depend on lights, materials
or fog.

    vertices -> eye space -> clip (Mesa's planes, or near and far) -> window -> rasterize
      -> depth test LESS in draw order -> the fragments that reach the colour buffer (`Ops`)

`build_geometry` depends only on meshes, transforms, camera, size, interpolation, the snap
switch and which objects blend or write depth (`geometry_key`); the shading pass
(app/cpu/shading.py) lights what it keeps, and a re-shade reuses it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core import lighting as lt
from ..core.mesh import MAX_SCENE_TRIANGLES, Mesh, MeshError, build_mesh
from ..core.model import Object, Scene
from ..core.spaces import (
    clip_from_view,
    homogeneous,
    normal_matrix,
    normalize,
    transform_points,
    view_from_world,
    window_from_ndc,
    world_from_object,
)
from .clip import DEPTH_PLANES, MESA_PLANES, clip_triangles, vertex_clip32, window32
from .raster import (
    Fragments,
    barycentric,
    rasterize_edges,
    rasterize_scanline,
    signed_area2,
    snap_gl,
)


@dataclass(frozen=True, eq=False)
class ObjectGeometry:
    obj: Object  # as it was when the pass was built: read geometry from it, never materials
    mesh: Mesh
    p_eye: np.ndarray  # (V, 3) vertex positions in eye space
    n_eye: np.ndarray  # (V, 3) unit vertex normals in eye space


@dataclass(frozen=True, eq=False)
class Ops:
    """The fragments that reach the colour buffer, in the order GL writes them: sorted by
    pixel, then by draw order. Each has the weights of its triangle's three (original,
    unclipped) vertices, already perspective-corrected when the scene asks for it."""

    obj: np.ndarray  # (F,) object index
    tri: np.ndarray  # (F,) triangle index within the object's mesh
    pixel: np.ndarray  # (F,) y * width + x
    w: np.ndarray  # (F, 3) interpolation weights over the triangle's vertices
    front: np.ndarray  # (F,) bool: the triangle faces the viewer (GL_CCW)
    depth: np.ndarray  # (F,) window z
    layer: np.ndarray  # (F,) 0 for the first op at its pixel, then 1, 2, ...


@dataclass(frozen=True, eq=False)
class ObjectFragments:
    """One object's ops with what lighting needs of them that does not depend on lights or
    materials: computed once per geometry pass, reused by every re-shade."""

    sel: np.ndarray  # (F,) indices into Ops
    vidx: np.ndarray  # (F, 3) the triangle's vertex indices
    w: np.ndarray  # (F, 3) interpolation weights
    front: np.ndarray  # (F,) bool
    p_eye: np.ndarray  # (F, 3) interpolated eye-space position
    n_eye: np.ndarray  # (F, 3) interpolated normal, renormalized (floored length)


# Fragments worked at a time where a computation makes several temporaries per fragment:
# a block's stay in the core's L2 cache (interpolating one attribute to the icosphere's
# 150 000 fragments: 4.3 -> 2.7 ms). Per fragment the operations are the same.
BLOCK = 16384


def interpolate(w: np.ndarray, vidx: np.ndarray, attr: np.ndarray) -> np.ndarray:
    """sum_k w_k attr[vidx_k]: one attribute at every fragment, ((w_0 a_0) + (w_1 a_1)) +
    (w_2 a_2). Worked channel by channel on contiguous (F,) planes, BLOCK fragments at a
    time (an (F, C) view of a (C, F) array comes back): gathers and products over rows of
    three or four numbers cost several times more."""
    attr = np.asarray(attr)
    count, channels = len(w), attr.shape[1]
    out = np.empty((channels, count), dtype=attr.dtype)
    if not count:
        return out.T
    idx = [np.ascontiguousarray(vidx[:, k]) for k in range(3)]
    wk = [w[:, k] for k in range(3)]
    cols = [np.ascontiguousarray(attr[:, c]) for c in range(channels)]
    term = np.empty(min(count, BLOCK), dtype=attr.dtype)
    for a in range(0, count, BLOCK):
        b = min(a + BLOCK, count)
        tb = term[:b - a]
        for c in range(channels):
            o = out[c, a:b]
            np.take(cols[c], idx[0][a:b], out=o)
            o *= wk[0][a:b]
            for k in (1, 2):  # in place: no temporary per term
                np.take(cols[c], idx[k][a:b], out=tb)
                tb *= wk[k][a:b]
                o += tb
    return out.T


def _normalize_rows(v: np.ndarray, floor: float) -> np.ndarray:
    """spaces.normalize of (N, 3) rows (the same sums and division), by columns."""
    count = len(v)
    out = np.empty((3, count))
    length = np.empty(min(count, BLOCK))
    for a in range(0, count, BLOCK):
        b = min(a + BLOCK, count)
        x, y, z = v[a:b, 0], v[a:b, 1], v[a:b, 2]
        ln = length[:b - a]
        np.multiply(x, x, out=ln)
        ln += y * y
        ln += z * z
        np.sqrt(ln, out=ln)
        np.maximum(ln, floor, out=ln)
        for k in range(3):
            np.divide(v[a:b, k], ln, out=out[k, a:b])
    return out.T


def _take_rows(table: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """table[rows] for a small (T, K) table, as an (F, K) view of (K, F) planes."""
    planes = np.ascontiguousarray(table.T)
    out = np.empty((planes.shape[0], len(rows)), dtype=table.dtype)
    for k in range(planes.shape[0]):
        np.take(planes[k], rows, out=out[k])
    return out.T


def object_fragments(ops: Ops, objects: list[ObjectGeometry]) -> list[ObjectFragments]:
    out = []
    for oi, g in enumerate(objects):
        sel = np.flatnonzero(ops.obj == oi)
        whole = len(sel) == len(ops.obj)  # the only object with ops: its arrays as they are
        tri, w, front = (ops.tri, ops.w, ops.front) if whole else \
            (ops.tri[sel], ops.w[sel], ops.front[sel])
        vidx = _take_rows(g.mesh.triangles, tri)
        out.append(ObjectFragments(sel, vidx, w, front, interpolate(w, vidx, g.p_eye),
                                   _normalize_rows(interpolate(w, vidx, g.n_eye),
                                                   lt.NORMAL_FLOOR)))
    return out


@dataclass(frozen=True, eq=False)
class GeometryPass:
    size: tuple[int, int]
    objects: list[ObjectGeometry]
    ops: Ops
    fragments: list[ObjectFragments]  # per object
    depth: np.ndarray  # (H, W) final depth buffer
    covered: int  # fragments rasterized before depth testing


def geometry_key(scene: Scene, size: tuple[int, int], rasterizer: str,
                 snap: bool = True) -> tuple:
    """What the geometry pass depends on; equal keys let `shade` reuse a pass."""
    objs = tuple(
        (o.mesh, o.mesh_params, o.translate, o.rotate, o.scale, o.blend is None, o.depth_mask,
         o.depth_test)
        for o in scene.objects
    )
    return (scene.camera, objs, tuple(size), scene.shading.interpolation, rasterizer, snap)


@dataclass(frozen=True, eq=False)
class _Raster:
    """One object's rasterized fragments before depth testing."""

    tri: np.ndarray  # (F,) index of the (clipped) triangle
    pixel: np.ndarray  # (F,)
    lam: _Weights  # screen-space weights of the clipped triangle's vertices, on demand
    z: np.ndarray  # (F,) window depth, linear in screen space (GL)
    seq: np.ndarray  # (F,) global draw order of the triangle
    src: np.ndarray  # (T',) source triangle of each clipped triangle
    wv: np.ndarray | None  # (T', 3, 3) clipped vertices as source weights; None: unclipped
    clip_w: np.ndarray  # (T', 3) clip-space w of the vertices
    front: np.ndarray  # (T',) bool, front facing (GL_CCW)
    wv_screen: np.ndarray | None = None  # wv for screen-linear (noperspective) attributes

    def weights(self, sel, perspective: bool) -> np.ndarray:
        """Interpolation weights over the source triangle's vertices for fragments `sel`."""
        t, lam = self.tri[sel], self.lam[sel]
        if perspective:  # divide by each vertex's clip w, then renormalize
            if self.lam.given is not None:
                lam = lam.copy()  # a view into the rasterizer's own
            cw = np.ascontiguousarray(self.clip_w.T)
            total = np.empty(min(len(t), BLOCK))
            for a in range(0, len(t), BLOCK):
                b = min(a + BLOCK, len(t))
                part, tb = lam[a:b], t[a:b]
                for k in range(3):  # column by column: contiguous where lam is planes
                    part[:, k] /= np.take(cw[k], tb)
                tot = total[:b - a]
                np.add(part[:, 0], part[:, 1], out=tot)
                tot += part[:, 2]  # the sum, in its order
                for k in range(3):
                    part[:, k] /= tot
        if self.wv is None:
            return lam
        return np.einsum("fj,fjk->fk", lam, self.wv[t] if perspective else self.wv_screen[t])


@dataclass(frozen=True, eq=False)
class _Weights:
    """The screen-space weights of fragments, computed when asked for (`w[sel]`), so that
    fragments a depth test discards never get any: they are most of the work of a
    rasterizer, and in a closed mesh half the fragments are hidden."""

    xy: np.ndarray  # (T', 2) float64 window positions of the pieces
    tri: np.ndarray  # (F,)
    x: np.ndarray  # (F,)
    y: np.ndarray  # (F,)
    fixed: np.ndarray | None  # snapped positions, for slivers the snap changed
    given: np.ndarray | None = None  # (F, 3) when the rasterizer gave them already

    def __getitem__(self, sel) -> np.ndarray:
        if self.given is not None:
            return self.given[sel]
        return barycentric(self.xy, self.tri[sel], self.x[sel], self.y[sel], self.fixed)


def _plane_depth(win: np.ndarray, tri: np.ndarray, x: np.ndarray, y: np.ndarray,
                 lam: _Weights) -> np.ndarray:
    """Window z at the centres, from each piece's plane z = z_0 + A (x - x_0) + B (y - y_0)
    (linear in screen space, as GL interpolates it); by the weights where a piece is flat
    in float64 (a sliver only the snap gave an area)."""
    p0, e1, e2 = win[:, 0], win[:, 1] - win[:, 0], win[:, 2] - win[:, 0]
    n = np.cross(e1, e2)
    with np.errstate(divide="ignore", invalid="ignore"):
        a, b = -n[:, 0] / n[:, 2], -n[:, 1] / n[:, 2]
    t = tri
    px, py, pz = (np.ascontiguousarray(p0[:, k]) for k in range(3))
    na, nb = -a, -b
    count = len(t)
    z = np.empty(count)
    tx, ty = np.empty(min(count, BLOCK)), np.empty(min(count, BLOCK))
    for s in range(0, count, BLOCK):  # BLOCK fragments at a time: in cache
        e = min(s + BLOCK, count)
        tb, u, v = t[s:e], tx[:e - s], ty[:e - s]
        np.take(px, tb, out=u)
        u -= x[s:e] + 0.5
        u *= np.take(na, tb)  # a (x + 0.5 - x_0), in place
        np.take(py, tb, out=v)
        v -= y[s:e] + 0.5
        v *= np.take(nb, tb)
        zb = z[s:e]
        np.take(pz, tb, out=zb)
        zb += u
        zb += v
    bad = ~np.isfinite(z)
    if bad.any():
        idx = np.flatnonzero(bad)
        z[idx] = np.einsum("fk,fk->f", lam[idx], win[t[idx], :, 2])
    return z


def screen_weights(wv: np.ndarray, source_w: np.ndarray) -> np.ndarray:
    """Clip-space weights of clipped vertices (T', 3, 3) -> their weights in screen space
    over the source's projected vertices: a point sum_k wv_k C_k projects to
    sum_k (wv_k w_k / sum_j wv_j w_j) (C_k / w_k). Screen-linear attributes of a new
    vertex are interpolated with these (Mesa's t_nopersp in draw_pipe_clip.c)."""
    s = wv * source_w[:, None, :]
    with np.errstate(divide="ignore", invalid="ignore"):
        return s / s.sum(axis=2, keepdims=True)


@dataclass(frozen=True, eq=False)
class Rasterized:
    """Clip-space triangles clipped and rasterized (`rasterize_clip`)."""

    src: np.ndarray  # (T',) source triangle of each piece
    wv: np.ndarray | None  # (T', 3, 3) piece vertices as weights over the source's; None: identity
    win: np.ndarray  # (T', 3, 3) float64 window positions of the piece vertices (rows down)
    clip: np.ndarray  # (T', 3, 4) float64 clip positions of the piece vertices
    fragments: Fragments  # .tri indexes the pieces; .lam (None from the edge rasterizer:
    # see `_Weights`) weighs the piece vertices
    front: np.ndarray  # (T',) bool, front facing (GL_CCW)
    fixed: np.ndarray | None = None  # (T', 3, 2) snapped positions (1/256 pixel)


def rasterize_clip(clip_tris: np.ndarray, size: tuple[int, int], rasterizer: str = "edge",
                   snap: bool = True, rows: tuple[int, int] | None = None,
                   clip32: np.ndarray | None = None) -> Rasterized:
    """Clip (T, 3, 4) clip-space triangles and rasterize them.

    With snap (the default: GL's behaviour on llvmpipe) coverage and facing are Mesa's:
    its clipper in float32, x and y included, then vertices snapped to 1/256 pixel
    (app.cpu.clip, app.cpu.raster). Without it (and for the scanline rasterizer, the
    lecture's exact algorithm) coverage is exact float64 edge functions on triangles
    clipped only at the near and far planes. Weights and depth are float64 either way:
    a piece cut off only at the window's border keeps its source triangle's own vertices
    for them (the cut changes the covered pixels, not the plane being interpolated)."""
    width, height = size
    snap = snap and rasterizer != "scanline"
    cl = clip_triangles(clip_tris, MESA_PLANES if snap else DEPTH_PLANES, clip32)
    cv = clip_tris if cl.unclipped else clip_tris[cl.src]  # unclipped: src is 0, 1, 2, ...
    wv = None
    if not cl.unclipped:
        d = np.stack([cv[..., 2] + cv[..., 3], cv[..., 3] - cv[..., 2]])
        cut = (d < 0).any(axis=(0, 2))  # pieces of triangles the near or far plane cuts
        if cut.any():
            wv = np.where(cut[:, None, None], cl.weights, np.identity(3))
            cv = np.einsum("tjk,tkc->tjc", wv, cv)
    window = window_from_ndc(width, height)
    # ndc = c / w, then the viewport's diagonal scale and offset, coordinate by coordinate
    # (the same products and sums as the matrix, without a batched matmul)
    win = np.empty(cv.shape[:-1] + (3,))
    w = np.ascontiguousarray(cv[..., 3])
    plane = np.empty(w.shape)
    with np.errstate(divide="ignore", invalid="ignore"):
        for k in range(3):
            np.divide(cv[..., k], w, out=plane)
            plane *= window[k, k]
            plane += window[k, 3]
            win[..., k] = plane
    xy = win[..., :2]
    fixed = snap_gl(window32(cl.clip32, width, height, cl.original), height) if snap else None
    if rasterizer == "scanline":
        frags = rasterize_scanline(xy, width, height)
        if rows is not None:
            sel = (frags.y >= rows[0]) & (frags.y < rows[1])
            frags = Fragments(frags.tri[sel], frags.x[sel], frags.y[sel], frags.lam[sel])
    else:
        frags = rasterize_edges(xy, width, height, fixed=fixed, rows=rows, weights=False)
    front = signed_area2(fixed if fixed is not None else xy) < 0
    return Rasterized(cl.src, wv, win, cv, frags, front, fixed)


def _rasterize_object(mesh: Mesh, clip: np.ndarray, size, rasterizer: str, snap: bool,
                      seq_base: int, rows: tuple[int, int], clip32=None) -> _Raster:
    width, _ = size
    c32 = None if clip32 is None else clip32[mesh.triangles]
    r = rasterize_clip(clip[mesh.triangles], size, rasterizer, snap, rows, c32)
    frags = r.fragments
    t = frags.tri
    lam = _Weights(r.win[..., :2], t, frags.x, frags.y, r.fixed, frags.lam)
    z = _plane_depth(r.win, t, frags.x, frags.y, lam)
    ws = None if r.wv is None else screen_weights(r.wv, clip[mesh.triangles[r.src]][..., 3])
    # GL processes triangles in order, clipped pieces in place of their source
    return _Raster(t, (frags.y - rows[0]) * width + frags.x, lam, z, seq_base + t, r.src,
                   r.wv, r.clip[..., 3], r.front, ws)


def build_geometry(scene: Scene, size: tuple[int, int], rasterizer: str = "edge",
                   snap: bool = True, rows: tuple[int, int] | None = None) -> GeometryPass:
    """The geometry pass; `snap` as in `rasterize_clip` (False: exact coverage). With
    `rows` = (r0, r1), only image rows r0 <= y < r1 of the `size` image: the pass is then
    that band's, of size (width, r1 - r0), pixels counted from row r0, and exactly the
    same as those rows of the whole image's pass (the projection is the whole image's)."""
    width, full_height = size
    rows = (0, full_height) if rows is None else rows
    height = rows[1] - rows[0]
    view = view_from_world(scene.camera)
    clip_view = clip_from_view(scene.camera, width / full_height)
    perspective = scene.shading.interpolation == "perspective"
    objects: list[ObjectGeometry] = []
    rasters: list[_Raster] = []
    seq_base = 0
    meshes = [build_mesh(obj.mesh, obj.mesh_params) for obj in scene.objects]
    total = sum(len(m.triangles) for m in meshes)
    if total > MAX_SCENE_TRIANGLES:
        raise MeshError(f"scene: {total} triangles in all its objects is over the limit of "
                        f"{MAX_SCENE_TRIANGLES}")
    for obj, mesh in zip(scene.objects, meshes, strict=True):
        view_obj = view @ world_from_object(obj)
        p_eye = transform_points(view_obj, mesh.positions)
        n_eye = normalize(mesh.normals @ normal_matrix(view_obj).T)
        objects.append(ObjectGeometry(obj, mesh, p_eye, n_eye))
        clip = homogeneous(clip_view, p_eye)
        # llvmpipe snaps what the gpu renderer's vertex shader computes in float32
        clip32 = vertex_clip32(clip_view @ view_obj, mesh.positions) if snap else None
        r = _rasterize_object(mesh, clip, size, rasterizer, snap, seq_base, rows, clip32)
        seq_base += len(r.src)
        rasters.append(r)
    covered = sum(len(r.pixel) for r in rasters)
    opaque = all(o.blend is None and o.depth_mask and o.depth_test for o in scene.objects)
    if not rasters:  # nothing to draw: the cleared buffers
        ops, depth = _order_ops([]), np.ones(width * height)
    elif opaque:
        ops, depth = _resolve_opaque(rasters, width * height, perspective)
    else:
        ops, depth = _resolve_in_order(scene.objects, rasters, width * height, perspective)
    return GeometryPass((width, height), objects, ops, object_fragments(ops, objects),
                        depth.reshape(height, width), covered)


def _resolve_opaque(rasters: list[_Raster], pixels: int, perspective: bool):
    """Every object opaque, depth test LESS, depth writes on: each pixel ends with its
    nearest fragment, the first drawn among equals. One scatter-min, no sort."""
    z, pixel, seq = ((getattr(rasters[0], k) if len(rasters) == 1 else
                      np.concatenate([getattr(r, k) for r in rasters]))
                     for k in ("z", "pixel", "seq"))
    nearest = np.ones(pixels)  # the cleared depth buffer: 1.0, and LESS
    np.minimum.at(nearest, pixel, z)
    winners = np.flatnonzero((z == nearest[pixel]) & (z < 1.0))
    # The winners in pixel order from a pixel -> fragment table, not a sort; each object's
    # ops are then computed straight into that order.
    at = np.full(pixels, -1)
    px = pixel[winners]
    at[px] = winners
    if not np.array_equal(at[px], winners):  # equal depths at a pixel: the first drawn wins
        first = np.full(pixels, np.iinfo(np.int64).max)
        np.minimum.at(first, px, seq[winners])
        winners = winners[seq[winners] == first[px]]
        at[px] = -1
        at[pixel[winners]] = winners
    order = at[at >= 0]
    n = len(order)
    if len(rasters) == 1:  # one object: its arrays are the ops
        r, sel = rasters[0], order
        t = r.tri[sel]
        return Ops(np.zeros(n, dtype=np.int64), r.src[t], r.pixel[sel],
                   r.weights(sel, perspective), r.front[t], r.z[sel],
                   np.zeros(n, dtype=np.int64)), nearest
    offsets = np.cumsum([0] + [len(r.pixel) for r in rasters])
    obj = np.searchsorted(offsets, order, side="right") - 1
    tri, px, front = np.empty(n, dtype=np.int64), np.empty(n, dtype=np.int64), np.empty(n, bool)
    w, depth = np.empty((n, 3)), np.empty(n)
    for oi, r in enumerate(rasters):
        m = np.flatnonzero(obj == oi)
        sel = order[m] - offsets[oi]
        t = r.tri[sel]
        tri[m], px[m], front[m] = r.src[t], r.pixel[sel], r.front[t]
        w[m], depth[m] = r.weights(sel, perspective), r.z[sel]
    return Ops(obj, tri, px, w, front, depth, np.zeros(n, dtype=np.int64)), nearest


def _resolve_in_order(objects, rasters: list[_Raster], pixels: int, perspective: bool):
    """The general case: depth tests object by object in draw order, then the write order
    per pixel for blending."""
    depth = np.ones(pixels)
    parts = []
    for oi, (obj, r) in enumerate(zip(objects, rasters, strict=True)):
        passed = np.flatnonzero(_depth_test(r.pixel, r.z, r.seq, depth, obj))
        parts.append((np.full(len(passed), oi), r.src[r.tri[passed]], r.pixel[passed],
                      r.weights(passed, perspective), r.front[r.tri[passed]], r.z[passed],
                      r.seq[passed], obj.blend is not None))
    return _order_ops(parts), depth


def _segment_min(keys_sorted_pixel: np.ndarray, values: np.ndarray) -> np.ndarray:
    """Running minimum of `values` within runs of equal pixel (input sorted by pixel):
    offset each run below the previous ones so one accumulate cannot leak across runs."""
    _, start = np.unique(keys_sorted_pixel, return_index=True)
    run = np.zeros(len(values), dtype=np.int64)
    run[start[1:]] = 1
    run = np.cumsum(run)
    return np.minimum.accumulate(values - 4.0 * run) + 4.0 * run


def _depth_test(pixel, z, seq, depth: np.ndarray, obj: Object) -> np.ndarray:
    """GL_LESS against the buffer, fragment by fragment in draw order; updates `depth` where
    the object writes depth. Returns which fragments pass."""
    if not obj.depth_test:
        return np.ones(len(z), dtype=bool)  # and, as in GL, the depth buffer is not written
    order = np.lexsort((seq, pixel))
    p, zs = pixel[order], z[order]
    if obj.depth_mask:
        # Each fragment meets the buffer as left by the earlier fragments of this object.
        running = _segment_min(p, zs)
        before = np.concatenate([[np.inf], running[:-1]])
        first = np.concatenate([[True], p[1:] != p[:-1]])
        before = np.where(first, np.inf, before)
        ok = zs < np.minimum(depth[p], before)
        np.minimum.at(depth, p[ok], zs[ok])
    else:
        ok = zs < depth[p]
    passed = np.empty(len(z), dtype=bool)
    passed[order] = ok
    return passed


def _order_ops(parts) -> Ops:
    """Keep, per pixel, the last fragment that replaces the colour (no blending) and the
    blended ones after it; everything earlier is overwritten."""
    if not parts:
        z = np.zeros(0, dtype=np.int64)
        return Ops(z, z, z, np.zeros((0, 3)), z.astype(bool), np.zeros(0), z)
    # seq is global across objects: sorting by pixel, then seq, is GL's write order
    obj, tri, pixel, w, front, depth, seq, blended = (
        np.concatenate([p[k] if k != 7 else np.full(len(p[0]), p[7]) for p in parts])
        for k in range(8)
    )
    order = np.lexsort((seq, pixel))
    obj, tri, pixel, w, front, depth, blended = (
        a[order] for a in (obj, tri, pixel, w, front, depth, blended)
    )
    n = len(pixel)
    idx = np.arange(n)
    first = np.concatenate([[True], pixel[1:] != pixel[:-1]]) if n else np.zeros(0, bool)
    run_start = np.maximum.accumulate(np.where(first, idx, 0))
    # the last replacing op of each pixel run (-1: none, keep the whole run)
    run_id = np.cumsum(first) - 1
    run_last = np.zeros(run_id[-1] + 1 if n else 0, dtype=np.int64)
    np.maximum.at(run_last, run_id, np.where(~blended, idx, -1))
    keep_from = np.maximum(run_last[run_id], run_start) if n else idx
    keep = idx >= keep_from
    obj, tri, pixel, w, front, depth = (a[keep] for a in (obj, tri, pixel, w, front, depth))
    first = np.concatenate([[True], pixel[1:] != pixel[:-1]]) if len(pixel) else first[:0]
    idx = np.arange(len(pixel))
    layer = idx - np.maximum.accumulate(np.where(first, idx, 0))
    return Ops(obj, tri, pixel, w, front, depth, layer)


def layer_ids(geo: GeometryPass) -> tuple[np.ndarray, np.ndarray]:
    """(L, H, W) maps, per write layer at each pixel (0 = the first write that stays, then
    the blended ones over it), of the object and of the triangle (numbered across all
    objects) written there; -1 where a pixel has fewer layers. The last layer present at a
    pixel is what is on top."""
    width, height = geo.size
    ops = geo.ops
    count = int(ops.layer.max()) + 1 if len(ops.layer) else 1
    objects = np.full((count, width * height), -1, dtype=np.int32)
    triangles = np.full((count, width * height), -1, dtype=np.int32)
    first_tri = np.cumsum([0] + [len(g.mesh.triangles) for g in geo.objects])
    objects[ops.layer, ops.pixel] = ops.obj
    triangles[ops.layer, ops.pixel] = first_tri[ops.obj] + ops.tri
    return objects.reshape(count, height, width), triangles.reshape(count, height, width)


def top_ids(objects: np.ndarray, triangles: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The (H, W) object and triangle on top at each pixel, from the per-layer maps."""
    if len(objects) == 1:
        return objects[0], triangles[0]
    top = np.maximum.accumulate(np.where(objects >= 0, np.arange(len(objects))[:, None, None],
                                         0), axis=0)[-1]
    rows, cols = np.indices(top.shape)
    return objects[top, rows, cols], triangles[top, rows, cols]
