"""Blending (glEnable(GL_BLEND), glBlendFunc, glDepthMask) and draw order, per object, with
the lecture's examples as one-click presets:

    50 %            glBlendFunc(GL_SRC_ALPHA, GL_SRC_ALPHA), second image alpha 0.5
    25 % / 75 %     glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA), alpha 0.75
    additive        glBlendFunc(GL_SRC_ALPHA, GL_ONE)
    3D              opaque objects first, then the transparent ones with glDepthMask(0)
"""

from __future__ import annotations

from dataclasses import replace

from imgui_bundle import imgui

from ...core.model import BLEND_FACTORS, SOURCE_ONLY_FACTORS, Blend, Object, Scene
from ..state import PanelContext
from .material import object_picker, set_object
from .widgets import heading, wrapped_text

DST_FACTORS: tuple[str, ...] = tuple(f for f in BLEND_FACTORS if f not in SOURCE_ONLY_FACTORS)

PRESETS: dict[str, tuple[str, str, float | None]] = {
    "preset_half": ("SRC_ALPHA", "SRC_ALPHA", 0.5),
    "preset_quarter": ("SRC_ALPHA", "ONE_MINUS_SRC_ALPHA", 0.75),
    "preset_additive": ("SRC_ALPHA", "ONE", None),
}


def with_alpha(obj: Object, alpha: float) -> Object:
    """The object's source alpha: the diffuse material's alpha when lit, glColor's when not
    (and with colour material); both are set so the preset holds either way."""
    m = obj.material
    return replace(obj, material=replace(m, diffuse=(*m.diffuse[:3], alpha)),
                   color=(*obj.color[:3], alpha))


def apply_preset(scene: Scene, index: int, preset: str) -> Scene:
    src, dst, alpha = PRESETS[preset]
    obj = replace(scene.objects[index], blend=Blend(src, dst))
    if alpha is not None:
        obj = with_alpha(obj, alpha)
    return set_object(scene, index, obj)


def preset_3d(scene: Scene) -> Scene:
    """The lecture's steps for 3D: depth test on, opaque objects first, then the blended
    ones with glDepthMask(GL_FALSE)."""
    opaque = [replace(o, depth_test=True, depth_mask=True) for o in scene.objects
              if o.blend is None]
    clear = [replace(o, depth_test=True, depth_mask=False) for o in scene.objects
             if o.blend is not None]
    return replace(scene, objects=tuple(opaque + clear))


def move(scene: Scene, index: int, delta: int) -> Scene:
    j = index + delta
    if not (0 <= j < len(scene.objects)):
        return scene
    objects = list(scene.objects)
    objects[index], objects[j] = objects[j], objects[index]
    return replace(scene, objects=tuple(objects))


def draw(scene: Scene, pc: PanelContext) -> Scene:
    w, tr, ui = pc.w, pc.tr, pc.ui
    oi = object_picker(scene, pc, "blend.object")
    obj = scene.objects[oi]

    changed, on = w.checkbox("blend.on", tr("blend_on"), obj.blend is not None)
    if changed:
        obj = replace(obj, blend=Blend() if on else None)
    if obj.blend is not None:
        changed, src = w.choice("blend.src", tr("src_factor"), obj.blend.src, BLEND_FACTORS,
                                [f"GL_{f}" for f in BLEND_FACTORS], radio=False)
        if changed:
            obj = replace(obj, blend=replace(obj.blend, src=src))
        changed, dst = w.choice("blend.dst", tr("dst_factor"), obj.blend.dst, DST_FACTORS,
                                [f"GL_{f}" for f in DST_FACTORS], radio=False)
        if changed:
            obj = replace(obj, blend=replace(obj.blend, dst=dst))
    alpha = obj.material.diffuse[3] if scene.lighting and obj.color_material is None \
        else obj.color[3]
    changed, a = w.slider("blend.alpha", tr("alpha") + " A_s", alpha, 0.0, 1.0, "%.3f")
    if changed:
        obj = with_alpha(obj, a)
    changed, mask = w.checkbox("blend.depth_mask", tr("depth_mask"), obj.depth_mask)
    if changed:
        obj = replace(obj, depth_mask=mask)
    if obj != scene.objects[oi]:
        scene = set_object(scene, oi, obj)

    if len(scene.objects) > 1:
        heading(tr("draw_order"))
        for i, o in enumerate(scene.objects):
            mark = "» " if i == oi else "   "
            blend = f"  ({o.blend.src}, {o.blend.dst})" if o.blend else ""
            mask = "" if o.depth_mask else "  glDepthMask(0)"
            wrapped_text(f"{mark}{i}: {o.name or o.mesh.rsplit('/', 1)[-1]}{blend}{mask}")
        if w.small_button("blend.up", tr("move_up")):
            scene = move(scene, oi, -1)
            ui.selected_object = max(0, oi - 1)
        if w.fits_beside(tr("move_down")):
            imgui.same_line()
        if w.small_button("blend.down", tr("move_down")):
            scene = move(scene, oi, +1)
            ui.selected_object = min(len(scene.objects) - 1, oi + 1)

    heading(tr("presets"))
    for key in PRESETS:
        if w.button(f"blend.{key}", tr(key)):
            scene = apply_preset(scene, ui.selected_object, key)
    if len(scene.objects) > 1 and w.button("blend.preset_3d", tr("preset_3d")):
        scene = preset_3d(scene)
    return scene
