"""Uniform blocks as numpy structured dtypes with the std140 layout.

Each block of the GLSL (app/gpu/glsl/lighting.glsl) has one dtype here, built by `std140`
from the members in the order the GLSL declares them. The renderer fills a record of that
dtype and uploads its bytes; nothing hand-packs an offset. tests/gpu/test_layout.py checks
every dtype's itemsize against the size the linked program reports, and every member's
offset against the driver's.

std140 (GL 4.5 core, 7.6.2.2), for the types used here:

    float, int     size 4, aligned to 4
    vec3           size 12, aligned to 16 (a float may follow in the same 16 bytes)
    vec4           size 16, aligned to 16
    mat3, mat4     3 or 4 columns, each a vec4 (size 48 or 64), aligned to 16
    struct         aligned to 16, size rounded up to a multiple of 16
    array          elements aligned to 16, stride rounded up to a multiple of 16
"""

from __future__ import annotations

import functools

import numpy as np

# GLSL type -> (numpy format, size, alignment)
_BASIC: dict[str, tuple[str, int, int]] = {
    "float": ("<f4", 4, 4),
    "int": ("<i4", 4, 4),
    "vec2": ("2<f4", 8, 8),
    "vec3": ("3<f4", 12, 16),
    "vec4": ("4<f4", 16, 16),
    "mat3": ("(3,4)<f4", 48, 16),  # column-major: three columns, each padded to a vec4
    "mat4": ("(4,4)<f4", 64, 16),  # column-major: four columns
}

Member = tuple[str, "str | np.dtype"] | tuple[str, "str | np.dtype", int]


def _round_up(x: int, k: int) -> int:
    return (x + k - 1) // k * k


def std140(members: list[Member]) -> np.dtype:
    """A structured dtype laid out as std140 lays out a struct (or a block) with these
    members: (name, glsl type or std140 struct dtype) or (name, type, array length)."""
    names, formats, offsets = [], [], []
    offset = 0
    for member in members:
        name, kind = member[0], member[1]
        count = member[2] if len(member) > 2 else 0
        if isinstance(kind, np.dtype):  # a struct
            fmt, size, align = kind, kind.itemsize, 16
        else:
            fmt, size, align = _BASIC[kind]
        if count:
            if size % 16:
                raise ValueError(f"{name}: arrays of {kind} would need padding per element")
            align = 16
            fmt = (fmt, (count,))
            size *= count
        offset = _round_up(offset, align)
        names.append(name)
        formats.append(fmt)
        offsets.append(offset)
        offset += size
    return np.dtype(
        {"names": names, "formats": formats, "offsets": offsets, "itemsize": _round_up(offset, 16)}
    )


# --- The structs -------------------------------------------------------------------------

# Where a light is (eye space); its colours only enter the products below.
DIRECTIONAL_LIGHT = std140([("direction", "vec3")])  # direction: unit VP, eye space
POINT_LIGHT = std140([("position", "vec3"), ("attenuation", "vec3")])
SPOT_LIGHT = std140(
    [
        ("position", "vec3"),
        ("spot_exponent", "float"),
        ("attenuation", "vec3"),
        ("spot_cos_cutoff", "float"),  # -1 for cutoff = 180 (not a spotlight: c_spot = 1)
        ("spot_direction", "vec3"),
    ]
)
# Per object and light: material (x) light colours (GL's gl_FrontLightProduct).
LIGHT_PRODUCTS = std140([("ambient", "vec4"), ("diffuse", "vec4"), ("specular", "vec4")])


@functools.cache
def face_products(n_lights: int) -> np.dtype:
    """One face's FaceProducts: scene (rgb m_emi + a_glob (x) m_amb, a the diffuse alpha),
    the shininess m, and the LightProducts of each light slot."""
    members: list[Member] = [("scene", "vec4"), ("m", "float")]
    if n_lights:
        members.append(("light", LIGHT_PRODUCTS, n_lights))
    return std140(members)


# --- The blocks ----------------------------------------------------------------------------


@functools.cache
def material_block(n_lights: int, lighting: bool = True) -> np.dtype:
    """The MaterialBlock of a program with this many light slots (lit), or of an unlit one
    (glColor alone)."""
    if not lighting:
        return std140([("color", "vec4")])
    return std140([("face", face_products(n_lights), 2), ("color", "vec4")])  # front, back


# One object's transforms for the vertex shader, in a buffer of its own per object: a frame
# that moves nothing writes none (plain uniforms would be set again for each object that
# shares a program).
OBJECT_BLOCK = std140(
    [
        ("clip_from_object", "mat4"),
        ("view_from_object", "mat4"),
        ("normal_from_object", "mat3"),  # inverse transpose of view_from_object's 3x3
        ("face_normal_sign", "float"),  # -1 where view_from_object mirrors (lecture E8)
    ]
)

FOG_BLOCK = std140(
    [("color", "vec4"), ("density", "float"), ("start", "float"), ("end", "float")]
)


@functools.cache
def lights_block(n_directional: int, n_point: int, n_spot: int) -> np.dtype:
    """The LightsBlock of a program with these array sizes (GLSL has no empty arrays:
    a kind with no lights has no member)."""
    members: list[Member] = []
    if n_directional:
        members.append(("directional", DIRECTIONAL_LIGHT, n_directional))
    if n_point:
        members.append(("point", POINT_LIGHT, n_point))
    if n_spot:
        members.append(("spot", SPOT_LIGHT, n_spot))
    if not members:
        raise ValueError("a scene without lights has no LightsBlock")
    return std140(members)


# block name in GLSL -> binding point
BINDINGS: dict[str, int] = {
    "LightsBlock": 0,
    "MaterialBlock": 1,
    "ObjectBlock": 2,
    "FogBlock": 3,
}


def gl_members(dtype: np.dtype, prefix: str) -> list[tuple[str, int]]:
    """(GL name, byte offset) of every basic member, as glGetUniformIndices names them:
    "MaterialBlock.front.diffuse", "LightsBlock.point[1].position"."""
    out: list[tuple[str, int]] = []
    for name in dtype.names:
        sub, offset = dtype.fields[name][:2]
        base, count = sub, 0
        if sub.subdtype is not None and sub.subdtype[0].names is not None:  # array of structs
            base, count = sub.subdtype[0], sub.subdtype[1][0]
        for k in range(max(count, 1)):
            gl_name = f"{prefix}.{name}" + (f"[{k}]" if count else "")
            at = offset + k * base.itemsize
            if base.names is not None:
                out.extend((n, at + o) for n, o in gl_members(base, gl_name))
            else:
                out.append((gl_name, at))
    return out
