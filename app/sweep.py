"""A sweep: one or more lesson values moving together over N frames.

    s = parse_set("objects[0].material.shininess=1:128:log")
    sweep = make_sweep(scene, [s], frames=8, source="lessons/07-....toml")
    sweep.values[k]        # the swept values of frame k, one per set (ints stay ints)
    sweep.scenes[k]        # the scene of frame k, validated by the lesson loader
    sweep_to_toml(sweep)   # what an exported sweep embeds; sweep_from_toml reads it back

A key path is written as in the lesson TOML and in the loader's errors: names joined by
dots, an index in brackets (`lights[0].spot_exponent`, `fog.density`, `camera.eye[2]`,
`objects[0].mesh_params.segments`). A frame's scene is the start scene written out as
plain data (scene_io.scene_to_dict, every value explicit), the value put at the key path,
and the data read back by the lesson loader: a shininess of 200 is refused with the
loader's own one line (`... shininess = 200: must be in [0, 128] (GL_SHININESS)`), an
unknown key with its "did you mean".

Spacing over frames k = 0 .. N-1, with t_k = k / (N - 1):

    lin:  v_k = a + t_k (b - a)
    log:  v_k = a (b / a)^t_k         (a, b > 0: equal ratios between frames)

A key that holds an integer (mesh_params.segments, rings, divisions) gets round(v_k).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

from .core.lesson import MISSING, LessonError, parse_toml_text, short_value
from .core.mesh import MESHES
from .core.model import GL_PARAMETERS, Scene
from .core.scene_io import (
    dumps_toml,
    scene_from_dict,
    scene_from_toml,
    scene_to_dict,
    scene_to_toml,
)

SPACINGS = ("lin", "log")
MAX_FRAMES = 1000

Step = str | int  # a key path step: a table key or an array index
_STEP = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)((?:\[\d+\])*)")
_INDEX = re.compile(r"\[(\d+)\]")
_INT_TEXT = re.compile(r"[+-]?\d+")


class SweepError(ValueError):
    """A bad --set or sweep: one line, naming the key path or text and what is allowed."""


@dataclass(frozen=True)
class SweepSet:
    """One moving value: `key` (as written), its steps, from `start` to `end`."""

    key: str
    steps: tuple[Step, ...]
    start: float | int
    end: float | int
    spacing: str = "lin"


@dataclass(frozen=True)
class Sweep:
    """The frames of a sweep: the scene it starts from, the sets, each frame's values
    (one per set) and scene."""

    base: Scene
    sets: tuple[SweepSet, ...]
    values: tuple[tuple[float | int, ...], ...]
    scenes: tuple[Scene, ...]

    @property
    def frames(self) -> int:
        return len(self.scenes)


# --- parsing ---------------------------------------------------------------------------------


def parse_key_path(text: str) -> tuple[Step, ...]:
    """'objects[1].material.shininess' -> ('objects', 1, 'material', 'shininess')."""
    steps: list[Step] = []
    for part in text.split("."):
        m = _STEP.fullmatch(part)
        if not m:
            raise SweepError(f"{text!r}: not a key path; write it as in the lesson file, "
                             "e.g. objects[0].material.shininess or lights[0].spot_exponent")
        steps.append(m.group(1))
        steps.extend(int(i) for i in _INDEX.findall(m.group(2)))
    return tuple(steps)


def key_path_text(steps) -> str:
    out = ""
    for s in steps:
        out += f"[{s}]" if isinstance(s, int) else (f".{s}" if out else s)
    return out


def _number(text: str, what: str, whole: str) -> float | int:
    """A TOML-like number: an integer stays an int (so the loader can tell 8 from 8.5)."""
    t = text.strip()
    if _INT_TEXT.fullmatch(t):
        return int(t)
    try:
        x = float(t)
    except ValueError:
        raise SweepError(f"--set {whole}: {what} {t!r} is not a number") from None
    if not math.isfinite(x):
        raise SweepError(f"--set {whole}: {what} {t!r} must be finite")
    return x


def parse_set(text: str) -> SweepSet:
    """'KEY=FROM:TO[:lin|log]' -> SweepSet (SweepError naming the text otherwise)."""
    key, eq, rng = text.partition("=")
    if not eq or not key.strip():
        raise SweepError(f"--set {text}: expected KEY=FROM:TO[:lin|log], "
                         "e.g. objects[0].material.shininess=1:128:log")
    parts = rng.split(":")
    if len(parts) not in (2, 3):
        raise SweepError(f"--set {text}: the range must be FROM:TO or FROM:TO:lin|log")
    spacing = parts[2].strip().lower() if len(parts) == 3 else "lin"
    start = _number(parts[0], "FROM", text)
    end = _number(parts[1], "TO", text)
    check_spacing(f"--set {text}", spacing, start, end)
    key = key.strip()
    return SweepSet(key, parse_key_path(key), start, end, spacing)


# --- the maths of the spacing ------------------------------------------------------------------


def check_spacing(where: str, spacing: str, start: float, end: float) -> None:
    """SweepError unless `spacing` is lin or log and, for log, FROM and TO are > 0; `where`
    opens the message (the --set text, or the key of a SweepSet the viewer built)."""
    if spacing not in SPACINGS:
        raise SweepError(f"{where}: spacing {spacing!r} must be lin or log")
    if spacing == "log" and not (start > 0 and end > 0):
        raise SweepError(f"{where}: log spacing needs FROM and TO > 0 (v = a (b/a)^t), not "
                         f"{format_value(start)} and {format_value(end)}; use lin, or start "
                         "from a small positive value")


def spaced(start: float, end: float, frames: int, spacing: str = "lin") -> list[float]:
    """The N values from start to end, both included: lin (equal steps) or log (equal
    ratios). The end points are exact."""
    if frames == 1:
        return [float(start)]
    a, b = float(start), float(end)
    out = []
    for k in range(frames):
        t = k / (frames - 1)
        if spacing == "log":
            v = a * (b / a) ** t  # v_k = a (b/a)^t_k
        else:
            v = a + t * (b - a)  # v_k = a + t_k (b - a)
        out.append(v)
    out[0], out[-1] = a, b
    return out


# --- key paths in the scene's data -----------------------------------------------------------


def walk_key(data: Any, steps: tuple[Step, ...], source: str) -> tuple[Any, Step]:
    """The container in the scene's data (scene_to_dict) holding a key path's last step, and
    that step (SweepError if the path leads nowhere in this scene): how a sweep, and an
    exercise's --set (app/analysis/exercises.py), find the value they change."""
    node = data
    for i, step in enumerate(steps[:-1]):
        node = _child(node, step, steps[:i], source)
    return node, steps[-1]


def check_index(container: Any, step: Step, where: str) -> None:
    """SweepError unless the last step of a key path names an entry of its array (`where`
    opens the message: the source and the key)."""
    if isinstance(container, list) and (not isinstance(step, int) or step >= len(container)):
        raise SweepError(f"{where}: out of range; the array has {_entries(container)}")


def _child(node: Any, step: Step, parent: tuple, source: str) -> Any:
    here, up = key_path_text((*parent, step)), key_path_text(parent) or "the scene"
    if isinstance(step, int):
        if not isinstance(node, list):
            raise SweepError(f"{source}: {here}: {up} is not an array, so it has no index")
        if step >= len(node):
            raise SweepError(f"{source}: {here}: out of range; {up} has {_entries(node)}")
        return node[step]
    if not isinstance(node, dict):
        raise SweepError(f"{source}: {here}: {up} is not a table")
    if step not in node:
        if step in ("fog", "blend", "back_material", "color_material"):
            raise SweepError(f"{source}: {here}: the scene has no {step}; sweep a lesson "
                             f"(or a --variant) that has one")
        # let the loader name the unknown key, with its "did you mean"
        node[step] = {}
    return node[step]


def _entries(items) -> str:
    n = len(items)
    return f"{n} {'entry' if n == 1 else 'entries'} (indices 0..{n - 1})" if n else "no entries"


def _is_int_key(s: SweepSet, container: Any, step: Step, data: dict) -> bool:
    """Whether the swept key holds an integer: as it does in the scene, or as its mesh
    declares (a mesh parameter the lesson left at its default)."""
    current = container.get(step, MISSING) if isinstance(container, dict) else (
        container[step] if isinstance(step, int) and step < len(container) else MISSING)
    if current is not MISSING:
        return isinstance(current, int) and not isinstance(current, bool)
    if len(s.steps) >= 4 and s.steps[0] == "objects" and s.steps[2] == "mesh_params":
        mesh = data["objects"][s.steps[1]].get("mesh")
        kinds = MESHES.get(mesh, (None, {}))[1]
        return kinds.get(step) is int
    return False


def _check_sweepable(s: SweepSet, container: Any, step: Step, source: str) -> None:
    check_index(container, step, f"{source}: {s.key}")
    if isinstance(container, dict) and step in container:
        v = container[step]
        if isinstance(v, bool) or not isinstance(v, int | float):
            if isinstance(v, list):
                what = f"an array: sweep one component, e.g. {s.key}[0]"
            else:
                kind = "a boolean" if isinstance(v, bool) else (
                    "a string" if isinstance(v, str) else "a table")
                what = f"{kind} ({short_value(v)})"
            raise SweepError(f"{source}: {s.key}: only numbers can be swept; this is {what}")


def apply_values(base_data: dict, sets, values, source: str) -> Scene:
    """The scene of one frame: `values` (one per set) put at the sets' key paths in a copy
    of the start scene's data, read back by the lesson loader (LessonError on a bad value)."""
    data = _copy(base_data)
    for s, v in zip(sets, values, strict=True):
        container, step = walk_key(data, s.steps, source)
        _check_sweepable(s, container, step, source)
        container[step] = v
    return scene_from_dict(data, source)


def _copy(v: Any) -> Any:
    if isinstance(v, dict):
        return {k: _copy(x) for k, x in v.items()}
    if isinstance(v, list | tuple):
        return [_copy(x) for x in v]
    return v


def frame_values(base: Scene, sets, frames: int, source: str = "<sweep>"):
    """Each frame's values, one per set: the spacing, rounded where the key is an integer."""
    data = scene_to_dict(base)
    columns = []
    for s in sets:
        container, step = walk_key(_copy(data), s.steps, source)
        _check_sweepable(s, container, step, source)
        vs = spaced(s.start, s.end, frames, s.spacing)
        if _is_int_key(s, container, step, data):
            columns.append([int(round(v)) for v in vs])
        else:
            columns.append([float(v) for v in vs])
    return [tuple(col[k] for col in columns) for k in range(frames)]


def make_sweep(base: Scene, sets, frames: int, source: str = "<sweep>") -> Sweep:
    """Validate and build every frame's scene before anything is rendered: the end points
    as written (so 8.5 for an integer key is the loader's "must be an integer"), then each
    frame. Raises SweepError or LessonError, one line each."""
    sets = tuple(sets)
    if not sets:
        raise SweepError("nothing to sweep: give at least one --set KEY=FROM:TO")
    keys = [s.steps for s in sets]
    for i, k in enumerate(keys):
        if k in keys[:i]:
            raise SweepError(f"--set {sets[i].key}: given twice")
    if not 2 <= frames <= MAX_FRAMES:
        raise SweepError(f"--frames {frames}: must be in [2, {MAX_FRAMES}]")
    if all(s.start == s.end for s in sets):
        raise SweepError(f"--set {sets[0].key}: FROM and TO are both "
                         f"{format_value(sets[0].start)}: nothing would move")
    for s in sets:  # parse_set checks these too; a SweepSet built by hand (the viewer) may not
        check_spacing(s.key, s.spacing, s.start, s.end)
    data = scene_to_dict(base)
    for ends in ((s.start for s in sets), (s.end for s in sets)):
        apply_values(data, sets, tuple(ends), source)
    values = frame_values(base, sets, frames, source)
    scenes = tuple(apply_values(data, sets, v, source) for v in values)
    return Sweep(base=base, sets=sets, values=tuple(values), scenes=scenes)


# --- labels -----------------------------------------------------------------------------------

# The lecture's symbol and a short name for the keys a lecturer sweeps; others show the path.
_GL = {k: p.symbol for k, p in GL_PARAMETERS.items()}  # the GL parameters' (core/model.py)
_NAMES: dict[str, tuple[str, str, str]] = {  # key: (symbol, Basque, English)
    "shininess": (_GL["shininess"], "distira", "shininess"),
    "spot_exponent": (_GL["spot_exponent"], "ahuldura-faktorea", "spot exponent"),
    "spot_cutoff": (_GL["spot_cutoff"], "ebaketa-angelua", "cutoff angle"),
    "density": (_GL["density"], "lanbroaren dentsitatea", "fog density"),
    "start": (_GL["start"], "lanbroaren hasiera", "fog start"),
    "end": (_GL["end"], "lanbroaren amaiera", "fog end"),
    "constant_attenuation": (_GL["constant_attenuation"], "ahuldura konstantea",
                             "constant attenuation"),
    "linear_attenuation": (_GL["linear_attenuation"], "ahuldura lineala", "linear attenuation"),
    "quadratic_attenuation": (_GL["quadratic_attenuation"], "ahuldura koadratikoa",
                              "quadratic attenuation"),
    "segments": ("", "zatiak", "segments"),
    "rings": ("", "eraztunak", "rings"),
    "divisions": ("", "zatiketak", "divisions"),
    "tessellation": ("", "teselazioa", "tessellation"),
    "subdivisions": ("", "zatiketak", "subdivisions"),
    "fov_y": ("fovy", "ikus-eremua", "field of view"),
    "position": ("", "posizioa", "position"),
    "direction": ("", "norabidea", "direction"),
    "spot_direction": ("s_dir", "fokuaren norabidea", "spot direction"),
}
# a vector's component: position[1] is "posizioa y"; a colour's [3] its alpha
_COMPONENTS = ("x", "y", "z")
_ALPHA = ("A_s", "alfa", "alpha")


def _words(name: str, symbol: str) -> str:
    """'name symbol', the symbol left out where the name already says it ('cutoff angle
    cutoff' read twice the same word)."""
    if not symbol or symbol.lower() in name.lower().replace("-", " ").split():
        return name
    return f"{name} {symbol}"


def format_value(v: float | int) -> str:
    if isinstance(v, int):
        return str(v)
    return f"{v:.3g}"


def label_text(sets, values, lang: str = "eu") -> str:
    """One line per set: 'distira m = 16' (Basque) or 'shininess m = 16' (English)."""
    lines = []
    for s, v in zip(sets, values, strict=True):
        leaf = next((x for x in reversed(s.steps) if isinstance(x, str)), s.key)
        index = s.steps[-1] if isinstance(s.steps[-1], int) else None
        if index == 3 and leaf in ("diffuse", "color"):
            symbol, eu, en = _ALPHA
            name = _words(eu if lang == "eu" else en, symbol)
        elif leaf in _NAMES:
            symbol, eu, en = _NAMES[leaf]
            name = _words(eu if lang == "eu" else en, symbol)
            if index is not None and index < 3:
                name = f"{name} {_COMPONENTS[index]}"
        else:
            name = s.key
        lines.append(f"{name} = {format_value(v)}")
    return "\n".join(lines)


# --- the sweep as text (what exported files embed) --------------------------------------------


def sweep_to_toml(sweep: Sweep, **about: Any) -> str:
    """The sweep as TOML: `about` (lesson, variant, renderer, size ...), each set with its
    frames' values, and the start scene's TOML text: enough to rebuild every frame."""
    d: dict[str, Any] = {k: v for k, v in about.items() if v is not None}
    d["frames"] = sweep.frames
    d["scene"] = scene_to_toml(sweep.base)
    d["set"] = [
        {"key": s.key, "from": s.start, "to": s.end, "spacing": s.spacing,
         "values": [vals[i] for vals in sweep.values]}
        for i, s in enumerate(sweep.sets)
    ]
    return "# Argitasuna sweep\n" + dumps_toml(d, exact=True)  # every frame rebuilt exactly


def sweep_from_toml(text: str, source: str = "<sweep>") -> tuple[dict, Sweep]:
    """(the `about` entries, the Sweep) from sweep_to_toml's text."""
    d = parse_toml_text(text, source)
    try:
        base = scene_from_toml(d.pop("scene"), source)
        sets, columns = [], []
        for t in d.pop("set"):
            sets.append(SweepSet(t["key"], parse_key_path(t["key"]), t["from"], t["to"],
                                 t["spacing"]))
            columns.append(t["values"])
        frames = int(d.pop("frames"))
    except (KeyError, TypeError) as e:
        raise SweepError(f"{source}: not an Argitasuna sweep (missing {e})") from None
    values = tuple(tuple(col[k] for col in columns) for k in range(frames))
    data = scene_to_dict(base)
    scenes = tuple(apply_values(data, sets, v, source) for v in values)
    return d, Sweep(base=base, sets=tuple(sets), values=values, scenes=scenes)


__all__ = [
    "SPACINGS",
    "LessonError",
    "Sweep",
    "SweepError",
    "SweepSet",
    "apply_values",
    "check_index",
    "check_spacing",
    "format_value",
    "frame_values",
    "key_path_text",
    "label_text",
    "make_sweep",
    "parse_key_path",
    "parse_set",
    "spaced",
    "sweep_from_toml",
    "sweep_to_toml",
    "walk_key",
]
