"""The accuracy panel (Zehaztasuna): for the scene on screen, flat, Gouraud and Phong at
several tessellations, error against time in an ImPlot plot (log-log) with the Pareto
front; the scene's own method and tessellation ringed; a click on a point puts its method
and tessellation in the views (an edit, undone with Ctrl+Z). The numbers come from the
background run (app/ui/accuracy_worker.py); the panel only draws them.

    panel = AccuracyPanel()
    key = panel.draw(pc, status)      a point clicked: ("accuracy_pick", key), else None

What a test or a script can read (pc.w): values["accuracy.state"] (the run's state and
counts), values["accuracy.points"] ({key: (x, y) of its marker in the window}),
values["accuracy.hovered"] (the key of the point under the mouse, or None),
rects["accuracy.plot"]; pc.w.inject["accuracy.pick"] = key clicks a point.
"""

from __future__ import annotations

import math

import numpy as np
from imgui_bundle import imgui, implot

from ...analysis import accuracy
from ..state import PanelContext
from .widgets import wrapped_text

COLORS = {"flat": (0.62, 0.62, 0.62, 1.0), "gouraud": (0.30, 0.60, 1.0, 1.0),
          "phong": (1.0, 0.35, 0.30, 1.0)}
OWN_COLOR = (0.25, 0.95, 0.35, 1.0)
FRONT_COLOR = (1.0, 0.85, 0.35, 0.9)
PICK_RADIUS = 9.0  # pixels (at font size 16): how near the mouse a point is taken
MIN_PLOT_HEIGHT = 140.0


def _ms(seconds: float) -> str:
    ms = 1e3 * seconds
    return "—" if not math.isfinite(ms) else f"{ms:.3g} ms" if ms < 100 else f"{ms:.0f} ms"


def _e(x: float) -> str:
    return "—" if not math.isfinite(x) else f"{x:.2f}" if x < 10 else f"{x:.1f}"


def reference_line(pc: PanelContext, ref: accuracy.ReferenceInfo | None,
                   short: bool = False) -> str:
    """What the points are measured against; `short`: the panel's line (the whole sentence
    is its tooltip)."""
    if ref is None:
        return pc.tr("acc_reference_pending")
    if ref.exact:
        return pc.tr("acc_reference_exact_short" if short else "acc_reference_exact")
    why = pc.tr(f"acc_why_{ref.why}", name=ref.detail)
    finest = pc.tr("acc_own_resolution") if ref.finest == "—" else ref.finest
    return pc.tr("acc_reference_finest", why=why, finest=finest)


def progress_line(pc: PanelContext, status) -> str:
    state = status.state
    if state == "measuring":
        current = "…"
        if status.current is not None:
            shading, res = status.current
            current = f"{pc.tr(shading)} {_label(status, res)}"
        return pc.tr("acc_measuring", done=status.done, total=status.total, current=current)
    if state == "done":
        return pc.tr("acc_done", total=status.total)
    if state == "failed":
        return pc.tr("acc_failed", error=status.error or "")
    return pc.tr(f"acc_{state}", done=status.done, total=status.total)


def _label(status, res) -> str:
    return status.labels.get(res, "…")


class AccuracyPanel:
    """The panel's own choices: which error and which renderer the plot shows."""

    def __init__(self) -> None:
        self.error = "p99"
        self.renderer = "gpu"

    def draw(self, pc: PanelContext, status) -> tuple | None:
        w = pc.w
        picked = None
        w.values["accuracy.state"] = (status.state, status.done, status.total)
        ref = status.reference
        wrapped_text(reference_line(pc, ref, short=True))
        if ref is not None and imgui.is_item_hovered():
            imgui.set_tooltip(reference_line(pc, ref))
        imgui.text_disabled(progress_line(pc, status))
        points = list(status.points)
        renderers = [r for r in accuracy.RENDERERS if any(p.on(r) for p in points)]
        if renderers and self.renderer not in renderers:
            self.renderer = renderers[0]
        right = imgui.get_cursor_screen_pos().x + imgui.get_content_region_avail().x
        self.error = self._radios(pc, "accuracy.error", pc.tr("acc_error_axis"), self.error,
                                  accuracy.ERRORS, [pc.tr("acc_p99"), pc.tr("acc_max")])
        shown = renderers or list(accuracy.RENDERERS)
        style = imgui.get_style()
        need = imgui.calc_text_size(pc.tr("acc_time_axis")).x + sum(
            imgui.calc_text_size(r.upper()).x + imgui.get_frame_height()
            + style.item_inner_spacing.x + 2 * style.item_spacing.x for r in shown)
        if imgui.get_item_rect_max().x + 2 * imgui.get_font_size() + need <= right:
            imgui.same_line(0, 2 * imgui.get_font_size())  # beside the error's, if it fits
        self.renderer = self._radios(pc, "accuracy.renderer", pc.tr("acc_time_axis"),
                                     self.renderer, shown, [r.upper() for r in shown])
        height = max(MIN_PLOT_HEIGHT, imgui.get_content_region_avail().y)
        hovered = self._plot(pc, points, status.own, imgui.ImVec2(-1, height))
        mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        w.rects["accuracy.plot"] = (mn.x, mn.y, mx.x, mx.y)
        w.values["accuracy.hovered"] = None if hovered is None else hovered.key
        if hovered is not None:
            # above the point, towards the plot's middle: the points that matter, the front's
            # low errors, are below and to the side of any point
            mouse = imgui.get_mouse_pos()
            right = mouse.x > (mn.x + mx.x) / 2
            pad = 0.6 * imgui.get_font_size()
            imgui.set_next_window_pos(imgui.ImVec2(mouse.x + (-pad if right else pad),
                                                   mouse.y - pad), imgui.Cond_.always,
                                      imgui.ImVec2(1.0 if right else 0.0, 1.0))
            imgui.set_tooltip(self._tooltip(pc, hovered, status.own))
            if imgui.is_mouse_clicked(imgui.MouseButton_.left):
                picked = hovered.key
        forced = w.inject.pop("accuracy.pick", None)
        if forced is not None:
            picked = forced
        return ("accuracy_pick", picked) if picked is not None else None

    @staticmethod
    def _radios(pc: PanelContext, wid: str, text: str, value: str, options, labels) -> str:
        """`text:` and a radio button per option, on one line (the plot needs the height)."""
        imgui.align_text_to_frame_padding()
        imgui.text(text)
        for opt, lab in zip(options, labels, strict=True):
            imgui.same_line()
            if imgui.radio_button(f"{lab}##{wid}.{opt}", value == opt):
                value = opt
            mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            pc.w.rects[f"{wid}.{opt}"] = (mn.x, mn.y, mx.x, mx.y)
        forced = pc.w.inject.pop(wid, None)
        value = forced if forced in options else value
        pc.w.values[wid] = value
        return value

    def _tooltip(self, pc: PanelContext, p: accuracy.Point, own) -> str:
        lines = [f"{pc.tr(p.shading)}, {p.label} ({pc.tr('acc_triangles', n=p.triangles)})"
                 + (f"  · {pc.tr('acc_this_scene')}" if p.key == own else "")]
        for r in accuracy.RENDERERS:
            m = p.on(r)
            if m is not None:
                lines.append(pc.tr("acc_tooltip_line", renderer=r.upper(), max=_e(m.error_max),
                                   p99=_e(m.error_p99), time=_ms(m.seconds)))
        lines.append(pc.tr("acc_click"))
        return "\n".join(lines)

    def _plot(self, pc: PanelContext, points: list, own, size) -> accuracy.Point | None:
        """The plot; the point under the mouse (None)."""
        w, renderer, error = pc.w, self.renderer, self.error
        flags = (implot.Flags_.no_menus | implot.Flags_.no_box_select | implot.Flags_.no_title
                 | implot.Flags_.no_mouse_text)
        hovered = None
        positions = {}
        if not implot.begin_plot("##accuracy.plot", size, flags):
            return None
        have = [p for p in points if p.on(renderer) is not None]

        def xy(p):
            m = p.on(renderer)
            return 1e3 * m.seconds, accuracy.display_error(m.error(error))

        # no axis labels: the units are in the choices above, the height goes to the points
        implot.setup_axes("", "")
        implot.setup_axis_scale(implot.ImAxis_.x1, implot.Scale_.log10)
        implot.setup_axis_scale(implot.ImAxis_.y1, implot.Scale_.log10)
        if have:  # the points with a margin (a factor, on log axes): no marker cut at an edge
            xs, ys = zip(*map(xy, have), strict=True)
            implot.setup_axes_limits(min(xs) / 1.4, max(xs) * 1.4, min(ys) / 1.6,
                                     max(ys) * 1.6, implot.Cond_.always)
        # the legend above the plot, outside it: inside, in any corner, it lay over points
        # (in 02 the fast Phong ones near the front, south-west) and took their clicks
        implot.setup_legend(implot.Location_.north,
                            implot.LegendFlags_.outside | implot.LegendFlags_.horizontal)
        fr = accuracy.front(have, renderer, error)
        if len(fr) > 1:
            spec = implot.Spec()
            spec.line_color = imgui.ImVec4(*FRONT_COLOR)
            spec.line_weight = 1.5
            # a staircase: each front point holds its error until the next is as fast
            xs, ys = [], []
            for a, b in zip(fr, [*fr[1:], None], strict=True):
                xa, ya = xy(a)
                xs.append(xa)
                ys.append(ya)
                if b is not None:
                    xs.append(xy(b)[0])
                    ys.append(ya)
            implot.plot_line(pc.tr("acc_front"), np.array(xs), np.array(ys), spec)
        for shading in accuracy.SHADINGS:
            mine = [p for p in have if p.shading == shading]
            if not mine:
                continue
            xs, ys = (np.array(v, dtype=np.float64) for v in zip(*map(xy, mine), strict=True))
            spec = implot.Spec()
            spec.marker = implot.Marker_.circle
            spec.marker_size = 4.0
            spec.marker_fill_color = imgui.ImVec4(*COLORS[shading])
            spec.marker_line_color = imgui.ImVec4(*COLORS[shading])
            implot.plot_scatter(pc.tr(shading), xs, ys, spec)
        ours = next((p for p in have if p.key == own), None)
        if ours is not None:
            x, y = xy(ours)
            spec = implot.Spec()
            spec.marker = implot.Marker_.circle
            spec.marker_size = 9.0
            spec.marker_fill_color = imgui.ImVec4(0, 0, 0, 0)
            spec.marker_line_color = imgui.ImVec4(*OWN_COLOR)
            spec.line_weight = 2.0
            implot.plot_scatter(pc.tr("acc_this_scene"), np.array([x]), np.array([y]), spec)
        mouse = imgui.get_mouse_pos()
        best = PICK_RADIUS * imgui.get_font_size() / 16.0
        for p in have:
            at = implot.plot_to_pixels(*xy(p))
            positions[p.key] = (at.x, at.y)
            d = math.hypot(at.x - mouse.x, at.y - mouse.y)
            if implot.is_plot_hovered() and d <= best:
                best, hovered = d, p
        implot.end_plot()
        w.values["accuracy.points"] = positions
        return hovered
