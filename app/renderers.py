"""The renderer factory: "cpu" (the reference), "gpu" (OpenGL 3.3 core) or "fixed" (Mesa's
fixed-function pipeline). Below the command line and the viewer, so the analysis code can
make renderers without importing either.

Every renderer has `render(scene, size) -> Frame` and `close()`, which lets go of what it
holds (gpu: its GL objects and context; fixed: its worker process; cpu: its kept geometry)."""

from __future__ import annotations

RENDERERS: tuple[str, ...] = ("cpu", "gpu", "fixed")


def make_renderer(kind: str):
    """A new renderer of `kind`; each is imported only when asked for (the gpu and fixed ones
    load OpenGL)."""
    if kind == "cpu":
        from .cpu.pipeline import CpuRenderer  # noqa: PLC0415

        return CpuRenderer()
    if kind == "gpu":
        from .gpu.renderer import GpuRenderer  # noqa: PLC0415

        return GpuRenderer()
    if kind == "fixed":
        from .fixed.renderer import FixedRenderer  # noqa: PLC0415

        return FixedRenderer()
    raise ValueError(f"unknown renderer {kind!r} (allowed: {', '.join(RENDERERS)})")
