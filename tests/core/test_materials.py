"""The classic material table against the Red Book's teapots.c and the lecture."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from app.core.materials import (
    MaterialTableError,
    classic_materials,
    load_material_table,
    material_names_en,
    material_names_eu,
)
from app.core.model import Material

KEYS = [
    "emerald", "jade", "obsidian", "pearl", "ruby", "turquoise",
    "brass", "bronze", "chrome", "copper", "gold", "silver",
    "black_plastic", "cyan_plastic", "green_plastic", "red_plastic", "white_plastic",
    "yellow_plastic",
    "black_rubber", "cyan_rubber", "green_rubber", "red_rubber", "white_rubber",
    "yellow_rubber",
]  # fmt: skip

# The lecture's rows: (ambient, diffuse, specular) RGB and shininess.
LECTURE_ROWS = {
    "brass": (
        (0.329412, 0.223529, 0.027451),
        (0.780392, 0.568627, 0.113725),
        (0.992157, 0.941176, 0.807843),
        27.8974,
    ),
    "bronze": (
        (0.2125, 0.1275, 0.054),
        (0.714, 0.4284, 0.18144),
        (0.393548, 0.271906, 0.166721),
        25.6,
    ),
    "gold": (
        (0.24725, 0.1995, 0.0745),
        (0.75164, 0.60648, 0.22648),
        (0.628281, 0.555802, 0.366065),
        51.2,
    ),
}


def test_table_has_the_24_teapots_in_order():
    materials = classic_materials()
    assert list(materials) == KEYS
    assert all(isinstance(m, Material) for m in materials.values())


def test_material_name_is_its_key():
    for key, m in classic_materials().items():
        assert m.name == key


@pytest.mark.parametrize("key", sorted(LECTURE_ROWS))
def test_lecture_rows_exactly(key):
    ambient, diffuse, specular, shininess = LECTURE_ROWS[key]
    m = classic_materials()[key]
    assert m.ambient == (*ambient, 1.0), f"{key} ambient {m.ambient} != lecture {ambient}"
    assert m.diffuse == (*diffuse, 1.0), f"{key} diffuse {m.diffuse} != lecture {diffuse}"
    assert m.specular == (*specular, 1.0), f"{key} specular {m.specular} != lecture {specular}"
    assert m.shininess == shininess, f"{key} shininess {m.shininess} != lecture {shininess}"


def test_shininess_is_teapots_c_times_128():
    # teapots.c passes s and calls glMaterialf(GL_SHININESS, s * 128.0)
    teapots_c = {"emerald": 0.6, "pearl": 0.088, "gold": 0.4, "brass": 0.21794872,
                 "white_plastic": 0.25, "black_rubber": 0.078125}  # fmt: skip
    for key, s in teapots_c.items():
        assert classic_materials()[key].shininess == pytest.approx(s * 128.0, abs=5e-5)


def test_all_values_in_gl_ranges():
    for key, m in classic_materials().items():
        assert 0.0 <= m.shininess <= 128.0, key
        for color in (m.ambient, m.diffuse, m.specular, m.emission):
            assert len(color) == 4
            assert all(math.isfinite(c) and 0.0 <= c <= 1.0 for c in color), key
        assert m.ambient[3] == m.diffuse[3] == m.specular[3] == 1.0
        assert not m.has_emission


def test_basque_and_english_names():
    eu = material_names_eu()
    en = material_names_en()
    assert list(eu) == KEYS and list(en) == KEYS
    assert eu["gold"] == "urrea"
    assert eu["brass"] == "letoia"
    assert eu["bronze"] == "brontzea"
    assert eu["black_plastic"] == "plastiko beltza"
    assert eu["yellow_rubber"] == "kautxu horia"
    assert en["black_plastic"] == "black plastic"
    assert len(set(eu.values())) == 24


def test_returned_dict_is_a_copy():
    first = classic_materials()
    first.pop("gold")
    assert "gold" in classic_materials()


@pytest.mark.parametrize(
    ("text", "reason"),
    [
        ('[x]\nname_eu = "x"\nname_en = "x"\nambient = [0, 0, 0]\n'
         "diffuse = [0, 0, 0, 1]\nspecular = [0, 0, 0, 1]\nshininess = 1", "[x].ambient"),
        ('[x]\nname_eu = "x"\nname_en = "x"\nambient = [0, 0, 0, 1]\n'
         "diffuse = [0, 0, 0, 1]\nspecular = [0, 0, 0, 1]\nshininess = 200", "shininess"),
        ('[x]\nname_eu = "x"\nname_en = "x"\nambient = [0, 0, 0, 1]\n'
         "diffuse = [0, 2, 0, 1]\nspecular = [0, 0, 0, 1]\nshininess = 1", "outside [0, 1]"),
        ('[x]\nname_eu = "x"\nambient = [0, 0, 0, 1]\n'
         "diffuse = [0, 0, 0, 1]\nspecular = [0, 0, 0, 1]\nshininess = 1", "lacks name_en"),
        ("[x\n", "materials.toml"),
    ],
)  # fmt: skip
def test_malformed_table_names_file_key_and_reason(tmp_path: Path, text: str, reason: str):
    path = tmp_path / "materials.toml"
    path.write_text(text)
    with pytest.raises(MaterialTableError) as err:
        load_material_table(path)
    assert str(path) in str(err.value)
    assert reason in str(err.value)
