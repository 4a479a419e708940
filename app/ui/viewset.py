"""The views and what feeds them, for one viewer window: the gpu view drawn on the UI
thread, the cpu reference and Mesa's fixed function on their worker threads, their
textures, the difference heat map, the live error, the inspected pixel, and the exercise
box (app/ui/exercise.py). Everything is asked for a Scene and a render size; nothing here
draws imgui.

    vs = ViewSet(ctx, fixed=True)
    vs.poll(lesson)               finished frames into their textures; True: redraw
    vs.render(scene, size, ...)   after the panels edited the Scene: gpu now, others queued
    vs.cpu.current(scene, size)   the cpu view shows this Scene at this size
    vs.camera_moved(scene, ...)   a drag or the wheel moved the camera: coarse cpu frames
    vs.close_workers(); vs.release()

Each view rendered off the UI thread (the cpu view, its coarse frames, the fixed view) is a
`RenderedView`: its worker, its texture, the Result shown and the (scene, size) last asked for.
"""

from __future__ import annotations

import collections
import concurrent.futures
import threading
import time

from ..analysis.metrics import against_cpu
from ..analysis.report import FrameTimes
from ..core.model import Scene
from .exercise import ExerciseBox
from .panels.inspector import InspectorData
from .panels.overlay_view import Overlays
from .views import (
    GpuView,
    ImageTexture,
    RenderWorker,
    Result,
    Retired,
    diff_heatmap,
    fixed_notes,
    make_coarse_cpu_renderer,
    make_cpu_renderer,
    make_fixed_renderer,
)

PLOTTED_FRAMES = 120  # the statistics panel's plot: the last this many drawn frames
# While the camera moves the cpu view follows it at a quarter of its resolution (a render
# of ~1/16 of the pixels, tens of ms, where the full one takes hundreds); the camera rests
# once no drag or wheel step has moved it for this long, and the full image is rendered.
COARSE_DIVISOR = 4
REST_SECONDS = 0.25
# The frame loop waits at least this long for a coarse frame being rendered before it starts
# the next frame (ViewerApp.run): with a core free it takes 3 to 4 ms, but under
# a frame's GUI and llvmpipe threads 10 to 30, which put it two frames after the move.
COARSE_GRACE = 0.010
# Above this many pixels (a view rendered at screen resolution) every edit gets a coarse
# cpu frame first, then the full one: 320x256 (lesson 11) renders in a tenth of a second,
# a 900x880 presentation view in about a second.
COARSE_ABOVE = 400 * 320


def coarse_size(size) -> tuple[int, int]:
    return (max(1, int(size[0]) // COARSE_DIVISOR), max(1, int(size[1]) // COARSE_DIVISOR))


class RenderedView:
    """A view whose frames a worker renders: `request` asks for (scene, size) once (the
    same pair again is not asked for twice), `poll` puts a finished frame in `tex` and
    keeps its Result in `shown`."""

    def __init__(self, ctx, retired: Retired, factory, name: str, ready: threading.Event):
        self.worker = RenderWorker(factory, name, ready)
        self.tex = ImageTexture(ctx, retired=retired)
        self.shown: Result | None = None  # the Result whose frame is in tex
        self.requested: tuple | None = None  # the (scene, size) last asked for

    def request(self, scene: Scene, size) -> bool:
        """Ask for `scene` at `size` unless it was the last thing asked for; True if asked."""
        want = (scene, tuple(size))
        if _same(self.requested, want):
            return False
        self.worker.request(*want)
        self.requested = want
        return True

    def poll(self) -> Result | None:
        """The newest finished render (its frame now in `tex`), or None."""
        r = self.worker.poll()
        if r is not None:
            if r.frame is not None:
                self.tex.upload(r.frame.rgba8)
            self.shown = r
        return r

    def current(self, scene: Scene, size) -> bool:
        r = self.shown
        return r is not None and r.frame is not None and r.matches(scene, size)


class ViewSet:
    def __init__(self, ctx, fixed: bool = True):
        self.ctx = ctx
        self.retired = Retired()  # textures replaced this frame: released after drawing
        self.gpu = GpuView(ctx, self.retired)
        self.diff_tex = ImageTexture(ctx, retired=self.retired)
        self.ready = threading.Event()  # a worker has a result: draw it now (ViewerApp.run)
        r = (ctx, self.retired)
        self.cpu = RenderedView(*r, make_cpu_renderer, "argitasuna-cpu", self.ready)
        # the coarse frames on a renderer of their own, in a process of its own: they do not
        # wait for a full render in progress, nor evict its geometry pass, nor wait for the GIL
        self.coarse = RenderedView(*r, make_coarse_cpu_renderer, "argitasuna-cpu-coarse",
                                   self.ready)
        self.cpu_coarse = False  # the cpu view shows coarse.tex: newer than cpu.shown
        self._moved_at = -1e9  # perf_counter of the last camera gesture
        self.fixed = RenderedView(*r, make_fixed_renderer, "argitasuna-fixed",
                                  self.ready) if fixed else None
        # the exercise box: its pictures, judgements and records on a thread of its own
        self.exercise = ExerciseBox(ctx, self.retired, progress=None)
        self.times = FrameTimes(PLOTTED_FRAMES)  # "frame", "gpu", "cpu" (seconds in)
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
        self._fixed_notes_key = None
        self._fixed_notes: list[str] = []
        self._inspect_requested: tuple | None = None
        self.messages: collections.deque = collections.deque()  # for the status line
        self.overlays = Overlays(ctx, self.retired)  # drawn over the views, never in them

    # --- what is current ---

    @property
    def moving(self) -> bool:
        """The camera moved by a gesture less than REST_SECONDS ago."""
        return time.perf_counter() - self._moved_at < REST_SECONDS

    def camera_moved(self, scene: Scene, size, views: dict) -> None:
        """A drag or the wheel moved the camera to `scene`'s: its coarse cpu frame is
        asked for at once, not after the rest of the frame's panels (the 50 ms target)."""
        self._moved_at = time.perf_counter()
        if views.get("cpu") or views.get("diff"):
            self._request_coarse(scene, size)

    def wait_seconds(self, seconds: float) -> float:
        """How long the frame loop waits for work, when it would wait `seconds`: at least
        COARSE_GRACE while a coarse frame is asked for and not yet back."""
        if self.coarse.requested is not None and not self.coarse.worker.idle:
            return max(seconds, COARSE_GRACE)
        return seconds

    def _request_coarse(self, scene: Scene, size) -> None:
        self.coarse.request(scene, coarse_size(size))

    def diff_current(self, scene: Scene, size) -> bool:
        return self.diff is not None and self._diff_key == self._diff_key_now(scene, size)

    def _diff_key_now(self, scene: Scene, size):
        if self.cpu_coarse or not self.cpu.current(scene, size) or self.gpu.scene is None:
            return None  # never a coarse cpu image against the full gpu one
        if not (self.gpu.scene is scene or self.gpu.scene == scene):
            return None
        return (id(self.cpu.shown), self.gpu.draws)

    def fixed_notes(self, scene: Scene) -> list[str]:
        """Why the fixed-function view cannot draw `scene` (i18n keys); [] when it can."""
        if scene is not self._fixed_notes_key:
            self._fixed_notes_key = scene
            self._fixed_notes = fixed_notes(scene)
        return self._fixed_notes

    def fixed_applies(self, scene: Scene) -> bool:
        return not self.fixed_notes(scene)

    @property
    def fixed_unavailable(self) -> str | None:
        """The sentence saying that this machine has no context for the fixed function
        (app/contexts.py), shown in the view's place; None while it has one (or untried)."""
        return self.fixed.worker.unavailable if self.fixed is not None else None

    def gl_contexts(self) -> dict[str, str]:
        """Which context each OpenGL view drew its last frame with, for the About box: the
        fixed one as its renderer says (EGL, a hidden window; this process or a worker)."""
        out = {}
        r = self.fixed.shown if self.fixed is not None else None
        if self.fixed_unavailable:
            out["fixed"] = self.fixed_unavailable
        elif r is not None and r.frame is not None and "gl_context" in r.frame.info:
            where = {"worker": "a worker process"}.get(r.frame.info.get("fixed_mode"),
                                                       "this process")
            out["fixed"] = f"{r.frame.info['gl_context']}, in {where}"
        return out

    # --- each frame ---

    def poll(self, scene: Scene, size, lesson) -> bool:
        """Finished frames into their textures; True when something new is to be shown."""
        dirty = False
        r = self.cpu.poll()
        if r is not None:
            dirty = True
            if r.frame is not None:
                self.times.add("cpu", r.frame.seconds)
            c = self.coarse.shown
            if self.cpu_coarse and (c is None or r.requested_at >= c.requested_at):
                self.cpu_coarse = False  # asked for after the coarse one: it replaces it
            self._update_diff(scene, size)
        dirty |= self.poll_coarse()
        if not self.moving and self.coarse.requested is not None:
            # the camera rests: the full image, even if no frame is drawn meanwhile
            self.coarse.requested = None
            dirty = True
        if self.fixed is not None and self.fixed.poll() is not None:
            dirty = True
        got = self.cpu.worker.poll_inspect()
        if got is not None:
            self.inspect_result = got
            dirty = True
        if self.exercise.poll(lesson):
            dirty = True
        job = self._live_job
        if job is not None and job[1].done():
            self._live_job = None
            try:
                self._live, self._live_key = job[1].result(), job[0]
            except Exception as e:  # noqa: BLE001  (the numbers are missing, nothing else)
                self._live, self._live_key = None, None
                self.messages.append(f"live_error: {type(e).__name__}: {e}")
            dirty = True
        return dirty

    def poll_coarse(self) -> bool:
        """A finished coarse frame into its texture, unless a full one asked for later is
        shown; also called just before the views are drawn, so that a frame finished
        while the edit column was drawn is shown in this frame, not the next."""
        coarse = self.coarse
        r = coarse.worker.poll()
        if r is None or r.frame is None:
            return False
        full = self.cpu.shown
        if full is None or full.frame is None or r.requested_at > full.requested_at:
            coarse.tex.upload(r.frame.rgba8)
            coarse.shown = r
            self.cpu_coarse = True
        return True

    def render(self, scene: Scene, size, views: dict, lesson, judge: bool,
               inspected, judged: Scene | None = None) -> None:
        """After the GUI has edited the Scene: the gpu view now, the others on their threads.
        `judge`: the lesson panel is open, so an exercise is judged (`judged`: the Scene it
        judges, when the views draw another shape of it: app/ui/layouts.py)."""
        cpu_wanted = views.get("cpu") or views.get("diff")
        if cpu_wanted and self.moving:
            self._request_coarse(scene, size)
        elif cpu_wanted and not _same(self.cpu.requested, (scene, tuple(size))):
            if size[0] * size[1] > COARSE_ABOVE:
                # rendered at screen resolution the full frame takes seconds: a coarse one
                # first, as for an orbit (asked for before it: the full one replaces it)
                self._request_coarse(scene, size)
            self.cpu.request(scene, size)
        elif self.cpu_coarse and self.cpu.current(scene, size):
            self.cpu_coarse = False  # the camera came back to where the full image is
        if self.fixed is not None and views.get("fixed") and self.fixed_applies(scene):
            self.fixed.request(scene, size)
        if self.gpu.draw(scene, size):
            self.times.add("gpu", self.gpu.seconds)
        self._update_diff(scene, size)
        if inspected is not None and not self.moving:  # the full renderer: not mid-orbit
            key = (scene, size, inspected.x, inspected.y)
            if self._inspect_requested != key:
                self.cpu.worker.request_inspect(scene, size, inspected.x, inspected.y)
                self._inspect_requested = key
        if judge and lesson is not None and lesson.exercises:
            # judged once the cpu view has caught up (or failed, or is off): the view comes
            # first on two cores, and a drag is judged where it stops, not all the way
            r = self.cpu.shown
            if not cpu_wanted or (r is not None and r.matches(scene, size)):
                self.exercise.on_scene(lesson, judged if judged is not None else scene)

    def _update_diff(self, scene: Scene, size) -> None:
        key = self._diff_key_now(scene, size)
        if key is None or key == self._diff_key:
            return
        self._diff_gpu = self.gpu.read()
        self.diff = diff_heatmap(self._diff_gpu, self.cpu.shown.frame.rgba8)
        self.diff_tex.upload(self.diff.rgba8)
        self._diff_key = key

    # --- what the panels show ---

    def live_error(self, scene: Scene, size):
        """The gpu view against the cpu reference (analysis/metrics.against_cpu: the numbers
        `compare` prints for the same images), or None while the cpu view is not current
        for `scene` or the numbers for it are still being computed. Once per difference,
        when asked (the statistics panel), on a thread: it takes milliseconds a frame cannot
        spare."""
        if not self.diff_current(scene, size) or self._diff_gpu is None:
            return None
        key = self._diff_key
        if self._live_key == key:
            return self._live
        if self._live_job is None or self._live_job[0] != key:
            # the arrays are never written again: _update_diff makes new ones
            self._live_job = (key, self._stats_pool.submit(against_cpu, self.cpu.shown.frame,
                                                           self._diff_gpu))
        return None

    def inspector_data(self, scene: Scene, size, pixel, pinned: bool):
        p = pixel
        w, h = size
        if p is None or not (0 <= p.x < w and 0 <= p.y < h):  # the views were resized
            return InspectorData()
        data = InspectorData(pixel=p, pinned=pinned)
        r = self.inspect_result
        if r is not None and r[2] == p.x and r[3] == p.y and tuple(r[1]) == tuple(size) \
                and (r[0] is scene or r[0] == scene):
            data.terms = r[4]
        else:
            data.pending = True
        if self.gpu.scene is not None:  # read back once per gpu draw: a read stalls llvmpipe
            key = (self.gpu.draws, p.x, p.y)
            if self._gpu_pixel_key != key:
                self._gpu_pixel_key, self._gpu_pixel = key, self.gpu.pixel(p.x, p.y)
            data.gpu = self._gpu_pixel
        rgba = self.cpu.shown.frame.rgba8 if self.cpu.current(scene, size) else None
        if rgba is not None and p.y < rgba.shape[0] and p.x < rgba.shape[1]:
            data.cpu = rgba[p.y, p.x].copy()
        return data

    def gl_renderer(self) -> str:
        return f"{self.ctx.info.get('GL_RENDERER', '?')} ({self.ctx.info.get('GL_VERSION', '?')})"

    def gpu_frame(self, scene: Scene, size):
        """The gpu renderer's Frame of `scene` at `size`, in a framebuffer of its own."""
        renderer = self.gpu.renderer
        if renderer is None:
            raise RuntimeError(self.gpu.error or "no gpu renderer")
        try:
            return renderer.render(scene, tuple(size))
        finally:
            self.ctx.screen.use()

    def close_workers(self) -> None:
        for view in (self.cpu, self.coarse, self.fixed):
            if view is not None:
                view.worker.close()
        self.exercise.close()
        self._stats_pool.shutdown(wait=True)

    def release(self) -> None:
        """The GL objects, while the context is still current."""
        self.retired.flush()
        self.overlays.release()
        self.gpu.release()
        textures = [v.tex for v in (self.cpu, self.coarse, self.fixed) if v is not None]
        for t in (*textures, self.diff_tex):
            t.release()
        self.exercise.release()


def _same(a: tuple | None, b: tuple) -> bool:
    """(scene, size) pairs: the same scene object (cheap) or an equal one, the same size."""
    if a is None:
        return False
    return tuple(a[1]) == tuple(b[1]) and (a[0] is b[0] or a[0] == b[0])
