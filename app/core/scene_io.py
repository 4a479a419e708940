"""A Scene as plain data and as TOML text, in the lesson file's scene schema.

    text = scene_to_toml(scene)          # what a PNG screenshot embeds
    scene_from_toml(text) == scene       # exact: floats are written with repr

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
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path
from typing import Any

from .lesson import LessonError, parse_scene, parse_toml_text, toml_key, toml_value
from .model import Light, Material, Object, Scene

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


def dumps_toml(data: dict[str, Any]) -> str:
    """TOML text for `data`: plain values first, then a [table] per top-level dict and
    [[array]] entries per top-level list of dicts; anything deeper is written inline."""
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
    return "# Argitasuna scene\n" + dumps_toml(scene_to_dict(scene))


def scene_from_toml(
    text: str, source: str = "<embedded>", base_dir: str | Path | None = None
) -> Scene:
    """The Scene in TOML `text` (a syntax error is a LessonError with line and column)."""
    return scene_from_dict(parse_toml_text(text, source), source, base_dir)


__all__ = [
    "LessonError",
    "canonical_scene",
    "dumps_toml",
    "scene_from_dict",
    "scene_from_toml",
    "scene_to_dict",
    "scene_to_toml",
]
