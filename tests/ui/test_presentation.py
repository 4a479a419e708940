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
    assert app.scene.shading.model == "flat"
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
    if len(app.deck) > 1:
        click(app, "lesson.next")
        assert app.deck.index == 1
