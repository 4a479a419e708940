r"""Error against run time for one scene: flat, Gouraud and Phong shading at several
tessellations, each against the scene's exact reference (exact_scene.py), each timed on
the gpu and the cpu renderer. The viewer's accuracy panel, `argitasuna accuracy` and
`argitasuna report`'s shading study all measure with this module.

    plan(scene)                   the points to measure: (shading, resolution), the
                                  scene's own first
    m = Measurer()                a gpu renderer (if there is one) and the caches
    ref = m.reference(scene, size)
    point = m.measure(with_point(scene, key), size, ref)
    result = run(scene, size)     all of it at once (the command, the tests)

The tessellations. Every parametric mesh (sphere, icosphere, torus, plane, cube, teapot)
is re-tessellated on one ladder, level L = 0, 1, ...: sphere and torus 8 * 2^L segments
and half as many rings, icosphere L + 1 subdivisions, plane and cube 2^L divisions,
teapot 2 * 2^L. A level is the same for every object of the scene, so the ladder does
not depend on the scene's own tessellation, which is measured as a point of its own where
it is not on the ladder; a point picked in the panel thus changes only which point is
the scene's. Levels over LEVEL_TRIANGLES triangles are left out. An OBJ file (and the
one-triangle mesh) keeps its own resolution at every level.

The error of a point: |image - reference| over R, G, B in 8-bit units (1/255), on the
pixels where the image and the reference show the same object, a 1-pixel band around
either's silhouettes and depth jumps left out (report's rule, object by object): the
largest, the 99th percentile of each pixel's largest channel, and the RMS. Time: the gpu
renderer's `time_frame` (draw + finish, median after warm-up), the cpu renderer's median
geometry pass plus its median shade, exact float64 coverage (no Mesa snapping) as report
measures; the gpu image's objects are found by the cpu geometry pass with Mesa's coverage,
which is llvmpipe's pixel for pixel (tests/cpu/test_mesa_coverage.py).
"""

from __future__ import annotations

import csv
import functools
import inspect
import io
import json
import math
import statistics
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace

import numpy as np

from ..core.mesh import MESHES, build_mesh
from ..core.model import Scene
from ..core.output import atomic_write, atomic_write_text
from ..cpu.geometry import build_geometry, geometry_key, layer_ids, top_ids
from ..cpu.shading import shade
from .exact_scene import SceneReference, scene_reference
from .metrics import silhouette_band

SHADINGS = ("flat", "gouraud", "phong")
RENDERERS = ("gpu", "cpu")
ERRORS = ("p99", "max")  # what the plot and the front put on the error axis
MAX_LEVEL = 6
LEVEL_TRIANGLES = 200_000  # a level with more triangles than this (the scene) is left out

# mesh -> the parameters that set its tessellation, and the ladder's value at level L
RESOLUTION: dict[str, tuple[str, ...]] = {
    "sphere": ("segments", "rings"), "torus": ("segments", "rings"),
    "icosphere": ("subdivisions",), "plane": ("divisions",), "cube": ("divisions",),
    "teapot": ("tessellation",),
}
_LADDER: dict[str, Callable[[int], tuple[int, ...]]] = {
    "sphere": lambda L: (8 << L, 4 << L), "torus": lambda L: (8 << L, 4 << L),
    "icosphere": lambda L: (L + 1,), "plane": lambda L: (1 << L,), "cube": lambda L: (1 << L,),
    "teapot": lambda L: (2 << L,),
}

Resolution = tuple[tuple[tuple[str, int], ...], ...]  # per object: its tessellation params
Key = tuple[str, Resolution]  # (shading, resolution): one point


# --- Tessellations ----------------------------------------------------------------------------


@functools.cache
def _builder_defaults(mesh: str) -> tuple:
    builder, _ = MESHES[mesh]
    return tuple((k, p.default) for k, p in inspect.signature(builder).parameters.items())


def _defaults(mesh: str) -> dict[str, int]:
    """The mesh builder's parameters and their defaults (inspect is slow: cached)."""
    return dict(_builder_defaults(mesh))


def parametric(mesh: str) -> bool:
    return mesh in RESOLUTION


def resolution(scene: Scene) -> Resolution:
    """The scene's own tessellation: per object, its tessellation parameters (the mesh's
    defaults filled in), () for an object that has none."""
    out = []
    for obj in scene.objects:
        if not parametric(obj.mesh):
            out.append(())
            continue
        params, defaults = obj.params, _defaults(obj.mesh)
        out.append(tuple((k, int(params.get(k, defaults[k]))) for k in RESOLUTION[obj.mesh]))
    return tuple(out)


def level_resolution(scene: Scene, level: int) -> Resolution:
    return tuple(tuple(zip(RESOLUTION[o.mesh], _LADDER[o.mesh](level), strict=True))
                 if parametric(o.mesh) else () for o in scene.objects)


def with_resolution(scene: Scene, res: Resolution) -> Scene:
    objects = []
    for obj, params in zip(scene.objects, res, strict=True):
        if params:
            p = obj.params
            p.update(params)
            obj = replace(obj, mesh_params=tuple(sorted(p.items())))
        objects.append(obj)
    return replace(scene, objects=tuple(objects))


def with_point(scene: Scene, key: Key) -> Scene:
    """The scene drawn with that point's shading and tessellation (what a click in the
    panel puts in the views)."""
    shading, res = key
    return with_resolution(replace(scene, shading=replace(scene.shading, model=shading)), res)


def family(scene: Scene) -> Scene:
    """What the points of a scene depend on: the scene without its shading model and its
    tessellations. Two scenes of one family share every point (the cache's key)."""
    objects = []
    for obj in scene.objects:
        if parametric(obj.mesh):
            keep = tuple((k, v) for k, v in obj.mesh_params if k not in RESOLUTION[obj.mesh])
            obj = replace(obj, mesh_params=keep)
        objects.append(obj)
    return replace(scene, shading=replace(scene.shading, model="phong"),
                   objects=tuple(objects))


def _mesh_triangles(mesh: str, p: dict) -> int:
    if mesh == "sphere":
        return 2 * p["segments"] * (p["rings"] - 1)
    if mesh == "icosphere":
        return 20 * 4 ** p["subdivisions"]
    if mesh == "torus":
        return 2 * p["segments"] * p["rings"]
    if mesh in ("plane", "cube"):
        return (2 if mesh == "plane" else 12) * p["divisions"] ** 2
    if mesh == "teapot":
        t = p["tessellation"]
        return 52 if t == 1 else 64 * t * t - 8 * t
    return 0


def _triangles(scene: Scene, res: Resolution | None = None) -> int:
    """Triangles the scene draws with `res` (None: its own tessellation)."""
    total = 0
    for k, obj in enumerate(scene.objects):
        if parametric(obj.mesh):
            p = _defaults(obj.mesh)
            p.update(obj.params)
            if res is not None:
                p.update(res[k])
            total += _mesh_triangles(obj.mesh, p)
        elif obj.mesh in MESHES:
            total += 1  # the one triangle
        else:
            total += len(build_mesh(obj.mesh, obj.mesh_params).triangles)  # (cached)
    return total


def triangle_count(scene: Scene) -> int:
    """Triangles the scene draws (procedural meshes counted, OBJ files read)."""
    return _triangles(scene)


def scene_levels(scene: Scene) -> list[int]:
    """The ladder's levels for this scene (none without a parametric mesh)."""
    if not any(parametric(o.mesh) for o in scene.objects):
        return []
    return [L for L in range(MAX_LEVEL + 1)
            if _triangles(scene, level_resolution(scene, L)) <= LEVEL_TRIANGLES]


def plan(scene: Scene) -> list[Key]:
    """The points of the scene, in the order they are measured: the scene's own method
    and tessellation first (its mark is on the plot first), the other two methods at its
    tessellation, then the ladder from the coarsest level up."""
    own_res = resolution(scene)
    keys: list[Key] = [(scene.shading.model, own_res)]
    keys += [(s, own_res) for s in SHADINGS if s != scene.shading.model]
    for level in scene_levels(scene):
        res = level_resolution(scene, level)
        keys += [(s, res) for s in SHADINGS if (s, res) not in keys]
    return keys


def finest_resolution(scene: Scene) -> Resolution:
    """The ladder's finest level (the scene's own tessellation where it has no ladder): one
    for every scene of a family, as the reference it gives must be."""
    levels = scene_levels(scene)
    return level_resolution(scene, levels[-1]) if levels else resolution(scene)


def finest_phong(scene: Scene) -> Scene:
    """Phong shading at the finest tessellation the plan has: the reference of a scene
    without exact surfaces."""
    return with_point(scene, ("phong", finest_resolution(scene)))


_SHORT = {"sphere": "{segments}×{rings}", "torus": "{segments}×{rings}",
          "icosphere": "n={subdivisions}", "plane": "d={divisions}", "cube": "d={divisions}",
          "teapot": "t={tessellation}"}


def label(scene: Scene, res: Resolution) -> str:
    """The tessellation as the plot writes it: "48×24"; "lurzorua d=24, bola 32×16" for
    several parametric objects; "—" for a scene with none (an OBJ at its own)."""
    parts = [(obj.name or obj.mesh, _SHORT[obj.mesh].format(**dict(params)))
             for obj, params in zip(scene.objects, res, strict=True) if params]
    if not parts:
        return "—"
    if len(parts) == 1:
        return parts[0][1]
    return ", ".join(f"{name} {text}" for name, text in parts)


# --- Errors against the reference -------------------------------------------------------------


def comparison_mask(ref: SceneReference, ids: np.ndarray) -> np.ndarray:
    """Pixels compared: the reference knows the colour, the image shows the same object
    there, and both are at least a pixel away from a silhouette or depth jump."""
    band = silhouette_band(ref.object_ids, ref.depth)
    band |= silhouette_band(ids)
    return ref.valid & (ids == ref.object_ids) & ~band


def errors(ref: SceneReference, rgb: np.ndarray, ids: np.ndarray
           ) -> tuple[float, float, float, int]:
    """(max, 99th percentile, RMS, pixels) of an image's RGB against the reference, in
    1/255. `rgb`: (H, W, >= 3) uint8 or float in [0, 1]; `ids`: the object shown at each
    pixel (-1: none). The percentile is over each pixel's largest channel error."""
    if rgb.dtype == np.uint8:
        rgb = rgb[..., :3].astype(np.float64) / 255.0
    else:
        rgb = rgb[..., :3].astype(np.float64)
    mask = comparison_mask(ref, ids)
    if not mask.any():
        return math.nan, math.nan, math.nan, 0
    diff = np.abs(rgb[mask] - ref.rgba[mask][:, :3]) * 255.0
    if not np.isfinite(diff).all():
        return math.inf, math.inf, math.inf, int(mask.sum())
    return (float(diff.max()), float(np.percentile(diff.max(axis=1), 99.0)),
            float(np.sqrt(np.mean(diff * diff))), int(mask.sum()))


def frame_ids(geo) -> np.ndarray:
    """(H, W) the object on top at each pixel of a geometry pass (-1: none)."""
    return top_ids(*layer_ids(geo))[0]


# --- Timing -----------------------------------------------------------------------------------


def timed(fn: Callable[[], object], repeats: int, warmup: int = 1,
          best: bool = False) -> tuple[float, float]:
    """(median, spread) of fn()'s wall time after `warmup` untimed calls; spread is the
    interquartile range over the median (0 for fewer than 4 samples). `best`: the fastest
    sample instead of the median."""
    for _ in range(warmup):
        fn()
    times = []
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return (min(times) if best else statistics.median(times)), _spread(times)


def _spread(times: list[float]) -> float:
    if len(times) < 4:
        return 0.0
    q = statistics.quantiles(times, n=4)
    return (q[2] - q[0]) / statistics.median(times)


def gpu_timed(gpu, scene: Scene, size, repeats: int, rounds: int = 3,
              best: bool = False) -> tuple[float, float]:
    """GpuRenderer.time_frame `rounds` times (each a median of `repeats` after warm-up):
    (median of the medians, their (max - min) / median), a measure of the machine's noise.
    `best`: the fastest of the medians instead."""
    medians = [gpu.time_frame(scene, size, repeats=repeats) for _ in range(rounds)]
    mid = statistics.median(medians)
    spread = (max(medians) - min(medians)) / mid if rounds > 1 else 0.0
    return (min(medians) if best else mid), spread


@dataclass(frozen=True)
class Timing:
    """How many samples a time is made of. `best`: the fastest (round of the gpu, sample
    of the cpu) rather than the median: the viewer's worker runs at idle priority, so any
    other work on the machine pre-empts it and inflates some samples, never shortens one;
    report, which has the machine to itself, takes medians."""

    gpu_repeats: int = 5
    gpu_rounds: int = 1
    cpu_repeats: int = 3
    best: bool = False


PANEL_TIMING = Timing(gpu_repeats=3, gpu_rounds=3, cpu_repeats=3, best=True)


# --- Points -----------------------------------------------------------------------------------


@dataclass(frozen=True)
class Measure:
    """One renderer's image of one point: its errors (1/255) and its time (s)."""

    error_max: float
    error_p99: float
    error_rms: float
    pixels: int
    seconds: float
    spread: float = 0.0
    geometry_s: float = math.nan  # cpu: the geometry pass
    shade_s: float = math.nan  # cpu: the shade

    def error(self, which: str) -> float:
        return self.error_p99 if which == "p99" else self.error_max


@dataclass(frozen=True)
class Point:
    shading: str
    resolution: Resolution
    label: str  # the tessellation, as the plot writes it
    triangles: int
    gpu: Measure | None
    cpu: Measure | None

    @property
    def key(self) -> Key:
        return (self.shading, self.resolution)

    def on(self, renderer: str) -> Measure | None:
        return self.gpu if renderer == "gpu" else self.cpu


@dataclass(frozen=True)
class ReferenceInfo:
    """What the points were measured against (the panel's first line)."""

    exact: bool
    why: str = ""  # "obj", "mesh", "blend", "depth"
    detail: str = ""
    finest: str = ""  # not exact: the tessellation of the Phong image used instead
    seconds: float = 0.0


def make_gpu(notes: list[str] | None = None):
    """A gpu renderer, or None where GL cannot be had (the cpu rows still stand)."""
    try:
        from ..gpu.renderer import GpuRenderer  # noqa: PLC0415  (GL: moderngl, when asked for)

        return GpuRenderer()
    except Exception as exc:  # no EGL / no Mesa here
        if notes is not None:
            notes.append(f"gpu renderer unavailable ({exc}); gpu rows left out")
        return None


class Measurer:
    """Measures points, keeping the reference of the last family and the last geometry
    passes (a tessellation's pass serves its three methods and its timing is taken once)."""

    GEOMETRIES = 3

    def __init__(self, gpu="auto", timing: Timing | None = None, cpu: bool = True):
        self.notes: list[str] = []
        self.gpu = make_gpu(self.notes) if gpu == "auto" else gpu
        self.cpu = cpu
        self.timing = timing or Timing()
        self._ref_key: tuple | None = None
        self._ref: SceneReference | None = None
        self._ref_info: ReferenceInfo | None = None
        self._geometries: dict[tuple, tuple] = {}

    def reference(self, scene: Scene, size: tuple[int, int]) -> SceneReference:
        key = (family(scene), tuple(size))
        if key != self._ref_key:
            t0 = time.perf_counter()
            self._ref = scene_reference(scene, tuple(size), finest_phong)
            finest = "" if self._ref.exact else label(scene, finest_resolution(scene))
            self._ref_info = ReferenceInfo(self._ref.exact, self._ref.why, self._ref.detail,
                                           finest, time.perf_counter() - t0)
            self._ref_key = key
        return self._ref

    def reference_info(self, scene: Scene, size: tuple[int, int]) -> ReferenceInfo:
        self.reference(scene, size)
        return self._ref_info

    def geometry(self, scene: Scene, size, snap: bool, time_it: bool = False):
        """(pass, median seconds, spread) of the cpu geometry pass; timed once per pass."""
        key = (geometry_key(scene, size, "edge", snap), snap)
        got = self._geometries.get(key)
        if got is None or (time_it and math.isnan(got[1])):
            geo = got[0] if got is not None else build_geometry(scene, size, snap=snap)
            seconds, spread = (timed(lambda: build_geometry(scene, size, snap=snap),
                                     self.timing.cpu_repeats, warmup=0, best=self.timing.best)
                               if time_it else (math.nan, math.nan))
            got = (geo, seconds, spread)
            self._geometries.pop(key, None)
            self._geometries[key] = got
            while len(self._geometries) > self.GEOMETRIES:
                self._geometries.pop(next(iter(self._geometries)))
        return got

    def measure_gpu(self, scene: Scene, size, ref: SceneReference) -> Measure | None:
        if self.gpu is None:
            return None
        image = self.gpu.render(scene, size).rgba8
        ids = frame_ids(self.geometry(scene, size, snap=True)[0])
        seconds, spread = gpu_timed(self.gpu, scene, size, self.timing.gpu_repeats,
                                    self.timing.gpu_rounds, self.timing.best)
        e_max, e_p99, e_rms, px = errors(ref, image, ids)
        return Measure(e_max, e_p99, e_rms, px, seconds, spread)

    def measure_cpu(self, scene: Scene, size, ref: SceneReference) -> Measure | None:
        if not self.cpu:
            return None
        geo, geo_s, geo_spread = self.geometry(scene, size, snap=False, time_it=True)
        with np.errstate(all="ignore"):
            image = shade(scene, geo)
            shade_s, spread = timed(lambda: shade(scene, geo), self.timing.cpu_repeats,
                                    best=self.timing.best)
        e_max, e_p99, e_rms, px = errors(ref, image, frame_ids(geo))
        return Measure(e_max, e_p99, e_rms, px, geo_s + shade_s, max(spread, geo_spread),
                       geo_s, shade_s)

    def measure(self, scene: Scene, size, ref: SceneReference, name: str | None = None
                ) -> Point:
        """The point `scene` is (its shading model and tessellation as they are)."""
        size = (int(size[0]), int(size[1]))
        res = resolution(scene)
        return Point(scene.shading.model, res, name if name is not None else label(scene, res),
                     triangle_count(scene), self.measure_gpu(scene, size, ref),
                     self.measure_cpu(scene, size, ref))

    def close(self) -> None:
        if self.gpu is not None:
            self.gpu.release()
            self.gpu = None
        self._geometries.clear()
        self._ref = self._ref_key = None


# --- Pareto fronts ----------------------------------------------------------------------------

PARETO_TOLERANCE = 0.03  # errors within 3% count as equal
PARETO_TIME_TOLERANCE = 0.10  # and times within 10%: below this machine's timing noise


def pareto_front(points: list[tuple[float, float]], tolerance: float = PARETO_TOLERANCE,
                 time_tolerance: float = PARETO_TIME_TOLERANCE) -> list[int]:
    """Indices of the points (time, error) no other point dominates, fastest first. q
    dominates p when it is clearly more accurate and not clearly slower, or clearly faster
    and not clearly less accurate ("clearly": beyond the tolerances, relative); of points
    equal within both tolerances only the faster is kept."""
    def dominates(q, p) -> bool:
        (tq, eq), (tp, ep) = q, p
        better_e = eq * (1.0 + tolerance) < ep
        better_t = tq * (1.0 + time_tolerance) < tp
        no_worse_e = eq <= ep * (1.0 + tolerance)
        no_worse_t = tq <= tp * (1.0 + time_tolerance)
        return (better_e and no_worse_t) or (better_t and no_worse_e)

    finite = [i for i, (t, e) in enumerate(points) if math.isfinite(t) and math.isfinite(e)]
    front = [i for i in finite
             if not any(dominates(points[j], points[i]) for j in finite if j != i)]
    front.sort(key=lambda i: (points[i][0], points[i][1]))
    kept: list[int] = []
    for i in front:
        t, e = points[i]
        if not any(abs(points[k][1] - e) <= tolerance * max(e, points[k][1])
                   and t <= points[k][0] * (1.0 + time_tolerance) for k in kept):
            kept.append(i)
    return kept


def front(points: list[Point], renderer: str = "gpu", error: str = "p99") -> list[Point]:
    """The points on the Pareto front of (time, error) on one renderer, fastest first."""
    have = [p for p in points if p.on(renderer) is not None]
    pts = [(p.on(renderer).seconds, p.on(renderer).error(error)) for p in have]
    return [have[i] for i in pareto_front(pts)]


# --- A whole run (the command, the tests) -----------------------------------------------------


@dataclass
class Result:
    scene: Scene  # the scene as given (its own point is plan(scene)[0])
    size: tuple[int, int]
    reference: ReferenceInfo
    points: list[Point] = field(default_factory=list)
    seconds: float = 0.0
    notes: list[str] = field(default_factory=list)

    @property
    def own(self) -> Point | None:
        key = plan(self.scene)[0]
        return next((p for p in self.points if p.key == key), None)


def run(scene: Scene, size: tuple[int, int], measurer: Measurer | None = None,
        progress: Callable[[int, int, Point], None] | None = None,
        cancelled: Callable[[], bool] = lambda: False) -> Result:
    """Every point of `plan(scene)` at `size`, against the scene's reference."""
    t0 = time.perf_counter()
    own = measurer is None
    m = measurer or Measurer()
    try:
        size = (int(size[0]), int(size[1]))
        ref = m.reference(scene, size)
        result = Result(scene, size, m.reference_info(scene, size), notes=list(m.notes))
        keys = plan(scene)
        for k, key in enumerate(keys):
            if cancelled():
                break
            point = m.measure(with_point(scene, key), size, ref)
            result.points.append(point)
            if progress is not None:
                progress(k + 1, len(keys), point)
        result.seconds = time.perf_counter() - t0
        return result
    finally:
        if own:
            m.close()


def fewest_triangles(points: list[Point], shading: str, target: float,
                     renderer: str = "cpu", error: str = "p99") -> Point | None:
    """The point of `shading` with the fewest triangles whose error is at most `target`."""
    ok = [p for p in points if p.shading == shading and p.on(renderer) is not None
          and p.on(renderer).error(error) <= target]
    return min(ok, key=lambda p: p.triangles, default=None)


# --- Writing it out ---------------------------------------------------------------------------

FIELDS = ("shading", "tessellation", "triangles", "renderer", "error_max", "error_p99",
          "error_rms", "pixels", "time_s", "geometry_s", "shade_s", "time_spread", "own",
          "pareto")


def rows(result: Result, error: str = "p99") -> list[dict]:
    """One row per point and renderer; `pareto` is the front of (time, `error`)."""
    own = plan(result.scene)[0]
    out = []
    for renderer in RENDERERS:
        on_front = {p.key for p in front(result.points, renderer, error)}
        for p in result.points:
            m = p.on(renderer)
            if m is None:
                continue
            out.append({"shading": p.shading, "tessellation": p.label,
                        "triangles": p.triangles, "renderer": renderer,
                        "error_max": m.error_max, "error_p99": m.error_p99,
                        "error_rms": m.error_rms, "pixels": m.pixels, "time_s": m.seconds,
                        "geometry_s": m.geometry_s, "shade_s": m.shade_s,
                        "time_spread": m.spread, "own": "yes" if p.key == own else "",
                        "pareto": "yes" if p.key in on_front else ""})
    return out


def _csv_value(v):
    if isinstance(v, float):
        return "" if math.isnan(v) else f"{v:.6g}"
    return v


def write_csv(result: Result, path) -> None:
    text = io.StringIO(newline="")
    w = csv.DictWriter(text, fieldnames=FIELDS)
    w.writeheader()
    for r in rows(result):
        w.writerow({k: _csv_value(r[k]) for k in FIELDS})
    atomic_write_text(path, text.getvalue())


def _finite(x: float):
    return x if isinstance(x, float) and math.isfinite(x) else None


def as_json(result: Result, title: str = "") -> str:
    def measure(m: Measure | None):
        return None if m is None else {k: _finite(v) if isinstance(v, float) else v
                                       for k, v in asdict(m).items()}

    own = plan(result.scene)[0]
    return json.dumps({
        "lesson": title, "size": list(result.size),
        "reference": asdict(result.reference),
        "points": [{"shading": p.shading, "tessellation": p.label, "triangles": p.triangles,
                    "own": p.key == own, "gpu": measure(p.gpu), "cpu": measure(p.cpu)}
                   for p in result.points],
        "front": {f"{r}_{e}": [f"{p.shading} {p.label}" for p in front(result.points, r, e)]
                  for r in RENDERERS for e in ERRORS},
        "seconds": result.seconds,
    }, indent=2, ensure_ascii=False)


COLORS = {"flat": "#8c8c8c", "gouraud": "#1f77b4", "phong": "#d62728"}


def display_error(e: float) -> float:
    """An error as a log axis can show it: 0 (the reference itself) at 0.01/255."""
    return max(e, 0.01)


def plot(result: Result, path, title: str = "") -> None:
    """error (99th percentile, max) against time, gpu and cpu, with the fronts: 2 x 2."""
    import matplotlib  # noqa: PLC0415  (0.8 s; its Agg backend chosen before pyplot)

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt  # noqa: PLC0415

    renderers = [r for r in RENDERERS if any(p.on(r) for p in result.points)]
    fig, axes = plt.subplots(2, max(1, len(renderers)), figsize=(6.2 * len(renderers), 9),
                             squeeze=False)
    own = plan(result.scene)[0]
    for col, renderer in enumerate(renderers):
        for row, error in enumerate(ERRORS):
            ax = axes[row][col]
            for s in SHADINGS:
                pts = [p for p in result.points if p.shading == s and p.on(renderer)]
                xs = [1e3 * p.on(renderer).seconds for p in pts]
                ys = [display_error(p.on(renderer).error(error)) for p in pts]
                ax.scatter(xs, ys, c=COLORS[s], s=30, label=s, zorder=3)
                for p, x, y in zip(pts, xs, ys, strict=True):
                    ax.annotate(p.label, (x, y), textcoords="offset points", xytext=(3, 3),
                                fontsize=6, color=COLORS[s])
            fr = front(result.points, renderer, error)
            if fr:
                ax.step([1e3 * p.on(renderer).seconds for p in fr],
                        [display_error(p.on(renderer).error(error)) for p in fr],
                        where="post", color="k", lw=1.0, alpha=0.7, label="Pareto front")
            mine = next((p for p in result.points if p.key == own and p.on(renderer)), None)
            if mine is not None:
                ax.scatter([1e3 * mine.on(renderer).seconds],
                           [display_error(mine.on(renderer).error(error))], s=180,
                           facecolors="none", edgecolors="#2ca02c", linewidths=2,
                           label="this scene", zorder=4)
            ax.axhline(0.5, color="0.6", ls=":", lw=1)
            ax.set_xscale("log")
            ax.set_yscale("log")
            ax.set_xlabel(f"{renderer} time per frame (ms)")
            ax.set_ylabel(("99th percentile" if error == "p99" else "largest")
                          + " error (1/255)")
            ax.grid(True, which="both", alpha=0.25)
            if row == 0 and col == 0:
                ax.legend(fontsize=7)
    ref = result.reference
    how = ("exact surfaces (ray cast)" if ref.exact else
           f"no exact surface ({ref.why}: {ref.detail}): the finest Phong image, {ref.finest}")
    w, h = result.size
    fig.suptitle(f"{title} · {w}x{h} · reference: {how}", fontsize=9)
    fig.tight_layout(rect=(0, 0, 1, 0.97))
    atomic_write(path, lambda fh: fig.savefig(fh, format="png", dpi=100))
    plt.close(fig)


def _ms(seconds: float) -> str:
    ms = 1e3 * seconds
    return f"{ms:.3g} ms" if ms < 100 else f"{ms:.0f} ms"


def describe(p: Point, renderer: str) -> str:
    m = p.on(renderer)
    return (f"{p.shading} {p.label} ({p.triangles} triangles): p99 {m.error_p99:.2f}/255, "
            f"max {m.error_max:.1f}/255, {_ms(m.seconds)}")


def front_lines(result: Result, error: str = "p99") -> list[str]:
    """What the command prints: the scene's own point and each renderer's front."""
    ref = result.reference
    finest = "its own resolution" if ref.finest == "—" else ref.finest
    out = [("reference: the exact surfaces, ray cast" if ref.exact else
            f"reference: no exact surface ({ref.why}: {ref.detail}); the finest Phong "
            f"image ({finest}) is used instead, so it has no error by construction")]
    mine = result.own
    for renderer in RENDERERS:
        fr = front(result.points, renderer, error)
        if not fr:
            continue
        if mine is not None and mine.on(renderer) is not None:
            out.append(f"{renderer}: this scene is {describe(mine, renderer)}"
                       + (" (on the front)" if mine in fr else ""))
        out.append(f"{renderer} Pareto front ({error} error against time), fastest first:")
        out += [f"  {describe(p, renderer)}" for p in fr]
    return out
