"""Lights: add and remove up to 8 (GL_LIGHT0..7); type; position or direction; ambient,
diffuse, specular; attenuation; spot direction, exponent and cutoff.

Only what the selected light's type uses is shown (a directional light has no attenuation,
a point light no cone). Changing the type keeps the colours and carries position and
direction over; the fields the new type ignores go back to GL's defaults, so the Scene
stays the one a screenshot's TOML gives back.
"""

from __future__ import annotations

import math
from dataclasses import replace

from imgui_bundle import imgui

from ...core.model import GL_PARAMETERS, LIGHT_TYPES, MAX_LIGHTS, NO_CONE, Light, Scene
from ..state import PanelContext
from .widgets import heading

_DEFAULT = Light()
POSITION_RANGE = 50.0
GL = GL_PARAMETERS  # each slider's range and step (core/model.py)


def _unit(v) -> tuple[float, float, float]:
    n = math.sqrt(sum(c * c for c in v))
    if n < 1e-12:
        return (0.0, 0.0, 1.0)
    return tuple(float(c) / n for c in v)  # type: ignore[return-value]


def retype(light: Light, new_type: str) -> Light:
    """`light` as a light of `new_type`, with what carries over carried over."""
    if new_type == light.type:
        return light
    out = Light(type=new_type, ambient=light.ambient, diffuse=light.diffuse,
                specular=light.specular, enabled=light.enabled)
    if new_type == "directional":
        # Towards the light: where the positional light was, seen from the origin.
        src = light.position if light.is_positional else light.direction
        return replace(out, direction=_unit(src))
    position = light.position if light.is_positional else tuple(
        3.0 * c for c in _unit(light.direction))
    out = replace(out, position=position)
    if light.is_positional:
        out = replace(out, constant_attenuation=light.constant_attenuation,
                      linear_attenuation=light.linear_attenuation,
                      quadratic_attenuation=light.quadratic_attenuation)
    if new_type == "spot":
        # Aim at the origin, with a cone the student can see.
        aim = tuple(-c for c in _unit(position))
        out = replace(out, spot_direction=aim, spot_cutoff=30.0)
    return out


def new_light(index: int) -> Light:
    """A light to add: a white point light above and to the right (never black, which a
    lesson file would reject for GL_LIGHT1..7)."""
    return Light(type="point", position=(2.0, 2.0, 2.0), diffuse=(0.6, 0.6, 0.6, 1.0),
                 specular=(0.6, 0.6, 0.6, 1.0))


def _set(scene: Scene, index: int, light: Light) -> Scene:
    lights = list(scene.lights)
    lights[index] = light
    return replace(scene, lights=tuple(lights))


def draw(scene: Scene, pc: PanelContext) -> Scene:
    w, tr, ui = pc.w, pc.tr, pc.ui
    n = len(scene.lights)
    # Which light: a row of buttons GL_LIGHT0..n-1, then add / remove
    # (each on this line where it fits in the column, else on the next: 640x480)
    radio_extra = imgui.get_frame_height()
    for i in range(n):
        label = f"{i}{'' if scene.lights[i].enabled else '×'}"
        if i and w.fits_beside(label, radio_extra):
            imgui.same_line()
        if imgui.radio_button(f"{label}##lights.select.{i}", ui.selected_light == i):
            ui.selected_light = i
    if n < MAX_LIGHTS:
        if n and w.fits_beside("+ " + tr("add_light")):
            imgui.same_line()
        if w.small_button("lights.add", "+ " + tr("add_light")):
            scene = replace(scene, lights=(*scene.lights, new_light(n)))
            ui.selected_light = n
            n += 1
    else:
        imgui.text_disabled(tr("max_lights"))
    if n == 0:
        return scene
    ui.selected_light = min(max(ui.selected_light, 0), n - 1)
    i = ui.selected_light
    light = scene.lights[i]
    if w.fits_beside(tr("remove_light")):
        imgui.same_line()
    if w.small_button("lights.remove", tr("remove_light")):
        scene = replace(scene, lights=scene.lights[:i] + scene.lights[i + 1:])
        ui.selected_light = max(0, i - 1)
        return scene

    p = f"light{i}"
    heading(f"GL_LIGHT{i}")
    changed, on = w.checkbox(f"{p}.enabled", tr("enabled"), light.enabled)
    if changed:
        light = replace(light, enabled=on)
    changed, kind = w.choice(f"{p}.type", tr("light_type"), light.type, LIGHT_TYPES,
                             [tr(t) for t in LIGHT_TYPES])
    if changed:
        light = retype(light, kind)

    if light.type == "directional":
        changed, v = w.vec3(f"{p}.direction", tr("direction"), light.direction, -1.0, 1.0, 0.01)
        if changed and any(abs(c) > 1e-6 for c in v):
            light = replace(light, direction=v)
    else:
        changed, v = w.vec3(f"{p}.position", tr("position"), light.position,
                            -POSITION_RANGE, POSITION_RANGE, 0.05)
        if changed:
            light = replace(light, position=v)

    for channel in ("ambient", "diffuse", "specular"):
        changed, c = w.color(f"{p}.{channel}", tr(channel), getattr(light, channel), hdr=True,
                             alpha=False)
        if changed:
            light = replace(light, **{channel: c})

    if light.is_positional:
        heading(tr("attenuation") + "  d = 1 / (s_c + s_l·dist + s_q·dist²)")
        for field, key in (("constant_attenuation", "att_constant"),
                           ("linear_attenuation", "att_linear"),
                           ("quadratic_attenuation", "att_quadratic")):
            changed, x = w.drag(f"{p}.{field}", tr(key), getattr(light, field),
                                *GL[field].view, GL[field].step)
            if changed:
                light = replace(light, **{field: x})

    if light.type == "spot":
        heading(tr("spot") + "  c_spot = max(-l·s_dir, 0)^s_exp")
        changed, v = w.vec3(f"{p}.spot_direction", tr("spot_direction"), light.spot_direction,
                            -1.0, 1.0, 0.01)
        if changed and any(abs(c) > 1e-6 for c in v):
            light = replace(light, spot_direction=v)
        changed, x = w.slider(f"{p}.spot_exponent", tr("spot_exponent"), light.spot_exponent,
                              *GL["spot_exponent"].view, "%.1f")
        if changed:
            light = replace(light, spot_exponent=x)
        changed, no_cone = w.checkbox(f"{p}.no_cone", tr("no_cone"), not light.has_cone)
        if changed:
            light = replace(light, spot_cutoff=NO_CONE if no_cone else 45.0)
        if light.has_cone:
            changed, x = w.slider(f"{p}.spot_cutoff", tr("spot_cutoff"), light.spot_cutoff,
                                  *GL["spot_cutoff"].view, "%.1f°")
            if changed:
                light = replace(light, spot_cutoff=x)

    if light != scene.lights[i]:
        scene = _set(scene, i, light)
    return scene
