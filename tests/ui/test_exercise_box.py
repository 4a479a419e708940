"""The exercise box at the top of the lesson panel, driven headless with real events: a match
judged as the student edits (and never "Ondo!" for a scene not judged), its target
inspectable with the target scene's own record, a predict typed and checked with its
computation shown after, a choose clicked, staged hints, the lecturer's solution, progress
remembered in the config folder, the overview in the Lesson menu."""

from __future__ import annotations

import time

import numpy as np
import pytest
from pyglet.window import key

from app.analysis import exercises as judge
from app.core.model import Blend
from app.ui.exercise import ExerciseBox, Progress
from tests.ui.conftest import center, click, inspector_of, press_key, wait_cpu, wait_until

ANSWER_15 = Blend("ONE_MINUS_DST_COLOR", "ONE")


def goto(app, stem: str, n: int = 1) -> None:
    index = next((i for i, p in enumerate(app.session.deck.paths) if p.stem == stem), None)
    if index is None:
        pytest.skip(f"{stem} is not in lessons/")
    app.do("goto", index)
    assert app.session.lesson_error is None
    app.views.exercise.select(app.session.lesson, n)
    app.ui.open_panels.add("lesson")
    app.step()


def reach(app, wid: str, panel: str = "panel.lesson") -> None:
    """Scroll the lesson panel with the wheel (over it) until `wid` is in sight in it, and
    still there a frame later (a formula typeset meanwhile moves what follows it)."""
    before = None
    for _ in range(80):
        app.step()
        x0, y0, x1, y1 = app.widgets.rects[panel]
        r = app.widgets.rects.get(wid)
        if r is not None and y0 + 20 <= r[1] and r[3] <= y1 - 4:
            if r == before:
                return
            before = r
            continue
        down = r is None or r[3] > y1 - 4
        app.window.dispatch_event("on_mouse_motion", (x0 + x1) / 2,
                                  app.window.height - (y0 + y1) / 2, 0, 0)
        app.window.dispatch_event("on_mouse_scroll", (x0 + x1) / 2,
                                  app.window.height - (y0 + y1) / 2, 0, -1 if down else 1)
    raise AssertionError(f"{wid} never came into sight in {panel}")


def press_widget(app, wid: str) -> None:
    reach(app, wid)
    click(app, wid)
    app.step()  # the frame after the click shows what it did


def match_verdict(app):
    return app.views.exercise.match_verdict(app.session.lesson, app.session.scene)


def state(app):
    return app.widgets.values.get("exercise.state")


def settle(app, timeout: float = 30.0) -> None:
    """Step until the cpu view is current (a match is judged then), the box's worker is
    idle and a frame has shown what it made."""
    wait_cpu(app, timeout)
    end = time.perf_counter() + timeout
    while time.perf_counter() < end:
        app.step(force=True)
        if app.views.exercise.idle:
            app.step(force=True)
            if app.views.exercise.idle:
                app.step(force=True)
                return
        time.sleep(0.005)
    raise AssertionError("the exercise box's worker never finished")


@pytest.fixture
def box_app(app):
    app.views.exercise.progress = Progress(None)  # in memory, afresh for each test
    app.views.exercise.verdicts.clear()
    app.views.exercise.answers.clear()
    app.views.exercise.pending.clear()
    app.views.exercise.lifted.clear()
    app.ui.show_target = False
    app.views.exercise.folded_in.update({False: False, True: True})
    return app


def test_a_match_is_judged_as_the_student_edits_and_stays_honest(box_app):
    app = box_app
    goto(app, "15-nahasketa")
    assert wait_cpu(app)
    settle(app)
    assert state(app) == "above" and app.widgets.values["exercise.error"] > 3
    app.ui.selected_object = 1  # the square, in the blending panel
    app.step()
    app.widgets.inject["blend.src"] = ANSWER_15.src
    app.step()
    app.widgets.inject["blend.dst"] = ANSWER_15.dst
    app.step()
    assert app.session.scene.objects[1].blend == ANSWER_15
    assert state(app) == "computing"  # no verdict carried over from the scene before
    assert wait_cpu(app)
    settle(app)
    assert state(app) == "solved" and match_verdict(app).correct
    box, lesson = app.views.exercise, app.session.lesson
    assert box.solved(lesson, lesson.exercises[0])  # progress
    app.widgets.inject["blend.dst"] = "ZERO"  # away from it: judged again, not yet
    app.step()
    assert state(app) == "computing"
    assert wait_cpu(app)
    settle(app)
    assert state(app) == "above"
    assert box.solved(lesson, lesson.exercises[0])  # solved once


def test_the_target_is_shown_beside_yours_with_where_the_error_is(box_app):
    app = box_app
    goto(app, "07-ispilu-isla-phong")
    assert wait_cpu(app)
    settle(app)
    press_widget(app, "exercise.target")
    assert app.ui.show_target
    settle(app)
    assert {"exercise.picture.target", "exercise.picture.yours",
            "exercise.picture.diff"} <= set(app.widgets.rects)
    box = app.views.exercise
    ex = app.session.lesson.exercises[0]
    assert box.target_texture(ex) is not None and box.target_texture(ex).size == ex.size
    attempt, diff = box.attempt_textures(app.session.lesson, app.session.scene)
    assert attempt is not None and diff is not None
    v = match_verdict(app)
    # the difference picture: the pixels over the tolerance coloured, the others dimmed
    check = box.match_check(app.session.lesson, app.session.scene)
    over = check.diff[v.mask][:, :3].astype(int).max(axis=1)
    under = check.diff[~v.mask][:, :3].astype(int).max(axis=1)
    assert v.mask.sum() > 100 and np.median(over) >= 150  # the heat map's colours
    assert np.percentile(under, 99) <= 85  # the target, dimmed to a third
    x, y = v.worst
    assert tuple(check.diff[y, x, :3]) == (0, 255, 255)  # the worst pixel, in cyan


def test_hovering_the_target_reads_the_target_scenes_own_record(box_app):
    app = box_app
    goto(app, "11-argi-fokua")
    app.ui.show_target = True
    assert wait_cpu(app)
    settle(app)
    ex = app.session.lesson.exercises[0]
    reach(app, "exercise.picture.target")
    x0, y0, x1, y1 = app.widgets.rects["exercise.picture.target"]
    # the pointer over (160, 150) of the target, on the floor inside its cone; the window
    # takes whole pixels, so the pixel looked at is the one under that whole pixel
    mx = round(x0 + 160.5 / ex.size[0] * (x1 - x0))
    my = round(y0 + 150.5 / ex.size[1] * (y1 - y0))
    px = int((mx - x0) / (x1 - x0) * ex.size[0])
    py = int((my - y0) / (y1 - y0) * ex.size[1])
    assert abs(px - 160) <= 2 and abs(py - 150) <= 2
    app.window.dispatch_event("on_mouse_motion", mx, app.window.height - my, 0, 0)
    assert wait_until(app, lambda: "rows" in app.widgets.values.get("exercise.hover.target",
                                                                     {}))
    shown = app.widgets.values["exercise.hover.target"]
    assert shown["pixel"] == (px, py)
    rec = judge.record(ex.target, ex.size, px, py)
    assert shown["record_rgba8"] == tuple(int(c) for c in rec.rgba8) == shown["rgba8"]
    rows = dict((name.strip(), value) for name, value in shown["rows"])
    t = rec.top.lighting.lights[0]
    assert rows["c_spot0"] == f"{t.c_spot:.4g}" and rows["-l·s_dir0"] == f"{t.spot_cos:.4g}"
    assert t.c_spot > 0.3  # inside the target's narrower cone


def test_a_predict_is_typed_checked_and_its_computation_shown(box_app):
    app = box_app
    goto(app, "03-gouraud-eskaneatzea", 2)
    settle(app)
    ex = app.session.lesson.exercises[1]
    assert app.widgets.values["exercise.shown"] == (app.session.lesson.slug, 2, "predict")
    assert [s for s, _ in app.widgets.values["exercise.given"]] == ["I_a", "I_b", "x_a",
                                                                    "x_b", "x_p"]
    app.widgets.inject["exercise.answer"] = "0.1, 0.2"  # two numbers for a triple
    app.step()
    assert state(app) == "bad"
    assert "exercise.computation" not in app.widgets.values
    want = judge.expected(ex)
    app.widgets.inject["exercise.answer"] = ", ".join(f"{v + 0.05:.4f}" for v in want)
    app.step()
    settle(app)
    assert state(app) == "above" and "exercise.computation" not in app.widgets.values
    app.widgets.inject["exercise.answer"] = ", ".join(f"{v:.4f}" for v in want)
    app.step()
    settle(app)
    assert state(app) == "solved"
    rows = dict((n.strip(), v) for n, v in app.widgets.values["exercise.computation"])
    assert rows["I_p"] == "(" + ", ".join(f"{c:.4g}" for c in
                                          judge.record(ex.scene, ex.size, 12, 12).top
                                          .scanline.i_p) + ")"


def test_an_unanswered_predict_is_not_given_away_by_the_inspector_or_the_formula(box_app):
    """On 03 every pixel of the scan line prints the I_a asked for: until the student answers
    (or the lecturer lifts it, or shows the solution), the inspector shows the pixel without
    its values and rows and the formula only the scene's numbers."""
    app = box_app
    goto(app, "03-gouraud-eskaneatzea", 2)
    app.ui.open_panels.update({"inspector", "formula"})
    settle(app)
    x, y = center(app, "view.cpu")
    app.window.dispatch_event("on_mouse_motion", x, y, 0, 0)
    assert wait_until(app, lambda: inspector_of(app).terms is not None)
    app.step()
    assert app.widgets.values.get("inspector.withheld") == 2
    assert app.formula._key[-1] is None
    click(app, "inspector.show_anyway")
    app.window.dispatch_event("on_mouse_motion", x, y, 0, 0)
    assert wait_until(app, lambda: app.formula._key[-1] is not None)
    assert "inspector.withheld" not in app.widgets.values
    # another predict (a fresh one) is withheld again, and solving it lifts it for good
    box = app.views.exercise
    goto(app, "03-gouraud-eskaneatzea", 1)
    assert box.withheld(app.session.lesson) is app.session.lesson.exercises[0]
    box.mark_solved(app.session.lesson, app.session.lesson.exercises[0])
    assert box.withheld(app.session.lesson) is None
    # a folded box asks nothing: the lecturer's inspector is whole
    box.select(app.session.lesson, 2)
    box.lifted.clear()
    box.folded = True
    assert box.withheld(app.session.lesson) is None


def test_a_choose_is_clicked_and_every_wrong_option_says_why(box_app):
    app = box_app
    goto(app, "02-itzaldura-ereduak")
    settle(app)
    ex = app.session.lesson.exercises[0]
    press_widget(app, "exercise.option.3")  # Phong: wrong
    assert state(app) == "above"
    lines = app.views.exercise.verdict(app.session.lesson, ex).lines("eu")
    assert lines[1] == ex.options[2].why("eu")
    press_widget(app, "exercise.option.2")
    assert state(app) == "solved"
    assert app.views.exercise.solved(app.session.lesson, ex)


def test_hints_come_one_at_a_time_and_are_remembered(box_app, tmp_path):
    app = box_app
    app.views.exercise.progress = Progress(tmp_path / "exercises.toml")
    goto(app, "07-ispilu-isla-phong")
    settle(app)
    assert app.widgets.values["exercise.hints"] == 0
    press_widget(app, "exercise.hint")
    assert app.widgets.values["exercise.hints"] == 1
    press_widget(app, "exercise.hint")
    assert app.widgets.values["exercise.hints"] == 2
    again = Progress.load(tmp_path / "exercises.toml")
    assert again.get("07-ispilu-isla-phong", 1).hints == 2 and again.problem is None


def test_the_lecturer_shows_the_solution_and_puts_it_in_the_views(box_app):
    app = box_app
    goto(app, "17-lanbroa")
    assert wait_cpu(app)
    settle(app)
    press_widget(app, "exercise.reveal")
    assert app.widgets.values["exercise.solution"][1:] == ["  --set fog.mode=exp2",
                                                           "  --set fog.density=0.1"]
    press_widget(app, "exercise.apply_solution")
    assert app.session.scene.fog.mode == "exp2" and app.session.scene.fog.density == 0.1
    assert wait_cpu(app)
    settle(app)
    assert state(app) == "solved"


def test_a_match_that_starts_elsewhere_puts_its_scene_in_the_views(box_app):
    app = box_app
    goto(app, "16-objektu-gardenak")
    ex = app.session.lesson.exercises[0]
    # the lesson's own scene is the answer (the right order): shown, it is not judged, and
    # the exercise is not solved by opening the lesson
    settle(app)
    assert state(app) == "not_started"
    assert not app.views.exercise.solved(app.session.lesson, ex)
    press_widget(app, "exercise.start")
    assert app.session.scene == ex.scene != app.session.lesson.scene
    assert wait_cpu(app)
    settle(app)
    assert state(app) == "above"
    app.do("undo")
    assert app.session.scene == app.session.lesson.scene
    app.step()
    assert state(app) == "not_started"


def test_in_presentation_the_box_starts_folded_at_the_top_and_opens_in_one_click(box_app):
    """The lesson strip is short: the lesson's pictures and their buttons stay in sight
    (tests/ui/test_presentation.py), the box's header above them with the exercise's title;
    one click brings the task up for the class."""
    app = box_app
    app.ui.presentation = True
    app.views.exercise.folded_in[True] = True
    goto(app, "11-argi-fokua", 2)
    settle(app)
    panel = app.widgets.rects["panel.lesson"]
    header = app.widgets.rects["exercise.header"]
    assert app.widgets.values["exercise.folded"] and "exercise.answer" not in app.widgets.rects
    assert panel[0] <= header[0] and panel[1] <= header[1] and header[3] <= panel[3]
    press_widget(app, "exercise.header")
    assert not app.widgets.values["exercise.folded"]
    box = app.widgets.rects["exercise.box"]
    opened = app.widgets.rects["panel.lesson"]  # the strip grows for an open box
    assert opened[1] < panel[1] and opened[3] == panel[3]
    assert opened[1] <= box[1] < opened[3] - 60  # in sight as it opens, before the text
    reach(app, "exercise.answer")  # the answer field, the panel scrolled to it
    app.ui.presentation = False
    assert not app.views.exercise.folded  # normal mode keeps its own: open


def test_in_presentation_a_match_is_judged_on_the_edited_scene_not_the_fitted_one(box_app):
    """Presentation's pictures have their own shape, so the views draw the scene with a
    widened camera; the box judges and shows the session's scene (at 1920x1080 it said
    "comparing..." for ever, asking for the verdict of the fitted one)."""
    app = box_app

    def resize(w, h):  # as tests/ui/test_presentation.py's `sized` (headless: announced)
        app.window._width, app.window._height = w, h
        app.window.dispatch_event("on_resize", w, h)
        app.step(force=True)

    app.views.exercise.folded_in[True] = False
    goto(app, "07-ispilu-isla-phong")
    resize(1920, 1080)
    press_key(app, key.F5)
    try:
        settle(app)
        assert app.shown_scene.camera != app.session.scene.camera  # fitted: the case at hand
        assert state(app) == "above"
    finally:
        press_key(app, key.F5)
        resize(1280, 720)


def test_one_click_on_its_header_folds_the_box_away_and_back(box_app):
    app = box_app
    goto(app, "09-argi-motak")
    settle(app)
    assert "exercise.option.1" in app.widgets.rects
    press_widget(app, "exercise.header")
    assert app.widgets.values["exercise.folded"] and "exercise.option.1" not in app.widgets.rects
    press_widget(app, "exercise.header")
    assert not app.widgets.values["exercise.folded"] and "exercise.option.1" in app.widgets.rects


def test_the_overview_in_the_lesson_menu_goes_to_an_exercise(box_app):
    app = box_app
    app.views.exercise.progress.update("05-ingurune-argia", 1, solved=True, hints=1)
    assert wait_until(app, lambda: len(app.session.deck.lessons) == len(app.session.deck.paths), 60)
    goto(app, "01-argiztatzea")
    point(app, *mid(app.widgets.rects["menu.lesson"]))  # the menu bar's Lesson menu
    press(app)
    assert wait_until(app, lambda: "menu.exercises" in app.widgets.rects, 5)
    point(app, *mid(app.widgets.rects["menu.exercises"]))  # its overview opens on hover
    assert wait_until(app, lambda: "exercise.overview" in app.widgets.values, 5)
    solved, total = app.widgets.values["exercise.overview"]
    lessons = app.session.deck.lessons.values()
    assert solved == 1 and total == sum(len(le.exercises) for le in lessons)
    wid = "exercise.menu.03-gouraud-eskaneatzea.2"
    assert wait_until(app, lambda: wid in app.widgets.rects, 5)
    point(app, *mid(app.widgets.rects[wid]))
    press(app)
    assert app.session.lesson.slug == "03-gouraud-eskaneatzea"
    assert app.widgets.values["exercise.shown"] == ("03-gouraud-eskaneatzea", 2, "predict")


def mid(rect) -> tuple[float, float]:
    return (rect[0] + rect[2]) / 2, (rect[1] + rect[3]) / 2


def point(app, x: float, y: float) -> None:
    """The pointer at (x, y) in imgui's coordinates (y down), a frame or two to follow."""
    app.window.dispatch_event("on_mouse_motion", x, app.window.height - y, 0, 0)
    app.step()
    app.step()


def press(app) -> None:
    from pyglet.window import mouse  # noqa: PLC0415

    x, y = app.imgui.get_io().mouse_pos.x, app.imgui.get_io().mouse_pos.y
    app.window.dispatch_event("on_mouse_press", x, app.window.height - y, mouse.LEFT, 0)
    app.step()
    app.window.dispatch_event("on_mouse_release", x, app.window.height - y, mouse.LEFT, 0)
    app.step()
    app.step()


def test_progress_is_written_whole_and_a_broken_file_is_set_aside(tmp_path):
    path = tmp_path / "argitasuna" / "exercises.toml"
    p = Progress(path)
    p.update("03-gouraud-eskaneatzea", 2, solved=True)
    p.update("03-gouraud-eskaneatzea", 2, hints=1)
    assert Progress.load(path).get("03-gouraud-eskaneatzea", 2).solved
    assert [f.name for f in path.parent.iterdir()] == ["exercises.toml"]  # no temporary left
    path.write_text("[broken\n", encoding="utf-8")
    q = Progress.load(path)
    assert q.items == {} and "not read" in q.problem and "\n" not in q.problem
    box = ExerciseBox(None, None, progress=path)
    assert box.progress.problem and box.use_progress_file(path) == box.progress.problem
    box.close()
