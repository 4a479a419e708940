"""The classic OpenGL material table (assets/materials.toml): the Red Book's 24 teapots.

    classic_materials()["gold"]   -> Material(ambient=(0.24725, ...), shininess=51.2, name="gold")
    material_names_eu()["gold"]   -> "urrea"

The file is read and checked once; a malformed entry is an error naming the file, the key
and the reason, so a lesson never draws with half a table.
"""

from __future__ import annotations

import functools
import math
import tomllib
from pathlib import Path

from ..resources import materials_path
from .model import GL_PARAMETERS, Material

MATERIALS_PATH = materials_path()  # assets/materials.toml, in a checkout or a wheel

_COLOR_KEYS = ("ambient", "diffuse", "specular")
_KEYS = frozenset({"name_eu", "name_en", *_COLOR_KEYS, "shininess"})
SHININESS = GL_PARAMETERS["shininess"]  # outside its range GL_INVALID_VALUE


class MaterialTableError(ValueError):
    """assets/materials.toml is missing, unreadable or has a malformed entry."""


def _color(path: Path, key: str, channel: str, value: object) -> tuple[float, ...]:
    where = f"{path}: [{key}].{channel}"
    if not isinstance(value, list) or len(value) != 4:
        raise MaterialTableError(f"{where}: expected an RGBA list of 4 numbers, got {value!r}")
    rgba = []
    for c in value:
        if isinstance(c, bool) or not isinstance(c, int | float):
            raise MaterialTableError(f"{where}: {c!r} is not a number")
        if not (math.isfinite(c) and 0.0 <= c <= 1.0):
            raise MaterialTableError(f"{where}: {c!r} is outside [0, 1]")
        rgba.append(float(c))
    return tuple(rgba)


def _entry(path: Path, key: str, entry: object) -> tuple[Material, str, str]:
    if not isinstance(entry, dict):
        raise MaterialTableError(f"{path}: [{key}] is not a table")
    missing = _KEYS - entry.keys()
    unknown = entry.keys() - _KEYS
    if missing:
        raise MaterialTableError(f"{path}: [{key}] lacks {', '.join(sorted(missing))}")
    if unknown:
        raise MaterialTableError(f"{path}: [{key}] has unknown keys {', '.join(sorted(unknown))}")
    for name_key in ("name_eu", "name_en"):
        if not isinstance(entry[name_key], str) or not entry[name_key]:
            raise MaterialTableError(f"{path}: [{key}].{name_key} must be a non-empty string")
    m = entry["shininess"]
    if isinstance(m, bool) or not isinstance(m, int | float) or not SHININESS.accepts(m):
        raise MaterialTableError(f"{path}: [{key}].shininess {m!r} is not a number "
                                 f"{SHININESS.range_text}")
    material = Material(
        ambient=_color(path, key, "ambient", entry["ambient"]),
        diffuse=_color(path, key, "diffuse", entry["diffuse"]),
        specular=_color(path, key, "specular", entry["specular"]),
        shininess=float(m),
        name=key,
    )
    return material, entry["name_eu"], entry["name_en"]


def load_material_table(path: Path) -> dict[str, tuple[Material, str, str]]:
    """key -> (Material, Basque name, English name), in the file's order."""
    try:
        with path.open("rb") as f:
            data = tomllib.load(f)
    except OSError as e:
        raise MaterialTableError(f"{path}: cannot read the material table: {e}") from e
    except tomllib.TOMLDecodeError as e:
        raise MaterialTableError(f"{path}: {e}") from e
    if not data:
        raise MaterialTableError(f"{path}: no materials")
    return {key: _entry(path, key, entry) for key, entry in data.items()}


@functools.cache
def _table() -> dict[str, tuple[Material, str, str]]:
    return load_material_table(MATERIALS_PATH)


def classic_materials() -> dict[str, Material]:
    """The 24 classic materials by key (`gold`, `black_plastic`, ...); Material.name is the
    key. Read once; each call returns a new dict of the same frozen Materials."""
    return {key: m for key, (m, _, _) in _table().items()}


def material_names_eu() -> dict[str, str]:
    """key -> Basque display name (`gold` -> `urrea`)."""
    return {key: eu for key, (_, eu, _) in _table().items()}


def material_names_en() -> dict[str, str]:
    """key -> English display name (`black_plastic` -> `black plastic`)."""
    return {key: en for key, (_, _, en) in _table().items()}
