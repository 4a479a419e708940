r"""How one pixel's colour was made: a typed record of the computation that made it.

`CpuRenderer.inspect` fills it from the shading code's own results (`lighting.light` with
breakdown=True, the pipeline's fragments and weights); the pixel inspector, the formula
overlay and `argitasuna inspect` only read it. Each piece says which formula it is:

    lighting   i_tot = a_glob (x) m_amb + m_emi + sum_j c_spot d (i_amb + i_diff + i_spec)
               (GL; E5: c_spot (i_amb + d (i_diff + i_spec))), clamped to [0, 1]
    flat       the provoking vertex's lit colour (GL: the triangle's last vertex)
    Gouraud    lesson 03's slide, with 1, 2, 3 the vertices sorted by screen y (1 = top):
               I_a = I_1 + (I_2 - I_1) (y_s - y_1) / (y_2 - y_1)   (I_2, I_3 below vertex 2)
               I_b = I_1 + (I_3 - I_1) (y_s - y_1) / (y_3 - y_1)
               I_p = I_a + (I_b - I_a) (x_p - x_a) / (x_b - x_a),   I_{x+1} = I_x + dI
    Phong      the same for the normals N_a, N_b, N_p, then the lighting with n = N_p / |N_p|
    fog        c' = f c + (1 - f) c_fog (the lecture's phi = 1 - f; E3: phi = f)
    blending   sigma (x) src + delta (x) dst, then the 8-bit buffer
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..core import lighting as lt
from ..core.model import Material


@dataclass(frozen=True, eq=False)
class LightRecord:
    """One light's terms at the point, as `lighting.light` computed them."""

    index: int  # GL_LIGHT<index>
    type: str  # directional | point | spot
    l: np.ndarray  # (3,) unit, towards the light
    distance: float  # |s_pos - p| (inf: directional)
    d: float  # attenuation (1: none)
    spot_cos: float | None  # -l . s_dir (spotlights only)
    c_spot: float  # (1: not a spotlight)
    n_dot_l: float  # n . l before max(., 0)
    i_amb: np.ndarray  # (3,)
    i_diff: np.ndarray  # (3,)
    i_spec: np.ndarray  # (3,)
    h: np.ndarray | None  # Blinn's halfway vector
    r: np.ndarray | None  # Phong's reflected vector
    spec_dot: float  # what the specular power was taken of: n . h, h . v (E1) or r . v
    spec_dot_name: str  # which: "n·h", "h·v" or "r·v"
    primary: np.ndarray  # (3,) this light's share of the primary colour, as `light` added it
    secondary: np.ndarray  # (3,) and of the specular colour

    @property
    def total(self) -> np.ndarray:
        """(3,) this light's share of i_tot: primary + secondary, as `light` added them."""
        return self.primary + self.secondary

    def share(self, lecture_e5: bool) -> tuple[np.ndarray, np.ndarray]:
        """(primary, secondary) recombined from the three terms, d and c_spot by the one
        sum rule (`lighting.light_share`)."""
        one = np.ones(1)
        p, s = lt.light_share(self.i_amb, self.i_diff[None], self.i_spec[None],
                              self.d * one, self.c_spot * one, lecture_e5)
        return p[0], s[0]


@dataclass(frozen=True, eq=False)
class Lighting:
    """The lighting equation at one point (a pixel under Phong, a vertex otherwise)."""

    p: np.ndarray  # (3,) eye-space position
    n: np.ndarray  # (3,) the unit normal used (-n on a back face with two-sided lighting)
    v: np.ndarray  # (3,) towards the viewer
    material: Material  # after glColorMaterial, the side's
    a_glob: np.ndarray  # (3,) a_glob (x) m_amb
    m_emi: np.ndarray  # (3,)
    lights: tuple[LightRecord, ...]
    lecture_e5: bool  # the per-light sum in the lecture's form
    separate_specular: bool  # GL_SEPARATE_SPECULAR_COLOR: primary and secondary clamped apart
    primary: np.ndarray  # (3,) emission + ambients + diffuse, before clamping
    secondary: np.ndarray  # (3,) specular, before clamping
    alpha: float  # m_diff's alpha
    color: np.ndarray  # (4,) what GL hands on: clamped to [0, 1] (`lighting.lit_color`)

    @property
    def total(self) -> np.ndarray:
        """i_tot before clamping."""
        return self.primary + self.secondary

    def recombined(self) -> tuple[np.ndarray, np.ndarray]:
        """(primary, secondary) added up again from the pieces: a_glob (x) m_amb + m_emi +
        each light's share from its terms."""
        shares = [li.share(self.lecture_e5) for li in self.lights]
        primary = self.a_glob + self.m_emi + sum((p for p, _ in shares), np.zeros(3))
        return primary, sum((s for _, s in shares), np.zeros(3))

    def recombined_color(self) -> np.ndarray:
        p, s = self.recombined()
        lit = lt.Lit(p[None], s[None], (p + s)[None], np.array([self.alpha]))
        return lt.lit_color(lit, self.separate_specular)[0]


def _f(x) -> float:
    return float(np.asarray(x, dtype=np.float64).reshape(-1)[0])


def _v(x) -> np.ndarray:
    return np.array(np.asarray(x, dtype=np.float64)[:3], dtype=np.float64)


def lighting_at(lit: lt.Lit, k: int, p, material: Material, options: lt.LightingOptions
                ) -> Lighting:
    """Point k of a `light(..., breakdown=True)` result as a record."""
    t = lit.terms
    lights = tuple(
        LightRecord(
            index=int(li.index), type=str(li.type), l=_v(li.l[k]), distance=_f(li.distance[k]),
            d=_f(li.d[k]), spot_cos=None if li.spot_cos is None else _f(li.spot_cos[k]),
            c_spot=_f(li.c_spot[k]), n_dot_l=_f(li.n_dot_l[k]), i_amb=_v(li.i_amb[k]),
            i_diff=_v(li.i_diff[k]), i_spec=_v(li.i_spec[k]),
            h=None if li.h is None else _v(li.h[k]), r=None if li.r is None else _v(li.r[k]),
            spec_dot=_f(li.spec_dot[k]),
            spec_dot_name="r·v" if li.r is not None else
            "h·v" if "E1" in options.lecture_form else "n·h",
            primary=_v(li.primary[k]), secondary=_v(li.secondary[k]))
        for li in t.lights)
    color = lt.lit_color(lt.Lit(lit.primary[k:k + 1], lit.secondary[k:k + 1],
                                lit.i_tot[k:k + 1], lit.alpha[k:k + 1]),
                         options.separate_specular)[0]
    return Lighting(p=_v(p), n=_v(t.n[k]), v=_v(t.v[k]), material=material,
                    a_glob=_v(t.a_glob), m_emi=_v(t.m_emi), lights=lights,
                    lecture_e5="E5" in options.lecture_form,
                    separate_specular=options.separate_specular, primary=_v(lit.primary[k]),
                    secondary=_v(lit.secondary[k]), alpha=_f(lit.alpha[k]),
                    color=np.array(color, dtype=np.float64))


# --- Lesson 03's slide ------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class Scanline:
    """The scanline formulas at one pixel, for I (vertex colours, Gouraud) or N (vertex
    normals, Phong). Positions are GL window coordinates as the lecture writes them: x to
    the right, y up from the image's bottom edge, pixel centres at k + 0.5. Vertices 1, 2, 3
    are the triangle's sorted by y from the top (y_1 >= y_2 >= y_3); edge a is 1-2 above
    vertex 2 and 2-3 below it, edge b is 1-3."""

    quantity: str  # "I" or "N"
    order: tuple[int, int, int]  # the triangle corner (0, 1, 2) that is vertex 1, 2, 3
    x: tuple[float, float, float]  # x_1, x_2, x_3 (window, pixels)
    y: tuple[float, float, float]  # y_1 >= y_2 >= y_3 (y up)
    values: np.ndarray  # (3, K) I_1, I_2, I_3 (or N_1, N_2, N_3)
    y_s: float  # the scan line through the pixel's centre
    x_p: float  # the pixel's centre
    edge_a: tuple[int, int]  # (1, 2) or (2, 3)
    x_a: float
    x_b: float
    i_a: np.ndarray  # (K,)
    i_b: np.ndarray  # (K,)
    i_p: np.ndarray  # (K,)
    d_i: np.ndarray  # (K,) dI = (I_b - I_a) / (x_b - x_a), per pixel to the right
    x_start: float  # the span's first pixel centre on x_a's side
    steps: int  # pixels stepped from x_start to x_p
    i_stepped: np.ndarray  # (K,) I_a + dI (x_start - x_a), then I += +-dI `steps` times
    lam: np.ndarray  # (3,) the screen-space weights of corners 0, 1, 2 these formulas give


def _lerp(q1, q2, z1: float, z2: float, z: float):
    """The lecture's q = q_1 + (q_2 - q_1) (z - z_1) / (z_2 - z_1)."""
    return q1 + (q2 - q1) * ((z - z1) / (z2 - z1))


def scanline(xy: np.ndarray, values: np.ndarray, x_p: float, y_s: float,
             quantity: str = "I") -> Scanline | None:
    """Lesson 03's formulas for the pixel centre (x_p, y_s) of the triangle with GL window
    corners xy (3, 2) (y up) and per-corner values (3, K). None where the formulas divide
    by zero (the scan line misses the triangle, or x_a = x_b)."""
    xy = np.asarray(xy, dtype=np.float64)
    values = np.asarray(values, dtype=np.float64)
    order = np.argsort(-xy[:, 1], kind="stable")  # top first, as the rasterizer's scanline
    (x1, y1), (x2, y2), (x3, y3) = (tuple(float(c) for c in xy[k]) for k in order)
    q1, q2, q3 = values[order]
    if not (y3 <= y_s <= y1) or y3 == y1:
        return None
    if y_s > y2:
        edge_a = (1, 2)
        x_a, i_a = _lerp(x1, x2, y1, y2, y_s), _lerp(q1, q2, y1, y2, y_s)
    elif y3 != y2:
        edge_a = (2, 3)
        x_a, i_a = _lerp(x2, x3, y2, y3, y_s), _lerp(q2, q3, y2, y3, y_s)
    else:
        return None
    x_b, i_b = _lerp(x1, x3, y1, y3, y_s), _lerp(q1, q3, y1, y3, y_s)
    if x_b == x_a:
        return None
    i_p = _lerp(i_a, i_b, x_a, x_b, x_p)
    d_i = (i_b - i_a) / (x_b - x_a)
    # The incremental form: from the first pixel centre inside the span on x_a's side.
    step = 1 if x_b > x_a else -1
    x_start = (math.ceil(x_a - 0.5) + 0.5) if step > 0 else (math.floor(x_a - 0.5) + 0.5)
    steps = round((x_p - x_start) * step)
    if steps < 0:  # the centre sits on the span's end (the edge functions took it)
        x_start, steps = x_p, 0
    stepped = i_a + d_i * (x_start - x_a)
    for _ in range(steps):
        stepped = stepped + step * d_i
    eye = np.identity(3)[order]
    lam_a = _lerp(eye[0], eye[1], y1, y2, y_s) if edge_a == (1, 2) else \
        _lerp(eye[1], eye[2], y2, y3, y_s)
    lam = _lerp(lam_a, _lerp(eye[0], eye[2], y1, y3, y_s), x_a, x_b, x_p)
    return Scanline(quantity, tuple(int(k) for k in order), (x1, x2, x3), (y1, y2, y3),
                    values[order], float(y_s), float(x_p), edge_a, float(x_a), float(x_b),
                    i_a, i_b, i_p, d_i, float(x_start), int(steps), stepped, lam)


# --- After shading -------------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class FogRecord:
    distance: str  # "eye_plane" (|z_eye|) or "radial"
    z: float
    f: float  # GL's factor: 1 no fog, 0 only fog
    phi: float | None  # the lecture's phi as written (E3 only; else phi = 1 - f)
    color: np.ndarray  # (4,) c_fog
    after: np.ndarray  # (4,) the colour after fog


@dataclass(frozen=True, eq=False)
class BlendRecord:
    """One write into the colour buffer."""

    src_factor: str | None  # glBlendFunc's constants; None: no blending (the write replaces)
    dst_factor: str | None
    src: np.ndarray  # (4,) the fragment, after fog (unclamped)
    dst: np.ndarray  # (4,) what the 8-bit buffer held, as k / 255
    sigma: np.ndarray | None  # (4,) the source factor
    delta: np.ndarray | None  # (4,) the destination factor
    result: np.ndarray  # (4,) float, before quantization (clamped)
    rgba8: np.ndarray  # (4,) uint8: what the buffer holds afterwards


@dataclass(frozen=True, eq=False)
class ShadingRecord:
    """What the shading pass did for one fragment: the branch it took and its numbers
    (app/cpu/shading.py hands them back with the colours; `CpuRenderer.inspect` packages
    them into a FragmentRecord)."""

    color: np.ndarray  # (4,) the fragment's colour before fog
    lighting: Lighting | None = None  # Phong: at the pixel; flat: the provoking vertex (E8:
    #                                   the centroid with the face normal)
    flat_at: str | None = None  # "provoking" or "centroid" (E8)
    provoking: int | None = None  # the corner (0, 1, 2) whose colour a flat triangle takes
    vertex_lighting: tuple[Lighting, ...] | None = None  # Gouraud: the three corners'
    vertex_values: np.ndarray | None = None  # (3, 4) Gouraud: what is interpolated per corner
    corner_values: np.ndarray | None = None  # (3, K) the corner values interpolated that
    #                                          lesson 03's scanline explains: I or N
    quantity: str | None = None  # "I" (Gouraud's colours) or "N" (Phong's normals)
    note: str | None = None  # why there is no scanline: "unlit" or "flat"


@dataclass(frozen=True, eq=False)
class FragmentRecord:
    """One fragment that reached the colour buffer at the pixel, and how its colour came."""

    layer: int  # 0: the first write that stays, then the blended ones over it
    object: int
    name: str
    triangle: int  # within the object's mesh
    vertices: tuple[int, int, int]  # the triangle's vertex indices in the mesh
    front: bool
    depth: float  # window z
    p_eye: np.ndarray  # (3,) interpolated eye-space position
    shading: str  # flat | gouraud | phong
    interpolation: str  # perspective | screen
    weights: np.ndarray  # (3,) the weights the pipeline interpolated with (corners 0, 1, 2)
    lit: bool  # GL_LIGHTING
    gl_color: np.ndarray | None  # (4,) glColor, what an unlit fragment takes (clamped)
    lighting: Lighting | None  # Phong: at the pixel; flat: at the provoking vertex (E8: at
    #                            the centroid with the face normal); Gouraud, unlit: None
    flat_at: str | None  # "provoking" or "centroid" (E8)
    provoking: int | None  # the corner (0, 1, 2) whose colour a flat triangle takes
    vertex_lighting: tuple[Lighting, ...] | None  # Gouraud: the three corners' lighting
    vertex_values: np.ndarray | None  # (3, 4) Gouraud: what is interpolated per corner
    scanline: Scanline | None  # Gouraud: of I; Phong: of N; None for flat, unlit, clipped
    scanline_note: str | None  # why there is no scanline (flat, unlit, clipped, degenerate)
    color: np.ndarray  # (4,) before fog and blending
    fog: FogRecord | None
    blend: BlendRecord

    def recombined_color(self) -> np.ndarray:
        """The colour before fog added up again from the record's own pieces."""
        if not self.lit:
            return np.clip(self.gl_color, 0.0, 1.0)
        if self.shading == "gouraud":
            c = self.weights @ self.vertex_values
            with np.errstate(invalid="ignore"):
                return np.clip(c, 0.0, 1.0)
        return self.lighting.recombined_color()

    @property
    def perspective_difference(self) -> np.ndarray | None:
        """The perspective-correct value minus the lecture's screen-space I_p (Gouraud:
        colour; Phong: normal before normalizing)."""
        if self.scanline is None:
            return None
        return self.interpolated - self.scanline.i_p

    @property
    def interpolated(self) -> np.ndarray | None:
        """The scanline's quantity at the pixel from the pipeline's own weights (perspective-
        correct where the scene asks for it); None without a scanline."""
        if self.scanline is None:
            return None
        return self.weights @ self.scanline.values[np.argsort(self.scanline.order)]


@dataclass(frozen=True, eq=False)
class PixelRecord:
    """Everything that reached pixel (x, y) (row 0 at the top), in write order."""

    x: int
    y: int
    size: tuple[int, int]
    background: np.ndarray  # (4,) uint8, the cleared buffer
    fragments: tuple[FragmentRecord, ...]

    @property
    def rgba8(self) -> np.ndarray:
        """What the cpu renderer writes at the pixel."""
        return self.top.blend.rgba8 if self.fragments else self.background

    @property
    def top(self) -> FragmentRecord | None:
        """The last fragment written, the one the pixel shows (None: background)."""
        return self.fragments[-1] if self.fragments else None
