"""F1 help, Ctrl+S (the edited scene as a lesson file that loads back equal), files
dropped on the window, and the config file (language, presentation, window, recent
files; a broken one reported and ignored). Real key events and pyglet's on_file_drop on
the headless viewer; run_viewer in a process of its own."""

from __future__ import annotations

import os
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

from pyglet.window import key

from app.core.lesson import load_lesson
from app.core.scene_io import canonical_scene
from app.ui import config as cfg
from app.ui.panels import help as help_panel
from tests.ui.conftest import click, drag, press_key, show, spot_scene

ROOT = Path(__file__).resolve().parents[2]
OBJ = ROOT / "tests" / "core" / "data" / "pyramid.obj"


def test_f1_shows_every_shortcut_in_both_languages_and_escape_closes_it(app):
    press_key(app, key.F1)
    app.step()
    assert app.ui.show_help and "window.help" in app.widgets.rects
    eu = app.widgets.values["help.rows"]
    assert len(eu) == len(help_panel.KEYS) + len(help_panel.MOUSE)
    assert all(a and b and not b.startswith("help_") for a, b in eu)  # every key translated
    keys = " ".join(a for a, _ in eu)
    for k in ("F1", "PgDn", "Ctrl+Z", "Ctrl+Y", "Ctrl+S", "F5", "Tab", "F11", "F12"):
        assert k in keys
    app.ui.lang = "en"
    app.step()
    en = app.widgets.values["help.rows"]
    assert [b for _, b in en] != [b for _, b in eu] and en[0][1].startswith("this help")
    press_key(app, key.ESCAPE)
    app.step()
    assert not app.ui.show_help and "window.help" not in app.widgets.rects
    press_key(app, key.F1)
    app.step()
    click(app, "help.close")
    assert not app.ui.show_help


def test_ctrl_s_saves_a_lesson_that_loads_back_to_the_same_scene_and_never_overwrites(app):
    show(app, spot_scene(), {"lights"})
    drag(app, "light0.spot_cutoff", 0.3, 0.8)
    edited = app.session.scene
    folder = app.ui.shot_dir
    before = set(folder.glob("*.toml")) if folder.exists() else set()
    press_key(app, key.S, key.MOD_CTRL)
    saved = set(folder.glob("*.toml")) - before
    assert len(saved) == 1
    path = saved.pop()
    text = path.read_text(encoding="utf-8")
    lesson = load_lesson(path)
    assert lesson.scene == canonical_scene(edited)
    assert lesson.title.startswith(app.session.lesson.title) and "aldatua" in lesson.title
    assert app.session.lesson.text.strip()[:40] in lesson.text  # the text kept, a note added
    press_key(app, key.S, key.MOD_CTRL)
    again = set(folder.glob("*.toml")) - before - {path}
    assert len(again) == 1 and path.read_text(encoding="utf-8") == text
    assert not list(folder.glob(".*.tmp"))
    # it opens like any lesson, dropped on the window
    app.do("reset")
    app.window.dispatch_event("on_file_drop", 10, 10, [str(path)])
    app.step()
    s = app.session
    assert s.lesson.path == path.resolve() and s.scene == canonical_scene(edited)
    assert str(path.absolute()) in app.session.recent


def test_dropped_files_open_an_obj_a_screenshot_and_refuse_others(app, tmp_path):
    show(app, spot_scene(), {"lights"})
    n = len(app.session.scene.objects)
    app.window.dispatch_event("on_file_drop", 10, 10, [str(OBJ)])
    app.step()
    objects = app.session.scene.objects
    assert len(objects) == n + 1 and objects[-1].mesh.endswith(".obj")
    assert app.views.gpu.scene is app.session.scene  # drawn
    shot_scene = replace(spot_scene(), background=(0.3, 0.1, 0.1, 1.0))
    app.session.scene = shot_scene
    app.step()
    path = app.screenshot("gpu", (32, 32)).result(timeout=30)
    app.do("reset")
    app.window.dispatch_event("on_file_drop", 10, 10, [str(path)])
    app.step()
    assert app.session.scene == shot_scene
    for bad in (tmp_path / "notes.txt", tmp_path / "missing.toml", tmp_path / "broken.obj"):
        if bad.name != "missing.toml":
            bad.write_text("v 1 2\nf 1 2 3\n" if bad.suffix == ".obj" else "x")
        before = app.session.scene
        app.window.dispatch_event("on_file_drop", 10, 10, [str(bad)])
        app.step()
        assert app.session.scene == before
        assert bad.name in app.ui.status, (bad, app.ui.status)


def test_the_config_file_round_trips_and_a_broken_one_is_named_and_ignored(tmp_path):
    path = tmp_path / "viewer.toml"
    c = cfg.Config(lang="en", presentation=True, window=(1600, 900))
    for p in ("a.toml", "b.obj", "a.toml"):
        c.remember(tmp_path / p)
    assert [Path(r).name for r in c.recent] == ["a.toml", "b.obj"]
    cfg.save(c, path)
    back, problem = cfg.load(path)
    assert problem is None and back == c
    for text, words in (('lang = "fr"\n', ["lang", "'fr'", "eu, en"]),
                        ("window = [10, 10]\n", ["window", "[10, 10]"]),
                        ("presentation = 1\n", ["presentation", "true or false"]),
                        ("colour = 1\n", ["colour", "unknown key"]),
                        ("lang = \n", ["not TOML"]),
                        ("\xff\xfe", ["not UTF-8"])):
        path.write_bytes(text.encode("latin-1"))
        got, problem = cfg.load(path)
        assert got == cfg.Config(), text
        assert problem.startswith(str(path)) and "\n" not in problem
        for w in words:
            assert w in problem, (text, problem)
    assert cfg.load(tmp_path / "none.toml") == (cfg.Config(), None)


def _run_viewer(tmp_path, *args, config_text=None):
    home = tmp_path / "config"
    if config_text is not None:
        (home / "argitasuna").mkdir(parents=True, exist_ok=True)
        (home / "argitasuna" / "viewer.toml").write_text(config_text, encoding="utf-8")
    env = dict(os.environ, XDG_CONFIG_HOME=str(home), ARGITASUNA_HEADLESS="1",
               ARGITASUNA_FRAMES="3")
    done = subprocess.run([sys.executable, "-m", "app", *args], cwd=tmp_path, env=env,
                          capture_output=True, text=True, timeout=120, check=False)
    return done, home / "argitasuna" / "viewer.toml"


def test_lang_on_the_command_line_is_remembered_and_a_broken_config_is_not_fatal(tmp_path):
    done, path = _run_viewer(tmp_path, "--lang", "en", "11")
    assert done.returncode == 0, done.stderr[-2000:]
    saved, problem = cfg.load(path)
    assert problem is None and saved.lang == "en"
    assert saved.recent and saved.recent[0].endswith("11-argi-fokua.toml")
    done, _ = _run_viewer(tmp_path, config_text="lang = [\n")
    assert done.returncode == 0, done.stderr[-2000:]
    assert "Traceback" not in done.stderr
    line = [x for x in done.stderr.splitlines() if "viewer.toml" in x]
    assert len(line) == 1 and "not TOML" in line[0] and "defaults" in line[0]
    fixed, problem = cfg.load(path)  # and a good file replaces it on exit
    assert problem is None
