"""The views side by side and what feeds them: the gpu renderer drawing into a framebuffer
every time the Scene changes, the cpu reference and Mesa's fixed function rendering on
threads of their own (the UI never waits for them), the difference heat map, and the one
orbit / zoom camera they all share.

    gpu    GpuRenderer(ctx).draw(scene, fbo) on the UI thread, the same frame as the edit
    cpu    CpuRenderer on a worker thread; "kalkulatzen..." until its frame is current
    diff   |gpu - cpu| per pixel (max over RGBA, in 1/255), as a heat map with its scale
    fixed  FixedRenderer on another worker; only where fixed function can draw the scene
"""

from __future__ import annotations

import collections
import concurrent.futures
import math
import threading
import time
import traceback
from dataclasses import dataclass, replace

import moderngl
import numpy as np

from ..analysis.metrics import (  # noqa: F401  (the difference view's, re-exported)
    SEEN_FROM,
    DiffResult,
    diff_colors,
    diff_heatmap,
    heat_color,
    legend_colors,
    nice_scale,
)
from ..contexts import NoContextError
from ..core.frame import Frame, gl_row, rows_from_gl
from ..core.model import Camera, Scene
from ..cpu.pipeline import CpuRenderer
from ..cpu.worker import ProcessCpuRenderer
from ..fixed.glcode import fixed_verdict
from ..gpu.renderer import GpuRenderer

# --- The camera: orbit and zoom about the target -------------------------------------------

MIN_POLAR_DEG = 2.0  # keep the eye off the up axis, where look_at degenerates
ORBIT_DEG_PER_PIXEL = 0.4
ZOOM_PER_STEP = 0.9


def _unit(v: np.ndarray) -> np.ndarray:
    n = float(np.linalg.norm(v))
    return v / n if n > 1e-12 else v


def _rotate(v: np.ndarray, axis: np.ndarray, degrees: float) -> np.ndarray:
    """Rodrigues' rotation of v about the unit axis."""
    a = math.radians(degrees)
    return (v * math.cos(a) + np.cross(axis, v) * math.sin(a)
            + axis * float(np.dot(axis, v)) * (1.0 - math.cos(a)))


def orbit(camera: Camera, yaw_deg: float, pitch_deg: float) -> Camera:
    """The camera moved on its sphere about the target: `yaw_deg` about the up axis,
    `pitch_deg` towards (positive) or away from it; the distance is kept."""
    target = np.asarray(camera.target, dtype=np.float64)
    offset = np.asarray(camera.eye, dtype=np.float64) - target
    r = float(np.linalg.norm(offset))
    up = _unit(np.asarray(camera.up, dtype=np.float64))
    if r < 1e-12 or float(np.linalg.norm(up)) < 1e-12:
        return camera
    d = _rotate(offset / r, up, yaw_deg)
    polar = math.degrees(math.acos(max(-1.0, min(1.0, float(np.dot(d, up))))))
    new_polar = min(max(polar - pitch_deg, MIN_POLAR_DEG), 180.0 - MIN_POLAR_DEG)
    right = np.cross(d, up)
    if float(np.linalg.norm(right)) > 1e-9:
        d = _rotate(d, _unit(right), polar - new_polar)
    eye = target + _unit(d) * r
    return replace(camera, eye=tuple(float(c) for c in eye))


def zoom(camera: Camera, steps: float) -> Camera:
    """`steps` wheel clicks closer (positive) or farther, staying between the near and far
    planes."""
    target = np.asarray(camera.target, dtype=np.float64)
    offset = np.asarray(camera.eye, dtype=np.float64) - target
    r = float(np.linalg.norm(offset))
    if r < 1e-12:
        return camera
    new_r = r * ZOOM_PER_STEP ** float(steps)
    new_r = min(max(new_r, camera.near * 1.5), camera.far * 0.9)
    eye = target + offset / r * new_r
    return replace(camera, eye=tuple(float(c) for c in eye))


# --- Workers: a renderer on a thread of its own ----------------------------------------------


@dataclass(frozen=True, eq=False)
class Result:
    scene: Scene
    size: tuple[int, int]
    frame: Frame | None
    error: str | None
    requested_at: float
    done_at: float

    def matches(self, scene: Scene, size: tuple[int, int]) -> bool:
        return tuple(self.size) == tuple(size) and (self.scene is scene or self.scene == scene)


class RenderWorker:
    """One renderer, made and used on its own thread. `request` keeps only the newest
    (scene, size): a slider dragged faster than the renderer skips the frames in between.
    `request_inspect` likewise; `submit` runs any function of the renderer (screenshots).
    `ready`, if given, is set whenever a render or an inspection finishes, so the frame loop
    can draw it at once instead of at its next tick."""

    def __init__(self, factory, name: str, ready: threading.Event | None = None):
        self._factory = factory
        self._ready = ready
        self._cond = threading.Condition()
        self._want: tuple | None = None
        self._want_inspect: tuple | None = None
        self._jobs: collections.deque = collections.deque()
        self._result: Result | None = None
        self._inspect_result: tuple | None = None
        self._busy = False
        self._closed = False
        self.renderer = None
        self.error: str | None = None
        # no OpenGL context for this renderer on this machine: its one sentence (the view
        # shows it in its place; app/contexts.py), said without a traceback
        self.unavailable: str | None = None
        self.thread = threading.Thread(target=self._loop, name=name, daemon=True)
        self.thread.start()

    def request(self, scene: Scene, size: tuple[int, int]) -> None:
        with self._cond:
            self._want = (scene, tuple(size), time.perf_counter())
            self._cond.notify()

    def request_inspect(self, scene: Scene, size: tuple[int, int], x: int, y: int) -> None:
        with self._cond:
            self._want_inspect = (scene, tuple(size), int(x), int(y))
            self._cond.notify()

    def submit(self, fn) -> concurrent.futures.Future:
        future: concurrent.futures.Future = concurrent.futures.Future()
        with self._cond:
            self._jobs.append((fn, future))
            self._cond.notify()
        return future

    def poll(self) -> Result | None:
        """The newest finished render since the last poll, or None."""
        with self._cond:
            r, self._result = self._result, None
        return r

    def poll_inspect(self) -> tuple | None:
        """(scene, size, x, y, terms) of the newest finished inspection, or None."""
        with self._cond:
            r, self._inspect_result = self._inspect_result, None
        return r

    @property
    def idle(self) -> bool:
        with self._cond:
            return not (self._busy or self._want or self._want_inspect or self._jobs)

    def close(self, timeout: float = 5.0) -> None:
        with self._cond:
            self._closed = True
            self._cond.notify()
        self.thread.join(timeout)
        if not self.thread.is_alive():
            try:
                self.renderer.close()
            except Exception:  # noqa: BLE001
                pass

    def _loop(self) -> None:
        try:
            self.renderer = self._factory()
        except Exception as e:  # noqa: BLE001  (the view says so; the viewer goes on)
            self.error = f"{type(e).__name__}: {e}"
        while True:
            with self._cond:
                while not (self._closed or self._want or self._want_inspect or self._jobs):
                    self._cond.wait()
                if self._closed:
                    return
                self._busy = True
                want, inspect, job = self._want, None, None
                self._want = None
                if want is None:
                    inspect, self._want_inspect = self._want_inspect, None
                    if inspect is None:
                        job = self._jobs.popleft()
            try:
                if want is not None:
                    self._render(*want)
                elif inspect is not None:
                    self._inspect(*inspect)
                else:
                    fn, future = job
                    if future.set_running_or_notify_cancel():
                        try:
                            future.set_result(fn(self.renderer))
                        except BaseException as e:  # noqa: BLE001
                            future.set_exception(e)
            finally:
                with self._cond:
                    self._busy = False

    def _render(self, scene: Scene, size: tuple[int, int], requested_at: float) -> None:
        frame, error = None, self.error
        if self.renderer is not None:
            try:
                frame = self.renderer.render(scene, size)
            except NoContextError as e:
                error = self.unavailable = str(e)
            except Exception as e:  # noqa: BLE001
                error = f"{type(e).__name__}: {e}"
                traceback.print_exc()
        with self._cond:
            self._result = Result(scene, size, frame, error, requested_at, time.perf_counter())
        if self._ready is not None:
            self._ready.set()

    def _inspect(self, scene: Scene, size: tuple[int, int], x: int, y: int) -> None:
        terms = None
        if self.renderer is not None and hasattr(self.renderer, "inspect"):
            try:
                terms = self.renderer.inspect(scene, size, x, y)
            except Exception:  # noqa: BLE001
                traceback.print_exc()
        with self._cond:
            self._inspect_result = (scene, size, x, y, terms)
        if self._ready is not None:
            self._ready.set()


def make_cpu_renderer():
    """The cpu reference: its geometry pass is kept, so light, material and fog edits
    only re-shade."""

    return CpuRenderer()


def make_coarse_cpu_renderer():
    """The cpu reference for the coarse frames while the camera orbits, in a process of its
    own (app/cpu/worker.py says why)."""

    return ProcessCpuRenderer()


def make_fixed_renderer():
    # PyOpenGL binds EGL or GLX when first imported: after the viewer chose its window
    from ..fixed.renderer import FixedRenderer  # noqa: PLC0415  (GL binding: see above)

    return FixedRenderer()


# --- Where fixed function applies ----------------------------------------------------------


def fixed_notes(scene: Scene) -> list[str]:
    """Why Mesa's fixed function cannot draw `scene` as the others do (string keys for
    i18n, the lecture-form ones as "fixed_lecture:E1,E2"); empty when it can. The one rule
    that `compare` and `stability` follow too (`glcode.fixed_verdict`)."""
    try:
        return list(fixed_verdict(scene).reasons)
    except Exception as e:  # noqa: BLE001
        return [f"error:{type(e).__name__}: {e}"]


# --- The difference heat map: app/analysis/metrics.py, the one image difference -----------

# --- Textures and the gpu view ---------------------------------------------------------------


class Retired:
    """GL objects replaced during a frame, released once that frame has been drawn.

    imgui's draw list names textures by their GL id: a view window added this frame still
    names the old texture when a resize (or a new cpu size) replaces it later in the same
    frame. Deleted at once, the old id is no longer a texture name, and imgui's draw binds
    it: GL_INVALID_OPERATION, left for pyglet's next checked call (its glViewport on the
    next resize raised GLException 0x1282 and closed the window), or, when the freed id is
    reused by another texture (a font atlas grown for new glyphs), that texture drawn in
    the view for a frame. So the old objects live until `flush`, after imgui has drawn."""

    def __init__(self) -> None:
        self._objects: list = []

    def later(self, obj) -> None:
        if obj is not None:
            self._objects.append(obj)

    def flush(self) -> None:
        objects, self._objects = self._objects, []
        for obj in objects:
            obj.release()

    def __len__(self) -> int:
        return len(self._objects)


def _release(obj, retired: Retired | None) -> None:
    if retired is not None:
        retired.later(obj)
    elif obj is not None:
        obj.release()


class ImageTexture:
    """A moderngl texture showing an RGBA8 image (row 0 at the top) in imgui. Row 0 of the
    image goes into row 0 of the texture, which imgui's default uv puts at the top. A
    texture replaced by one of a new size goes to `retired` (see Retired)."""

    def __init__(self, ctx, size: tuple[int, int] = (1, 1), retired: Retired | None = None):
        self.ctx = ctx
        self.retired = retired
        self.size = (max(1, int(size[0])), max(1, int(size[1])))
        self.texture = self._make(self.size)
        self.has_image = False

    def _make(self, size):
        texture = self.ctx.texture(size, 4)
        texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
        # Shown opaque, as a window shows its framebuffer: after blending the stored alpha
        # is below 1, and imgui would let the panel background through.
        texture.swizzle = "RGB1"
        return texture

    def upload(self, rgba8: np.ndarray) -> None:
        h, w = rgba8.shape[:2]
        if (w, h) != self.size:
            _release(self.texture, self.retired)
            self.size = (w, h)
            self.texture = self._make(self.size)
        self.texture.write(np.ascontiguousarray(rgba8, dtype=np.uint8).tobytes())
        self.has_image = True

    @property
    def glo(self) -> int:
        return self.texture.glo

    def release(self) -> None:
        self.texture.release()


class GpuView:
    """The gpu renderer drawing into a framebuffer that imgui shows; redrawn only when the
    Scene or the size changes. The framebuffer replaced by a new size goes to `retired`."""

    def __init__(self, ctx, retired: Retired | None = None):
        self.ctx = ctx
        self.retired = retired
        self.renderer = None
        self.error: str | None = None
        try:
            self.renderer = GpuRenderer(ctx)
        except Exception as e:  # noqa: BLE001  (the view says so; the others go on)
            self.error = f"{type(e).__name__}: {e}"
        self.size: tuple[int, int] | None = None
        self.texture = None
        self.depth = None
        self.fbo = None
        self.scene: Scene | None = None
        self.seconds = 0.0
        self.draws = 0

    def ensure(self, size: tuple[int, int]) -> None:
        size = (max(1, int(size[0])), max(1, int(size[1])))
        if self.size == size:
            return
        self.release(self.retired)
        self.size = size

        self.texture = self.ctx.texture(size, 4)
        self.texture.filter = (moderngl.NEAREST, moderngl.NEAREST)
        self.texture.swizzle = "RGB1"  # shown opaque (see ImageTexture._make)
        self.depth = self.ctx.depth_renderbuffer(size)
        self.fbo = self.ctx.framebuffer(color_attachments=[self.texture],
                                        depth_attachment=self.depth)
        self.scene = None

    def draw(self, scene: Scene, size: tuple[int, int]) -> bool:
        """Draw `scene` unless it is what the framebuffer holds; True when it drew."""
        self.ensure(size)
        if self.renderer is None or (self.scene is not None and
                                     (self.scene is scene or self.scene == scene)):
            return False
        t0 = time.perf_counter()
        try:
            self.fbo.use()
            self.renderer.draw(scene, self.fbo)
            self.error = None
        except Exception as e:  # noqa: BLE001
            self.error = f"{type(e).__name__}: {e}"
            traceback.print_exc()
            self.fbo.use()
            self.ctx.clear(0.0, 0.0, 0.0, 1.0)
        finally:
            self.ctx.screen.use()
        self.seconds = time.perf_counter() - t0
        self.scene = scene
        self.draws += 1
        return True

    def read(self) -> np.ndarray:
        """The framebuffer as RGBA8, row 0 at the top."""
        w, h = self.size
        data = self.fbo.read(components=4, alignment=1)
        return rows_from_gl(data, w, h)

    def pixel(self, x: int, y: int) -> np.ndarray | None:
        w, h = self.size
        if not (0 <= x < w and 0 <= y < h) or self.fbo is None:
            return None
        data = self.fbo.read(viewport=(x, gl_row(y, h), 1, 1), components=4, alignment=1)
        return np.frombuffer(data, np.uint8).copy()

    def release(self, retired: Retired | None = None) -> None:
        for obj in (self.fbo, self.texture, self.depth):
            _release(obj, retired)
        self.fbo = self.texture = self.depth = None
        self.size = None


# --- Layout ------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Layout:
    """Rectangles (x, y, w, h) in window pixels, y down as in imgui."""

    left: tuple[float, float, float, float]  # the edit panels (w 0: folded away)
    views: tuple[float, float, float, float]
    bottom: tuple[float, float, float, float]  # the info panels in columns (normal mode)
    image: tuple[float, float]  # each view's image size on screen
    render: tuple[int, int]  # each view's render size in pixels
    side: tuple[float, float, float, float] | None = None  # presentation: formula, lesson
    per_row: int = 0  # views in a row (0: all in one row)
    overlaid: bool = False  # captions and status over the pictures, no toolbar (layouts.py)
    fit: float | None = None  # the pictures' aspect where it is not the lesson's

    def share_of_window(self, width: float, height: float) -> float:
        """The views window's share of the window's area."""
        return self.views[2] * self.views[3] / max(width * height, 1.0)


MAX_RENDER = 640  # views are rendered at their screen size, up to this many pixels a side
NARROW = 1000.0  # below this window width the edit column gets narrower than 300 px


def _chrome(text_line: float, frame_height: float, pad: float) -> float:
    """Around the images: the window's title bar and the screenshot toolbar, each view's
    title above it, and below it the status line (the difference view: its scale bar, its
    numbers, what its greys mean, the largest difference), plus the window's padding."""
    return 2.0 * frame_height + 5.0 * text_line + 8.0 + 3 * pad


def _images(area_w: float, max_h: float, n: int, aspect: float, pad: float,
            max_render: tuple[int, int] | None) -> tuple[tuple[float, float], tuple[int, int]]:
    """n images side by side in `area_w`, at most `max_h` tall: their screen size and
    their render size (their screen size up to MAX_RENDER, or the lesson's size)."""
    img_w = (area_w - 2 * pad - pad * (n - 1) - 4.0) / n
    img_h = img_w / aspect
    if img_h > max_h:
        img_h = max(max_h, 32.0)
        img_w = img_h * aspect
    img_w, img_h = max(img_w, 32.0), max(img_h, 32.0)
    scale = min(1.0, MAX_RENDER / max(img_w, img_h))
    if max_render is not None:  # a lesson made at 32x32 shows its 32x32 pixels, enlarged
        scale = min(scale, max_render[0] / img_w, max_render[1] / img_h)
    render = (max(1, int(round(img_w * scale))), max(1, int(round(img_h * scale))))
    return (float(int(img_w)), float(int(img_h))), render


def layout(width: float, height: float, top: float, n_views: int, aspect: float,
           presentation: bool = False, text_line: float = 17.0,
           frame_height: float = 19.0, max_render: tuple[int, int] | None = None,
           folded: bool = True) -> Layout:
    """Where everything goes. Normal: the edit panels in a column on the left, the views
    side by side to its right, the lesson / formula / inspector below them. Presentation:
    the views take the window but for a column on the right (the formula over the lesson),
    the edit panels `folded` away or, unfolded (Tab), in a column on the left. Views render
    at their size on screen, or at `max_render` (the lesson's size) when that is smaller."""
    pad = 8.0
    n = max(n_views, 1)
    chrome = _chrome(text_line, frame_height, pad)
    if presentation:
        return _presentation(width, height, top, n, aspect, chrome, pad, max_render, folded)
    if width >= NARROW:
        left_w = min(max(width * 0.27, 300.0), 640.0)
    else:  # 640x480: the views must keep some room
        left_w = max(width * 0.34, 200.0)
    area_x, area_w = left_w, max(width - left_w, 100.0)
    max_h = (height - top) * (0.6 if n <= 3 else 0.56) - chrome
    image, render = _images(area_w, max_h, n, aspect, pad, max_render)
    views_h = image[1] + chrome
    return Layout(
        left=(0.0, top, left_w, height - top),
        views=(area_x, top, area_w, views_h),
        bottom=(area_x, top + views_h, area_w, max(height - top - views_h, 50.0)),
        image=image,
        render=render,
    )


PRESENTATION_VIEWS_H = 0.72  # under: the views window's share of the window's height


def _presentation(width, height, top, n, aspect, chrome, pad, max_render,
                  folded) -> Layout:
    """The views as large as they go, in the arrangement that shows them largest: the
    formula and the lesson in a column beside them (one or two views, or tall ones), or
    in a strip under them (three or four wide views side by side fill the width). Either
    way the views window keeps at least 70 % of the window."""
    left_w = 0.0 if folded else min(max(width * 0.24, 260.0), 520.0)
    area_h = max(height - top, 50.0)
    # beside: a column on the right, the views in one row or two
    side_w = min(max(width * 0.25, 240.0), 560.0)
    beside_w = max(width - left_w - side_w, 100.0)
    best = None
    for rows in (1, 2):
        per_row = -(-n // rows)
        image, render = _images(beside_w, (area_h - 8.0) / rows - chrome, per_row, aspect,
                                pad, max_render)
        if best is None or image[0] * image[1] > best[1][0] * best[1][1] * 1.05:
            best = (per_row, image, render)
    per_row, image, render = best
    beside = Layout(
        per_row=per_row if per_row < n else 0,
        left=(0.0, top, left_w, area_h),
        views=(left_w, top, beside_w, area_h),
        bottom=(left_w, top + area_h, beside_w, 0.0),
        image=image,
        render=render,
        side=(left_w + beside_w, top, width - left_w - beside_w, area_h),
    )
    # under: the views in one row across the width, the formula and lesson below
    under_w = max(width - left_w, 100.0)
    views_h = min(height * PRESENTATION_VIEWS_H, area_h - 50.0)
    image_u, render_u = _images(under_w, views_h - chrome, n, aspect, pad, max_render)
    views_h = max(views_h, image_u[1] + chrome)
    under = Layout(
        left=(0.0, top, left_w, area_h),
        views=(left_w, top, under_w, views_h),
        bottom=(left_w, top + views_h, under_w, max(area_h - views_h, 50.0)),
        image=image_u,
        render=render_u,
    )
    if image_u[0] * image_u[1] > image[0] * image[1] * 1.05:
        return under
    return beside
