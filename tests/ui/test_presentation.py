"""Presentation mode (F5) shows the pictures: the views window takes at least 70 % of the
window at 1920x1080 and 1280x720, the formula and the lesson beside it, the edit panels
folded away until Tab (or the toolbar's button) brings them back, still editable there.
Real key and mouse events on the headless viewer."""

from __future__ import annotations

import pytest
from pyglet.window import key

from tests.ui.conftest import click, press_key, show, sphere_scene


@pytest.fixture
def sized(app):
    """The viewer's window at another size. A headless window cannot be resized (pyglet's
    headless set_size does nothing, its EGL surface stays 1280x720), so its size is set
    where pyglet keeps it and announced with on_resize, as a resize does: the layout and
    imgui's display size follow it; pixels beyond 1280x720 are not drawn (not looked at)."""
    def resize(w, h):
        app.window._width, app.window._height = w, h
        app.window.dispatch_event("on_resize", w, h)
        app.step(force=True)
        app.step(force=True)
        assert tuple(app.window.get_size()) == (w, h)
        return app

    yield resize
    app.ui.presentation = False
    app.ui.panels_folded = True
    resize(1280, 720)


def area(rect) -> float:
    x0, y0, x1, y1 = rect
    return (x1 - x0) * (y1 - y0)


@pytest.mark.parametrize("size", [(1920, 1080), (1280, 720)])
def test_f5_gives_the_views_most_of_the_window_and_tab_brings_the_panels(sized, size):
    w, h = size
    app = sized(w, h)
    show(app, sphere_scene(model="gouraud"), {"shading", "lights", "material", "lesson",
                                                "formula", "inspector"})
    normal = area(app.widgets.rects["window.views"]) / (w * h)
    press_key(app, key.F5)
    app.step(force=True)
    assert app.ui.presentation
    views = app.widgets.rects["window.views"]
    share = area(views) / (w * h)
    assert share >= 0.70, (normal, share)
    assert share > normal + 0.2
    # every view's picture inside the views window, and no edit panel drawn
    for name in app.visible_views():
        x0, y0, x1, y1 = app.widgets.rects[f"view.{name}"]
        assert views[0] <= x0 and x1 <= views[2] + 1 and views[1] <= y0 and y1 <= views[3] + 1
    assert "shading.model.flat" not in app.widgets.rects
    assert "lesson.next" in app.widgets.rects  # the lesson's navigation stays in sight
    lx0, ly0, lx1, ly1 = app.widgets.rects["lesson.next"]
    assert lx1 <= w and ly1 <= h

    press_key(app, key.TAB)  # the edit panels, in presentation mode still
    app.step(force=True)
    assert app.ui.presentation and not app.ui.panels_folded
    click(app, "shading.model.flat")
    assert app.session.scene.shading.model == "flat"
    assert any(k.startswith("light0.") for k in app.widgets.rects)
    assert any(k.startswith("material.") for k in app.widgets.rects)
    click(app, "views.panels")  # the toolbar's button folds them again
    app.step(force=True)
    assert app.ui.panels_folded and "shading.model.flat" not in app.widgets.rects
    press_key(app, key.F5)
    assert not app.ui.presentation


@pytest.mark.parametrize("size", [(1280, 720), (640, 480)])
def test_the_lesson_navigation_stays_inside_a_small_window(sized, size):
    w, h = size
    app = sized(w, h)
    show(app, sphere_scene(), {"shading", "lights", "material", "lesson", "formula",
                               "inspector", "glcode", "stats"})
    for wid in ("lesson.prev", "lesson.next", "lesson.reset", "view.gpu"):
        x0, y0, x1, y1 = app.widgets.rects[wid]
        assert 0 <= x0 and x1 <= w and 0 <= y0 and y1 <= h, (wid, (x0, y0, x1, y1))
    if len(app.session.deck) > 1:
        click(app, "lesson.next")
        assert app.session.deck.index == 1


def test_in_presentation_every_variant_button_is_in_sight_in_the_lesson_strip(sized):
    """Presentation's lesson strip is short: the variants' buttons beside the picture, with
    only their numbers where the labels would run below it (a button out of sight could not
    be clicked: seen under Xvfb on lessons 07 and 04b)."""
    from app.cli import lesson_paths  # noqa: PLC0415
    from app.core.lesson import load_lesson  # noqa: PLC0415
    from app.ui.panels.lesson import PICTURE_MIN_H  # noqa: PLC0415

    app = sized(1920, 1080)
    app.ui.presentation = True
    app.step(force=True)
    compact = []
    for path in lesson_paths():
        lesson = load_lesson(path)
        if not lesson.variants:
            continue
        app.do("goto", app.session.deck.find(path))
        for _ in range(3):
            app.step(force=True)
        px0, py0, px1, py1 = app.widgets.rects["panel.lesson"]
        qx0, qy0, qx1, qy1 = app.widgets.rects["lesson.picture"]
        for k in range(len(lesson.variants)):
            x0, y0, x1, y1 = app.widgets.rects[f"lesson.variant.{k}"]
            assert x0 >= qx1 and y1 <= qy1 + 8, (lesson.slug, k)  # beside it, not below
            # in sight with it, unless an exercise above pushed the picture out of sight
            # (the panel scrolls then)
            if qy0 + PICTURE_MIN_H <= py1:
                assert px0 <= x0 and x1 <= px1 and py0 <= y0 and y1 <= py1, (lesson.slug, k)
        compact.append(app.widgets.values["lesson.variant.numbers_only"])
    assert any(compact) and not all(compact)  # the labels where they fit
