"""The renderer as a component: frame layout, timing, and living beside other GL contexts."""

from __future__ import annotations

import gc
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from app.core.model import Light, Material, Object, Scene
from app.fixed.binding import egl_loads, pyopengl_major
from app.fixed.renderer import FixedRenderer
from app.fixed.worker import WorkerError
from tests.processes import alive

from .conftest import CENTRE, triangle_scene

GOLD = Material(diffuse=(0.780392, 0.568627, 0.113725, 1.0))


def gold_scene() -> Scene:
    return triangle_scene(GOLD, (Light(),), ambient=(0.2, 0.2, 0.2, 1.0))


def test_frame_is_top_row_first_and_sized_width_by_height(renderer):
    high = triangle_scene(
        lighting=False, object={"translate": (0.0, 0.8, 0.0), "scale": (0.3, 0.3, 0.3)}
    )
    frame = renderer.render(high, (80, 40))
    assert frame.rgba8.shape == (40, 80, 4) and frame.rgba8.dtype == np.uint8
    assert frame.depth.shape == (40, 80) and frame.size == (80, 40)
    rows = np.nonzero(frame.rgba8[:, :, 0].max(axis=1))[0]
    assert rows.max() < 20, f"drawn rows {rows.min()}..{rows.max()} should be in the top half"


def test_seconds_and_time_frame_are_measured(renderer):
    frame = renderer.render(gold_scene(), (64, 64))
    assert 0.0 < frame.seconds < 5.0
    median = renderer.time_frame(gold_scene(), (64, 64), repeats=3)
    assert 0.0 < median < 5.0


def test_renders_are_independent_of_the_one_before(renderer):
    first = renderer.render(gold_scene(), (64, 64))
    cluttered = Scene(
        lights=(Light(type="spot", position=(0, 0, 2), spot_cutoff=10),),
        objects=(Object(depth_mask=False, color=(1, 0, 0, 0.5)),),
    )
    renderer.render(cluttered, (32, 32))
    again = renderer.render(gold_scene(), (64, 64))
    assert np.array_equal(first.rgba8, again.rgba8)
    assert np.array_equal(first.depth, again.depth)


def test_a_moderngl_context_in_the_same_process_keeps_working(renderer):
    """moderngl's context (EGL, or GLX where this machine has no EGL) is current again
    after each fixed-function frame, whichever context the fixed renderer has."""
    moderngl = pytest.importorskip("moderngl")
    try:
        ctx = moderngl.create_context(standalone=True, backend="egl")
    except Exception:  # no EGL here (.ci/run's no-EGL pass): the platform's own
        try:
            ctx = moderngl.create_context(standalone=True)
        except Exception as error:
            pytest.skip(f"no moderngl standalone context: {error}")
    try:
        fbo = ctx.simple_framebuffer((4, 4))
        fbo.use()
        ctx.clear(0.2, 0.4, 0.6, 1.0)
        before = fbo.read(components=4)
        frame = renderer.render(gold_scene(), (64, 64))
        assert frame.rgba8[CENTRE].tolist() == [209, 155, 39, 255]
        assert frame.info["fixed_mode"] == "process"
        ctx.clear(0.2, 0.4, 0.6, 1.0)  # still moderngl's context, current as before
        assert fbo.read(components=4) == before
        assert ctx.error == "GL_NO_ERROR"
    finally:
        ctx.release()
    assert renderer.render(gold_scene(), (64, 64)).rgba8[CENTRE].tolist() == [209, 155, 39, 255]


@pytest.mark.slow
def test_the_spawn_worker_gives_the_same_frame(renderer):
    local = renderer.render(gold_scene(), (64, 64))
    worker = FixedRenderer(isolate=True)
    try:
        remote = worker.render(gold_scene(), (64, 64))
        assert remote.info["fixed_mode"] == "worker"
        assert remote.info["pid"] != local.info["pid"]
        assert np.array_equal(remote.rgba8, local.rgba8)
        assert np.array_equal(remote.depth, local.depth)
        assert worker.time_frame(gold_scene(), (64, 64), repeats=2) > 0.0
    finally:
        worker.close()


GLX_HOST = """
import OpenGL.GL  # the host's own PyOpenGL, bound to GLX as under a real window
from app.core.model import Camera, Light, Material, Object, Scene
from app.fixed.binding import egl_loads, pyopengl_major
from app.fixed.renderer import FixedRenderer
from app.fixed.worker import WorkerError

# No `if __name__ == "__main__"` guard: the worker must not re-run this script.
scene = Scene(camera=Camera(eye=(0.0, 0.0, 3.0)), lights=(Light(),), objects=(
    Object(mesh="triangle", material=Material(diffuse=(0.780392, 0.568627, 0.113725, 1.0))),))
renderer = FixedRenderer(isolate=ISOLATE)
frame = renderer.render(scene, (32, 32))
print(frame.info["fixed_mode"], frame.rgba8[16, 16].tolist())
renderer.close()
"""


def _run_host(tmp_path, isolate) -> subprocess.CompletedProcess:
    script = tmp_path / "host.py"
    script.write_text(GLX_HOST.replace("ISOLATE", repr(isolate)))
    root = Path(__file__).resolve().parents[2]
    path = os.pathsep.join(p for p in (str(root), os.environ.get("PYTHONPATH")) if p)
    env = {**os.environ, "PYOPENGL_PLATFORM": "glx", "PYTHONPATH": path}
    return subprocess.run(
        [sys.executable, str(script)],
        env=env,
        capture_output=True,
        text=True,
        timeout=120,
        cwd=tmp_path,
    )


@pytest.mark.slow
def test_a_process_whose_pyopengl_is_bound_to_glx_renders(tmp_path):
    """PyOpenGL 3.1 bound to GLX cannot reach EGL: the frame comes from the worker. PyOpenGL
    4's one Linux platform asks EGL and GLX at run time: the frame is drawn in process. So
    is it where there is no EGL: the hidden window's GLX context is 3.1's to reach."""
    result = _run_host(tmp_path, None)
    if "GLXPlatform" in result.stderr and result.returncode:
        pytest.skip("PyOpenGL cannot load GLX here")
    assert result.returncode == 0, result.stderr
    # without EGL (.ci/run's no-EGL pass) the context is a hidden GLX window's: reachable
    expected = "process" if pyopengl_major() >= 4 or not egl_loads() else "worker"
    assert result.stdout.split("\n")[-2] == f"{expected} [209, 155, 39, 255]", result.stdout


@pytest.mark.slow
def test_a_script_without_a_main_guard_renders_in_the_worker(tmp_path):
    result = _run_host(tmp_path, True)
    if "GLXPlatform" in result.stderr and result.returncode:
        pytest.skip("PyOpenGL cannot load GLX here")
    assert result.returncode == 0, result.stderr
    assert result.stdout.splitlines() == ["worker [209, 155, 39, 255]"], result.stdout


@pytest.mark.slow
def test_the_worker_is_reused_and_ends_with_its_renderer():
    worker = FixedRenderer(isolate=True)
    pids = {worker.render(gold_scene(), (16, 16)).info["pid"] for _ in range(3)}
    assert len(pids) == 1 and os.getpid() not in pids
    (pid,) = pids
    worker.close()
    assert not alive(pid)

    dropped = FixedRenderer(isolate=True)
    pid = dropped.render(gold_scene(), (16, 16)).info["pid"]
    del dropped
    gc.collect()
    assert not alive(pid)


def test_an_error_in_the_worker_comes_back_named_and_the_worker_keeps_serving():
    worker = FixedRenderer(isolate=True)
    try:
        with pytest.raises(WorkerError, match="AttributeError"):
            worker._run("no_such_method")
        assert worker.render(gold_scene(), (16, 16)).rgba8.shape == (16, 16, 4)
    finally:
        worker.close()
