"""The statistics panel's live error and frame-time plot, and the views toolbar fitting its
fixed-function note, driven headless with real events (the exercise box:
tests/ui/test_exercise_box.py)."""

from __future__ import annotations

from dataclasses import replace

import pytest
from imgui_bundle import implot

from app.ui.state import tr
from tests.ui.conftest import show, sphere_scene, stats_of, wait_cpu, wait_until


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
