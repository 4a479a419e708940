"""Evaluate one GLSL expression of lighting.glsl on the GPU: a 1x1 RGBA32F render whose
fragment shader includes lighting.glsl (the same text the programs get) and writes the
expression. Inputs come in as uniforms, so the compiler cannot fold them."""

from __future__ import annotations

import numpy as np

from app.gpu.programs import guard_block, load

_VERTEX = """#version 330 core
void main() {
    vec2 p = vec2(gl_VertexID == 1 ? 3.0 : -1.0, gl_VertexID == 2 ? 3.0 : -1.0);
    gl_Position = vec4(p, 0.0, 1.0);
}
"""

_cache: dict = {}


def probe(ctx, expr: str, defines: dict[str, int] | None = None, blocks=None,
          **uniforms) -> np.ndarray:
    """vec4(expr) with uniforms `u_<name>` (floats or vec3/vec4 tuples) set from `uniforms`;
    `blocks` maps a block name to (binding, bytes)."""
    defines = {"LIGHTING": 1, "SHADING_GOURAUD": 1, "SPECULAR_BLINN": 1, "N_DIRECTIONAL": 0,
               "N_POINT": 0, "N_SPOT": 0, **(defines or {}), "FRAGMENT_SHADER": 1}
    decls = []
    for name, value in uniforms.items():
        kind = "float" if np.ndim(value) == 0 else f"vec{len(value)}"
        decls.append(f"uniform {kind} u_{name};")
    key = (expr, tuple(sorted(defines.items())), tuple(decls))
    program = _cache.get(key)
    if program is None:
        fragment = "\n".join(
            ["#version 330 core", *(f"#define {k} {v}" for k, v in defines.items()),
             guard_block(), load("lighting.glsl"), *decls, "out vec4 f_out;",
             f"void main() {{ f_out = vec4({expr}); }}"]
        )
        program = ctx.program(vertex_shader=_VERTEX, fragment_shader=fragment)
        _cache[key] = program
    for name, value in uniforms.items():
        if f"u_{name}" in program:
            program[f"u_{name}"].value = value if np.ndim(value) == 0 else tuple(value)
    buffers = []
    for name, (binding, data) in (blocks or {}).items():
        buf = ctx.buffer(data)
        buffers.append(buf)
        buf.bind_to_uniform_block(binding)
        if name in program:
            program[name].binding = binding
    fbo = _target(ctx)
    fbo.use()
    fbo.clear(0.0, 0.0, 0.0, 0.0)
    vao = ctx.vertex_array(program, [])
    vao.render(vertices=3)
    out = np.frombuffer(fbo.read(components=4, dtype="f4"), dtype=np.float32).copy()
    vao.release()
    for buf in buffers:
        buf.release()
    return out


def _target(ctx):
    """One 1x1 RGBA32F framebuffer per context, kept (deleting a bound framebuffer makes
    moderngl's next framebuffer creation re-bind a dead name)."""
    fbo = _cache.get(("target", id(ctx)))
    if fbo is None:
        fbo = ctx.framebuffer(color_attachments=[ctx.renderbuffer((1, 1), 4, dtype="f4")])
        _cache[("target", id(ctx))] = fbo
    return fbo
