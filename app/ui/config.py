"""What the viewer remembers between runs: the language, presentation mode, the window
size, the recent files and the output folder, in `$XDG_CONFIG_HOME/argitasuna/viewer.toml`
(falling back to `~/.config/argitasuna/`). A broken file is reported in one line and set
aside as `viewer.toml.broken` (never destroyed: the user's recent files may be in it); the
viewer starts with the defaults and writes a good file when it closes.

    config, problem = load()          problem: None, or the line saying what was wrong
    save(config)                      atomic: a temporary file renamed over the old one
"""

from __future__ import annotations

import os
import tomllib
from dataclasses import dataclass, field
from pathlib import Path

from ..core.lesson import toml_string
from ..core.output import atomic_write_text

LANGS = ("eu", "en")
MAX_RECENT = 8
MIN_WINDOW = (640, 480)
MAX_WINDOW = (7680, 4320)
MIN_UI_SCALE, MAX_UI_SCALE = 0.5, 3.0


@dataclass
class Config:
    lang: str = "eu"
    presentation: bool = False
    window: tuple[int, int] = (1280, 720)
    recent: list[str] = field(default_factory=list)
    output: str | None = None  # where screenshots and saved lessons go (None: ./screenshots)
    ui_scale: float = 1.0  # Ctrl+plus / Ctrl+minus (app/ui/view_actions.py)

    def remember(self, path: str | Path) -> None:
        """`path` first in the recent files (once), at most MAX_RECENT."""
        p = str(Path(path).absolute())
        self.recent = [p] + [r for r in self.recent if r != p]
        del self.recent[MAX_RECENT:]


def config_path() -> Path:
    base = os.environ.get("XDG_CONFIG_HOME") or ""
    root = Path(base) if base and Path(base).is_absolute() else Path.home() / ".config"
    return root / "argitasuna" / "viewer.toml"


class ConfigError(ValueError):
    pass


def _check(data: dict, path: Path) -> Config:
    c = Config()

    def fail(key, value, allowed):
        raise ConfigError(f"{path}: {key} = {value!r}: {allowed}")

    unknown = sorted(set(data) - {"lang", "presentation", "window", "recent", "output",
                                  "ui_scale"})
    if unknown:
        fail(unknown[0], data[unknown[0]], "unknown key (known: lang, presentation, window, "
             "recent, output, ui_scale)")
    if "lang" in data:
        if data["lang"] not in LANGS:
            fail("lang", data["lang"], "allowed: eu, en")
        c.lang = data["lang"]
    if "presentation" in data:
        if not isinstance(data["presentation"], bool):
            fail("presentation", data["presentation"], "allowed: true or false")
        c.presentation = data["presentation"]
    if "window" in data:
        w = data["window"]
        if not (isinstance(w, list) and len(w) == 2 and all(type(v) is int for v in w)
                and MIN_WINDOW[0] <= w[0] <= MAX_WINDOW[0]
                and MIN_WINDOW[1] <= w[1] <= MAX_WINDOW[1]):
            fail("window", w, f"two integers [width, height] from {MIN_WINDOW} to {MAX_WINDOW}")
        c.window = (w[0], w[1])
    if "recent" in data:
        r = data["recent"]
        if not (isinstance(r, list) and all(isinstance(v, str) for v in r)):
            fail("recent", r, "a list of file paths")
        c.recent = r[:MAX_RECENT]
    if "output" in data:
        if not (isinstance(data["output"], str) and Path(data["output"]).is_absolute()):
            fail("output", data["output"], "an absolute folder path")
        c.output = data["output"]
    if "ui_scale" in data:
        s = data["ui_scale"]
        if type(s) not in (int, float) or not MIN_UI_SCALE <= s <= MAX_UI_SCALE:
            fail("ui_scale", s, f"a number from {MIN_UI_SCALE} to {MAX_UI_SCALE}")
        c.ui_scale = float(s)
    return c


def _set_aside(path: Path) -> Path | None:
    """A broken file moved to `<name>.broken` (or .broken.2, ... when that is taken), so
    that the good one written on exit destroys nothing; None if it could not be moved."""
    for n in range(1, 100):
        target = path.with_name(path.name + ".broken" + (f".{n}" if n > 1 else ""))
        if target.exists():
            continue
        try:
            path.rename(target)
            return target
        except OSError:
            return None
    return None


def load(path: Path | None = None) -> tuple[Config, str | None]:
    """The saved Config, or the defaults and a one-line problem when the file is broken
    (a missing file is no problem)."""
    path = Path(path) if path is not None else config_path()
    try:
        raw = path.read_bytes()
    except FileNotFoundError:
        return Config(), None
    except OSError as e:
        return Config(), f"{path}: cannot read it ({e.strerror or e}); using the defaults"
    try:
        data = tomllib.loads(raw.decode("utf-8"))
        return _check(data, path), None
    except UnicodeDecodeError:
        problem = f"{path}: not UTF-8 text"
    except tomllib.TOMLDecodeError as e:
        problem = f"{path}: not TOML ({e})"
    except ConfigError as e:
        problem = str(e)
    kept = _set_aside(path)
    where = f"kept as {kept.name}" if kept is not None else "left as it is"
    return Config(), f"{problem}; using the defaults ({where})"


def dumps(c: Config) -> str:
    recent = ", ".join(toml_string(r) for r in c.recent)
    return (f"# Argitasuna viewer settings (written on exit)\n"
            f"lang = {toml_string(c.lang)}\n"
            f"presentation = {'true' if c.presentation else 'false'}\n"
            f"window = [{int(c.window[0])}, {int(c.window[1])}]\n"
            f"recent = [{recent}]\n"
            + (f"output = {toml_string(c.output)}\n" if c.output else "")
            + f"ui_scale = {float(c.ui_scale)!r}\n")


def save(c: Config, path: Path | None = None) -> Path:
    return atomic_write_text(Path(path) if path is not None else config_path(), dumps(c))
