"""The formula overlay: active terms only, errata notes, the numbers at a pixel, MicroTeX."""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import textwrap
from dataclasses import replace
from pathlib import Path
from string import Formatter
from types import SimpleNamespace

import numpy as np
import pytest

from app.core import lighting as lt
from app.core.model import (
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
from app.cpu.pipeline import CpuRenderer
from app.ui import formulas as fm
from app.ui.formulas import formula_markdown, formula_plain
from app.ui.i18n import formulas_en, formulas_eu
from app.ui.locale_setup import ensure_microtex_locale, locale_works_in_subprocess

ROOT = Path(__file__).resolve().parents[2]
GOLD = Material(ambient=(0.24725, 0.1995, 0.0745, 1.0), diffuse=(0.75164, 0.60648, 0.22648, 1.0),
                specular=(0.628281, 0.555802, 0.366065, 1.0), shininess=51.2, name="gold")
TOTAL_BLINN_DIRECTIONAL = (r"\mathbf{i}_{\text{tot}} = \mathbf{a}_{\text{glob}} \otimes "
                           r"\mathbf{m}_{\text{amb}} + \mathbf{i}_{\text{amb}} + "
                           r"\mathbf{i}_{\text{diff}} + \mathbf{i}_{\text{spec}}")


def spot_scene(**kw) -> Scene:
    spot = Light(type="spot", position=(0.0, 0.0, 3.0), spot_direction=(0.0, 0.0, -1.0),
                 spot_exponent=12.5, spot_cutoff=30.0)
    return Scene(lights=(spot,), objects=(Object(material=GOLD),), **kw)


def equations(md: str) -> list[str]:
    return re.findall(r"\$\$(.+?)\$\$", md)


def latex_snippets(md: str) -> set[str]:
    return set(equations(md)) | set(re.findall(r"(?<!\$)\$([^$]+?)\$(?!\$)", md))


def note(text: str, erratum: str) -> str:
    """The erratum's note paragraph (Markdown or plain)."""
    for line in text.splitlines():
        if f"({erratum})" in line:
            return line
    raise AssertionError(f"no note for {erratum} in:\n{text}")


# --- Which terms are shown ---------------------------------------------------------------------


def test_directional_blinn_scene_has_no_spot_no_attenuation_no_emission_no_fog():
    scene = Scene(objects=(Object(material=GOLD),))  # GL_LIGHT0: directional, white; Blinn
    md = formula_markdown(scene)
    assert equations(md)[0] == TOTAL_BLINN_DIRECTIONAL
    assert md.plain.splitlines()[2].strip() == "i_tot = a_glob ⊗ m_amb + i_amb + i_diff + i_spec"
    for absent in (r"c_{\text{spot}}", r"s_{c}", r"\frac{1}{s_{c}", r"\mathbf{m}_{\text{emi}}",
                   r"\mathbf{c}_{\text{fog}}", r"\phi  =", "Ahuldura", "Argi-fokua", "Lanbroa",
                   "Nahasketa", "(E2)", "(E3)", "(E4)", "(E5)", "(E6)"):
        assert absent not in md, absent
    for absent in ("c_spot", "s_c", "m_emi", "c_fog", "φ ="):
        assert absent not in md.plain, absent
    assert not re.search(r"(^|[^\w])d = ", md.plain)
    assert r"\mathbf{h} = \frac{\mathbf{l} + \mathbf{v}}" in md  # Blinn's halfway vector
    assert r"\mathbf{r} = 2" not in md


def test_spot_scene_shows_c_spot_with_its_exponent_and_cutoff():
    md = formula_markdown(spot_scene())
    total = equations(md)[0]
    assert r"c_{\text{spot}}" in total and r"\left(\mathbf{i}_{\text{amb}}" in total
    assert r"^{12.5}" in md and r"\geq 0.866" in md  # s_exp = 12.5, cos 30° = 0.866
    assert "s_exp = 12.5" in md.plain and "s_cut = 30°" in md.plain
    assert "(E6)" in md and "d = " not in md.plain  # a spotlight with (1, 0, 0): no d


def test_spot_with_cutoff_180_is_one_in_gl_form():
    scene = spot_scene()
    scene = replace(scene, lights=(replace(scene.lights[0], spot_cutoff=180.0),))
    assert "c_spot = 1   s_cut = 180°" in formula_plain(scene)


def test_attenuation_and_emission_appear_when_used():
    point = Light(type="point", position=(1.0, 2.0, 3.0), constant_attenuation=0.5,
                  linear_attenuation=0.25, quadratic_attenuation=0.125)
    glowing = replace(GOLD, emission=(0.1, 0.0, 0.0, 1.0))
    scene = Scene(lights=(point,), objects=(Object(material=glowing),))
    md = formula_markdown(scene)
    total = equations(md)[0]
    assert r"\mathbf{m}_{\text{emi}}" in total and r"d\, \left(\mathbf{i}_{\text{amb}}" in total
    assert r"c_{\text{spot}}" not in md
    plain = md.plain
    assert "d = 1 / (0.5 + 0.25 ‖s_pos − p‖ + 0.125 ‖s_pos − p‖²)" in plain
    assert "m_emi = (0.100, 0.000, 0.000)" in plain
    assert ("s_c + s_l + s_q = 0.875: apunteen baldintza betetzen da; iturrian bertan d = 2."
            in plain)
    assert "(E4)" in md and "(E5)" in md


@pytest.mark.parametrize("k2, lang, rule, undefined", [
    (0.5, "en", "the lecture's rule holds", "d = ∞ (not defined: with s_c = 0 the denominator is "
     "0 there; the computation floors it at 10⁻⁶ so as not to divide by zero, which is why it "
     "gives the large finite number d = 1000000)."),
    (2.0, "eu", "apunteen baldintza ez da betetzen", "d = ∞ (ez dago definituta: s_c = 0 denez, "
     "izendatzailea 0 da bertan; kalkuluak behetik mugatzen du, 10⁻⁶ baliora, zeroz ez "
     "zatitzeko, eta horregatik ematen du d = 1000000 zenbaki finitu handia)."),
])
def test_e4_with_s_c_zero_says_d_at_the_source_is_not_defined(k2, lang, rule, undefined):
    """Issue 11, item 7: 1 / s_c at distance 0 has no value; the guard's 1 / 10⁻⁶ is named."""
    point = Light(type="point", position=(0.0, 0.0, 3.0), constant_attenuation=0.0,
                  quadratic_attenuation=k2)
    scene = Scene(lights=(point,), objects=(Object(material=GOLD),))
    md = formula_markdown(scene, lang=lang, which="attenuation")
    line = next(x for x in md.plain.splitlines() if x.startswith("s_c + s_l + s_q = "))
    assert line == f"s_c + s_l + s_q = {k2:g}: {rule}; " + (
        "iturrian bertan " if lang == "eu" else "at the source itself ") + undefined
    assert r"$d = \infty$" in md and "$10^{-6}$" in md and "$d = 1000000$" in md
    assert lt.attenuation_gain_at_source(0.0, 0.0, k2) == pytest.approx(1e6)  # the guard's


def test_e5_lecture_form_changes_the_total_equation():
    point = Light(type="point", position=(0.0, 0.0, 3.0), linear_attenuation=0.5)
    scene = Scene(lights=(point,), objects=(Object(material=GOLD),))
    assert "c_spot" not in formula_plain(scene)
    gl = formula_plain(scene).splitlines()[2].strip()
    lecture = formula_plain(replace(scene, lecture_form=frozenset({"E5"}))).splitlines()[2].strip()
    assert gl == "i_tot = a_glob ⊗ m_amb + d (i_amb + i_diff + i_spec)"
    assert lecture == "i_tot = a_glob ⊗ m_amb + i_amb + d (i_diff + i_spec)"


def test_several_lights_sum():
    lights = (Light(), Light(direction=(1.0, 0.0, 0.0), diffuse=(0.5, 0.5, 0.5, 1.0)))
    plain = formula_plain(Scene(lights=lights))
    assert "Σ_j (i_amb + i_diff + i_spec)" in plain
    assert "Batura piztuta dauden 2 argien gainean egiten da." in plain


@pytest.mark.parametrize(
    ("mode", "lecture", "expected"),
    [
        ("linear", False, r"\phi  = \frac{z - z_{0}}{z_{1} - z_{0}}"),
        ("exp", False, r"\phi  = 1 - e^{-\lambda z}"),
        ("exp2", False, r"\phi  = 1 - e^{-(\lambda z)^{2}}"),
        ("exp", True, r"\phi  = e^{-\lambda z}"),
        ("exp2", True, r"\phi  = e^{-(\lambda z)^{2}}"),
    ],
)
def test_fog_lines_per_mode(mode, lecture, expected):
    fog = Fog(mode=mode, color=(0.5, 0.5, 0.5, 1.0), density=0.35, start=2.0, end=8.0)
    scene = Scene(fog=fog, lecture_form=frozenset({"E3"} if lecture else set()))
    md = formula_markdown(scene, which=("fog",))
    eqs = equations(md)
    assert eqs[0] == (r"\mathbf{c}'_{p} = (1 - \phi )\mathbf{c}_{p} + \phi \, "
                      r"\mathbf{c}_{\text{fog}}")
    assert eqs[1] == expected
    plain = md.plain
    if mode == "linear":
        assert "φ = (z − 2) / (8 − 2)" in plain and "z_0 = 2   z_1 = 8" in plain
        assert "(E3)" not in md
    else:
        assert "λ = 0.35" in plain
        status = formulas_eu.STRINGS["status_lecture" if lecture else "status_gl"]
        assert status in note(plain, "E3")


def test_no_fog_line_without_fog_and_an_explicit_request_says_it_is_off():
    assert "Lanbroa" not in formula_markdown(Scene())
    md = formula_markdown(Scene(), which=("fog",))
    assert "Lanbroa desgaituta dago" in md and "$" not in md


@pytest.mark.parametrize("lecture", [False, True])
def test_e1_note_with_blinn_says_which_form_is_computed(lecture):
    scene = Scene(lecture_form=frozenset({"E1"} if lecture else set()))
    md = formula_markdown(scene)
    line = note(md, "E1")
    assert r"\max(0, (\mathbf{h} \cdot \mathbf{v})^{m})" in line  # what the lecture writes
    assert r"\max(\mathbf{n} \cdot \mathbf{h}, 0)^{m}" in line  # what OpenGL computes
    assert "normalaren menpe" in line  # why it matters
    s = formulas_eu.STRINGS
    assert (s["status_lecture"] in line) == lecture and (s["status_gl"] in line) != lecture
    assert "(E2)" not in md
    shown = next(e for e in equations(md) if e.startswith(r"\mathbf{i}_{\text{spec}} ="))
    if lecture:
        assert r"(\mathbf{h} \cdot \mathbf{v})" in shown
    else:
        assert r"f\, \max(\mathbf{n} \cdot \mathbf{h}, 0)^{m}" in shown
    en = formula_markdown(scene, lang="en")
    assert (formulas_en.STRINGS["status_lecture"] in note(en, "E1")) == lecture


def test_phong_specular_shows_r_and_e2():
    md = formula_markdown(Scene(shading=Shading(specular="phong")))
    assert r"\mathbf{r} = 2(\mathbf{n} \cdot \mathbf{l})\mathbf{n} - \mathbf{l}" in md
    assert "(E2)" in md and "(E1)" not in md


def test_shading_models():
    gouraud = formula_plain(Scene())
    assert "I_a = (I_1(y − y_2) + I_2(y_1 − y)) / (y_1 − y_2)" in gouraud
    assert "I_p = (I_a(x_b − x) + I_b(x − x_a)) / (x_b − x_a)" in gouraud
    phong = formula_plain(Scene(shading=Shading(model="phong")))
    assert "N_p = (N_a(x_b − x) + N_b(x − x_a)) / (x_b − x_a)" in phong
    assert "n = N_p / ‖N_p‖" in phong
    flat = formula_markdown(Scene(shading=Shading(model="flat")))
    assert "(E8)" in flat and formulas_eu.STRINGS["E8_gl"] in note(flat, "E8")
    scan = formula_plain(Scene(), which=("scanline",))
    assert "I_x+1 = I_x + ΔI_u = I_x + (I_b − I_a) / (x_b − x_a)" in scan


def test_blend_uses_the_lecture_sigma_delta_notation():
    obj = Object(material=replace(GOLD, diffuse=(0.7, 0.6, 0.2, 0.75)),
                 blend=Blend("ONE_MINUS_DST_COLOR", "ONE"), name="kopa")
    md = formula_markdown(Scene(objects=(obj,)))
    plain = md.plain
    assert "(σ_r R_s + δ_r R_d, σ_g G_s + δ_g G_d, σ_b B_s + δ_b B_d, σ_a A_s + δ_a A_d)" in plain
    assert ("((1 − R_d)R_s, (1 − G_d)G_s, (1 − B_d)B_s, (1 − A_d)A_s) + (R_d, G_d, B_d, A_d)"
            in plain)
    assert "glBlendFunc(GL_ONE_MINUS_DST_COLOR, GL_ONE)" in plain and "A_s = 0.750" in plain
    alpha = formula_plain(Scene(objects=(replace(obj, blend=Blend("SRC_ALPHA",
                                                                  "ONE_MINUS_SRC_ALPHA")),)))
    assert "A_s(R_s, G_s, B_s, A_s) + (1 − A_s)(R_d, G_d, B_d, A_d)" in alpha


def test_which_and_lesson_select_parts():
    scene = spot_scene(fog=Fog())
    only = formula_markdown(scene, which=("specular",))
    assert "Ispilu-isla (Blinn)" in only and "Argiztatze eredua" not in only
    assert "Lanbroa" not in only and "Argi-fokua\n" not in only
    lesson = SimpleNamespace(formula=("spot", "fog"))
    md = formula_markdown(scene, lesson=lesson)
    assert "### Argi-fokua" in md and "### Lanbroa" in md and "### Isla barreiatua" not in md
    assert formula_markdown(scene, lesson=lesson, which="diffuse").startswith("### Isla barreiatua")
    lit = formula_markdown(scene, which=("lighting",))
    assert all(f"### {t}" in lit for t in ("Argiztatze eredua", "Ingurune argia",
                                           "Isla barreiatua", "Ispilu-isla (Blinn)"))


def test_lighting_off():
    md = formula_markdown(Scene(lighting=False))
    assert "Argiztapena desgaituta dago" in md and r"\mathbf{i}_{\text{tot}}" not in md


# --- The numbers at a pixel ------------------------------------------------------------------


def pixel_scene(lecture=()) -> Scene:
    """A gold sphere lit by a spotlight with attenuation and a dim directional light."""
    spot = Light(type="spot", position=(0.5, 0.5, 3.0), spot_direction=(-0.1, -0.1, -1.0),
                 spot_exponent=4.0, spot_cutoff=40.0, ambient=(0.1, 0.1, 0.1, 1.0),
                 constant_attenuation=0.8, linear_attenuation=0.1, quadratic_attenuation=0.02)
    sun = Light(direction=(1.0, 1.0, 1.0), diffuse=(0.3, 0.3, 0.3, 1.0),
                specular=(0.2, 0.2, 0.2, 1.0), ambient=(0.05, 0.05, 0.05, 1.0))
    glowing = replace(GOLD, emission=(0.02, 0.01, 0.0, 1.0))
    return Scene(camera=Camera(eye=(0.0, 0.0, 4.0)), shading=Shading(model="phong"),
                 light_model=LightModel(ambient=(0.2, 0.2, 0.2, 1.0)), lights=(spot, sun),
                 objects=(Object(material=glowing),), lecture_form=frozenset(lecture))


def rgb_tuples(line: str) -> list[np.ndarray]:
    nums = r"[−-]?\d+\.\d+"
    return [np.array([float(x.replace("−", "-")) for x in m])
            for m in re.findall(rf"\(({nums}), ({nums}), ({nums})\)", line)]


@pytest.mark.parametrize("lecture", [(), ("E5",)])
def test_pixel_numbers_sum_to_the_pixel_colour_before_clamping(lecture):
    scene = pixel_scene(lecture)
    info = CpuRenderer().inspect(scene, (33, 33), 14, 13)
    entry = info.fragments[-1]  # the front face, the one left in the buffer
    terms = entry.lighting
    before = np.asarray(entry.color)[:3]
    assert before.max() < 1.0  # nothing clamped: the sum must be the colour itself

    # The record the numbers are read from, against the renderer and against lighting.light.
    assert np.allclose(terms.total, before, atol=1e-9)
    lit = lt.light(np.asarray(entry.p_eye)[None], np.asarray(terms.n).reshape(1, 3),
                   scene.objects[0].material, lt.eye_lights(scene), scene.light_model,
                   lt.LightingOptions.from_scene(scene))
    assert np.allclose(terms.total, lit.i_tot[0], atol=1e-12)
    assert all(p.total.max() > 0 for p in terms.lights)  # both lights light this pixel

    # The numbers as printed: each light's line and the sum line.
    plain = formula_plain(scene, pixel_terms=terms)
    lines = plain.splitlines()
    k = lines.index(formulas_eu.STRINGS["pixel_sum"])
    parts = rgb_tuples(lines[k + 1])
    *addends, total = parts
    assert len(addends) == 4  # a_glob ⊗ m_amb, m_emi, two lights
    assert np.allclose(total, before, atol=1e-3)
    assert np.allclose(sum(addends), total, atol=5e-4 * len(addends) + 1e-9)
    for light_sum in terms.lights:
        label = f"GL_LIGHT{light_sum.index} ("
        at = next(i for i, line in enumerate(lines) if line.startswith(label))
        assert np.allclose(rgb_tuples(lines[at + 1])[-1], light_sum.total, atol=5e-4 + 1e-9)
    # The terms printed for each light are the breakdown's own.
    for t in terms.lights:
        assert f"c_spot = {t.c_spot:.3f}" in plain or t.type != "spot"
        assert f"d = {t.d:.3f}" in plain or t.type == "directional"
    # The whole fragment entry also works, and the Markdown carries the same numbers.
    md = formula_markdown(scene, pixel_terms=entry)
    assert md.plain.count(fm.rgb(before).txt) >= 2  # the sum and the clamped colour
    assert fm.rgb(terms.total).tex in md


def test_pixel_with_fog_and_blend_entry():
    scene = replace(pixel_scene(), fog=Fog(mode="exp", density=0.2, color=(0.5, 0.5, 0.5, 1.0)))
    scene = replace(scene, objects=(replace(scene.objects[0], blend=Blend("SRC_ALPHA", "ONE")),))
    entry = CpuRenderer().inspect(scene, (33, 33), 16, 16).fragments[-1]
    plain = formula_plain(scene, pixel_terms=entry)
    assert f"φ = {1.0 - entry.fog.f:.3f}" in plain
    assert fm.rgb(entry.fog.after).txt in plain  # c'_p after fog
    assert "emaitza = (" in plain


# --- Plain text, strings -----------------------------------------------------------------------


def test_plain_fallback_has_no_latex():
    scenes = [Scene(), spot_scene(fog=Fog(mode="linear")), pixel_scene(("E5", "E6", "E7")),
              Scene(shading=Shading(model="flat", specular="phong"),
                    objects=(Object(blend=Blend("SRC_ALPHA_SATURATE", "ONE")),))]
    for scene in scenes:
        for lang in ("eu", "en"):
            plain = formula_plain(scene, lang=lang, which=fm.PARTS)
            assert "$" not in plain and "\\" not in plain and "`" not in plain
            assert "**" not in plain
            assert plain == formula_markdown(scene, lang=lang, which=fm.PARTS).plain


def test_plain_ascii_and_latex_to_plain():
    assert fm.plain_ascii("i_tot = a_glob ⊗ m_amb, ‖x‖²") == "i_tot = a_glob (x) m_amb, ||x||^2"
    assert fm.plain_ascii("φ ⊗", keep=lambda ch: ch == "φ") == "φ (x)"
    assert fm.latex_to_plain(r"$\mathbf{i}_{\text{amb}} = \frac{1}{2}$") == "i_amb = (1)/(2)"


def test_basque_and_english_have_the_same_keys_and_fields():
    eu, en = formulas_eu.STRINGS, formulas_en.STRINGS
    assert set(eu) == set(en)

    def fields(s: str) -> set[str]:
        return {name for _, name, _, _ in Formatter().parse(s) if name}

    for key in eu:
        assert fields(eu[key]) == fields(en[key]), key


def test_every_string_key_used_exists():
    source = Path(fm.__file__).read_text()
    used = set(re.findall(r'_(?:p|h)\(ctx, "(\w*[^_"])"', source))
    used |= {f"{e}_note" for e in re.findall(r'_note\(ctx, "(E\d)"', source)}
    assert used <= set(formulas_eu.STRINGS), used - set(formulas_eu.STRINGS)


# --- MicroTeX --------------------------------------------------------------------------------


def test_ensure_microtex_locale_returns_a_bool_that_holds_in_a_subprocess():
    ok = ensure_microtex_locale()
    assert isinstance(ok, bool)
    assert ensure_microtex_locale() is ok  # cached
    if ok:
        assert locale_works_in_subprocess(os.environ.get("LOCPATH"))


def _microtex():
    if not ensure_microtex_locale():
        pytest.skip("en_US.UTF-8 cannot be made here (no localedef or no locale sources)")
    from imgui_bundle import imgui_microtex  # noqa: PLC0415

    base = os.path.join(fm.assets_folder(), "fonts", "latex")
    imgui_microtex.init(os.path.join(base, "latinmodern-math.clm1"),
                        os.path.join(base, "latinmodern-math.otf"))
    return imgui_microtex


def test_microtex_draws_every_formula_without_errors():
    """MicroTeX draws what it does not understand (an unknown command) in red: none here."""
    mt = _microtex()
    entry = CpuRenderer().inspect(pixel_scene(), (33, 33), 14, 13).fragments[-1]
    gouraud = replace(pixel_scene(), shading=Shading(model="gouraud"))
    g_entry = CpuRenderer().inspect(gouraud, (33, 33), 14, 13).fragments[-1]
    for lang in ("eu", "en"):  # the scanline numbers of a Gouraud pixel
        snippets_g = latex_snippets(formula_markdown(gouraud, lang=lang, which=fm.PARTS,
                                                     pixel_terms=g_entry))
        assert any("x_{a}" in t for t in snippets_g)
    scenes = [pixel_scene(), pixel_scene(("E1", "E5", "E6", "E7")),
              replace(pixel_scene(), shading=Shading(model="flat", specular="phong"),
                      fog=Fog(mode="exp2"), lecture_form=frozenset({"E2", "E3", "E8"})),
              replace(spot_scene(fog=Fog(mode="linear", distance="radial")),
                      objects=(Object(blend=Blend("SRC_ALPHA_SATURATE", "ONE_MINUS_DST_ALPHA")),)),
              replace(pixel_scene(), lights=(replace(pixel_scene().lights[0],  # d = ∞ (E4)
                                                     constant_attenuation=0.0),))]
    snippets: set[str] = set(snippets_g)
    for scene in scenes:
        for lang in ("eu", "en"):
            snippets |= latex_snippets(formula_markdown(scene, lang=lang, which=fm.PARTS,
                                                        pixel_terms=entry))
    assert len(snippets) > 50 and r"d = \infty" in snippets and "10^{-6}" in snippets
    for tex in sorted(snippets):
        a = mt.render(tex, 20.0, 0xFF000000).pixels_as_array().astype(int)
        red = (a[..., 0] > 120) & (a[..., 1] < 60) & (a[..., 3] > 100)
        assert a[..., 3].max() > 0 and not red.any(), tex


_RENDER_SCRIPT = textwrap.dedent(r"""
    import json, sys
    import pyglet
    pyglet.options["headless"] = True
    import moderngl
    import numpy as np
    import pyglet.window
    from pyglet import gl
    from imgui_bundle import imgui
    from app.core.model import Scene
    from app.ui.formulas import FormulaText, formula_markdown
    from app.ui.panels.markdown import Markdown

    W, H = 640, 200
    config = gl.Config(red_size=8, green_size=8, blue_size=8, alpha_size=8, depth_size=24,
                       major_version=3, minor_version=3, forward_compatible=True)
    window = pyglet.window.Window(W, H, config=config, visible=False)
    ctx = moderngl.create_context()
    imgui.create_context()
    io = imgui.get_io()
    io.set_ini_filename("")
    io.display_size = (W, H)
    imgui.backends.opengl3_init("#version 330")
    md_view = Markdown()
    md_view.setup(ctx if sys.argv[1] == "md" else None)  # without a GL context: plain text
    md = formula_markdown(Scene(), which=("lighting",))
    shown = FormulaText("\n\n".join(md.split("\n\n")[:2]), "\n".join(md.plain.splitlines()[:3]))
    for _ in range(3):
        io.delta_time = 1 / 60
        imgui.backends.opengl3_new_frame()
        imgui.new_frame()
        md_view.begin_frame()
        imgui.set_next_window_pos((0, 0))
        imgui.set_next_window_size((W, H))
        imgui.begin("formula", flags=imgui.WindowFlags_.no_decoration)
        md_view.render_formula(shown)
        imgui.end()
        imgui.render()
        gl.glViewport(0, 0, W, H)
        gl.glClearColor(0.0, 0.0, 0.0, 1.0)
        gl.glClear(gl.GL_COLOR_BUFFER_BIT)
        imgui.backends.opengl3_render_draw_data(imgui.get_draw_data())
    buf = (gl.GLubyte * (W * H * 4))()
    gl.glReadPixels(0, 0, W, H, gl.GL_RGBA, gl.GL_UNSIGNED_BYTE, buf)
    a = np.frombuffer(buf, np.uint8).reshape(H, W, 4).astype(int)
    red = int(((a[..., 0] > 150) & (a[..., 1] < 110) & (a[..., 2] < 110)).sum())
    bright = int((a[..., :3].max(axis=-1) > 150).sum())
    latex = md_view.latex
    typeset = list(md_view.rich.drawn) if md_view.rich is not None else []
    md_view.shutdown()
    imgui.backends.opengl3_shutdown()
    imgui.destroy_context()
    print(json.dumps({"red": red, "bright": bright, "latex": latex, "typeset": typeset}))
""")


def _render_offscreen(mode: str) -> dict:
    done = subprocess.run([sys.executable, "-c", _RENDER_SCRIPT, mode], cwd=ROOT,
                          capture_output=True, text=True, timeout=180, check=False)
    if done.returncode != 0:
        if "pyglet" in done.stderr and ("EGL" in done.stderr or "headless" in done.stderr):
            pytest.skip(f"no headless OpenGL here: {done.stderr.strip().splitlines()[-1]}")
        raise AssertionError(done.stderr[-3000:])
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_the_formula_is_typeset_offscreen_not_as_red_source():
    """Headless pyglet (EGL) + imgui's OpenGL 3 renderer + the viewer's Markdown (rich_text
    with MicroTeX's textures): the title and the equation are drawn, the equation typeset,
    and nothing is red (MicroTeX draws what it cannot parse in red)."""
    if not ensure_microtex_locale():
        pytest.skip("en_US.UTF-8 cannot be made here: formulas fall back to plain text")
    result = _render_offscreen("md")
    assert result["latex"]
    assert any(r"\otimes" in tex for tex in result["typeset"]), result
    assert result["bright"] > 200, result
    assert result["red"] == 0, result


def test_the_formula_falls_back_to_plain_text_without_the_typesetter():
    result = _render_offscreen("plain")
    assert not result["latex"] and not result["typeset"], result
    assert result["bright"] > 20 and result["red"] == 0, result


def test_the_lesson_loader_names_the_viewers_panels_and_formulas():
    """A lesson's `panels` and `formula` lists are validated against app.core.lesson's
    PANELS and FORMULAS; the viewer draws EDIT_PANELS, INFO_PANELS and formulas.PARTS.
    They must name the same things (the statistics and accuracy panels are the viewer's
    own: no lesson opens them)."""
    from app.core import lesson  # noqa: PLC0415
    from app.ui import state  # noqa: PLC0415

    assert set(lesson.FORMULAS) == set(fm.PARTS)
    assert len(lesson.FORMULAS) == len(fm.PARTS)
    assert set(lesson.PANELS) == set(state.EDIT_PANELS + state.INFO_PANELS) - {"stats",
                                                                                "accuracy"}
    assert set(fm.DEFAULT_PARTS) <= set(fm.PARTS)


# --- The inspector's rows and lesson 03's diagram, from the record --------------------------


def _lesson03_record(model: str):
    from app.core.lesson import load_lesson  # noqa: PLC0415
    from app.resources import lessons_dir  # noqa: PLC0415

    le = load_lesson(next(lessons_dir().glob("03-*.toml")))
    scene = replace(le.scene, shading=replace(le.scene.shading, model=model))
    return CpuRenderer().inspect(scene, le.size, 15, 15)


def test_the_inspector_shows_a_gouraud_pixel_as_vertex_colours_and_the_scanline():
    """Lesson 03's point: inside a Gouraud triangle nothing is lit. The rows give the
    vertices' i_tot and I_a, I_b, I_p, never a per-pixel i_diff; under Phong they give the
    normals' scanline and then the lighting at the pixel."""
    from app.ui.panels.inspector import term_lines  # noqa: PLC0415
    from app.ui.state import tr  # noqa: PLC0415

    def en(key, **f):
        return tr(key, "en", **f)

    gouraud = {name.strip(): v for name, v in term_lines(_lesson03_record("gouraud"), en)}
    assert {"i_tot,1", "I_1", "I_a", "I_b", "I_p", "x_a (1-2)", "x_b (1-3)", "ΔI"} <= set(gouraud)
    assert not any("i_diff" in name or name == "n" for name in gouraud)
    record = _lesson03_record("gouraud")
    s = record.top.scanline
    assert gouraud["I_p"] == "(" + ", ".join(f"{c:.4g}" for c in s.i_p) + ")"
    phong = [name for name, _ in term_lines(_lesson03_record("phong"), en)]
    assert phong.index("N_p") < phong.index("n") < phong.index("  i_diff0")


def test_the_diagram_puts_a_b_and_p_on_the_scan_line_inside_the_box():
    from app.ui.panels.inspector import diagram_geometry  # noqa: PLC0415

    s = _lesson03_record("gouraud").top.scanline
    g = diagram_geometry(s, (300.0, 220.0))
    pts = g["corners"] + [g["a"], g["b"], g["p"]]
    assert all(0 <= x <= 300 and 0 <= y <= 220 for x, y in pts)
    assert g["a"][1] == g["b"][1] == g["p"][1]  # one scan line
    assert min(g["a"][0], g["b"][0]) <= g["p"][0] <= max(g["a"][0], g["b"][0])
    # vertex 1 is drawn at the top (GL's y up, the box's y down)
    assert g["corners"][0][1] == min(y for _, y in g["corners"])


@pytest.mark.parametrize("lecture, label", [((), "at_provoking_short"),
                                            (("E8",), "at_centroid_short")])
def test_a_flat_pixel_says_where_its_numbers_were_computed(lecture, label):
    """Flat shading lights one point per triangle: the formula's numbers are labelled as the
    provoking vertex's (GL) or the centroid's (E8), never as the pixel's."""
    scene = replace(pixel_scene(lecture), shading=Shading(model="flat"))
    entry = CpuRenderer().inspect(scene, (33, 33), 14, 13).top
    plain = formula_plain(scene, pixel_terms=entry, lang="en", which=fm.PARTS)
    want = formulas_en.STRINGS[label].replace("**", "").format(k="3")
    assert want in plain
    assert plain.count(want) >= 3  # the lighting's sum, n.l, the specular dots, ...
    assert formulas_en.STRINGS["pixel_label"].replace("**", "") not in plain
