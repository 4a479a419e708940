"""Nothing a lecturer or student makes is lost or put in the wrong place (issue 21): a value
being typed lands in its own lesson when the page turns, the digit keys show a lesson's
pictures as an undoable edit, Esc closes only the topmost thing, a broken dropped lesson
leaves the deck as it was, saved lessons say what they leave out, Ctrl+Shift+S saves every
edited lesson, the help says what a slider's double click and Ctrl+click do (and they do
it), and File > Open works without a desktop dialog. Real pyglet events on the headless
viewer."""

from __future__ import annotations

import shutil
from pathlib import Path

from pyglet.window import key, mouse

from app.core.lesson import load_lesson
from app.ui import actions
from app.ui.panels import help as help_panel
from app.ui.panels.file_dialog import desktop_dialogs
from app.ui.state import LESSONS_DIR
from tests.ui.conftest import click, press_key

L11 = LESSONS_DIR / "11-argi-fokua.toml"
L12 = LESSONS_DIR / "12-ekuazio-osoa.toml"


def _goto(app, path: Path, panels=("lights",)) -> None:
    app.do("goto", app.session.deck.find(path))
    app.ui.open_panels = set(panels)
    for _ in range(3):
        app.step()


def _point(app, wid: str, at: float = 0.3) -> tuple[float, float]:
    x0, y0, x1, y1 = app.widgets.rects[wid]
    return x0 + (x1 - x0) * at, app.window.height - (y0 + y1) / 2


def _ctrl_click(app, wid: str) -> None:
    x, y = _point(app, wid)
    ev = app.window.dispatch_event
    ev("on_mouse_motion", x, y, 0, 0)
    app.step()
    ev("on_key_press", key.LCTRL, key.MOD_CTRL)
    app.step()
    ev("on_mouse_press", x, y, mouse.LEFT, key.MOD_CTRL)
    app.step()
    ev("on_mouse_release", x, y, mouse.LEFT, key.MOD_CTRL)
    app.step()
    ev("on_key_release", key.LCTRL, 0)
    app.step()


def _double_click(app, wid: str) -> None:
    x, y = _point(app, wid)
    ev = app.window.dispatch_event
    ev("on_mouse_motion", x, y, 0, 0)
    app.step()
    for _ in range(2):
        ev("on_mouse_press", x, y, mouse.LEFT, 0)
        app.step()
        ev("on_mouse_release", x, y, mouse.LEFT, 0)
        app.step()
    app.step()


def test_w1_a_page_turn_while_typing_keeps_the_value_in_its_own_lesson(app):
    """W1 of issue 21: Ctrl+click lesson 11's spot exponent, type 77, PageDown before Enter,
    then Enter. Lesson 12's exponent became 77 and 11 kept its old value."""
    _goto(app, L11)
    s = app.session
    old = s.scene.lights[0].spot_exponent
    _ctrl_click(app, "light0.spot_exponent")
    assert app.imgui.get_io().want_text_input
    app.window.dispatch_event("on_text", "77")
    app.step()
    app.window.dispatch_event("on_key_press", key.PAGEDOWN, 0)  # before Enter
    app.window.dispatch_event("on_key_release", key.PAGEDOWN, 0)
    app.step()
    app.ui.open_panels = {"lights"}  # the same slider in sight in lesson 12
    app.step()
    app.step()
    assert s.lesson.path == L12.resolve()
    assert not app.imgui.get_io().want_text_input  # the field ended with its lesson
    press_key(app, key.ENTER)
    app.step()
    assert s.scene == s.lesson.scene, "lesson 12 was changed"
    assert old != 77.0
    _goto(app, L11)
    assert s.scene.lights[0].spot_exponent == 77.0  # committed where it was typed


def test_the_digit_keys_put_the_lessons_nth_picture_in_the_views_as_an_undoable_edit(app):
    _goto(app, L11, ("lesson",))
    s = app.session
    before = s.scene
    assert len(s.lesson.variants) >= 3
    press_key(app, key._3)
    assert s.scene == s.lesson.variants[2].scene  # numbered as its buttons are: from 1
    app.step()
    assert app.widgets.values["lesson.variant.2.shown"]
    press_key(app, key.NUM_1)
    assert s.scene == s.lesson.variants[0].scene
    press_key(app, key.Z, key.MOD_CTRL)
    assert s.scene == s.lesson.variants[2].scene
    press_key(app, key.Z, key.MOD_CTRL)
    assert s.scene == before
    press_key(app, key._9)  # no ninth picture: nothing happens
    assert s.scene == before


def test_escape_closes_only_the_topmost_thing(app, tmp_path):
    app.ui.presentation = True
    app.step()
    # a menu: opened with a click on the menu bar, Esc closes it and nothing else
    app.window.dispatch_event("on_mouse_motion", 20, app.window.height - 8, 0, 0)
    app.step()
    app.window.dispatch_event("on_mouse_press", 20, app.window.height - 8, mouse.LEFT, 0)
    app.step()
    app.window.dispatch_event("on_mouse_release", 20, app.window.height - 8, mouse.LEFT, 0)
    app.step()
    app.step()
    assert app.imgui.is_popup_open("", app.imgui.PopupFlags_.any_popup)
    press_key(app, key.ESCAPE)
    app.step()
    assert not app.imgui.is_popup_open("", app.imgui.PopupFlags_.any_popup)
    assert app.ui.presentation
    # the help over presentation: Esc closes the help, the next one presentation
    press_key(app, key.F1)
    assert app.ui.show_help
    press_key(app, key.ESCAPE)
    assert not app.ui.show_help and app.ui.presentation
    if not desktop_dialogs():  # the window's own file dialog: closed first
        app.do("open_dialog")
        app.step()
        app.step()
        press_key(app, key.ESCAPE)
        app.step()
        assert not app.file_dialog.showing and app.ui.presentation
    press_key(app, key.ESCAPE)
    assert not app.ui.presentation and not app.closed


def test_a_broken_dropped_lesson_leaves_the_deck_as_it_was(app, tmp_path):
    _goto(app, L11, ("lesson",))
    s = app.session
    paths, index, lesson, scene = list(s.deck.paths), s.deck.index, s.lesson, s.scene
    bad = tmp_path / "broken.toml"
    bad.write_text("[lesson]\ntitle = 'broken'\nspot = [\n", encoding="utf-8")
    app.window.dispatch_event("on_file_drop", 10, 10, [str(bad)])
    app.step()
    assert s.deck.paths == paths and s.deck.index == index  # no ghost entry
    assert s.lesson is lesson and s.scene == scene and s.lesson_error is None
    assert "broken.toml" in app.ui.status


def test_ctrl_s_says_what_the_saved_lesson_leaves_out_and_ctrl_shift_s_saves_all(app):
    folder = app.ui.shot_dir
    _goto(app, L11)
    s = app.session
    k = next(k for k, v in enumerate(s.lesson.variants) if v.scene != s.lesson.scene)
    press_key(app, getattr(key, f"_{k + 1}"))  # an edit: one of lesson 11's pictures
    before = set(folder.glob("*.toml")) if folder.exists() else set()
    press_key(app, key.S, key.MOD_CTRL)
    saved = sorted(set(folder.glob("*.toml")) - before)
    assert len(saved) == 1
    lesson = load_lesson(saved[0])
    n = len(app.session.lesson.variants)
    assert f"{n} variants" in lesson.text_en and "11-argi-fokua.toml" in lesson.text_en
    assert f"{n} aldaera" in lesson.text and "11-argi-fokua.toml" in lesson.text
    assert lesson.scene == load_lesson(L11).variants[k].scene
    _goto(app, L12)
    k = next(k for k, v in enumerate(s.lesson.variants) if v.scene != s.lesson.scene)
    press_key(app, getattr(key, f"_{k + 1}"))  # a second edited lesson
    before = set(folder.glob("*.toml"))
    press_key(app, key.S, key.MOD_CTRL | key.MOD_SHIFT)
    saved = sorted(set(folder.glob("*.toml")) - before)
    assert len(saved) == 2, (saved, app.ui.status)
    assert {load_lesson(p).title for p in saved} == {
        load_lesson(L11).title + " (aldatua)", load_lesson(L12).title + " (aldatua)"}
    assert "2" in app.ui.status


def test_the_help_says_what_a_double_click_and_a_ctrl_click_on_a_slider_do_and_they_do(app):
    """The help's words, checked against imgui: a double click on a slider sets the value
    under the pointer (it is two clicks), on a number field it types; Ctrl+click types on
    both; Esc leaves the value as it was."""
    rows = dict(help_panel.rows(app.ui.tr))
    app.ui.lang = "en"
    text = dict(help_panel.rows(app.ui.tr))
    assert "double click on a slider moves it to the point clicked" in " ".join(text.values())
    assert "Esc leaves the old one" in " ".join(text.values())
    app.ui.lang = "eu"
    assert len(rows) >= len(help_panel.KEYS)
    _goto(app, L11)
    s = app.session
    old = s.scene.lights[0].spot_exponent
    _double_click(app, "light0.spot_exponent")  # a slider
    assert not app.imgui.get_io().want_text_input
    assert s.scene.lights[0].spot_exponent != old  # set where the pointer was
    app.do("reset")
    app.step()
    _double_click(app, "light0.constant_attenuation")  # a number field (drag)
    assert app.imgui.get_io().want_text_input
    press_key(app, key.ESCAPE)
    app.step()
    _ctrl_click(app, "light0.spot_exponent")
    assert app.imgui.get_io().want_text_input
    app.window.dispatch_event("on_text", "5")
    app.step()
    press_key(app, key.ESCAPE)
    app.step()
    assert not app.imgui.get_io().want_text_input
    assert s.scene.lights[0].spot_exponent == old  # Esc: as it was
    assert not app.closed


def test_every_shortcut_in_the_table_is_in_the_help_and_the_keys_run_it(app):
    rows = help_panel.rows(app.ui.tr)
    for a in actions.ACTIONS:
        if a.help:
            assert any(actions.shown(a, app.ui.tr) == k for k, _ in rows), a.name
    k = app._pyglet.window.key
    assert [a.name for a in actions.matching(k.S, k.MOD_CTRL, k, {actions.NO_TEXT})] == ["save"]
    assert [a.name for a in actions.matching(k.S, k.MOD_CTRL | k.MOD_SHIFT, k,
                                             {actions.NO_TEXT})] == ["save_all"]
    assert actions.matching(k._3, 0, k, {actions.ALWAYS}) == []  # never while typing
    assert actions.shortcut(actions.find("save_all")) == "Ctrl+Shift+S"


def test_file_open_without_a_desktop_dialog_walks_folders_and_opens_a_lesson(app, tmp_path):
    if desktop_dialogs():
        return  # portable-file-dialogs shows the desktop's own (zenity, kdialog)
    (tmp_path / "sub").mkdir()
    copy = tmp_path / "sub" / "mine.toml"
    copy.write_bytes(L12.read_bytes())
    (tmp_path / "notes.txt").write_text("not for the viewer")
    app.do("open_dialog")
    app.step()
    app.step()
    assert app.file_dialog.showing and "dialog.file" in app.widgets.rects
    app.widgets.inject["dialog.path"] = str(tmp_path)  # typed in the folder field
    app.step()
    app.step()
    assert app.widgets.values["dialog.files"] == []  # notes.txt is no lesson, OBJ or PNG
    click(app, "dialog.dir.sub")
    app.step()
    assert app.widgets.values["dialog.files"] == ["mine.toml"]
    click(app, "dialog.file.mine.toml")
    app.step()
    assert not app.file_dialog.showing
    assert app.session.lesson.path == copy.resolve()
    assert str(copy.absolute()) in app.session.recent


def test_the_output_folder_chosen_is_where_files_go_and_is_remembered(app, tmp_path):
    old = app.ui.shot_dir
    try:
        app.do("output", str(tmp_path / "out"))
        assert app.settings().output == str(tmp_path / "out")
        press_key(app, key.S, key.MOD_CTRL)
        assert list((tmp_path / "out").glob("*.toml"))
        if shutil.which("xdg-open") is None:
            app.do("open_output")  # no file manager: the status line says where it is
            assert str(tmp_path / "out") in app.ui.status
    finally:
        app.ui.shot_dir = old
