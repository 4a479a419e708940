"""The cpu reference renderer: float64, GL 2.1's pipeline in numpy, every term inspectable.

    vertices -> eye space -> (light per vertex: flat, Gouraud) -> clip (near and far planes)
      -> window -> rasterize -> depth test LESS in draw order -> (light per pixel: Phong)
      -> fog -> blend into an 8-bit buffer

The work splits in two passes so that moving a light or changing a material does not redo
geometry: the geometry pass (app/cpu/geometry.py: transforms, clipping, rasterization, depth
tests: which fragment lands on which pixel in which order) depends only on meshes,
transforms, camera, size and interpolation; the shading pass (app/cpu/shading.py) lights the
surviving fragments and composites them. `CpuRenderer` keeps the last geometry pass, makes
frames and, for one pixel, the record of how it was made (app/cpu/record.py) from the
shading pass's own numbers.
"""

from __future__ import annotations

import time

import numpy as np

from ..core import lighting as lt
from ..core.features import Features
from ..core.frame import Frame, gl_window_y, to_unorm8
from ..core.model import Scene
from ..core.spaces import clip_from_view, homogeneous, window_from_ndc
from . import record as rec
from .geometry import GeometryPass, build_geometry, geometry_key, layer_ids, top_ids
from .shading import fog_fragments, object_colors, shade, write

# Images above this many pixels render in bands of about this many (memory: a few hundred
# bytes per pixel of a band at most, whatever the image size). At or below it the geometry
# pass is kept for re-shading: 2^21 covers a 1920x1080 view.
BAND_PIXELS = 1 << 21


class CpuRenderer:
    """Renders scenes, keeping the last geometry pass so a change of lights, materials or
    fog only re-shades."""

    def __init__(self, rasterizer: str = "edge", snap: bool = True):
        self.rasterizer = rasterizer
        self.snap = snap  # Mesa's coverage (True) or exact float64 edge functions
        self._key: tuple | None = None
        self._geometry: GeometryPass | None = None

    def geometry(self, scene: Scene, size: tuple[int, int]) -> GeometryPass:
        key = geometry_key(scene, size, self.rasterizer, self.snap)
        if key != self._key or self._geometry is None:
            self._geometry = build_geometry(scene, size, self.rasterizer, self.snap)
            self._key = key
        return self._geometry

    def close(self) -> None:
        """What every renderer has (app/renderers.py); the cpu holds only memory: drop it."""
        self._key = self._geometry = None

    def render(self, scene: Scene, size: tuple[int, int] = (512, 512)) -> Frame:
        """The frame; an image of more than BAND_PIXELS pixels is rendered in bands of
        rows, one geometry pass each, so that memory is bounded by the band and the mesh
        rather than by the fragments of the whole image (a band's pass is not kept: a
        re-shade of such an image is a full render)."""
        t0 = time.perf_counter()
        width, height = size
        band = max(BAND_PIXELS // max(width, 1), 1)
        if width * height <= BAND_PIXELS:
            geos = [self.geometry(scene, size)]
        else:
            geos = (build_geometry(scene, size, self.rasterizer, self.snap,
                                   (r0, min(r0 + band, height)))
                    for r0 in range(0, height, band))
        # the outputs are filled band by band, the only image-sized arrays kept
        rgba8 = np.empty((height, width, 4), dtype=np.uint8)
        depth = np.empty((height, width))
        objects = np.empty((height, width), dtype=np.int32)
        triangles = np.empty((height, width), dtype=np.int32)
        layers, covered, r0 = [], 0, 0
        for geo in geos:
            r1 = r0 + geo.size[1]
            with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
                rgba8[r0:r1] = shade(scene, geo)
            depth[r0:r1] = geo.depth
            lay = layer_ids(geo)
            objects[r0:r1], triangles[r0:r1] = top_ids(*lay)
            layers.append(lay)
            covered += geo.covered
            r0 = r1
        seconds = time.perf_counter() - t0
        if len(layers) == 1:  # one pass: its maps as they are
            layer_objects, layer_triangles = layers[0]
        else:
            count = max(len(lo) for lo, _ in layers)
            pad = [[np.concatenate([a, np.full((count - len(a),) + a.shape[1:], -1, a.dtype)])
                    for a in lay] for lay in layers]
            layer_objects = np.concatenate([p[0] for p in pad], axis=1)
            layer_triangles = np.concatenate([p[1] for p in pad], axis=1)
        # what a comparison against this frame masks depends on these (analysis/metrics.py)
        blending = any(o.blend is not None for o in scene.objects)
        return Frame(rgba8, depth, seconds,
                     {"renderer": "cpu", "features": Features.from_scene(scene).describe(),
                      "snap": self.snap, "blending": blending,
                      "fragments": covered, "object_ids": objects, "triangle_ids": triangles,
                      "layer_object_ids": layer_objects, "layer_triangle_ids": layer_triangles})

    def inspect(self, scene: Scene, size: tuple[int, int], x: int, y: int
                ) -> rec.PixelRecord | None:
        """How pixel (x, y) (row 0 at the top) got its colour: a record per fragment that
        reaches the colour buffer there, in write order, from the same lighting and
        interpolation the renderer shades with (app/cpu/record.py). None off the image.
        An image that `render` does in bands gets a pass of the pixel's row alone (the same
        fragments as the whole image's), not a whole-image pass kept in memory."""
        width, height = size
        if not (0 <= x < width and 0 <= y < height):
            return None
        if width * height <= BAND_PIXELS:
            geo, row0 = self.geometry(scene, size), 0
        else:
            geo = build_geometry(scene, size, self.rasterizer, self.snap, (y, y + 1))
            row0 = y
        ops = geo.ops
        at = np.flatnonzero(ops.pixel == (y - row0) * width + x)
        lights = lt.eye_lights(scene) if scene.lighting else []
        options = lt.LightingOptions.from_scene(scene)
        background = to_unorm8(np.asarray(scene.background, dtype=np.float64))
        buffer = background
        fragments = []
        with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
            for i in at:
                f = _inspect_fragment(scene, geo, size, int(i), lights, options, buffer,
                                      (x, y))
                buffer = f.blend.rgba8
                fragments.append(f)
        return rec.PixelRecord(x, y, tuple(size), background, tuple(fragments))


def _window_corners(scene: Scene, size: tuple[int, int], p_eye: np.ndarray):
    """The (3, 2) GL window positions (y up from the bottom edge, as the lecture writes
    them) of a triangle's eye-space corners, from the rasterizer's window transform (rows
    from the top), or None when the near or far plane clips the triangle."""
    width, height = size
    clip = homogeneous(clip_from_view(scene.camera, width / height), p_eye)
    if ((clip[:, 2] + clip[:, 3]) < 0).any() or ((clip[:, 3] - clip[:, 2]) < 0).any():
        return None
    window = window_from_ndc(width, height)
    ndc = clip[:, :3] / clip[:, 3:4]
    xy = (ndc @ window[:3, :3].T + window[:3, 3])[:, :2]
    return np.stack([xy[:, 0], gl_window_y(xy[:, 1], height)], axis=1)


def _inspect_fragment(scene: Scene, geo: GeometryPass, size: tuple[int, int], i: int, lights,
                      options, dst8: np.ndarray, pixel: tuple[int, int]) -> rec.FragmentRecord:
    """The record of op i of `geo` (a pass of the whole `size` image, or of the pixel's row):
    what the shading pass hands back for it (`shading.object_colors(..., record=True)`, the
    fog and the write), and lesson 03's scanline explanation of what it interpolated."""
    ops = geo.ops
    oi = int(ops.obj[i])
    g, fr, obj = geo.objects[oi], geo.fragments[oi], scene.objects[oi]
    part = np.flatnonzero(fr.sel == i)[:1]
    k = int(part[0])
    colors, (shaded,) = object_colors(scene, obj, g, fr, lights, options, part, record=True)
    scan, note = None, shaded.note
    if shaded.corner_values is not None:
        xy = _window_corners(scene, size, g.p_eye[fr.vidx[k]])
        if xy is None:
            note = "clipped"
        else:
            scan = rec.scanline(xy, shaded.corner_values, pixel[0] + 0.5,
                                gl_window_y(pixel[1] + 0.5, size[1]), shaded.quantity)
            note = None if scan is not None else "degenerate"
    fogged = fog_fragments(scene, fr, colors, part)
    after = colors[0] if fogged is None else fogged.rgba[0]
    fog = None if fogged is None else rec.FogRecord(
        scene.fog.distance, float(fogged.z[0]), float(fogged.f[0]),
        None if fogged.phi is None else float(fogged.phi[0]),
        np.asarray(scene.fog.color, dtype=np.float64), after)
    b = obj.blend
    w = write(after[None], dst8[None], b)
    blend_rec = rec.BlendRecord(
        None if b is None else b.src, None if b is None else b.dst, after, w.dst[0],
        None if w.sigma is None else w.sigma[0], None if w.delta is None else w.delta[0],
        w.result[0], w.rgba8[0])
    return rec.FragmentRecord(
        layer=int(ops.layer[i]), object=oi, name=obj.name or obj.mesh,
        triangle=int(ops.tri[i]), vertices=tuple(int(v) for v in fr.vidx[k]),
        front=bool(fr.front[k]), depth=float(ops.depth[i]), p_eye=np.array(fr.p_eye[k]),
        shading=scene.shading.model, interpolation=scene.shading.interpolation,
        weights=np.array(fr.w[k]), lit=scene.lighting,
        gl_color=None if scene.lighting else np.asarray(obj.color, dtype=np.float64),
        lighting=shaded.lighting, flat_at=shaded.flat_at, provoking=shaded.provoking,
        vertex_lighting=shaded.vertex_lighting, vertex_values=shaded.vertex_values,
        scanline=scan, scanline_note=note, color=shaded.color, fog=fog, blend=blend_rec)


def render(scene: Scene, size: tuple[int, int] = (512, 512), rasterizer: str = "edge",
           snap: bool = True) -> Frame:
    """One-shot cpu render."""
    return CpuRenderer(rasterizer, snap).render(scene, size)
