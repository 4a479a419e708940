"""Material (glMaterial): the classic table as swatches, every channel, shininess, emission,
and colour material (glColorMaterial + glColor). Edits the selected object; with two-sided
lighting, its front or its back material."""

from __future__ import annotations

from dataclasses import replace

from imgui_bundle import imgui

from ...core.materials import classic_materials, material_names_en, material_names_eu
from ...core.model import (
    COLOR_MATERIAL_FACES,
    COLOR_MATERIAL_MODES,
    GL_PARAMETERS,
    ColorMaterial,
    Object,
    Scene,
)
from ..state import PanelContext
from .widgets import heading, wrapped_text

SHININESS = GL_PARAMETERS["shininess"]  # GL_SHININESS's range, symbol, step
SWATCHES_PER_ROW = 8  # at most: fewer where the column is narrower (640x480)
SWATCH = 22.0  # a swatch's side, pixels


def set_object(scene: Scene, index: int, obj: Object) -> Scene:
    objects = list(scene.objects)
    objects[index] = obj
    return replace(scene, objects=tuple(objects))


def object_picker(scene: Scene, pc: PanelContext, wid: str) -> int:
    """A combo of the scene's objects when there is more than one; the selected index."""
    ui = pc.ui
    n = len(scene.objects)
    ui.selected_object = min(max(ui.selected_object, 0), n - 1)
    if n > 1:
        names = [f"{i}: {o.name or o.mesh.rsplit('/', 1)[-1]}" for i, o in enumerate(scene.objects)]
        changed, i = imgui.combo(pc.w.side_label(pc.tr("object"), wid), ui.selected_object,
                                 names)
        if changed:
            ui.selected_object = i
    return ui.selected_object


def material_name(key: str, lang: str) -> str:
    names = material_names_en() if lang == "en" else material_names_eu()
    return names.get(key, key)


def draw(scene: Scene, pc: PanelContext) -> Scene:
    w, tr = pc.w, pc.tr
    oi = object_picker(scene, pc, "material.object")
    obj = scene.objects[oi]
    back = False
    if scene.light_model.two_side:
        _, face = w.choice("material.face", tr("cm_face"), "back" if pc.ui.edit_back
                           else "front", ("front", "back"), [tr("front"), tr("back")])
        pc.ui.edit_back = back = face == "back"
    m = obj.back if back else obj.material

    # The classic table: swatches of the diffuse colour, names in a tooltip
    table = classic_materials()
    wrapped_text(tr("classic_table"))
    gap = imgui.get_style().item_spacing.x
    per_row = max(1, min(SWATCHES_PER_ROW,
                         int((imgui.get_content_region_avail().x + gap) / (SWATCH + gap))))
    for k, (key, mat) in enumerate(table.items()):
        if k % per_row:
            imgui.same_line()
        d = mat.diffuse
        a = mat.ambient
        col = imgui.ImVec4(min(1.0, d[0] + a[0]), min(1.0, d[1] + a[1]), min(1.0, d[2] + a[2]), 1)
        pressed = imgui.color_button(f"{material_name(key, pc.ui.lang)}##mat.{key}", col, 0,
                                     imgui.ImVec2(SWATCH, SWATCH))
        mn, mx = imgui.get_item_rect_min(), imgui.get_item_rect_max()
        w.rects[f"material.pick.{key}"] = (mn.x, mn.y, mx.x, mx.y)
        if w.inject.pop(f"material.pick.{key}", None) is not None:
            pressed = True
        if pressed:
            m = mat
    current = material_name(m.name, pc.ui.lang) if m.name in table else tr("custom")
    imgui.text(f"= {current}")

    edited = m
    for channel in ("ambient", "diffuse", "specular", "emission"):
        # only the diffuse alpha reaches the fragment (GL 2.1, 2.14.1)
        changed, c = w.color(f"material.{channel}", tr(channel), getattr(edited, channel),
                             alpha=channel == "diffuse")
        if changed:
            edited = replace(edited, **{channel: c, "name": ""})
    changed, x = w.slider("material.shininess", tr("shininess"), edited.shininess,
                          *SHININESS.view, "%.1f")
    if changed:
        edited = replace(edited, shininess=x, name="")
    if back:
        if edited != obj.back:
            obj = replace(obj, back_material=edited)
    elif edited != obj.material:
        obj = replace(obj, material=edited)

    # Colour material: glColor replaces one material parameter
    heading(tr("color_material"))
    changed, on = w.checkbox("material.color_material", tr("color_material"),
                             obj.color_material is not None)
    if changed:
        obj = replace(obj, color_material=ColorMaterial() if on else None)
    if obj.color_material is not None:
        cm = obj.color_material
        changed, face = w.choice("material.cm_face", tr("cm_face"), cm.face,
                                 COLOR_MATERIAL_FACES, [tr(f) for f in COLOR_MATERIAL_FACES],
                                 radio=False)
        if changed:
            cm = replace(cm, face=face)
        changed, mode = w.choice("material.cm_mode", tr("cm_mode"), cm.mode,
                                 COLOR_MATERIAL_MODES, [tr(x) for x in COLOR_MATERIAL_MODES],
                                 radio=False)
        if changed:
            cm = replace(cm, mode=mode)
        if cm != obj.color_material:
            obj = replace(obj, color_material=cm)
    if obj.color_material is not None or not scene.lighting:
        changed, c = w.color("material.color", tr("object_color"), obj.color)
        if changed:
            obj = replace(obj, color=c)

    if obj != scene.objects[oi]:
        scene = set_object(scene, oi, obj)
    return scene
