"""Lesson files: TOML -> `Lesson` (a `Scene` plus its texts), strictly validated.

    lesson = load_lesson("lessons/10-ahuldura.toml")
    lesson.scene            # the Scene every renderer reads
    lesson.title, lesson.text, lesson.formula, lesson.panels, lesson.size
    lesson.exercises        # (MatchExercise | PredictExercise | ChooseExercise, ...)
    lesson.variants         # (Variant(label, label_en, scene), ...) shown side by side

Every mistake in a lesson file is a `LessonError` whose str is one line naming the file, the
key path, the value and the reason, e.g. (on one line)

    lessons/10-ahuldura.toml: lights[1].spot_cutoff = 120:
        must be in [0, 90] or exactly 180 (GL_SPOT_CUTOFF)

and nothing is returned from a half-read file: the first error is raised, no partial Lesson.
`LessonError` is the only exception that escapes for bad content.

Schema (keys mirror the GL parameter names of the lecture; anything absent takes GL's
default, i.e. the default of the `model` dataclass):

    [lesson]        title (required), title_en, text, text_en (Markdown), formula = [...]
                    (names from FORMULAS), panels = [...] (names from PANELS),
                    size = [w, h] (default render size, default [512, 512])
    background, lighting, lecture_form
                    scene-wide values; each may be written at the top level of the file,
                    in a [scene] table or in [lesson] (once). lecture_form lists ids of
                    model.ERRATA ("E1" .. "E8").
    [camera]        eye, target, up, fov_y in (0, 180), near > 0, far > near
    [shading]       model = flat|gouraud|phong, specular = blinn|phong,
                    interpolation = perspective|screen
    [light_model]   ambient (>= 0), local_viewer, two_side, separate_specular
    [[lights]]      at most 8 (GL_LIGHT0 .. 7); absent: the model's single default light;
                    `lights = []`: no lights. Each one starts from model.default_light(i):
                    LIGHT0 white, the others black (GL's defaults).
                    type = directional (default) | point | spot
                    direction (directional only, towards the light), position (point, spot)
                    ambient, diffuse, specular (>= 0), enabled
                    spot_direction, spot_exponent [0, 128], spot_cutoff [0, 90] or 180
                    (spot only); constant/linear/quadratic_attenuation >= 0 (all 0 allowed: guarded)
                    (point and spot only). A key the light's type ignores is an error with
                    a hint, as is an enabled GL_LIGHT1..7 left black by the defaults.
    [[objects]]     at least one. mesh (a name from mesh.MESHES, or a path ending in .obj,
                    relative to the lesson file, stored absolute, must exist),
                    mesh_params = {...} (the mesh's parameters, plus smooth = bool),
                    translate, rotate (degrees about x, y, z), scale (number or 3-vector,
                    no component 0), material and back_material (a classic material name
                    like "gold", or a table {base, name, ambient, diffuse, specular,
                    emission, shininess} where base = "gold" starts from a named one),
                    color, color_material = {face, mode}, blend = {src, dst} (GL factor
                    names, GL_ prefix optional, any case; SRC_ALPHA_SATURATE as src only),
                    depth_mask, depth_test, name
    [fog]           absent: no fog. mode = linear|exp|exp2, color, density >= 0, start,
                    end, distance = eye_z|radial
    [[exercises]]   what the student is asked (app/core/exercise.py): kind = "match" |
                    "predict" | "choose"; title, task (required), title_en, task_en,
                    hints = [...], hints_en = [...] (staged, one at a time), explanation,
                    explanation_en; variant = k and/or scene = {partial scene}: the scene it
                    is about (default: the lesson's). Per kind:
                    match: target = {partial scene} or target_image = "file.png", tolerance
                      (1/255, default 3), solution = [{key, value, step} or {key, value,
                      wrong = [...]}]: the edits of the scene that reach the target, and the
                      nearest wrong answers (required with a target scene)
                    predict: pixel = [x, y] (row 0 at the top, inside lesson.size), quantity
                      (a name of the pixel record, exercise.QUANTITIES), tolerance (> 0, per
                      component), fragment (default -1: the one shown), given = [quantity or
                      {quantity, symbol}], given_keys = [key path or {key, symbol}]
                    choose: options = [{label, label_en, correct, explanation,
                      explanation_en}], at least two, at least one correct
    [[variants]]    optional: the scenes a lesson compares side by side (flat / Gouraud /
                    Phong, three shininess values, ...). Each is label (required), label_en
                    and a partial scene (the same sections and globals as an exercise's
                    scene, merged into the lesson's scene by the same rules below).

Colours are 3 or 4 numbers (alpha 1 added); material, fog, object and background colours
lie in [0, 1]. Numbers are TOML integers or floats (a boolean is not a number), finite.

An exercise's scene and target and each [[variants]] entry override the lesson's scene
(an exercise's scene the variant it names, if any; a target always the lesson's own scene):
tables merge key by key (recursively); `lights` and `objects` merge index by index (entries past the
lesson's are added; a light whose `type` changes, and an object's mesh_params when its
`mesh` changes, start afresh); `false` for fog, blend, back_material or color_material
removes it; any other value replaces the lesson's.
"""

from __future__ import annotations

import difflib
import math
import os
import re
import stat
import sys
import tomllib
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any, NoReturn

from . import exercise as exm
from .exercise import Exercise
from .materials import (
    MaterialTableError,
    classic_materials,
    material_names_en,
    material_names_eu,
)
from .mesh import MESHES, MeshError, build_mesh
from .model import (
    BLEND_FACTORS,
    COLOR_MATERIAL_FACES,
    COLOR_MATERIAL_MODES,
    ERRATA,
    FOG_DISTANCES,
    FOG_MODES,
    GL_PARAMETERS,
    INTERPOLATIONS,
    LIGHT_TYPES,
    MAX_LIGHTS,
    SHADING_MODELS,
    SOURCE_ONLY_FACTORS,
    SPECULAR_MODELS,
    Blend,
    Camera,
    ColorMaterial,
    Fog,
    Light,
    LightModel,
    Material,
    Object,
    Scene,
    Shading,
    default_light,
)

# The viewer's panels (DESIGN.md, "The viewer") and the formula overlays a lesson can ask for.
PANELS: tuple[str, ...] = (
    "shading",
    "lights",
    "light_model",
    "material",
    "blend",
    "fog",
    "lesson",
    "formula",
    "inspector",
    "glcode",
)
FORMULAS: tuple[str, ...] = (
    "lighting",  # the whole GL lighting equation
    "ambient",
    "diffuse",
    "specular",  # Phong's or Blinn's term, after [shading].specular
    "emission",
    "attenuation",
    "spot",
    "shading",  # flat / Gouraud / Phong interpolation
    "scanline",  # the lecture's I_a, I_b, I_p and the incremental form
    "fog",
    "blend",
)
DEFAULT_SIZE: tuple[int, int] = (512, 512)
MAX_SIZE = 8192
DEFAULT_TOLERANCE = exm.DEFAULT_MATCH_TOLERANCE  # 1/255 units; piglit's 3 LSB
FLOAT32_MAX = 3.4028234663852886e38  # the largest GLfloat; larger numbers become inf


class _Missing:
    """No value at this key path (a missing key, or an error about a whole entry)."""

    def __repr__(self) -> str:
        return "MISSING"


MISSING: Any = _Missing()


class LessonError(ValueError):
    """A bad lesson or scene: `path`, `key_path` (like ``lights[1].spot_cutoff``; "" for the
    whole file), `value` (MISSING when there is none) and `reason`; `line`/`column` for a
    TOML syntax error. str() is one line."""

    def __init__(
        self,
        path: str | Path,
        key_path: str,
        value: Any = MISSING,
        reason: str = "",
        *,
        line: int | None = None,
        column: int | None = None,
    ) -> None:
        self.path = str(path)
        self.key_path = key_path
        self.value = value
        self.reason = reason
        self.line = line
        self.column = column
        super().__init__(self._message())

    def _message(self) -> str:
        parts = [self.path]
        if self.line is not None:
            parts.append(f"line {self.line}, column {self.column}")
        if self.key_path:
            if self.value is MISSING:
                parts.append(self.key_path)
            else:
                parts.append(f"{self.key_path} = {short_value(self.value)}")
        parts.append(self.reason)
        return ": ".join(p.replace("\n", " ") for p in parts if p)

    def __reduce__(self):
        return (
            _rebuild_error,
            (self.path, self.key_path, self.value, self.reason, self.line, self.column),
        )


def _rebuild_error(path, key_path, value, reason, line, column) -> LessonError:
    return LessonError(path, key_path, value, reason, line=line, column=column)


@dataclass(frozen=True)
class Variant:
    """One of the scenes a lesson compares: its label (Basque, and English where given)
    and the lesson's scene with the variant's overrides applied."""

    label: str
    label_en: str = ""
    scene: Scene = field(default_factory=Scene)


@dataclass(frozen=True)
class Lesson:
    """One lesson file: its texts (Markdown; Basque, and English where given), the formula
    overlays and panels it shows, its default render size, its scene, its exercises and the
    variants it compares (empty: the lesson shows its one scene)."""

    path: Path
    slug: str  # the file's stem, e.g. "10-ahuldura"
    title: str
    title_en: str = ""
    text: str = ""
    text_en: str = ""
    formula: tuple[str, ...] = ()
    panels: tuple[str, ...] = ()
    size: tuple[int, int] = DEFAULT_SIZE  # (width, height)
    scene: Scene = field(default_factory=Scene)
    exercises: tuple[Exercise, ...] = ()
    variants: tuple[Variant, ...] = ()


# --- TOML text of values (error messages; scene_io's emitter uses it too) -----------------

_BARE_KEY = re.compile(r"[A-Za-z0-9_-]+")
_ESCAPES = {
    '"': '\\"',
    "\\": "\\\\",
    "\b": "\\b",
    "\t": "\\t",
    "\n": "\\n",
    "\f": "\\f",
    "\r": "\\r",
}


def toml_string(s: str) -> str:
    out = []
    for ch in s:
        if ch in _ESCAPES:
            out.append(_ESCAPES[ch])
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04X}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def toml_key(key: str) -> str:
    return key if _BARE_KEY.fullmatch(key) else toml_string(key)


MAX_DEPTH = 32  # tables and arrays nested deeper are refused (and shown as "...")


def toml_value(v: Any, strict: bool = True, _depth: int = 0) -> str:
    """A value as TOML text (inline tables for dicts). Floats go through repr, so they read
    back exactly. With strict = False anything else is shown with repr, values nested
    deeper than MAX_DEPTH as "..." and integers too long for str() by their length (for
    messages)."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, int):
        try:
            return str(v)
        except ValueError:  # more digits than sys.get_int_max_str_digits()
            if strict:
                raise
            return f"<an integer of about {int(v.bit_length() * 0.30103)} digits>"
    if isinstance(v, float):
        if math.isnan(v):
            return "nan"
        if math.isinf(v):
            return "inf" if v > 0 else "-inf"
        return repr(v)
    if isinstance(v, str):
        return toml_string(v)
    if isinstance(v, list | tuple | dict) and _depth >= MAX_DEPTH:
        if strict:
            raise ValueError(f"nested more than {MAX_DEPTH} levels deep")
        return "..."
    if isinstance(v, list | tuple):
        return "[" + ", ".join(toml_value(x, strict, _depth + 1) for x in v) + "]"
    if isinstance(v, dict):
        if not v:
            return "{}"
        items = (f"{toml_key(str(k))} = {toml_value(x, strict, _depth + 1)}"
                 for k, x in v.items())
        return "{ " + ", ".join(items) + " }"
    if strict:
        raise TypeError(f"no TOML form for {type(v).__name__} {v!r}")
    if hasattr(v, "isoformat"):
        return v.isoformat()
    return repr(v)


def short_value(v: Any, limit: int = 80) -> str:
    s = toml_value(_shortened(v, limit), strict=False)
    return s if len(s) <= limit else s[: limit - 3] + "..."


def _shortened(v: Any, limit: int, depth: int = 0) -> Any:
    """`v` with at most `limit` items per array or table and strings cut to `limit`
    characters: a message shows 80 characters, so a 10 MB value need not be written out."""
    if isinstance(v, str):
        return v[: limit + 1]
    if depth >= MAX_DEPTH:
        return v
    if isinstance(v, list | tuple):
        return [_shortened(x, limit, depth + 1) for x in v[:limit]]
    if isinstance(v, dict):
        return {k: _shortened(x, limit, depth + 1) for k, x in list(v.items())[:limit]}
    return v


# --- reading TOML text --------------------------------------------------------------------

_AT = re.compile(r"^(.*) \(at line (\d+), column (\d+)\)$", re.S)


def parse_toml_text(text: str, source: str) -> dict:
    """tomllib.loads, a syntax error becoming a LessonError with line and column; also
    refused: a byte-order mark, integers too long to convert, nesting deeper than
    MAX_DEPTH."""
    if text.startswith("\ufeff"):
        raise LessonError(source, "", MISSING, "the file starts with a UTF-8 byte-order mark "
                          "(BOM); TOML files have none: save it as UTF-8 without BOM",
                          line=1, column=1)
    try:
        data = tomllib.loads(text)
    except RecursionError:
        raise LessonError(source, "", MISSING, f"invalid TOML: nested more than {MAX_DEPTH} "
                          "levels deep") from None
    except tomllib.TOMLDecodeError as e:
        msg = str(e)
        m = _AT.match(msg)
        if m:
            msg, line, column = m.group(1), int(m.group(2)), int(m.group(3))
        else:  # "... (at end of document)"
            msg = msg.replace(" (at end of document)", " at the end of the file")
            lines = text.split("\n")
            line, column = len(lines), len(lines[-1]) + 1
        raise LessonError(
            source, "", MISSING, f"invalid TOML: {msg}", line=line, column=column
        ) from None
    except ValueError as e:  # tomllib's int() of a number with thousands of digits
        m = re.search("[0-9_]{" + str(sys.get_int_max_str_digits()) + ",}", text)
        where = {}
        if m:
            before = text[: m.start()]
            where = {"line": before.count("\n") + 1,
                     "column": m.start() - (before.rfind("\n") + 1) + 1}
        reason = (f"a number of {len(m.group())} digits: at most "
                  f"{sys.get_int_max_str_digits()}" if m else f"invalid TOML: {e}")
        raise LessonError(source, "", MISSING, reason, **where) from None
    key_path = _too_deep(data)
    if key_path is not None:
        raise LessonError(source, key_path, MISSING,
                          f"nested more than {MAX_DEPTH} levels deep; no key of a lesson is")
    return data


def _too_deep(data: Any) -> str | None:
    """The key path of the first value nested deeper than MAX_DEPTH, or None (iterative:
    a deep value must not exhaust the stack that this check protects)."""
    stack: list[tuple[Any, str, int]] = [(data, "", 0)]
    while stack:
        v, kp, depth = stack.pop()
        if depth > MAX_DEPTH:
            return kp
        if isinstance(v, dict):
            stack.extend((x, _k(kp, str(k)), depth + 1) for k, x in v.items())
        elif isinstance(v, list):
            stack.extend((x, _i(kp, i), depth + 1) for i, x in enumerate(v))
    return None


MAX_LESSON_BYTES = 1 << 20  # the largest lesson is ~9 KB; /dev/zero must not fill memory


def _display(path: Path) -> str:
    """The path as the caller gave it (a user's absolute path keeps its leading slash)."""
    return path.as_posix()


def stat_regular_file(path: str | Path, source: str, what: str = "file") -> os.stat_result:
    """os.stat of `path`, which must be a regular file (or a link to one): a LessonError
    naming `source` otherwise, before anything opens it (a FIFO would hang the reader, a
    device fill its memory). The one check of every input file the program reads."""
    try:
        st = os.stat(path)
    except FileNotFoundError:
        raise LessonError(source, "", MISSING, f"cannot read the {what}: no such file") from None
    except OSError as e:
        raise LessonError(source, "", MISSING, f"cannot read the {what}: {e.strerror or e}"
                          ) from None
    if not stat.S_ISREG(st.st_mode):
        raise LessonError(source, "", MISSING, f"not a regular file ({_file_kind(st.st_mode)})")
    return st


def read_regular_file(path: Path, source: str, limit: int, what: str = "file") -> bytes:
    """The bytes of `path`, which must be a regular file of at most `limit` bytes
    (`stat_regular_file`, then the size)."""
    st = stat_regular_file(path, source, what)
    if st.st_size > limit:
        raise LessonError(source, "", MISSING, f"{st.st_size} bytes: a {what} may have at most "
                          f"{limit} bytes")
    try:
        with open(path, "rb") as fh:
            raw = fh.read(limit + 1)
    except OSError as e:
        raise LessonError(source, "", MISSING, f"cannot read the {what}: {e.strerror or e}"
                          ) from None
    if len(raw) > limit:  # it grew after the stat
        raise LessonError(source, "", MISSING, f"a {what} may have at most {limit} bytes")
    return raw


def _file_kind(mode: int) -> str:
    for test, name in ((stat.S_ISDIR, "a folder"), (stat.S_ISFIFO, "a FIFO"),
                       (stat.S_ISCHR, "a character device"), (stat.S_ISBLK, "a block device"),
                       (stat.S_ISSOCK, "a socket")):
        if test(mode):
            return name
    return "not a plain file"


def load_lesson(path: str | Path) -> Lesson:
    """Read and validate a lesson file; a LessonError names the file, key path and reason."""
    p = Path(path)
    source = _display(p)
    raw = read_regular_file(p, source, MAX_LESSON_BYTES, "lesson file")
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as e:
        before = raw[: e.start]
        line = before.count(b"\n") + 1
        column = e.start - (before.rfind(b"\n") + 1) + 1
        raise LessonError(source, "", MISSING, "not UTF-8 text", line=line, column=column) from None
    data = parse_toml_text(text, source)
    resolved = p.resolve()
    return parse_lesson(data, source, resolved.parent, path=resolved)


# --- the validating reader ----------------------------------------------------------------

GLOBAL_KEYS = ("background", "lighting", "lecture_form")
SCENE_SECTIONS = ("camera", "shading", "light_model", "lights", "objects", "fog")
SCENE_KEYS = (*SCENE_SECTIONS, "scene", *GLOBAL_KEYS)
FILE_KEYS = ("lesson", "exercises", "exercise", "variants", *SCENE_KEYS)
LESSON_KEYS = ("title", "title_en", "text", "text_en", "formula", "panels", "size", *GLOBAL_KEYS)
EXERCISE_TEXT_KEYS = ("title", "title_en", "task", "task_en", "hints", "hints_en",
                      "explanation", "explanation_en")
EXERCISE_KEYS = {
    "match": ("target", "target_image", "tolerance", "solution"),
    "predict": ("pixel", "quantity", "tolerance", "fragment", "given", "given_keys"),
    "choose": ("options",),
}
OPTION_KEYS = ("label", "label_en", "correct", "explanation", "explanation_en")
VARIANT_KEYS = ("label", "label_en", *SCENE_KEYS)
CAMERA_KEYS = ("eye", "target", "up", "fov_y", "near", "far")
SHADING_KEYS = ("model", "specular", "interpolation")
LIGHT_MODEL_KEYS = ("ambient", "local_viewer", "two_side", "separate_specular")
SPOT_KEYS = ("spot_direction", "spot_exponent", "spot_cutoff")
ATTENUATION_KEYS = ("constant_attenuation", "linear_attenuation", "quadratic_attenuation")
LIGHT_KEYS = (
    "type",
    "position",
    "direction",
    "ambient",
    "diffuse",
    "specular",
    *SPOT_KEYS,
    *ATTENUATION_KEYS,
    "enabled",
)
OBJECT_KEYS = (
    "name",
    "mesh",
    "mesh_params",
    "translate",
    "rotate",
    "scale",
    "material",
    "back_material",
    "color",
    "color_material",
    "blend",
    "depth_mask",
    "depth_test",
)
MATERIAL_COLORS = ("ambient", "diffuse", "specular", "emission")
MATERIAL_KEYS = ("base", "name", *MATERIAL_COLORS, "shininess")
FOG_KEYS = ("mode", "color", "density", "start", "end", "distance")
OPTIONAL_TABLES = ("fog", "blend", "back_material", "color_material")

_GL_MATERIAL = {
    "ambient": "GL_AMBIENT",
    "diffuse": "GL_DIFFUSE",
    "specular": "GL_SPECULAR",
    "emission": "GL_EMISSION",
}


def _k(prefix: str, key: str) -> str:
    return f"{prefix}.{key}" if prefix else key


def _i(prefix: str, index: int) -> str:
    return f"{prefix}[{index}]"


def _type_name(v: Any) -> str:
    if isinstance(v, bool):
        return "a boolean"
    if isinstance(v, int):
        return "an integer"
    if isinstance(v, float):
        return "a float"
    if isinstance(v, str):
        return "a string"
    if isinstance(v, list | tuple):
        return "an array"
    if isinstance(v, dict):
        return "a table"
    if v is None:
        return "nothing"
    if hasattr(v, "isoformat"):
        return "a date/time"
    return f"a {type(v).__name__}"


def _quoted(names) -> str:
    return ", ".join(f'"{n}"' for n in names)


def _suggest(word: str, choices, extra: str = "") -> str:
    """'; did you mean "x"?' for a near miss, else the list of known names."""
    hint = _did_you_mean(word, choices)
    return hint or f"; known: {_quoted(choices)}{extra}"


def _num_text(x: float) -> str:
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(float(x))


class _Ctx:
    def __init__(self, source: str, base_dir: Path) -> None:
        self.source = source
        self.base_dir = base_dir

    def fail(self, key_path: str, value: Any, reason: str) -> NoReturn:
        raise LessonError(self.source, key_path, value, reason)

    def existing_file(self, kp: str, name: str, what: str) -> Path:
        """`name` made absolute against the lesson's folder; it must be a regular file (or
        a link to one). Links are kept, not resolved: the name's suffix is what says OBJ."""
        p = Path(name).expanduser()
        try:
            p = Path(os.path.abspath(p if p.is_absolute() else self.base_dir / p))
            st = os.stat(p)
        except FileNotFoundError:
            self.fail(kp, name, f"no such {what}: {p.as_posix()}")
        except (OSError, RuntimeError, ValueError) as e:
            self.fail(kp, name, f"cannot read the {what} {p.as_posix()}: "
                      f"{getattr(e, 'strerror', None) or e}")
        if not stat.S_ISREG(st.st_mode):
            self.fail(kp, name, f"not a regular file ({_file_kind(st.st_mode)}): {p.as_posix()}")
        return p

    # -- shapes and types

    def table(self, kp: str, v: Any, what: str = "a table") -> dict:
        if not isinstance(v, dict):
            self.fail(kp, v, f"must be {what}, not {_type_name(v)}")
        for key in v:
            if not isinstance(key, str):
                self.fail(kp, key, "keys must be strings")
        return v

    def keys(self, kp: str, d: dict, allowed) -> None:
        for key, value in d.items():
            if key not in allowed:
                self.fail(_k(kp, key), value, "unknown key" + _suggest(key, allowed))

    def array(self, kp: str, v: Any, what: str = "an array") -> list | tuple:
        if not isinstance(v, list | tuple):
            self.fail(kp, v, f"must be {what}, not {_type_name(v)}")
        return v

    def number(self, kp: str, v: Any) -> float:
        if isinstance(v, bool) or not isinstance(v, int | float):
            self.fail(kp, v, f"must be a number, not {_type_name(v)}")
        try:
            x = float(v)
        except OverflowError:
            self.fail(kp, v, "is too large to be a number GL can use")
        if not math.isfinite(x):
            self.fail(kp, v, "must be finite (NaN and Inf are not values GL can use)")
        if abs(x) > FLOAT32_MAX:
            self.fail(kp, v, f"must be within +-{FLOAT32_MAX:.7g}: GL floats are 32-bit")
        return x

    def integer(self, kp: str, v: Any) -> int:
        if isinstance(v, bool) or not isinstance(v, int):
            self.fail(kp, v, f"must be an integer, not {_type_name(v)}")
        return int(v)

    def boolean(self, kp: str, v: Any) -> bool:
        if not isinstance(v, bool):
            self.fail(kp, v, f"must be true or false, not {_type_name(v)}")
        return v

    def string(self, kp: str, v: Any) -> str:
        if not isinstance(v, str):
            self.fail(kp, v, f"must be a string, not {_type_name(v)}")
        return v

    def choice(self, kp: str, v: Any, choices, normalize=None) -> str:
        s = self.string(kp, v)
        key = normalize(s) if normalize else s
        if key not in choices:
            self.fail(kp, v, f"must be one of {_quoted(choices)}" + _did_you_mean(key, choices))
        return key

    def ranged(
        self,
        kp: str,
        v: Any,
        lo: float | None = None,
        hi: float | None = None,
        *,
        lo_open: bool = False,
        hi_open: bool = False,
        gl: str = "",
    ) -> float:
        x = self.number(kp, v)
        ok = (lo is None or (x > lo if lo_open else x >= lo)) and (
            hi is None or (x < hi if hi_open else x <= hi)
        )
        if not ok:
            if lo is not None and hi is not None:
                left, right = "(" if lo_open else "[", ")" if hi_open else "]"
                text = f"in {left}{_num_text(lo)}, {_num_text(hi)}{right}"
            elif lo is not None:
                text = f"{'>' if lo_open else '>='} {_num_text(lo)}"
            else:
                text = f"{'<' if hi_open else '<='} {_num_text(hi)}"
            self.fail(kp, v, f"must be {text}" + (f" ({gl})" if gl else ""))
        return x

    def gl_parameter(self, kp: str, t: dict, key: str) -> float:
        """t[key], a scalar GL parameter, within the range GL accepts (model.GL_PARAMETERS)."""
        p = GL_PARAMETERS[key]
        x = self.number(_k(kp, key), t[key])
        if not p.accepts(x):
            self.fail(_k(kp, key), t[key], f"must be {p.range_text} ({p.gl})")
        return x

    def vec3(self, kp: str, v: Any) -> tuple[float, float, float]:
        what = "a 3-vector [x, y, z]"
        self.array(kp, v, what)
        if len(v) != 3:
            self.fail(kp, v, f"must be {what}, not {len(v)} numbers")
        return tuple(self.number(_i(kp, j), x) for j, x in enumerate(v))

    def nonzero_vec3(self, kp: str, v: Any, gl: str) -> tuple[float, float, float]:
        vec = self.vec3(kp, v)
        if not any(vec):
            self.fail(kp, v, f"must not be the zero vector (GL normalizes {gl})")
        return vec

    def color(
        self, kp: str, v: Any, lo: float = 0.0, hi: float | None = 1.0, gl: str = ""
    ) -> tuple[float, float, float, float]:
        what = "a colour of 3 or 4 numbers (RGB or RGBA)"
        self.array(kp, v, what)
        if len(v) not in (3, 4):
            self.fail(kp, v, f"must be {what}, not {len(v)} numbers")
        rgba = [self.ranged(_i(kp, j), x, lo, hi, gl=gl) for j, x in enumerate(v)]
        if len(rgba) == 3:
            rgba.append(1.0)
        return tuple(rgba)

    def names(self, kp: str, v: Any, choices) -> tuple[str, ...]:
        self.array(kp, v, "an array of strings")
        return tuple(self.choice(_i(kp, j), x, choices) for j, x in enumerate(v))


def _did_you_mean(word: str, choices) -> str:
    close = difflib.get_close_matches(word, list(choices), n=1, cutoff=0.6)
    if not close:
        low = {c.lower(): c for c in choices}
        close = [
            low[c] for c in difflib.get_close_matches(word.lower(), list(low), n=1, cutoff=0.6)
        ]
    return f'; did you mean "{close[0]}"?' if close else ""


# --- scene parts --------------------------------------------------------------------------


def _camera(ctx: _Ctx, kp: str, v: Any) -> Camera:
    t = ctx.table(kp, v)
    ctx.keys(kp, t, CAMERA_KEYS)
    c = Camera()
    eye = ctx.vec3(_k(kp, "eye"), t["eye"]) if "eye" in t else c.eye
    target = ctx.vec3(_k(kp, "target"), t["target"]) if "target" in t else c.target
    up = ctx.vec3(_k(kp, "up"), t["up"]) if "up" in t else c.up
    fov = c.fov_y
    if "fov_y" in t:
        fov = ctx.ranged(
            _k(kp, "fov_y"),
            t["fov_y"],
            0,
            180,
            lo_open=True,
            hi_open=True,
            gl="gluPerspective fovy, in degrees",
        )
    near = c.near
    if "near" in t:
        near = ctx.ranged(_k(kp, "near"), t["near"], 0, lo_open=True, gl="gluPerspective zNear")
    far = ctx.number(_k(kp, "far"), t["far"]) if "far" in t else c.far
    if not far > near:
        ctx.fail(_k(kp, "far"), t.get("far", far), f"must be > near ({_num_text(near)})")
    f = tuple(a - b for a, b in zip(target, eye, strict=True))
    if not all(math.isfinite(x) for x in f):
        ctx.fail(_k(kp, "target"), list(target), "is too far from eye")
    length = math.hypot(*f)
    if length == 0.0:
        ctx.fail(
            _k(kp, "target"),
            list(target),
            "must differ from eye (gluLookAt looks from eye to target)",
        )
    up_length = math.hypot(*up)
    if up_length == 0.0:
        ctx.fail(_k(kp, "up"), list(up), "must not be the zero vector (gluLookAt)")
    fn = [x / length for x in f]
    un = [x / up_length for x in up]
    cross = (
        fn[1] * un[2] - fn[2] * un[1],
        fn[2] * un[0] - fn[0] * un[2],
        fn[0] * un[1] - fn[1] * un[0],
    )
    if math.hypot(*cross) < 1e-9:
        ctx.fail(_k(kp, "up"), list(up), "must not be parallel to target - eye (gluLookAt)")
    return Camera(eye=eye, target=target, up=up, fov_y=fov, near=near, far=far)


def _shading(ctx: _Ctx, kp: str, v: Any) -> Shading:
    t = ctx.table(kp, v)
    ctx.keys(kp, t, SHADING_KEYS)
    s = Shading()
    return Shading(
        model=ctx.choice(_k(kp, "model"), t["model"], SHADING_MODELS) if "model" in t else s.model,
        specular=ctx.choice(_k(kp, "specular"), t["specular"], SPECULAR_MODELS)
        if "specular" in t
        else s.specular,
        interpolation=ctx.choice(_k(kp, "interpolation"), t["interpolation"], INTERPOLATIONS)
        if "interpolation" in t
        else s.interpolation,
    )


def _light_model(ctx: _Ctx, kp: str, v: Any) -> LightModel:
    t = ctx.table(kp, v)
    ctx.keys(kp, t, LIGHT_MODEL_KEYS)
    changes: dict[str, Any] = {}
    if "ambient" in t:
        changes["ambient"] = ctx.color(
            _k(kp, "ambient"), t["ambient"], 0.0, None, gl="GL_LIGHT_MODEL_AMBIENT"
        )
    for key in ("local_viewer", "two_side", "separate_specular"):
        if key in t:
            changes[key] = ctx.boolean(_k(kp, key), t[key])
    return replace(LightModel(), **changes)


_SPOT_HINT = 'only spot lights use spot_direction, spot_exponent and spot_cutoff: set type = "spot"'


def _light(ctx: _Ctx, kp: str, v: Any, index: int) -> Light:
    t = ctx.table(kp, v)
    ctx.keys(kp, t, LIGHT_KEYS)
    ltype = ctx.choice(_k(kp, "type"), t["type"], LIGHT_TYPES) if "type" in t else "directional"
    if ltype == "directional":
        if "position" in t:
            ctx.fail(
                _k(kp, "position"),
                t["position"],
                "a directional light has no position: give direction = [x, y, z] (towards the "
                'light, GL\'s position with w = 0), or set type = "point" or "spot"',
            )
        for key in SPOT_KEYS:
            if key in t:
                ctx.fail(_k(kp, key), t[key], _SPOT_HINT + " (a spot light has a position)")
        for key in ATTENUATION_KEYS:
            if key in t:
                ctx.fail(
                    _k(kp, key),
                    t[key],
                    "a directional light is not attenuated (GL ignores attenuation when w = 0): "
                    'set type = "point" or "spot"',
                )
    else:
        if "direction" in t:
            hint = (
                "give spot_direction for where it shines"
                if ltype == "spot"
                else 'or set type = "directional"'
            )
            ctx.fail(
                _k(kp, "direction"),
                t["direction"],
                f"a {ltype} light has a position, not a direction: give position = [x, y, z], "
                + hint,
            )
        if ltype == "point":
            for key in SPOT_KEYS:
                if key in t:
                    ctx.fail(_k(kp, key), t[key], _SPOT_HINT)
    light = replace(default_light(index), type=ltype)
    changes: dict[str, Any] = {}
    if "position" in t:
        changes["position"] = ctx.vec3(_k(kp, "position"), t["position"])
    if "direction" in t:
        changes["direction"] = ctx.nonzero_vec3(
            _k(kp, "direction"), t["direction"], "a directional light's direction"
        )
    for key in ("ambient", "diffuse", "specular"):
        if key in t:
            changes[key] = ctx.color(_k(kp, key), t[key], 0.0, None, gl=f"GL_{key.upper()}")
    if "spot_direction" in t:
        changes["spot_direction"] = ctx.nonzero_vec3(
            _k(kp, "spot_direction"), t["spot_direction"], "GL_SPOT_DIRECTION"
        )
    for key in ("spot_exponent", "spot_cutoff", *ATTENUATION_KEYS):
        if key in t:
            changes[key] = ctx.gl_parameter(kp, t, key)
    if "enabled" in t:
        changes["enabled"] = ctx.boolean(_k(kp, "enabled"), t["enabled"])
    # All three attenuations 0 is legal GL (1 / 0: a stiff case every renderer guards), and
    # a screenshot of a slider pulled to 0 must reopen, so it is not refused here.
    light = replace(light, **changes)
    black = all(
        c == 0.0 for color in (light.ambient, light.diffuse, light.specular) for c in color[:3]
    )
    if black and light.enabled and index > 0 and "diffuse" not in t and "specular" not in t:
        ctx.fail(
            kp,
            MISSING,
            f"GL_LIGHT{index} is black and lights nothing: only GL_LIGHT0 defaults to white "
            "(diffuse = specular = [1, 1, 1, 1]), GL_LIGHT1..7 default to black; give this "
            "light diffuse = [...] and specular = [...], or enabled = false",
        )
    return light


def _lights(ctx: _Ctx, kp: str, v: Any) -> tuple[Light, ...]:
    items = ctx.array(kp, v, "an array of tables ([[lights]])")
    if len(items) > MAX_LIGHTS:
        ctx.fail(kp, MISSING, f"{len(items)} lights: at most {MAX_LIGHTS} (GL_LIGHT0 .. GL_LIGHT7)")
    return tuple(_light(ctx, _i(kp, i), item, i) for i, item in enumerate(items))


def _classic_material(ctx: _Ctx, kp: str, v: Any) -> Material:
    name = ctx.string(kp, v)

    try:
        table = classic_materials()
        if name in table:
            return table[name]
        by_display = {}
        for names in (material_names_eu(), material_names_en()):
            by_display.update({shown: key for key, shown in names.items()})
    except MaterialTableError as e:
        ctx.fail(kp, v, f"the classic material table cannot be read: {e}")
    if name in by_display:
        ctx.fail(
            kp,
            v,
            f'unknown material; "{name}" is a display name, write its key "{by_display[name]}"',
        )
    ctx.fail(kp, v, "unknown material" + _suggest(name, table))


def _material(ctx: _Ctx, kp: str, v: Any) -> Material:
    if isinstance(v, str):
        return _classic_material(ctx, kp, v)
    t = ctx.table(kp, v, 'a material name (like "gold") or a table {ambient, diffuse, ...}')
    ctx.keys(kp, t, MATERIAL_KEYS)
    base = _classic_material(ctx, _k(kp, "base"), t["base"]) if "base" in t else Material()
    changes: dict[str, Any] = {}
    for key in MATERIAL_COLORS:
        if key in t:
            changes[key] = ctx.color(_k(kp, key), t[key], 0.0, 1.0, gl=_GL_MATERIAL[key])
    if "shininess" in t:
        changes["shininess"] = ctx.gl_parameter(kp, t, "shininess")
    if "name" in t:
        name = ctx.string(_k(kp, "name"), t["name"])
    else:
        name = "" if changes else base.name
    return replace(base, **changes, name=name)


def _gl_enum(s: str) -> str:
    s = s.strip()
    return s[3:] if s.upper().startswith("GL_") else s


def _blend(ctx: _Ctx, kp: str, v: Any) -> Blend:
    t = ctx.table(kp, v, "a table {src, dst}")
    ctx.keys(kp, t, ("src", "dst"))
    b = Blend()

    def factor(key: str, default: str) -> str:
        if key not in t:
            return default
        return ctx.choice(_k(kp, key), t[key], BLEND_FACTORS, lambda s: _gl_enum(s).upper())

    dst = factor("dst", b.dst)
    if dst in SOURCE_ONLY_FACTORS:
        ctx.fail(
            _k(kp, "dst"), t["dst"], f"{dst} is a source factor only (glBlendFunc sfactor, GL 2.1)"
        )
    return Blend(src=factor("src", b.src), dst=dst)


def _color_material(ctx: _Ctx, kp: str, v: Any) -> ColorMaterial:
    t = ctx.table(kp, v, "a table {face, mode}")
    ctx.keys(kp, t, ("face", "mode"))
    c = ColorMaterial()

    def enum(s: str) -> str:
        return _gl_enum(s).lower()

    face = (
        ctx.choice(_k(kp, "face"), t["face"], COLOR_MATERIAL_FACES, enum) if "face" in t else c.face
    )
    mode = (
        ctx.choice(_k(kp, "mode"), t["mode"], COLOR_MATERIAL_MODES, enum) if "mode" in t else c.mode
    )
    return ColorMaterial(face=face, mode=mode)


def _mesh_param(ctx: _Ctx, kp: str, v: Any, kind: type) -> Any:
    if kind is bool:
        return ctx.boolean(kp, v)
    if kind is int:
        return ctx.integer(kp, v)
    if kind is float:
        return ctx.number(kp, v)
    if kind is str:
        return ctx.string(kp, v)
    if isinstance(kind, type) and not isinstance(v, kind):
        ctx.fail(kp, v, f"must be {kind.__name__}, not {_type_name(v)}")
    return v


def _mesh(ctx: _Ctx, kp: str, t: dict) -> tuple[str, tuple]:
    mkp = _k(kp, "mesh")
    name = ctx.string(mkp, t["mesh"]) if "mesh" in t else Object().mesh
    is_obj = name not in MESHES and name.lower().endswith(".obj")
    if name not in MESHES and not is_obj:
        ctx.fail(
            mkp, name, "unknown mesh" + _suggest(name, MESHES, extra=", or a path ending in .obj")
        )
    if is_obj:
        name = ctx.existing_file(mkp, name, "OBJ file").as_posix()
        kinds: dict[str, type] = {"smooth": bool}
    else:
        kinds = {**MESHES[name][1], "smooth": bool}
    pkp = _k(kp, "mesh_params")
    raw = ctx.table(pkp, t["mesh_params"]) if "mesh_params" in t else {}
    shown = "an OBJ mesh" if is_obj else f'mesh "{name}"'
    params = {}
    for key, value in raw.items():
        if key not in kinds:
            ctx.fail(_k(pkp, key), value, f"unknown parameter of {shown}" + _suggest(key, kinds))
        params[key] = _mesh_param(ctx, _k(pkp, key), value, kinds[key])
    params_t = tuple(sorted(params.items()))
    try:  # the mesh itself must come out: builders check their ranges, OBJ files their lines
        build_mesh(name, params_t)
    except (
        MeshError,
        OSError,
        TypeError,
        ValueError,
        ArithmeticError,
        IndexError,
        MemoryError,
    ) as e:
        if is_obj:
            ctx.fail(mkp, t["mesh"], f"the OBJ file cannot be read: {e}")
        ctx.fail(pkp, raw if raw else MISSING, f'mesh "{name}" cannot be built: {e}')
    return name, params_t


def _scale(ctx: _Ctx, kp: str, v: Any) -> tuple[float, float, float]:
    if isinstance(v, list | tuple):
        s = ctx.vec3(kp, v)
    else:
        if isinstance(v, bool) or not isinstance(v, int | float):
            ctx.fail(kp, v, f"must be a number or a 3-vector [x, y, z], not {_type_name(v)}")
        x = ctx.number(kp, v)
        s = (x, x, x)
    if any(c == 0.0 for c in s):
        ctx.fail(kp, v, "must not be 0 (glScale by 0 makes the normal matrix singular)")
    return s


def _object(ctx: _Ctx, kp: str, v: Any) -> Object:
    t = ctx.table(kp, v)
    ctx.keys(kp, t, OBJECT_KEYS)
    mesh, params = _mesh(ctx, kp, t)
    changes: dict[str, Any] = {"mesh": mesh, "mesh_params": params}
    if "name" in t:
        changes["name"] = ctx.string(_k(kp, "name"), t["name"])
    for key in ("translate", "rotate"):
        if key in t:
            changes[key] = ctx.vec3(_k(kp, key), t[key])
    if "scale" in t:
        changes["scale"] = _scale(ctx, _k(kp, "scale"), t["scale"])
    if "material" in t:
        changes["material"] = _material(ctx, _k(kp, "material"), t["material"])
    if "back_material" in t:
        changes["back_material"] = _material(ctx, _k(kp, "back_material"), t["back_material"])
    if "color" in t:
        changes["color"] = ctx.color(_k(kp, "color"), t["color"], 0.0, 1.0, gl="glColor")
    if "color_material" in t:
        changes["color_material"] = _color_material(
            ctx, _k(kp, "color_material"), t["color_material"]
        )
    if "blend" in t:
        changes["blend"] = _blend(ctx, _k(kp, "blend"), t["blend"])
    for key in ("depth_mask", "depth_test"):
        if key in t:
            changes[key] = ctx.boolean(_k(kp, key), t[key])
    return replace(Object(), **changes)


def _objects(ctx: _Ctx, kp: str, v: Any) -> tuple[Object, ...]:
    items = ctx.array(kp, v, "an array of tables ([[objects]])")
    if not items:
        ctx.fail(kp, v, "needs at least one object")
    return tuple(_object(ctx, _i(kp, i), item) for i, item in enumerate(items))


def _fog(ctx: _Ctx, kp: str, v: Any) -> Fog:
    t = ctx.table(kp, v)
    ctx.keys(kp, t, FOG_KEYS)
    changes: dict[str, Any] = {}
    if "mode" in t:
        changes["mode"] = ctx.choice(_k(kp, "mode"), t["mode"], FOG_MODES)
    if "color" in t:
        changes["color"] = ctx.color(_k(kp, "color"), t["color"], 0.0, 1.0, gl="GL_FOG_COLOR")
    for key in ("density", "start", "end"):
        if key in t:
            changes[key] = ctx.gl_parameter(kp, t, key)
    if "distance" in t:
        changes["distance"] = ctx.choice(_k(kp, "distance"), t["distance"], FOG_DISTANCES)
    return replace(Fog(), **changes)


def _scene_data(
    ctx: _Ctx, d: dict, prefix: str, holders: tuple[tuple[str, dict], ...] = ()
) -> tuple[dict, dict[str, str]]:
    """The scene part of a (checked) table: its sections, plus background / lighting /
    lecture_form lifted from the top level, [scene] or `holders`, with where each was."""
    out = {k: d[k] for k in SCENE_SECTIONS if k in d}
    where: dict[str, str] = {}
    places = [(prefix, d)]
    if "scene" in d:
        skp = _k(prefix, "scene")
        st = ctx.table(skp, d["scene"])
        ctx.keys(skp, st, GLOBAL_KEYS)
        places.append((skp, st))
    places.extend(holders)
    for key in GLOBAL_KEYS:
        for place, table in places:
            if key in table:
                kp = _k(place, key)
                if key in where:
                    ctx.fail(kp, table[key], f"given twice: also as {where[key]}")
                out[key] = table[key]
                where[key] = kp
    return out, where


def _scene(ctx: _Ctx, sd: dict, prefix: str, where: dict[str, str]) -> Scene:
    s = Scene()
    camera = _camera(ctx, _k(prefix, "camera"), sd["camera"]) if "camera" in sd else s.camera
    shading = _shading(ctx, _k(prefix, "shading"), sd["shading"]) if "shading" in sd else s.shading
    light_model = (
        _light_model(ctx, _k(prefix, "light_model"), sd["light_model"])
        if "light_model" in sd
        else s.light_model
    )
    lights = _lights(ctx, _k(prefix, "lights"), sd["lights"]) if "lights" in sd else s.lights
    if "objects" not in sd:
        ctx.fail(_k(prefix, "objects"), MISSING, "missing: a scene needs at least one [[objects]]")
    objects = _objects(ctx, _k(prefix, "objects"), sd["objects"])
    fog = _fog(ctx, _k(prefix, "fog"), sd["fog"]) if "fog" in sd else None

    def kp(key: str) -> str:
        return where.get(key, _k(prefix, key))

    background = (
        ctx.color(kp("background"), sd["background"], 0.0, 1.0, gl="glClearColor")
        if "background" in sd
        else s.background
    )
    lighting = ctx.boolean(kp("lighting"), sd["lighting"]) if "lighting" in sd else s.lighting
    lecture_form = (
        frozenset(ctx.names(kp("lecture_form"), sd["lecture_form"], tuple(ERRATA)))
        if "lecture_form" in sd
        else s.lecture_form
    )
    return Scene(
        camera=camera,
        shading=shading,
        light_model=light_model,
        lights=lights,
        objects=objects,
        fog=fog,
        background=background,
        lighting=lighting,
        lecture_form=lecture_form,
    )


def parse_scene(data: Any, source: str = "<embedded>", base_dir: str | Path | None = None) -> Scene:
    """A Scene from a dict in the lesson file's scene schema (the scene sections and
    background / lighting / lecture_form at the top level or in [scene]), validated like a
    lesson. Relative .obj paths are resolved against `base_dir` (default: the working
    directory)."""
    ctx = _Ctx(source, Path(base_dir) if base_dir is not None else Path.cwd())
    d = ctx.table("", data)
    ctx.keys("", d, SCENE_KEYS)
    sd, where = _scene_data(ctx, d, "")
    return _scene(ctx, sd, "", where)


# --- exercises ----------------------------------------------------------------------------


def _merge_table(base: dict, over: dict) -> dict:
    out = dict(base)
    for key, value in over.items():
        if value is False and key in OPTIONAL_TABLES:
            out.pop(key, None)
        elif isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge_table(out[key], value)
        else:
            out[key] = value
    return out


def _merge_entries(kind: str, base: list | tuple, over: list | tuple) -> list:
    out = list(base)
    for i, item in enumerate(over):
        if i >= len(out):
            out.append(item)
        elif not (isinstance(item, dict) and isinstance(out[i], dict)):
            out[i] = item
        elif (
            kind == "lights"
            and "type" in item
            and item["type"] != out[i].get("type", "directional")
        ):
            out[i] = item
        else:
            old = out[i]
            if kind == "objects" and "mesh" in item and item["mesh"] != old.get("mesh"):
                old = {k: x for k, x in old.items() if k != "mesh_params"}
            out[i] = _merge_table(old, item)
    return out


def _merge_scene(base: dict, over: dict) -> dict:
    out = dict(base)
    for key, value in over.items():
        if value is False and key in OPTIONAL_TABLES:
            out.pop(key, None)
        elif (
            key in ("lights", "objects")
            and isinstance(value, list | tuple)
            and isinstance(out.get(key), list | tuple)
        ):
            out[key] = _merge_entries(key, out[key], value)
        elif isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _merge_table(out[key], value)
        else:
            out[key] = value
    return out


def _override_scene(
    ctx: _Ctx, kp: str, t: dict, base: dict, base_where: dict[str, str]
) -> Scene:
    """The lesson's scene data `base` with the partial scene in table `t` (at key path
    `kp`) merged in, validated: an exercise's target and each [[variants]] entry."""
    over, over_where = _scene_data(ctx, t, kp)
    merged = _merge_scene(base, over)
    where = {**base_where, **over_where}
    return _scene(ctx, merged, kp, where)


def _texts(ctx: _Ctx, kp: str, t: dict) -> dict[str, Any]:
    """An exercise's title, task, hints and explanation (title and task required)."""
    out: dict[str, Any] = {}
    for key in ("title", "task"):
        if key not in t:
            ctx.fail(_k(kp, key), MISSING, f"missing: every exercise needs a {key}")
    for key in ("title", "title_en", "task", "task_en", "explanation", "explanation_en"):
        if key in t:
            out[key] = ctx.string(_k(kp, key), t[key])
    for key in ("title", "task"):
        if not out[key].strip():
            ctx.fail(_k(kp, key), out[key], "must not be empty")
    for key in ("hints", "hints_en"):
        if key in t:
            items = ctx.array(_k(kp, key), t[key], "an array of strings (one hint each, "
                              "shown one at a time)")
            out[key] = tuple(ctx.string(_i(_k(kp, key), j), x) for j, x in enumerate(items))
    if "hints_en" in out and len(out["hints_en"]) != len(out.get("hints", ())):
        ctx.fail(_k(kp, "hints_en"), MISSING, f"{len(out['hints_en'])} English hints for "
                 f"{len(out.get('hints', ()))} Basque ones: give each hint in both")
    return out


def _exercise_base(ctx: _Ctx, kp: str, t: dict, base: dict, base_where: dict[str, str],
                   variants: list) -> tuple[dict, dict[str, str], Scene]:
    """The scene data an exercise is about: the lesson's, or variant k's (`variant = k`),
    with its `scene = {...}` merged in; and that scene."""
    data, where = base, base_where
    if "variant" in t:
        vk = _k(kp, "variant")
        k = ctx.integer(vk, t["variant"])
        if not 0 <= k < len(variants):
            ctx.fail(vk, t["variant"], f"no such variant: the lesson has {len(variants)} "
                     f"(0..{len(variants) - 1})" if variants else "the lesson has no [[variants]]")
        over, over_where = _scene_data(ctx, variants[k], _i("variants", k))
        data, where = _merge_scene(base, over), {**base_where, **over_where}
    skp = _k(kp, "scene")
    if "scene" in t:
        st = ctx.table(skp, t["scene"], "a table of scene sections (a partial scene)")
        ctx.keys(skp, st, SCENE_KEYS)
        over, over_where = _scene_data(ctx, st, skp)
        data, where = _merge_scene(data, over), {**where, **over_where}
    return data, where, _scene(ctx, data, skp if "scene" in t else kp, where)


def _solution(ctx: _Ctx, kp: str, v: Any) -> tuple[exm.Step, ...]:
    items = ctx.array(kp, v, "an array of tables {key, value, step} or {key, value, wrong}")
    if not items:
        ctx.fail(kp, v, "needs at least one {key, value, ...} edit")
    out = []
    for j, item in enumerate(items):
        ikp = _i(kp, j)
        t = ctx.table(ikp, item, "a table {key, value, step} or {key, value, wrong}")
        ctx.keys(ikp, t, ("key", "value", "step", "wrong", "close"))
        for key in ("key", "value"):
            if key not in t:
                ctx.fail(_k(ikp, key), MISSING, "missing: each edit needs a key and a value")
        key = ctx.string(_k(ikp, "key"), t["key"])
        if not exm.KEY_PATH.fullmatch(key):
            ctx.fail(_k(ikp, "key"), key, "not a key path; write it as `argitasuna sweep "
                     "--set` does, e.g. objects[0].material.shininess")
        value = t["value"]
        numeric = (isinstance(value, int | float) and not isinstance(value, bool)) or (
            isinstance(value, list) and value and all(
                isinstance(x, int | float) and not isinstance(x, bool) for x in value))
        step, wrong = None, ()
        if "step" in t:
            if not numeric:
                ctx.fail(_k(ikp, "step"), t["step"], "only a number (or an array of numbers) "
                         "has a step; give wrong = [...] for another value")
            step = ctx.ranged(_k(ikp, "step"), t["step"], 0, lo_open=True)
        if "wrong" in t:
            wrong = tuple(ctx.array(_k(ikp, "wrong"), t["wrong"], "an array of values"))
        if step is None and not wrong:
            ctx.fail(ikp, MISSING, "needs step = (the nearest wrong answer is value +- step) "
                     "or wrong = [...] (values that must not pass)")
        close = None
        if "close" in t:
            if step is None:
                ctx.fail(_k(ikp, "close"), t["close"], "close goes with step")
            close = ctx.ranged(_k(ikp, "close"), t["close"], 0, step, hi_open=True)
        out.append(exm.Step(key, value, step, wrong, close))
    return tuple(out)


def _pixel(ctx: _Ctx, kp: str, v: Any, size: tuple[int, int]) -> tuple[int, int]:
    items = ctx.array(kp, v, "[x, y] (column, row from the top)")
    if len(items) != 2:
        ctx.fail(kp, v, f"must be [x, y] (column, row from the top), not {len(items)} numbers")
    x, y = (ctx.integer(_i(kp, j), c) for j, c in enumerate(items))
    if not (0 <= x < size[0] and 0 <= y < size[1]):
        ctx.fail(kp, v, f"outside the lesson's {size[0]}x{size[1]} image (x in 0..{size[0] - 1}"
                 f", y in 0..{size[1] - 1}, row 0 at the top)")
    return x, y


def _givens(ctx: _Ctx, kp: str, v: Any, source: str) -> list[exm.Given]:
    name_key = "quantity" if source == "record" else "key"
    items = ctx.array(kp, v, f"an array of {name_key}s or {{{name_key}, symbol}} tables")
    out = []
    for j, item in enumerate(items):
        ikp = _i(kp, j)
        symbol = None
        if isinstance(item, dict):
            t = ctx.table(ikp, item)
            ctx.keys(ikp, t, (name_key, "symbol"))
            if name_key not in t:
                ctx.fail(_k(ikp, name_key), MISSING, f"missing: a given needs its {name_key}")
            name = ctx.string(_k(ikp, name_key), t[name_key])
            if "symbol" in t:
                symbol = ctx.string(_k(ikp, "symbol"), t["symbol"])
            nkp = _k(ikp, name_key)
        else:
            name, nkp = ctx.string(ikp, item), ikp
        if source == "record":
            try:
                q = exm.parse_quantity(name)
            except exm.QuantityError as e:
                ctx.fail(nkp, name, str(e).split(": ", 1)[1])
            symbol = symbol or q.symbol
        elif not exm.KEY_PATH.fullmatch(name):
            ctx.fail(nkp, name, "not a key path of the scene, e.g. fog.density or "
                     "objects[1].material.ambient")
        out.append(exm.Given(name, source, symbol or exm.key_symbol(name)))
    return out


def _options(ctx: _Ctx, kp: str, v: Any) -> tuple[exm.Option, ...]:
    items = ctx.array(kp, v, "an array of tables {label, label_en, correct, explanation, ...}")
    if len(items) < 2:
        ctx.fail(kp, MISSING, f"{len(items)} option(s): a choice needs at least two")
    out = []
    for j, item in enumerate(items):
        okp = _i(kp, j)
        t = ctx.table(okp, item, "a table {label, label_en, correct, explanation, ...}")
        ctx.keys(okp, t, OPTION_KEYS)
        for key in ("label", "explanation"):
            if key not in t:
                ctx.fail(_k(okp, key), MISSING, f"missing: every option needs a {key} (a wrong "
                         "option says why it is wrong)")
        texts = {key: ctx.string(_k(okp, key), t[key]) for key in OPTION_KEYS
                 if key in t and key != "correct"}
        correct = ctx.boolean(_k(okp, "correct"), t["correct"]) if "correct" in t else False
        out.append(exm.Option(correct=correct, **texts))
    if not any(o.correct for o in out):
        ctx.fail(kp, MISSING, "no option has correct = true")
    return tuple(out)


def _exercise(ctx: _Ctx, kp: str, v: Any, number: int, base: dict, base_where: dict[str, str],
              variants: list, size: tuple[int, int]) -> Exercise:
    t = ctx.table(kp, v, 'a table {kind, title, task, ...} ([[exercises]])')
    if "kind" not in t:
        ctx.fail(_k(kp, "kind"), MISSING, f"missing: {_quoted(exm.KINDS)}")
    kind = ctx.choice(_k(kp, "kind"), t["kind"], exm.KINDS)
    for other, keys in EXERCISE_KEYS.items():
        for key in keys:
            if key in t and key not in EXERCISE_KEYS[kind]:
                ctx.fail(_k(kp, key), t[key], f"{key} belongs to a {other} exercise, not to a "
                         f"{kind} one (keys of a {kind}: {', '.join(EXERCISE_KEYS[kind])})")
    ctx.keys(kp, t, ("kind", *EXERCISE_TEXT_KEYS, "variant", "scene", *EXERCISE_KEYS[kind]))
    common = _texts(ctx, kp, t)
    _, _, scene = _exercise_base(ctx, kp, t, base, base_where, variants)
    common.update(kind=kind, number=number, scene=scene, size=size)
    if kind == "match":
        if "target_image" in t and "target" in t:
            ctx.fail(_k(kp, "target"), MISSING, "give target_image or target, not both")
        if "target_image" not in t and "target" not in t:
            ctx.fail(kp, MISSING, 'a match needs target = {partial scene} or target_image = '
                     '"file.png"')
        changes: dict[str, Any] = {}
        if "tolerance" in t:
            changes["tolerance"] = ctx.ranged(_k(kp, "tolerance"), t["tolerance"], 0, 255,
                                              gl="in 1/255 per channel")
        if "target_image" in t:
            ikp = _k(kp, "target_image")
            changes["target_image"] = ctx.existing_file(ikp, ctx.string(ikp, t["target_image"]),
                                                        "image file")
        else:
            tkp = _k(kp, "target")
            tt = ctx.table(tkp, t["target"], "a table of scene sections (a partial scene)")
            ctx.keys(tkp, tt, SCENE_KEYS)
            changes["target"] = _override_scene(ctx, tkp, tt, base, base_where)
            if "solution" not in t:
                ctx.fail(_k(kp, "solution"), MISSING, "missing: a target scene needs the edits "
                         "that reach it, solution = [{key, value, step}, ...]")
        if "solution" in t:
            changes["solution"] = _solution(ctx, _k(kp, "solution"), t["solution"])
        return exm.MatchExercise(**common, **changes)
    if kind == "predict":
        for key in ("pixel", "quantity", "tolerance"):
            if key not in t:
                ctx.fail(_k(kp, key), MISSING, f"missing: a predict exercise needs {key}")
        qkp = _k(kp, "quantity")
        try:
            quantity = exm.parse_quantity(ctx.string(qkp, t["quantity"]))
        except exm.QuantityError as e:
            ctx.fail(qkp, t["quantity"], str(e).split(": ", 1)[1])
        given = []
        if "given" in t:
            given += _givens(ctx, _k(kp, "given"), t["given"], "record")
        if "given_keys" in t:
            given += _givens(ctx, _k(kp, "given_keys"), t["given_keys"], "scene")
        fragment = ctx.integer(_k(kp, "fragment"), t["fragment"]) if "fragment" in t else -1
        return exm.PredictExercise(
            **common, pixel=_pixel(ctx, _k(kp, "pixel"), t["pixel"], size), quantity=quantity,
            fragment=fragment, given=tuple(given),
            tolerance=ctx.ranged(_k(kp, "tolerance"), t["tolerance"], 0, lo_open=True))
    if "options" not in t:
        ctx.fail(_k(kp, "options"), MISSING, "missing: a choice needs options = [...]")
    return exm.ChooseExercise(**common, options=_options(ctx, _k(kp, "options"), t["options"]))


def _exercises(ctx: _Ctx, v: Any, base: dict, base_where: dict[str, str], variants: list,
               size: tuple[int, int]) -> tuple[Exercise, ...]:
    kp = "exercises"
    items = ctx.array(kp, v, "an array of tables ([[exercises]])")
    return tuple(_exercise(ctx, _i(kp, i), item, i + 1, base, base_where, variants, size)
                 for i, item in enumerate(items))


def _variants(ctx: _Ctx, v: Any, base: dict, base_where: dict[str, str]) -> tuple[Variant, ...]:
    kp = "variants"
    items = ctx.array(kp, v, "an array of tables ([[variants]])")
    if not items:
        ctx.fail(kp, v, "needs at least one [[variants]] entry, or leave the key out")
    out = []
    for i, item in enumerate(items):
        vkp = _i(kp, i)
        t = ctx.table(vkp, item, "a table {label, label_en, scene sections}")
        ctx.keys(vkp, t, VARIANT_KEYS)
        if "label" not in t:
            ctx.fail(_k(vkp, "label"), MISSING, "missing: every variant needs a label")
        label = ctx.string(_k(vkp, "label"), t["label"])
        if not label.strip():
            ctx.fail(_k(vkp, "label"), label, "must not be empty")
        label_en = ctx.string(_k(vkp, "label_en"), t["label_en"]) if "label_en" in t else ""
        part = {key: value for key, value in t.items() if key in SCENE_KEYS}
        scene = _override_scene(ctx, vkp, part, base, base_where)
        out.append(Variant(label=label, label_en=label_en, scene=scene))
    return tuple(out)


# --- lessons ------------------------------------------------------------------------------


def parse_lesson(
    data: dict, source: str, base_dir: str | Path, path: str | Path | None = None
) -> Lesson:
    """A Lesson from the dict tomllib read. `source` names the file in errors (and gives
    the slug), `base_dir` resolves relative paths (.obj meshes, target images); `path`
    is stored as Lesson.path (default: Path(source))."""
    ctx = _Ctx(source, Path(base_dir))
    d = ctx.table("", data)
    ctx.keys("", d, FILE_KEYS)
    if "lesson" not in d:
        ctx.fail(
            "lesson", MISSING, "missing: a lesson file starts with a [lesson] table (title, text)"
        )
    meta = ctx.table("lesson", d["lesson"])
    ctx.keys("lesson", meta, LESSON_KEYS)
    if "title" not in meta:
        ctx.fail("lesson.title", MISSING, "missing: every lesson needs a title")
    title = ctx.string("lesson.title", meta["title"])
    if not title.strip():
        ctx.fail("lesson.title", title, "must not be empty")
    texts = {}
    for key in ("title_en", "text", "text_en"):
        texts[key] = ctx.string(_k("lesson", key), meta[key]) if key in meta else ""
    formula = ctx.names("lesson.formula", meta["formula"], FORMULAS) if "formula" in meta else ()
    panels = ctx.names("lesson.panels", meta["panels"], PANELS) if "panels" in meta else ()
    size = DEFAULT_SIZE
    if "size" in meta:
        v = ctx.array("lesson.size", meta["size"], "[width, height]")
        if len(v) != 2:
            ctx.fail("lesson.size", v, f"must be [width, height], not {len(v)} numbers")
        for j, x in enumerate(v):
            n = ctx.integer(_i("lesson.size", j), x)
            if not 1 <= n <= MAX_SIZE:
                ctx.fail(_i("lesson.size", j), x, f"must be in [1, {MAX_SIZE}] pixels")
        size = (int(v[0]), int(v[1]))
    sd, where = _scene_data(ctx, d, "", (("lesson", meta),))
    scene = _scene(ctx, sd, "", where)
    if "exercise" in d:  # the single table of before: one line saying what it became
        ctx.fail("exercise", MISSING, "the single [exercise] table is now [[exercises]], an "
                 'array: kind = "match", title, task, hints = [...], target = {...}, '
                 "solution = [...] (docs/DESIGN.md, \"Exercises\")")
    variants = _variants(ctx, d["variants"], sd, where) if "variants" in d else ()
    variant_parts = [{key: x for key, x in t.items() if key in SCENE_KEYS}
                     for t in d["variants"]] if variants else []
    exercises = (_exercises(ctx, d["exercises"], sd, where, variant_parts, size)
                 if "exercises" in d else ())
    p = Path(path) if path is not None else Path(source)
    return Lesson(
        path=p,
        slug=Path(source).stem,
        title=title,
        scene=scene,
        formula=formula,
        panels=panels,
        size=size,
        exercises=exercises,
        variants=variants,
        **texts,
    )


__all__ = [
    "DEFAULT_SIZE",
    "FORMULAS",
    "MISSING",
    "PANELS",
    "Lesson",
    "LessonError",
    "Variant",
    "load_lesson",
    "parse_lesson",
    "parse_scene",
    "parse_toml_text",
    "toml_value",
]
