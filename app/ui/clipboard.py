"""What the viewer puts on the clipboard: a text (the GL code panel's Copy), or the views as
a PNG picture ("Copy picture", Ctrl+Shift+C: for a slide).

    copy_text(window, text) -> bool
    copy_picture(window, rgba8) -> bool      False where the window cannot (headless)
"""

from __future__ import annotations

import io

import numpy as np
from PIL import Image

from .x11_selections import offer_png, offer_text


def png_bytes(rgba8: np.ndarray) -> bytes:
    out = io.BytesIO()
    Image.fromarray(np.ascontiguousarray(rgba8), "RGBA").save(out, "PNG")
    return out.getvalue()


def _x11(window) -> bool:
    return hasattr(window, "_clipboard_atom")  # pyglet's X11 window (mended at start)


def copy_text(window, text: str) -> bool:
    try:
        if _x11(window):
            offer_text(window, text)
        else:
            window.set_clipboard_text(text)
    except Exception:  # noqa: BLE001  (a headless window has no clipboard)
        return False
    return True


def copy_picture(window, rgba8: np.ndarray) -> bool:
    if not _x11(window):
        return False
    return offer_png(window, png_bytes(rgba8))
