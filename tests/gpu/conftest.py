"""One headless EGL context (moderngl on Mesa llvmpipe) for the whole gpu test session."""

from __future__ import annotations

import pytest

pytest.importorskip("moderngl")


@pytest.fixture(scope="session")
def gpu():
    """The session's GpuRenderer, on a standalone EGL context of its own."""
    from app.gpu.renderer import GpuRenderer  # noqa: PLC0415

    try:
        renderer = GpuRenderer()
    except Exception as exc:  # no EGL / no Mesa on this machine
        pytest.skip(f"no headless OpenGL context: {exc}")
    yield renderer
    renderer.release()


@pytest.fixture(scope="session")
def ctx(gpu):
    """The session's moderngl context (core 4.5 on llvmpipe)."""
    return gpu.ctx


@pytest.fixture(autouse=True)
def _no_gl_errors_left(request):
    """Every test that draws leaves the context without a pending GL error."""
    uses_gl = "gpu" in request.fixturenames or "ctx" in request.fixturenames
    ctx = request.getfixturevalue("ctx") if uses_gl else None
    if uses_gl:  # tests that call the context directly need it current
        request.getfixturevalue("gpu").ctx.__enter__()
    yield
    if ctx is not None:
        error = ctx.error
        assert error == "GL_NO_ERROR", f"{request.node.name} left {error}"
