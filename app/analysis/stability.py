r"""The stiff and extreme cases of SEMANTICS.md through every renderer.

    results = run_stability()                 # every case
    write_stability(results, out_dir)         # stability.md, stability.csv, one PNG per case

Each case is a tiny scene (16x16 .. 64x64) built to hit one numerical trap, and, where a
scene cannot reach it, a direct evaluation of the function concerned. For each case:

- lecture: what the naive or lecture's form gives (evaluated here with numpy);
- cpu, gpu, fixed: what each renderer gives: finite or not (cpu: the float fragment colours
  before 8-bit rounding; gpu: `render_float`, an RGBA32F target that keeps NaN; fixed: only
  its 8-bit image exists), and the error against a careful float64 reference;
- guard: what the app does about it, and where.

The careful reference (`careful_*` below) is a second, independent float64 implementation
of GL's equation, fog and blending, written for these scenes: it takes only the geometry
(which fragment is where, with which weights) from the cpu renderer's geometry pass, and
computes powers near 1 as exp(m/2 log1p(-|n x h|^2)), divisions with explicit rules
(the app's documented ones: 0^0 = 1, attenuation floored at 1e-6, l = -v gives no
highlight, LINEAR fog with start == end is 1 before end and 0 from it).
"""

from __future__ import annotations

import csv
import io
import math
import sys
import tempfile
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np
from PIL import Image, ImageDraw

from ..core import lighting as lt
from ..core.fog import fog_factor
from ..core.frame import to_unorm8, write_png_atomic
from ..core.mesh import build_mesh
from ..core.model import (
    Blend,
    Camera,
    Fog,
    Light,
    LightModel,
    Material,
    Object,
    Scene,
    Shading,
)
from ..core.output import atomic_write_text
from ..core.spaces import (
    clip_from_view,
    normal_matrix,
    view_from_world,
    window_from_ndc,
    world_from_object,
)
from ..cpu.geometry import build_geometry, interpolate
from ..cpu.pipeline import CpuRenderer
from ..cpu.raster import rasterize_edges, rasterize_scanline, span_incremental
from ..cpu.shading import fragment_colors
from ..fixed.glcode import fixed_verdict
from ..fixed.renderer import FixedRenderer
from .metrics import silhouette_band

SIZE = (32, 32)
BLACK = (0.0, 0.0, 0.0, 1.0)
CAMERA = Camera(eye=(0.0, 0.0, 3.0), fov_y=60.0, near=0.5, far=20.0)
GREY = Material(ambient=(0.2, 0.2, 0.2, 1.0), diffuse=(0.3, 0.3, 0.3, 1.0),
                specular=(0.5, 0.5, 0.5, 1.0), shininess=16.0)
HALFWAY_EPS = 1e-12  # the app's rule, restated: no highlight where |l + v|^2 < this
ATTENUATION_FLOOR = 1e-6
NORMAL_FLOOR = 1e-12
FOG_EXPONENT_CAP = 700.0


# --- The careful float64 reference ------------------------------------------------------------


def careful_pow_near_one(cos: np.ndarray, sin2: np.ndarray, m: float) -> np.ndarray:
    """cos^m for cos = cos(theta) >= 0 given sin^2(theta) too: exp(m/2 log1p(-sin^2)) keeps
    the full precision of 1 - cos that cos itself has lost; 0^0 = 1 (GL)."""
    out = np.zeros_like(cos)
    if m == 0.0:
        return np.ones_like(cos)
    pos = cos > 0.0
    with np.errstate(divide="ignore"):
        out[pos] = np.exp(0.5 * m * np.log1p(-np.minimum(sin2[pos], 1.0)))
    return out


def _unit(v: np.ndarray, floor: float) -> tuple[np.ndarray, np.ndarray]:
    length = np.sqrt(np.sum(v * v, axis=-1))
    ok = length > floor
    out = np.zeros_like(v)
    out[ok] = v[ok] / length[ok, None]
    return out, ok


def careful_light(scene: Scene, material: Material, p: np.ndarray, n: np.ndarray) -> np.ndarray:
    """(N, 4) GL colour at eye-space points p with normals n (renormalized here, with the
    app's floor), clamped to [0, 1]: GL 2.1 2.14.1 written out again, in float64."""
    view = view_from_world(scene.camera)
    lm = scene.light_model
    n, _ = _unit(np.asarray(n, dtype=np.float64), NORMAL_FLOOR)
    count = len(p)
    m_amb, m_diff = np.array(material.ambient[:3]), np.array(material.diffuse[:3])
    m_spec, m_emi = np.array(material.specular[:3]), np.array(material.emission[:3])
    m = float(material.shininess)
    if lm.local_viewer:
        v, _ = _unit(-p, 1e-300)
    else:
        v = np.tile([0.0, 0.0, 1.0], (count, 1))
    c = np.tile(m_emi + np.array(lm.ambient[:3]) * m_amb, (count, 1))
    spec_sum = np.zeros((count, 3))
    for light in scene.enabled_lights if scene.lighting else ():
        if light.type == "directional":
            l_vec = np.tile(view[:3, :3] @ np.array(light.direction, dtype=np.float64),
                            (count, 1))
            l_vec, _ = _unit(l_vec, 0.0)
            att = np.ones(count)
        else:
            pos = view[:3, :3] @ np.array(light.position, dtype=np.float64) + view[:3, 3]
            l_vec, _ = _unit(pos - p, 0.0)  # 0 where the point is the light
            dist = np.sqrt(np.sum((pos - p) ** 2, axis=1))
            k0, k1, k2 = light.attenuation
            att = 1.0 / np.maximum(k0 + k1 * dist + k2 * dist * dist, ATTENUATION_FLOOR)
        spot = np.ones(count)
        if light.type == "spot":
            s_dir = view[:3, :3] @ np.array(light.spot_direction, dtype=np.float64)
            s_dir /= np.linalg.norm(s_dir)
            cos_dir = -(l_vec @ s_dir)
            if light.has_cone:
                inside = cos_dir >= light.cos_cutoff
                spot = np.where(inside, np.maximum(cos_dir, 0.0) ** light.spot_exponent
                                if light.spot_exponent else 1.0, 0.0)
        n_l = np.sum(n * l_vec, axis=1)
        lit = n_l > 0.0
        if scene.shading.specular == "blinn":
            s = l_vec + v
            s2 = np.sum(s * s, axis=1)
            h, _ = _unit(s, 0.0)
            defined = s2 >= HALFWAY_EPS
            cos = np.sum(n * h, axis=1)
            sin2 = np.sum(np.cross(n, h) ** 2, axis=1)
        else:
            r = 2.0 * n_l[:, None] * n - l_vec
            defined = np.ones(count, dtype=bool)
            cos = np.sum(r * v, axis=1)
            sin2 = np.sum(np.cross(r, v) ** 2, axis=1)
        spec = np.where(lit & defined, careful_pow_near_one(cos, sin2, m), 0.0)
        k = (att * spot)[:, None]
        amb = m_amb * np.array(light.ambient[:3])
        diff = np.maximum(n_l, 0.0)[:, None] * (m_diff * np.array(light.diffuse[:3]))
        # 0 * (1 / floor) stays 0: the product is taken term by term, never inf * 0
        c += k * (amb + diff)
        spec_sum += k * (spec[:, None] * (m_spec * np.array(light.specular[:3])))
    if lm.separate_specular:
        rgb = np.clip(c, 0.0, 1.0) + np.clip(spec_sum, 0.0, 1.0)
    else:
        rgb = c + spec_sum
    alpha = np.full((count, 1), min(max(material.diffuse[3], 0.0), 1.0))
    return np.concatenate([np.clip(rgb, 0.0, 1.0), alpha], axis=1)


def careful_fog_factor(fog: Fog, z: np.ndarray) -> np.ndarray:
    z = np.asarray(z, dtype=np.float64)
    if fog.mode == "linear":  # the others: _exp_fog, which knows each
        if fog.end == fog.start:
            return np.where(z < fog.end, 1.0, 0.0)
        return np.clip((fog.end - z) / (fog.end - fog.start), 0.0, 1.0)
    if fog.density == 0.0:
        return np.ones_like(z)
    with np.errstate(over="ignore"):
        f = _exp_fog(fog.mode, fog.density * z)
    return np.clip(f, 0.0, 1.0)


def _exp_fog(mode: str, dz):
    """EXP's e^{-dz} or EXP2's e^{-dz^2}, as written (no guard: the careful and the naive
    forms)."""
    match mode:
        case "exp":
            return np.exp(-dz)
        case "exp2":
            return np.exp(-(dz * dz))
        case _:
            raise ValueError(f"not an exponential fog mode: {mode!r}")


_FACTORS: dict[str, Callable] = {
    "ZERO": lambda s, d: np.zeros_like(s),
    "ONE": lambda s, d: np.ones_like(s),
    "SRC_ALPHA": lambda s, d: np.repeat(s[:, 3:4], 4, axis=1),
    "ONE_MINUS_SRC_ALPHA": lambda s, d: np.repeat(1.0 - s[:, 3:4], 4, axis=1),
    "SRC_COLOR": lambda s, d: s,
    "DST_COLOR": lambda s, d: d,
    "ONE_MINUS_DST_COLOR": lambda s, d: 1.0 - d,
}


@dataclass(frozen=True, eq=False)
class Careful:
    """The careful reference image: float RGBA before the last 8-bit rounding, where a
    fragment lands, and the cpu geometry pass it was computed on."""

    rgba: np.ndarray  # (H, W, 4) float64
    covered: np.ndarray  # (H, W) bool
    geo: object


def careful_reference(scene: Scene, size: tuple[int, int] = SIZE) -> Careful:
    width, height = size
    geo = build_geometry(scene, size)
    ops = geo.ops
    colors = np.zeros((len(ops.pixel), 4))
    for g, fr in zip(geo.objects, geo.fragments, strict=True):
        if not len(fr.sel):
            continue
        obj = g.obj
        if not scene.lighting:
            c = np.tile(np.clip(np.asarray(obj.color, dtype=np.float64), 0.0, 1.0),
                        (len(fr.sel), 1))
        elif scene.shading.model == "phong":
            p = interpolate(fr.w, fr.vidx, g.p_eye)
            n = interpolate(fr.w, fr.vidx, g.mesh.normals @ _normal_eye(scene, obj).T)
            c = careful_light(scene, obj.material, p, n)
        else:
            vc = careful_light(scene, obj.material, g.p_eye, g.mesh.normals
                               @ _normal_eye(scene, obj).T)
            c = vc[fr.vidx[:, 2]] if scene.shading.model == "flat" else interpolate(
                fr.w, fr.vidx, vc)
        if scene.fog is not None:
            p = interpolate(fr.w, fr.vidx, g.p_eye)
            z = np.abs(p[:, 2]) if scene.fog.distance == "eye_z" else np.linalg.norm(p, axis=1)
            f = careful_fog_factor(scene.fog, z)[:, None]
            c = np.concatenate([f * c[:, :3] + (1.0 - f) * np.array(scene.fog.color[:3]),
                                c[:, 3:]], axis=1)
        colors[fr.sel] = c
    buffer = np.tile(np.asarray(scene.background, dtype=np.float64), (width * height, 1))
    buffer = to_unorm8(buffer) / 255.0
    final = buffer.copy()
    for layer in range(int(ops.layer.max()) + 1 if len(ops.layer) else 0):
        at = np.flatnonzero(ops.layer == layer)
        px = ops.pixel[at]
        src = np.clip(colors[at], 0.0, 1.0)
        out = src.copy()
        for k, i in enumerate(at):
            b = scene.objects[ops.obj[i]].blend
            if b is not None:
                dst = buffer[px[k]][None]
                out[k] = np.clip(src[k:k + 1] * _FACTORS[b.src](src[k:k + 1], dst)
                                 + dst * _FACTORS[b.dst](src[k:k + 1], dst), 0.0, 1.0)[0]
        final[px] = out  # unrounded: the reference value itself
        buffer[px] = to_unorm8(out) / 255.0  # what the 8-bit buffer then holds
    covered = np.zeros(width * height, dtype=bool)
    covered[ops.pixel] = True
    return Careful(final.reshape(height, width, 4), covered.reshape(height, width), geo)


def _normal_eye(scene: Scene, obj: Object) -> np.ndarray:
    return normal_matrix(view_from_world(scene.camera) @ world_from_object(obj))


# --- Running the renderers -----------------------------------------------------------------------


@dataclass
class Outcome:
    """What one renderer gave on one case."""

    renderer: str
    applies: bool = True
    why_not: str = ""
    image: np.ndarray | None = None  # (H, W, 4) uint8
    float_image: np.ndarray | None = None  # (H, W, 4) float, NaN kept (cpu, gpu)
    nan: int = 0  # pixels with a NaN channel in the float output (or fragments, cpu)
    inf: int = 0
    error_max: float = math.nan  # 1/255 against the careful reference, 8-bit output
    error_rms: float = math.nan
    error_float_max: float = math.nan  # the float output against it (cpu, gpu)
    pixels: int = 0
    off: int = 0  # compared pixels more than 2/255 off (SEMANTICS.md's tolerance)
    centre: tuple = ()
    note: str = ""
    error: str = ""  # an exception, if the renderer raised

    @property
    def finite(self) -> bool:
        return self.applies and not self.error and self.nan == 0 and self.inf == 0


def cpu_float(scene: Scene, size: tuple[int, int]) -> tuple[np.ndarray, int, int]:
    """The cpu renderer's colour of the top fragment at each pixel before 8-bit rounding
    (NaN kept), and how many fragments reaching the buffer had a NaN / an inf channel."""
    width, height = size
    geo = build_geometry(scene, size)
    with np.errstate(all="ignore"):
        colors = fragment_colors(scene, geo)  # the shading pass's own, lit and fogged
    nan = int(np.isnan(colors).any(axis=1).sum())
    inf = int(np.isinf(colors).any(axis=1).sum())
    image = np.zeros((width * height, 4))
    image[geo.ops.pixel] = colors  # sorted by pixel, then write order: the last one stays
    return image.reshape(height, width, 4), nan, inf


class Renderers:
    """The three renderers, made once for the whole suite."""

    def __init__(self, kinds=("cpu", "gpu", "fixed")):
        self.kinds = kinds
        self.gpu = None
        self.fixed = None
        self.unavailable: dict[str, str] = {}
        if "gpu" in kinds:
            try:
                from ..gpu.renderer import GpuRenderer  # noqa: PLC0415  (GL, when asked for)

                self.gpu = GpuRenderer()
            except Exception as exc:  # no EGL here
                self.unavailable["gpu"] = f"no gpu context: {exc}"
        if "fixed" in kinds:
            try:
                self.fixed = FixedRenderer()
            except Exception as exc:
                self.unavailable["fixed"] = f"no fixed-function context: {exc}"

    def close(self) -> None:
        if self.gpu is not None:
            self.gpu.release()
        if self.fixed is not None:
            self.fixed.close()

    def run(self, kind: str, scene: Scene, size, ref: Careful, band: np.ndarray) -> Outcome:
        out = Outcome(kind)
        if kind not in self.kinds:
            out.applies, out.why_not = False, "not run"
            return out
        if kind in self.unavailable:
            out.applies, out.why_not = False, self.unavailable[kind]
            return out
        if kind == "fixed":
            verdict = fixed_verdict(scene)
            if not verdict.applies:
                out.applies, out.why_not = False, verdict.why
                return out
        try:
            if kind == "cpu":
                out.image = CpuRenderer().render(scene, size).rgba8
                out.float_image, out.nan, out.inf = cpu_float(scene, size)
            elif kind == "gpu":
                out.image = self.gpu.render(scene, size).rgba8
                out.float_image = self.gpu.render_float(scene, size)
                covered = out.image[..., 3] > 0 if scene.background[3] == 0 else ref.covered
                bad = out.float_image[covered]
                out.nan = int(np.isnan(bad).any(axis=1).sum())
                out.inf = int(np.isinf(bad).any(axis=1).sum())
            else:
                frame = self.fixed.render(scene, size)
                out.image = frame.rgba8
                notes = frame.info.get("notes") or frame.info.get("gl_range_clamped")
                if notes:
                    out.note = str(notes)
        except Exception as exc:  # a crash is a finding: report it, go on
            out.error = f"{type(exc).__name__}: {exc}"
            return out
        _measure(out, ref, band)
        return out


def _measure(out: Outcome, ref: Careful, band: np.ndarray) -> None:
    h, w = ref.covered.shape
    out.centre = tuple(int(c) for c in out.image[h // 2, w // 2])
    mask = ref.covered & ~band
    if not mask.any():
        return
    diff = np.abs(out.image[mask].astype(np.float64) / 255.0 - ref.rgba[mask]) * 255.0
    out.error_max = float(diff.max())
    out.error_rms = float(np.sqrt(np.mean(diff * diff)))
    out.pixels = int(mask.sum())
    out.off = int((diff.max(axis=1) > 2.0).sum())
    if out.float_image is not None:
        f = out.float_image[mask].astype(np.float64)
        with np.errstate(invalid="ignore"):
            d = np.abs(f - ref.rgba[mask]) * 255.0
        out.error_float_max = float(np.nanmax(d)) if np.isfinite(d).any() else math.nan
        if not np.isfinite(d).all():
            out.error_float_max = math.inf


# --- The cases -----------------------------------------------------------------------------------


@dataclass
class Case:
    key: str
    title: str
    guard: str
    scene: Scene | None = None
    size: tuple[int, int] = SIZE
    lecture: Callable[[], str] | None = None  # the naive / lecture form, as text
    lecture_scene: Scene | None = None  # the lecture's form as a scene (errata switches)
    extra: Callable[[Renderers], list[str]] | None = None  # further measurements, as text
    expect: str = ""  # what a correct renderer gives here


@dataclass
class CaseResult:
    case: Case
    outcomes: dict[str, Outcome] = field(default_factory=dict)
    lecture: str = ""
    lecture_outcomes: dict[str, Outcome] = field(default_factory=dict)
    details: list[str] = field(default_factory=list)
    reference_centre: tuple = ()
    reference: Careful | None = None
    seconds: float = 0.0


def _facing_triangle(material=GREY, lights=(), shading="gouraud", specular="blinn",
                     rotate=(0.0, 0.0, 0.0), fog=None, local_viewer=False, camera=CAMERA,
                     size=2.0, lecture=()) -> Scene:
    return Scene(camera=camera, shading=Shading(model=shading, specular=specular),
                 light_model=LightModel(ambient=(0.2, 0.2, 0.2, 1.0), local_viewer=local_viewer),
                 lights=tuple(lights),
                 objects=(Object(mesh="triangle", mesh_params=(("size", size),), rotate=rotate,
                                 material=material),),
                 fog=fog, background=(0.0, 0.0, 0.0, 0.0), lecture_form=frozenset(lecture))


def _sphere(material=GREY, lights=(), shading="phong", specular="blinn", segments=24,
            scale=1.0, lecture=()) -> Scene:
    return Scene(camera=CAMERA, shading=Shading(model=shading, specular=specular),
                 light_model=LightModel(ambient=(0.2, 0.2, 0.2, 1.0)), lights=tuple(lights),
                 objects=(Object(mesh="sphere", mesh_params=(("rings", segments // 2),
                                                             ("segments", segments)),
                                 scale=(scale, scale, scale), material=material),),
                 background=(0.0, 0.0, 0.0, 0.0), lecture_form=frozenset(lecture))


def _np(expr: Callable[[], object]) -> str:
    with np.errstate(all="ignore"):
        try:
            v = expr()
        except Exception as exc:  # the naive form may raise: that is its result
            return f"{type(exc).__name__}: {exc}"
    return _fmt(v)


def _fmt(v) -> str:
    a = np.asarray(v, dtype=np.float64)
    if a.ndim == 0:
        x = float(a)
        return "NaN" if math.isnan(x) else ("inf" if x == math.inf else
                                            "-inf" if x == -math.inf else f"{x:.6g}")
    return "(" + ", ".join(_fmt(x) for x in a.ravel()) + ")"


def cases(tmp: Path) -> list[Case]:
    """Every case. `tmp` is a folder for the OBJ files some of them draw."""
    out: list[Case] = []
    white = dict(ambient=BLACK, diffuse=(1.0, 1.0, 1.0, 1.0), specular=(1.0, 1.0, 1.0, 1.0))

    # pow(x < 0, m): Phong's r . v goes negative on the lit side near the terminator.
    mat = replace(GREY, specular=(0.8, 0.8, 0.8, 1.0), shininess=2.5)
    lights = (Light(direction=(1.0, 0.0, 1.0), **white),)
    out.append(Case(
        "pow-negative", "pow(x, m) with x < 0 (Phong's r.v < 0 where n.l > 0, m = 2.5)",
        "i_spec_phong / GLSL spec_pow: max(r.v, 0) before pow, times f (lighting.py, "
        "lighting.glsl)",
        scene=_sphere(mat, lights, specular="phong"),
        lecture=lambda: f"(r.v)^2.5 at r.v = -0.3: {_np(lambda: np.power(-0.3, 2.5))}; "
                        f"(-0.3)^2 = {_np(lambda: np.power(-0.3, 2.0))} (a highlight on the dark "
                        "side for even m)",
        lecture_scene=_sphere(mat, lights, specular="phong", lecture=("E2",)),
        expect="finite; no highlight where r.v < 0"))

    # pow(0, 0): seen from behind, n.h < 0 while n.l > 0, so (n (.) h)^0 = 0^0.
    mat0 = replace(GREY, ambient=BLACK, shininess=0.0)
    back_light = (Light(direction=(0.6, 0.0, -0.8), **white),)
    out.append(Case(
        "pow-zero-zero", "pow(0, 0): shininess 0 and n (.) h = 0 (back face, n.l = 0.8)",
        "spec_pow: numpy's 0^0 = 1; GLSL `m == 0.0 ? 1.0 : pow(...)` (GL's rule, 0^0 = 1)",
        scene=_facing_triangle(mat0, back_light, rotate=(0.0, 180.0, 0.0)),
        lecture=lambda: f"numpy 0.0**0 = {_np(lambda: np.power(0.0, 0.0))}, the app's "
                        f"spec_pow(0, 0) = {_fmt(lt.spec_pow(np.array(0.0), 0.0))}; llvmpipe's "
                        "pow(0, 0) = exp2(0 * log2(0)) = exp2(0 * -inf) gives 0 (SEMANTICS.md)",
        expect="diffuse 0.3 * 0.8 + specular 0.5 * 0^0 = 0.74 (GL: 0^0 = 1)"))

    # l = -v: the halfway vector of opposite vectors.
    out.append(Case(
        "halfway-zero", "l = -v: h = normalize(l + v) = normalize(0) (back face, light behind)",
        "halfway(): specular 0 where |l + v|^2 < HALFWAY_EPS = 1e-12 (lighting.py); GLSL "
        "`if (s2 < 1e-12) return vec3(0)`",
        scene=_facing_triangle(GREY, (Light(direction=(0.0, 0.0, -1.0), **white),),
                               rotate=(0.0, 180.0, 0.0)),
        lecture=lambda: "h = (l + v) / |l + v| = "
                        + _np(lambda: np.zeros(3) / np.linalg.norm(np.zeros(3))),
        lecture_scene=_facing_triangle(GREY, (Light(direction=(0.0, 0.0, -1.0), **white),),
                                       rotate=(0.0, 180.0, 0.0), lecture=("E1",)),
        expect="diffuse 0.3 * 1 + ambient 0.04, no highlight"))

    # Very high shininess in float32: a highlight spread over the image with a tiny fov.
    for m in (1e4, 1e5, 1e6, 1e7):
        alpha = math.sqrt(24.0 / m)  # (n.h)^m = exp(-m a^2 / 8) ~ 0.05 at the corners
        cam = replace(CAMERA, fov_y=math.degrees(2.0 * alpha) / math.sqrt(2.0), near=1.0)
        out.append(Case(
            f"shininess-{m:.0e}", f"shininess {m:g} in float32 (Phong shading, local viewer)",
            "none in the renderers: GL caps shininess at 128 (the lesson loader and glcode "
            "clamp it); cpu computes in float64; SEMANTICS.md suggests exp(m/2 log1p(-|n x h|^2))",
            scene=_facing_triangle(replace(GREY, shininess=m),
                                   (Light(direction=(0.0, 0.0, 1.0), **white),),
                                   shading="phong", local_viewer=True, camera=cam),
            size=(32, 32),
            lecture=lambda m=m: "; ".join(_shininess_forms(m)),
            expect="the float64 highlight"))

    # Non-unit normals: a coarse sphere's interpolated normals, and a scaled sphere's.
    out.append(Case(
        "normal-interpolated", "interpolated normal shorter than 1 (Phong, 8-segment sphere: "
        "|n| down to cos(22.5) = 0.92 inside a triangle)",
        "ObjectFragments.n_eye: normalize(interpolate(n), NORMAL_FLOOR = 1e-12); GLSL "
        "normalize_floor(v_normal_eye, 1e-12)",
        scene=_sphere(replace(GREY, shininess=64.0), (Light(direction=(1.0, 1.0, 2.0), **white),),
                      segments=8),
        lecture=lambda: _unnormalized_note(),
        expect="the renormalized normal's colour"))
    out.append(Case(
        "normal-scaled", "object scaled by 0.25: the normal matrix makes normals 4 long",
        "cpu/gpu renormalize after the normal matrix; glcode enables GL_NORMALIZE for a "
        "scaled object",
        scene=_sphere(replace(GREY, shininess=16.0), (Light(direction=(1.0, 1.0, 2.0), **white),),
                      shading="gouraud", scale=0.25),
        size=(64, 64),
        lecture=lambda: "without renormalizing, n.l is 4x too large: diffuse 4 * 0.3 = 1.2, "
                        "clamped to 1",
        expect="the unit normal's colour"))

    # Cancelling normals: vertex normals a, -a, a: the interpolated normal is 0 on a line.
    a = np.array([0.6, 0.0, 0.8])
    obj_path = tmp / "cancelling.obj"
    obj_path.write_text(
        "# vertex normals a, -a, a: (1 - 2 w1) a is zero where w1 = 1/2\n"
        "v -2 -2 0\nv 2 -1.2 0\nv -0.4 2 0\n"
        f"vn {a[0]} {a[1]} {a[2]}\nvn {-a[0]} {-a[1]} {-a[2]}\n"
        "f 1//1 2//2 3//1\n")
    cancel = replace(_facing_triangle(GREY, (Light(direction=(0.6, 0.0, 0.8), **white),),
                                      shading="phong"),
                     objects=(Object(mesh=str(obj_path), material=GREY),))
    out.append(Case(
        "normal-cancelling", "interpolated normals that cancel (vertex normals a, -a, a)",
        "normalize with a floor: |n| < 1e-12 gives n = 0 (ambient and emission only), no NaN",
        scene=cancel,
        lecture=lambda: "n / |n| at the zero: " + _np(lambda: np.zeros(3) / 0.0)
                        + "; near it the direction flips between a and -a within a pixel",
        expect="finite; lit on one side of the line, dark on the other"))

    # Attenuation: all zero; and d = 0 with k0 = 0 (the light at a vertex).
    pt = dict(type="point", ambient=(0.1, 0.1, 0.1, 1.0), diffuse=(1.0, 1.0, 1.0, 1.0),
              specular=(1.0, 1.0, 1.0, 1.0))
    mat_rg = replace(GREY, diffuse=(0.8, 0.4, 0.0, 1.0), ambient=(0.2, 0.2, 0.0, 1.0))
    out.append(Case(
        "attenuation-zero", "attenuation k0 = k1 = k2 = 0 (point light at (0, 0, 1.5); "
        "material without blue or specular, so blue is 1/0 times 0)",
        "d(): 1 / max(k0 + k1 d + k2 d^2, ATTENUATION_FLOOR = 1e-6) (lighting.py, GLSL d())",
        scene=_facing_triangle(replace(mat_rg, specular=BLACK),
                               (Light(position=(0.0, 0.0, 1.5), constant_attenuation=0.0,
                                      **pt),)),
        lecture=lambda: f"1 / (0 + 0 d + 0 d^2) = {_np(lambda: 1.0 / np.float64(0.0))}; "
                        f"inf * 0 (a black channel) = {_np(lambda: np.inf * 0.0)}",
        expect="lit channels saturate at 1; a channel with no light (blue) stays 0"))
    out.append(Case(
        "attenuation-at-light", "d = 0 with k0 = 0: a point light exactly at a vertex "
        "(k = (0, 1, 0))",
        "d() floors the denominator; l = (P - p) / max(|P - p|, 1e-300) is 0 at the light "
        "(no NaN direction); GLSL max(dist, 1e-30)",
        scene=_facing_triangle(mat_rg, (Light(position=(-2.0, -2.0, 0.0), constant_attenuation=0.0,
                                              linear_attenuation=1.0, **pt),)),
        lecture=lambda: f"l = (P - p) / |P - p| = {_np(lambda: np.zeros(3) / 0.0)}, "
                        f"d = 1 / (0 + 1 * 0) = {_np(lambda: 1.0 / np.float64(0.0))}: the "
                        "vertex colour is NaN and Gouraud spreads it over the triangle",
        expect="finite; the vertex at the light saturates from the light's ambient"))

    # Fog.
    for end in (2.0, 3.0, 4.0):
        out.append(Case(
            f"fog-linear-start-end-{end:g}", f"LINEAR fog with start = end = {end:g} "
            "(the triangle is at |z| = 3)",
            "fog_factor: start == end gives 1 before end, 0 from it (the limit of (end - z) / 0); "
            "GLSL the same test",
            scene=_facing_triangle(GREY, (Light(direction=(0.0, 0.0, 1.0), **white),),
                                   fog=Fog(mode="linear", start=end, end=end,
                                           color=(0.0, 0.0, 1.0, 1.0))),
            lecture=lambda end=end: f"(end - z) / (end - start) at z = {3.0:g}: "
                                    f"{_np(lambda: (end - 3.0) / np.float64(0.0))}",
            expect="no fog" if end > 3 else "only fog"))
    for mode, density in (("exp", 3e38), ("exp2", 1e20), ("exp", 1e-30), ("exp", 0.0)):
        out.append(Case(
            f"fog-{mode}-{density:g}", f"{mode.upper()} fog, density {density:g} at z = 3",
            "fog_factor: density * z capped at 700 before exp (sqrt(700) for EXP2), density 0 "
            "is no fog even at z = inf; GLSL the same",
            scene=_facing_triangle(GREY, (Light(direction=(0.0, 0.0, 1.0), **white),),
                                   fog=Fog(mode=mode, density=density,
                                           color=(0.0, 0.0, 1.0, 1.0))),
            lecture=lambda mode=mode, density=density: _fog_naive(mode, density),
            expect="f = exp(-density z) in float64"))

    # Degenerate triangles and horizontal edges.
    deg_path = tmp / "degenerate.obj"
    deg_path.write_text(
        "# a triangle with a horizontal edge (y1 == y2) and one seen edge-on (x = 0 plane)\n"
        "v -1.5 -0.5 0\nv 1.5 -0.5 0\nv 0 1.5 0\nv 0 -1 -1\nv 0 1 -1\nv 0 0 1\n"
        "f 1 2 3\nf 4 5 6\n")
    deg = replace(_facing_triangle(GREY, (Light(direction=(0.0, 0.0, 1.0), **white),)),
                  objects=(Object(mesh=str(deg_path), material=GREY),))
    out.append(Case(
        "degenerate-triangle", "zero area in screen space (a triangle seen edge-on) and a "
        "horizontal edge y1 == y2",
        "rasterize_edges / rasterize_scanline skip area == 0; the scanline form evaluates "
        "edge 1-2 only for y < y2 and 2-3 only for y >= y2, so never divides by y1 - y2 = 0",
        scene=deg,
        lecture=lambda: "I_a = (I_1 (y - y_2) + I_2 (y_1 - y)) / (y_1 - y_2) at y = y_1 = y_2: "
                        + _np(lambda: (1.0 * 0.0 + 0.5 * 0.0) / np.float64(0.0))
                        + "; weights E / area with area 0: "
                        + _np(lambda: np.float64(1.0) / np.float64(0.0)),
        extra=lambda r: _scanline_degenerate(),
        expect="the edge-on triangle covers nothing; no NaN"))

    # Long spans with I += dI.
    ramp_path = tmp / "ramp.obj"
    ramp_path.write_text(
        "# a wide triangle whose vertex normals turn the diffuse term from 1 to 0 across it\n"
        "v -2 -1 0\nv 2 -1 0\nv -2 1 0\nvn 0 0 1\nvn 1 0 0.0001\nvn 0 0 1\n"
        "f 1//1 2//2 3//3\n")
    ramp = replace(_facing_triangle(replace(GREY, ambient=BLACK, diffuse=(1.0, 1.0, 1.0, 1.0),
                                            specular=BLACK),
                                    (Light(direction=(0.0, 0.0, 1.0), **white),)),
                   objects=(Object(mesh=str(ramp_path), material=replace(
                       GREY, ambient=BLACK, diffuse=(1.0, 1.0, 1.0, 1.0), specular=BLACK)),),
                   light_model=LightModel(ambient=BLACK),
                   shading=Shading(model="gouraud", interpolation="screen"))
    out.append(Case(
        "long-spans", "I_{x+1} = I_x + dI along spans (a Gouraud ramp, 64 px wide)",
        "the renderers evaluate I directly (cpu: edge functions in float64; llvmpipe: plane "
        "equations in float32); the incremental form is the lecture's, shown by "
        "rasterize_scanline(incremental=True, dtype) and the report",
        scene=ramp, size=(64, 64),
        lecture=lambda: _span_naive(),
        extra=lambda r: _scanline_incremental(ramp, (64, 64)),
        expect="a smooth ramp, error < 1/255"))

    # Additive blending.
    add = Scene(camera=CAMERA, lights=(), lighting=False,
                objects=(Object(mesh="triangle", mesh_params=(("size", 2.0),),
                                color=(0.7, 0.7, 0.7, 1.0)),
                         Object(mesh="triangle", mesh_params=(("size", 2.0),),
                                translate=(0.0, 0.0, 0.1), color=(0.7, 0.7, 0.7, 1.0),
                                blend=Blend("ONE", "ONE"), depth_mask=False)),
                background=(0.0, 0.0, 0.0, 0.0))
    out.append(Case(
        "additive-blend", "additive blending ONE, ONE: 0.7 + 0.7",
        "core/blend.py clamps to [0, 1] and rounds to 8 bits like an RGBA8 target; the gpu's "
        "RGBA32F target (render_float) does not clamp",
        scene=add,
        lecture=lambda: "0.7 + 0.7 = 1.4 (no clamp); in uint8 arithmetic 179 + 179 = "
                        + str(int((np.uint8(179).astype(np.uint16) + 179) % 256))
                        + " (wraps)",
        expect="1.0 (255) on an 8-bit target"))

    # Tiny near plane.
    tilt = math.radians(60.0)
    offset = (0.01 * math.sin(tilt), 0.0, 0.01 * math.cos(tilt))  # along the planes' normal
    for near in (1e-4, 0.5):
        zf = Scene(camera=Camera(eye=(0.0, 0.0, 10.0), fov_y=30.0, near=near, far=100.0),
                   lights=(), lighting=False,
                   objects=(Object(mesh="triangle", mesh_params=(("size", 4.0),),
                                   rotate=(0.0, 60.0, 0.0), color=(1.0, 0.0, 0.0, 1.0),
                                   name="back"),
                            Object(mesh="triangle", mesh_params=(("size", 4.0),),
                                   rotate=(0.0, 60.0, 0.0), translate=offset,
                                   color=(0.0, 1.0, 0.0, 1.0), name="front")),
                   background=(0.0, 0.0, 0.0, 0.0))
        out.append(Case(
            f"near-{near:g}", f"near plane {near:g}, far 100: two planes 0.01 apart at "
            "distance 10, tilted 60 degrees (red behind, drawn first; green in front)",
            "none in the renderers (GL's 24-bit depth); the lesson is: push the near plane "
            "out. The cpu reference keeps float64 depth, so it never z-fights",
            scene=zf, size=(64, 64),
            lecture=lambda near=near: _depth_codes(near),
            expect="green everywhere"))

    # A vertex on the eye plane (w = 0).
    floor = Scene(camera=CAMERA, shading=Shading(model="gouraud"),
                  lights=(Light(direction=(0.0, 1.0, 0.3), **white),),
                  objects=(Object(mesh="plane", mesh_params=(("divisions", 4), ("size", 12.0)),
                                  translate=(0.0, -1.0, 0.0), material=GREY),),
                  background=(0.0, 0.0, 0.0, 0.0))
    out.append(Case(
        "w-zero", "a floor with vertices on the eye plane (w = 0) and behind the eye",
        "_clip_triangles clips against the near and far planes before the divide by w; GL "
        "clips too",
        scene=floor,
        lecture=lambda: f"x / w with w = 0: {_np(lambda: np.float64(1.0) / np.float64(0.0))}; "
                        f"0 / 0 = {_np(lambda: np.float64(0.0) / np.float64(0.0))}",
        expect="the floor up to the near plane"))
    return out


# --- Per-case measurements beyond the images ----------------------------------------------------


def _shininess_forms(m: float) -> list[str]:
    """x^m near x = 1 in float32: numpy's pow against exp(m/2 log1p(-s^2)), both in float32,
    against float64, over angles that span the highlight."""
    theta = np.linspace(0.0, math.sqrt(6.0 / m), 2001)  # (cos t)^m from 1 down to ~e^-3
    truth = np.exp(0.5 * m * np.log1p(-np.sin(theta) ** 2))
    n = np.stack([np.sin(theta), np.zeros_like(theta), np.cos(theta)], axis=1).astype(np.float32)
    h = np.array([0.0, 0.0, 1.0], dtype=np.float32)
    cos32 = n @ h
    naive = np.power(cos32, np.float32(m))
    s2 = np.sum(np.cross(n, h) ** 2, axis=1, dtype=np.float32)
    robust = np.exp(np.float32(0.5 * m) * np.log1p(-s2))
    big = truth > 0.05

    def rel(x):
        return float(np.max(np.abs(x.astype(np.float64)[big] - truth[big]) / truth[big]))

    levels = len(np.unique(naive[big]))
    return [f"float32 pow(n.h, {m:g}): max relative error {rel(naive):.3g} over the highlight, "
            f"{levels} distinct values across {int(big.sum())} angles (banding)",
            f"float32 exp(m/2 log1p(-|n x h|^2)): max relative error {rel(robust):.3g}"]


def _unnormalized_note() -> str:
    n = np.array([math.cos(math.radians(22.5)), 0.0, 0.0])
    return (f"no renormalization: |n| = {n[0]:.3f} inside a triangle: diffuse x {n[0]:.3f}, "
            f"specular (n.h)^64 x {n[0] ** 64:.3g} at the highlight")


def _fog_naive(mode: str, density: float) -> str:
    z32 = np.float32(3.0)
    d32 = np.float32(density)
    with np.errstate(all="ignore"):
        dz = d32 * z32
        f32 = _exp_fog(mode, dz)
        inf_z = np.exp(-(np.float64(density) * np.inf))

    app = fog_factor(Fog(mode=mode, density=density), np.array([np.inf]))[0]
    return (f"float32: density * z = {_fmt(dz)}, f = {_fmt(f32)}; "
            f"at z = inf: exp(-{density:g} * inf) = {_fmt(inf_z)} (the app's fog_factor: "
            f"{_fmt(app)})")


def _depth_codes(near: float) -> str:
    """24-bit depth codes of the two planes at distances 10 and 9.99."""
    far = 100.0

    def code(dist):
        z_ndc = (far + near) / (far - near) - 2.0 * far * near / ((far - near) * dist)
        return int(math.floor((0.5 * z_ndc + 0.5) * (2**24 - 1) + 0.5))

    a, b = code(10.0), code(9.99)
    return (f"24-bit depth codes at distances 10 and 9.99 (facing the camera): {a} and {b}, "
            f"{a - b} apart")


def _span_naive() -> str:
    parts = []
    for dtype in (np.float16, np.float32):
        for span in (1000, 10000):
            got = span_incremental([0.0], [1.0], 0.0, float(span), 0.5, span, dtype)[:, 0]
            x = 0.5 + np.arange(span)
            err = float(np.max(np.abs(got.astype(np.float64) - x / span)))
            parts.append(f"{np.dtype(dtype).name} over {span} px: max error {err:.2g}")
    return "I += dI from 0 to 1: " + "; ".join(parts)


def _scanline_degenerate() -> list[str]:
    flat_top = np.array([[[2.0, 4.5], [12.0, 4.5], [7.0, 12.0]]])  # y1 == y2 on a centre row
    line = np.array([[[2.0, 2.0], [6.0, 6.0], [10.0, 10.0]]])  # collinear: area 0
    out = []
    for name, xy in (("horizontal edge on a pixel-centre row", flat_top),
                     ("collinear (area 0)", line)):
        with np.errstate(all="raise"):  # any 0/0 in the rasterizers would raise here
            try:
                e = rasterize_edges(xy, 16, 16)
                s = rasterize_scanline(xy, 16, 16)
                si = rasterize_scanline(xy, 16, 16, incremental=True, dtype=np.float32)
                finite = all(np.isfinite(f.lam).all() for f in (e, s, si))
                out.append(f"{name}: edge {len(e)} px, scanline {len(s)} px, incremental "
                           f"{len(si)} px, weights finite: {finite}, no floating-point "
                           "error raised")
            except FloatingPointError as exc:
                out.append(f"{name}: FloatingPointError in a rasterizer: {exc}")
    return out


def _scanline_incremental(scene: Scene, size) -> list[str]:
    """The ramp scene's window triangle through the lecture's scanline form, incremental in
    float16/32/64, against the edge-function weights (float64)."""
    obj = scene.objects[0]
    mesh = build_mesh(obj.mesh, obj.mesh_params)
    w, h = size
    m = clip_from_view(scene.camera, w / h) @ view_from_world(scene.camera) @ world_from_object(obj)
    clip = np.concatenate([mesh.positions, np.ones((len(mesh.positions), 1))], axis=1) @ m.T
    ndc = clip[:, :3] / clip[:, 3:]
    win = ndc @ window_from_ndc(w, h)[:3, :3].T + window_from_ndc(w, h)[:3, 3]
    xy = win[mesh.triangles][..., :2]
    ref = rasterize_edges(xy, w, h).sorted()
    out = []
    for dtype in (np.float16, np.float32, np.float64):
        got = rasterize_scanline(xy, w, h, incremental=True, dtype=dtype).sorted()
        if len(got) != len(ref):
            out.append(f"incremental {np.dtype(dtype).name}: {len(got)} px vs {len(ref)}")
            continue
        err = float(np.max(np.abs(got.lam - ref.lam)))
        out.append(f"cpu scanline, incremental in {np.dtype(dtype).name}: max weight error "
                   f"{err:.2g} over spans up to {w} px ({err * 255:.2g}/255 on this ramp)")
    return out


# --- The suite -----------------------------------------------------------------------------------


def run_case(case: Case, renderers: Renderers) -> CaseResult:
    t0 = time.perf_counter()
    result = CaseResult(case)
    if case.lecture is not None:
        result.lecture = case.lecture()
    if case.scene is not None:
        with np.errstate(all="ignore"):
            ref = careful_reference(case.scene, case.size)
        h, w = ref.covered.shape
        result.reference_centre = tuple(int(c) for c in to_unorm8(ref.rgba[h // 2, w // 2]))
        result.reference = ref
        ids = np.where(ref.covered, 0, -1)
        band = silhouette_band(ids)
        for kind in ("cpu", "gpu", "fixed"):
            out = renderers.run(kind, case.scene, case.size, ref, band)
            if out.image is not None:
                band_r = silhouette_band(np.where(out.image[..., 3] > 0, 0, -1))
                _measure(out, ref, band | band_r)
            result.outcomes[kind] = out
        if case.lecture_scene is not None:
            for kind in ("cpu", "gpu"):
                result.lecture_outcomes[kind] = renderers.run(kind, case.lecture_scene,
                                                              case.size, ref, band)
    if case.extra is not None:
        result.details += case.extra(renderers)
    result.seconds = time.perf_counter() - t0
    return result


def run_stability(kinds=("cpu", "gpu", "fixed"), only: tuple[str, ...] = (),
                  progress: bool = True) -> list[CaseResult]:
    renderers = Renderers(kinds)
    tmp = Path(tempfile.mkdtemp(prefix="argitasuna-stability-"))
    try:
        todo = [c for c in cases(tmp) if not only or c.key in only]
        results = []
        for i, case in enumerate(todo, 1):
            results.append(run_case(case, renderers))
            if progress:
                print(f"[{i:2d}/{len(todo)}] {results[-1].seconds:5.1f} s  {case.key}: "
                      + summary_line(results[-1]), file=sys.stderr, flush=True)
        return results
    finally:
        renderers.close()
        for p in tmp.iterdir():
            p.unlink()
        tmp.rmdir()


def summary_line(result: CaseResult) -> str:
    return ", ".join(f"{k} {cell(o, short=True)}" for k, o in result.outcomes.items())


def cell(o: Outcome, short: bool = False) -> str:
    """One renderer's result as a table cell."""
    if not o.applies:
        return "n/a" if short else f"n/a: {o.why_not}"
    if o.error:
        return f"**crash**: {o.error}"
    parts = []
    if o.renderer == "fixed":
        parts.append("8-bit only")
    elif o.finite:
        parts.append("finite")
    else:
        bad = []
        if o.nan:
            bad.append(f"NaN in {o.nan} px")
        if o.inf:
            bad.append(f"inf in {o.inf} px")
        parts.append("**" + ", ".join(bad) + "**")
    if math.isfinite(o.error_max):
        parts.append(f"max {o.error_max:.3g}/255")
        if o.off:
            parts.append(f"**{o.off}/{o.pixels} px over 2/255**")
    if not short and o.renderer == "gpu" and math.isfinite(o.error_float_max):
        parts.append(f"float target {o.error_float_max:.3g}/255")
    elif not short and o.renderer == "gpu" and o.error_float_max == math.inf:
        parts.append("float target non-finite")
    if not short and o.centre:
        parts.append(f"centre {o.centre[:3]}")
    return ", ".join(parts)


# --- Writing it out ------------------------------------------------------------------------------


CSV_FIELDS = ("case", "form", "renderer", "applies", "finite", "nan_px", "inf_px",
              "error_max", "error_rms", "error_float_max", "pixels", "centre", "note")


def write_csv(results: list[CaseResult], path: Path, overwrite: bool = True) -> None:
    text = io.StringIO(newline="")
    w = csv.writer(text)
    w.writerow(CSV_FIELDS)
    for r in results:
        for form, outcomes in (("gl", r.outcomes), ("lecture", r.lecture_outcomes)):
            for kind, o in outcomes.items():
                w.writerow([r.case.key, form, kind, o.applies, o.finite, o.nan, o.inf,
                            f"{o.error_max:.4g}", f"{o.error_rms:.4g}",
                            f"{o.error_float_max:.4g}", o.pixels,
                            " ".join(map(str, o.centre)), o.why_not or o.error or o.note])
    atomic_write_text(path, text.getvalue(), overwrite)


def case_image(result: CaseResult, scale: int = 4) -> np.ndarray:
    """Reference, cpu, gpu, fixed side by side (NaN pixels of a float output magenta,
    a renderer that does not apply grey), each `scale` times larger, labelled."""
    size = result.case.size
    w, h = size
    panels = []
    ref = result.reference
    labels = ["reference", "cpu", "gpu", "fixed"]
    images = [to_unorm8(ref.rgba)]
    rows = [("cpu", result.outcomes), ("gpu", result.outcomes), ("fixed", result.outcomes)]
    if result.lecture_outcomes:
        labels += ["lecture form: cpu", "lecture form: gpu"]
        rows += [("cpu", result.lecture_outcomes), ("gpu", result.lecture_outcomes)]
    for kind, outcomes in rows:
        o = outcomes.get(kind)
        if o is None or o.image is None:
            images.append(np.full((h, w, 4), (96, 96, 96, 255), dtype=np.uint8))
            continue
        img = o.image.copy()
        if o.float_image is not None:
            nan = np.isnan(o.float_image).any(axis=2)
            img[nan] = (255, 0, 255, 255)
        images.append(img)
    for img in images:
        rgb = img.copy()
        rgb[..., 3] = 255  # show what was drawn, not its alpha
        panels.append(np.kron(rgb, np.ones((scale, scale, 1), dtype=np.uint8)))
    gap = 4
    top = 14
    width = len(panels) * (w * scale) + (len(panels) - 1) * gap
    canvas = np.full((h * scale + top, width, 4), 255, dtype=np.uint8)
    for i, p in enumerate(panels):
        x = i * (w * scale + gap)
        canvas[top:, x:x + w * scale] = p
    im = Image.fromarray(canvas, "RGBA")
    draw = ImageDraw.Draw(im)
    for i, label in enumerate(labels):
        draw.text((i * (w * scale + gap) + 2, 1), label, fill=(0, 0, 0, 255))
    return np.asarray(im)


def markdown(results: list[CaseResult], seconds: float = 0.0, machine: str = "") -> str:
    lines = [
        "# Stiff and extreme cases",
        "",
        f"Written by `argitasuna stability` in {seconds:.0f} s" + (f" on {machine}" if machine
                                                                 else "") + ". "
        "Each case is a tiny scene drawn by every renderer, compared with a careful float64 "
        "reference (app/analysis/stability.py: GL's equation written out again, powers near "
        "1 as exp(m/2 log1p(-|n x h|^2)), the app's documented rules for 0^0, l = -v, the "
        "attenuation floor and LINEAR fog with start = end), away from a 1-pixel silhouette "
        "band. Errors are of the 8-bit images in 1/255 (0.5 is the rounding floor); 'float "
        "target' is the gpu's RGBA32F output (`render_float`) against the same reference. "
        "'finite' is checked on the float output: cpu fragment colours before rounding, the "
        "gpu's float target; fixed function only has its 8-bit image. `stability.csv` has "
        "every number; each case's picture (reference | cpu | gpu | fixed, then the lecture's "
        "form where the app has it as a scene; NaN in magenta, grey where a renderer does "
        "not apply) "
        "is `<case>.png`.",
        "",
    ]
    findings = _findings(results)
    lines += ["## Findings", ""] + [f"- {f}" for f in findings] + [""]
    lines += ["## Table", "",
              "| case | lecture's / naive form | cpu | gpu | fixed | guard |",
              "|---|---|---|---|---|---|"]
    for r in results:
        lec = r.lecture
        if r.lecture_outcomes:
            lec += "; as a scene (lecture form): " + ", ".join(
                f"{k} {cell(o, short=True)}" for k, o in r.lecture_outcomes.items())
        row = [f"**{r.case.key}**: {r.case.title}", lec]
        for kind in ("cpu", "gpu", "fixed"):
            o = r.outcomes.get(kind)
            row.append(cell(o) if o is not None else "")
        row.append(r.case.guard)
        lines.append("| " + " | ".join(x.replace("|", "/").replace("\n", " ") for x in row)
                     + " |")
    lines += ["", "## Cases", ""]
    for r in results:
        lines += [f"### {r.case.key}", "", r.case.title + ".", ""]
        if r.case.expect:
            lines.append(f"- Expected: {r.case.expect}; reference centre pixel "
                         f"{r.reference_centre[:3]}." if r.reference_centre else
                         f"- Expected: {r.case.expect}.")
        if r.lecture:
            lines.append(f"- Lecture's / naive form: {r.lecture}.")
        for kind, o in r.outcomes.items():
            lines.append(f"- {kind}: {cell(o)}" + (f" ({o.note})" if o.note else "") + ".")
        for kind, o in r.lecture_outcomes.items():
            lines.append(f"- {kind}, lecture form: {cell(o)}.")
        for d in r.details:
            lines.append(f"- {d}.")
        lines.append(f"- Guard: {r.case.guard}.")
        if r.case.scene is not None:
            lines += ["", f"![{r.case.key}]({r.case.key}.png)"]
        lines.append("")
    return "\n".join(lines)


def _off(r: CaseResult, kind: str) -> int:
    o = r.outcomes.get(kind)
    return o.off if o is not None and o.applies and not o.error else 0


def _blue_max(r: CaseResult, kind: str) -> int:
    o = r.outcomes.get(kind)
    return int(o.image[..., 2].max()) if o is not None and o.image is not None else 0


# Explanations of disagreements, each shown only when the run measures the disagreement.
EXPLAIN: list[tuple[str, Callable[[CaseResult], bool], Callable[[CaseResult], str]]] = [
    ("fog-linear-start-end-", lambda r: _off(r, "fixed") > 0 and r.case.key[-1] != "3",
     lambda r: f"{r.case.key}: fixed function (Mesa) disagrees on {_off(r, 'fixed')} px. "
     "Mesa's STATE_FOG_PARAMS_OPTIMIZED (src/mesa/program/prog_statevars.c) uses the scale "
     "1 instead of -1/(end - start) when start == end, so f = clamp(z - end, 0, 1): only fog "
     "before end, no fog from end + 1 on: the reverse of the app's rule. GL leaves the "
     "case undefined, so neither is wrong, but the three renderers cannot agree here "
     "(docs/DESIGN.md)"),
    ("fog-linear-start-end-3", lambda r: _off(r, "gpu") > 0 or _off(r, "cpu") > 0,
     lambda r: f"{r.case.key}: z = end exactly, on the rule's step: the gpu differs from the "
     f"reference on {_off(r, 'gpu')} px, fixed function on {_off(r, 'fixed')}, the cpu on "
     f"{_off(r, 'cpu')}: whether a fragment's |z_eye| rounds to just below 3 or to 3 "
     "(float32 on llvmpipe, float64 on the cpu) decides between no fog and only fog"),
    ("attenuation-zero", lambda r: _off(r, "fixed") > 0,
     lambda r: f"{r.case.key}: fixed function (Mesa) differs on {_off(r, 'fixed')} px: blue "
     f"reaches {_blue_max(r, 'fixed')}/255 although no term has any blue (material blue 0, "
     "no specular). The app's floor makes it 1e6 x 0 = 0; Mesa's 1/0 = inf times 0 is NaN, "
     "and the result is white, as if that NaN were saturated to 1 (SEMANTICS.md says a NaN "
     "written to an 8-bit target gives 0: this one is turned into 1 before that)"),
    ("attenuation-at-light", lambda r: _off(r, "fixed") > 0,
     lambda r: f"{r.case.key}: fixed function (Mesa) differs on {_off(r, 'fixed')} px: the "
     f"vertex at the light gets blue up to {_blue_max(r, 'fixed')}/255, which neither the "
     "ambient nor the diffuse term has (the material's blue is only in its specular), and "
     "Gouraud spreads it over the triangle. At d = 0 the direction to the light is "
     "undefined; the app takes l = 0 (no diffuse, no specular, only the attenuated ambient, "
     "saturated by the 1e6 floor), Mesa's inf and normalize(0) end up as light"),
    ("shininess-", lambda r: _off(r, "gpu") > 0,
     lambda r: f"{r.case.key}: the gpu's float32 pow (and its float32 n.h near 1) is "
     f"{r.outcomes['gpu'].error_max:.3g}/255 off at worst ({_off(r, 'gpu')} px over "
     "2/255); the cpu's float64 stays within rounding"),
    ("near-", lambda r: _off(r, "gpu") > 0 or _off(r, "fixed") > 0,
     lambda r: f"{r.case.key}: z-fighting: the back plane shows through on "
     f"{_off(r, 'gpu')} px of the gpu's image and {_off(r, 'fixed')} px of fixed "
     "function's (24-bit depth); the cpu keeps float64 depth and does not fight "
     f"({_off(r, 'cpu')} px)"),
]


def _findings(results: list[CaseResult]) -> list[str]:
    """What the table shows, case by case, in sentences."""
    out = []
    for r in results:
        for kind, o in r.outcomes.items():
            if o.applies and o.error:
                out.append(f"**{kind} crashes** on {r.case.key}: {o.error}.")
            elif o.applies and kind != "fixed" and not o.finite:
                out.append(f"**{kind} lets NaN/inf reach pixels** on {r.case.key} "
                           f"({o.nan} NaN, {o.inf} inf).")
    for r in results:
        for prefix, when, text in EXPLAIN:
            if r.case.key.startswith(prefix) and when(r):
                out.append(text(r) + ".")
    guarded_ok = all(o.finite for r in results for k, o in r.outcomes.items()
                     if k != "fixed" and o.applies)
    if guarded_ok:
        out.append("cpu and gpu give finite colours at every pixel of every case "
                   "(their guarded GL form).")
    for r in results:
        for kind, o in r.lecture_outcomes.items():
            if o.applies and not o.finite:
                out.append(f"The lecture's form as a scene ({r.case.key}): {kind} has NaN in "
                           f"{o.nan} px (written as 0 to the 8-bit target).")
    return out


def case_keys() -> list[str]:
    """Every case's key, in order (the cases are made in a folder removed at once)."""
    with tempfile.TemporaryDirectory(prefix="argitasuna-stability-") as tmp:
        return [c.key for c in cases(Path(tmp))]


def stability_files(out_dir: str | Path, keys) -> list[Path]:
    """What write_stability writes into `out_dir` for the cases `keys` (the command claims
    them before the run): the table, the CSV, one picture a case."""
    out = Path(out_dir)
    return [out / "stability.md", out / "stability.csv", *(out / f"{k}.png" for k in keys)]


def write_stability(results: list[CaseResult], out_dir: str | Path, seconds: float = 0.0,
                    machine: str = "", overwrite: bool = True) -> list[Path]:
    """overwrite=False (no --force): a file someone made there during the run is kept, a
    FileExistsError."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = stability_files(out, [])
    atomic_write_text(paths[0], markdown(results, seconds, machine), overwrite)
    write_csv(results, paths[1], overwrite)
    for r in results:
        if r.reference is not None:
            with np.errstate(all="ignore"):
                paths.append(write_png_atomic(out / f"{r.case.key}.png", case_image(r),
                                              overwrite=overwrite))
    return paths
