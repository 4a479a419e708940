"""A thin layer over imgui's widgets that panels use instead of calling imgui directly.

Every widget has a stable id (`"light0.spot_cutoff"`), independent of the language of its
label. While drawing, the layer records each widget's rectangle (so tests can click or drag
it with real mouse events) and the value it showed (so tests can check that a value went
into the Scene and came back out). Tests can also `inject` a value for one widget: the next
frame that widget reports a change to that value, through the same clamping a user's edit
gets, and the panel turns it into a new Scene exactly as for a mouse edit.

Sliders keep to GL's ranges: a value typed with Ctrl+click is clamped (always_clamp), and a
non-finite value never leaves a widget.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from imgui_bundle import imgui

Rect = tuple[float, float, float, float]  # x0, y0, x1, y1 in imgui coordinates (y down)


def _finite(x: float, fallback: float) -> float:
    x = float(x)
    return x if math.isfinite(x) else fallback


def _clamp(x: float, lo: float, hi: float) -> float:
    return min(max(x, lo), hi)


@dataclass
class Widgets:
    rects: dict[str, Rect] = field(default_factory=dict)
    values: dict[str, object] = field(default_factory=dict)
    inject: dict[str, object] = field(default_factory=dict)
    # called right after each slider and drag (wid, value, lo, hi): the viewer's right-click
    # "Sweep this value..." (panels/sweep_dialog.py); None: no menu
    on_context: object = None

    def begin_frame(self) -> None:
        self.rects.clear()
        self.values.clear()

    # --- bookkeeping ---

    def _record(self, wid: str, value: object) -> None:
        mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.rects[wid] = (mn.x, mn.y, mx.x, mx.y)
        self.values[wid] = value

    def _injected(self, wid: str):
        return self.inject.pop(wid, None)

    @staticmethod
    def label(text: str, wid: str) -> str:
        return f"{text}##{wid}"

    # --- widgets: each returns (changed, value) like imgui ---

    def slider(self, wid: str, text: str, value: float, lo: float, hi: float,
               fmt: str = "%.3f", log: bool = False) -> tuple[bool, float]:
        flags = imgui.SliderFlags_.always_clamp
        if log:
            flags |= imgui.SliderFlags_.logarithmic
        changed, v = imgui.slider_float(self.label(text, wid), float(value), lo, hi, fmt, flags)
        return self._context(wid, lo, hi, self._float_result(wid, changed, v, value, lo, hi))

    def drag(self, wid: str, text: str, value: float, lo: float, hi: float,
             speed: float = 0.01, fmt: str = "%.3f") -> tuple[bool, float]:
        changed, v = imgui.drag_float(self.label(text, wid), float(value), speed, lo, hi, fmt,
                                      imgui.SliderFlags_.always_clamp)
        return self._context(wid, lo, hi, self._float_result(wid, changed, v, value, lo, hi))

    def _context(self, wid: str, lo: float, hi: float, result: tuple[bool, float]):
        """The item's right-click menu (while it is still the last item), then `result`."""
        if self.on_context is not None:
            self.on_context(wid, result[1], lo, hi)
        return result

    def _float_result(self, wid: str, changed: bool, v: float, value: float, lo: float,
                      hi: float) -> tuple[bool, float]:
        """A test's injected value wins; the result is finite and within [lo, hi]."""
        forced = self._injected(wid)
        if forced is not None:
            changed, v = True, forced
        if not changed:
            self._record(wid, value)
            return False, value
        v = _clamp(_finite(v, float(value)), lo, hi)
        self._record(wid, v)
        return True, v

    def slider_int(self, wid: str, text: str, value: int, lo: int, hi: int) -> tuple[bool, int]:
        changed, v = imgui.slider_int(self.label(text, wid), int(value), lo, hi, "%d",
                                      imgui.SliderFlags_.always_clamp)
        forced = self._injected(wid)
        if forced is not None:
            changed, v = True, int(forced)
        if not changed:
            self._record(wid, value)
            return False, value
        v = int(_clamp(v, lo, hi))
        self._record(wid, v)
        return True, v

    def vec3(self, wid: str, text: str, value: Sequence[float], lo: float, hi: float,
             speed: float = 0.02) -> tuple[bool, tuple[float, float, float]]:
        imgui.text(text)  # above: three numbers need the panel's whole width
        imgui.set_next_item_width(-1)
        changed, v = imgui.drag_float3(f"##{wid}", [float(c) for c in value], speed,
                                       lo, hi, "%.2f", imgui.SliderFlags_.always_clamp)
        forced = self._injected(wid)
        if forced is not None:
            changed, v = True, list(forced)
        if not changed:
            self._record(wid, tuple(value))
            return False, tuple(value)  # type: ignore[return-value]
        out = tuple(_clamp(_finite(c, float(o)), lo, hi) for c, o in zip(v, value, strict=True))
        self._record(wid, out)
        return True, out  # type: ignore[return-value]

    def color(self, wid: str, text: str, value: Sequence[float], hdr: bool = False,
              alpha: bool = True) -> tuple[bool, tuple[float, float, float, float]]:
        """RGBA in [0, 1]; `hdr` lets light colours go above 1 (GL does not clamp them)."""
        flags = imgui.ColorEditFlags_.float
        if hdr:
            flags |= imgui.ColorEditFlags_.hdr
        if not alpha:
            flags |= imgui.ColorEditFlags_.no_alpha
        col = imgui.ImVec4(*(float(c) for c in value))
        imgui.text(text)  # above: the channels need the panel's whole width
        imgui.set_next_item_width(-1)
        changed, out = imgui.color_edit4(f"##{wid}", col, flags)
        v = [out.x, out.y, out.z, out.w]
        forced = self._injected(wid)
        if forced is not None:
            changed, v = True, list(forced)
        if not changed:
            self._record(wid, tuple(value))
            return False, tuple(value)  # type: ignore[return-value]
        hi = 1000.0 if hdr else 1.0
        rgba = tuple(_clamp(_finite(c, float(o)), 0.0, hi) for c, o in zip(v, value, strict=True))
        if not alpha:
            rgba = (*rgba[:3], float(value[3]))
        self._record(wid, rgba)
        return True, rgba  # type: ignore[return-value]

    def checkbox(self, wid: str, text: str, value: bool) -> tuple[bool, bool]:
        changed, v = imgui.checkbox(self.label(text, wid), bool(value))
        forced = self._injected(wid)
        if forced is not None:
            changed, v = True, bool(forced)
        self._record(wid, v)
        return changed, v

    def choice(self, wid: str, text: str, value: str, options: Sequence[str],
               labels: Sequence[str], radio: bool = True) -> tuple[bool, str]:
        """One of `options`, as a row of radio buttons (short lists) or a combo."""
        changed, v = False, value
        if radio:
            imgui.text(text)
            right = imgui.get_cursor_screen_pos().x + imgui.get_content_region_avail().x
            style = imgui.get_style()
            for i, (opt, lab) in enumerate(zip(options, labels, strict=True)):
                if i:
                    # the next button on this line if it fits, else on the next line
                    need = (imgui.calc_text_size(lab).x + imgui.get_frame_height()
                            + style.item_inner_spacing.x + style.item_spacing.x)
                    if imgui.get_item_rect_max().x + need <= right:
                        imgui.same_line()
                if imgui.radio_button(self.label(lab, f"{wid}.{opt}"), value == opt):
                    changed, v = opt != value, opt
                mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
                self.rects[f"{wid}.{opt}"] = (mn.x, mn.y, mx.x, mx.y)
        else:
            index = list(options).index(value) if value in options else 0
            c, i = imgui.combo(self.label(text, wid), index, list(labels))
            if c and options[i] != value:
                changed, v = True, options[i]
        forced = self._injected(wid)
        if forced is not None and forced in options:
            changed, v = forced != value, forced
        self.values[wid] = v
        if not radio:
            self._record(wid, v)
        return changed, v

    def button(self, wid: str, text: str) -> bool:
        pressed = imgui.button(self.label(text, wid))
        if self._injected(wid) is not None:
            pressed = True
        self._record(wid, None)
        return pressed

    def small_button(self, wid: str, text: str) -> bool:
        pressed = imgui.small_button(self.label(text, wid))
        if self._injected(wid) is not None:
            pressed = True
        self._record(wid, None)
        return pressed
