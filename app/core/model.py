"""The scene: one frozen value that every renderer reads.

Every field mirrors an OpenGL 2.1 parameter the lecture names (glLight, glLightModel,
glMaterial, glColorMaterial, glFog, glBlendFunc, glDepthMask, glShadeModel), with GL's
default. Positions and directions of lights are given in world space: the renderers apply
the camera's view matrix, as a program does when it calls glLightfv after gluLookAt.
Angles are in degrees, colours are RGBA in [0, 1] (light colours may exceed 1, as in GL).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Literal

Vec3 = tuple[float, float, float]
Color = tuple[float, float, float, float]

MAX_LIGHTS = 8  # GL_MAX_LIGHTS is at least 8 (GL_LIGHT0 .. GL_LIGHT7)

LightType = Literal["directional", "point", "spot"]
LIGHT_TYPES: tuple[str, ...] = ("directional", "point", "spot")

ShadingModel = Literal["flat", "gouraud", "phong"]
SHADING_MODELS: tuple[str, ...] = ("flat", "gouraud", "phong")
SpecularModel = Literal["blinn", "phong"]
SPECULAR_MODELS: tuple[str, ...] = ("blinn", "phong")
Interpolation = Literal["perspective", "screen"]
INTERPOLATIONS: tuple[str, ...] = ("perspective", "screen")

FogMode = Literal["linear", "exp", "exp2"]
FOG_MODES: tuple[str, ...] = ("linear", "exp", "exp2")
FogDistance = Literal["eye_z", "radial"]
FOG_DISTANCES: tuple[str, ...] = ("eye_z", "radial")

BLEND_FACTORS: tuple[str, ...] = (
    "ZERO",
    "ONE",
    "SRC_COLOR",
    "ONE_MINUS_SRC_COLOR",
    "DST_COLOR",
    "ONE_MINUS_DST_COLOR",
    "SRC_ALPHA",
    "ONE_MINUS_SRC_ALPHA",
    "DST_ALPHA",
    "ONE_MINUS_DST_ALPHA",
    "SRC_ALPHA_SATURATE",
)
SOURCE_ONLY_FACTORS: tuple[str, ...] = ("SRC_ALPHA_SATURATE",)

COLOR_MATERIAL_FACES: tuple[str, ...] = ("front", "back", "front_and_back")
COLOR_MATERIAL_MODES: tuple[str, ...] = (
    "ambient",
    "diffuse",
    "specular",
    "emission",
    "ambient_and_diffuse",
)

# The places where the lecture's formula differs from OpenGL (SEMANTICS.md, "Where the
# lecture and OpenGL disagree"). A scene lists the ones it computes in the lecture's form.
ERRATA: dict[str, str] = {
    "E1": "Blinn: (h.v)^m instead of (n.h)^m",
    "E2": "Phong: max(0, (r.v)^m) instead of max(r.v, 0)^m times f",
    "E3": "fog: phi = e^(-lambda z) weights the fog colour, not the fragment",
    "E4": "attenuation with s_c + s_l + s_q <= 1",
    "E5": "per-light ambient not attenuated",
    "E6": "spotlight without a cutoff cone",
    "E7": "diffuse n.l without max(., 0)",
    "E8": "flat: the face normal instead of the last vertex",
}



# --- The scalar GL parameters: GL's name, the range GL accepts, the lecture's symbol ---------
#
# One table, beside the defaults below: the lesson loader checks against it (its one-line
# errors name the range and the GL name), the fixed renderer's call list clamps to it, the
# viewer's sliders run over its `view` with its `step`, and sweeps label frames with its
# symbol.


def _num(x: float) -> str:
    return str(int(x)) if float(x).is_integer() and abs(x) < 1e15 else repr(float(x))


@dataclass(frozen=True)
class GLParameter:
    gl: str  # the pname of glLight / glMaterial / glFog
    lo: float | None  # the range GL accepts; None: unbounded
    hi: float | None
    symbol: str  # the lecture's
    step: float  # the viewer's: a drag's speed, a slider's resolution
    view: tuple[float, float]  # where the viewer's slider or drag runs
    also: float | None = None  # the one value GL accepts outside [lo, hi] (a cutoff of 180)

    def accepts(self, x: float) -> bool:
        return ((self.lo is None or x >= self.lo) and (self.hi is None or x <= self.hi)
                or x == self.also)

    @property
    def range_text(self) -> str:
        """'in [0, 128]', 'in [0, 90] or exactly 180', '>= 0' (what the loader says)."""
        if self.lo is not None and self.hi is not None:
            text = f"in [{_num(self.lo)}, {_num(self.hi)}]"
        elif self.lo is not None:
            text = f">= {_num(self.lo)}"
        elif self.hi is not None:
            text = f"<= {_num(self.hi)}"
        else:
            text = "any number"
        return text if self.also is None else f"{text} or exactly {_num(self.also)}"

    def clamped(self, x: float) -> float:
        """x brought into GL's range (as glcode hands it to Mesa, noting the change)."""
        if self.accepts(x):
            return x
        return min(max(x, -math.inf if self.lo is None else self.lo),
                   math.inf if self.hi is None else self.hi)


NO_CONE = 180.0  # GL_SPOT_CUTOFF's one value outside [0, 90]: no cone, c_spot = 1 (GL 2.1, 2.14.1)

GL_PARAMETERS: dict[str, GLParameter] = {  # by the field (and lesson key) of Material, Light, Fog
    "shininess": GLParameter("GL_SHININESS", 0.0, 128.0, "m", 0.1, (0.0, 128.0)),
    "spot_exponent": GLParameter("GL_SPOT_EXPONENT", 0.0, 128.0, "s_exp", 0.1, (0.0, 128.0)),
    "spot_cutoff": GLParameter("GL_SPOT_CUTOFF", 0.0, 90.0, "s_cut", 0.1, (0.0, 90.0),
                               also=NO_CONE),
    # GL allows any attenuation >= 0; beyond 10 nothing is lit in a lesson
    "constant_attenuation": GLParameter("GL_CONSTANT_ATTENUATION", 0.0, None, "s_c", 0.005,
                                        (0.0, 10.0)),
    "linear_attenuation": GLParameter("GL_LINEAR_ATTENUATION", 0.0, None, "s_l", 0.005,
                                      (0.0, 10.0)),
    "quadratic_attenuation": GLParameter("GL_QUADRATIC_ATTENUATION", 0.0, None, "s_q", 0.005,
                                         (0.0, 10.0)),
    "density": GLParameter("GL_FOG_DENSITY", 0.0, None, "λ", 0.002, (0.0, 100.0)),
    "start": GLParameter("GL_FOG_START", None, None, "z_0", 0.02, (-1000.0, 1000.0)),
    "end": GLParameter("GL_FOG_END", None, None, "z_1", 0.02, (-1000.0, 1000.0)),
}


def spot_cos_cutoff(cutoff_deg: float) -> float:
    """cos(s_cut), the form every test of the cone uses (pbrt's cosFalloffEnd); -1 for
    NO_CONE, which every direction passes."""
    return -1.0 if cutoff_deg == NO_CONE else math.cos(math.radians(cutoff_deg))


@dataclass(frozen=True)
class Light:
    """One of GL_LIGHT0..7. `position` is used by point and spot lights, `direction`
    (pointing towards the light, GL's position with w = 0) by directional ones."""

    type: LightType = "directional"
    position: Vec3 = (0.0, 0.0, 1.0)
    direction: Vec3 = (0.0, 0.0, 1.0)
    ambient: Color = (0.0, 0.0, 0.0, 1.0)
    diffuse: Color = (1.0, 1.0, 1.0, 1.0)
    specular: Color = (1.0, 1.0, 1.0, 1.0)
    spot_direction: Vec3 = (0.0, 0.0, -1.0)
    spot_exponent: float = 0.0
    spot_cutoff: float = NO_CONE
    constant_attenuation: float = 1.0
    linear_attenuation: float = 0.0
    quadratic_attenuation: float = 0.0
    enabled: bool = True

    @property
    def is_positional(self) -> bool:
        return self.type != "directional"

    @property
    def is_spot(self) -> bool:
        # GL has no spot type: a positional light with cutoff != 180 is a spotlight. Ours
        # is explicit so that a point light never computes c_spot.
        return self.type == "spot"

    @property
    def has_cone(self) -> bool:
        """A cutoff cone is set (GL_SPOT_CUTOFF != 180)."""
        return self.spot_cutoff != NO_CONE

    @property
    def cos_cutoff(self) -> float:
        return spot_cos_cutoff(self.spot_cutoff)

    @property
    def attenuation(self) -> tuple[float, float, float]:
        return (self.constant_attenuation, self.linear_attenuation, self.quadratic_attenuation)

    @property
    def has_attenuation(self) -> bool:
        return self.is_positional and self.attenuation != (1.0, 0.0, 0.0)


def default_light(index: int) -> Light:
    """GL's defaults: LIGHT0 is white, the others are black until given colours."""
    if index == 0:
        return Light()
    return Light(diffuse=(0.0, 0.0, 0.0, 1.0), specular=(0.0, 0.0, 0.0, 1.0))


@dataclass(frozen=True)
class Material:
    """glMaterial: m_amb, m_diff, m_spec, m_emi and the shininess m."""

    ambient: Color = (0.2, 0.2, 0.2, 1.0)
    diffuse: Color = (0.8, 0.8, 0.8, 1.0)
    specular: Color = (0.0, 0.0, 0.0, 1.0)
    emission: Color = (0.0, 0.0, 0.0, 1.0)
    shininess: float = 0.0
    name: str = ""  # the classic table's name when it came from there

    @property
    def has_emission(self) -> bool:
        return any(c != 0.0 for c in self.emission[:3])


@dataclass(frozen=True)
class ColorMaterial:
    """glColorMaterial(face, mode) with glEnable(GL_COLOR_MATERIAL): the object's colour
    (glColor) replaces the material parameter `mode` on `face`."""

    face: str = "front_and_back"
    mode: str = "ambient_and_diffuse"


@dataclass(frozen=True)
class LightModel:
    """glLightModel: a_glob, GL_LIGHT_MODEL_LOCAL_VIEWER, _TWO_SIDE, _COLOR_CONTROL."""

    ambient: Color = (0.2, 0.2, 0.2, 1.0)
    local_viewer: bool = False
    two_side: bool = False
    separate_specular: bool = False


@dataclass(frozen=True)
class Shading:
    """glShadeModel plus the choices the lecture contrasts: Phong shading (per pixel),
    Phong's or Blinn's specular term, perspective-correct or screen-space interpolation."""

    model: ShadingModel = "gouraud"
    specular: SpecularModel = "blinn"
    interpolation: Interpolation = "perspective"


@dataclass(frozen=True)
class Fog:
    """glFog. `distance` is GL's eye-plane |z_eye| (Mesa) or the radial distance."""

    mode: FogMode = "exp"
    color: Color = (0.0, 0.0, 0.0, 0.0)
    density: float = 1.0
    start: float = 0.0
    end: float = 1.0
    distance: FogDistance = "eye_z"


@dataclass(frozen=True)
class Blend:
    """glEnable(GL_BLEND); glBlendFunc(src, dst)."""

    src: str = "ONE"
    dst: str = "ZERO"


@dataclass(frozen=True)
class Camera:
    """gluLookAt + gluPerspective (fov_y in degrees)."""

    eye: Vec3 = (0.0, 0.0, 4.0)
    target: Vec3 = (0.0, 0.0, 0.0)
    up: Vec3 = (0.0, 1.0, 0.0)
    fov_y: float = 45.0
    near: float = 0.5
    far: float = 50.0


@dataclass(frozen=True)
class Object:
    """One draw call: a mesh, its model transform (translate * rotate(x, y, z) * scale),
    its material(s) and how it is blended. Objects are drawn in the scene's order."""

    mesh: str = "sphere"
    mesh_params: tuple[tuple[str, float | int | bool | str], ...] = ()
    translate: Vec3 = (0.0, 0.0, 0.0)
    rotate: Vec3 = (0.0, 0.0, 0.0)
    scale: Vec3 = (1.0, 1.0, 1.0)
    material: Material = field(default_factory=Material)
    back_material: Material | None = None  # None: the same as the front
    color: Color = (1.0, 1.0, 1.0, 1.0)  # glColor, used by colour material
    color_material: ColorMaterial | None = None
    blend: Blend | None = None  # None: glDisable(GL_BLEND)
    depth_mask: bool = True
    depth_test: bool = True
    name: str = ""

    @property
    def params(self) -> dict[str, float | int | bool | str]:
        return dict(self.mesh_params)

    @property
    def back(self) -> Material:
        return self.material if self.back_material is None else self.back_material


@dataclass(frozen=True)
class Scene:
    """The whole truth about what is drawn. The viewer replaces it, never mutates it."""

    camera: Camera = field(default_factory=Camera)
    shading: Shading = field(default_factory=Shading)
    light_model: LightModel = field(default_factory=LightModel)
    lights: tuple[Light, ...] = (Light(),)
    objects: tuple[Object, ...] = (Object(),)
    fog: Fog | None = None  # None: glDisable(GL_FOG)
    background: Color = (0.0, 0.0, 0.0, 0.0)  # glClearColor
    lighting: bool = True  # glEnable(GL_LIGHTING)
    lecture_form: frozenset[str] = frozenset()  # errata computed as the lecture writes them

    @property
    def enabled_lights(self) -> tuple[Light, ...]:
        return tuple(light for light in self.lights if light.enabled)

    def lecture(self, erratum: str) -> bool:
        return erratum in self.lecture_form


__all__ = [
    "GL_PARAMETERS",
    "GLParameter",
    "Blend",
    "Camera",
    "Color",
    "ColorMaterial",
    "Fog",
    "Light",
    "LightModel",
    "Material",
    "Object",
    "Scene",
    "Shading",
    "Vec3",
    "default_light",
]
