r"""Error against run time: every shading method measured against the exact surface.

    rows = run_report(Config())            # or quick_config() for tests
    write_report(rows, out_dir, config)    # report.csv, report.md, report.png, stepping.png

Four studies, in one run on one machine:

- shading: flat, Gouraud and Phong shading of a sphere (segments 8..512, rings =
  segments / 2) and of the Utah teapot (tessellation 2..64), on the gpu renderer (GLSL on
  llvmpipe, float32) and on the cpu renderer (numpy, float64), at a low and a high
  shininess. Error: the 8-bit image against app/analysis/exact.py's float64 reference, in
  1/255 units, on the pixels both cover, a 1-pixel band around silhouettes and depth jumps
  left out. Time: gpu `time_frame` (draw + ctx.finish(), median after warm-up); cpu the
  median geometry pass (transform, clip, rasterize, depth) plus the median shade.
- precision: per-pixel Phong shading of the sphere by the cpu path (the geometry pass's
  fragments, then interpolation, renormalization and app/core/lighting.py's equation) in
  float16, float32 and float64; error of the float result (no 8-bit rounding).
- arithmetic: the exact surface points and normals themselves lit in float16 / float32
  against float64, at shininess 8, 128 and 1e4 (beyond GL's 128): the arithmetic alone.
- stepping: the lecture's incremental scanline form I_{x+1} = I_x + dI (raster.py's
  `span_incremental`) against direct evaluation, over spans of 10 to 10 000 pixels, in each
  float type; the error of I itself and of a Blinn highlight lit from normals stepped so.
"""

from __future__ import annotations

import csv
import io
import math
import os
import platform
import statistics
import sys
import time
from collections.abc import Callable, Iterable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from ..core import lighting as lt
from ..core.model import Camera, Light, LightModel, Material, Object, Scene, Shading
from ..core.output import atomic_write, atomic_write_text
from ..cpu.geometry import interpolate
from ..cpu.raster import span_incremental
from . import accuracy, exact
from .accuracy import pareto_front, timed
from .exact_scene import SceneReference, scene_reference, single_object

# --- What is measured --------------------------------------------------------------------------

DTYPES = ("float16", "float32", "float64")
SHADINGS = ("flat", "gouraud", "phong")
MATERIAL = Material(ambient=(0.2, 0.2, 0.2, 1.0), diffuse=(0.5, 0.32, 0.18, 1.0),
                    specular=(0.45, 0.45, 0.45, 1.0), shininess=8.0)
LIGHT = Light(direction=(1.0, 1.0, 2.0))  # towards the light, world space; white
SPHERE_CAMERA = Camera(eye=(0.0, 0.0, 3.2), fov_y=45.0, near=0.5, far=20.0)
TEAPOT_CAMERA = Camera(eye=(0.0, 1.0, 2.5), target=(0.0, 0.45, 0.0), fov_y=45.0, near=0.5,
                       far=20.0)


@dataclass(frozen=True)
class Config:
    size: tuple[int, int] = (256, 256)
    sphere_segments: tuple[int, ...] = (8, 16, 32, 64, 128, 256, 512)
    teapot_tessellations: tuple[int, ...] = (2, 4, 8, 16, 32, 64)
    shininess: tuple[float, ...] = (8.0, 128.0)
    shadings: tuple[str, ...] = SHADINGS
    renderers: tuple[str, ...] = ("gpu", "cpu")
    precision_segments: tuple[int, ...] = (16, 64, 256)
    dtypes: tuple[str, ...] = DTYPES
    numeric_shininess: tuple[float, ...] = (8.0, 128.0, 1e4)
    spans: tuple[int, ...] = (10, 30, 100, 300, 1000, 3000, 10000)
    span_trials: int = 16
    gpu_repeats: int = 15
    gpu_rounds: int = 5
    cpu_repeats: int = 5
    quick: bool = False


def quick_config() -> Config:
    """A reduced run for tests: 64x64, three sphere and two teapot tessellations."""
    return Config(size=(64, 64), sphere_segments=(8, 32, 128), teapot_tessellations=(2, 8),
                  precision_segments=(32,), spans=(10, 100, 1000, 10000), span_trials=4,
                  gpu_repeats=3, gpu_rounds=1, cpu_repeats=1, quick=True)


def study_scene(kind: str, tessellation: int, shading: str, shininess: float) -> Scene:
    """The scene every method draws: one sphere or teapot, one white directional light,
    an orange-brown material with a white highlight, GL's infinite viewer."""
    material = replace(MATERIAL, shininess=float(shininess))
    if kind == "sphere":
        obj = Object(mesh="sphere", mesh_params=(("rings", max(2, tessellation // 2)),
                                                 ("segments", tessellation)),
                     rotate=(25.0, 0.0, 0.0), material=material)
        camera = SPHERE_CAMERA
    else:
        obj = Object(mesh="teapot", mesh_params=(("tessellation", tessellation),),
                     rotate=(0.0, -30.0, 0.0), material=material)
        camera = TEAPOT_CAMERA
    return Scene(camera=camera, shading=Shading(model=shading), light_model=LightModel(),
                 lights=(LIGHT,), objects=(obj,), background=(0.0, 0.0, 0.0, 0.0))


# --- Errors against the reference: accuracy.errors --------------------------------------------


def error_against(ref, image: np.ndarray,
                  covered: np.ndarray | None = None) -> tuple[float, float, int]:
    """(max abs, RMSE, pixels) of an image's RGB against the reference (an exact.Reference
    or an exact_scene.SceneReference), in 1/255 units, by accuracy.errors. `image`: (H, W, 4)
    uint8, or float in [0, 1] (then `covered` says where it is drawn; for uint8 images its
    alpha does: the study's background has alpha 0)."""
    if covered is None:
        covered = image[..., 3] > 0
    if not isinstance(ref, SceneReference):
        ref = single_object(ref)
    e_max, _, e_rms, px = accuracy.errors(ref, image, np.where(covered, 0, -1))
    return e_max, e_rms, px


# --- Timing: accuracy's -----------------------------------------------------------------------


def median_seconds(fn: Callable[[], object], repeats: int, warmup: int = 1) -> float:
    """Median wall time of fn() after `warmup` untimed calls."""
    return timed(fn, repeats, warmup)[0]


class Progress:
    """One line per step to stderr: [k/N] elapsed, what was measured."""

    def __init__(self, total: int, stream=None, enabled: bool = True):
        self.total, self.done = total, 0
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.t0 = time.perf_counter()

    def step(self, text: str) -> None:
        self.done += 1
        if self.enabled:
            print(f"[{self.done:3d}/{self.total}] {time.perf_counter() - self.t0:7.1f} s  {text}",
                  file=self.stream, flush=True)


# --- Rows ----------------------------------------------------------------------------------------

FIELDS = ("study", "object", "renderer", "shading", "tessellation", "triangles", "shininess",
          "dtype", "mode", "span", "pixels", "unit", "error_max", "error_rms", "error_p99",
          "time_s", "geometry_s", "shade_s", "time_spread", "output", "pareto")


def _row(**kw) -> dict:
    row = dict.fromkeys(FIELDS, "")
    row.update(kw)
    return row


# --- Study 1 and 2: shading over tessellations, and the cpu path in each float type ----------


def _cpu_phong_in(scene: Scene, geo, dtype) -> tuple[np.ndarray, np.ndarray]:
    """Per-pixel Phong shading of the geometry pass's fragments with every step after
    rasterization (interpolating p and n, renormalizing, lighting, clamping) in `dtype`.
    Returns the (H, W, 4) float image and where it is drawn."""
    width, height = geo.size
    g, fr = geo.objects[0], geo.fragments[0]
    t = np.dtype(dtype)
    w = fr.w.astype(t)
    p = interpolate(w, fr.vidx, g.p_eye.astype(t))
    n = lt._normalize(interpolate(w, fr.vidx, g.n_eye.astype(t)), lt.NORMAL_FLOOR)
    with np.errstate(all="ignore"):
        colors = exact.shade_points(scene, p, n)
    image = np.zeros((height * width, 4), dtype=t)
    pixel = geo.ops.pixel[fr.sel]
    image[pixel] = colors
    covered = np.zeros(height * width, dtype=bool)
    covered[pixel] = True
    return image.reshape(height, width, 4), covered.reshape(height, width)


def _make_gpu(config: Config, notes: list[str]):
    if "gpu" not in config.renderers:
        return None
    return accuracy.make_gpu(notes)


def shading_rows(config: Config, progress: Progress, notes: list[str]) -> list[dict]:
    """The study's points, each measured as the viewer's accuracy panel measures its own
    (accuracy.Measurer): the same reference, errors and timing."""
    rows: list[dict] = []
    size = config.size
    gpu = _make_gpu(config, notes)
    measurer = accuracy.Measurer(gpu, accuracy.Timing(config.gpu_repeats, config.gpu_rounds,
                                                      config.cpu_repeats),
                                 cpu="cpu" in config.renderers)
    try:
        for kind, tessellations in (("sphere", config.sphere_segments),
                                    ("teapot", config.teapot_tessellations)):
            if not tessellations:
                continue
            refs = {m: scene_reference(study_scene(kind, tessellations[0], "phong", m), size)
                    for m in config.shininess}
            for tess in tessellations:
                base = study_scene(kind, tess, "phong", config.shininess[0])
                tris = accuracy.triangle_count(base)
                for m in config.shininess:
                    ref = refs[m]
                    for shading in config.shadings:
                        scene = study_scene(kind, tess, shading, m)
                        common = dict(study="shading", object=kind, shading=shading,
                                      tessellation=tess, triangles=tris, shininess=m,
                                      unit="1/255", output="8-bit")
                        g = measurer.measure_gpu(scene, size, ref)
                        if g is not None:
                            rows.append(_row(renderer="gpu", dtype="float32", pixels=g.pixels,
                                             error_max=g.error_max, error_rms=g.error_rms,
                                             error_p99=g.error_p99, time_s=g.seconds,
                                             time_spread=g.spread, **common))
                            progress.step(f"{kind} t={tess} m={m:g} {shading} gpu: rms "
                                          f"{g.error_rms:.2f} max {g.error_max:.1f} /255, "
                                          f"{1e3 * g.seconds:.2f} ms")
                        c = measurer.measure_cpu(scene, size, ref)
                        if c is not None:
                            rows.append(_row(renderer="cpu", dtype="float64", pixels=c.pixels,
                                             error_max=c.error_max, error_rms=c.error_rms,
                                             error_p99=c.error_p99, time_s=c.seconds,
                                             geometry_s=c.geometry_s, shade_s=c.shade_s,
                                             time_spread=c.spread, **common))
                            progress.step(f"{kind} t={tess} m={m:g} {shading} cpu: rms "
                                          f"{c.error_rms:.2f} max {c.error_max:.1f} /255, "
                                          f"{1e3 * c.seconds:.1f} ms")
                    if kind == "sphere" and tess in config.precision_segments:
                        geo, geo_s, _ = measurer.geometry(base, size, snap=False, time_it=True)
                        for dtype in config.dtypes:
                            scene = study_scene(kind, tess, "phong", m)
                            image, covered = _cpu_phong_in(scene, geo, dtype)
                            shade_s = median_seconds(
                                lambda s=scene, d=dtype, g=geo: _cpu_phong_in(s, g, d),
                                config.cpu_repeats)
                            e_max, e_p99, e_rms, px = accuracy.errors(
                                ref, image, np.where(covered, 0, -1))
                            rows.append(_row(study="precision", object=kind,
                                             renderer=f"cpu-{dtype}", shading="phong",
                                             tessellation=tess, triangles=tris, shininess=m,
                                             dtype=dtype, pixels=px, unit="1/255",
                                             error_max=e_max, error_rms=e_rms, error_p99=e_p99,
                                             time_s=geo_s + shade_s, geometry_s=geo_s,
                                             shade_s=shade_s, output="float"))
                            progress.step(f"{kind} t={tess} m={m:g} phong cpu {dtype}: rms "
                                          f"{e_rms:.3f} max {e_max:.2f} /255")
    finally:
        measurer.close()
    return rows


# --- Study 3: the arithmetic alone, on the exact surface ---------------------------------------


def arithmetic_rows(config: Config, progress: Progress) -> list[dict]:
    rows = []
    for m in config.numeric_shininess:
        scene = study_scene("sphere", 8, "phong", m)
        ref = exact.reference(scene, config.size)
        p, n = ref.p_eye[ref.valid], ref.n_eye[ref.valid]
        truth = exact.shade_points(scene, p, n)
        for dtype in config.dtypes:
            pd, nd = p.astype(dtype), n.astype(dtype)
            with np.errstate(all="ignore"):
                got = exact.shade_points(scene, pd, nd).astype(np.float64)
                seconds = median_seconds(lambda s=scene, a=pd, b=nd: exact.shade_points(s, a, b),
                                         max(3, config.cpu_repeats))
            diff = np.abs(got[:, :3] - truth[:, :3]) * 255.0
            finite = bool(np.isfinite(diff).all())
            e_max = float(diff.max()) if finite else math.inf
            e_rms = float(np.sqrt(np.mean(diff * diff))) if finite else math.inf
            rows.append(_row(study="arithmetic", object="sphere", renderer=f"cpu-{dtype}",
                             shading="exact surface", shininess=m, dtype=dtype, pixels=len(p),
                             unit="1/255", error_max=e_max, error_rms=e_rms, time_s=seconds,
                             output="float"))
            progress.step(f"arithmetic m={m:g} {dtype}: max {e_max:.3g} rms {e_rms:.3g} /255")
    return rows


# --- Study 4: the lecture's incremental stepping along a span -----------------------------------


def direct_span(i_a, i_b, x_a: float, x_b: float, x: np.ndarray, dtype) -> np.ndarray:
    """I_p = (I_a (x_b - x) + I_b (x - x_a)) / (x_b - x_a), every operation in `dtype`."""
    t = np.dtype(dtype)
    i_a, i_b = np.asarray(i_a, t), np.asarray(i_b, t)
    xa, xb, xs = t.type(x_a), t.type(x_b), np.asarray(x, t)[:, None]
    with np.errstate(all="ignore"):
        return (i_a * (xb - xs) + i_b * (xs - xa)) / (xb - xa)


def _span_case(rng, span: int):
    """A span from a random x_a to x_a + span; pixel centres inside it; random end values.
    Returns (i_a, i_b, x_a, x_b, x_first, count, n_a, n_b) where n_a, n_b are unit normals
    (about 40 degrees apart) for the highlight test."""
    x_a = float(rng.uniform(0.0, 1.0))
    x_b = x_a + span
    first = math.ceil(x_a - 0.5)
    last = math.ceil(x_b - 0.5) - 1
    count = last - first + 1
    i_a, i_b = rng.uniform(0.0, 1.0, 3), rng.uniform(0.0, 1.0, 3)
    axis = np.array([0.0, 0.0, 1.0])
    tilt = rng.normal(size=3)
    tilt -= tilt.dot(axis) * axis
    tilt /= np.linalg.norm(tilt)
    n_a = math.cos(0.35) * axis + math.sin(0.35) * tilt
    n_b = math.cos(0.35) * axis - math.sin(0.35) * tilt
    return i_a, i_b, x_a, x_b, first + 0.5, count, n_a, n_b


def stepping_rows(config: Config, progress: Progress) -> list[dict]:
    rows = []
    rng = np.random.default_rng(6)
    h = np.array([0.0, 0.0, 1.0])  # the highlight's centre: n = h where the normal passes it
    for span in config.spans:
        cases = [_span_case(rng, span) for _ in range(config.span_trials)]
        for dtype in config.dtypes:
            for mode in ("incremental", "direct"):
                err_i = 0.0
                err_c = dict.fromkeys(config.numeric_shininess, 0.0)
                for i_a, i_b, x_a, x_b, x_first, count, n_a, n_b in cases:
                    x = x_first + np.arange(count)
                    truth = direct_span(np.asarray(i_a, np.longdouble),
                                        np.asarray(i_b, np.longdouble), x_a, x_b, x,
                                        np.longdouble).astype(np.float64)
                    n_true = direct_span(n_a, n_b, x_a, x_b, x, np.float64)
                    with np.errstate(all="ignore"):
                        if mode == "incremental":
                            got = span_incremental(i_a, i_b, x_a, x_b, x_first, count, dtype)
                            n_got = span_incremental(n_a, n_b, x_a, x_b, x_first, count, dtype)
                        else:
                            got = direct_span(i_a, i_b, x_a, x_b, x, dtype)
                            n_got = direct_span(n_a, n_b, x_a, x_b, x, dtype)
                    err_i = max(err_i, float(np.max(np.abs(got.astype(np.float64) - truth))))
                    # the highlight lit in float64 from the stepped normals: the stepping alone
                    n_t = lt._normalize(n_true)
                    n_g = lt._normalize(n_got.astype(np.float64))
                    for m in config.numeric_shininess:
                        s_t = lt.spec_pow(np.maximum(n_t @ h, 0.0), m)
                        s_g = lt.spec_pow(np.maximum(n_g @ h, 0.0), m)
                        err_c[m] = max(err_c[m], float(np.max(np.abs(s_g - s_t))) * 255.0)
                i_a, i_b, x_a, x_b, x_first, count, _, _ = cases[0]
                x = x_first + np.arange(count)
                if mode == "incremental":
                    fn = lambda: span_incremental(i_a, i_b, x_a, x_b, x_first, count, dtype)  # noqa: E731,B023
                else:
                    fn = lambda: direct_span(i_a, i_b, x_a, x_b, x, dtype)  # noqa: E731,B023
                seconds = median_seconds(fn, 15 if config.quick else 51)
                rows.append(_row(study="stepping", renderer=f"cpu-{dtype}", dtype=dtype,
                                 mode=mode, span=span, pixels=count, unit="attribute",
                                 error_max=err_i, time_s=seconds, output="float"))
                for m in config.numeric_shininess:
                    rows.append(_row(study="stepping", renderer=f"cpu-{dtype}", dtype=dtype,
                                     mode=mode, span=span, pixels=count, shininess=m,
                                     unit="1/255 (n.h)^m", error_max=err_c[m], time_s=seconds,
                                     output="float"))
                progress.step(f"stepping span {span} {dtype} {mode}: |I error| {err_i:.3g}, "
                              "highlight " + ", ".join(f"m={m:g}: {e:.3g}"
                                                       for m, e in err_c.items()) + " /255")
    return rows


# --- The whole run -------------------------------------------------------------------------------


@dataclass
class Report:
    config: Config
    rows: list[dict]
    notes: list[str] = field(default_factory=list)
    seconds: float = 0.0
    machine: str = ""


def count_steps(config: Config) -> int:
    n = 0
    for tessellations in (config.sphere_segments, config.teapot_tessellations):
        n += (len(tessellations) * len(config.shininess) * len(config.shadings)
              * len([r for r in config.renderers if r in ("gpu", "cpu")]))
    n += (len([t for t in config.sphere_segments if t in config.precision_segments])
          * len(config.shininess) * len(config.dtypes))
    n += len(config.numeric_shininess) * len(config.dtypes)
    n += len(config.spans) * len(config.dtypes) * 2
    return n


def machine_description() -> str:
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    return (f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, "
            f"numpy {np.__version__}")


def run_report(config: Config | None = None, progress: bool = True) -> Report:
    config = config or Config()
    t0 = time.perf_counter()
    notes: list[str] = []
    bar = Progress(count_steps(config), enabled=progress)
    rows = shading_rows(config, bar, notes)
    rows += arithmetic_rows(config, bar)
    rows += stepping_rows(config, bar)
    mark_pareto(rows)
    gpu_name = ""
    return Report(config, rows, notes, time.perf_counter() - t0,
                  machine_description() + gpu_name)


# --- Pareto fronts -------------------------------------------------------------------------------


def panels(rows: Iterable[dict]) -> dict[tuple[str, float], list[dict]]:
    """Rows of the shading and precision studies by (object, shininess): one scene each."""
    out: dict[tuple[str, float], list[dict]] = {}
    for r in rows:
        if r["study"] in ("shading", "precision"):
            out.setdefault((r["object"], float(r["shininess"])), []).append(r)
    return out


def mark_pareto(rows: list[dict]) -> None:
    """Pareto fronts of the shading study's 8-bit rows, per scene. The precision rows are
    float images with no 8-bit rounding floor: plotted, but not on the fronts."""
    for panel in panels(rows).values():
        eight = [r for r in panel if r["study"] == "shading"]
        pts = [(float(r["time_s"]), float(r["error_rms"])) for r in eight]
        front = set(pareto_front(pts))
        for r in panel:
            r["pareto"] = ""
        for i, r in enumerate(eight):
            r["pareto"] = "yes" if i in front else ""


# --- Helpers for the viewer's statistics panel ----------------------------------------------


class FrameTimes:
    """The last `capacity` frame times of each renderer, for a plot and a median."""

    def __init__(self, capacity: int = 240):
        self.capacity = capacity
        self._times: dict[str, list[float]] = {}

    def add(self, renderer: str, seconds: float) -> None:
        times = self._times.setdefault(renderer, [])
        times.append(float(seconds))
        if len(times) > self.capacity:
            del times[: len(times) - self.capacity]

    def series(self, renderer: str) -> np.ndarray:
        """Milliseconds, oldest first (float32, as implot wants)."""
        return np.asarray(self._times.get(renderer, []), dtype=np.float32) * 1000.0

    def median_ms(self, renderer: str) -> float:
        times = self._times.get(renderer)
        return 1000.0 * statistics.median(times) if times else math.nan

    @property
    def renderers(self) -> list[str]:
        return list(self._times)


# --- Writing it out ------------------------------------------------------------------------------


def write_csv(rows: list[dict], path: Path, overwrite: bool = True) -> None:
    text = io.StringIO(newline="")
    w = csv.DictWriter(text, fieldnames=FIELDS)
    w.writeheader()
    for r in rows:
        w.writerow({k: _csv_value(r[k]) for k in FIELDS})
    atomic_write_text(path, text.getvalue(), overwrite)


def _csv_value(v):
    if isinstance(v, float):
        return f"{v:.6g}"
    return v


def read_csv(path: Path) -> list[dict]:
    with open(path, newline="") as fh:
        rows = list(csv.DictReader(fh))
    for r in rows:
        for k in ("tessellation", "triangles", "span", "pixels"):
            r[k] = int(r[k]) if r[k] != "" else ""
        for k in ("shininess", "error_max", "error_rms", "error_p99", "time_s", "geometry_s",
                  "shade_s", "time_spread"):
            r[k] = float(r[k]) if r[k] != "" else ""
    return rows


_COLORS = {"flat": "#7f7f7f", "gouraud": "#1f77b4", "phong": "#d62728"}
_MARKERS = {"gpu": "o", "cpu": "s", "cpu-float16": "v", "cpu-float32": "^", "cpu-float64": "D"}


def plot_pareto(rows: list[dict], path: Path, overwrite: bool = True) -> None:
    import matplotlib  # noqa: PLC0415  (0.8 s, for the report's plots only)

    matplotlib.use("Agg")  # the window choice: none, before pyplot loads
    import matplotlib.pyplot as plt  # noqa: PLC0415  (after the backend is chosen)
    import matplotlib.ticker  # noqa: PLC0415  (with pyplot)

    groups = panels(rows)
    keys = sorted(groups, key=lambda k: (k[0] != "sphere", k[0], k[1]))
    cols = 2
    nrows = max(1, math.ceil(len(keys) / cols))
    fig, axes = plt.subplots(nrows, cols, figsize=(12, 5.2 * nrows), squeeze=False)
    for ax, key in zip(axes.flat, keys, strict=False):
        panel = groups[key]
        for r in panel:
            t, e = 1e3 * float(r["time_s"]), float(r["error_rms"])
            if not (math.isfinite(e) and e > 0):
                continue
            precision = r["study"] == "precision"
            ax.scatter(t, e, c=_COLORS.get(r["shading"], "k"), marker=_MARKERS[r["renderer"]],
                       s=60 if precision else 36, alpha=0.85,
                       edgecolors="k" if precision else "none", linewidths=0.6)
            if not precision:
                ax.annotate(str(r["tessellation"]), (t, e), textcoords="offset points",
                            xytext=(3, 3), fontsize=6, color=_COLORS.get(r["shading"], "k"))
        front = sorted((r for r in panel if r["pareto"] == "yes"), key=lambda r: r["time_s"])
        if front:
            ft = [1e3 * float(r["time_s"]) for r in front]
            fe = [float(r["error_rms"]) for r in front]
            ax.step(ft, fe, where="post", color="k", lw=1.2, alpha=0.7, label="Pareto front")
            ax.scatter(ft, fe, s=140, facecolors="none", edgecolors="k", linewidths=1.2)
        ax.axhline(255 ** 0 / math.sqrt(12), color="0.6", ls=":", lw=1)
        ax.text(ax.get_xlim()[0] if False else 0.02, 1 / math.sqrt(12), " 8-bit rounding floor",
                transform=ax.get_yaxis_transform(), fontsize=7, color="0.4", va="bottom")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel("time per frame (ms, median)")
        ax.set_ylabel("RMS error against the exact surface (1/255)")
        name = {"sphere": "sphere (segments)", "teapot": "teapot (tessellation)"}[key[0]]
        ax.set_title(f"{name}, shininess {key[1]:g}")
        ax.grid(True, which="both", alpha=0.25)
    for ax in list(axes.flat)[len(keys):]:
        ax.axis("off")
    from matplotlib.lines import Line2D  # noqa: PLC0415  (with pyplot, above)

    handles = [Line2D([], [], ls="", marker="o", color=c, label=s) for s, c in _COLORS.items()]
    handles += [Line2D([], [], ls="", marker=m, color="k", mfc="w", label=r)
                for r, m in _MARKERS.items()]
    handles += [Line2D([], [], color="k", label="Pareto front")]
    fig.legend(handles=handles, loc="lower center", ncol=9, fontsize=8, frameon=False)
    fig.suptitle("Error against run time, log-log (numbers: sphere segments / teapot "
                 "tessellation)")
    fig.tight_layout(rect=(0, 0.04, 1, 0.97))
    atomic_write(path, lambda fh: fig.savefig(fh, format="png", dpi=110), overwrite)
    plt.close(fig)


def plot_stepping(rows: list[dict], path: Path, overwrite: bool = True) -> None:
    import matplotlib  # noqa: PLC0415  (0.8 s, for the report's plots only)

    matplotlib.use("Agg")  # the window choice: none, before pyplot loads
    import matplotlib.pyplot as plt  # noqa: PLC0415  (after the backend is chosen)

    raw = [r for r in rows if r["study"] == "stepping" and r["unit"] == "attribute"]
    fig, ax = plt.subplots(figsize=(7, 5))
    colors = {"float16": "#d62728", "float32": "#1f77b4", "float64": "#2ca02c"}
    for dtype in DTYPES:
        for mode, ls in (("incremental", "-"), ("direct", "--")):
            pts = sorted((r["span"], max(float(r["error_max"]), 1e-19)) for r in raw
                         if r["dtype"] == dtype and r["mode"] == mode)
            if pts:
                ax.plot(*zip(*pts, strict=True), ls, marker="o", color=colors[dtype],
                        label=f"{dtype} {mode}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlabel("span length (pixels)")
    ax.set_ylabel("max |I - I_exact| over the span")
    ax.set_title("The lecture's I_{x+1} = I_x + dI against direct evaluation")
    ax.grid(True, which="both", alpha=0.25)
    ax.legend(fontsize=8)
    fig.tight_layout()
    atomic_write(path, lambda fh: fig.savefig(fh, format="png", dpi=110), overwrite)
    plt.close(fig)


# --- What the numbers say ------------------------------------------------------------------------


def _f(x: float, digits: int = 2) -> str:
    if x == "" or x is None:
        return ""
    x = float(x)
    if not math.isfinite(x):
        return "inf" if x > 0 else "nan"
    if x == 0:
        return "0"
    if abs(x) >= 1e5 or abs(x) < 10 ** -digits:
        return f"{x:.{digits + 1}g}" if abs(x) < 1e5 else f"{x:.2e}"
    if abs(x) >= 100:
        return f"{x:.0f}"
    return f"{x:.{digits}f}"


def _ms(seconds: float) -> str:
    ms = 1e3 * float(seconds)
    return f"{ms:.3g} ms" if ms < 100 else f"{ms:.0f} ms"


def _tris(rows, tessellation) -> int:
    return next(r["triangles"] for r in rows if r["tessellation"] == tessellation)


def _select(rows, **kw) -> list[dict]:
    return [r for r in rows if all(r[k] == v for k, v in kw.items())]


def convergence_order(rows: list[dict], floor: float = 2.0 / math.sqrt(12)) -> float:
    """Slope of log RMS against log tessellation (a tessellation n has triangles ~ 1/n
    across, so error ~ n^-k is order k), over the rows above twice the 8-bit floor."""
    pts = [(math.log(r["tessellation"]), math.log(r["error_rms"])) for r in rows
           if math.isfinite(r["error_rms"]) and r["error_rms"] > floor]
    if len(pts) < 2:
        return math.nan
    x, y = np.array(pts).T
    return float(-np.polyfit(x, y, 1)[0])


def float16_stuck_share(span: int = 10000) -> float:
    """Share of the steps along a span from I = 0 to I = 1 at which float16's I_x + dI
    leaves I where it was (dI is below half an ulp of I): the lecture's loop stops moving."""
    got = span_incremental([0.0], [1.0], 0.0, float(span), 0.5, span, np.float16)[:, 0]
    return float(np.mean(np.diff(got.astype(np.float64)) == 0.0))


NOISE_RATIO = 1.5  # time ratios closer to 1 than this are not told apart on a shared machine


def _time_ratio(a: dict, b: dict) -> str:
    ratio = float(a["time_s"]) / float(b["time_s"])
    if 1 / NOISE_RATIO < ratio < NOISE_RATIO:
        return f"{ratio:.1f}x the time: the same, within this machine's timing noise"
    return f"{ratio:.1f}x the time"


FLOOR = 1.0 / math.sqrt(12.0)  # RMS of 8-bit rounding, 1/255 units


def gouraud_matches(rows: list[dict], renderer: str, kind: str, m: float, coarse: int = 2):
    """(Phong row, first Gouraud row at least as accurate or None) for the `coarse`
    coarsest Phong tessellations."""
    shading = [r for r in rows if r["study"] == "shading"]
    g = sorted(_select(shading, object=kind, renderer=renderer, shading="gouraud",
                       shininess=m), key=lambda r: r["tessellation"])
    p = sorted(_select(shading, object=kind, renderer=renderer, shading="phong",
                       shininess=m), key=lambda r: r["tessellation"])
    return [(c, next((r for r in g if r["error_rms"] <= c["error_rms"]), None))
            for c in p[:coarse]]


def summary(rows: list[dict], config: Config) -> list[str]:
    """The few statements the whole table supports, with the numbers behind them."""
    out = []
    shading = [r for r in rows if r["study"] == "shading"]
    renderer = "gpu" if _select(shading, renderer="gpu") else "cpu"
    for m in sorted(config.shininess, reverse=True):
        ratios = []
        for kind in ("sphere", "teapot"):
            for c, g in gouraud_matches(rows, renderer, kind, m):
                if g is not None:
                    ratios.append((g["triangles"] / c["triangles"], kind, c, g))
        if ratios:
            lo, hi = min(r[0] for r in ratios), max(r[0] for r in ratios)
            out.append(f"To match the RMS error of Phong shading at a coarse tessellation, "
                       f"Gouraud shading needs {lo:.0f}x to {hi:.0f}x as many triangles at "
                       f"shininess {m:g} (" + "; ".join(
                           f"{kind} Phong {c['tessellation']} -> Gouraud {g['tessellation']}, "
                           f"{ratio:.0f}x" for ratio, kind, c, g in ratios) + ").")
    sel = _select(shading, renderer=renderer)
    if sel:
        by_tris: dict[int, list[float]] = {}
        for r in sel:
            by_tris.setdefault(r["triangles"], []).append(float(r["time_s"]))
        small = [statistics.median(v) for t, v in by_tris.items() if t <= 4100]
        big = max(by_tris)
        phong_over_gouraud = []
        for r in _select(sel, shading="phong"):
            g = _select(sel, shading="gouraud", object=r["object"],
                        tessellation=r["tessellation"], shininess=r["shininess"])
            if g:
                phong_over_gouraud.append(float(r["time_s"]) / float(g[0]["time_s"]))
        if small and phong_over_gouraud:
            ratio = statistics.median(phong_over_gouraud)
            out.append(f"On {renderer} (llvmpipe at {config.size[0]}x{config.size[1]}) a frame "
                       f"of up to ~4 000 triangles costs {_ms(min(small))} to "
                       f"{_ms(max(small))} whatever the shading, and Phong takes "
                       f"{ratio:.2f}x Gouraud's time at the same tessellation (median over "
                       f"{len(phong_over_gouraud)} pairs"
                       + ("; single timings on this machine do not resolve that, a "
                          "median over the pairs does" if 1.1 < ratio < NOISE_RATIO else
                          "; the same within this machine's timing noise" if
                          1 / NOISE_RATIO < ratio <= 1.1 else "")
                       + "): at this size the extra triangles Gouraud needs and Phong's "
                       "per-pixel lighting both cost little. The time grows with the "
                       f"triangle count beyond that ({_ms(statistics.median(by_tris[big]))} "
                       f"at {big} triangles).")
    for kind in ("sphere", "teapot"):
        parts = []
        for s in ("phong", "gouraud", "flat"):
            at_m = []
            for m in config.shininess:
                rs = sorted(_select(shading, object=kind, renderer=renderer, shading=s,
                                    shininess=m), key=lambda r: r["tessellation"])
                hit = next((r for r in rs if r["error_rms"] <= 1.1 * FLOOR), None)
                if rs:
                    at_m.append(f"{hit['tessellation']}" if hit else
                                f"not by {rs[-1]['tessellation']}")
            if at_m:
                parts.append(f"{s} " + " / ".join(at_m))
        if parts:
            label = "segments" if kind == "sphere" else "tessellation"
            out.append(f"{kind}: the RMS error reaches the 8-bit rounding floor (within 10% "
                       f"of 0.29/255) at {label} (shininess "
                       + " / ".join(f"{m:g}" for m in config.shininess) + "): "
                       + ", ".join(parts) + ".")
    arith = [r for r in rows if r["study"] == "arithmetic"]
    f32 = [float(r["error_max"]) for r in arith if r["dtype"] == "float32"]
    f16 = [float(r["error_max"]) for r in arith if r["dtype"] == "float16"]
    if f32 and f16:
        hl = [r for r in rows if r["study"] == "stepping" and r["unit"] != "attribute"
              and r["mode"] == "incremental"]
        worst = {d: max((float(r["error_max"]) for r in hl if r["dtype"] == d), default=math.nan)
                 for d in DTYPES}
        longest = max(config.spans)
        step = (f" Stepping I += dI over up to {longest} pixels moves a highlight by at most "
                f"{_f(worst['float32'], 3)}/255 in float32 (shininess up to "
                f"{max(config.numeric_shininess):g}), {_f(worst['float64'], 3)} in float64 and "
                f"up to {_f(worst['float16'], 3)} in float16.") if hl else ""
        out.append(f"float32 arithmetic (the gpu's) is never what limits an 8-bit image here: "
                   f"at most {max(f32):.2g}/255 from the arithmetic even at shininess "
                   f"{max(config.numeric_shininess):g}; float16 costs up to {max(f16):.3g}/255."
                   + step)
    return out


def conclusions(rows: list[dict], config: Config) -> list[str]:
    """Sentences the numbers in `rows` support, each with its numbers."""
    out: list[str] = []
    shading = [r for r in rows if r["study"] == "shading"]
    renderers = [r for r in ("gpu", "cpu") if _select(shading, renderer=r)]
    high, low = max(config.shininess), min(config.shininess)

    # Gouraud at high shininess against Phong at a coarse tessellation.
    def at(kind, r):
        return (f"{r['tessellation']} segments" if kind == "sphere"
                else f"tessellation {r['tessellation']}")

    for kind in ("sphere", "teapot"):
        for renderer in renderers:
            for m in (high, low):
                g = sorted(_select(shading, object=kind, renderer=renderer, shading="gouraud",
                                   shininess=m), key=lambda r: r["tessellation"])
                p = sorted(_select(shading, object=kind, renderer=renderer, shading="phong",
                                   shininess=m), key=lambda r: r["tessellation"])
                if not g or not p:
                    continue
                for coarse in p[:2]:
                    target = coarse["error_rms"]
                    match = next((r for r in g if r["error_rms"] <= target), None)
                    head = (f"{kind}, {renderer}, shininess {m:g}: Phong at {at(kind, coarse)}"
                            f" ({coarse['triangles']} triangles) has RMS "
                            f"{_f(target)}/255 in {_ms(coarse['time_s'])}; ")
                    if match is None:
                        best = min(g, key=lambda r: r["error_rms"])
                        out.append(head + f"no Gouraud tessellation up to {at(kind, g[-1])}"
                                   f" reaches it (best Gouraud: {_f(best['error_rms'])}/255 at "
                                   f"{at(kind, best)}, {_ms(best['time_s'])}).")
                    else:
                        out.append(head + f"Gouraud first reaches it at {at(kind, match)}"
                                   f" ({match['triangles']} triangles, "
                                   f"{match['triangles'] / coarse['triangles']:.0f}x as many), "
                                   f"RMS {_f(match['error_rms'])}/255 in "
                                   f"{_ms(match['time_s'])} ("
                                   + _time_ratio(match, coarse) + "); max error "
                                   f"{_f(match['error_max'], 1)} against Phong's "
                                   f"{_f(coarse['error_max'], 1)}/255.")

    # What the time depends on.
    for renderer in renderers:
        for kind in ("sphere", "teapot"):
            sel = _select(shading, object=kind, renderer=renderer)
            if not sel:
                continue
            parts, spreads = [], []
            for t in sorted({r["tessellation"] for r in sel}):
                at_t = [float(r["time_s"]) for r in sel if r["tessellation"] == t]
                parts.append(f"{_tris(sel, t)}: {_ms(statistics.median(at_t))}")
                spreads.append(max(at_t) / min(at_t))
            out.append(f"{kind}, {renderer}: the frame time follows the triangle count, "
                       "not the shading method. Median over flat, Gouraud, Phong and both "
                       "shininesses, by triangles: " + ", ".join(parts) + ". At one "
                       "tessellation the slowest method takes "
                       f"{statistics.median(spreads):.1f}x the fastest's time (median; up to "
                       f"{max(spreads):.1f}x).")

    # Orders of convergence.
    for renderer in renderers[:1]:
        for m in (low, high):
            parts, orders = [], {}
            for s in config.shadings:
                k = convergence_order(_select(shading, object="sphere", renderer=renderer,
                                              shading=s, shininess=m))
                if math.isfinite(k):
                    parts.append(f"{s} {k:.1f}")
                    orders[s] = k
            if parts:
                reading = ""
                if (0.7 <= orders.get("flat", 0) <= 1.3
                        and all(1.6 <= orders.get(s, 0) <= 2.4 for s in ("gouraud", "phong"))):
                    reading = ": flat shading converges at first order, Gouraud and Phong at second"
                elif 0.7 <= orders.get("flat", 0) <= 1.3:
                    slow = [s for s in ("gouraud", "phong") if s in orders and orders[s] < 1.6]
                    if slow:
                        reading = (": flat at first order; " + " and ".join(slow) + " below "
                                   "second order over this range, which has not reached the "
                                   "asymptotic regime (the highlight is not resolved by the "
                                   "coarse meshes)")
                out.append(f"Sphere, {renderer}, shininess {m:g}: RMS error falls like "
                           f"segments^-k with k = " + ", ".join(parts) + " (fitted over the "
                           "rows above twice the 8-bit rounding floor of 0.29/255)"
                           + reading + ".")

    # Flat at low shininess never gets close.
    for kind in ("sphere", "teapot"):
        for renderer in renderers[:1]:
            f = sorted(_select(shading, object=kind, renderer=renderer, shading="flat",
                               shininess=low), key=lambda r: r["tessellation"])
            if f:
                out.append(f"{kind}, {renderer}: flat shading at the finest tessellation "
                           f"({f[-1]['tessellation']}, {f[-1]['triangles']} triangles) still "
                           f"has RMS {_f(f[-1]['error_rms'])}/255 at shininess {low:g}, max "
                           f"{_f(f[-1]['error_max'])}/255.")

    # gpu against cpu.
    if len(renderers) == 2:
        pairs = []
        for r in _select(shading, renderer="gpu"):
            c = _select(shading, renderer="cpu", object=r["object"], shading=r["shading"],
                        tessellation=r["tessellation"], shininess=r["shininess"])
            if c:
                pairs.append((r, c[0]))
        if pairs:
            diff = max(abs(a["error_rms"] - b["error_rms"]) for a, b in pairs)
            ratio = statistics.median(float(b["time_s"]) / float(a["time_s"]) for a, b in pairs)
            lo = min(float(b["time_s"]) / float(a["time_s"]) for a, b in pairs)
            hi = max(float(b["time_s"]) / float(a["time_s"]) for a, b in pairs)
            front_cpu = sum(1 for a, b in pairs if b["pareto"] == "yes")
            same = (f"give the same error to within {_f(diff, 3)}/255 RMS for every method: at "
                    "8 bits the shading method and the tessellation decide the error, not the "
                    "renderer's arithmetic" if diff < 0.1 else
                    f"differ by up to {_f(diff, 3)}/255 RMS")
            fronts = ("so every Pareto front is made of gpu rows" if front_cpu == 0 else
                      f"yet {front_cpu} cpu rows are on a Pareto front")
            out.append(f"gpu (float32 GLSL) and cpu (float64) {same}. The cpu renderer takes "
                       f"{ratio:.0f}x the gpu's time (median; {lo:.0f}x to {hi:.0f}x), "
                       f"{fronts}.")

    # Pareto fronts.
    for (kind, m), panel in sorted(panels(rows).items()):
        front = sorted((r for r in panel if r["pareto"] == "yes"), key=lambda r: r["time_s"])
        names = [f"{r['shading']} {r['tessellation']} ({r['renderer']})" for r in front]
        if names:
            out.append(f"Pareto front, {kind}, shininess {m:g}, fastest first: "
                       + ", ".join(names) + ".")

    # Float types in the cpu path.
    prec = [r for r in rows if r["study"] == "precision"]
    for m in config.shininess:
        for tess in sorted({r["tessellation"] for r in prec}):
            by = {r["dtype"]: r for r in _select(prec, shininess=m, tessellation=tess)}
            if {"float16", "float32", "float64"} <= set(by):
                a, b, c = by["float16"], by["float32"], by["float64"]
                out.append(f"cpu Phong path, sphere {tess} segments, shininess {m:g} (float "
                           f"output, no 8-bit rounding): RMS {_f(a['error_rms'], 3)} (float16), "
                           f"{_f(b['error_rms'], 3)} (float32), {_f(c['error_rms'], 3)} (float64)"
                           f"/255, max {_f(a['error_max'])}, {_f(b['error_max'])}, "
                           f"{_f(c['error_max'])}; shading took {_ms(a['shade_s'])}, "
                           f"{_ms(b['shade_s'])}, {_ms(c['shade_s'])}.")
    if prec:
        ratios = []
        for r in _select(prec, dtype="float16"):
            f32 = _select(prec, dtype="float32", tessellation=r["tessellation"],
                          shininess=r["shininess"])
            if f32:
                ratios.append(float(r["shade_s"]) / float(f32[0]["shade_s"]))
        if ratios and statistics.median(ratios) > NOISE_RATIO:
            out.append(f"float16 shading is {statistics.median(ratios):.1f}x slower than "
                       "float32 here (median): numpy on this CPU has no float16 arithmetic "
                       "and converts every operation; its only gain would be memory.")
    arith = [r for r in rows if r["study"] == "arithmetic"]
    if arith:
        parts = []
        for m in config.numeric_shininess:
            by = {r["dtype"]: r for r in _select(arith, shininess=m)}
            if "float16" in by and "float32" in by:
                parts.append(f"shininess {m:g}: max {_f(by['float16']['error_max'])} (float16), "
                             f"{_f(by['float32']['error_max'], 4)} (float32)")
        f32 = max(float(r["error_max"]) for r in _select(arith, dtype="float32"))
        f16 = [float(r["error_max"]) for r in sorted(_select(arith, dtype="float16"),
                                                   key=lambda r: r["shininess"])]
        reading = []
        if f32 < 0.5:
            reading.append("float32 stays below half an 8-bit step at every shininess here")
        if f16 and max(f16) >= 0.5:
            reading.append("float16 does not")
        if len(f16) > 1 and all(a < b for a, b in zip(f16, f16[1:], strict=False)):
            reading.append("its error grows with the shininess (the relative error of x^m "
                           "is about m times that of x)")
        out.append("The arithmetic alone (the exact surface's points and normals lit in a "
                   "smaller type, against float64): " + "; ".join(parts) + " /255"
                   + (". " + ", ".join(reading) + "." if reading else "."))

    step = [r for r in rows if r["study"] == "stepping" and r["unit"] == "attribute"]
    if step:
        def e(dtype, mode, span):
            r = _select(step, dtype=dtype, mode=mode, span=span)
            return float(r[0]["error_max"]) if r else math.nan

        long_span = max(config.spans)
        spans = [s for s in (100, 1000, long_span) if s in config.spans]
        f32 = ", ".join(f"{_f(e('float32', 'incremental', s), 3)} at {s}" for s in spans)
        out.append(f"Incremental stepping I += dI: float64 stays at "
                   f"{_f(e('float64', 'incremental', long_span), 3)} after {long_span} pixels "
                   f"(direct: {_f(e('float64', 'direct', long_span), 3)}); float32 grows, "
                   f"{f32} (direct float32 stays at "
                   f"{_f(e('float32', 'direct', long_span), 3)}); float16 reaches "
                   f"{_f(e('float16', 'incremental', long_span), 3)} at {long_span}: on a ramp "
                   f"from 0 to 1 over {long_span} pixels, "
                   f"{100 * float16_stuck_share(long_span):.0f}% of float16's steps do not "
                   "change I at all.")
        hl = [r for r in rows if r["study"] == "stepping" and r["unit"] != "attribute"
              and r["span"] == long_span and r["mode"] == "incremental"]
        parts = [f"{r['dtype']} m={r['shininess']:g}: {_f(r['error_max'], 3)}" for r in hl
                 if r["dtype"] != "float64"]
        if parts:
            out.append(f"A highlight lit from normals stepped over {long_span} pixels (the "
                       "stepping error times the shininess): " + ", ".join(parts) + " /255.")
        inc = _select(step, dtype="float32", mode="incremental", span=long_span)
        dire = _select(step, dtype="float32", mode="direct", span=long_span)
        if inc and dire:
            ratio = float(dire[0]["time_s"]) / float(inc[0]["time_s"])
            speed = (f"{ratio:.1f}x faster than" if ratio > 1.25 else
                     f"{1 / ratio:.1f}x slower than" if ratio < 0.8 else "about as fast as")
            out.append(f"Time, one {long_span}-pixel span in float32 (numpy): incremental "
                       f"{_ms(inc[0]['time_s'])}, direct {_ms(dire[0]['time_s'])}: the "
                       f"running sum is {speed} direct evaluation here; in numpy both are a "
                       "few vectorized passes, so this says little about the per-pixel "
                       "saving the lecture counts (one addition instead of two "
                       "multiplications and a division).")
    return out


# --- The Markdown page --------------------------------------------------------------------------


def _pivot(rows: list[dict], kind: str, m: float, renderers: list[str],
           shadings: tuple[str, ...]) -> list[str]:
    """Rows: tessellations; columns: shading x renderer; cells: RMS / max @ time."""
    sel = _select([r for r in rows if r["study"] == "shading"], object=kind, shininess=m)
    tess = sorted({r["tessellation"] for r in sel})
    cols = [(s, r) for r in renderers for s in shadings]
    label = "segments" if kind == "sphere" else "tessellation"
    head = f"| {label} | triangles | " + " | ".join(f"{s} {r}" for s, r in cols) + " |"
    lines = [head, "|" + "---:|" * (2 + len(cols))]
    for t in tess:
        cells = []
        tris = ""
        for s, r in cols:
            c = _select(sel, tessellation=t, shading=s, renderer=r)
            if not c:
                cells.append("")
                continue
            c = c[0]
            tris = c["triangles"]
            star = " **P**" if c["pareto"] == "yes" else ""
            cells.append(f"{_f(c['error_rms'])} / {_f(c['error_max'], 1)} · "
                         f"{_ms(c['time_s'])}{star}")
        lines.append(f"| {t} | {tris} | " + " | ".join(cells) + " |")
    return lines


def _noise_sentence(shading: list[dict]) -> str:
    parts = []
    for renderer, how in (("gpu", "(max - min) / median of the time_frame medians"),
                          ("cpu", "interquartile range / median of the samples")):
        spreads = [float(r["time_spread"]) for r in shading if r["renderer"] == renderer
                   and r["time_spread"] != "" and float(r["time_spread"]) > 0]
        if spreads:
            parts.append(f"{renderer} {100 * statistics.median(spreads):.0f}% (median; up to "
                         f"{100 * max(spreads):.0f}%, {how})")
    return (" Measured spread of the timings in this run (`time_spread` in the CSV): "
            + "; ".join(parts) + ".") if parts else ""


def markdown(report: Report) -> str:
    rows, config = report.rows, report.config
    shading = [r for r in rows if r["study"] == "shading"]
    renderers = [r for r in ("gpu", "cpu") if _select(shading, renderer=r)]
    w, h = config.size
    lines = [
        "# Error against run time" + (" (quick run)" if config.quick else ""),
        "",
        f"Written by `argitasuna report{' --quick' if config.quick else ''}` in "
        f"{report.seconds:.0f} s on {report.machine}. All the numbers below come from that "
        "one run; `report.csv` has every row, `report.png` the error-time plane with the "
        "Pareto fronts, `stepping.png` the incremental scanline study.",
        "",
        "## How it was measured",
        "",
        f"- Scene: one sphere (uv sphere, rings = segments / 2, tilted 25 degrees so its pole "
        f"faces the camera) or Newell's teapot, {w}x{h} pixels, one white directional light, "
        "material ambient 0.2, diffuse (0.5, 0.32, 0.18), specular 0.45, Blinn's specular term, "
        "GL's infinite viewer, shininess "
        + " and ".join(f"{m:g}" for m in config.shininess) + ".",
        "- Reference (app/analysis/exact.py): the exact surface under each pixel centre, lit "
        "per pixel in float64 by app/core/lighting.py, not rounded to 8 bits. Sphere: ray and "
        "true sphere. Teapot: ray and Newell's bicubic patches, Newton's method seeded by a "
        f"t = {exact.SEED_TESSELLATION} tessellation, the analytic patch normal at the hit.",
        "- Error: |method - reference| over R, G, B in 1/255 units, on the pixels both "
        "cover, with a 1-pixel band around either silhouette and around depth jumps left out. "
        "RMS and max. An 8-bit image can be no closer than the rounding floor, RMS "
        "1/sqrt(12) = 0.29/255, max 0.5/255; the float rows (precision, arithmetic) have no "
        "such floor.",
        f"- Time: gpu, `GpuRenderer.time_frame`: draw + ctx.finish(), median of "
        f"{config.gpu_repeats} after 3 warm-up draws (Mesa llvmpipe, software), called "
        f"{config.gpu_rounds} times, the median of those medians. cpu: median "
        f"of {config.cpu_repeats} geometry passes (transform, clip, rasterize, depth) plus "
        f"median of {config.cpu_repeats} shades. Read-back and mesh building are not timed. "
        "This machine is shared with other engineers' test runs, so single timings are noisy "
        "(tens of percent); medians damp that, and only ratios of several times are "
        "conclusions below." + _noise_sentence(shading),
        "",
    ]
    if report.notes:
        lines += ["Notes: " + "; ".join(report.notes), ""]
    lines += ["## Summary", ""]
    lines += [f"- {c}" for c in summary(rows, config)]
    lines += ["", "## Conclusions in detail", ""]
    lines += [f"- {c}" for c in conclusions(rows, config)]
    lines += ["", "## Shading: RMS / max error (1/255) · time, P = on the Pareto front", ""]
    for kind in ("sphere", "teapot"):
        for m in config.shininess:
            if not _select(shading, object=kind, shininess=m):
                continue
            lines += [f"### {kind}, shininess {m:g}", ""]
            lines += _pivot(rows, kind, m, renderers, config.shadings)
            lines += [""]
    prec = [r for r in rows if r["study"] == "precision"]
    if prec:
        lines += ["## The cpu Phong path in float16, float32, float64 (sphere, float output)",
                  "",
                  "Interpolation of p and n, renormalization, lighting and clamping in the "
                  "float type; rasterization in float64. Time = geometry pass + this shading.",
                  "", "| segments | shininess | dtype | RMS | max | shade | total | P |",
                  "|---:|---:|---|---:|---:|---:|---:|---|"]
        for r in sorted(prec, key=lambda r: (r["tessellation"], r["shininess"], r["dtype"])):
            lines.append(f"| {r['tessellation']} | {r['shininess']:g} | {r['dtype']} | "
                         f"{_f(r['error_rms'], 3)} | {_f(r['error_max'])} | "
                         f"{_ms(r['shade_s'])} | {_ms(r['time_s'])} | "
                         f"{'P' if r['pareto'] == 'yes' else ''} |")
        lines += [""]
    arith = [r for r in rows if r["study"] == "arithmetic"]
    if arith:
        lines += ["## The arithmetic alone: the exact surface lit in each float type", "",
                  "Exact points and normals cast to the type, lit there, against float64 "
                  "(1/255 units). Shininess 1e4 is beyond GL's 128: a numeric study only.", "",
                  "| shininess | dtype | max | RMS | time |", "|---:|---|---:|---:|---:|"]
        for r in arith:
            lines.append(f"| {r['shininess']:g} | {r['dtype']} | {_f(r['error_max'], 3)} | "
                         f"{_f(r['error_rms'], 3)} | {_ms(r['time_s'])} |")
        lines += [""]
    step = [r for r in rows if r["study"] == "stepping"]
    if step:
        ms = list(config.numeric_shininess)
        lines += ["## Incremental stepping along a span against direct evaluation", "",
                  f"Max error over {config.span_trials} random spans (end values in [0, 1], "
                  "x_a at a random sub-pixel offset) against the direct formula in long "
                  "double; 'highlight' columns: a Blinn highlight (n.h)^m lit in float64 from "
                  "normals 40 degrees apart stepped so, in 1/255. Time: one span, median.", "",
                  "| span | dtype | mode | max abs I error | "
                  + " | ".join(f"highlight m={m:g}" for m in ms) + " | time |",
                  "|---:|---|---|---:|" + "---:|" * len(ms) + "---:|"]
        raw = [r for r in step if r["unit"] == "attribute"]
        for r in sorted(raw, key=lambda r: (r["span"], r["dtype"], r["mode"])):
            hl = []
            for m in ms:
                c = _select(step, span=r["span"], dtype=r["dtype"], mode=r["mode"], shininess=m)
                hl.append(_f(c[0]["error_max"], 3) if c else "")
            lines.append(f"| {r['span']} | {r['dtype']} | {r['mode']} | "
                         f"{_f(r['error_max'], 3)} | " + " | ".join(hl)
                         + f" | {_ms(r['time_s'])} |")
        lines += [""]
    lines += ["![error against time](report.png)", "", "![stepping](stepping.png)", ""]
    return "\n".join(lines)


def report_files(out_dir: str | Path) -> list[Path]:
    """What write_report writes into `out_dir` (the command claims them before the run)."""
    out = Path(out_dir)
    return [out / "report.csv", out / "report.md", out / "report.png", out / "stepping.png"]


def write_report(report: Report, out_dir: str | Path, overwrite: bool = True) -> list[Path]:
    """overwrite=False (no --force): a file someone made there during the run is kept, a
    FileExistsError (the command claimed the names before it, not the files after)."""
    paths = report_files(out_dir)
    Path(out_dir).mkdir(parents=True, exist_ok=True)
    write_csv(report.rows, paths[0], overwrite)
    atomic_write_text(paths[1], markdown(report), overwrite)
    plot_pareto(report.rows, paths[2], overwrite)
    plot_stepping(report.rows, paths[3], overwrite)
    return paths
