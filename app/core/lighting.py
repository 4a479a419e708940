r"""The lighting equation, term by term, vectorized over points (OpenGL 2.1, 2.14.1).

What it computes by default is OpenGL's equation, in the lecture's names:

    i_tot = a_glob (x) m_amb + m_emi + sum_j c_spot,j d_j (i_amb,j + i_diff,j + i_spec,j)

(GL's c = e_cm + a_cm * a_cs + sum_j att_j spot_j (a_cm * a_cl,j + (n (.) VP_j) d_cm * d_cl,j
+ f_j (n (.) h_j)^s_rm s_cm * s_cl,j)). The lecture writes the per-light part as
c_spot (i_amb + d (i_diff + i_spec)), the ambient not attenuated: erratum E5, computed only
when a scene asks for it (`light_share`).

Every vector is in eye space, points are arrays of shape (N, 3), colours (3,) or (N, 3)
RGB; alpha comes from the diffuse material alone. Each function takes `lecture=True` where
the lecture writes a different formula (SEMANTICS.md, E1..E8); the default is OpenGL's.
"""

from __future__ import annotations

from dataclasses import dataclass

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


def _float_type(*xs) -> np.dtype:
    """The float type the arrays among `xs` share (float64 when none is a float array)."""
    arrays = [x for x in xs if isinstance(x, np.ndarray) and x.dtype.kind == "f"]
    return np.result_type(*arrays) if arrays else np.dtype(np.float64)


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


def dot(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """x . y along the last axis. One side a single vector (a directional light's l, the
    infinite viewer's v): a matrix-vector product, several times faster than broadcasting."""
    x, y = np.asarray(x), np.asarray(y)
    if y.ndim == 1 and x.ndim == 2:
        return x @ y.astype(x.dtype, copy=False)
    if x.ndim == 1 and y.ndim == 2:
        return y @ x.astype(y.dtype, copy=False)
    return np.einsum("...k,...k->...", x, y)


def dot_pos(x: np.ndarray, y: np.ndarray) -> np.ndarray:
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


def i_amb(m_amb, s_amb) -> np.ndarray:
    """i_amb = m_amb (x) s_amb."""
    t = _float_type(m_amb, s_amb)
    return _rgb(m_amb, t) * _rgb(s_amb, t)


def i_diff(n, l, m_diff, s_diff, lecture: bool = False) -> np.ndarray:
    """i_diff = (n . l) m_diff (x) s_diff, with n . l taken as max(n . l, 0) (GL).
    lecture=True (E7): n . l as written, negative on the dark side."""
    n_l = dot(n, l) if lecture else dot_pos(n, l)
    t = n_l.dtype
    return n_l[..., None] * (_rgb(m_diff, t) * _rgb(s_diff, t))


def f_lit(n, l) -> np.ndarray:
    """GL's f_i: 1 where n . l > 0, else 0 (no highlight on the dark side)."""
    n_l = dot(n, l)
    return (n_l > 0.0).astype(n_l.dtype)


def halfway(l, v) -> tuple[np.ndarray, np.ndarray]:
    """h = (l + v) / |l + v| and where it is defined (not where l = -v)."""
    s = l + v
    s2 = dot(s, s)
    ok = np.asarray(s2, dtype=np.float64) >= HALFWAY_EPS  # 1e-12 is 0 in float16
    inv = np.where(ok, 1.0 / np.sqrt(np.where(ok, s2, 1.0)), 0.0).astype(s.dtype)
    return s * inv[..., None], ok


def reflect(n, l) -> np.ndarray:
    """r = 2 (n . l) n - l."""
    return 2.0 * dot(n, l)[..., None] * n - l


def i_spec_blinn(n, l, v, m, m_spec, s_spec, lecture: bool = False) -> np.ndarray:
    """GL: i_spec = f (n (.) h)^m m_spec (x) s_spec, h = (l + v)/|l + v|.
    lecture=True (E1): max(0, (h . v)^m), which does not depend on n."""
    h, ok = halfway(l, v)
    if lecture:
        s = np.maximum(spec_pow(np.maximum(dot(h, v), 0.0), m), 0.0)
    else:
        s = f_lit(n, l) * spec_pow(dot_pos(n, h), m)
    s = np.where(ok, s, 0.0)
    return s[..., None] * (_rgb(m_spec, s.dtype) * _rgb(s_spec, s.dtype))


def i_spec_phong(n, l, v, m, m_spec, s_spec, lecture: bool = False) -> np.ndarray:
    """i_spec = f max(r . v, 0)^m m_spec (x) s_spec, r = 2 (n . l) n - l.
    lecture=True (E2): max(0, (r . v)^m) as written: no f, and the power of a negative
    number (a highlight on the back for even m, NaN for fractional m)."""
    r = reflect(n, l)
    if lecture:
        with np.errstate(invalid="ignore"):  # NaN stays NaN here: the inspector shows it
            s = np.maximum(spec_pow(dot(r, v), m), 0.0)
    else:
        s = f_lit(n, l) * spec_pow(np.maximum(dot(r, v), 0.0), m)
    return s[..., None] * (_rgb(m_spec, s.dtype) * _rgb(s_spec, s.dtype))


def d(s_c: float, s_l: float, s_q: float, dist: np.ndarray) -> np.ndarray:
    """d = 1 / (s_c + s_l |s_pos - p| + s_q |s_pos - p|^2); the denominator is floored at
    ATTENUATION_FLOOR so all-zero coefficients or d = 0 with s_c = 0 stay finite."""
    return 1.0 / np.maximum(s_c + s_l * dist + s_q * dist * dist, ATTENUATION_FLOOR)


def c_spot(l, s_dir, s_exp: float, cutoff_deg: float, lecture: bool = False) -> np.ndarray:
    """c_spot = max(-l . s_dir, 0)^s_exp inside the cone (-l . s_dir >= cos(cutoff)),
    0 outside, 1 with no cone (cutoff = model.NO_CONE, GL). lecture=True (E6): no cone at
    all."""
    cos_dir = dot(-l, np.asarray(s_dir, dtype=_float_type(l)))
    cos_cut = spot_cos_cutoff(cutoff_deg)
    if cos_cut <= -1.0 and not lecture:
        return np.ones(cos_dir.shape, dtype=cos_dir.dtype)
    c = spec_pow(np.maximum(cos_dir, 0.0), s_exp)
    if lecture:
        return c
    return np.where(cos_dir >= cos_cut, c, 0.0)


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
    from dataclasses import replace  # noqa: PLC0415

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
    (specular) RGB, alpha, and, when asked for, every term per light for the inspector."""

    primary: np.ndarray  # (N, 3)
    secondary: np.ndarray  # (N, 3)
    alpha: np.ndarray  # (N,)
    terms: Terms | None = None

    @property
    def i_tot(self) -> np.ndarray:
        """(N, 3) i_tot before clamping: the primary plus the secondary colour."""
        return self.primary + self.secondary


def view_vector(p_eye: np.ndarray, local_viewer: bool) -> np.ndarray:
    """v: towards the eye, or (0, 0, 1) for GL's infinite viewer."""
    if local_viewer:
        return _normalize(-np.asarray(p_eye, dtype=_float_type(p_eye)))
    return np.broadcast_to(np.array([0.0, 0.0, 1.0], dtype=_float_type(p_eye)), p_eye.shape)


def light_share(amb, diff, spec, att, spot, lecture_e5: bool) -> tuple[np.ndarray, np.ndarray]:
    """One light's (primary, secondary) share of i_tot; att (d) and spot (c_spot) are (N,)
    arrays, or None where they are 1.
    GL:              att spot (i_amb + i_diff) and att spot i_spec
    lecture (E5):    c_spot (i_amb + d i_diff) and c_spot d i_spec"""
    if att is None and spot is None:  # d = c_spot = 1: nothing to scale
        return amb + diff, spec
    if lecture_e5:
        count = len(att if spot is None else spot)
        c = np.ones(count, dtype=diff.dtype) if spot is None else spot
        a = np.ones(count, dtype=diff.dtype) if att is None else att
        return c[:, None] * (amb + a[:, None] * diff), (c * a)[:, None] * spec
    k = (att if spot is None else spot if att is None else att * spot)[:, None]
    return k * (amb + diff), k * spec


# Points are worked on as three coordinate arrays (structure of arrays), never as (N, 3) rows
# broadcast against (3,) colours: numpy's inner loops are then long and contiguous, which
# made the whole equation about twice as fast (issue 13's re-shade). A "vector" below is a
# tuple of three components, each a (N,) array or a scalar (one vector for every point: a
# directional light's l, the infinite viewer's v).


def _components(a, t) -> tuple:
    """(N, 3) points or a (3,) vector -> three components in float type t (views)."""
    a = np.asarray(a, dtype=t)
    if a.ndim == 1:
        return a[0], a[1], a[2]
    return a[:, 0], a[:, 1], a[:, 2]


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
    m_amb, m_e = np.asarray(material.ambient, t), np.asarray(material.emission, t)
    alpha = np.full(count, float(np.asarray(material.diffuse, t)[3]), dtype=t)
    # i_tot's primary (emission, ambients, diffuse) and secondary (specular) parts, kept
    # apart for GL_SEPARATE_SPECULAR_COLOR, as (3, N) planes handed out as (N, 3) views
    primary = np.empty((3, count), dtype=t)
    secondary = np.empty((3, count), dtype=t)
    if breakdown or count <= LIGHT_BLOCK:
        per_light, v = _light_block(p_eye, n, material, lights, light_model, options, t,
                                    primary, secondary, breakdown)
    else:
        for a in range(0, count, LIGHT_BLOCK):
            b = a + LIGHT_BLOCK
            _light_block(p_eye[a:b], n[a:b], material, lights, light_model, options, t,
                         primary[:, a:b], secondary[:, a:b], False)
    # i_tot = a_glob (x) m_amb + m_emi + sum_j c_spot,j d_j (i_amb,j + i_diff,j + i_spec,j)
    #       = primary + secondary (Lit.i_tot)
    terms = (Terms(a_glob(light_model.ambient, m_amb), m_emi(m_e),
                   n, _stack(v, count, t), tuple(per_light))
             if breakdown else None)
    return Lit(primary.T, secondary.T, alpha, terms)


def _light_block(p_eye, n, material: Material, lights: list[EyeLight],
                 light_model: LightModel, options: LightingOptions, t, primary, secondary,
                 breakdown: bool):
    """`light` at points p_eye (N, 3) into primary and secondary (3, N); returns the
    per-light terms (breakdown) and v."""
    lecture = options.lecture_form
    count = len(p_eye)
    m_amb, m_diff = np.asarray(material.ambient, t), np.asarray(material.diffuse, t)
    m_spec, m_e = np.asarray(material.specular, t), np.asarray(material.emission, t)
    m = material.shininess
    p = _components(p_eye, t)
    nv = _components(n, t)
    # GL's infinite viewer is one vector for every point
    if options.local_viewer:
        minus_p = tuple(-c for c in p)
        length = np.maximum(np.sqrt(_dot3(minus_p, minus_p, t)), _floor(DIRECTION_FLOOR, t))
        v = tuple(c / length for c in minus_p)
    else:
        v = (t.type(0.0), t.type(0.0), t.type(1.0))
    # a_glob (x) m_amb + m_emi, then each light's share
    base = m_emi(m_e) + a_glob(light_model.ambient, m_amb)
    for c in range(3):
        primary[c] = base[c]
    secondary[...] = 0.0
    per_light: list[LightTerms] = []
    shares = None  # each light's (primary, secondary) share, reused unless kept
    phong = options.specular == "phong"
    e_spec = "E2" if phong else "E1"
    for el in lights:
        li = el.light
        if li.type == "directional":
            l_vec = _components(el.position, t)
            dist = None  # inf
            att = None  # d = 1
        else:
            s_pos = _components(el.position, t)
            to_light = tuple(s_pos[k] - p[k] for k in range(3))
            dist = np.sqrt(_dot3(to_light, to_light, t))
            inv = np.maximum(dist, _floor(1e-300, t))
            l_vec = tuple(c / inv for c in to_light)
            # (1, 0, 0) is d = 1 exactly at every finite distance: not computed
            att = d(*li.attenuation, dist) if li.has_attenuation else None
        spot = spot_cos = None  # c_spot = 1
        if li.type == "spot":
            sd = _components(el.spot_direction, t)
            spot_cos = _dot3(l_vec, tuple(-c for c in sd), t)  # -l . s_dir, exactly
            cos_cut = spot_cos_cutoff(li.spot_cutoff)
            if cos_cut <= -1.0 and "E6" not in lecture:
                spot = np.ones(np.shape(spot_cos), dtype=t)
            else:
                spot = spec_pow(np.maximum(spot_cos, 0.0), li.spot_exponent)
                if "E6" not in lecture:
                    spot = np.where(spot_cos >= cos_cut, spot, 0.0)
            spot = np.broadcast_to(spot, (count,)) if np.ndim(spot) == 0 else spot
        amb = i_amb(m_amb, li.ambient)  # (3,): the same at every point
        n_l = _dot3(nv, l_vec, t)  # n . l as it is
        diff_scale = n_l if "E7" in lecture else np.maximum(n_l, 0.0)
        diff_rgb = _rgb(m_diff, t) * _rgb(li.diffuse, t)
        spec_rgb = _rgb(m_spec, t) * _rgb(li.specular, t)
        h = r = None
        if phong:  # r = 2 (n . l) n - l
            two_nl = 2.0 * n_l
            r = tuple(two_nl * nv[k] - l_vec[k] for k in range(3))
            spec_dot = _dot3(r, v, t)
            if e_spec in lecture:  # E2: max(0, (r . v)^m), NaN kept
                with np.errstate(invalid="ignore"):
                    s = np.maximum(spec_pow(spec_dot, m), 0.0)
            else:
                s = (n_l > 0.0).astype(t) * spec_pow(np.maximum(spec_dot, 0.0), m)
        else:  # h = (l + v) / |l + v|, undefined (specular 0) where l = -v
            sum_lv = tuple(l_vec[k] + v[k] for k in range(3))
            s2 = _dot3(sum_lv, sum_lv, t)
            ok = np.asarray(s2, dtype=np.float64) >= HALFWAY_EPS  # 1e-12 is 0 in float16
            everywhere = bool(np.all(ok))
            if everywhere:  # the usual case: no point has l = -v
                inv_h = np.asarray(1.0 / np.sqrt(s2)).astype(t, copy=False)
            else:
                inv_h = np.where(ok, 1.0 / np.sqrt(np.where(ok, s2, 1.0)), 0.0).astype(t)
            h = tuple(c * inv_h for c in sum_lv)
            if e_spec in lecture:  # E1: max(0, (h . v)^m), not depending on n
                spec_dot = _dot3(h, v, t)
                s = np.maximum(spec_pow(np.maximum(spec_dot, 0.0), m), 0.0)
            else:
                spec_dot = _dot3(nv, h, t)
                s = (n_l > 0.0).astype(t) * spec_pow(np.maximum(spec_dot, 0.0), m)
            if not everywhere:
                s = np.where(ok, s, 0.0)
        s = np.broadcast_to(np.asarray(s, dtype=t), (count,))
        # this light's share (`light_share`): GL att spot (i_amb + i_diff), att spot i_spec;
        # E5 c_spot (i_amb + d i_diff), c_spot d i_spec
        e5 = "E5" in lecture and (att is not None or spot is not None)
        if e5:
            c_s = np.ones(count, dtype=t) if spot is None else spot
            a_d = np.ones(count, dtype=t) if att is None else att
            k_spec = c_s * a_d
        else:
            k = att if spot is None else spot if att is None else att * spot
        if breakdown or shares is None:
            shares = np.empty((2, 3, count), dtype=t)
        share_p, share_s = shares
        for c in range(3):  # in place, each product and sum as written above
            sp, ss = share_p[c], share_s[c]
            np.multiply(diff_scale, diff_rgb[c], out=sp)  # i_diff
            if e5:
                sp *= a_d
            sp += amb[c]
            np.multiply(s, spec_rgb[c], out=ss)  # i_spec
            if e5:
                sp *= c_s
                ss *= k_spec
            elif k is not None:  # else d = c_spot = 1: nothing to scale
                sp *= k
                ss *= k
        primary += share_p
        secondary += share_s
        if breakdown:
            ones = np.ones(count, dtype=t)
            per_light.append(LightTerms(
                index=el.index, type=li.type, l=_stack(l_vec, count, t),
                distance=np.full(count, np.inf, dtype=t) if dist is None else dist,
                d=ones if att is None else att,
                spot_cos=None if spot_cos is None else np.broadcast_to(spot_cos, (count,)),
                c_spot=ones if spot is None else spot, n_dot_l=np.broadcast_to(n_l, (count,)),
                i_amb=np.broadcast_to(amb, (count, 3)),
                i_diff=np.asarray(diff_scale, t)[..., None] * diff_rgb,
                i_spec=s[:, None] * spec_rgb,
                h=None if h is None else _stack(h, count, t),
                r=None if r is None else _stack(r, count, t),
                spec_dot=np.broadcast_to(spec_dot, (count,)),
                primary=share_p.T, secondary=share_s.T))
    return per_light, v


def lit_color(lit: Lit, separate_specular: bool) -> np.ndarray:
    """The (N, 4) colour GL hands to rasterization: clamped to [0, 1]; with
    GL_SEPARATE_SPECULAR_COLOR the primary and the secondary colour are clamped apart and
    summed later (after texturing, of which we have none) and clamped again. (An (N, 4)
    view of (4, N) planes.)"""
    primary, secondary = np.asarray(lit.primary), np.asarray(lit.secondary)
    t = np.result_type(primary, secondary)
    out = np.empty((4, len(primary)), dtype=t)
    rgb = out[:3]
    with np.errstate(invalid="ignore"):
        if separate_specular:
            np.add(np.clip(primary.T, 0.0, 1.0), np.clip(secondary.T, 0.0, 1.0), out=rgb)
        else:
            np.add(primary.T, secondary.T, out=rgb)
        np.clip(rgb, 0.0, 1.0, out=rgb)
    out[3] = np.clip(lit.alpha, 0.0, 1.0)
    return out.T
