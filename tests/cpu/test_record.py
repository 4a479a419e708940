"""The pixel record (app/cpu/record.py) against the pixel the cpu renderer wrote.

Over every lesson, every variant and every erratum switched on its own, at seeded random
pixels: the record's pieces add up again to the colour (float64, 1e-9) and, through fog and
blending, to the exact 8-bit pixel. Under Gouraud the lecture's three scanline formulas
hold for the record's numbers, stepping I += dI from x_a reaches I_p, and with screen-space
interpolation I_p is the pixel's colour before fog; under Phong N_p / |N_p| is the normal
the pixel was lit with.
"""

from __future__ import annotations

import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from app.analysis.metrics import reference_band
from app.cli import lesson_paths
from app.core import lighting as lt
from app.core.frame import read_png, to_unorm8
from app.core.lesson import load_lesson
from app.core.model import ERRATA, Shading
from app.cpu import record as rec
from app.cpu.geometry import build_geometry
from app.cpu.pipeline import BAND_PIXELS, CpuRenderer
from app.cpu.shading import fragment_colors, object_colors

SIZE = (40, 30)
PIXELS = 6  # random covered pixels per scene, plus one of the background
TOL = 1e-9


def _scenes(path):
    le = load_lesson(path)
    base = [("scene", le.scene)] + [(f"variant {k} ({v.label})", v.scene)
                                    for k, v in enumerate(le.variants)]
    for name, scene in base:
        yield name, scene
        for e in ERRATA:  # each erratum switched against the scene's own setting
            yield f"{name} ^{e}", replace(scene, lecture_form=scene.lecture_form ^ {e})


def _close(a, b, tol=TOL) -> bool:
    a, b = np.asarray(a, dtype=np.float64), np.asarray(b, dtype=np.float64)
    return bool(np.all((np.abs(a - b) <= tol) | (np.isnan(a) & np.isnan(b))))


def _pixels(frame, rng) -> list[tuple[int, int]]:
    ids = frame.info["object_ids"]
    ys, xs = np.nonzero(ids >= 0)
    out = []
    if len(xs):
        pick = rng.choice(len(xs), size=min(PIXELS, len(xs)), replace=False)
        out += [(int(xs[k]), int(ys[k])) for k in pick]
    bys, bxs = np.nonzero(ids < 0)
    if len(bxs):
        out.append((int(bxs[0]), int(bys[0])))
    return out


def _replay(record: rec.PixelRecord) -> np.ndarray:
    """The pixel from the record's pieces alone: recombined colour, fog, blend, 8 bits."""
    buffer = record.background
    for f in record.fragments:
        c = f.recombined_color()
        assert _close(c, f.color), (f.shading, c, f.color)
        if f.fog is not None:
            if f.fog.phi is not None:  # E3: c' = (1 - phi) c + phi c_fog
                rgb = (1.0 - f.fog.phi) * c[:3] + f.fog.phi * f.fog.color[:3]
            else:  # GL: C' = f C + (1 - f) C_fog
                rgb = f.fog.f * c[:3] + (1.0 - f.fog.f) * f.fog.color[:3]
            c = np.concatenate([rgb, c[3:]])
            assert _close(c, f.fog.after)
        b = f.blend
        assert np.array_equal(b.dst, buffer / 255.0)
        if b.src_factor is None:
            out = c
        else:
            with np.errstate(invalid="ignore"):
                out = np.clip(np.clip(c, 0, 1) * b.sigma + b.dst * b.delta, 0.0, 1.0)
        assert _close(out, b.result)
        buffer = to_unorm8(out)
        assert np.array_equal(buffer, b.rgba8)
    return buffer


def _check_lighting(li: rec.Lighting, scene):
    """The sums recombine, and the diffuse and specular terms are what their recorded dots
    give in the scene's form of the equation."""
    p, s = li.recombined()
    assert _close(p, li.primary) and _close(s, li.secondary)
    m = li.material
    for light in li.lights:
        assert _close(light.share(li.lecture_e5)[0], light.primary)
        src = scene.lights[light.index]
        k = light.n_dot_l if scene.lecture("E7") else max(light.n_dot_l, 0.0)
        assert _close(light.i_diff, k * np.multiply(m.diffuse[:3], src.diffuse[:3]))
        lecture = scene.lecture("E2" if light.r is not None else "E1")
        with np.errstate(invalid="ignore"):
            if lecture:
                power = max(np.power(light.spec_dot if light.r is not None
                                     else max(light.spec_dot, 0.0), m.shininess), 0.0)
            else:
                power = float(light.n_dot_l > 0) * max(light.spec_dot, 0.0) ** m.shininess
        if light.h is not None and not np.any(light.h):
            power = 0.0  # l = -v: no halfway vector, no highlight
        want = power * np.multiply(m.specular[:3], src.specular[:3])
        assert _close(light.i_spec, want, 1e-9 * max(1.0, float(np.nanmax(np.abs(want)))))


def _check_scanline(f: rec.FragmentRecord):
    s = f.scanline
    (y1, y2, y3), (x1, x2, x3) = s.y, s.x
    i1, i2, i3 = s.values
    assert y1 >= y2 >= y3 and y1 >= s.y_s >= y3  # GL's window y, up: 1 at the top
    if s.edge_a == (1, 2):  # I_a = I_1 + (I_2 - I_1)(y_s - y_1)/(y_2 - y_1)
        assert _close(s.i_a, i1 + (i2 - i1) * (s.y_s - y1) / (y2 - y1))
        assert _close(s.x_a, x1 + (x2 - x1) * (s.y_s - y1) / (y2 - y1))
    else:  # below vertex 2: along edge 2-3
        assert _close(s.i_a, i2 + (i3 - i2) * (s.y_s - y2) / (y3 - y2))
    assert _close(s.i_b, i1 + (i3 - i1) * (s.y_s - y1) / (y3 - y1))
    assert _close(s.x_b, x1 + (x3 - x1) * (s.y_s - y1) / (y3 - y1))
    assert _close(s.i_p, s.i_a + (s.i_b - s.i_a) * (s.x_p - s.x_a) / (s.x_b - s.x_a))
    assert _close(s.d_i, (s.i_b - s.i_a) / (s.x_b - s.x_a))
    assert _close(s.i_stepped, s.i_p), (s.i_stepped, s.i_p, s.steps)
    assert _close(s.lam.sum(), 1.0)
    if f.interpolation == "screen":
        # the lecture's screen-space weights are the ones the pipeline used
        assert _close(s.lam, f.weights)
        assert _close(f.perspective_difference, 0.0)
        if f.shading == "gouraud":
            assert _close(np.clip(s.i_p, 0, 1), f.color)
        else:
            n = s.i_p / np.linalg.norm(s.i_p)
            assert _close(n, f.lighting.n)


LESSONS = lesson_paths()


@pytest.mark.parametrize("path", LESSONS, ids=[p.stem[:2] for p in LESSONS])
def test_the_record_recombines_to_the_pixel(path):
    rng = np.random.default_rng(int(path.stem[:2]))
    renderer = CpuRenderer()
    counts = {"gouraud": 0, "phong": 0, "flat": 0, "scanline": 0}
    for name, scene in _scenes(path):
        for shading in {scene.shading, replace(scene.shading, interpolation="screen")}:
            s = replace(scene, shading=shading)
            frame = renderer.render(s, SIZE)
            for x, y in _pixels(frame, rng):
                record = renderer.inspect(s, SIZE, x, y)
                assert np.array_equal(record.rgba8, frame.rgba8[y, x]), (name, x, y)
                assert np.array_equal(_replay(record), frame.rgba8[y, x]), (name, x, y)
                for f in record.fragments:
                    counts[f.shading] += 1
                    if f.lighting is not None:
                        _check_lighting(f.lighting, s)
                    for v in f.vertex_lighting or ():
                        _check_lighting(v, s)
                    if f.shading == "flat" and f.lit:
                        assert f.flat_at == ("centroid" if s.lecture("E8") else "provoking")
                    if f.scanline is not None:
                        counts["scanline"] += 1
                        _check_scanline(f)
    assert sum(counts.values()), "no fragment inspected"


def test_gouraud_and_phong_of_one_scene_give_the_lecture_numbers():
    """Lesson 03 under Gouraud and Phong with screen-space interpolation, at every covered
    pixel of a small image: no pixel lacks its scanline record."""
    le = load_lesson(next(p for p in LESSONS if p.stem.startswith("03")))
    renderer = CpuRenderer()
    for model in ("gouraud", "phong"):
        scene = replace(le.scene, shading=Shading(model=model, interpolation="screen"))
        frame = renderer.render(scene, (24, 24))
        ys, xs = np.nonzero(frame.info["object_ids"] >= 0)
        assert len(xs) > 50
        for x, y in zip(xs, ys, strict=True):
            f = renderer.inspect(scene, (24, 24), int(x), int(y)).top
            assert f.scanline is not None, (model, x, y, f.scanline_note)
            _check_scanline(f)


def test_flat_shading_reports_the_provoking_vertex_colour():
    """The reviewer's case: flat shading, the inspector said 0.747 where the pixel was 0.795.
    The record's colour is the provoking vertex's lit colour, and that is the pixel."""
    le = load_lesson(next(p for p in LESSONS if p.stem.startswith("02")))
    scene = replace(le.scene, shading=replace(le.scene.shading, model="flat"),
                    fog=None)
    renderer = CpuRenderer()
    frame = renderer.render(scene, SIZE)
    ys, xs = np.nonzero(frame.info["object_ids"] >= 0)
    for x, y in list(zip(xs, ys, strict=True))[::7]:
        f = renderer.inspect(scene, SIZE, int(x), int(y)).top
        assert f.provoking == 2 and f.lighting is not None
        assert np.array_equal(f.lighting.color, f.color)
        if f.blend.src_factor is None:
            assert np.array_equal(to_unorm8(f.lighting.color), frame.rgba8[y, x])


def test_off_the_image_there_is_no_record():
    le = load_lesson(LESSONS[0])
    assert CpuRenderer().inspect(le.scene, SIZE, SIZE[0], 0) is None


# --- argitasuna inspect ----------------------------------------------------------------------


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "app", *args], capture_output=True, text=True,
                          timeout=120, cwd=Path(__file__).resolve().parents[2])


@pytest.mark.parametrize("lesson, variant", [("03", None), ("16", None), ("02", "Phong")])
def test_inspect_command_gives_the_rendered_pixel(tmp_path, lesson, variant):
    """`argitasuna inspect --json` as a subprocess: its rgba8 is the pixel `argitasuna render`
    wrote into the PNG, for the same lesson, variant and size."""
    pick = ["--variant", variant] if variant else []
    png = tmp_path / "out.png"
    done = _run("render", lesson, "-o", str(png), "--size", "48x36", *pick)
    assert done.returncode == 0, done.stderr
    rgba8, _ = read_png(png)
    ys, xs = np.nonzero(rgba8[..., :3].sum(axis=2) != rgba8[0, 0, :3].sum())
    assert len(xs), "the render drew nothing"
    for x, y in ((xs[len(xs) // 2], ys[len(ys) // 2]), (xs[0], ys[0]), (0, 0)):
        done = _run("inspect", lesson, "--pixel", f"{x},{y}", "--size", "48x36", "--json", *pick)
        assert done.returncode == 0, done.stderr
        got = json.loads(done.stdout)
        assert got["rgba8"] == rgba8[y, x].tolist(), (x, y)
        assert got["variant"] == (None if variant is None else got["variant"])
        for f in got["fragments"]:
            assert {"object", "shading", "interpolation", "color", "scanline"} <= set(f)
            if f["shading"] == "gouraud" and f["scanline"] is not None:
                assert {"I1", "I2", "I3", "y1", "y2", "y3", "ys", "xa", "xb", "xp", "Ia", "Ib",
                        "Ip", "dI"} <= set(f["scanline"])


def test_inspect_command_refuses_bad_input_in_one_line():
    for args, words in ((("03", "--pixel", "99,0"), "outside the"),
                        (("03", "--pixel", "1;2"), "expected X,Y"),
                        (("02", "--pixel", "1,2", "--variant", "9"), "no such variant"),
                        (("02", "--pixel", "1,2", "--variant", "nonesuch"), "known: 0 ")):
        done = _run("inspect", *args)
        assert done.returncode == 2 and words in done.stderr, (args, done.stderr)
        assert "Traceback" not in done.stderr


# --- the gpu pixel ---------------------------------------------------------------------------


@pytest.fixture(scope="module")
def gpu():
    pytest.importorskip("moderngl")
    from app.gpu.renderer import GpuRenderer  # noqa: PLC0415

    try:
        renderer = GpuRenderer()
    except Exception as exc:  # noqa: BLE001  (no EGL / no Mesa on this machine)
        pytest.skip(f"no headless OpenGL context: {exc}")
    yield renderer
    renderer.release()


@pytest.mark.parametrize("path", LESSONS, ids=[p.stem[:3] for p in LESSONS])
def test_the_gpu_pixel_is_the_records_within_one_step_off_silhouettes(gpu, path):
    """The record's rgba8 is the cpu pixel (above); the gpu's is within 1/255 of it
    wherever coverage cannot round differently (compare's silhouette band masked), for
    every variant and erratum switch."""
    renderer = CpuRenderer()
    rng = np.random.default_rng(7)
    for name, scene in _scenes(path):
        ref = renderer.render(scene, SIZE)
        got = gpu.render(scene, SIZE).rgba8.astype(int)
        d = np.abs(ref.rgba8.astype(int) - got).max(axis=2)
        d[reference_band(ref)] = 0
        assert d.max() <= 1, (name, np.argwhere(d > 1)[:5].tolist())
        for x, y in _pixels(ref, rng)[:2]:
            record = renderer.inspect(scene, SIZE, x, y)
            assert np.abs(record.rgba8.astype(int) - got[y, x]).max() <= 1 or \
                reference_band(ref)[y, x], (name, x, y)


def test_a_banded_image_is_inspected_from_its_row():
    """Above BAND_PIXELS `render` works in bands of rows; inspect then makes a pass of the
    pixel's row alone, and its record is still the rendered pixel, scanline and all."""
    le = load_lesson(next(p for p in LESSONS if p.stem.startswith("03")))
    size = (1024, BAND_PIXELS // 1024 + 8)
    renderer = CpuRenderer()
    frame = renderer.render(le.scene, size)
    ys, xs = np.nonzero(frame.info["object_ids"] >= 0)
    rng = np.random.default_rng(5)
    for k in rng.choice(len(xs), size=4, replace=False):
        x, y = int(xs[k]), int(ys[k])
        record = renderer.inspect(le.scene, size, x, y)
        assert np.array_equal(record.rgba8, frame.rgba8[y, x])
        assert np.array_equal(_replay(record), frame.rgba8[y, x])
        _check_scanline(record.top)


@pytest.mark.parametrize("path", LESSONS, ids=[p.stem[:2] for p in LESSONS])
def test_the_record_holds_the_shading_pass_own_numbers(path):
    """The record's colour before fog and after it are the numbers the shading pass gave
    that op when it shaded the whole frame, bit for bit: the record is the pass (issue 23),
    with two-sided lighting and separate specular colour switched as well."""
    rng = np.random.default_rng(100 + int(path.stem[:2]))
    le = load_lesson(path)
    for scene in [le.scene] + [v.scene for v in le.variants]:
        lm = scene.light_model
        for s in (scene, replace(scene, light_model=replace(
                lm, two_side=not lm.two_side, separate_specular=not lm.separate_specular))):
            geo = build_geometry(s, SIZE)
            after = fragment_colors(s, geo)
            lights = lt.eye_lights(s) if s.lighting else []
            options = lt.LightingOptions.from_scene(s)
            renderer = CpuRenderer()
            for x, y in _pixels(renderer.render(s, SIZE), rng):
                ops = np.flatnonzero(geo.ops.pixel == y * SIZE[0] + x)
                record = renderer.inspect(s, SIZE, x, y)
                assert len(record.fragments) == len(ops)
                for i, f in zip(ops, record.fragments, strict=True):
                    g, fr = geo.objects[f.object], geo.fragments[f.object]
                    before, _ = object_colors(s, s.objects[f.object], g, fr, lights, options)
                    k = int(np.flatnonzero(fr.sel == i)[0])
                    assert np.array_equal(f.color, before[k], equal_nan=True), (x, y)
                    fogged = f.fog.after if f.fog is not None else f.color
                    assert np.array_equal(fogged, after[i], equal_nan=True), (x, y)
