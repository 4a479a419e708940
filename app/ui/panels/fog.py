"""Fog (glFog): mode, colour, density, start, end, distance, and a plot of GL's fog factor
f against the distance (1: no fog, 0: only fog), computed by core.fog, the function the
cpu reference fogs with."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from imgui_bundle import imgui

from ...core.fog import fog_factor
from ...core.model import FOG_DISTANCES, FOG_MODES, GL_PARAMETERS, Fog, Scene
from ..state import PanelContext

DENSITY = GL_PARAMETERS["density"]  # the drags' ranges and steps (core/model.py)
START, END = GL_PARAMETERS["start"], GL_PARAMETERS["end"]
DISTANCE_RANGE = END.view[1]
PLOT_SAMPLES = 128


def plot_values(fog: Fog, far: float) -> np.ndarray:
    """f at PLOT_SAMPLES distances from 0 to `far`, finite and in [0, 1]."""
    z = np.linspace(0.0, max(far, 1e-3), PLOT_SAMPLES)
    f = np.nan_to_num(fog_factor(fog, z), nan=0.0, posinf=1.0, neginf=0.0)
    return np.clip(f, 0.0, 1.0).astype(np.float32)


def plot_range(scene: Scene) -> float:
    fog = scene.fog
    far = scene.camera.far
    if fog is not None and fog.mode == "linear":
        far = max(abs(fog.end), abs(fog.start)) * 1.25 or far
    eye_distance = float(np.linalg.norm(np.subtract(scene.camera.eye, scene.camera.target)))
    return float(min(max(far, 2.0 * eye_distance, 1.0), DISTANCE_RANGE))


def draw(scene: Scene, pc: PanelContext) -> Scene:
    w, tr = pc.w, pc.tr
    changed, on = w.checkbox("fog.on", tr("fog_on"), scene.fog is not None)
    if changed:
        scene = replace(scene, fog=Fog() if on else None)
    fog = scene.fog
    if fog is None:
        return scene
    changed, mode = w.choice("fog.mode", tr("fog_mode"), fog.mode, FOG_MODES,
                             [f"GL_{m.upper()}" for m in FOG_MODES])
    if changed:
        fog = replace(fog, mode=mode)
    changed, c = w.color("fog.color", tr("fog_color"), fog.color, alpha=False)
    if changed:
        fog = replace(fog, color=c)
    if fog.mode == "linear":
        changed, x = w.drag("fog.start", tr("fog_start"), fog.start, *START.view, START.step)
        if changed:
            fog = replace(fog, start=x)
        changed, x = w.drag("fog.end", tr("fog_end"), fog.end, *END.view, END.step)
        if changed:
            fog = replace(fog, end=x)
    else:
        changed, x = w.drag("fog.density", tr("fog_density"), fog.density, *DENSITY.view,
                            DENSITY.step)
        if changed:
            fog = replace(fog, density=x)
    changed, dist = w.choice("fog.distance", tr("fog_distance"), fog.distance, FOG_DISTANCES,
                             [tr(d) for d in FOG_DISTANCES])
    if changed:
        fog = replace(fog, distance=dist)
    if fog != scene.fog:
        scene = replace(scene, fog=fog)

    far = plot_range(scene)
    values = plot_values(fog, far)
    imgui.plot_lines("##fog.plot", values, 0, tr("fog_plot", far=f"{far:g}"), 0.0, 1.0,
                     imgui.ImVec2(-1, 70))
    w.values["fog.plot"] = values
    return scene
