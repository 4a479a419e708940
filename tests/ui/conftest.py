"""One headless viewer for the UI tests (pyglet on EGL, no X), and helpers that drive it with
real pyglet events: imgui sees the same mouse and keys a user's hand would send."""

from __future__ import annotations

import os
import shutil
import subprocess
import time

import pyglet
import pytest

# Before anything imports pyglet.window: the viewer's tests run on EGL, with no X server.
pyglet.options["headless"] = True

from pyglet.window import mouse  # noqa: E402

from app.core.materials import classic_materials  # noqa: E402
from app.core.model import Camera, Light, Object, Scene, Shading  # noqa: E402
from app.ui.app import ViewerApp, wait_cpu, wait_fixed  # noqa: E402, F401  (for the tests)
from app.ui.panels.stats import numbers  # noqa: E402


def sphere_scene(**shading) -> Scene:
    """A gold sphere under one directional light: what most viewer tests look at."""
    return Scene(
        shading=Shading(**shading),
        lights=(Light(type="directional", direction=(0.5, 0.7, 0.8)),),
        objects=(Object(mesh="sphere", mesh_params=(("rings", 10), ("segments", 16)),
                        material=classic_materials()["gold"]),),
        background=(0.1, 0.1, 0.15, 1.0),
    )


def spot_scene() -> Scene:
    """A spotlight on a plane under a sphere: cutoff and exponent show."""
    spot = Light(type="spot", position=(0.0, 3.0, 1.0), spot_direction=(0.0, -1.0, -0.3),
                 spot_cutoff=20.0, spot_exponent=2.0)
    return Scene(
        camera=Camera(eye=(0.0, 2.5, 4.0)),
        shading=Shading(model="phong"),
        lights=(spot,),
        objects=(Object(mesh="plane", mesh_params=(("divisions", 8), ("size", 6.0)),
                        material=classic_materials()["white_plastic"]),
                 Object(mesh="sphere", mesh_params=(("rings", 10), ("segments", 16)),
                        translate=(0.0, 0.5, 0.0), scale=(0.5, 0.5, 0.5),
                        material=classic_materials()["ruby"])),
        background=(0.0, 0.0, 0.0, 1.0),
    )


@pytest.fixture(scope="session")
def viewer(tmp_path_factory):
    app = ViewerApp(headless=True, size=(1280, 720), shot_dir=tmp_path_factory.mktemp("shots"))
    app.ui.views["fixed"] = False  # Mesa's fixed function has a test of its own
    for _ in range(2):
        app.step()
    yield app
    app.close()


@pytest.fixture
def app(viewer):
    """The viewer, back on its first lesson with the usual views, before each test."""
    viewer.ui.views.update(gpu=True, cpu=True, diff=True, fixed=False)
    viewer.ui.presentation = False
    viewer.ui.lang = "eu"
    viewer.ui.pinned = viewer.ui.hover = None
    viewer.widgets.inject.clear()
    viewer.session.forget()  # each test starts from the lessons' own scenes
    if len(viewer.session.deck):
        viewer.do("goto", 0)
    viewer.step()
    return viewer


def show(app, scene: Scene, panels: set[str] | None = None) -> None:
    """Put `scene` in the viewer with `panels` open and let a frame draw it."""
    app.session.scene = scene
    if panels is not None:
        app.ui.open_panels = set(panels)
    app.step()
    app.step()


def center(app, wid: str) -> tuple[float, float]:
    """The centre of widget `wid` in pyglet's coordinates (y up)."""
    x0, y0, x1, y1 = app.widgets.rects[wid]
    return (x0 + x1) / 2, app.window.height - (y0 + y1) / 2


def click(app, wid: str) -> None:
    click_at(app, *center(app, wid))


def click_at(app, x: float, y: float) -> None:
    """Move there, press and release the left button, a frame each (pyglet's y up)."""
    app.window.dispatch_event("on_mouse_motion", x, y, 0, 0)
    app.step()
    app.window.dispatch_event("on_mouse_press", x, y, mouse.LEFT, 0)
    app.step()
    app.window.dispatch_event("on_mouse_release", x, y, mouse.LEFT, 0)
    app.step()


def drag(app, wid: str, start: float, end: float, steps: int = 4) -> None:
    """Press at `start` (0 = left edge, 1 = right edge of the widget), move to `end`,
    release: a slider drag."""
    x0, y0, x1, y1 = app.widgets.rects[wid]
    y = app.window.height - (y0 + y1) / 2
    xa = x0 + (x1 - x0) * start
    app.window.dispatch_event("on_mouse_motion", xa, y, 0, 0)
    app.step()
    app.window.dispatch_event("on_mouse_press", xa, y, mouse.LEFT, 0)
    app.step()
    prev = xa
    for k in range(1, steps + 1):
        x = xa + (x0 + (x1 - x0) * end - xa) * k / steps
        app.window.dispatch_event("on_mouse_drag", x, y, x - prev, 0, mouse.LEFT, 0)
        app.step()
        prev = x
    app.window.dispatch_event("on_mouse_release", prev, y, mouse.LEFT, 0)
    app.step()


def press_key(app, symbol, modifiers: int = 0) -> None:
    app.window.dispatch_event("on_key_press", symbol, modifiers)
    app.window.dispatch_event("on_key_release", symbol, modifiers)
    app.step()


def wait_until(app, condition, timeout: float = 15.0) -> bool:
    end = time.perf_counter() + timeout
    while time.perf_counter() < end:
        app.step()
        if condition():
            return True
        time.sleep(0.005)
    return False


def imgui_textures(app) -> int:
    """The textures imgui keeps: its font atlas, and any a formula left behind. An atlas that
    grew (new glyphs baked) is replaced by a larger one, and the old one stays listed, marked
    for destruction, until the backend has let it go: not kept, so not counted."""
    imgui = app.imgui
    imgui.set_current_context(app.gui.imgui_ctx)
    going = (imgui.ImTextureStatus.want_destroy, imgui.ImTextureStatus.destroyed)
    return sum(1 for t in imgui.get_platform_io().textures if t.status not in going)


def stats_of(app) -> dict[str, str]:
    """The statistics panel's rows for the scene on screen."""
    return numbers(app.views, app.session.scene, app.render_size, app.ui.views, app.ui.tr)


def inspector_of(app):
    """The inspector's InspectorData for the pixel inspected now."""
    ui = app.ui
    return app.views.inspector_data(app.session.scene, app.render_size, ui.inspected,
                                    ui.pinned is not None)


@pytest.fixture(scope="module")
def xvfb_display():
    """A fresh Xvfb on a display number it picks itself (-displayfd): no clash with a
    server already running."""
    exe = shutil.which("Xvfb")
    if exe is None:
        pytest.skip("Xvfb is not installed (apt-get install xvfb); .ci/run installs it")
    read_fd, write_fd = os.pipe()
    # -noreset: by default the server resets when its last client leaves, and a viewer
    # started again right after another ended (the hot-exit tests) found it resetting:
    # 'Cannot connect to "None"' (seen once under load)
    proc = subprocess.Popen([exe, "-displayfd", str(write_fd), "-screen", "0", "1920x1080x24",
                             "-noreset", "-nolisten", "tcp"], pass_fds=(write_fd,),
                            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    os.close(write_fd)
    with os.fdopen(read_fd) as f:
        number = f.readline().strip()
    if not number:
        proc.kill()
        pytest.fail("Xvfb started but did not say which display it took")
    yield f":{number}"
    proc.terminate()
    try:
        proc.wait(timeout=10)
    except subprocess.TimeoutExpired:
        proc.kill()
