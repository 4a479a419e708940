"""How far apart two 8-bit images are, away from silhouettes, and a picture of where.

Errors are in 1/255 units (one step of an 8-bit channel). Silhouettes, where a pixel's
coverage depends on sub-pixel rounding that renderers are free to do differently, are
masked by a 1-pixel band and reported apart (SEMANTICS.md, "Tolerances").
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


def compare(a: np.ndarray, b: np.ndarray, band: np.ndarray | None = None) -> Metrics:
    """Metrics of image b against the reference a (both (H, W, 4) uint8)."""
    diff = np.abs(a.astype(np.int32) - b.astype(np.int32)).max(axis=2)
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


def heat_map(a: np.ndarray, b: np.ndarray, full_scale: float = 8.0,
             scale_bar: bool = True) -> np.ndarray:
    """|a - b| (max over channels) as colours: black 0, blue, magenta, red, yellow at
    `full_scale`/255 and above. With scale_bar, a 12-pixel strip at the bottom shows the
    colours from 0 (left) to full_scale (right)."""
    diff = np.abs(a.astype(np.int32) - b.astype(np.int32)).max(axis=2) / full_scale
    rgba = colormap(np.clip(diff, 0.0, 1.0))
    if scale_bar and rgba.shape[0] > 24:
        ramp = colormap(np.linspace(0.0, 1.0, rgba.shape[1]))
        rgba[-12:] = ramp[None]
    return rgba


_STOPS = np.array([[0, 0, 0], [0, 0, 255], [200, 0, 200], [255, 0, 0], [255, 255, 0]], float)


def colormap(t: np.ndarray) -> np.ndarray:
    """t in [0, 1] -> RGBA8 along black, blue, magenta, red, yellow."""
    x = np.asarray(t, dtype=np.float64) * (len(_STOPS) - 1)
    i = np.clip(np.floor(x).astype(int), 0, len(_STOPS) - 2)
    f = (x - i)[..., None]
    rgb = _STOPS[i] * (1 - f) + _STOPS[i + 1] * f
    alpha = np.full(rgb.shape[:-1] + (1,), 255.0)
    return np.concatenate([rgb, alpha], axis=-1).astype(np.uint8)
