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

import concurrent.futures
import os
import sys
import threading
import time
from dataclasses import replace
from pathlib import Path

from ..core.model import Scene
from .edits import Edits
from .heap import HeapTrimmer
from .state import (
    EDIT_PANELS,
    LESSONS_DIR,
    VIEWS,
    LessonDeck,
    PanelContext,
    UiState,
    both,
    panels_for,
)

DEFAULT_WINDOW = (1280, 720)
PRESENTATION_FONT_SCALE = 1.5
BASE_FONT_SIZE = 16.0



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

    if not headless:
        from .x11_selections import mend  # noqa: PLC0415

        mend()  # file drops and the clipboard, which pyglet's X11 window mishandles
    return pyglet


def _has_display() -> bool:
    if not sys.platform.startswith("linux"):
        return True
    return bool(os.environ.get("DISPLAY"))


def run_viewer(target: str | None, presentation: bool = False, lang: str | None = None
               ) -> int:
    """Open the viewer on `target` (a lesson file, a screenshot PNG, or None for the first
    lesson) and run it until the window closes. Without a display it says so and returns 2.
    The language, presentation mode, window size and recent files come from the config
    file (app/ui/config.py; `lang` and `presentation` from the command line win) and go
    back to it on exit. ARGITASUNA_HEADLESS=1 runs it on a headless window (for scripts),
    ARGITASUNA_FRAMES=N stops it after N frames."""
    from ..contexts import NoContextError  # noqa: PLC0415
    from . import config as cfg  # noqa: PLC0415

    headless = os.environ.get("ARGITASUNA_HEADLESS") == "1"
    if not headless and not _has_display():
        print(both("no_display"), file=sys.stderr)
        return 2
    settings, problem = cfg.load()
    if problem:  # reported, never fatal
        print(f"argitasuna: {problem}", file=sys.stderr)
    try:
        app = ViewerApp(target, headless=headless,
                        presentation=presentation or settings.presentation,
                        size=settings.window, lang=lang or settings.lang,
                        recent=settings.recent)
    except TargetError as e:
        print(f"argitasuna: {e}", file=sys.stderr)
        return 2
    except NoContextError as e:  # no OpenGL window can be opened here
        print(f"argitasuna: {e}", file=sys.stderr)
        return 2
    if problem:
        app.say(problem)
    try:
        frames = os.environ.get("ARGITASUNA_FRAMES")
        app.run(int(frames) if frames else None)
        try:
            cfg.save(app.settings())
        except OSError as e:
            print(f"argitasuna: {cfg.config_path()}: not saved ({e})", file=sys.stderr)
    finally:
        app.close()
    return 0


class ViewerApp:
    def __init__(self, target: str | Path | None = None, headless: bool = False,
                 size: tuple[int, int] = DEFAULT_WINDOW, presentation: bool = False,
                 lessons_dir: Path | None = None, fixed: bool = True,
                 shot_dir: Path | None = None, lang: str = "eu",
                 recent: list[str] | None = None):
        self.headless = headless
        self.ui = UiState(presentation=presentation, lang=lang)
        self.recent: list[str] = list(recent or [])  # files opened, newest first
        if shot_dir is not None:
            self.ui.shot_dir = Path(shot_dir)
        self.deck = LessonDeck.from_dir(lessons_dir or LESSONS_DIR)
        self.lesson = None
        self.lesson_error: str | None = None
        self.scene = Scene()
        self.edits = Edits()  # each lesson's edited Scene and its undo / redo
        self._open_target(target)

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
                                               caption=self._caption())
        except Exception as e:  # noqa: BLE001  (pyglet's import, display or config refusal)
            from ..contexts import NoContextError, viewer_refusal  # noqa: PLC0415

            raise NoContextError(viewer_refusal(e), "viewer") from e
        self.caption = self._caption()
        import moderngl  # noqa: PLC0415

        self.ctx = moderngl.create_context()
        # a software rasterizer (llvmpipe here) or a headless window: see step()
        renderer = self.ctx.info.get("GL_RENDERER", "").lower()
        self._finish_before_swap = headless or any(
            name in renderer for name in ("llvmpipe", "softpipe", "swrast"))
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
        self.heap = HeapTrimmer()
        self._status_at = 0.0
        dirty = self._mark_dirty
        self.window.push_handlers(
            on_mouse_motion=dirty, on_mouse_press=dirty, on_mouse_release=dirty,
            on_mouse_drag=dirty, on_mouse_scroll=dirty, on_key_release=dirty, on_text=dirty,
            on_resize=dirty, on_expose=dirty, on_activate=dirty,
        )
        self.window.push_handlers(on_key_press=self._on_key_press, on_close=self._on_close,
                                  on_file_drop=self._on_file_drop)
        # A key no handler takes ends in pyglet's own Window.on_key_press, which closes the
        # window on Esc: a student leaving a text field with Esc lost the viewer. Esc only
        # leaves a field, the help or presentation mode (_on_key_press); Ctrl+Q quits.
        self.window.on_key_press = lambda symbol, modifiers: None
        self._windowed_size: tuple[int, int] | None = None  # before F11
        self.scene_changed_at = time.perf_counter()
        self.clipboard = ""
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
        self._remember(path)

    def _remember(self, path) -> None:
        from .config import Config  # noqa: PLC0415

        c = Config(recent=self.recent)
        c.remember(path)
        self.recent = c.recent

    def settings(self):
        """What the config file keeps of this session (app/ui/config.py)."""
        from .config import Config  # noqa: PLC0415

        size = self._windowed_size or tuple(self.window.get_size())
        return Config(lang=self.ui.lang, presentation=self.ui.presentation,
                      window=(max(int(size[0]), 640), max(int(size[1]), 480)),
                      recent=list(self.recent))

    def open_file(self, path) -> bool:
        """A dropped (or recent) file: a lesson TOML, an OBJ (a new object in this scene)
        or a screenshot PNG. What went wrong is said in the status line, in one line."""
        from dataclasses import replace as _replace  # noqa: PLC0415

        from ..core.lesson import LessonError  # noqa: PLC0415
        from ..core.model import Object  # noqa: PLC0415

        path = Path(path)
        tr = self.ui.tr
        suffix = path.suffix.lower()
        if suffix not in (".toml", ".obj", ".png"):
            self.say(tr("open_unknown", path=str(path)))
            return False
        if not path.is_file():
            self.say(tr("open_failed", error=f"{path}: no such file"))
            return False
        try:
            if suffix == ".obj":
                from ..core.obj import read_obj  # noqa: PLC0415

                read_obj(path)  # a broken OBJ is refused here, not in a renderer
                obj = Object(mesh=str(path.absolute()))
                self.scene = _replace(self.scene, objects=(*self.scene.objects, obj))
                self.ui.selected_object = len(self.scene.objects) - 1
                self.say(tr("obj_added", path=str(path)))
            else:
                before = self.lesson_error
                self._open_target(path)
                if self.lesson_error and self.lesson_error != before:
                    self.say(tr("open_failed", error=self.lesson_error))
                    return False
                self.say(tr("opened", path=str(path)))
        except (TargetError, LessonError, ValueError, OSError) as e:
            self.say(tr("open_failed", error=str(e).splitlines()[0] if str(e) else
                        type(e).__name__))
            return False
        self._remember(path)
        return True

    def save_lesson(self):
        """Ctrl+S: the edited scene as a new lesson file beside the screenshots (never over
        another file). The path, or None when it could not be written (said in the status
        line)."""
        from .files import save_lesson  # noqa: PLC0415

        try:
            path = save_lesson(self.scene, self.lesson, self.ui.shot_dir)
        except OSError as e:
            self.say(self.ui.tr("save_failed", error=str(e)))
            return None
        self.say(self.ui.tr("lesson_saved", path=str(path)))
        self._remember(path)
        return path

    def _on_file_drop(self, x, y, paths) -> None:
        for p in paths:
            self.open_file(p)
        self._mark_dirty()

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
            # Roboto has no ⊗, ‖, ≤, Σ...: the math font fills in what it lacks (a variant's
            # label, the inspector's "a_glob ⊗ m_amb" showed a missing-glyph box)
            math = fonts / "latex" / "latinmodern-math.otf"
            if math.exists():
                merge = imgui.ImFontConfig()
                merge.merge_mode = True
                io.fonts.add_font_from_file_ttf(str(math), BASE_FONT_SIZE, merge)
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
        self.md.setup(self.ctx)  # imgui_md's fonts; the formulas in textures of ours
        self.widgets = Widgets()
        from .panels.sweep_dialog import SweepDialog  # noqa: PLC0415

        self.sweep_dialog = SweepDialog()  # a slider's right click: "Sweep this value..."
        self.widgets.on_context = self.sweep_dialog.context_menu

    def _setup_views(self, fixed: bool) -> None:
        from .files import Files  # noqa: PLC0415
        from .panels.formula import FormulaText  # noqa: PLC0415
        from .panels.glcode import GlCode  # noqa: PLC0415
        from .viewset import ViewSet  # noqa: PLC0415

        self.views = ViewSet(self.ctx, fixed)  # renderers, workers, textures, difference
        self.files = Files()  # screenshots
        self.formula = FormulaText()
        self.glcode = GlCode()

    # What the views own, under the names the tests and benchmarks know.
    gpu = property(lambda self: self.views.gpu)
    cpu_worker = property(lambda self: self.views.cpu_worker)
    fixed_worker = property(lambda self: self.views.fixed_worker)
    exercise = property(lambda self: self.views.exercise)
    times = property(lambda self: self.views.times)
    cpu_shown = property(lambda self: self.views.cpu_shown)
    fixed_shown = property(lambda self: self.views.fixed_shown)
    diff = property(lambda self: self.views.diff)
    inspect_result = property(lambda self: self.views.inspect_result)
    target_tex = property(lambda self: self.views.target_tex)
    attempt_tex = property(lambda self: self.views.attempt_tex)
    retired = property(lambda self: self.views.retired)
    last_shot = property(lambda self: self.files.last_shot)

    # --- the frame loop --------------------------------------------------------------------

    def run(self, max_frames: int | None = None) -> None:
        """Frames until the window closes (or `max_frames` steps), at most 60 a second, and
        one at once when a worker finishes a render (the coarse orbit view, the cpu view)."""
        n = 0
        while not self.closed and (max_frames is None or n < max_frames):
            n += 1
            t0 = time.perf_counter()
            self.views.ready.clear()  # before the step: a result posted during it wakes us
            self.step()
            self.wait_for_work(1.0 / 60.0 - (time.perf_counter() - t0))

    def wait_for_work(self, seconds: float) -> None:
        """Sleep `seconds`, or less when a worker has a result to show: it is drawn in the
        frame after it arrives, not at the next 1/60 s tick (on an orbit, up to a frame's
        worth of the coarse view's 50 ms), or more while the orbit's coarse frame is being
        rendered (ViewSet.wait_seconds)."""
        seconds = self.views.wait_seconds(seconds)
        if seconds > 0:
            self.views.ready.wait(seconds)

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
        style.font_scale_main = self._font_scale()
        self.inputs.process_inputs()
        imgui.backends.opengl3_new_frame()
        imgui.new_frame()
        self.widgets.begin_frame()
        self.md.begin_frame()  # the last frame is drawn: formula textures may go now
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
        self.views.retired.flush()  # imgui has drawn the textures this frame named
        self._check_gl("frame")
        if self.files.window_pending is not None:
            self.files.read_window(self.ctx, (fb_w, fb_h))
            self.say(self.ui.tr("saving"))
        if self._finish_before_swap:
            # A headless pbuffer's swap does not wait for the frame, and llvmpipe then queued
            # frame after frame: a headless viewer stepped without pause grew by 300 KB a
            # frame (1.7 GB in 6000 frames). In an X window llvmpipe's swap does wait, but
            # more slowly than glFinish: 1920x1080 drag frames took 20-23 ms with the swap
            # alone, 16-18 ms with glFinish first (Xvfb; the swap then only copies, 1.6 ms).
            self.ctx.finish()
        self.window.flip()
        self.times.add("frame", time.perf_counter() - t0)
        self._dirty = max(self._dirty - 1, 0)
        drawn = self._state_key()
        if drawn != state_before:  # the GUI changed something: show it in one more frame
            self._dirty = max(self._dirty, 1)
        self._drawn_state = drawn
        self._drawn_at = time.perf_counter()
        self.heap.maybe(busy=imgui.is_any_item_active())  # freed memory back, now and then
        return True

    # Frames after an input event: imgui settles hover, active and release states over a
    # couple of frames.
    FRAMES_AFTER_EVENT = 3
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
        if self._dirty > 0 or self.widgets.inject or self.files.window_pending is not None:
            return True
        if self.imgui.get_io().want_text_input:
            return True  # a blinking cursor
        if time.perf_counter() - self._drawn_at > self.MAX_IDLE_SECONDS:
            return True
        return self._state_key() != self._drawn_state

    def close(self) -> None:
        if getattr(self, "_finished", False):
            return
        self._finished = True
        self.closed = True
        self.views.close_workers()
        self.files.close()
        imgui = self.imgui
        self.sweep_dialog.close()
        self.md.shutdown()
        imgui.backends.opengl3_shutdown()
        self.implot.destroy_context(self.implot_ctx)
        imgui.destroy_context(self.imgui_ctx)
        self.views.release()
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
        if symbol == key.F1:
            self.ui.show_help = not self.ui.show_help
            return handled
        if symbol == key.F11:  # after this frame's events: pyglet remakes the X window
            self._toggle_fullscreen = True
            return handled
        if symbol == key.F12:
            self.screenshot()
            return handled
        if symbol == key.ESCAPE and self.imgui.get_io().want_text_input:
            return None  # imgui's: it leaves the text field
        if symbol == key.ESCAPE and self.ui.show_help:
            self.ui.show_help = False
            return handled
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
        if symbol == key.TAB and self.ui.presentation:  # the edit panels in and out
            self.ui.panels_folded = not self.ui.panels_folded
            return handled
        ctrl = modifiers & key.MOD_CTRL
        if ctrl and symbol == key.Z:
            (self.redo if modifiers & key.MOD_SHIFT else self.undo)()
            return handled
        if ctrl and symbol == key.Y:
            self.redo()
            return handled
        if ctrl and symbol == key.S:
            self.save_lesson()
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
        if not window.fullscreen:
            self._windowed_size = tuple(window.get_size())
        window.set_fullscreen(not window.fullscreen)
        if not window.fullscreen:
            self._windowed_size = None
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
        return self.views.cpu_current(self.scene, self.render_size)

    def fixed_current(self) -> bool:
        return self.views.fixed_current(self.scene, self.render_size)

    def diff_current(self) -> bool:
        return self.views.diff_current(self.scene, self.render_size)

    def fixed_applies(self) -> bool:
        return self.views.fixed_applies(self.scene)

    def fixed_notes(self) -> list[str]:
        return self.views.fixed_notes(self.scene)

    STATUS_SECONDS = 6.0  # how long a message stays in the menu bar

    def say(self, text: str) -> None:
        """A message in the menu bar, for a few seconds."""
        self.ui.status = text
        self._status_at = time.perf_counter()

    def _poll_workers(self) -> None:
        if self.views.poll(self.scene, self.render_size, self.lesson):
            self._dirty = max(self._dirty, 1)
        for queue in (self.views.messages, self.files.messages):
            while queue:
                self.say(queue.popleft())

    def exercise_status(self):
        """The exercise's ExerciseStatus for the scene on screen (None without one)."""
        return self.views.exercise.status(self.lesson, self.scene)

    def live_error(self):
        return self.views.live_error(self.scene, self.render_size)

    def _render_views(self) -> None:
        """After the GUI has edited the Scene: the gpu view now, the others on their threads."""
        self.views.render(self.scene, self.render_size, self.ui.views, self.lesson,
                          "lesson" in self.ui.open_panels, self.ui.inspected)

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
        target = target or self.ui.shot_target
        future = self.files.screenshot(self.scene, self.lesson, self.ui, self.views, target,
                                       size)
        if target != "window":  # a window shot shows this frame: no "saving" in it
            self.say(self.ui.tr("saving"))
        return future

    # --- the GUI -----------------------------------------------------------------------------

    def _gui(self) -> None:
        from .panels import help as help_panel  # noqa: PLC0415
        from .panels import info, menu, views_window  # noqa: PLC0415
        from .panels.lesson import lesson_title  # noqa: PLC0415
        from .views import layout  # noqa: PLC0415

        imgui, ui = self.imgui, self.ui
        self.font_size = imgui.get_font_size()
        if ui.status and time.perf_counter() - self._status_at > self.STATUS_SECONDS:
            ui.status = ""
        pc = self._panel_context()
        top, actions = menu.draw(pc, self.deck, self._fullscreen(), self.recent)
        w, h = self.window.get_size()
        visible = self.visible_views()
        aspect, lesson_size = 1.0, None
        if self.lesson is not None and self.lesson.size[1]:
            lesson_size = tuple(self.lesson.size)
            aspect = lesson_size[0] / lesson_size[1]
        self._layout = layout(w, h, top, len(visible), aspect, ui.presentation,
                              imgui.get_text_line_height_with_spacing(),
                              imgui.get_frame_height_with_spacing(), lesson_size,
                              folded=ui.panels_folded)
        if self._layout.left[2] > 0:
            self._edit_column()
        title = lesson_title(self.lesson, ui.lang) if self.lesson is not None \
            else ui.tr("app_title")
        self.views.poll_coarse()  # the orbit's newest coarse frame, if it came meanwhile
        frame = views_window.ViewsFrame(pc, self.views, self.scene, self._layout, visible,
                                        self.lesson)
        self.scene, shown = views_window.draw(frame, self._window, title)
        if "camera" in shown:  # the cpu view's coarse frame, asked for before the panels
            self.views.camera_moved(self.scene, self.render_size, ui.views)
            shown = [a for a in shown if a != "camera"]
        actions += [(a,) for a in shown]
        sources = info.InfoFrame(pc, self.views, self.scene, self.render_size, self.deck,
                                 self.lesson, self.lesson_error, self.md, self.formula,
                                 self.glcode, self.mono)
        if self._layout.side is not None:  # presentation: the formula over the lesson
            actions += info.draw(sources, self._layout.side, self._window,
                                 ["formula", "lesson"], vertical=True)
        elif ui.presentation:  # presentation: the formula and the lesson under the views
            actions += info.draw(sources, self._layout.bottom, self._window,
                                 ["formula", "lesson"])
        else:
            actions += info.draw(sources, self._layout.bottom, self._window,
                                 font_scale=self._font_scale())
        self.sweep_dialog.draw(self.widgets, self.scene, self.ui, self.lesson, self.say)
        help_panel.draw(pc, (w, h), self.about() if ui.show_help else None)
        for action in actions:
            self._do(*action)

    def about(self) -> list[tuple[str, str]]:
        """The help window's About lines: the version and each OpenGL view's context."""
        from ..cli import _version  # noqa: PLC0415
        from ..contexts import describe_window  # noqa: PLC0415

        tr = self.ui.tr
        fixed = self.views.gl_contexts().get("fixed") or tr(
            "about_not_yet" if self.views.fixed_worker is not None else "about_off")
        return [("Argitasuna", _version()),
                (tr("view_gpu"), describe_window(self.window, self.ctx.info)),
                (tr("view_fixed"), fixed)]

    def _do(self, kind: str, *args) -> None:
        """What a menu item, a button or a panel asked for."""
        if kind == "goto":
            self.goto(args[0])
        elif kind == "prev":
            self.prev_lesson()
        elif kind == "next":
            self.next_lesson()
        elif kind == "reset":
            self.reset()
        elif kind == "variant" and self.lesson is not None:
            self.scene = self.lesson.variants[args[0]].scene  # an edit: kept, undoable
        elif kind == "quit":
            self.closed = True
        elif kind == "reset_camera" and self.lesson is not None:
            self.scene = replace(self.scene, camera=self.lesson.scene.camera)
        elif kind == "screenshot":
            self.screenshot()
        elif kind == "fullscreen":
            self._toggle_fullscreen = True
        elif kind == "lang":
            self.ui.lang = args[0]
            self._set_caption()
        elif kind == "copy":
            self.copy_to_clipboard(args[0])
        elif kind == "fold":
            self.ui.panels_folded = not self.ui.panels_folded
        elif kind == "undo":
            self.undo()
        elif kind == "redo":
            self.redo()
        elif kind == "save":
            self.save_lesson()
        elif kind == "open":
            self.open_file(args[0])

    def _font_scale(self) -> float:
        return PRESENTATION_FONT_SCALE if self.ui.presentation else 1.0

    def _fullscreen(self) -> bool:
        return bool(getattr(self.window, "fullscreen", False))

    def visible_views(self) -> list[str]:
        v = [name for name in VIEWS if self.ui.views.get(name)]
        if "fixed" in v and (self.views.fixed_worker is None or not self.fixed_applies()):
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

    def _panel_context(self) -> PanelContext:
        return PanelContext(self.widgets, self.ui, self.lesson)

    def _edit_column(self) -> None:
        imgui = self.imgui
        from .panels import blend, fog, light_model, lights, material, shading  # noqa: PLC0415

        modules = {"shading": shading, "lights": lights, "light_model": light_model,
                   "material": material, "blend": blend, "fog": fog}
        pc = self._panel_context()
        if self._window("edit", self._layout.left, self.ui.tr("scene_title")):
            # where its content may reach (left of the scrollbar): tests hold widgets to it
            pos, avail = imgui.get_cursor_screen_pos(), imgui.get_content_region_avail()
            win = imgui.get_window_pos()
            self.widgets.rects["window.edit"] = (win.x, win.y, pos.x + avail.x,
                                                 win.y + imgui.get_window_size().y)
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

    # --- what the panels show, for tests and benchmarks ---

    def inspector_data(self):
        ui = self.ui
        return self.views.inspector_data(self.scene, self.render_size, ui.inspected,
                                         ui.pinned is not None)

    def stats(self) -> dict[str, str]:
        return self.views.stats(self.scene, self.render_size, self.ui.views, self.ui.tr)

    def gl_renderer(self) -> str:
        return self.views.gl_renderer()

    def copy_to_clipboard(self, text: str) -> None:
        self.clipboard = text
        try:
            self.window.set_clipboard_text(text)
        except Exception:  # noqa: BLE001  (a headless window has no clipboard)
            pass
        self.say(self.ui.tr("copied"))

