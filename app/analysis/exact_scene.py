r"""The exact reference for a whole scene: every object's true surface under each pixel
centre, the nearest one kept (GL's LESS, the first drawn on a tie), lit per pixel in
float64 with the scene's own lights, materials, errata and fog. No 8-bit rounding.

    ref = scene_reference(scene, (w, h))          # SceneReference
    ref.exact                                    # False: no exact surface, see ref.why

The surfaces, each intersected in its object's own space (any translate, rotate, scale):

    sphere, icosphere   the true sphere of the mesh's radius (exact.py's ray and sphere
                        where the scale is uniform, so `report` keeps its numbers)
    plane               y = 0 inside the square of side `size`
    cube                the box of edge `size` (slabs); the normal is the face's
    triangle            the triangle itself (it is its own surface)
    torus               (|q|^2 + R^2 - r^2)^2 = 4 R^2 (q_x^2 + q_z^2), Newton along the ray
                        from a fine tessellation's hit; the normal is the gradient
    teapot              Newell's patches (exact.py: Newton seeded by a fine tessellation)

A scene with something that has no exact surface (an OBJ file, an unknown mesh) or whose
result is not the nearest surface alone (blending, depth test or depth writes off) gets
the finest rendering instead: the scene's cpu Phong image at the finest tessellation
`finest` gives (accuracy.py's ladder), rounded to 8 bits, and `why` says why. Against it
the finest Phong point itself has no error, by construction; the panel and the command
say so.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np

from ..core import lighting as lt
from ..core.fog import apply_fog
from ..core.mesh import MESHES, build_mesh
from ..core.model import Object, Scene
from ..core.spaces import clip_from_view, normal_matrix, view_from_world, world_from_object
from ..cpu.geometry import build_geometry, layer_ids, top_ids
from ..cpu.shading import shade
from . import exact

EXACT_MESHES = ("sphere", "icosphere", "plane", "cube", "triangle", "torus", "teapot")
TORUS_SEED = (256, 128)  # segments, rings of the torus whose hits seed Newton
TORUS_STEPS = 12
TORUS_TOLERANCE = 1e-10  # |f| / (R^2 + r^2)^2 at the converged hit


@dataclass(frozen=True, eq=False)
class SceneReference:
    """What a method's image is measured against, (W, H), row 0 at the top."""

    rgba: np.ndarray  # (H, W, 4) float64 in [0, 1]; 0 where not valid
    object_ids: np.ndarray  # (H, W) int32: the object seen (-1: none)
    valid: np.ndarray  # (H, W) bool: the colour is known there
    depth: np.ndarray  # (H, W) window z, 1 where nothing is seen
    exact: bool  # True: the true surfaces; False: the finest rendering
    why: str = ""  # why not exact: "obj", "mesh", "blend", "depth" (i18n: accuracy_why_*)
    detail: str = ""  # the object or mesh that made it so

    @property
    def size(self) -> tuple[int, int]:
        h, w = self.valid.shape
        return w, h


def exact_support(scene: Scene) -> tuple[str, str]:
    """("", "") when every object has an exact surface and the nearest one is what GL
    shows; else (why, detail): why is "obj", "mesh", "blend" or "depth"."""
    for obj in scene.objects:
        name = obj.name or obj.mesh
        if obj.mesh not in MESHES:
            return "obj", Path(obj.mesh).name  # the file (the object may keep another name)
        if obj.mesh not in EXACT_MESHES:
            return "mesh", name
        if obj.blend is not None:
            return "blend", name
        if not (obj.depth_test and obj.depth_mask):
            return "depth", name
    return "", ""


# --- Rays in an object's space ----------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class _Rays:
    """The eye rays p = t d (eye space, d_z = -1) as q = o + t d_obj in object space."""

    d_eye: np.ndarray  # (N, 3)
    o: np.ndarray  # (3,)
    d: np.ndarray  # (N, 3)
    view_obj: np.ndarray  # (4, 4)


def _object_rays(scene: Scene, obj: Object, d_eye: np.ndarray) -> _Rays:
    view_obj = view_from_world(scene.camera) @ world_from_object(obj)
    obj_view = np.linalg.inv(view_obj)
    return _Rays(d_eye, obj_view[:3, 3].copy(), d_eye @ obj_view[:3, :3].T, view_obj)


def _finish(scene: Scene, rays: _Rays, hit: np.ndarray, t: np.ndarray, n_obj: np.ndarray):
    """(covered, valid, p_eye, n_eye) from hits along the rays: inside the clip volume's
    near and far planes, normals to eye space (GL's inverse transpose) and unit length."""
    p = rays.d_eye * np.where(hit, t, 0.0)[:, None]
    n = n_obj @ normal_matrix(rays.view_obj).T
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    near, far = scene.camera.near, scene.camera.far
    hit = hit & (-p[:, 2] >= near) & (-p[:, 2] <= far)
    return hit, hit.copy(), p, np.where(hit[:, None], n, 0.0)


def _radius(obj: Object) -> float:
    return float(obj.params.get("radius", 1.0))


def _sphere(scene: Scene, obj: Object, d_eye: np.ndarray, size):
    if len(set(obj.scale)) == 1:  # exact.py's own, in eye space: report's numbers stay
        sphere = replace(obj, mesh_params=(("radius", _radius(obj)),))
        h, w = size[1], size[0]
        c, v, p, n = exact._sphere_hits(scene, sphere, d_eye.reshape(h, w, 3))
        return c.ravel(), v.ravel(), p.reshape(-1, 3), n.reshape(-1, 3)
    rays = _object_rays(scene, obj, d_eye)
    r = _radius(obj)
    # |o + t d|^2 = r^2:  a t^2 + 2 b t + c0 = 0, the nearer root without cancellation
    a = np.einsum("nk,nk->n", rays.d, rays.d)
    b = rays.d @ rays.o
    c0 = float(rays.o @ rays.o) - r * r
    disc = b * b - a * c0
    hit = disc > 0.0
    root = np.sqrt(np.where(hit, disc, 0.0))
    q = -b - np.copysign(root, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(b < 0, c0 / q, q / a)
    hit &= t > 0
    return _finish(scene, rays, hit, t, rays.o + t[:, None] * rays.d)


def _plane(scene: Scene, obj: Object, d_eye: np.ndarray, size):
    rays = _object_rays(scene, obj, d_eye)
    half = float(obj.params.get("size", 4.0)) / 2.0
    with np.errstate(divide="ignore", invalid="ignore"):
        t = -rays.o[1] / rays.d[:, 1]
    q = rays.o + np.where(np.isfinite(t), t, 0.0)[:, None] * rays.d
    hit = np.isfinite(t) & (t > 0) & (np.abs(q[:, 0]) <= half) & (np.abs(q[:, 2]) <= half)
    return _finish(scene, rays, hit, t, np.tile([0.0, 1.0, 0.0], (len(t), 1)))


def _cube(scene: Scene, obj: Object, d_eye: np.ndarray, size):
    rays = _object_rays(scene, obj, d_eye)
    half = float(obj.params.get("size", 1.0)) / 2.0
    with np.errstate(divide="ignore", invalid="ignore"):
        t0 = (-half - rays.o) / rays.d
        t1 = (half - rays.o) / rays.d
    lo, hi = np.minimum(t0, t1), np.maximum(t0, t1)
    lo = np.where(np.isnan(lo), -np.inf, lo)  # a ray parallel to a slab, inside it
    hi = np.where(np.isnan(hi), np.inf, hi)
    axis = np.argmax(lo, axis=1)
    t_in = lo[np.arange(len(lo)), axis]
    hit = (t_in <= hi.min(axis=1)) & (t_in > 0) & np.isfinite(t_in)
    n = np.zeros_like(rays.d)
    n[np.arange(len(n)), axis] = -np.sign(rays.d[np.arange(len(n)), axis])
    return _finish(scene, rays, hit, np.where(hit, t_in, 0.0), n)


def _triangle(scene: Scene, obj: Object, d_eye: np.ndarray, size):
    rays = _object_rays(scene, obj, d_eye)
    a, b, c = build_mesh("triangle", obj.mesh_params).positions
    e1, e2 = b - a, c - a
    # Moller-Trumbore: o + t d = a + u e1 + v e2
    pv = np.cross(rays.d, e2)
    det = pv @ e1
    with np.errstate(divide="ignore", invalid="ignore"):
        inv = 1.0 / det
        s = rays.o - a
        u = (pv @ s) * inv
        qv = np.cross(s, e1)
        v = (rays.d @ qv) * inv
        t = (qv @ e2) * inv
    hit = (np.abs(det) > 1e-300) & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 0)
    normal = np.cross(e1, e2)
    return _finish(scene, rays, hit, np.where(hit, t, 0.0),
                   np.tile(normal / np.linalg.norm(normal), (len(t), 1)))


def _seed_t(scene: Scene, size, seed: Object) -> tuple[np.ndarray, np.ndarray]:
    """(pixel, t) of a fine tessellation's nearest fragment at each pixel it covers, drawn
    alone with exact coverage: where Newton starts."""
    alone = replace(scene, objects=(seed,), fog=None, shading=replace(
        scene.shading, interpolation="perspective"))
    geo = build_geometry(alone, size, snap=False)
    objects, _ = layer_ids(geo)
    covered = objects[0].ravel() >= 0
    pixel = np.flatnonzero(covered)
    depth = geo.depth.ravel()[pixel]
    return pixel, depth


def _torus(scene: Scene, obj: Object, d_eye: np.ndarray, size):
    rays = _object_rays(scene, obj, d_eye)
    p = obj.params
    big, small = float(p.get("major_radius", 0.7)), float(p.get("minor_radius", 0.3))
    seed = replace(obj, mesh_params=(("major_radius", big), ("minor_radius", small),
                                     ("segments", TORUS_SEED[0]), ("rings", TORUS_SEED[1])))
    pixel, depth = _seed_t(scene, size, seed)
    # window depth -> eye z -> t (d_z = -1: t = -z_eye)
    t = _t_from_depth(scene, size, depth)
    o, d = rays.o, rays.d[pixel]
    k = big * big - small * small

    def f_and_slope(t):
        q = o + t[:, None] * d
        s = np.einsum("nk,nk->n", q, q) + k
        f = s * s - 4.0 * big * big * (q[:, 0] ** 2 + q[:, 2] ** 2)
        grad = 4.0 * s[:, None] * q
        grad[:, 0] -= 8.0 * big * big * q[:, 0]
        grad[:, 2] -= 8.0 * big * big * q[:, 2]
        return f, np.einsum("nk,nk->n", grad, d), grad

    for _ in range(TORUS_STEPS):
        f, slope, _ = f_and_slope(t)
        with np.errstate(divide="ignore", invalid="ignore"):
            t = t - np.where(np.abs(slope) > 1e-300, f / slope, 0.0)
    f, _, grad = f_and_slope(t)
    good = (np.abs(f) < TORUS_TOLERANCE * (big * big + small * small) ** 2) & (t > 0)
    n = len(d_eye)
    hit = np.zeros(n, dtype=bool)
    hit[pixel] = True
    t_all = np.zeros(n)
    t_all[pixel] = t
    n_obj = np.zeros((n, 3))
    n_obj[pixel] = grad
    covered, _, p_eye, n_eye = _finish(scene, rays, hit, t_all, n_obj)
    valid = np.zeros(n, dtype=bool)
    valid[pixel[good]] = True
    return covered, valid & covered, p_eye, n_eye


def _t_from_depth(scene: Scene, size, depth: np.ndarray) -> np.ndarray:
    """The ray parameter (t = -z_eye) of window depths in [0, 1]."""
    m = clip_from_view(scene.camera, size[0] / size[1])
    z_ndc = 2.0 * depth - 1.0
    # z_ndc = (m22 z + m23) / -z  ->  z = -m23 / (z_ndc + m22)
    return m[2, 3] / (z_ndc + m[2, 2])


def _teapot(scene: Scene, obj: Object, d_eye: np.ndarray, size):
    h, w = size[1], size[0]
    c, v, p, n = exact._teapot_hits(scene, obj, d_eye.reshape(h, w, 3),
                                   exact.SEED_TESSELLATION)
    return c.ravel(), v.ravel(), p.reshape(-1, 3), n.reshape(-1, 3)


SURFACES: dict[str, Callable] = {"sphere": _sphere, "icosphere": _sphere, "plane": _plane,
                                 "cube": _cube, "triangle": _triangle, "torus": _torus,
                                 "teapot": _teapot}


# --- Lighting the exact points ----------------------------------------------------------------


def shade_object(scene: Scene, obj: Object, p_eye: np.ndarray, n_eye: np.ndarray
                 ) -> np.ndarray:
    """(N, 4) colour of `obj` at eye-space points with unit outward normals: the cpu
    renderer's rules (lighting off: glColor; two-sided: a point seen from behind takes the
    back material and -n), then fog. For one lit, one-sided object without fog this is
    exact.shade_points, call for call."""
    if not scene.lighting:
        return np.tile(np.clip(np.asarray(obj.color, dtype=np.float64), 0, 1), (len(p_eye), 1))
    front, back = lt.resolve_materials(obj)
    options = lt.LightingOptions.from_scene(scene)
    lights = lt.eye_lights(scene)
    if scene.light_model.two_side:
        behind = np.einsum("nk,nk->n", n_eye, p_eye) > 0.0  # the eye (origin) is behind it
        out = np.empty((len(p_eye), 4))
        for side, material, sign in ((~behind, front, 1.0), (behind, back, -1.0)):
            if side.any():
                lit = lt.light(p_eye[side], sign * n_eye[side], material, lights,
                               scene.light_model, options)
                out[side] = lt.lit_color(lit, options.separate_specular)
    else:
        lit = lt.light(p_eye, n_eye, front, lights, scene.light_model, options)
        out = lt.lit_color(lit, options.separate_specular)
    if scene.fog is not None:
        z = (np.sqrt(np.sum(p_eye * p_eye, axis=1)) if scene.fog.distance == "radial"
             else np.abs(p_eye[:, 2]))
        out = apply_fog(out, scene.fog, z, lecture=scene.lecture("E3"))
    return out


# --- The whole scene --------------------------------------------------------------------------


def exact_reference(scene: Scene, size: tuple[int, int]) -> SceneReference:
    """The exact surfaces (exact_support must say yes)."""
    why, detail = exact_support(scene)
    if why:
        raise ValueError(f"no exact surface: {why} ({detail})")
    width, height = size
    d_eye = exact.eye_rays(scene, size).reshape(-1, 3)
    n = width * height
    best = np.full(n, np.inf)
    ids = np.full(n, -1, dtype=np.int32)
    valid = np.zeros(n, dtype=bool)
    p_best = np.zeros((n, 3))
    n_best = np.zeros((n, 3))
    for k, obj in enumerate(scene.objects):
        covered, ok, p, nrm = SURFACES[obj.mesh](scene, obj, d_eye, size)
        depth = np.where(covered, exact.window_depth(scene, size, p), np.inf)
        nearer = depth < best  # LESS: an equal depth keeps the first drawn
        best[nearer] = depth[nearer]
        ids[nearer] = k
        valid[nearer] = ok[nearer]
        p_best[nearer] = p[nearer]
        n_best[nearer] = nrm[nearer]
    rgba = np.zeros((n, 4))
    for k, obj in enumerate(scene.objects):
        at = valid & (ids == k)
        if at.any():
            rgba[at] = shade_object(scene, obj, p_best[at], n_best[at])
    shape = (height, width)
    return SceneReference(rgba.reshape(height, width, 4), ids.reshape(shape),
                          valid.reshape(shape), np.where(np.isfinite(best), best, 1.0)
                          .reshape(shape), exact=True)


def single_object(ref: exact.Reference) -> SceneReference:
    """exact.reference's one-object Reference as a SceneReference (object 0)."""
    return SceneReference(ref.rgba, np.where(ref.covered, 0, -1).astype(np.int32), ref.valid,
                          ref.depth, exact=True)


def rendered_reference(scene: Scene, size: tuple[int, int], why: str, detail: str
                       ) -> SceneReference:
    """The cpu renderer's image of `scene` (exact coverage), as the reference: for a scene
    without exact surfaces, given its finest Phong form."""
    geo = build_geometry(scene, size, snap=False)
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        rgba8 = shade(scene, geo)
    ids, _ = top_ids(*layer_ids(geo))
    valid = ids >= 0
    rgba = np.where(valid[..., None], rgba8 / 255.0, 0.0)
    return SceneReference(rgba, ids.astype(np.int32), valid, geo.depth.copy(), exact=False,
                          why=why, detail=detail)


def scene_reference(scene: Scene, size: tuple[int, int],
                    finest: Callable[[Scene], Scene] | None = None) -> SceneReference:
    """The exact reference where every surface is known; otherwise the rendering of
    `finest(scene)` (the scene's finest Phong form: accuracy.finest_phong)."""
    why, detail = exact_support(scene)
    if not why:
        return exact_reference(scene, size)
    target = finest(scene) if finest is not None else replace(
        scene, shading=replace(scene.shading, model="phong"))
    return rendered_reference(target, size, why, detail)
