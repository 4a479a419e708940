"""The views' strings in Basque: their overlays, layouts, the A/B split and the difference's
scale (app/ui/panels/overlay_view.py, overlay_menu.py, views_window.py). The lecture's terms
(docs/GLOSSARY.md): "posizioa" for a light's position."""

STRINGS: dict[str, str] = {
    "overlays": "Gainjarriak",
    "overlays_help": "Irudiaren gainean marrazten dira, ez irudian: GPU eta CPU bistek, "
                     "aldeak eta alderaketek ez dituzte inoiz ikusten.",
    "ov_lights": "Argiak",
    "ov_wire": "Triangeluak (hari-sarea)",
    "ov_vertex_normals": "Erpinen normalak",
    "ov_face_normals": "Aurpegien normalak",
    "ov_in_shots": "Leihoaren argazkietan ere",
    "ov_drag_hint": "Arrastatu argia: posizioa · eraztunak: norabidea · fokuaren puntua: "
                    "nora argitzen duen",
}
