"""What a renderer returns, and how it becomes a PNG file.

All renderers hand back the same `Frame`: 8-bit RGBA with the top image row first (as in a
PNG; GL's read-back is flipped once, inside each gpu/fixed renderer), plus the window-space
depth where the renderer has it.
"""

from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np


@dataclass(frozen=True, eq=False)
class Frame:
    rgba8: np.ndarray  # (H, W, 4) uint8, row 0 at the top
    depth: np.ndarray | None = None  # (H, W) window z in [0, 1]; 1 where nothing was drawn
    seconds: float = 0.0  # how long the render took (wall clock)
    info: dict = field(default_factory=dict)

    @property
    def size(self) -> tuple[int, int]:
        h, w = self.rgba8.shape[:2]
        return w, h


def to_unorm8(rgba: np.ndarray) -> np.ndarray:
    """Float colour to an 8-bit target as GL does: clamp to [0, 1], round to nearest.
    NaN becomes 0, which is what llvmpipe writes for a NaN fragment."""
    x = np.clip(np.asarray(rgba, dtype=np.float64), 0.0, 1.0)  # +-inf clamp to 1 and 0
    x *= 255.0
    x += 0.5
    np.floor(x, out=x)
    x[np.isnan(x)] = 0.0
    return x.astype(np.uint8)


def write_png_atomic(path: str | Path, rgba8: np.ndarray, text: dict[str, str] | None = None,
                     overwrite: bool = True) -> Path:
    """Write the whole file or nothing: a temporary file in the same folder, then a rename.
    With overwrite=False an existing file is an error, never silently replaced."""
    from PIL import Image, PngImagePlugin  # noqa: PLC0415  (Pillow only where PNGs are written)

    path = Path(path)
    if path.exists() and not overwrite:
        raise FileExistsError(f"{path} exists; not overwriting it")
    path.parent.mkdir(parents=True, exist_ok=True)
    info = PngImagePlugin.PngInfo()
    for key, value in (text or {}).items():
        info.add_itxt(key, value)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            Image.fromarray(np.ascontiguousarray(rgba8), "RGBA").save(fh, "PNG", pnginfo=info)
        if overwrite:
            os.replace(tmp, path)
        else:
            os.link(tmp, path)  # fails if the name was taken meanwhile
            os.unlink(tmp)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def read_png(path: str | Path) -> tuple[np.ndarray, dict[str, str]]:
    """RGBA8 pixels and the PNG's text chunks."""
    from PIL import Image  # noqa: PLC0415

    with Image.open(path) as im:
        text = dict(getattr(im, "text", {}) or {})
        rgba = np.asarray(im.convert("RGBA"))
    return rgba, text
