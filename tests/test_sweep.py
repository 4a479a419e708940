"""`argitasuna sweep`: the spacing, the frames' scenes, every output format read back by
Pillow, and bad input refused in one line with nothing written."""

from __future__ import annotations

import math
import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from PIL import Image, ImageDraw

from app.core import mesh as meshes
from app.core.frame import write_png_atomic
from app.core.lesson import LessonError, load_lesson, parse_scene
from app.core.scene_io import scene_from_toml, scene_to_toml
from app.sweep import (
    SweepError,
    label_text,
    make_sweep,
    parse_set,
    spaced,
    sweep_from_toml,
    sweep_to_toml,
)
from app.sweep_write import (
    GAP,
    _covers,
    _font,
    read_xmp,
    sheet_layout,
    write_animation,
    write_sheet,
)

ROOT = Path(__file__).resolve().parent.parent
L07 = ROOT / "lessons" / "07-ispilu-isla-phong.toml"
SHININESS = "objects[0].material.shininess"


def run(*args: str) -> subprocess.CompletedProcess:
    env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
    return subprocess.run([sys.executable, "-m", "app", *args], cwd=ROOT, env=env,
                          capture_output=True, text=True, timeout=120)


def frames_of(path: Path) -> list[np.ndarray]:
    with Image.open(path) as im:
        out = []
        for k in range(getattr(im, "n_frames", 1)):
            im.seek(k)
            out.append(np.asarray(im.convert("RGBA")).copy())
    return out


# --- the maths ---------------------------------------------------------------------------------


def test_lin_spacing_has_equal_steps_and_log_spacing_equal_ratios():
    lin = spaced(1, 128, 8, "lin")
    assert lin[0] == 1 and lin[-1] == 128
    assert np.allclose(np.diff(lin), 127 / 7)
    log = spaced(1, 128, 8, "log")
    assert log == pytest.approx([1, 2, 4, 8, 16, 32, 64, 128], rel=1e-12)
    # log: equal ratios, i.e. equal steps of log v, and not the lin values
    assert np.allclose(np.diff(np.log(log)), math.log(2))
    assert not np.allclose(log, lin)


def shininess_scene(scene, m: float):
    """The scene with object 0's shininess set to m, built without the sweep code."""
    obj = scene.objects[0]
    return replace(scene, objects=(replace(obj, material=replace(obj.material, shininess=m)),
                                   *scene.objects[1:]))


def test_a_three_frame_log_sweep_is_5_20_80():
    # lesson 07 compares m = 5, 20, 80: a log sweep 5:80 over 3 frames is sqrt(5 * 80) = 20
    lesson = load_lesson(L07)
    sweep = make_sweep(lesson.scene, [parse_set(f"{SHININESS}=5:80:log")], 3, "07")
    assert sweep.values == ((5.0,), (20.0,), (80.0,))
    assert list(sweep.scenes) == [shininess_scene(lesson.scene, m) for m in (5.0, 20.0, 80.0)]


def test_integer_keys_stay_integers_and_float_keys_floats():
    lesson = load_lesson(L07)
    sets = [parse_set("objects[0].mesh_params.segments=6:48:log"), parse_set(f"{SHININESS}=4:64")]
    sweep = make_sweep(lesson.scene, sets, 5, "07")
    segments = [v[0] for v in sweep.values]
    assert segments == [6, 10, 17, 29, 48]  # round(6 * 8^(k/4))
    assert all(type(s) is int for s in segments)
    assert all(type(v[1]) is float for v in sweep.values)
    for scene, n in zip(sweep.scenes, segments, strict=True):
        assert dict(scene.objects[0].mesh_params)["segments"] == n
        assert type(dict(scene.objects[0].mesh_params)["segments"]) is int
    # the embedded sweep keeps them integers too (TOML integers), and rebuilds every scene
    about, again = sweep_from_toml(sweep_to_toml(sweep, lesson="07"))
    assert about == {"lesson": "07"}
    assert again.values == sweep.values and again.scenes == sweep.scenes
    assert all(type(v[0]) is int for v in again.values)


def test_a_mesh_parameter_left_at_its_default_is_still_an_integer():
    scene = parse_scene({"objects": [{"mesh": "sphere"}]})  # no mesh_params written
    assert scene.objects[0].mesh_params == ()
    sweep = make_sweep(scene, [parse_set("objects[0].mesh_params.segments=4:9")], 3, "here")
    assert [v[0] for v in sweep.values] == [4, 6, 9]  # 6.5 rounds to 6 (half to even)
    assert [dict(s.objects[0].mesh_params)["segments"] for s in sweep.scenes] == [4, 6, 9]


@pytest.mark.parametrize("text, error", [
    (f"{SHININESS}=1:200", "objects[0].material.shininess = 200: must be in [0, 128] "
                           "(GL_SHININESS)"),
    (f"{SHININESS}=-1:20", "objects[0].material.shininess = -1: must be in [0, 128]"),
    ("objects[0].material.shine=1:20", 'unknown key; did you mean "shininess"?'),
    ("objects[2].material.shininess=1:20",
     "objects[2]: out of range; objects has 1 entry (indices 0..0)"),
    ("fog.density=0:1", "fog: the scene has no fog"),
    ("lights[0].spot_exponent=0:10", "only spot lights use spot_direction"),
    ("objects[0].mesh_params.segments=3.5:9", "segments = 3.5: must be an integer"),
    ("objects[0].translate=0:1", "only numbers can be swept; this is an array: sweep one "
                                 "component, e.g. objects[0].translate[0]"),
    ("shading.model=0:1", 'only numbers can be swept; this is a string ("phong")'),
    ("objects[0].translate[3]=0:1", "out of range; the array has 3 entries (indices 0..2)"),
    (f"{SHININESS}=0:64:log", "log spacing needs FROM and TO > 0"),
    (f"{SHININESS}=1:64:cubic", "spacing 'cubic' must be lin or log"),
    (f"{SHININESS}=1", "the range must be FROM:TO"),
    (f"{SHININESS}=a:2", "FROM 'a' is not a number"),
    (f"{SHININESS}=20:20", "FROM and TO are both 20: nothing would move"),
])
def test_bad_sets_are_one_line_errors_naming_the_key_and_what_is_allowed(text, error):
    lesson = load_lesson(L07)
    with pytest.raises((SweepError, LessonError)) as e:
        make_sweep(lesson.scene, [parse_set(text)], 3, "lessons/07-ispilu-isla-phong.toml")
    assert error in str(e.value)
    assert "\n" not in str(e.value)


def test_a_value_refused_only_inside_the_range_is_refused_too():
    lesson = load_lesson(ROOT / "lessons" / "11-argi-fokua.toml")
    # 80 and 180 are both legal cutoffs, 130 (the middle frame) is not
    with pytest.raises(LessonError, match=r"lights\[0\].spot_cutoff = 130.0: must be in \[0, 90\]"):
        make_sweep(lesson.scene, [parse_set("lights[0].spot_cutoff=80:180")], 3, "11")


def test_labels_name_the_value_in_basque_and_english():
    sets = [parse_set(f"{SHININESS}=1:128"), parse_set("fog.density=0:0.5")]
    eu = "distira m = 16\nlanbroaren dentsitatea λ = 0.125"
    assert label_text(sets, (16.0, 0.125), "eu") == eu
    assert label_text(sets, (16.0, 0.125), "en") == "shininess m = 16\nfog density λ = 0.125"


def test_the_label_font_has_the_lectures_greek():
    # Pillow's own font has no λ and would draw a box: the viewer's Roboto (or DejaVu) does
    font = _font(20, "lanbroaren dentsitatea λ = 0.1")
    assert _covers(font, "λ")
    assert not _covers(font, "\U0010fffd\u4e2d")  # the check can tell a missing glyph


# --- the command and its files -----------------------------------------------------------------


def _gl_or_skip():
    try:
        from app.gpu.renderer import GpuRenderer  # noqa: PLC0415

        GpuRenderer().release()
    except Exception as exc:  # no EGL / no Mesa on this machine
        pytest.skip(f"no headless OpenGL context: {exc}")


@pytest.mark.parametrize("renderer", ["cpu", "gpu"])
def test_the_frames_of_a_sweep_equal_render_of_the_three_scenes(tmp_path, renderer):
    if renderer != "cpu":
        _gl_or_skip()
    out = tmp_path / "m.png"
    r = run("sweep", "07", "--set", f"{SHININESS}=5:80:log", "--frames", "3",
            "--size", "64x48", "--renderer", renderer, "-o", str(out))
    assert r.returncode == 0, r.stderr
    assert r.stderr.count("sweep: frame") == 3  # progress, one line a frame
    frames = frames_of(out)
    assert len(frames) == 3
    lesson = load_lesson(L07)
    for k, m in enumerate((5.0, 20.0, 80.0)):
        # `render` of the scene with m = 5, 20, 80, given as a screenshot carrying it
        shot, rendered = tmp_path / f"scene{k}.png", tmp_path / f"render{k}.png"
        scene = shininess_scene(lesson.scene, m)
        write_png_atomic(shot, np.zeros((1, 1, 4), np.uint8),
                         {"argitasuna-scene": scene_to_toml(scene)})
        r = run("render", str(shot), "--size", "64x48", "--renderer", renderer,
                "-o", str(rendered))
        assert r.returncode == 0, r.stderr
        assert np.array_equal(frames[k], frames_of(rendered)[0]), f"frame {k}, m = {m}"
    # the file opens like any exported PNG: its scene is the first frame's
    with Image.open(out) as im:
        text = dict(im.text)
    assert scene_from_toml(text["argitasuna-scene"]) == shininess_scene(lesson.scene, 5.0)
    _, sweep = sweep_from_toml(text["argitasuna-sweep"])
    assert list(sweep.scenes) == [shininess_scene(lesson.scene, m) for m in (5.0, 20.0, 80.0)]


@pytest.mark.parametrize("name", ["a.gif", "a.webp", "a.png", "sheet.png"])
def test_every_format_reads_back_with_the_right_frame_count_and_size(tmp_path, name):
    out = tmp_path / name
    args = ["sweep", "07", "--set", f"{SHININESS}=2:100:log", "--frames", "4",
            "--size", "48x40", "-o", str(out)]
    if name == "sheet.png":
        args += ["--sheet", "3x2"]
    r = run(*args)
    assert r.returncode == 0, r.stderr
    assert sorted(os.listdir(tmp_path)) == [name]  # no temporary file left behind
    with Image.open(out) as im:
        n, size, info = getattr(im, "n_frames", 1), im.size, dict(im.info)
    if name == "sheet.png":  # 3 columns, 2 rows of 48x40 cells, GAP pixels apart
        assert (n, size) == (1, (3 * 48 + 4 * GAP, 2 * 40 + 3 * GAP))
        sheet = frames_of(out)[0]
        assert np.all(sheet[GAP + 40 + GAP:, GAP + 48 + GAP + 48 + GAP:][:40, :48, :3] == 255)
        text = info
    else:
        assert (n, size) == (4, (48, 40))
        text = {"argitasuna-sweep": info["comment"].decode()} if name.endswith(".gif") else (
            read_xmp(info["xmp"]) if name.endswith(".webp") else info)
    about, sweep = sweep_from_toml(text["argitasuna-sweep"])
    assert about["renderer"] == "cpu" and about["size"] == [48, 40]
    assert [v[0] for v in sweep.values] == pytest.approx(spaced(2, 100, 4, "log"))
    if name in ("a.webp", "a.png"):  # lossless: the frames are the renders
        direct = run("sweep", "07", "--set", f"{SHININESS}=2:100:log", "--frames", "4",
                     "--size", "48x40", "--sheet", "4x1", "-o", str(tmp_path / "row.png"))
        assert direct.returncode == 0, direct.stderr
        row = frames_of(tmp_path / "row.png")[0]
        for k, frame in enumerate(frames_of(out)):
            x = GAP + k * (48 + GAP)
            assert np.array_equal(frame[..., :3], row[GAP:GAP + 40, x:x + 48, :3])


def test_label_draws_the_value_in_the_top_left_corner_only(tmp_path):
    plain, labelled = tmp_path / "plain.png", tmp_path / "label.png"
    common = ["sweep", "07", "--set", f"{SHININESS}=5:80", "--frames", "2", "--size", "96x96"]
    assert run(*common, "-o", str(plain)).returncode == 0
    r = run(*common, "--label", "--lang", "en", "-o", str(labelled))
    assert r.returncode == 0, r.stderr
    for a, b in zip(frames_of(plain), frames_of(labelled), strict=True):
        changed = np.argwhere(np.any(a != b, axis=2))
        assert len(changed) > 50  # the text is there
        assert changed[:, 0].max() < 96 // 3 and changed[:, 1].max() < 96  # in the top band
        assert np.array_equal(a[96 // 3:], b[96 // 3:])


@pytest.mark.parametrize("args, says", [
    (["--set", f"{SHININESS}=1:200"], "objects[0].material.shininess = 200: must be in [0, 128]"),
    (["--set", "objects[0].materal.shininess=1:20"], 'did you mean "material"'),
    (["--set", "fog.density=0:1"], "fog: the scene has no fog"),
    (["--set", f"{SHININESS}=0:9:log"], "log spacing needs FROM and TO > 0"),
    ([], "nothing to sweep"),
    (["--set", f"{SHININESS}=1:9", "--frames", "1"], "--frames 1: must be in [2, 1000]"),
    (["--set", f"{SHININESS}=1:9", "--frames", "7", "--sheet", "3x2"], "do not fit --sheet 3x2"),
    (["--set", f"{SHININESS}=1:9", "--frames", "100", "--size", "2048x2048"],
     "--frames 100 of 2048x2048 is 419 million pixels; at most 134 million"),
    (["--set", f"{SHININESS}=1:9", "--variant", "70"], "--variant 70: no such variant (0.."),
    (["--set", f"{SHININESS}=1:9", "--variant", "m = 7"], "no such variant"),
])
def test_bad_sweeps_are_refused_in_one_line_with_nothing_written(tmp_path, args, says):
    out = tmp_path / "out.png"  # an animated PNG, or a sheet with --sheet
    r = run("sweep", "07", "--frames", "3", *args, "-o", str(out))
    assert r.returncode == 2
    assert "Traceback" not in r.stderr
    assert r.stderr.startswith("argitasuna: ") and r.stderr.count("\n") == 1, r.stderr
    assert says in r.stderr
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("name, extra, says", [
    ("out.jpg", [], "the output must end in .gif, .webp or .png"),
    ("out.gif", ["--sheet", "2x2"], "a contact sheet (--sheet) is written as a .png"),
    ("folder", [], "the output must end in"),
])
def test_bad_outputs_are_refused_before_rendering(tmp_path, name, extra, says):
    r = run("sweep", "07", "--set", f"{SHININESS}=1:9", "--frames", "4", *extra,
            "-o", str(tmp_path / name))
    assert r.returncode == 2 and "Traceback" not in r.stderr
    assert r.stderr.count("\n") == 1 and says in r.stderr
    assert "sweep: frame" not in r.stderr  # nothing was rendered
    assert os.listdir(tmp_path) == []


def test_an_existing_output_is_kept_unless_forced(tmp_path):
    out = tmp_path / "keep.gif"
    out.write_bytes(b"precious")
    args = ["sweep", "07", "--set", f"{SHININESS}=1:9", "--frames", "2", "--size", "16x16"]
    r = run(*args, "-o", str(out))
    assert r.returncode == 2 and "exists" in r.stderr and r.stderr.count("\n") == 1
    assert out.read_bytes() == b"precious"
    assert run(*args, "-o", str(out), "--force").returncode == 0
    assert frames_of(out)[0].shape == (16, 16, 4)
    assert os.listdir(tmp_path) == ["keep.gif"]


def test_a_failed_write_leaves_nothing(tmp_path):
    # Pillow refuses a 70000-pixel-wide GIF (its sizes are 16-bit) in the middle of writing
    wide = np.zeros((1, 70000, 4), np.uint8)
    with pytest.raises(OverflowError):
        write_animation(tmp_path / "x.gif", [wide, wide + 1], 8, {})
    assert os.listdir(tmp_path) == []


def test_a_sweep_starts_from_a_screenshot_too(tmp_path):
    shot, out = tmp_path / "shot.png", tmp_path / "again.png"
    assert run("render", "07", "--size", "32x32", "-o", str(shot)).returncode == 0
    r = run("sweep", str(shot), "--set", f"{SHININESS}=5:80:log", "--frames", "3", "-o", str(out))
    assert r.returncode == 0, r.stderr
    with Image.open(out) as im:
        assert (im.n_frames, im.size) == (3, (512, 512))  # a screenshot has no lesson size
        _, sweep = sweep_from_toml(im.text["argitasuna-sweep"])
    lesson = load_lesson(L07)
    assert list(sweep.scenes) == [shininess_scene(lesson.scene, m) for m in (5.0, 20.0, 80.0)]


def test_a_variant_is_the_start_scene(tmp_path):
    out = tmp_path / "fog.png"
    r = run("sweep", "17", "--variant", "GL_EXP: density 0.12", "--set", "fog.density=0.02:0.2",
            "--frames", "2", "--size", "32x32", "-o", str(out))
    assert r.returncode == 0, r.stderr
    lesson = load_lesson(ROOT / "lessons" / "17-lanbroa.toml")
    with Image.open(out) as im:
        about, sweep = sweep_from_toml(im.text["argitasuna-sweep"])
    assert about["variant"] == lesson.variants[1].label and sweep.base == lesson.variants[1].scene
    assert [s.fog.density for s in sweep.scenes] == [0.02, 0.2]
    assert all(s.fog.mode == "exp" for s in sweep.scenes)


# --- memory: the sheet written band by band, the mesh cache bounded by bytes (issue 21) ----------


def whole_sheet(images, cols, rows, captions):
    """The sheet drawn whole, as the writer drew it before it went band by band: the
    reference the banded writer must equal."""
    h, w = images[0].shape[:2]
    width, height, cap_h, px = sheet_layout((w, h), cols, rows, captions)
    sheet = Image.new("RGB", (width, height), (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    font = _font(px, "".join(captions))
    for k, im in enumerate(images):
        r, c = divmod(k, cols)
        x, y = GAP + c * (w + GAP), GAP + r * (h + cap_h + GAP)
        sheet.paste(Image.fromarray(np.ascontiguousarray(im[..., :3]), "RGB"), (x, y))
        draw.multiline_text((x + w // 2, y + h + px // 4), captions[k], font=font,
                            fill=(0, 0, 0), anchor="ma", align="center")
    return np.asarray(sheet)


def test_the_sheet_written_band_by_band_is_the_sheet_drawn_whole(tmp_path):
    rng = np.random.default_rng(7)
    images = [rng.integers(0, 256, (60, 80, 4), dtype=np.uint8) for _ in range(7)]
    captions = [f"distira m = {k}\nlanbroaren dentsitatea λ = 0.{k}" for k in range(7)]
    size = write_sheet(tmp_path / "s.png", iter(images), 3, 3, (80, 60), captions,
                       {"argitasuna-x": "y"})
    with Image.open(tmp_path / "s.png") as im:
        got, text = np.asarray(im.convert("RGB")), dict(im.text)
    assert got.shape == (size[1], size[0], 3) and text == {"argitasuna-x": "y"}
    assert np.array_equal(got, whole_sheet(images, 3, 3, captions))


SHEET_PEAK = """
import sys, numpy as np
from app.sweep_write import write_sheet
def hwm():
    return next(int(l.split()[1]) for l in open("/proc/self/status") if l.startswith("VmHWM:"))
def frames():
    for k in range(32):
        yield np.full((1024, 1024, 4), 8 * k, np.uint8)  # each made as rendered, then dropped
captions = [f"distira m = {k}" for k in range(32)]
before = hwm()
write_sheet(sys.argv[1], frames(), 8, 4, (1024, 1024), captions, {})
print((hwm() - before) // 1024)
"""


def test_a_sheet_holds_one_row_of_cells_never_the_whole_sheet(tmp_path):
    # 8x4 cells of 1024x1024: the whole sheet is 8228x4xxx RGB, 101 MB (its RGBA copy 135 MB),
    # the frames 134 MB; one row of cells with its captions is 27 MB
    out = tmp_path / "sheet.png"
    r = subprocess.run([sys.executable, "-c", SHEET_PEAK, str(out)], cwd=ROOT,
                       capture_output=True, text=True, timeout=300)
    assert r.returncode == 0, r.stderr
    grown_mb = int(r.stdout)
    assert grown_mb < 70, f"the sheet's writer grew the peak by {grown_mb} MB"
    with Image.open(out) as im:
        assert im.size == sheet_layout((1024, 1024), 8, 4, ["x"])[:2]


def test_the_mesh_cache_is_bounded_by_bytes_as_a_mesh_sweep_fills_it(monkeypatch):
    monkeypatch.setattr(meshes, "CACHE_BYTES", 4 << 20)
    monkeypatch.setattr(meshes, "_CACHE", type(meshes._CACHE)())
    sizes = []
    for segments in range(400, 440):  # a sweep of segments: every frame a new sphere
        m = meshes.build_mesh("sphere", (("segments", segments), ("rings", 40)))
        sizes.append(meshes.mesh_nbytes(m))
        assert meshes.cached_nbytes() <= 4 << 20
    assert sum(sizes) > 10 * (4 << 20)  # without the bound: ten times as much
    again = meshes.build_mesh("sphere", (("segments", 439), ("rings", 40)))
    assert again is m  # the newest stays cached
    huge = meshes.build_mesh("sphere", (("segments", 4000), ("rings", 40)))
    assert meshes.mesh_nbytes(huge) > 4 << 20 and list(meshes._CACHE.values()) == [huge]
