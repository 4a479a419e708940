"""A sweep's frames as files: an animation (GIF, WebP, animated PNG) or a contact sheet.

    export_sweep(sweep, out, sheet=(8, 4), ...)  # render and write: the command and the dialog
    write_animation(path, images, fps, text)     # by path's extension, whole file or nothing
    write_sheet(path, frames, cols, rows, ...)   # one picture for print, written as it renders
    draw_label(rgba, text)                       # the moving value(s) on a frame
    sweep_text(path)                             # the sweep a GIF or WebP of ours carries

What each file carries (`text`: the keyword -> text chunks of a PNG export):
  .png (APNG), sheet   iTXt chunks, as `render` writes: argitasuna-scene (the first frame's
                       scene: the viewer and `render` open it) and argitasuna-sweep (the start
                       scene, the sets and every frame's values: any frame can be rebuilt)
  .gif                 one comment block (GIF keeps one per file in Pillow): the sweep
  .webp                an XMP packet holding the sweep

Pillow drops a frame identical to the one before it (its duration is added to that one),
so an integer sweep with repeated values has fewer frames than asked, and looks the same.

Memory (measured by benchmarks/bench_sweep_memory.py, see MAX_PIXELS in app/sweep_cmd.py):
a sheet is written band by band as its frames are rendered (app/core/png_rows.py), so it
holds one row of cells, never the whole sheet; an animation holds every frame once, as the
Pillow image its writer takes (labels drawn in place), plus the writer's own copies.
"""

from __future__ import annotations

import importlib.util
import os
import struct
import xml.etree.ElementTree as ET
from collections.abc import Callable, Iterable, Iterator
from contextlib import closing
from pathlib import Path
from xml.sax.saxutils import escape

import numpy as np
from PIL import Image, ImageDraw, ImageFont, PngImagePlugin

from .core.lesson import LessonError, stat_regular_file
from .core.output import atomic_write, readable
from .core.png_rows import PngRows
from .core.scene_io import embed_scene_text, scene_to_toml
from .renderers import make_renderer
from .sweep import Sweep, label_text, sweep_to_toml

ANIMATIONS = (".gif", ".webp", ".png")
SWEEP_FORMATS = (".gif", ".webp")  # what carries the sweep but no scene
GAP = 4  # pixels between two cells of a sheet, as between a lesson's variants
XMP_NS = "https://argitasuna.eus/ns/1.0/"
SWEEP_HEADER = "# Argitasuna sweep"  # sweep_to_toml's first line
MAX_XMP_SCAN = 64  # RIFF chunks looked at for the XMP packet (ours writes a handful)


# --- rendering and writing, for the command and the viewer's dialog ---------------------------


def render_frames(sweep: Sweep, renderer: str, size, progress=None) -> Iterator[np.ndarray]:
    """Each frame's RGBA8 as it is rendered, one renderer for all of them (a kept cpu
    renderer only re-shades when the geometry stays); `progress(k, values, seconds)` after
    each frame. The renderer is closed when the frames end or the iterator is closed."""
    r = make_renderer(renderer)
    try:
        for k, (values, scene_k) in enumerate(zip(sweep.values, sweep.scenes, strict=True)):
            frame = r.render(scene_k, tuple(size))
            if progress is not None:
                progress(k, values, frame.seconds)
            yield frame.rgba8  # the frame's depth and id maps go now
    finally:  # gpu contexts and the fixed renderer's worker are let go of at once
        r.close()


def export_sweep(sweep: Sweep, out: Path, *, renderer: str = "cpu", size=(512, 512),
                 label: bool = False, lang: str = "eu", fps: float = 8.0, sheet=None,
                 about: dict | None = None, overwrite: bool = False,
                 progress: Callable | None = None) -> str:
    """Render the sweep and write it to `out` (an animation by its extension, or the
    COLSxROWS `sheet`), the scene and the sweep embedded; `argitasuna sweep` and the viewer's
    dialog both write through here. Returns a few words on what was written."""
    labels = [label_text(sweep.sets, v, lang) for v in sweep.values]
    about = {**(about or {}), "renderer": renderer, "size": list(size)}
    text = {"argitasuna-scene": scene_to_toml(sweep.scenes[0]),
            "argitasuna-renderer": renderer,
            "argitasuna-sweep": sweep_to_toml(sweep, **about)}
    with closing(render_frames(sweep, renderer, size, progress)) as frames:
        if sheet is not None:
            w, h = write_sheet(out, frames, *sheet, tuple(size),
                               captions=labels if label else None, text=text,
                               overwrite=overwrite)
            return f"a {sheet[0]}x{sheet[1]} sheet, {w}x{h}"
        mode = "RGB" if Path(out).suffix.lower() == ".gif" else "RGBA"
        images = [label_image(im, lab, mode) if label else _pil(im, mode)
                  for im, lab in zip(frames, labels, strict=True)]
    write_animation(out, images, fps, text, overwrite=overwrite)
    return f"{fps:g} frames/s"


# --- animations ---------------------------------------------------------------------------------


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
    root = ET.fromstring(xmp if isinstance(xmp, str) else xmp.decode("utf-8"))
    return {f"argitasuna-{el.tag.split('}')[1]}": el.text or ""
            for el in root.iter() if el.tag.startswith("{" + XMP_NS)}


def _pil(im, mode: str) -> Image.Image:
    """A frame as the Pillow image `mode` (RGB for GIF, which has no partial alpha: the
    frame as the screen shows it; RGBA otherwise)."""
    if isinstance(im, Image.Image):
        return im if im.mode == mode else im.convert(mode)
    a = im[..., :3] if mode == "RGB" else im
    return Image.fromarray(np.ascontiguousarray(a), mode)


def write_animation(path: str | Path, images: list, fps: float, text: dict[str, str],
                    overwrite: bool = False) -> Path:
    """The frames ((H, W, 4) uint8 arrays or Pillow images) as an animation looping
    forever, `fps` frames a second."""
    path = Path(path)
    ext = path.suffix.lower()
    if ext not in ANIMATIONS:
        raise ValueError(f"{path}: an animation is .gif, .webp or .png")
    duration = max(1, round(1000 / fps))
    sweep = readable(text.get("argitasuna-sweep", ""))  # UTF-8 whatever the file names are
    if ext == ".gif":
        frames = [_pil(im, "RGB") for im in images]
        options = {"comment": sweep}
    else:
        frames = [_pil(im, "RGBA") for im in images]
        if ext == ".webp":
            options = {"lossless": True, "quality": 100, "method": 4,
                       "xmp": xmp_packet({"argitasuna-sweep": sweep})}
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


def sweep_text(path: str | Path) -> str | None:
    """The sweep text a GIF or WebP of ours carries (its comment, its XMP packet), or None
    for any other file. Only the file's headers are read."""
    try:
        stat_regular_file(path, str(path))
        if Path(path).suffix.lower() == ".webp":
            text = read_xmp(_webp_xmp(path) or b"<x/>").get("argitasuna-sweep")
        else:
            with Image.open(path, formats=["GIF"]) as im:  # reads up to the first frame
                comment = im.info.get("comment", b"")
            text = comment.decode("utf-8", "replace") if isinstance(comment, bytes) else None
    except (LessonError, OSError, ValueError, SyntaxError, ET.ParseError, struct.error):
        return None
    return text if text and text.startswith(SWEEP_HEADER) else None


def _webp_xmp(path) -> bytes | None:
    """The XMP chunk of a WebP (RIFF) file, read chunk by chunk, without the pixels."""
    with open(path, "rb") as fh:
        head = fh.read(12)
        if len(head) < 12 or head[:4] != b"RIFF" or head[8:] != b"WEBP":
            return None
        for _ in range(MAX_XMP_SCAN):
            h = fh.read(8)
            if len(h) < 8:
                return None
            kind, n = h[:4], struct.unpack("<I", h[4:])[0]
            if kind == b"XMP ":
                return fh.read(min(n, 1 << 24))
            fh.seek(n + (n & 1), os.SEEK_CUR)
    return None


# --- pictures ---------------------------------------------------------------------------------


def _font_files() -> list[Path]:
    """TrueType fonts with Greek (the labels' λ): the viewer's Roboto (imgui_bundle ships it),
    then DejaVu Sans where the system has it."""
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
    def ink(ch: str) -> bytes:
        im = Image.new("L", (2 * font.size, 2 * font.size))
        ImageDraw.Draw(im).text((0, 0), ch, font=font, fill=255)
        return im.tobytes()

    missing = ink("\U0010fffd")
    return all(ch.isascii() or ink(ch) != missing for ch in set(text) if not ch.isspace())


def _font(px: int, text: str = ""):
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


def label_image(rgba: np.ndarray, text: str, mode: str = "RGBA") -> Image.Image:
    """The frame as a Pillow image `mode` with `text` at its top left, white on a dark box
    (readable on any lesson's background)."""
    im = Image.fromarray(np.ascontiguousarray(rgba), "RGBA")
    px = font_size(im.height)
    font = _font(px, text)
    pad = max(2, px // 3)
    overlay = Image.new("RGBA", im.size, (0, 0, 0, 0))
    draw = ImageDraw.Draw(overlay)
    box = draw.multiline_textbbox((pad, pad), text, font=font)
    draw.rectangle((box[0] - pad, box[1] - pad, box[2] + pad, box[3] + pad), fill=(0, 0, 0, 160))
    draw.multiline_text((pad, pad), text, font=font, fill=(255, 255, 255, 255))
    out = Image.alpha_composite(im, overlay)
    return out if mode == "RGBA" else out.convert(mode)


def draw_label(rgba: np.ndarray, text: str) -> np.ndarray:
    """A copy of the frame with `text` at its top left (`label_image`)."""
    return np.asarray(label_image(rgba, text))


def sheet_layout(size, cols: int, rows: int, captions: list[str] | None):
    """(sheet width, sheet height, caption height, font size) of a cols x rows sheet of
    `size` frames: GAP pixels around every cell, each caption's lines under its frame."""
    w, h = size
    px = font_size(h)
    lines = max((c.count("\n") + 1 for c in captions), default=0) if captions else 0
    cap_h = (lines * round(px * 1.25) + px // 2) if lines else 0
    return cols * w + (cols + 1) * GAP, rows * (h + cap_h) + (rows + 1) * GAP, cap_h, px


def write_sheet(path: str | Path, frames: Iterable[np.ndarray], cols: int, rows: int,
                size, captions: list[str] | None = None, text: dict[str, str] | None = None,
                overwrite: bool = False) -> tuple[int, int]:
    """The frames left to right, top to bottom, in a grid of cols x rows cells on white,
    GAP pixels apart; under each, its caption (black on white) when given. Opaque RGB: a
    sheet is for print, where the framebuffer's alpha would only wash the colours out.
    Each row of cells is written as soon as its frames are in (`frames` may be the
    renderer's iterator), so memory holds one row of cells. Returns the sheet's size."""
    w, h = size
    sheet_w, sheet_h, cap_h, px = sheet_layout(size, cols, rows, captions)
    font = _font(px, "".join(captions or ()))
    chunks = embed_scene_text(text or {}, path)
    white_gap = np.full((GAP, sheet_w, 3), 255, np.uint8)

    def write(fh) -> None:
        it = iter(frames)
        with PngRows(fh, sheet_w, sheet_h, 3, chunks) as png:
            png.write(white_gap)
            k = 0
            band = np.empty((h + cap_h, sheet_w, 3), np.uint8)  # one row of cells, reused
            for _ in range(rows):
                band.fill(255)
                strip = Image.new("RGB", (sheet_w, cap_h), (255, 255, 255)) if cap_h else None
                for c in range(cols):
                    im = next(it, None)
                    if im is None:
                        break
                    x = GAP + c * (w + GAP)
                    if im.shape[:2] != (h, w):
                        raise ValueError(f"frame {k}: {im.shape[1]}x{im.shape[0]}, not {w}x{h}")
                    band[:h, x:x + w] = im[..., :3]
                    if strip is not None and captions:
                        ImageDraw.Draw(strip).multiline_text(
                            (x + w // 2, px // 4), captions[k], font=font, fill=(0, 0, 0),
                            anchor="ma", align="center")
                    k += 1
                if strip is not None:
                    band[h:] = np.asarray(strip)
                png.write(band)
                png.write(white_gap)
            if next(it, None) is not None:
                raise ValueError(f"more than {cols * rows} frames for a {cols}x{rows} sheet")

    atomic_write(path, write, overwrite=overwrite)
    return sheet_w, sheet_h


__all__ = [
    "ANIMATIONS",
    "GAP",
    "SWEEP_FORMATS",
    "draw_label",
    "export_sweep",
    "label_image",
    "read_xmp",
    "render_frames",
    "sheet_layout",
    "sweep_text",
    "write_animation",
    "write_sheet",
    "xmp_packet",
]
