"""Nothing is lost by a keypress: each lesson keeps its edited Scene while others are
visited (until Reset), undo / redo over Scene values with a slider drag as one step, and
the arrow keys go to a held or typed-in widget instead of turning the page. Real pyglet
events on the headless viewer."""

from __future__ import annotations

import pytest
from pyglet.window import key, mouse

from app.ui.edits import History
from tests.ui.conftest import center, click, drag, press_key, show, sphere_scene, spot_scene


@pytest.fixture
def deck(app):
    if len(app.session.deck) < 2:
        pytest.skip("fewer than two lessons in lessons/")
    return app


def test_an_edit_survives_other_lessons_until_reset_and_undo_brings_it_back(deck):
    app = deck
    show(app, spot_scene(), {"lights"})
    drag(app, "light0.spot_cutoff", 0.3, 0.8)
    edited = app.session.scene
    assert edited != spot_scene()
    press_key(app, key.PAGEDOWN)
    assert app.session.deck.index == 1 and app.session.scene == app.session.lesson.scene
    press_key(app, key.PAGEUP)
    assert app.session.deck.index == 0 and app.session.scene == edited
    press_key(app, key.HOME, key.MOD_CTRL)  # Reset
    assert app.session.scene == app.session.lesson.scene
    press_key(app, key.PAGEDOWN)
    press_key(app, key.PAGEUP)
    assert app.session.scene == app.session.lesson.scene  # reset stays reset
    press_key(app, key.Z, key.MOD_CTRL)  # the reset was one step too
    assert app.session.scene == edited


def test_a_slider_drag_is_one_undo_step_and_redo_has_both_keys(app):
    show(app, spot_scene(), {"lights"})
    start = app.session.scene
    cutoffs = []
    x0, y0, x1, y1 = app.widgets.rects["light0.spot_cutoff"]
    y = app.window.height - (y0 + y1) / 2
    xa = x0 + (x1 - x0) * 0.2
    app.window.dispatch_event("on_mouse_motion", xa, y, 0, 0)
    app.step()
    app.window.dispatch_event("on_mouse_press", xa, y, mouse.LEFT, 0)
    app.step()
    prev = xa
    for k in range(1, 7):
        x = x0 + (x1 - x0) * (0.2 + 0.1 * k)
        app.window.dispatch_event("on_mouse_drag", x, y, x - prev, 0, mouse.LEFT, 0)
        app.step()
        prev = x
        cutoffs.append(app.session.scene.lights[0].spot_cutoff)
    app.window.dispatch_event("on_mouse_release", prev, y, mouse.LEFT, 0)
    app.step()
    assert len(set(cutoffs)) >= 4, cutoffs  # many Scenes on the way...
    dragged = app.session.scene
    press_key(app, key.Z, key.MOD_CTRL)  # ...one step back
    assert app.session.scene == start
    press_key(app, key.Z, key.MOD_CTRL | key.MOD_SHIFT)
    assert app.session.scene == dragged
    press_key(app, key.Z, key.MOD_CTRL)
    press_key(app, key.Y, key.MOD_CTRL)
    assert app.session.scene == dragged
    press_key(app, key.Y, key.MOD_CTRL)  # nothing more to redo: nothing changes
    assert app.session.scene == dragged


def test_arrows_go_to_a_held_slider_and_the_page_keys_always_turn_the_page(deck):
    app = deck
    show(app, spot_scene(), {"lights"})
    x, y = center(app, "light0.spot_cutoff")
    app.window.dispatch_event("on_mouse_motion", x, y, 0, 0)
    app.step()
    app.window.dispatch_event("on_mouse_press", x, y, mouse.LEFT, 0)
    app.step()
    press_key(app, key.DOWN)  # the slider is held: not a lesson key
    assert app.session.deck.index == 0
    app.window.dispatch_event("on_mouse_release", x, y, mouse.LEFT, 0)
    app.step()
    app.step()
    edited = app.session.scene
    press_key(app, key.DOWN)  # nothing held or focused: the next lesson
    assert app.session.deck.index == 1
    press_key(app, key.UP)
    assert app.session.deck.index == 0 and app.session.scene == edited


def edit_as_text(app, wid: str) -> None:
    """A double click on a drag field: it becomes a text field being typed in."""
    x, y = center(app, wid)
    app.window.dispatch_event("on_mouse_motion", x, y, 0, 0)
    app.step()
    for _ in range(2):
        app.window.dispatch_event("on_mouse_press", x, y, mouse.LEFT, 0)
        app.step()
        app.window.dispatch_event("on_mouse_release", x, y, mouse.LEFT, 0)
        app.step()
    assert app.imgui.get_io().want_text_input


def test_arrows_and_undo_keys_belong_to_a_text_field_being_typed_in(deck):
    app = deck
    show(app, spot_scene(), {"lights"})
    before = app.session.scene
    edit_as_text(app, "light0.constant_attenuation")
    press_key(app, key.DOWN)
    press_key(app, key.LEFT)
    press_key(app, key.Z, key.MOD_CTRL)
    assert app.session.deck.index == 0 and app.session.scene == before
    # a click on a view leaves the field; then the arrows turn the page again
    click(app, "view.gpu")
    app.step()
    assert not app.imgui.get_io().want_text_input
    press_key(app, key.DOWN)
    assert app.session.deck.index == 1


def test_escape_in_a_text_field_leaves_the_field_and_never_closes_the_viewer(deck):
    """pyglet's own Window.on_key_press closes the window on Esc: a student who pressed Esc
    to give up typing a value lost the viewer and every edit (seen under Xvfb)."""
    app = deck
    show(app, spot_scene(), {"lights"})
    edit_as_text(app, "light0.constant_attenuation")
    before = app.session.scene
    press_key(app, key.ESCAPE)
    closed, app.closed = app.closed, False  # (the viewer goes on for the other tests)
    app.step()
    assert not closed
    assert not app.imgui.get_io().want_text_input  # imgui got the key: the field is left
    assert app.session.scene == before
    press_key(app, key.ESCAPE)  # and with no field, Esc does not close either
    closed, app.closed = app.closed, False
    assert not closed


def test_history_merges_a_gesture_and_forgets_redo_after_a_new_edit():
    a, b, c, d = (sphere_scene(model=m) for m in ("flat", "gouraud", "phong", "flat"))
    d = spot_scene()
    h = History(a)
    h.track(b, gesture=True)
    h.track(c, gesture=True)  # the same drag
    h.track(c, gesture=False)  # released
    assert h.undo_stack == [a]
    h.track(d, gesture=False)
    assert h.undo() == c and h.undo() == a and h.undo() is None
    assert h.redo() == c
    h.track(b, gesture=False)  # a new edit: the redo of d is gone
    assert h.redo() is None
    assert h.undo() == c
