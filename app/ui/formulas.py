r"""The formula overlay: the lecture's equations for what is on screen, with live values.

    i_tot = a_glob (x) m_amb + m_emi + c_spot (i_amb + d (i_diff + i_spec))

`formula_markdown(scene, ...)` writes Markdown with `$...$` and `$$...$$` LaTeX for imgui_md
(MicroTeX), in the lecture's notation (seed/000_*.txt), keeping only the terms the scene uses
(`Features.from_scene`): no spotlight, no c_spot; no attenuation, no d; no emission, no m_emi;
Blinn's or Phong's specular term after `scene.shading.specular`; fog and blending only when on.
Each equation is written in the form the scene computes (OpenGL's unless `scene.lecture_form`
names the erratum), and beside each place where the lecture differs from OpenGL (SEMANTICS.md,
E1..E8) a short note says what the lecture writes, what OpenGL computes, why it matters and
which of the two this scene computes.

Values come from `app.core.lighting`: the material products from its term functions
(`a_glob`, `i_amb`, ...) and, for a pixel, the record of how the cpu renderer made it
(`CpuRenderer.inspect(...).fragments[k]`, app/cpu/record.py): the lighting's terms and each
light's share as `light` added them, the scanline numbers under Gouraud and Phong, fog and
blending. Nothing here adds terms up on its own: the sum shown is the record's shares.

`formula_plain(...)` gives the same content as Unicode text (i_tot = a_glob ⊗ m_amb + ...),
for when MicroTeX cannot run (app/ui/panels/markdown.py draws either).

What MicroTeX (imgui-bundle 1.93) was seen to accept: \mathbf, \text (accents too), \otimes,
\cdot, \max, \min, \frac, \left( \right), \lVert \rVert, \sum, \infty, \phi, \lambda,
\sigma, \delta, \Delta, \geq, cases, aligned. What it gets wrong or rejects: `\|` draws a
single bar (so norms use \lVert \rVert), `\tag` and unknown commands are drawn in red.
"""

from __future__ import annotations

import math
import os
import re
from dataclasses import dataclass, field
from string import Formatter

import imgui_bundle
import numpy as np
from imgui_bundle import imgui_md

from ..core import lighting as lt
from ..core.features import Features
from ..core.model import Light, Material, Scene
from .i18n import strings

# The formula names a lesson may ask for (app.core.lesson.FORMULAS), in the order shown.
PARTS: tuple[str, ...] = (
    "lighting",
    "ambient",
    "emission",
    "diffuse",
    "specular",
    "attenuation",
    "spot",
    "shading",
    "scanline",
    "fog",
    "blend",
)
LIGHTING_TERMS: tuple[str, ...] = ("ambient", "emission", "diffuse", "specular")
DEFAULT_PARTS: tuple[str, ...] = ("lighting", "attenuation", "spot", "shading", "fog", "blend")


# --- Maths in two spellings: LaTeX for MicroTeX, Unicode for the plain fallback -------------


@dataclass(frozen=True)
class M:
    """A piece of a formula: its LaTeX and its plain Unicode spelling."""

    tex: str
    txt: str

    def __add__(self, other: M | str) -> M:
        o = _m(other)
        return M(self.tex + o.tex, self.txt + o.txt)

    def __radd__(self, other: M | str) -> M:
        return _m(other) + self


def _m(x: M | str) -> M:
    if isinstance(x, M):
        return x
    if x == " ":  # a product's space: thin in LaTeX, where a plain space would vanish
        return M(r"\, ", " ")
    return M(str(x), str(x))


def cat(*parts: M | str) -> M:
    out = M("", "")
    for p in parts:
        out = out + p
    return out


def join(parts: list[M], sep: M | str) -> M:
    out = M("", "")
    for k, p in enumerate(parts):
        out = out + (sep if k else "") + p
    return out


def vec(name: str, sub: str | None = None) -> M:
    """A bold vector or colour: \\mathbf{m}_{\\text{amb}}, plain m_amb."""
    if sub is None:
        return M(rf"\mathbf{{{name}}}", name)
    return M(rf"\mathbf{{{name}}}_{{\text{{{sub}}}}}", f"{name}_{sub}")


def sc(name: str, sub: str | None = None, text: bool = False) -> M:
    """A scalar: s_c, c_spot (text=True sets the subscript upright, as the lecture does)."""
    if sub is None:
        return M(name, name)
    s = rf"\text{{{sub}}}" if text else sub
    return M(f"{name}_{{{s}}}", f"{name}_{sub}")


def tx(s: str) -> M:
    """Upright words inside a formula."""
    return M(rf"\text{{{s}}}", s)


OT = M(r" \otimes ", " ⊗ ")
PLUS = M(" + ", " + ")
MINUS = M(" - ", " − ")
EQ = M(" = ", " = ")
DOT = M(r" \cdot ", "·")
TIMES = M(r" \cdot ", " · ")
GEQ = M(r" \geq ", " ≥ ")
NEG = M("-", "−")
PHI = M(r"\phi ", "φ")
LAMBDA = M(r"\lambda ", "λ")
SIGMA = M(r"\sigma ", "σ")
DELTA = M(r"\delta ", "δ")
SPACE = M(r"\quad ", "   ")


def _wrap(t: str) -> str:
    atomic = re.fullmatch(r"[\w.²]+", t) or re.fullmatch(r"‖[^‖]*‖²?", t)
    return t if atomic else f"({t})"


def par(x: M) -> M:
    return M(f"({x.tex})", f"({x.txt})")


def bpar(x: M) -> M:
    return M(rf"\left({x.tex}\right)", f"({x.txt})")


def frac(a: M, b: M) -> M:
    return M(rf"\frac{{{a.tex}}}{{{b.tex}}}", f"{_wrap(a.txt)} / {_wrap(b.txt)}")


def norm(x: M) -> M:
    return M(rf"\lVert {x.tex} \rVert", f"‖{x.txt}‖")


def sup(base: M, e: M | str) -> M:
    e = _m(e)
    txt = base.txt + ("²" if e.txt == "2" else "^" + _wrap(e.txt))
    return M(f"{base.tex}^{{{e.tex}}}", txt)


def mx(a: M | str, b: M | str) -> M:
    a, b = _m(a), _m(b)
    return M(rf"\max({a.tex}, {b.tex})", f"max({a.txt}, {b.txt})")


def mn(a: M | str, b: M | str) -> M:
    a, b = _m(a), _m(b)
    return M(rf"\min({a.tex}, {b.tex})", f"min({a.txt}, {b.txt})")


def expo(x: M) -> M:
    return M(rf"e^{{{x.tex}}}", f"e^({x.txt})")


def cases(value: M, condition: M, otherwise: M, otherwise_word: str) -> M:
    tex = (rf"\begin{{cases}} {value.tex} & {condition.tex} \\ {otherwise.tex} & "
           rf"\text{{{otherwise_word}}} \end{{cases}}")
    return M(tex, f"{value.txt}  ({condition.txt});  {otherwise.txt}  ({otherwise_word})")


def _fmt(x: float, decimals: int = 3, trim: bool = False) -> str:
    x = float(x)
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "∞" if x > 0 else "−∞"
    s = f"{x:.{decimals}f}"
    if float(s) == 0.0:
        s = f"{0.0:.{decimals}f}"
    if trim and "." in s:
        s = s.rstrip("0").rstrip(".")
    return s


def num(x: float, trim: bool = True) -> M:
    """A scalar: three decimals, trailing zeros dropped (an exponent of 12 reads 12)."""
    s = _fmt(x, trim=trim)
    if s in ("∞", "−∞"):
        return M(r"\infty" if s == "∞" else r"-\infty", s)
    if s.startswith("-"):
        return M(s, "−" + s[1:])
    return M(s, s)


def rgb(c) -> M:
    """A colour with three decimals, as the lecture prints vectors: (0.780, 0.569, 0.114)."""
    v = np.asarray(c, dtype=np.float64).reshape(-1)[:3]
    s = ", ".join(_fmt(x) for x in v)
    return M(f"({s})", f"({s.replace('-', '−')})")


# The lecture's symbols.
I_TOT, I_AMB, I_DIFF, I_SPEC = vec("i", "tot"), vec("i", "amb"), vec("i", "diff"), vec("i", "spec")
A_GLOB, M_AMB, M_DIFF, M_SPEC, M_EMI = (vec("a", "glob"), vec("m", "amb"), vec("m", "diff"),
                                        vec("m", "spec"), vec("m", "emi"))
S_AMB, S_DIFF, S_SPEC = vec("s", "amb"), vec("s", "diff"), vec("s", "spec")
S_POS, S_DIR = vec("s", "pos"), vec("s", "dir")
N, L, V, H, R, P = vec("n"), vec("l"), vec("v"), vec("h"), vec("r"), vec("p")
C_SPOT, D, F, SHINE = sc("c", "spot", text=True), M("d", "d"), M("f", "f"), M("m", "m")
S_C, S_L, S_Q = sc("s", "c"), sc("s", "l"), sc("s", "q")
S_EXP, S_CUT = sc("s", "exp", text=True), sc("s", "cut", text=True)
C_P, C_P2, C_FOG = vec("c", None) + M("_{p}", "_p"), M(r"\mathbf{c}'_{p}", "c'_p"), vec("c", "fog")
DIST = norm(S_POS + MINUS + P)
N_DOT_L, N_DOT_H, H_DOT_V, R_DOT_V = cat(N, DOT, L), cat(N, DOT, H), cat(H, DOT, V), cat(R, DOT, V)
SPOT_COS = cat(NEG, L, DOT, S_DIR)


# --- Text blocks ------------------------------------------------------------------------------


@dataclass(frozen=True)
class Code:
    """A `code` span inside a text field (a GL name)."""

    text: str


@dataclass(frozen=True)
class Block:
    kind: str  # "h" (a part's title), "p" (text), "eq" (a displayed equation), "note" (erratum)
    template: str = ""
    fields: dict = field(default_factory=dict)
    math: M | None = None


def _md_escape(s: str) -> str:
    return re.sub(r"([\\`*_$\[\]<>#])", r"\\\1", s)


def _plain_text(s: str) -> str:
    return s.replace("**", "").replace("`", "").replace("*", "")


def _fill(template: str, fields: dict, markdown: bool) -> str:
    out = []
    for literal, name, _spec, _conv in Formatter().parse(template):
        out.append(literal if markdown else _plain_text(literal))
        if name is None:
            continue
        v = fields[name]
        if isinstance(v, M):
            out.append(f"${v.tex.strip()}$" if markdown else v.txt.strip())
        elif isinstance(v, Code):
            out.append(f"`{v.text}`" if markdown else v.text)
        elif isinstance(v, Block):  # a sentence's part that has fields of its own
            out.append(_fill(v.template, v.fields, markdown))
        else:
            out.append(_md_escape(str(v)) if markdown else str(v))
    return "".join(out)


def _to_markdown(blocks: list[Block]) -> str:
    out = []
    for b in blocks:
        if b.kind == "h":
            out.append("### " + _fill(b.template, b.fields, True))
        elif b.kind == "eq":
            out.append(f"$${b.math.tex}$$")
        elif b.kind == "note":
            out.append("> " + _fill(b.template, b.fields, True))
        else:
            out.append(_fill(b.template, b.fields, True))
    return "\n\n".join(out) + "\n"


def _to_plain(blocks: list[Block]) -> str:
    out: list[str] = []
    for b in blocks:
        if b.kind == "h":
            title = _fill(b.template, b.fields, False)
            if out:
                out.append("")
            out += [title, "=" * len(title)]
        elif b.kind == "eq":
            out.append("    " + b.math.txt)
        elif b.kind == "note":
            out.append("  » " + _fill(b.template, b.fields, False))
        else:
            out.append(_fill(b.template, b.fields, False))
    return "\n".join(out) + "\n"


class FormulaText(str):
    """The Markdown of a formula, carrying its plain version for when MicroTeX cannot run."""

    plain: str

    def __new__(cls, markdown: str, plain: str) -> FormulaText:
        obj = super().__new__(cls, markdown)
        obj.plain = plain
        return obj


# --- What the formula shows --------------------------------------------------------------------


@dataclass
class _Ctx:
    scene: Scene
    feats: Features
    s: dict
    parts: set
    material: Material | None
    lights: list  # (index, Light)
    eye: dict  # index -> lt.EyeLight
    terms: object | None  # app.cpu.record.Lighting: the equation that made the pixel
    entry: object | None  # app.cpu.record.FragmentRecord
    asked: set = field(default_factory=set)  # the parts named (drawn: `parts`)

    def lecture(self, e: str) -> bool:
        return self.scene.lecture(e)

    def light_terms(self, index: int):
        if self.terms is None:
            return None
        for t in self.terms.lights:
            if t.index == index:
                return t
        return None


def _parts(which, lesson) -> tuple[set[str], set[str]]:
    """(what was asked for, what is drawn): "lighting" brings its four terms with it."""
    asked = which if which is not None else getattr(lesson, "formula", None) or DEFAULT_PARTS
    if isinstance(asked, str):
        asked = (asked,)
    asked_set = {p for p in asked if p in PARTS}
    drawn = set(asked_set)
    if "lighting" in drawn:
        drawn |= set(LIGHTING_TERMS)
    return asked_set, drawn


def _context(scene: Scene, lang: str, pixel_terms, which, lesson, obj: int | None) -> _Ctx:
    s = strings("formulas", lang)
    entry, terms = None, None
    if pixel_terms is not None and hasattr(pixel_terms, "lights"):  # one Lighting record
        terms = pixel_terms
    elif pixel_terms is not None:  # a FragmentRecord
        entry, terms = pixel_terms, pixel_terms.lighting
        if obj is None:
            obj = entry.object
    asked, drawn = _parts(which, lesson)
    material = None
    if scene.objects and scene.lighting:
        o = scene.objects[min(max(obj or 0, 0), len(scene.objects) - 1)]
        front, back = lt.resolve_materials(o)
        flip = entry is not None and scene.light_model.two_side and not entry.front
        material = back if flip else front
    lights = [(i, li) for i, li in enumerate(scene.lights) if li.enabled] if scene.lighting else []
    eye = {el.index: el for el in lt.eye_lights(scene)} if lights else {}
    return _Ctx(scene, Features.from_scene(scene), s, drawn, material, lights, eye, terms, entry,
                asked)


def _h(ctx: _Ctx, key: str, **fields) -> Block:
    return Block("h", ctx.s[key], fields)


def _p(ctx: _Ctx, key: str, **fields) -> Block:
    return Block("p", ctx.s[key], fields)


def _eq(m: M) -> Block:
    return Block("eq", math=m)


def _note(ctx: _Ctx, erratum: str, status: str | None = None, **fields) -> Block:
    """An erratum: what the lecture writes, what GL computes, why it matters, what runs."""
    if status is None:
        status = "status_lecture" if ctx.lecture(erratum) else "status_gl"
    text = (ctx.s["note_label"] + " " + ctx.s[f"{erratum}_note"] + " " + ctx.s[status])
    return Block("note", text, {"e": erratum, **fields})


def _light_label(ctx: _Ctx, index: int, light: Light) -> Block:
    return _p(ctx, "light_label", gl=Code(f"GL_LIGHT{index}"), kind=ctx.s[f"kind_{light.type}"])


def _values_label(ctx: _Ctx) -> Block:
    return _p(ctx, "values_label")


def _pixel_label(ctx: _Ctx) -> Block:
    return _p(ctx, "pixel_label")


def _point_label(ctx: _Ctx, short: bool = True) -> Block:
    """Where the lighting of the pixel's record was evaluated: at the pixel (Phong), at the
    provoking vertex or at the centroid (flat); the long form says why, once."""
    e = ctx.entry
    tail = "_short" if short else ""
    if e is not None and e.flat_at == "provoking":
        return _p(ctx, "at_provoking" + tail, k=M(f"{e.provoking + 1}", f"{e.provoking + 1}"))
    if e is not None and e.flat_at == "centroid":
        return _p(ctx, "at_centroid" + tail)
    return _pixel_label(ctx)


# --- Lighting ------------------------------------------------------------------------------


def _per_light(ctx: _Ctx, spot: bool, att: bool) -> tuple[list[M], M]:
    """The per-light part in the form the scene computes (E5: the lecture's)."""
    if att and ctx.lecture("E5"):
        inner = cat(I_AMB, PLUS, D, " ", bpar(cat(I_DIFF, PLUS, I_SPEC)))
        factors = [C_SPOT] if spot else []
    else:
        inner = cat(I_AMB, PLUS, I_DIFF, PLUS, I_SPEC)
        factors = ([C_SPOT] if spot else []) + ([D] if att else [])
    return factors, inner


def _total_equation(ctx: _Ctx) -> M:
    f = ctx.feats
    head = [cat(A_GLOB, OT, M_AMB)] + ([M_EMI] if f.emission else [])
    if not ctx.lights:
        return cat(I_TOT, EQ, join(head, PLUS))
    factors, inner = _per_light(ctx, f.n_spot > 0, f.attenuation)
    many = len(ctx.lights) > 1
    if factors or many:
        inner = bpar(inner)
    light_part = cat(*(x + " " for x in factors), inner) if factors else inner
    if many:
        light_part = M(r"\sum_{j} ", "Σ_j ") + light_part
    return cat(I_TOT, EQ, join(head + [light_part], PLUS))


def _lighting_blocks(ctx: _Ctx) -> list[Block]:
    blocks = [_h(ctx, "h_lighting"), _eq(_total_equation(ctx))]
    if not ctx.lights:
        blocks.append(_p(ctx, "no_lights"))
        return blocks
    f = ctx.feats
    if len(ctx.lights) > 1:
        blocks.append(_p(ctx, "sum_lights", n=len(ctx.lights)))
    if f.n_spot and f.n_spot < len(ctx.lights):
        blocks.append(_p(ctx, "mixed_spot", c=cat(C_SPOT, EQ, "1")))
    if f.attenuation and not all(li.has_attenuation for _, li in ctx.lights):
        blocks.append(_p(ctx, "mixed_d", d=cat(D, EQ, "1")))
    if f.attenuation:
        blocks.append(_e5_note(ctx))
    if f.separate_specular:
        blocks.append(_p(ctx, "separate_specular", gl=Code("GL_SEPARATE_SPECULAR_COLOR")))
    if f.two_side:
        blocks.append(_p(ctx, "two_side", n=cat(NEG, N)))
    if f.color_material:
        blocks.append(_p(ctx, "color_material", gl=Code("glColorMaterial")))
    if ctx.terms is not None:
        blocks += _pixel_total(ctx)
    elif ctx.entry is not None and ctx.entry.vertex_lighting is not None:
        blocks += _gouraud_vertices(ctx)
    return blocks


def _e5_note(ctx: _Ctx) -> Block:
    lecture = cat(I_AMB, PLUS, D, " ", bpar(cat(I_DIFF, PLUS, I_SPEC)))
    gl = cat(D, " ", bpar(cat(I_AMB, PLUS, I_DIFF, PLUS, I_SPEC)))
    if ctx.feats.n_spot:
        lecture, gl = cat(C_SPOT, bpar(lecture)), cat(C_SPOT, " ", gl)
    return _note(ctx, "E5", lecture=lecture, gl=gl, amb=I_AMB)


def _pixel_total(ctx: _Ctx) -> list[Block]:
    lit = ctx.terms  # app.cpu.record.Lighting: each light's share as `lighting.light` added it
    blocks = [_point_label(ctx, short=False),
              _p(ctx, "pixel_nv", n=cat(N, EQ, rgb(lit.n)), v=cat(V, EQ, rgb(lit.v)))]
    shown = [rgb(lit.a_glob)] + ([rgb(lit.m_emi)] if ctx.feats.emission else [])
    for t in lit.lights:
        li = (ctx.scene.lights[t.index] if t.index < len(ctx.scene.lights)
              else Light(type=t.type))  # terms from another scene: still add them up
        spot, att = li.is_spot, li.has_attenuation
        factors, inner = _per_light(ctx, spot, att)
        vals = {C_SPOT.tex: num(t.c_spot, trim=False), D.tex: num(t.d, trim=False)}
        sym = cat(*(x + " " for x in factors), bpar(inner)) if factors else inner
        if att and ctx.lecture("E5"):
            subst_inner = cat(rgb(t.i_amb), PLUS, vals[D.tex], TIMES,
                              bpar(cat(rgb(t.i_diff), PLUS, rgb(t.i_spec))))
            subst_factors = [vals[C_SPOT.tex]] if spot else []
        else:
            subst_inner = cat(rgb(t.i_amb), PLUS, rgb(t.i_diff), PLUS, rgb(t.i_spec))
            subst_factors = [vals[x.tex] for x in factors]
        subst = (cat(join(subst_factors, TIMES), TIMES, bpar(subst_inner)) if subst_factors
                 else subst_inner)
        blocks.append(_light_label(ctx, t.index, li))
        blocks.append(_eq(cat(sym, EQ, subst, EQ, rgb(t.total))))
        shown.append(rgb(t.total))
    blocks.append(_p(ctx, "pixel_sum"))
    blocks.append(_eq(cat(I_TOT, EQ, join(shown, PLUS), EQ, rgb(lit.total))))
    clamped = ctx.entry.color if ctx.entry is not None else lit.color
    blocks.append(_p(ctx, "pixel_clamped", c=rgb(clamped)))
    return blocks


def _ambient_blocks(ctx: _Ctx) -> list[Block]:
    m = ctx.material
    blocks = [_h(ctx, "h_ambient"), _eq(cat(I_AMB, EQ, M_AMB, OT, S_AMB)),
              _p(ctx, "ambient_text", a=A_GLOB, m=M_AMB, s=S_AMB, x=M(r"\otimes", "⊗"))]
    a_cs = ctx.scene.light_model.ambient
    blocks.append(_values_label(ctx))
    blocks.append(_eq(cat(A_GLOB, OT, M_AMB, EQ, rgb(a_cs), OT, rgb(m.ambient), EQ,
                          rgb(lt.a_glob(a_cs, m.ambient)))))
    for index, li in ctx.lights:
        blocks.append(_light_label(ctx, index, li))
        blocks.append(_eq(cat(I_AMB, EQ, rgb(m.ambient), OT, rgb(li.ambient), EQ,
                              rgb(lt.i_amb(m.ambient, li.ambient)))))
    return blocks


def _emission_blocks(ctx: _Ctx) -> list[Block]:
    blocks = [_h(ctx, "h_emission")]
    blocks.append(_eq(cat(M_EMI, EQ, rgb(lt.m_emi(ctx.material.emission)))))
    blocks.append(_p(ctx, "emission_text", m=M_EMI, gl=Code("GL_EMISSION")))
    return blocks


def _diffuse_factor(ctx: _Ctx) -> M:
    return par(N_DOT_L) if ctx.lecture("E7") else mx(N_DOT_L, "0")


def _diffuse_blocks(ctx: _Ctx) -> list[Block]:
    m = ctx.material
    k = _diffuse_factor(ctx)
    blocks = [_h(ctx, "h_diffuse"), _eq(cat(I_DIFF, EQ, k, " ", M_DIFF, OT, S_DIFF)),
              _p(ctx, "diffuse_text", n=N, l=L)]
    blocks.append(_note(ctx, "E7", lecture=cat(I_DIFF, EQ, N_DOT_L, EQ, M(r"\cos\phi", "cos φ")),
                        gl=mx(N_DOT_L, "0")))
    blocks.append(_values_label(ctx))
    for index, li in ctx.lights:
        blocks.append(_light_label(ctx, index, li))
        product = lt.i_diff(np.array([0.0, 0.0, 1.0]), np.array([0.0, 0.0, 1.0]), m.diffuse,
                            li.diffuse)  # n.l = 1: m_diff (x) s_diff
        blocks.append(_eq(cat(I_DIFF, EQ, k, " ", rgb(m.diffuse), OT, rgb(li.diffuse), EQ, k,
                              " ", rgb(product))))
        t = ctx.light_terms(index)
        if t is not None:
            blocks.append(_point_label(ctx))
            blocks.append(_eq(cat(N_DOT_L, EQ, num(t.n_dot_l, trim=False), SPACE, I_DIFF,
                                  EQ, rgb(t.i_diff))))
    return blocks


def _specular_symbolic(ctx: _Ctx, m: M) -> M:
    """The factor before m_spec (x) s_spec, in the form the scene computes."""
    if ctx.feats.specular == "phong":
        return mx("0", sup(par(R_DOT_V), m)) if ctx.lecture("E2") else cat(
            F, " ", sup(mx(R_DOT_V, "0"), m))
    return mx("0", sup(par(H_DOT_V), m)) if ctx.lecture("E1") else cat(
        F, " ", sup(mx(N_DOT_H, "0"), m))


def _specular_blocks(ctx: _Ctx) -> list[Block]:
    mat = ctx.material
    phong = ctx.feats.specular == "phong"
    erratum = "E2" if phong else "E1"
    blocks = [_h(ctx, "h_specular_phong" if phong else "h_specular_blinn")]
    if phong:
        blocks.append(_eq(cat(R, EQ, "2", par(N_DOT_L), N, MINUS, L)))
    else:
        blocks.append(_eq(cat(H, EQ, frac(cat(L, PLUS, V), norm(cat(L, PLUS, V))))))
    k = _specular_symbolic(ctx, SHINE)
    blocks.append(_eq(cat(I_SPEC, EQ, k, " ", M_SPEC, OT, S_SPEC)))
    if not ctx.lecture(erratum):
        blocks.append(_p(ctx, "f_def", f1=cat(F, EQ, "1"), f0=cat(F, EQ, "0"),
                         cond=cat(N_DOT_L, M(" > 0", " > 0"))))
    local = ctx.scene.light_model.local_viewer
    blocks.append(_p(ctx, "v_local" if local else "v_infinite",
                     v=V if local else cat(V, EQ, "(0, 0, 1)"),
                     gl=Code("GL_LIGHT_MODEL_LOCAL_VIEWER")))
    if phong:
        lecture, gl = mx("0", sup(par(R_DOT_V), SHINE)), cat(F, " ", sup(mx(R_DOT_V, "0"), SHINE))
    else:
        lecture, gl = mx("0", sup(par(H_DOT_V), SHINE)), sup(mx(N_DOT_H, "0"), SHINE)
    blocks.append(_note(ctx, erratum, lecture=lecture, gl=gl, n=N, f=F, m=SHINE))
    blocks.append(_values_label(ctx))
    blocks.append(_p(ctx, "shininess", m=cat(SHINE, EQ, num(mat.shininess)),
                     gl=Code("GL_SHININESS")))
    k = _specular_symbolic(ctx, num(mat.shininess))
    for index, li in ctx.lights:
        blocks.append(_light_label(ctx, index, li))
        product = np.asarray(mat.specular)[:3] * np.asarray(li.specular)[:3]
        blocks.append(_eq(cat(I_SPEC, EQ, k, " ", rgb(mat.specular), OT, rgb(li.specular), EQ,
                              k, " ", rgb(product))))
        t = ctx.light_terms(index)
        if t is not None and (t.r if phong else t.h) is not None:
            blocks.append(_point_label(ctx))
            if phong:
                dots = cat(R, EQ, rgb(t.r), SPACE, R_DOT_V, EQ, num(t.spec_dot, trim=False))
            else:
                second = cat(H_DOT_V if ctx.lecture("E1") else N_DOT_H, EQ,
                             num(t.spec_dot, trim=False))
                dots = cat(H, EQ, rgb(t.h), SPACE, second)
            blocks.append(_eq(cat(dots, SPACE, I_SPEC, EQ, rgb(t.i_spec))))
    return blocks


# --- Attenuation and spotlights -------------------------------------------------------------


def _attenuation_equation(s_c: M, s_l: M, s_q: M) -> M:
    return cat(D, EQ, frac(M("1", "1"), cat(s_c, PLUS, s_l, " ", DIST, PLUS, s_q, " ",
                                            sup(DIST, "2"))))


def _attenuation_blocks(ctx: _Ctx) -> list[Block]:
    blocks = [_h(ctx, "h_attenuation"), _eq(_attenuation_equation(S_C, S_L, S_Q)),
              _p(ctx, "attenuation_text", dist=DIST, pos=S_POS, p=P, sc=S_C, sl=S_L, sq=S_Q)]
    blocks.append(_note(ctx, "E4", status="E4_status", sc=cat(S_C, EQ, "0.1"),
                        rule=cat(S_C, PLUS, S_L, PLUS, S_Q, M(r" \leq 1", " ≤ 1"))))
    if "lighting" not in ctx.asked:
        blocks.append(_e5_note(ctx))
    blocks.append(_values_label(ctx))
    for index, li in ctx.lights:
        if not li.has_attenuation:
            continue
        k0, k1, k2 = li.attenuation
        blocks.append(_light_label(ctx, index, li))
        blocks.append(_eq(cat(_attenuation_equation(num(k0), num(k1), num(k2)), SPACE, S_POS, EQ,
                              rgb(li.position))))
        total = k0 + k1 + k2
        key = "E4_ok" if total <= 1.0 else "E4_bad"
        at_source = cat(D, EQ, num(lt.attenuation_gain_at_source(k0, k1, k2)))
        if k0 == 0.0:  # d = 1 / s_c at distance 0: no number; the guard's is shown as such
            at_source = _p(ctx, "E4_undefined", d=cat(D, EQ, num(math.inf)), sc=cat(S_C, EQ, "0"),
                           floor=_power_of_ten(lt.ATTENUATION_FLOOR), guarded=at_source)
        blocks.append(_p(ctx, key, sum=cat(S_C, PLUS, S_L, PLUS, S_Q, EQ, num(total)),
                         d=at_source))
        t = ctx.light_terms(index)
        if t is not None:
            blocks.append(_point_label(ctx))
            blocks.append(_eq(cat(DIST, EQ, num(t.distance, trim=False), SPACE, D, EQ,
                                  num(t.d, trim=False))))
    return blocks


def _power_of_ten(x: float) -> M:
    """10^k for x = 10^k (the guards' floors): 10⁻⁶."""
    k = round(math.log10(x))
    sup_digits = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
    return M(f"10^{{{k}}}", "10" + str(k).translate(sup_digits))


def _spot_equation(ctx: _Ctx, s_exp: M, cut: M) -> M:
    power = sup(mx(SPOT_COS, "0"), s_exp)
    if ctx.lecture("E6"):
        return cat(C_SPOT, EQ, power)
    return cat(C_SPOT, EQ, cases(power, cat(SPOT_COS, GEQ, cut), M("0", "0"),
                                 ctx.s["otherwise"]))


def _spot_blocks(ctx: _Ctx) -> list[Block]:
    cos_cut = M(r"\cos ", "cos ") + S_CUT
    blocks = [_h(ctx, "h_spot"), _eq(_spot_equation(ctx, S_EXP, cos_cut)),
              _p(ctx, "spot_text", l=L, dir=S_DIR, exp=S_EXP, cut=S_CUT,
                 gl=Code("GL_SPOT_CUTOFF"))]
    blocks.append(_note(ctx, "E6", lecture=sup(mx(SPOT_COS, "0"), S_EXP), c=cat(C_SPOT, EQ, "0")))
    blocks.append(_values_label(ctx))
    for index, li in ctx.lights:
        if not li.is_spot:
            continue
        blocks.append(_light_label(ctx, index, li))
        if not li.has_cone and not ctx.lecture("E6"):
            blocks.append(_eq(cat(C_SPOT, EQ, "1", SPACE, S_CUT, EQ, "180°")))
        else:
            cut = num(li.cos_cutoff)
            blocks.append(_eq(_spot_equation(ctx, num(li.spot_exponent), cut)))
        blocks.append(_eq(cat(S_DIR, EQ, rgb(li.spot_direction), SPACE, S_EXP, EQ,
                              num(li.spot_exponent), SPACE, S_CUT, EQ,
                              num(li.spot_cutoff) + M(r"^{\circ}", "°"))))
        t = ctx.light_terms(index)
        if t is not None and t.spot_cos is not None:
            blocks.append(_point_label(ctx))
            blocks.append(_eq(cat(SPOT_COS, EQ, num(t.spot_cos, trim=False), SPACE, C_SPOT, EQ,
                                  num(t.c_spot, trim=False))))
    return blocks


# --- Shading ----------------------------------------------------------------------------------


def _q(quantity: str, k: str) -> M:
    """The scanline's quantity with subscript k: I_k (colours) or bold N_k (normals)."""
    return M(rf"\mathbf{{N}}_{{{k}}}", f"N_{k}") if quantity == "N" else M(f"I_{{{k}}}", f"I_{k}")


def _scanline_equations(quantity: str) -> list[M]:
    def q(k: str) -> M:
        return _q(quantity, k)

    y, x = M("y", "y"), M("x", "x")

    def s(name: str, k: str) -> M:
        return M(f"{name}_{{{k}}}", f"{name}_{k}")

    def over(denominator: M, body: M) -> M:
        # the lecture's 1/(y_1 - y_2) (...), plain (...) / (y_1 - y_2)
        return M(rf"\frac{{1}}{{{denominator.tex}}}\left({body.tex}\right)",
                 f"({body.txt}) / ({denominator.txt})")

    def lerp(out, a, b, za, zb, z):
        # out = 1/(za - zb) (a (z - zb) + b (za - z))
        return cat(out, EQ, over(cat(za, MINUS, zb),
                                 cat(a, par(cat(z, MINUS, zb)), PLUS, b, par(cat(za, MINUS, z)))))

    return [
        lerp(q("a"), q("1"), q("2"), s("y", "1"), s("y", "2"), y),
        lerp(q("b"), q("1"), q("3"), s("y", "1"), s("y", "3"), y),
        cat(q("p"), EQ, over(cat(s("x", "b"), MINUS, s("x", "a")),
                             cat(q("a"), par(cat(s("x", "b"), MINUS, x)), PLUS, q("b"),
                                 par(cat(x, MINUS, s("x", "a")))))),
    ]


def _incremental(quantity: str) -> M:
    if quantity == "N":
        return cat(M(r"\mathbf{N}_{p,x+1}", "N_p,x+1"), EQ, M(r"\mathbf{N}_{p,x}", "N_p,x"), PLUS,
                   M(r"\Delta \mathbf{N}_{u}", "ΔN_u"), EQ, M(r"\mathbf{N}_{p,x}", "N_p,x"), PLUS,
                   frac(M(r"\mathbf{N}_{b} - \mathbf{N}_{a}", "N_b − N_a"),
                        M("x_{b} - x_{a}", "x_b − x_a")))
    return cat(M("I_{x+1}", "I_x+1"), EQ, M("I_{x}", "I_x"), PLUS, M(r"\Delta I_{u}", "ΔI_u"), EQ,
               M("I_{x}", "I_x"), PLUS, frac(M("I_{b} - I_{a}", "I_b − I_a"),
                                             M("x_{b} - x_{a}", "x_b − x_a")))


def _scanline_fields(quantity: str) -> dict:
    def q(k: str) -> M:
        return _q(quantity, k)

    return {"q1": q("1"), "q2": q("2"), "q3": q("3"), "qa": q("a"), "qb": q("b"), "qp": q("p"),
            "y": M("y", "y"), "x": M("x", "x"), "xa": M("x_{a}", "x_a"), "xb": M("x_{b}", "x_b")}


def _scanline_blocks(ctx: _Ctx, title: bool = True) -> list[Block]:
    model = ctx.scene.shading.model
    blocks = [_h(ctx, "h_scanline")] if title else []
    if model == "flat":
        return blocks + [_p(ctx, "scanline_flat")]
    quantity = "N" if model == "phong" else "I"
    blocks += [_eq(e) for e in _scanline_equations(quantity)]
    blocks.append(_p(ctx, "scanline_text_" + quantity, **_scanline_fields(quantity)))
    if title:
        blocks.append(_p(ctx, "scanline_incremental"))
        blocks.append(_eq(_incremental(quantity)))
    blocks += _scanline_numbers(ctx)
    return blocks


def _val(quantity: str, v) -> M:
    """A scanline value: RGBA for a colour (alpha too: it is interpolated), xyz for N."""
    return _rgba(v) if quantity == "I" else rgb(v)


def _scanline_numbers(ctx: _Ctx) -> list[Block]:
    """Lesson 03's slide with the pixel's numbers, from its record."""
    e = ctx.entry
    if e is None or e.shading == "flat" or not e.lit:
        return []
    sl = e.scanline
    if sl is None:
        return [_pixel_label(ctx), _p(ctx, f"scan_none_{e.scanline_note}")]
    q = sl.quantity
    y, x = (lambda k: M(f"y_{{{k}}}", f"y_{k}")), (lambda k: M(f"x_{{{k}}}", f"x_{k}"))
    blocks = [_pixel_label(ctx), _p(ctx, "scan_vertices_" + q)]
    for k in range(3):
        blocks.append(_eq(cat(_q(q, str(k + 1)), EQ, _val(q, sl.values[k]), SPACE, x(k + 1), EQ,
                              num(sl.x[k], trim=False), SPACE, y(k + 1), EQ,
                              num(sl.y[k], trim=False))))
    a0, a1 = sl.edge_a
    blocks.append(_p(ctx, "scan_line", ys=cat(M("y_{s}", "y_s"), EQ, num(sl.y_s, trim=False)),
                     edge=f"{a0}-{a1}"))  # plain text: in maths the hyphen is a minus
    blocks.append(_eq(cat(x("a"), EQ, num(sl.x_a, trim=False), SPACE, _q(q, "a"), EQ,
                          _val(q, sl.i_a))))
    blocks.append(_eq(cat(x("b"), EQ, num(sl.x_b, trim=False), SPACE, _q(q, "b"), EQ,
                          _val(q, sl.i_b))))
    blocks.append(_eq(cat(x("p"), EQ, num(sl.x_p, trim=False), SPACE, _q(q, "p"), EQ,
                          _val(q, sl.i_p))))
    delta = M(r"\Delta \mathbf{N}", "ΔN") if q == "N" else M(r"\Delta I", "ΔI")
    blocks.append(_p(ctx, "scan_step", d=cat(delta, EQ, _val(q, sl.d_i)),
                     n=M(str(sl.steps), str(sl.steps)),
                     x0=cat(M("x", "x"), EQ, num(sl.x_start, trim=False)),
                     got=_val(q, sl.i_stepped)))
    if e.interpolation == "perspective":
        w = M("w", "w")
        lam = M(r"\lambda", "λ")
        blocks.append(_p(ctx, "scan_perspective_" + q, w=cat(w, EQ, rgb(e.weights)),
                         lam=cat(lam, EQ, rgb(sl.lam)),
                         v=_val(q, e.interpolated), d=_val(q, e.perspective_difference)))
    else:
        blocks.append(_p(ctx, "scan_screen_" + q, v=_val(q, sl.i_p)))
    if q == "N" and e.lighting is not None:
        blocks.append(_p(ctx, "scan_phong_n", n=cat(N, EQ, rgb(e.lighting.n))))
    return blocks


def _gouraud_vertices(ctx: _Ctx) -> list[Block]:
    """Under Gouraud, the lighting happens at the vertices: i_tot at each and the colour I_k
    it gives (clamped), numbered as the scanline numbers them (1 = top) when it can."""
    e = ctx.entry
    order = e.scanline.order if e.scanline is not None else (0, 1, 2)
    blocks = [_p(ctx, "gouraud_no_lighting")]
    for rank, corner in enumerate(order):
        v = e.vertex_lighting[corner]
        k = rank + 1
        blocks.append(_eq(cat(M(rf"\mathbf{{i}}_{{\text{{tot}},{k}}}", f"i_tot,{k}"), EQ,
                              rgb(v.total), SPACE, M(f"I_{{{k}}}", f"I_{k}"), EQ,
                              _rgba(e.vertex_values[corner]))))
    return blocks


def _shading_blocks(ctx: _Ctx) -> list[Block]:
    model = ctx.scene.shading.model
    blocks = [_h(ctx, "h_shading"), _p(ctx, f"shading_{model}", gl=Code("glShadeModel"))]
    if model == "flat":
        blocks.append(_note(ctx, "E8", status="E8_lecture" if ctx.lecture("E8") else "E8_gl"))
        return blocks
    if "scanline" not in ctx.parts:
        blocks += _scanline_blocks(ctx, title=False)
    if model == "phong":
        n_p = M(r"\mathbf{N}_{p}", "N_p")
        blocks.append(_p(ctx, "phong_normalize", np=n_p,
                         n=cat(N, EQ, frac(n_p, norm(n_p)))))
    blocks.append(_p(ctx, f"interp_{ctx.scene.shading.interpolation}",
                     gl=Code("noperspective")))
    return blocks


# --- Fog and blending ------------------------------------------------------------------------


def _fog_phi(ctx: _Ctx, lam: M, z0: M, z1: M) -> M:
    mode = ctx.scene.fog.mode
    z = M("z", "z")
    if mode == "linear":
        return cat(PHI, EQ, frac(cat(z, MINUS, z0), cat(z1, MINUS, z0)))
    e = expo(_fog_exponent(mode, lam, z))
    return cat(PHI, EQ, e) if ctx.lecture("E3") else cat(PHI, EQ, "1", MINUS, e)


def _fog_exponent(mode: str, lam: M, z: M) -> M:
    """-λz (EXP) or -(λz)^2 (EXP2)."""
    match mode:
        case "exp":
            return cat(NEG, lam, z)
        case "exp2":
            return cat(NEG, sup(par(cat(lam, z)), "2"))
        case _:
            raise ValueError(f"not an exponential fog mode: {mode!r}")


def _fog_blocks(ctx: _Ctx) -> list[Block]:
    fog = ctx.scene.fog
    z0, z1 = sc("z", "0"), sc("z", "1")
    blocks = [_h(ctx, "h_fog"),
              _eq(cat(C_P2, EQ, par(cat("1", MINUS, PHI)), C_P, PLUS, PHI, " ", C_FOG)),
              _eq(_fog_phi(ctx, LAMBDA, z0, z1)),
              _p(ctx, "fog_text", cp=C_P, cfog=C_FOG, phi=PHI),
              _p(ctx, "fog_z_" + fog.distance, z=M("z", "z"), p=norm(P))]
    gl_f = M("f", "f")
    c_fog_gl = M(r"C_{\text{fog}}", "C_fog")
    blocks.append(_p(ctx, "fog_gl", gl=cat(M("C'", "C'"), EQ, gl_f, " ", "C", PLUS,
                                           par(cat("1", MINUS, gl_f)), " ", c_fog_gl),
                     rel=cat(PHI, EQ, "1", MINUS, gl_f)))
    if fog.mode == "linear":
        blocks.append(_p(ctx, "fog_linear_ok", phi=PHI))
    else:
        e = expo(_fog_exponent(fog.mode, LAMBDA, M("z", "z")))
        blocks.append(_note(ctx, "E3", lecture=cat(PHI, EQ, e), gl=cat(gl_f, EQ, e)))
    blocks.append(_values_label(ctx))
    blocks.append(_eq(_fog_phi(ctx, num(fog.density), num(fog.start), num(fog.end))))
    if fog.mode == "linear":
        vals = cat(z0, EQ, num(fog.start), SPACE, z1, EQ, num(fog.end))
    else:
        vals = cat(LAMBDA, EQ, num(fog.density))
    blocks.append(_eq(cat(C_FOG, EQ, rgb(fog.color), SPACE, vals)))
    e = ctx.entry
    if e is not None and e.fog is not None:
        phi = e.fog.phi if e.fog.phi is not None else 1.0 - e.fog.f
        blocks.append(_pixel_label(ctx))
        blocks.append(_eq(cat(M("z", "z"), EQ, num(e.fog.z, trim=False), SPACE, PHI, EQ,
                              num(phi, trim=False))))
        blocks.append(_eq(cat(C_P2, EQ, par(cat("1", MINUS, num(phi, trim=False))), rgb(e.color),
                              PLUS, num(phi, trim=False), " ", rgb(fog.color), EQ,
                              rgb(e.fog.after))))
    return blocks


_FACTOR_ALPHA = {"SRC_ALPHA": "A_s", "DST_ALPHA": "A_d"}


def _channels(side: str) -> list[M]:
    return [M(f"{c}_{{{side}}}", f"{c}_{side}") for c in "RGBA"]


def _factor_symbol(name: str) -> M:
    """The lecture's table: the factor a glBlendFunc constant stands for."""
    one = M("(1, 1, 1, 1)", "(1, 1, 1, 1)")
    if name == "ZERO":
        return M("(0, 0, 0, 0)", "(0, 0, 0, 0)")
    if name == "ONE":
        return one
    if name == "SRC_ALPHA_SATURATE":
        f = M("f", "f")
        return cat(par(join([f, f, f, M("1", "1")], ", ")), M(r",\ ", ", "), f, EQ,
                   mn(M("A_{s}", "A_s"), cat("1", MINUS, M("A_{d}", "A_d"))))
    minus = name.startswith("ONE_MINUS_")
    base = name.removeprefix("ONE_MINUS_")
    side = "s" if base.startswith("SRC") else "d"
    if base.endswith("ALPHA"):
        a = M(f"A_{{{side}}}", f"A_{side}")
        v = par(join([a, a, a, a], ", "))
    else:
        v = par(join(_channels(side), ", "))
    return cat(one, MINUS, v) if minus else v


def _weighted(name: str, side: str) -> M | None:
    """factor (x) colour, simplified as the lecture writes it: A_s (R_s, ...),
    ((1 - R_d) R_s, ...)."""
    colour = par(join(_channels(side), ", "))
    ch = _channels(side)
    if name == "ZERO":
        return None
    if name == "ONE":
        return colour
    if name == "SRC_ALPHA_SATURATE":
        return cat(par(M("f, f, f, 1", "f, f, f, 1")), OT, colour)
    minus = name.startswith("ONE_MINUS_")
    base = name.removeprefix("ONE_MINUS_")
    fside = "s" if base.startswith("SRC") else "d"
    if base.endswith("ALPHA"):
        a = M(f"A_{{{fside}}}", f"A_{fside}")
        return cat(par(cat("1", MINUS, a)) if minus else a, colour)
    fch = _channels(fside)
    terms = [cat(par(cat("1", MINUS, fc)) if minus else fc, c)
             for fc, c in zip(fch, ch, strict=True)]
    return par(join(terms, ", "))


def _blend_blocks(ctx: _Ctx) -> list[Block]:
    src, dst = _channels("s"), _channels("d")
    sig = [M(rf"\sigma_{{{c}}}", f"σ_{c}") for c in "rgba"]
    dlt = [M(rf"\delta_{{{c}}}", f"δ_{c}") for c in "rgba"]
    general = par(join([cat(sg, " ", s, PLUS, dl, " ", d)
                        for sg, s, dl, d in zip(sig, src, dlt, dst, strict=True)], ", "))
    blocks = [_h(ctx, "h_blend"), _eq(general),
              _p(ctx, "blend_text", src=par(join(src, ", ")), dst=par(join(dst, ", ")),
                 sigma=SIGMA, delta=DELTA)]
    blocks.append(_p(ctx, "blend_clamp"))
    for k, o in enumerate(ctx.scene.objects):
        if o.blend is None:
            continue
        b = o.blend
        blocks.append(_p(ctx, "blend_object", name=o.name or o.mesh or str(k),
                         gl=Code(f"glBlendFunc(GL_{b.src}, GL_{b.dst})")))
        blocks.append(_eq(cat(SIGMA, EQ, _factor_symbol(b.src), SPACE, DELTA, EQ,
                              _factor_symbol(b.dst))))
        parts = [w for w in (_weighted(b.src, "s"), _weighted(b.dst, "d")) if w is not None]
        blocks.append(_eq(join(parts, PLUS) if parts else M("(0, 0, 0, 0)", "(0, 0, 0, 0)")))
        alpha = o.material.diffuse[3] if ctx.scene.lighting else o.color[3]
        blocks.append(_eq(cat(M("A_{s}", "A_s"), EQ, num(alpha, trim=False))))
    if any(o.blend is not None for o in ctx.scene.objects):
        blocks.append(_p(ctx, "blend_order", gl=Code("glDepthMask(GL_FALSE)")))
    e = ctx.entry
    if e is not None and e.blend.src_factor is not None:
        b = e.blend
        blocks.append(_pixel_label(ctx))
        blocks.append(_eq(cat(M(r"\text{src}", "src"), EQ, _rgba(b.src), SPACE,
                              M(r"\text{dst}", "dst"), EQ, _rgba(b.dst), SPACE,
                              tx(ctx.s["result"]), EQ,
                              _rgba(b.result))))
        blocks.append(_eq(cat(SIGMA, EQ, _rgba(b.sigma), SPACE, DELTA, EQ, _rgba(b.delta), SPACE,
                              M(r"\text{RGBA8}", "RGBA8"), EQ,
                              M(str(tuple(int(c) for c in b.rgba8)),
                                str(tuple(int(c) for c in b.rgba8))))))
    return blocks


def _rgba(c) -> M:
    v = np.asarray(c, dtype=np.float64).reshape(-1)[:4]
    s = ", ".join(_fmt(x) for x in v)
    return M(f"({s})", f"({s.replace('-', '−')})")


# --- The API -----------------------------------------------------------------------------------


def _blocks(scene: Scene, lesson=None, lang: str = "eu", pixel_terms=None, which=None,
            obj: int | None = None) -> list[Block]:
    ctx = _context(scene, lang, pixel_terms, which, lesson, obj)
    f = ctx.feats
    blocks: list[Block] = []
    lit = scene.lighting and ctx.material is not None
    for part in PARTS:
        if part not in ctx.parts:
            continue
        if part in ("lighting", *LIGHTING_TERMS, "attenuation", "spot") and not lit:
            if part in ctx.asked and not any(b.template == ctx.s["lighting_off"] for b in blocks):
                blocks += [_h(ctx, "h_lighting"), _p(ctx, "lighting_off")]
            continue
        if part == "lighting":
            blocks += _lighting_blocks(ctx)
        elif part == "ambient":
            blocks += _ambient_blocks(ctx)
        elif part == "emission":
            if f.emission:
                blocks += _emission_blocks(ctx)
            elif part in ctx.asked:
                blocks += [_h(ctx, "h_emission"),
                           _p(ctx, "inactive_emission", m=cat(M_EMI, EQ, "0"))]
        elif part == "diffuse":
            blocks += _diffuse_blocks(ctx)
        elif part == "specular":
            blocks += _specular_blocks(ctx)
        elif part == "attenuation":
            if f.attenuation:
                blocks += _attenuation_blocks(ctx)
            elif _explicit(ctx, part, which, lesson):
                blocks += [_h(ctx, "h_attenuation"),
                           _p(ctx, "inactive_attenuation", d=cat(D, EQ, "1"))]
        elif part == "spot":
            if f.n_spot:
                blocks += _spot_blocks(ctx)
            elif _explicit(ctx, part, which, lesson):
                blocks += [_h(ctx, "h_spot"), _p(ctx, "inactive_spot")]
        elif part == "shading":
            blocks += _shading_blocks(ctx)
        elif part == "scanline":
            blocks += _scanline_blocks(ctx)
        elif part == "fog":
            if scene.fog is not None:
                blocks += _fog_blocks(ctx)
            elif _explicit(ctx, part, which, lesson):
                blocks += [_h(ctx, "h_fog"), _p(ctx, "inactive_fog", gl=Code("glDisable(GL_FOG)"))]
        elif part == "blend":
            if f.blending:
                blocks += _blend_blocks(ctx)
            elif _explicit(ctx, part, which, lesson):
                blocks += [_h(ctx, "h_blend"),
                           _p(ctx, "inactive_blend", gl=Code("glDisable(GL_BLEND)"))]
    return blocks


def _explicit(ctx: _Ctx, part: str, which, lesson) -> bool:
    """Asked for by name (not by default): then an inactive part says that it is off."""
    named = which is not None or bool(getattr(lesson, "formula", None))
    return named and part in ctx.asked


def formula_markdown(scene: Scene, lesson=None, lang: str = "eu", pixel_terms=None,
                     which=None, obj: int | None = None) -> FormulaText:
    """Markdown with $...$ / $$...$$ LaTeX: the lecture's equations for `scene`, active terms
    only, with the live values; errata notes beside the terms they concern.

    lesson: anything with a `formula` tuple of names from PARTS (a Lesson); `which` (names,
    or one name) wins over it; neither: DEFAULT_PARTS. "lighting" brings the ambient,
    emission, diffuse and specular terms; a part named explicitly but off in the scene says so.
    pixel_terms: a `Lighting` record (`CpuRenderer.inspect(...).fragments[k].lighting`) adds
    that pixel's numbers and their sum; passing the whole `FragmentRecord` also adds the
    scanline, fog and blending at the pixel and picks the object's material. obj: the object
    whose material is shown (default: the fragment's, else the first). lang: "eu" (default)
    or "en".

    The result is a str carrying `.plain`, the same content as `formula_plain` gives."""
    blocks = _blocks(scene, lesson, lang, pixel_terms, which, obj)
    return FormulaText(_to_markdown(blocks), _to_plain(blocks))


def formula_plain(scene: Scene, lesson=None, lang: str = "eu", pixel_terms=None, which=None,
                  obj: int | None = None) -> str:
    """The same content as `formula_markdown`, as readable Unicode text without LaTeX."""
    return _to_plain(_blocks(scene, lesson, lang, pixel_terms, which, obj))


# --- Drawing -----------------------------------------------------------------------------------

# ASCII for the characters of the plain text that a font may lack (imgui's default font and
# Roboto have no ⊗ or ‖).
ASCII_FALLBACK: dict[str, str] = {
    "⊗": "(x)", "‖": "||", "φ": "phi", "σ": "sigma", "δ": "delta", "λ": "lambda", "−": "-",
    "²": "^2", "Σ": "sum", "∞": "inf", "·": ".", "Δ": "Delta", "≤": "<=", "≥": ">=",
    "»": ">", "°": " deg",
}


def plain_ascii(text: str, keep=lambda ch: False) -> str:
    """Replace the characters of ASCII_FALLBACK that `keep(ch)` rejects."""
    return "".join(ch if ch not in ASCII_FALLBACK or keep(ch) else ASCII_FALLBACK[ch]
                   for ch in text)


def assets_folder() -> str:
    """imgui_bundle's assets (fonts/Roboto, fonts/latex): what imgui_md loads its fonts from."""

    return os.path.join(os.path.dirname(imgui_bundle.__file__), "assets")


def create_markdown_context():
    """For the viewer, after imgui.create_context() and the renderer backend's init: a
    markdown context pointed at imgui_bundle's assets, for its fonts (app/ui/panels/
    markdown.py: the text is drawn by rich_text, the formulas typeset by tex_images). LaTeX
    is off: imgui_md would keep a texture of every formula for good. Destroy it with
    imgui_md.destroy_context(ctx) before the renderer shuts down."""

    imgui_md.set_assets_folder(assets_folder())
    options = imgui_md.MarkdownOptions()
    options.with_latex = False
    return imgui_md.create_context(options)


_TEX_WORDS = {r"\otimes": "⊗", r"\cdot": "·", r"\lVert": "‖", r"\rVert": "‖", r"\phi": "φ",
              r"\sigma": "σ", r"\delta": "δ", r"\lambda": "λ", r"\Delta": "Δ", r"\infty": "∞",
              r"\geq": "≥", r"\leq": "≤", r"\max": "max", r"\min": "min", r"\sum": "Σ",
              r"\cos": "cos", r"\quad": "   ", r"\left": "", r"\right": "", r"\circ": "°"}


def latex_to_plain(markdown: str) -> str:
    """A rough plain reading of Markdown with LaTeX (for text that did not come from
    formula_markdown): \\mathbf{x} -> x, \\text{amb} -> amb, \\frac{a}{b} -> (a)/(b), ..."""
    s = markdown.replace("$$", "").replace("$", "")
    for _ in range(4):
        s = re.sub(r"\\frac\{([^{}]*)\}\{([^{}]*)\}", r"(\1)/(\2)", s)
        s = re.sub(r"\\(?:mathbf|text|mathrm|boldsymbol)\{([^{}]*)\}", r"\1", s)
    for k, v in _TEX_WORDS.items():
        s = s.replace(k, v)
    s = re.sub(r"[_^]\{([^{}]*)\}", lambda m: ("_" if m.group(0)[0] == "_" else "^") + m.group(1),
               s)
    return _plain_text(s.replace("{", "").replace("}", "").replace("\\", ""))


__all__ = [
    "ASCII_FALLBACK",
    "DEFAULT_PARTS",
    "PARTS",
    "FormulaText",
    "create_markdown_context",
    "formula_markdown",
    "formula_plain",
    "latex_to_plain",
    "plain_ascii",
]
