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
}
