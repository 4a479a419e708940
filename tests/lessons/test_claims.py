"""What the lessons' texts say about their pictures, measured on the pictures (issue 20).

Each test renders the scene a sentence speaks of with the cpu reference at the lesson's size
(the reference PNG's pixels), and reads the numbers the sentence gives; where a sentence says
"OpenGL", the picture must be one Mesa's fixed function draws (app/fixed, within 3/255).
The pixel record (`CpuRenderer.inspect`, what `argitasuna inspect --pixel x,y --json`
prints) gives d, c_spot and the per-light terms where a sentence names them.
"""

from __future__ import annotations

import json
import math
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from app.analysis.compare_cmd import fixed_applies
from app.analysis.reference import GAP
from app.cli import LESSONS_DIR, lesson_paths
from app.core import spaces
from app.core.frame import read_png
from app.core.lesson import load_lesson
from app.core.mesh import build_mesh
from app.core.model import Blend

ROOT = Path(__file__).resolve().parents[2]
FIXED_MAX = 3  # 1/255, piglit's tolerance (SEMANTICS.md)
VISIBLE = 20  # 1/255: a difference one sees

_LESSONS: dict[str, object] = {}
_FRAMES: dict = {}


def lesson(stem: str):
    if stem not in _LESSONS:
        _LESSONS[stem] = load_lesson(next(LESSONS_DIR.glob(f"{stem}-*.toml")))
    return _LESSONS[stem]


def cpu():
    from app.renderers import make_renderer  # noqa: PLC0415

    if "cpu" not in _FRAMES:
        _FRAMES["cpu"] = make_renderer("cpu")
    return _FRAMES["cpu"]


def frame(scene, size):
    key = (scene, tuple(size))
    if key not in _FRAMES:
        _FRAMES[key] = cpu().render(scene, tuple(size))
    return _FRAMES[key]


def rgb(scene, size) -> np.ndarray:
    return frame(scene, size).rgba8[..., :3].astype(int)


def ids(scene, size) -> np.ndarray:
    return frame(scene, size).info["object_ids"]


def variant(stem: str, k: int):
    return lesson(stem).variants[k].scene


def share_over(a, b, level=VISIBLE) -> float:
    return float((np.abs(a - b).max(axis=2) > level).mean())


def pixel_of(scene, size, p_world) -> tuple[int, int]:
    """(x, y), row 0 at the top: the pixel whose centre is nearest to the projection of a
    world point."""
    w, h = size
    m = (spaces.window_from_ndc(w, h) @ spaces.clip_from_view(scene.camera, w / h)
         @ spaces.view_from_world(scene.camera))
    c = m @ np.array([*p_world, 1.0])
    return int(c[0] / c[3]), int(c[1] / c[3])


def world_point(scene, size, x, y) -> np.ndarray:
    """The surface point the top fragment at (x, y) interpolates, in world coordinates."""
    fr = cpu().inspect(scene, size, x, y).top
    eye_from_world = spaces.view_from_world(scene.camera)
    return (np.linalg.inv(eye_from_world) @ np.array([*fr.p_eye, 1.0]))[:3]


@pytest.fixture(scope="module")
def fixed():
    from app.renderers import make_renderer  # noqa: PLC0415

    try:
        r = make_renderer("fixed")
        r.render(lesson("03").scene, (8, 8))
    except Exception as exc:  # noqa: BLE001  (no EGL, no Mesa here: say so)
        pytest.skip(f"the fixed renderer is unavailable: {exc}")
    return r


def reference_panel(le, k: int) -> np.ndarray:
    stored, _ = read_png(le.path.with_suffix(".png"))
    w, _h = le.size
    return stored[:, k * (w + GAP):k * (w + GAP) + w, :3].astype(int)


# --- "OpenGL" beside a picture: the picture is what Mesa's fixed function draws -------------

ALL = [load_lesson(p) for p in lesson_paths()]


def says_opengl(label: str) -> bool:
    """A picture's label that presents it as OpenGL's (the lecture's form is not)."""
    return ("OpenGL" in label or "GL_SMOOTH" in label or "GL_FLAT" in label) and \
        "Apunteak" not in label


OPENGL_PANELS = [(le.slug, k) for le in ALL for k, v in enumerate(le.variants)
                 if says_opengl(v.label)]


def test_the_labels_that_say_opengl_say_it_in_both_languages():
    for le in ALL:
        for v in le.variants:
            en = "OpenGL" in v.label_en or "GL_SMOOTH" in v.label_en or "GL_FLAT" in v.label_en
            assert says_opengl(v.label) == (en and "lecture" not in v.label_en), v.label


@pytest.mark.parametrize(("slug", "k"), OPENGL_PANELS, ids=[f"{s}[{k}]" for s, k in OPENGL_PANELS])
def test_a_picture_labelled_opengl_is_what_the_fixed_function_draws(slug, k, fixed):
    le = next(x for x in ALL if x.slug == slug)
    scene = le.variants[k].scene
    applies, why = fixed_applies(scene)
    assert applies, f"{slug} [{le.variants[k].label}] says OpenGL, but {why}"
    drawn = fixed.render(scene, le.size).rgba8[..., :3].astype(int)
    diff = np.abs(drawn - reference_panel(le, k)).max()
    assert diff <= FIXED_MAX, f"{slug} [{le.variants[k].label}]: Mesa differs by {diff}/255"


# 09, 11 and 12 (issue 20): which pictures are OpenGL's and which are per-pixel Phong
GL_AND_PHONG = {
    "09": {"opengl": [0, 1, 2, 3], "phong": [4], "one_quad": 2, "divided": 3, "per_pixel": 4},
    "11": {"opengl": [3, 4], "phong": [0, 1, 2], "one_quad": 3, "divided": 4, "per_pixel": 1},
    "12": {"opengl": [4, 5, 6], "phong": [0, 1, 2, 3], "one_quad": 4, "divided": 5,
           "per_pixel": 3},
}


@pytest.mark.parametrize("stem", sorted(GL_AND_PHONG))
def test_the_spot_lessons_say_which_picture_is_opengls_and_which_is_per_pixel(stem):
    le, want = lesson(stem), GL_AND_PHONG[stem]
    for k in want["opengl"]:
        v = le.variants[k]
        assert says_opengl(v.label) and v.scene.shading.model == "gouraud", v.label
    for k in want["phong"]:
        v = le.variants[k]
        assert "Phong" in v.label and "OpenGL" not in v.label, v.label
        assert v.scene.shading.model == "phong" and "Phong" in v.label_en
    for text in (le.text, le.text_en):
        assert "GL_SMOOTH" in text and "Phong" in text
    assert "glcode" in le.panels
    # the lesson's own scene is per-pixel: the text sends the student to the fixed view
    assert le.scene.shading.model == "phong"
    assert "Funtzio finkoa (Mesa)" in le.text or stem == "12"


def floor_lit(scene, size, level=60) -> int:
    """Floor pixels (object 0) brighter than `level`: the disc."""
    return int(((rgb(scene, size).max(axis=2) > level) & (ids(scene, size) == 0)).sum())


@pytest.mark.parametrize("stem", sorted(GL_AND_PHONG))
def test_one_quad_no_disc_a_divided_floor_a_jagged_disc_phong_a_clean_one(stem):
    le, want = lesson(stem), GL_AND_PHONG[stem]
    one, divided, phong = (le.variants[want[k]].scene for k in ("one_quad", "divided",
                                                                 "per_pixel"))
    assert dict(one.objects[0].mesh_params).get("divisions", 1) == 1
    assert dict(divided.objects[0].mesh_params)["divisions"] >= 24
    size = le.size
    # the spot's disc on the floor (12: the full equation, a_glob lights the floor too)
    level = 90 if stem == "12" else 60
    assert floor_lit(one, size, level) == 0, "a four-vertex floor outside the cone shows a disc"
    n_div, n_phong = floor_lit(divided, size, level), floor_lit(phong, size, level)
    assert n_phong > 2000 and abs(n_div - n_phong) < 0.15 * n_phong, (n_div, n_phong)
    # jagged: the divided floor's disc edge is off the per-pixel one, visibly
    floor = (ids(divided, size) == 0) & (ids(phong, size) == 0)
    edge = (np.abs(rgb(divided, size) - rgb(phong, size)).max(axis=2) > VISIBLE) & floor
    assert edge.sum() > 100


def test_09_the_point_light_floor_is_brightest_under_the_light_and_mesa_misses_it(fixed):
    le = lesson("09")
    size = le.size
    point = variant("09", 1)
    img, floor = rgb(point, size), ids(point, size) == 0
    light = point.lights[0].position
    x, y = pixel_of(point, size, (light[0], 0.0, light[2]))
    assert floor[y, x]
    assert img[y, x].sum() > img[floor].sum(axis=1).mean() + 60
    # the lesson's own scene (Phong on a four-vertex floor): cpu/gpu see the bright floor,
    # Mesa's Gouraud does not (the text says so)
    own = le.scene
    floor_own = ids(own, size) == 0
    assert rgb(own, size)[floor_own].max() > 150
    assert fixed.render(own, size).rgba8[..., :3][floor_own].max() < 80


def test_11_gouraud_turns_the_cones_edge_into_a_staircase():
    """The text: the edge is not lost, 2.4 % of the pixels > 20/255 from the Phong picture,
    at most 59/255."""
    le = lesson("11")
    phong, divided = variant("11", 1), variant("11", 4)
    assert phong.lights == divided.lights and phong.lights[0].spot_exponent == 10
    d = np.abs(rgb(phong, le.size) - rgb(divided, le.size)).max(axis=2)
    assert 0.020 <= (d > VISIBLE).mean() <= 0.028 and 50 <= d.max() <= 65
    assert "%2.4" in le.text and "59/255" in le.text and "2.4 %" in le.text_en


def test_12_the_one_quad_floor_differs_from_phong_as_the_text_says():
    le = lesson("12")
    share = share_over(rgb(variant("12", 4), le.size), rgb(variant("12", 3), le.size))
    assert 0.35 <= share <= 0.39 and "%37" in le.text and "37 %" in le.text_en


# --- 12: E5 in numbers ----------------------------------------------------------------------


def _floor_samples(scene, size, step=4):
    """(angle from the cone's axis in degrees, d, x, y) at the floor's sampled pixels inside
    the cone, d and -l·s_dir interpolated as Gouraud interpolates them (or at the pixel)."""
    out = []
    for y in range(0, size[1], step):
        for x in range(0, size[0], step):
            fr = cpu().inspect(scene, size, x, y).top
            if fr is None or fr.object != 0:
                continue
            if fr.lighting is not None:  # Phong: at the pixel
                li = fr.lighting.lights[0]
                if li.c_spot <= 0:
                    continue
                d, cos = li.d, li.spot_cos
            else:  # Gouraud: the corners, weighted
                corners = [v.lights[0] for v in fr.vertex_lighting]
                if min(c.c_spot for c in corners) <= 0:
                    continue
                d = float(fr.weights @ np.array([c.d for c in corners]))
                cos = float(fr.weights @ np.array([c.spot_cos for c in corners]))
            out.append((math.degrees(math.acos(min(1.0, cos))), d, x, y))
    return out


def test_12_lecture_ambient_is_four_times_the_contribution_but_twice_the_pixel():
    """'apunteen forman ... ekarpena lau aldiz inguru handiagoa da; pixelak, ordea, bi aldiz
    inguru argiagoak dira' in the middle of the cone, where d = 0.22-0.25."""
    le = lesson("12")
    size = le.size
    base, gl, lecture = variant("12", 0), variant("12", 6), variant("12", 7)
    assert lecture.lecture_form == {"E5"} and gl.lights == lecture.lights
    b, g, lec = rgb(base, size), rgb(gl, size), rgb(lecture, size)
    centre = [(d, x, y) for ang, d, x, y in _floor_samples(gl, size) if ang < 10]
    assert len(centre) > 30
    ds = [d for d, _, _ in centre]
    assert 0.21 <= min(ds) and max(ds) <= 0.26
    pixel = [lec[y, x].sum() / g[y, x].sum() for _, x, y in centre]
    contribution = [(lec[y, x] - b[y, x]).sum() / (g[y, x] - b[y, x]).sum() for _, x, y in centre]
    assert 1.95 <= min(pixel) and max(pixel) <= 2.15, (min(pixel), max(pixel))
    assert 3.9 <= min(contribution) and max(contribution) <= 4.7
    assert "lau aldiz inguru handiagoa" in le.text and "bi aldiz inguru argiagoak" in le.text
    assert "0.22" in le.text and "0.25" in le.text


def test_12_weak_attenuation_hides_e5_in_picture_2():
    le = lesson("12")
    size = le.size
    step2 = variant("12", 1)
    ds = [d for _, d, _, _ in _floor_samples(step2, size, step=6)]
    assert 0.6 <= min(ds) < 0.65 and 0.85 < max(ds) <= 0.9
    teapot = []
    for y in range(0, size[1], 4):
        for x in range(0, size[0], 4):
            fr = cpu().inspect(step2, size, x, y).top
            if fr is not None and fr.object == 1 and fr.lighting.lights[0].c_spot > 0:
                teapot.append(fr.lighting.lights[0].d)
    assert 0.84 <= min(teapot) and max(teapot) <= 1.03
    lecture = replace(step2, lecture_form=frozenset({"E5"}))
    assert np.abs(rgb(step2, size) - rgb(lecture, size)).max() <= 11
    assert "0.85–1.02" in le.text and "gehienez 11/255" in le.text


# --- 06 and 07: the camera moved, the diffuse stays and the highlight moves -----------------


def _ring_centre(scene) -> np.ndarray:
    return np.array(scene.objects[1].translate)


def test_06_the_ring_keeps_its_colour_when_the_camera_moves():
    le = lesson("06")
    size = le.size
    front, moved = variant("06", 1), variant("06", 2)
    assert front.objects == moved.objects and front.lights == moved.lights
    eye_f, eye_m = np.array(front.camera.eye), np.array(moved.camera.eye)
    angle = math.degrees(math.acos(eye_f @ eye_m / np.linalg.norm(eye_f) / np.linalg.norm(eye_m)))
    assert abs(angle - 60) < 0.5 and eye_m[0] < 0  # 60° to the left, towards the light
    p = _ring_centre(front)
    n_dot_l = p @ np.array(front.lights[0].direction) / np.linalg.norm(front.lights[0].direction)
    assert abs(n_dot_l - 0.5) < 0.01  # the text: where n·l = 0.5
    colours = []
    for scene in (front, moved):
        x, y = pixel_of(scene, size, p)
        assert ids(scene, size)[y, x] == 0  # the sphere, seen through the ring
        colours.append(rgb(scene, size)[y, x])
    assert np.abs(colours[0] - colours[1]).max() <= 2, colours
    # and yet the picture changed: the lit side faces the camera now
    assert share_over(rgb(front, size), rgb(moved, size)) > 0.3


def _highlight(scene, size) -> tuple[int, int]:
    """The sphere's pixel with the most green: the white highlight on a red sphere."""
    g = np.where(ids(scene, size) == 0, rgb(scene, size)[..., 1], -1)
    y, x = np.unravel_index(np.argmax(g), g.shape)
    return int(x), int(y)


def test_07_the_highlight_leaves_the_ring_when_the_camera_moves():
    le = lesson("07")
    size = le.size
    front, moved = variant("07", 3), variant("07", 4)
    assert front.objects == moved.objects and front.lights == moved.lights
    assert moved.camera.eye == variant("06", 2).camera.eye  # the same move as in 06
    ring = _ring_centre(front)
    peaks = [world_point(s, size, *_highlight(s, size)) for s in (front, moved)]
    n = [p / np.linalg.norm(p) for p in peaks]
    deg = [math.degrees(math.acos(min(1.0, a @ b))) for a, b in
           ((n[0], ring), (n[1], ring), (n[0], n[1]))]
    assert deg[0] < 4, "the ring is where the highlight is, the camera in front"
    assert deg[1] > 25 and 28 <= deg[2] <= 34, deg  # 31°: about half the camera's 60°
    # towards the light
    l_dir = np.array(front.lights[0].direction) / np.linalg.norm(front.lights[0].direction)
    assert n[1] @ l_dir > n[0] @ l_dir
    # the ring's inside: the highlight in the first picture, gone in the second
    g = [rgb(s, size)[pixel_of(s, size, ring)[::-1]][1] for s in (front, moved)]
    assert g[0] > 150 and g[1] < 60, g
    assert "31°" in le.text and "31°" in le.text_en


# --- 13, 14, 15, 16 ---------------------------------------------------------------------------


def test_13_the_local_viewer_gives_one_highlight_the_red_lights():
    le = lesson("13")
    size = le.size
    local = variant("13", 1)
    spec = np.zeros(3)  # the largest specular term of each light over the left card
    for y in range(0, size[1], 4):
        for x in range(0, size[0], 4):
            fr = cpu().inspect(local, size, x, y).top
            if fr is None or fr.object != 0:
                continue
            for v in fr.vertex_lighting:
                spec = np.maximum(spec, [li.i_spec.max() for li in v.lights])
    assert spec[0] > 0.3 and spec[1] < 0.02 and spec[2] == 0, spec
    assert "distira-puntu bat" in le.text and "argi gorriarena" in le.text


def test_14_gl_diffuse_leaves_the_dark_side_grey_the_default_mode_colours_it():
    le = lesson("14")
    size = le.size
    diffuse, both = variant("14", 0), variant("14", 1)
    out = []
    for scene in (diffuse, both):
        img, teapot = rgb(scene, size), ids(scene, size) == 0
        px = img[teapot]
        dark = px[px.sum(axis=1) <= np.percentile(px.sum(axis=1), 15)]
        out.append(dark.mean(axis=0))
    grey, blue = out
    assert grey.max() - grey.min() < 4, grey  # 0.4 x 0.2 grey
    assert blue[2] - blue[0] > 25, blue  # 0.4 x (0.2, 0.5, 0.8)


def test_14_glenable_before_glcolormaterial_gives_the_second_teapot_on_mesa(fixed):
    """The call-order pitfall the text names, run by Mesa in a fresh context (GL's defaults:
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE) in force at glEnable)."""
    script = r'''
import json, numpy as np
from app.cli import resolve_lesson
from app.core.lesson import load_lesson
from app.fixed.glcode import build_calls
from app.fixed.renderer import _Local
le = load_lesson(resolve_lesson("14"))
size = tuple(le.size)
local = _Local()
GL = local.GL
def draw(calls):
    with local.ctx.current():
        local.ctx.framebuffer(size)
        local._draw_frame(calls)
        GL.glPixelStorei(GL.GL_PACK_ALIGNMENT, 1)
        rgba = GL.glReadPixels(0, 0, size[0], size[1], GL.GL_RGBA, GL.GL_UNSIGNED_BYTE)
    return np.frombuffer(rgba, dtype=np.uint8).reshape(size[1], size[0], 4)[::-1, :, :3]
calls = build_calls(le.variants[0].scene, size).calls
k = next(i for i, c in enumerate(calls) if c.name == "glColorMaterial")
order = [calls[i].name for i in (k, k + 1, k + 2)]
wrong = calls[:k] + [calls[k + 2], calls[k + 1], calls[k]] + calls[k + 3:]
np.save(__import__("sys").argv[1], np.stack([draw(wrong), draw(calls)]))
print(json.dumps(order))
'''
    out = ROOT / "tests" / "lessons" / ".color_material_order.npy"
    try:
        done = subprocess.run([sys.executable, "-c", script, str(out)], cwd=ROOT, text=True,
                              capture_output=True, timeout=120)
        assert done.returncode == 0, done.stderr[-2000:]
        assert json.loads(done.stdout.strip().splitlines()[-1]) == [
            "glColorMaterial", "glColor4f", "glEnable"]  # the lecture's order
        wrong, right = np.load(out).astype(int)
    finally:
        out.unlink(missing_ok=True)
    le = lesson("14")
    first, second = (rgb(variant("14", k), le.size) for k in (0, 1))
    assert np.abs(right - first).max() <= FIXED_MAX
    assert np.abs(wrong - second).max() <= FIXED_MAX, "enabled first: GL_AMBIENT_AND_DIFFUSE"
    assert np.abs(wrong - first).max() > 40


def test_15_additive_blending_clamps_on_the_brightest_part_only():
    """'esferaren zati argienean ... %35 G osagaian, %31 R osagaian eta %0.3 bakarrik B'."""
    le = lesson("15")
    size = le.size
    additive = variant("15", 2)
    assert additive.objects[1].blend == Blend("SRC_ALPHA", "ONE")
    sphere = replace(additive, objects=additive.objects[:1])
    square = replace(additive, objects=additive.objects[1:])
    overlap = (ids(sphere, size) == 0) & (ids(square, size) == 0)
    shown = rgb(additive, size)[overlap]
    clamped = (shown == 255).mean(axis=0)
    assert 0.29 <= clamped[0] <= 0.33 and 0.33 <= clamped[1] <= 0.37 and clamped[2] < 0.01, clamped
    assert "%35 G" in le.text and "%31 R" in le.text and "%0.3" in le.text
    assert "brightest part" in le.text_en


def test_16_only_a_commutative_blend_forgets_the_order():
    """The depth mask off alone does not make the result order-independent; (SRC_ALPHA, ONE)
    does."""
    le = lesson("16")
    size = le.size
    back_to_front, front_to_back = variant("16", 0), variant("16", 1)
    assert share_over(rgb(back_to_front, size), rgb(front_to_back, size)) > 0.01

    def summed(scene):
        objects = [replace(o, blend=Blend("SRC_ALPHA", "ONE")) if o.blend else o
                   for o in scene.objects]
        return replace(scene, objects=tuple(objects))

    a, b = rgb(summed(back_to_front), size), rgb(summed(front_to_back), size)
    assert np.abs(a - b).max() <= 1
    assert "6. objektu gardenak marraztu\n" in le.text  # the lecture's step, as it says it
    assert "(GL_SRC_ALPHA, GL_ONE)" in le.text and "(GL_SRC_ALPHA, GL_ONE)" in le.text_en


# --- 17: the numbers, the framing and fog for culling ----------------------------------------


def test_17_the_eye_distances_and_fog_factors_in_the_text():
    le = lesson("17")
    scene = le.scene
    view = spaces.view_from_world(scene.camera)
    z = [-(view @ np.array([*o.translate, 1.0]))[2] for o in scene.objects[1:]]
    stated = [1.6, 4.7, 7.8, 11.0, 14.1, 17.3, 20.3]
    assert [round(x, 1) for x in z] == stated, z
    assert "1.6$, 4.7, 7.8, 11.0, 14.1, 17.3 eta 20.3" in le.text
    assert "1.6, 4.7, 7.8,\n11.0, 14.1, 17.3, 20.3" in le.text_en
    assert round((24 - z[-1]) / 22, 2) == 0.17 and round(math.exp(-0.12 * z[1]), 2) == 0.57
    assert round(math.exp(-(0.09 * z[1]) ** 2), 2) == 0.83
    assert round(math.exp(-(0.09 * z[4]) ** 2), 2) == 0.20
    assert round(math.exp(-0.12 * z[0]), 2) == 0.82 and round(math.exp(-0.12 * z[-1]), 2) == 0.09
    # object 7 in the middle, the others alternating
    xs = [o.translate[0] for o in scene.objects[1:]]
    assert all((a < 0) != (b < 0) for a, b in zip(xs[:-2], xs[1:-1], strict=True))
    assert abs(xs[-1]) < 0.6
    assert "hurbileko kubo horiak ($z \\approx 4.7$)" in le.text
    assert "kubo hori handi" not in le.text and "big" not in le.text_en


def test_17_the_near_ball_is_framed_whole_in_every_picture():
    le = lesson("17")
    for v in le.variants:
        ball = ids(v.scene, le.size) == 1
        assert ball.any() and not (ball[-1].any() or ball[:, 0].any() or ball[:, -1].any()), \
            v.label


def test_17_the_far_plane_cuts_and_fog_ending_there_hides_the_cut(fixed):
    le = lesson("17")
    size = le.size
    far_fog, cut, hidden = variant("17", 0), variant("17", 4), variant("17", 5)
    assert cut.fog is None and cut.camera.far == hidden.camera.far == hidden.fog.end
    seen_far, seen_cut = set(np.unique(ids(far_fog, size))), set(np.unique(ids(cut, size)))
    assert {6, 7} <= seen_far and not ({6, 7} & seen_cut)  # the two farthest are gone
    assert (ids(cut, size) == 5).sum() < (ids(far_fog, size) == 5).sum()  # the ball is cut
    # the floor's far edge: its top row, where the sky is right above it
    def jumps(scene):
        i = ids(scene, size)
        top = int(np.argmax((i == 0).any(axis=1)))
        cols = (i[top] == 0) & (i[top - 1] == -1)
        img = rgb(scene, size)
        return np.abs(img[top, cols] - img[top - 1, cols]).max(axis=1)

    assert ids(cut, size)[-1].tolist().count(0) > 0
    hard, soft = jumps(cut), jumps(hidden)
    assert len(hard) > 100 and hard.min() > 40, "without fog the floor ends in a line"
    assert len(soft) > 100 and soft.max() <= 3, "fog ending at the far plane hides the cut"
    for scene in (cut, hidden):
        drawn = fixed.render(scene, size).rgba8[..., :3].astype(int)
        assert np.abs(drawn - rgb(scene, size)).max() <= FIXED_MAX


# --- 04b: the averaged cube --------------------------------------------------------------------


def test_04b_the_obj_cube_has_one_averaged_normal_per_corner():
    le = lesson("04b")
    face_cube, round_cube = variant("04b", 2), variant("04b", 3)
    obj = round_cube.objects[0]
    assert obj.mesh.endswith("04b-kuboa-batez-besteko-normalak.obj")
    assert Path(obj.mesh).parent == LESSONS_DIR.resolve() or \
        Path(obj.mesh).resolve().parent == LESSONS_DIR.resolve()
    m = build_mesh(obj.mesh, obj.mesh_params)
    assert len(m.positions) == 8 and len(m.triangles) == 12
    corner = m.positions / np.linalg.norm(m.positions, axis=1, keepdims=True)
    assert np.allclose(m.normals, corner, atol=1e-6)  # (±1, ±1, ±1)/√3: three faces' mean
    assert np.allclose(np.abs(m.positions), 0.65)  # the 1.3 cube of the third picture
    size = le.size
    assert share_over(rgb(face_cube, size), rgb(round_cube, size)) > 0.05
    # the same OBJ with face normals (the viewer's switch) is the 24-vertex cube
    faceted = replace(round_cube, objects=(replace(obj, mesh_params=(("smooth", False),)),))
    assert np.abs(rgb(faceted, size) - rgb(face_cube, size)).max() <= 1
