"""A PNG written band by band, for a picture too large to hold twice (a sweep's contact
sheet at the pixel limit is 148 million pixels): the rows go through zlib as they come,
so the writer holds the caller's band and a few rows of filtered bytes, never the whole
picture or an encoder's copy of it.

    with PngRows(fh, width, height, channels=3, text={"argitasuna-scene": ...}) as png:
        png.write(band)        # (n, width, channels) uint8, top row first, any n

Each row is filtered with PNG's Up filter (the difference from the row above, bytewise
mod 256), which suits rendered pictures' smooth gradients. Text goes into compressed iTXt
chunks before the pixels, as Pillow writes them (`add_itxt(..., zip=True)`), so
`scene_io.png_text` and Pillow read them back, and a file cut short keeps its scene.
"""

from __future__ import annotations

import struct
import zlib
from typing import BinaryIO

import numpy as np

SIGNATURE = b"\x89PNG\r\n\x1a\n"
COLOR_TYPES = {3: 2, 4: 6}  # channels -> PNG colour type (RGB, RGBA), 8 bits each
IDAT_BYTES = 1 << 16  # compressed bytes per IDAT chunk
ROWS_AT_ONCE = 64  # rows filtered together: a few MB however wide the picture
UP = 2  # PNG filter type


def chunk(kind: bytes, data: bytes) -> bytes:
    return (struct.pack(">I", len(data)) + kind + data
            + struct.pack(">I", zlib.crc32(kind + data)))


def itxt(keyword: str, text: str) -> bytes:
    """A compressed iTXt chunk (no language tag, no translated keyword)."""
    body = (keyword.encode("latin-1") + b"\0" + b"\1\0" + b"\0" + b"\0"
            + zlib.compress(text.encode("utf-8")))
    return chunk(b"iTXt", body)


class PngRows:
    """Writes a PNG to `fh` row band by row band; `close()` (or the with block) checks
    that every row came and ends the file."""

    def __init__(self, fh: BinaryIO, width: int, height: int, channels: int = 3,
                 text: dict[str, str] | None = None, level: int = 6) -> None:
        if channels not in COLOR_TYPES:
            raise ValueError(f"{channels} channels: a PNG here is RGB (3) or RGBA (4)")
        self.fh, self.width, self.height, self.channels = fh, width, height, channels
        self.rows = 0
        self._above = np.zeros((width * channels,), np.uint8)  # the row before the first
        self._zip = zlib.compressobj(level)
        self._pending = bytearray()
        fh.write(SIGNATURE)
        fh.write(chunk(b"IHDR", struct.pack(">IIBBBBB", width, height, 8,
                                            COLOR_TYPES[channels], 0, 0, 0)))
        for key, value in (text or {}).items():
            fh.write(itxt(key, value))

    def write(self, band: np.ndarray) -> None:
        band = np.asarray(band, dtype=np.uint8)
        if band.shape[1:] != (self.width, self.channels):
            raise ValueError(f"rows of shape {band.shape[1:]}; this PNG has "
                             f"({self.width}, {self.channels})")
        if self.rows + len(band) > self.height:
            raise ValueError(f"more than the {self.height} rows of this PNG")
        flat = band.reshape(len(band), -1)
        for s in range(0, len(flat), ROWS_AT_ONCE):
            rows = flat[s:s + ROWS_AT_ONCE]
            out = np.empty((len(rows), 1 + rows.shape[1]), np.uint8)
            out[:, 0] = UP
            out[0, 1:] = rows[0] - self._above  # uint8 arithmetic wraps: mod 256
            out[1:, 1:] = rows[1:] - rows[:-1]
            self._above = rows[-1].copy()
            self._emit(self._zip.compress(out.tobytes()))
        self.rows += len(band)

    def _emit(self, data: bytes, final: bool = False) -> None:
        self._pending += data
        while len(self._pending) >= IDAT_BYTES or (final and self._pending):
            self.fh.write(chunk(b"IDAT", bytes(self._pending[:IDAT_BYTES])))
            del self._pending[:IDAT_BYTES]

    def close(self) -> None:
        if self.rows != self.height:
            raise ValueError(f"{self.rows} of the PNG's {self.height} rows were written")
        self._emit(self._zip.flush(), final=True)
        self.fh.write(chunk(b"IEND", b""))

    def __enter__(self) -> PngRows:
        return self

    def __exit__(self, kind, value, tb) -> None:
        if kind is None:
            self.close()
