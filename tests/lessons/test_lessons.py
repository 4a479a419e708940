"""The lessons in lessons/: they load, their reference PNGs render again, every renderer agrees
with the cpu reference on every scene they show, and each uses only the features it needs
(their exercises: tests/exercises).

Parity runs at a small size (the lesson's, scaled so its longer side is at most 128 px) to
keep the suite quick; the reference PNGs are compared at the lesson's own size.
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from app.analysis.compare_cmd import fixed_applies, run_compare
from app.analysis.metrics import compare, silhouette_band
from app.analysis.reference import GAP, panels, reference_image
from app.cli import LESSONS_DIR
from app.core.features import Features
from app.core.frame import read_png
from app.core.lesson import load_lesson
from app.core.materials import classic_materials

PARITY_MAX = 3  # 1/255, piglit's tolerance (SEMANTICS.md, "Tolerances")
PARITY_SIDE = 128  # the longer side of a parity render
REFERENCE_MAX = 1  # 1/255: a reference PNG against a fresh render

SLUGS = (
    "01-argiztatzea",
    "02-itzaldura-ereduak",
    "03-gouraud-eskaneatzea",
    "04-phong-normalak",
    "04b-normalak",
    "05-ingurune-argia",
    "06-isla-barreiatua",
    "07-ispilu-isla-phong",
    "08-blinn-erdibidea",
    "09-argi-motak",
    "10-ahuldura",
    "11-argi-fokua",
    "12-ekuazio-osoa",
    "13-opengl-argiak",
    "14-materialak",
    "15-nahasketa",
    "16-objektu-gardenak",
    "17-lanbroa",
)

_LESSONS: dict[str, object] = {}


def lesson(slug: str):
    if slug not in _LESSONS:
        _LESSONS[slug] = load_lesson(LESSONS_DIR / f"{slug}.toml")
    return _LESSONS[slug]


def parity_size(size: tuple[int, int]) -> tuple[int, int]:
    w, h = size
    k = min(1.0, PARITY_SIDE / max(w, h))
    return max(1, round(w * k)), max(1, round(h * k))


# --- loading, texts -------------------------------------------------------------------------


def test_the_lessons_are_the_seventeen_of_issue_5_and_the_normals_of_issue_11():
    assert tuple(sorted(p.stem for p in LESSONS_DIR.glob("*.toml"))) == SLUGS
    assert len(SLUGS) == 18


@pytest.mark.parametrize("slug", SLUGS)
def test_every_lesson_loads_with_texts_in_both_languages(slug):
    le = lesson(slug)
    assert le.slug == slug
    for text in (le.title, le.title_en, le.text, le.text_en):
        assert text.strip()
    assert le.formula and le.panels
    assert len(le.text) > 400, "the Basque text is the lesson: more than a caption"
    for v in le.variants:
        assert v.label.strip() and v.label_en.strip()


# Where the lecture's formula is wrong or differs from OpenGL (SEMANTICS.md, E1..E8), the
# lesson teaching it names the erratum, in Basque and in English.
ERRATA_NAMED = {
    "02-itzaldura-ereduak": ("E8",),
    "06-isla-barreiatua": ("E7",),
    "07-ispilu-isla-phong": ("E2",),
    "08-blinn-erdibidea": ("E1",),
    "10-ahuldura": ("E4", "E5"),
    "11-argi-fokua": ("E6",),
    "12-ekuazio-osoa": ("E5",),
    "17-lanbroa": ("E3",),
}


@pytest.mark.parametrize("slug", SLUGS)
def test_errata_are_named_where_the_lecture_is_taught(slug):
    le = lesson(slug)
    used = set(le.scene.lecture_form).union(*(v.scene.lecture_form for v in le.variants))
    for e in sorted(used | set(ERRATA_NAMED.get(slug, ()))):
        assert e in le.text and e in le.text_en, f"{slug}: {e} not named in the text"
    assert not le.scene.lecture_form, f"{slug}: the lesson's own scene computes OpenGL's form"


def test_blinn_lesson_shows_the_lectures_form_as_its_last_picture():
    # Issue 11: the student no longer edits the lesson file to see E1; a variant shows it.
    le = lesson("08-blinn-erdibidea")
    assert [("E1" in v.scene.lecture_form) for v in le.variants] == [False, False, False, True]
    assert 'lecture_form = ["E1"]' not in le.text


def test_scanline_lesson_shows_its_pixels():
    le = lesson("03-gouraud-eskaneatzea")
    assert max(le.size) <= 32 and le.scene.shading.model == "gouraud"
    assert [o.mesh for o in le.scene.objects] == ["triangle"]
    frame = reference_image(le)
    corners = frame[[1, 1, -2], [1, -2, -2], :3]  # nothing but background there
    inside = frame[le.size[1] // 2, le.size[0] // 3, :3].astype(int)
    assert (corners == 0).all() and inside.sum() > 150
    # three very different vertex colours: red, green and blue dominate somewhere
    rgb = frame[..., :3].astype(int)
    for c in range(3):
        others = np.delete(rgb, c, axis=2).max(axis=2)
        assert ((rgb[..., c] > 150) & (others < 90)).any(), f"channel {c} never dominates"


def test_attenuation_lesson_has_the_physical_falloff():
    le = lesson("10-ahuldura")
    light = le.scene.lights[0]
    assert light.type == "point" and light.attenuation == (0.0, 0.0, 1.0)
    assert any(v.scene.lights[0].attenuation == (1.0, 0.0, 0.0) for v in le.variants)


def test_fog_lesson_shows_the_three_modes():
    le = lesson("17-lanbroa")
    modes = [(v.scene.fog and v.scene.fog.mode, "E3" in v.scene.lecture_form)
             for v in le.variants]
    assert modes == [("linear", False), ("exp", False), ("exp2", False), ("exp", True),
                     (None, False), ("linear", False)]


def test_materials_lesson_has_the_lectures_three_and_the_classic_table():
    le = lesson("14-materialak")
    names = [v.scene.objects[0].material.name for v in le.variants]
    assert names[2:5] == ["brass", "bronze", "gold"]
    modes = [v.scene.objects[0].color_material for v in le.variants[:2]]
    assert [(cm.face, cm.mode) for cm in modes] == [("front", "diffuse"),
                                                    ("front", "ambient_and_diffuse")]
    table = le.variants[-1].scene.objects
    assert sorted(o.material.name for o in table) == sorted(classic_materials())
    assert {o.mesh for o in table} == {"teapot"}


# --- reference pictures ---------------------------------------------------------------------


def reference_png(slug: str) -> Path:
    return LESSONS_DIR / f"{slug}.png"


@pytest.mark.parametrize("slug", SLUGS)
def test_reference_png_renders_again(slug):
    le = lesson(slug)
    path = reference_png(slug)
    assert path.is_file(), f"{path.name} missing: run scripts/make_references.py {slug[:2]}"
    stored, text = read_png(path)
    fresh = reference_image(le, "cpu", opaque=True)
    n = len(panels(le))
    w, h = le.size
    assert fresh.shape == (h, n * w + (n - 1) * GAP, 4)
    assert stored.shape == fresh.shape, f"{path.name} is stale: run scripts/make_references.py"
    diff = np.abs(stored.astype(int) - fresh.astype(int)).max()
    assert diff <= REFERENCE_MAX, f"{path.name} differs by {diff}/255 from a fresh render"
    assert "argitasuna-scene" in text


# --- parity: every scene a lesson shows, gpu and fixed against cpu ----------------------------

PANELS = [(slug, i) for slug in SLUGS for i in range(len(panels(lesson(slug))))]


@pytest.fixture(scope="module")
def renderers() -> tuple[str, ...]:
    """The renderers this machine has: cpu always, gpu and fixed when an EGL context opens."""
    from app.renderers import make_renderer  # noqa: PLC0415

    have = ["cpu"]
    for kind in ("gpu", "fixed"):
        try:
            make_renderer(kind).render(lesson(SLUGS[2]).scene, (8, 8))
        except Exception as exc:  # noqa: BLE001  (no EGL, no Mesa: say so, test the rest)
            print(f"{kind} renderer unavailable: {exc}")
            continue
        have.append(kind)
    if len(have) == 1:
        pytest.skip("neither the gpu nor the fixed renderer can open a context here")
    return tuple(have)


def every_silhouette(scene, size) -> np.ndarray:
    """The silhouette band of each object drawn alone, united. Where objects are blended,
    the edges of what lies beneath a translucent surface show through it, but the frame's
    object ids only name the top surface, so run_compare's band misses them; a coverage
    difference there (sub-pixel rounding, allowed) would read as an error of tens of 1/255."""
    from app.renderers import make_renderer  # noqa: PLC0415

    band = np.zeros(size[::-1], dtype=bool)
    for obj in scene.objects:
        f = make_renderer("cpu").render(replace(scene, objects=(obj,)), size)
        band |= silhouette_band(f.info["object_ids"], f.depth)
    return band


@pytest.mark.parametrize(("slug", "index"), PANELS, ids=[f"{s}[{i}]" for s, i in PANELS])
def test_renderers_agree_with_the_cpu_reference(slug, index, renderers):
    le = lesson(slug)
    label, _, scene = panels(le)[index]
    size = parity_size(le.size)
    result = run_compare(scene, size, renderers)
    band = result["band"]
    if Features.from_scene(scene).blending:
        band = band | every_silhouette(scene, size)
    ref = result["frames"]["cpu"].rgba8
    applies, why = fixed_applies(scene)
    if "fixed" in renderers:
        assert ("fixed" in result["frames"]) == applies, why
    report = []
    for name, frame in result["frames"].items():
        if name == "cpu":
            continue
        m = compare(ref, frame.rgba8, band)
        report.append(f"{name} {m.max_abs:.0f}/255")
        if m.max_abs > PARITY_MAX:
            diff = np.abs(ref.astype(int) - frame.rgba8.astype(int)).max(axis=2)
            diff[band] = 0
            y, x = np.unravel_index(np.argmax(diff), diff.shape)
            pytest.fail(f"{slug} [{label}] at {size}: {name} differs by {m.max_abs:.0f}/255 "
                        f"away from silhouettes; pixel (x={x}, y={y}): cpu "
                        f"{ref[y, x].tolist()}, {name} {frame.rgba8[y, x].tolist()}")
    print(f"{slug} [{label}]: " + ", ".join(report))


# --- features: each lesson uses what it teaches, nothing more --------------------------------


def feat(shading: str, rest: str = "", specular: str = "blinn") -> str:
    head = f"shading={shading} specular={specular} interpolation=perspective"
    return f"{head} {rest}".strip()


DIR1 = "lighting n_directional=1"
EXPECTED_FEATURES: dict[str, tuple[str, list[str]]] = {
    "01-argiztatzea": (feat("gouraud", DIR1), [feat("gouraud"), feat("gouraud", DIR1)]),
    "02-itzaldura-ereduak": (
        feat("gouraud", DIR1),
        [feat("flat", DIR1), feat("gouraud", DIR1), feat("phong", DIR1),
         feat("flat", DIR1 + " lecture_form=E8")],
    ),
    "03-gouraud-eskaneatzea": (
        feat("gouraud", "lighting n_point=3"),
        [feat("gouraud", "lighting n_point=3"),
         "shading=gouraud specular=blinn interpolation=screen lighting n_point=3",
         feat("gouraud", "lighting n_point=3")],
    ),
    "04-phong-normalak": (feat("phong", DIR1), [feat("gouraud", DIR1), feat("phong", DIR1)]),
    "04b-normalak": (feat("gouraud", DIR1), [feat("gouraud", DIR1)] * 4),
    "05-ingurune-argia": (feat("gouraud", DIR1), [feat("gouraud", DIR1)] * 2),
    "06-isla-barreiatua": (
        feat("gouraud", DIR1),
        [feat("gouraud", DIR1)] + [feat("gouraud", DIR1 + " emission")] * 2  # the ring glows
        + [feat("gouraud", DIR1 + " lecture_form=E7")],
    ),
    "07-ispilu-isla-phong": (
        feat("phong", DIR1, "phong"),
        [feat("phong", DIR1, "phong")] * 3
        + [feat("phong", DIR1 + " emission", "phong")] * 2
        + [feat("phong", DIR1 + " lecture_form=E2", "phong")],
    ),
    "08-blinn-erdibidea": (
        feat("phong", DIR1),
        [feat("phong", DIR1, "phong"), feat("phong", DIR1), feat("phong", DIR1),
         feat("phong", DIR1 + " lecture_form=E1")],
    ),
    "09-argi-motak": (
        feat("phong", "lighting n_point=1"),
        [feat("gouraud", DIR1), feat("gouraud", "lighting n_point=1"),
         feat("gouraud", "lighting n_spot=1"), feat("gouraud", "lighting n_spot=1"),
         feat("phong", "lighting n_spot=1")],
    ),
    "10-ahuldura": (
        feat("gouraud", "lighting n_point=1 attenuation emission"),
        [feat("gouraud", "lighting n_point=1 emission"),
         feat("gouraud", "lighting n_point=1 attenuation emission"),
         feat("gouraud", "lighting n_point=1 emission")],
    ),
    "11-argi-fokua": (
        feat("phong", "lighting n_spot=1"),
        [feat("phong", "lighting n_spot=1")] * 2
        + [feat("phong", "lighting n_spot=1 lecture_form=E6")]
        + [feat("gouraud", "lighting n_spot=1")] * 2,
    ),
    "12-ekuazio-osoa": (
        feat("phong", "lighting n_spot=1 attenuation emission"),
        [feat("phong", "lighting n_spot=1 attenuation emission")] * 4
        + [feat("gouraud", "lighting n_spot=1 attenuation emission")] * 3
        + [feat("gouraud", "lighting n_spot=1 attenuation emission lecture_form=E5")],
    ),
    "13-opengl-argiak": (
        feat("gouraud", "lighting n_directional=3 two_side local_viewer"),
        [feat("gouraud", "lighting n_directional=3"),
         feat("gouraud", "lighting n_directional=3 local_viewer"),
         feat("gouraud", "lighting n_directional=3 two_side local_viewer")],
    ),
    "14-materialak": (
        feat("gouraud", DIR1),
        [feat("gouraud", DIR1 + " color_material")] * 2 + [feat("gouraud", DIR1)] * 4,
    ),
    "15-nahasketa": (
        feat("gouraud", DIR1 + " blending"),
        [feat("gouraud", DIR1 + " blending")] * 3,
    ),
    "16-objektu-gardenak": (
        feat("gouraud", DIR1 + " blending"),
        [feat("gouraud", DIR1 + " blending")] * 4,
    ),
    "17-lanbroa": (
        feat("gouraud", DIR1 + " fog=linear"),
        [feat("gouraud", DIR1 + " fog=linear"), feat("gouraud", DIR1 + " fog=exp"),
         feat("gouraud", DIR1 + " fog=exp2"), feat("gouraud", DIR1 + " fog=exp lecture_form=E3"),
         feat("gouraud", DIR1), feat("gouraud", DIR1 + " fog=linear")],
    ),
}


def test_expected_features_cover_every_lesson():
    assert tuple(EXPECTED_FEATURES) == SLUGS


@pytest.mark.parametrize("slug", SLUGS)
def test_each_lesson_uses_only_the_features_it_needs(slug):
    le = lesson(slug)
    base, variants = EXPECTED_FEATURES[slug]
    assert Features.from_scene(le.scene).describe() == base
    assert [Features.from_scene(v.scene).describe() for v in le.variants] == variants


# --- exercises: tests/exercises (generated from the lessons' [[exercises]]) ------------------


# --- every erratum as a picture (issue 11) ---------------------------------------------------

VISIBLE = 20  # 1/255: a difference one sees
VISIBLE_SHARE = 0.01  # of the pixels

# Where each erratum is seen at a glance (docs/LESSONS.md says the same).
ERRATA_PICTURES = {
    "E1": "08-blinn-erdibidea",
    "E2": "07-ispilu-isla-phong",
    "E3": "17-lanbroa",
    "E5": "12-ekuazio-osoa",
    "E6": "11-argi-fokua",
    "E7": "06-isla-barreiatua",
    "E8": "02-itzaldura-ereduak",
}


def make_cpu():
    from app.renderers import make_renderer  # noqa: PLC0415

    return make_renderer("cpu")


def visible_share(a, b) -> float:
    d = np.abs(a[..., :3].astype(int) - b[..., :3].astype(int)).max(axis=2)
    return float((d > VISIBLE).mean())


def test_every_erratum_has_a_picture():
    from app.core.model import ERRATA  # noqa: PLC0415

    assert set(ERRATA_PICTURES) | {"E4"} == set(ERRATA)


@pytest.mark.parametrize("erratum", sorted(ERRATA_PICTURES))
def test_each_erratum_has_a_variant_visibly_unlike_gl(erratum):
    le = lesson(ERRATA_PICTURES[erratum])
    shown = [v for v in le.variants if erratum in v.scene.lecture_form]
    assert shown, f"{le.slug}: no variant computes the lecture's {erratum}"
    for v in shown:
        gl = replace(v.scene, lecture_form=v.scene.lecture_form - {erratum})
        share = visible_share(make_cpu().render(v.scene, le.size).rgba8,
                              make_cpu().render(gl, le.size).rgba8)
        assert share >= VISIBLE_SHARE, (
            f"{le.slug} [{v.label}]: only {share:.2%} of the pixels differ from GL's by more "
            f"than {VISIBLE}/255")


def test_e4_the_lectures_rule_does_not_bound_the_light():
    """E4 is a rule, not a formula: (0, 0, 1) obeys s_c + s_l + s_q <= 1, yet near the light
    it gives more light than d = 1 (the same light with (1, 0, 0)), visibly."""
    le = lesson("10-ahuldura")
    physical, unit = (next(v for v in le.variants if v.scene.lights[0].attenuation == k
                           and v.scene.lights[0].diffuse == le.scene.lights[0].diffuse)
                      for k in ((0.0, 0.0, 1.0), (1.0, 0.0, 0.0)))
    assert sum(physical.scene.lights[0].attenuation) <= 1
    a = make_cpu().render(physical.scene, le.size).rgba8[..., :3].astype(int)
    b = make_cpu().render(unit.scene, le.size).rgba8[..., :3].astype(int)
    brighter = ((a - b).max(axis=2) > VISIBLE).mean()
    assert brighter >= VISIBLE_SHARE, f"d > 1 shows on only {brighter:.2%} of the pixels"


# --- the normals lesson (issue 11: the missing slide) ----------------------------------------


def test_normals_lesson_sorts_after_phong_and_old_numbers_still_resolve():
    from app.cli import resolve_lesson  # noqa: PLC0415

    assert SLUGS.index("04b-normalak") == SLUGS.index("04-phong-normalak") + 1
    assert resolve_lesson("04b").stem == "04b-normalak"
    for number, slug in (("4", "04-phong-normalak"), ("04", "04-phong-normalak"),
                         ("5", "05-ingurune-argia"), ("17", "17-lanbroa")):
        assert resolve_lesson(number).stem == slug


def test_normals_lesson_shows_face_and_averaged_vertex_normals_under_gl_smooth():
    from app.core.mesh import build_mesh, vertex_normals  # noqa: PLC0415

    le = lesson("04b-normalak")
    face, averaged, cube, round_cube = (v.scene for v in le.variants)
    assert {s.shading.model for s in (face, averaged, cube, round_cube)} == {"gouraud"}
    assert dict(face.objects[0].mesh_params)["smooth"] is False
    assert face.objects[0].mesh == averaged.objects[0].mesh == "icosphere"
    # the "averaged" normals are what the text says: the area-weighted mean of the faces
    m = build_mesh(averaged.objects[0].mesh, averaged.objects[0].mesh_params)
    assert np.allclose(m.normals, vertex_normals(m.positions, m.triangles), atol=1e-9)
    # and one sees the difference: facets against a smooth surface
    share = visible_share(make_cpu().render(face, le.size).rgba8,
                          make_cpu().render(averaged, le.size).rgba8)
    assert share >= 0.05, f"face and vertex normals differ on only {share:.1%} of the pixels"
    assert "glNormal" in le.text and "GL_SMOOTH" in le.text and "glNormal" in le.text_en
