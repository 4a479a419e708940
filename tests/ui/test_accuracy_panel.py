"""The accuracy panel (issue 25): its background run (app/ui/accuracy_worker.py) cancelled
by a scene change, debounced, cached, at idle priority; the panel in the viewer, and a
click on a point putting its method and tessellation in the views as an undoable edit."""

from __future__ import annotations

import os
import time
from dataclasses import replace

import pytest
from pyglet.window import key

from app.analysis import accuracy as ac
from app.cli import resolve_lesson
from app.core.lesson import load_lesson
from app.ui.accuracy_worker import AccuracyRunner
from app.ui.views import orbit

from .conftest import click_at, press_key, wait_until

SIZE = (120, 120)


@pytest.fixture(scope="module")
def lesson07():
    return load_lesson(resolve_lesson("07")).scene


@pytest.fixture
def runner():
    r = AccuracyRunner(debounce=0.0, quiet=0.0)
    yield r
    r.close()


def step_until(r: AccuracyRunner, scene, condition, timeout: float = 120.0):
    end = time.perf_counter() + timeout
    while time.perf_counter() < end:
        status = r.update(scene, SIZE, True)
        if condition(status):
            return status
        time.sleep(0.01)
    raise AssertionError(f"not within {timeout} s: {status}")


def test_a_scene_change_cancels_the_run_in_flight(runner, lesson07):
    a = lesson07
    step_until(runner, a, lambda s: s.done >= 4)
    b = replace(a, camera=orbit(a.camera, 25.0, 0.0))
    done_b = step_until(runner, b, lambda s: s.state == "done")
    assert done_b.done == done_b.total == len(ac.plan(b))
    back = runner.update(a, SIZE, True)
    # the old run stopped: at most the point in flight at the change came in after it
    assert 4 <= back.done <= 5 < back.total
    assert back.points[0].key == ac.plan(a)[0]  # its points are kept (cached per scene)
    done_a = step_until(runner, a, lambda s: s.state == "done")  # and it goes on from there
    assert done_a.done == done_a.total


def test_a_change_waits_for_the_scene_to_rest_before_a_run_starts(lesson07):
    r = AccuracyRunner(debounce=0.5, quiet=0.0)
    try:
        t0 = time.perf_counter()
        scene = lesson07
        while time.perf_counter() - t0 < 1.0:  # a slider dragged for a second
            scene = replace(scene, camera=orbit(scene.camera, 1.0, 0.0))
            status = r.update(scene, SIZE, True)
            assert status.state == "waiting" and status.done == 0
            time.sleep(0.02)
        status = step_until(r, scene, lambda s: s.done >= 1, timeout=60)
        assert status.state in ("measuring", "done")
        assert len(r._cache) >= 2 and sum(len(e.points) for e in r._cache.values()) == \
            len(r._cache[(ac.family(scene), SIZE)].points)  # only the resting one measured
    finally:
        r.close()


def test_the_worker_runs_at_idle_priority_and_a_closed_panel_asks_nothing(runner, lesson07):
    step_until(runner, lesson07, lambda s: s.done >= 1)
    pid = runner._worker.pid
    assert os.sched_getscheduler(pid) in (os.SCHED_IDLE, os.SCHED_OTHER)
    if os.sched_getscheduler(pid) == os.SCHED_OTHER:  # no SCHED_IDLE here: nice 19
        assert os.getpriority(os.PRIO_PROCESS, pid) == 19
    status = runner.update(lesson07, SIZE, False)
    assert status.state == "off" and not runner.busy


def test_a_click_on_a_point_puts_it_in_the_views_and_ctrl_z_takes_it_back(app):
    app.do("goto", app.session.deck.find(resolve_lesson("02")))
    app.ui.open_panels = {"lesson", "accuracy"}
    before = app.session.scene
    keys = ac.plan(before)
    early = ("flat", ac.level_resolution(before, 0))  # 8 x 4, measured early
    assert wait_until(app, lambda: early in app.widgets.values.get("accuracy.points", {}), 180)
    job = app.accuracy._job
    assert job is not None and app.accuracy_status.state in ("measuring", "reference")
    # a pick while the run goes on changes only the method and the tessellation: the run
    # is not restarted, and the pick's own column (already on the ladder) asks nothing new
    app.widgets.inject["accuracy.pick"] = early
    app.step()
    assert app.session.scene == ac.with_point(before, early)
    app.step()
    assert app.accuracy._job is job or app.accuracy._job is None
    assert app.accuracy_status.own == early
    assert wait_until(app, lambda: app.accuracy_status.state == "done", 300)
    assert app.accuracy_status.total == len(keys) - 3  # 12 x 8, the lesson's own, not asked
    press_key(app, key.Z, key.MOD_CTRL)
    assert app.session.scene == before
    assert wait_until(app, lambda: app.accuracy_status.state == "done", 60)
    assert app.accuracy_status.total == len(keys)

    # a real click on a marker (the run done: the axes stay where they are)
    target = ("phong", ac.level_resolution(before, 1))  # 16 x 8
    for _ in range(3):
        app.step(force=True)
    x, y = app.widgets.values["accuracy.points"][target]
    click_at(app, x, app.window.height - y)
    assert app.session.scene == ac.with_point(before, target)
    assert app.session.scene.shading.model == "phong"
    assert app.session.scene.objects[0].params["segments"] == 16
    assert app.views.gpu.scene is app.session.scene  # drawn in the views
    assert "16×8" in app.ui.status
    app.step()
    assert app.accuracy_status.own == target and app.accuracy_status.state == "done"
    press_key(app, key.Z, key.MOD_CTRL)
    assert app.session.scene == before
    app.step()
    assert app.accuracy_status.own == keys[0]

    # every point can be pointed at: none lies under the legend (inside the plot, in the
    # south-west, it covered 02's fast Phong points and took their clicks)
    missed = []
    for k, (x, y) in dict(app.widgets.values["accuracy.points"]).items():
        app.window.dispatch_event("on_mouse_motion", x, app.window.height - y, 0, 0)
        app.step(force=True)
        app.step(force=True)
        if app.widgets.values.get("accuracy.hovered") is None:
            missed.append(k)
    assert not missed, missed


def test_the_panel_says_when_there_is_no_exact_surface_and_what_it_uses_instead():
    from app.ui.panels.accuracy import reference_line  # noqa: PLC0415
    from app.ui.panels.widgets import Widgets  # noqa: PLC0415
    from app.ui.state import PanelContext, UiState  # noqa: PLC0415

    obj = ac.ReferenceInfo(False, "obj", "kuboa.obj", "—")
    blend = ac.ReferenceInfo(False, "blend", "kristala", "esfera 256×128")
    eu, en = (PanelContext(Widgets(), UiState(lang=lang)) for lang in ("eu", "en"))
    assert reference_line(eu, obj) == (
        "Ez dago gainazal zehatzik (kuboa.obj OBJ fitxategi bat da): erreferentzia Phong "
        "irudirik finena da (bere bereizmenean); Phong puntu horrek, beraz, ez du errorerik.")
    assert "No exact surface (kristala is drawn with blending)" in reference_line(en, blend)
    assert "the finest Phong image (esfera 256×128)" in reference_line(en, blend)
    assert reference_line(en, ac.ReferenceInfo(True), short=True).startswith(
        "Reference: the exact surfaces")
