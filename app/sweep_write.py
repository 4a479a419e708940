"""A sweep's frames as files: an animation (GIF, WebP, animated PNG) or a contact sheet.

    write_animation(path, images, fps, text)    # by path's extension, whole file or nothing
    contact_sheet(images, cols, rows, captions) # one (H, W, 4) picture for print
    draw_label(rgba, text)                      # the moving value(s) on a frame

What each file carries (`text`: the keyword -> text chunks of a PNG export):
  .png (APNG), sheet   iTXt chunks, as `render` writes: argitasuna-scene (the first frame's
                       scene: the viewer and `render` open it) and argitasuna-sweep (the start
                       scene, the sets and every frame's values: any frame can be rebuilt)
  .gif                 one comment block (GIF keeps one per file in Pillow): the sweep
  .webp                an XMP packet holding the sweep

Pillow drops a frame identical to the one before it (its duration is added to that one),
so an integer sweep with repeated values has fewer frames than asked, and looks the same.
"""

from __future__ import annotations

from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np

from .core.output import atomic_write
from .core.scene_io import embed_scene_text

ANIMATIONS = (".gif", ".webp", ".png")
GAP = 4  # pixels between two cells of a sheet, as between a lesson's variants
XMP_NS = "https://argitasuna.eus/ns/1.0/"


def xmp_packet(text: dict[str, str]) -> bytes:
    """An XMP packet with one element per text chunk (argitasuna:sweep ...)."""
    body = "".join(f"<argitasuna:{k.removeprefix('argitasuna-')}>{escape(v)}"
                   f"</argitasuna:{k.removeprefix('argitasuna-')}>" for k, v in text.items())
    return ('<?xpacket begin="\ufeff" id="W5M0MpCehiHzreSzNTczkc9d"?>'
            '<x:xmpmeta xmlns:x="adobe:ns:meta/"><rdf:RDF '
            'xmlns:rdf="http://www.w3.org/1999/02/22-rdf-syntax-ns#">'
            f'<rdf:Description rdf:about="" xmlns:argitasuna="{XMP_NS}">{body}'
            '</rdf:Description></rdf:RDF></x:xmpmeta><?xpacket end="w"?>').encode()


def read_xmp(xmp: bytes | str) -> dict[str, str]:
    """The argitasuna-* entries of an XMP packet written by xmp_packet."""
    import xml.etree.ElementTree as ET  # noqa: PLC0415

    root = ET.fromstring(xmp if isinstance(xmp, str) else xmp.decode("utf-8"))
    return {f"argitasuna-{el.tag.split('}')[1]}": el.text or ""
            for el in root.iter() if el.tag.startswith("{" + XMP_NS)}


def write_animation(path: str | Path, images: list[np.ndarray], fps: float,
                    text: dict[str, str], overwrite: bool = False) -> Path:
    """The frames (H, W, 4) uint8 as an animation looping forever, `fps` frames a second."""
    from PIL import Image, PngImagePlugin  # noqa: PLC0415

    path = Path(path)
    ext = path.suffix.lower()
    if ext not in ANIMATIONS:
        raise ValueError(f"{path}: an animation is .gif, .webp or .png")
    duration = max(1, round(1000 / fps))
    if ext == ".gif":  # GIF has no partial alpha: the frames as the screen shows them
        frames = [Image.fromarray(np.ascontiguousarray(im[..., :3]), "RGB") for im in images]
        options = {"comment": text.get("argitasuna-sweep", "")}
    else:
        frames = [Image.fromarray(np.ascontiguousarray(im), "RGBA") for im in images]
        if ext == ".webp":
            options = {"lossless": True, "quality": 100, "method": 4, "xmp": xmp_packet(
                {"argitasuna-sweep": text.get("argitasuna-sweep", "")})}
        else:
            info = PngImagePlugin.PngInfo()
            for key, value in embed_scene_text(text, path).items():  # OBJ paths as render
                info.add_itxt(key, value, zip=True)
            options = {"pnginfo": info, "default_image": False}
    fmt = {".gif": "GIF", ".webp": "WEBP", ".png": "PNG"}[ext]

    def write(fh):
        frames[0].save(fh, fmt, save_all=True, append_images=frames[1:], duration=duration,
                       loop=0, **options)

    return atomic_write(path, write, overwrite=overwrite)  # whole file or nothing


# --- pictures ---------------------------------------------------------------------------------


def _font_files() -> list[Path]:
    """TrueType fonts with Greek (the labels' λ): the viewer's Roboto (imgui_bundle ships it),
    then DejaVu Sans where the system has it."""
    import importlib.util  # noqa: PLC0415

    files = []
    spec = importlib.util.find_spec("imgui_bundle")
    if spec is not None and spec.origin:
        fonts = Path(spec.origin).parent / "assets" / "fonts"
        files.append(fonts / "Roboto" / "Roboto-Regular.ttf")
    files.append(Path("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf"))
    return [f for f in files if f.is_file()]


def _covers(font, text: str) -> bool:
    """Whether `font` has a glyph for every character of `text` (a missing one draws the
    same box as a private-use code point)."""
    from PIL import Image, ImageDraw  # noqa: PLC0415

    def ink(ch: str) -> bytes:
        im = Image.new("L", (2 * font.size, 2 * font.size))
        ImageDraw.Draw(im).text((0, 0), ch, font=font, fill=255)
        return im.tobytes()

    missing = ink("\U0010fffd")
    return all(ch.isascii() or ink(ch) != missing for ch in set(text) if not ch.isspace())


def _font(px: int, text: str = ""):
    from PIL import ImageFont  # noqa: PLC0415

    for f in _font_files():
        try:
            font = ImageFont.truetype(str(f), px)
        except OSError:
            continue
        if _covers(font, text):
            return font
    try:
        return ImageFont.load_default(size=px)  # Pillow's own TrueType font (no Greek)
    except (TypeError, OSError, ImportError):
        return ImageFont.load_default()


def font_size(height: int) -> int:
    return max(10, round(height / 18))


def draw_label(rgba: np.ndarray, text: str, px: int | None = None) -> np.ndarray:
    """A copy of the frame with `text` at its top left, white on a dark box (readable on
    any lesson's background)."""
    from PIL import Image, ImageDraw  # noqa: PLC0415

    im = Image.fromarray(np.ascontiguousarray(rgba), "RGBA")
    font = _font(px or font_size(im.height), text)
    pad = max(2, (px or font_size(im.height)) // 3)
    overlay = Image.new("RGBA", im.size, (0, 0, 0, 0))
    draw = ImageDraw.Draw(overlay)
    box = draw.multiline_textbbox((pad, pad), text, font=font)
    draw.rectangle((box[0] - pad, box[1] - pad, box[2] + pad, box[3] + pad), fill=(0, 0, 0, 160))
    draw.multiline_text((pad, pad), text, font=font, fill=(255, 255, 255, 255))
    return np.asarray(Image.alpha_composite(im, overlay))


def contact_sheet(images: list[np.ndarray], cols: int, rows: int,
                  captions: list[str] | None = None) -> np.ndarray:
    """The frames left to right, top to bottom, in a grid of cols x rows cells on white,
    GAP pixels apart; under each, its caption (black on white) when given. Opaque: a sheet
    is for print, where the framebuffer's alpha would only wash the colours out."""
    from PIL import Image, ImageDraw  # noqa: PLC0415

    if len(images) > cols * rows:
        raise ValueError(f"{len(images)} frames do not fit a {cols}x{rows} sheet")
    h, w = images[0].shape[:2]
    px = font_size(h)
    font = _font(px, "".join(captions or ()))
    lines = max((c.count("\n") + 1 for c in captions), default=0) if captions else 0
    cap_h = (lines * round(px * 1.25) + px // 2) if lines else 0
    cell_h = h + cap_h
    sheet = Image.new("RGB", (cols * w + (cols + 1) * GAP, rows * cell_h + (rows + 1) * GAP),
                      (255, 255, 255))
    draw = ImageDraw.Draw(sheet)
    for k, im in enumerate(images):
        r, c = divmod(k, cols)
        x, y = GAP + c * (w + GAP), GAP + r * (cell_h + GAP)
        sheet.paste(Image.fromarray(np.ascontiguousarray(im[..., :3]), "RGB"), (x, y))
        if captions:
            draw.multiline_text((x + w // 2, y + h + px // 4), captions[k], font=font,
                                fill=(0, 0, 0), anchor="ma", align="center")
    out = np.asarray(sheet.convert("RGBA")).copy()
    return out


__all__ = [
    "ANIMATIONS",
    "GAP",
    "contact_sheet",
    "draw_label",
    "read_xmp",
    "write_animation",
    "xmp_packet",
]
