"""Light model (glLightModel): the global ambient a_glob, local viewer, two-sided lighting,
separate specular colour."""

from __future__ import annotations

from dataclasses import replace

from ...core.model import Scene
from ..state import PanelContext


def draw(scene: Scene, pc: PanelContext) -> Scene:
    w, tr = pc.w, pc.tr
    lm = scene.light_model
    changed, c = w.color("light_model.ambient", tr("global_ambient"), lm.ambient, hdr=True,
                         alpha=False)
    if changed:
        lm = replace(lm, ambient=c)
    for field in ("local_viewer", "two_side", "separate_specular"):
        changed, on = w.checkbox(f"light_model.{field}", tr(field), getattr(lm, field))
        if changed:
            lm = replace(lm, **{field: on})
    if lm != scene.light_model:
        scene = replace(scene, light_model=lm)
    return scene
