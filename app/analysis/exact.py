r"""The exact reference: the true surface under every pixel, lit per pixel in float64.

A tessellated mesh is only an approximation of the surface a lesson means; this module
shades the surface itself, so that flat, Gouraud and Phong shading at any tessellation can be
measured against the same truth.

- Sphere (`mesh = "sphere"`, uniform scale): the ray from the eye through each pixel centre
  is intersected with the true sphere; the normal is (p - c) / R.
- Teapot (`mesh = "teapot"`): the ray is intersected with Newell's bicubic Bezier patches
  themselves. A fine tessellation (t = `seed_tessellation`) rasterized by the cpu renderer
  says which patch is visible at each pixel and gives a first (u, v, t); Newton's method on

      F(u, v, t) = S(u, v) - (o + t d) = 0,      J = [dS/du, dS/dv, -d]

  then converges to the exact hit to ~1e-13, and the normal is the analytic
  dS/dv x dS/du there (the same formula app/core/teapot.py uses at the mesh's vertices).
  Coverage is the fine tessellation's (its silhouette differs from the true one by far less
  than a pixel); pixels where Newton leaves the seed patch or does not converge (along
  patch seams), and the collapsed poles of the lid and the bottom, are marked invalid.

Both light the exact point with app/core/lighting.py's `light` and `lit_color` in float64,
with no 8-bit rounding: the reference is a float image in [0, 1].
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..core import lighting as lt
from ..core import teapot as tp
from ..core.model import Object, Scene
from ..core.spaces import clip_from_view, normal_matrix, view_from_world, world_from_object
from ..cpu.geometry import build_geometry

SEED_TESSELLATION = 40  # the teapot tessellation that seeds Newton (102 080 triangles)
NEWTON_STEPS = 12
NEWTON_TOLERANCE = 1e-11  # |F| in object units (the teapot is 1 tall)


@dataclass(frozen=True, eq=False)
class Reference:
    """The exact surface seen through each pixel of a (W, H) image, row 0 at the top."""

    rgba: np.ndarray  # (H, W, 4) float64 lit colour in [0, 1]; 0 where not valid
    covered: np.ndarray  # (H, W) bool: the true surface is under the pixel centre
    valid: np.ndarray  # (H, W) bool: covered and the exact point was found
    p_eye: np.ndarray  # (H, W, 3) exact surface point, eye space (0 where not valid)
    n_eye: np.ndarray  # (H, W, 3) exact unit normal, eye space
    depth: np.ndarray  # (H, W) window z of the exact point, 1 where not covered
    method: str  # "sphere" or "teapot"

    @property
    def size(self) -> tuple[int, int]:
        h, w = self.covered.shape
        return w, h


def supports(scene: Scene) -> tuple[bool, str]:
    """Whether `reference` can shade this scene exactly, and if not, why."""
    if len(scene.objects) != 1:
        return False, "the exact reference handles one object"
    obj = scene.objects[0]
    if obj.mesh not in ("sphere", "teapot"):
        return False, f"no exact surface for mesh {obj.mesh!r} (sphere and teapot only)"
    if obj.mesh == "sphere" and len(set(obj.scale)) != 1:
        return False, "the exact sphere needs a uniform scale"
    if obj.blend is not None or scene.fog is not None:
        return False, "the exact reference lights the surface only (no fog, no blending)"
    if scene.light_model.two_side:
        return False, "the exact reference lights the front side only"
    return True, ""


def eye_rays(scene: Scene, size: tuple[int, int]) -> np.ndarray:
    """(H, W, 3) eye-space directions (z = -1) through the pixel centres, row 0 at the top."""
    width, height = size
    clip_view = clip_from_view(scene.camera, width / height)
    x_ndc = 2.0 * (np.arange(width) + 0.5) / width - 1.0
    y_ndc = 1.0 - 2.0 * (np.arange(height) + 0.5) / height
    x, y = np.meshgrid(x_ndc / clip_view[0, 0], y_ndc / clip_view[1, 1])
    return np.stack([x, y, -np.ones_like(x)], axis=-1)


def window_depth(scene: Scene, size: tuple[int, int], p_eye: np.ndarray) -> np.ndarray:
    """Window z in [0, 1] of eye-space points (glDepthRange(0, 1))."""
    width, height = size
    clip_view = clip_from_view(scene.camera, width / height)
    z_clip = p_eye[..., 2] * clip_view[2, 2] + clip_view[2, 3]
    w_clip = -p_eye[..., 2]
    with np.errstate(invalid="ignore", divide="ignore"):
        return 0.5 * z_clip / w_clip + 0.5


def _sphere_hits(scene: Scene, obj: Object, rays: np.ndarray):
    """Nearest hit of each ray with the true sphere: (covered, p_eye, n_eye)."""
    view_obj = view_from_world(scene.camera) @ world_from_object(obj)
    radius = float(obj.params.get("radius", 1.0)) * float(obj.scale[0])
    centre = view_obj[:3, 3]
    # |t d - c|^2 = R^2:  a t^2 - 2 b t + c0 = 0
    a = np.einsum("...k,...k->...", rays, rays)
    b = rays @ centre
    c0 = float(centre @ centre) - radius * radius
    disc = b * b - a * c0
    covered = disc > 0.0
    root = np.sqrt(np.where(covered, disc, 0.0))
    # the nearer root without cancellation: t = c0 / (b + sqrt(disc)) for b > 0
    q = b + np.copysign(root, b)
    with np.errstate(divide="ignore", invalid="ignore"):
        t_near = np.where(b > 0, c0 / q, q / a)
    covered &= t_near > 0
    p = rays * np.where(covered, t_near, 0.0)[..., None]
    n = (p - centre) / radius
    n = n / np.linalg.norm(n, axis=-1, keepdims=True)
    near, far = scene.camera.near, scene.camera.far
    covered &= (-p[..., 2] >= near) & (-p[..., 2] <= far)
    return covered, covered.copy(), p, n


# --- the teapot's patches ---------------------------------------------------------------------


def _teapot_control() -> np.ndarray:
    """(32, 4, 4, 3) control points in our frame (y up, 1 tall): S(u, v) = sum B_i B_j P_ij."""
    control = np.asarray(tp.VERTICES, dtype=np.float64)[np.asarray(tp.PATCHES)]
    control = control.reshape(-1, 4, 4, 3) @ tp._OURS_FROM_NEWELL.T
    return control * tp.TEAPOT_SCALE


def _patch_eval(control: np.ndarray, u: np.ndarray, v: np.ndarray):
    """S, dS/du, dS/dv of patch control[k] at (u[k], v[k]): each (K, 3)."""
    bu, dbu = tp._bernstein(u)
    bv, dbv = tp._bernstein(v)
    s = np.einsum("ki,kijc,kj->kc", bu, control, bv)
    s_u = np.einsum("ki,kijc,kj->kc", dbu, control, bv)
    s_v = np.einsum("ki,kijc,kj->kc", bu, control, dbv)
    return s, s_u, s_v


def teapot_uv(tessellation: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per vertex of `teapot_geometry(tessellation)`: its patch and its (u, v)."""
    t = int(tessellation)
    row = t + 1
    k = np.arange(32 * row * row)
    grid = np.linspace(0.0, 1.0, row)
    return k // (row * row), grid[(k % (row * row)) // row], grid[k % row]


def _teapot_hits(scene: Scene, obj: Object, rays: np.ndarray, seed_tessellation: int):
    height, width = rays.shape[:2]
    seed_obj = replace(obj, mesh_params=(("tessellation", int(seed_tessellation)),))
    seed_scene = replace(scene, objects=(seed_obj,), shading=replace(
        scene.shading, interpolation="perspective"))
    geo = build_geometry(seed_scene, (width, height), snap=False)  # exact coverage: true surface
    fr = geo.fragments[0]
    ops = geo.ops
    last = np.concatenate([ops.pixel[1:] != ops.pixel[:-1], [True]]) if len(ops.pixel) else []
    # the fragment written last at each pixel (no blending here: the visible one)
    sel = np.flatnonzero(last)
    pixel = ops.pixel[sel]
    where = np.searchsorted(fr.sel, sel)
    vidx, w = fr.vidx[where], fr.w[where]
    patch_of, u_of, v_of = teapot_uv(seed_tessellation)
    patch = patch_of[vidx[:, 0]]
    u = np.einsum("fk,fk->f", w, u_of[vidx])
    v = np.einsum("fk,fk->f", w, v_of[vidx])

    # The ray in object space, as a line o + t d.
    view_obj = view_from_world(scene.camera) @ world_from_object(obj)
    obj_view = np.linalg.inv(view_obj)
    d = rays.reshape(-1, 3)[pixel] @ obj_view[:3, :3].T
    o = np.broadcast_to(obj_view[:3, 3], d.shape)
    control = _teapot_control()[patch]
    s, _, _ = _patch_eval(control, u, v)
    t = np.einsum("fk,fk->f", s - o, d) / np.einsum("fk,fk->f", d, d)
    for _ in range(NEWTON_STEPS):
        s, s_u, s_v = _patch_eval(control, u, v)
        f = s - o - t[:, None] * d
        jac = np.stack([s_u, s_v, -d], axis=2)  # (K, 3, 3), columns du, dv, dt
        ok = np.abs(np.linalg.det(jac)) > 1e-300
        step = np.zeros_like(f)
        step[ok] = np.linalg.solve(jac[ok], f[ok][..., None])[..., 0]
        u = np.clip(u - step[:, 0], -0.05, 1.05)
        v = np.clip(v - step[:, 1], -0.05, 1.05)
        t = t - step[:, 2]
    s, s_u, s_v = _patch_eval(control, u, v)
    residual = np.linalg.norm(s - o - t[:, None] * d, axis=1)
    n_obj = np.cross(s_v, s_u)  # out of the teapot with Newell's patch orientation
    length = np.linalg.norm(n_obj, axis=1)
    inside = (u >= -1e-9) & (u <= 1 + 1e-9) & (v >= -1e-9) & (v <= 1 + 1e-9)
    good = (residual < NEWTON_TOLERANCE) & inside & (length > 1e-6) & (t > 0)

    covered = np.zeros(height * width, dtype=bool)
    covered[pixel] = True
    valid = np.zeros(height * width, dtype=bool)
    valid[pixel[good]] = True
    p_eye = np.zeros((height * width, 3))
    p_eye[pixel] = s @ view_obj[:3, :3].T + view_obj[:3, 3]
    n_eye = np.zeros((height * width, 3))
    n = (n_obj / np.maximum(length, 1e-300)[:, None]) @ normal_matrix(view_obj).T
    n_eye[pixel] = n / np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    shape = (height, width)
    return (covered.reshape(shape), valid.reshape(shape), p_eye.reshape(height, width, 3),
            n_eye.reshape(height, width, 3))


def reference(scene: Scene, size: tuple[int, int],
              seed_tessellation: int = SEED_TESSELLATION) -> Reference:
    """The exact surface of the scene's one sphere or teapot, lit per pixel in float64."""
    ok, why = supports(scene)
    if not ok:
        raise ValueError(why)
    obj = scene.objects[0]
    rays = eye_rays(scene, size)
    if obj.mesh == "sphere":
        covered, valid, p_eye, n_eye = _sphere_hits(scene, obj, rays)
    else:
        covered, valid, p_eye, n_eye = _teapot_hits(scene, obj, rays, seed_tessellation)
    rgba = np.zeros(covered.shape + (4,))
    rgba[valid] = shade_points(scene, p_eye[valid], n_eye[valid])
    depth = np.where(covered, window_depth(scene, size, p_eye), 1.0)
    return Reference(rgba, covered, valid, np.where(valid[..., None], p_eye, 0.0),
                     np.where(valid[..., None], n_eye, 0.0), depth, obj.mesh)


def shade_points(scene: Scene, p_eye: np.ndarray, n_eye: np.ndarray) -> np.ndarray:
    """(N, 4) GL colour (clamped, before 8-bit rounding) of the scene's object's front
    material at eye-space points with unit normals, in the points' own float type."""
    obj = scene.objects[0]
    front, _ = lt.resolve_materials(obj)
    options = lt.LightingOptions.from_scene(scene)
    lit = lt.light(p_eye, n_eye, front, lt.eye_lights(scene) if scene.lighting else [],
                   scene.light_model, options)
    return lt.lit_color(lit, options.separate_specular)


def sphere_pixel_angle(scene: Scene, size: tuple[int, int]) -> float:
    """How far the normal turns from one pixel to the next at the centre of a sphere's
    image (radians): a highlight narrower than this is not resolved by the image."""
    obj = scene.objects[0]
    radius = float(obj.params.get("radius", 1.0)) * float(obj.scale[0])
    distance = float(np.linalg.norm(np.asarray(scene.camera.eye) - np.asarray(obj.translate)))
    pixel = 2.0 * distance * math.tan(math.radians(scene.camera.fov_y) / 2.0) / size[1]
    return pixel / radius
