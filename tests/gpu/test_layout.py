"""Uniform block layouts: each numpy dtype of app/gpu/layout.py has the size the linked
program reports for its block, and every member sits at the offset the driver reports."""

from __future__ import annotations

import ctypes

import numpy as np
import pytest

from app.core.features import Features
from app.gpu import layout

PATTERNS = [(1, 0, 0), (0, 2, 0), (0, 0, 3), (2, 3, 1), (8, 8, 8)]

GL_UNIFORM_OFFSET = 0x8A3B
GL_INVALID_INDEX = 0xFFFFFFFF


def _proc_address():
    try:
        lib, name = ctypes.CDLL("libEGL.so.1"), "eglGetProcAddress"
    except OSError:  # the no-EGL run (.ci/run): the context is GLX's
        try:
            lib, name = ctypes.CDLL("libGL.so.1"), "glXGetProcAddressARB"
        except OSError:
            pytest.skip("neither libEGL nor libGL: the driver's offsets cannot be read")
    proc = getattr(lib, name)
    proc.restype = ctypes.c_void_p
    proc.argtypes = [ctypes.c_char_p]
    return proc


def _gl_offsets(program, names: list[str]) -> list[int | None]:
    """glGetUniformIndices + glGetActiveUniformsiv(GL_UNIFORM_OFFSET), which moderngl does
    not expose; through EGL's loader (GLX's where this machine has no EGL), on moderngl's
    current context."""
    proc = _proc_address()
    get_indices = ctypes.CFUNCTYPE(None, ctypes.c_uint, ctypes.c_int,
                                   ctypes.POINTER(ctypes.c_char_p),
                                   ctypes.POINTER(ctypes.c_uint))(proc(b"glGetUniformIndices"))
    get_iv = ctypes.CFUNCTYPE(None, ctypes.c_uint, ctypes.c_int, ctypes.POINTER(ctypes.c_uint),
                              ctypes.c_uint, ctypes.POINTER(ctypes.c_int))(
        proc(b"glGetActiveUniformsiv"))
    n = len(names)
    c_names = (ctypes.c_char_p * n)(*(s.encode() for s in names))
    indices = (ctypes.c_uint * n)()
    get_indices(program.glo, n, c_names, indices)
    found = [i for i in indices if i != GL_INVALID_INDEX]
    offsets = (ctypes.c_int * max(len(found), 1))()
    if found:
        get_iv(program.glo, len(found), (ctypes.c_uint * len(found))(*found), GL_UNIFORM_OFFSET,
               offsets)
    it = iter(offsets)
    return [None if i == GL_INVALID_INDEX else next(it) for i in indices]


def _blocks(features: Features) -> dict[str, np.dtype]:
    blocks = {"MaterialBlock": layout.material_block(features.n_lights, features.lighting),
              "ObjectBlock": layout.OBJECT_BLOCK}
    if features.lighting:
        if features.n_lights:
            blocks["LightsBlock"] = layout.lights_block(features.n_directional,
                                                        features.n_point, features.n_spot)
    if features.fog:
        blocks["FogBlock"] = layout.FOG_BLOCK
    return blocks


CASES = [Features.everything(), Features(lighting=False, fog="exp")] + [
    Features(n_directional=a, n_point=b, n_spot=c, attenuation=b + c > 0) for a, b, c in PATTERNS
]


@pytest.mark.parametrize("features", CASES, ids=lambda f: f.describe())
def test_block_sizes_match_the_program(gpu, features):
    program = gpu.programs.get(features)
    for name, dtype in _blocks(features).items():
        assert name in program, f"{name} missing from the program"
        assert program[name].size == dtype.itemsize, (
            f"{name}: program says {program[name].size} bytes, dtype {dtype.itemsize}"
        )


@pytest.mark.parametrize("features", CASES, ids=lambda f: f.describe())
def test_member_offsets_match_the_driver(gpu, features):
    program = gpu.programs.get(features)
    for name, dtype in _blocks(features).items():
        members = layout.gl_members(dtype, name)
        got = _gl_offsets(program, [m for m, _ in members])
        # std140 keeps every member of a block active, used or not
        missing = [m for (m, _), have in zip(members, got, strict=True) if have is None]
        assert not missing, f"{name}: the driver does not know {missing[:5]}"
        wrong = [(m, want, have) for (m, want), have in zip(members, got, strict=True)
                 if have != want]
        assert not wrong, f"{name}: (member, dtype offset, driver offset) {wrong[:5]}"


def test_std140_rules():
    dt = layout.std140([("a", "vec3"), ("b", "float"), ("c", "vec3"), ("d", "vec4")])
    assert [dt.fields[k][1] for k in "abcd"] == [0, 12, 16, 32] and dt.itemsize == 48
    s = layout.std140([("x", "float")])
    arr = layout.std140([("f", "float"), ("s", s, 3)])
    assert arr.fields["s"][1] == 16 and arr.itemsize == 16 + 3 * 16
    mats = layout.std140([("f", "float"), ("m3", "mat3"), ("m4", "mat4"), ("g", "float")])
    assert [mats.fields[k][1] for k in ("f", "m3", "m4", "g")] == [0, 16, 64, 128]
    assert mats.itemsize == 144 and layout.OBJECT_BLOCK.itemsize == 192
    with pytest.raises(ValueError):
        layout.std140([("bad", "float", 4)])  # float arrays pad every element: not used here
    with pytest.raises(ValueError):
        layout.lights_block(0, 0, 0)


def test_light_struct_sizes():
    """Lights hold where they are; their colours are in the per-object products."""
    assert layout.DIRECTIONAL_LIGHT.itemsize == 16
    assert layout.POINT_LIGHT.itemsize == 32
    assert layout.SPOT_LIGHT.itemsize == 48
    assert layout.LIGHT_PRODUCTS.itemsize == 48
    assert layout.face_products(0).itemsize == 32
    assert layout.face_products(2).itemsize == 32 + 2 * 48
    assert layout.material_block(2).itemsize == 2 * 128 + 16
    assert layout.material_block(0, lighting=False).itemsize == 16
