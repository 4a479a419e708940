"""A lesson's exercises: what the student is asked, and what counts as the answer.

Three kinds (lesson files declare them as `[[exercises]]`, app/core/lesson.py parses them):

    match     reach a target picture by editing the scene: `scene` is where the student
              starts, `target` the scene (or `target_image` the picture) to reach, within
              `tolerance` 1/255 per channel away from silhouettes; `solution` the edits
              (KEY=VALUE, the key paths of `argitasuna sweep`) that reach it
    predict   compute a number (or a triple) at `pixel` of `scene`: the record's
              `quantity` there (app/cpu/record.py, the renderer's own record of the pixel),
              within `tolerance` per component. The expected value is read from the record
              when the answer is judged, never written in the lesson
    choose    say which of `options` made the picture of `scene` (each option with its own
              explanation; one or more are right)

Every exercise has a title, a task, staged hints and an explanation, in Basque and English.
Pixels are (x, y) with row 0 at the top, as the inspector and `argitasuna inspect --pixel`;
the record's scanline is in GL's window coordinates (y up): y_s = H - y - 0.5.

This module is data and small parsers only (numpy-free even): judging needs a renderer and
lives in app/analysis/exercises.py.
"""

from __future__ import annotations

import math
import re
import tomllib
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .model import Scene

KINDS: tuple[str, ...] = ("match", "predict", "choose")
LANGS: tuple[str, ...] = ("eu", "en")
DEFAULT_MATCH_TOLERANCE = 3.0  # 1/255; piglit's 3 LSB

# A key path as the lesson files and `argitasuna sweep --set` write it:
# objects[0].material.shininess, lights[1].spot_cutoff, camera.eye[2]
KEY_PATH = re.compile(r"[A-Za-z_][A-Za-z0-9_]*(\[\d+\])*(\.[A-Za-z_][A-Za-z0-9_]*(\[\d+\])*)*")


# --- what the record holds at a pixel --------------------------------------------------------


@dataclass(frozen=True)
class QuantityInfo:
    """One named quantity of the pixel record: `shape` "scalar" or "triple" (three numbers),
    `colour` (a triple in [0, 1]: an 8-bit answer is recognised), the lecture's symbol and a
    few words in each language."""

    shape: str
    symbol: str
    eu: str
    en: str
    colour: bool = False


def _q(shape, symbol, eu, en, colour=False) -> QuantityInfo:
    return QuantityInfo(shape, symbol, eu, en, colour)


# `light.X` is written `light[j].X` (GL_LIGHTj, the record's own index).
QUANTITIES: dict[str, QuantityInfo] = {
    "rgb": _q("triple", "c", "pixelaren kolorea (nahasketaren ondoren)",
              "the pixel's colour (after blending)", True),
    "color": _q("triple", "c_p", "zatiaren kolorea, lanbroaren eta nahasketaren aurretik",
                "the fragment's colour, before fog and blending", True),
    "lighting.n": _q("triple", "n", "normal unitarioa", "the unit normal"),
    "lighting.v": _q("triple", "v", "ikuslearen bektorea", "the viewer vector"),
    "lighting.a_glob": _q("triple", "a_glob ⊗ m_amb", "ingurune argi orokorraren terminoa",
                          "the global ambient term", True),
    "lighting.m_emi": _q("triple", "m_emi", "igorpena", "the emission", True),
    "lighting.total": _q("triple", "i_tot", "argi osoa, mugatu aurretik",
                         "the whole light, before clamping", True),
    "lighting.color": _q("triple", "i_tot", "argi osoa, [0, 1] tartera mugatuta",
                         "the whole light, clamped to [0, 1]", True),
    "light.l": _q("triple", "l", "argiaren bektorea", "the light vector"),
    "light.h": _q("triple", "h", "erdibideko bektorea", "the halfway vector"),
    "light.r": _q("triple", "r", "islatutako bektorea", "the reflected vector"),
    "light.distance": _q("scalar", "‖s_pos − p‖", "argiaren eta puntuaren arteko distantzia",
                         "the distance from the light to the point"),
    "light.d": _q("scalar", "d", "ahuldura", "the attenuation"),
    "light.spot_cos": _q("scalar", "−l·s_dir", "fokuaren ardatzarekiko kosinua",
                         "the cosine to the spot's axis"),
    "light.c_spot": _q("scalar", "c_spot", "fokuaren faktorea", "the spotlight factor"),
    "light.n_dot_l": _q("scalar", "n·l", "n·l", "n·l"),
    "light.spec_dot": _q("scalar", "n·h", "ispilu-islaren biderkadura (n·h edo r·v)",
                         "the specular dot (n·h or r·v)"),
    "light.i_amb": _q("triple", "i_amb", "ingurune argia", "the ambient term", True),
    "light.i_diff": _q("triple", "i_diff", "isla barreiatua", "the diffuse term", True),
    "light.i_spec": _q("triple", "i_spec", "ispilu-isla", "the specular term", True),
    "light.total": _q("triple", "c_spot d (i_amb + i_diff + i_spec)", "argi honen ekarpena",
                      "this light's share", True),
    "fog.z": _q("scalar", "z", "ikuspuntuarekiko distantzia", "the distance from the eye"),
    "fog.f": _q("scalar", "f", "lanbroaren faktorea", "the fog factor"),
    "fog.phi": _q("scalar", "φ", "apunteen φ", "the lecture's φ"),
    "fog.after": _q("triple", "c'_p", "kolorea lanbroaren ondoren", "the colour after fog",
                    True),
    "blend.src": _q("triple", "(R_s, G_s, B_s)", "iturriaren kolorea", "the source colour",
                    True),
    "blend.dst": _q("triple", "(R_d, G_d, B_d)", "xede kolorea", "the destination colour",
                    True),
    "blend.sigma": _q("triple", "σ", "iturriko nahasmen-faktoreak", "the source factors"),
    "blend.delta": _q("triple", "δ", "xedeko nahasmen-faktoreak", "the destination factors"),
    "blend.result": _q("triple", "σ S + δ D", "nahasketaren emaitza", "the blended colour",
                       True),
}
_SCAN_TRIPLES = {"I1": "I_1", "I2": "I_2", "I3": "I_3", "Ia": "I_a", "Ib": "I_b",
                 "Ip": "I_p", "dI": "ΔI"}
_SCAN_SCALARS = {"x1": "x_1", "x2": "x_2", "x3": "x_3", "y1": "y_1", "y2": "y_2", "y3": "y_3",
                 "ys": "y_s", "xa": "x_a", "xb": "x_b", "xp": "x_p"}
for _k, _s in _SCAN_TRIPLES.items():  # I under Gouraud (colours), N under Phong (normals)
    QUANTITIES[f"scanline.{_k}"] = _q("triple", _s, f"ekorketa-lerroaren {_s}",
                                      f"the scanline's {_s}", True)
for _k, _s in _SCAN_SCALARS.items():
    QUANTITIES[f"scanline.{_k}"] = _q("scalar", _s, f"ekorketa-lerroaren {_s}",
                                      f"the scanline's {_s}")
del _k, _s

COMPONENTS = {"r": 0, "g": 1, "b": 2, "x": 0, "y": 1, "z": 2}


@dataclass(frozen=True)
class QuantityRef:
    """A quantity as a lesson names it: `text` as written, `base` its QUANTITIES key, `light`
    the GL_LIGHT index (light.* only), `component` 0..2 or None, `length` (the norm)."""

    text: str
    base: str
    light: int | None = None
    component: int | None = None
    length: bool = False

    @property
    def info(self) -> QuantityInfo:
        return QUANTITIES[self.base]

    @property
    def shape(self) -> str:
        return "scalar" if self.component is not None or self.length else self.info.shape

    @property
    def colour(self) -> bool:
        return self.info.colour and self.shape == "triple"

    @property
    def symbol(self) -> str:
        s = self.info.symbol
        if self.light:  # GL_LIGHT0, the usual one, goes unnamed
            s = f"{s} (GL_LIGHT{self.light})"
        if self.length:
            return f"‖{s}‖"
        if self.component is not None:
            return f"{s}.{'rgb'[self.component] if self.info.colour else 'xyz'[self.component]}"
        return s


class QuantityError(ValueError):
    """A name that is not a quantity of the record (the message says what is known)."""


def parse_quantity(text: str) -> QuantityRef:
    """'light[0].c_spot', 'scanline.Ip', 'scanline.Ip.r', 'lighting.n.length', 'fog.f' ->
    QuantityRef; QuantityError naming the known ones otherwise."""
    def base_of(head: str) -> tuple[str, int | None]:
        m = re.fullmatch(r"light\[(\d+)\]\.(\w+)", head)
        if m:
            return f"light.{m.group(2)}", int(m.group(1))
        if head.startswith("light."):
            raise QuantityError(f"{text!r}: name the light, e.g. light[0].{head[6:]}")
        return head, None

    whole = text.strip()
    suffix_component = suffix_length = None
    base, light = base_of(whole)
    if base not in QUANTITIES and "." in whole:  # a component or the length of a triple
        head, _, last = whole.rpartition(".")
        if last in COMPONENTS or last == "length":
            base, light = base_of(head)
            if last == "length":
                suffix_length = True
            else:
                suffix_component = COMPONENTS[last]
    if base not in QUANTITIES:
        known = sorted(k.replace("light.", "light[j].") for k in QUANTITIES)
        raise QuantityError(f"{text!r}: not a quantity of the pixel record; known: "
                            + ", ".join(known) + " (a triple may end in .r/.g/.b, .x/.y/.z "
                            "or .length)")
    info = QUANTITIES[base]
    if (suffix_component is not None or suffix_length) and info.shape != "triple":
        raise QuantityError(f"{text!r}: {base} is one number; only a triple has components")
    return QuantityRef(whole, base, light, suffix_component, bool(suffix_length))


# The lecture's symbol for a scene value a task gives (given_keys), by its last key and the
# section it is in; anything else shows its key path.
_KEY_SYMBOLS = {
    ("light_model", "ambient"): "a_glob",
    ("lights", "ambient"): "s_amb", ("lights", "diffuse"): "s_diff",
    ("lights", "specular"): "s_spec", ("lights", "position"): "s_pos",
    ("lights", "direction"): "l", ("lights", "spot_direction"): "s_dir",
    ("lights", "spot_exponent"): "s_exp", ("lights", "spot_cutoff"): "cutoff",
    ("lights", "constant_attenuation"): "s_c", ("lights", "linear_attenuation"): "s_l",
    ("lights", "quadratic_attenuation"): "s_q",
    ("material", "ambient"): "m_amb", ("material", "diffuse"): "m_diff",
    ("material", "specular"): "m_spec", ("material", "emission"): "m_emi",
    ("material", "shininess"): "m",
    ("fog", "density"): "λ", ("fog", "start"): "z_0", ("fog", "end"): "z_1",
    ("fog", "color"): "c_fog",
}


def key_symbol(key: str) -> str:
    """'lights[0].spot_exponent' -> 's_exp'; 'objects[1].material.ambient' -> 'm_amb'."""
    names = [re.sub(r"\[\d+\]", "", p) for p in key.split(".")]
    leaf = names[-1]
    for section in reversed(names[:-1]):
        if (section, leaf) in _KEY_SYMBOLS:
            return _KEY_SYMBOLS[(section, leaf)]
    return key


# --- answers and --set values -----------------------------------------------------------------


class AnswerError(ValueError):
    """An answer that cannot be read (one line)."""


_NUMBER = re.compile(r"[+-]?(\d+(\.\d*)?|\.\d+)([eE][+-]?\d+)?")


def parse_numbers(text: str, count: int) -> tuple[float, ...]:
    """A number, or r,g,b: `count` numbers separated by commas or spaces, brackets allowed
    ("0.2, 0.5, 0.8", "(0.2 0.5 0.8)"). AnswerError saying what was expected otherwise."""
    t = text.strip().strip("()[]").replace(";", ",")
    items = [x for x in re.split(r"[,\s]+", t) if x]
    what = "a number" if count == 1 else f"{count} numbers (r, g, b or x, y, z)"
    if not items:
        raise AnswerError(f"{text!r}: expected {what}")
    for x in items:
        if not _NUMBER.fullmatch(x):
            raise AnswerError(f"{text!r}: {x!r} is not a number; expected {what} "
                              "(decimals with a point: 0.25)")
    if len(items) != count:
        hint = " (decimals with a point, 0.25, not 0,25)" if len(items) == 2 * count else ""
        raise AnswerError(f"{text!r}: {len(items)} numbers; expected {what}{hint}")
    values = tuple(float(x) for x in items)
    if not all(math.isfinite(v) for v in values):
        raise AnswerError(f"{text!r}: the numbers must be finite")
    return values


def parse_assignment(text: str) -> tuple[str, Any]:
    """'KEY=VALUE' (a --set of `argitasuna exercise`): the key path as written and the value
    read as TOML (0.25, [0.2, 0.5, 0.8], true, "phong"), a bare word as a string (phong,
    ONE_MINUS_DST_COLOR). AnswerError on a missing '=' or a bad key path."""
    key, eq, value = text.partition("=")
    key = key.strip()
    if not eq or not key:
        raise AnswerError(f"--set {text}: expected KEY=VALUE, e.g. "
                          "objects[0].material.shininess=40 or shading.model=phong")
    if not KEY_PATH.fullmatch(key):
        raise AnswerError(f"--set {text}: {key!r} is not a key path; write it as in the lesson "
                          "file, e.g. lights[0].spot_cutoff or objects[1].blend.src")
    v = value.strip()
    if not v:
        raise AnswerError(f"--set {text}: no value after '='")
    try:
        parsed = tomllib.loads(f"v = {v}")["v"]
    except tomllib.TOMLDecodeError:
        if re.fullmatch(r"[A-Za-z_][A-Za-z0-9_]*", v):
            parsed = v
        else:
            raise AnswerError(f"--set {text}: {v!r} is not a value (a number, [a, b, c], "
                              "true/false or a word)") from None
    if isinstance(parsed, float) and not math.isfinite(parsed):
        raise AnswerError(f"--set {text}: the value must be finite")
    return key, parsed


def value_text(v: Any) -> str:
    """A --set value as it is typed back: 0.25, [0.2, 0.5, 0.8], true, phong."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, float):
        return repr(v)
    if isinstance(v, list | tuple):
        return "[" + ", ".join(value_text(x) for x in v) + "]"
    return str(v)


# --- the exercises --------------------------------------------------------------------------


@dataclass(frozen=True)
class Step:
    """One edit of a match exercise's solution: `value` at key path `key` of the start scene.
    A number (or an array of numbers) is wrong when moved by `step` (each component on its
    own: the nearest wrong answer) and still right when moved by `close` (an honest estimate;
    default step / 5, 0 where only the exact value is meant, e.g. a whole number of
    degrees); another value is wrong as each of `wrong`."""

    key: str
    value: Any
    step: float | None = None
    wrong: tuple = ()
    close: float | None = None

    @property
    def closeness(self) -> float:
        if self.close is not None:
            return self.close
        return self.step / 5 if self.step else 0.0

    @property
    def set_text(self) -> str:
        return f"{self.key}={value_text(self.value)}"


@dataclass(frozen=True)
class Option:
    """One answer of a choose exercise and why it is (or is not) what made the picture."""

    label: str
    label_en: str = ""
    correct: bool = False
    explanation: str = ""
    explanation_en: str = ""

    def text(self, lang: str) -> str:
        return (self.label_en or self.label) if lang == "en" else self.label

    def why(self, lang: str) -> str:
        return (self.explanation_en or self.explanation) if lang == "en" else self.explanation


@dataclass(frozen=True)
class Given:
    """A value the task gives the student: a record quantity at the exercise's pixel
    (`source` "record") or a value of the scene at a key path ("scene"), shown as
    `symbol` = value when the task is shown."""

    name: str
    source: str
    symbol: str


@dataclass(frozen=True, kw_only=True)
class Exercise:
    """What every kind has. `number` is 1 for the lesson's first exercise; `scene` is the
    one it is about (match: the start; predict: the one whose pixel is asked; choose: the
    picture), rendered at `size` (the lesson's)."""

    kind: str
    number: int
    title: str
    title_en: str = ""
    task: str = ""
    task_en: str = ""
    hints: tuple[str, ...] = ()
    hints_en: tuple[str, ...] = ()
    explanation: str = ""
    explanation_en: str = ""
    scene: Scene = field(default_factory=Scene)
    size: tuple[int, int] = (512, 512)

    def text(self, name: str, lang: str) -> str:
        """title, task or explanation in `lang` (English falling back to Basque)."""
        eu, en = getattr(self, name), getattr(self, f"{name}_en")
        return (en or eu) if lang == "en" else eu

    def hint_list(self, lang: str) -> tuple[str, ...]:
        return (self.hints_en or self.hints) if lang == "en" else self.hints


@dataclass(frozen=True, kw_only=True)
class MatchExercise(Exercise):
    target: Scene | None = None
    target_image: Path | None = None
    tolerance: float = DEFAULT_MATCH_TOLERANCE
    solution: tuple[Step, ...] = ()


@dataclass(frozen=True, kw_only=True)
class PredictExercise(Exercise):
    pixel: tuple[int, int] = (0, 0)
    quantity: QuantityRef = field(default_factory=lambda: parse_quantity("rgb"))
    fragment: int = -1  # which fragment at the pixel, in write order (-1: the one shown)
    tolerance: float = 0.01
    given: tuple[Given, ...] = ()


@dataclass(frozen=True, kw_only=True)
class ChooseExercise(Exercise):
    options: tuple[Option, ...] = ()

    @property
    def right(self) -> tuple[int, ...]:
        """The right options' numbers (1 for the first)."""
        return tuple(k + 1 for k, o in enumerate(self.options) if o.correct)


__all__ = [
    "KINDS",
    "QUANTITIES",
    "AnswerError",
    "ChooseExercise",
    "Exercise",
    "Given",
    "MatchExercise",
    "Option",
    "PredictExercise",
    "QuantityError",
    "QuantityRef",
    "Step",
    "parse_assignment",
    "parse_numbers",
    "key_symbol",
    "parse_quantity",
    "value_text",
]
