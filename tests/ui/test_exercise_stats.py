"""Exercise mode in the lesson panel, the statistics panel's live error and frame-time plot,
and the views toolbar fitting its fixed-function note, driven headless with real events."""

from __future__ import annotations

import time
from dataclasses import replace

import pytest
from imgui_bundle import implot

from app.core.model import Blend
from app.ui.state import tr
from tests.ui.conftest import click, show, sphere_scene, stats_of, wait_cpu, wait_until

EXERCISE_LESSON = "15-nahasketa.toml"
ANSWER = Blend("ONE_MINUS_DST_COLOR", "ONE")


def goto_lesson(app, name: str) -> None:
    index = next((i for i, p in enumerate(app.session.deck.paths) if p.name == name), None)
    if index is None:
        pytest.skip(f"{name} is not in lessons/")
    app.do("goto", index)
    assert app.session.lesson_error is None
    app.step()


def state(app) -> str | None:
    return app.widgets.values.get("exercise.state")


def settle(app, timeout: float = 30.0) -> int:
    """Step until the exercise worker has judged the scene on screen; then the frames it
    takes the panel to say so (bounded). Returns that number of frames."""
    end = time.perf_counter() + timeout
    while time.perf_counter() < end:
        app.step()
        latest = app.views.exercise.latest
        s = app.session
        if app.views.exercise.idle and latest is not None and latest.matches(s.lesson, s.scene):
            break
        time.sleep(0.005)
    else:
        raise AssertionError("the exercise worker never answered")
    for frames in range(1, 6):
        app.step()
        if state(app) != "computing":
            return frames
    raise AssertionError("the panel still says it is computing")


def test_the_blending_exercise_is_solved_by_the_answer_and_stays_honest(app):
    goto_lesson(app, EXERCISE_LESSON)
    assert app.session.lesson.exercise is not None and "lesson" in app.ui.open_panels
    assert settle(app) <= 3
    st = app.views.exercise.status(app.session.lesson, app.session.scene)
    assert st.error > st.tolerance == 3
    assert state(app) == "above"
    assert app.widgets.values["exercise.error"] == st.error

    # the answer, through the blending panel's widgets, on the square (the second object)
    app.ui.selected_object = 1
    app.step()
    app.widgets.inject["blend.src"] = ANSWER.src
    app.step()
    app.widgets.inject["blend.dst"] = ANSWER.dst
    app.step()
    assert app.session.scene.objects[1].blend == ANSWER
    assert state(app) == "computing"  # no verdict carried over from the scene before
    assert settle(app) <= 3
    assert state(app) == "solved"
    st = app.views.exercise.status(app.session.lesson, app.session.scene)
    assert st.solved and st.error <= 3

    # an edit away from the answer: never "Ondo!" for a scene that was not judged
    app.widgets.inject["blend.dst"] = "ZERO"
    app.step()
    assert state(app) == "computing"
    settle(app)
    assert state(app) == "above"

    # the target picture beside the student's, with a real click on the button
    app.widgets.inject["blend.dst"] = ANSWER.dst
    app.step()
    click(app, "exercise.target")
    assert app.ui.show_target
    vs = app.views
    assert wait_until(app, lambda: vs.target_tex.has_image and vs.attempt_tex.has_image)
    app.step()
    assert {"exercise.picture.target", "exercise.picture.yours"} <= set(app.widgets.rects)
    h, w = app.views.target_tex.size[1], app.views.target_tex.size[0]
    assert (w, h) == tuple(app.session.lesson.size)


def test_the_exercise_says_it_in_english_too(app):
    goto_lesson(app, EXERCISE_LESSON)
    app.ui.lang = "en"
    settle(app)
    assert state(app) == "above"
    assert tr("exercise_solved", "en").startswith("Well done")
    assert tr("exercise_solved", "eu").startswith("Ondo!")


def test_the_stats_panel_shows_the_live_error_and_plots_the_frame_times(app):
    assert app.gui.implot_ctx is not None
    assert implot.get_current_context() is not None
    show(app, sphere_scene(), {"stats", "shading"})
    assert wait_cpu(app)
    app.step(force=True)  # the panel asks for the numbers: computed off the UI thread
    assert wait_until(app, lambda: app.views.live_error(app.session.scene, app.render_size)
                      is not None)
    app.step(force=True)
    live = app.widgets.values["stats.live"]
    assert set(live) == {"live_max", "live_rmse", "live_over_2", "live_pixels"}, live
    err = app.views.live_error(app.session.scene, app.render_size)
    assert err.pixels > 1000 and err.max_abs <= 3 and err.rmse <= err.max_abs
    assert live["live_max"] == f"{err.max_abs:.0f}/255"
    assert app.widgets.values["stats.plot"] > 0 and "stats.plot" in app.widgets.rects
    stats = stats_of(app)
    assert {"frame_time", "gpu_time", "cpu_time"} <= set(stats)
    # an edit: the gpu view is new, the cpu one is not yet, so no error is claimed
    app.widgets.inject["shading.model"] = "phong"
    app.step()
    assert app.widgets.values["stats.live"] == {"live_error": tr("computing")}
    assert wait_cpu(app)
    assert wait_until(app, lambda: "live_max" in app.widgets.values["stats.live"])


@pytest.mark.parametrize("lang, presentation", [("en", True), ("eu", True), ("en", False)])
def test_the_fixed_function_note_fits_the_views_toolbar(app, lang, presentation):
    app.ui.lang, app.ui.presentation = lang, presentation
    app.ui.views["fixed"] = True
    show(app, replace(sphere_scene(model="phong")), {"shading"})
    app.step()
    assert "fixed" not in app.visible_views()
    assert "views.fixed_note" in app.widgets.rects
    x, _, w, _ = app._layout.views
    right = app.widgets.rects["views.fixed_note"][2]
    assert right <= x + w - 4, (app.widgets.values["views.fixed_note"], right, x + w)
