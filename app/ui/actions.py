"""Everything a key, a menu item or the F1 help can ask of the viewer, in one table: the
keys that run it, its menu item's label and the line the help gives it. The key handler,
the menus and the help all read this table, so a shortcut shown is a shortcut that works.

    ACTIONS                       the table, in the order the help lists it
    find(name)                    the Action called `name`
    matching(symbol, modifiers, key, when)   the Actions a key press runs now
    shortcut(action)              "Ctrl+Z" (the first key), as menus show it

When a key applies (`when`): "always" (the function keys, the clicker's page keys, Esc,
Ctrl+Q), "no_text" (not while a text field is being typed in: its keys are its own),
"no_widget" (only when no widget is held or focused either: the arrows, which a focused
widget takes).
"""

from __future__ import annotations

from dataclasses import dataclass

ALWAYS, NO_TEXT, NO_WIDGET = "always", "no_text", "no_widget"


@dataclass(frozen=True)
class Action:
    name: str  # what ViewerApp.do runs
    keys: tuple[str, ...] = ()  # pyglet key names, with "ctrl+", "shift+" in front
    label: str | None = None  # the menu item's i18n key (None: not in a menu)
    help: str | None = None  # the help line's i18n key (None: not in the help)
    when: str = NO_TEXT
    shown: str | None = None  # the keys as the help writes them ("@key": translated)
    arg: int | None = None  # the digit keys' variant


ACTIONS: tuple[Action, ...] = (
    Action("help", ("F1",), "help_title", "help_help", ALWAYS),
    Action("next", ("PAGEDOWN",), "next_lesson", "help_pages", ALWAYS, "PgDn / PgUp"),
    Action("prev", ("PAGEUP",), "prev_lesson", None, ALWAYS),
    Action("next", ("RIGHT", "DOWN"), None, "help_arrows", NO_WIDGET, "@help_arrow_keys"),
    Action("prev", ("LEFT", "UP"), when=NO_WIDGET),
    *(Action("variant", (f"_{k}", f"NUM_{k}"), arg=k - 1)
      for k in range(1, 10)),
    Action("variant_help", help="help_digits", shown="1 … 9"),
    Action("reset", ("ctrl+HOME",), "reset_lesson", "help_reset"),
    Action("undo", ("ctrl+Z",), "undo", "help_undo"),
    Action("redo", ("ctrl+shift+Z", "ctrl+Y"), "redo", "help_redo",
           shown="Ctrl+Shift+Z, Ctrl+Y"),
    Action("open_dialog", ("ctrl+O",), "open_file", "help_open"),
    Action("save", ("ctrl+S",), "save_lesson", "help_save"),
    Action("save_all", ("ctrl+shift+S",), "save_all", "help_save_all"),
    Action("presentation", ("F5",), "presentation", "help_presentation", ALWAYS),
    Action("fold", ("TAB",), None, "help_tab"),
    Action("fullscreen", ("F11",), "fullscreen", "help_fullscreen", ALWAYS),
    Action("screenshot", ("F12",), "screenshot", "help_screenshot", ALWAYS),
    Action("copy_picture", ("ctrl+shift+C",), "copy_picture", "help_copy_picture"),
    Action("big", ("F",), "big_picture", "help_big", NO_WIDGET),
    Action("overlay_lights", ("L",), "ov_lights_item", "help_ov_lights", NO_WIDGET),
    Action("overlay_wire", ("W",), "ov_wire_item", "help_ov_wire", NO_WIDGET),
    Action("overlay_normals", ("N",), "ov_normals_item", "help_ov_normals", NO_WIDGET),
    Action("ab_split", ("B",), "ab_item", "help_ab", NO_WIDGET),
    Action("screen_res", (), "screen_res_item"),
    Action("ui_bigger", ("ctrl+EQUAL", "ctrl+shift+EQUAL", "ctrl+PLUS", "ctrl+shift+PLUS",
                         "ctrl+NUM_ADD"), "ui_bigger", "help_ui_scale", ALWAYS,
           "Ctrl+plus / Ctrl+minus"),
    Action("ui_smaller", ("ctrl+MINUS", "ctrl+NUM_SUBTRACT"), "ui_smaller", None, ALWAYS),
    Action("ui_reset", ("ctrl+_0", "ctrl+NUM_0"), "ui_reset", None, ALWAYS),
    Action("escape", ("ESCAPE",), None, "help_escape", ALWAYS, "Esc"),
    Action("quit", ("ctrl+Q",), "quit", "help_quit", ALWAYS),
)

_MODS = {"ctrl": "MOD_CTRL", "shift": "MOD_SHIFT", "alt": "MOD_ALT"}
_NAMES = {"PAGEDOWN": "PgDn", "PAGEUP": "PgUp", "HOME": "Home", "ESCAPE": "Esc", "TAB": "Tab",
          "EQUAL": "+", "MINUS": "-"}


def find(name: str) -> Action:
    return next(a for a in ACTIONS if a.name == name and (a.label or a.help))


def _parse(spec: str) -> tuple[list[str], str]:
    *mods, name = spec.split("+")
    return mods, name


def shortcut(action: Action) -> str:
    """The action's first key as menus show it: "Ctrl+Shift+S", "F5", "PgDn"."""
    if not action.keys:
        return ""
    mods, name = _parse(action.keys[0])
    return "+".join([m.capitalize() for m in mods] + [_NAMES.get(name, name.strip("_"))])


def shown(action: Action, tr) -> str:
    """The keys as the help writes them."""
    text = action.shown or shortcut(action)
    return tr(text[1:]) if text.startswith("@") else text


def matching(symbol: int, modifiers: int, key, allowed: set[str]) -> list[Action]:
    """The Actions whose key is `symbol` with exactly these Ctrl / Shift / Alt
    (`key`: pyglet.window.key), among those whose `when` is in `allowed`."""
    held = {m for m, bit in _MODS.items() if modifiers & getattr(key, bit)}
    out = []
    for action in ACTIONS:
        if action.when not in allowed:
            continue
        for spec in action.keys:
            mods, name = _parse(spec)
            if getattr(key, name, None) == symbol and set(mods) == held:
                out.append(action)
    return out


def help_rows(tr) -> list[tuple[str, str]]:
    """The help's lines for the keys, in the table's order: (keys, what they do)."""
    return [(shown(a, tr), tr(a.help)) for a in ACTIONS if a.help]
