"""The views window: the screenshot toolbar, then the views side by side (gpu, cpu,
difference, fixed function), each with its title, its status line and the inspected pixel
marked. Dragging a view orbits the camera, the wheel zooms, hovering inspects, a click
without dragging pins the pixel.

    scene, actions = draw(ViewsFrame(pc, vs, scene, layout, visible, lesson), rect, title)

`actions` holds "screenshot" when the toolbar's button was pressed, "camera" when a drag or
the wheel moved the camera (the cpu view follows it coarsely). Like the edit panels,
it returns the new Scene (a camera moved) rather than keeping one.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

from imgui_bundle import imgui

from ...core.model import Scene
from ..state import VIEWS, PanelContext, Pixel
from ..views import ORBIT_DEG_PER_PIXEL, SEEN_FROM, legend_colors, orbit, zoom
from . import overlay_menu
from .lesson import ACTIVE
from .overlay_view import OVERLAID_VIEWS

SHOT_SIZES: tuple[tuple[int, int], ...] = ((512, 512), (1024, 1024), (1280, 720),
                                           (1920, 1080), (3840, 2160))


@dataclass
class ViewsFrame:
    """What one frame's views window shows, and what it changed."""

    pc: PanelContext
    vs: object  # app.ui.viewset.ViewSet
    scene: Scene
    layout: object  # app.ui.views.Layout
    visible: list[str]
    lesson: object | None = None
    original: Scene | None = None  # the lesson's own Scene (the A/B split's other half)
    actions: list[str] = field(default_factory=list)

    @property
    def size(self) -> tuple[int, int]:
        return self.layout.render


def draw(f: ViewsFrame, window, title: str) -> tuple[Scene, list[str]]:
    """`window(name, rect, title, flags)` begins the fixed-place window (the viewer's)."""
    flags = imgui.WindowFlags_.no_scrollbar | imgui.WindowFlags_.no_scroll_with_mouse
    overlaid = f.layout.overlaid  # presentation, the big picture: the pictures alone
    if overlaid:
        flags |= imgui.WindowFlags_.no_title_bar
    f.vs.overlays.begin_frame()
    if window("views", f.layout.views, title, flags):
        pos, size = imgui.get_window_pos(), imgui.get_window_size()
        f.pc.w.rects["window.views"] = (pos.x, pos.y, pos.x + size.x, pos.y + size.y)
        iw, ih = f.layout.image
        if not overlaid:
            if f.pc.ui.presentation:  # the folded edit panels, one click (or Tab) away
                panels_button(f)
                imgui.same_line()
            shot_toolbar(f)
        else:  # the pictures centred in their row
            row = len(f.visible) * iw + imgui.get_style().item_spacing.x * (len(f.visible) - 1)
            imgui.set_cursor_pos_x(max((size.x - row) / 2, imgui.get_cursor_pos_x()))
        per_row = f.layout.per_row or len(f.visible)
        # captions wrap in a narrow view; the images of a row stay level under the tallest
        caption_h = 0.0 if overlaid else max(
            imgui.calc_text_size(caption(f, name), False, iw).y for name in f.visible)
        for k, name in enumerate(f.visible):
            if k % per_row:
                imgui.same_line()
            imgui.begin_group()
            view(f, name, iw, ih, caption_h)
            imgui.end_group()
        if overlaid:
            corner_buttons(f, pos, size)
    imgui.end()
    return f.scene, f.actions


def _same_but_camera(f: ViewsFrame, scene: Scene) -> bool:
    """The views show `scene` (up to the fitted camera of a presentation picture)."""
    return replace(f.scene, camera=scene.camera) == scene


def panels_button(f: ViewsFrame) -> None:
    ui = f.pc.ui
    label = ui.tr("panels_show") if ui.panels_folded else ui.tr("panels_hide")
    if f.pc.w.button("views.panels", label + " (Tab)"):
        f.actions.append("fold")


def corner_buttons(f: ViewsFrame, pos, size) -> None:
    """Over the first picture's top right corner, presentation's few buttons (the toolbar
    is not there): the lesson's pictures by number (as the digit keys), the edit panels
    (Tab), the overlays; the big picture's way back."""
    ui = f.pc.ui
    style = imgui.get_style()
    variants = f.lesson.variants if (ui.presentation and f.lesson is not None) else ()
    labels = [str(k + 1) for k in range(len(variants))]
    if ui.big_view is not None:
        labels.append(ui.tr("big_back"))
    if ui.presentation:
        labels.append((ui.tr("panels_show") if ui.panels_folded else ui.tr("panels_hide"))
                      + " (Tab)")
    labels.append(ui.tr("overlays"))
    width = sum(imgui.calc_text_size(t).x + 2 * style.frame_padding.x for t in labels) \
        + style.item_spacing.x * (len(labels) - 1)
    x0, y0, x1, y1 = f.pc.w.rects.get(f"view.{f.visible[0]}", (0, 0, size.x, 0))
    # beside the caption written over the picture's corner, else under it (1280x720's
    # narrow pictures: the buttons ran over 'GPU (GLSL)')
    beside = x0 + imgui.calc_text_size(caption(f, f.visible[0])).x + 2 * style.item_spacing.x
    top = y0 + 6
    if x1 - width - 6 < beside:
        top += imgui.get_frame_height_with_spacing()
    imgui.set_cursor_screen_pos(imgui.ImVec2(max(x1 - width - 6, x0 + 6), top))
    for k, v in enumerate(variants):  # the lesson strip may have scrolled its buttons away
        shown = f.scene is v.scene or f.original is not None and _same_but_camera(f, v.scene)
        if shown:
            imgui.push_style_color(imgui.Col_.button, imgui.ImVec4(*ACTIVE))
        if f.pc.w.button(f"views.variant.{k}", str(k + 1)):
            f.actions.append(("variant", k))
        if shown:
            imgui.pop_style_color()
        if imgui.is_item_hovered():
            imgui.set_tooltip((v.label_en or v.label) if ui.lang == "en" else v.label)
        imgui.same_line()
    if ui.big_view is not None:
        if f.pc.w.button("views.big_back", labels[0]):
            f.actions.append("big")
        imgui.same_line()
    if ui.presentation:
        panels_button(f)
        imgui.same_line()
    overlay_menu.draw(f.pc, f.visible)
    _, note = toolbar_texts(f, x1 - x0 - 12)  # the fixed-function view steps aside: why
    if note:
        tw = imgui.calc_text_size(note).x
        imgui.set_cursor_screen_pos(imgui.ImVec2(x1 - tw - 10, imgui.get_cursor_screen_pos().y))
        imgui.text_colored(imgui.ImVec4(1.0, 0.8, 0.4, 1.0), note)
        mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        f.pc.w.rects["views.fixed_note"] = (mn.x, mn.y, mx.x, mx.y)
        f.pc.w.values["views.fixed_note"] = note
        if imgui.is_item_hovered():
            imgui.set_tooltip(fixed_note_text(f))


def fixed_note_text(f: ViewsFrame) -> str:
    """Why the fixed-function view is not shown, in words."""
    ui = f.pc.ui
    parts = []
    for note in f.vs.fixed_notes(f.scene):
        if note.startswith("fixed_lecture:"):
            parts.append(ui.tr("fixed_lecture") + note.split(":", 1)[1])
        elif note.startswith("error:"):
            parts.append(note.split(":", 1)[1])
        else:
            parts.append(ui.tr(note))
    return ui.tr("view_fixed") + ": " + "; ".join(parts)


def shot_toolbar(f: ViewsFrame) -> None:
    ui, w = f.pc.ui, f.pc.w
    if w.button("shot.take", ui.tr("screenshot")):
        f.actions.append("screenshot")
    imgui.same_line()
    targets = ["window", *[v for v in VIEWS if v != "fixed" or f.vs.fixed]]
    labels = [ui.tr("shot_window"), *[ui.tr(f"view_{v}") for v in targets[1:]]]
    imgui.set_next_item_width(170)
    _, ui.shot_target = w.choice("shot.target", "", ui.shot_target, targets, labels,
                                 radio=False)
    if ui.shot_target != "window":
        imgui.same_line()
        imgui.set_next_item_width(110)
        sizes = list(SHOT_SIZES)
        if f.lesson is not None and tuple(f.lesson.size) not in sizes:
            sizes.insert(0, tuple(f.lesson.size))
        names = [f"{a}x{b}" for a, b in sizes]
        current = tuple(ui.shot_size) if tuple(ui.shot_size) in sizes else sizes[0]
        _, i = imgui.combo(f"{ui.tr('shot_size')}##shot.size", sizes.index(current), names)
        ui.shot_size = sizes[i]
    imgui.same_line()
    overlay_menu.draw(f.pc, f.visible)
    imgui.same_line()
    hint, note = toolbar_texts(f, imgui.get_content_region_avail().x)
    if hint:
        imgui.text_disabled(hint)
    if note:
        # the fixed-function view steps aside: a short note, the reasons on hover
        if hint:
            imgui.same_line()
        imgui.text_colored(imgui.ImVec4(1.0, 0.8, 0.4, 1.0), note)
        mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        w.rects["views.fixed_note"] = (mn.x, mn.y, mx.x, mx.y)
        w.values["views.fixed_note"] = note
        if imgui.is_item_hovered():
            imgui.set_tooltip(fixed_note_text(f) + ("" if hint else "\n" + ui.tr("drag_hint")))


def toolbar_texts(f: ViewsFrame, room: float) -> tuple[str, str]:
    """The drag hint and the fixed-function note that fit in `room` pixels of the
    toolbar: the note in full, then shorter, then the hint left out (the note's tooltip
    says it then). Large fonts at 1280x720 do not fit the full pair."""
    ui = f.pc.ui
    hint = ui.tr("drag_hint")
    if not (ui.views.get("fixed") and f.vs.fixed is not None
            and not f.vs.fixed_applies(f.scene)):
        return hint, ""
    full = ui.tr("view_fixed") + ": " + ui.tr("fixed_not_here") + " (?)"
    short = ui.tr("fixed_short")
    gap = imgui.get_style().item_spacing.x

    def width(*texts: str) -> float:
        return sum(imgui.calc_text_size(t).x for t in texts) + gap * (len(texts) - 1)

    for h, n in ((hint, full), (hint, short), ("", full), ("", short)):
        if width(*(t for t in (h, n) if t)) <= room:
            return h, n
    return "", "(?)"


def caption(f: ViewsFrame, name: str) -> str:
    """A view's title; the cpu view's says when it shows a coarse frame."""
    text = f.pc.ui.tr(f"view_{name}")
    if name == "cpu" and f.vs.cpu_coarse:  # a quarter-resolution frame: the camera moves,
        # or a large render's full frame is on its way
        text += " · " + f.pc.ui.tr("cpu_coarse" if f.vs.moving else "cpu_coarse_edit")
    if name == "gpu" and f.pc.ui.ab_split and f.original is not None:
        text += " · " + f.pc.ui.tr("ab_caption")
    return text


def view(f: ViewsFrame, name: str, iw: float, ih: float, caption_h: float = 0.0) -> None:
    ui, vs = f.pc.ui, f.vs
    title = caption(f, name)
    coarse = name == "cpu" and vs.cpu_coarse
    overlaid = f.layout.overlaid
    f.pc.w.values[f"view.{name}.caption"] = title
    if not overlaid:
        top = imgui.get_cursor_pos_y()
        imgui.push_text_wrap_pos(imgui.get_cursor_pos_x() + iw)
        if coarse:
            imgui.text_colored(imgui.ImVec4(1.0, 0.8, 0.4, 1.0), title)
        else:
            imgui.text(title)
        imgui.pop_text_wrap_pos()
        gap = imgui.get_style().item_spacing.y
        spare = top + caption_h + gap - imgui.get_cursor_pos_y()  # under a shorter caption
        if spare > gap:
            imgui.dummy(imgui.ImVec2(iw, spare - gap))
    pos = imgui.get_cursor_screen_pos()
    p0, p1 = imgui.ImVec2(pos.x, pos.y), imgui.ImVec2(pos.x + iw, pos.y + ih)
    ov = vs.overlays
    gizmo_here = _gizmo_view(f, name, p0, p1)
    aiming = ov.aim(f, name, pos, (iw, ih))  # a spot's aim point held: f.scene follows
    split = name == "gpu" and ui.ab_split and f.original is not None
    if split and not aiming:
        aiming = ov.ab.press(f, pos, (iw, ih))  # the A/B divider held
    if aiming or (gizmo_here and (ov.over or ov.gizmo_using)):
        # the gizmo takes the press: no orbit button under it (ImGuizmo starts a drag only
        # where no imgui item is hovered)
        imgui.dummy(imgui.ImVec2(iw, ih))
    else:
        if overlaid:  # the buttons drawn over the picture (corner_buttons) take the clicks
            imgui.set_next_item_allow_overlap()
        imgui.invisible_button(f"view.{name}", imgui.ImVec2(iw, ih))
        if imgui.is_item_activated():
            picked = ov.pick(f, name, pos, (iw, ih), imgui.get_io().mouse_pos)
            ov.picked = picked is not None  # this press selects a light: it does not orbit
            if ov.picked:
                ui.selected_light = picked
        if imgui.is_item_hovered() and imgui.is_mouse_double_clicked(0):
            f.actions.append(("big", name))  # the view fills the window, or comes back
        view_input(f, name, pos, iw, ih)
    mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
    f.pc.w.rects[f"view.{name}"] = (mn.x, mn.y, mx.x, mx.y)
    dl = imgui.get_window_draw_list()
    has_image = {"gpu": vs.gpu.texture is not None and vs.gpu.renderer is not None,
                 "cpu": vs.cpu.tex.has_image, "diff": vs.diff is not None,
                 "fixed": vs.fixed is not None and vs.fixed.tex.has_image}[name]
    if not has_image:  # an opaque image needs no backdrop (llvmpipe pays for each layer)
        dl.add_rect_filled(p0, p1, imgui.get_color_u32(imgui.ImVec4(0.0, 0.0, 0.0, 1.0)))
    status, overlay = "", None
    if name == "gpu":
        if vs.gpu.texture is not None and vs.gpu.renderer is not None:
            # the framebuffer's row 0 is the bottom: flip it with the uv
            ov.picture(f, name, dl, p0, p1, vs.gpu.texture, True, vs.gpu.draws)
            status = f"{vs.gpu.seconds * 1000:.1f} ms"
        else:
            overlay = ui.tr("unavailable")
            status = ui.tr("error_detail").format(error=vs.gpu.error) if vs.gpu.error else ""
    elif name == "cpu":
        if coarse:  # scaled up with nearest filtering: its pixels show it is coarse
            ov.picture(f, name, dl, p0, p1, vs.coarse.tex.texture, False,
                       ("coarse", id(vs.coarse.shown)))
        elif vs.cpu.tex.has_image:
            ov.picture(f, name, dl, p0, p1, vs.cpu.tex.texture, False, id(vs.cpu.shown))
        r = vs.cpu.shown
        if coarse:
            c = vs.coarse.shown.frame
            status = f"{c.size[0]}x{c.size[1]}, {c.seconds * 1000:.0f} ms"
            if not vs.moving:  # the camera rests: the full image is on its way
                overlay = ui.tr("computing")
        elif r is not None and r.error and r.frame is None:
            overlay, status = ui.tr("unavailable"), ui.tr("error_detail").format(error=r.error)
        elif not vs.cpu.current(f.scene, f.size):
            overlay = ui.tr("computing")
        else:
            status = f"{r.frame.seconds * 1000:.0f} ms"
    elif name == "diff":
        if vs.diff is not None:
            dl.add_image(imgui.ImTextureRef(vs.diff_tex.glo), p0, p1)
        if vs.cpu_coarse:  # never a coarse cpu image against the full gpu one
            overlay = ui.tr("diff_coarse")
        elif not vs.diff_current(f.scene, f.size):
            overlay = ui.tr("waiting_cpu")
    elif name == "fixed":
        if vs.fixed.tex.has_image and not vs.fixed_unavailable:
            ov.picture(f, name, dl, p0, p1, vs.fixed.tex.texture, False, id(vs.fixed.shown))
        r = vs.fixed.shown
        if vs.fixed_unavailable:  # no context on this machine: its sentence in the view's place
            unavailable_text(f, dl, p0, p1, vs.fixed_unavailable)
        elif r is not None and r.frame is None and r.error:
            overlay, status = ui.tr("unavailable"), ui.tr("error_detail").format(error=r.error)
        elif not vs.fixed.current(f.scene, f.size):
            overlay = ui.tr("computing")
        else:
            mode = r.frame.info.get("fixed_mode", "")  # process | worker: where Mesa ran
            status = f"{r.frame.seconds * 1000:.1f} ms · " + (ui.tr(f"fixed_mode_{mode}")
                                                               if mode else "")
    if split and has_image:  # the lesson's own Scene right of the divider
        ov.ab.draw(f, dl, pos, (iw, ih))
    f.scene = ov.draw(f, name, dl, pos, (iw, ih))  # over the picture, never in it
    if gizmo_here:
        f.scene = ov.grab(f, name, dl, pos, (iw, ih))
    p = ui.inspected
    if p is not None:  # the same pixel in every view: where the inspector reads
        mark_pixel(f, dl, pos, iw, ih, p, p.view == name)
    line = imgui.get_text_line_height()
    label_y = pos.y
    if overlaid:  # the caption over the picture's top left corner
        colour = (1.0, 0.8, 0.4, 1.0) if coarse else (1.0, 1.0, 1.0, 1.0)
        f.pc.w.rects[f"view.{name}.caption"] = label(dl, pos.x, pos.y, title, colour)
        label_y = pos.y + line + 8
    if overlay:
        label(dl, pos.x, label_y, overlay, (1.0, 0.85, 0.3, 1.0))
    if overlaid:  # the status (and the difference's scale) over its bottom
        if name == "diff":
            diff_legend_over(f, dl, pos, iw, ih)
        elif status:
            label(dl, pos.x, pos.y + ih - line - 8, status, (0.75, 0.75, 0.75, 1.0))
    elif name == "diff":
        diff_scale(f, iw)
    else:
        imgui.push_text_wrap_pos(imgui.get_cursor_pos_x() + iw)
        imgui.text_disabled(status or " ")
        imgui.pop_text_wrap_pos()


def label(dl, x: float, y: float, text: str, colour) -> tuple[float, float, float, float]:
    """A line of text on a dark box, over a picture; the box's rectangle."""
    pad = 4
    x1 = x + imgui.calc_text_size(text).x + 2 * pad
    y1 = y + imgui.get_text_line_height() + 2 * pad
    dl.add_rect_filled(imgui.ImVec2(x, y), imgui.ImVec2(x1, y1),
                       imgui.get_color_u32(imgui.ImVec4(0.0, 0.0, 0.0, 0.7)))
    dl.add_text(imgui.ImVec2(x + pad, y + pad), imgui.get_color_u32(imgui.ImVec4(*colour)),
                text)
    return (x, y, x1, y1)


def _gizmo_view(f: ViewsFrame, name: str, p0, p1) -> bool:
    """Whether the selected light's gizmo is drawn over view `name` this frame: a view
    whose lights are shown and the mouse is in (or where a drag holds it)."""
    ui, ov = f.pc.ui, f.vs.overlays
    with_lights = [v for v in f.visible if "lights" in ui.overlays.get(v, set())
                   and v in OVERLAID_VIEWS]
    if name not in with_lights:
        return False
    if ov.gizmo_using:
        return ov.gizmo_view == name
    # only under the mouse: a picture nobody points at shows the glyphs alone
    return imgui.is_mouse_hovering_rect(p0, p1) and imgui.is_window_hovered()


def unavailable_text(f: ViewsFrame, dl, p0, p1, sentence: str) -> None:
    """Why a view cannot be drawn on this machine (app/contexts.py's sentence), wrapped
    inside the view's black rectangle and clipped to it."""
    pad = 8
    font, size = imgui.get_font(), imgui.get_font_size()
    wrap, clip = p1.x - p0.x - 2 * pad, imgui.ImVec4(p0.x, p0.y, p1.x, p1.y)
    y = p0.y + pad
    # the why in the viewer's language, then the contexts' own sentence (the command line's,
    # in English) as the details for whoever sets the machine up
    for text, colour in ((f.pc.ui.tr("unavailable"), (1.0, 0.85, 0.3, 1.0)),
                         (f.pc.ui.tr("fixed_no_context"), (0.9, 0.9, 0.9, 1.0)),
                         (sentence, (0.62, 0.62, 0.62, 1.0))):
        dl.add_text(font, size, imgui.ImVec2(p0.x + pad, y),
                    imgui.get_color_u32(imgui.ImVec4(*colour)), text, wrap, clip)
        y += imgui.calc_text_size(text, False, wrap).y + 0.5 * size
    f.pc.w.values["view.fixed.unavailable"] = sentence
    f.pc.w.values["view.fixed.unavailable_why"] = f.pc.ui.tr("fixed_no_context")


def mark_pixel(f: ViewsFrame, dl, pos, iw, ih, p: Pixel, pointed: bool) -> None:
    rw, rh = f.size
    cx = pos.x + (p.x + 0.5) * iw / rw
    cy = pos.y + (p.y + 0.5) * ih / rh
    alpha = 0.9 if pointed else 0.55
    col = imgui.get_color_u32(imgui.ImVec4(0.2, 1.0, 0.4, alpha))
    dl.add_circle(imgui.ImVec2(cx, cy), max(5.0, 0.5 * iw / rw), col, 12, 1.5)


def diff_scale(f: ViewsFrame, iw: float) -> None:
    """The heat map's legend, from the colour scale's own rule (metrics.diff_colors): the two
    greys of 0 and 1/255, then the ramp from 2/255 to the scale's top; under it what the
    greys mean, and the numbers."""
    ui, vs = f.pc.ui, f.vs
    scale = vs.diff.scale if vs.diff is not None else 4
    pos = imgui.get_cursor_screen_pos()
    dl = imgui.get_window_draw_list()
    bar_h = 8.0
    g0, g1, stops = legend_colors(scale)
    cell = max(min(iw * 0.08, 28.0), 10.0)  # each grey's patch
    ramp_x, ramp_w = pos.x + 2 * cell + 4, iw - 2 * cell - 4

    def col(rgb):
        return imgui.get_color_u32(imgui.ImVec4(*rgb, 1.0))

    for k, g in enumerate((g0, g1)):
        x = pos.x + k * cell
        dl.add_rect_filled(imgui.ImVec2(x, pos.y), imgui.ImVec2(x + cell - 1, pos.y + bar_h),
                           col(g))
        dl.add_rect(imgui.ImVec2(x, pos.y), imgui.ImVec2(x + cell - 1, pos.y + bar_h),
                    col((0.45, 0.45, 0.45)))
    for (a, ca), (b, cb) in zip(stops, stops[1:], strict=False):
        dl.add_rect_filled_multi_color(imgui.ImVec2(ramp_x + a * ramp_w, pos.y),
                                       imgui.ImVec2(ramp_x + b * ramp_w, pos.y + bar_h),
                                       col(ca), col(cb), col(cb), col(ca))
    imgui.dummy(imgui.ImVec2(iw, bar_h))
    if imgui.is_item_hovered():
        imgui.set_tooltip(ui.tr("diff_legend_help", seen=SEEN_FROM))
    # the numbers under the bar: 0 and 1 under the greys, 2, the middle and the top
    y = imgui.get_cursor_screen_pos().y
    grey = imgui.get_color_u32(imgui.Col_.text_disabled)
    marks = [(pos.x + cell / 2, "0"), (pos.x + 1.5 * cell, "1"), (ramp_x, str(SEEN_FROM)),
             (ramp_x + ramp_w / 2, f"{(SEEN_FROM + scale) // 2}"),
             (ramp_x + ramp_w, f"{scale}/255")]
    for x, text in marks:
        tw = imgui.calc_text_size(text).x
        x = min(max(x - tw / 2, pos.x), pos.x + iw - tw)
        dl.add_text(imgui.ImVec2(x, y), grey, text)
    imgui.dummy(imgui.ImVec2(iw, imgui.get_text_line_height()))
    imgui.push_text_wrap_pos(imgui.get_cursor_pos_x() + iw)
    imgui.text_disabled(ui.tr("diff_legend", seen=SEEN_FROM))
    if vs.diff is not None and vs.diff_current(f.scene, f.size):
        imgui.text_disabled(ui.tr("diff_max", max=vs.diff.max,
                                  share=f"{vs.diff.share_over_2:.2f}"))
    else:
        imgui.text_disabled(" ")
    imgui.pop_text_wrap_pos()


def view_input(f: ViewsFrame, name: str, mn, iw: float, ih: float) -> None:
    """Drag: orbit; wheel: zoom; hover: inspect; click without dragging: pin."""
    ui = f.pc.ui
    io = imgui.get_io()
    rw, rh = f.size
    if imgui.is_item_activated():
        ui.drag_start = (io.mouse_pos.x, io.mouse_pos.y)
    if imgui.is_item_active() and not f.vs.overlays.picked:
        d = io.mouse_delta
        if d.x or d.y:
            cam = orbit(f.scene.camera, -d.x * ORBIT_DEG_PER_PIXEL, d.y * ORBIT_DEG_PER_PIXEL)
            f.scene = replace(f.scene, camera=cam)
            f.actions.append("camera")
    if imgui.is_item_hovered():
        if io.mouse_wheel:
            f.scene = replace(f.scene, camera=zoom(f.scene.camera, io.mouse_wheel))
            f.actions.append("camera")
        x = int((io.mouse_pos.x - mn.x) / iw * rw)
        y = int((io.mouse_pos.y - mn.y) / ih * rh)
        if 0 <= x < rw and 0 <= y < rh:
            ui.hover = Pixel(name, x, y)
    if imgui.is_item_deactivated():
        f.vs.overlays.picked = False
    if imgui.is_item_deactivated() and ui.drag_start is not None:
        sx, sy = ui.drag_start
        if abs(io.mouse_pos.x - sx) + abs(io.mouse_pos.y - sy) < 3 and ui.hover:
            ui.pinned = Pixel(ui.hover.view, ui.hover.x, ui.hover.y)
        ui.drag_start = None


def diff_legend_over(f: ViewsFrame, dl, pos, iw: float, ih: float) -> None:
    """The difference's scale drawn over the bottom of its picture (presentation, the big
    picture): the same bar and words as under it in the normal layout."""
    line = imgui.get_text_line_height()
    h = 8.0 + 3 * line + 20
    y = pos.y + ih - h
    dl.add_rect_filled(imgui.ImVec2(pos.x, y), imgui.ImVec2(pos.x + iw, pos.y + ih),
                       imgui.get_color_u32(imgui.ImVec4(0.0, 0.0, 0.0, 0.7)))
    keep = imgui.get_cursor_screen_pos()
    imgui.set_cursor_screen_pos(imgui.ImVec2(pos.x + 6, y + 4))
    imgui.begin_group()
    diff_scale(f, iw - 12)
    imgui.end_group()
    imgui.set_cursor_screen_pos(keep)
    imgui.dummy(imgui.ImVec2(0, 0))  # imgui asks for an item after a cursor moved back
