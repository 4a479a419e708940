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

    # --- fitting a narrow column (640x480): labels wrap instead of being cut ---

    @staticmethod
    def side_label(text: str, wid: str) -> str:
        """The label for the next slider or combo: beside it where it fits in the room its
        item width leaves, else wrapped above it and the item the column's whole width."""
        style = imgui.get_style()
        room = (imgui.get_content_region_avail().x - imgui.calc_item_width()
                - style.item_inner_spacing.x)
        if not text or imgui.calc_text_size(text).x <= room:
            return f"{text}##{wid}"
        wrapped_text(text)
        imgui.set_next_item_width(-1)
        return f"##{wid}"

    @staticmethod
    def fits_beside(text: str, extra: float = 0.0) -> bool:
        """A button or radio labelled `text` (plus `extra` pixels) fits on this line after
        the last item: then imgui.same_line() before it, else it starts a line."""
        style = imgui.get_style()
        # after an item the cursor is at the next line's start: avail reaches the edge
        right = imgui.get_cursor_screen_pos().x + imgui.get_content_region_avail().x
        need = (style.item_spacing.x + imgui.calc_text_size(text).x
                + 2 * style.frame_padding.x + extra)
        return imgui.get_item_rect_max().x + need <= right

    # --- widgets: each returns (changed, value) like imgui ---

    def slider(self, wid: str, text: str, value: float, lo: float, hi: float,
               fmt: str = "%.3f", log: bool = False) -> tuple[bool, float]:
        flags = imgui.SliderFlags_.always_clamp
        if log:
            flags |= imgui.SliderFlags_.logarithmic
        changed, v = imgui.slider_float(self.side_label(text, wid), float(value), lo, hi, fmt,
                                        flags)
        return self._context(wid, lo, hi, self._float_result(wid, changed, v, value, lo, hi))

    def drag(self, wid: str, text: str, value: float, lo: float, hi: float,
             speed: float = 0.01, fmt: str = "%.3f") -> tuple[bool, float]:
        changed, v = imgui.drag_float(self.side_label(text, wid), float(value), speed, lo, hi, fmt,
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
        changed, v = imgui.slider_int(self.side_label(text, wid), int(value), lo, hi, "%d",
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
        wrapped_text(text)  # above: three numbers need the panel's whole width
        imgui.set_next_item_width(-1)
        changed, v = imgui.drag_float3(f"##{wid}", [float(c) for c in value], speed,
                                       lo, hi, "%.2f", imgui.SliderFlags_.always_clamp)
        forced = self._injected(wid)
        if forced is not None:
            changed, v = True, list(forced)
        if not changed:
            self._record(wid, tuple(value))
            return self._context(wid, lo, hi, (False, tuple(value)))  # type: ignore
        out = tuple(_clamp(_finite(c, float(o)), lo, hi) for c, o in zip(v, value, strict=True))
        self._record(wid, out)
        return self._context(wid, lo, hi, (True, out))  # type: ignore[return-value]

    def color(self, wid: str, text: str, value: Sequence[float], hdr: bool = False,
              alpha: bool = True) -> tuple[bool, tuple[float, float, float, float]]:
        """RGBA in [0, 1]; `hdr` lets light colours go above 1 (GL does not clamp them)."""
        flags = imgui.ColorEditFlags_.float
        if hdr:
            flags |= imgui.ColorEditFlags_.hdr
        if not alpha:
            flags |= imgui.ColorEditFlags_.no_alpha
        col = imgui.ImVec4(*(float(c) for c in value))
        wrapped_text(text)  # above: the channels need the panel's whole width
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
        style = imgui.get_style()
        room = (imgui.get_content_region_avail().x - imgui.get_frame_height()
                - style.item_inner_spacing.x)
        if imgui.calc_text_size(text).x <= room:
            changed, v = imgui.checkbox(self.label(text, wid), bool(value))
        else:  # a long label wraps beside the box, and a click on it toggles as imgui's
            imgui.begin_group()
            changed, v = imgui.checkbox(f"##{wid}", bool(value))
            imgui.same_line(0, style.item_inner_spacing.x)
            wrapped_text(text)
            if imgui.is_item_clicked():
                changed, v = True, not bool(value)
            imgui.end_group()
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
            wrapped_text(text)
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
            c, i = imgui.combo(self.side_label(text, wid), index, list(labels))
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
        pad = 2 * imgui.get_style().frame_padding.x
        pressed = imgui.button(self.label(wrap_words(text, imgui.get_content_region_avail().x
                                                     - pad), wid))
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


def wrap_words(text: str, width: float) -> str:
    """`text` with line breaks between words so that no line is wider than `width` (for a
    button's label: imgui buttons do not wrap; a single longer word stays whole)."""
    if imgui.calc_text_size(text).x <= width:
        return text
    lines: list[str] = []
    for word in text.split(" "):
        if lines and imgui.calc_text_size(lines[-1] + " " + word).x <= width:
            lines[-1] += " " + word
        else:
            lines.append(word)
    return "\n".join(lines)


def heading(text: str) -> None:
    """imgui's separator with a title where the title fits on one line, else a plain
    separator and the title wrapped under it (a formula in a heading: 640x480)."""
    style = imgui.get_style()
    need = imgui.calc_text_size(text).x + 2 * style.separator_text_padding.x + 16.0
    if need <= imgui.get_content_region_avail().x:
        imgui.separator_text(text)
    else:
        imgui.separator()
        wrapped_text(text)


def wrapped_text(text: str) -> None:
    """Text wrapped at the column's right edge (where imgui.text would be cut)."""
    imgui.push_text_wrap_pos(0.0)
    imgui.text_unformatted(text)
    imgui.pop_text_wrap_pos()


def wrapped_tree_node(text: str, wid: str) -> tuple[bool, Rect]:
    """A tree node whose label wraps: the arrow with no label, the text beside it (a click
    on the text toggles the node as a click on the label would)."""
    opened = imgui.tree_node_ex(f"##{wid}", imgui.TreeNodeFlags_.no_tree_push_on_open)
    mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    rect = (mn.x, mn.y, mx.x, mx.y)
    imgui.same_line(0, 0)
    wrapped_text(text)
    if imgui.is_item_clicked():
        imgui.get_state_storage().set_bool(imgui.get_id(f"##{wid}"), not opened)
    if opened:
        imgui.tree_push(wid)
    return opened, rect


def fixed_window(name: str, rect, title: str | None = None, flags: int = 0) -> bool:
    """Begin a window at `rect` (x, y, w, h) that the user cannot move, resize or fold: the
    viewer's windows tile the screen. imgui.end() follows, whatever this returns."""
    x, y, w, h = rect
    imgui.set_next_window_pos(imgui.ImVec2(x, y))
    imgui.set_next_window_size(imgui.ImVec2(w, h))
    f = (imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize
         | imgui.WindowFlags_.no_collapse | imgui.WindowFlags_.no_saved_settings | flags)
    expanded, _ = imgui.begin(f"{title or name}###{name}", None, f)
    return expanded
