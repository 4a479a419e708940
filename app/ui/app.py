"""The viewer: a pyglet window (OpenGL 3.3 core, moderngl) with Dear ImGui panels.

    run_viewer(target, presentation)        what `argitasuna [LESSON | SHOT.png]` calls
    ViewerApp(headless=True).step()         one frame, for tests and benchmarks

One frame (`step`):
  1. pyglet's events: imgui's input, the lesson keys (PageUp / PageDown, arrows), F5, F12
  2. finished cpu / fixed frames from their worker threads go into their textures, and
     the exercise's judgement (app/ui/exercise.py) with its target and attempt pictures
  3. imgui builds the panels; a panel returns a new Scene when the user edits it
  4. a changed Scene goes to the workers at once (and to the exercise's judge when the
     lesson has an exercise), and the gpu view redraws it now, so the edit is in the gpu
     view of this very frame and in the others when they are done
  5. imgui draws; a window screenshot is read back here

The Scene is the only thing renderers see; the UI state (open panels, language, ...) stays
in `UiState`. Input handling is imgui-bundle's `PygletMixin`; drawing is imgui-bundle's
compiled OpenGL 3 renderer (TECH-NOTES.md).
"""

from __future__ import annotations

import collections
import concurrent.futures
import os
import sys
import threading
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from ..core.model import Scene
from .edits import Edits
from .state import (
    EDIT_PANELS,
    INFO_PANELS,
    LESSONS_DIR,
    VIEWS,
    LessonDeck,
    PanelContext,
    Pixel,
    UiState,
    both,
    panels_for,
    tr,
)

DEFAULT_WINDOW = (1280, 720)
PRESENTATION_FONT_SCALE = 1.5
BASE_FONT_SIZE = 16.0
SHOT_SIZES: tuple[tuple[int, int], ...] = ((512, 512), (1024, 1024), (1280, 720),
                                           (1920, 1080), (3840, 2160))


class TargetError(Exception):
    """The viewer's target cannot be opened: one line, for the command line."""


def _import_pyglet(headless: bool):
    """pyglet, headless (EGL, no X) when asked. The option must be set before pyglet's
    window module loads, once per process."""
    import pyglet  # noqa: PLC0415

    if headless:
        if "pyglet.window" in sys.modules and not pyglet.options["headless"]:
            raise RuntimeError("pyglet.window was imported without headless; start a new process")
        pyglet.options["headless"] = True
        # PyOpenGL (imported by imgui-bundle's pyglet backend, used by the fixed renderer)
        # must agree with pyglet's platform: EGL here.
        os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
    import pyglet.window  # noqa: PLC0415, F401

    return pyglet


def _has_display() -> bool:
    if not sys.platform.startswith("linux"):
        return True
    return bool(os.environ.get("DISPLAY"))


def run_viewer(target: str | None, presentation: bool = False) -> int:
    """Open the viewer on `target` (a lesson file, a screenshot PNG, or None for the first
    lesson) and run it until the window closes. Without a display it says so and returns 2.
    ARGITASUNA_HEADLESS=1 runs it on a headless window (for scripts), ARGITASUNA_FRAMES=N
    stops it after N frames."""
    headless = os.environ.get("ARGITASUNA_HEADLESS") == "1"
    if not headless and not _has_display():
        print(both("no_display"), file=sys.stderr)
        return 2
    try:
        app = ViewerApp(target, headless=headless, presentation=presentation)
    except TargetError as e:
        print(f"argitasuna: {e}", file=sys.stderr)
        return 2
    try:
        frames = os.environ.get("ARGITASUNA_FRAMES")
        app.run(int(frames) if frames else None)
    finally:
        app.close()
    return 0


class ViewerApp:
    def __init__(self, target: str | Path | None = None, headless: bool = False,
                 size: tuple[int, int] = DEFAULT_WINDOW, presentation: bool = False,
                 lessons_dir: Path | None = None, fixed: bool = True,
                 shot_dir: Path | None = None):
        self.headless = headless
        self.ui = UiState(presentation=presentation)
        if shot_dir is not None:
            self.ui.shot_dir = Path(shot_dir)
        self.deck = LessonDeck.from_dir(lessons_dir or LESSONS_DIR)
        self.lesson = None
        self.lesson_error: str | None = None
        self.scene = Scene()
        self.edits = Edits()  # each lesson's edited Scene and its undo / redo
        self._open_target(target)

        self._pyglet = pyglet = _import_pyglet(headless)
        config = pyglet.gl.Config(red_size=8, green_size=8, blue_size=8, alpha_size=8,
                                  depth_size=24, double_buffer=True, major_version=3,
                                  minor_version=3, forward_compatible=True)
        self.window = pyglet.window.Window(int(size[0]), int(size[1]), config=config,
                                           resizable=True, visible=not headless,
                                           caption=self._caption())
        self.caption = self._caption()
        import moderngl  # noqa: PLC0415

        self.ctx = moderngl.create_context()
        self.closed = False
        self.gl_errors: list[tuple[str, str]] = []  # (where, error): see _check_gl
        self._toggle_fullscreen = False  # F11 was pressed
        self._setup_imgui()
        self._setup_views(fixed)
        # The lesson list shows titles: read the other lessons off the UI thread.
        self._preload = threading.Thread(target=self._preload_lessons, daemon=True,
                                         name="argitasuna-lessons")
        self._preload.start()

        self._dirty = self.FRAMES_AFTER_EVENT
        self._drawn_state: tuple | None = None
        self._drawn_at = 0.0
        self.skipped_frames = 0
        self._status_at = 0.0
        dirty = self._mark_dirty
        self.window.push_handlers(
            on_mouse_motion=dirty, on_mouse_press=dirty, on_mouse_release=dirty,
            on_mouse_drag=dirty, on_mouse_scroll=dirty, on_key_release=dirty, on_text=dirty,
            on_resize=dirty, on_expose=dirty, on_activate=dirty,
        )
        self.window.push_handlers(on_key_press=self._on_key_press, on_close=self._on_close)
        from ..analysis.report import FrameTimes  # noqa: PLC0415

        self.times = FrameTimes(self.PLOTTED_FRAMES)  # "frame", "gpu", "cpu" (seconds in)
        self.scene_changed_at = time.perf_counter()
        self.clipboard = ""
        self.last_shot: concurrent.futures.Future | None = None
        self._shot_window_pending: concurrent.futures.Future | None = None
        self._messages: collections.deque = collections.deque()
        self._requested: tuple | None = None
        self._fixed_requested: tuple | None = None
        self._inspect_requested: tuple | None = None
        self._drag_start: tuple[float, float] | None = None
        self._layout = None

    # --- targets and lessons -------------------------------------------------------------

    def _open_target(self, target) -> None:
        if target is None:
            if len(self.deck):
                self.goto(0)
            return
        path = Path(target)
        if not path.exists():
            raise TargetError(f"{path}: no such file")
        if path.suffix.lower() == ".png":
            from ..core.lesson import LessonError  # noqa: PLC0415
            from .screenshot import load  # noqa: PLC0415

            try:
                scene, lesson_name, _view = load(path)
            except (ValueError, LessonError, OSError) as e:
                raise TargetError(str(e)) from e
            index = next((i for i, p in enumerate(self.deck.paths) if p.name == lesson_name),
                         None)
            if index is not None:
                self.goto(index)
            self.set_scene(scene)
            self.ui.open_panels |= panels_for(scene)
            return
        index = self.deck.add(path)
        if not self.goto(index):
            raise TargetError(self.lesson_error or f"{path}: cannot load")

    def goto(self, index: int) -> bool:
        """Show lesson `index`: its scene, its panels. False (and the error shown in the
        lesson panel, the scene kept) when it does not load."""
        if not len(self.deck):
            return False
        index = min(max(int(index), 0), len(self.deck) - 1)
        lesson = self.deck.load(index)
        self.deck.index = index
        if lesson is None:
            self.lesson_error = self.deck.errors.get(self.deck.paths[index])
            return False
        if self.lesson is not None:  # the lesson left keeps its edits (until Reset)
            self.edits.track(self.lesson.path, self.lesson.scene, self.scene, False)
        self.lesson = lesson
        self.lesson_error = None
        self.scene = self.edits.scene_for(lesson.path, lesson.scene)
        ui = self.ui
        ui.open_panels = panels_for(lesson.scene, tuple(lesson.panels))
        ui.selected_light = ui.selected_object = 0
        ui.hover = ui.pinned = None
        ui.show_hint = ui.show_answer = ui.show_target = False
        if hasattr(self, "window"):
            self._set_caption()
        return True

    def _preload_lessons(self) -> None:
        for i in range(len(self.deck)):
            if self.closed:
                return
            self.deck.load(i)

    def next_lesson(self) -> None:
        self.goto(self.deck.step(+1))

    def prev_lesson(self) -> None:
        self.goto(self.deck.step(-1))

    def reset(self) -> None:
        """The lesson's own Scene again (one undo step brings the edits back)."""
        if self.lesson is not None:
            self.scene = self.lesson.scene

    def forget_edits(self) -> None:
        """Every lesson back to its own Scene, no undo history: a new session."""
        self.edits.forget()
        if self.lesson is not None:
            self.scene = self.lesson.scene

    def _edits_key(self) -> Path | None:
        return self.lesson.path if self.lesson is not None else None

    def _track_edits(self, gesture: bool) -> None:
        original = self.lesson.scene if self.lesson is not None else self.scene
        self.edits.track(self._edits_key(), original, self.scene, gesture)

    def undo(self) -> bool:
        self._track_edits(False)
        scene = self.edits.undo(self._edits_key())
        if scene is not None:
            self.scene = scene
        return scene is not None

    def redo(self) -> bool:
        self._track_edits(False)
        scene = self.edits.redo(self._edits_key())
        if scene is not None:
            self.scene = scene
        return scene is not None

    def set_scene(self, scene: Scene) -> None:
        self.scene = scene

    def _set_caption(self) -> None:
        self.caption = self._caption()
        self.window.set_caption(self.caption)

    def _caption(self) -> str:
        if self.lesson is None:
            return "Argitasuna"
        from .panels.lesson import lesson_title  # noqa: PLC0415

        return f"Argitasuna — {lesson_title(self.lesson, self.ui.lang)}"

    # --- setup -------------------------------------------------------------------------------

    def _setup_imgui(self) -> None:
        import imgui_bundle  # noqa: PLC0415
        from imgui_bundle import imgui, implot  # noqa: PLC0415
        from imgui_bundle.python_backends.pyglet_backend import PygletMixin  # noqa: PLC0415

        from .panels.markdown import Markdown  # noqa: PLC0415
        from .panels.widgets import Widgets  # noqa: PLC0415

        self.imgui = imgui
        self.imgui_ctx = imgui.create_context()
        self.implot = implot
        self.implot_ctx = implot.create_context()  # the statistics panel's frame-time plot
        io = imgui.get_io()
        io.set_ini_filename("")  # a fixed layout: nothing to remember between runs
        fonts = Path(imgui_bundle.__file__).parent / "assets" / "fonts"
        self.font = self.mono = None
        regular = fonts / "Roboto" / "Roboto-Regular.ttf"
        if regular.exists():
            self.font = io.fonts.add_font_from_file_ttf(str(regular), BASE_FONT_SIZE)
        mono = fonts / "Inconsolata-Medium.ttf"
        if mono.exists():
            self.mono = io.fonts.add_font_from_file_ttf(str(mono), BASE_FONT_SIZE)
        imgui.style_colors_dark()
        style = imgui.get_style()
        # The windows tile the screen without overlapping, so the clear colour can be their
        # background: on llvmpipe each full-screen window background costs milliseconds of
        # blending per frame, and imgui draws none for a transparent one. Popups, menus and
        # tooltips keep theirs (PopupBg).
        bg = style.color_(imgui.Col_.window_bg)
        self.clear_color = (bg.x * bg.w, bg.y * bg.w, bg.z * bg.w, 1.0)
        style.set_color_(imgui.Col_.window_bg, imgui.ImVec4(0.0, 0.0, 0.0, 0.0))
        style.window_rounding = 0.0
        style.frame_rounding = 2.0

        class _Inputs(PygletMixin):
            pass

        self.inputs = _Inputs()
        self.inputs._set_pixel_ratio(self.window)
        if not self.headless:
            self.inputs._init_clipboard(self.window)
        self.inputs._attach_callbacks(self.window)
        imgui.backends.opengl3_init("#version 330")
        self.md = Markdown()
        self.md.setup()
        self.widgets = Widgets()
        from .panels.sweep_dialog import SweepDialog  # noqa: PLC0415

        self.sweep_dialog = SweepDialog()  # a slider's right click: "Sweep this value..."
        self.widgets.on_context = self.sweep_dialog.context_menu

    def _setup_views(self, fixed: bool) -> None:
        from .exercise import ExerciseChecker  # noqa: PLC0415
        from .panels.formula import FormulaText  # noqa: PLC0415
        from .panels.glcode import GlCode  # noqa: PLC0415
        from .views import (  # noqa: PLC0415
            GpuView,
            ImageTexture,
            RenderWorker,
            Retired,
            make_cpu_renderer,
            make_fixed_renderer,
        )

        self.retired = Retired()  # textures replaced this frame: released after drawing
        self.gpu = GpuView(self.ctx, self.retired)
        self.cpu_tex = ImageTexture(self.ctx, retired=self.retired)
        self.diff_tex = ImageTexture(self.ctx, retired=self.retired)
        self.fixed_tex = ImageTexture(self.ctx, retired=self.retired)
        self.cpu_worker = RenderWorker(make_cpu_renderer, "argitasuna-cpu")
        self.fixed_worker = RenderWorker(make_fixed_renderer, "argitasuna-fixed") if fixed \
            else None
        # exercise mode: the attempt judged on a thread of its own, the two pictures shown
        self.exercise = ExerciseChecker()
        self.target_tex = ImageTexture(self.ctx, retired=self.retired)
        self.attempt_tex = ImageTexture(self.ctx, retired=self.retired)
        self._target_shown = None  # the lesson whose target is in target_tex
        self._attempt_shown = None  # the Check whose picture is in attempt_tex
        self.writer = concurrent.futures.ThreadPoolExecutor(1, thread_name_prefix="argitasuna-png")
        self.cpu_shown = None  # the Result in cpu_tex
        self.fixed_shown = None
        self.diff = None  # DiffResult in diff_tex
        self._diff_key: tuple | None = None
        self._diff_gpu = None  # the gpu view read back for the difference (RGBA8)
        self._live = None  # LiveError of the gpu view against the cpu reference
        self._live_key: tuple | None = None  # the difference it is for
        self._live_job: tuple | None = None  # (key, Future) computing it off the UI thread
        self._stats_pool = concurrent.futures.ThreadPoolExecutor(
            1, thread_name_prefix="argitasuna-stats")
        self.inspect_result: tuple | None = None
        self._gpu_pixel_key: tuple | None = None
        self._gpu_pixel = None
        self.formula = FormulaText()
        self.glcode = GlCode()
        self._fixed_notes_key = None
        self._fixed_notes: list[str] = []

    # --- the frame loop --------------------------------------------------------------------

    def run(self, max_frames: int | None = None) -> None:
        """Frames until the window closes (or `max_frames` steps), at most 60 a second."""
        n = 0
        while not self.closed and (max_frames is None or n < max_frames):
            n += 1
            t0 = time.perf_counter()
            self.step()
            spare = 1.0 / 60.0 - (time.perf_counter() - t0)
            if spare > 0:
                time.sleep(spare)

    def step(self, force: bool = False) -> bool:
        """One frame: events, finished renders, the GUI, the gpu view, drawing. A frame in
        which nothing can have changed (no input, no finished render, the same Scene and UI
        state) is skipped unless `force`: on llvmpipe a redraw costs milliseconds of the
        two cores the cpu reference needs. True when it drew."""
        if self.closed:
            return False
        imgui = self.imgui
        t0 = time.perf_counter()
        imgui.set_current_context(self.imgui_ctx)  # another imgui user may have switched it
        self.implot.set_current_context(self.implot_ctx)
        self.md.make_current()
        self.window.switch_to()
        self.window.dispatch_events()
        if self.closed:
            return False
        if self._toggle_fullscreen:
            self._toggle_fullscreen = False
            self.toggle_fullscreen()
        self._poll_workers()
        if not force and not self._needs_frame():
            self.skipped_frames += 1
            return False
        state_before = self._state_key()
        style = imgui.get_style()
        style.font_scale_main = PRESENTATION_FONT_SCALE if self.ui.presentation else 1.0
        self.inputs.process_inputs()
        imgui.backends.opengl3_new_frame()
        imgui.new_frame()
        self.widgets.begin_frame()
        if self.font is not None:
            imgui.push_font(self.font, 0.0)
        before = self.scene
        self._gui()
        if self.font is not None:
            imgui.pop_font()
        if self.scene is not before and self.scene != before:
            self.scene_changed_at = time.perf_counter()
        # one undo step per gesture: a slider held (an active item) keeps adding to it
        self._track_edits(imgui.is_any_item_active())
        self._render_views()
        imgui.render()
        fb_w, fb_h = self.window.get_framebuffer_size()
        self.ctx.screen.use()
        self.ctx.viewport = (0, 0, fb_w, fb_h)
        self.ctx.clear(*self.clear_color)
        imgui.backends.opengl3_render_draw_data(imgui.get_draw_data())
        self.retired.flush()  # imgui has drawn the textures this frame named
        self._check_gl("frame")
        if self._shot_window_pending is not None:
            self._read_window_shot()
        self.window.flip()
        self.times.add("frame", time.perf_counter() - t0)
        self._dirty = max(self._dirty - 1, 0)
        drawn = self._state_key()
        if drawn != state_before:  # the GUI changed something: show it in one more frame
            self._dirty = max(self._dirty, 1)
        self._drawn_state = drawn
        self._drawn_at = time.perf_counter()
        return True

    # Frames after an input event: imgui settles hover, active and release states over a
    # couple of frames.
    FRAMES_AFTER_EVENT = 3
    PLOTTED_FRAMES = 120  # the statistics panel's plot: the last this many drawn frames
    MAX_IDLE_SECONDS = 0.5  # redraw at least this often, whatever happens

    def _check_gl(self, where: str) -> None:
        """A GL error left by this frame is a bug of ours: say where, once per place, and
        clear it. pyglet checks glGetError after each of its own calls and would raise it
        from the next one (a resize's glViewport), closing the window in front of a class."""
        error = self.ctx.error
        if error != "GL_NO_ERROR":
            self.gl_errors.append((where, error))
            if len(self.gl_errors) <= 3:
                print(f"argitasuna: {error} left by the {where} (a bug)", file=sys.stderr)

    def _mark_dirty(self, *args) -> None:
        self._dirty = self.FRAMES_AFTER_EVENT

    def _state_key(self) -> tuple:
        return (id(self.scene), repr(self.ui), self.window.get_size(), id(self.lesson),
                self.deck.index)

    def _needs_frame(self) -> bool:
        if self._dirty > 0 or self.widgets.inject or self._shot_window_pending is not None:
            return True
        if self.imgui.get_io().want_text_input or self.formula.stale:  # a blinking cursor,
            return True  # or the formula's newest numbers
        if time.perf_counter() - self._drawn_at > self.MAX_IDLE_SECONDS:
            return True
        return self._state_key() != self._drawn_state

    def close(self) -> None:
        if getattr(self, "_finished", False):
            return
        self._finished = True
        self.closed = True
        for worker in (self.cpu_worker, self.fixed_worker):
            if worker is not None:
                worker.close()
        self.writer.shutdown(wait=True)
        imgui = self.imgui
        self.exercise.close()
        self._stats_pool.shutdown(wait=True)
        self.sweep_dialog.close()
        self.md.shutdown()
        imgui.backends.opengl3_shutdown()
        self.implot.destroy_context(self.implot_ctx)
        imgui.destroy_context(self.imgui_ctx)
        self.retired.flush()
        self.gpu.release()
        for t in (self.cpu_tex, self.diff_tex, self.fixed_tex, self.target_tex, self.attempt_tex):
            t.release()
        _ = self.ctx.error  # pyglet checks glGetError when it lets the context go
        self.window.close()

    def _on_close(self):
        self.closed = True
        return self._pyglet.event.EVENT_HANDLED

    # --- keys ------------------------------------------------------------------------------

    def _on_key_press(self, symbol, modifiers):
        self._mark_dirty()
        key = self._pyglet.window.key
        handled = self._pyglet.event.EVENT_HANDLED
        if symbol == key.F5:
            self.ui.presentation = not self.ui.presentation
            return handled
        if symbol == key.F11:  # after this frame's events: pyglet remakes the X window
            self._toggle_fullscreen = True
            return handled
        if symbol == key.F12:
            self.screenshot()
            return handled
        if symbol == key.ESCAPE and self.imgui.get_io().want_text_input:
            return None  # imgui's: it leaves the text field
        if symbol == key.ESCAPE:  # never close the window by accident in front of a class
            self.ui.presentation = False
            return handled
        if symbol == key.Q and modifiers & key.MOD_CTRL:
            self.closed = True
            return handled
        # the clicker's keys always turn the page
        if symbol == key.PAGEDOWN:
            self.next_lesson()
            return handled
        if symbol == key.PAGEUP:
            self.prev_lesson()
            return handled
        imgui = self.imgui
        if imgui.get_io().want_text_input:
            return None  # the keys belong to the text field being edited (its own undo)
        ctrl = modifiers & key.MOD_CTRL
        if ctrl and symbol == key.Z:
            (self.redo if modifiers & key.MOD_SHIFT else self.undo)()
            return handled
        if ctrl and symbol == key.Y:
            self.redo()
            return handled
        if symbol == key.HOME and ctrl:
            self.reset()
            return handled
        if imgui.is_any_item_active() or imgui.is_any_item_focused():
            return None  # a widget held or focused gets the arrows
        if symbol in (key.RIGHT, key.DOWN):
            self.next_lesson()
            return handled
        if symbol in (key.LEFT, key.UP):
            self.prev_lesson()
            return handled
        return None

    def toggle_fullscreen(self) -> None:
        """F11: the whole screen and back to the window's size before. A headless window
        has no screen to fill."""
        if self.headless:
            return
        window = self.window
        window.set_fullscreen(not window.fullscreen)
        # pyglet makes a new X window: the keys held now (F11 itself) are released on the
        # old one, so pyglet would take the next F11 for auto-repeat (its pressed_keys) and
        # imgui would think it still held. Release them here.
        held = getattr(window, "pressed_keys", None)
        if held:
            for symbol in list(held):
                window.dispatch_event("on_key_release", symbol, 0)
            held.clear()
        self._mark_dirty()

    # --- workers -------------------------------------------------------------------------------

    @property
    def render_size(self) -> tuple[int, int]:
        return self._layout.render if self._layout is not None else (256, 256)

    def cpu_current(self) -> bool:
        r = self.cpu_shown
        return r is not None and r.frame is not None and r.matches(self.scene, self.render_size)

    def fixed_current(self) -> bool:
        r = self.fixed_shown
        return r is not None and r.frame is not None and r.matches(self.scene, self.render_size)

    def diff_current(self) -> bool:
        return self.diff is not None and self._diff_key == self._diff_key_now()

    def _diff_key_now(self):
        if not self.cpu_current() or self.gpu.scene is None:
            return None
        if not (self.gpu.scene is self.scene or self.gpu.scene == self.scene):
            return None
        return (id(self.cpu_shown), self.gpu.draws)

    def fixed_applies(self) -> bool:
        return not self.fixed_notes()

    def fixed_notes(self) -> list[str]:
        from .views import fixed_notes  # noqa: PLC0415

        key = self.scene
        if key is not self._fixed_notes_key:
            self._fixed_notes_key = key
            self._fixed_notes = fixed_notes(self.scene)
        return self._fixed_notes

    def fixed_note_text(self) -> str:
        """Why the fixed-function view is not shown, in words."""
        parts = []
        for note in self.fixed_notes():
            if note.startswith("fixed_lecture:"):
                parts.append(self.ui.tr("fixed_lecture") + note.split(":", 1)[1])
            elif note.startswith("error:"):
                parts.append(note.split(":", 1)[1])
            else:
                parts.append(self.ui.tr(note))
        return self.ui.tr("view_fixed") + ": " + "; ".join(parts)

    STATUS_SECONDS = 6.0  # how long a message stays in the menu bar

    def say(self, text: str) -> None:
        """A message in the menu bar, for a few seconds."""
        self.ui.status = text
        self._status_at = time.perf_counter()

    def _poll_workers(self) -> None:
        r = self.cpu_worker.poll()
        if r is not None:
            self._dirty = max(self._dirty, 1)
            if r.frame is not None:
                self.cpu_tex.upload(r.frame.rgba8)
                self.times.add("cpu", r.frame.seconds)
            self.cpu_shown = r
            self._update_diff()
        if self.fixed_worker is not None:
            r = self.fixed_worker.poll()
            if r is not None:
                self._dirty = max(self._dirty, 1)
                if r.frame is not None:
                    self.fixed_tex.upload(r.frame.rgba8)
                self.fixed_shown = r
        got = self.cpu_worker.poll_inspect()
        if got is not None:
            self.inspect_result = got
            self._dirty = max(self._dirty, 1)
        if self.exercise.poll():
            self._dirty = max(self._dirty, 1)
        job = self._live_job
        if job is not None and job[1].done():
            self._live_job = None
            try:
                self._live, self._live_key = job[1].result(), job[0]
            except Exception as e:  # noqa: BLE001  (the numbers are missing, nothing else)
                self._live, self._live_key = None, None
                self.say(f"live_error: {type(e).__name__}: {e}")
            self._dirty = max(self._dirty, 1)
        self._show_exercise()
        while self._messages:
            self.say(self._messages.popleft())

    def _update_diff(self) -> None:
        from .views import diff_heatmap  # noqa: PLC0415

        key = self._diff_key_now()
        if key is None or key == self._diff_key:
            return
        self._diff_gpu = self.gpu.read()
        self.diff = diff_heatmap(self._diff_gpu, self.cpu_shown.frame.rgba8)
        self.diff_tex.upload(self.diff.rgba8)
        self._diff_key = key

    def _show_exercise(self) -> None:
        """The exercise's pictures into their textures once they are rendered: the target
        once per lesson, the attempt after each judgement."""
        lesson = self.lesson
        if lesson is None or lesson.exercise is None:
            return
        if self._target_shown is not lesson:
            got = self.exercise.target(lesson)
            if got is not None:
                self.target_tex.has_image = False
                if got[0] is not None:
                    self.target_tex.upload(got[0])
                self._target_shown = lesson
        c = self.exercise.latest
        if c is not None and c is not self._attempt_shown and c.lesson is lesson:
            if c.attempt is not None:
                self.attempt_tex.upload(c.attempt)
            self._attempt_shown = c

    def exercise_status(self):
        """The exercise's ExerciseStatus for the scene on screen (None without one)."""
        return self.exercise.status(self.lesson, self.scene)

    def live_error(self):
        """The gpu view against the cpu reference (app/analysis/report.py's LiveError), or
        None while the cpu view is not current for the scene on screen or the numbers for
        it are still being computed. Once per difference, when asked (the statistics
        panel), on a thread: it takes milliseconds a frame cannot spare."""
        from ..analysis.report import live_error  # noqa: PLC0415

        if not self.diff_current() or self._diff_gpu is None:
            return None
        key = self._diff_key
        if self._live_key == key:
            return self._live
        if self._live_job is None or self._live_job[0] != key:
            # the arrays are never written again: _update_diff makes new ones
            self._live_job = (key, self._stats_pool.submit(live_error, self._diff_gpu,
                                                           self.cpu_shown.frame))
        return None

    def _render_views(self) -> None:
        """After the GUI has edited the Scene: the gpu view now, the others on their threads."""
        size = self.render_size
        want = (self.scene, size)
        views = self.ui.views
        cpu_wanted = views.get("cpu") or views.get("diff")
        if cpu_wanted and not _same(self._requested, want):
            self.cpu_worker.request(self.scene, size)
            self._requested = want
        if self.fixed_worker is not None and self.ui.views.get("fixed") and self.fixed_applies():
            if not _same(self._fixed_requested, want):
                self.fixed_worker.request(self.scene, size)
                self._fixed_requested = want
        if self.gpu.draw(self.scene, size):
            self.times.add("gpu", self.gpu.seconds)
        self._update_diff()
        self._request_inspect()
        if "lesson" in self.ui.open_panels and self.lesson is not None \
                and self.lesson.exercise is not None:
            # judged once the cpu view has caught up (or failed, or is off): the view comes
            # first on two cores, and a drag is judged where it stops, not all the way
            self.exercise.prepare(self.lesson)
            r = self.cpu_shown
            if not cpu_wanted or (r is not None and r.matches(self.scene, size)):
                self.exercise.request(self.lesson, self.scene)

    def _request_inspect(self) -> None:
        p = self.ui.inspected
        if p is None:
            return
        key = (self.scene, self.render_size, p.x, p.y)
        if self._inspect_requested != key:
            self.cpu_worker.request_inspect(self.scene, self.render_size, p.x, p.y)
            self._inspect_requested = key

    def wait_cpu(self, timeout: float = 10.0) -> bool:
        """Step until the cpu view (and the difference) is current; for tests."""
        end = time.perf_counter() + timeout
        while time.perf_counter() < end:
            self.step()
            if self.cpu_current() and self.diff_current():
                return True
            time.sleep(0.005)
        return False

    def wait_fixed(self, timeout: float = 20.0) -> bool:
        end = time.perf_counter() + timeout
        while time.perf_counter() < end:
            self.step()
            if self.fixed_current() or (self.fixed_shown is not None
                                        and self.fixed_shown.error):
                return self.fixed_current()
            time.sleep(0.01)
        return False

    # --- screenshots -------------------------------------------------------------------------

    def screenshot(self, target: str | None = None, size: tuple[int, int] | None = None
                   ) -> concurrent.futures.Future:
        """Export the window (read back at the end of this frame) or one view rendered at
        `size` (default: ui.shot_size) to a new numbered PNG with the Scene embedded. The
        future gives the path; the status line says where it went."""
        from . import screenshot as shot  # noqa: PLC0415

        target = target or self.ui.shot_target
        size = tuple(size or self.ui.shot_size)
        scene = self.scene
        lesson_path = self.lesson.path if self.lesson is not None else None
        text = shot.metadata(scene, target, lesson_path)
        problem = shot.reload_problem(text)
        folder = self.ui.shot_dir
        base = self.lesson.slug if self.lesson is not None else "argitasuna"
        stem = shot.slug(f"{base}-{target}")
        if target != "window":  # a window shot shows this frame: no "saving" in it
            self.say(self.ui.tr("saving"))

        def write(rgba8):
            return shot.save(folder, stem, rgba8, text)

        if target == "window":
            future: concurrent.futures.Future = concurrent.futures.Future()
            self._shot_window_pending = future
            self._shot_window_args = (write,)
        elif target == "gpu":
            frame = self._gpu_frame(scene, size)
            future = self.writer.submit(write, frame.rgba8)
        elif target == "cpu":
            future = self.writer.submit(lambda: write(_cpu_render(scene, size).rgba8))
        elif target == "diff":
            gpu_rgba = self._gpu_frame(scene, size).rgba8

            def diff_job():
                from .views import diff_heatmap  # noqa: PLC0415

                return write(diff_heatmap(gpu_rgba, _cpu_render(scene, size).rgba8).rgba8)

            future = self.writer.submit(diff_job)
        elif target == "fixed":
            if self.fixed_worker is None:
                raise ValueError("the fixed renderer is off")
            rendered = self.fixed_worker.submit(lambda r: r.render(scene, size))
            future = concurrent.futures.Future()

            def after_fixed(f):
                try:
                    future.set_result(write(f.result().rgba8))
                except BaseException as e:  # noqa: BLE001
                    future.set_exception(e)

            rendered.add_done_callback(after_fixed)
        else:
            raise ValueError(f"unknown screenshot target {target!r}")
        future.add_done_callback(lambda f: self._shot_done(f, problem))
        self.last_shot = future
        return future

    def _gpu_frame(self, scene: Scene, size):
        """The gpu renderer's Frame of `scene` at `size`, in a framebuffer of its own."""
        renderer = self.gpu.renderer
        if renderer is None:
            raise RuntimeError(self.gpu.error or "no gpu renderer")
        try:
            return renderer.render(scene, tuple(size))
        finally:
            self.ctx.screen.use()

    def _read_window_shot(self) -> None:
        future = self._shot_window_pending
        (write,) = self._shot_window_args
        self._shot_window_pending = None
        fb_w, fb_h = self.window.get_framebuffer_size()
        data = self.ctx.screen.read(viewport=(0, 0, fb_w, fb_h), components=4, alignment=1)
        _ = self.ctx.error  # reading the default framebuffer may leave an error flag behind
        rgba = np.frombuffer(data, np.uint8).reshape(fb_h, fb_w, 4)[::-1].copy()
        rgba[..., 3] = 255
        self.say(self.ui.tr("saving"))

        def job():
            try:
                future.set_result(write(rgba))
            except BaseException as e:  # noqa: BLE001
                future.set_exception(e)

        self.writer.submit(job)

    def _shot_done(self, future: concurrent.futures.Future, problem: str | None = None) -> None:
        try:
            path = future.result()
            message = tr("saved_to", self.ui.lang, path=str(path))
            if problem:
                message += " — " + tr("shot_no_reload", self.ui.lang, reason=problem)
            self._messages.append(message)
        except BaseException as e:  # noqa: BLE001
            self._messages.append(tr("save_failed", self.ui.lang, error=str(e)))

    # --- the GUI -----------------------------------------------------------------------------

    def _gui(self) -> None:
        from .views import layout  # noqa: PLC0415

        imgui = self.imgui
        self.font_size = imgui.get_font_size()
        top = self._menu_bar()
        w, h = self.window.get_size()
        visible = self.visible_views()
        aspect, lesson_size = 1.0, None
        if self.lesson is not None and self.lesson.size[1]:
            lesson_size = tuple(self.lesson.size)
            aspect = lesson_size[0] / lesson_size[1]
        self._layout = layout(w, h, top, len(visible), aspect, self.ui.presentation,
                              imgui.get_text_line_height_with_spacing(),
                              imgui.get_frame_height_with_spacing(), lesson_size)
        self._edit_column()
        self._views_window(visible)
        self._info_panels()
        self.sweep_dialog.draw(self.widgets, self.scene, self.ui, self.lesson, self.say)

    def visible_views(self) -> list[str]:
        v = [name for name in VIEWS if self.ui.views.get(name)]
        if "fixed" in v and (self.fixed_worker is None or not self.fixed_applies()):
            v.remove("fixed")
        return v or ["gpu"]

    def _window(self, name: str, rect, title: str | None = None, flags: int = 0) -> bool:
        imgui = self.imgui
        x, y, w, h = rect
        imgui.set_next_window_pos(imgui.ImVec2(x, y))
        imgui.set_next_window_size(imgui.ImVec2(w, h))
        f = (imgui.WindowFlags_.no_move | imgui.WindowFlags_.no_resize
             | imgui.WindowFlags_.no_collapse | imgui.WindowFlags_.no_saved_settings | flags)
        expanded, _ = imgui.begin(f"{title or name}###{name}", None, f)
        return expanded

    def _menu_bar(self) -> float:
        imgui, ui = self.imgui, self.ui
        if not imgui.begin_main_menu_bar():
            return 0.0
        if imgui.begin_menu(ui.tr("menu_lesson")):
            from .panels.lesson import lesson_title  # noqa: PLC0415

            for i, path in enumerate(self.deck.paths):
                lesson = self.deck.lessons.get(path)
                name = lesson_title(lesson, ui.lang) if lesson is not None else path.stem
                if imgui.menu_item(f"{i + 1:02d}  {name}##lesson{i}", "",
                                   i == self.deck.index)[0]:
                    self.goto(i)
            imgui.separator()
            if imgui.menu_item(ui.tr("prev_lesson"), "PgUp", False)[0]:
                self.prev_lesson()
            if imgui.menu_item(ui.tr("next_lesson"), "PgDn", False)[0]:
                self.next_lesson()
            if imgui.menu_item(ui.tr("reset_lesson"), "Ctrl+Home", False)[0]:
                self.reset()
            imgui.separator()
            if imgui.menu_item(ui.tr("quit"), "Ctrl+Q", False)[0]:
                self.closed = True
            imgui.end_menu()
        if imgui.begin_menu(ui.tr("menu_panels")):
            for name in EDIT_PANELS + INFO_PANELS:
                on = name in ui.open_panels
                if imgui.menu_item(ui.tr(f"panel_{name}"), "", on)[0]:
                    (ui.open_panels.discard if on else ui.open_panels.add)(name)
            imgui.end_menu()
        if imgui.begin_menu(ui.tr("menu_views")):
            for name in VIEWS:
                if imgui.menu_item(ui.tr(f"view_{name}"), "", bool(ui.views.get(name)))[0]:
                    ui.views[name] = not ui.views.get(name)
            imgui.separator()
            if imgui.menu_item(ui.tr("reset_camera"), "", False)[0] and self.lesson is not None:
                self.scene = replace(self.scene, camera=self.lesson.scene.camera)
            imgui.end_menu()
        if imgui.begin_menu(ui.tr("menu_display")):
            if imgui.menu_item(ui.tr("presentation"), "F5", ui.presentation)[0]:
                ui.presentation = not ui.presentation
            imgui.separator()
            for lang in ("eu", "en"):
                if imgui.menu_item(ui.tr(f"lang_{lang}"), "", ui.lang == lang)[0]:
                    ui.lang = lang
                    self._set_caption()
            imgui.end_menu()
        if imgui.begin_menu(ui.tr("menu_screenshot")):
            if imgui.menu_item(ui.tr("screenshot"), "F12", False)[0]:
                self.screenshot()
            imgui.end_menu()
        if ui.status and time.perf_counter() - self._status_at > self.STATUS_SECONDS:
            ui.status = ""
        if ui.status:
            imgui.same_line(0, 30)
            imgui.text_disabled(ui.status)
        height = imgui.get_window_height()
        imgui.end_main_menu_bar()
        return height

    def _panel_context(self) -> PanelContext:
        return PanelContext(self.widgets, self.ui, self.lesson)

    def _edit_column(self) -> None:
        imgui = self.imgui
        from .panels import blend, fog, light_model, lights, material, shading  # noqa: PLC0415

        modules = {"shading": shading, "lights": lights, "light_model": light_model,
                   "material": material, "blend": blend, "fog": fog}
        pc = self._panel_context()
        if self._window("edit", self._layout.left, self.ui.tr("scene_title")):
            for name in EDIT_PANELS:
                if name not in self.ui.open_panels:
                    continue
                if imgui.collapsing_header(f"{self.ui.tr('panel_' + name)}###hdr.{name}",
                                           imgui.TreeNodeFlags_.default_open):
                    imgui.push_id(name)
                    imgui.push_item_width(-imgui.get_content_region_avail().x * 0.45)
                    self.scene = modules[name].draw(self.scene, pc)
                    imgui.pop_item_width()
                    imgui.pop_id()
        imgui.end()

    # --- the views ---

    def _views_window(self, visible: list[str]) -> None:
        imgui, ui = self.imgui, self.ui
        lay = self._layout
        title = ui.tr("app_title")
        if self.lesson is not None:
            from .panels.lesson import lesson_title  # noqa: PLC0415

            title = f"{lesson_title(self.lesson, ui.lang)}"
        flags = imgui.WindowFlags_.no_scrollbar | imgui.WindowFlags_.no_scroll_with_mouse
        if self._window("views", lay.views, title, flags):
            self._shot_toolbar()
            iw, ih = lay.image
            for k, name in enumerate(visible):
                if k:
                    imgui.same_line()
                imgui.begin_group()
                self._view(name, iw, ih)
                imgui.end_group()
        imgui.end()

    def _shot_toolbar(self) -> None:
        imgui, ui, w = self.imgui, self.ui, self.widgets
        if w.button("shot.take", ui.tr("screenshot")):
            self.screenshot()
        imgui.same_line()
        targets = ["window", *[v for v in VIEWS if v != "fixed" or self.fixed_worker]]
        labels = [ui.tr("shot_window"), *[ui.tr(f"view_{v}") for v in targets[1:]]]
        imgui.set_next_item_width(170)
        _, ui.shot_target = w.choice("shot.target", "", ui.shot_target, targets, labels,
                                     radio=False)
        if ui.shot_target != "window":
            imgui.same_line()
            imgui.set_next_item_width(110)
            sizes = list(SHOT_SIZES)
            if self.lesson is not None and tuple(self.lesson.size) not in sizes:
                sizes.insert(0, tuple(self.lesson.size))
            names = [f"{a}x{b}" for a, b in sizes]
            current = tuple(ui.shot_size) if tuple(ui.shot_size) in sizes else sizes[0]
            changed, i = imgui.combo(f"{ui.tr('shot_size')}##shot.size", sizes.index(current),
                                     names)
            ui.shot_size = sizes[i]
        imgui.same_line()
        hint, note = self._toolbar_texts(imgui.get_content_region_avail().x)
        if hint:
            imgui.text_disabled(hint)
        if note:
            # the fixed-function view steps aside: a short note, the reasons on hover
            if hint:
                imgui.same_line()
            imgui.text_colored(imgui.ImVec4(1.0, 0.8, 0.4, 1.0), note)
            mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
            self.widgets.rects["views.fixed_note"] = (mn.x, mn.y, mx.x, mx.y)
            self.widgets.values["views.fixed_note"] = note
            if imgui.is_item_hovered():
                imgui.set_tooltip(self.fixed_note_text() + ("" if hint else
                                                           "\n" + ui.tr("drag_hint")))

    def _toolbar_texts(self, room: float) -> tuple[str, str]:
        """The drag hint and the fixed-function note that fit in `room` pixels of the
        toolbar: the note in full, then shorter, then the hint left out (the note's tooltip
        says it then). Large fonts at 1280x720 do not fit the full pair."""
        imgui, ui = self.imgui, self.ui
        hint = ui.tr("drag_hint")
        if not (ui.views.get("fixed") and self.fixed_worker is not None
                and not self.fixed_applies()):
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

    def _view(self, name: str, iw: float, ih: float) -> None:
        imgui, ui = self.imgui, self.ui
        imgui.text(ui.tr(f"view_{name}"))
        pos = imgui.get_cursor_screen_pos()
        imgui.invisible_button(f"view.{name}", imgui.ImVec2(iw, ih))
        mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        self.widgets.rects[f"view.{name}"] = (mn.x, mn.y, mx.x, mx.y)
        self._view_input(name, mn, iw, ih)
        dl = imgui.get_window_draw_list()
        p0, p1 = imgui.ImVec2(pos.x, pos.y), imgui.ImVec2(pos.x + iw, pos.y + ih)
        has_image = {"gpu": self.gpu.texture is not None and self.gpu.renderer is not None,
                     "cpu": self.cpu_tex.has_image, "diff": self.diff is not None,
                     "fixed": self.fixed_tex.has_image}[name]
        if not has_image:  # an opaque image needs no backdrop (llvmpipe pays for each layer)
            dl.add_rect_filled(p0, p1, imgui.get_color_u32(imgui.ImVec4(0.0, 0.0, 0.0, 1.0)))
        status, overlay = "", None
        if name == "gpu":
            if self.gpu.texture is not None and self.gpu.renderer is not None:
                # the framebuffer's row 0 is the bottom: flip it with the uv
                dl.add_image(imgui.ImTextureRef(self.gpu.texture.glo), p0, p1,
                             imgui.ImVec2(0, 1), imgui.ImVec2(1, 0))
                status = f"{self.gpu.seconds * 1000:.1f} ms"
            else:
                overlay = ui.tr("unavailable")
                status = self.gpu.error or ""
        elif name == "cpu":
            if self.cpu_tex.has_image:
                dl.add_image(imgui.ImTextureRef(self.cpu_tex.glo), p0, p1)
            r = self.cpu_shown
            if r is not None and r.error and r.frame is None:
                overlay, status = ui.tr("unavailable"), r.error
            elif not self.cpu_current():
                overlay = ui.tr("computing")
            else:
                status = f"{r.frame.seconds * 1000:.0f} ms"
        elif name == "diff":
            if self.diff is not None:
                dl.add_image(imgui.ImTextureRef(self.diff_tex.glo), p0, p1)
            if not self.diff_current():
                overlay = ui.tr("waiting_cpu")
        elif name == "fixed":
            if self.fixed_tex.has_image:
                dl.add_image(imgui.ImTextureRef(self.fixed_tex.glo), p0, p1)
            r = self.fixed_shown
            if r is not None and r.frame is None and r.error:
                overlay, status = ui.tr("unavailable"), r.error
            elif not self.fixed_current():
                overlay = ui.tr("computing")
            else:
                status = f"{r.frame.seconds * 1000:.1f} ms · {r.frame.info.get('fixed_mode', '')}"
        p = ui.inspected
        if p is not None:  # the same pixel in every view: where the inspector reads
            self._mark_pixel(dl, pos, iw, ih, p, p.view == name)
        if overlay:
            pad = 4
            dl.add_rect_filled(imgui.ImVec2(pos.x, pos.y),
                               imgui.ImVec2(pos.x + imgui.calc_text_size(overlay).x + 2 * pad,
                                            pos.y + imgui.get_text_line_height() + 2 * pad),
                               imgui.get_color_u32(imgui.ImVec4(0.0, 0.0, 0.0, 0.7)))
            dl.add_text(imgui.ImVec2(pos.x + pad, pos.y + pad),
                        imgui.get_color_u32(imgui.ImVec4(1.0, 0.85, 0.3, 1.0)), overlay)
        if name == "diff":
            self._diff_scale(iw)
        else:
            imgui.push_text_wrap_pos(imgui.get_cursor_pos_x() + iw)
            imgui.text_disabled(status or " ")
            imgui.pop_text_wrap_pos()

    def _mark_pixel(self, dl, pos, iw, ih, p: Pixel, pointed: bool) -> None:
        imgui = self.imgui
        rw, rh = self.render_size
        cx = pos.x + (p.x + 0.5) * iw / rw
        cy = pos.y + (p.y + 0.5) * ih / rh
        alpha = 0.9 if pointed else 0.55
        col = imgui.get_color_u32(imgui.ImVec4(0.2, 1.0, 0.4, alpha))
        dl.add_circle(imgui.ImVec2(cx, cy), max(5.0, 0.5 * iw / rw), col, 12, 1.5)

    def _diff_scale(self, iw: float) -> None:
        """The heat map's scale: the ramp from 0 to its top, in 1/255, and the numbers."""
        from .views import heat_color  # noqa: PLC0415

        imgui, ui = self.imgui, self.ui
        scale = self.diff.scale if self.diff is not None else 4
        pos = imgui.get_cursor_screen_pos()
        dl = imgui.get_window_draw_list()
        bar_h = 8.0
        stops = 8
        for k in range(stops):
            a, b = k / stops, (k + 1) / stops
            ca = imgui.get_color_u32(imgui.ImVec4(*heat_color(a), 1.0))
            cb = imgui.get_color_u32(imgui.ImVec4(*heat_color(b), 1.0))
            dl.add_rect_filled_multi_color(imgui.ImVec2(pos.x + a * iw, pos.y),
                                           imgui.ImVec2(pos.x + b * iw, pos.y + bar_h),
                                           ca, cb, cb, ca)
        imgui.dummy(imgui.ImVec2(iw, bar_h))
        # the numbers under the bar: 0, the middle and the top of the scale
        y = imgui.get_cursor_screen_pos().y
        col = imgui.get_color_u32(imgui.Col_.text_disabled)
        for t, label in ((0.0, "0"), (0.5, f"{scale // 2}"), (1.0, f"{scale}/255")):
            tw = imgui.calc_text_size(label).x
            x = min(max(pos.x + t * iw - tw / 2, pos.x), pos.x + iw - tw)
            dl.add_text(imgui.ImVec2(x, y), col, label)
        imgui.dummy(imgui.ImVec2(iw, imgui.get_text_line_height()))
        if self.diff is not None and self.diff_current():
            imgui.text_disabled(ui.tr("diff_max", max=self.diff.max,
                                      share=f"{self.diff.share_over_2:.2f}"))
        else:
            imgui.text_disabled(" ")

    def _view_input(self, name: str, mn, iw: float, ih: float) -> None:
        """Drag: orbit; wheel: zoom; hover: inspect; click without dragging: pin."""
        from .views import ORBIT_DEG_PER_PIXEL, orbit, zoom  # noqa: PLC0415

        imgui, ui = self.imgui, self.ui
        io = imgui.get_io()
        rw, rh = self.render_size
        if imgui.is_item_activated():
            self._drag_start = (io.mouse_pos.x, io.mouse_pos.y)
        if imgui.is_item_active():
            d = io.mouse_delta
            if d.x or d.y:
                cam = orbit(self.scene.camera, -d.x * ORBIT_DEG_PER_PIXEL,
                            d.y * ORBIT_DEG_PER_PIXEL)
                self.scene = replace(self.scene, camera=cam)
        if imgui.is_item_hovered():
            if io.mouse_wheel:
                self.scene = replace(self.scene, camera=zoom(self.scene.camera, io.mouse_wheel))
            x = int((io.mouse_pos.x - mn.x) / iw * rw)
            y = int((io.mouse_pos.y - mn.y) / ih * rh)
            if 0 <= x < rw and 0 <= y < rh:
                ui.hover = Pixel(name, x, y)
        if imgui.is_item_deactivated() and self._drag_start is not None:
            sx, sy = self._drag_start
            if abs(io.mouse_pos.x - sx) + abs(io.mouse_pos.y - sy) < 3 and ui.hover:
                ui.pinned = Pixel(ui.hover.view, ui.hover.x, ui.hover.y)
            self._drag_start = None

    # --- lesson, formula, inspector, GL code, stats ---

    def _info_panels(self) -> None:
        imgui, ui = self.imgui, self.ui
        names = [n for n in INFO_PANELS if n in ui.open_panels]
        if not names:
            return
        x, y, w, h = self._layout.bottom
        cols = names if len(names) <= 3 else names[:2] + [names[2:]]
        widths = self._column_widths(cols, w)
        for k, (col, cw) in enumerate(zip(cols, widths, strict=True)):
            rect = (x, y, cw, h)
            x += cw
            if isinstance(col, list):
                if self._window(f"info{k}", rect, " / ".join(ui.tr(f"panel_{n}") for n in col)):
                    if imgui.begin_tab_bar(f"tabs{k}"):
                        for n in col:
                            if imgui.begin_tab_item(f"{ui.tr('panel_' + n)}###tab.{n}")[0]:
                                self._info_panel(n)
                                imgui.end_tab_item()
                        imgui.end_tab_bar()
                imgui.end()
            else:
                flags = self.imgui.WindowFlags_.horizontal_scrollbar if col in (
                    "formula", "inspector") else 0
                if self._window(f"info.{col}", rect, ui.tr(f"panel_{col}"), flags):
                    self._info_panel(col)
                imgui.end()

    @staticmethod
    def _column_widths(cols, w: float) -> list[float]:
        weights = {"lesson": 1.0, "formula": 1.25, "inspector": 0.9, "glcode": 1.0, "stats": 0.8}
        ws = [weights.get(c, 1.0) if isinstance(c, str) else 1.0 for c in cols]
        total = sum(ws)
        return [w * x / total for x in ws]

    def _info_panel(self, name: str) -> None:
        from .panels import formula, glcode, inspector, lesson, stats  # noqa: PLC0415

        pc = self._panel_context()
        ui = self.ui
        if name == "lesson":
            titles = []
            for i, path in enumerate(self.deck.paths):
                le = self.deck.lessons.get(path)
                titles.append(f"{i + 1:02d} " + (lesson.lesson_title(le, ui.lang) if le else
                                                 path.stem))
            action = lesson.draw(pc, self.lesson, titles, self.deck.index, self.lesson_error,
                                 self.md, self._exercise_view())
            if action is not None:
                kind, arg = action
                if kind == "goto":
                    self.goto(arg)
                elif kind == "reset":
                    self.reset()
        elif name == "formula":
            # the pixel's numbers: the fragment that was written last there (the top one)
            data = self.inspector_data()
            frags = data.terms.fragments if data.terms and not data.pending else None
            entry = frags[-1] if frags else None
            p = data.pixel
            key = (p.x, p.y) if entry is not None else None
            text = self.formula.get(self.scene, self.lesson, ui.lang, entry, key)
            formula.draw(pc, self.formula, text, self.md)
        elif name == "inspector":
            if inspector.draw(pc, self.inspector_data()):
                ui.pinned = None
        elif name == "glcode":
            text = self.glcode.get(self.scene, self.render_size)
            if glcode.draw(pc, text, self.mono):
                self.copy_to_clipboard(text)
        elif name == "stats":
            stats.draw(pc, self.stats(), self.times)

    def _exercise_view(self):
        from .panels.lesson import ExerciseView  # noqa: PLC0415

        status = self.exercise_status()
        if status is None:
            return None
        target = self.target_tex if self._target_shown is self.lesson and \
            self.target_tex.has_image else None
        attempt = self.attempt_tex if self._attempt_shown is not None and \
            self._attempt_shown.lesson is self.lesson and self.attempt_tex.has_image else None
        failure = None
        got = self.exercise.target(self.lesson)
        if got is not None:
            failure = got[1]
        return ExerciseView(status, target, attempt, failure)

    def inspector_data(self):
        from .panels.inspector import InspectorData  # noqa: PLC0415

        ui = self.ui
        p = ui.inspected
        w, h = self.render_size
        if p is None or not (0 <= p.x < w and 0 <= p.y < h):  # the views were resized
            return InspectorData()
        data = InspectorData(pixel=p, pinned=ui.pinned is not None)
        r = self.inspect_result
        size = self.render_size
        if r is not None and r[2] == p.x and r[3] == p.y and tuple(r[1]) == tuple(size) \
                and (r[0] is self.scene or r[0] == self.scene):
            data.terms = r[4]
        else:
            data.pending = True
        if self.gpu.scene is not None:  # read back once per gpu draw: a read stalls llvmpipe
            key = (self.gpu.draws, p.x, p.y)
            if self._gpu_pixel_key != key:
                self._gpu_pixel_key, self._gpu_pixel = key, self.gpu.pixel(p.x, p.y)
            data.gpu = self._gpu_pixel
        if self.cpu_current() and p.y < self.cpu_shown.frame.rgba8.shape[0] \
                and p.x < self.cpu_shown.frame.rgba8.shape[1]:
            data.cpu = self.cpu_shown.frame.rgba8[p.y, p.x].copy()
        return data

    def gl_renderer(self) -> str:
        return f"{self.ctx.info.get('GL_RENDERER', '?')} ({self.ctx.info.get('GL_VERSION', '?')})"

    def copy_to_clipboard(self, text: str) -> None:
        self.clipboard = text
        try:
            self.window.set_clipboard_text(text)
        except Exception:  # noqa: BLE001  (a headless window has no clipboard)
            pass
        self.say(self.ui.tr("copied"))

    def stats(self) -> dict[str, str]:
        from ..core.features import Features  # noqa: PLC0415

        out = {}
        if self.times.series("frame").size:
            out["frame_time"] = f"{self.times.median_ms('frame'):.1f} ms"
        tr = self.ui.tr
        gpu_median = self.times.median_ms("gpu")
        out["gpu_time"] = f"{self.gpu.seconds * 1000:.2f} ms"
        if gpu_median == gpu_median:  # not NaN: there were draws
            out["gpu_time"] = tr("median_of", last=out["gpu_time"],
                                 median=f"{gpu_median:.2f} ms")
        if self.cpu_shown is not None and self.cpu_shown.frame is not None:
            out["cpu_time"] = tr("median_of",
                                 last=f"{self.cpu_shown.frame.seconds * 1000:.0f} ms",
                                 median=f"{self.times.median_ms('cpu'):.0f} ms")
        if self.fixed_shown is not None and self.fixed_shown.frame is not None:
            out["fixed_time"] = f"{self.fixed_shown.frame.seconds * 1000:.1f} ms"
        live = self.live_error()
        if not (self.ui.views.get("cpu") or self.ui.views.get("diff")):
            out["live_error"] = self.ui.tr("live_off")
        elif live is None:
            out["live_error"] = self.ui.tr("computing")
        else:
            out["live_max"] = f"{live.max_abs:.0f}/255"
            out["live_rmse"] = f"{live.rmse:.2f}/255"
            out["live_over_2"] = f"{live.over_2 * 100:.2f} %"
            out["live_pixels"] = f"{live.pixels}"
        w, h = self.render_size
        out["view_size"] = f"{w}x{h}"
        out["features"] = Features.from_scene(self.scene).describe()
        return out


def _same(a: tuple | None, b: tuple) -> bool:
    """(scene, size) pairs: the same scene object (cheap) or an equal one, the same size."""
    if a is None:
        return False
    return tuple(a[1]) == tuple(b[1]) and (a[0] is b[0] or a[0] == b[0])


def _cpu_render(scene: Scene, size):
    from ..cpu.pipeline import CpuRenderer  # noqa: PLC0415

    return CpuRenderer().render(scene, tuple(size))
