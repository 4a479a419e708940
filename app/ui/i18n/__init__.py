"""The viewer's strings: Basque (the default, the lecture's language) and English.

Each domain is a pair of modules `<domain>_eu.py` and `<domain>_en.py`, each with a dict
`STRINGS` holding the same keys (a test checks that). Strings may use `code` spans, **bold**
and *italics* (Markdown) and `{name}` fields the caller fills, e.g. with formulas.
"""

from __future__ import annotations

from importlib import import_module

LANGS: tuple[str, ...] = ("eu", "en")
DEFAULT_LANG = "eu"


def strings(domain: str, lang: str = DEFAULT_LANG) -> dict[str, str]:
    """The strings of `domain` in `lang`; an unknown language falls back to Basque."""
    if lang not in LANGS:
        lang = DEFAULT_LANG
    return import_module(f"{__name__}.{domain}_{lang}").STRINGS


__all__ = ["DEFAULT_LANG", "LANGS", "strings"]
