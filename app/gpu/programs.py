"""Features -> a `#define` block -> a moderngl.Program, compiled once per Features.

Each program is one .glsl file in app/gpu/glsl with `#if defined VERTEX_SHADER ...
#elif defined FRAGMENT_SHADER ...` sections. `#include "x.glsl"` lines are replaced by the
file's text (plain text inclusion, recursively), and right after the `#version` line comes
the block generated from the Features fields (`program_key`) plus the stage's symbol:

    #version 330 core
    #define SHADING_GOURAUD 1
    #define SPECULAR_BLINN 1
    #define N_DIRECTIONAL 1
    ...
    #define VERTEX_SHADER 1

so a scene compiles only the terms it uses. `preprocess` resolves the `#if`s the way the
GLSL compiler does, for tests and for showing students the code their scene runs.
"""

from __future__ import annotations

import functools
import re
from collections import OrderedDict
from dataclasses import fields
from pathlib import Path

import moderngl

from ..core import fog, lighting
from ..core.features import Features
from .layout import BINDINGS

GLSL_DIR = Path(__file__).resolve().parent / "glsl"
STAGES = ("VERTEX_SHADER", "FRAGMENT_SHADER")

_INCLUDE = re.compile(r'^\s*#\s*include\s+"([^"]+)"\s*$')


def program_file(features: Features) -> str:
    """Which .glsl file draws a scene with these features."""
    return "lit.glsl" if features.lighting else "unlit.glsl"


def load(name: str, _seen: tuple[str, ...] = ()) -> str:
    """A .glsl file with its #include lines replaced by the included files' text."""
    if name in _seen:
        raise ValueError(f"#include cycle: {' -> '.join((*_seen, name))}")
    lines = []
    for line in (GLSL_DIR / name).read_text(encoding="utf-8").splitlines():
        m = _INCLUDE.match(line)
        if m:
            lines.append(f"// ---- begin {m.group(1)}")
            lines.append(load(m.group(1), (*_seen, name)))
            lines.append(f"// ---- end {m.group(1)}")
        else:
            lines.append(line)
    return "\n".join(lines)


# A frozenset field's elements become PREFIX_ELEMENT symbols.
_SET_PREFIX = {"lecture_form": "LECTURE", "attenuation_terms": "ATTENUATION"}


def all_defines(features: Features) -> dict[str, int]:
    """Every preprocessor symbol a Features value stands for, made from its fields alone
    (so a new field needs no line here): a true bool `two_side` -> TWO_SIDE; an int
    `n_point` -> N_POINT with its value; a str `shading` -> SHADING_PHONG; an optional str
    `fog` -> FOG and FOG_EXP2; a set `lecture_form` -> LECTURE_E1, ...,
    `attenuation_terms` -> ATTENUATION_LINEAR, ... ."""
    d: dict[str, int] = {}
    for f in fields(features):
        value, name = getattr(features, f.name), f.name.upper()
        if isinstance(value, bool):
            if value:
                d[name] = 1
        elif isinstance(value, int):
            d[name] = value
        elif isinstance(value, str):
            if f.default is None:  # optional: the capability, then which one
                d[name] = 1
            d[f"{name}_{value.upper()}"] = 1
        elif isinstance(value, frozenset):
            prefix = _SET_PREFIX.get(f.name, name)
            d.update((f"{prefix}_{element}".upper(), 1) for element in sorted(value))
    return d


@functools.cache
def glsl_symbols() -> frozenset[str]:
    """The identifiers the .glsl files use (in #if lines or in code; comments left out)."""
    words: set[str] = set()
    for path in GLSL_DIR.glob("*.glsl"):
        words.update(_WORD.findall(_COMMENT.sub("", path.read_text(encoding="utf-8"))))
    return frozenset(words)


@functools.lru_cache(maxsize=1024)
def program_key(features: Features) -> tuple[tuple[str, int], ...]:
    """The defines of `features` that some .glsl reads: what changes the compiled text.
    Features values that differ only elsewhere (blending, the lecture's E4: decided on the
    CPU) compile the same program and share one."""
    read = glsl_symbols()
    return tuple((name, value) for name, value in all_defines(features).items() if name in read)


# The guards of the equation, defined in every program from the values the cpu reference
# uses (one place: core/lighting.py and core/fog.py), never written as literals in GLSL.
GUARDS: dict[str, float] = {
    "HALFWAY_EPS": lighting.HALFWAY_EPS,
    "ATTENUATION_FLOOR": lighting.ATTENUATION_FLOOR,
    "NORMAL_FLOOR": lighting.NORMAL_FLOOR,
    "DIRECTION_FLOOR": lighting.DIRECTION_FLOOR,
    "FOG_EXPONENT_CAP": fog._EXPONENT_CAP,  # noqa: SLF001  (fog.py's own cap, shared)
}


def guard_block() -> str:
    """`#define NAME value` for each guard, as a GLSL float literal."""
    return "\n".join(f"#define {name} {float(value)!r}" for name, value in GUARDS.items())


def define_block(features: Features, stage: str) -> str:
    """The generated `#define` lines for one stage."""
    defines = (*program_key(features), (stage, 1))
    return "\n".join([*(f"#define {name} {value}" for name, value in defines), guard_block()])


def stage_source(features: Features, stage: str) -> str:
    """The full text the GLSL compiler gets for one stage of a program."""
    if stage not in STAGES:
        raise ValueError(f"unknown stage {stage!r}")
    text = load(program_file(features))
    first, sep, rest = text.partition("\n")
    if not first.startswith("#version"):
        raise ValueError(f"{program_file(features)} must start with its #version line")
    return f"{first}\n{define_block(features, stage)}\n{rest}"


# How many compiled programs stay cached; a session that walks through light types and
# switches does not keep every one it met. On llvmpipe a program holds its JIT code in this
# process: 0.75 MB each alone, about 1.5 MB in the viewer with its state variants, and a
# compile costs about 8 ms. With 64 the viewer's memory rose by 40 MB over 8 000 frames of
# random edits as the cache filled (benchmarks/soak_viewer.py); a lesson uses one to three.
PROGRAM_CACHE_SIZE = 16


class ProgramCache:
    """One compiled program per program key (`program_key`: the define block, so Features
    values that compile the same text share one), the least recently used released beyond
    PROGRAM_CACHE_SIZE. `compiles` counts the compilations, so a test can check that
    dragging a slider never compiles anything; `on_release(program)` is called before a
    program is released (the renderer drops the vertex arrays made for it)."""

    def __init__(self, ctx: moderngl.Context, on_release=None):
        self.ctx = ctx
        self._programs: OrderedDict[tuple, moderngl.Program] = OrderedDict()
        self._on_release = on_release
        self.compiles = 0
        # The last Features asked for and its key: a renderer asks again with the very same
        # value every frame, and hashing a Features (17 fields) costs more than the draw call.
        self._last: tuple[Features | None, tuple] = (None, ())

    def __len__(self) -> int:
        return len(self._programs)

    def __contains__(self, features: Features) -> bool:
        return program_key(features) in self._programs

    def get(self, features: Features) -> moderngl.Program:
        last, key = self._last
        if features is not last:
            key = program_key(features)
            self._last = (features, key)
        program = self._programs.get(key)
        if program is None:
            program = compile_program(self.ctx, features)
            self._programs[key] = program
            self.compiles += 1
            while len(self._programs) > PROGRAM_CACHE_SIZE:
                self._release(self._programs.popitem(last=False)[1])
        else:
            self._programs.move_to_end(key)
        return program

    def _release(self, program: moderngl.Program) -> None:
        if self._on_release is not None:
            self._on_release(program)
        program.release()

    def release(self) -> None:
        for program in self._programs.values():
            self._release(program)
        self._programs.clear()


def compile_program(ctx: moderngl.Context, features: Features) -> moderngl.Program:
    """Compile and link one program, with its uniform blocks bound to BINDINGS."""
    program = ctx.program(
        vertex_shader=stage_source(features, "VERTEX_SHADER"),
        fragment_shader=stage_source(features, "FRAGMENT_SHADER"),
    )
    for block, binding in BINDINGS.items():
        if block in program:
            program[block].binding = binding
    return program


# --- A small C preprocessor, for reading what a program really contains ---------------------

_DEFINE = re.compile(r"^\s*#\s*define\s+(\w+)(\([^)]*\))?(?:\s+(.*?))?\s*$")
_DIRECTIVE = re.compile(r"^\s*#\s*(if|ifdef|ifndef|elif|else|endif|undef)\b\s*(.*?)\s*$")
_DEFINED = re.compile(r"\bdefined\s*(?:\(\s*(\w+)\s*\)|(\w+))")
_WORD = re.compile(r"\b[A-Za-z_]\w*\b")


def _eval_condition(expr: str, macros: dict[str, str]) -> bool:
    expr = expr.split("//", 1)[0]
    expr = _DEFINED.sub(lambda m: "1" if (m.group(1) or m.group(2)) in macros else "0", expr)
    for _ in range(16):  # expand object-like macros (N_LIGHTS -> (N_DIRECTIONAL + ...))
        new = _WORD.sub(lambda m: f"({macros[m.group(0)]})" if m.group(0) in macros else m.group(0),
                        expr)
        if new == expr:
            break
        expr = new
    expr = _WORD.sub("0", expr)  # undefined identifiers are 0
    expr = expr.replace("&&", " and ").replace("||", " or ")
    expr = re.sub(r"!(?!=)", " not ", expr)
    return bool(eval(expr, {"__builtins__": {}}, {}))  # noqa: S307  (our own GLSL only)


def preprocess(source: str) -> str:
    """`source` with its conditional blocks resolved and its #define lines removed (macros
    are not substituted in code lines): the code a compiler sees."""
    macros: dict[str, str] = {}
    out: list[str] = []
    # each level: (this branch is active, some branch of this #if was taken, parent active)
    stack: list[tuple[bool, bool, bool]] = []
    active = True
    for line in source.splitlines():
        m = _DIRECTIVE.match(line)
        if m:
            kind, arg = m.groups()
            if kind in ("if", "ifdef", "ifndef"):
                if kind == "if":
                    cond = active and _eval_condition(arg, macros)
                else:
                    cond = active and ((arg.split()[0] in macros) == (kind == "ifdef"))
                stack.append((cond, cond, active))
                active = cond
            elif kind == "elif":
                _, taken, parent = stack.pop()
                cond = parent and not taken and _eval_condition(arg, macros)
                stack.append((cond, taken or cond, parent))
                active = cond
            elif kind == "else":
                _, taken, parent = stack.pop()
                cond = parent and not taken
                stack.append((cond, True, parent))
                active = cond
            elif kind == "endif":
                _, _, active = stack.pop()
            elif kind == "undef" and active:
                macros.pop(arg.split()[0], None)
            continue
        if not active:
            continue
        d = _DEFINE.match(line)
        if d:
            macros[d.group(1)] = (d.group(3) or "1").split("//", 1)[0].strip() or "1"
            continue
        out.append(line)
    if stack:
        raise ValueError("unterminated #if")
    return "\n".join(out)


_COMMENT = re.compile(r"//[^\n]*|/\*.*?\*/", re.S)


def strip_comments(source: str) -> str:
    """`source` without comments and blank lines."""
    lines = (line.rstrip() for line in _COMMENT.sub("", source).splitlines())
    return "\n".join(line for line in lines if line)


def preprocessed_source(features: Features, stage: str, comments: bool = False) -> str:
    """What the compiler of one stage sees once the #define block has done its work
    (without the comments, unless asked for)."""
    code = preprocess(stage_source(features, stage))
    return code if comments else strip_comments(code)
