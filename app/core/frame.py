"""What a renderer returns, and how it becomes a PNG file.

All renderers hand back the same `Frame`: 8-bit RGBA with the top image row first (as in a
PNG; GL's read-back is flipped once, inside each gpu/fixed renderer), plus the window-space
depth where the renderer has it.
"""

from __future__ import annotations

import struct
import zlib
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .output import atomic_write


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


def rows_from_gl(data, width: int, height: int, channels: int = 4, dtype=np.uint8,
                 as_dtype=None) -> np.ndarray:
    """GL's read-back (glReadPixels, a framebuffer's read: rows from the bottom) as an image
    with row 0 at the top, (H, W, C) or (H, W) for one channel, a new array (`as_dtype`:
    of that type). The one place GL's row order is turned."""
    a = (np.frombuffer(data, dtype=dtype) if isinstance(data, bytes | bytearray | memoryview)
         else np.asarray(data, dtype=dtype))
    a = a.reshape((height, width) if channels == 1 else (height, width, channels))[::-1]
    return a.astype(dtype if as_dtype is None else as_dtype)


def gl_window_y(y: float, height: int) -> float:
    """A position y in image rows (row 0 at the top) as GL's window y (up from the bottom
    edge), and back: the same turn. A pixel's centre at row r is GL's y = height - (r + 0.5);
    its GL row index is height - 1 - r (`gl_row`)."""
    return height - y


def gl_row(row: int, height: int) -> int:
    """Image row `row` (0 at the top) as GL's row index (0 at the bottom), and back."""
    return height - 1 - row


def to_unorm8(rgba: np.ndarray) -> np.ndarray:
    """Float colour to an 8-bit target as GL does: clamp to [0, 1], round to nearest.
    NaN becomes 0, which is what llvmpipe writes for a NaN fragment."""
    x = np.clip(np.asarray(rgba, dtype=np.float64), 0.0, 1.0)  # +-inf clamp to 1 and 0
    x *= 255.0
    x += 0.5
    np.floor(x, out=x)
    x[np.isnan(x)] = 0.0
    return x.astype(np.uint8)


MAX_READ_PIXELS = 8192 * 8192  # the largest picture the CLI renders


def write_png_atomic(path: str | Path, rgba8: np.ndarray, text: dict[str, str] | None = None,
                     overwrite: bool = True) -> Path:
    """Write the whole file or nothing (`output.atomic_write`: a temporary file in the same
    folder, then a rename; the umask's mode; no temporary file left by SIGINT/SIGTERM).
    With overwrite=False an existing file is an error, never silently replaced."""
    from PIL import Image, PngImagePlugin  # noqa: PLC0415  (Pillow, 40 ms, only where PNGs are written)

    info = PngImagePlugin.PngInfo()
    for key, value in (text or {}).items():
        info.add_itxt(key, value)
    image = Image.fromarray(np.ascontiguousarray(rgba8), "RGBA")
    return atomic_write(path, lambda fh: image.save(fh, "PNG", pnginfo=info), overwrite)


def read_png(path: str | Path) -> tuple[np.ndarray, dict[str, str]]:
    """RGBA8 pixels and the PNG's text chunks. A file that is no PNG, is cut short, has
    more than MAX_READ_PIXELS pixels or a text chunk too large to inflate is a LessonError
    naming it (the project's one error for bad input files)."""
    from PIL import Image  # noqa: PLC0415  (Pillow, 40 ms, only where PNGs are read)

    from .lesson import (  # noqa: PLC0415  (the loader, 50 ms: no renderer reads a PNG)
        MISSING,
        LessonError,
        stat_regular_file,
    )

    def fail(reason: str) -> LessonError:
        return LessonError(str(path), "", MISSING, reason)

    stat_regular_file(path, str(path), "PNG file")
    try:
        with Image.open(path, formats=["PNG"]) as im:  # Pillow refuses > 2 * 89M pixels here
            w, h = im.size  # from the header: nothing decoded yet
            if w * h > MAX_READ_PIXELS:
                raise fail(f"{w}x{h} pixels: at most {MAX_READ_PIXELS} pixels "
                           "(8192x8192) are read")
            text = dict(getattr(im, "text", {}) or {})
            rgba = np.asarray(im.convert("RGBA"))
    except Image.DecompressionBombError:
        raise fail(f"more than {MAX_READ_PIXELS} pixels (8192x8192): not read") from None
    except (OSError, ValueError, SyntaxError, EOFError, IndexError, struct.error,
            zlib.error) as e:  # what Pillow's PNG decoder raises for damaged files
        if isinstance(e, LessonError):
            raise
        raise fail(f"not a readable PNG file: {e}") from None
    return rgba, text
