"""How far apart two 8-bit images are, where, and a picture of it: the one image
difference. `compare`, the viewer's statistics panel and difference view, a match
exercise's judge, the lessons' and parity tests all measure with it, so the same images
give the same numbers everywhere.

Errors are in 1/255 units (one step of an 8-bit channel), the largest over RGBA at each
pixel. Where renderers may round a pixel's coverage differently (silhouettes, edges seen
through a blended surface, exact rather than Mesa's coverage), a 1-pixel band is masked
and reported apart (SEMANTICS.md, "Tolerances"); `against_cpu` decides that from the cpu
reference frame alone.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Metrics:
    max_abs: float  # 1/255 units, over RGBA
    rmse: float  # 1/255 units
    psnr: float  # dB (inf when equal)
    over_2: float  # share of compared pixels with some channel more than 2/255 off
    pixels: int  # pixels compared
    band_max_abs: float  # the same max over the masked silhouette band
    band_pixels: int

    def row(self) -> str:
        psnr = "inf" if self.psnr == float("inf") else f"{self.psnr:.1f}"
        return (f"{self.max_abs:7.0f} {self.rmse:7.2f} {psnr:>7s} {100 * self.over_2:7.2f}% "
                f"{self.band_max_abs:7.0f} {self.band_pixels:7d}")

    HEADER = f"{'max':>7s} {'rmse':>7s} {'psnr':>7s} {'>2/255':>8s} {'band':>7s} {'band px':>7s}"


def dilate(mask: np.ndarray, radius: int = 1) -> np.ndarray:
    """Grow a boolean mask by `radius` pixels (a square neighbourhood)."""
    out = mask.copy()
    h, w = mask.shape
    padded = np.pad(mask, radius)
    for dy in range(-radius, radius + 1):
        for dx in range(-radius, radius + 1):
            out |= padded[radius + dy:radius + dy + h, radius + dx:radius + dx + w]
    return out


def _neighbours_differ(a: np.ndarray, b: np.ndarray | None = None) -> np.ndarray:
    """Pixels whose right or lower neighbour differs in `a` (and, if given, also in `b`),
    marked on both sides of the boundary."""
    edge = np.zeros(a.shape[:2], dtype=bool)
    dx = a[:, 1:] != a[:, :-1]
    dy = a[1:, :] != a[:-1, :]
    if b is not None:
        dx &= b[:, 1:]
        dy &= b[1:, :]
    edge[:, 1:] |= dx
    edge[:, :-1] |= dx
    edge[1:, :] |= dy
    edge[:-1, :] |= dy
    return edge


def silhouette_band(object_ids: np.ndarray, depth: np.ndarray | None = None,
                    relative_jump: float = 0.02, triangle_ids: np.ndarray | None = None,
                    rgba8: np.ndarray | None = None, color_jump: int = 6) -> np.ndarray:
    """Pixels within one pixel of an edge whose coverage renderers may round differently:
    where the object under the pixel changes (background included), where the depth jumps
    (an object in front of itself), and, given triangle ids and the image, where the
    triangle changes *and* the colour jumps by more than `color_jump`/255 (flat shading,
    the creases of a faceted mesh: a one-pixel coverage difference there is a big one)."""
    ids = np.asarray(object_ids)
    edge = _neighbours_differ(ids)
    if depth is not None:
        d = np.asarray(depth, dtype=np.float64)
        scale = np.maximum(1.0 - d, 1e-9)  # window z crowds towards 1: compare relative gaps
        jump_x = np.abs(d[:, 1:] - d[:, :-1]) > relative_jump * scale[:, 1:]
        jump_y = np.abs(d[1:, :] - d[:-1, :]) > relative_jump * scale[1:, :]
        edge[:, 1:] |= jump_x
        edge[1:, :] |= jump_y
    if triangle_ids is not None and rgba8 is not None:
        c = rgba8.astype(np.int32)
        jump = np.zeros(ids.shape, dtype=bool)
        jump[:, 1:] |= np.abs(c[:, 1:] - c[:, :-1]).max(axis=2) > color_jump
        jump[1:, :] |= np.abs(c[1:, :] - c[:-1, :]).max(axis=2) > color_jump
        jump[:, :-1] |= jump[:, 1:].copy()
        jump[:-1, :] |= jump[1:, :].copy()
        edge |= _neighbours_differ(np.asarray(triangle_ids)) & jump
    return dilate(edge, 1)


def pixel_difference(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(H, W) max over the channels of |a - b| of two (H, W, C) uint8 images (RGBA, or
    their RGB where alpha is not on screen), in 1/255."""
    return np.abs(a.astype(np.int32) - b.astype(np.int32)).max(axis=2)


def compare(a: np.ndarray, b: np.ndarray, band: np.ndarray | None = None) -> Metrics:
    """Metrics of image b against the reference a (both (H, W, 4) uint8), `band` masked."""
    diff = pixel_difference(a, b)
    sq = (a.astype(np.float64) - b.astype(np.float64)) ** 2
    band = np.zeros(diff.shape, dtype=bool) if band is None else band
    keep = ~band
    n = int(keep.sum())
    mse = float(sq[keep].mean()) if n else 0.0
    return Metrics(
        max_abs=float(diff[keep].max()) if n else 0.0,
        rmse=float(np.sqrt(mse)),
        psnr=float("inf") if mse == 0 else float(10 * np.log10(255.0**2 / mse)),
        over_2=float((diff[keep] > 2).mean()) if n else 0.0,
        pixels=n,
        band_max_abs=float(diff[band].max()) if band.any() else 0.0,
        band_pixels=int(band.sum()),
    )


# --- Against the cpu reference ----------------------------------------------------------------


def reference_band(ref) -> np.ndarray:
    """The pixels whose coverage renderers may round differently, from a cpu frame: the
    silhouettes and colour creases on top, and the edges of everything seen through a
    blended surface (each write layer's own object boundaries)."""
    band = silhouette_band(ref.info["object_ids"], ref.depth,
                           triangle_ids=ref.info["triangle_ids"], rgba8=ref.rgba8)
    layers = ref.info["layer_object_ids"]
    if len(layers) > 1:
        for ids in layers:
            band |= silhouette_band(ids)
    return band


def needs_band(scene, snap: bool = True) -> bool:
    """Whether a comparison masks edges. The cpu reference covers exactly the pixels
    llvmpipe covers (app.cpu.raster, snapped), so an opaque scene is compared on every
    pixel; blended scenes keep the band (edges seen through a translucent surface), and
    so does the exact rasterization."""
    return not snap or any(o.blend is not None for o in scene.objects)


def comparison_band(ref) -> np.ndarray:
    """The band a comparison against the cpu frame `ref` masks (`needs_band`, from what the
    frame says of its scene: blending, and whether its coverage was Mesa's)."""
    if not ref.info.get("snap", True) or ref.info.get("blending", True):
        return reference_band(ref)
    return np.zeros(ref.rgba8.shape[:2], dtype=bool)


def against_cpu(ref, rgba8: np.ndarray) -> Metrics:
    """An image against the cpu reference frame `ref` (a Frame of CpuRenderer.render): what
    `compare` prints for it and the viewer's statistics panel shows."""
    if rgba8.shape != ref.rgba8.shape:
        raise ValueError(f"image sizes differ: {rgba8.shape} vs {ref.rgba8.shape}")
    return compare(ref.rgba8, rgba8, comparison_band(ref))


# --- The heat map -------------------------------------------------------------------------------

# A perceptual ramp (inferno-like): dark for small differences, bright yellow for the scale's top
HEAT_STOPS = ((0.0, (20, 11, 52)), (0.25, (101, 21, 110)), (0.5, (188, 55, 84)),
              (0.75, (249, 142, 9)), (1.0, (252, 255, 164)))


def heat_lut() -> np.ndarray:
    t = np.linspace(0.0, 1.0, 256)
    xs = [s for s, _ in HEAT_STOPS]
    return np.stack([np.interp(t, xs, [c[k] for _, c in HEAT_STOPS]) for k in range(3)],
                    axis=1).astype(np.uint8)


_LUT = heat_lut()


def heat_color(t: float) -> tuple[float, float, float]:
    """The ramp's colour at t in [0, 1], as floats (for the scale bar)."""
    c = _LUT[int(round(min(max(t, 0.0), 1.0) * 255))]
    return (c[0] / 255.0, c[1] / 255.0, c[2] / 255.0)


def colormap(t: np.ndarray) -> np.ndarray:
    """t in [0, 1] -> RGBA8 along the heat map's ramp (dark purple .. pale yellow)."""
    rgb = _LUT[(np.clip(np.asarray(t, dtype=np.float64), 0.0, 1.0) * 255).astype(np.uint8)]
    return np.concatenate([rgb, np.full(rgb.shape[:-1] + (1,), 255, np.uint8)], axis=-1)


def nice_scale(max_diff: int) -> int:
    """The heat map's top, in 1/255: the smallest power of two >= the largest difference,
    at least 4 (so 1/255 of rounding never looks alarming), at most 255."""
    s = 4
    while s < max_diff and s < 255:
        s *= 2
    return min(s, 255)


@dataclass(frozen=True, eq=False)
class DiffResult:
    rgba8: np.ndarray  # (H, W, 4) the heat map, row 0 at the top
    diff: np.ndarray  # (H, W) max over RGBA of |a - b|, in 1/255
    max: int
    share_over_2: float  # percent of pixels that differ by more than 2/255
    scale: int


# The difference worth seeing starts at the tolerance: 0 and 1/255 (rounding between two
# correct renderers) are neutral greys, colour starts at SEEN_FROM/255. A lesson where the
# gpu and the cpu differ by 1/255 at most (15, 16) showed a solid magenta area next to grey.
SEEN_FROM = 2
RAMP_FROM = 0.2  # SEEN_FROM takes the ramp's colour here: already a colour, not near black


def diff_t(d, scale: int):
    """Where a difference of `d`/255 (>= SEEN_FROM) sits on the ramp, for a scale whose top
    is `scale`/255: RAMP_FROM at SEEN_FROM, 1 at the top."""
    span = max(scale - SEEN_FROM, 1)
    return np.clip(RAMP_FROM + (1.0 - RAMP_FROM) * (np.asarray(d, np.float32) - SEEN_FROM)
                   / span, 0.0, 1.0)


def diff_colors(d: np.ndarray, base: np.ndarray, scale: int) -> np.ndarray:
    """(H, W, 3) uint8: the difference's colour scale, decided here only (the viewer's
    difference view and its legend, `compare`'s heat maps, anything that marks where an
    error is). `d`: (H, W) differences in 1/255; `base`: (H, W, >=3) the picture whose
    shape shows where nothing differs. 0: its luminance, dim grey; 1: a lighter neutral
    grey over it; from SEEN_FROM: the ramp, RAMP_FROM at SEEN_FROM to its top at `scale`."""
    lum = base[..., :3].astype(np.float32).mean(axis=2)
    grey0 = lum * 0.3
    grey1 = 70.0 + lum * 0.15  # rounding: seen, neutral, brighter than any dim grey
    heat = _LUT[(diff_t(d, scale) * 255).astype(np.uint8)].astype(np.float32)
    grey = np.where(d == 0, grey0, grey1)[..., None].repeat(3, axis=2)
    return np.where((d >= SEEN_FROM)[..., None], heat, grey).astype(np.uint8)


def legend_colors(scale: int) -> tuple[tuple, tuple, list[tuple[float, tuple]]]:
    """The legend's colours, from diff_colors' rule: the grey of 0 and of 1 over a black
    picture, and the ramp as (t along the ramp's part of the bar, colour) stops."""
    g0, g1 = (0.0, 0.0, 0.0), (70 / 255.0,) * 3
    stops = []
    for k in range(9):
        v = SEEN_FROM + (scale - SEEN_FROM) * k / 8
        stops.append((k / 8, heat_color(float(diff_t(v, scale)))))
    return g0, g1, stops


def diff_heatmap(a: np.ndarray, b: np.ndarray, scale: int | None = None,
                 scale_bar: bool = False) -> DiffResult:
    """|a - b| of two RGBA8 images, coloured by `diff_colors` (0 and 1/255 grey, colour
    from the tolerance up) at a top of `scale` in 1/255 (`nice_scale` of the largest
    difference when not given). With scale_bar, a 12-pixel strip at the bottom shows the
    same colours from 0 (left) to the scale (right)."""
    d = pixel_difference(a, b)
    mx = int(d.max()) if d.size else 0
    scale = scale or nice_scale(mx)
    rgb = diff_colors(d, b, scale)
    if scale_bar and rgb.shape[0] > 24:
        ramp = np.round(np.linspace(0.0, scale, rgb.shape[1]))[None]
        rgb[-12:] = diff_colors(ramp, np.zeros(ramp.shape + (3,), np.uint8), scale)
    out = np.concatenate([rgb, np.full(d.shape + (1,), 255, np.uint8)], axis=2)
    share = float((d > 2).mean() * 100.0) if d.size else 0.0
    return DiffResult(out, d, mx, share, int(scale))
