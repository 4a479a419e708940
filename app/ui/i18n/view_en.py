"""The views' strings in English (see view_eu.py)."""

STRINGS: dict[str, str] = {
    "overlays": "Overlays",
    "overlays_help": "Drawn over the picture, never into it: the gpu and cpu views, the "
                     "difference and every comparison never see them.",
    "ov_lights": "Lights",
    "ov_wire": "Triangles (wireframe)",
    "ov_vertex_normals": "Vertex normals",
    "ov_face_normals": "Face normals",
    "ov_in_shots": "In window screenshots too",
    "ov_drag_hint": "Drag a light: its position · the rings: its direction · a spot's "
                    "point: where it shines",
    "big_picture": "Big picture (one view fills the window)",
    "help_big": "one view fills the window, or back (a double-click on a view)",
    "big_back": "All views (F)",
    "ov_lights_item": "Lights over the views",
    "help_ov_lights": "the lights over the views: position, direction, cone (drag them)",
    "ov_wire_item": "Triangles (wireframe)",
    "help_ov_wire": "the triangles the rasterizer gets",
    "ov_normals_item": "Normals (vertex, face)",
    "help_ov_normals": "the vertex normals (glNormal) and the face normals",
    "ab_item": "A/B: compare with the lesson's own scene",
    "help_ab": "the gpu view in two: your scene and the lesson's (drag the line)",
    "ab_caption": "A/B",
    "ab_edited": "A: yours",
    "ab_lesson": "B: the lesson's",
    "screen_res_item": "Render at screen resolution",
    "ui_bigger": "Larger text",
    "ui_smaller": "Smaller text",
    "ui_reset": "Normal text size",
    "help_ui_scale": "larger / smaller text (remembered); Ctrl+0: normal",
    "ui_scale_now": "Text scale: {scale}",
    "cpu_coarse_edit": "coarse (the full frame is coming)",
    "diff_legend": "0–1/255 greys (rounding) · colour ≥ {seen}/255",
    "diff_legend_help": (
        "0 and 1/255: greys (the rounding between two correct renderers); "
        "colour from {seen}/255 up (the tolerance): a difference worth seeing"),
    "insp_row_from_top": "{row}: the row counted from the top (the image's)",
    "insp_y_up": "From here on y goes up, as in the lecture's scanline (y_s = {y_s}); the "
                 "header's row counts from the top.",
    "sweep_component": "Component",
    "sweep_size": "Size",
    "sweep_renderer": "Renderer",
}
