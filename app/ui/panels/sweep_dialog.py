"""The viewer's "Sweep this value...": every numeric slider's right-click menu (and a
vector's: one of its components) opens a small dialog (from, to, frames, lin/log, the size
and the renderer, format, label) that writes the animation next to the screenshots,
through the same code as `argitasuna sweep` (app.sweep, app.sweep_write).

Hooks (the viewer's, two lines):
    Widgets.slider / Widgets.drag, after the imgui call:
        if self.on_context is not None: self.on_context(wid, value, lo, hi)
    ViewerApp, once:      self.widgets.on_context = self.sweep_dialog.context_menu
    ViewerApp._gui, each frame, after the panels:
        self.sweep_dialog.draw(self.widgets, self.scene, self.ui, self.lesson, self.say)

Only sliders whose value is a lesson key path get the menu item (`key_path`); the file is
rendered in a worker thread (by the cpu renderer unless the dialog says gpu or fixed, each
in a context of its own: the viewer's GL context belongs to the main thread), so the window
keeps drawing while it is written.
"""

from __future__ import annotations

import concurrent.futures
import re
from dataclasses import dataclass, replace
from pathlib import Path

from imgui_bundle import imgui

from ...core.model import Scene
from ...renderers import RENDERERS
from ...sweep import SweepSet, make_sweep, parse_key_path
from ...sweep_write import export_sweep
from ..state import tr

FORMATS = ("gif", "png", "webp", "sheet")  # .png: animated PNG; sheet: one PNG contact sheet
_LIGHT = re.compile(r"light(\d+)\.(spot_exponent|spot_cutoff|constant_attenuation|"
                    r"linear_attenuation|quadratic_attenuation)")
_LIGHT_VECTOR = re.compile(r"light(\d+)\.(position|direction|spot_direction)")
COMPONENTS = ("x", "y", "z")
SIZES: tuple[tuple[int, int], ...] = ((320, 256), (512, 512), (1024, 1024), (1280, 720),
                                      (1920, 1080))
_FOG = re.compile(r"fog\.(density|start|end)")
MAX_TRIES = 10000
POPUP = "###sweep_dialog"  # the id; the title goes before the ###


def key_path(wid: str, scene: Scene, selected_object: int = 0, edit_back: bool = False,
             component: int = 0) -> str | None:
    """The lesson key path a slider's widget id edits (a vector's: its `component`), or
    None where the scene has no such value (a light it lacks, no fog)."""
    i = min(max(selected_object, 0), len(scene.objects) - 1)
    if wid == "material.shininess":
        obj = scene.objects[i]
        back = edit_back and scene.light_model.two_side and obj.back_material is not None
        return f"objects[{i}].{'back_material' if back else 'material'}.shininess"
    if wid == "blend.alpha":  # A_s: the diffuse colour's alpha, or glColor's under
        obj = scene.objects[i]  # colour material (as the blend panel edits it)
        lit = scene.lighting and obj.color_material is None
        return f"objects[{i}].{'material.diffuse' if lit else 'color'}[3]"
    m = _LIGHT_VECTOR.fullmatch(wid)
    if m and int(m.group(1)) < len(scene.lights) and 0 <= component < 3:
        return f"lights[{m.group(1)}].{m.group(2)}[{component}]"
    m = _LIGHT.fullmatch(wid)
    if m and int(m.group(1)) < len(scene.lights):
        return f"lights[{m.group(1)}].{m.group(2)}"
    m = _FOG.fullmatch(wid)
    if m and scene.fog is not None:
        return f"fog.{m.group(1)}"
    return None


@dataclass(frozen=True)
class SweepRequest:
    """What the dialog asks for."""

    key: str
    start: float
    end: float
    frames: int = 16
    spacing: str = "lin"
    fmt: str = "gif"
    label: bool = True
    size: tuple[int, int] = (320, 256)
    renderer: str = "cpu"
    component: int = 0  # a vector's component (its key path says which)


def free_path(folder: Path, stem: str, ext: str) -> Path:
    """The first `<stem>-NNN<ext>` in `folder` that does not exist yet."""
    for n in range(1, MAX_TRIES + 1):
        p = Path(folder) / f"{stem}-{n:03d}{ext}"
        if not p.exists():
            return p
    raise FileExistsError(f"{folder}: no free name for {stem}-NNN{ext}")


def default_end(value: float, lo: float, hi: float) -> float:
    """Where the dialog's sweep ends at first: twice the slider's value, so the value shown
    is the middle frame (a fog density of 0.12 sweeps 0 .. 0.24, not the slider's 0 .. 100)."""
    return min(hi, 2 * value - lo) if value > lo else hi


def sheet_grid(frames: int) -> tuple[int, int]:
    """Columns and rows for a sheet of `frames` cells: about 4 wide, never more rows
    than needed."""
    cols = min(frames, 4)
    return cols, -(-frames // cols)


def write_request(req: SweepRequest, scene: Scene, folder: Path, stem: str,
                  size: tuple[int, int] | None = None, lang: str = "eu",
                  lesson_name: str | None = None) -> Path:
    """Validate, render and write `req` for `scene` under a new numbered name in `folder`
    (never replacing a file). LessonError / SweepError for a value the loader refuses."""
    s = SweepSet(req.key, parse_key_path(req.key), req.start, req.end, req.spacing)
    sweep = make_sweep(scene, [s], req.frames, lesson_name or "<viewer>")
    ext = ".png" if req.fmt == "sheet" else f".{req.fmt}"
    sheet = sheet_grid(req.frames) if req.fmt == "sheet" else None
    size = tuple(size or req.size)
    for _ in range(MAX_TRIES):
        out = free_path(folder, f"{stem}-sweep", ext)
        try:
            export_sweep(sweep, out, renderer=req.renderer, size=size, label=req.label,
                         lang=lang,
                         sheet=sheet, about={"lesson": lesson_name}, overwrite=False)
            return out
        except FileExistsError:  # another writer took the name meanwhile: the next one
            continue
    raise FileExistsError(f"{folder}: no free name for {stem}-sweep-NNN{ext}")


class SweepDialog:
    """The right-click menu item and the dialog; one per viewer."""

    def __init__(self) -> None:
        self.request: SweepRequest | None = None  # the dialog's fields while it is open
        self.lo, self.hi = 0.0, 1.0
        self.lang = "eu"
        self.future: concurrent.futures.Future | None = None
        self.error = ""
        self.written: Path | None = None
        self._close = False
        self._pending: tuple | None = None  # (wid, value, lo, hi): a vector's value a tuple
        self.menu_rect: tuple[float, float, float, float] | None = None
        self.wid = ""  # the slider the dialog is for
        self.vector: tuple | None = None  # its components, when it is a vector
        self._pool = concurrent.futures.ThreadPoolExecutor(1, thread_name_prefix="argitasuna-sweep")

    # -- the hook on each slider

    def context_menu(self, wid: str, value: float, lo: float, hi: float) -> None:
        """Call right after a slider: its right-click menu, with "Sweep this value..."."""


        if wid.startswith("sweep."):  # the dialog's own fields
            return
        if imgui.begin_popup_context_item(f"ctx##{wid}"):
            clicked = imgui.menu_item(tr("sweep_value", self.lang), "", False)[0]
            mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            self.menu_rect = (mn.x, mn.y, mx.x, mx.y)  # where tests click it
            if clicked:
                self.open(wid, value, lo, hi)
            imgui.end_popup()

    def open(self, wid: str, value, lo: float, hi: float) -> None:
        """What the menu item does (tests call it directly); `value` a number, or a
        vector's components."""
        v = tuple(float(c) for c in value) if isinstance(value, tuple | list) else float(value)
        self._pending = (wid, v, float(lo), float(hi))

    # -- the dialog, each frame

    def _finish(self, say) -> None:
        """Collect the worker's result: the path (the dialog closes) or the error line."""
        if self.future is None or not self.future.done():
            return
        try:
            self.written = self.future.result()
            if say is not None:
                say(tr("sweep_written", self.lang, path=str(self.written)))
            self._close = True
        except Exception as e:  # noqa: BLE001  (the loader's one line, shown in the dialog)
            self.error = str(e)
        self.future = None

    def draw(self, w, scene: Scene, ui, lesson=None, say=None) -> None:
        self.lang = ui.lang
        if self._pending is not None:
            wid, value, lo, hi = self._pending
            self._pending = None
            self.wid, self.vector = wid, value if isinstance(value, tuple) else None
            first = value[0] if isinstance(value, tuple) else value
            key = key_path(wid, scene, ui.selected_object, getattr(ui, "edit_back", False))
            if key is not None and self.future is None:
                size = tuple(lesson.size) if lesson is not None else SIZES[1]
                if self.vector is not None:  # a component swept about its value
                    start, end = first - (hi - lo) / 10, first + (hi - lo) / 10
                    start, end = max(start, lo), min(end, hi)
                else:
                    start, end = lo, default_end(first, lo, hi)
                self.request = SweepRequest(key, start, end, size=size)
                self.lo, self.hi = lo, hi
                self.error, self._close = "", False
                imgui.open_popup(POPUP)
        self._finish(say)
        if self.request is None:
            return
        opened = imgui.begin_popup_modal(tr("sweep_value", ui.lang) + POPUP, None,
                                         imgui.WindowFlags_.always_auto_resize)
        if not (opened[0] if isinstance(opened, tuple) else opened):
            self.request = None  # closed by imgui (Escape)
            return
        if self._close:
            self.request = None
            imgui.close_current_popup()
            imgui.end_popup()
            return
        r, lang = self.request, ui.lang
        imgui.text(r.key)
        if self.vector is not None:  # which of the vector's components
            _, c = w.choice("sweep.component", tr("sweep_component", lang),
                            COMPONENTS[r.component], COMPONENTS, COMPONENTS)
            k = COMPONENTS.index(c)
            if k != r.component:
                key = key_path(self.wid, scene, ui.selected_object,
                               getattr(ui, "edit_back", False), k)
                v = self.vector[k]
                span = (self.hi - self.lo) / 10
                r = replace(r, key=key or r.key, component=k,
                            start=max(v - span, self.lo), end=min(v + span, self.hi))
        _, start = w.drag("sweep.from", tr("sweep_from", lang), r.start, self.lo, self.hi)
        _, end = w.drag("sweep.to", tr("sweep_to", lang), r.end, self.lo, self.hi)
        _, frames = w.slider_int("sweep.frames", tr("sweep_frames", lang), r.frames, 2, 64)
        _, spacing = w.choice("sweep.spacing", tr("sweep_spacing", lang), r.spacing,
                              ("lin", "log"), ("lin", "log"))
        _, fmt = w.choice("sweep.format", tr("sweep_format", lang), r.fmt, FORMATS,
                          ("GIF", "APNG", "WebP", tr("sweep_sheet", lang)))
        _, label = w.checkbox("sweep.label", tr("sweep_label", lang), r.label)
        sizes = list(SIZES) if r.size in SIZES else [r.size, *SIZES]  # the lesson's first
        _, size_name = w.choice("sweep.size", tr("sweep_size", lang), f"{r.size[0]}x{r.size[1]}",
                                [f"{a}x{b}" for a, b in sizes],
                                [f"{a}x{b}" for a, b in sizes], radio=False)
        size = tuple(int(v) for v in size_name.split("x"))
        _, renderer = w.choice("sweep.renderer", tr("sweep_renderer", lang), r.renderer,
                               RENDERERS, [tr(f"view_{k}", lang) for k in RENDERERS])
        self.request = r = replace(r, start=start, end=end, frames=frames, spacing=spacing,
                                   fmt=fmt, label=label, size=size, renderer=renderer)
        if self.error:
            imgui.push_text_wrap_pos(imgui.get_font_size() * 30)
            imgui.text_colored(imgui.ImVec4(1.0, 0.45, 0.4, 1.0), self.error)
            imgui.pop_text_wrap_pos()
        if self.future is not None:
            imgui.text(tr("saving", lang))
        elif w.button("sweep.write", tr("sweep_write", lang)):
            self.error = ""
            stem = lesson.slug if lesson is not None else "argitasuna"
            name = lesson.path.name if lesson is not None else None
            self.future = self._pool.submit(write_request, r, scene, Path(ui.shot_dir), stem,
                                            r.size, lang, name)
        imgui.same_line()
        if w.button("sweep.cancel", tr("sweep_cancel", lang)):
            self.request = None
            imgui.close_current_popup()
        imgui.end_popup()

    def close(self) -> None:
        self._pool.shutdown(wait=True)
