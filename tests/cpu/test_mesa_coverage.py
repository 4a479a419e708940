"""With snapping on, the cpu covers exactly the pixels Mesa's llvmpipe covers.

Triangles are handed to both in clip space (w = 1, x and y chosen so that both sides see
the same float32 numbers), and each triangle's coverage on the gpu (moderngl, one draw per
triangle) is compared pixel for pixel with `rasterize_clip`'s: random ones, huge ones
mostly off the window (llvmpipe clips those at the border), slivers, tiny ones, edges
through pixel centres (the fill convention) and shared edges.
"""

from __future__ import annotations

import numpy as np
import pytest

from app.cpu.geometry import rasterize_clip

moderngl = pytest.importorskip("moderngl")

W, H = 64, 48

_VS = """#version 330
in vec2 in_ndc;
void main() { gl_Position = vec4(in_ndc, 0.0, 1.0); }"""
_FS = """#version 330
out vec4 color;
void main() { color = vec4(1.0); }"""


@pytest.fixture(scope="module")
def gl():
    try:
        ctx = moderngl.create_standalone_context(backend="egl")
    except Exception as exc:  # no EGL / no Mesa on this machine
        pytest.skip(f"no headless OpenGL context: {exc}")
    if "llvmpipe" not in ctx.info["GL_RENDERER"]:
        ctx.release()
        pytest.skip(f"not llvmpipe: {ctx.info['GL_RENDERER']}")
    yield ctx
    ctx.release()


def ndc_of(xy: np.ndarray) -> np.ndarray:
    """Window positions (rows from the top) -> float32 NDC; exact for the inputs below
    (multiples of 2^-16 well inside float32's range), so GL's viewport gives xy back."""
    ndc = np.empty(xy.shape, dtype=np.float32)
    ndc[..., 0] = xy[..., 0] * (2.0 / W) - 1.0
    ndc[..., 1] = (H - xy[..., 1]) * (2.0 / H) - 1.0
    return ndc


def gpu_coverage(ctx, xy: np.ndarray) -> np.ndarray:
    prog = ctx.program(vertex_shader=_VS, fragment_shader=_FS)
    fbo = ctx.framebuffer(color_attachments=[ctx.texture((W, H), 4)])
    vbo = ctx.buffer(ndc_of(xy).tobytes())
    vao = ctx.vertex_array(prog, [(vbo, "2f", "in_ndc")])
    fbo.use()
    out = np.zeros((len(xy), H, W), dtype=bool)
    for t in range(len(xy)):
        fbo.clear(0.0, 0.0, 0.0, 0.0)
        vao.render(moderngl.TRIANGLES, vertices=3, first=3 * t)
        img = np.frombuffer(fbo.read(components=4), dtype=np.uint8).reshape(H, W, 4)
        out[t] = img[::-1, :, 0] > 0
    for o in (vao, vbo, fbo, prog):
        o.release()
    return out


def cpu_coverage(xy: np.ndarray, snap: bool = True) -> np.ndarray:
    clip = np.zeros(xy.shape[:2] + (4,))
    clip[..., :2] = ndc_of(xy)
    clip[..., 3] = 1.0
    r = rasterize_clip(clip, (W, H), snap=snap)
    out = np.zeros((len(xy), H, W), dtype=bool)
    f = r.fragments
    out[r.src[f.tri], f.y, f.x] = True
    return out


def grid(values: np.ndarray, step: float) -> np.ndarray:
    return np.round(values / step) * step


def cases() -> dict[str, np.ndarray]:
    rng = np.random.default_rng(13)
    q = 2.0**-16
    sliver_a = rng.uniform(0, 64, (60, 1, 2))
    sliver_d = rng.normal(0, 1, (60, 1, 2)) * 40
    sliver = np.concatenate([sliver_a, sliver_a + sliver_d,
                             sliver_a + 0.5 * sliver_d + rng.normal(0, 0.01, (60, 1, 2))], axis=1)
    tiny = rng.uniform(0, 64, (150, 1, 2)) + rng.uniform(-0.8, 0.8, (150, 3, 2))
    # a fan of triangles round one vertex, corners on half pixels: shared edges through
    # pixel centres in every direction
    centre = np.array([31.5, 23.5])
    angles = np.linspace(0, 2 * np.pi, 25)[:-1]
    rim = grid(centre + 20 * np.stack([np.cos(angles), np.sin(angles)], axis=1), 0.5)
    fan = np.stack([np.broadcast_to(centre, rim.shape), rim, np.roll(rim, -1, axis=0)], axis=1)
    return {
        "random": grid(rng.uniform(-8, 72, (200, 3, 2)), q),
        "on pixel centres": grid(rng.uniform(-2, 66, (200, 3, 2)), 0.5),
        "on the snap grid's ties": grid(rng.uniform(0, 48, (100, 3, 2)), 1 / 512),
        "huge, mostly off the window": grid(rng.uniform(-600, 600, (100, 3, 2)), q),
        "slivers": grid(sliver, q),
        "tiny": grid(tiny, q),
        "a fan with shared edges": fan,
    }


@pytest.mark.parametrize("name", list(cases()))
def test_snapped_coverage_is_llvmpipes_pixel_for_pixel(gl, name):
    xy = cases()[name]
    gpu = gpu_coverage(gl, xy)
    cpu = cpu_coverage(xy)
    assert gpu.sum() > 0
    bad = np.flatnonzero((gpu != cpu).any(axis=(1, 2)))
    assert not len(bad), f"{name}: triangles {bad[:5].tolist()} differ, e.g. {xy[bad[0]].tolist()}"


def test_exact_coverage_differs_from_llvmpipe_where_the_snap_decides(gl):
    # The switch matters: without snapping, centres on edges and triangles cut at the
    # window's border go the other way in some cases, so the check above can fail.
    xy = cases()["on pixel centres"]
    assert (gpu_coverage(gl, xy) != cpu_coverage(xy, snap=False)).sum() > 10


def test_the_fan_covers_each_pixel_once(gl):
    fan = cases()["a fan with shared edges"]
    counts = cpu_coverage(fan).sum(axis=0)
    assert counts.max() == 1 and counts.sum() > 900
