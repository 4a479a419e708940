"""A/B: the gpu view split in two, the edited Scene on the left of a divider and the
lesson's own Scene on its right, at the same size and through the same camera (the halves
line up, so a student sees what their change did and nothing else); drag the divider.

    ab = ABSplit(ctx, retired)
    ab.draw(f, dl, pos, (iw, ih))     after the gpu view's picture, when ui.ab_split
    ab.held                           the divider is being dragged (no orbit meanwhile)

The right half is a second gpu render of `lesson scene with the view's camera`, drawn only
when that changes; the left half is the gpu view's own picture, untouched.
"""

from __future__ import annotations

from dataclasses import replace

from imgui_bundle import imgui

from ..views import GpuView

GRAB = 8.0  # screen pixels either side of the divider that a press grabs


class ABSplit:
    def __init__(self, ctx, retired=None):
        self._ctx, self._retired = ctx, retired
        self.view: GpuView | None = None  # made when first asked for
        self.held = False

    def other(self, f):
        """The lesson's own Scene as the view shows it: its camera is the view's."""
        if f.original is None:
            return None
        return replace(f.original, camera=f.scene.camera)

    def divider_x(self, f, view: str, pos, image) -> float | None:
        """Where the divider is on screen over view `view`; None when it is not split."""
        if view != "gpu" or not f.pc.ui.ab_split or f.original is None:
            return None
        return pos.x + f.pc.ui.ab_divider * image[0]

    def press(self, f, pos, image) -> bool:
        """A press on the divider grabs it; while held it follows the mouse. True while
        held (the view's orbit stays out of it)."""
        ui = f.pc.ui
        io = imgui.get_io()
        iw, _ = image
        x = pos.x + ui.ab_divider * iw
        if not self.held:
            p = io.mouse_pos
            inside = pos.y <= p.y <= pos.y + image[1]
            if imgui.is_mouse_clicked(0) and imgui.is_window_hovered() and inside \
                    and abs(p.x - x) <= GRAB:
                self.held = True
            else:
                return False
        if not io.mouse_down[0]:
            self.held = False
            return False
        ui.ab_divider = min(max((io.mouse_pos.x - pos.x) / max(iw, 1.0), 0.0), 1.0)
        return True

    def draw(self, f, dl, pos, image) -> None:
        ui = f.pc.ui
        other = self.other(f)
        if other is None:
            return
        if self.view is None:
            self.view = GpuView(self._ctx, self._retired)
        self.view.draw(other, f.size)
        if self.view.texture is None:
            return
        iw, ih = image
        d = ui.ab_divider
        x = pos.x + d * iw
        # the lesson's half: the same picture's right part (the framebuffer's row 0 is the
        # bottom: flipped with the uv, as the gpu view is)
        dl.add_image(imgui.ImTextureRef(self.view.texture.glo), imgui.ImVec2(x, pos.y),
                     imgui.ImVec2(pos.x + iw, pos.y + ih), imgui.ImVec2(d, 1),
                     imgui.ImVec2(1, 0))
        white = imgui.get_color_u32(imgui.ImVec4(1.0, 1.0, 1.0, 0.95))
        dark = imgui.get_color_u32(imgui.ImVec4(0.0, 0.0, 0.0, 0.7))
        dl.add_line(imgui.ImVec2(x, pos.y), imgui.ImVec2(x, pos.y + ih), dark, 4.0)
        dl.add_line(imgui.ImVec2(x, pos.y), imgui.ImVec2(x, pos.y + ih), white, 2.0)
        mid = pos.y + ih / 2
        dl.add_circle_filled(imgui.ImVec2(x, mid), 9.0, dark, 16)
        dl.add_circle(imgui.ImVec2(x, mid), 9.0, white, 16, 2.0)
        dl.add_text(imgui.ImVec2(x - 5, mid - imgui.get_text_line_height() / 2), white, "↔")
        line = imgui.get_text_line_height()
        y = pos.y + ih - line - 10
        for text, left in ((ui.tr("ab_edited"), True), (ui.tr("ab_lesson"), False)):
            w = imgui.calc_text_size(text).x + 8
            tx = x - w - 6 if left else x + 6
            dl.add_rect_filled(imgui.ImVec2(tx, y), imgui.ImVec2(tx + w, y + line + 6), dark)
            dl.add_text(imgui.ImVec2(tx + 4, y + 3), white, text)
        f.pc.w.rects["view.gpu.divider"] = (x - GRAB, pos.y, x + GRAB, pos.y + ih)

    def release(self) -> None:
        if self.view is not None:
            self.view.release()
            self.view = None
