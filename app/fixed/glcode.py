"""The legacy OpenGL calls that draw a Scene: one list, executed by the fixed renderer and
printed as C for the viewer's GL code panel, so the two cannot drift apart.

`build_calls(scene, size)` turns a Scene into a list of `Call`s. Each call says whether it is
*run* (the renderer executes it on Mesa) and whether it is *shown* (printed by `gl_calls`).
Most are both. A few are one or the other:

- shown only: gluPerspective, gluLookAt, glTranslatef / glRotatef / glScalef, comments; what a
  student types. The renderer loads the same matrices with glLoadMatrixd (run only), so it
  needs no GLU and the matrices are exactly `app.core.spaces`'.
- run only: state equal to GL's default (every light parameter, the material of every object)
  and resets that make each frame independent of the one before. The text keeps to what
  differs from GL's defaults, plus what the lecture's slides always show (glShadeModel,
  glEnable(GL_LIGHTING), GL_POSITION, glEnable(GL_DEPTH_TEST), glFog's mode, ...).

This module needs no OpenGL: enums are kept by name (`E("GL_LIGHT0")`).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np

from ..core import spaces
from ..core.mesh import build_mesh
from ..core.model import (
    GL_PARAMETERS,
    MAX_LIGHTS,
    NO_CONE,
    Light,
    Material,
    Object,
    Scene,
    default_light,
)


class E(str):
    """A GL enum, by name; several joined with '|' make a bitfield."""


class Raw(str):
    """An argument printed verbatim (e.g. `(GLdouble)width / height`)."""


@dataclass(frozen=True)
class MeshRef:
    """The geometry of one draw call: the renderer builds it with `build_mesh`."""

    name: str
    params: tuple = ()
    smooth: bool = True

    @property
    def label(self) -> str:
        p = "_".join(f"{v}" for _, v in sorted(self.params) if not isinstance(v, bool))
        base = self.name.rsplit("/", 1)[-1].split(".")[0]
        faceted = not self.smooth or dict(self.params).get("smooth") is False  # face normals
        return "_".join(x for x in (base, p, "faceted" if faceted else "") if x)


@functools.lru_cache(maxsize=128)
def _triangle_count(ref: MeshRef) -> int:
    return len(build_mesh(ref.name, ref.params, smooth=ref.smooth).triangles)


@dataclass(frozen=True)
class Call:
    name: str  # the GL function, or "//" for a comment line
    args: tuple = ()
    run: bool = True
    shown: bool = True


@dataclass
class CallList:
    calls: list[Call] = field(default_factory=list)
    info: dict = field(default_factory=dict)  # goes into Frame.info

    def add(self, name: str, *args, run: bool = True, shown: bool = True) -> None:
        self.calls.append(Call(name, tuple(args), run=run, shown=shown))

    def comment(self, text: str) -> None:
        self.calls.append(Call("//", (text,), run=False, shown=True))

    def note(self, key: str, value) -> None:
        self.info[key] = value

    def note_append(self, key: str, value) -> None:
        self.info.setdefault(key, [])
        if value not in self.info[key]:
            self.info[key].append(value)


# --- GL's state, as far as the text needs it: show a call only when it changes something ---

_LIGHT_PARAMS = ("GL_AMBIENT", "GL_DIFFUSE", "GL_SPECULAR")
_MATERIAL_PARAMS = ("GL_AMBIENT", "GL_DIFFUSE", "GL_SPECULAR", "GL_EMISSION")
_COLOR_MATERIAL_MODES = {
    "ambient": ("GL_AMBIENT",),
    "diffuse": ("GL_DIFFUSE",),
    "specular": ("GL_SPECULAR",),
    "emission": ("GL_EMISSION",),
    "ambient_and_diffuse": ("GL_AMBIENT", "GL_DIFFUSE"),
}
_SHADE_MODELS = {"flat": "GL_FLAT", "gouraud": "GL_SMOOTH", "phong": "GL_SMOOTH"}  # Phong: Gouraud
_FACES = {"front": ("GL_FRONT",), "back": ("GL_BACK",), "front_and_back": ("GL_FRONT", "GL_BACK")}


def _gl_defaults() -> dict:
    d: dict = {
        "GL_LIGHTING": False, "GL_DEPTH_TEST": False, "GL_BLEND": False, "GL_FOG": False,
        "GL_NORMALIZE": False, "GL_COLOR_MATERIAL": False, "glDepthMask": True,
        "glBlendFunc": ("GL_ONE", "GL_ZERO"), "glColor": (1.0, 1.0, 1.0, 1.0),
        "glClearColor": (0.0, 0.0, 0.0, 0.0), "glShadeModel": "GL_SMOOTH",
        "glColorMaterial": ("GL_FRONT_AND_BACK", "GL_AMBIENT_AND_DIFFUSE"),
        "GL_LIGHT_MODEL_AMBIENT": (0.2, 0.2, 0.2, 1.0), "GL_LIGHT_MODEL_LOCAL_VIEWER": False,
        "GL_LIGHT_MODEL_TWO_SIDE": False, "GL_LIGHT_MODEL_COLOR_CONTROL": "GL_SINGLE_COLOR",
    }  # fmt: skip
    for i in range(MAX_LIGHTS):
        light = default_light(i)
        d[f"GL_LIGHT{i}"] = False
        d[f"GL_LIGHT{i}", "GL_AMBIENT"] = light.ambient
        d[f"GL_LIGHT{i}", "GL_DIFFUSE"] = light.diffuse
        d[f"GL_LIGHT{i}", "GL_SPECULAR"] = light.specular
        d[f"GL_LIGHT{i}", "GL_POSITION"] = (0.0, 0.0, 1.0, 0.0)
        d[f"GL_LIGHT{i}", "GL_SPOT_DIRECTION"] = (0.0, 0.0, -1.0)
        d[f"GL_LIGHT{i}", "GL_SPOT_EXPONENT"] = 0.0
        d[f"GL_LIGHT{i}", "GL_SPOT_CUTOFF"] = NO_CONE
        d[f"GL_LIGHT{i}", "GL_CONSTANT_ATTENUATION"] = 1.0
        d[f"GL_LIGHT{i}", "GL_LINEAR_ATTENUATION"] = 0.0
        d[f"GL_LIGHT{i}", "GL_QUADRATIC_ATTENUATION"] = 0.0
    m = Material()
    for face in ("GL_FRONT", "GL_BACK"):
        d[face, "GL_AMBIENT"] = m.ambient
        d[face, "GL_DIFFUSE"] = m.diffuse
        d[face, "GL_SPECULAR"] = m.specular
        d[face, "GL_EMISSION"] = m.emission
        d[face, "GL_SHININESS"] = m.shininess
    return d


class _State:
    def __init__(self) -> None:
        self.values = _gl_defaults()

    def changes(self, key, value) -> bool:
        """True when setting `key` to `value` changes GL's state; remembers the value."""
        changed = self.values.get(key) != value
        self.values[key] = value
        return changed


def _f(x) -> float:
    return float(x)


def _fs(values) -> tuple[float, ...]:
    return tuple(float(v) for v in values)


def _clamped(calls: CallList, what: str, value: float, key: str) -> float:
    """`value` of the GL parameter `key` within GL's range (model.GL_PARAMETERS); a value
    clamped is noted in info["gl_range_clamped"]."""
    p = GL_PARAMETERS[key]
    clamped = p.clamped(value)
    if clamped != value:
        calls.note_append("gl_range_clamped", f"{what} {value:g} -> {clamped:g} "
                                              f"(GL accepts {p.gl} {p.range_text})")
    return clamped


# --- What the fixed function can draw, and why not: the one rule (issue 23) ---------------
#
# The call list below follows it (the lecture-form tricks), the viewer's fixed view, `compare`
# and `stability` read it. Each answer was checked against what Mesa draws: every lesson and
# variant with each erratum switched, and scenes that make E3 (linear fog), E5 (an attenuated
# light with an ambient, point and spot), E6 (a spot with a cone, exponent 0 and 6), E8 (flat,
# directional, two-sided) and radial fog matter: where the rule says yes, fixed and cpu are
# within 1/255; where it says no they differ (E8 with a point light or a local viewer 40-48/255,
# E3 with EXP fog 61, E5 without a free light 213, radial fog 2-4/255 on lesson 17's floor).

_REASONS = {  # the viewer's i18n keys, and the text `compare` and `stability` print
    "fixed_phong": "fixed function has no per-pixel (Phong) shading",
    "fixed_phong_specular": "fixed function has only Blinn's halfway-vector specular",
    "fixed_screen": "fixed function always interpolates perspective-correctly",
    "fixed_lecture": "fixed function computes OpenGL's form, not the lecture's ({})",
    "fixed_radial_fog": "Mesa's fixed-function radial fog (GL_NV_fog_distance) takes the "
                        "distance per vertex and interpolates it, not per fragment",
}


@dataclass(frozen=True)
class FixedVerdict:
    """Whether Mesa's fixed function draws a scene as cpu and gpu do, and if not, why."""

    reasons: tuple[str, ...]  # keys of _REASONS; "fixed_lecture:E1,E7" names the errata
    lecture: dict[str, bool]  # erratum -> the call list reproduces it (and the scene asks)
    unsupported: tuple[str, ...]  # the scene's errata the call list cannot reproduce

    @property
    def applies(self) -> bool:
        return not self.reasons

    @property
    def why(self) -> str:
        """The reasons in one line of English ("" when it applies)."""
        texts = []
        for r in self.reasons:
            key, _, names = r.partition(":")
            texts.append(_REASONS[key].format(", ".join(names.split(","))))
        return "; ".join(texts)


def _lecture_forms(scene: Scene, free_lights: int) -> dict[str, bool]:
    """Which errata the fixed function's state can reproduce for this scene (the scene may
    not ask for them)."""
    lights = scene.enabled_lights if scene.lighting else ()
    directional_only = all(light.type == "directional" for light in lights)
    e5_lights = [light for light in lights if light.has_attenuation and any(light.ambient[:3])]
    return {
        "E1": False,  # (h.v)^m: no GL state drops n from the specular term
        "E2": False,  # Phong's r.v specular: not in fixed function at all
        "E3": scene.fog is None or scene.fog.mode == "linear",  # LINEAR: phi = 1 - f, the same
        "E4": True,  # the same 1 / (k0 + k1 d + k2 d^2); the constraint only limits inputs
        "E5": len(e5_lights) <= free_lights,  # one extra unattenuated light for the ambient
        "E6": True,  # max(-l.s, 0)^e with no cone == GL with cutoff 90 (180 when e == 0)
        "E7": False,  # negative diffuse: GL clamps n.l
        # the face normal, lit at the last vertex: exact when l and h do not depend on V
        "E8": scene.shading.model != "flat"
        or (directional_only and not scene.light_model.local_viewer),
    }


def fixed_verdict(scene: Scene) -> FixedVerdict:
    """The rule: what of `scene` Mesa's fixed function (driven by `build_calls`) draws."""
    can = _lecture_forms(scene, MAX_LIGHTS - len(scene.lights))
    unknown = sorted(set(scene.lecture_form) - set(can))
    if unknown:
        raise ValueError(f"unknown lecture form {', '.join(unknown)} (one of {', '.join(can)})")
    unsupported = tuple(e for e in sorted(scene.lecture_form) if not can[e])
    reasons = []
    if scene.shading.model == "phong":
        reasons.append("fixed_phong")  # fixed function lights per vertex: Gouraud
    if scene.lighting and scene.shading.specular == "phong":
        reasons.append("fixed_phong_specular")  # GL's specular is Blinn's
    if scene.shading.interpolation == "screen":
        reasons.append("fixed_screen")
    if unsupported:
        reasons.append("fixed_lecture:" + ",".join(unsupported))
    if scene.fog is not None and scene.fog.distance == "radial":
        reasons.append("fixed_radial_fog")
    wanted = {e: e in scene.lecture_form and ok for e, ok in can.items()}
    return FixedVerdict(tuple(reasons), wanted, unsupported)


# --- The call list ---


def _light_calls(
    calls: CallList,
    state: _State,
    index: int,
    light: Light,
    lecture: dict,
    ambient_only: bool | None = None,
) -> None:
    """glEnable(GL_LIGHTi) and all its parameters. `ambient_only` True / False splits an
    attenuated light in two for the lecture's unattenuated ambient (E5)."""
    gl_light = f"GL_LIGHT{index}"
    calls.add("glEnable", E(gl_light), shown=state.changes(gl_light, True))
    if light.type == "directional":
        position = (*_fs(light.direction), 0.0)
    else:
        position = (*_fs(light.position), 1.0)
    state.changes((gl_light, "GL_POSITION"), position)
    calls.add("glLightfv", E(gl_light), E("GL_POSITION"), position)  # always shown
    colors = {
        "GL_AMBIENT": light.ambient,
        "GL_DIFFUSE": light.diffuse,
        "GL_SPECULAR": light.specular,
    }
    if ambient_only is True:
        colors["GL_DIFFUSE"] = colors["GL_SPECULAR"] = (0.0, 0.0, 0.0, 1.0)
    elif ambient_only is False:
        colors["GL_AMBIENT"] = (0.0, 0.0, 0.0, 1.0)
    for pname in _LIGHT_PARAMS:
        value = _fs(colors[pname])
        calls.add(
            "glLightfv", E(gl_light), E(pname), value, shown=state.changes((gl_light, pname), value)
        )
    name = f"light {index}"
    if light.type == "spot":
        direction = _fs(light.spot_direction)
        exponent = _clamped(calls, f"{name} spot_exponent", _f(light.spot_exponent),
                            "spot_exponent")
        cutoff = _f(light.spot_cutoff)
        if lecture["E6"]:  # no cone: GL's widest, or none at all where e = 0 (0^0 = 1)
            cutoff = GL_PARAMETERS["spot_cutoff"].hi if exponent > 0.0 else NO_CONE
        else:
            cutoff = _clamped(calls, f"{name} spot_cutoff", cutoff, "spot_cutoff")
    else:  # point and directional lights are never spots
        direction, exponent, cutoff = (0.0, 0.0, -1.0), 0.0, NO_CONE
    for pname, value in (
        ("GL_SPOT_DIRECTION", direction),
        ("GL_SPOT_EXPONENT", exponent),
        ("GL_SPOT_CUTOFF", cutoff),
    ):
        fn = "glLightfv" if isinstance(value, tuple) else "glLightf"
        calls.add(fn, E(gl_light), E(pname), value, shown=state.changes((gl_light, pname), value))
    if light.type == "directional" or ambient_only is True:
        attenuation = (1.0, 0.0, 0.0)
    else:
        attenuation = tuple(
            _clamped(calls, f"{name} {k}_attenuation", _f(v), f"{k}_attenuation")
            for k, v in zip(("constant", "linear", "quadratic"), light.attenuation, strict=True)
        )
    for pname, value in zip(
        ("GL_CONSTANT_ATTENUATION", "GL_LINEAR_ATTENUATION", "GL_QUADRATIC_ATTENUATION"),
        attenuation,
        strict=True,
    ):
        calls.add(
            "glLightf", E(gl_light), E(pname), value, shown=state.changes((gl_light, pname), value)
        )


def _material_calls(calls: CallList, state: _State, scene: Scene, index: int, obj: Object) -> None:
    """glMaterial for the object's front (and back, with two-sided lighting) material.

    Parameters that colour material tracks are left out: glColor sets them. Setting them
    anyway is not harmless on Mesa 22.3: a glMaterial still pending when GL_COLOR_MATERIAL is
    enabled wins over the colour unless the colour then changes (tests/fixed pin this).
    """
    front, back = obj.material, obj.back
    two_side = scene.light_model.two_side
    tracked: set[tuple[str, str]] = set()
    if obj.color_material is not None:
        cm = obj.color_material
        tracked = {(f, p) for f in _FACES[cm.face] for p in _COLOR_MATERIAL_MODES[cm.mode]}
    if not two_side:
        faces = [("GL_FRONT", front)]  # without two-sided lighting back faces use the front
    elif front == back and not tracked:
        faces = [("GL_FRONT_AND_BACK", front)]
    else:
        faces = [("GL_FRONT", front), ("GL_BACK", back)]
    for face, material in faces:
        singles = ("GL_FRONT", "GL_BACK") if face == "GL_FRONT_AND_BACK" else (face,)
        values = {
            "GL_AMBIENT": _fs(material.ambient),
            "GL_DIFFUSE": _fs(material.diffuse),
            "GL_SPECULAR": _fs(material.specular),
            "GL_EMISSION": _fs(material.emission),
            "GL_SHININESS": _clamped(
                calls, f"object {index} shininess", _f(material.shininess), "shininess"
            ),
        }
        for pname, value in values.items():
            if (face, pname) in tracked:
                continue
            changed = [state.changes((s, pname), value) for s in singles]
            fn = "glMaterialf" if pname == "GL_SHININESS" else "glMaterialfv"
            calls.add(fn, E(face), E(pname), value, shown=any(changed))


def _object_transform_text(calls: CallList, obj: Object) -> None:
    if any(obj.translate):
        calls.add("glTranslatef", *_fs(obj.translate), run=False)
    for angle, axis in zip(
        obj.rotate, ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)), strict=True
    ):
        if angle:
            calls.add("glRotatef", _f(angle), *axis, run=False)
    if tuple(obj.scale) != (1.0, 1.0, 1.0):
        calls.add("glScalef", *_fs(obj.scale), run=False)


def build_calls(
    scene: Scene, size: tuple[int, int] | None = None, radial_fog: bool = True
) -> CallList:
    """The calls that draw `scene` into a `size` = (width, height) viewport, in order.
    `radial_fog`: whether GL_NV_fog_distance is there (the renderer knows)."""
    calls = CallList()
    state = _State()
    lights = scene.lights
    if len(lights) > MAX_LIGHTS:
        raise ValueError(f"{len(lights)} lights; fixed-function GL has {MAX_LIGHTS}")
    lighting = scene.lighting
    shading = scene.shading

    verdict = fixed_verdict(scene)
    lecture = verdict.lecture
    if verdict.unsupported:  # the frame then shows OpenGL's form for them
        calls.note("lecture_form_unsupported", list(verdict.unsupported))
    for reason, key in (("fixed_phong", "phong_unavailable"),
                        ("fixed_phong_specular", "phong_specular_unavailable"),
                        ("fixed_screen", "screen_interpolation_unavailable")):
        if reason in verdict.reasons:
            calls.note(key, True)

    # Frame: viewport, reset what glClear depends on, clear
    if size is not None:
        calls.add("glViewport", 0, 0, int(size[0]), int(size[1]))
    calls.add("glDepthMask", True, shown=False)
    background = _fs(scene.background)
    calls.add("glClearColor", *background, shown=state.changes("glClearColor", background))
    calls.add("glClear", E("GL_COLOR_BUFFER_BIT|GL_DEPTH_BUFFER_BIT"))

    # Camera: the text says gluPerspective / gluLookAt, the renderer loads the same matrices
    cam = scene.camera
    aspect = size[0] / size[1] if size is not None else Raw("(GLdouble)width / height")
    calls.add("glMatrixMode", E("GL_PROJECTION"))
    calls.add("glLoadIdentity", run=False)
    calls.add("gluPerspective", _f(cam.fov_y), aspect, _f(cam.near), _f(cam.far), run=False)
    calls.add(
        "glLoadMatrixd", spaces.clip_from_view(cam, size[0] / size[1] if size else 1.0), shown=False
    )
    calls.add("glMatrixMode", E("GL_MODELVIEW"))
    calls.add("glLoadIdentity", run=False)
    calls.add("gluLookAt", *_fs(cam.eye), *_fs(cam.target), *_fs(cam.up), run=False)
    view_from_world = spaces.view_from_world(cam)
    calls.add("glLoadMatrixd", view_from_world, shown=False)

    # Rasterization state
    model = _SHADE_MODELS[shading.model]
    state.changes("glShadeModel", model)
    calls.add("glShadeModel", E(model))  # the lecture always names it
    # What the scene asks for and these calls cannot draw, said where a student reads it
    if "fixed_phong" in verdict.reasons:
        calls.comment("Phong (per pixel): not in the fixed function; GL_SMOOTH is Gouraud")
    if "fixed_phong_specular" in verdict.reasons:
        calls.comment("(r.v)^m: not in the fixed function; its specular is (n.h)^m")
    if "fixed_screen" in verdict.reasons:
        calls.comment("screen-linear: not in the fixed function; it is perspective-correct")
    state.changes("GL_DEPTH_TEST", True)
    calls.add("glEnable", E("GL_DEPTH_TEST"))
    calls.add("glDepthFunc", E("GL_LESS"), shown=False)
    # Non-uniform scale skews normals: GL_NORMALIZE renormalizes them after the modelview.
    needs_normalize = lighting and any(tuple(o.scale) != (1.0, 1.0, 1.0) for o in scene.objects)
    calls.add(
        "glEnable", E("GL_NORMALIZE"), shown=needs_normalize and state.changes("GL_NORMALIZE", True)
    )

    # Lights, placed while the modelview holds only view_from_world: world-space positions
    if lighting:
        calls.add("glEnable", E("GL_LIGHTING"), shown=state.changes("GL_LIGHTING", True))
        lm = scene.light_model
        ambient = _fs(lm.ambient)
        calls.add(
            "glLightModelfv",
            E("GL_LIGHT_MODEL_AMBIENT"),
            ambient,
            shown=state.changes("GL_LIGHT_MODEL_AMBIENT", ambient),
        )
        for pname, value in (
            ("GL_LIGHT_MODEL_LOCAL_VIEWER", lm.local_viewer),
            ("GL_LIGHT_MODEL_TWO_SIDE", lm.two_side),
        ):
            calls.add("glLightModeli", E(pname), bool(value), shown=state.changes(pname, value))
        control = "GL_SEPARATE_SPECULAR_COLOR" if lm.separate_specular else "GL_SINGLE_COLOR"
        calls.add(
            "glLightModeli",
            E("GL_LIGHT_MODEL_COLOR_CONTROL"),
            E(control),
            shown=state.changes("GL_LIGHT_MODEL_COLOR_CONTROL", control),
        )
        extra = len(lights)
        used = set()
        for i, light in enumerate(lights):
            if not light.enabled:
                continue
            used.add(i)
            split = lecture["E5"] and light.has_attenuation and any(light.ambient[:3])
            if split:
                calls.comment(
                    f"GL_LIGHT{extra}: light {i}'s ambient, unattenuated "
                    "(the lecture's i_amb + d (i_diff + i_spec))"
                )
                _light_calls(calls, state, extra, light, lecture, ambient_only=True)
                used.add(extra)
                extra += 1
            _light_calls(calls, state, i, light, lecture, ambient_only=False if split else None)
        for i in range(MAX_LIGHTS):
            if i not in used:
                calls.add("glDisable", E(f"GL_LIGHT{i}"), shown=False)
    else:
        calls.add("glDisable", E("GL_LIGHTING"), shown=state.changes("GL_LIGHTING", False))

    # Fog: f = (end - z) / (end - start), exp(-density z) or exp(-(density z)^2), z = |z_eye|
    fog = scene.fog
    if fog is not None:
        state.changes("GL_FOG", True)
        calls.add("glEnable", E("GL_FOG"))
        mode = {"linear": "GL_LINEAR", "exp": "GL_EXP", "exp2": "GL_EXP2"}[fog.mode]
        calls.add("glFogi", E("GL_FOG_MODE"), E(mode))
        calls.add("glFogfv", E("GL_FOG_COLOR"), _fs(fog.color))
        calls.add("glFogf", E("GL_FOG_DENSITY"), _f(fog.density), shown=fog.mode != "linear")
        calls.add("glFogf", E("GL_FOG_START"), _f(fog.start), shown=fog.mode == "linear")
        calls.add("glFogf", E("GL_FOG_END"), _f(fog.end), shown=fog.mode == "linear")
        calls.add("glFogi", E("GL_FOG_COORDINATE_SOURCE"), E("GL_FRAGMENT_DEPTH"), shown=False)
        if radial_fog:
            radial = fog.distance == "radial"
            calls.add(
                "glFogi",
                E("GL_FOG_DISTANCE_MODE_NV"),
                E("GL_EYE_RADIAL_NV" if radial else "GL_EYE_PLANE_ABSOLUTE_NV"),
                shown=radial,
            )
            if radial:  # Mesa's ffvertex_prog: the length at each vertex, interpolated
                calls.note("radial_fog_per_vertex", True)
        elif fog.distance == "radial":
            calls.note("radial_fog_unavailable", True)
    else:
        calls.add("glDisable", E("GL_FOG"), shown=False)

    # Objects in the scene's order: per-object state, then the transform and the draw
    for index, obj in enumerate(scene.objects):
        label = obj.name or obj.mesh
        calls.comment(f"object {index}: {label}")
        if obj.depth_test:
            calls.add("glEnable", E("GL_DEPTH_TEST"), shown=state.changes("GL_DEPTH_TEST", True))
        else:
            calls.add("glDisable", E("GL_DEPTH_TEST"), shown=state.changes("GL_DEPTH_TEST", False))
        if obj.blend is None:
            calls.add("glDisable", E("GL_BLEND"), shown=state.changes("GL_BLEND", False))
        else:
            calls.add("glEnable", E("GL_BLEND"), shown=state.changes("GL_BLEND", True))
            factors = (f"GL_{obj.blend.src}", f"GL_{obj.blend.dst}")
            calls.add(
                "glBlendFunc", *(E(f) for f in factors), shown=state.changes("glBlendFunc", factors)
            )
        # the lecture's order: blending on, then depth writes off for the transparent ones
        calls.add(
            "glDepthMask",
            bool(obj.depth_mask),
            shown=state.changes("glDepthMask", bool(obj.depth_mask)),
        )
        color = _fs(obj.color)
        if lighting:
            if obj.color_material is None:
                calls.add(
                    "glDisable",
                    E("GL_COLOR_MATERIAL"),
                    shown=state.changes("GL_COLOR_MATERIAL", False),
                )
            else:
                # glMaterial is ignored for tracked parameters while GL_COLOR_MATERIAL is on
                calls.add("glDisable", E("GL_COLOR_MATERIAL"), shown=False)
                state.values["GL_COLOR_MATERIAL"] = False
            _material_calls(calls, state, scene, index, obj)
            if obj.color_material is not None:
                cm = obj.color_material
                face = {
                    "front": "GL_FRONT",
                    "back": "GL_BACK",
                    "front_and_back": "GL_FRONT_AND_BACK",
                }[cm.face]
                mode = f"GL_{cm.mode.upper()}"
                state.changes("glColorMaterial", (face, mode))
                calls.add("glColorMaterial", E(face), E(mode))  # the lecture's example shows it
                state.changes("glColor", color)
                calls.add("glColor4f", *color)
                calls.add(
                    "glEnable",
                    E("GL_COLOR_MATERIAL"),
                    shown=state.changes("GL_COLOR_MATERIAL", True),
                )
                for single in _FACES[cm.face]:
                    for pname in _COLOR_MATERIAL_MODES[cm.mode]:
                        state.values[single, pname] = color
        else:
            calls.add("glColor4f", *color, shown=state.changes("glColor", color))

        calls.add("glPushMatrix")
        _object_transform_text(calls, obj)
        world_from_object = spaces.world_from_object(obj)
        calls.add("glLoadMatrixd", view_from_world @ world_from_object, shown=False)
        smooth = not (lecture["E8"] and shading.model == "flat")
        ref = MeshRef(obj.mesh, tuple(sorted(obj.mesh_params)), smooth)
        count = 3 * _triangle_count(ref)
        calls.add("glDrawElements", E("GL_TRIANGLES"), count, E("GL_UNSIGNED_INT"), ref)
        calls.add("glPopMatrix")

    # The lecture's steps 7 and 8: depth writes back on, blending off
    if not state.values["glDepthMask"]:
        calls.add("glDepthMask", True, shown=state.changes("glDepthMask", True))
    if state.values["GL_BLEND"]:
        calls.add("glDisable", E("GL_BLEND"), shown=state.changes("GL_BLEND", False))
    return calls


# --- C text ---


def _c_float(x: float, suffix: str) -> str:
    if math.isnan(x):
        return "NAN"
    if math.isinf(x):
        return "INFINITY" if x > 0 else "-INFINITY"
    text = f"{x:.6g}"
    if "e" not in text and "." not in text:
        text += ".0"
    return text + suffix


_FLOAT_ARGS = ("glClearColor",)  # GLclampf arguments without an f in the name


def _c_arg(arg, fn: str) -> str:
    single = (fn.endswith(("f", "fv")) and not fn.startswith("glu")) or fn in _FLOAT_ARGS
    suffix = "f" if single else ""
    if isinstance(arg, Raw):
        return str(arg)
    if isinstance(arg, E):
        return " | ".join(arg.split("|"))
    if isinstance(arg, bool):
        return "GL_TRUE" if arg else "GL_FALSE"
    if isinstance(arg, int):
        return str(arg)
    if isinstance(arg, float):
        return _c_float(arg, suffix)
    if isinstance(arg, MeshRef):
        return arg.label
    if isinstance(arg, tuple):
        kind = "GLfloat" if single else "GLdouble"
        return f"({kind}[]){{{', '.join(_c_float(float(v), suffix) for v in arg)}}}"
    if isinstance(arg, np.ndarray):
        return "m"
    raise TypeError(f"cannot print {arg!r}")


def format_call(call: Call) -> str:
    if call.name == "//":
        return f"/* {call.args[0]} */"
    args = ", ".join(_c_arg(a, call.name) for a in call.args)
    return f"{call.name}({args});"


def gl_calls(scene: Scene, size: tuple[int, int] | None = None) -> str:
    """The scene as the legacy GL calls a student would type, one per line."""
    calls = build_calls(scene, size)
    lines = []
    depth = 0
    for call in calls.calls:
        if not call.shown:
            continue
        if call.name == "glPopMatrix":
            depth -= 1
        lines.append("    " * depth + format_call(call))
        if call.name == "glPushMatrix":
            depth += 1
    return "\n".join(lines) + "\n"


__all__ = ["Call", "CallList", "E", "FixedVerdict", "MeshRef", "Raw", "build_calls",
           "fixed_verdict", "format_call", "gl_calls"]
