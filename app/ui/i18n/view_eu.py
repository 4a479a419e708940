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
    "big_picture": "Irudi handia (bista bat leiho osoan)",
    "help_big": "bista bat leiho osoan, edo bueltan (klik bikoitza bistan)",
    "big_back": "Bista guztiak (F)",
    "ov_lights_item": "Argiak bisten gainean",
    "help_ov_lights": "argiak bisten gainean: posizioa, norabidea, konoa (arrastatu)",
    "ov_wire_item": "Triangeluak (hari-sarea)",
    "help_ov_wire": "rasterizatzaileak jasotzen dituen triangeluak",
    "ov_normals_item": "Normalak (erpinenak, aurpegienak)",
    "help_ov_normals": "erpinen normalak (glNormal) eta aurpegienak",
    "ab_item": "A/B: ikasgaiaren eszenarekin alderatu",
    "help_ab": "GPU bista bitan: zure eszena eta ikasgaiarena (arrastatu marra)",
    "ab_caption": "A/B",
    "ab_edited": "A: zurea",
    "ab_lesson": "B: ikasgaiarena",
    "screen_res_item": "Pantailaren bereizmenean errendatu",
    "ui_bigger": "Testu handiagoa",
    "ui_smaller": "Testu txikiagoa",
    "ui_reset": "Testuaren neurri arrunta",
    "help_ui_scale": "testua handiagoa / txikiagoa (gogoratzen da); Ctrl+0: arrunta",
    "ui_scale_now": "Testuaren eskala: {scale}",
    "cpu_coarse_edit": "zakarra (osoa kalkulatzen)",
    "diff_legend": "0–1/255 grisak (biribiltzea) · kolorea ≥ {seen}/255",
    "diff_legend_help": (
        "0 eta 1/255: grisak (bi errendatzaile zuzenen arteko biribiltzea); "
        "kolorea {seen}/255-etik aurrera (tolerantzia): ikustea merezi duen aldea"),
    "insp_row_from_top": "{row}: errenkada goitik zenbatuta (irudiarena)",
    "insp_y_up": "Hemendik behera y gorantz doa, apunteetako ekorketa-lerroan bezala "
                 "(y_s = {y_s}); goiko errenkada goitik zenbatzen da.",
    "sweep_component": "Osagaia",
    "sweep_size": "Neurria",
    "sweep_renderer": "Errendatzailea",
}
