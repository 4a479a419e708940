"""Error against run time for one scene (app/analysis/accuracy.py, exact_scene.py): the
exact reference of whole scenes against fine tessellations, the ladder, the errors falling
as the tessellation grows, Phong's advantage at m = 128, the panel's numbers against
report's, the OBJ fallback and the `accuracy` command."""

from __future__ import annotations

import json
import math
from dataclasses import replace

import numpy as np
import pytest

from app.analysis import accuracy as ac
from app.analysis import exact
from app.analysis import exact_scene as es
from app.analysis import report as rp
from app.cli import main, resolve_lesson
from app.core.lesson import load_lesson
from app.core.mesh import cube
from app.core.model import Camera, Light, Material, Object, Scene, Shading
from app.cpu.geometry import build_geometry
from app.cpu.shading import shade

FAST = ac.Timing(gpu_repeats=1, gpu_rounds=1, cpu_repeats=1)


def lesson_scene(number: str, shininess: float | None = None) -> tuple[Scene, tuple]:
    lesson = load_lesson(resolve_lesson(number))
    scene = lesson.scene
    if shininess is not None:
        o = scene.objects[0]
        scene = replace(scene, objects=(replace(o, material=replace(
            o.material, shininess=shininess)), *scene.objects[1:]))
    return scene, tuple(lesson.size)


# --- the exact reference ---------------------------------------------------------------------


def fine(scene: Scene) -> Scene:
    """Phong at a tessellation far finer than the image: what the true surface looks like."""
    return ac.with_point(scene, ("phong", ac.level_resolution(scene, 5)))


def against_fine(scene: Scene, size) -> float:
    """The largest error of a fine Phong rendering against the exact reference."""
    ref = es.scene_reference(scene, size)
    assert ref.exact
    f = fine(scene)
    geo = build_geometry(f, size, snap=False)
    e_max, _, _, px = ac.errors(ref, shade(f, geo), ac.frame_ids(geo))
    assert px > 0.3 * ref.valid.sum()  # (the depth-jump band takes grazing floors)
    return e_max


MATERIAL = Material(ambient=(0.2, 0.2, 0.2, 1), diffuse=(0.6, 0.5, 0.4, 1),
                    specular=(0.5, 0.5, 0.5, 1), shininess=30.0)


@pytest.mark.parametrize("obj", [
    Object(mesh="plane", mesh_params=(("size", 3.0),), rotate=(10, 20, 0)),
    Object(mesh="cube", mesh_params=(("size", 1.2),), rotate=(25, 35, 0)),
    Object(mesh="torus", rotate=(40, 0, 0)),
    Object(mesh="triangle"),
    Object(mesh="sphere", scale=(1.0, 0.6, 0.8), rotate=(0, 30, 10)),  # an ellipsoid
    Object(mesh="icosphere", translate=(0.2, 0.0, -0.5)),
], ids=["plane", "cube", "torus", "triangle", "ellipsoid", "icosphere"])
def test_each_exact_surface_is_what_a_fine_tessellation_draws(obj):
    scene = Scene(camera=Camera(eye=(0.5, 1.2, 3.5)), shading=Shading(model="phong"),
                  lights=(Light(type="point", position=(1.5, 2.0, 2.5)),),
                  objects=(replace(obj, material=MATERIAL),), background=(0, 0, 0, 0))
    assert against_fine(scene, (72, 72)) <= 1.0  # 8-bit rounding, and the fine mesh's own


@pytest.mark.parametrize("number", ["09", "11", "17"])
def test_lessons_with_several_objects_spots_and_fog_have_an_exact_reference(number):
    """09: plane, sphere, cube and torus under three kinds of light; 11: a spotlight on a
    floor under a ball; 17: fog over cubes on a floor."""
    scene, size = lesson_scene(number)
    assert against_fine(scene, (size[0] // 2, size[1] // 2)) <= 1.0


def test_report_keeps_its_reference_bit_for_bit():
    for kind, t in (("sphere", 16), ("teapot", 8)):
        scene = rp.study_scene(kind, t, "phong", 8.0)
        a, b = exact.reference(scene, (48, 48)), es.scene_reference(scene, (48, 48))
        assert np.array_equal(a.rgba, b.rgba) and np.array_equal(a.valid, b.valid)
        assert np.array_equal(np.where(a.covered, 0, -1), b.object_ids)


def test_a_scene_with_an_obj_has_no_exact_surface_and_says_so():
    lesson = load_lesson(resolve_lesson("04b"))
    scene = next(v.scene for v in lesson.variants if v.scene.objects[0].mesh.endswith(".obj"))
    result = ac.run(scene, (48, 48), ac.Measurer(gpu=None, timing=FAST))
    ref = result.reference
    assert not ref.exact and ref.why == "obj" and ref.finest == "—"
    assert [p.shading for p in result.points] == [scene.shading.model] + [
        s for s in ac.SHADINGS if s != scene.shading.model]  # its own resolution only
    phong = next(p for p in result.points if p.shading == "phong")
    assert phong.cpu.error_max == 0.0  # the reference is that very image
    assert any("no exact surface" in line for line in ac.front_lines(result))


def test_blending_falls_back_to_the_finest_phong_rendering():
    scene, _ = lesson_scene("16")
    assert es.exact_support(scene)[0] == "blend"
    ref = es.scene_reference(scene, (32, 32), ac.finest_phong)
    assert not ref.exact and ref.valid.any()


# --- the ladder --------------------------------------------------------------------------------


def test_the_plan_starts_with_the_scene_and_a_pick_keeps_its_family():
    scene, _ = lesson_scene("11")  # a 24 x 24 floor and a 32 x 16 ball, Phong
    keys = ac.plan(scene)
    own = ac.resolution(scene)
    assert keys[0] == ("phong", own) and {k[0] for k in keys[:3]} == set(ac.SHADINGS)
    assert len(keys) == len(set(keys)) == 3 + 3 * len(ac.scene_levels(scene))
    picked = ac.with_point(scene, keys[7])
    assert ac.plan(picked)[0] == keys[7]
    assert ac.family(picked) == ac.family(scene)  # nothing new to measure
    assert set(ac.plan(picked)) < set(keys)  # its own point is on the ladder: all cached
    assert ac.label(scene, own) == "lurzorua d=24, bola 32×16"


def test_levels_stay_under_the_triangle_budget():
    scene, _ = lesson_scene("05")  # a teapot, a sphere and a torus
    for level in ac.scene_levels(scene):
        s = ac.with_resolution(scene, ac.level_resolution(scene, level))
        assert ac.triangle_count(s) <= ac.LEVEL_TRIANGLES
    assert ac.scene_levels(scene) == list(range(len(ac.scene_levels(scene))))


def test_a_divided_cube_is_the_cube_cut_finer():
    one, three = cube(1.2), cube(1.2, divisions=3)
    assert len(one.triangles) == 12 and len(one.positions) == 24
    assert len(three.triangles) == 108 and len(three.positions) == 6 * 16
    assert np.allclose(three.face_normals, three.normals[three.triangles[:, 0]])  # CCW out
    p = three.positions[three.triangles]
    area = np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1).sum() / 2
    assert area == pytest.approx(6 * 1.2**2)


# --- what the numbers say -----------------------------------------------------------------------


def ladder_errors(result: ac.Result, shading: str, which: str) -> list[float]:
    pts = sorted((p for p in result.points if p.shading == shading), key=lambda p: p.triangles)
    return [p.cpu.error(which) for p in pts]


@pytest.mark.parametrize("number, shininess", [("02", None), ("07", 20.0), ("07", 128.0)])
def test_gouraud_and_phong_errors_fall_as_the_tessellation_grows(number, shininess):
    scene, _ = lesson_scene(number, shininess)
    result = ac.run(scene, (96, 96), ac.Measurer(gpu=None, timing=FAST))
    for shading in ("gouraud", "phong"):
        for which in ac.ERRORS:
            errs = ladder_errors(result, shading, which)
            assert len(errs) >= 7
            for a, b in zip(errs, errs[1:], strict=False):
                assert b <= a or b <= 0.6, (shading, which, errs)  # or at the 8-bit floor
            assert errs[-1] < errs[0] / 10, (shading, which, errs)


def test_at_m_128_on_lesson_07_phong_reaches_an_error_with_fewer_triangles_than_gouraud():
    scene, _ = lesson_scene("07", 128.0)
    result = ac.run(scene, (160, 160), ac.Measurer(gpu=None, timing=FAST))
    for target in (8.0, 4.0, 2.0):
        phong = ac.fewest_triangles(result.points, "phong", target)
        gouraud = ac.fewest_triangles(result.points, "gouraud", target)
        assert phong is not None
        assert gouraud is None or gouraud.triangles >= 4 * phong.triangles, target


def test_the_panels_numbers_on_the_sphere_are_reports():
    """report's shading study and the viewer's panel (its worker process, plan and ladder)
    on report's sphere at 64x64: every error and pixel count equal, gpu and cpu."""
    from app.ui.accuracy_worker import AccuracyRunner  # noqa: PLC0415  (a child process)

    config = replace(rp.quick_config(), teapot_tessellations=(), shininess=(8.0,),
                     precision_segments=())
    notes: list[str] = []
    rows = rp.shading_rows(config, rp.Progress(0, enabled=False), notes)
    scene = rp.study_scene("sphere", 32, "gouraud", 8.0)
    runner = AccuracyRunner(debounce=0.0, quiet=0.0)
    try:
        status = runner.wait(scene, config.size, timeout=180)
        assert status.state == "done", status
    finally:
        runner.close()
    points = {(p.shading, dict(p.resolution[0])["segments"]): p for p in status.points}
    compared = 0
    for r in rows:
        p = points[(r["shading"], r["tessellation"])]
        m = p.on(r["renderer"])
        assert m is not None, r
        assert (m.error_max, m.error_rms, m.error_p99, m.pixels) == (
            r["error_max"], r["error_rms"], r["error_p99"], r["pixels"]), r
        compared += 1
    assert compared == len(rows) >= len(config.sphere_segments) * 3


def test_the_front_is_fastest_first_and_undominated():
    scene, _ = lesson_scene("02")
    result = ac.run(scene, (64, 64), ac.Measurer(gpu=None, timing=FAST))
    fr = ac.front(result.points, "cpu", "p99")
    times = [p.cpu.seconds for p in fr]
    assert times == sorted(times) and len(fr) >= 2
    best = min(result.points, key=lambda p: p.cpu.error_p99)
    assert math.isclose(min(p.cpu.error_p99 for p in fr), best.cpu.error_p99, rel_tol=0.03)


# --- the command ---------------------------------------------------------------------------


def test_the_accuracy_command_writes_its_table_and_plot_and_prints_the_front(tmp_path, capsys):
    out = tmp_path / "acc"
    assert main(["accuracy", "02", "--size", "48x48", "-o", str(out), "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "Pareto front" in text and "this scene is gouraud 12×8" in text
    rows = (out / "accuracy.csv").read_text().splitlines()
    assert rows[0].startswith("shading,tessellation,triangles,renderer,error_max,error_p99")
    assert len(rows) - 1 in (21, 42)  # every point, on the cpu (and the gpu where it runs)
    assert (out / "accuracy.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    # --json; the files are there: without --force nothing is overwritten
    assert main(["accuracy", "02", "--size", "48x48", "-o", str(out), "--json"]) == 2
    assert "accuracy.csv" in capsys.readouterr().err
    assert main(["accuracy", "02", "--variant", "2", "--size", "48x48", "-o", str(out),
                 "--json", "--force", "--quiet"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["reference"]["exact"] and len(data["points"]) == 21
    assert data["points"][0]["own"] and data["points"][0]["shading"] == "phong"
    assert data["front"]["cpu_p99"]


def test_the_accuracy_command_refuses_a_bad_variant_in_one_line(tmp_path, capsys):
    assert main(["accuracy", "02", "--variant", "9", "-o", str(tmp_path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "no such variant" in err[0]
