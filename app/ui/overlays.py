"""Where the views' overlays go: the lights (a bulb for a point light, an arrow from the
scene's edge for a directional one, a spot's cone drawn to where it meets the scene) and,
for the wireframe and the normals, the segments in world space. Geometry only (numpy): the
overlays are drawn over a view's picture, never into it (panels/overlay_draw.py with imgui,
app/ui/geometry_layer.py with GL), so no renderer, difference or comparison ever sees them.

    p = Projector(scene.camera, (w, h))      the renderers' transforms for a w x h view
    p.pixels(points)                         world -> the view's pixels (x right, y down)
    light_glyphs(scene, (w, h))              one Glyph per enabled light
    scene_triangles(scene)                   every object's triangles in world space
    normal_segments(scene, "vertex" | "face", length)

A view's pixel coordinates are window coordinates with rows counted from the top: pixel
(i, j) covers [i, i + 1) x [j, j + 1), so a point maps to the screen by scaling alone.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from ..core.mesh import build_mesh
from ..core.model import Camera, Light, Object, Scene
from ..core.spaces import (
    clip_from_view,
    normal_matrix,
    normalize,
    transform_points,
    view_from_world,
    world_from_object,
)

CONE_RAYS = 40  # the footprint of a spot's cone: this many generators round its axis
CONE_LINES = 4  # of which this many are drawn from the apex
NEAR_W = 1e-4  # segments are clipped to w >= this before the divide (behind the eye: cut)
# A directional light's arrows: parallel, towards the camera's target (GL's direction points
# towards the light), from this far out to this far, as fractions of the eye's distance to
# the target (so they are in sight whatever the scene's size: a 7-unit floor put them
# off-screen as scene radii); ARROW_APART between the three arrows.
ARROW_FROM, ARROW_TO, ARROW_APART = 0.36, 0.14, 0.14


# --- The renderers' transforms -------------------------------------------------------------


class Projector:
    """The camera's gluLookAt and gluPerspective for a view of `size` pixels, as every
    renderer builds them (app/core/spaces.py), and the viewport with rows from the top."""

    def __init__(self, camera: Camera, size: tuple[int, int]):
        w, h = (max(int(size[0]), 1), max(int(size[1]), 1))
        self.size = (w, h)
        self.view = view_from_world(camera)
        self.clip = clip_from_view(camera, w / h)
        self.clip_from_world = self.clip @ self.view

    def homogeneous(self, points) -> np.ndarray:
        p = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        return np.concatenate([p, np.ones((len(p), 1))], axis=1) @ self.clip_from_world.T

    def from_clip(self, c: np.ndarray) -> np.ndarray:
        """(N, 4) clip coordinates (w > 0) -> (N, 2) pixels."""
        w, h = self.size
        ndc = c[:, :2] / c[:, 3:4]
        return np.stack([(ndc[:, 0] + 1.0) * w / 2.0, (1.0 - ndc[:, 1]) * h / 2.0], axis=1)

    def pixels(self, points) -> np.ndarray:
        """(N, 3) world points -> (N, 2) pixels; NaN for a point behind the eye."""
        c = self.homogeneous(points)
        out = np.full((len(c), 2), np.nan)
        ok = c[:, 3] > NEAR_W
        if ok.any():
            out[ok] = self.from_clip(c[ok])
        return out

    def polyline(self, points) -> list[np.ndarray]:
        """A world polyline as pixel polylines: the parts in front of the eye, each segment
        crossing the eye's plane cut where it crosses (w = NEAR_W)."""
        c = self.homogeneous(points)
        runs: list[list[np.ndarray]] = []
        current: list[np.ndarray] = []
        for k in range(len(c)):
            a_in = c[k, 3] > NEAR_W
            if k:
                prev = c[k - 1]
                p_in = prev[3] > NEAR_W
                if p_in != a_in:  # crosses: the point where w = NEAR_W
                    t = (NEAR_W - prev[3]) / (c[k, 3] - prev[3])
                    cut = prev + t * (c[k] - prev)
                    cut[3] = NEAR_W * 1.0001
                    current.append(cut)
                    if p_in:  # leaving the front: this run ends
                        runs.append(current)
                        current = []
            if a_in:
                current.append(c[k])
        if current:
            runs.append(current)
        return [self.from_clip(np.array(r)) for r in runs if len(r) >= 2]


# --- The scene's geometry in world space ---------------------------------------------------


@functools.lru_cache(maxsize=64)
def object_triangles(obj: Object) -> np.ndarray:
    """(T, 3, 3) the object's triangles in world space: the ones every renderer draws."""
    m = build_mesh(obj.mesh, obj.mesh_params)
    p = transform_points(world_from_object(obj), m.positions)
    return p[m.triangles]


def scene_triangles(scene: Scene) -> np.ndarray:
    return _triangles(scene.objects)


@functools.lru_cache(maxsize=16)
def _triangles(objects: tuple[Object, ...]) -> np.ndarray:
    parts = [object_triangles(o) for o in objects]
    return np.concatenate(parts) if parts else np.zeros((0, 3, 3))


def scene_bounds(scene: Scene) -> tuple[np.ndarray, float]:
    """The centre and radius of a sphere round the objects (their bounding box's)."""
    return _bounds(scene.objects)


@functools.lru_cache(maxsize=16)
def _bounds(objects: tuple[Object, ...]) -> tuple[np.ndarray, float]:
    t = _triangles(objects)
    if not len(t):
        return np.zeros(3), 1.0
    p = t.reshape(-1, 3)
    lo, hi = p.min(axis=0), p.max(axis=0)
    return (lo + hi) / 2.0, max(float(np.linalg.norm(hi - lo)) / 2.0, 1e-3)


@functools.lru_cache(maxsize=16)
def _spheres(objects: tuple[Object, ...]) -> tuple[np.ndarray, np.ndarray]:
    """Each triangle's centroid (T, 3) and the radius (T,) of a sphere round it about that."""
    t = _triangles(objects)
    c = t.mean(axis=1)
    return c, np.linalg.norm(t - c[:, None], axis=2).max(axis=1)


def in_cone(scene: Scene, apex: np.ndarray, axis: np.ndarray, half_angle: float
            ) -> np.ndarray:
    """The indices of the triangles that may meet a ray from `apex` within `half_angle`
    (radians) of the unit `axis`: those whose bounding sphere reaches into the cone."""
    c, r = _spheres(scene.objects)
    v = c - apex
    dist = np.linalg.norm(v, axis=1)
    cos_a = (v @ axis) / np.maximum(dist, 1e-12)
    angle = np.arccos(np.clip(cos_a, -1.0, 1.0))
    reach = np.arcsin(np.clip(r / np.maximum(dist, 1e-12), 0.0, 1.0))
    return np.nonzero((angle <= half_angle + reach + 1e-3) | (dist <= r))[0]


@functools.lru_cache(maxsize=16)
def _corners(objects: tuple[Object, ...]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Per triangle: v0 and the edges e1 = v1 - v0, e2 = v2 - v0 (T, 3) each."""
    t = _triangles(objects)
    return t[:, 0], t[:, 1] - t[:, 0], t[:, 2] - t[:, 0]


def ray_hits(origins: np.ndarray, dirs: np.ndarray, scene: Scene,
             among: np.ndarray | None = None) -> np.ndarray:
    """(R,) the nearest t > 0 at which each ray o + t d meets one of the scene's triangles
    (or of those `among` picks), either face; NaN where it meets none. Each triangle's
    bounding sphere is tested against each ray first (three matrix products), and
    Möller–Trumbore runs only on the (ray, triangle) pairs left: lesson 11's cone, 40 rays
    against 2112 triangles, is a millisecond or two."""
    o = np.asarray(origins, dtype=np.float64).reshape(-1, 3)
    d = normalize(np.asarray(dirs, dtype=np.float64).reshape(-1, 3))
    out = np.full(len(o), np.nan)
    c, r = _spheres(scene.objects)
    v0, e1, e2 = _corners(scene.objects)
    if among is not None:
        c, r, v0, e1, e2 = c[among], r[among], v0[among], e1[among], e2[among]
    if not len(c):
        return out
    along = d @ c.T - np.sum(o * d, axis=1)[:, None]  # (c - o) . d, (R, T)
    dist2 = (np.sum(c * c, axis=1)[None] - 2.0 * (o @ c.T) + np.sum(o * o, axis=1)[:, None]
             - along * along)
    ray, tri = np.nonzero((dist2 <= (r * r)[None] * 1.0001 + 1e-12) & (along > -r[None]))
    if not len(ray):
        return out
    dd, oo = d[ray], o[ray]
    a1, a2, base = e1[tri], e2[tri], v0[tri]
    pvec = np.cross(dd, a2)
    det = np.sum(pvec * a1, axis=1)
    ok = np.abs(det) > 1e-12
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    tvec = oo - base
    u = np.sum(tvec * pvec, axis=1) * inv
    qvec = np.cross(tvec, a1)
    v = np.sum(qvec * dd, axis=1) * inv
    t = np.sum(qvec * a2, axis=1) * inv
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > 1e-6)
    best = np.full(len(o), np.inf)
    np.minimum.at(best, ray[hit], t[hit])
    found = np.isfinite(best)
    out[found] = best[found]
    return out


def normal_segments(scene: Scene, which: str, length: float) -> np.ndarray:
    """(N, 2, 3) world-space segments `length` long along the normals the renderers use:
    "vertex" at each vertex (glNormal), "face" at each triangle's centroid (its winding)."""
    out = []
    for obj in scene.objects:
        m = build_mesh(obj.mesh, obj.mesh_params)
        world = world_from_object(obj)
        nm = normal_matrix(world)
        if which == "vertex":
            at, n = m.positions, m.normals
        else:
            at, n = m.positions[m.triangles].mean(axis=1), m.face_normals
            if np.linalg.det(world[:3, :3]) < 0:  # a mirroring transform turns the winding
                n = -n
        p = transform_points(world, at)
        nw = normalize(n @ nm.T)
        out.append(np.stack([p, p + length * nw], axis=1))
    return np.concatenate(out) if out else np.zeros((0, 2, 3))


# --- The lights' glyphs --------------------------------------------------------------------


@dataclass
class Glyph:
    """One light as the views draw it, in the view's pixels."""

    index: int  # GL_LIGHTi
    kind: str  # "point" | "directional" | "spot"
    anchor: np.ndarray | None  # where the light (or the arrow's tail) is; None: not in sight
    color: tuple[float, float, float]  # the light's diffuse colour, for the bulb
    lines: list[np.ndarray] = field(default_factory=list)  # open polylines (N, 2)
    loops: list[np.ndarray] = field(default_factory=list)  # closed polylines (the footprint)
    heads: list[np.ndarray] = field(default_factory=list)  # arrow heads: (3, 2) triangles
    world: np.ndarray | None = None  # the anchor in world space (the gizmo's origin)
    reach: float = 0.0  # a spot's axis: how far it goes before it meets the scene
    aim: np.ndarray | None = None  # a spot: where its axis meets the scene, in pixels


def _basis(axis: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors perpendicular to the unit `axis` and to each other."""
    helper = np.array([0.0, 1.0, 0.0]) if abs(axis[1]) < 0.9 else np.array([1.0, 0.0, 0.0])
    u = normalize(np.cross(axis, helper))
    return u, np.cross(axis, u)


def _arrow_frame(scene: Scene, light: Light) -> tuple[np.ndarray, np.ndarray, float]:
    """The camera's target, the unit direction towards the light, the eye's distance."""
    target = np.asarray(scene.camera.target, dtype=np.float64)
    dist = float(np.linalg.norm(np.asarray(scene.camera.eye, dtype=np.float64) - target))
    return target, normalize(np.asarray(light.direction, dtype=np.float64)), max(dist, 1e-3)


def arrow_tail(scene: Scene, light: Light) -> np.ndarray:
    """Where a directional light's middle arrow starts: out towards the light."""
    target, d, dist = _arrow_frame(scene, light)
    return target + d * dist * ARROW_FROM


def arrows(scene: Scene, light: Light) -> list[tuple[np.ndarray, np.ndarray]]:
    """A directional light's three parallel arrows (tail, tip) in world space, side by side
    across the view, pointing where the light goes (towards the target)."""
    target, d, dist = _arrow_frame(scene, light)
    eye = np.asarray(scene.camera.eye, dtype=np.float64)
    side = np.cross(d, normalize(eye - target))
    if float(np.linalg.norm(side)) < 1e-6:  # the light comes from the eye: any side
        side = np.cross(d, np.array([0.0, 1.0, 0.0]))
        if float(np.linalg.norm(side)) < 1e-6:
            side = np.array([1.0, 0.0, 0.0])
    side = normalize(side) * dist * ARROW_APART
    return [(target + k * side + d * dist * ARROW_FROM, target + k * side + d * dist * ARROW_TO)
            for k in (0, -1, 1)]


def spot_reach(scene: Scene, light: Light) -> float:
    """How far a spot's axis goes from the light before it meets the scene (the scene's
    far side when it meets nothing)."""
    return _reach(tuple(light.position), tuple(light.spot_direction), scene.objects)


def _shape(light: Light) -> tuple:
    """What a spot's cone depends on (its colours and exponent do not move it): the cones
    are kept by this, so a colour dragged casts no ray again."""
    return tuple(light.position), tuple(light.spot_direction), float(light.spot_cutoff)


@functools.lru_cache(maxsize=64)
def _reach(position: tuple, spot_direction: tuple, objects: tuple[Object, ...]) -> float:
    scene = Scene(lights=(), objects=objects)
    o = np.asarray(position, dtype=np.float64)
    d = normalize(np.asarray(spot_direction, dtype=np.float64))
    t = ray_hits(o[None], d[None], scene)[0]
    if math.isnan(t):
        centre, radius = scene_bounds(scene)
        t = float(np.linalg.norm(centre - o)) + radius
    return float(t)


def cone_footprint(scene: Scene, light: Light, rays: int = CONE_RAYS) -> np.ndarray:
    """(rays, 3) where the cone's surface (the cutoff angle round the spot's axis) meets
    the scene, generator by generator; one that meets nothing ends as far as the axis.
    Kept per light and objects: an orbit only projects it again."""
    return _footprint(_shape(light), scene.objects, rays)


@functools.lru_cache(maxsize=64)
def _footprint(shape: tuple, objects: tuple[Object, ...], rays: int) -> np.ndarray:
    position, spot_direction, cutoff = shape
    scene = Scene(lights=(), objects=objects)
    o = np.asarray(position, dtype=np.float64)
    axis = normalize(np.asarray(spot_direction, dtype=np.float64))
    u, v = _basis(axis)
    cut = math.radians(min(cutoff, 89.0))
    a = np.linspace(0.0, 2.0 * math.pi, rays, endpoint=False)[:, None]
    dirs = math.cos(cut) * axis + math.sin(cut) * (np.cos(a) * u + np.sin(a) * v)
    among = in_cone(scene, o, axis, cut)
    t = ray_hits(np.repeat(o[None], rays, axis=0), dirs, scene, among)
    reach = _reach(position, spot_direction, objects) / max(math.cos(cut), 0.05)
    t = np.where(np.isnan(t), reach, t)
    return o + dirs * t[:, None]


def light_glyphs(scene: Scene, size: tuple[int, int]) -> list[Glyph]:
    """A Glyph for each enabled light of `scene` in a view of `size` pixels."""
    p = Projector(scene.camera, size)
    out = []
    for i, light in enumerate(scene.lights):
        if not light.enabled:
            continue
        color = tuple(float(min(max(c, 0.0), 1.0)) for c in light.diffuse[:3])
        if light.type == "directional":
            shafts = arrows(scene, light)
            g = Glyph(i, "directional", None, color, world=shafts[0][0])
            for k, (tail, tip) in enumerate(shafts):
                g.lines += p.polyline([tail, tip])
                px = p.pixels([tail, tip])
                if np.isnan(px).any():
                    continue
                if k == 0:
                    g.anchor = px[0]
                head = _arrow_head(px[0], px[1])
                if head is not None:
                    g.heads.append(head)
            out.append(g)
            continue
        at = np.asarray(light.position, dtype=np.float64)
        anchor = p.pixels(at[None])[0]
        g = Glyph(i, light.type, None if np.isnan(anchor).any() else anchor, color, world=at)
        if light.type == "spot":
            axis = normalize(np.asarray(light.spot_direction, dtype=np.float64))
            g.reach = spot_reach(scene, light)
            g.lines = p.polyline([at, at + axis * g.reach])
            aim = p.pixels((at + axis * g.reach)[None])[0]
            g.aim = None if np.isnan(aim).any() else aim
            if light.has_cone:
                foot = cone_footprint(scene, light)
                step = len(foot) // CONE_LINES
                for k in range(0, len(foot), step):
                    g.lines += p.polyline([at, foot[k]])
                loop = p.polyline(np.concatenate([foot, foot[:1]]))
                g.loops = loop
        out.append(g)
    return out


def mouse_ray(p: Projector, xy) -> tuple[np.ndarray, np.ndarray]:
    """The world ray (origin on the near plane, unit direction) through view pixel `xy`."""
    w, h = p.size
    ndc = np.array([2.0 * xy[0] / w - 1.0, 1.0 - 2.0 * xy[1] / h])
    inv = np.linalg.inv(p.clip_from_world)
    a = inv @ np.array([ndc[0], ndc[1], -1.0, 1.0])
    b = inv @ np.array([ndc[0], ndc[1], 1.0, 1.0])
    a, b = a[:3] / a[3], b[:3] / b[3]
    return a, normalize(b - a)


def aimed_at(scene: Scene, size, xy, light: Light) -> tuple[float, float, float] | None:
    """The spot direction that points `light`'s axis at what is under view pixel `xy`: the
    scene's surface there, or, over the background, the plane through the axis's present
    end facing the eye. Its length is the old direction's. None when the pixel is the
    light's own place (no direction)."""
    p = Projector(scene.camera, size)
    o, d = mouse_ray(p, xy)
    t = ray_hits(o[None], d[None], scene)[0]
    at = np.asarray(light.position, dtype=np.float64)
    if math.isnan(t):
        old = at + normalize(np.asarray(light.spot_direction, float)) * spot_reach(scene, light)
        n = -normalize(np.asarray(scene.camera.target, float) - np.asarray(scene.camera.eye,
                                                                              float))
        denom = float(np.dot(d, n))
        if abs(denom) < 1e-9:
            return None
        t = float(np.dot(old - o, n)) / denom
    target = o + d * t
    v = target - at
    n = float(np.linalg.norm(v))
    if n < 1e-9:
        return None
    length = float(np.linalg.norm(light.spot_direction)) or 1.0
    return tuple(float(c) * length / n for c in v)  # type: ignore[return-value]


def _arrow_head(tail: np.ndarray, tip: np.ndarray, size: float = 10.0) -> np.ndarray | None:
    """The arrow head's triangle at `tip`, `size` pixels long (None when the arrow is seen
    end on: it points at or away from the eye)."""
    d = tip - tail
    n = float(np.hypot(*d))
    if n < 1.0:
        return None
    d = d / n
    side = np.array([-d[1], d[0]])
    base = tip - d * size
    return np.array([tip, base + side * size * 0.45, base - side * size * 0.45])
