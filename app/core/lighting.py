r"""The lighting equation, term by term, vectorized over points (OpenGL 2.1, 2.14.1).

What it computes by default is OpenGL's equation, in the lecture's names:

    i_tot = a_glob (x) m_amb + m_emi + sum_j c_spot,j d_j (i_amb,j + i_diff,j + i_spec,j)

(GL's c = e_cm + a_cm * a_cs + sum_j att_j spot_j (a_cm * a_cl,j + (n (.) VP_j) d_cm * d_cl,j
+ f_j (n (.) h_j)^s_rm s_cm * s_cl,j)). The lecture writes the per-light part as
c_spot (i_amb + d (i_diff + i_spec)), the ambient not attenuated: erratum E5, computed only
when a scene asks for it (`light_share`).

Every vector is in eye space, points are arrays of shape (N, 3) or their three coordinate
planes, colours (3,) or (N, 3) RGB; alpha comes from the diffuse material alone. Each
function takes `lecture=True` where the lecture writes a different formula (SEMANTICS.md,
E1..E8); the default is OpenGL's. `light` is the equation: a loop over the lights that calls
the term functions, one line each, and ends in i_tot.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from .model import ColorMaterial, Light, LightModel, Material, Object, Scene, spot_cos_cutoff
from .spaces import normalize, view_from_world

HALFWAY_EPS = 1e-12  # |l + v|^2 below this: l = -v, the halfway vector is undefined
ATTENUATION_FLOOR = 1e-6  # k0 + k1 d + k2 d^2 is never taken below this (no inf)
NORMAL_FLOOR = 1e-12  # an interpolated normal shorter than this is treated as zero
DIRECTION_FLOOR = 1e-30  # a vector shorter than this normalizes to zero, not NaN

# Every function keeps the float type of its vector inputs (float64, float32 or float16), so
# the report can measure what the same equation gives in each; colours given as tuples are
# cast to that type. In float64 nothing changes.
#
# Points are worked on as three coordinate arrays (structure of arrays), never as (N, 3) rows
# broadcast against (3,) colours: numpy's inner loops are then long and contiguous, which
# made the whole equation about twice as fast (issue 13's re-shade). A vector is taken as an
# (N, 3) or (3,) array or as a tuple of three components, each an (N,) array or a scalar (one
# vector for every point: a directional light's l, the infinite viewer's v). A colour term
# comes back as an (N, 3) view of (3, N) planes ((3,) where every input is one vector).
# `light` below calls these very functions: what the slides say is what renders.


def _float_type(*xs) -> np.dtype:
    """The float type the arrays among `xs` (or among a tuple's components) share (float64
    when none is a float array)."""
    types = set()
    for x in xs:
        for c in x if type(x) is tuple else (x,):
            dt = getattr(c, "dtype", None)  # arrays and numpy scalars
            if dt is not None and dt.kind == "f":
                types.add(dt)
    if len(types) == 1:
        return types.pop()
    return np.result_type(*types) if types else np.dtype(np.float64)


def _rgb(c, dtype) -> np.ndarray:
    """The RGB of a colour (or of (N, 3|4) colours) in `dtype`."""
    return np.asarray(c, dtype=dtype)[..., :3]


def _floor(value: float, dtype) -> float:
    """A positive floor that does not round to 0 in `dtype` (1e-300 is 0 in float32)."""
    return max(value, float(np.finfo(dtype).tiny))


def _normalize(v: np.ndarray, floor: float = DIRECTION_FLOOR) -> np.ndarray:
    """spaces.normalize in v's own float type: a zero vector stays zero instead of NaN."""
    length = np.sqrt(np.sum(v * v, axis=-1, keepdims=True))
    return v / np.maximum(length, _floor(floor, v.dtype))


def _vec(x, t) -> tuple:
    """A vector's three components in float type t (views of an array's columns)."""
    if type(x) is tuple:
        a, b, c = x
        if getattr(a, "dtype", None) == t == getattr(b, "dtype", None) == getattr(c, "dtype", None):
            return x  # already planes of this type (as `light` hands them on)
        return tuple(np.asarray(c).astype(t, copy=False) for c in x)
    a = np.asarray(x, dtype=t)
    return a[..., 0], a[..., 1], a[..., 2]


def _shape(*vectors) -> tuple:
    """The points' shape, (N,) or () for one vector everywhere, of component tuples."""
    for v in vectors:
        for c in v:
            if np.ndim(c):
                return np.shape(c)
    return ()


def _times_rgb(k, rgb: np.ndarray, shape: tuple, t, out=None) -> np.ndarray:
    """k (per point) times an RGB (3,), channel by channel: an (N, 3) view of (3, N)
    planes (`out` when given)."""
    if not shape:  # one vector: one colour
        return np.asarray(k, dtype=t) * rgb
    out = np.empty((3,) + shape, dtype=t) if out is None else out
    for c in range(3):
        np.multiply(k, rgb[c], out=out[c])
    return out.T


def _keep(keep: dict | None, **values) -> None:
    """Record what a term was computed from (`keep`, the pixel record's breakdown)."""
    if keep is not None:
        keep.update(values)


def _dot3(x: tuple, y: tuple, t) -> np.ndarray:
    """x . y of component tuples, summed in order (x_0 y_0 + x_1 y_1) + x_2 y_2; float16 is
    accumulated in float32 and rounded once, as numpy's own sums and einsum do."""
    if t == np.float16:
        x = tuple(np.asarray(c, np.float32) for c in x)
        y = tuple(np.asarray(c, np.float32) for c in y)
    out = x[0] * y[0]
    out = out + x[1] * y[1]
    out = out + x[2] * y[2]
    return np.asarray(out).astype(t, copy=False)


def dot(x, y) -> np.ndarray:
    """x . y, per point."""
    t = _float_type(x, y)
    return _dot3(_vec(x, t), _vec(y, t), t)


def dot_pos(x, y) -> np.ndarray:
    """GL's x (.) y = max(x . y, 0)."""
    return np.maximum(dot(x, y), 0.0)


def spec_pow(x: np.ndarray, m: float) -> np.ndarray:
    """x^m for x >= 0 with GL's rule 0^0 = 1 (numpy agrees; llvmpipe's pow does not)."""
    x = np.asarray(x)
    return np.power(x, np.asarray(m, dtype=_float_type(x)))


# --- The terms, with the lecture's names ---------------------------------------------------


def a_glob(a_cs, m_amb) -> np.ndarray:
    """a_glob (x) m_amb: the light model's global ambient times the material's ambient."""
    t = _float_type(m_amb)
    return _rgb(a_cs, t) * _rgb(m_amb, t)


def m_emi(m) -> np.ndarray:
    """m_emi: the light the material itself emits."""
    return _rgb(m, _float_type(m))


def light_vector(s_pos, p, t) -> tuple[tuple, np.ndarray]:
    """l = (s_pos - p) / |s_pos - p| and the distance |s_pos - p| (a light at the point:
    l = 0)."""
    to_light = tuple(s - q for s, q in zip(_vec(s_pos, t), _vec(p, t), strict=True))
    dist = np.sqrt(_dot3(to_light, to_light, t))
    inv = np.maximum(dist, _floor(1e-300, t))
    return tuple(c / inv for c in to_light), dist


def view_vector(p, local_viewer: bool, t=None) -> tuple:
    """v: towards the eye, v = -p / |p|, or (0, 0, 1) for GL's infinite viewer (one vector
    for every point)."""
    t = _float_type(p) if t is None else t
    if not local_viewer:
        return t.type(0.0), t.type(0.0), t.type(1.0)
    minus_p = tuple(-c for c in _vec(p, t))
    length = np.maximum(np.sqrt(_dot3(minus_p, minus_p, t)), _floor(DIRECTION_FLOOR, t))
    return tuple(c / length for c in minus_p)


def i_amb(m_amb, s_amb) -> np.ndarray:
    """i_amb = m_amb (x) s_amb."""
    t = _float_type(m_amb, s_amb)
    return _rgb(m_amb, t) * _rgb(s_amb, t)


def i_diff(n, l, m_diff, s_diff, lecture: bool = False, n_l=None, out=None) -> np.ndarray:
    """i_diff = (n . l) m_diff (x) s_diff, with n . l taken as max(n . l, 0) (GL).
    lecture=True (E7): n . l as written, negative on the dark side. `n_l`: n . l where the
    caller has it already (the same number, not taken twice); `out`: (3, N) planes to
    write it into."""
    t = _float_type(n, l)
    n, l = _vec(n, t), _vec(l, t)
    n_l = _dot3(n, l, t) if n_l is None else n_l
    k = n_l if lecture else np.maximum(n_l, 0.0)
    return _times_rgb(k, _rgb(m_diff, t) * _rgb(s_diff, t), _shape(n, l), t, out)


def f_lit(n, l, n_l=None) -> np.ndarray:
    """GL's f_i: 1 where n . l > 0, else 0 (no highlight on the dark side)."""
    n_l = dot(n, l) if n_l is None else n_l
    return (n_l > 0.0).astype(n_l.dtype)


def halfway(l, v) -> tuple[tuple, np.ndarray]:
    """h = (l + v) / |l + v| and where it is defined (not where l = -v)."""
    t = _float_type(l, v)
    s = tuple(a + b for a, b in zip(_vec(l, t), _vec(v, t), strict=True))
    s2 = _dot3(s, s, t)
    ok = np.asarray(s2, dtype=np.float64) >= HALFWAY_EPS  # 1e-12 is 0 in float16
    if ok.all():  # the usual case: no point has l = -v
        inv = np.asarray(1.0 / np.sqrt(s2)).astype(t, copy=False)
    else:
        inv = np.where(ok, 1.0 / np.sqrt(np.where(ok, s2, 1.0)), 0.0).astype(t)
    return tuple(c * inv for c in s), ok


def reflect(n, l, n_l=None) -> tuple:
    """r = 2 (n . l) n - l."""
    t = _float_type(n, l)
    n, l = _vec(n, t), _vec(l, t)
    two_nl = 2.0 * (_dot3(n, l, t) if n_l is None else n_l)
    return tuple(two_nl * a - b for a, b in zip(n, l, strict=True))


def i_spec_blinn(n, l, v, m, m_spec, s_spec, lecture: bool = False, n_l=None,
                 keep: dict | None = None, out=None) -> np.ndarray:
    """GL: i_spec = f (n (.) h)^m m_spec (x) s_spec, h = (l + v)/|l + v|.
    lecture=True (E1): max(0, (h . v)^m), which does not depend on n.
    `keep` (a dict) gets h and spec_dot, the dot the power is taken of, as it is; n_l
    and out as in `i_diff`."""
    t = _float_type(n, l, v)
    n, l, v = _vec(n, t), _vec(l, t), _vec(v, t)
    n_l = _dot3(n, l, t) if n_l is None else n_l
    h, ok = halfway(l, v)
    if lecture:
        spec_dot = _dot3(h, v, t)  # h . v
        s = np.maximum(spec_pow(np.maximum(spec_dot, 0.0), m), 0.0)
    else:
        spec_dot = _dot3(n, h, t)  # n . h
        s = f_lit(n, l, n_l) * spec_pow(np.maximum(spec_dot, 0.0), m)
    if not ok.all():
        s = np.where(ok, s, 0.0)
    _keep(keep, h=h, spec_dot=spec_dot)
    return _times_rgb(s, _rgb(m_spec, t) * _rgb(s_spec, t), _shape(n, l, v), t, out)


def i_spec_phong(n, l, v, m, m_spec, s_spec, lecture: bool = False, n_l=None,
                 keep: dict | None = None, out=None) -> np.ndarray:
    """i_spec = f max(r . v, 0)^m m_spec (x) s_spec, r = 2 (n . l) n - l.
    lecture=True (E2): max(0, (r . v)^m) as written: no f, and the power of a negative
    number (a highlight on the back for even m, NaN for fractional m).
    `keep` (a dict) gets r and spec_dot = r . v; n_l and out as in `i_diff`."""
    t = _float_type(n, l, v)
    n, l, v = _vec(n, t), _vec(l, t), _vec(v, t)
    n_l = _dot3(n, l, t) if n_l is None else n_l
    r = reflect(n, l, n_l)
    spec_dot = _dot3(r, v, t)  # r . v
    if lecture:
        with np.errstate(invalid="ignore"):  # NaN stays NaN here: the inspector shows it
            s = np.maximum(spec_pow(spec_dot, m), 0.0)
    else:
        s = f_lit(n, l, n_l) * spec_pow(np.maximum(spec_dot, 0.0), m)
    _keep(keep, r=r, spec_dot=spec_dot)
    return _times_rgb(s, _rgb(m_spec, t) * _rgb(s_spec, t), _shape(n, l, v), t, out)


def d(s_c: float, s_l: float, s_q: float, dist: np.ndarray) -> np.ndarray:
    """d = 1 / (s_c + s_l |s_pos - p| + s_q |s_pos - p|^2); the denominator is floored at
    ATTENUATION_FLOOR so all-zero coefficients or d = 0 with s_c = 0 stay finite."""
    return 1.0 / np.maximum(s_c + s_l * dist + s_q * dist * dist, ATTENUATION_FLOOR)


def c_spot(l, s_dir, s_exp: float, cutoff_deg: float, lecture: bool = False,
           keep: dict | None = None) -> np.ndarray:
    """c_spot = max(-l . s_dir, 0)^s_exp inside the cone (-l . s_dir >= cos(cutoff)),
    0 outside, 1 with no cone (cutoff = model.NO_CONE, GL). lecture=True (E6): no cone at
    all. `keep` (a dict) gets spot_cos = -l . s_dir."""
    t = _float_type(l)
    spot_cos = _dot3(_vec(l, t), tuple(-c for c in _vec(s_dir, t)), t)  # -l . s_dir
    _keep(keep, spot_cos=spot_cos)
    cos_cut = spot_cos_cutoff(cutoff_deg)
    if cos_cut <= -1.0 and not lecture:
        return np.ones(np.shape(spot_cos), dtype=t)
    c = spec_pow(np.maximum(spot_cos, 0.0), s_exp)
    if lecture:
        return c
    return np.where(spot_cos >= cos_cut, c, 0.0)


def light_share(amb, diff, spec, att, spot, lecture_e5: bool, out=None
                ) -> tuple[np.ndarray, np.ndarray]:
    """One light's (primary, secondary) share of i_tot from its terms i_amb (3,), i_diff
    and i_spec (N, 3); att (d) and spot (c_spot) are (N,) arrays, or None where they are 1
    (nothing to scale, nothing computed). `out`: (2, 3, N) planes for the two shares, which
    may be i_diff's and i_spec's own (each is then overwritten by its share).
    GL:              c_spot d (i_amb + i_diff)   and   c_spot d i_spec
    lecture (E5):    c_spot (i_amb + d i_diff)   and   c_spot d i_spec"""
    diff, spec = diff.T, spec.T  # (3, N) planes
    k = None if att is None and spot is None else \
        att if spot is None else spot if att is None else att * spot  # c_spot d
    e5 = lecture_e5 and att is not None
    primary, secondary = np.empty((2,) + diff.shape, dtype=diff.dtype) if out is None else out
    if k is None:
        secondary = spec
    for c in range(3):  # in place, each product and sum as written above
        p = primary[c]
        if e5:
            np.multiply(diff[c], att, out=p)  # d i_diff
            p += amb[c]
            if spot is not None:
                p *= spot
        else:
            np.add(diff[c], amb[c], out=p)
            if k is not None:
                p *= k
        if k is not None:
            np.multiply(spec[c], k, out=secondary[c])
    return primary.T, secondary.T


def attenuation_gain_at_source(s_c: float, s_l: float, s_q: float) -> float:
    """E4: the lecture's rule s_c + s_l + s_q <= 1 does not stop d > 1; at distance 0 the
    light is multiplied by 1 / s_c (10x for s_c = 0.1). With s_c = 0 that is undefined and
    this gives the guard's 1 / ATTENUATION_FLOOR (the formula panel says so)."""
    return float(d(s_c, s_l, s_q, np.array(0.0)))


# --- Materials after glColorMaterial -------------------------------------------------------

_CM_CHANNELS = {
    "ambient": ("ambient",),
    "diffuse": ("diffuse",),
    "specular": ("specular",),
    "emission": ("emission",),
    "ambient_and_diffuse": ("ambient", "diffuse"),
}


def _with_color(material: Material, cm: ColorMaterial, color) -> Material:
    return replace(material, **{ch: tuple(color) for ch in _CM_CHANNELS[cm.mode]})


def resolve_materials(obj: Object) -> tuple[Material, Material]:
    """The front and back materials an object is lit with, after glColorMaterial."""
    front, back = obj.material, obj.back
    cm = obj.color_material
    if cm is not None:
        if cm.face in ("front", "front_and_back"):
            front = _with_color(front, cm, obj.color)
        if cm.face in ("back", "front_and_back"):
            back = _with_color(back, cm, obj.color)
    return front, back


# --- Lights in eye space -------------------------------------------------------------------


@dataclass(frozen=True, eq=False)
class EyeLight:
    """A light as the shader sees it: position or direction and spot axis in eye space."""

    light: Light
    index: int  # GL_LIGHT<index>
    position: np.ndarray  # (3,) eye space; for directional lights the unit VP
    spot_direction: np.ndarray  # (3,) unit, eye space


def eye_lights(scene: Scene) -> list[EyeLight]:
    """The enabled lights, transformed by the camera's view matrix once per frame."""
    view = view_from_world(scene.camera)
    out = []
    for i, light in enumerate(scene.lights):
        if not light.enabled:
            continue
        if light.type == "directional":
            p = normalize(view[:3, :3] @ np.asarray(light.direction, dtype=np.float64))
        else:
            p = view[:3, :3] @ np.asarray(light.position, dtype=np.float64) + view[:3, 3]
        s = normalize(view[:3, :3] @ np.asarray(light.spot_direction, dtype=np.float64))
        out.append(EyeLight(light, i, p, s))
    return out


# --- The whole equation ----------------------------------------------------------------------


@dataclass(frozen=True)
class LightingOptions:
    specular: str = "blinn"  # blinn | phong
    local_viewer: bool = False
    separate_specular: bool = False
    lecture_form: frozenset[str] = frozenset()

    @classmethod
    def from_scene(cls, scene: Scene) -> LightingOptions:
        return cls(
            specular=scene.shading.specular,
            local_viewer=scene.light_model.local_viewer,
            separate_specular=scene.light_model.separate_specular,
            lecture_form=frozenset(scene.lecture_form),
        )


@dataclass(frozen=True, eq=False)
class LightTerms:
    """One light's terms at N points, as `light` computed and added them (the inspector's
    record reads these; nothing re-evaluates them)."""

    index: int  # GL_LIGHT<index>
    type: str
    l: np.ndarray  # (N, 3) unit, towards the light
    distance: np.ndarray  # (N,) |s_pos - p|, inf for a directional light
    d: np.ndarray  # (N,) attenuation, 1 where there is none
    spot_cos: np.ndarray | None  # (N,) -l . s_dir for a spotlight, else None
    c_spot: np.ndarray  # (N,) 1 where there is no spotlight
    n_dot_l: np.ndarray  # (N,) n . l as it is (before max(., 0))
    i_amb: np.ndarray  # (N, 3)
    i_diff: np.ndarray  # (N, 3)
    i_spec: np.ndarray  # (N, 3)
    h: np.ndarray | None  # (N, 3) Blinn's halfway vector, or None
    r: np.ndarray | None  # (N, 3) Phong's reflected vector, or None
    spec_dot: np.ndarray  # (N,) the dot the specular power is taken of, as it is: n . h
    #                       (GL's Blinn), h . v (E1) or r . v (Phong, E2)
    primary: np.ndarray  # (N, 3) this light's share of the primary colour
    secondary: np.ndarray  # (N, 3) and of the secondary (specular) colour


@dataclass(frozen=True, eq=False)
class Terms:
    """Every term of the equation at N points, for the pixel inspector."""

    a_glob: np.ndarray  # (3,) a_glob (x) m_amb
    m_emi: np.ndarray  # (3,)
    n: np.ndarray  # (N, 3)
    v: np.ndarray  # (N, 3)
    lights: tuple[LightTerms, ...]


@dataclass(frozen=True, eq=False)
class Lit:
    """The result of lighting N points: primary (emission, ambients, diffuse) and secondary
    (specular) RGB, their sum i_tot, alpha, and, when asked for, every term per light for
    the inspector."""

    primary: np.ndarray  # (N, 3)
    secondary: np.ndarray  # (N, 3)
    i_tot: np.ndarray  # (N, 3) primary + secondary, before clamping
    alpha: np.ndarray  # (N,)
    terms: Terms | None = None


def _stack(v: tuple, count: int, t) -> np.ndarray:
    """A component tuple as (N, 3) rows (for the inspector's breakdown)."""
    out = np.empty((count, 3), dtype=t)
    for k in range(3):
        out[:, k] = v[k]
    return out


# Points lit at a time: a block's temporaries stay in the core's cache (L2), which made a
# 150 000-point frame 2.7x faster than one pass over the whole arrays; every operation is
# per point, so the blocks give the same numbers as one pass.
LIGHT_BLOCK = 16384


def light(
    p_eye: np.ndarray,
    n: np.ndarray,
    material: Material,
    lights: list[EyeLight],
    light_model: LightModel,
    options: LightingOptions,
    breakdown: bool = False,
) -> Lit:
    """Light N eye-space points with unit normals n (zero normals light only the ambient,
    emission and, in the lecture's forms, what does not depend on n).
    breakdown=True keeps every term (`Lit.terms`) for the pixel inspector: the very arrays
    the colour was summed from."""
    t = _float_type(p_eye, n)  # float64, or float32 / float16 for the precision study
    p_eye, n = np.asarray(p_eye, dtype=t), np.asarray(n, dtype=t)
    count = len(p_eye)
    alpha = np.full(count, float(np.asarray(material.diffuse, t)[3]), dtype=t)
    # i_tot and its primary (emission, ambients, diffuse) and secondary (specular) parts,
    # kept apart for GL_SEPARATE_SPECULAR_COLOR: (3, N) planes, filled a block at a time
    i_tot, primary, secondary = np.empty((3, 3, count), dtype=t)
    if breakdown or count <= LIGHT_BLOCK:
        per_light, v = _light_block(p_eye, n, material, lights, light_model, options, t,
                                    (i_tot, primary, secondary), breakdown)
    else:
        for a in range(0, count, LIGHT_BLOCK):
            b = a + LIGHT_BLOCK
            _light_block(p_eye[a:b], n[a:b], material, lights, light_model, options, t,
                         (i_tot[:, a:b], primary[:, a:b], secondary[:, a:b]), False)
    terms = (Terms(a_glob(light_model.ambient, np.asarray(material.ambient, t)),
                   m_emi(np.asarray(material.emission, t)), n, _stack(v, count, t),
                   tuple(per_light))
             if breakdown else None)
    return Lit(primary.T, secondary.T, i_tot.T, alpha, terms)


def _light_block(p_eye, n, material: Material, lights: list[EyeLight],
                 light_model: LightModel, options: LightingOptions, t, out, breakdown: bool):
    """`light` at points p_eye (N, 3) into out = (i_tot, primary, secondary), (3, N) planes;
    returns the per-light terms (breakdown) and v. One line per term of the slides, each computed by
    the function of the term's name above (tests/core/test_one_equation.py holds them to
    it)."""
    lecture = options.lecture_form
    m_amb, m_diff = np.asarray(material.ambient, t), np.asarray(material.diffuse, t)
    m_spec, m_e = np.asarray(material.specular, t), np.asarray(material.emission, t)
    match options.specular:  # the function and its erratum
        case "blinn":
            i_spec, e_spec = i_spec_blinn, "E1"
        case "phong":
            i_spec, e_spec = i_spec_phong, "E2"
        case other:
            raise ValueError(f"unknown specular model {other!r} (blinn or phong)")
    count = len(p_eye)
    p, n = _vec(p_eye, t), _vec(n, t)
    v = view_vector(p, options.local_viewer, t)  # one vector for GL's infinite viewer
    i_tot, primary, secondary = out
    primary[...] = (a_glob(light_model.ambient, m_amb) + m_emi(m_e))[:, None]
    secondary[...] = 0.0
    per_light: list[LightTerms] = []
    # each light's terms kept for the record (breakdown), or made into its shares in place,
    # in planes that every light reuses
    shares = None if breakdown else np.empty((2, 3, count), dtype=t)
    into = (None, None) if breakdown else shares
    for el in lights:
        li = el.light
        kept = {} if breakdown else None  # what the terms were computed from
        if li.type == "directional":  # l: one vector for every point, at no distance
            l, dist = _vec(el.position, t), None
        else:
            l, dist = light_vector(el.position, p, t)
        # (1, 0, 0) is d = 1 exactly at every finite distance: not computed; no spot, no c_spot
        d_j = d(*li.attenuation, dist) if li.has_attenuation else None
        c_spot_j = c_spot(l, el.spot_direction, li.spot_exponent, li.spot_cutoff,
                          "E6" in lecture, kept) if li.type == "spot" else None
        n_l = _dot3(n, l, t)  # n . l, as it is
        i_amb_j = i_amb(m_amb, li.ambient)
        i_diff_j = i_diff(n, l, m_diff, li.diffuse, "E7" in lecture, n_l, into[0])
        i_spec_j = i_spec(n, l, v, material.shininess, m_spec, li.specular, e_spec in lecture,
                          n_l, kept, into[1])
        primary_j, secondary_j = light_share(i_amb_j, i_diff_j, i_spec_j, d_j, c_spot_j,
                                             "E5" in lecture, shares)
        primary += primary_j.T  # c_spot d (i_amb + i_diff)  (E5: c_spot (i_amb + d i_diff))
        secondary += secondary_j.T  # c_spot d i_spec
        if breakdown:
            per_light.append(_light_terms(el, count, t, kept, l, dist, d_j, c_spot_j, n_l,
                                          i_amb_j, i_diff_j, i_spec_j, primary_j, secondary_j))
    # i_tot = a_glob (x) m_amb + m_emi + sum_j c_spot,j d_j (i_amb,j + i_diff,j + i_spec,j)
    i_tot = np.add(primary, secondary, out=i_tot)  # = primary + secondary, in its planes
    return per_light, v


def _light_terms(el: EyeLight, count: int, t, kept: dict, l, dist, d_j, c_spot_j, n_l, i_amb_j,
                 i_diff_j, i_spec_j, primary_j, secondary_j) -> LightTerms:
    """One light's terms, as `_light_block` computed them, per point (1 where a term was not
    computed because it is 1)."""
    ones = np.ones(count, dtype=t)
    return LightTerms(
        index=el.index, type=el.light.type, l=_stack(l, count, t),
        distance=np.full(count, np.inf, dtype=t) if dist is None else dist,
        d=ones if d_j is None else d_j,
        spot_cos=None if c_spot_j is None else np.broadcast_to(kept["spot_cos"], (count,)),
        c_spot=ones if c_spot_j is None else np.broadcast_to(c_spot_j, (count,)),
        n_dot_l=np.broadcast_to(n_l, (count,)), i_amb=np.broadcast_to(i_amb_j, (count, 3)),
        i_diff=i_diff_j, i_spec=i_spec_j,
        h=_stack(kept["h"], count, t) if "h" in kept else None,
        r=_stack(kept["r"], count, t) if "r" in kept else None,
        spec_dot=np.broadcast_to(kept["spec_dot"], (count,)),
        primary=primary_j, secondary=secondary_j)


def lit_color(lit: Lit, separate_specular: bool) -> np.ndarray:
    """The (N, 4) colour GL hands to rasterization: i_tot clamped to [0, 1]; with
    GL_SEPARATE_SPECULAR_COLOR the primary and the secondary colour are clamped apart and
    summed later (after texturing, of which we have none) and clamped again. (An (N, 4)
    view of (4, N) planes.)"""
    i_tot = np.asarray(lit.i_tot)
    out = np.empty((4, len(i_tot)), dtype=i_tot.dtype)
    rgb = out[:3]
    with np.errstate(invalid="ignore"):
        if separate_specular:
            np.add(np.clip(lit.primary.T, 0.0, 1.0), np.clip(lit.secondary.T, 0.0, 1.0), out=rgb)
            np.clip(rgb, 0.0, 1.0, out=rgb)
        else:
            np.clip(i_tot.T, 0.0, 1.0, out=rgb)
    out[3] = np.clip(lit.alpha, 0.0, 1.0)
    return out.T


def primary_color(lit: Lit) -> np.ndarray:
    """The (N, 4) primary colour alone, clamped, with alpha: what GL interpolates beside the
    clamped secondary colour under GL_SEPARATE_SPECULAR_COLOR (3.9 Color Sum)."""
    primary = np.asarray(lit.primary)
    out = np.empty((4, len(primary)), dtype=primary.dtype)
    with np.errstate(invalid="ignore"):
        np.clip(primary.T, 0.0, 1.0, out=out[:3])
    out[3] = np.clip(lit.alpha, 0.0, 1.0)
    return out.T
