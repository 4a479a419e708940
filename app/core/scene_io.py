"""A Scene as plain data and as TOML text, in the lesson file's scene schema.

    text = scene_to_toml(scene)          # what a PNG screenshot embeds
    scene_from_toml(text) == scene       # exact: floats are written with repr
    dumps_toml(data)                     # a lesson to read: each float the shortest decimal
                                         # of its float32 (50.9); exact=True: repr

`scene_to_dict` writes every value explicitly (GL defaults included), so the text says
what was drawn without knowing the defaults. A light is written with the keys its type
uses (direction for a directional light, position for point and spot lights, spot_* for
spots, attenuation for point and spot lights), because the lesson schema rejects the
others; fields a light's type ignores therefore come back as GL's defaults, which is what
`canonical_scene` gives. For every scene read from a lesson or a dict,
`scene_from_dict(scene_to_dict(s)) == s`.

Optional parts follow the lesson file: no [fog] table means no fog, no `blend` no
blending, no `back_material` the front one, no `color_material` none.

`scene_from_dict` / `scene_from_toml` go through the lesson loader's validation: bad data is
a `LessonError` naming `source`, the key path and the reason.

Screenshots carry their scene: `write_scene_png` and `read_scene_png` are the one writer
and reader of PNG files with an embedded scene (the CLI's render and the viewer's
screenshots both use them).

    write_scene_png("shot.png", rgba8, scene, {"argitasuna-view": "gpu"})
    scene, text = read_scene_png("shot.png")

The scene is the iTXt chunk SCENE_KEY. OBJ mesh paths in it are relative to the PNG's
folder where they can be (a folder of screenshots and meshes moves as a whole), and
MESHES_KEY keeps each one's absolute path, the fallback when the PNG moves alone. The
reader reads the text chunks only, never the pixels: a screenshot cut short after its
scene still opens, and a header claiming 60000x60000 pixels costs nothing. Anything
wrong with the file is a LessonError naming it.
"""

from __future__ import annotations

import math
import os
import struct
import zlib
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from .frame import write_png_atomic
from .lesson import (
    MISSING,
    LessonError,
    parse_scene,
    parse_toml_text,
    stat_regular_file,
    toml_key,
    toml_value,
)
from .model import Light, Material, Object, Scene
from .output import readable

_LIGHT_DEFAULTS = Light()


def _vec(v) -> list[float]:
    return [float(x) for x in v]


def _material(m: Material) -> dict[str, Any]:
    return {
        "name": m.name,
        "ambient": _vec(m.ambient),
        "diffuse": _vec(m.diffuse),
        "specular": _vec(m.specular),
        "emission": _vec(m.emission),
        "shininess": float(m.shininess),
    }


def _light(light: Light) -> dict[str, Any]:
    d: dict[str, Any] = {"type": light.type}
    if light.type == "directional":
        d["direction"] = _vec(light.direction)
    else:
        d["position"] = _vec(light.position)
    d["ambient"] = _vec(light.ambient)
    d["diffuse"] = _vec(light.diffuse)
    d["specular"] = _vec(light.specular)
    if light.type == "spot":
        d["spot_direction"] = _vec(light.spot_direction)
        d["spot_exponent"] = float(light.spot_exponent)
        d["spot_cutoff"] = float(light.spot_cutoff)
    if light.is_positional:
        d["constant_attenuation"] = float(light.constant_attenuation)
        d["linear_attenuation"] = float(light.linear_attenuation)
        d["quadratic_attenuation"] = float(light.quadratic_attenuation)
    d["enabled"] = bool(light.enabled)
    return d


def _object(o: Object) -> dict[str, Any]:
    d: dict[str, Any] = {
        "name": o.name,
        "mesh": o.mesh,
        "mesh_params": {k: v for k, v in sorted(o.mesh_params)},
        "translate": _vec(o.translate),
        "rotate": _vec(o.rotate),
        "scale": _vec(o.scale),
        "material": _material(o.material),
    }
    if o.back_material is not None:
        d["back_material"] = _material(o.back_material)
    d["color"] = _vec(o.color)
    if o.color_material is not None:
        d["color_material"] = {"face": o.color_material.face, "mode": o.color_material.mode}
    if o.blend is not None:
        d["blend"] = {"src": o.blend.src, "dst": o.blend.dst}
    d["depth_mask"] = bool(o.depth_mask)
    d["depth_test"] = bool(o.depth_test)
    return d


def scene_to_dict(scene: Scene) -> dict[str, Any]:
    """Plain TOML-compatible data (dicts, lists, str, float, bool), every value explicit."""
    c, s, lm = scene.camera, scene.shading, scene.light_model
    d: dict[str, Any] = {
        "background": _vec(scene.background),
        "lighting": bool(scene.lighting),
        "lecture_form": sorted(scene.lecture_form),
        "camera": {
            "eye": _vec(c.eye),
            "target": _vec(c.target),
            "up": _vec(c.up),
            "fov_y": float(c.fov_y),
            "near": float(c.near),
            "far": float(c.far),
        },
        "shading": {"model": s.model, "specular": s.specular, "interpolation": s.interpolation},
        "light_model": {
            "ambient": _vec(lm.ambient),
            "local_viewer": bool(lm.local_viewer),
            "two_side": bool(lm.two_side),
            "separate_specular": bool(lm.separate_specular),
        },
        "lights": [_light(light) for light in scene.lights],
        "objects": [_object(o) for o in scene.objects],
    }
    if scene.fog is not None:
        f = scene.fog
        d["fog"] = {
            "mode": f.mode,
            "color": _vec(f.color),
            "density": float(f.density),
            "start": float(f.start),
            "end": float(f.end),
            "distance": f.distance,
        }
    return d


def scene_from_dict(
    d: Any, source: str = "<embedded>", base_dir: str | Path | None = None
) -> Scene:
    """The Scene `d` describes, validated like a lesson file (LessonError otherwise)."""
    return parse_scene(d, source, base_dir)


def canonical_scene(scene: Scene) -> Scene:
    """The scene as it comes back from scene_to_dict: light fields the light's type does
    not use reset to GL's defaults, mesh parameters sorted."""
    d = _LIGHT_DEFAULTS
    lights = []
    for light in scene.lights:
        changes: dict[str, Any] = {}
        if light.type == "directional":
            changes["position"] = d.position
        else:
            changes["direction"] = d.direction
        if light.type != "spot":
            changes.update(
                spot_direction=d.spot_direction,
                spot_exponent=d.spot_exponent,
                spot_cutoff=d.spot_cutoff,
            )
        if not light.is_positional:
            changes.update(
                constant_attenuation=d.constant_attenuation,
                linear_attenuation=d.linear_attenuation,
                quadratic_attenuation=d.quadratic_attenuation,
            )
        lights.append(replace(light, **changes))
    objects = tuple(replace(o, mesh_params=tuple(sorted(o.mesh_params))) for o in scene.objects)
    return replace(scene, lights=tuple(lights), objects=objects)


# --- a small TOML writer: enough for this schema, read back by tomllib ---------------------


def _is_array_of_tables(v: Any) -> bool:
    return isinstance(v, list | tuple) and len(v) > 0 and all(isinstance(x, dict) for x in v)


def float32_text(x: float) -> float:
    """The float whose repr is the shortest decimal that reads back to the same float32 as
    `x` (50.900001525878906, a slider's float32 50.9, gives 50.9): what GL is given, written
    as a person would write it."""
    if not math.isfinite(x):
        return x
    with np.errstate(over="ignore"):
        short = np.float32(x)
    return float(str(short)) if math.isfinite(short) else x  # beyond float32: as it is


def _shortened(v: Any) -> Any:
    if isinstance(v, float):
        return float32_text(v)
    if isinstance(v, dict):
        return {k: _shortened(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_shortened(x) for x in v]
    return v


def dumps_toml(data: dict[str, Any], exact: bool = False) -> str:
    """TOML text for `data`: plain values first, then a [table] per top-level dict and
    [[array]] entries per top-level list of dicts; anything deeper is written inline.

    Floats are written as the shortest decimal that reads back to the same float32 (a saved
    lesson says `spot_cutoff = 50.9`, not 50.900001525878906); exact=True writes repr, which
    reads back to the same float64 (what a PNG embeds, so its scene is the one drawn)."""
    if not exact:
        data = _shortened(data)
    head: list[str] = []
    body: list[str] = []
    for key, value in data.items():
        k = toml_key(str(key))
        if isinstance(value, dict):
            body += ["", f"[{k}]"]
            body += [f"{toml_key(str(k2))} = {toml_value(v2)}" for k2, v2 in value.items()]
        elif _is_array_of_tables(value):
            for item in value:
                body += ["", f"[[{k}]]"]
                body += [f"{toml_key(str(k2))} = {toml_value(v2)}" for k2, v2 in item.items()]
        else:
            head.append(f"{k} = {toml_value(value)}")
    lines = head + body
    while lines and lines[0] == "":
        lines.pop(0)
    return "\n".join(lines) + "\n"


def scene_to_toml(scene: Scene) -> str:
    """The scene as TOML, exactly (scene_from_toml gives it back equal)."""
    return "# Argitasuna scene\n" + dumps_toml(scene_to_dict(scene), exact=True)


def scene_from_toml(
    text: str, source: str = "<embedded>", base_dir: str | Path | None = None
) -> Scene:
    """The Scene in TOML `text` (a syntax error is a LessonError with line and column)."""
    return scene_from_dict(parse_toml_text(text, source), source, base_dir)


# --- PNG files that carry their scene ------------------------------------------------------

SCENE_KEY = "argitasuna-scene"
MESHES_KEY = "argitasuna-meshes"  # TOML: paths = [absolute path of each object's OBJ, or ""]
# and, where a path is not UTF-8, mesh_bytes / path_bytes = [its bytes in hex, or ""]
MAX_TEXT_BYTES = 4 << 20  # one text chunk, inflated; a scene's TOML is a few KB
MAX_TEXT_TOTAL = 16 << 20  # all text chunks of one file together
MAX_CHUNKS = 1_000_000  # an 8192x8192 screenshot has a few thousand (64 KB pixel chunks)
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
_TEXT_CHUNKS = (b"tEXt", b"zTXt", b"iTXt")


def _is_obj(mesh: Any) -> bool:
    return isinstance(mesh, str) and mesh.lower().endswith(".obj")


def _utf8(path: str) -> bool:
    """Whether `path` can go into a text chunk as it is (a Latin-1 byte in a file name is
    kept by Python as a lone surrogate, which UTF-8 cannot write)."""
    return readable(path) == path


def embed_scene_text(text: dict[str, str], png_path: str | Path) -> dict[str, str]:
    """`text` as written into the PNG at `png_path`: the scene's OBJ paths relative to the
    PNG's folder, and MESHES_KEY with their absolute paths (the fallback). A path that is
    not UTF-8 is written readable (U+FFFD) and, in MESHES_KEY, as its bytes in hex
    (`mesh_bytes` relative, `path_bytes` absolute), which the reader tries; every other
    text is made readable, so the file can always be written."""
    if SCENE_KEY not in text:
        return {k: readable(v) for k, v in text.items()}
    data = parse_toml_text(text[SCENE_KEY], f"<{SCENE_KEY}>")
    folder = os.path.abspath(Path(png_path).parent)
    absolute, mesh_bytes, path_bytes = [], [], []
    for o in data.get("objects", []):
        mesh = o.get("mesh") if isinstance(o, dict) else None
        absolute.append(mesh if _is_obj(mesh) and os.path.isabs(mesh) else "")
        if absolute[-1]:
            try:
                o["mesh"] = Path(os.path.relpath(mesh, folder)).as_posix()
            except ValueError:  # another drive (Windows): only the absolute path works
                pass
        rel = o.get("mesh") if isinstance(o, dict) and _is_obj(o.get("mesh")) else ""
        mesh_bytes.append("" if _utf8(rel) else os.fsencode(rel).hex())
        path_bytes.append("" if _utf8(absolute[-1]) else os.fsencode(absolute[-1]).hex())
        if rel:
            o["mesh"] = readable(rel)
    if not any(absolute) and not any(mesh_bytes):
        return {k: readable(v) for k, v in text.items()}
    meshes: dict[str, Any] = {"paths": [readable(a) for a in absolute]}
    if any(mesh_bytes) or any(path_bytes):
        meshes.update(mesh_bytes=mesh_bytes, path_bytes=path_bytes)
    return {**{k: readable(v) for k, v in text.items()},
            SCENE_KEY: "# Argitasuna scene\n" + dumps_toml(data, exact=True),
            MESHES_KEY: dumps_toml(meshes)}


def write_scene_png(path: str | Path, rgba8, scene: Scene | None = None,
                    text: dict[str, str] | None = None, overwrite: bool = True) -> Path:
    """Write `rgba8` with `scene` (or the SCENE_KEY already in `text`) embedded, atomically
    (`write_png_atomic`; overwrite=False: an existing file is a FileExistsError)."""
    chunks = dict(text or {})
    if scene is not None:
        chunks[SCENE_KEY] = scene_to_toml(scene)
    return write_png_atomic(path, rgba8, embed_scene_text(chunks, path), overwrite=overwrite)


def png_text(path: str | Path) -> tuple[dict[str, str], bool]:
    """The text chunks of the PNG at `path` and whether the file ends early (no IEND),
    read chunk by chunk without decoding pixels. A LessonError names the file when it is no
    PNG, not a regular file, or a text chunk is damaged or larger than MAX_TEXT_BYTES."""
    source = str(path)

    def fail(reason: str) -> LessonError:
        return LessonError(source, "", MISSING, reason)

    stat_regular_file(path, source, "PNG file")
    try:
        fh = open(path, "rb")  # noqa: SIM115  (closed below)
    except OSError as e:
        raise fail(f"cannot read the PNG file: {e.strerror or e}") from None
    text: dict[str, str] = {}
    total = 0
    with fh:
        if fh.read(8) != PNG_SIGNATURE:
            raise fail("not a PNG file (it does not start with the PNG signature)")
        for _ in range(MAX_CHUNKS):
            head = fh.read(8)
            if len(head) < 8:
                return text, True
            length, kind = struct.unpack(">I4s", head)
            if kind == b"IEND":
                return text, False
            if kind not in _TEXT_CHUNKS:
                fh.seek(length + 4, os.SEEK_CUR)  # the pixels are not read
                continue
            name = kind.decode("ascii")
            if length > MAX_TEXT_BYTES or total + length > MAX_TEXT_TOTAL:
                raise fail(f"a text chunk ({name}) of {length} bytes: text chunks may have at most "
                           f"{MAX_TEXT_BYTES} bytes each, {MAX_TEXT_TOTAL} in all")
            data, crc = fh.read(length), fh.read(4)
            if len(crc) < 4:
                return text, True  # cut inside this chunk: the chunks before it stand
            if zlib.crc32(kind + data) != struct.unpack(">I", crc)[0]:
                raise fail(f"a text chunk ({name}) is damaged (its CRC does not match)")
            key, value = _text_chunk(kind, data, fail)
            total += len(value)
            if total > MAX_TEXT_TOTAL:
                raise fail(f"the text chunks inflate to more than {MAX_TEXT_TOTAL} bytes")
            text.setdefault(key, value)
    raise fail(f"more than {MAX_CHUNKS} chunks: not a PNG this program wrote")


def _text_chunk(kind: bytes, data: bytes, fail) -> tuple[str, str]:
    """(keyword, text) of a tEXt, zTXt or iTXt chunk; compressed text inflated to at most
    MAX_TEXT_BYTES (a small chunk can inflate to gigabytes)."""
    key, sep, rest = data.partition(b"\0")
    name = kind.decode("ascii")
    if not sep or not 1 <= len(key) <= 79:
        raise fail(f"a text chunk ({name}) has no valid keyword")
    keyword = key.decode("latin-1")
    compressed, encoding = False, "latin-1"
    if kind == b"zTXt":
        compressed, rest = True, rest[1:]
    elif kind == b"iTXt":
        if len(rest) < 2:
            raise fail(f"the {name} chunk {keyword!r} is cut short")
        compressed, encoding = rest[0] == 1, "utf-8"
        parts = rest[2:].split(b"\0", 2)  # language tag, translated keyword, text
        if len(parts) < 3:
            raise fail(f"the {name} chunk {keyword!r} is cut short")
        rest = parts[2]
    if compressed:
        inflater = zlib.decompressobj()
        try:
            rest = inflater.decompress(rest, MAX_TEXT_BYTES + 1)
        except zlib.error:
            raise fail(f"the {name} chunk {keyword!r} does not inflate (damaged)") from None
        if len(rest) > MAX_TEXT_BYTES or inflater.unconsumed_tail:
            raise fail(f"the {name} chunk {keyword!r} inflates to more than "
                       f"{MAX_TEXT_BYTES} bytes")
    try:
        return keyword, rest.decode(encoding)
    except UnicodeDecodeError:
        raise fail(f"the {name} chunk {keyword!r} is not {encoding.upper()} text") from None


def read_scene_png(path: str | Path) -> tuple[Scene, dict[str, str]]:
    """The scene embedded in the PNG at `path`, and all its text chunks. OBJ paths resolve
    against the PNG's folder, then fall back to the absolute path in MESHES_KEY; every
    problem is a LessonError naming the file."""
    text, truncated = png_text(path)
    source = str(path)
    if SCENE_KEY not in text:
        why = ("it ends before any 'argitasuna-scene' text chunk (truncated)" if truncated
               else f"this PNG holds no Argitasuna scene (no '{SCENE_KEY}' text chunk); only "
               "screenshots exported by Argitasuna do")
        raise LessonError(source, "", MISSING, why)
    scene_source = f"{source} [{SCENE_KEY}]"
    data = parse_toml_text(text[SCENE_KEY], scene_source)
    folder = Path(os.path.abspath(Path(path).parent))
    meshes = {}
    if MESHES_KEY in text:
        meshes = parse_toml_text(text[MESHES_KEY], f"{source} [{MESHES_KEY}]")
    objects = data.get("objects") if isinstance(data, dict) else None
    for i, o in enumerate(objects if isinstance(objects, list) else []):
        mesh = o.get("mesh") if isinstance(o, dict) else None
        if not _is_obj(mesh):
            continue
        relative = [mesh, _from_hex(meshes, "mesh_bytes", i)]
        absolute = [_entry(meshes, "paths", i), _from_hex(meshes, "path_bytes", i)]
        found = next((p for p in relative if p and (folder / p).is_file()), None) or next(
            (p for p in absolute if p and os.path.isabs(p) and Path(p).is_file()), None)
        if found is not None:
            o["mesh"] = found
            continue
        tried = os.path.normpath(folder / mesh)
        if absolute[0]:
            tried += (f" (from the PNG's folder) nor {absolute[0]} (where it was when the PNG "
                      "was written)")
        raise LessonError(scene_source, f"objects[{i}].mesh", mesh, f"no such OBJ file: {tried}")
    return scene_from_dict(data, scene_source, folder), text


def _entry(table: Any, key: str, i: int) -> str:
    """Entry i of the list `key` in MESHES_KEY's table, or "" (missing or not a string)."""
    items = table.get(key) if isinstance(table, dict) else None
    v = items[i] if isinstance(items, list) and i < len(items) else ""
    return v if isinstance(v, str) else ""


def _from_hex(table: Any, key: str, i: int) -> str:
    """A path kept as its bytes in hex (not UTF-8), as the OS names it; "" if none."""
    try:
        return os.fsdecode(bytes.fromhex(_entry(table, key, i)))
    except ValueError:
        return ""


__all__ = [
    "MESHES_KEY",
    "SCENE_KEY",
    "LessonError",
    "read_scene_png",
    "write_scene_png",
    "canonical_scene",
    "dumps_toml",
    "scene_from_dict",
    "scene_from_toml",
    "scene_to_dict",
    "scene_to_toml",
]
