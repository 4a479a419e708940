"""Shading: flat / Gouraud / Phong, Phong's or Blinn's specular, perspective-correct or
screen-space interpolation, GL_LIGHTING, the selected object's normals (its vertex normals or
its faces', lesson 04b), and for each erratum the lecture's form or GL's."""

from __future__ import annotations

from dataclasses import replace

from imgui_bundle import imgui

from ...core.model import ERRATA, INTERPOLATIONS, SHADING_MODELS, SPECULAR_MODELS, Scene
from ..state import PanelContext
from .material import object_picker, set_object
from .widgets import wrapped_tree_node

NORMALS = ("vertex", "face")  # the mesh's own vertex normals, or each triangle's face normal


def with_normals(scene: Scene, index: int, normals: str) -> Scene:
    """Object `index` with its vertex normals (mesh_params without `smooth`, the default) or
    its face normals (`smooth = false`: every triangle its own vertices, as glNormal once per
    face would give)."""
    obj = scene.objects[index]
    params = tuple((k, v) for k, v in obj.mesh_params if k != "smooth")
    if normals == "face":
        params = tuple(sorted((*params, ("smooth", False))))
    return set_object(scene, index, replace(obj, mesh_params=params))


def draw(scene: Scene, pc: PanelContext) -> Scene:
    w, tr = pc.w, pc.tr
    sh = scene.shading
    changed, model = w.choice("shading.model", tr("shading_model"), sh.model, SHADING_MODELS,
                              [tr(m) for m in SHADING_MODELS])
    if changed:
        scene = replace(scene, shading=replace(scene.shading, model=model))
    changed, spec = w.choice("shading.specular", tr("specular_model"), sh.specular,
                             SPECULAR_MODELS, [tr(f"spec_{m}") for m in SPECULAR_MODELS])
    if changed:
        scene = replace(scene, shading=replace(scene.shading, specular=spec))
    changed, interp = w.choice("shading.interpolation", tr("interpolation"), sh.interpolation,
                               INTERPOLATIONS, [tr(m) for m in INTERPOLATIONS])
    if changed:
        scene = replace(scene, shading=replace(scene.shading, interpolation=interp))
    changed, on = w.checkbox("shading.lighting", tr("lighting_on"), scene.lighting)
    if changed:
        scene = replace(scene, lighting=on)
    oi = object_picker(scene, pc, "shading.object")
    smooth = bool(scene.objects[oi].params.get("smooth", True))
    changed, normals = w.choice("shading.normals", tr("normals"), NORMALS[not smooth], NORMALS,
                                [tr(f"normals_{n}") for n in NORMALS])
    if changed:
        scene = with_normals(scene, oi, normals)

    opened, w.rects["shading.errata"] = wrapped_tree_node(tr("errata"), "errata")
    if opened:
        for key in ERRATA:
            changed, lecture = w.checkbox(f"shading.{key}", tr(key), scene.lecture(key))
            if changed:
                forms = set(scene.lecture_form)
                (forms.add if lecture else forms.discard)(key)
                scene = replace(scene, lecture_form=frozenset(forms))
        imgui.tree_pop()
    return scene
