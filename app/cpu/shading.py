"""The cpu reference's shading pass: lights, materials, fog and blending over a geometry pass.

    light per vertex (flat, Gouraud) or per fragment (Phong) -> fog -> blend into 8 bits

`shade` makes the colour buffer. The same functions, given some fragments (`part`) and
`record=True`, hand back with each colour the branch they took and its numbers
(`record.ShadingRecord`: the lighting at the point that was lit, the corners interpolated, the
fog factor, the blend factors), which `CpuRenderer.inspect` packages: the record is the pass
itself, never worked out a second time.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..core import lighting as lt
from ..core.blend import blend_terms
from ..core.fog import Fogged, fog_distance, fogged
from ..core.frame import to_unorm8
from ..core.model import Blend, LightModel, Material, Object, Scene
from ..core.spaces import normalize
from . import record as rec
from .geometry import GeometryPass, ObjectFragments, ObjectGeometry, interpolate


def object_colors(scene: Scene, obj: Object, g: ObjectGeometry, fr: ObjectFragments,
                  lights, options: lt.LightingOptions, part: np.ndarray | None = None,
                  record: bool = False) -> tuple[np.ndarray, list[rec.ShadingRecord] | None]:
    """(F, 4) colours of an object's fragments (or of the subset `part`), before fog, and
    with `record` what each was lit with (`record.ShadingRecord`, per fragment of the subset).
    `obj` is the scene's object now (its materials), `g` the cached geometry."""
    vidx, w, front = fr.vidx, fr.w, fr.front
    p_eye, n_eye = fr.p_eye, fr.n_eye
    if part is not None:
        vidx, w, front, p_eye, n_eye = vidx[part], w[part], front[part], p_eye[part], n_eye[part]
    count = len(vidx)
    if not scene.lighting:  # glColor, clamped
        color = np.clip(np.asarray(obj.color, dtype=np.float64), 0, 1)
        records = [rec.ShadingRecord(color, note="unlit") for _ in range(count)] if record else None
        return np.tile(color, (count, 1)), records
    mat_front, mat_back = lt.resolve_materials(obj)
    model = scene.shading.model
    if scene.light_model.two_side:  # back faces: the back material and -n
        sides = ((front, mat_front, False), (~front, mat_back, True))
    else:
        sides = ((None, mat_front, False),)
    out = np.empty((count, 4))
    records: list[rec.ShadingRecord] | None = [None] * count if record else None
    for side, material, flip in sides:
        if side is not None and not side.any():
            continue
        sl = slice(None) if side is None else side
        at = np.arange(count)[sl] if record else ()  # this side's fragments, for records
        lit_with = _Lit(material, lights, scene.light_model, options, record)
        match model:
            case "phong":
                n = -n_eye[sl] if flip else n_eye[sl]
                lit = lit_with(p_eye[sl], n)
                c = lt.lit_color(lit, options.separate_specular)
                if side is None and c.dtype == out.dtype and c.shape == out.shape:
                    out = c  # one side: the colours as they are, not copied
                else:
                    out[sl] = c
                for j, f in enumerate(at):
                    corners = g.n_eye[vidx[f]]
                    records[f] = rec.ShadingRecord(
                        np.array(out[f]), lighting=lit_with.at(lit, j, p_eye[f]),
                        corner_values=-corners if flip else corners, quantity="N")
            case "flat" if scene.lecture("E8"):
                # The lecture's flat shading: light the face normal at the triangle's centroid.
                pts = g.p_eye[vidx[sl]]
                fn = normalize(np.cross(pts[:, 1] - pts[:, 0], pts[:, 2] - pts[:, 0]))
                centre = pts.mean(axis=1)
                lit = lit_with(centre, -fn if flip else fn)
                out[sl] = lt.lit_color(lit, options.separate_specular)
                for j, f in enumerate(at):
                    records[f] = rec.ShadingRecord(np.array(out[f]), flat_at="centroid",
                                                   lighting=lit_with.at(lit, j, centre[j]),
                                                   note="flat")
            case "flat" | "gouraud":
                # Light the vertices: all the mesh's for the frame, the part's triangles' for
                # a record (per vertex the same numbers), then GL_FLAT or interpolate.
                if part is None and not record:
                    verts, corner = None, vidx[sl]
                else:
                    verts, inverse = np.unique(vidx[sl], return_inverse=True)
                    corner = inverse.reshape(-1, 3)
                p_v = g.p_eye if verts is None else g.p_eye[verts]
                n_v = g.n_eye if verts is None else g.n_eye[verts]
                lit = lit_with(p_v, -n_v if flip else n_v)
                colors = lt.lit_color(lit, options.separate_specular)  # clamped per vertex
                if model == "flat":  # GL_FLAT: the provoking vertex is the triangle's last
                    out[sl] = colors[corner[:, 2]]
                elif options.separate_specular:
                    # GL interpolates the primary and the secondary colour apart (each
                    # clamped at the vertices) and sums them per fragment (3.9 Color Sum),
                    # then clamps.
                    primary = lt.primary_color(lit)
                    secondary = np.clip(lit.secondary, 0.0, 1.0)
                    out[sl] = interpolate(w[sl], corner, primary)
                    out[sl, :3] = np.clip(out[sl, :3] + interpolate(w[sl], corner, secondary),
                                          0.0, 1.0)
                else:
                    out[sl] = interpolate(w[sl], corner, colors)
                for j, f in enumerate(at):
                    vertex = tuple(lit_with.at(lit, k, p_v[k]) for k in corner[j])
                    records[f] = _vertex_record(model, np.array(out[f]), vertex, options)
            case _:
                raise ValueError(f"unknown shading model {model!r}")
    return out, records


@dataclass(frozen=True)
class _Lit:
    """`lighting.light` with one side's material, and records of its points."""

    material: Material
    lights: list[lt.EyeLight]
    light_model: LightModel
    options: lt.LightingOptions
    breakdown: bool

    def __call__(self, p: np.ndarray, n: np.ndarray) -> lt.Lit:
        return lt.light(p, n, self.material, self.lights, self.light_model, self.options,
                        breakdown=self.breakdown)

    def at(self, lit: lt.Lit, k: int, p: np.ndarray) -> rec.Lighting:
        return rec.lighting_at(lit, k, p, self.material, self.options)


def _vertex_record(model: str, color: np.ndarray, vertex: tuple[rec.Lighting, ...],
                   options: lt.LightingOptions) -> rec.ShadingRecord:
    """A flat or Gouraud fragment's record from its three corners' lighting."""
    if model == "flat":
        return rec.ShadingRecord(color, lighting=vertex[2], flat_at="provoking", provoking=2,
                           note="flat")
    if options.separate_specular:  # primary and secondary interpolated apart
        values = np.stack([np.concatenate([
            np.clip(c.primary, 0, 1) + np.clip(c.secondary, 0, 1), [np.clip(c.alpha, 0, 1)]])
            for c in vertex])
    else:
        values = np.stack([c.color for c in vertex])
    return rec.ShadingRecord(color, vertex_lighting=vertex, vertex_values=values,
                       corner_values=values, quantity="I")


def fog_fragments(scene: Scene, fr: ObjectFragments, colors: np.ndarray,
                  part: np.ndarray | None = None) -> Fogged | None:
    """An object's fragment colours (or those of `part`) after the scene's fog; None
    without fog."""
    if scene.fog is None:
        return None
    p = fr.p_eye if part is None else fr.p_eye[part]
    return fogged(colors, scene.fog, fog_distance(scene.fog, p), lecture=scene.lecture("E3"))


def fragment_colors(scene: Scene, geo: GeometryPass) -> np.ndarray:
    """(F, 4) colours of every op of `geo`, lit and fogged: what reaches blending."""
    lights = lt.eye_lights(scene) if scene.lighting else []
    options = lt.LightingOptions.from_scene(scene)
    color = np.empty((len(geo.ops.pixel), 4))
    for obj, g, fr in zip(scene.objects, geo.objects, geo.fragments, strict=True):
        if not len(fr.sel):
            continue
        c, _ = object_colors(scene, obj, g, fr, lights, options)
        fogged_c = fog_fragments(scene, fr, c)
        c = c if fogged_c is None else fogged_c.rgba
        if len(fr.sel) == len(color):
            color = c  # the only object with ops: no scatter
        else:
            color[fr.sel] = c
    return color


@dataclass(frozen=True, eq=False)
class Write:
    """Fragments written into the 8-bit colour buffer."""

    dst: np.ndarray  # (N, 4) what the buffer held, as k / 255
    sigma: np.ndarray | None  # (N, 4) the source factor (None: no blending, the write replaces)
    delta: np.ndarray | None  # (N, 4) the destination factor
    result: np.ndarray  # (N, 4) float, before quantization
    rgba8: np.ndarray  # (N, 4) uint8: what the buffer holds afterwards


def write(src: np.ndarray, dst8: np.ndarray, b: Blend | None) -> Write:
    """(N, 4) fragment colours written over the buffer's (N, 4) uint8 values, blended by
    `b` (glBlendFunc) or replacing them."""
    dst = dst8 / 255.0  # what the 8-bit buffer holds
    if b is None:
        return Write(dst, None, None, src, to_unorm8(src))
    result, sigma, delta = blend_terms(src, dst, b.src, b.dst)
    return Write(dst, sigma, delta, result, to_unorm8(result))


def shade(scene: Scene, geo: GeometryPass) -> np.ndarray:
    """The (H, W, 4) RGBA8 colour buffer for `scene` over `geo`."""
    width, height = geo.size
    ops = geo.ops
    color = fragment_colors(scene, geo)
    buffer = np.tile(to_unorm8(np.asarray(scene.background, dtype=np.float64)),
                     (height * width, 1))
    blends = [o.blend for o in scene.objects]
    layers = int(ops.layer.max()) + 1 if len(ops.layer) else 0
    for layer in range(layers):
        at = np.flatnonzero(ops.layer == layer) if layers > 1 else slice(None)
        px = ops.pixel[at]
        src = color[at]
        out = to_unorm8(src)
        for oi, b in enumerate(blends):
            if b is None:
                continue
            m = ops.obj[at] == oi
            if not m.any():
                continue
            out[m] = write(src[m], buffer[px[m]], b).rgba8
        buffer[px] = out
    return buffer.reshape(height, width, 4)
