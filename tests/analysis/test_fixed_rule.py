"""One rule for what Mesa's fixed function can draw (`glcode.fixed_verdict`, issue 23):
the viewer's fixed view, `compare` and `stability` decide alike for every lesson, variant
and erratum, and the rule is what Mesa does: where it says yes fixed and cpu agree within
1/255, where it says no they differ."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from app.analysis import stability as stb
from app.analysis.compare_cmd import fixed_applies, run_compare
from app.core.lesson import load_lesson
from app.core.model import ERRATA, Camera, Fog, Light, LightModel, Material, Object, Scene, Shading
from app.cpu.pipeline import CpuRenderer
from app.fixed.glcode import build_calls, fixed_verdict
from app.ui.views import fixed_notes

ROOT = Path(__file__).resolve().parents[2]
LESSONS = sorted((ROOT / "lessons").glob("*.toml"))


def _scenes(path):
    le = load_lesson(path)
    for scene in [le.scene] + [v.scene for v in le.variants]:
        yield scene
        for e in ERRATA:
            yield replace(scene, lecture_form=scene.lecture_form ^ {e})
        if scene.fog is not None:
            yield replace(scene, fog=replace(scene.fog, distance="radial"))


@pytest.fixture(scope="module")
def renderers():
    try:
        r = stb.Renderers(kinds=("fixed",))
    except Exception as exc:  # noqa: BLE001  (no EGL here)
        pytest.skip(f"no fixed renderer: {exc}")
    if "fixed" in r.unavailable:
        pytest.skip(r.unavailable["fixed"])
    yield r
    r.close()


@pytest.mark.parametrize("path", LESSONS, ids=[p.stem[:3] for p in LESSONS])
def test_the_viewer_compare_and_stability_decide_alike(path, renderers):
    size = (16, 12)
    for scene in _scenes(path):
        verdict = fixed_verdict(scene)
        viewer = not fixed_notes(scene)
        applies, why = fixed_applies(scene)
        compared = "fixed" in run_compare(scene, size, ("cpu", "fixed"))["frames"]
        ref = stb.careful_reference(scene, size)
        band = np.zeros(size[::-1], dtype=bool)
        stability = renderers.run("fixed", scene, size, ref, band).applies
        assert viewer == applies == compared == stability == verdict.applies, (
            scene.lecture_form, why)
        assert (why == "") == applies
        # the call list reproduces what the rule says, and notes what it cannot
        info = build_calls(scene).info
        assert info.get("lecture_form_unsupported", []) == list(verdict.unsupported)


# --- What Mesa draws ------------------------------------------------------------------------

BASE = Scene(
    camera=Camera(eye=(0.0, 1.5, 4.0)),
    objects=(Object(mesh="sphere", mesh_params=(("rings", 24), ("segments", 32)),
                    material=Material(ambient=(0.5, 0.4, 0.3, 1.0), shininess=20.0,
                                      specular=(0.6, 0.6, 0.6, 1.0))),
             Object(mesh="plane", translate=(0.0, -1.0, 0.0), scale=(3.0, 3.0, 3.0),
                    material=Material(ambient=(0.6, 0.6, 0.6, 1.0)))))
SPOT = Light(type="spot", position=(0.5, 2.5, 1.0), spot_direction=(-0.2, -1.0, -0.3),
             spot_cutoff=35.0, spot_exponent=6.0, ambient=(0.4, 0.3, 0.2, 1.0),
             linear_attenuation=0.3, quadratic_attenuation=0.1)
POINT = Light(type="point", position=(1.5, 1.0, 2.0), ambient=(0.3, 0.3, 0.5, 1.0),
              quadratic_attenuation=0.3)
SUN = Light(direction=(0.3, 0.8, 0.5))
FLAT = Shading(model="flat")
LINEAR = Fog(mode="linear", start=2.0, end=7.0, color=(0.5, 0.5, 0.6, 1.0))

YES = {  # the lecture's form differs from GL's here, and fixed function reproduces it
    "E3 linear fog": replace(BASE, lights=(SUN,), fog=LINEAR),
    "E5 point": replace(BASE, lights=(POINT,), lecture_form=frozenset({"E5"})),
    "E5 spot": replace(BASE, lights=(SPOT,), lecture_form=frozenset({"E5"})),
    "E6 spot": replace(BASE, lights=(SPOT,), lecture_form=frozenset({"E6"})),
    "E6 spot, exponent 0": replace(BASE, lights=(replace(SPOT, spot_exponent=0.0),),
                                   lecture_form=frozenset({"E6"})),
    "E8 flat, directional": replace(BASE, lights=(SUN,), shading=FLAT,
                                    lecture_form=frozenset({"E8"})),
    "E8 flat, two-sided": replace(BASE, lights=(SUN,), shading=FLAT,
                                  light_model=LightModel(two_side=True),
                                  lecture_form=frozenset({"E8"})),
}
NO = {  # and here it cannot
    "E8 flat, point light": replace(BASE, lights=(POINT,), shading=FLAT,
                                    lecture_form=frozenset({"E8"})),
    "E8 flat, local viewer": replace(BASE, lights=(SUN,), shading=FLAT,
                                     light_model=LightModel(local_viewer=True),
                                     lecture_form=frozenset({"E8"})),
    "E3 exp fog": replace(BASE, lights=(SUN,), fog=Fog(mode="exp", density=0.3,
                                                       color=(0.5, 0.5, 0.6, 1.0)),
                          lecture_form=frozenset({"E3"})),
    "E5, no light left": replace(BASE, lights=(POINT,) * 5, lecture_form=frozenset({"E5"})),
}
YES["E3 linear fog"] = replace(YES["E3 linear fog"], lecture_form=frozenset({"E3"}))


def _fixed_vs_cpu(renderers, scene, size=(200, 150)) -> int:
    ref = CpuRenderer().render(scene, size).rgba8
    got = renderers.fixed.render(scene, size).rgba8
    return int(np.abs(ref.astype(int) - got.astype(int)).max())


@pytest.mark.parametrize("name", list(YES))
def test_where_the_rule_says_yes_mesa_draws_the_lectures_form(name, renderers):
    scene = YES[name]
    assert fixed_verdict(scene).applies
    gl = CpuRenderer().render(replace(scene, lecture_form=frozenset()), (200, 150)).rgba8
    lecture = CpuRenderer().render(scene, (200, 150)).rgba8
    if name != "E3 linear fog":  # (the lecture's LINEAR phi is GL's f: nothing to show)
        assert np.abs(gl.astype(int) - lecture.astype(int)).max() > 10  # it matters here
    assert _fixed_vs_cpu(renderers, scene) <= 1


@pytest.mark.parametrize("name", list(NO))
def test_where_the_rule_says_no_mesa_draws_something_else(name, renderers):
    scene = NO[name]
    assert not fixed_verdict(scene).applies
    assert _fixed_vs_cpu(renderers, scene) > 10


def test_radial_fog_is_per_vertex_on_mesa_so_the_fixed_view_does_not_apply(renderers):
    scene = load_lesson(ROOT / "lessons" / "17-lanbroa.toml").scene
    radial = replace(scene, fog=replace(scene.fog, distance="radial"))
    verdict = fixed_verdict(radial)
    assert verdict.reasons == ("fixed_radial_fog",) and "per vertex" in verdict.why
    if renderers.fixed.render(radial, (16, 12)).info.get("radial_fog_unavailable"):
        pytest.skip("no GL_NV_fog_distance here")
    # the floor's large triangles: the per-vertex distance interpolated is not |p|
    assert _fixed_vs_cpu(renderers, radial, (160, 120)) >= 2
