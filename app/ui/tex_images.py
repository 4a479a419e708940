"""Formulas typeset by MicroTeX into textures the viewer owns, at most a bounded number.

Why not imgui_md for the live formula: imgui_md typesets each new formula text into a texture
(an ImTextureData registered with imgui) that it never frees, and the formula panel shows a
new text for every new set of live values, so a lecture of slider dragging grew the viewer by
gigabytes. Here MicroTeX only makes the pixels (`imgui_microtex.render`, about 0.2 ms for one
of our formulas on this machine); the texture is a moderngl one of ours, kept in a cache
keyed by (LaTeX, size, colour, style) and released when the cache is over its bound and the
texture was not used in the frame being built. The bound is both a count and bytes, so a
drag costs new images but never more memory than the bound; an evicted image's texture goes
to a small pool (the oldest released first) for the next formula of its size.

Eviction happens in `begin_frame`, before the GUI names any texture: the previous frame's
draw data, which may still name an evicted texture, has been drawn by then (Retired in
app/ui/views.py explains what goes wrong otherwise).
"""

from __future__ import annotations

import os
from collections import OrderedDict
from dataclasses import dataclass

import numpy as np
from imgui_bundle import imgui_microtex as mt

from .formulas import assets_folder
from .locale_setup import ensure_microtex_locale

POOL_W, POOL_H = 32, 16  # texture sizes are rounded up to these steps, to be reused


@dataclass
class TexImage:
    """One typeset formula: its texture and where its baseline is (pixels from the top)."""

    texture: object  # moderngl.Texture
    width: int
    height: int
    baseline: int
    key: tuple = ()
    frame: int = 0  # the last frame that drew it
    alive: bool = True  # False once evicted: its texture pooled for another or released

    @property
    def glo(self) -> int:
        return self.texture.glo

    @property
    def uv(self) -> tuple[float, float]:
        """The image's corner in its texture (which is rounded up to a pool size)."""
        tw, th = self.texture.size
        return self.width / tw, self.height / th

    @property
    def nbytes(self) -> int:
        tw, th = self.texture.size
        return tw * th * 4


class TexImages:
    """A bounded cache of formula textures. `get` typesets on a miss; `begin_frame` evicts.

    MAX_IMAGES and MAX_BYTES bound what is kept between frames; one frame may use more (a
    panel with more formulas than the bound shows them all), and the surplus goes at the
    next `begin_frame`."""

    MAX_IMAGES = 160
    MAX_BYTES = 24 * 2**20
    MAX_FREE = 64  # textures kept for reuse beyond the images; the oldest go first

    def __init__(self, ctx) -> None:
        self.ctx = ctx
        self._images: OrderedDict[tuple, TexImage | None] = OrderedDict()
        self._bytes = 0
        self.frame = 0
        self.typeset = 0  # formulas typeset (cache misses) since the start
        self.made = 0  # textures made (the others were reused from the pool)
        self.released = 0  # images evicted (their textures pooled or released)
        self._free: list = []  # textures of evicted images, the oldest first
        self.failed: dict[str, str] = {}  # LaTeX MicroTeX refused -> its error (a bug of ours)
        self.available = _init_microtex()

    def __len__(self) -> int:
        return len(self._images)

    @property
    def nbytes(self) -> int:
        return self._bytes

    @property
    def pooled_nbytes(self) -> int:
        """The textures kept for reuse (MAX_FREE of them, outside MAX_BYTES)."""
        return sum(t.size[0] * t.size[1] * 4 for t in self._free)

    def begin_frame(self) -> None:
        """A new frame: drop the least recently used images beyond the bound that the last
        frame did not draw (it has been drawn already, so their textures can go)."""
        self.frame += 1
        while self._images and (len(self._images) > self.MAX_IMAGES
                                or self._bytes > self.MAX_BYTES):
            key, image = next(iter(self._images.items()))
            if image is not None and image.frame >= self.frame - 1:
                break  # everything older has gone; what is left was drawn last frame
            self._drop(key)

    def get(self, latex: str, size: float, color: int, display: bool) -> TexImage | None:
        """The texture of `latex` at `size` pixels in `color` (imgui's ImU32), display
        style for $$...$$; None when MicroTeX cannot typeset it (then show it as text)."""
        key = (latex, round(float(size) * 4) / 4, int(color), bool(display))
        if key in self._images:
            self._images.move_to_end(key)
            image = self._images[key]
        else:
            image = self._typeset(*key)
            self._images[key] = image
            if image is not None:
                self._bytes += image.nbytes
        if image is not None:
            image.frame = self.frame
        return image

    def touch(self, image: TexImage) -> bool:
        """`image` is drawn again this frame (a layout kept from an earlier frame): True,
        or False when it has been evicted meanwhile (lay out again)."""
        if not image.alive:
            return False
        self._images.move_to_end(image.key)
        image.frame = self.frame
        return True

    def _typeset(self, latex: str, size: float, color: int, display: bool) -> TexImage | None:
        if not self.available:
            return None

        style = mt.TexStyle.display if display else mt.TexStyle.text
        try:
            f = mt.render(latex, size, color, style)
        except Exception as e:  # noqa: BLE001  (a formula MicroTeX rejects: shown as text)
            self.failed[latex] = f"{type(e).__name__}: {e}"
            return None
        if f.width <= 0 or f.height <= 0:
            self.failed[latex] = "empty"
            return None
        # The texture is rounded up to a pool size and reused: a drag's formulas have the
        # same size frame after frame (the digits are as wide as each other), and making and
        # freeing textures by the thousand left llvmpipe's heap growing.
        tw, th = -(-f.width // POOL_W) * POOL_W, -(-f.height // POOL_H) * POOL_H
        pixels = np.zeros((th, tw, 4), np.uint8)  # zeros around: what LINEAR blends with
        pixels[:f.height, :f.width] = f.pixels_as_array()
        texture = next((t for t in reversed(self._free) if t.size == (tw, th)), None)
        if texture is not None:
            self._free.remove(texture)
            texture.write(pixels.tobytes())
        else:
            texture = self.ctx.texture((tw, th), 4, pixels.tobytes())
            texture.filter = (self.ctx.LINEAR, self.ctx.LINEAR)
            self.made += 1
        self.typeset += 1
        return TexImage(texture, f.width, f.height, f.baseline_y,
                        key=(latex, size, color, display))

    def _drop(self, key) -> None:
        image = self._images.pop(key)
        if image is not None:
            self._bytes -= image.nbytes
            image.alive = False
            self.released += 1
            self._free.append(image.texture)  # the newest freed are the likeliest to fit
            while len(self._free) > self.MAX_FREE:
                self._free.pop(0).release()

    def clear(self) -> None:
        """Release every texture (before the GL context goes)."""
        while self._images:
            self._drop(next(iter(self._images)))
        for texture in self._free:
            texture.release()
        self._free.clear()


def _init_microtex() -> bool:
    """MicroTeX ready in this process (imgui_md may have started it already); False when
    it cannot run here (no en_US.UTF-8 locale, no fonts): formulas then show as text."""
    try:
        if not ensure_microtex_locale():
            return False
        if not mt.is_initialized():
            fonts = os.path.join(assets_folder(), "fonts", "latex")
            mt.init(os.path.join(fonts, "latinmodern-math.clm1"),
                    os.path.join(fonts, "latinmodern-math.otf"))
        return bool(mt.is_initialized())
    except Exception:  # noqa: BLE001  (no MicroTeX: plain text)
        return False


__all__ = ["TexImage", "TexImages"]
