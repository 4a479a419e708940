"""Statistics: frame time, each renderer's time, the view size and the scene's Features
(which program the gpu compiled, which terms the cpu evaluated); the live error of the gpu
view against the cpu reference (app/analysis/metrics.py's `against_cpu`, what `compare`
prints: max, RMSE, share over 2/255, pixels compared, the band masked where coverage may
round differently; "kalkulatzen..." until the cpu view is current);
and an implot line plot of the last drawn frames' times.

Cheap on purpose: the numbers come ready from the view set (the live error is computed once
per difference, on its thread), and the plot is one short line over a fixed number of frames.

    numbers(vs, scene, size, views, tr)     the panel's rows, also for tests
    draw(pc, numbers, times)
"""

from __future__ import annotations

from imgui_bundle import imgui, implot

from ...core.features import Features
from ..state import PanelContext

PLOT_HEIGHT = 90.0


def _table(pc: PanelContext, wid: str, rows: list[tuple[str, str]]) -> None:
    flags = imgui.TableFlags_.row_bg
    if imgui.begin_table(wid, 2, flags):
        for key, value in rows:
            imgui.table_next_row()
            imgui.table_next_column()
            imgui.text(pc.tr(key))
            imgui.table_next_column()
            imgui.text_wrapped(value)
        imgui.end_table()


TIMES = ("frame_time", "gpu_time", "cpu_time", "fixed_time")


def numbers(vs, scene, size, views: dict, tr) -> dict[str, str]:
    """What the panel shows of the view set `vs` (app/ui/viewset.py) for `scene` at `size`."""
    times = vs.times
    out = {}
    if times.series("frame").size:
        out["frame_time"] = f"{times.median_ms('frame'):.1f} ms"
    gpu_median = times.median_ms("gpu")
    out["gpu_time"] = f"{vs.gpu.seconds * 1000:.2f} ms"
    if gpu_median == gpu_median:  # not NaN: there were draws
        out["gpu_time"] = tr("median_of", last=out["gpu_time"], median=f"{gpu_median:.2f} ms")
    cpu = vs.cpu.shown
    if cpu is not None and cpu.frame is not None:
        out["cpu_time"] = tr("median_of", last=f"{cpu.frame.seconds * 1000:.0f} ms",
                             median=f"{times.median_ms('cpu'):.0f} ms")
    fixed = vs.fixed.shown if vs.fixed is not None else None
    if fixed is not None and fixed.frame is not None:
        out["fixed_time"] = f"{fixed.frame.seconds * 1000:.1f} ms"
    live = vs.live_error(scene, size)
    if not (views.get("cpu") or views.get("diff")):
        out["live_error"] = tr("live_off")
    elif vs.cpu_coarse:
        out["live_error"] = tr("diff_coarse")
    elif live is None:
        out["live_error"] = tr("computing")
    else:
        out["live_max"] = f"{live.max_abs:.0f}/255"
        out["live_rmse"] = f"{live.rmse:.2f}/255"
        out["live_over_2"] = f"{live.over_2 * 100:.2f} %"
        out["live_pixels"] = f"{live.pixels}"
    w, h = size
    out["view_size"] = f"{w}x{h}"
    out["features"] = Features.from_scene(scene).describe()
    return out


def draw(pc: PanelContext, stats: dict[str, str], times=None) -> None:
    """The times and their plot first, then the live error, then the rest (the view size
    and the Features, which wrap over lines): what changes most stays in sight."""
    timing = [(k, v) for k, v in stats.items() if k in TIMES]
    live = [(k, v) for k, v in stats.items() if k.startswith("live_")]
    rest = [(k, v) for k, v in stats.items() if k not in TIMES and not k.startswith("live_")]
    _table(pc, "stats.times", timing)
    if times is not None:
        plot(pc, times)
    if live:
        imgui.separator_text(pc.tr("live_title"))
        _table(pc, "stats.live", live)
        pc.w.values["stats.live"] = dict(live)
    if rest:
        imgui.separator()
        _table(pc, "stats.table", rest)


def plot(pc: PanelContext, times) -> None:
    """The last drawn frames' times (ms, FrameTimes' "frame"), the newest at the right."""
    frames = times.series("frame")
    imgui.text_disabled(pc.tr("frame_plot"))
    # no frame, no x grid, no inputs: fewer layers for llvmpipe to fill, nothing to click
    flags = (implot.Flags_.no_menus | implot.Flags_.no_box_select | implot.Flags_.no_mouse_text
             | implot.Flags_.no_title | implot.Flags_.no_legend | implot.Flags_.no_frame
             | implot.Flags_.no_inputs)
    if implot.begin_plot("##stats.plot", imgui.ImVec2(-1, PLOT_HEIGHT), flags):
        implot.setup_axes("", "", implot.AxisFlags_.no_decorations, implot.AxisFlags_.auto_fit)
        implot.setup_axis_limits(implot.ImAxis_.x1, 0, max(times.capacity - 1, 1),
                                 implot.Cond_.always)
        if frames.size:
            implot.plot_line(pc.tr("plot_frame"), frames, 1.0,
                             float(times.capacity - frames.size))
        implot.end_plot()
    mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    pc.w.rects["stats.plot"] = (mn.x, mn.y, mx.x, mx.y)
    pc.w.values["stats.plot"] = int(frames.size)
