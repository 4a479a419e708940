"""Contexts by what the machine has: the ways to an OpenGL context, tried in order, and the
one sentence when none works.

    chosen, value = first_working("gpu", "an OpenGL 3.3 context", [
        Attempt("egl", "EGL", make_egl), Attempt("standalone", "GLX", make_glx), ...])

Each attempt either returns its context or raises; the first that returns is used, and the
reasons of those refused before it are kept (`Chosen.refused`, for --verbose and the tests
that check the order). When every attempt is refused, NoContextError says in one line which
renderer, why (each attempt's reason) and what works instead: the command line prints it and
exits 2, the viewer shows it in the view's place. ARGITASUNA_CONTEXTS (a comma list of
kinds) leaves the others untried: a way past a driver whose EGL misbehaves, and how the
tests refuse a way that works here. Nothing here loads OpenGL.
"""

from __future__ import annotations

import os
import sys
import threading
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field

INSTEAD = "the cpu renderer needs none (--renderer cpu)"
# The platform's own window-system API, as a person names it
WINDOW_SYSTEM = ("WGL" if sys.platform.startswith(("win", "cygwin"))
                 else "CGL" if sys.platform == "darwin" else "GLX")


class NoContextError(RuntimeError):
    """No OpenGL context of the kind a renderer needs can be made on this machine."""

    def __init__(self, message: str, renderer: str = "", refused: Sequence[tuple] = ()):
        super().__init__(message)
        self.renderer = renderer
        self.refused = list(refused)  # (kind, label, reason) in the order tried


@dataclass(frozen=True)
class Attempt:
    kind: str  # "egl", "standalone", "window": what tests and the code compare
    label: str  # what a person reads: "EGL", "GLX", "hidden window (WGL)"
    make: Callable[[], object]


@dataclass(frozen=True)
class Chosen:
    kind: str
    label: str
    refused: list[tuple[str, str, str]] = field(default_factory=list)  # (kind, label, reason)

    def after(self) -> str:
        """ "; EGL refused: libEGL.so.1 not loaded" for the attempts before this one."""
        return "".join(f"; {label} refused: {reason}" for _, label, reason in self.refused)


def reason(error: BaseException) -> str:
    """An exception as a short clause: its first line, at most 160 characters."""
    text = (str(error).strip().splitlines() or [""])[0].strip().rstrip(".") \
        or type(error).__name__
    return text if len(text) <= 160 else text[:157] + "..."


def refusal(renderer: str, need: str, refused: Sequence[tuple[str, str, str]]) -> str:
    why = "; ".join(f"{label}: {why}" for _, label, why in refused) or "nothing to try"
    return (f"the {renderer} renderer needs {need} and none could be made here ({why}); "
            f"{INSTEAD}")


def allowed() -> set[str] | None:
    """ARGITASUNA_CONTEXTS=egl,standalone,window: the ways that may be tried (still in the
    order above), e.g. `window` past a driver whose EGL misbehaves; unset: all."""
    text = os.environ.get("ARGITASUNA_CONTEXTS")
    return None if text is None else {k.strip() for k in text.split(",") if k.strip()}


def first_working(renderer: str, need: str, attempts: Sequence[Attempt]
                  ) -> tuple[Chosen, object]:
    """The first attempt that makes its context, with the reasons of those before it."""
    refused: list[tuple[str, str, str]] = []
    ways = allowed()
    for attempt in attempts:
        if ways is not None and attempt.kind not in ways:
            refused.append((attempt.kind, attempt.label, "not in ARGITASUNA_CONTEXTS"))
            continue
        try:
            value = attempt.make()
        except Exception as error:  # noqa: BLE001  (each way refuses in its own words)
            refused.append((attempt.kind, attempt.label, reason(error)))
            continue
        return Chosen(attempt.kind, attempt.label, refused), value
    raise NoContextError(refusal(renderer, need, refused), renderer, refused)


def display_problem() -> str | None:
    """Why X cannot be reached on Linux and the BSDs: DISPLAY unset (glcontext's GLX would
    then open ":0" if a server runs there; we do not go looking). None elsewhere."""
    unix = not sys.platform.startswith(("win", "darwin", "cygwin"))
    if unix and not os.environ.get("DISPLAY"):
        return "no X display (DISPLAY is not set)"
    return None


def window_problem() -> str | None:
    """Why a hidden pyglet window cannot be made in this process now, or None. pyglet 2.1
    speaks X11 on Linux and the BSDs (under Wayland, XWayland's DISPLAY), so it needs a
    display there; and a window is made on the main thread only (macOS's AppKit asks for it,
    and the viewer's own pyglet loop holds the main thread of its process: the fixed view's
    thread sends its frames to a worker process instead)."""
    problem = display_problem()
    if problem:
        return problem
    if threading.current_thread() is not threading.main_thread():
        return "a window is made on the main thread only"
    return None


def describe_window(window, info: dict) -> str:
    """A pyglet window's context in words: "pyglet window (GLX): 4.5 (Core Profile) ..."."""
    name = type(window).__name__
    api = {"XlibWindow": "GLX", "HeadlessWindow": "EGL, headless", "Win32Window": "WGL",
           "CocoaWindow": "CGL"}.get(name, name)
    return (f"pyglet window ({api}): {info.get('GL_VERSION', '?')}, "
            f"{info.get('GL_RENDERER', '?')}")


def viewer_refusal(error: BaseException) -> str:
    """The viewer's one sentence where no OpenGL 3.3 window can be opened."""
    return (f"the viewer needs an OpenGL 3.3 window and none could be opened here "
            f"({reason(error)}); `argitasuna render LESSON -o out.png` needs none")
