"""The viewer: a pyglet window (OpenGL 3.3 core, moderngl) with Dear ImGui panels.

    run_viewer(target, presentation)        what `argitasuna [LESSON | SHOT.png]` calls
    ViewerApp(headless=True).step()         one frame, for tests and benchmarks
    app.do("next")                          what a key, a menu item or a button asks for

One frame (`step`):
  1. pyglet's events: imgui's input; a key in the action table (app/ui/actions.py) runs its
     action (`do`)
  2. finished cpu / fixed frames from their worker threads go into their textures, and
     the exercise box's pictures, records and judgements (app/ui/exercise.py)
  3. imgui builds the panels; a panel returns a new Scene when the user edits it
  4. a changed Scene goes to the workers at once (and to the exercise's judge when the
     lesson has an exercise), and the gpu view redraws it now, so the edit is in the gpu
     view of this very frame and in the others when they are done
  5. imgui draws; a window screenshot is read back here

The lessons, the Scene on screen and its edits are the `LessonSession` (app/ui/session.py),
which knows nothing of the window; the views are the `ViewSet` (app/ui/viewset.py); the UI
state (open panels, language, ...) is `UiState`. Input handling is imgui-bundle's
`PygletMixin`; drawing is imgui-bundle's compiled OpenGL 3 renderer (TECH-NOTES.md).
"""

from __future__ import annotations

import concurrent.futures
import os
import signal
import sys
import threading
import time
from importlib import metadata
from pathlib import Path

import moderngl
import numpy as np
from imgui_bundle import imgui

from ..analysis.accuracy import label, with_point
from ..contexts import NoContextError, describe_window, viewer_refusal
from . import actions, clipboard, layouts, view_actions
from . import config as cfg
from .accuracy_worker import AccuracyRunner
from .files import Files
from .heap import HeapTrimmer
from .hot_exit import SessionFile, session_path
from .imgui_window import ImguiWindow
from .pacing import FramePacer
from .panels import edit_column, info, menu, views_window
from .panels import help as help_panel
from .panels.accuracy import AccuracyPanel
from .panels.file_dialog import FileDialog, open_folder
from .panels.formula import FormulaText
from .panels.glcode import GlCode
from .panels.lesson import LessonPicture, lesson_title
from .panels.markdown import Markdown
from .panels.sweep_dialog import SweepDialog
from .panels.widgets import Widgets, fixed_window
from .session import LessonSession, TargetError
from .state import (
    LESSONS_DIR,
    VIEWS,
    LessonDeck,
    PanelContext,
    UiState,
    both,
    panels_for,
    rescaled,
)
from .viewset import ViewSet

__all__ = ["TargetError", "ViewerApp", "run_viewer", "wait_cpu", "wait_fixed", "wait_for_work"]

DEFAULT_WINDOW = (1280, 720)
PRESENTATION_FONT_SCALE = 1.5
# the actions that change the lesson: with a text field being typed in, it is committed in
# its own lesson first (the page turns in the next frame)
LESSON_CHANGES = ("next", "prev", "goto")


def _import_pyglet(headless: bool):
    """pyglet, headless (EGL, no X) when asked. The option must be set before pyglet's
    window module loads, once per process."""
    import pyglet  # noqa: PLC0415  (headless or X is chosen before pyglet.window loads)

    if headless:
        if "pyglet.window" in sys.modules and not pyglet.options["headless"]:
            raise RuntimeError("pyglet.window was imported without headless; start a new process")
        pyglet.options["headless"] = True
        # PyOpenGL (imported by imgui-bundle's pyglet backend, used by the fixed renderer)
        # must agree with pyglet's platform: EGL here.
        os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    import pyglet.window  # noqa: PLC0415, F401  (after the headless choice above)

    if not headless:
        from .x11_selections import mend  # noqa: PLC0415  (pyglet's X11 window: X only)

        mend()  # file drops and the clipboard, which pyglet's X11 window mishandles
    return pyglet


def _has_display() -> bool:
    if not sys.platform.startswith("linux"):
        return True
    return bool(os.environ.get("DISPLAY"))


def run_viewer(target: str | None, presentation: bool = False, lang: str | None = None,
               fresh: bool = False) -> int:
    """Open the viewer on `target` (a lesson file, a screenshot PNG, or None for the lesson
    on screen when it last closed) and run it until the window closes, Ctrl+Q, SIGTERM or
    SIGHUP. Without a display it says so and returns 2. The language, presentation mode,
    window size, recent files and output folder come from the config file (app/ui/config.py;
    `lang` and `presentation` from the command line win) and go back to it on exit; the
    session (every lesson's edits) from the session file (app/ui/hot_exit.py) unless
    `fresh`. ARGITASUNA_HEADLESS=1 runs it on a headless window (for scripts),
    ARGITASUNA_FRAMES=N stops it after N frames."""
    headless = os.environ.get("ARGITASUNA_HEADLESS") == "1"
    if not headless and not _has_display():
        print(both("no_display"), file=sys.stderr)
        return 2
    settings, problem = cfg.load()
    if problem:  # reported, never fatal
        print(f"argitasuna: {problem}", file=sys.stderr)
    store = SessionFile(session_path())
    if fresh and store.path.exists():  # set aside, not destroyed
        store.path.replace(store.path.with_name(store.path.name + ".previous"))
    try:
        app = ViewerApp(target, headless=headless,
                        presentation=presentation or settings.presentation,
                        size=settings.window, lang=lang or settings.lang,
                        recent=settings.recent, shot_dir=settings.output, hot=store)
    except TargetError as e:
        print(f"argitasuna: {e}", file=sys.stderr)
        store.close()
        return 2
    except NoContextError as e:  # no OpenGL window can be opened here
        print(f"argitasuna: {e}", file=sys.stderr)
        store.close()
        return 2
    if problem:
        app.say(problem)
    app.ui.ui_scale = settings.ui_scale
    problem = app.views.exercise.use_progress_file()  # the student's exercises.toml
    if problem:
        app.say(problem)
    for sig in (signal.SIGTERM, signal.SIGHUP):  # a logout: as Ctrl+Q, nothing lost
        signal.signal(sig, lambda signum, frame: setattr(app, "closed", True))
    try:
        frames = os.environ.get("ARGITASUNA_FRAMES")
        app.run(int(frames) if frames else None)
    finally:
        for save, path in ((lambda: cfg.save(app.settings()), cfg.config_path()),
                           (lambda: store.write_now(app.session), store.path)):
            try:
                save()
            except OSError as e:
                print(f"argitasuna: {path}: not saved ({e})", file=sys.stderr)
        store.close()
        app.close()
    return 0


def _toggle_fullscreen(window) -> tuple[int, int] | None:
    """The window to the whole screen and back; the size to come back to (None: back)."""
    windowed = None if window.fullscreen else tuple(window.get_size())
    window.set_fullscreen(not window.fullscreen)
    # pyglet makes a new X window: the keys held now (F11 itself) are released on the
    # old one, so pyglet would take the next F11 for auto-repeat (its pressed_keys) and
    # imgui would think it still held. Release them here.
    held = getattr(window, "pressed_keys", None)
    if held:
        for symbol in list(held):
            window.dispatch_event("on_key_release", symbol, 0)
        held.clear()
    return windowed


def _frame_state(app) -> tuple:
    """What a drawn frame shows, cheaply: a frame with the same state need not be drawn."""
    s = app.session
    return id(s.scene), repr(app.ui), app.window.get_size(), id(s.lesson), s.deck.index


def _preload(deck: LessonDeck, app) -> None:
    for i in range(len(deck)):
        if app.closed:
            return
        deck.load(i)


def _check_gl(ctx, errors: list, where: str) -> None:
    """A GL error left by this frame is a bug of ours: say where, once per place, and
    clear it. pyglet checks glGetError after each of its own calls and would raise it
    from the next one (a resize's glViewport), closing the window in front of a class."""
    error = ctx.error
    if error != "GL_NO_ERROR":
        errors.append((where, error))
        if len(errors) <= 3:
            print(f"argitasuna: {error} left by the {where} (a bug)", file=sys.stderr)


class ViewerApp:
    STATUS_SECONDS = 6.0  # how long a message stays in the menu bar

    def __init__(self, target: str | Path | None = None, headless: bool = False,
                 size: tuple[int, int] = DEFAULT_WINDOW, presentation: bool = False,
                 lessons_dir: Path | None = None, fixed: bool = True,
                 shot_dir: Path | str | None = None, lang: str = "eu",
                 recent: list[str] | None = None, hot: SessionFile | None = None):
        self.headless = headless
        self.ui = UiState(presentation=presentation, lang=lang)
        if shot_dir is not None:
            self.ui.shot_dir = Path(shot_dir)
        self._output = str(shot_dir) if shot_dir is not None else None  # kept in the config
        self.session = s = LessonSession(LessonDeck.from_dir(lessons_dir or LESSONS_DIR), recent)
        s.open_target(target)
        self.hot = hot  # the session file (hot exit); None: the session is not kept
        restored = hot.restore(s, keep_lesson=target is not None) if hot is not None else []
        self._shown = None  # (lesson, lang) the panels and caption were set for
        self._pending: tuple | None = None  # an action waiting for a text field to end
        self._copy_views = False  # "Copy picture": read the views back after this frame
        self._close_popups = False  # Esc: the open menu or dialog closes in the next frame

        try:  # no OpenGL 3.3 window here (no EGL for headless, no GLX): one sentence
            self._pyglet = pyglet = _import_pyglet(headless)
            # no depth buffer on the window: imgui does not use one and the gpu view draws
            # into a framebuffer of its own; llvmpipe cleared 1920x1080 of depth every frame
            config = pyglet.gl.Config(red_size=8, green_size=8, blue_size=8, alpha_size=8,
                                      depth_size=0, double_buffer=True, major_version=3,
                                      minor_version=3, forward_compatible=True)
            self.window = pyglet.window.Window(int(size[0]), int(size[1]), config=config,
                                               resizable=True, visible=not headless,
                                               file_drops=not headless,  # XdndAware
                                               caption="Argitasuna")
        except Exception as e:  # noqa: BLE001  (pyglet's import, display or config refusal)
            raise NoContextError(viewer_refusal(e), "viewer") from e
        self.ctx = moderngl.create_context()
        # a software rasterizer (llvmpipe here) or a headless window: see step()
        renderer = self.ctx.info.get("GL_RENDERER", "").lower()
        self._finish_before_swap = headless or any(
            name in renderer for name in ("llvmpipe", "softpipe", "swrast"))
        self.closed = False
        self.gl_errors: list[tuple[str, str]] = []  # (where, error): see _check_gl
        self._toggle_fullscreen = False  # F11 was pressed
        self.imgui = imgui
        self.gui = ImguiWindow(self.window, headless)
        self.md = Markdown()
        self.md.setup(self.ctx)  # imgui_md's fonts; the formulas in textures of ours
        self.widgets = Widgets()
        self.sweep_dialog = SweepDialog()  # a slider's right click: "Sweep this value..."
        self.widgets.on_context = self.sweep_dialog.context_menu
        self.file_dialog = FileDialog()  # File > Open..., the output folder
        self.views = ViewSet(self.ctx, fixed)  # renderers, workers, textures, difference
        # the accuracy panel's run, in a process of its own (app/ui/accuracy_worker.py)
        self.accuracy = AccuracyRunner(ready=self.views.ready)
        self.accuracy_panel = AccuracyPanel()
        self.accuracy_status = None
        self.files = Files()  # screenshots
        self.formula = FormulaText()
        self.glcode = GlCode()
        self.picture = LessonPicture(self.ctx, self.views.retired)
        self._follow_lesson()
        self._status_until = 0.0
        for key, fmt in restored:  # the first frames are slow (llvmpipe compiles): longer
            self.say(self.ui.tr(key, **fmt), 4 * self.STATUS_SECONDS)
        # The lesson list shows titles: read the other lessons off the UI thread.
        self._preload = threading.Thread(target=_preload, args=(s.deck, self),
                                         daemon=True, name="argitasuna-lessons")
        self._preload.start()

        self.pacer = FramePacer()  # which frames are drawn
        self.heap = HeapTrimmer()
        dirty = self.pacer.event
        self.window.push_handlers(
            on_mouse_motion=dirty, on_mouse_press=dirty, on_mouse_release=dirty,
            on_mouse_drag=dirty, on_mouse_scroll=dirty, on_key_release=dirty, on_text=dirty,
            on_resize=dirty, on_expose=dirty, on_activate=dirty,
        )
        self.window.push_handlers(on_key_press=self._on_key_press, on_close=self._on_close,
                                  on_file_drop=self._on_file_drop)
        # A key no handler takes ends in pyglet's own Window.on_key_press, which closes the
        # window on Esc: a student leaving a text field with Esc lost the viewer. Esc only
        # closes the topmost thing (do("escape")); Ctrl+Q quits.
        self.window.on_key_press = lambda symbol, modifiers: None
        self._windowed_size: tuple[int, int] | None = None  # before F11
        self.scene_changed_at = time.perf_counter()
        self.clipboard = ""
        self._layout = None
        self._fitter = layouts.Fitter()

    # --- what the viewer does: keys, menus, buttons --------------------------------------

    def do(self, name: str, *args) -> None:
        """What a key, a menu item, a button or a panel asked for (app/ui/actions.py)."""
        s, ui = self.session, self.ui
        notes: list = []
        if name in LESSON_CHANGES:
            notes = getattr(s, name)(*args[:1])
            self._follow_lesson(force=True)
        elif name in ("reset", "undo", "redo", "reset_camera"):
            notes = getattr(s, name)()
        elif name == "variant":
            notes = s.variant(args[0])
        elif name == "accuracy_pick":  # a point of the accuracy panel: an edit, undoable
            s.scene = with_point(s.scene, args[0])
            self.say(ui.tr("acc_picked", shading=ui.tr(args[0][0]),
                           tess=label(s.scene, args[0][1])))
        elif name == "scene":  # the exercise box: a starting scene, a solution; undoable
            s.scene = args[0]
        elif name == "open":
            notes = s.open_file(args[0])
            self._follow_lesson()
        elif name in ("save", "save_all"):
            notes = getattr(s, name)(ui.shot_dir)
        elif name == "open_dialog":
            self.file_dialog.open("file", ui.shot_dir, ui.tr)
        elif name == "choose_output":
            self.file_dialog.open("folder", ui.shot_dir, ui.tr)
        elif name == "output":
            ui.shot_dir, self._output = Path(args[0]), str(args[0])
            self.say(ui.tr("output_chosen", path=args[0]))
        elif name == "open_output" and not open_folder(ui.shot_dir):
            self.say(ui.tr("no_file_manager", path=str(ui.shot_dir)))
        elif name == "quit":
            self.closed = True
        elif name == "screenshot":
            self.screenshot()
        elif name == "copy_picture":
            self._copy_views = True  # the views as this frame draws them
        elif name == "fullscreen":
            self._toggle_fullscreen = True  # after this frame's events: a new X window
        elif name in ("presentation", "help", "fold"):
            attr = {"help": "show_help", "fold": "panels_folded"}.get(name, name)
            setattr(ui, attr, not getattr(ui, attr))
        elif name == "lang":
            ui.lang = args[0]
            self._follow_lesson()
        elif name == "copy":
            self.clipboard = args[0]
            self.say(ui.tr("copied") if clipboard.copy_text(self.window, args[0]) else "")
        elif name in view_actions.NAMES:  # the views: overlays, big picture, UI scale, A/B
            view_actions.do(ui, name, *args)
        elif name == "escape":  # the topmost thing only; never the window, before a class
            if self.file_dialog.showing:
                self.file_dialog.close()
            elif ui.show_help:
                ui.show_help = False
            elif ui.big_view is not None:
                ui.big_view = None
            else:
                ui.presentation = False
        for key, fmt in notes:
            self.say(ui.tr(key, **fmt))

    def _on_key_press(self, symbol, modifiers):
        self.pacer.event()
        io = imgui.get_io()
        allowed = {actions.ALWAYS}
        if not io.want_text_input:  # else the keys belong to the field (its own undo)
            allowed.add(actions.NO_TEXT)
            if not (imgui.is_any_item_active() or imgui.is_any_item_focused()):
                allowed.add(actions.NO_WIDGET)  # a widget held or focused gets the arrows
        found = actions.matching(symbol, modifiers, self._pyglet.window.key, allowed)
        if not found:
            return None
        action = found[0]
        if action.name == "escape" and io.want_text_input:
            return None  # imgui's: it leaves the text field
        if action.name == "escape" and imgui.is_popup_open("", imgui.PopupFlags_.any_popup):
            self._close_popups = True  # a menu, a dialog: imgui leaves them open on Esc
            self.file_dialog.close()
            return self._pyglet.event.EVENT_HANDLED
        if action.name == "fold" and not self.ui.presentation:
            return None
        args = () if action.arg is None else (action.arg,)
        if action.name in LESSON_CHANGES and io.want_text_input:
            # the field ends now and its own lesson's panels take its value in the next
            # frame; the page turns after them (step)
            imgui.internal.clear_active_id()
            self._pending = (action.name, *args)
        else:
            self.do(action.name, *args)
        return self._pyglet.event.EVENT_HANDLED

    def _on_file_drop(self, x, y, paths) -> None:
        for p in paths:
            self.do("open", p)
        self.pacer.event()

    def _on_close(self):
        self.closed = True
        return self._pyglet.event.EVENT_HANDLED

    def _follow_lesson(self, force: bool = False) -> None:
        """The panels of the lesson on screen, when it changed (or `force`: a lesson chosen
        again opens its panels again), and the window's caption."""
        s, ui = self.session, self.ui
        lesson = s.lesson
        if force or self._shown is None or self._shown[0] is not lesson:
            if lesson is not None:
                ui.open_panels = panels_for(lesson.scene, tuple(lesson.panels))
            ui.selected_light = ui.selected_object = 0
            ui.hover = ui.pinned = None
            ui.show_hint = ui.show_answer = ui.show_target = False
        if s.opened_from_png is not None:  # a screenshot's scene: the panels it needs
            ui.open_panels |= panels_for(s.opened_from_png)
            s.opened_from_png = None
        if self._shown != (lesson, ui.lang):
            self._shown = (lesson, ui.lang)
            title = lesson_title(lesson, ui.lang) if lesson is not None else None
            self.caption = f"Argitasuna — {title}" if title else "Argitasuna"
            self.window.set_caption(self.caption)  # (a headless window keeps none)

    def settings(self) -> cfg.Config:
        """What the config file keeps of this session (app/ui/config.py)."""
        size = self._windowed_size or tuple(self.window.get_size())
        return cfg.Config(lang=self.ui.lang, presentation=self.ui.presentation,
                          window=(max(int(size[0]), 640), max(int(size[1]), 480)),
                          recent=list(self.session.recent),
                          output=self._output, ui_scale=self.ui.ui_scale)

    def say(self, text: str, seconds: float = STATUS_SECONDS) -> None:
        """A message in the menu bar, for a few seconds."""
        self.ui.status = text
        self._status_until = time.perf_counter() + seconds

    def screenshot(self, target: str | None = None, size: tuple[int, int] | None = None
                   ) -> concurrent.futures.Future:
        """Export the window (read back at the end of this frame) or one view rendered at
        `size` (default: ui.shot_size) to a new numbered PNG with the Scene embedded. The
        future gives the path; the status line says where it went."""
        target = target or self.ui.shot_target
        s = self.session
        future = self.files.screenshot(s.scene, s.lesson, self.ui, self.views, target, size)
        if target != "window":  # a window shot shows this frame: no "saving" in it
            self.say(self.ui.tr("saving"))
        return future

    # --- the frame loop --------------------------------------------------------------------

    @property
    def render_size(self) -> tuple[int, int]:
        return self._layout.render if self._layout is not None else (256, 256)

    def run(self, max_frames: int | None = None) -> None:
        """Frames until the window closes (or `max_frames` steps), at most 60 a second, one
        at once when a worker has a result (ViewSet.wait_seconds: the coarse orbit frame)."""
        n = 0
        while not self.closed and (max_frames is None or n < max_frames):
            n += 1
            t0 = time.perf_counter()
            self.views.ready.clear()  # before the step: a result posted during it wakes us
            self.step()
            wait_for_work(self, 1.0 / 60.0 - (time.perf_counter() - t0))

    def step(self, force: bool = False) -> bool:
        """One frame: events, finished renders, the GUI, the gpu view, drawing. A frame in
        which nothing can have changed (no input, no finished render, the same Scene and UI
        state) is skipped unless `force`: on llvmpipe a redraw costs milliseconds of the
        two cores the cpu reference needs. True when it drew."""
        if self.closed:
            return False
        t0 = time.perf_counter()
        self.gui.make_current()
        self.md.make_current()
        self.window.switch_to()
        self.window.dispatch_events()
        if self.closed:
            return False
        if self._toggle_fullscreen:  # F11: the whole screen and back (a headless window has none)
            self._toggle_fullscreen = False
            if not self.headless:
                self._windowed_size = _toggle_fullscreen(self.window)
                self.pacer.event()
        s, ui = self.session, self.ui
        if self.views.poll(self.shown_scene, self.render_size, s.lesson) \
                or self.accuracy.poll():
            self.pacer.wake()
        for queue in (self.views.messages, self.files.messages):
            while queue:
                self.say(queue.popleft())
        if self.hot is not None:
            self.hot.maybe_write(s)  # hot exit: the session file, at most twice a second
        urgent = bool(self.widgets.inject) or self.files.window_pending is not None \
            or imgui.get_io().want_text_input or self.file_dialog.native is not None \
            or self.file_dialog.showing
        state_before = _frame_state(self)
        if not force and not self.pacer.needs(state_before, urgent):
            return False  # (a text field's cursor blinks; a desktop dialog may answer)
        self.gui.new_frame(self._font_scale())
        self.widgets.begin_frame()
        self.md.begin_frame()  # the last frame is drawn: formula textures may go now
        before = s.scene
        # a window screenshot asked for already (F12): this frame draws no overlay
        self.views.overlays.hide_now = (self.files.window_pending is not None
                                        and not ui.shot_overlays)
        self.accuracy_status = self.accuracy.update(
            s.scene, s.lesson.size if s.lesson is not None else self.render_size,
            "accuracy" in ui.open_panels)
        self._gui()
        if s.scene is not before and s.scene != before:
            self.scene_changed_at = time.perf_counter()
        # one undo step per gesture: a slider or a light's gizmo held keeps adding to it
        s.track(imgui.is_any_item_active() or self.views.overlays.dragging)
        if self._pending is not None:  # the text field has ended in its own lesson
            pending, self._pending = self._pending, None
            self.do(*pending)
        self.views.render(self.shown_scene, self.render_size, ui.views, s.lesson,
                          "lesson" in ui.open_panels, ui.inspected, judged=s.scene)
        self.gui.end_frame()
        fb = self.window.get_framebuffer_size()
        self.gui.draw(self.ctx, fb)
        self.views.retired.flush()  # imgui has drawn the textures this frame named
        _check_gl(self.ctx, self.gl_errors, "frame")
        if self.files.window_pending is not None and self.views.overlays.ready_for_shot(
                ui.shot_overlays):  # (else the next frame, drawn without the overlays)
            self.files.read_window(self.ctx, fb)
            self.say(ui.tr("saving"))
        if self._copy_views:
            self._copy_views = False
            self.say(_views_picture(self, fb))
        if self._finish_before_swap:
            # A headless pbuffer's swap does not wait for the frame, and llvmpipe then queued
            # frame after frame: a headless viewer stepped without pause grew by 300 KB a
            # frame (1.7 GB in 6000 frames). In an X window llvmpipe's swap does wait, but
            # more slowly than glFinish: 1920x1080 drag frames took 20-23 ms with the swap
            # alone, 16-18 ms with glFinish first (Xvfb; the swap then only copies, 1.6 ms).
            self.ctx.finish()
        self.window.flip()
        self.views.times.add("frame", time.perf_counter() - t0)
        self.pacer.drawn(state_before, _frame_state(self))
        self.heap.maybe(busy=imgui.is_any_item_active())  # freed memory back, now and then
        return True

    def step_until(self, condition, timeout: float = 10.0, pause: float = 0.005) -> bool:
        """Step until `condition()` holds (False after `timeout` seconds): for tests,
        scripts and benchmarks."""
        end = time.perf_counter() + timeout
        while time.perf_counter() < end:
            self.step()
            if condition():
                return True
            time.sleep(pause)
        return False

    def close(self) -> None:
        if getattr(self, "_finished", False):
            return
        self._finished = True
        self.closed = True
        self.views.close_workers()
        self.accuracy.close()
        self.files.close()
        self.sweep_dialog.close()
        self.md.shutdown()
        self.gui.shutdown()
        self.picture.release()
        self.views.release()
        _ = self.ctx.error  # pyglet checks glGetError when it lets the context go
        self.window.close()

    # --- the GUI -----------------------------------------------------------------------------

    def _font_scale(self) -> float:
        base = PRESENTATION_FONT_SCALE if self.ui.presentation else 1.0
        return base * self.ui.ui_scale  # Ctrl+plus / Ctrl+minus

    @property
    def shown_scene(self):
        """The Scene the views draw: the session's, or, where presentation or the big
        picture gives the pictures another shape than the lesson's, the same with the
        lesson's horizontal field of view kept (app/ui/layouts.py `fitted`)."""
        s, lay = self.session, self._layout
        fit = lay.fit if lay is not None else None
        return self._fitter.shown(s.scene, self._lesson_aspect(), fit)

    def _lesson_aspect(self) -> float:
        lesson = self.session.lesson
        if lesson is not None and lesson.size[1]:
            return lesson.size[0] / lesson.size[1]
        return 1.0

    def visible_views(self) -> list[str]:
        v = [name for name in VIEWS if self.ui.views.get(name)]
        if "fixed" in v and (self.views.fixed is None
                             or not self.views.fixed_applies(self.session.scene)):
            v.remove("fixed")
        return v or ["gpu"]

    def _gui(self) -> None:
        ui, s = self.ui, self.session
        self.font_size = imgui.get_font_size()
        if ui.status and time.perf_counter() > self._status_until:
            ui.status = ""
        pc = PanelContext(self.widgets, ui, s.lesson)
        if self._close_popups:
            self._close_popups = False
            imgui.internal.close_popup_to_level(0, True)
        top, asked = menu.draw(pc, s.deck, bool(getattr(self.window, "fullscreen", False)),
                               s.recent, self.views.exercise)
        w, h = self.window.get_size()
        visible = layouts.shown_views(self.visible_views(), ui)
        lesson_size = None
        if s.lesson is not None and s.lesson.size[1]:
            lesson_size = tuple(s.lesson.size)
        old = self.render_size
        box_open = bool(s.lesson is not None and s.lesson.exercises
                        and not self.views.exercise.folded_in[True])
        self._layout = layouts.arrange(w, h, top, visible, lesson_size, ui,
                                       imgui.get_text_line_height_with_spacing(),
                                       imgui.get_frame_height_with_spacing(),
                                       layouts.OPEN_STRIP_LINES if box_open
                                       else layouts.MIN_STRIP_LINES)
        if self._layout.render != old:  # the inspected pixel stays where it was, in sight
            ui.hover, ui.pinned = (rescaled(p, old, self.render_size)
                                   for p in (ui.hover, ui.pinned))
        if self._layout.left[2] > 0:
            s.scene = edit_column.draw(pc, s.scene, self._layout.left, s.key)
        title = lesson_title(s.lesson, ui.lang) if s.lesson is not None \
            else ui.tr("app_title")
        self.views.poll_coarse()  # the orbit's newest coarse frame, if it came meanwhile
        drawn = self.shown_scene  # the session's Scene, fitted to the pictures' shape
        frame = views_window.ViewsFrame(pc, self.views, drawn, self._layout, visible,
                                        s.lesson, original=s.original())
        edited, shown = views_window.draw(frame, fixed_window, title)
        s.scene = layouts.Fitter.back(edited, drawn, s.scene)
        if "camera" in shown:  # the cpu view's coarse frame, asked for before the panels
            self.views.camera_moved(self.shown_scene, self.render_size, ui.views)
            shown = [a for a in shown if a != "camera"]
        asked += [a if isinstance(a, tuple) else (a,) for a in shown]
        sources = info.InfoFrame(pc, self.views, self.shown_scene, self.render_size, s.deck,
                                 s.lesson, s.lesson_error, self.md, self.formula,
                                 self.glcode, self.gui.mono, self.picture,
                                 (self.accuracy_panel, self.accuracy_status),
                                 edited=s.scene)
        if ui.big_view is not None:  # the big picture: the view alone
            pass
        elif self._layout.side is not None:  # presentation: the formula over the lesson
            asked += info.draw(sources, self._layout.side, fixed_window,
                               ["formula", "lesson"], vertical=True)
        elif ui.presentation:  # presentation: the formula and the lesson under the views
            asked += info.draw(sources, self._layout.bottom, layouts.strip_window,
                               ["formula", "lesson"])
        else:
            asked += info.draw(sources, self._layout.bottom, fixed_window,
                               font_scale=self._font_scale())
        self.sweep_dialog.draw(self.widgets, s.scene, ui, s.lesson, self.say)
        answer = self.file_dialog.draw(pc)
        if answer is not None:
            asked.append(answer)
        help_panel.draw(pc, (w, h), self.about() if ui.show_help else None)
        for action in asked:
            self.do(*action)

    def about(self) -> list[tuple[str, str]]:
        """The help window's About lines: the version and each OpenGL view's context."""
        tr = self.ui.tr
        fixed = self.views.gl_contexts().get("fixed") or tr(
            "about_not_yet" if self.views.fixed is not None else "about_off")
        try:
            version = metadata.version("argitasuna")
        except metadata.PackageNotFoundError:  # a checkout never installed
            version = "(not installed)"
        return [("Argitasuna", version),
                (tr("view_gpu"), describe_window(self.window, self.ctx.info)),
                (tr("view_fixed"), fixed)]


def _views_picture(app: ViewerApp, fb: tuple[int, int]) -> str:
    """"Copy picture": the views as drawn this frame (read back from the window, before the
    swap) on the clipboard as a PNG; what to say in the status line."""
    rects = [r for k, r in app.widgets.rects.items() if k.startswith("view.") and
             k.count(".") == 1]
    w, h = app.window.get_size()
    if not rects or not w or not h:
        return app.ui.tr("no_clipboard_image")
    sx, sy = fb[0] / w, fb[1] / h
    x0, y0 = int(min(r[0] for r in rects) * sx), int(min(r[1] for r in rects) * sy)
    x1, y1 = int(max(r[2] for r in rects) * sx), int(max(r[3] for r in rects) * sy)
    x0, y0, x1, y1 = max(x0, 0), max(y0, 0), min(x1, fb[0]), min(y1, fb[1])
    data = app.ctx.screen.read(viewport=(x0, fb[1] - y1, x1 - x0, y1 - y0), components=4,
                               alignment=1)
    _ = app.ctx.error  # reading the default framebuffer may leave an error flag behind
    rgba = np.frombuffer(data, np.uint8).reshape(y1 - y0, x1 - x0, 4)[::-1].copy()
    rgba[..., 3] = 255
    app.copied_picture = rgba  # (what went on the clipboard: tests look at it)
    if not clipboard.copy_picture(app.window, rgba):
        return app.ui.tr("no_clipboard_image")
    return app.ui.tr("picture_copied", size=f"{x1 - x0}x{y1 - y0}")


def wait_for_work(app: ViewerApp, seconds: float) -> None:
    """Sleep `seconds` between frames, or less when a worker has a result to show (it is
    drawn in the frame after it arrives), or more while the orbit's coarse frame is being
    rendered (ViewSet.wait_seconds). `run`'s wait; benchmarks wait the same."""
    seconds = app.views.wait_seconds(seconds)
    if seconds > 0:
        app.views.ready.wait(seconds)


def wait_cpu(app: ViewerApp, timeout: float = 10.0) -> bool:
    """Step `app` until its cpu view (and the difference) shows the Scene on screen."""
    def current():
        scene, size = app.shown_scene, app.render_size
        return app.views.cpu.current(scene, size) and app.views.diff_current(scene, size)
    return app.step_until(current, timeout)


def wait_fixed(app: ViewerApp, timeout: float = 20.0) -> bool:
    """Step `app` until its fixed view shows the Scene on screen (False if it failed)."""
    fixed = app.views.fixed

    def done():
        return fixed.current(app.shown_scene, app.render_size) or (
            fixed.shown is not None and fixed.shown.error is not None)
    app.step_until(done, timeout, 0.01)
    return fixed.current(app.shown_scene, app.render_size)
