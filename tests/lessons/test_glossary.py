"""docs/GLOSSARY.md: the viewer's Basque strings and the lessons' Basque texts use the chosen
spelling of each term, never a rejected one; and every viewer label whose English names a
term of the lecture uses the chosen Basque term (the positive list, the table's "UI (en)")."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from app.cli import LESSONS_DIR
from app.core.lesson import load_lesson
from app.ui.i18n.formulas_eu import STRINGS as FORMULAS_EU
from app.ui.i18n.ui_eu import STRINGS as UI_EU
from app.ui.i18n.view_eu import STRINGS as VIEW_EU

GLOSSARY = Path(__file__).resolve().parents[2] / "docs" / "GLOSSARY.md"


def glossary_rows() -> list[tuple[str, list[str], list[str], list[str], list[str]]]:
    """(row name, chosen spellings, scopes, rejected spellings, English UI words) per row."""
    rows = []
    for line in GLOSSARY.read_text(encoding="utf-8").splitlines():
        cells = [c.strip() for c in line.strip().strip("|").split("|")]
        if len(cells) != 6 or cells[0] in ("Euskara", "") or set(cells[0]) <= set("-"):
            continue
        chosen = [c.strip() for c in re.split(r",|\(", cells[0]) if c.strip(" )")]
        chosen = [c.strip(" )") for c in chosen]
        scopes = [s.strip() for s in cells[3].split(",")]
        rejected = [r.strip() for r in cells[4].split(";") if r.strip()]
        english = [e.strip() for e in cells[5].split(";") if e.strip()]
        rows.append((cells[0], chosen, scopes, rejected, english))
    return rows


ROWS = glossary_rows()


def lesson_texts() -> dict[str, str]:
    out = {}
    for path in sorted(LESSONS_DIR.glob("*.toml")):
        le = load_lesson(path)
        parts = [le.title, le.text, *(v.label for v in le.variants)]
        for ex in le.exercises:  # the Basque the student reads in the exercise box
            parts += [ex.title, ex.task, *ex.hints, ex.explanation,
                      *(o.label + "\n" + o.explanation for o in getattr(ex, "options", ()))]
        out[path.stem] = "\n".join(parts)
    return out


def offending(text: str, chosen: list[str], rejected: list[str]) -> list[str]:
    """The rejected spellings found in `text` once every chosen spelling is blanked out."""
    for c in sorted(chosen, key=len, reverse=True):
        text = re.sub(re.escape(c), " ", text, flags=re.IGNORECASE)
    found = []
    for r in rejected:
        stem, prefix = (r[:-1], True) if r.endswith("*") else (r, False)
        end = r"[\w-]*" if prefix else r"(?![\w-])"  # "*": any suffix (Basque declines)
        if re.search(rf"(?<![\w-]){re.escape(stem)}{end}", text, flags=re.IGNORECASE):
            found.append(r)
    return found


def test_the_glossary_has_the_terms_of_the_lectures_material_list():
    names = [row[0] for row in ROWS]
    for term in ("ingurunea", "isla barreiatua", "ispilu-isla", "igorpena",
                 "itzaldura konstantea"):
        assert term in names
    assert all(row[2] for row in ROWS) and len(ROWS) >= 15


@pytest.mark.parametrize("row", ROWS, ids=[r[0] for r in ROWS])
def test_ui_strings_use_the_chosen_term(row):
    _, chosen, _, rejected, _ = row
    bad = {key: found for key, text in {**UI_EU, **FORMULAS_EU, **VIEW_EU}.items()
           if (found := offending(text, chosen, rejected))}
    assert not bad, f"rejected spellings in the viewer's Basque strings: {bad}"


@pytest.mark.parametrize("row", ROWS, ids=[r[0] for r in ROWS])
def test_sweep_labels_use_the_chosen_term(row):
    """The Basque names `argitasuna sweep --label` writes on the frames (app/sweep.py)."""
    from app.sweep import _NAMES  # noqa: PLC0415

    _, chosen, _, rejected, _ = row
    bad = {key: found for key, (_, eu, _) in _NAMES.items()
           if (found := offending(eu, chosen, rejected))}
    assert not bad, f"rejected spellings in the sweep's labels: {bad}"


@pytest.mark.parametrize("row", [r for r in ROWS if "ikasgaiak" in r[2]],
                         ids=[r[0] for r in ROWS if "ikasgaiak" in r[2]])
def test_lesson_texts_use_the_chosen_term(row):
    _, chosen, _, rejected, _ = row
    bad = {slug: found for slug, text in lesson_texts().items()
           if (found := offending(text, chosen, rejected))}
    assert not bad, f"rejected spellings in the lessons: {bad}"


def test_the_check_catches_a_rejected_spelling():
    assert offending("Giroa eta isla barreiatua", ["ingurunea"], ["giroa"]) == ["giroa"]
    assert offending("Isla barreiatua", ["isla barreiatua"], ["barreiatua"]) == []
    assert offending("Barreiatua", ["isla barreiatua"], ["barreiatua"]) == ["barreiatua"]
    assert offending("silueta lauak", ["itzaldura konstantea"], ["laua"]) == []
    assert offending("perspektiba zuzenduarekin", [], ["perspektiba zuzendu*"]) == [
        "perspektiba zuzendu*"]


# --- the positive list: a label that names a lecture term uses the glossary's term ---------


def stem(term: str) -> str:
    """The part of a Basque term that its declined forms keep: the article -a (or -ak)
    goes (posizioa: Posizioa, posizioaren; ispilu-isla: ispilu-islaren)."""
    return re.sub(r"(ak|a)$", "", term.lower())


def missing_term(english: str, basque: str, words: list[str], chosen: list[str]) -> bool:
    """True when `english` names the concept (one of `words`, as whole words) and `basque`
    holds none of the chosen spellings."""
    names = any(re.search(rf"(?<![\w-]){re.escape(w)}(?![\w-])", english, re.IGNORECASE)
                for w in words)
    return names and not any(stem(c) in basque.lower() for c in chosen)


def ui_labels() -> dict[str, tuple[str, str]]:
    """Every viewer label: (English, Basque) by key, the sweep's frame labels included."""
    from app.sweep import _NAMES  # noqa: PLC0415
    from app.ui.i18n.ui_en import STRINGS as UI_EN  # noqa: PLC0415

    labels = {key: (UI_EN[key], UI_EU[key]) for key in UI_EN}
    labels.update({f"sweep:{key}": (en, eu) for key, (_, eu, en) in _NAMES.items()})
    return labels


@pytest.mark.parametrize("row", [r for r in ROWS if r[4]], ids=[r[0] for r in ROWS if r[4]])
def test_ui_labels_that_name_a_term_use_the_glossarys_term(row):
    _, chosen, _, _, words = row
    bad = {key: eu for key, (en, eu) in ui_labels().items()
           if missing_term(en, eu, words, chosen)}
    assert not bad, f"labels naming {words} without {chosen}: {bad}"


def test_the_positive_list_names_the_terms_the_issue_asked_for():
    rows = {r[0]: r for r in ROWS}
    for term, word in (("posizioa", "position"), ("argiztapen-eredua", "light model"),
                       ("ahuldura-faktorea", "spot exponent"), ("distira-orbana", "highlight"),
                       ("erdikaria, erdibideko bektorea", "halfway"),
                       ("material-ezaugarriak", "material properties"),
                       ("batez besteko normalak", "averaged")):
        assert word in rows[term][4], term
    labels = ui_labels()
    assert labels["position"][1] == "Posizioa"
    assert labels["spot_exponent"][1].startswith("Ahuldura-faktorea")
    assert labels["panel_light_model"][1] == "Argiztapen-eredua"


def test_the_positive_check_catches_a_label_without_the_term():
    posizioa = ["posizioa"]
    assert missing_term("Position", "Kokapena", ["position"], posizioa)
    assert not missing_term("Position", "Posizioa", ["position"], posizioa)
    assert not missing_term("the light's position", "argiaren posizioaren", ["position"],
                            posizioa)
    assert not missing_term("Direction", "Kokapena", ["position"], posizioa)  # not named
    assert missing_term("Spot exponent s_exp", "Berretzailea", ["spot exponent"],
                        ["ahuldura-faktorea"])
