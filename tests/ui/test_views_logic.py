"""The viewer's logic without a window: the orbit camera, the heat map and its scale, the
layout at 1280x720 and 1920x1080, the render worker, the strings, the no-display message."""

from __future__ import annotations

import string
import threading
import time

import numpy as np
import pytest

from app.core.model import Camera, Scene, Shading
from app.ui import app as app_module
from app.ui.i18n import ui_en, ui_eu
from app.ui.state import LessonDeck, tr
from app.ui.views import (
    RenderWorker,
    diff_heatmap,
    fixed_notes,
    layout,
    nice_scale,
    orbit,
    zoom,
)


def test_orbit_keeps_the_distance_and_the_target_and_stops_short_of_the_poles():
    cam = Camera(eye=(0.0, 1.0, 4.0), target=(0.0, 0.5, 0.0))
    r = np.linalg.norm(np.subtract(cam.eye, cam.target))
    moved = orbit(cam, 90.0, 0.0)
    assert np.linalg.norm(np.subtract(moved.eye, moved.target)) == pytest.approx(r)
    assert moved.eye[1] == pytest.approx(cam.eye[1])  # yaw turns about the up axis
    assert moved.eye[0] == pytest.approx(4.0, abs=1e-9) or moved.eye[0] == pytest.approx(-4.0)
    top = orbit(cam, 0.0, 500.0)  # far past the pole: held 2 degrees short of it
    d = np.subtract(top.eye, top.target) / r
    assert np.degrees(np.arccos(d[1])) == pytest.approx(2.0, abs=1e-6)
    assert all(np.isfinite(top.eye))


def test_zoom_moves_along_the_line_of_sight_within_near_and_far():
    cam = Camera(eye=(0.0, 0.0, 4.0), near=0.5, far=50.0)
    assert zoom(cam, 1).eye[2] == pytest.approx(3.6)
    assert zoom(cam, 100).eye[2] == pytest.approx(0.75)  # 1.5 near
    assert zoom(cam, -100).eye[2] == pytest.approx(45.0)  # 0.9 far


def test_heat_map_is_grey_where_equal_and_scaled_where_not():
    a = np.full((4, 4, 4), 100, np.uint8)
    b = a.copy()
    same = diff_heatmap(a, b)
    assert same.max == 0 and same.share_over_2 == 0.0 and same.scale == 4
    assert (same.rgba8[..., 0] == same.rgba8[..., 1]).all()  # grey
    b[0, 0, 1] = 110  # 10/255 in one channel of one pixel
    d = diff_heatmap(a, b)
    assert d.max == 10 and d.scale == 16 and d.share_over_2 == pytest.approx(100 / 16)
    assert tuple(d.rgba8[0, 0, :3]) != tuple(d.rgba8[1, 1, :3])
    assert len(set(d.rgba8[0, 0, :3])) > 1  # a colour: over the tolerance
    assert [nice_scale(m) for m in (0, 3, 5, 100, 255)] == [4, 4, 8, 128, 255]


@pytest.mark.parametrize("size", [(1280, 720), (1920, 1080)])
@pytest.mark.parametrize("presentation", [False, True])
@pytest.mark.parametrize("n_views", [3, 4])
def test_the_layout_fits_the_window(size, presentation, n_views):
    """Normal mode; presentation with its edit panels unfolded keeps the same left column
    and views (its info panels went to a side column: see the next test)."""
    w, h = size
    font = 24.0 if presentation else 17.0
    lay = layout(w, h, 22.0, n_views, 4 / 3, presentation, font, font + 4, folded=False)
    lx, ly, lw, lh = lay.left
    vx, vy, vw, vh = lay.views
    bx, by, bw, bh = lay.bottom
    assert lx == 0 and lw >= 300 and vx == lw and vx + vw <= w
    assert vy + vh == by and by + bh <= h + 1e-6
    iw, ih = lay.image
    per_row = lay.per_row or n_views  # presentation may show two rows of views
    assert not presentation and per_row == n_views or presentation
    assert per_row * iw + 8 * (per_row + 1) <= vw  # side by side, with the padding
    assert max(lay.render) <= 640
    if not presentation:
        assert ih >= 150 and bh >= 0.35 * h  # views big enough, room for lesson and formula
    elif lay.side is not None:  # the lesson and the formula in a column of their own
        sx, sy, sw, sh = lay.side
        assert ih >= 150 and sx == vx + vw and sx + sw <= w + 1e-6
        assert sh >= 0.9 * h and sw >= 240
    else:  # or in a strip under the views
        assert ih >= 150 and bh >= 0.2 * h


def test_a_small_lesson_renders_at_its_own_size():
    lay = layout(1280, 720, 22.0, 3, 1.0, max_render=(32, 32))
    assert lay.render == (32, 32) and lay.image[0] > 150


class _SlowRenderer:
    def __init__(self):
        self.rendered = []

    def render(self, scene, size):
        time.sleep(0.05)
        self.rendered.append(scene)
        return None


def test_the_worker_renders_only_the_newest_request_and_never_blocks():
    worker = RenderWorker(_SlowRenderer, "test-worker")
    try:
        scenes = [Scene(camera=Camera(fov_y=30.0 + k)) for k in range(6)]
        t0 = time.perf_counter()
        for s in scenes:
            worker.request(s, (8, 8))
        assert time.perf_counter() - t0 < 0.02  # requests return at once
        end = time.perf_counter() + 5
        while not worker.idle and time.perf_counter() < end:
            time.sleep(0.01)
        rendered = worker.renderer.rendered
        assert rendered[-1] is scenes[-1] and len(rendered) <= 3
        result = worker.poll()
        assert result.scene is scenes[-1] and worker.poll() is None
        assert worker.submit(lambda r: threading.current_thread().name).result(5) == \
            "test-worker"
    finally:
        worker.close()


def test_a_finished_render_wakes_the_frame_loop_at_once():
    """The loop waits for its next tick on `ready`: a worker sets it when a render is done,
    so the result is drawn in the next frame, not up to 1/60 s later."""
    ready = threading.Event()
    worker = RenderWorker(_SlowRenderer, "test-worker", ready)
    try:
        assert not ready.wait(0.02)  # nothing asked: nothing to wake for
        t0 = time.perf_counter()
        worker.request(Scene(), (8, 8))
        assert ready.wait(5)
        assert time.perf_counter() - t0 < 1.0
        assert worker.poll() is not None
    finally:
        worker.close()


def test_fixed_function_steps_aside_for_phong_and_the_lecture_only_forms():
    assert fixed_notes(Scene()) == []
    assert "fixed_phong" in fixed_notes(Scene(shading=Shading(model="phong")))
    notes = fixed_notes(Scene(lecture_form=frozenset({"E7"})))
    assert any(n.startswith("fixed_lecture:") and "E7" in n for n in notes)


def test_basque_and_english_have_the_same_keys_and_fields():
    assert ui_eu.STRINGS.keys() == ui_en.STRINGS.keys()
    for k in ui_eu.STRINGS:
        eu_fields = {f for f in _fields(ui_eu.STRINGS[k])}
        assert eu_fields == set(_fields(ui_en.STRINGS[k])), k
    assert tr("panel_lights") == "Argiak" and tr("panel_lights", "en") == "Lights"
    assert tr("saved_to", "en", path="a.png") == "Saved: a.png"
    assert tr("no-such-key") == "no-such-key"


def _fields(s: str):
    return [f for _, f, _, _ in string.Formatter().parse(s) if f]


def test_without_a_display_the_viewer_says_so_in_both_languages(monkeypatch, capsys):
    monkeypatch.delenv("DISPLAY", raising=False)
    monkeypatch.delenv("ARGITASUNA_HEADLESS", raising=False)
    assert app_module.run_viewer(None) == 2
    err = capsys.readouterr().err
    assert "argitasuna render" in err and "pantailarik" in err and "no display" in err


def test_the_deck_is_the_lessons_in_name_order_and_stays_within_it(tmp_path):
    for name in ("10-b.toml", "02-a.toml", "03-c.toml"):
        (tmp_path / name).write_text("")
    deck = LessonDeck.from_dir(tmp_path)
    assert [p.name for p in deck.paths] == ["02-a.toml", "03-c.toml", "10-b.toml"]
    assert deck.step(-1) == 0
    deck.index = 2
    assert deck.step(+1) == 2
    assert deck.load(0) is None and deck.errors[deck.paths[0]]  # a bad file says why


@pytest.mark.parametrize("size", [(1280, 720), (1920, 1080)])
@pytest.mark.parametrize("n_views", [2, 3, 4])
def test_presentation_gives_the_views_most_of_the_window(size, n_views):
    w, h = size
    lay = layout(w, h, 33.0, n_views, 1.0, True, 25.5, 28.5)  # the edit panels folded
    assert lay.left[2] == 0 and lay.views[0] == 0
    assert lay.share_of_window(w, h) >= 0.70
    iw, ih = lay.image
    per_row = lay.per_row or n_views
    rows = -(-n_views // per_row)
    assert per_row * iw <= lay.views[2] and rows * ih <= lay.views[3]
    if lay.side is not None:  # the formula, large, beside the views
        assert lay.side[2] >= 240 and lay.side[3] >= 0.9 * h
    else:  # or under them, across the width, when that shows them larger
        assert lay.views[2] == w and lay.bottom[2] == w and lay.bottom[3] >= 0.2 * h
        assert lay.bottom[1] + lay.bottom[3] <= h + 1e-6


@pytest.mark.parametrize("size", [(640, 480), (800, 600)])
def test_a_small_window_keeps_room_for_the_views(size):
    w, h = size
    lay = layout(w, h, 22.0, 3, 1.0, False, 17.0, 21.0)
    assert lay.left[2] <= 0.35 * w + 1e-6 and lay.views[2] >= 0.6 * w
    assert lay.bottom[1] + lay.bottom[3] <= h + 1e-6
